#!/usr/bin/env bash
# ejtune tune, seed arm, high stiffness (the arm file's K), strict (issue 5, done-when):
# converged within 3 s on the seed scenario in the independent SciPy simulator, where the seed's
# own high gains need about 13 s; the conditions hold with the certified α.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_high.XXXXXX")"
trap 'rm -rf "$work"' EXIT

"$ejtune" tune "$arm" --mode strict --json > "$work/tune.json" 2> "$work/tune.err" \
  || { echo "FAIL: tune exited $?"; tail -5 "$work/tune.err"; exit 1; }

/usr/bin/python3 - "$src" "$arm" "$work" <<'PY'
import json, sys
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, Reference  # noqa: E402
src, arm, work = sys.argv[1:4]
reference = Reference(src, arm)  # the arm file's K
tune = json.load(open(f"{work}/tune.json"))
g = tune["gains"]
seed = reference.run([600, 500, 400], [200] * 3, 0.47, 3.0, 0.0, SEED_Q0, SEED_QD, 24.0)
assert seed["converged"]
assert tune["feasible"] and tune["conditions"]["all_hold"] and tune["conditions"]["alpha_bracket"]["certified"]
alpha = tune["conditions"]["alpha_bracket"]["upper"]
assert 13500 > g["gamma"] * alpha and min(g["kp"]) > alpha and g["gamma"] > 2
assert 0 < g["beta"] < (g["gamma"] - 2) / (2 * g["gamma"])
mine = tune["verification"]["per_scenario"][0]
run = reference.tuned(g, SEED_Q0, SEED_QD, mine["convergence_time"])
assert run["converged"], run
print(f"seed scenario, high: seed gains {seed['convergence_time']:.3f} s, tuned {run['convergence_time']:.3f} s "
      f"(ejtune {mine['convergence_time']:.3f} s)")
assert run["convergence_time"] <= 3.0
assert all(e["converged"] for e in tune["verification"]["per_scenario"])
print("tune_high: ok")
PY
