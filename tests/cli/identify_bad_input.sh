#!/usr/bin/env bash
# Bad identify input (SPEC §8 identify; issue 24): a log the fit cannot use exits 2 with a message
# that names the file, the line and the column (or the flag), and nothing is written to --out.
# Usage: identify_bad_input.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/identify_bad_input.XXXXXX")"
trap 'rm -rf "$work"' EXIT
arm="$src/arms/planar-2r.yaml"

expect2() {  # expect2 PATTERN COMMAND...
  local pattern="$1"; shift
  set +e; "$@" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: exit $rc (expected 2): $*"; cat "$work/err.txt"; exit 1; }
  grep -q -- "$pattern" "$work/err.txt" || { echo "FAIL: message lacks '$pattern': $*"; cat "$work/err.txt"; exit 1; }
  [ ! -e "$work/o" ] || { echo "FAIL: --out written on bad input: $*"; exit 1; }
}
log() {  # log FILE LINES...: a 2-joint log with the given rows after the header
  local file="$1"; shift
  { echo "pose,q1,q2,theta1,theta2,u1,u2"; printf '%s\n' "$@"; } > "$work/$file"
}
good=("A,0.1,0.2,0.1011,0.2003,10.0,3.0" "B,0.5,-0.4,0.5012,-0.3995,12.0,4.0" "C,1.0,0.3,1.0009,0.3004,8.0,2.5")

# A good log is accepted (the rules below are what makes the others bad).
log good.csv "${good[@]}"
"$ejtune" identify "$arm" --data "$work/good.csv" --json > /dev/null

{ echo "q1,q2,theta1,theta2,u1"; echo "0,0,0,0,0"; } > "$work/missing.csv"
expect2 "missing.csv:1: field 'u2'"          "$ejtune" identify "$arm" --data "$work/missing.csv" --out "$work/o"
log nan.csv "${good[@]}" "D,0.2,nan,0.2,0.1,1,1"
expect2 "nan.csv:5: field 'q2'.*finite"      "$ejtune" identify "$arm" --data "$work/nan.csv" --out "$work/o"
log text.csv "${good[@]:0:2}" "C,1.0,0.3,abc,0.3004,8.0,2.5"
expect2 "text.csv:4: field 'theta1'.*not a number" "$ejtune" identify "$arm" --data "$work/text.csv" --out "$work/o"
log cells.csv "${good[@]:0:2}" "C,1.0,0.3,1.0009,0.3004,8.0"
expect2 "cells.csv:4.*6 cells, the header 7"  "$ejtune" identify "$arm" --data "$work/cells.csv"
log few.csv "${good[@]:0:2}"
expect2 "few.csv.*too few rest poses: 2"     "$ejtune" identify "$arm" --data "$work/few.csv" --out "$work/o"
log moving.csv "${good[@]}" "C,1.004,0.3,1.0049,0.3004,8.0,2.5"
expect2 "moving.csv:5: field 'q1'.*pose 'C'.*not at rest" "$ejtune" identify "$arm" --data "$work/moving.csv" --out "$work/o"
{ echo "pose,q1,q2,theta1,theta2,u1,u2,dq1,dq2"; for row in "${good[@]}"; do echo "$row,0,0"; done; echo "C,1.0,0.3,1.0009,0.3004,8.0,2.5,0,0.2"; } > "$work/speed.csv"
expect2 "speed.csv:5: field 'dq2'.*not at rest" "$ejtune" identify "$arm" --data "$work/speed.csv"
{ echo "pose,q1,q2,thta1,theta2,u1,u2"; printf '%s\n' "${good[@]}"; } > "$work/unknown.csv"
expect2 "unknown.csv:1: field 'thta1'.*unknown column" "$ejtune" identify "$arm" --data "$work/unknown.csv"
{ echo "pose,q1,q2,theta1,theta2,u1,u2,q1"; } > "$work/twice.csv"
expect2 "twice.csv:1: field 'q1'.*twice"     "$ejtune" identify "$arm" --data "$work/twice.csv"
{ echo "pose,q1,q2,q3,theta1,theta2,theta3,u1,u2,u3"; } > "$work/three.csv"
expect2 "three.csv:1: field 'q3'.*unknown column" "$ejtune" identify "$arm" --data "$work/three.csv"
: > "$work/empty.csv"
expect2 "empty.csv.*no header"               "$ejtune" identify "$arm" --data "$work/empty.csv" --out "$work/o"
expect2 "no-such.csv"                        "$ejtune" identify "$arm" --data "$work/no-such.csv" --out "$work/o"
expect2 "either --data FILE.*or --plan N"    "$ejtune" identify "$arm" --out "$work/o"
expect2 "either --data FILE.*or --plan N"    "$ejtune" identify "$arm" --data "$work/good.csv" --plan 5
expect2 "\-\-plan.*whole number"             "$ejtune" identify "$arm" --plan 0 --out "$work/o"
expect2 "\-\-plan.*at least 3"               "$ejtune" identify "$arm" --plan 2
expect2 "\-\-plan.*whole number from 1 to 1000" "$ejtune" identify "$arm" --plan 1e6
expect2 "\-\-plan.*whole number"             "$ejtune" identify "$arm" --plan 2.5
expect2 "\-\-candidates.*at least the number of poses" "$ejtune" identify "$arm" --plan 12 --candidates 5
expect2 "\-\-candidates.*whole number from 1 to 20000" "$ejtune" identify "$arm" --plan 12 --candidates 1e9
expect2 "\-\-payload.*fit or none"           "$ejtune" identify "$arm" --data "$work/good.csv" --payload maybe --out "$work/o"
expect2 "\-\-rest-spread.*non-negative"      "$ejtune" identify "$arm" --data "$work/good.csv" --rest-spread -1
expect2 "\-\-torque-noise.*positive"         "$ejtune" identify "$arm" --plan 5 --torque-noise 0
expect2 "\-\-encoder-noise.*finite"    "$ejtune" identify "$arm" --plan 5 --encoder-noise nan
echo "identify_bad_input: PASS"
