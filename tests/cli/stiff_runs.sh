#!/usr/bin/env bash
# Stiff arms answer in bounded time (issue 25 item 1): each case of the issue, a joint of 1e12
# Nm/rad, K_D = 1e9, a region at K = 1e9, links 1e-300 and 5e-324 m long, either gives a result
# that names the integrator it ran on, or exits 2 with the joint and the parameter that make it
# stiff and nothing written. `timeout 10` is the issue's bound (a guard against a hang, not a
# timing: the runs take 0.02-0.2 s, README "Stiff arms"). Expected values come from the arm:
# the motor's damped mode of K_D/B = 1e9 /s, the elastic mode √(K (1/J + 1/B)).
# Usage: stiff_runs.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/stiff_runs.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
SEED="$SRC/arms/seed-3r.yaml"
GAINS=(--kp 200 --kd 150 --beta 0.3 --gamma 2)
MOVE=(--q0 0,0,0 --qd 0.3,0.2,0.1)
if ldd "$EJTUNE" 2> /dev/null | grep libasan > /dev/null; then LIMIT=60; else LIMIT=10; fi  # not grep -q: SIGPIPE
export EXPECT_SECONDS=$LIMIT

# A seed arm file with one line changed.
arm_with() {  # arm_with NAME SED-EXPRESSION
  sed "$2" "$SEED" > "$WORK/$1.yaml"
  echo "$WORK/$1.yaml"
}

# --- K = 1e12 Nm/rad in the arm file: refused at load, at its line, as --stiffness refuses it.
K12="$(arm_with k12 's/stiffness: \[14210, 29800, 13500\]/stiffness: [14210, 29800, 1e12]/')"
expect_bad "arm file K = 1e12" "k12.yaml:10" "joints.stiffness[2]" "at most 1e9 Nm/rad" -- \
  simulate "$K12" "${GAINS[@]}" "${MOVE[@]}" --duration 1
expect_bad "alpha on K = 1e12" "joints.stiffness[2]" -- alpha "$K12"

# --- K_D = 1e9: the motor's mode is damped (rate K_D/B = 1e9 /s); rosenbrock4 steps over it.
timeout $LIMIT "$EJTUNE" simulate "$SEED" --kp 200 --kd 1e9 --beta 0.3 --gamma 2 "${MOVE[@]}" --duration 12 --json \
  > "$WORK/stdout" 2> "$WORK/stderr" || fail "simulate --kd 1e9: exit $?: $(head -3 "$WORK/stderr")"
expect_json "K_D = 1e9 runs on rosenbrock4" 'j["integrator"]' rosenbrock4
expect_json "its fastest mode is K_D/B" 'abs(j["stiff"]["spectral_radius"] / 1e9 - 1) < 1e-3' True
expect_json "the cause names the motor's damping" '"motor: a damped mode" in j["stiff"]["cause"] and "K_D" in j["stiff"]["cause"]' True
expect_json "an explicit run would take 12 s x 1e9 /s / 5.0" 'abs(j["stiff"]["explicit_steps"] / 2.4e9 - 1) < 1e-3' True
expect_json "a stiff run is a result" 'j["diverged"] or j["final"]["time"] == 12' True
# The user's explicit stepper is refused up front: it would need 2.4e9 steps (rkf78's stability
# interval on the negative real axis is 5.0).
expect_bad "--kd 1e9 --integrator rkf78" "rkf78 would need about 2.4e+09 steps" "joint 3's motor" "--max-steps" -- \
  simulate "$SEED" --kp 200 --kd 1e9 --beta 0.3 --gamma 2 "${MOVE[@]}" --duration 12 --integrator rkf78
for cmd in check region; do
  if [[ $cmd == check ]]; then args=(check "$SEED" --kp 200 --kd 1e9 --beta 0.3 --gamma 2 --qd 0.3,0.2,0.1 --json)
  else args=(region "$SEED" --kp 200 --kd 1e9 --beta 0.3 --gamma 2 "${MOVE[@]}" --x kp_scale:0.5:2 --y kd_scale:0.5:2
             --coarse 3 --resolution 5 --quiet --json); fi
  timeout $LIMIT "$EJTUNE" "${args[@]}" > "$WORK/stdout" 2> "$WORK/stderr" || fail "$cmd --kd 1e9: exit $?: $(head -3 "$WORK/stderr")"
