#!/usr/bin/env bash
# Ctrl-C during `tune`, `verify` and region's figures (issue 15): exit 130 (never 0, never a silent kill), a message that says what
# happened and what was kept (tune: the best gains so far; verify: nothing), under --json a JSON object on stdout, and no half output.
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
timeout 60 tail --pid="$pid" -f /dev/null || { fail "tune did not end within 60 s of Ctrl-C"; kill -KILL "$pid"; }
wait "$pid"
rc=$?
[[ $rc -eq 130 ]] || fail "Ctrl-C during tune: exit $rc (want 130)"
grep -qF "tune: interrupted (Ctrl-C)" "$WORK/stderr" || fail "no message on stderr: $(tail -3 "$WORK/stderr")"
expect_json "Ctrl-C: JSON exit" 'j["exit"]' 130
expect_json "Ctrl-C: JSON message" '"interrupted" in j["error"]["message"]' True
# What was finished is kept: once stage 1 has a point, the best gains so far (unverified) are in
# --out, tune.json says where the run stopped, and the gains file is one simulate accepts;
# before that, nothing is written.
if [[ -e "$WORK/tune/gains.yaml" ]]; then
  /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['interrupted'], j['interrupted']" \
    "$WORK/tune/tune.json" || fail "an interrupted tune's tune.json does not say so"
  grep -qF "the best gains so far (not verified) are in $WORK/tune/gains.yaml" "$WORK/stderr" \
    || fail "the message does not say where the gains are"
  "$EJTUNE" simulate "$SRC/arms/seed-3r.yaml" --gains "$WORK/tune/gains.yaml" --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 \
    --duration 1 > /dev/null 2>&1 || fail "simulate rejects the interrupted tune's gains.yaml"
else
  ls "$WORK/tune" 2> /dev/null | grep -q . && fail "files left in --out without gains: $(ls "$WORK/tune")"
  grep -qF "nothing was written" "$WORK/stderr" || fail "the message does not say nothing was written"
fi

# verify writes nothing until it ends: Ctrl-C ends it at once, the same way.
# 1000 scenarios take seconds; Ctrl-C once the first ten are reported (--progress), not after a
# fixed sleep (a fast machine had finished all 500 of an earlier version within it).
"$EJTUNE" verify "$SRC/arms/seed-3r.yaml" --kp 600,500,400 --kd 200 --beta 0.47 --random 1000 --threads 1 --json \
  --progress --out "$WORK/verify" > "$WORK/stdout" 2> "$WORK/stderr" &
pid=$!
for _ in $(seq 1 600); do
  [[ $(grep -c "^verify: q0" "$WORK/stderr") -ge 10 ]] && break
  sleep 0.1
done
kill -INT "$pid"
timeout 60 tail --pid="$pid" -f /dev/null || { fail "verify did not end within 60 s of Ctrl-C"; kill -KILL "$pid"; }
wait "$pid"
rc=$?
[[ $rc -eq 130 ]] || fail "Ctrl-C during verify: exit $rc (want 130)"
grep -qF "verify: interrupted (Ctrl-C)" "$WORK/stderr" || fail "verify: no message on stderr: $(tail -3 "$WORK/stderr")"
expect_json "verify Ctrl-C: JSON exit" 'j["exit"]' 130
[[ -e "$WORK/verify/verification.json" ]] && fail "verification.json written by an interrupted verify"

# Ctrl-C while region renders its figures: a gnuplot that takes 3 s stands in for a slow one, and
# the whole process group gets the SIGINT, as from a terminal. Exit 130 and what is kept, never 0.
mkdir -p "$WORK/bin"
printf '#!/bin/sh\nsleep 3\nexec %s "$@"\n' "$(command -v gnuplot)" > "$WORK/bin/gnuplot"  # the real one, not itself
chmod +x "$WORK/bin/gnuplot"
# interrupt_during_figures NAME ARGS...: runs `ejtune NAME ARGS` with the slow gnuplot, Ctrl-C
# once gnuplot runs; it must end within 60 s with 130, its message and one JSON error object.
interrupt_during_figures() {
  local name="$1"
  PATH="$WORK/bin:/usr/bin:/bin" setsid "$EJTUNE" "$@" > "$WORK/stdout" 2> "$WORK/stderr" &
  local pid=$!
  for _ in $(seq 1 600); do  # until the slow gnuplot runs (at most 60 s)
    pgrep -f "$WORK/bin/gnuplot" > /dev/null && break
    sleep 0.1
  done
  pgrep -f "$WORK/bin/gnuplot" > /dev/null || fail "$name never started gnuplot"
  kill -INT -- "-$pid"
  timeout 60 tail --pid="$pid" -f /dev/null || { fail "$name did not end within 60 s of Ctrl-C"; kill -KILL -- "-$pid"; }
  wait "$pid"
  local rc=$?
  [[ $rc -eq 130 ]] || fail "Ctrl-C while $name renders figures: exit $rc (want 130)"
  grep -qF "$name: interrupted (Ctrl-C) while rendering the figures" "$WORK/stderr" ||
    fail "$name: no message: $(tail -3 "$WORK/stderr")"
  expect_json "$name Ctrl-C: one JSON object, exit" 'j["exit"]' 130
}
interrupt_during_figures region "$SRC/arms/seed-3r.yaml" --x kp_scale:0.5:1.5 --y kd_scale:0.5:1.5 \
  --kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --alpha 339.44 --no-simulation \
  --resolution 5 --coarse 3 --quiet --json --out "$WORK/region"
[[ -s "$WORK/region/points.jsonl" ]] || fail "region: the journal of finished points is not kept"

# The same for simulate: its figures come after the run, Ctrl-C there ends it with 130, a message
# and the JSON error, and the files already written are whole.
interrupt_during_figures simulate "$SRC/arms/seed-3r.yaml" --kp 600,500,400 --kd 200 --beta 0.47 \
  --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 3 --json --out "$WORK/simulate"
json_field "$WORK/simulate/summary.json" 'type(j).__name__' | grep -qx dict || fail "simulate: summary.json is not whole"

finish
