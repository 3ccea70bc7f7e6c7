#!/bin/bash
# ejtune alpha from the command line (SPEC §8): the JSON object and its keys, the human output,
# exit statuses for bad input. The closed form is computed here with NumPy from the arm's masses
# and lengths (straight up: W_km = g0 Σ_{j≥max(k,m)} A_j, α = λ_max(W)).
set -u
ejtune=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$ejtune" alpha "$src/arms/seed-3r.yaml" --json >"$tmp/out.json" 2>"$tmp/err" || fail "alpha --json exited $?"
/usr/bin/python3 - "$tmp/out.json" <<'PY' || fail "seed arm JSON"
import json, sys
import numpy as np
doc = json.load(open(sys.argv[1]))
assert list(doc) == ["alpha"], doc.keys()
a = doc["alpha"]
for key in ("lower", "upper", "argmax", "method", "evaluations", "seconds"):
    assert key in a, key
m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
A = [m[j] * l[j] / 2 + l[j] * sum(m[j + 1:]) for j in range(3)]
W = np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])
alpha = max(np.linalg.eigvalsh(W))
assert abs(alpha - 339.4365) < 5e-5, alpha
assert a["lower"] <= alpha * (1 + 1e-13) and a["upper"] >= alpha, (a["lower"], a["upper"], alpha)
assert a["upper"] - a["lower"] <= 1e-9 * alpha
assert a["method"] == "all" and a["certified"] is True and a["stop_reason"] == "gap reached"
assert len(a["argmax"]) == 3 and abs(abs(a["argmax"][0]) - np.pi / 2) < 1e-6
PY

# Sampling only: no certified upper bound, written as null; the same seed gives the same answer.
"$ejtune" alpha "$src/tests/data/4r-offaxis-limits.yaml" --method sampling --samples 500 --seed 7 --json >"$tmp/s1.json" || fail "sampling"
"$ejtune" alpha "$src/tests/data/4r-offaxis-limits.yaml" --method sampling --samples 500 --seed 7 --json >"$tmp/s2.json" || fail "sampling"
/usr/bin/python3 - "$tmp/s1.json" "$tmp/s2.json" <<'PY' || fail "sampling JSON"
import json, sys
a, b = (json.load(open(p))["alpha"] for p in sys.argv[1:])
assert a["upper"] is None and a["certified"] is False and a["method"] == "sampling"
assert a["lower"] == b["lower"] and a["argmax"] == b["argmax"]
assert a["evaluations"] == 500
PY

# Human output prints the bracket; --stiffness is accepted; --out writes alpha.json.
"$ejtune" alpha "$src/arms/seed-3r.yaml" --method certified --stiffness 100,200,300 --out "$tmp/dir" >"$tmp/text" || fail "text output"
grep -q "α ∈ \[339.4365" "$tmp/text" || fail "no bracket in: $(cat "$tmp/text")"
test -s "$tmp/dir/alpha.json" || fail "--out did not write alpha.json"

# Bad input: exit 2, nothing on stdout.
for args in "--method guess" "--samples -3" "--samples 2.5" "--seed x" "--rtol -1" "--bound nope" "--stiffness 1,2"; do
  "$ejtune" alpha "$src/arms/seed-3r.yaml" $args >"$tmp/bad" 2>"$tmp/bad.err"
  status=$?
  [ $status -eq 2 ] || fail "'$args' exited $status, not 2"
  [ ! -s "$tmp/bad" ] || fail "'$args' wrote to stdout"
  grep -q -- "${args%% *}" "$tmp/bad.err" || fail "'$args': message does not name the flag: $(cat "$tmp/bad.err")"
done
"$ejtune" alpha "$tmp/missing.yaml" >"$tmp/bad" 2>&1
[ $? -eq 2 ] || fail "missing arm file is not exit 2"
echo "alpha CLI: ok"
