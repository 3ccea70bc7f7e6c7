#!/usr/bin/env bash
# Actuator limits on the command line (SPEC §2, §8, §9): the iiwa's URDF limits are the default,
# flags override them, --no-limits drops them; every run reports its peaks beside them; the motor
# saturates at the torque limit; the speed-limited ramp stretches the first iteration; bad
# values exit 2 naming the flag or file, line and field, and write nothing.
# Usage: limits.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/limits.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
IIWA="$SRC/arms/iiwa7.yaml"
SEED="$SRC/arms/seed-3r.yaml"
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

# The textbook loop on the iiwa (K_P' = K, K_D = 2√(K B)), a step of 1 rad on joints 2 and 4:
# the step demands far more than the 176-Nm and 110-Nm motors give.
KP=15000,15000,10000,10000,7500,5000,5000
KD=346.4,346.4,244.9,244.9,173.2,100,100
MOVE=(--q0=0,0.2,0,-1.2,0,0.5,0 --qd=0,1.2,0,-0.2,0,0.5,0 --period 1.5 --duration 4)
"$EJTUNE" simulate "$IIWA" --kp "$KP" --kd "$KD" --beta 1 "${MOVE[@]}" --json > "$WORK/limited.json" \
  || fail "simulate with the URDF's limits"
"$EJTUNE" simulate "$IIWA" --kp "$KP" --kd "$KD" --beta 1 "${MOVE[@]}" --no-limits --json > "$WORK/free.json" \
  || fail "simulate --no-limits"
"$EJTUNE" simulate "$IIWA" --kp "$KP" --kd "$KD" --beta 1 "${MOVE[@]}" --torque-limit 500 --speed-limit 2 \
  --spring-torque-limit 300 --json > "$WORK/flags.json" || fail "simulate with limit flags"
/usr/bin/python3 - "$WORK" <<'EOF' || failures=$((failures + 1))
import json, math, sys
w = sys.argv[1]
lim, free, flags = (json.load(open(f"{w}/{n}.json")) for n in ("limited", "free", "flags"))
# The URDF's <limit effort velocity>: KUKA's published 176..40 Nm, 98..180 deg/s.
want_torque = [176, 176, 110, 110, 110, 40, 40]
want_speed = [math.radians(d) for d in (98, 98, 100, 130, 140, 180, 180)]
assert lim["limits"]["torque"] == want_torque, lim["limits"]
assert all(abs(a - b) < 1e-6 for a, b in zip(lim["limits"]["speed"], want_speed)), lim["limits"]
assert lim["limits"]["spring_torque"] is None
assert free["limits"] == {"torque": None, "speed": None, "spring_torque": None}, free["limits"]
assert flags["limits"]["torque"] == [500] * 7 and flags["limits"]["speed"] == [2] * 7
assert flags["limits"]["spring_torque"] == [300] * 7
for key in ("peak_torque", "peak_demanded_torque", "peak_speed", "peak_spring_torque", "saturated_time"):
    for run in (lim, free, flags):
        assert len(run[key]) == 7 and all(math.isfinite(v) for v in run[key]), (key, run[key])
# Without a limit the motor gives what is demanded; with one, never more than the limit, and it
# is saturated exactly on the joints whose demand went above it.
assert all(abs(a - d) <= 1e-9 * max(1.0, d) for a, d in zip(free["peak_torque"], free["peak_demanded_torque"]))
assert max(free["peak_demanded_torque"][1], free["peak_demanded_torque"][3]) > 176, free["peak_demanded_torque"]
for a, d, s, L in zip(lim["peak_torque"], lim["peak_demanded_torque"], lim["saturated_time"], want_torque):
    assert a <= L * (1 + 1e-12), (a, L)
    assert (d > L) == (s > 0), (d, L, s)
assert not lim["within_limits"] and lim["limit_exceeded"]["limit"].startswith("torque limit of joint")
assert lim["torque_limited"]
# The spring carries what the motor gives: saturating the motors lowers the spring's peak.
assert lim["peak_spring_torque"][1] < free["peak_spring_torque"][1]
EOF

# The text report lists the peaks per joint beside the limits; --out's summary.json has them too.
"$EJTUNE" simulate "$IIWA" --kp "$KP" --kd "$KD" --beta 1 "${MOVE[@]}" --out "$WORK/out" > "$WORK/text" 2> /dev/null \
  || fail "simulate --out"
