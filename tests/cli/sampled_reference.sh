#!/usr/bin/env bash
# The digital controller (issue 22) checked outside ejtune:
#  1. `simulate` with a controller block and no noise matches the independent sampled references
#     at every update (relative 1e-3): the MuJoCo reference on the iiwa (its own URDF import,
#     dynamics, integrator and its own sampled law, bench/reference/mujoco_elastic.cpp), and the
#     SciPy reference on the seed arm (bench/reference/elastic_arm.py), both written from
#     docs/digital_controller.md, not from ejtune's code;
#  2. `check`'s sampled verdict agrees with a sampled simulation: gains it calls unstable at a rate
#     show a growing error there in MuJoCo, and stable at a rate above its min_rate, decaying.
# Usage: sampled_reference.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
MJ="${MUJOCO_ELASTIC:-$(dirname "$ejtune")/bench/mujoco_elastic}"
[ -x "$MJ" ] || { echo "FAIL: $MJ not built (install libmujoco-dev: scripts/install-deps.sh, then re-run cmake)"; exit 1; }
work="$(mktemp -d "${TMPDIR:-/tmp}/sampled_reference.XXXXXX")"
trap 'rm -rf "$work"' EXIT

/usr/bin/python3 - "$src" "$ejtune" "$MJ" "$work" <<'PY'
import json, subprocess, sys
src, ejtune, mj, work = sys.argv[1:5]
iiwa, seed = f"{src}/arms/iiwa7.yaml", f"{src}/arms/seed-3r.yaml"
# The textbook loop on the iiwa (K_P' = K, K_D = 2√(K B)·... as tune's textbook start): stable in
# continuous time, unstable as a 1-kHz loop with one sample of delay.
gains = ["--kp", "15000,15000,10000,10000,7500,5000,5000",
         "--kd", "632.4555320336759,632.4555320336759,447.21359549995793,447.21359549995793,"
                 "316.22776601683796,182.57418583505537,182.57418583505537", "--beta", "0.3"]
move = ["--q0=0,0.3,0,-1.2,0,0.6,0", "--qd=0.8,-0.4,0.5,-0.6,0.4,-0.5,0.3"]

def ejt(*args):
    return json.loads(subprocess.run([ejtune, *args, "--json"], check=True, capture_output=True, text=True).stdout)

def mujoco(*args):
    cmd = ["/usr/bin/python3", f"{src}/bench/reference/mujoco_reference.py", iiwa, "--binary", mj, *args]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)

def scipy_ref(*args):
    cmd = ["/usr/bin/python3", f"{src}/bench/reference/elastic_arm.py", seed, *args]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)

def same_updates(a, b, what, rel=1e-3):
    ua, ub = a["updates"], b["updates"]
    assert len(ua) == len(ub), (what, len(ua), len(ub))
    for x, y in zip(ua, ub):
        assert abs(x["time"] - y["time"]) < 1e-9, (what, x["time"], y["time"])
        assert abs(x["error"] - y["error"]) <= rel * abs(y["error"]) + 1e-12, (what, x["time"], x["error"], y["error"])
    print(f"{what}: {len(ua)} updates agree (largest relative difference "
          f"{max(abs(x['error'] - y['error']) / abs(y['error']) for x, y in zip(ua, ub)):.1e})")

# 1. Update for update, iiwa in MuJoCo: 1 kHz, delay 1; then a filter, two samples of delay, saturation.
run = ["--period", "1.5", "--ramp", "0.5", *move, "--duration", "8"]
for digital in (["--control-rate", "1000", "--delay", "1"],
                ["--control-rate", "1000", "--delay", "2", "--velocity-filter", "150"]):
    same_updates(ejt("simulate", iiwa, *gains, *run, "--no-limits", *digital),
                 mujoco(*gains, *run, "--torque-limit", "1e6", *digital), "iiwa " + " ".join(digital))
sat = ["--control-rate", "2000", "--delay", "1", "--torque-limit", "60,60,40,40,10,4,4"]
a, b = ejt("simulate", iiwa, *gains, *run, *sat), mujoco(*gains, *run, *sat)
assert max(a["saturated_time"]) > 0, "the saturation case should saturate"
same_updates(a, b, "iiwa saturated at 2 kHz")
# The seed arm in SciPy: medium stiffness, the seed's medium gains, 1 kHz with one sample of delay.
seed_run = ["--stiffness", "2100,4500,1500", "--kp", "200", "--kd", "150", "--beta", "0.3",
            "--q0=-pi/2,0,0", "--qd=pi/4,0,pi/2", "--period", "3", "--duration", "12",
            "--control-rate", "1000", "--delay", "1"]
same_updates(ejt("simulate", seed, *seed_run), scipy_ref(*seed_run), "seed arm, 1 kHz delay 1")

# 2. check's verdict against the sampled simulation. Near rest (a small move), so that the
# linearisation holds; the error at late updates grows where ρ_sampled > 1, decays where < 1.
small = ["--q0=0.8,-0.4,0.5,-0.6,0.4,-0.5,0.29", "--qd=0.8,-0.4,0.5,-0.6,0.4,-0.5,0.3"]
c = ejt("check", iiwa, *gains, small[1], "--alpha", "60", "--control-rate", "1000", "--delay", "1")["sampled"]
assert not c["stable"] and c["rho"] > 1 and c["min_rate"] is not None, c
above, below = 1.3 * c["min_rate"], 0.7 * c["min_rate"]
print(f"check: ρ_sampled {c['rho']:.6f} at 1 kHz (unstable), lowest stable rate {c['min_rate']:.0f} Hz")

def trend(rate):
    r = mujoco(*gains, "--period", "1.5", *small, "--duration", "15", "--torque-limit", "1e6",
               "--control-rate", repr(rate), "--delay", "1")
    e = [u["error"] for u in r["updates"]]
    return e[-1] / min(e[2:5]), e

for rate, expect_stable in ((1000.0, False), (below, False), (above, True)):
    verdict = ejt("check", iiwa, *gains, small[1], "--alpha", "60", "--control-rate", repr(rate), "--delay", "1")["sampled"]
    assert verdict["stable"] == expect_stable, (rate, verdict)
    growth, e = trend(rate)
    print(f"  {rate:.0f} Hz: check says {'stable' if verdict['stable'] else 'unstable'} (ρ {verdict['rho']:.6f}); "
          f"MuJoCo late error / early error {growth:.3g}")
    assert (growth < 1.0) == expect_stable, (rate, e)
print("sampled_reference: ok")
PY
