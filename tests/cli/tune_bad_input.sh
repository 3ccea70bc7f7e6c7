#!/usr/bin/env bash
# ejtune tune with bad input (SPEC §8): exit 2, a message naming the flag or file (and line),
# nothing on stdout and no --out directory — before any tuning starts.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_bad_input.XXXXXX")"
trap 'rm -rf "$work"' EXIT
printf -- '- {q0: [0, 0, 0], qd: [0, 0, 0]}\n- {q0: [0, 0, 0], qd: [0, 0]}\n' > "$work/bad.yaml"
printf -- 'q0: [[0, 1], [0, 1], [0, 1]]\nqd: [[0, 1], [2, 1], [0, 1]]\n' > "$work/box.yaml"

expect_bad() {  # expect_bad WHAT-THE-MESSAGE-NAMES ARGS...
  local names="$1"; shift
  set +e
  "$ejtune" tune "$arm" "$@" --out "$work/out" --json > "$work/stdout" 2> "$work/stderr"
  local code=$?
  set -e
  [[ $code == 2 ]] || { echo "FAIL: tune $* exited $code, not 2"; cat "$work/stderr"; exit 1; }
  grep -qF -- "$names" "$work/stderr" || { echo "FAIL: tune $*: message lacks '$names': $(cat "$work/stderr")"; exit 1; }
  # Under --json the only thing on stdout is the error object (issue 15).
  python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if j["exit"] == 2 and "message" in j["error"] else 1)' "$work/stdout" || { echo "FAIL: tune $*: stdout is not one JSON error object"; exit 1; }
  [[ ! -e "$work/out" ]] || { echo "FAIL: tune $* created --out"; exit 1; }
}

expect_bad --mode --mode lenient
expect_bad --trigger --trigger sometimes
expect_bad --surrogate --surrogate magic
expect_bad --torque-limit --torque-limit 100,0,100
expect_bad --torque-limit --torque-limit 1,2
expect_bad --kp-range --kp-range 5:1
expect_bad --kd-range --kd-range 0:10
expect_bad --period-range --period-range 2
expect_bad --alpha --alpha -3
expect_bad --random --random -1
expect_bad --random --random 2 --scenarios "$work/bad.yaml"
expect_bad --qd --q0=0,0,0
expect_bad "bad.yaml:2" --scenarios "$work/bad.yaml"
expect_bad --stiffness --stiffness 1,2,0
expect_bad --holdout --holdout -2
expect_bad --holdout --holdout 100000
expect_bad --rounds --rounds -1
expect_bad --probe-pairs --probe-pairs 0
expect_bad --dwell --dwell sometimes
expect_bad "box.yaml:2" --workspace "$work/box.yaml"
expect_bad "qd[1]" --workspace "$work/box.yaml"
expect_bad --workspace --workspace "$work/missing.yaml"
echo "tune_bad_input: ok"
