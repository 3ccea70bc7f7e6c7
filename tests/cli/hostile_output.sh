#!/usr/bin/env bash
# No silent failure on output (issue 15): a file that cannot be written (here: past a file-size
# limit, as on a full device) is an error naming the file with a non-zero exit, never "wrote ...";
# outputs appear whole or not at all (temporary file + rename: no half file, no temporary left).
# Usage: hostile_output.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/hostile_output.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
SEED="$SRC/arms/seed-3r.yaml"
ARGS=(simulate "$SEED" --kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 3)

# A 64-KiB file-size limit: the time series (hundreds of KiB) cannot be written.
(
  trap '' XFSZ
  ulimit -f 64
  timeout 60 "$EJTUNE" "${ARGS[@]}" --out "$WORK/full" --json > "$WORK/stdout" 2> "$WORK/stderr"
  echo $? > "$WORK/rc"
)
rc="$(cat "$WORK/rc")"
[[ $rc -ne 0 ]] || fail "a write past the limit exited 0"
[[ $rc -eq 1 ]] || fail "a failed write exited $rc (want 1: not the user's input, not a crash)"
grep -qF "cannot write $WORK/full/timeseries.csv" "$WORK/stderr" || fail "the message does not name the file: $(cat "$WORK/stderr")"
grep -qF "wrote" "$WORK/stderr" && fail "said 'wrote' after a failed write"
expect_json "failed write: JSON exit" 'j["exit"]' 1
expect_json "failed write: JSON names the file" 'j["error"]["file"].endswith("timeseries.csv")' True
ls "$WORK/full" | grep -q 'tmp-' && fail "a temporary file was left: $(ls "$WORK/full")"
[[ -e "$WORK/full/timeseries.csv" ]] && fail "a half-written timeseries.csv was left"

# The same run without the limit writes every file whole.
timeout 60 "$EJTUNE" "${ARGS[@]}" --out "$WORK/ok" --json > "$WORK/stdout" 2> "$WORK/stderr" || fail "a good run failed"
for f in timeseries.csv summary.json report.html; do [[ -s "$WORK/ok/$f" ]] || fail "a good run did not write $f"; done
json_field "$WORK/ok/summary.json" 'type(j).__name__' | grep -qx dict || fail "summary.json is not JSON"
ls "$WORK/ok" | grep -q 'tmp-' && fail "a temporary file was left after a good run"
[[ "$(stat -c %a "$WORK/ok/summary.json")" == "$(umask -S > /dev/null; printf '%o' $((0666 & ~$(umask))))" ]] ||
  fail "summary.json has mode $(stat -c %a "$WORK/ok/summary.json"), not 0666 less the umask"

# tune writes its files before it prints: a failed write leaves one JSON object on stdout (the
# error naming the file), not the result followed by the error.
(
  trap '' XFSZ
  ulimit -f 1
  timeout 120 "$EJTUNE" tune "$SEED" --stiffness 2100,4500,1500 --random 1 --holdout 1 --evaluations 6 --time-budget 2 \
    --threads 1 --quiet --out "$WORK/tune-full" --json > "$WORK/stdout" 2> "$WORK/stderr"
  echo $? > "$WORK/rc"
)
rc="$(cat "$WORK/rc")"
[[ $rc -eq 1 ]] || fail "tune: a failed write exited $rc (want 1): $(tail -3 "$WORK/stderr")"
expect_json "tune, failed write: one JSON object, exit" 'j["exit"]' 1
expect_json "tune, failed write: the file named" '"tune-full/" in j["error"]["file"]' True
grep -qF "wrote" "$WORK/stderr" && fail "tune said 'wrote' after a failed write"

# stdout itself on a full device: the result did not arrive, so not exit 0 (as text and as JSON;
# a usage error stays exit 2).
for json in "" --json; do
  timeout 60 "$EJTUNE" alpha "$SEED" --samples 100 $json > /dev/full 2> "$WORK/stderr"
  rc=$?
  [[ $rc -eq 1 ]] || fail "alpha $json > /dev/full exited $rc (want 1)"
  grep -qF "standard output" "$WORK/stderr" || fail "alpha $json > /dev/full: no message: $(cat "$WORK/stderr")"
done
timeout 60 "$EJTUNE" alpha "$WORK/no-such.yaml" --json > /dev/full 2> /dev/null
rc=$?
[[ $rc -eq 2 ]] || fail "a bad arm with stdout on /dev/full exited $rc (want 2)"

finish
