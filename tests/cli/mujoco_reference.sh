#!/usr/bin/env bash
# The MuJoCo reference for URDF arms (bench/reference/mujoco_elastic.cpp, driven by
# bench/reference/mujoco_reference.py) validated, then used to check `ejtune simulate` on the iiwa:
#   1 the import: MuJoCo's joint order is the URDF chain, the fixed tool joint is fused (seed: 3
#     moving bodies), the iiwa's joint limits were imported and are zeroed; a URDF with limits,
#     damping and friction gives the very same closed loop as the clean one;
#   2 MuJoCo's M(q), g(q) and c(q, q̇) + g(q) for arms/seed-3r.urdf against the planar closed form
#     of bench/reference/elastic_arm.py (Lagrangian, explicit Jacobians) at 20 random (q, q̇);
#   3 closed loop, seed arm through arms/seed-3r-urdf.yaml against the SciPy reference on
#     arms/seed-3r.yaml ("high", "medium" with a 1.2 s ramp, "high" with spring damping and link
#     and motor friction): per-update error to 1e-6 relative (two different dynamics codes and
#     integrators: this validates the reference);
#   4 the iiwa (arms/iiwa7.yaml) with textbook gains (K_P = K, K_D = 2√(K_P B/β), β = 0.3,
#     T = 1.5 s, ramp 0.5 s) against `ejtune simulate --json`: same updates, per-update error to
#     1e-6 relative (+1e-9 rad), final q to 1e-7 rad, the peaks to 1e-3; once more with a torque
#     limit that saturates joints 2, 4 and 6 (demanded and applied peaks, time saturated);
#   5 the speed-limited ramp (SPEC §2) of the reference: each iteration's ramp length is
#     max(S, 1.5 max_j |θ_d − θ|_j / V_j) from its own update records; against ejtune when
#     `ejtune simulate` has --ramp-speed;
#   6 the `either` trigger on the seed URDF with dissipation: velocity updates at ‖θ̇‖₂ = thr
#     (located), after the minimum dwell, timer ones at T; ejtune's iterations (tested at its step
#     ends) no more than 10 ms longer.
# The binary is built by bench/CMakeLists.txt where libmujoco-dev is installed (install-deps.sh
# installs it), so a missing binary is a failure, not a skip.
# Usage: mujoco_reference.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
MJ="${MUJOCO_ELASTIC:-$(dirname "$EJTUNE")/bench/mujoco_elastic}"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mujoco_reference.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
[ -x "$MJ" ] || { echo "FAIL: $MJ not built (install libmujoco-dev: scripts/install-deps.sh, then re-run cmake)"; exit 1; }
export MUJOCO_ELASTIC="$MJ"

"$PY" - "$SRC" "$MJ" "$EJTUNE" "$WORK" <<'EOF'
import json, math, subprocess, sys
import numpy as np
import yaml

src, mj, ejtune, work = sys.argv[1:5]
sys.path.insert(0, f"{src}/bench/reference")
import elastic_arm

DRIVER = [sys.executable, f"{src}/bench/reference/mujoco_reference.py"]
vec = lambda v: ",".join(repr(float(x)) for x in v)
ok = True

def check(label, value, limit):
    global ok
    good = value <= limit
    ok &= good
    print("  %-44s %.2e  (limit %.0e)%s" % (label, value, limit, "" if good else "  FAIL"))

def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        print("FAIL: %s exited %d\n%s" % (" ".join(cmd[:3]), out.returncode, out.stderr))
        sys.exit(1)
    return json.loads(out.stdout)

