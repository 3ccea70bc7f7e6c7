#!/usr/bin/env bash
# `ejtune region`: Ctrl-C keeps every finished point, `--resume DIR` continues without redoing
# them and ends where an uninterrupted run ends; bad input exits 2 and writes nothing.
# Usage: region_resume.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
WORK="$(mktemp -d "${TMPDIR:-/tmp}/region_resume.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ARGS=("$SRC/arms/seed-3r.yaml" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3
      --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 30 --alpha 339.44
      --x stiffness_scale:0.2:4 --y kp_scale:0.5:4 --resolution 30 --threads 2 --quiet)

# Bad input: exit 2, a message naming the flag, nothing written.
expect_bad() {
  local flag="$1"; shift
  set +e
  "$EJTUNE" region "$@" > "$WORK/bad.out" 2> "$WORK/bad.err"
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "expected exit 2 for $flag, got $rc: $(cat "$WORK/bad.err")"
  grep -q -- "$flag" "$WORK/bad.err" || fail "the message does not name $flag: $(cat "$WORK/bad.err")"
}
BASE=("$SRC/arms/seed-3r.yaml" --kp 200 --kd 150 --beta 0.3 --q0=0,0,0 --qd=0,0,0 --alpha 339.44 --y kp_scale:0.5:4)
expect_bad --x "${BASE[@]}" --x foo:1:2 --out "$WORK/never"
expect_bad --x "${BASE[@]}" --x stiffness_scale:2:1 --out "$WORK/never"
expect_bad --x "${BASE[@]}" --x stiffness_scale:1 --out "$WORK/never"
expect_bad --y "${BASE[@]}" --x kp_scale:1:2 --out "$WORK/never"
expect_bad --resolution "${BASE[@]}" --x beta:0.1:0.4 --resolution 2 --out "$WORK/never"
expect_bad --point "${BASE[@]}" --x beta:0.1:0.4 --point 9,9 --out "$WORK/never"
expect_bad --resume "${BASE[@]}" --x beta:0.1:0.4 --resume "$WORK/nothing-here"
[[ ! -e "$WORK/never" ]] || fail "bad input wrote $WORK/never"

# The reference: uninterrupted.
"$EJTUNE" region "${ARGS[@]}" --out "$WORK/full" --json > "$WORK/full.json"

# Interrupted: SIGINT once some simulations have finished.
"$EJTUNE" region "${ARGS[@]}" --out "$WORK/cut" --json > "$WORK/cut.json" 2> "$WORK/cut.err" &
pid=$!
for _ in $(seq 1 600); do
  # The journal's first line is its header; count finished points only.
  n=$(tail -n +2 "$WORK/cut/points.jsonl" 2>/dev/null | grep -c '"simulated"' || true)
  [[ "${n:-0}" -ge 40 ]] && break
  sleep 0.05
done
kill -INT "$pid"
set +e
wait "$pid"
rc=$?
set -e
[[ $rc -eq 130 ]] || fail "an interrupted run exits 130, got $rc: $(cat "$WORK/cut.err")"
grep -q -- "--resume" "$WORK/cut.err" || fail "the interruption does not say how to resume"
[[ ! -e "$WORK/cut/region.json" ]] || fail "an interrupted run wrote region.json"
kept=$("$PY" - "$WORK/cut/points.jsonl" <<'PYEOF'
import json, sys
points = set()
for line in open(sys.argv[1]).read().splitlines()[1:]:
    try:
        j = json.loads(line)
    except ValueError:
        continue
    if "simulated" in j:
        points.add((j["i"], j["j"]))
print(len(points))
PYEOF
)
[[ $kept -ge 40 ]] || fail "only $kept finished simulations kept"

# Another base point cannot resume this journal.
expect_bad kd "${ARGS[@]}" --kd 151 --resume "$WORK/cut"

# Resumed: the kept points are reused, none redone, and the result is the uninterrupted one.
"$EJTUNE" region "${ARGS[@]}" --resume "$WORK/cut" --json > "$WORK/resumed.json"
"$PY" - "$WORK/full.json" "$WORK/resumed.json" "$kept" <<'PYEOF' || fail "resumed run"
import json, sys
full, resumed, kept = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
assert resumed["simulations"]["reused"] == kept, (resumed["simulations"], kept)
assert resumed["simulations"]["run"] + kept == full["simulations"]["used"], (resumed["simulations"], full["simulations"])
assert resumed["simulations"]["used"] == full["simulations"]["used"]
for key in ("theory", "static", "simulated"):
    assert abs(resumed[key]["area"] - full[key]["area"]) < 1e-9, key
assert abs(resumed["overlap"]["theory_simulated"] - full["overlap"]["theory_simulated"]) < 1e-9
PYEOF
[[ -f "$WORK/cut/report.html" && -f "$WORK/cut/region.json" ]] || fail "the resumed run did not write its report into DIR"
echo "region_resume: ok ($kept points kept across the interruption)"
