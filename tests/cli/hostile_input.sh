#!/usr/bin/env bash
# Hostile input (issue 15): every user mistake exits 2 (never 1, never a crash), names the file or
# flag, the line and the field where there is one, prints one JSON error object on stdout under
# --json, and writes nothing into --out. Each command runs under `timeout 60`: a hang fails.
# Usage: hostile_input.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/hostile_input.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
SEED="$SRC/arms/seed-3r.yaml"
GAINS=(--kp 600,500,400 --kd 200 --beta 0.47)
RUN=(--q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 1)

# --- Files that are not files: the arm, --gains, --scenarios, the URDF.
mkdir "$WORK/dir.yaml"
ln -s "$WORK/loop-b" "$WORK/loop-a"
ln -s "$WORK/loop-a" "$WORK/loop-b"
truncate -s 20M "$WORK/huge.yaml"  # sparse: 20 MiB of zeros, over the 16-MiB cap
expect_bad "arm is a directory" "dir.yaml" "is a directory" -- simulate "$WORK/dir.yaml" "${GAINS[@]}" "${RUN[@]}"
expect_bad "arm is /dev/zero" "/dev/zero" "is a device" -- simulate /dev/zero "${GAINS[@]}" "${RUN[@]}"
expect_bad "arm is a symlink loop" "loop-a" "symbolic links" -- alpha "$WORK/loop-a"
expect_bad "arm too large" "huge.yaml" "more than the limit" -- check "$WORK/huge.yaml" "${GAINS[@]}"
expect_bad "--gains is a directory" "dir.yaml" "field '--gains'" "is a directory" -- \
  simulate "$SEED" --gains "$WORK/dir.yaml" "${RUN[@]}"
expect_bad "--gains is /dev/zero" "field '--gains'" "is a device" -- simulate "$SEED" --gains /dev/zero "${RUN[@]}"
expect_bad "--scenarios is a directory" "field '--scenarios'" "is a directory" -- \
  verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/dir.yaml"
expect_bad "--scenarios is a symlink loop" "field '--scenarios'" "symbolic links" -- \
  verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/loop-a"

# --- Wrong YAML types in gains and scenario files: the file, the line and the field.
printf 'kp: [600, 500, 400]\nkd: 200\nbeta: 0.47\nperiod: 0\n' > "$WORK/period0.yaml"
expect_bad "gains period: 0 blames the file" "period0.yaml:4: field 'period'" "one servo cycle" -- \
  simulate "$SEED" --gains "$WORK/period0.yaml" "${RUN[@]}"
grep -qF -- "--period" "$WORK/stderr" && fail "gains period: 0 is blamed on --period: $(cat "$WORK/stderr")"
printf 'kp: {a: 1}\nkd: 200\nbeta: 0.47\n' > "$WORK/kp-map.yaml"
expect_bad "gains kp is a mapping" "kp-map.yaml:1: field 'kp'" -- simulate "$SEED" --gains "$WORK/kp-map.yaml" "${RUN[@]}"
printf 'kp: 600\n[kd]: 200\nbeta: 0.47\n' > "$WORK/key-list.yaml"
expect_bad "gains key is a list" "key-list.yaml:2" "plain names" -- simulate "$SEED" --gains "$WORK/key-list.yaml" "${RUN[@]}"
printf 'kp: 600\nkd: 200\nbeta: 0.47\ntrigger: [timer]\n' > "$WORK/trigger-list.yaml"
expect_bad "gains trigger is a list" "trigger-list.yaml:4: field 'trigger'" -- \
  simulate "$SEED" --gains "$WORK/trigger-list.yaml" "${RUN[@]}"
printf 'kp: 600\nkd: 200\nbeta: [0.47\n' > "$WORK/broken.yaml"
expect_bad "gains not YAML: the line, said to be the parser's best" "broken.yaml:" "as close as the parser gets" -- \
  simulate "$SEED" --gains "$WORK/broken.yaml" "${RUN[@]}"
printf -- '- {q0: {a: 1}, qd: [0, 0, 0]}\n' > "$WORK/q0-map.yaml"
expect_bad "scenario q0 is a mapping" "q0-map.yaml:1: field '[0].q0'" -- \
  verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/q0-map.yaml"
printf -- '- [1, 2]\n' > "$WORK/entry-list.yaml"
expect_bad "scenario entry is a list" "entry-list.yaml:1" "each scenario is a map" -- \
  verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/entry-list.yaml"