# 1 -----------------------------------------------------------------------------------------
print("1 import")
seed = run([mj, "--urdf", f"{src}/arms/seed-3r.urdf", "--info"])
assert seed["joints"] == ["joint_1", "joint_2", "joint_3"], seed["joints"]
assert [b["name"] for b in seed["bodies"]] == ["world", "link_1", "link_2", "link_3"], seed["bodies"]
iiwa = run([mj, "--urdf", f"{src}/arms/lbr_iiwa7.urdf", "--info"])
assert iiwa["joints"] == ["joint_%d" % i for i in range(1, 8)], iiwa["joints"]
imp = iiwa["import"]
assert imp["limited_joints"] == 7 and imp["zeroed"], imp
assert imp["max_damping"] == imp["max_frictionloss"] == imp["max_armature"] == imp["max_stiffness"] == 0, imp
print("  seed: joints %s, bodies %s; iiwa: %d joints, %d limits zeroed"
      % (seed["joints"], [b["name"] for b in seed["bodies"]], len(iiwa["joints"]), imp["limited_joints"]))
# The seed URDF with joint limits (±0.5 rad: the move below leaves them), damping and friction:
# MuJoCo imports them, the reference zeroes them, the run is the same to the last bit.
text = open(f"{src}/arms/seed-3r.urdf").read()
dirty = text.replace('type="continuous">', 'type="revolute">').replace(
    '<axis xyz="0 -1 0"/>', '<axis xyz="0 -1 0"/><limit effort="100" lower="-0.5" upper="0.5" velocity="1"/>'
    '<dynamics damping="3" friction="2"/>')
assert dirty.count("<dynamics") == 3
open(f"{work}/dirty-3r.urdf", "w").write(dirty)
info = run([mj, "--urdf", f"{work}/dirty-3r.urdf", "--info"])["import"]
assert info["limited_joints"] == 3 and info["max_damping"] == 3 and info["max_frictionloss"] == 2, info
loop = ["--stiffness", "14210,29800,13500", "--rotor-inertia", "1", "--kp", "600,500,400", "--kd", "200",
        "--beta", "0.47", "--q0=-pi/2,0,0", "--qd=pi/4,0,pi/2", "--period", "3", "--duration", "6"]
clean_run = run([mj, "--urdf", f"{src}/arms/seed-3r.urdf"] + loop)
dirty_run = run([mj, "--urdf", f"{work}/dirty-3r.urdf"] + loop)
assert clean_run["updates"] == dirty_run["updates"] and clean_run["final"] == dirty_run["final"]
print("  imported limits, damping 3, friction 2 zeroed: the closed loop is bit-identical")

# 2 -----------------------------------------------------------------------------------------
print("2 seed arm: MuJoCo's M, g, c + g against the planar closed form (20 random q, q̇)")
arm = elastic_arm.PlanarArm.from_yaml(f"{src}/arms/seed-3r.yaml")
rng = np.random.default_rng(2026)
Q, V = rng.uniform(-math.pi, math.pi, (20, 3)), rng.uniform(-3, 3, (20, 3))
ev = run([mj, "--urdf", f"{src}/arms/seed-3r.urdf", "--eval", ";".join(vec(q) for q in Q),
          "--eval-qdot", ";".join(vec(v) for v in V)])["evaluations"]
g_scale = np.linalg.norm(arm.gravity_vector(np.zeros(3)))  # the largest gravity torque (arm level)
wm = wg = wc = 0.0
for e, q, v in zip(ev, Q, V):
    M, c, g = arm.dynamics_terms(q, v)
    wm = max(wm, np.linalg.norm(np.array(e["M"]) - M) / np.linalg.norm(M))
    wg = max(wg, np.linalg.norm(np.array(e["g"]) - arm.gravity_vector(q)) / g_scale)
    wc = max(wc, np.linalg.norm(np.array(e["bias"]) - (c + g)) / np.linalg.norm(c + g))
check("M(q): ‖ΔM‖_F / ‖M‖_F", wm, 1e-12)
check("g(q): ‖Δg‖ / ‖g(0)‖", wg, 1e-12)
check("c + g: ‖Δ‖ / ‖c + g‖", wc, 1e-12)

