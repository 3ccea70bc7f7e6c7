#!/usr/bin/env bash
# `tune` under mpirun (issue 14): rank 0 tunes, the other ranks serve its simulations — stage 2's
# candidate batches, the feasible starts, the robust probe and the verification, on plants every
# rank builds alike (tuner/case_runner.hpp). With an evaluation budget (not a CPU-time one, which
# counts rank 0 alone) the result is the one-process result: the JSON with timings stripped, for
# the seed arm nominally and robustly (payload 0:3, springs ±15 %), with "ranks" saying how many
# shared the work. The truth asserted is the one-process run.
# Usage: mpi_tune.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mpi_tune.XXXXXX")"
mpirun_pid=""
trap '[[ -z "$mpirun_pid" ]] || kill -KILL "$mpirun_pid" 2> /dev/null || true; rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$SRC/tests/cli/lib/mpi.sh"
SEED="$SRC/arms/seed-3r.yaml"

check() {  # NAME RANKS ARGS...
  local name="$1" ranks="$2"; shift 2
  "$EJTUNE" tune "$SEED" "$@" --threads 2 --quiet --json > "$WORK/$name-one.json" 2> "$WORK/$name-one.err" \
    || fail "$name alone: $(tail -3 "$WORK/$name-one.err")"
  "${MPIRUN[@]}" -n "$ranks" "$EJTUNE" tune "$SEED" "$@" --quiet --json --out "$WORK/$name" > "$WORK/$name-mpi.json" \
    2> "$WORK/$name-mpi.err" || fail "$name under mpirun -n $ranks: $(tail -5 "$WORK/$name-mpi.err")"
  same_json "$WORK/$name-one.json" "$WORK/$name-mpi.json" || fail "$name: $ranks ranks differ from one process"
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['ranks']; sys.exit(0 if r == int(sys.argv[2]) else f'ranks {r}')" \
    "$WORK/$name-mpi.json" "$ranks" || fail "$name: ranks"
  [[ -s "$WORK/$name/gains.yaml" ]] || fail "$name: rank 0 wrote no gains.yaml"
}
# A CPU budget far beyond what the evaluations take (stage 1's Ipopt guard grows with it): the
# evaluation and iteration limits alone end the search, in a sanitizer build too.
check nominal 2 --stiffness 2100,4500,1500 --evaluations 40 --time-budget 1000
check robust 3 --stiffness 2100,4500,1500 --payload 0:3 --stiffness-tolerance 0.15 --evaluations 30 --time-budget 1000 \
  --tuning-plants 3 --plants 3 --holdout 2

# Ctrl-C to mpirun during stage 2: mpirun sends SIGTERM to every rank and SIGKILL a second later.
# Every rank takes SIGTERM as Ctrl-C, so the run ends as one process does: a message, the best
# gains so far in --out (unverified, tune.json saying where it stopped), and not exit 0.
"${MPIRUN[@]}" -n 2 "$EJTUNE" tune "$SEED" --stiffness 2100,4500,1500 --evaluations 100000 --time-budget 10000 \
  --out "$WORK/int" > "$WORK/int.out" 2> "$WORK/int.err" &
mpirun_pid=$!
for _ in $(seq 600); do  # up to 60 s for stage 2 to start
  grep -q "stage 2: integration budget" "$WORK/int.err" && break
  kill -0 "$mpirun_pid" 2> /dev/null || fail "Ctrl-C case: the run ended before stage 2: $(tail -3 "$WORK/int.err")"
  sleep 0.1
done
grep -q "stage 2: integration budget" "$WORK/int.err" || fail "Ctrl-C case: stage 2 did not start within 60 s"
sleep 1
kill -INT "$mpirun_pid"
timeout 30 tail --pid="$mpirun_pid" -f /dev/null || { kill -KILL "$mpirun_pid"; fail "mpirun did not end within 30 s of Ctrl-C"; }
rc=0
wait "$mpirun_pid" || rc=$?
mpirun_pid=""
[[ $rc -ne 0 ]] || fail "Ctrl-C case: mpirun exited 0"
grep -qF "tune: interrupted (Ctrl-C) in stage 2" "$WORK/int.err" || fail "Ctrl-C case: no message: $(tail -5 "$WORK/int.err")"
grep -qF "the best gains so far (not verified) are in $WORK/int/gains.yaml" "$WORK/int.err" \
  || fail "Ctrl-C case: the message does not say where the gains are"
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['interrupted'].startswith('in stage 2'), j['interrupted']" \
  "$WORK/int/tune.json" || fail "Ctrl-C case: tune.json does not say where the run stopped"
"$EJTUNE" simulate "$SEED" --gains "$WORK/int/gains.yaml" --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1 > /dev/null 2>&1 \
  || fail "Ctrl-C case: simulate rejects the kept gains.yaml"

echo "mpi_tune: ok (nominal on 2 ranks, robust on 3: the one-process results; Ctrl-C keeps stage 2's best, exit $rc)"
