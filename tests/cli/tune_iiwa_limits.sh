#!/usr/bin/env bash
# Issue 11's claim, checked outside ejtune: `ejtune tune` on the KUKA iiwa 7 with its published
# limits in the URDF (176..40 Nm, 98..180 deg/s) and no limit on the command line (strict,
# defaults: 4 random tuning scenarios, 4 held out) returns gains that
#   - converge on every tuning scenario within every limit, as the independent MuJoCo reference
#     (bench/reference/mujoco_elastic: MuJoCo's own URDF import and dynamics, its own integrator,
#     the motors saturating at the URDF's efforts) re-simulates them;
#   - are fast for what the speed limits allow: worst t_c ≤ 2.5 t_min per tuning scenario, with
#     t_min = max_j |q_d,j − q_0,j| / V_j and V read here from the URDF itself;
#   - converge on the held-out scenarios and keep their link speeds within the limits there.
# Usage: tune_iiwa_limits.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/iiwa7.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_iiwa_limits.XXXXXX")"
trap 'rm -rf "$work"' EXIT

start=$(date +%s%N)
"$ejtune" tune "$arm" --quiet --json --out "$work/out" > "$work/tune.json" 2> "$work/tune.err" \
  || { echo "FAIL: tune exited $?"; tail -5 "$work/tune.err"; exit 1; }
wall_ms=$(( ($(date +%s%N) - start) / 1000000 ))

/usr/bin/python3 - "$src" "$ejtune" "$arm" "$work" "$wall_ms" <<'PY'
import json, math, sys
import numpy as np
import yaml

src, ejtune, arm, work, wall_ms = sys.argv[1:6]
sys.path.insert(0, f"{src}/tests/cli/lib")
from mujoco_check import MujocoReference, urdf_limits

# The limits, from the URDF's text.
effort, speed = urdf_limits(src)
assert list(effort) == [176, 176, 110, 110, 110, 40, 40], effort

tune = json.load(open(f"{work}/tune.json"))
assert tune["feasible"] and tune["mode"] == "strict", tune.get("reason")
assert tune["conditions"]["all_hold"]
gains = yaml.safe_load(open(f"{work}/out/gains.yaml"))
assert gains.get("ramp_speed"), "a speed-limited arm's gains carry ramp_speed"
assert np.all(np.array(gains["ramp_speed"]) <= speed * (1 + 1e-12)), (gains["ramp_speed"], speed)

ref = MujocoReference(src, ejtune, arm)
worst_ratio, worst_tc, lines = 0.0, 0.0, []
for o in tune["verification"]["per_scenario"]:
    q0, qd = np.array(o["q0"]), np.array(o["qd"])
    assert o["converged"], ("ejtune says not converged", o)
    run = ref.tuned(f"{work}/out/gains.yaml", o, o["convergence_time"])
    t_min = float(np.max(np.abs(qd - q0) / speed))
    tc = run["convergence_time"]
    assert run["converged"], ("MuJoCo: not converged", o["origin"], run["final"])
    # Two independent implementations of one model: the same t_c up to integrator tolerance.
    assert abs(tc - o["convergence_time"]) <= 0.02 + 0.01 * tc, (tc, o["convergence_time"])
    peak_speed = np.array(run["peak_speed"])
    assert np.all(peak_speed <= speed * (1 + 1e-9)), ("link speed above the limit", o["origin"], peak_speed / speed)
    if not o["held_out"]:
        demanded = np.array(run["peak_demanded_torque"])
        assert np.all(demanded <= effort * (1 + 1e-6)), ("demanded torque above the limit", demanded / effort)
        assert max(run["saturated_time"]) == 0.0, run["saturated_time"]
        worst_ratio = max(worst_ratio, tc / t_min)
        worst_tc = max(worst_tc, tc)
    lines.append(f"  {'held-out' if o['held_out'] else 'tuning  '} t_c {tc:.3f} s, t_min {t_min:.3f} s, "
                 f"ratio {tc / t_min:.2f}, peak torque/limit {np.max(np.array(run['peak_demanded_torque']) / effort):.2f}, "
                 f"speed/limit {np.max(peak_speed / speed):.2f}")
print("\n".join(lines))
print(f"tune_iiwa_limits: worst tuning t_c {worst_tc:.3f} s, worst t_c/t_min {worst_ratio:.2f} "
      f"(issue 11: ≤ 2.5, goal 1.5), tune {int(wall_ms) / 1000:.1f} s wall")
assert worst_ratio <= 2.5, worst_ratio
PY
