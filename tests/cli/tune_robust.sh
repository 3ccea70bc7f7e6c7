#!/usr/bin/env bash
# Robust tuning (issue 12, item 5): the seed arm at the medium stiffness with "up to 3 kg at the
# tip, springs ±15 %", strict. Checked from outside ejtune:
#   - α used ≥ the worst-case α in closed form (the arm straight up with 3 kg at the tip:
#     W_km = g0 Σ_{j≥max(k,m)} A_j, A_j = m_j l_j/2 + l_j (Σ_{i>j} m_i + m_p), α = λ_max(W));
#   - (a)–(d) recomputed here from the gains with the softest springs 0.85 K;
#   - the gains re-simulated in the independent SciPy reference on plants this script draws
#     itself (its own generator and seed; the payload merged into link 3 by the parallel-axis
#     rule, the springs scaled), the two corners among them, on the seed move and on a random move
#     of its own: every one converges, no later than ejtune's worst case over its plants and the
#     workspace (tuning, rounds' and 100 held-out pairs);
#   - the nominal optimum reported beside it fails on the heavy, soft corner (ejtune's plant
#     verification) and is faster on the nominal plant: robustness has a cost, and it is reported.
# Usage: tune_robust.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_robust.XXXXXX")"
trap 'rm -rf "$work"' EXIT
K=2100,4500,1500

# The search stops at its evaluation, work and iteration limits, or at its CPU-time guard
# (--time-budget: 90 s for stage 2, 6 s for stage 1's Ipopt runs) if that comes first. A sanitizer build runs
# several times slower: there the guard is raised so that the limits end the search, as they do in
# the Release build, and the gains are the same (under ASan the default guard gave slower gains:
# SciPy's worst t_c 15.9 s; raising stage 2's guard alone, no convergence within 15 s on the corner).
guard=()
if ldd "$ejtune" 2> /dev/null | grep libasan > /dev/null; then guard=(--time-budget 600); fi  # not grep -q: pipefail
"$ejtune" tune "$arm" --stiffness $K --payload 0:3 --stiffness-tolerance 0.15 --quiet --json "${guard[@]}" \
  --out "$work/tune" > "$work/tune.json"
test -s "$work/tune/plants.csv"

/usr/bin/python3 - "$src" "$work" <<'PY'
import concurrent.futures, json, random, sys
import numpy as np
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, seed_plant
src, work = sys.argv[1:3]
j = json.load(open(f"{work}/tune.json"))
g = j["gains"]
assert j["mode"] == "strict" and j["feasible"] is True, j["reason"]

# α ≥ the worst case (3 kg), in closed form.
m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
A = [m[i] * l[i] / 2 + l[i] * (sum(m[i + 1:]) + 3.0) for i in range(3)]
alpha_3kg = max(np.linalg.eigvalsh(np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])))
assert j["alpha"] >= alpha_3kg * (1 - 1e-12) and j["alpha"] <= alpha_3kg * 1.01, (j["alpha"], alpha_3kg)

# (a)–(d) with the softest springs, recomputed from the gains.
K_soft = 0.85 * np.array([2100.0, 4500.0, 1500.0])
gamma, beta, alpha = g["gamma"], g["beta"], alpha_3kg
assert K_soft.min() > gamma * alpha, (K_soft.min(), gamma * alpha)      # (a)
assert min(g["kp"]) > alpha                                              # (b)
assert gamma > 2                                                         # (c)
assert 0 < beta < (gamma - 2) / (2 * gamma)                              # (d)
assert j["conditions"]["all_hold"] is True

# ejtune's own account: tuned on the corners first, verified on 8 plants, all converge.
r = j["robustness"]
assert [p["plant"] for p in r["tuning_plants"]][:2] == ["heaviest+softest", "lightest+stiffest"], r["tuning_plants"]
# 4 plants, and a fifth when the probe found a slower one (the cutting-plane round).
assert len(r["tuning_plants"]) == (5 if r["added_plant"] else 4), (r["tuning_plants"], r["added_plant"])
assert r["verification"]["count"] == 8
assert r["verification"]["converged"] == 8, r["verification"]["worst_plant"]
# The nominal optimum: faster on the nominal plant, not converging on the heavy, soft corner.
n = r["nominal_optimum"]
assert n["verification"]["per_plant"][0]["plant"] == "heaviest+softest"
assert n["verification"]["per_plant"][0]["converged"] < n["verification"]["per_plant"][0]["scenarios"]
assert n["worst_time"] is None
assert n["nominal_plant_worst_time"] < r["nominal_plant_worst_time"] and r["cost"] > 0, (n, r["cost"])

