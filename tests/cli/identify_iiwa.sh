#!/usr/bin/env bash
# `ejtune identify` (issue 24) on data it did not make: bench/reference/rest_poses.py, which shares
# no code with ejtune's model (its own URDF kinematics and virtual-work gravity), logs the iiwa at
# rest with a known truth — stiffness within ±10 % of the arm file's, encoder offsets of up to
# 3 mrad, a 2.5-kg payload 5.8 cm off the flange axis, 1e-5 rad encoder noise and 0.05 Nm torque
# noise, 100 samples per pose (0.1 s at 1 kHz), 20 random rest poses inside the limits.
#  1. One log (seed 1): every determined K within 1 %, K1 (the vertical first axis carries no
#     gravity load) undetermined and null, the payload mass within 0.05 kg and its centre of mass
#     within 1 cm, and each 95 % interval holding the truth.
#  2. The intervals are calibrated: over 30 logs (seeds 1-30) the share of 95 % intervals that hold
#     the truth is within [0.90, 0.99] (510 intervals: a binomial 95 % band is about ±0.02). A
#     single log's 17 intervals all hold with probability about 0.95^17 = 0.42 (6 of seeds 1-15
#     do, seed 7 misses K3 by 2.7 standard errors), which is why (1) is one pinned log, the first
#     seed, and (2) is the statistical check.
#  3. The written arm.yaml is an arm file the other jobs take as it is: alpha, check, simulate and
#     region run on it (tune too, README: 12 min, too long for the suite), and its stiffness and uncertainty block are the identified ones.
#  4. Underdetermined data: poses that differ only in joint 1 leave every K undetermined (null,
#     named), not a number.
# Usage: identify_iiwa.sh EJTUNE SOURCE_DIR
set -euo pipefail
ejtune="$1"; src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/identify_iiwa.XXXXXX")"
trap 'rm -rf "$work"' EXIT

/usr/bin/python3 - "$src" "$ejtune" "$work" <<'PY'
import json, subprocess, sys
import yaml
src, ejtune, work = sys.argv[1:4]
arm = f"{src}/arms/iiwa7.yaml"
gen = ["/usr/bin/python3", f"{src}/bench/reference/rest_poses.py", arm, "--random", "20",
       "--payload-mass", "2.5", "--payload-at", "0.05,0.03,0.08", "--offsets", "random:0.003",
       "--stiffness-scale", "random:0.1", "--samples", "100", "--encoder-noise", "1e-5", "--torque-noise", "0.05"]
failures = []

def log(seed, extra=()):
    data, truth = f"{work}/log{seed}.csv", f"{work}/truth{seed}.json"
    subprocess.run(gen + ["--seed", str(seed), "--out", data, "--truth", truth, *extra], check=True)
    return data, json.load(open(truth))

def identify(data, *extra):
    out = subprocess.run([ejtune, "identify", arm, "--data", data, "--json", *extra], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"FAIL: identify exited {out.returncode}: {out.stderr}")
    return json.loads(out.stdout)

def intervals(r, t):
    """(name, holds, relative or absolute error) for every determined parameter."""
    rows = []
    for j in range(7):
        if r["stiffness"]["value"][j] is not None:
            lo, hi = r["stiffness"]["interval"][j]
            rows.append((f"K{j+1}", lo <= t["stiffness"][j] <= hi, abs(r["stiffness"]["value"][j] / t["stiffness"][j] - 1)))
        if r["offset"]["value"][j] is not None:
            lo, hi = r["offset"]["interval"][j]
            rows.append((f"o{j+1}", lo <= t["offset"][j] <= hi, abs(r["offset"]["value"][j] - t["offset"][j])))
    lo, hi = r["payload"]["mass"]["interval"]
    rows.append(("mass", lo <= t["payload_mass"] <= hi, abs(r["payload"]["mass"]["value"] - t["payload_mass"])))
    for k in range(3):
        lo, hi = r["payload"]["at"]["interval"][k]
        rows.append((f"at{k}", lo <= t["payload_at"][k] <= hi, abs(r["payload"]["at"]["value"][k] - t["payload_at"][k])))
    return rows

# 1. The pinned log.
data, truth = log(1)
out_dir = f"{work}/out"
r = identify(data, "--out", out_dir)
if r["undetermined"] != ["K1"] or r["stiffness"]["value"][0] is not None or r["stiffness"]["interval"][0] is not None:
    failures.append(f"K1 should be the only undetermined parameter, and null: {r['undetermined']}")
