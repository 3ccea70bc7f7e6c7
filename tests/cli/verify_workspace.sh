#!/usr/bin/env bash
# verify over a workspace box (SPEC §5, §8): `--workspace FILE` alone runs 100 pairs drawn inside
# the box, `--random N` adds the same "workspace" object; its counts and quantiles are recomputed
# here from the per-scenario entries, the failure bound from its closed form (0 failures: 1 − 0.05^(1/N))
# or by inverting the binomial law; a bad workspace file is exit 2 naming the file, line and field.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/verify_workspace.XXXXXX")"
trap 'rm -rf "$work"' EXIT
printf 'q0: [[-1, 1], [0, 0.5], [-1, 1]]\nqd: [[0, 1.5], [-0.2, 0.2], [0, 0]]\n' > "$work/box.yaml"
printf 'q0: [[-1, 1], [0, 0.5], [-1, 1]]\nqd: [[0, 1.5], [-0.2, 0.2], [0]]\n' > "$work/bad.yaml"
gains=(--stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 --period 3)

"$ejtune" verify "$arm" "${gains[@]}" --workspace "$work/box.yaml" --json --out "$work/box" > "$work/box.json" 2>/dev/null
"$ejtune" verify "$arm" "${gains[@]}" --random 30 --seed 4 --json > "$work/random.json" 2>/dev/null
set +e
"$ejtune" verify "$arm" "${gains[@]}" --workspace "$work/bad.yaml" --out "$work/bad" > "$work/bad.out" 2> "$work/bad.err"
rc=$?
set -e
[[ $rc -eq 2 ]] || { echo "FAIL: a bad workspace file exited $rc"; exit 1; }
grep -qF "bad.yaml:2" "$work/bad.err" && grep -qF "qd[2]" "$work/bad.err" || { echo "FAIL: $(cat "$work/bad.err")"; exit 1; }
[[ ! -e "$work/bad" ]] || { echo "FAIL: --out created on bad input"; exit 1; }

/usr/bin/python3 - "$work" <<'PY'
import json, math, sys
import numpy as np
from scipy.stats import beta as beta_dist
work = sys.argv[1]
for name, n, lo, hi in [("box", 100, [[-1, 1], [0, 0.5], [-1, 1]], [[0, 1.5], [-0.2, 0.2], [0, 0]]),
                        ("random", 30, [[-math.pi, math.pi]] * 3, [[-math.pi, math.pi]] * 3)]:
    j = json.load(open(f"{work}/{name}.json"))
    w, per = j["workspace"], j["per_scenario"]
    assert w["pairs"] == len(per) == n, (w, len(per))
    for e in per:
        assert all(a <= x <= b for x, (a, b) in zip(e["q0"], lo)), e["q0"]
        assert all(a <= x <= b for x, (a, b) in zip(e["qd"], hi)), e["qd"]
    k = sum(e["converged"] for e in per)
    assert w["converged"] == k
    times = [e["convergence_time"] if e["converged"] else math.inf for e in per]
    for key, q in [("median_time", 50), ("p90_time", 90), ("worst_time", 100)]:
        want = float(np.percentile(times, q)) if math.isfinite(np.percentile(times, q)) else None
        assert (w[key] is None and want is None) or abs(w[key] - want) < 1e-9, (key, w[key], want)
    # Clopper–Pearson one-sided 95 %: the 0.95 quantile of Beta(f + 1, n − f), f failures.
    f = n - k
    bound = 1.0 if f == n else float(beta_dist.ppf(0.95, f + 1, n - f))
    assert abs(w["failure_bound_95"] - bound) < 1e-9, (w["failure_bound_95"], bound)
    print(f"{name}: {k}/{n} converged, bound {bound:.4f}, median {w['median_time']}")
assert json.load(open(f"{work}/box/verification.json"))["workspace"]["source"].endswith("box.yaml")
print("verify_workspace: ok")
PY
