# Shared checks of the hostile-input tests (tests/cli/hostile_*.sh), sourced after EJTUNE and WORK
# are set. A case fails with a line "FAIL label: why" and counts in $failures.
failures=0

# json_field FILE EXPR: prints the Python expression EXPR evaluated on the JSON in FILE as `j`
# ("INVALID" when FILE is not one JSON document).
json_field() {
  python3 -c '
import json, sys
try:
    j = json.load(open(sys.argv[1]))
except Exception:
    print("INVALID"); sys.exit(0)
print(eval(sys.argv[2]))' "$1" "$2"
}

# expect_bad LABEL PATTERN... -- ARGS...: `ejtune ARGS --json --out DIR` must exit 2, print every
# PATTERN (fixed strings) on stderr, print one JSON object {"error": {...}, "exit": 2} on stdout
# whose message holds the first PATTERN, and create nothing at DIR. Runs under `timeout 60`, or
# `timeout $EXPECT_SECONDS` when that is set (EXPECT_SECONDS=10 expect_bad ...: it must answer sooner).
expect_bad() {
  local label="$1"
  shift
  local patterns=()
  while [[ "$1" != "--" ]]; do patterns+=("$1"); shift; done
  shift
  local out="$WORK/out-$RANDOM$RANDOM"
  timeout "${EXPECT_SECONDS:-60}" "$EJTUNE" "$@" --json --out "$out" > "$WORK/stdout" 2> "$WORK/stderr"
  local rc=$?
  local why=""
  [[ $rc -eq 2 ]] || why+=" exit $rc (want 2);"
  [[ -e "$out" ]] && why+=" --out DIR was created;"
  local p
  for p in "${patterns[@]}"; do grep -qF -- "$p" "$WORK/stderr" || why+=" stderr lacks '$p';"; done
  local exit_field message
  exit_field="$(json_field "$WORK/stdout" 'j["exit"]')"
  [[ "$exit_field" == 2 ]] || why+=" stdout JSON exit is '$exit_field' (want 2);"
  message="$(json_field "$WORK/stdout" 'j["error"]["message"]')"
  [[ ${#patterns[@]} -eq 0 || "$message" == *"${patterns[0]}"* ]] || why+=" JSON message lacks '${patterns[0]}';"
  if [[ -n "$why" ]]; then
    echo "FAIL $label:$why"
    sed 's/^/    stderr: /' "$WORK/stderr" | head -5
    sed 's/^/    stdout: /' "$WORK/stdout" | head -8
    failures=$((failures + 1))
  fi
}

# expect_json_key LABEL EXPR WANT: the last stdout (WORK/stdout) evaluates EXPR to WANT.
expect_json() {
  local label="$1" expr="$2" want="$3"
  local got
  got="$(json_field "$WORK/stdout" "$expr")"
  if [[ "$got" != "$want" ]]; then
    echo "FAIL $label: $expr is '$got', want '$want'"
    failures=$((failures + 1))
  fi
}

fail() {
  echo "FAIL $1"
  failures=$((failures + 1))
}

finish() {
  if [[ $failures -gt 0 ]]; then
    echo "$failures failure(s)"
    exit 1
  fi
  echo "all passed"
}