grep -q "joint 2: .*(limit 176)" "$WORK/text" || fail "text report lacks joint 2's peaks beside its limit"
grep -q "torque limit of joint .* exceeded at t = " "$WORK/text" || fail "text report does not say which limit broke"
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert 'peak_speed' in j and 'saturated_time' in j" \
  "$WORK/out/summary.json" || fail "summary.json lacks the peaks"

# Speed-limited ramp on the seed arm: a 2.36-rad move of joint 1 at ≤ 1 rad/s takes
# S_1 = 1.5·Δθ/V; the first update comes T + (S_1 − S) into the run, and the motor's reference
# never moves faster than V, so neither does the stiff loop's link by much.
"$EJTUNE" simulate "$SEED" --kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --period 3 \
  --ramp 0.5 --ramp-speed 1 --duration 12 --json > "$WORK/ramp.json" || fail "simulate --ramp-speed"
/usr/bin/python3 - "$WORK/ramp.json" <<'EOF' || failures=$((failures + 1))
import json, math, sys
import numpy as np
r = json.load(open(sys.argv[1]))
# g(q0) of the planar arm at q0 = (−π/2, 0, 0): straight down, every moment arm zero.
q0 = np.array([-math.pi / 2, 0, 0]); qd = np.array([math.pi / 4, 0, math.pi / 2])
theta0 = q0  # + K⁻¹ g(q0) = q0: no gravity torque hanging straight down
S1 = 1.5 * np.max(np.abs(qd - theta0)) / 1.0
first = r["updates"][0]["time"]
assert abs(first - (3.0 + S1 - 0.5)) < 1e-9, (first, S1)
assert abs(r["updates"][1]["time"] - first - 3.0) < 1e-9, r["updates"][1]["time"]
assert max(r["peak_speed"]) < 1.1, r["peak_speed"]
EOF

# Bad values: exit 2, the flag named, --out not created.
expect_bad() {
  local label="$1" pattern="$2"
  shift 2
  "$EJTUNE" simulate "$@" --out "$WORK/bad-out" > /dev/null 2> "$WORK/stderr"
  local rc=$?
  [[ $rc -eq 2 ]] || fail "$label: exit $rc (want 2)"
  grep -qF -- "$pattern" "$WORK/stderr" || { fail "$label: stderr lacks '$pattern'"; sed 's/^/    /' "$WORK/stderr"; }
  [[ -e "$WORK/bad-out" ]] && { fail "$label: --out created"; rm -rf "$WORK/bad-out"; }
}
SEEDRUN=("$SEED" --kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1)
expect_bad "zero torque limit" "--torque-limit" "${SEEDRUN[@]}" --torque-limit 0
expect_bad "negative speed limit" "--speed-limit" "${SEEDRUN[@]}" --speed-limit=-1,1,1
expect_bad "spring torque limit count" "--spring-torque-limit" "${SEEDRUN[@]}" --spring-torque-limit 1,2
expect_bad "speed limit not a number" "--speed-limit" "${SEEDRUN[@]}" --speed-limit fast
expect_bad "zero ramp speed" "--ramp-speed" "${SEEDRUN[@]}" --ramp-speed 1,0,1
cat > "$WORK/gains.yaml" <<'EOF'
kp: [600, 500, 400]
kd: 200
beta: 0.47
ramp_speed: [1, -2, 1]
EOF
expect_bad "negative ramp speed in a gains file" "gains.yaml:4: field 'ramp_speed[1]'" "$SEED" --gains "$WORK/gains.yaml" \
  --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1
cat > "$WORK/bad-arm.yaml" <<'EOF'
links:
  - {length: 1.0, mass: 10.0}
joints:
  stiffness: [1000]
  rotor_inertia: [1]
  speed_limit: [-1]
EOF
expect_bad "negative speed limit in an arm file" "bad-arm.yaml:6: field 'joints.speed_limit[0]'" "$WORK/bad-arm.yaml" \
  --kp 100 --kd 10 --beta 0.5 --q0 0 --qd 0.1 --duration 1

if [[ $failures -gt 0 ]]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "limits: all checks passed"