for name, holds, err in intervals(r, truth):
    if not holds:
        failures.append(f"{name}: the 95 % interval misses the truth")
    if name.startswith("K") and err > 0.01:
        failures.append(f"{name}: {100*err:.2f} % off (more than 1 %)")
    if name == "mass" and err > 0.05:
        failures.append(f"payload mass {err:.3f} kg off (more than 0.05)")
com = [row for row in intervals(r, truth) if row[0].startswith("at")]
com_error = sum(e * e for _, _, e in com) ** 0.5
if com_error > 0.01:
    failures.append(f"payload centre of mass {100*com_error:.2f} cm off (more than 1 cm)")
worst_k = max(e for n, _, e in intervals(r, truth) if n.startswith("K"))
print(f"pinned log: K worst {100*worst_k:.3f} %, mass {abs(r['payload']['mass']['value'] - 2.5):.4f} kg, "
      f"com {1000*com_error:.2f} mm, condition {r['condition_number']:.3g}")

# 2. Calibration over 30 logs.
held = total = 0
for seed in range(1, 31):
    d, t = log(seed)
    rows = intervals(identify(d), t)
    held += sum(1 for _, h, _ in rows if h)
    total += len(rows)
share = held / total
print(f"coverage: {held}/{total} = {share:.3f} of the 95 % intervals hold the truth")
if not 0.90 <= share <= 0.99:
    failures.append(f"coverage {share:.3f} outside [0.90, 0.99]: the intervals are not 95 % ones")

# 3. The written arm file.
written = yaml.safe_load(open(f"{out_dir}/arm.yaml"))
for j in range(1, 7):
    if abs(written["joints"]["stiffness"][j] / r["stiffness"]["value"][j] - 1) > 1e-9:
        failures.append(f"arm.yaml K{j+1} is not the identified one")
if abs(written["joints"]["stiffness"][0] - 15000) > 1e-9:
    failures.append("arm.yaml should keep the arm file's K1 (undetermined)")
lo, hi = written["uncertainty"]["payload"]["mass"]
if abs(lo - r["payload"]["mass"]["interval"][0]) > 1e-9 or abs(hi - r["payload"]["mass"]["interval"][1]) > 1e-9:
    failures.append("arm.yaml's payload range is not the 95 % interval")
for job in (["alpha", "--method", "sampling", "--samples", "500"],
            ["check", "--kp", "15000,15000,10000,10000,7500,5000,5000", "--kd", "600", "--beta", "0.3", "--no-global"],
            ["simulate", "--kp", "15000,15000,10000,10000,7500,5000,5000", "--kd", "600", "--beta", "0.3",
             "--q0=0,0.3,0,-1.2,0,0.6,0", "--qd=0.5,0,0,-1,0,0.5,0", "--duration", "4"],
            ["region", "--x", "kp_scale:0.5:2", "--y", "kd_scale:0.5:2", "--kp", "620,500,210,250,165,112,121",
             "--kd", "346,361,236,255,170,99,103", "--beta", "0.0227", "--q0=0,0.3,0,-1.2,0,0.6,0",
             "--qd=0.5,0,0,-1,0,0.5,0", "--resolution", "4", "--coarse", "2", "--duration", "4",
             "--out", f"{work}/region"]):
    run = subprocess.run([ejtune, job[0], f"{out_dir}/arm.yaml", *job[1:], "--json"], capture_output=True, text=True)
    if run.returncode != 0:
        failures.append(f"{job[0]} on the written arm.yaml exited {run.returncode}: {run.stderr.strip()[:200]}")
for name in ("identification.json", "report.html", "report.md", "identify-torque.svg", "identify-residuals.svg"):
    try:
        open(f"{out_dir}/{name}").close()
    except OSError:
        failures.append(f"--out has no {name}")

# 4. Poses that differ only in joint 1.
d, t = log(40, ["--hold", "2:0.6,3:0.3,4:-1.1,5:0.4,6:0.8,7:-0.2"])
u = identify(d)
for j in range(7):
    if u["stiffness"]["value"][j] is not None or f"K{j+1}" not in u["undetermined"]:
        failures.append(f"joint-1-only poses: K{j+1} should be undetermined, got {u['stiffness']['value'][j]}")
print("joint-1-only poses: undetermined", u["undetermined"])

if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("identify_iiwa: PASS")
PY
