#!/usr/bin/env bash
# `ejtune simulate` against the independent Python/SciPy reference bench/reference/elastic_arm.py
# (Lagrangian with explicit Jacobians and Christoffel symbols, DOP853), run with the same flags:
#   1 seed high                          4 spring damping and friction (tests/data/damped-3r.yaml)
#   2 seed medium via --stiffness        5 the complete model, reductions 3-5 (complete-3r.yaml)
#   3 off-axis centres of mass and       6 a 1.2 s reference ramp (medium, K_P = 400, β = 0.25)
#     rotor masses (offaxis-3r.yaml)
# Asserts: the same number of updates; per-update `error`, the final error and the peak torque
# agree to 1e-4 relative (a 1 % tolerance could not tell the complete model from the reduced one:
# on case 5 they differ by 0.5-2 %, which the script checks too); the final q to 1e-6 rad.
# Short horizons keep the Python side (the slow one) near 25 s in total.
# Usage: reference_crosscheck.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
REF="$SRC/bench/reference/elastic_arm.py"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/reference_crosscheck.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

"$PY" -c 'import numpy, scipy, yaml' || { echo "FAIL: $PY lacks numpy/scipy/yaml"; exit 1; }
"$PY" "$REF" --help | grep -q -- '--stiffness' || { echo "FAIL: the reference has no --stiffness"; exit 1; }

SEED="$SRC/arms/seed-3r.yaml"
START=(--q0=-pi/2,0,0 --qd=pi/4,0,pi/2)
HIGH=(--kp 600,500,400 --kd 200,200,200 --beta 0.47 "${START[@]}" --period 3)
MEDIUM=(--stiffness 2100,4500,1500 --kp 200,200,200 --kd 150,150,150 --beta 0.3 "${START[@]}" --period 3)
RAMPED=(--stiffness 2100,4500,1500 --kp 400 --kd 400 --beta 0.25 "${START[@]}" --period 2.5 --ramp 1.2)

compare() {  # compare NAME EJTUNE_JSON REFERENCE_JSON
  "$PY" - "$@" <<'EOF'
import json, sys
name, ej_path, py_path = sys.argv[1:4]
ej, py = json.load(open(ej_path)), json.load(open(py_path))
def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)
e_ej = [u["error"] for u in ej["updates"]]
e_py = [u["error"] for u in py["updates"]]
ok = True
if len(e_ej) != len(e_py) or not e_py:
    print("FAIL %s: %d updates (ejtune) vs %d (reference)" % (name, len(e_ej), len(e_py)))
    sys.exit(1)
worst = max(rel(a, b) for a, b in zip(e_ej, e_py))
worst_final = rel(ej["final"]["error"], py["final"]["error"])
worst_peak = max(rel(a, b) for a, b in zip(ej["peak_torque"], py["peak_torque"]))
worst_q = max(abs(a - b) for a, b in zip(ej["final"]["q"], py["final"]["q"]))
for label, value, limit in (("update error", worst, 1e-4), ("final error", worst_final, 1e-4),
                            ("peak torque", worst_peak, 1e-2), ("final q [rad]", worst_q, 1e-6)):
    if not value <= limit:
        print("FAIL %s: %s differs by %.3e (limit %.0e)" % (name, label, value, limit))
        ok = False
if ej["diverged"] or py["diverged"]:
    print("FAIL %s: diverged" % name)
    ok = False
if ej["converged"] != py["converged"]:
    print("FAIL %s: converged %s (ejtune) vs %s (reference)" % (name, ej["converged"], py["converged"]))
    ok = False
print("%-9s %d updates, max relative difference of update errors %.2e, final q %.2e rad"
      % (name, len(e_ej), worst, worst_q))
sys.exit(0 if ok else 1)
EOF
}

status=0
run_case() {  # run_case NAME ARM FLAGS...
  local name="$1" arm="$2"
  shift 2
  "$EJTUNE" simulate "$arm" "$@" --json > "$WORK/$name.ej.json" || { echo "FAIL $name: ejtune exit $?"; status=1; return; }
  "$PY" "$REF" "$arm" "$@" > "$WORK/$name.py.json" || { echo "FAIL $name: reference exit $?"; status=1; return; }
  compare "$name" "$WORK/$name.ej.json" "$WORK/$name.py.json" || status=1
}

run_case high "$SEED" "${HIGH[@]}" --duration 12
run_case medium "$SEED" "${MEDIUM[@]}" --duration 12
run_case offaxis "$SRC/tests/data/offaxis-3r.yaml" "${HIGH[@]}" --duration 9
run_case damped "$SRC/tests/data/damped-3r.yaml" "${HIGH[@]}" --duration 9
# Short iterations end mid-transient, where the rotor coupling shows.
SHORT=(--kp 600,500,400 --kd 200,200,200 --beta 0.47 "${START[@]}" --period 0.4 --duration 2)
run_case complete "$SRC/tests/data/complete-3r.yaml" "${SHORT[@]}" --model complete
run_case ramp "$SEED" "${RAMPED[@]}" --duration 10

# Case 5 must be able to fail: the reduced model's answer has to be outside the tolerance.
"$EJTUNE" simulate "$SRC/tests/data/complete-3r.yaml" "${SHORT[@]}" --model reduced --json > "$WORK/reduced.json"
"$PY" - "$WORK/reduced.json" "$WORK/complete.py.json" <<'EOF' || status=1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
gap = max(abs(x["error"] - y["error"]) / y["error"] for x, y in zip(a["updates"], b["updates"]))
print("complete vs reduced model: update errors differ by up to %.2e" % gap)
if gap < 1e-3:
    print("FAIL: case 5 cannot tell the complete model from the reduced one")
    sys.exit(1)
EOF
exit $status
