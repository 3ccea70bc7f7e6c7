#!/usr/bin/env bash
# ejtune tune, seed arm, medium stiffness, strict, --torque-limit 1571,439,1047 (the seed gains'
# own peaks, issue 5 done-when): at least 3× sooner than the seed's medium gains on the seed
# scenario and never above the limit there, judged by the independent SciPy simulator
# (bench/reference/elastic_arm.py, which reports the peak commanded torque); the conditions hold.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_torque_limit.XXXXXX")"
trap 'rm -rf "$work"' EXIT
K=2100,4500,1500
L=1571,439,1047

"$ejtune" tune "$arm" --stiffness $K --mode strict --torque-limit $L --json > "$work/tune.json" 2> "$work/tune.err" \
  || { echo "FAIL: tune exited $?"; tail -5 "$work/tune.err"; exit 1; }

/usr/bin/python3 - "$src" "$arm" "$K" "$L" "$work" <<'PY'
import json, sys
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, Reference  # noqa: E402
src, arm, K, L, work = sys.argv[1:6]
reference = Reference(src, arm, K)
tune = json.load(open(f"{work}/tune.json"))
g = tune["gains"]
limit = [float(x) for x in L.split(",")]
seed = reference.run([200] * 3, [150] * 3, 0.3, 3.0, 0.0, SEED_Q0, SEED_QD, 45.0)
assert seed["converged"]
t_seed = seed["convergence_time"]

assert tune["feasible"] and tune["conditions"]["all_hold"] and tune["conditions"]["alpha_bracket"]["certified"]
mine = tune["verification"]["per_scenario"][0]
assert mine["held_out"] is False and mine["converged"] and mine["within_torque_limit"]
run = reference.tuned(g, SEED_Q0, SEED_QD, mine["convergence_time"])
assert run["converged"], run
t_tuned = run["convergence_time"]
peak = run["peak_torque"]
print(f"seed scenario with limit {limit}: seed gains {t_seed:.3f} s, tuned {t_tuned:.3f} s "
      f"(ejtune {mine['convergence_time']:.3f} s), {t_seed / t_tuned:.2f}x; ramp {g['ramp']:.3f} s; "
      f"reference peak torque {[round(x, 1) for x in peak]} Nm")
assert t_tuned * 3 <= t_seed, f"not 3x sooner: {t_tuned} vs {t_seed}"
assert all(p <= l for p, l in zip(peak, limit)), f"above the limit: {peak} vs {limit}"
assert all(p <= l for p, l in zip(mine["peak_demanded_torque"], limit))
# Held-out pairs: every one converges; whether it stays under the limit is reported, per entry.
held = [e for e in tune["verification"]["per_scenario"] if e["held_out"]]
assert held and all(e["converged"] for e in held)
assert all("within_torque_limit" in e for e in held)
over = sum(not e["within_torque_limit"] for e in held)
assert (over > 0) == any("held-out scenarios go above an actuator limit" in w for w in tune["warnings"])
print("tune_torque_limit: ok")
PY
