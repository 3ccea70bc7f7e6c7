#!/usr/bin/env bash
# ejtune tune on the seed arm, medium stiffness, strict (issue 5, done-when): gains that satisfy
# (a)–(d) with the certified α and reach 1e-3 rad on the seed scenario (SPEC §7) at least 4×
# sooner than the seed's own medium gains, and converge on the held-out pairs — all judged by
# the independent SciPy simulator bench/reference/elastic_arm.py, not by ejtune's own.
# Also: the gains file round-trips through `ejtune verify --gains`.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/tune_medium.XXXXXX")"
trap 'rm -rf "$work"' EXIT
K=2100,4500,1500

"$ejtune" tune "$arm" --stiffness $K --mode strict --json --out "$work/tuned" > "$work/tune.json" 2> "$work/tune.err" \
  || { echo "FAIL: tune exited $?"; tail -5 "$work/tune.err"; exit 1; }
"$ejtune" verify "$arm" --stiffness $K --gains "$work/tuned/gains.yaml" --json > "$work/verify.json"

/usr/bin/python3 - "$src" "$arm" "$K" "$work" <<'PY'
import json, sys, yaml
sys.path.insert(0, f"{sys.argv[1]}/tests/cli/lib")
from scipy_reference import SEED_Q0, SEED_QD, Reference  # noqa: E402
src, arm, K, work = sys.argv[1:5]
reference = Reference(src, arm, K)
tune = json.load(open(f"{work}/tune.json"))
verify = json.load(open(f"{work}/verify.json"))
g = tune["gains"]
seed = reference.run([200] * 3, [150] * 3, 0.3, 3.0, 0.0, SEED_Q0, SEED_QD, 45.0)
assert seed["converged"], "the seed's medium gains converge within 45 s (SPEC §7 saw ~7 updates by 30 s)"
t_seed = seed["convergence_time"]

# The conditions, from the inequalities themselves, with the certified upper value of α.
c = tune["conditions"]
assert tune["mode"] == "strict" and tune["feasible"] is True
assert c["alpha_bracket"]["certified"] is True, c["alpha_bracket"]
alpha = c["alpha_bracket"]["upper"]
assert abs(c["alpha"] - alpha) == 0.0
k_min = min(float(x) for x in K.split(","))
gamma, beta = g["gamma"], g["beta"]
assert k_min > gamma * alpha, "(a)"
assert min(g["kp"]) > alpha, "(b)"
assert gamma > 2, "(c)"
assert 0 < beta < (gamma - 2) / (2 * gamma), "(d)"
assert c["all_hold"] is True and all(c["conditions"][k]["holds"] for k in "abcd")

# The seed scenario in the independent simulator.
mine = tune["verification"]["per_scenario"][0]
assert mine["held_out"] is False and mine["converged"]
run = reference.tuned(g, SEED_Q0, SEED_QD, mine["convergence_time"])
assert run["converged"], run
t_tuned = run["convergence_time"]
print(f"seed scenario: seed gains {t_seed:.3f} s, tuned {t_tuned:.3f} s (ejtune {mine['convergence_time']:.3f} s), "
      f"{t_seed / t_tuned:.2f}x; peak torque {[round(x) for x in run['peak_torque']]} Nm")
assert t_tuned * 4 <= t_seed, f"not 4x sooner: {t_tuned} vs {t_seed}"

# Held-out pairs (drawn with another seed, never seen by the tuner), in the reference too.
held = yaml.safe_load(open(f"{work}/tuned/held_out.yaml"))
entries = [e for e in tune["verification"]["per_scenario"] if e["held_out"]]
assert len(held) == len(entries) == 100  # the default held-out workspace sample (SPEC §5)
for h, e in list(zip(held, entries))[:4]:  # the reference on four of them (tune_workspace.sh: twenty of its own)
    assert max(abs(a - b) for a, b in zip(h["qd"], e["qd"])) < 1e-12
    assert e["converged"], e
    r = reference.tuned(g, h["q0"], h["qd"], e["convergence_time"])
    assert r["converged"], (h, r["final"])
    print(f"held-out {[round(x, 3) for x in h['q0']]} -> {[round(x, 3) for x in h['qd']]}: reference "
          f"{r['convergence_time']:.3f} s (ejtune {e['convergence_time']:.3f} s)")

# `verify --gains` reads what `tune --out` wrote and finds the same t_c on the seed scenario.
assert verify["scenarios"] == 1 and verify["converged"] == 1
assert abs(verify["per_scenario"][0]["convergence_time"] - mine["convergence_time"]) < 1e-6
print("tune_medium: ok")
PY
