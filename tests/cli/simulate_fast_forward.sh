#!/usr/bin/env bash
# Endless horizons on a converging seed run (issue 25): `simulate --duration 1e8` answers within
# `timeout 10` (under a second on two cores), converged with the t_c of the same run over 30 s
# (integrated to its end: the run reaches its fixed point only at t = 51 s), and says in the JSON
# and the text that it fast-forwarded the rest; with --out the time series and the figures are
# those of the simulated part (and one row at the end), not of 1e8 s. The sampled loop does the
# same; with position noise it cannot, and a budget that cuts it after t_c + 6 s leaves it converged.
# Usage: simulate_fast_forward.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
WORK="$(mktemp -d "${TMPDIR:-/tmp}/simulate_fast_forward.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
SEED="$SRC/arms/seed-3r.yaml"
HIGH=(--kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --period 3)
SAMPLED=(--control-rate 1000 --delay 1)

fail() { echo "FAIL: $*"; exit 1; }

# check_endless RUN.json REFERENCE.json UPDATES: converged with the reference's t_c, fast-forwarded
# from before 60 s, UPDATES in all (simulated + fast-forwarded), the final state at the fixed point.
check_endless() {
  "$PY" - "$@" <<'EOF'
import json, sys
r, ref = (json.load(open(p)) for p in sys.argv[1:3])
updates = int(sys.argv[3])
assert "fast_forward" not in ref, "the 30-s reference was fast-forwarded"
assert ref["converged"] is True
assert r["converged"] is True and r["diverged"] is False, (r["converged"], r.get("stopped"))
assert r["convergence_time"] == ref["convergence_time"], (r["convergence_time"], ref["convergence_time"])
assert "stopped" not in r, r["stopped"]
f = r["fast_forward"]
assert 0 < f["from"] < 60 and f["period"] == 3.0, f
assert len(r["updates"]) + f["updates"] == updates, (len(r["updates"]), f["updates"])
assert r["updates"][-1]["time"] == f["from"]
assert abs(f["last_update"] - (f["from"] + f["updates"] * f["period"])) < 1e-6 * f["last_update"]
assert f["deviation"] <= f["resolution"] < 1e-8, f
assert r["final"]["error"] <= f["resolution"], r["final"]
assert r["steps"] < 100000, r["steps"]
EOF
}

# The reference: 30 s, integrated to the end (t_c ≈ 13.2 s, the fixed point not reached yet).
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 30 --json > "$WORK/30.json"

timeout 10 "$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 1e8 --json > "$WORK/1e8.json" \
  || fail "--duration 1e8: exit $? (124: over 10 s)"
check_endless "$WORK/1e8.json" "$WORK/30.json" 33333333 || fail "--duration 1e8"
"$PY" -c 'import json,sys; r=json.load(sys.stdin); assert r["final"]["time"] == 1e8' < "$WORK/1e8.json" \
  || fail "--duration 1e8: final time"

# The text says it too.
timeout 10 "$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration 1e8 > "$WORK/text.out" || fail "text: exit $?"
grep -q "converged at t = 13.2464 s, 33333333 updates (fast-forwarded from t = " "$WORK/text.out" \
  || fail "text: $(head -1 "$WORK/text.out")"
grep -q "^  updates .* to 33333333 at t = .*, .., 99999999 s (fast-forwarded)" "$WORK/text.out" \
  || fail "text: no line for the fast-forwarded updates"
grep -q "^  fast-forward: from t = .* s the run sat at its fixed point" "$WORK/text.out" || fail "text: no reason"

