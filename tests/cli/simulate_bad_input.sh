#!/usr/bin/env bash
# `ejtune simulate` on bad input (SPEC §8, §9): exit 2, a message on stderr naming the file
# (or flag), the line and the field, under --json one JSON error object on stdout, nothing created under --out DIR.
# Usage: simulate_bad_input.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/simulate_bad_input.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
SEED="$SRC/arms/seed-3r.yaml"
GOOD=(--kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1)
failures=0

# expect_bad LABEL PATTERN... -- ARGS...: exit 2, every PATTERN (fixed string) on stderr.
expect_bad() {
  local label="$1"
  shift
  local patterns=()
  while [[ "$1" != "--" ]]; do patterns+=("$1"); shift; done
  shift
  local out="$WORK/out-$RANDOM"
  "$EJTUNE" simulate "$@" --out "$out" --json > "$WORK/stdout" 2> "$WORK/stderr"
  local rc=$?
  local why=""
  [[ $rc -eq 2 ]] || why+=" exit $rc (want 2);"
  # Under --json the only thing on stdout is the error object (issue 15).
  python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if j["exit"] == 2 and "message" in j["error"] else 1)' "$WORK/stdout" || why+=" stdout is not one JSON error object;"
  [[ -e "$out" ]] && why+=" --out DIR was created;"
  [[ -s "$WORK/stderr" ]] || why+=" no message on stderr;"
  local p
  for p in "${patterns[@]}"; do grep -qF -- "$p" "$WORK/stderr" || why+=" stderr lacks '$p';"; done
  if [[ -n "$why" ]]; then
    echo "FAIL $label:$why"
    sed 's/^/    stderr: /' "$WORK/stderr"
    failures=$((failures + 1))
  fi
}

# --- Arm files: one broken line each in a copy of a valid file; line numbers are 1-based.
base() {
  cat <<'EOF'
name: t
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 5.0}
joints:
  stiffness: [14210, 29800, 13500]
  rotor_inertia: [1, 1, 1]
EOF
}
bad_arm() {  # bad_arm NAME LINE TEXT: base() with LINE replaced by TEXT (or appended when LINE = 11)
  local file="$WORK/$1.yaml"
  base | awk -v n="$2" -v t="$3" 'NR == n { print t; next } { print } END { if (n > NR) print t }' > "$file"
  echo "$file"
}
check_arm() {  # check_arm NAME LINE FIELD TEXT
  local file
  file="$(bad_arm "$1" "$2" "$4")"
  expect_bad "arm $1" "$file:$2:" "'$3'" -- "$file" "${GOOD[@]}"
}
check_arm unknown-top 11 colour "colour: red"
check_arm unknown-link 6 "links[1].colour" "  - {length: 1.0, mass: 7.5, colour: red}"
check_arm unknown-joint 11 joints.gear "  gear: [1, 1, 1]"
check_arm short-stiffness 9 joints.stiffness "  stiffness: [14210, 29800]"
check_arm long-damping 11 joints.damping "  damping: [1, 1, 1, 1]"
check_arm zero-mass 7 "links[2].mass" "  - {length: 1.0, mass: 0}"
check_arm negative-length 5 "links[0].length" "  - {length: -1.0, mass: 10.0}"
check_arm zero-stiffness 9 "joints.stiffness[2]" "  stiffness: [14210, 29800, 0]"
check_arm zero-rotor-inertia 10 "joints.rotor_inertia[0]" "  rotor_inertia: [0, 1, 1]"
check_arm nan-mass 6 "links[1].mass" "  - {length: 1.0, mass: .nan}"
check_arm inf-stiffness 9 "joints.stiffness[1]" "  stiffness: [14210, .inf, 13500]"
check_arm nan-gravity 3 gravity "gravity: .nan"
check_arm word-mass 5 "links[0].mass" "  - {length: 1.0, mass: heavy}"
check_arm missing-mass 7 "links[2].mass" "  - {length: 1.0}"
check_arm duplicate 11 joints.stiffness "  stiffness: [1, 1, 1]"
check_arm bad-kind 2 kind "kind: robot"
printf 'kind: urdf\nurdf: no-such.urdf\njoints:\n  stiffness: [1]\n  rotor_inertia: [1]\n' > "$WORK/urdf.yaml"
expect_bad "missing URDF" "$WORK/urdf.yaml:2:" "'urdf'" "no-such.urdf" -- "$WORK/urdf.yaml" "${GOOD[@]}"

