#!/usr/bin/env bash
# Uncertainty from the command line (SPEC §5, §8, §9): alpha and check with --payload,
# --stiffness-tolerance, --mass-tolerance and the arm file's `uncertainty:` block. The truths are
# computed here with NumPy: the seed arm straight up with the payload at the tip,
# W_km = g0 Σ_{j≥max(k,m)} A_j with A_j = m_j l_j/2 + l_j (Σ_{i>j} m_i + m_p), α = λ_max(W).
# Every bad value exits 2, names the flag (or file, line and field) and writes nothing.
set -uo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# alpha --payload 0:3: certified, tight, contains the closed form, binds at 3 kg.
"$ejtune" alpha "$arm" --payload 0:3 --json --quiet >"$tmp/alpha.json" 2>"$tmp/err" || fail "alpha --payload exited $?"
/usr/bin/python3 - "$tmp/alpha.json" <<'PY' || fail "alpha --payload JSON"
import json, sys
import numpy as np
a = json.load(open(sys.argv[1]))["alpha"]
def straight_up(mp):
    m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
    A = [m[j] * l[j] / 2 + l[j] * (sum(m[j + 1:]) + mp) for j in range(3)]
    W = np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])
    return max(np.linalg.eigvalsh(W))
alpha = straight_up(3.0)
assert a["certified"] is True and a["stop_reason"] == "gap reached", a
assert a["lower"] <= alpha * (1 + 1e-12) and a["upper"] >= alpha * (1 - 1e-12), (a["lower"], a["upper"], alpha)
assert a["upper"] - a["lower"] <= 0.01 * alpha
assert a["worst_case"]["payload_mass"] == 3.0
assert a["details"]["uncertainty"]["vertex_count"] == 2
for key in ("lower", "upper", "argmax", "method", "evaluations", "seconds"):
    assert key in a, key
print("alpha over payload 0:3: [%.10f, %.10f], closed form %.10f" % (a["lower"], a["upper"], alpha), file=sys.stderr)
PY

# The same from the arm file's block; --payload overrides it.
cat >"$tmp/arm.yaml" <<EOF
$(grep -v '^ *#' "$arm")
uncertainty:
  payload: {mass: [0, 1]}
  stiffness: 0.15
EOF
"$ejtune" alpha "$tmp/arm.yaml" --json --quiet >"$tmp/file1.json" 2>/dev/null || fail "alpha on the file block"
"$ejtune" alpha "$tmp/arm.yaml" --payload 0:3 --json --quiet >"$tmp/file3.json" 2>/dev/null || fail "alpha, flag over the file"
/usr/bin/python3 - "$tmp/file1.json" "$tmp/file3.json" "$tmp/alpha.json" <<'PY' || fail "file block / override"
import json, sys
one, three, flag = (json.load(open(p))["alpha"] for p in sys.argv[1:])
assert one["worst_case"]["payload_mass"] == 1.0 and one["upper"] < three["lower"]
assert abs(three["upper"] - flag["upper"]) <= 1e-9 * flag["upper"]
PY

# check at the medium stiffness with the worst case: α of the heaviest payload, 0.85 K. β = 0.15
# satisfies (d) on the nominal plant (γ_max = 1500/339.44, β_max = 0.274) but not on the worst
# case (γ_max = 1275/479.37, β_max = 0.124): the worst case must be the one judged.
medium=(--stiffness 2100,4500,1500 --kp 1200 --kd 150 --beta 0.15 --no-global --json)
"$ejtune" check "$arm" "${medium[@]}" >"$tmp/nominal.json" 2>"$tmp/err" || fail "nominal check exited $?"
"$ejtune" check "$arm" "${medium[@]}" --payload 0:3 --stiffness-tolerance 0.15 >"$tmp/check.json" 2>"$tmp/err" \
  || fail "check exited $?"
/usr/bin/python3 - "$tmp/check.json" "$tmp/nominal.json" <<'PY' || fail "check worst case JSON"
import json, sys
import numpy as np
c, nominal = (json.load(open(p)) for p in sys.argv[1:])
def straight_up(mp):
    m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
    A = [m[j] * l[j] / 2 + l[j] * (sum(m[j + 1:]) + mp) for j in range(3)]
    return max(np.linalg.eigvalsh(np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])))
alpha = straight_up(3.0)
for key in ("conditions", "all_hold", "alpha", "gamma_max", "beta_max", "rho_bound"):
    assert key in c, key