done

# --- A region at K = 1e9: each 30-s run needs ≥ 8.8e5 explicit steps (an elastic mode at 1.1e4 Hz);
# its 4 × 81 points would take many minutes, and it is refused before α and the first run; so is
# a small one (25 points), and one whose controller samples at 1e5 Hz (3e6 steps a 30-s run).
expect_bad "region --stiffness=1e9" "the region's 324 points (its first 81" "elastic mode" "K_3 = 1e+09 Nm/rad" -- \
  region "$SEED" --stiffness=1e9,1e9,1e9 "${GAINS[@]}" "${MOVE[@]}" --period 3 --x kp_scale:0.5:2 --y kd_scale:0.5:2
expect_bad "small region at K = 1e9" "the region's 25 points" -- region "$SEED" --stiffness=1e9,1e9,1e9 "${GAINS[@]}" \
  "${MOVE[@]}" --period 3 --x kp_scale:0.5:2 --y kd_scale:0.5:2 --coarse 3 --resolution 5
expect_bad "region at 1e5 Hz" "1e+05-Hz controller" -- region "$SEED" "${GAINS[@]}" "${MOVE[@]}" --period 3 \
  --x kp_scale:0.5:2 --y kd_scale:0.5:2 --control-rate 1e5
# The same region with the budget raised past its estimate is accepted (here only the estimate is
# checked: --no-simulation runs none of it).
timeout $LIMIT "$EJTUNE" region "$SEED" --stiffness=1e9,1e9,1e9 "${GAINS[@]}" "${MOVE[@]}" --period 3 \
  --x kp_scale:0.5:2 --y kd_scale:0.5:2 --max-steps 1e9 --no-simulation --quiet --json > "$WORK/stdout" 2> "$WORK/stderr" ||
  fail "region --stiffness=1e9 --max-steps 1e9 --no-simulation: exit $?"

# --- A 0.1-mg last link at 1e9 Nm/rad: its elastic mode (≈ 5e7 rad/s) would need 5.8e7 steps for
# 1 s; an implicit stepper would follow the oscillation too: refused, naming joint and values.
LIGHT="$(arm_with light 's/stiffness: \[14210, 29800, 13500\]/stiffness: [14210, 29800, 1e9]/; s/mass: 5.0/mass: 1e-7/')"
expect_bad "1e-7 kg at 1e9 Nm/rad" "would need about" "joint 3's link: an elastic mode" "K_3 = 1e+09 Nm/rad" -- \
  simulate "$LIGHT" "${GAINS[@]}" "${MOVE[@]}" --duration 1

# --- Links 1e-300 and 5e-324 m long: M(q) singular, refused at load naming the link.
TINY3="$(arm_with tiny3 's/length: 1.0, mass: 5.0/length: 1e-300, mass: 5.0/')"
TINY2="$(arm_with tiny2 's/length: 1.0, mass: 7.5/length: 5e-324, mass: 7.5/')"
expect_bad "link 3 of 1e-300 m" "tiny3.yaml:8" "links[2]" "link 3 is degenerate" -- \
  simulate "$TINY3" "${GAINS[@]}" "${MOVE[@]}" --duration 1
expect_bad "link 2 of 5e-324 m" "tiny2.yaml:7" "links[1]" "link 2 is degenerate" -- alpha "$TINY2"
expect_bad "region on link 2 of 5e-324 m" "links[1]" -- \
  region "$TINY2" "${GAINS[@]}" "${MOVE[@]}" --x kp_scale:0.5:2 --y kd_scale:0.5:2

# --- The seed arm itself is not stiff: no word of it, its usual stepper.
timeout $LIMIT "$EJTUNE" simulate "$SEED" "${GAINS[@]}" "${MOVE[@]}" --json > "$WORK/stdout" 2> "$WORK/stderr" ||
  fail "seed: exit $?"
expect_json "the seed runs on rkf78" 'j["integrator"]' rkf78
expect_json "the seed is not stiff" '"stiff" in j' False
finish
