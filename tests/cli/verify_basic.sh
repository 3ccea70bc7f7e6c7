#!/usr/bin/env bash
# ejtune verify (SPEC §8): the verification object with one entry per scenario, --random and
# --q0/--qd together, --gains FILE as `tune --out` writes it, and bad input → exit 2 with nothing
# written. The seed medium gains on the seed scenario converge at t_c ≈ 37.9 s (the SciPy
# reference says the same, see reference_crosscheck.sh); here verify must agree with simulate.
set -euo pipefail
ejtune="$1"; src="$2"
arm="$src/arms/seed-3r.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/verify_basic.XXXXXX")"
trap 'rm -rf "$work"' EXIT
medium=(--stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 --period 3)

"$ejtune" verify "$arm" "${medium[@]}" --json > "$work/default.json"
"$ejtune" verify "$arm" "${medium[@]}" --random 3 --seed 4 --q0=0.1,0.2,0.3 --qd=0.4,-0.5,0.6 --json \
  > "$work/random.json" 2> "$work/random.err"
"$ejtune" simulate "$arm" "${medium[@]}" --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 60 --json > "$work/simulate.json"
cat > "$work/gains.yaml" <<'YAML'
kp: [200, 200, 200]
kd: 150
beta: 0.3
trigger: timer
period: 3
ramp: 0
YAML
"$ejtune" verify "$arm" --stiffness 2100,4500,1500 --gains "$work/gains.yaml" --json > "$work/file.json"

/usr/bin/python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
d, r, s, f = (json.load(open(f"{w}/{n}.json")) for n in ("default", "random", "simulate", "file"))
for v in (d, r, f):
    for k in ("scenarios", "converged", "worst_time", "mean_time", "per_scenario", "all_converged"):
        assert k in v, k
    assert v["scenarios"] == len(v["per_scenario"])
    for e in v["per_scenario"]:
        for k in ("q0", "qd", "converged", "convergence_time", "iterations", "peak_torque", "peak_deflection"):
            assert k in e, k
# Default: the seed scenario (SPEC §7), and the same t_c as simulate over a long enough horizon.
assert d["scenarios"] == 1 and d["converged"] == 1
e = d["per_scenario"][0]
assert abs(e["qd"][2] - 3.141592653589793 / 2) < 1e-12 and abs(e["q0"][0] + 3.141592653589793 / 2) < 1e-12
assert s["converged"] and abs(e["convergence_time"] - s["convergence_time"]) < 1e-9, (e, s["convergence_time"])
assert abs(d["worst_time"] - s["convergence_time"]) < 1e-9 and d["mean_time"] == d["worst_time"]
# Iterations up to t_c: every update at or before t_c, plus the iteration it converged in.
assert e["iterations"] == 1 + sum(u["time"] <= s["convergence_time"] for u in s["updates"])
assert max(abs(a - b) for a, b in zip(e["peak_torque"], s["peak_torque"])) < 1e-9
# --q0/--qd first, then --random 3.
assert r["scenarios"] == 4 and r["per_scenario"][0]["origin"] == "given"
assert [x["origin"] for x in r["per_scenario"][1:]] == ["random:4#1", "random:4#2", "random:4#3"]
times = [x["convergence_time"] for x in r["per_scenario"] if x["converged"]]
if r["converged"] == r["scenarios"]:
    assert abs(r["worst_time"] - max(times)) < 1e-12 and abs(r["mean_time"] - sum(times) / len(times)) < 1e-12
else:
    assert r["worst_time"] is None and r["mean_time"] is None
# The gains file gives what the flags gave.
assert abs(f["per_scenario"][0]["convergence_time"] - e["convergence_time"]) < 1e-12
print("verify: ok")
PY

# Bad input: exit 2, a message naming the file and the line, nothing written.
printf -- '- {q0: [0, 0, 0], qd: [0, 0, 0]}\n- {q0: [0, 0], qd: [0, 0, 0]}\n' > "$work/bad.yaml"
set +e
"$ejtune" verify "$arm" "${medium[@]}" --scenarios "$work/bad.yaml" --out "$work/out" > "$work/bad.out" 2> "$work/bad.err"
code=$?
set -e
[[ $code == 2 ]] || { echo "FAIL: bad scenario file exited $code"; exit 1; }
grep -q "bad.yaml:2" "$work/bad.err" || { echo "FAIL: message lacks file:line: $(cat "$work/bad.err")"; exit 1; }
grep -q "q0" "$work/bad.err" || { echo "FAIL: message lacks the field"; exit 1; }
[[ ! -e "$work/out" && ! -s "$work/bad.out" ]] || { echo "FAIL: bad input wrote something"; exit 1; }
for args in "--random -1" "--random 2 --scenarios $work/bad.yaml" "--q0=0,0,0" "--kp 0" "--tol 0"; do
  set +e
  # shellcheck disable=SC2086
  "$ejtune" verify "$arm" "${medium[@]}" $args > /dev/null 2>&1
  code=$?
  set -e
  [[ $code == 2 ]] || { echo "FAIL: '$args' exited $code, not 2"; exit 1; }
done
echo "verify_basic: ok"
