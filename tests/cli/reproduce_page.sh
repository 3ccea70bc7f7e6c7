#!/usr/bin/env bash
# `ejtune reproduce --out DIR --json`: the five seed scenarios (SPEC §7) with every figure kind the
# seed report shows, one JSON per scenario, and index.html — self-contained, and showing its
# figures when opened in headless Chromium (the screenshot has far more non-white pixels than the
# page with its images taken out).
# Usage: reproduce_page.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
WORK="$(mktemp -d "${TMPDIR:-/tmp}/reproduce_page.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$SRC/tests/cli/lib/page_check.sh"
require_chromium

"$EJTUNE" reproduce --out "$WORK/out" --json > "$WORK/out.json" 2> "$WORK/err" || { cat "$WORK/err"; fail "reproduce failed"; }
"$PY" - "$WORK/out" "$WORK/out.json" <<'PYEOF' || fail "outputs"
import json, os, re, sys
out, printed = sys.argv[1], json.load(open(sys.argv[2]))
names = ["high", "medium", "medium-zero", "low", "low-kd200"]
assert [s["name"] for s in printed["scenarios"]] == names
assert printed["figures"] == {"written": 30, "rendered": 30}, printed["figures"]
for s in printed["scenarios"]:
    assert s["report_saw"], s
    j = json.load(open(os.path.join(out, s["name"] + ".json")))
    for key in ("updates", "final", "converged", "convergence_time", "diverged", "peak_torque"):
        assert key in j["iterative"], (s["name"], key)
    assert j["measured"]["converged"] == s["converged"]
    for kind in ("errors", "theta-delta", "torques", "learned-u", "theta-d", "pd-vs-iterative"):
        for ext in (".dat", ".gp", ".svg", ".png"):
            assert os.path.exists(os.path.join(out, s["name"], s["name"] + "-" + kind + ext)), (s["name"], kind, ext)
    assert os.path.exists(os.path.join(out, s["name"], "timeseries.csv"))
html = open(os.path.join(out, "index.html")).read()
images = re.findall(r'<img [^>]*src="([^"]*)"', html)
assert len(images) == 30, len(images)
assert all(src.startswith("data:image/png;base64,") for src in images)
assert not re.search(r'(src|href)="(https?:|//)', html)
for s in printed["scenarios"]:
    assert s["report_saw"] in html
assert os.path.exists(os.path.join(out, "report.md"))
PYEOF

page_shows_figures "$WORK/out/index.html"
echo "reproduce_page: ok"
