#!/usr/bin/env bash
# Bad input to ejtune check exits 2, names the flag, writes nothing to stdout and creates no --out.
set -uo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

expect_bad() {  # expect_bad FLAG-NAMED-IN-MESSAGE ARGS...
  local named="$1"; shift
  "$ejtune" check "$@" --out "$tmp/out" --json >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  [ "$rc" -eq 2 ] || { echo "expected exit 2, got $rc for: $*"; cat "$tmp/stderr"; exit 1; }
  # Under --json the only thing on stdout is the error object (issue 15).
  python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if j["exit"] == 2 and "message" in j["error"] else 1)' "$tmp/stdout" || { echo "stdout is not one JSON error object for: $*"; exit 1; }
  [ ! -e "$tmp/out" ] || { echo "--out created for: $*"; exit 1; }
  grep -q -- "$named" "$tmp/stderr" || { echo "message does not name $named: $(cat "$tmp/stderr")"; exit 1; }
}

good=(--kp 200 --kd 150 --beta 0.3 --alpha 339.44)
expect_bad --alpha "$arm" --kp 200 --kd 150 --beta 0.3 --alpha -1
expect_bad --alpha "$arm" --kp 200 --kd 150 --beta 0.3 --alpha nan
expect_bad --qd "$arm" "${good[@]}" --qd 1,2
expect_bad --beta "$arm" --kp 200 --kd 150 --alpha 339.44
expect_bad --kp "$arm" --kp 0 --kd 150 --beta 0.3 --alpha 339.44
expect_bad --stiffness "$arm" "${good[@]}" --stiffness 1,-2,3
expect_bad --tol "$arm" "${good[@]}" --qd 0,0,0 --tol 0
expect_bad --q0 "$arm" "${good[@]}" --q0 0,0,0
expect_bad --gamma "$arm" "${good[@]}" --gamma abc
expect_bad missing.yaml "$src/missing.yaml" "${good[@]}"

# A good run writes check.json under --out and one JSON object on stdout.
"$ejtune" check "$arm" "${good[@]}" --qd 0,0,0 --out "$tmp/ok" --json >"$tmp/stdout" 2>/dev/null || exit 1
/usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1])); json.load(open(sys.argv[2]))" \
  "$tmp/stdout" "$tmp/ok/check.json" || exit 1
echo "check_bad_input: ok"
