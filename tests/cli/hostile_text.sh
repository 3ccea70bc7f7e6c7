#!/usr/bin/env bash
# User text in reports (issue 15): an arm name with markup, a table separator and a newline is
# escaped in report.html and report.md (no raw <script>, no table row broken by the newline);
# Markdown's own syntax too (issue 25): a name that spells a link or emphasis is shown as typed.
# Usage: hostile_text.sh EJTUNE SOURCE_DIR
set -uo pipefail
EJTUNE="$1"
SRC="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/hostile_text.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
source "$SRC/tests/cli/lib/hostile.sh"
{
  printf 'name: "a|b <script>alert(1)</script> [click](javascript:alert(2)) __init__\\nsecond line"\n'
  sed -n '/^kind:/,$p' "$SRC/arms/seed-3r.yaml"
} > "$WORK/arm.yaml"

timeout 120 "$EJTUNE" region "$WORK/arm.yaml" --x kp_scale:0.5:1.5 --y kd_scale:0.5:1.5 --kp 600,500,400 --kd 200 \
  --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --alpha 339.44 --no-simulation --resolution 5 --coarse 3 --quiet \
  --out "$WORK/r" --json > "$WORK/stdout" 2> "$WORK/stderr" || fail "region: exit $?: $(head -3 "$WORK/stderr")"
md="$WORK/r/report.md"
html="$WORK/r/report.html"
[[ -s "$md" && -s "$html" ]] || fail "no report written"
grep -qF "<script>" "$md" && fail "report.md holds a raw <script>"
grep -qF "<script>" "$html" && fail "report.html holds a raw <script>"
grep -qF "&lt;script&gt;" "$md" || fail "report.md does not show the name escaped"
grep -q "^second line" "$md" && fail "the newline in the name broke a line of report.md"
grep -qP '(?<!\\)\]\(javascript:' "$md" && fail "report.md holds a live Markdown link from the name"
grep -qF "__init__" "$md" && fail "report.md holds the name's __init__ unescaped (bold in Markdown)"
grep -qF '[click\](javascript:alert(2))' "$md" || fail "report.md does not show the link escaped"
# Every line of a Markdown table starts and ends with '|'.
python3 - "$md" <<'PY' || fail "a table row of report.md is broken"
import sys
rows = [l.rstrip("\n") for l in open(sys.argv[1], encoding="utf-8", errors="replace")]
inside = False
for l in rows:
    if l.startswith("|"):
        inside = True
        if not l.endswith("|"):
            sys.exit("row does not end with |: " + l)
    elif inside and l.strip():
        sys.exit("text right after a table row: " + l)
    else:
        inside = False
PY

# simulate's report: the arm file's path (it names the run) in a directory of a hostile name.
mkdir -p "$WORK/<img src=x onerror=alert(3)> [p](javascript:x)"
cp "$WORK/arm.yaml" "$WORK/<img src=x onerror=alert(3)> [p](javascript:x)/arm.yaml"
timeout 120 "$EJTUNE" simulate "$WORK/<img src=x onerror=alert(3)> [p](javascript:x)/arm.yaml" --kp 600,500,400 --kd 200 \
  --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --duration 4 --out "$WORK/s" --json > "$WORK/stdout" 2> "$WORK/stderr" ||
  fail "simulate: exit $?: $(head -3 "$WORK/stderr")"
md="$WORK/s/report.md"
[[ -s "$md" && -s "$WORK/s/report.html" ]] || fail "simulate wrote no report"
grep -qF "<img src=x" "$WORK/s/report.html" && fail "report.html holds the path's raw <img"
python3 - "$md" <<'PY' || fail "simulate's report.md carries the path's markup outside code"
import re, sys
text = open(sys.argv[1], encoding="utf-8").read()
outside = re.sub(r"(?ms)^(`{3,})\n.*?^\1\n", "", text)  # fenced code shows text as typed
for raw in (r"<img", r"(?<!\\)\]\(javascript:"):
    if re.search(raw, outside):
        sys.exit(raw + " outside a code block")
PY
finish
