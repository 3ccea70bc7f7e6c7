#!/usr/bin/env bash
# Region axes for what the user does not know (issue 12, item 6): payload (the payload up to m kg)
# × stiffness_tolerance (K within ±r), seed arm at the medium stiffness, a fixed gain set (the
# input here, robust gains for 3 kg and ±15 %). Checked from outside ejtune:
#   - every point's theory verdict against (a)–(d) evaluated here with the point's worst case:
#     α(m) in closed form (the arm straight up with m kg at the tip) and the softest springs
#     (1 − r) K, γ as given;
#   - two points' simulated verdicts in the independent SciPy reference on the corner plants
#     (written here: the payload merged into link 3 by the parallel-axis rule, the springs
#     scaled): a converged point converges on both corners, a failed one fails on the heavy,
#     soft corner;
#   - the uncertainty flags: --payload on region sets the base; bad axis ranges exit 2.
# Usage: region_uncertainty.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/region_uncertainty.XXXXXX")"
trap 'rm -rf "$work"' EXIT
gains=(--kp 479.85,479.85,504.37 --kd 833.6,836.8,387.2 --beta 0.1239 --gamma 2.6597 --period 1.8868 --ramp 1.9)
seed=(--stiffness 2100,4500,1500 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2)

"$ejtune" region "$arm" "${seed[@]}" "${gains[@]}" --x payload:0:8 --y stiffness_tolerance:0:0.4 \
  --resolution 9 --coarse 9 --duration 45 --quiet --json --out "$work/region" > "$work/region.json" 2> "$work/err"

/usr/bin/python3 - "$src" "$work" <<'PY'
import concurrent.futures, csv, json, sys
import numpy as np
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, seed_plant
src, work = sys.argv[1:3]
j = json.load(open(f"{work}/region.json"))
assert j["axes"]["x"]["name"] == "payload" and j["axes"]["y"]["name"] == "stiffness_tolerance", j["axes"]
rows = list(csv.DictReader(open(f"{work}/region/samples.csv")))
assert len(rows) == 81, len(rows)

def alpha(mp):  # the seed arm straight up with mp kg at the tip
    m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
    A = [m[i] * l[i] / 2 + l[i] * (sum(m[i + 1:]) + mp) for i in range(3)]
    return max(np.linalg.eigvalsh(np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])))

kp, beta, gamma = [479.85, 479.85, 504.37], 0.1239, 2.6597
checked = 0
for r in rows:
    mp, tol = float(r["payload"]), float(r["stiffness_tolerance"])
    a = alpha(mp)
    margins = [(1 - tol) * 1500.0 / (gamma * a) - 1, min(kp) / a - 1]   # (a), (b); (c), (d) hold for any m, r
    assert gamma > 2 and 0 < beta < (gamma - 2) / (2 * gamma)
    if min(abs(x) for x in margins) < 1e-6:
        continue  # on the boundary itself
    want = min(margins) > 0
    assert (r["theory_holds"] == "1") == want, (mp, tol, r["theory_holds"], margins)
    checked += 1
assert checked >= 75, checked

def at(mp, tol):
    return next(r for r in rows if abs(float(r["payload"]) - mp) < 1e-9 and abs(float(r["stiffness_tolerance"]) - tol) < 1e-9)

inside, outside = at(2.0, 0.1), at(8.0, 0.4)
assert inside["converged"] == "1" and outside["converged"] == "0", (inside, outside)

def run(args):
    ref, duration = args
    return ref.run(kp, [833.6, 836.8, 387.2], beta, 1.8868, 1.9, SEED_Q0, SEED_QD, duration)

t_in = float(inside["convergence_time"])
window = max(2 * 1.8868, 2.0)
jobs = [(seed_plant(src, work, "heavy-soft", 2.0, 0.9), t_in + 2 * window + 2),
        (seed_plant(src, work, "light-stiff", 0.0, 1.1), t_in + 2 * window + 2),
        (seed_plant(src, work, "outside", 8.0, 0.6), 45.0)]
with concurrent.futures.ThreadPoolExecutor(2) as pool:
    heavy, light, out = pool.map(run, jobs)
assert heavy["converged"] and light["converged"], (heavy.get("convergence_time"), light.get("convergence_time"))
worst = max(heavy["convergence_time"], light["convergence_time"])
# The point's t_c is its worse corner's. The reference reports t_c at the first of its own
# integration steps inside the band (steps of ~10 ms late in a run), ejtune at the crossing.
assert -1e-3 < worst - t_in < 0.02, (worst, t_in)
assert not out["converged"], out.get("convergence_time")
print(f"region_uncertainty: {checked} theory verdicts match the closed form; (2 kg, ±10 %) converges on both "
      f"corners in SciPy (worst {worst:.3f} s, ejtune {t_in:.3f} s); (8 kg, ±40 %) does not", file=sys.stderr)
PY

# Bad axis ranges: exit 2, the flag named, nothing written.
for axis in payload:-1:2 payload:3:1 stiffness_tolerance:0:1 stiffness_tolerance:-0.1:0.2; do
  set +e
  "$ejtune" region "$arm" "${seed[@]}" "${gains[@]}" --x "$axis" --y kp_scale:0.5:2 --out "$work/bad" > /dev/null 2> "$work/err"
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || { echo "FAIL: --x $axis exited $rc (want 2)"; exit 1; }
  grep -qF -- "--x" "$work/err" || { echo "FAIL: --x $axis: no --x in: $(cat "$work/err")"; exit 1; }
  [[ ! -e "$work/bad" ]] || { echo "FAIL: --x $axis wrote --out"; exit 1; }
done
# --payload on region: the base point's range, which the journal's settings record.
"$ejtune" region "$arm" "${seed[@]}" "${gains[@]}" --payload 0:3 --stiffness-tolerance 0.15 --x kp_scale:0.5:2 \
  --y beta:0.05:0.3 --no-simulation --resolution 5 --coarse 5 --quiet --json > "$work/base.json" 2> /dev/null
/usr/bin/python3 - "$work/base.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert "worst" not in j["alpha"]["source"]
assert abs(j["alpha"]["value"] - 479.3736879773) < 1e-6 * 479.37, j["alpha"]   # the 3-kg α (closed form above)
PY
echo "region_uncertainty: ok"
