#!/usr/bin/env bash
# Ctrl-C during `tune` and `verify` (issue 15): exit 130 (never 0, never a silent kill), a message that says what
# happened and that nothing was written, under --json a JSON object on stdout, and no half output.
# Usage: hostile_signals.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/hostile_signals.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"

"$EJTUNE" tune "$SRC/arms/seed-3r.yaml" --json --out "$WORK/tune" > "$WORK/stdout" 2> "$WORK/stderr" &
pid=$!
sleep 3
kill -INT "$pid"
timeout 60 tail --pid="$pid" -f /dev/null || fail "tune did not end within 60 s of Ctrl-C"
wait "$pid"
rc=$?
[[ $rc -eq 130 ]] || fail "Ctrl-C during tune: exit $rc (want 130)"
grep -qF "tune: interrupted (Ctrl-C)" "$WORK/stderr" || fail "no message on stderr: $(tail -3 "$WORK/stderr")"
expect_json "Ctrl-C: JSON exit" 'j["exit"]' 130
expect_json "Ctrl-C: JSON message" '"interrupted" in j["error"]["message"]' True
[[ -e "$WORK/tune/gains.yaml" ]] && fail "gains.yaml written by an interrupted tune"
ls "$WORK/tune" 2> /dev/null | grep -q . && fail "files left in --out: $(ls "$WORK/tune")"

# verify writes nothing until it ends: Ctrl-C ends it at once, the same way.
"$EJTUNE" verify "$SRC/arms/seed-3r.yaml" --kp 600,500,400 --kd 200 --beta 0.47 --random 500 --threads 1 --json \
  --out "$WORK/verify" > "$WORK/stdout" 2> "$WORK/stderr" &
pid=$!
sleep 2
kill -INT "$pid"
timeout 60 tail --pid="$pid" -f /dev/null || fail "verify did not end within 60 s of Ctrl-C"
wait "$pid"
rc=$?
[[ $rc -eq 130 ]] || fail "Ctrl-C during verify: exit $rc (want 130)"
grep -qF "verify: interrupted (Ctrl-C)" "$WORK/stderr" || fail "verify: no message on stderr: $(tail -3 "$WORK/stderr")"
expect_json "verify Ctrl-C: JSON exit" 'j["exit"]' 130
[[ -e "$WORK/verify/verification.json" ]] && fail "verification.json written by an interrupted verify"

finish