assert c["alpha"] >= alpha * (1 - 1e-12) and c["alpha"] <= alpha * (1 + 1e-6), (c["alpha"], alpha)
a = c["conditions"]["a"]
assert abs(a["lhs"] - 0.85 * 1500) < 1e-9, a          # λ_min of the softest springs
gmax = 0.85 * 1500 / alpha
assert abs(c["gamma_max"] - gmax) < 1e-9 * gmax
assert abs(c["beta_max"] - (gmax - 2) / (2 * gmax)) < 1e-9
w = c["worst_case"]
assert w["alpha_payload"] == 3.0 and abs(w["stiffness_scale"] - 0.85) < 1e-15, w
assert np.allclose(w["stiffness"], [1785, 3825, 1275], rtol=1e-14), w
assert w["uncertainty"]["payload"] == {"mass": [0.0, 3.0], "at": [1.0, 0.0]}, w
assert c["stiffness"] == [2100, 4500, 1500]            # the nominal K is still reported as such
assert nominal["all_hold"] is True and "worst_case" not in nominal
assert c["all_hold"] is False and c["conditions"]["d"]["holds"] is False
assert c["conditions"]["a"]["holds"] and c["conditions"]["b"]["holds"] and c["conditions"]["c"]["holds"]
PY

# Bad flags: exit 2, the flag named, one JSON error object on stdout, no --out.
expect_bad() {  # expect_bad SUBCOMMAND NAMED ARGS...
  local sub="$1" named="$2"; shift 2
  "$ejtune" "$sub" "$@" --out "$tmp/out" --json >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  [ "$rc" -eq 2 ] || { echo "expected exit 2, got $rc for: $sub $*"; cat "$tmp/stderr"; exit 1; }
  # Under --json the only thing on stdout is the error object (issue 15).
  python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if j["exit"] == 2 and "message" in j["error"] else 1)' \
    "$tmp/stdout" || fail "stdout is not one JSON error object for: $sub $*"
  [ ! -e "$tmp/out" ] || fail "--out created for: $sub $*"
  grep -q -- "$named" "$tmp/stderr" || fail "message does not name $named: $(cat "$tmp/stderr")"
}
gains=(--kp 600 --kd 200 --beta 0.3)
for sub in alpha check; do
  extra=(); [ "$sub" = check ] && extra=("${gains[@]}")
  expect_bad "$sub" --payload "$arm" "${extra[@]}" --payload 3:1
  expect_bad "$sub" --payload "$arm" "${extra[@]}" --payload -1:2
  expect_bad "$sub" --payload "$arm" "${extra[@]}" --payload 0:nan
  expect_bad "$sub" --payload "$arm" "${extra[@]}" --payload 0:1:2
  expect_bad "$sub" --payload "$arm" "${extra[@]}" --payload heavy
  expect_bad "$sub" --payload-at "$arm" "${extra[@]}" --payload 0:3 --payload-at 1,0,0
  expect_bad "$sub" --payload-at "$arm" "${extra[@]}" --payload-at 1,0
  expect_bad "$sub" --stiffness-tolerance "$arm" "${extra[@]}" --stiffness-tolerance 1
  expect_bad "$sub" --stiffness-tolerance "$arm" "${extra[@]}" --stiffness-tolerance -0.1
  expect_bad "$sub" --mass-tolerance "$arm" "${extra[@]}" --mass-tolerance 1.5
  expect_bad "$sub" --mass-tolerance "$arm" "${extra[@]}" --mass-tolerance nan
done
expect_bad tune --stiffness-tolerance "$arm" --stiffness-tolerance 2

# A bad block in the arm file: file, line and field.
cat >"$tmp/bad.yaml" <<EOF
$(grep -v '^ *#' "$arm")
uncertainty:
  payload: {mass: [3, 1]}
EOF
line=$(grep -n "mass: \[3, 1\]" "$tmp/bad.yaml" | cut -d: -f1)
expect_bad alpha "bad.yaml:$line: field 'uncertainty.payload.mass'" "$tmp/bad.yaml"
cat >"$tmp/bad2.yaml" <<EOF
$(grep -v '^ *#' "$arm")
uncertainty:
  stifness: 0.1
EOF
line=$(grep -n "stifness" "$tmp/bad2.yaml" | cut -d: -f1)
expect_bad check "bad2.yaml:$line: field 'uncertainty.stifness'" "$tmp/bad2.yaml" "${gains[@]}"
echo "uncertainty: ok"
