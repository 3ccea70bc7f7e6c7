#!/usr/bin/env bash
# ejtune tune, seed arm, low stiffness 1500,1000,500 (issue 5, done-when): strict has no solution
# — exit 3, naming λ_min(K) ≤ 2α — and writes no gains file; relaxed finds gains that converge
# on the seed scenario faster than the seed's own low-stiffness gains (about 40 s), judged by the
# independent SciPy simulator, and says that the conditions do not hold.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_low.XXXXXX")"
trap 'rm -rf "$work"' EXIT
K=1500,1000,500

set +e
"$ejtune" tune "$arm" --stiffness $K --mode strict --json --out "$work/strict" > "$work/strict.json" 2> "$work/strict.err"
code=$?
set -e
[[ $code == 3 ]] || { echo "FAIL: strict exited $code, not 3"; exit 1; }
grep -q "λ_min(K)" "$work/strict.err" && grep -q "2α" "$work/strict.err" \
  || { echo "FAIL: the reason does not name λ_min(K) ≤ 2α: $(cat "$work/strict.err")"; exit 1; }
[[ ! -e "$work/strict/gains.yaml" ]] || { echo "FAIL: strict and infeasible wrote a gains file"; exit 1; }

"$ejtune" tune "$arm" --stiffness $K --mode relaxed --json > "$work/relaxed.json" 2> "$work/relaxed.err" \
  || { echo "FAIL: relaxed exited $?"; tail -5 "$work/relaxed.err"; exit 1; }

/usr/bin/python3 - "$src" "$arm" "$K" "$work" <<'PY'
import json, sys
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, Reference  # noqa: E402
src, arm, K, work = sys.argv[1:5]
reference = Reference(src, arm, K)
strict = json.load(open(f"{work}/strict.json"))  # stdout is still one JSON object
assert strict["feasible"] is False and "λ_min(K)" in strict["reason"]
tune = json.load(open(f"{work}/relaxed.json"))
g = tune["gains"]
seed = reference.run([7.5, 5, 0.75], [2000, 1000, 800], 1 / 400, 3.0, 0.0, SEED_Q0, SEED_QD, 50.0)
assert seed["converged"], "the seed's low gains converge within 50 s"
assert tune["mode"] == "relaxed" and tune["conditions"]["all_hold"] is False
assert any("conditions do not hold" in w for w in tune["warnings"])
mine = tune["verification"]["per_scenario"][0]
run = reference.tuned(g, SEED_Q0, SEED_QD, mine["convergence_time"])
assert run["converged"], run
print(f"seed scenario, low: seed gains {seed['convergence_time']:.3f} s, relaxed tuned {run['convergence_time']:.3f} s "
      f"(ejtune {mine['convergence_time']:.3f} s)")
assert run["convergence_time"] < seed["convergence_time"]
# Whatever did not converge is said, never hidden.
v = tune["verification"]
if v["converged"] < v["scenarios"]:
    assert any("did not converge" in w for w in tune["warnings"])
print("tune_low: ok")
PY
