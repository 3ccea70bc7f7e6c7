#!/usr/bin/env bash
# ejtune check on the seed's medium and high cases (SPEC §7): the JSON of SPEC §8, the conditions'
# verdicts, and the numbers the issue derives by hand (γ_max = 1500/α ≈ 4.419, ρ_local ≈ 0.863,
# ρ_bound = 1 for medium; ρ_bound = 17.45/17.55 for high).
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
alpha=339.4365   # SPEC §1: 339.44, straight up

medium=$("$ejtune" check "$arm" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 --gamma 5 \
  --alpha $alpha --qd=pi/4,0,pi/2 --q0=-pi/2,0,0 --json)
high=$("$ejtune" check "$arm" --kp 600,500,400 --kd 200 --beta 0.47 --gamma 35 --alpha $alpha --json)

/usr/bin/python3 - "$medium" "$high" "$alpha" <<'PY'
import json, math, sys
medium, high, alpha = json.loads(sys.argv[1]), json.loads(sys.argv[2]), float(sys.argv[3])

def near(x, y, tol, what):
    assert abs(x - y) <= tol, f"{what}: {x} vs {y}"

for d in (medium, high):
    for k in ("conditions", "all_hold", "alpha", "gamma_max", "beta_max", "rho_bound"):
        assert k in d, k
    for c in "abcd":
        for k in ("holds", "lhs", "rhs"):
            assert k in d["conditions"][c], (c, k)

c = medium["conditions"]
assert [c[k]["holds"] for k in "abcd"] == [False, False, True, False], c
assert medium["all_hold"] is False
near(medium["gamma_max"], 4.419, 5e-4, "gamma_max")
near(medium["gamma_max"], 1500 / alpha, 1e-9, "gamma_max closed form")
gm = 1500 / alpha
near(medium["beta_max"], (gm - 2) / (2 * gm), 1e-9, "beta_max")
assert medium["rho_bound"] == 1.0 and medium["guarantee"] is False
st = medium["static"]
near(st["rho_local"], 0.863, 5e-4, "rho_local")
its = st["iterations"]
assert len(its) >= 2 and all(k in its[0] for k in ("q", "u", "theta_d", "error"))
assert its[-1]["error"] < its[0]["error"] and st["converged"] is True
assert all(i["unique_proven"] and i["stable"] for i in its)

assert high["all_hold"] is True and "static" not in high
near(high["rho_bound"], (35 * 0.47 + 1) / (35 - 1 - 35 * 0.47), 1e-12, "rho_bound high")
near(high["gamma_max"], 13500 / alpha, 1e-9, "gamma_max high")
assert high["global_gain"]["contracts_proven"] is True
print("check_seed: ok")
PY
