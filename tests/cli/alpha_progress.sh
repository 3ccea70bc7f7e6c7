#!/usr/bin/env bash
# The library reports progress through callbacks only (issue 23); the command line's default
# callback prints the lines on stderr as before: `alpha --method certified --progress` on the seed
# arm shows "alpha: certified: ..." lines once a second from 1 s on, one line each, stdout clean;
# --quiet shows none.
# Usage: alpha_progress.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/alpha_progress.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
SEED="$SRC/arms/seed-3r.yaml"
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
LINE='^alpha: certified: [0-9]+ s, [0-9]+ boxes \([0-9]+ open\), \[[0-9.e+-]+, [0-9.e+-]+\], gap [0-9.e+-]+$'

# --rtol 0 cannot be reached: the search runs its whole --max-seconds 2.5 and reports at 1 s and 2 s.
"$EJTUNE" alpha "$SEED" --method certified --progress --rtol 0 --max-seconds 2.5 --json \
  > "$WORK/stdout" 2> "$WORK/stderr" || fail "alpha --progress: exit $?: $(head -3 "$WORK/stderr")"
n="$(grep -cE "$LINE" "$WORK/stderr")"
[[ $n -ge 1 ]] || fail "alpha --progress: no progress line on stderr: $(head -3 "$WORK/stderr")"
others="$(grep -vcE "$LINE" "$WORK/stderr")"
[[ $others -eq 0 ]] || fail "alpha --progress: $others other lines on stderr: $(grep -vE "$LINE" "$WORK/stderr" | head -3)"
/usr/bin/python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); assert j["alpha"]["method"] == "certified", j' \
  "$WORK/stdout" || fail "alpha --progress --json: stdout is not the result alone"

# The command as a user types it (default --rtol), with --progress: the same lines, if it runs 1 s.
"$EJTUNE" alpha "$SEED" --method certified --progress > "$WORK/stdout" 2> "$WORK/stderr" \
  || fail "alpha --method certified --progress: exit $?"
others="$(grep -vcE "$LINE" "$WORK/stderr")"
[[ $others -eq 0 ]] || fail "alpha --method certified --progress: unexpected stderr: $(head -3 "$WORK/stderr")"

"$EJTUNE" alpha "$SEED" --method certified --quiet --rtol 0 --max-seconds 2.5 > "$WORK/stdout" 2> "$WORK/stderr" \
  || fail "alpha --quiet: exit $?"
[[ ! -s "$WORK/stderr" ]] || fail "alpha --quiet: stderr not empty: $(head -3 "$WORK/stderr")"

[[ $failures -eq 0 ]] && echo "alpha_progress: ok" || echo "alpha_progress: $failures failures"
exit $((failures > 0))
