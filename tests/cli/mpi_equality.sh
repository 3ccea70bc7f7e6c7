#!/usr/bin/env bash
# Under mpirun (issue 14) `region` and `verify` give what one process gives: the same verdicts,
# areas, polygons, samples and per-scenario numbers (the JSON with timings stripped), and say how
# many ranks shared the work; rank 0 alone prints. The truth asserted is the one-process run.
# Usage: mpi_equality.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mpi_equality.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$SRC/tests/cli/lib/mpi.sh"
SEED="$SRC/arms/seed-3r.yaml"
ranks_is() {  # FILE N
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])).get('ranks'); sys.exit(0 if r == int(sys.argv[2]) else f'ranks {r}, expected {sys.argv[2]}')" "$1" "$2"
}

# region, seed arm, stiffness_scale × kp_scale around the seed's medium gains.
REGION=("$SEED" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2
        --duration 30 --alpha 339.44 --x stiffness_scale:0.2:4 --y kp_scale:0.5:4 --resolution 24 --quiet)
"$EJTUNE" region "${REGION[@]}" --threads 2 --out "$WORK/one" --json > "$WORK/region-one.json"
"${MPIRUN[@]}" -n 3 "$EJTUNE" region "${REGION[@]}" --out "$WORK/three" --json > "$WORK/region-three.json" \
  2> "$WORK/region-three.err" || fail "region under mpirun -n 3: $(tail -5 "$WORK/region-three.err")"
same_json "$WORK/region-one.json" "$WORK/region-three.json" || fail "region: 3 ranks differ from one process"
same_json "$WORK/one/region.json" "$WORK/three/region.json" || fail "region.json: 3 ranks differ from one process"
ranks_is "$WORK/region-three.json" 3 || fail "region stdout"
ranks_is "$WORK/three/region.json" 3 || fail "region.json"
ranks_is "$WORK/region-one.json" 1 || fail "region alone"
# samples.csv: the same rows but for the last column (each run's wall time).
cmp <(cut -d, -f1-20 "$WORK/one/samples.csv") <(cut -d, -f1-20 "$WORK/three/samples.csv") \
  || fail "samples.csv differs"
[[ $(tail -n +2 "$WORK/three/points.jsonl" | wc -l) -eq $(tail -n +2 "$WORK/one/points.jsonl" | wc -l) ]] \
  || fail "the journal of 3 ranks has another number of points"

# verify --random 12: 3 ranks, and 2 ranks × 1 thread; plants × scenarios as one batch.
MEDIUM=(--stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 --period 3)
"$EJTUNE" verify "$SEED" "${MEDIUM[@]}" --random 12 --json > "$WORK/verify-one.json"
"${MPIRUN[@]}" -n 3 "$EJTUNE" verify "$SEED" "${MEDIUM[@]}" --random 12 --json --out "$WORK/v3" \
  > "$WORK/verify-three.json" 2> "$WORK/verify-three.err" || fail "verify under mpirun: $(tail -5 "$WORK/verify-three.err")"
"${MPIRUN[@]}" -n 2 "$EJTUNE" verify "$SEED" "${MEDIUM[@]}" --random 12 --threads 1 --json > "$WORK/verify-two.json"
same_json "$WORK/verify-one.json" "$WORK/verify-three.json" || fail "verify: 3 ranks differ from one process"
same_json "$WORK/verify-one.json" "$WORK/verify-two.json" || fail "verify: 2 ranks × 1 thread differ from one process"
same_json "$WORK/verify-one.json" "$WORK/v3/verification.json" || fail "verification.json differs"
ranks_is "$WORK/verify-three.json" 3 || fail "verify stdout"
ranks_is "$WORK/v3/verification.json" 3 || fail "verification.json"
UNCERTAIN=(--payload 0:2 --stiffness-tolerance 0.2 --plants 5 --random 3)
"$EJTUNE" verify "$SEED" "${MEDIUM[@]}" "${UNCERTAIN[@]}" --json > "$WORK/plants-one.json"
"${MPIRUN[@]}" -n 3 "$EJTUNE" verify "$SEED" "${MEDIUM[@]}" "${UNCERTAIN[@]}" --json > "$WORK/plants-three.json"
same_json "$WORK/plants-one.json" "$WORK/plants-three.json" || fail "verify --plants: 3 ranks differ from one process"

# A subcommand that does not share work runs on rank 0 alone: one JSON object on stdout.
"${MPIRUN[@]}" -n 2 "$EJTUNE" check "$SEED" --kp 600,500,400 --kd 200 --beta 0.47 --json > "$WORK/check.json"
/usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$WORK/check.json" \
  || fail "check under mpirun printed more than one JSON object: $(cat "$WORK/check.json")"
# Bad input: exit 2 under mpirun too, said once.
set +e
"${MPIRUN[@]}" -n 2 "$EJTUNE" verify "$SEED" --kp 200 --kd 150 --beta -1 --random 2 > /dev/null 2> "$WORK/bad.err"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "bad input under mpirun exits $rc, not 2: $(cat "$WORK/bad.err")"
[[ $(grep -c -- "--beta" "$WORK/bad.err") -eq 1 ]] || fail "the bad input is not said exactly once: $(cat "$WORK/bad.err")"
echo "mpi_equality: ok (region, verify and verify --plants on 2-3 ranks equal one process)"
