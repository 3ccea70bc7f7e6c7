#!/usr/bin/env bash
# Long runs have budgets and say so (issue 15): a stiff or endless simulation ends as a reported
# result ("step budget reached at t = ..."), absurd thread counts are clamped with a note, a
# thread that cannot be created leaves fewer threads (a note), never a deadlock or an abort.
# Each command runs under `timeout`: a hang fails the test. No speed is asserted.
# Usage: hostile_budgets.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/hostile_budgets.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
SEED="$SRC/arms/seed-3r.yaml"
GAINS=(--kp 600,500,400 --kd 200 --beta 0.47)
SCEN=(--q0=-pi/2,0,0 --qd=pi/4,0,pi/2)

# run LABEL SECONDS ARGS...: exit 0 within SECONDS, one JSON object on stdout.
run() {
  local label="$1" limit="$2"
  shift 2
  timeout "$limit" "$EJTUNE" "$@" > "$WORK/stdout" 2> "$WORK/stderr"
  local rc=$?
  [[ $rc -eq 0 ]] || { fail "$label: exit $rc: $(head -3 "$WORK/stderr")"; return 1; }
  [[ "$(json_field "$WORK/stdout" 'type(j).__name__')" == dict ]] || fail "$label: stdout is not JSON"
}

# An endless horizon: a run that settles at its fixed point finishes it at once (fast-forward,
# tests/cli/simulate_fast_forward.sh); one that never does (encoder noise) ends at the wall-clock
# budget, and the result says where.
run "simulate --duration 1e9" 60 simulate "$SEED" "${GAINS[@]}" "${SCEN[@]}" --duration 1e9 --max-seconds 1 --json
expect_json "endless run at its fixed point: fast-forwarded" '"fast_forward" in j and j["converged"]' True
run "simulate --duration 1e9, noisy" 60 simulate "$SEED" "${GAINS[@]}" "${SCEN[@]}" --control-rate 1000 \
  --position-noise 1e-7 --duration 1e9 --max-seconds 1 --json
expect_json "endless run: stopped by the time budget" '"time budget of 1 s reached at t = " in j["stopped"]' True
expect_json "endless run: not diverged" 'j["diverged"]' False
grep -qF "time budget of 1 s reached at t =" "$WORK/stderr" || fail "endless run: no note on stderr"

# One joint of stiffness 1e7 (the seed's 12-s run takes 32 000 rkf78 steps, ω ≈ 5e3 rad/s: not
# stiff enough to be refused up front, tests/cli/stiff_runs.sh has those): the step budget ends it.
sed 's/stiffness: \[14210, 29800, 13500\]/stiffness: [1e7, 1e7, 1e7]/' "$SEED" > "$WORK/stiff.yaml"
grep -q 1e7 "$WORK/stiff.yaml" || fail "the stiff arm was not made"
run "an arm with K = 1e7" 60 simulate "$WORK/stiff.yaml" "${GAINS[@]}" "${SCEN[@]}" --max-steps 20000 --json
expect_json "stiff arm: step budget" '"step budget reached at t = " in j["stopped"]' True
expect_json "stiff arm: 20000 steps taken" 'j["steps"]' 20000

# K_D = 1e9 is stiff too (the motor's velocity loop decays at K_D/B): rosenbrock4 steps over it.
run "--kd 1e9" 200 simulate "$SEED" --kp 600,500,400 --kd 1e9 --beta 0.47 "${SCEN[@]}" --max-seconds 2 --json
expect_json "--kd 1e9 is a result" 'j["diverged"] or j["converged"] or "stopped" in j or j["final"]["time"] > 0' True

# region simulates every point (and the report's figure runs) over the whole horizon: at most 1e4 s.
expect_bad "region --duration 1e308" "--duration" "at most 10000 s" -- region "$SEED" --x stiffness_scale:0.5:2 \
  --y kp_scale:0.5:2 "${GAINS[@]}" "${SCEN[@]}" --resolution 4 --coarse 3 --duration 1e308

# Threads: 100 000 are clamped (4 per core) with a note.
run "verify --threads 100000" 120 verify "$SEED" "${GAINS[@]}" "${SCEN[@]}" --threads 100000 --json
grep -qF "clamped to" "$WORK/stderr" || fail "verify --threads 100000: no clamp note: $(head -3 "$WORK/stderr")"
expect_json "verify --threads 100000 verifies" 'j["scenarios"] >= 1' True

# Threads that cannot be created: 1-GiB stacks under a 3-GiB address space leave room for two.
# AddressSanitizer reserves terabytes of shadow memory at start and cannot run under ulimit -v at
# all (scripts/sanitize.sh): those two cases are skipped for a sanitizer build.
rm -f "$WORK/rc"
if ldd "$EJTUNE" 2> /dev/null | grep libasan > /dev/null; then  # not grep -q: ldd would die of SIGPIPE, and pipefail fail the test
  echo "note: a sanitizer build: the ulimit -v cases are skipped"
  echo 0 > "$WORK/rc"
else
(
  ulimit -s 1048576 && ulimit -v 3000000 || exit 0
  timeout 120 "$EJTUNE" verify "$SEED" "${GAINS[@]}" "${SCEN[@]}" --threads 8 --json > "$WORK/stdout" 2> "$WORK/stderr"
  echo $? > "$WORK/rc"
)
if [[ -f "$WORK/rc" ]]; then
  rc="$(cat "$WORK/rc")"
  [[ $rc -eq 0 ]] || fail "verify with threads that cannot be created: exit $rc: $(head -3 "$WORK/stderr")"
  grep -qF "could start only" "$WORK/stderr" || echo "note: every thread could be created under the limits here"
  expect_json "fewer threads still verify" 'j["scenarios"] >= 1' True
fi
(
  ulimit -s 1048576 && ulimit -v 3000000 || exit 0
  timeout 300 "$EJTUNE" reproduce --threads 8 --json > "$WORK/stdout" 2> "$WORK/stderr"
  echo $? > "$WORK/rc"
)
[[ "$(cat "$WORK/rc")" == 0 ]] || fail "reproduce with threads that cannot be created: exit $(cat "$WORK/rc"): $(tail -3 "$WORK/stderr")"
fi

# alpha: an hour at most, said so.
run "alpha --max-seconds 1e9" 120 alpha "$SEED" --method sampling --samples 2000 --max-seconds 1e9 --json
grep -qF "clamped to 3600" "$WORK/stderr" || fail "alpha --max-seconds 1e9: no clamp note"

finish