printf -- '- {[q0]: [0, 0, 0], qd: [0, 0, 0]}\n' > "$WORK/scenario-key.yaml"
expect_bad "scenario key is a list" "scenario-key.yaml:1" "keys must be q0 or qd" -- \
  verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/scenario-key.yaml"
# A repeated key (yaml-cpp would keep one value, silently), a second document, metadata keys that
# are checked though unused: the file, the line of the offending key or document, the field.
printf 'kp: 600\nkd: 200\nbeta: 0.47\nkp: 900\n' > "$WORK/gains-twice.yaml"
expect_bad "gains kp given twice" "gains-twice.yaml:4: field 'kp'" "duplicate key" -- \
  simulate "$SEED" --gains "$WORK/gains-twice.yaml" "${RUN[@]}"
printf 'kp: 600\nkd: 200\nbeta: 0.47\n---\nkp: 900\n' > "$WORK/gains-two-docs.yaml"
expect_bad "gains file with a second document" "gains-two-docs.yaml:4" "second YAML document" -- \
  simulate "$SEED" --gains "$WORK/gains-two-docs.yaml" "${RUN[@]}"
printf 'kp: 600\nkd: 200\nbeta: 0.47\nmode: strickt\n' > "$WORK/gains-mode.yaml"
expect_bad "gains mode misspelt" "gains-mode.yaml:4: field 'mode'" "strict or relaxed" -- \
  simulate "$SEED" --gains "$WORK/gains-mode.yaml" "${RUN[@]}"
printf 'kp: 600\nkd: 200\nbeta: 0.47\narm: seed\nstiffness: [2100, 4500]\n' > "$WORK/gains-stiffness.yaml"
expect_bad "gains stiffness of 2 for 3 joints" "gains-stiffness.yaml:5: field 'stiffness'" "list of 3" -- \
  simulate "$SEED" --gains "$WORK/gains-stiffness.yaml" "${RUN[@]}"
printf 'kp: 600\nkd: 200\nbeta: 0.47\narm: [seed]\n' > "$WORK/gains-arm.yaml"
expect_bad "gains arm is a list" "gains-arm.yaml:4: field 'arm'" -- simulate "$SEED" --gains "$WORK/gains-arm.yaml" "${RUN[@]}"
printf -- '- {q0: [0, 0, 0], qd: [0.1, 0, 0], qd: [0.2, 0, 0]}\n' > "$WORK/scenario-twice.yaml"
expect_bad "scenario qd given twice" "scenario-twice.yaml:1: field '[0].qd'" "duplicate key" -- \
  verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/scenario-twice.yaml"
{ cat "$SEED"; printf -- '---\nname: other\n'; } > "$WORK/arm-two-docs.yaml"
expect_bad "arm file with a second document" "arm-two-docs.yaml:" "second YAML document" -- alpha "$WORK/arm-two-docs.yaml"
printf 'name: a\njoints:\n  stiffness: [100]\n  rotor_inertia: [1]\nlinks:\n  - {length: 1, mass: 1, mass: 2}\n' \
  > "$WORK/arm-mass-twice.yaml"
expect_bad "arm link mass given twice" "arm-mass-twice.yaml:6: field 'links[0].mass'" "duplicate key" -- alpha "$WORK/arm-mass-twice.yaml"

# --- URDF: a device, deep nesting (a recursive XML reader's stack), 200 000 links.
urdf_arm() {  # urdf_arm NAME URDF: an arm file for URDF, in WORK
  printf 'kind: urdf\nurdf: %s\njoints:\n  stiffness: [100]\n  rotor_inertia: [1]\n' "$2" > "$WORK/$1"
}
urdf_arm dev-zero.yaml /dev/zero
expect_bad "URDF is /dev/zero" "dev-zero.yaml:2: field 'urdf'" "a directory or a device" -- alpha "$WORK/dev-zero.yaml"
python3 -c '
import sys
d = 50000
sys.stdout.write("<robot name=\"r\">" + "<a>" * d + "</a>" * d + "</robot>\n")' > "$WORK/deep.urdf"
urdf_arm deep.yaml deep.urdf
expect_bad "URDF nested 50 000 deep" "deep.urdf" "nested deeper than 64" -- alpha "$WORK/deep.yaml"
python3 -c '
import sys
n = 200000
out = ["<robot name=\"r\">", "<link name=\"l0\"/>"]
for i in range(1, n):
    out.append("<link name=\"l%d\"/><joint name=\"j%d\" type=\"revolute\"><parent link=\"l%d\"/><child link=\"l%d\"/></joint>" % (i, i, i - 1, i))
