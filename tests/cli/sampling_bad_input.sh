#!/usr/bin/env bash
# Bad digital-controller input (SPEC §2, §8, §9 `controller:`; issue 22): exit 2 with a message that
# names the file, line and field (or the flag), and nothing written to --out.
# Usage: sampling_bad_input.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/sampling_bad_input.XXXXXX")"
trap 'rm -rf "$work"' EXIT
run=(--kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1)

arm_with() {  # the seed arm with a controller: block appended
  { cat "$src/arms/seed-3r.yaml"; printf 'controller:\n%s\n' "$1"; } > "$work/arm.yaml"
}
expect2() {  # expect2 PATTERN COMMAND...
  local pattern="$1"; shift
  set +e; "$@" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: exit $rc (expected 2): $*"; cat "$work/err.txt"; exit 1; }
  grep -q -- "$pattern" "$work/err.txt" || { echo "FAIL: message lacks '$pattern': $*"; cat "$work/err.txt"; exit 1; }
  [ ! -e "$work/o" ] || { echo "FAIL: --out written on bad input: $*"; exit 1; }
}
line=$(( $(wc -l < "$src/arms/seed-3r.yaml") + 2 ))
arm_with "  rat: 1000";                 expect2 "arm.yaml:$line.*controller.rat" "$ejtune" simulate "$work/arm.yaml" "${run[@]}" --out "$work/o"
arm_with "  delay: 1";                  expect2 "controller.rate" "$ejtune" simulate "$work/arm.yaml" "${run[@]}" --out "$work/o"
arm_with "  rate: -5";                  expect2 "arm.yaml:$line.*controller.rate" "$ejtune" check "$work/arm.yaml" --kp 200 --kd 150 --beta 0.3 --alpha 100
arm_with "  rate: 1000
  delay: 1.5";                          expect2 "controller.delay" "$ejtune" simulate "$work/arm.yaml" "${run[@]}"
arm_with "  rate: 1000
  quantization: .nan";                  expect2 "controller.quantization" "$ejtune" simulate "$work/arm.yaml" "${run[@]}"
arm_with "  rate: 2.0e6";               expect2 "controller.rate" "$ejtune" simulate "$work/arm.yaml" "${run[@]}"
arm_with "  rate: 1000
  position_noise: -1";                  expect2 "controller.position_noise" "$ejtune" simulate "$work/arm.yaml" "${run[@]}"
seed="$src/arms/seed-3r.yaml"
expect2 "--control-rate" "$ejtune" simulate "$seed" "${run[@]}" --delay 2 --out "$work/o"
expect2 "--continuous"   "$ejtune" simulate "$seed" "${run[@]}" --continuous --control-rate 1000
expect2 "--delay"        "$ejtune" verify "$seed" --kp 200 --kd 150 --beta 0.3 --random 2 --control-rate 1000 --delay 2.5
expect2 "--control-rate" "$ejtune" tune "$seed" --control-rate -3 --out "$work/o"
expect2 "--delay"        "$ejtune" check "$seed" --kp 200 --kd 150 --beta 0.3 --alpha 100 --control-rate 1000 --delay 21
expect2 "--noise-seed"   "$ejtune" simulate "$seed" "${run[@]}" --control-rate 1000 --noise-seed x
expect2 "--control-rate" "$ejtune" region "$seed" --x kp_scale:0.5:2 --y kd_scale:0.5:2 --kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --control-rate 5e6 --out "$work/o"
expect2 "a delay axis" "$ejtune" region "$seed" --x control_rate:100:1000 --y delay:0:3 --kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --out "$work/o"
expect2 "control_rate" "$ejtune" region "$seed" --x control_rate:0:1000 --y beta:0.1:0.3 --kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2
# Rates in [1, 1e5] Hz (controller/sampling.hpp): 1 MHz took 36 s for 12 s, 1e-9 Hz held one torque.
expect2 "--control-rate.*\\[1, 1e5\\] Hz" "$ejtune" simulate "$seed" "${run[@]}" --control-rate 1e6
expect2 "--control-rate.*\\[1, 1e5\\] Hz" "$ejtune" verify "$seed" --kp 200 --kd 150 --beta 0.3 --random 2 --control-rate 1e-9
expect2 "control_rate must be in \\[1, 1e5\\]" "$ejtune" region "$seed" --x control_rate:0.5:1000 --y beta:0.1:0.3 --kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2
printf 'kp: 200\nkd: 150\nbeta: 0.3\ncontroller: {rate: 1000, delay: -1}\n' > "$work/gains.yaml"
expect2 "gains.yaml:4.*controller.delay" "$ejtune" simulate "$seed" --gains "$work/gains.yaml" --q0=0,0,0 --qd=0.1,0,0 --duration 1
# A good block runs sampled, and the JSON says so.
arm_with "  rate: 500
  delay: 1"
"$ejtune" simulate "$work/arm.yaml" "${run[@]}" --json | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin)
assert j["sampling"]["rate"] == 500 and j["sampling"]["delay"] == 1, j.get("sampling")'
"$ejtune" simulate "$work/arm.yaml" "${run[@]}" --continuous --json | /usr/bin/python3 -c '
import json, sys
assert "sampling" not in json.load(sys.stdin)'
# Gains tuned for one controller, run on another: simulate says so (and still runs).
printf 'kp: 200\nkd: 150\nbeta: 0.3\ncontroller: continuous\n' > "$work/gains.yaml"
"$ejtune" simulate "$work/arm.yaml" --gains "$work/gains.yaml" --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1 \
  > /dev/null 2> "$work/err.txt"
grep -q "warning: .*gains.yaml was tuned for continuous time, this run is 500 Hz" "$work/err.txt" \
  || { echo "FAIL: no warning for gains tuned in continuous time"; cat "$work/err.txt"; exit 1; }
echo "sampling_bad_input: ok"
