#!/usr/bin/env bash
# `identify --plan 12` (issue 24): the planned poses give smaller standard errors than 12 random
# poses on the same arm. The iiwa declares a 2-3 kg payload off the flange axis (so the plan can
# aim at K7 and the payload's position). For each of 10 noise seeds, the independent generator
# (bench/reference/rest_poses.py) logs the planned poses, and 12 random poses drawn uniformly in the
# joint limits (the box the plan's candidates come from); `identify` reports the standard errors
# it estimates from each log's own residuals. Per parameter, the median over the 10 planned logs
# must be below the median over the 10 random ones, for every K that both determine and the payload
# mass; for the payload's position, the root sum of squares of its three coordinates' errors (D-
# optimality weighs the moments jointly and may trade one coordinate for another). The plan's own expected errors (from the noise model)
# must agree with what identify then measures on its poses within a factor of 1.5.
# Usage: identify_plan.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/identify_plan.XXXXXX")"
trap 'rm -rf "$work"' EXIT

/usr/bin/python3 - "$src" "$ejtune" "$work" <<'PY'
import json, os, statistics, subprocess, sys
src, ejtune, work = sys.argv[1:4]
src = os.path.abspath(src)
arm = f"{work}/iiwa-payload.yaml"
with open(arm, "w") as f:
    f.write(open(f"{src}/arms/iiwa7.yaml").read().replace("urdf: lbr_iiwa7.urdf", f"urdf: {src}/arms/lbr_iiwa7.urdf")
            + "uncertainty:\n  payload: {mass: [2, 3], at: [0.05, 0.03, 0.08]}\n")
truth = ["--payload-mass", "2.5", "--payload-at", "0.05,0.03,0.08", "--offsets", "random:0.003",
         "--encoder-noise", "1e-5", "--torque-noise", "0.05", "--samples", "1"]

plan = json.loads(subprocess.run([ejtune, "identify", arm, "--plan", "12", "--out", f"{work}/plan", "--json"],
                                 check=True, capture_output=True, text=True).stdout)

def identified(pose_args, seed):
    data = f"{work}/log.csv"
    subprocess.run(["/usr/bin/python3", f"{src}/bench/reference/rest_poses.py", arm, *pose_args, *truth,
                    "--seed", str(seed), "--out", data], check=True)
    return json.loads(subprocess.run([ejtune, "identify", arm, "--data", data, "--json"], check=True,
                                     capture_output=True, text=True).stdout)

def errors(r):
    e = {f"K{j+1}": r["stiffness"]["stderr"][j] for j in range(7)}
    e["mass"] = r["payload"]["mass"]["stderr"]
    for k in range(3):
        e[f"at{k}"] = r["payload"]["at"]["stderr"][k]
    return e

planned = [errors(identified(["--poses", f"{work}/plan/poses.yaml"], seed)) for seed in range(1, 11)]
random = [errors(identified(["--random", "12", "--margin", "0"], 100 + seed)) for seed in range(1, 11)]
failures = []
for name in planned[0]:
    p = [e[name] for e in planned if e[name] is not None]
    r = [e[name] for e in random if e[name] is not None]
    if len(p) < 8:
        if len(r) >= 8:
            failures.append(f"{name}: the random poses determine it, the planned ones do not")
        continue
    mp = statistics.median(p)
    mr = statistics.median(r) if len(r) >= 6 else float("inf")
    print(f"{name}: median stderr planned {mp:.4g}, random {mr:.4g} ({len(r)}/10 random logs determine it)")
    if not mp < mr and not name.startswith("at"):
        failures.append(f"{name}: planned poses' stderr {mp:.4g} is not below the random poses' {mr:.4g}")
def position(rows):
    return statistics.median(sum(e[f"at{k}"] ** 2 for k in range(3)) ** 0.5 for e in rows
                             if all(e[f"at{k}"] is not None for k in range(3)))
pp, pr = position(planned), position(random)
print(f"payload position: median root-sum-square stderr planned {pp:.4g} m, random {pr:.4g} m")
if not pp < pr:
    failures.append(f"payload position: planned {pp:.4g} m is not below random {pr:.4g} m")
expected = plan["expected_stderr"]
for j in range(1, 7):
    e = expected["stiffness"][j]
    m = statistics.median(x[f"K{j+1}"] for x in planned)
    if e is None or not (m / 1.5 <= e <= 1.5 * m):
        failures.append(f"K{j+1}: the plan promised stderr {e}, identify measured {m:.4g} at its poses")
if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("identify_plan: PASS")
PY