# 3 -----------------------------------------------------------------------------------------
def compare(name, a, b, rel, floor, limit_q, peaks=None, scale_first=False):
    """a: the MuJoCo reference, b: the peer (SciPy or ejtune). Update errors must agree to
    rel·error + floor: the last updates of a fast-converging run sit at 1e-9 rad, where the
    integrators' absolute tolerances, not the models, decide the digits. scale_first: rel·e_1
    instead (an absolute error made early is carried by every later, smaller update error)."""
    global ok
    ea, eb = [u["error"] for u in a["updates"]], [u["error"] for u in b["updates"]]
    ta, tb = [u["time"] for u in a["updates"]], [u["time"] for u in b["updates"]]
    if len(ea) != len(eb) or not ea or max(abs(x - y) for x, y in zip(ta, tb)) > 1e-9:
        print("FAIL %s: update times %s vs %s" % (name, ta, tb))
        sys.exit(1)
    if a["diverged"] or b["diverged"] or a["converged"] != b["converged"]:
        print("FAIL %s: converged %s/%s diverged %s/%s" % (name, a["converged"], b["converged"],
                                                          a["diverged"], b["diverged"]))
        ok = False
    print("  %s: %d updates, errors %s" % (name, len(ea), ["%.3g" % x for x in ea]))
    big = [(x, y) for x, y in zip(ea, eb) if y > 1e3 * floor]
    worst_rel = max(abs(x - y) / y for x, y in big) if big else 0.0
    worst_abs = max(abs(x - y) for x, y in zip(ea, eb))
    print("  %-44s %.2e relative (updates with error > %.0e), %.2e rad absolute"
          % (name + ": per-update error", worst_rel, 1e3 * floor, worst_abs))
    if scale_first:
        check(name + ": max |Δe| / (%.0e·e_1 + %.0e)" % (rel, floor),
              max(abs(x - y) / (rel * eb[0] + floor) for x, y in zip(ea, eb)), 1.0)
    else:
        check(name + ": max |Δe| / (%.0e·e + %.0e)" % (rel, floor),
              max(abs(x - y) / (rel * y + floor) for x, y in zip(ea, eb)), 1.0)
    check(name + ": final q [rad]", max(abs(x - y) for x, y in zip(a["final"]["q"], b["final"]["q"])), limit_q)
    for key in peaks or []:
        check(name + ": " + key + ", relative",
              max(abs(x - y) / max(abs(y), 1e-9) for x, y in zip(a[key], b[key])), 1e-3)
    if a["converged"] and b["converged"]:
        print("  %-44s %.4f s vs %.4f s" % (name + ": convergence time", a["convergence_time"], b["convergence_time"]))

print("3 seed arm, closed loop: MuJoCo reference (URDF) against the SciPy reference (planar)")
start = ["--q0=-pi/2,0,0", "--qd=pi/4,0,pi/2"]
high = ["--kp", "600,500,400", "--kd", "200,200,200", "--beta", "0.47", "--period", "3"] + start
medium = ["--kp", "400", "--kd", "400", "--beta", "0.25", "--period", "2.5", "--ramp", "1.2"] + start
for name, flags, stiffness, duration in (("high", high, None, "12"),
                                         ("medium ramp", medium, "2100,4500,1500", "10")):
    kflag = ["--stiffness", stiffness] if stiffness else []
    a = run(DRIVER + [f"{src}/arms/seed-3r-urdf.yaml"] + flags + kflag + ["--duration", duration])
    b = run([sys.executable, f"{src}/bench/reference/elastic_arm.py", f"{src}/arms/seed-3r.yaml"] + flags + kflag +
            ["--duration", duration, "--rtol", "1e-11", "--atol", "1e-11"])
    compare("seed " + name, a, b, 1e-6, 1e-10, 1e-8, ["peak_torque"])
