#!/usr/bin/env bash
# `ejtune simulate --json` (SPEC §8): stdout is exactly one JSON object with the spec's keys, and
# its numbers are consistent with their definitions (error = ‖q_d − q‖₂, updates at k·T, u_i and
# θ_{d,i} from the update law). --out DIR adds the time series and summary.json. --gains FILE
# and --stiffness give the same run as the equivalent flags and arm file.
# Usage: simulate_json.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
WORK="$(mktemp -d "${TMPDIR:-/tmp}/simulate_json.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
SEED="$SRC/arms/seed-3r.yaml"
HIGH=(--kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --period 3)

fail() { echo "FAIL: $*"; exit 1; }

# One JSON object, nothing else; the keys of SPEC §8; numbers consistent with their definitions.
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 12 --json > "$WORK/high.json" 2> "$WORK/high.err"
"$PY" -c 'import json,sys; json.load(sys.stdin)' < "$WORK/high.json" || fail "stdout is not one JSON object"
"$PY" - "$WORK/high.json" <<'EOF' || fail "JSON content"
import json, math, sys
r = json.load(open(sys.argv[1]))
assert isinstance(r, dict), "not an object"
for key in ("updates", "final", "converged", "convergence_time", "diverged", "peak_torque"):
    assert key in r, "missing key " + key
assert isinstance(r["converged"], bool) and isinstance(r["diverged"], bool)
assert r["convergence_time"] is None or isinstance(r["convergence_time"], float)
assert set(("time", "q", "theta", "error")) <= set(r["final"]), r["final"].keys()
assert len(r["peak_torque"]) == 3
qd = [math.pi / 4, 0.0, math.pi / 2]
kp = [600 / 0.47, 500 / 0.47, 400 / 0.47]
assert len(r["updates"]) == 3, "updates at 3, 6, 9 s (none at the horizon's end)"
u = [0.0] * 3
theta_d = qd[:]
for i, rec in enumerate(r["updates"]):
    assert set(("time", "q", "theta", "u", "theta_d", "error")) <= set(rec), rec.keys()
    assert abs(rec["time"] - 3.0 * (i + 1)) < 1e-9, rec["time"]
    err = math.sqrt(sum((a - b) ** 2 for a, b in zip(qd, rec["q"])))
    assert abs(rec["error"] - err) < 1e-12, (rec["error"], err)
    u = [u[j] + kp[j] * (theta_d[j] - rec["theta"][j]) for j in range(3)]
    theta_d = [rec["theta"][j] + qd[j] - rec["q"][j] for j in range(3)]
    assert all(abs(a - b) <= 1e-9 * (1 + abs(b)) for a, b in zip(rec["u"], u)), (rec["u"], u)
    assert all(abs(a - b) <= 1e-12 for a, b in zip(rec["theta_d"], theta_d))
assert abs(r["final"]["time"] - 12.0) < 1e-9
err = math.sqrt(sum((a - b) ** 2 for a, b in zip(qd, r["final"]["q"])))
assert abs(r["final"]["error"] - err) < 1e-12
# At t = 0 the step demands K_P/β (q_d − θ_0) with θ_0 = q_0 (g(q_0) = 0 hanging down).
assert abs(r["peak_torque"][0] - kp[0] * 3 * math.pi / 4) < 1e-6
assert r["converged"] is False and r["convergence_time"] is None  # 3.8e-3 rad left at 12 s
EOF

# A converged run reports a number for t_c.
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 30 --json > "$WORK/high30.json"
"$PY" -c '
import json, sys
r = json.load(sys.stdin)
assert r["converged"] is True and r["diverged"] is False
assert 0 < r["convergence_time"] <= 24.0' < "$WORK/high30.json" || fail "converged run"

