#!/usr/bin/env bash
# ejtune check without --alpha computes the certified α bracket and runs the conditions on its upper
# end (the safe side). Oracle: the seed arm's α in closed form, the spectral norm of ∂g/∂q straight
# up (SPEC §1: 339.44), and γ_max = λ_min(K)/upper.
set -euo pipefail
ejtune="$1"; src="$2"
out=$("$ejtune" check "$src/arms/seed-3r.yaml" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 \
  --gamma 5 --qd=pi/4,0,pi/2 --json)
/usr/bin/python3 - "$out" <<'PY'
import json, sys
import numpy as np
d = json.loads(sys.argv[1])
A = np.array([17.5, 8.75, 2.5])          # m_j l_j/2 + l_j Σ_{i>j} m_i for 10, 7.5, 5 kg, 1 m links
G = -9.81 * np.array([[A[max(k, m):].sum() for m in range(3)] for k in range(3)])
alpha = np.abs(np.linalg.eigvalsh(G)).max()
b = d["alpha_bracket"]
assert b["source"] == "computed" and b["certified"] is True, b
assert b["lower"] <= alpha * (1 + 1e-12) and b["upper"] >= alpha * (1 - 1e-12), (b, alpha)
assert d["alpha"] == b["upper"], "the conditions must use the upper end"
assert abs(d["alpha"] - 339.44) < 0.002 * 339.44
assert abs(d["gamma_max"] - 1500 / b["upper"]) < 1e-9
assert [d["conditions"][c]["holds"] for c in "abcd"] == [False, False, True, False]
assert d["rho_bound"] == 1.0 and abs(d["static"]["rho_local"] - 0.863) < 5e-4
print("check_alpha_computed: ok, alpha =", d["alpha"], "closed form", alpha)
PY