# Dissipation (SPEC §1): the seed URDF with the drive data of tests/data/damped-3r.yaml.
damped = f"{work}/damped-3r-urdf.yaml"
doc = yaml.safe_load(open(f"{src}/arms/seed-3r-urdf.yaml"))
doc["urdf"] = f"{src}/arms/seed-3r.urdf"
doc["joints"].update(damping=[30, 20, 10], link_friction=[8, 5, 3], motor_friction=[4, 3, 2])
yaml.safe_dump(doc, open(damped, "w"))
a = run(DRIVER + [damped] + high + ["--duration", "9"])
b = run([sys.executable, f"{src}/bench/reference/elastic_arm.py", f"{src}/tests/data/damped-3r.yaml"] + high +
        ["--duration", "9", "--rtol", "1e-11", "--atol", "1e-11"])
compare("seed damped", a, b, 1e-6, 1e-10, 1e-8, ["peak_torque"])

# 4 -----------------------------------------------------------------------------------------
print("4 iiwa: MuJoCo reference against `ejtune simulate` (textbook gains)")
iiwa_arm = f"{src}/arms/iiwa7.yaml"
K = np.array(yaml.safe_load(open(iiwa_arm))["joints"]["stiffness"], float)
B = np.array(yaml.safe_load(open(iiwa_arm))["joints"]["rotor_inertia"], float)
beta = 0.3
kp, kd = K, 2 * np.sqrt(K / beta * B)
q0 = [0.0, 0.3, 0.0, -1.2, 0.0, 0.6, 0.0]
qd = [0.8, -0.4, 0.5, -0.6, 0.4, -0.5, 0.3]
gains = ["--kp", vec(kp), "--kd", vec(kd), "--beta", repr(beta), "--period", "1.5", "--ramp", "0.5",
         f"--q0={vec(q0)}", f"--qd={vec(qd)}", "--duration", "8"]
tight = ["--rtol", "1e-11", "--atol", "1e-11"]
peaks = ["peak_torque", "peak_demanded_torque"]
# Every run names its torque limit: ejtune may default to the URDF's efforts (issue 11).
free = ["--torque-limit", "1e6"]
b = run([ejtune, "simulate", iiwa_arm] + gains + free + tight + ["--json"])
# The reference reads the same gains from a gains file as `tune --out` writes it
# (tests/cli/lib/mujoco_check.py, the helper for re-simulating tuned gains).
sys.path.insert(0, f"{src}/tests/cli/lib")
from mujoco_check import MujocoReference
gains_file = f"{work}/textbook-gains.yaml"
yaml.safe_dump({"kp": kp.tolist(), "kd": kd.tolist(), "beta": beta, "trigger": "timer", "period": 1.5,
                "threshold": 0.001, "min_dwell": 0.5, "ramp": 0.5}, open(gains_file, "w"))
a = MujocoReference(src, ejtune, iiwa_arm).run(q0, qd, 8.0, gains_file, free)
compare("iiwa", a, b, 1e-6, 1e-9, 1e-7, peaks)
# The same move with the motors saturating: joints 2, 4 and 6 need more than these limits. The
# reference locates every switch of the saturation (a kink of the right-hand side) and restarts
# there; ejtune's integrator steps over them, which leaves its update errors off by ~1e-5 of the
# first one (measured |Δe|/e_1: 2e-5 at rtol 1e-9, 9e-5 at 1e-11, 4e-7 at 1e-12, against the
# reference at 1e-13, itself within 3e-11 at its default 1e-11): hence the looser limit here.
demand = np.array(a["peak_demanded_torque"])
limit = np.round(np.where(np.arange(7) % 2 == 1, 0.6 * demand, 10 * demand + 10))
sat = ["--torque-limit", vec(limit)]
a = run(DRIVER + [iiwa_arm] + gains + sat)
b = run([ejtune, "simulate", iiwa_arm] + gains + sat + tight + ["--json"])
compare("iiwa saturated", a, b, 3e-4, 1e-9, 1e-6, peaks, scale_first=True)
applied = np.array(a["peak_torque"])
assert np.all(applied <= limit * (1 + 1e-12)), (applied, limit)
assert np.all(np.array(a["peak_demanded_torque"])[1::2] > limit[1::2]), "joints 2, 4, 6 should saturate"
assert a["saturated_time"][1] > 0 and a["saturated_time"][3] > 0 and a["saturated_time"][0] == 0, a["saturated_time"]
if "saturated_time" in b:
    check("iiwa saturated: saturated_time [s]", max(abs(x - y) for x, y in zip(a["saturated_time"], b["saturated_time"])), 2e-3)