out.append("</robot>")
sys.stdout.write("\n".join(out) + "\n")' > "$WORK/long.urdf"
urdf_arm long.yaml long.urdf
expect_bad "URDF with 200 000 links" "long.urdf" "more than the limit" -- alpha "$WORK/long.yaml"
python3 -c '
import sys
sys.stdout.write("<robot name=\"r\">\n" + "<a/>\n" * 150000 + "</robot>\n")' > "$WORK/many.urdf"
urdf_arm many.yaml many.urdf
expect_bad "URDF with 150 000 elements" "many.urdf" "line 100001: more than 100000 XML elements" -- alpha "$WORK/many.yaml"

# --- Flags: recursion, resolution, a flag taken as a value, absurd values.
minus="$(printf -- '-%.0s' $(seq 60000))1"
expect_bad "--kp with 60 000 minus signs" "--kp" "nested deeper than 100" -- simulate "$SEED" --kp="$minus" --kd 200 \
  --beta 0.47 "${RUN[@]}"
parens="$(printf '(%.0s' $(seq 120000))"
expect_bad "--qd with 120 000 parentheses" "--qd" "nested deeper than 100" -- simulate "$SEED" "${GAINS[@]}" \
  --q0=-pi/2,0,0 --qd="$parens" --duration 1
[[ $(wc -c < "$WORK/stderr") -lt 2000 ]] || fail "the message quotes the whole 120 000-character value"
expect_bad "--period 1e-12" "--period" "at least 0.001 s" -- simulate "$SEED" "${GAINS[@]}" "${RUN[@]}" --period 1e-12
expect_bad "--trigger either --period 1e-9" "--period" -- simulate "$SEED" "${GAINS[@]}" "${RUN[@]}" --trigger either \
  --period 1e-9
expect_bad "--out swallowing --json" "is a flag" -- simulate "$SEED" "${GAINS[@]}" "${RUN[@]}" --out --json
expect_bad "--kp swallowing --kd" "is a flag" -- check "$SEED" --kp --kd 200 --beta 0.47
# An empty value (an unset shell variable) is not "not given": the default would be run silently.
expect_bad "--period ''" "--period" "an empty value" -- simulate "$SEED" "${GAINS[@]}" "${RUN[@]}" --period ""
expect_bad "--kp ''" "--kp" "an empty value" -- check "$SEED" --kp "" --kd 200 --beta 0.47
expect_bad "--samples ''" "--samples" "an empty value" -- alpha "$SEED" --samples ""
expect_bad "--stiffness 1e308" "--stiffness" "at most 1e9" -- tune "$SEED" --stiffness 1e308
expect_bad "tune --random 100000" "--random" "at most 100" -- tune "$SEED" --random 100000
expect_bad "tune --holdout 100000" "--holdout" "at most 1000" -- tune "$SEED" --holdout 100000
expect_bad "verify --random 100000" "--random" "at most 1000" -- verify "$SEED" "${GAINS[@]}" --random 100000
expect_bad "alpha --samples 1e9" "--samples" "at most 1e+08" -- alpha "$SEED" --samples 1e9 --max-seconds 1e9
expect_bad "check --samples 1e9" "--samples" "at most 1e+08" -- check "$SEED" "${GAINS[@]}" --qd=pi/4,0,pi/2 --samples 1e9
expect_bad "usage error: unknown flag" "--no-such-flag" -- simulate "$SEED" "${GAINS[@]}" "${RUN[@]}" --no-such-flag

# --- Bounded parsing (issue 25), each within 10 s: a self-referencing alias hung simulate and
# alpha; aliases repeating aliases would expand to 10^10 nodes; a URDF element with 90 000
# attributes took ~50 s (TinyXML looks each new attribute up among the others).
{ cat "$SEED"; printf 'a: &a [*a]\n'; } > "$WORK/self-alias.yaml"
line="$(wc -l < "$WORK/self-alias.yaml")"
EXPECT_SECONDS=10 expect_bad "arm with a self-referencing alias, simulate" "self-alias.yaml:$line: field 'a[0]'" \
  "self-reference" -- simulate "$WORK/self-alias.yaml" "${GAINS[@]}" "${RUN[@]}"
EXPECT_SECONDS=10 expect_bad "arm with a self-referencing alias, alpha" "self-alias.yaml:$line: field 'a[0]'" \
  "self-reference" -- alpha "$WORK/self-alias.yaml"