# Without --json, stdout is the human report, not JSON.
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 12 > "$WORK/text.out"
grep -q "update 1 at t = 3 s" "$WORK/text.out" || fail "text report"
if "$PY" -c 'import json,sys; json.load(sys.stdin)' < "$WORK/text.out" 2> /dev/null; then fail "text report is JSON"; fi

# --out DIR: time series and summary; stdout still one JSON object, the progress on stderr.
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 6 --json --out "$WORK/run/nested" > "$WORK/out.json" 2> "$WORK/out.err"
"$PY" -c 'import json,sys; json.load(sys.stdin)' < "$WORK/out.json" || fail "stdout with --out"
[[ -f "$WORK/run/nested/timeseries.csv" && -f "$WORK/run/nested/summary.json" ]] || fail "--out files"
"$PY" - "$WORK/out.json" "$WORK/run/nested/summary.json" "$WORK/run/nested/timeseries.csv" <<'EOF' || fail "--out content"
import csv, json, math, sys
stdout, summary = (json.load(open(p)) for p in sys.argv[1:3])
assert stdout == summary, "summary.json differs from stdout"
rows = list(csv.reader(open(sys.argv[3])))
header, data = rows[0], [[float(x) for x in row] for row in rows[1:]]
want = ["t"] + ["%s%d" % (g, i) for g in ("q", "theta", "qdot", "thetadot", "u", "delta") for i in (1, 2, 3)] + ["error"]
assert header == want, header
qd = [math.pi / 4, 0.0, math.pi / 2]
times = [row[0] for row in data]
assert times[0] == 0.0 and abs(times[-1] - 6.0) < 1e-9 and times == sorted(times)
for row in data:
    q, theta, delta = row[1:4], row[4:7], row[16:19]
    assert all(abs(d - (b - a)) < 1e-9 for a, b, d in zip(q, theta, delta))
    assert abs(row[19] - math.sqrt(sum((a - b) ** 2 for a, b in zip(q, qd)))) < 1e-8
final = summary["final"]["q"]
assert all(abs(a - b) < 1e-8 for a, b in zip(data[-1][1:4], final))
EOF

# --gains FILE = the same gains as flags; --stiffness = an arm file with that K.
cat > "$WORK/gains.yaml" <<'EOF'
kp: [600, 500, 400]
kd: 200
beta: 0.47
trigger: timer
period: 3
EOF
"$EJTUNE" simulate "$SEED" --gains "$WORK/gains.yaml" --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 12 --json > "$WORK/gains.json"
"$PY" -c 'import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:]); assert a==b' "$WORK/gains.json" "$WORK/high.json" \
  || fail "--gains differs from the same flags"
sed 's/stiffness: \[14210, 29800, 13500\]/stiffness: [2100, 4500, 1500]/' "$SEED" > "$WORK/medium-arm.yaml"
grep -q '2100, 4500, 1500' "$WORK/medium-arm.yaml" || fail "could not write the medium arm"
M=(--kp 200 --kd 150 --beta 0.3 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 9 --json)
"$EJTUNE" simulate "$SEED" --stiffness 2100,4500,1500 "${M[@]}" > "$WORK/flag.json"
"$EJTUNE" simulate "$WORK/medium-arm.yaml" "${M[@]}" > "$WORK/file.json"
"$PY" -c 'import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:]); assert a==b' "$WORK/flag.json" "$WORK/file.json" \
  || fail "--stiffness differs from the arm file"

# Every controller and both models print one JSON object.
for extra in "--controller pd" "--controller pd-gravity" "--controller pid" "--model complete" \
             "--trigger velocity" "--trigger either" "--ramp 1" "--torque-limit 500"; do
  # shellcheck disable=SC2086
  "$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 4 --json $extra > "$WORK/x.json" || fail "$extra: exit $?"
  "$PY" -c 'import json,sys; r=json.load(sys.stdin); assert isinstance(r, dict) and "updates" in r' < "$WORK/x.json" \
    || fail "$extra: not one JSON object"
done
echo "simulate --json checks passed"
