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
trap 'rm -rf "$WORK"' EXIT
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
# A CPU budget far beyond what the evaluations take: the evaluations alone end stage 2.
check nominal 2 --stiffness 2100,4500,1500 --evaluations 40 --time-budget 1000
check robust 3 --stiffness 2100,4500,1500 --payload 0:3 --stiffness-tolerance 0.15 --evaluations 30 --time-budget 1000 \
  --tuning-plants 3 --plants 3 --holdout 2
echo "mpi_tune: ok (nominal on 2 ranks, robust on 3: the one-process results)"