printf 'kp: &k [600, *k, 400]\nkd: 200\nbeta: 0.47\n' > "$WORK/gains-alias.yaml"
EXPECT_SECONDS=10 expect_bad "gains file with a self-referencing alias" "gains-alias.yaml:1: field 'kp[1]'" \
  "the alias *k" -- simulate "$SEED" --gains "$WORK/gains-alias.yaml" "${RUN[@]}"
printf -- '- &s {q0: [0, 0, 0], qd: *s}\n' > "$WORK/scenario-alias.yaml"
EXPECT_SECONDS=10 expect_bad "scenario file with a self-referencing alias" "scenario-alias.yaml:1: field '[0].qd'" \
  "self-reference" -- verify "$SEED" "${GAINS[@]}" --scenarios "$WORK/scenario-alias.yaml"
printf 'q0: &w [[0, 1], *w, [0, 1]]\nqd: [[0, 1], [0, 1], [0, 1]]\n' > "$WORK/workspace-alias.yaml"
EXPECT_SECONDS=10 expect_bad "workspace file with a self-referencing alias" "workspace-alias.yaml:1: field 'q0[1]'" \
  "self-reference" -- verify "$SEED" "${GAINS[@]}" --workspace "$WORK/workspace-alias.yaml"
python3 - "$SEED" > "$WORK/alias-bomb.yaml" <<'PY'
import sys
sys.stdout.write(open(sys.argv[1]).read())
print("l0: &l0 [" + ", ".join(["lol"] * 10) + "]")
for k in range(1, 10):
    print("l%d: &l%d [%s]" % (k, k, ", ".join(["*l%d" % (k - 1)] * 10)))
PY
line="$(grep -n '^l6:' "$WORK/alias-bomb.yaml" | cut -d: -f1)"
EXPECT_SECONDS=10 expect_bad "arm with an alias bomb" "alias-bomb.yaml:$line: field 'l6[0]'" "the alias *l5 expands" -- \
  alpha "$WORK/alias-bomb.yaml"
python3 -c '
import sys
attributes, size = [], 0
while size < 1000000:
    attributes.append(" a%d=\"0\"" % len(attributes))
    size += len(attributes[-1])
sys.stdout.write("<robot name=\"r\"%s>\n<link name=\"l0\"/>\n</robot>\n" % "".join(attributes))' > "$WORK/wide.urdf"
urdf_arm wide.yaml wide.urdf
EXPECT_SECONDS=10 expect_bad "URDF of 1 MB with 90 000 attributes on one element" "wide.urdf" "line 1: an element with" \
  "more than 256" -- alpha "$WORK/wide.yaml"

# --- No --out directory on an exit 2 found while the run goes (issue 25): α too small for the
# stiffness is known once the run has the arm's K.
expect_bad "check --alpha 1e-320" "--alpha" -- check "$SEED" "${GAINS[@]}" --alpha 1e-320
expect_bad "tune --alpha 1e-320" "--alpha" -- tune "$SEED" --alpha 1e-320 --random 1 --holdout 1 --evaluations 6

# --- The JSON error object names file, line and field separately.
expect_bad "gains period: 0, JSON fields" "period0.yaml" -- simulate "$SEED" --gains "$WORK/period0.yaml" "${RUN[@]}"
expect_json "JSON error file" 'j["error"]["file"].endswith("period0.yaml")' True
expect_json "JSON error line" 'j["error"]["line"]' 4
expect_json "JSON error field" 'j["error"]["field"]' period
expect_bad "flag error, JSON fields" "--kp" -- simulate "$SEED" --kp 0 --kd 200 --beta 0.47 "${RUN[@]}"
expect_json "JSON error flag" 'j["error"]["flag"]' --kp
expect_json "JSON error file of a flag" 'j["error"]["file"]' None

# --- Text that is valid but hostile: invalid UTF-8 and markup in the arm name.
{
  printf 'name: "bad\\xff utf8 <script>alert(1)</script>"\n'
  sed -n '/^kind:/,$p' "$SEED"
} > "$WORK/hostile-name.yaml"
timeout 60 "$EJTUNE" check "$WORK/hostile-name.yaml" "${GAINS[@]}" --alpha 339.44 --no-global --json \
  > "$WORK/stdout" 2> "$WORK/stderr"
rc=$?
[[ $rc -eq 0 ]] || fail "check with an invalid-UTF-8 name: exit $rc: $(head -3 "$WORK/stderr")"
expect_json "check with an invalid-UTF-8 name prints JSON" 'type(j).__name__' dict

finish
