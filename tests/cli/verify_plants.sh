#!/usr/bin/env bash
# `verify --plants N` (issue 12, item 4): the nominally tuned gains of the seed arm at the medium
# stiffness converge on the nominal plant but not on the corner plant of "up to 3 kg at the tip,
# springs ±15 %" (the heaviest payload with the softest springs). Both verdicts are checked in
# the independent SciPy reference, on the corner arm written out here from the geometry (the
# payload merged into the last link by the parallel-axis rule). Also: the plant set (corners
# first, then seeded random plants), plants.csv, and the bad uses of --plants.
# Usage: verify_plants.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/verify_plants.XXXXXX")"
trap 'rm -rf "$work"' EXIT
K=2100,4500,1500

"$ejtune" tune "$arm" --stiffness $K --quiet --out "$work/tune" > /dev/null
"$ejtune" verify "$arm" --stiffness $K --gains "$work/tune/gains.yaml" --payload 0:3 --stiffness-tolerance 0.15 \
  --plants 4 --duration 60 --json --out "$work/verify" > "$work/verify.json" 2> /dev/null

# The corner arm by hand: link 3 (1 m, 5 kg, centre at 0.5 m, I = 5/12) with 3 kg at its tip.
cat > "$work/corner.yaml" <<'EOF'
name: seed-3r-corner
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 8.0, com: 0.6875, inertia: 0.71875}
joints:
  stiffness: [1785, 3825, 1275]
  rotor_inertia: [1, 1, 1]
EOF
# m = 5 + 3; com = (5·0.5 + 3·1)/8 = 0.6875; I_com = 5/12 + 5·0.1875² + 3·0.3125² = 0.71875;
# K = 0.85 · (2100, 4500, 1500).

/usr/bin/python3 - "$src" "$arm" "$work" "$K" <<'PY'
import csv, json, sys
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, Reference
src, arm, work, K = sys.argv[1:5]
v = json.load(open(f"{work}/verify.json"))
gains = json.load(open(f"{work}/tune/tune.json"))["gains"]
plants = v["plants"]
names = [p["plant"] for p in plants["per_plant"]]
assert names[:2] == ["heaviest+softest", "lightest+stiffest"] and names[2].startswith("random:1#"), names
corner = plants["per_plant"][0]
assert corner["parameters"]["payload_mass"] == 3.0 and corner["parameters"]["stiffness_scale"] == [0.85] * 3, corner
assert v["converged"] == 1 and corner["converged"] == 0, (v["converged"], corner["converged"])
assert plants["worst_plant"] == "heaviest+softest" and plants["worst_time"] is None, plants
rows = list(csv.DictReader(open(f"{work}/verify/plants.csv")))
assert [r["plant"] for r in rows] == names and rows[0]["converged"] == "0", rows

# The independent reference: the nominal plant converges, the corner plant does not in 60 s.
nominal = Reference(src, arm, K).run(gains["kp"], gains["kd"], gains["beta"], gains["period"], gains["ramp"],
                                     SEED_Q0, SEED_QD, 60.0)
assert nominal["converged"], nominal
bad = Reference(src, f"{work}/corner.yaml").run(gains["kp"], gains["kd"], gains["beta"], gains["period"],
                                                gains["ramp"], SEED_Q0, SEED_QD, 60.0)
assert not bad["converged"], bad
print(f"verify_plants: nominal t_c {nominal['convergence_time']:.2f} s (ejtune {v['worst_time']:.2f} s); "
      f"corner plant not converged in 60 s, final error {bad['final']['error']:.3g} rad (both simulators)")
PY

# Bad uses: exit 2, the flag named, nothing written.
for args in "--plants 3" "--plants -1 --payload 0:3" "--plants 5000 --payload 0:3"; do
  set +e
  # shellcheck disable=SC2086
  "$ejtune" verify "$arm" --gains "$work/tune/gains.yaml" $args --out "$work/bad" > /dev/null 2> "$work/err"
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || { echo "FAIL: verify $args exited $rc (want 2)"; exit 1; }
  grep -qF -- "--plants" "$work/err" || { echo "FAIL: verify $args: no --plants in: $(cat "$work/err")"; exit 1; }
  [[ ! -e "$work/bad" ]] || { echo "FAIL: verify $args wrote --out"; exit 1; }
done
# A negative seed is refused, not read as 2^64 − 1 (CLI11 wraps unsigned values).
for args in "--payload 0:3 --plants 2 --plant-seed -1:--plant-seed" "--random 2 --seed -3:--seed"; do
  flag="${args##*:}"
  set +e
  # shellcheck disable=SC2086
  "$ejtune" verify "$arm" --gains "$work/tune/gains.yaml" ${args%:*} --out "$work/bad" > /dev/null 2> "$work/err"
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || { echo "FAIL: verify ${args%:*} exited $rc (want 2)"; exit 1; }
  grep -qF -- "$flag: must be a non-negative integer" "$work/err" || { echo "FAIL: $(cat "$work/err")"; exit 1; }
  [[ ! -e "$work/bad" ]] || { echo "FAIL: verify ${args%:*} wrote --out"; exit 1; }
done
echo "verify_plants: ok"
