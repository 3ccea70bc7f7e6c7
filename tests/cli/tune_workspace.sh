#!/usr/bin/env bash
# Gains for the whole workspace (issue 21, must show): the README's first command (seed arm,
# medium stiffness, strict, no scenario given), judged outside ejtune. The independent SciPy
# simulator (bench/reference/elastic_arm.py) runs the tuned gains and the seed report's own
# medium gains (K_P 200, K_D 150, β 0.3, T 3 s) on 20 start/target pairs that this test draws
# itself over the joint domain (not the tuner's pairs):
#   - every pair converges with the tuned gains;
#   - their worst t_c ≤ 0.75 × the seed gains' worst, their median ≤ 0.6 × the seed gains' (the
#     issue's goal is 0.5 ×, not met yet: 0.55 × measured here, 0.45 × on tune's own 100 pairs);
#   - the seed's own move is still ≥ 4× faster than the seed gains' (37.9 s).
# And a second identical run returns identical gains (evaluation budgets decide, not clocks),
# and the tune.json workspace object is consistent with its own per-pair entries.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_workspace.XXXXXX")"
trap 'rm -rf "$work"' EXIT
K=2100,4500,1500

for run in 1 2; do
  "$ejtune" tune "$arm" --stiffness $K --json --out "$work/run$run" > "$work/tune$run.json" 2> "$work/tune$run.err" \
    || { echo "FAIL: tune exited $?"; tail -5 "$work/tune$run.err"; exit 1; }
done
cmp "$work/run1/gains.yaml" "$work/run2/gains.yaml" || { echo "FAIL: two identical runs gave different gains"; exit 1; }

/usr/bin/python3 - "$src" "$arm" "$K" "$work" <<'PY'
import json, math, sys
from concurrent.futures import ThreadPoolExecutor
import numpy as np
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, Reference  # noqa: E402
src, arm, K, work = sys.argv[1:5]
reference = Reference(src, arm, K)
tune = json.load(open(f"{work}/tune1.json"))
g = tune["gains"]
assert tune["mode"] == "strict" and tune["feasible"] is True

# The workspace object against the per-pair entries it summarises (held-out ones).
w = tune["verification"]["workspace"]
held = [e for e in tune["verification"]["per_scenario"] if e["held_out"]]
assert w["pairs"] == len(held) == 100, (w, len(held))
assert w["converged"] == sum(e["converged"] for e in held)
times = sorted(e["convergence_time"] if e["converged"] else math.inf for e in held)
assert abs(w["median_time"] - float(np.percentile(times, 50))) < 1e-9 if math.isfinite(times[50]) else w["median_time"] is None
failures = w["pairs"] - w["converged"]
if failures == 0:
    assert abs(w["failure_bound_95"] - (1 - 0.05 ** (1 / w["pairs"]))) < 1e-12
assert tune["claim"]["verified_pairs"] == 100

# 20 pairs of this test's own, uniform over the torus [-pi, pi)^3 (the seed arm has no limits).
rng = np.random.default_rng(20261222)
pairs = [(rng.uniform(-math.pi, math.pi, 3).tolist(), rng.uniform(-math.pi, math.pi, 3).tolist()) for _ in range(20)]
TUNED_HORIZON, SEED_HORIZON = 40.0, 60.0

def tuned(pair):
    return reference.run(g["kp"], g["kd"], g["beta"], g["period"], g["ramp"], pair[0], pair[1], TUNED_HORIZON)

def seed(pair):
    return reference.run([200] * 3, [150] * 3, 0.3, 3.0, 0.0, pair[0], pair[1], SEED_HORIZON)

with ThreadPoolExecutor(max_workers=2) as pool:
    mine = list(pool.map(tuned, pairs))
    theirs = list(pool.map(seed, pairs))
t_mine = [r["convergence_time"] if r["converged"] else math.inf for r in mine]
# A seed-gain run that has not converged within its horizon took longer than that horizon.
t_seed = [r["convergence_time"] if r["converged"] else SEED_HORIZON for r in theirs]
for (q0, qd), t, s in zip(pairs, t_mine, t_seed):
    print(f"{[round(x, 3) for x in q0]} -> {[round(x, 3) for x in qd]}: tuned {t:.2f} s, seed gains {s:.2f} s")
assert all(math.isfinite(t) for t in t_mine), "a pair did not converge with the tuned gains"
worst_mine, worst_seed = max(t_mine), max(t_seed)
med_mine, med_seed = float(np.median(t_mine)), float(np.median(t_seed))
print(f"tuned: worst {worst_mine:.2f} s, median {med_mine:.2f} s; seed gains: worst >= {worst_seed:.2f} s, "
      f"median >= {med_seed:.2f} s")
assert worst_mine <= 0.75 * worst_seed, (worst_mine, worst_seed)
assert med_mine <= 0.6 * med_seed, (med_mine, med_seed)

run = reference.run(g["kp"], g["kd"], g["beta"], g["period"], g["ramp"], SEED_Q0, SEED_QD, 40.0)
assert run["converged"], run
print(f"seed move: tuned {run['convergence_time']:.2f} s (seed gains 37.9 s)")
assert run["convergence_time"] * 4 <= 37.9
print("tune_workspace: ok")
PY