print("  saturated time per joint [s]: %s" % ["%.3f" % x for x in a["saturated_time"]])

# 5 -----------------------------------------------------------------------------------------
print("5 speed-limited ramp (SPEC §2): S_i = max(S, 1.5 max_j |Δθ_j| / V_j)")
V = [0.8, 0.8, 1.0, 1.0, 1.5, 2.0, 2.0]
ramped = ["--ramp-speed", vec(V)]
a = run(DRIVER + [iiwa_arm] + gains + free + ramped)
worst = 0.0
for prev, u in zip(a["updates"], a["updates"][1:] + [None]):
    delta = np.abs(np.array(prev["theta_d"]) - np.array(prev["theta"]))
    expected = max(0.5, 1.5 * float(np.max(delta / np.array(V))))
    worst = max(worst, abs(prev["ramp"] - expected))
check("ramp length from the update records [s]", worst, 1e-12)
assert a["updates"][0]["ramp"] >= 0.5
help_text = subprocess.run([ejtune, "simulate", "--help"], capture_output=True, text=True).stdout
if "--ramp-speed" in help_text:
    b = run([ejtune, "simulate", iiwa_arm] + gains + free + ramped + tight + ["--json"])
    compare("iiwa ramp-speed", a, b, 1e-6, 1e-9, 1e-7, peaks)
else:
    print("  (ejtune simulate has no --ramp-speed yet: compared with itself only)")

# 6 -----------------------------------------------------------------------------------------
print("6 either trigger (T = 3 s, ‖θ̇‖₂ < 0.05 rad/s after a 0.5 s dwell), seed URDF with dissipation")
either = high + ["--trigger", "either", "--threshold", "0.05", "--min-dwell", "0.5", "--duration", "12"]
a = run(DRIVER + [damped] + either)
b = run([ejtune, "simulate", damped] + either + tight + ["--json"])
# The reference locates ‖θ̇‖₂ = thr; ejtune tests it at its step ends, so each of its iterations
# ends up to one of its steps (a few ms here) later.
prev = 0.0
by_velocity = 0
for u in a["updates"]:
    length = u["time"] - prev
    assert length >= 0.5 - 1e-12 and length <= 3 + 1e-9, (prev, u["time"])
    if length < 3 - 1e-9:
        by_velocity += 1
        assert abs(u["motor_speed"] - 0.05) <= 1e-6 * 0.05, u["motor_speed"]
    prev = u["time"]
assert by_velocity >= 3, by_velocity
assert len(a["updates"]) == len(b["updates"]), (len(a["updates"]), len(b["updates"]))
ta = np.diff([0.0] + [u["time"] for u in a["updates"]])
tb = np.diff([0.0] + [u["time"] for u in b["updates"]])
lag = tb - ta
print("  %d updates (%d by velocity, at ‖θ̇‖₂ = thr to 1e-6); ejtune's iterations longer by %.1f to %.1f ms"
      % (len(ta), by_velocity, 1e3 * lag.min(), 1e3 * lag.max()))
check("either: |iteration length ejtune − reference| [s]", float(np.max(np.abs(lag))), 1e-2)
check("either: first update error, relative",
      abs(a["updates"][0]["error"] - b["updates"][0]["error"]) / b["updates"][0]["error"], 1e-2)

print("mujoco_reference: %s" % ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
EOF