# Plants drawn here, independently of ejtune's sampler: both corners and four uniform ones.
rng = random.Random(20261216)
plants = [(3.0, [0.85] * 3), (0.0, [1.15] * 3)]
plants += [(rng.uniform(0, 3), [rng.uniform(0.85, 1.15) for _ in range(3)]) for _ in range(4)]

# The gains are tuned for the worst case over the workspace × the plants (SPEC §5): each run must
# converge no later than ejtune's own worst case over its 8 verification plants and every scenario
# (the seed move, the workspace rounds' pairs, 100 held-out pairs), with 5 % for the integrators.
bound = 1.05 * r["worst_time"] + 0.1
window = max(2 * g["period"], 2.0)
rng_pairs = np.random.default_rng(20261222)
moves = [(plants[k], SEED_Q0, SEED_QD) for k in range(len(plants))]
moves += [(plants[k], rng_pairs.uniform(-np.pi, np.pi, 3).tolist(), rng_pairs.uniform(-np.pi, np.pi, 3).tolist())
          for k in (0, 1)]  # a random move of this script's own on each corner

def run(k):
    (mp, s), q0, qd = moves[k]
    return seed_plant(src, work, f"plant{k}", mp, s).run(g["kp"], g["kd"], g["beta"], g["period"], g["ramp"],
                                                         q0, qd, bound + 2 * window + 2)

with concurrent.futures.ThreadPoolExecutor(2) as pool:
    results = list(pool.map(run, range(len(moves))))
for ((mp, s), q0, qd), res in zip(moves, results):
    assert res["converged"] and res["convergence_time"] <= bound, (mp, s, q0, qd, res.get("convergence_time"), bound)
worst = max(res["convergence_time"] for res in results)
for ((mp, s), q0, qd), res in zip(moves, results):
    print(f"  plant payload {mp:.3f} kg, stiffness scales {[round(x, 3) for x in s]}: t_c {res['convergence_time']:.3f} s", file=sys.stderr)
print(f"tune_robust: α {j['alpha']:.4f} (closed form {alpha_3kg:.4f}); SciPy on {len(plants)} plants and {len(moves)} moves drawn here: "
      f"all converge, worst t_c {worst:.2f} s; ejtune over its 8 plants {r['worst_time']:.2f} s; nominal optimum "
      f"{n['nominal_plant_worst_time']:.2f} s on the nominal plant vs robust {r['nominal_plant_worst_time']:.2f} s, "
      f"not converging on the corner; tune {j['seconds']:.1f} s")
PY

# Robust-tuning flags without an uncertainty, or out of range: exit 2, the flag named.
for args in "--plants 4" "--tuning-plants 2" "--payload 0:3 --plants 0" "--payload 0:3 --tuning-plants 1000" \
            "--payload 0:3 --tuning-plants 64 --random 4" "--payload 0:3 --plants 64 --random 40"; do
  set +e
  # shellcheck disable=SC2086
  "$ejtune" tune "$arm" $args --out "$work/bad" > /dev/null 2> "$work/err"
  rc=$?
  set -e
  flag=$(echo "$args" | grep -o -- '--[a-z-]*plants')
  [[ $rc -eq 2 ]] || { echo "FAIL: tune $args exited $rc (want 2)"; exit 1; }
  grep -qF -- "$flag" "$work/err" || { echo "FAIL: tune $args: no $flag in: $(cat "$work/err")"; exit 1; }
  [[ ! -e "$work/bad" ]] || { echo "FAIL: tune $args wrote --out"; exit 1; }
done
echo "tune_robust: ok"