# Files with no line to point at, or that are not YAML.
printf 'links:\n  - {length: 1.0, mass: 1.0}\n' > "$WORK/no-joints.yaml"
expect_bad "arm without joints" "$WORK/no-joints.yaml" "'joints'" -- "$WORK/no-joints.yaml" "${GOOD[@]}"
printf 'links: [1, 2\njoints: {}\n' > "$WORK/not-yaml.yaml"
expect_bad "not YAML" "$WORK/not-yaml.yaml:" "YAML" -- "$WORK/not-yaml.yaml" "${GOOD[@]}"
printf -- '- 1\n- 2\n' > "$WORK/a-list.yaml"
expect_bad "not a mapping" "$WORK/a-list.yaml:1" -- "$WORK/a-list.yaml" "${GOOD[@]}"
expect_bad "missing arm file" "$WORK/nothere.yaml" -- "$WORK/nothere.yaml" "${GOOD[@]}"
expect_bad "directory as arm" "$WORK" -- "$WORK" "${GOOD[@]}"

# --- Flags: the message names the flag.
Q=(--q0=-pi/2,0,0)
G=(--kp 600,500,400 --kd 200)
expect_bad "qd wrong length" "--qd" -- "$SEED" "${G[@]}" --beta 0.47 "${Q[@]}" --qd=pi/4,0
expect_bad "qd=pi/" "--qd" "pi/" -- "$SEED" "${G[@]}" --beta 0.47 "${Q[@]}" --qd=pi/
expect_bad "qd empty entry" "--qd" -- "$SEED" "${G[@]}" --beta 0.47 "${Q[@]}" --qd=pi/4,,0
expect_bad "qd nan" "--qd" -- "$SEED" "${G[@]}" --beta 0.47 "${Q[@]}" --qd=nan,0,0
expect_bad "q0 wrong length" "--q0" -- "$SEED" "${G[@]}" --beta 0.47 --q0=0,0,0,0 --qd=0
expect_bad "beta -1" "--beta" -- "$SEED" "${G[@]}" --beta -1 "${Q[@]}" --qd=0,0,0
expect_bad "beta=-1" "--beta" -- "$SEED" "${G[@]}" --beta=-1 "${Q[@]}" --qd=0,0,0
expect_bad "beta 0" "--beta" -- "$SEED" "${G[@]}" --beta 0 "${Q[@]}" --qd=0,0,0
expect_bad "kp negative" "--kp" -- "$SEED" --kp=-600 --kd 200 --beta 0.5 "${Q[@]}" --qd=0,0,0
expect_bad "kd negative" "--kd" -- "$SEED" --kp 600 --kd=-1 --beta 0.5 "${Q[@]}" --qd=0,0,0
expect_bad "kp wrong length" "--kp" -- "$SEED" --kp 600,500 --kd 200 --beta 0.5 "${Q[@]}" --qd=0,0,0
expect_bad "trigger bogus" "--trigger" "bogus" -- "$SEED" "${GOOD[@]}" --trigger bogus
expect_bad "period 0" "--period" -- "$SEED" "${GOOD[@]}" --period 0
expect_bad "threshold -1" "--threshold" -- "$SEED" "${GOOD[@]}" --threshold=-1
expect_bad "min-dwell -1" "--min-dwell" -- "$SEED" "${GOOD[@]}" --min-dwell=-1
expect_bad "ramp -1" "--ramp" -- "$SEED" "${GOOD[@]}" --ramp=-1
expect_bad "duration 0" "--duration" -- "$SEED" "${G[@]}" --beta 0.47 "${Q[@]}" --qd=0,0,0 --duration 0
expect_bad "tol 0" "--tol" -- "$SEED" "${GOOD[@]}" --tol 0
expect_bad "rtol -1" "--rtol" -- "$SEED" "${GOOD[@]}" --rtol=-1
expect_bad "atol 0" "--atol" -- "$SEED" "${GOOD[@]}" --atol 0
expect_bad "ki -1" "--ki" -- "$SEED" "${GOOD[@]}" --controller pid --ki=-1
expect_bad "torque-limit 0" "--torque-limit" -- "$SEED" "${GOOD[@]}" --torque-limit 0
expect_bad "controller bogus" "--controller" -- "$SEED" "${GOOD[@]}" --controller bogus
expect_bad "model bogus" "--model" -- "$SEED" "${GOOD[@]}" --model bogus
expect_bad "stiffness wrong length" "--stiffness" -- "$SEED" "${GOOD[@]}" --stiffness 1,2
expect_bad "stiffness zero" "--stiffness" -- "$SEED" "${GOOD[@]}" --stiffness 1,0,1
expect_bad "gains file missing" "$WORK/none.yaml" -- "$SEED" "${GOOD[@]}" --gains "$WORK/none.yaml"
expect_bad "unknown flag" "--bogus" -- "$SEED" "${GOOD[@]}" --bogus
expect_bad "missing --qd" "--qd" -- "$SEED" "${G[@]}" --beta 0.47 "${Q[@]}"
expect_bad "missing --beta" "--beta" -- "$SEED" "${G[@]}" "${Q[@]}" --qd=0,0,0

if [[ $failures -gt 0 ]]; then
  echo "$failures bad-input checks failed"
  exit 1
fi
echo "all bad-input checks passed"
