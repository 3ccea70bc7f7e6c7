#!/usr/bin/env bash
# Issue 22's claims, checked outside ejtune. Gains tuned in continuous time on the bundled iiwa are
# unstable as a 1-kHz loop with one sample of delay (check, and MuJoCo's sampled law agree); and
# `ejtune tune` on the iiwa as a robot runs it
# (arms/iiwa7-fri.yaml: the published limits, a 1-kHz loop with one sample of delay, differenced
# velocity, 1e-5 rad encoder noise, 1e-6 rad resolution) returns gains that
#   - `check` calls stable as sampled, and the gains file records the controller;
#   - converge in the independent MuJoCo reference running its own sampled law (its own noise,
#     so its t_c differs from ejtune's by the noise only) on every tuning scenario and on held-out
#     pairs, the demanded torque within the limits on the tuning scenarios;
#   - are fast for what the speed limits allow: worst t_c ≤ 2.5 t_min, t_min = max_j |Δq_j| / V_j.
# Usage: tune_iiwa_sampled.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/iiwa7-fri.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_iiwa_sampled.XXXXXX")"
trap 'rm -rf "$work"' EXIT

start=$(date +%s%N)
"$ejtune" tune "$arm" --quiet --json --out "$work/out" > "$work/tune.json" 2> "$work/tune.err" \
  || { echo "FAIL: tune exited $?"; tail -5 "$work/tune.err"; exit 1; }
wall_ms=$(( ($(date +%s%N) - start) / 1000000 ))
"$ejtune" check "$arm" --gains "$work/out/gains.yaml" --alpha 60 \
  --qd="$(/usr/bin/python3 -c 'import json,sys; print(",".join(map(repr, json.load(open(sys.argv[1]))["verification"]["per_scenario"][0]["qd"])))' "$work/tune.json")" \
  --json > "$work/check.json"

# Today's gains, tuned in continuous time on the bundled (undamped) iiwa, as a 1-kHz loop with one
# sample of delay: check calls them unstable and names the lowest stable rate; MuJoCo's sampled run
# of them, from near rest, shows the error growing (checked below).
"$ejtune" tune "$src/arms/iiwa7.yaml" --quiet --json --out "$work/continuous" > "$work/continuous.json" 2> /dev/null \
  || { echo "FAIL: the continuous tune exited $?"; exit 1; }
"$ejtune" check "$src/arms/iiwa7.yaml" --gains "$work/continuous/gains.yaml" --alpha 60 \
  --qd=0.8,-0.4,0.5,-0.6,0.4,-0.5,0.3 --control-rate 1000 --delay 1 --json > "$work/check_continuous.json"

/usr/bin/python3 - "$src" "$ejtune" "$arm" "$work" "$wall_ms" <<'PY'
import json, sys
import numpy as np
import yaml

src, ejtune, arm, work, wall_ms = sys.argv[1:6]
sys.path.insert(0, f"{src}/tests/cli/lib")
from mujoco_check import MujocoReference, urdf_limits

effort, speed = urdf_limits(src)

tune = json.load(open(f"{work}/tune.json"))
assert tune["feasible"], tune.get("reason")
gains = yaml.safe_load(open(f"{work}/out/gains.yaml"))
assert gains["controller"]["rate"] == 1000 and gains["controller"]["delay"] == 1, gains.get("controller")
sampled = json.load(open(f"{work}/check.json"))["sampled"]
assert sampled["stable"] and sampled["rho"] < 1, sampled
print(f"check: ρ_sampled {sampled['rho']:.6f} at 1 kHz, delay 1 (stable); lowest stable rate "
      f"{sampled['min_rate']} Hz, largest stable delay {sampled['max_delay']}")

old = json.load(open(f"{work}/check_continuous.json"))["sampled"]
assert not old["stable"] and old["min_rate"] and old["min_rate"] > 1000, old
undamped = MujocoReference(src, ejtune, f"{src}/arms/iiwa7.yaml")
near = {"q0": [0.8, -0.4, 0.5, -0.6, 0.4, -0.5, 0.29], "qd": [0.8, -0.4, 0.5, -0.6, 0.4, -0.5, 0.3]}
r = undamped.run(near["q0"], near["qd"], 20.0, f"{work}/continuous/gains.yaml",
                 ["--control-rate", "1000", "--delay", "1", "--no-limits"])
e = [u["error"] for u in r["updates"]]
assert e[-1] > 3 * min(e[2:6]), ("MuJoCo: the continuous-time gains did not grow as sampled", e[:6], e[-3:])
print(f"continuous-time gains at 1 kHz, delay 1: check ρ_sampled {old['rho']:.6f} (unstable), lowest stable "
      f"rate {old['min_rate']:.0f} Hz; MuJoCo's error {min(e[2:6]):.2e} -> {e[-1]:.2e} over 20 s")

ref = MujocoReference(src, ejtune, arm)
outcomes = tune["verification"]["per_scenario"]
tuning = [o for o in outcomes if not o["held_out"]]
held = [o for o in outcomes if o["held_out"] and o["converged"]][:8]
assert len(held) == 8, "fewer than 8 held-out pairs converged in ejtune"
worst_ratio = 0.0
for o in tuning + held:
    q0, qd = np.array(o["q0"]), np.array(o["qd"])
    run = ref.tuned(f"{work}/out/gains.yaml", o, o["convergence_time"] + 2.0)
    assert run.get("sampling", {}).get("rate") == 1000, "MuJoCo did not run the sampled law"
    assert run["converged"], ("MuJoCo (sampled): not converged", o["origin"], run["final"])
    tc, t_min = run["convergence_time"], float(np.max(np.abs(qd - q0) / speed))
    if not o["held_out"]:
        demanded = np.array(run["peak_demanded_torque"])
        assert np.all(demanded <= effort * (1 + 1e-6)), ("demanded torque above the limit", demanded / effort)
        worst_ratio = max(worst_ratio, tc / t_min)
    print(f"  {'held-out' if o['held_out'] else 'tuning  '} MuJoCo t_c {tc:.3f} s (ejtune {o['convergence_time']:.3f}), "
          f"t_min {t_min:.3f} s, ratio {tc / t_min:.2f}")
ws = tune["verification"].get("workspace", {})
print(f"tune_iiwa_sampled: worst tuning t_c/t_min {worst_ratio:.2f} (≤ 2.5); ejtune's held-out workspace "
      f"{ws.get('converged')}/{ws.get('pairs')}; tune {int(wall_ms) / 1000:.1f} s wall")
assert worst_ratio <= 2.5, worst_ratio
PY