# --out: the series, the figures and the report do not grow with the horizon.
for horizon in 1e5 1e8 1e9; do
  out="$WORK/out-$horizon"
  timeout 10 "$EJTUNE" simulate "$SEED" "${HIGH[@]}" --duration "$horizon" --json --out "$out" > "$WORK/out.json" \
    2> "$WORK/out.err" || fail "--duration $horizon --out: exit $? (124: over 10 s)"
  updates=$("$PY" -c "print(int(($horizon - 1e-12 * $horizon) // 3))")
  check_endless "$WORK/out.json" "$WORK/30.json" "$updates" || fail "--duration $horizon --out"
  cmp -s <("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1])))' "$WORK/out.json") \
         <("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1])))' "$out/summary.json") \
    || fail "--duration $horizon: summary.json differs from stdout"
  "$PY" - "$out" "$WORK/out.json" "$horizon" <<'EOF' || fail "--duration $horizon --out: files"
import csv, glob, json, os, sys
out, r, horizon = sys.argv[1], json.load(open(sys.argv[2])), float(sys.argv[3])
rows = list(csv.reader(open(os.path.join(out, "timeseries.csv"))))[1:]
assert len(rows) < 10000, len(rows)
times = [float(row[0]) for row in rows]
assert times == sorted(times) and times[-1] == horizon, times[-3:]
assert rows[-1][1:] == rows[-2][1:], "the rest is not the state it was found in"
start = r["fast_forward"]["from"]
for dat in glob.glob(os.path.join(out, "*.dat")):
    assert os.path.getsize(dat) < 2_000_000, dat
    last = [line.split("\t")[0] for line in open(dat) if line.strip() and not line.startswith("#")][-1]
    assert float(last) <= start, (dat, last, start)
for figure in ("run-errors", "run-learned-u", "run-theta-d"):
    assert os.path.getsize(os.path.join(out, figure + ".dat")) > 0, figure
report = open(os.path.join(out, "report.md")).read()
assert "(fast-forwarded)" in report and "are constant and not drawn" in report
EOF
done

# The sampled loop (1 kHz, one sample of delay): its reference over 30 s, then 1e8 s.
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" "${SAMPLED[@]}" --duration 30 --json > "$WORK/s30.json"
timeout 10 "$EJTUNE" simulate "$SEED" "${HIGH[@]}" "${SAMPLED[@]}" --duration 1e8 --json > "$WORK/s1e8.json" \
  || fail "sampled --duration 1e8: exit $? (124: over 10 s)"
check_endless "$WORK/s1e8.json" "$WORK/s30.json" 33333333 || fail "sampled --duration 1e8"

# Position noise: never fast-forwarded; the step budget of 30 s cuts the 1e8-s run after
# t_c + 6 s, and it is converged with the 30-s run's t_c, the cut said.
NOISE=(--position-noise 1e-7)
"$EJTUNE" simulate "$SEED" "${HIGH[@]}" "${SAMPLED[@]}" "${NOISE[@]}" --duration 30 --json > "$WORK/n30.json"
steps=$("$PY" -c 'import json,sys; print(json.load(sys.stdin)["steps"])' < "$WORK/n30.json")
timeout 10 "$EJTUNE" simulate "$SEED" "${HIGH[@]}" "${SAMPLED[@]}" "${NOISE[@]}" --duration 1e8 --max-steps "$steps" \
  --json > "$WORK/n1e8.json" 2> "$WORK/n1e8.err" || fail "noisy --duration 1e8: exit $?"
"$PY" - "$WORK/n1e8.json" "$WORK/n30.json" <<'EOF' || fail "noisy --duration 1e8 --max-steps"
import json, sys
r, ref = (json.load(open(p)) for p in sys.argv[1:])
assert "fast_forward" not in r and "fast_forward" not in ref
assert ref["converged"] is True
assert r["stopped"].startswith("step budget reached at t = "), r.get("stopped")
assert abs(r["final"]["time"] - 30.0) < 0.01, r["final"]["time"]
assert r["converged"] is True and r["convergence_time"] == ref["convergence_time"], (r["converged"], r["convergence_time"])
EOF
grep -q "note: step budget reached" "$WORK/n1e8.err" || fail "noisy: no note on stderr"
echo "simulate fast-forward checks passed"
