#!/usr/bin/env bash
# A run that blows up is a result, not an error (SPEC §2, §8): exit 0, one JSON object with
# "diverged": true, "converged": false and the time it happened. Two ways to blow up: absurd
# gains (K_P/β = 1e15), and a learning map that grows (soft joints, K = 50 Nm/rad, holding the
# arm straight up, where −∂g/∂q exceeds K).
# Usage: simulate_diverged.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
SEED="$SRC/arms/seed-3r.yaml"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/simulate_diverged.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

check() {  # check LABEL ARGS...
  local label="$1"
  shift
  local rc=0
  "$EJTUNE" simulate "$SEED" "$@" --json --out "$WORK/$label" > "$WORK/$label.json" 2> "$WORK/$label.err" || rc=$?
  [[ $rc -eq 0 ]] || { echo "FAIL $label: exit $rc"; cat "$WORK/$label.err"; exit 1; }
  "$PY" - "$WORK/$label.json" "$label" <<'EOF' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
label = sys.argv[2]
ok = r["diverged"] is True and r["converged"] is False and r["convergence_time"] is None
t = r.get("divergence_time")
# final is the last finite state, at or just before the blow-up.
ok = ok and isinstance(t, float) and 0 <= r["final"]["time"] <= t + 1e-9
print("%s: diverged=%s at t=%s (%s)" % (label, r["diverged"], t, r.get("divergence_reason")))
sys.exit(0 if ok else 1)
EOF
  # The files of a diverged run are still written.
  [[ -f "$WORK/$label/summary.json" ]] || { echo "FAIL $label: no summary.json"; exit 1; }
}

check absurd-gains --kp 1e9 --kd 0 --beta 1e-6 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 5
check growing-learning --stiffness 50 --kp 2000 --kd 10 --beta 0.01 --q0=-pi/2,0,0 --qd=pi/2,0,0 --duration 30
