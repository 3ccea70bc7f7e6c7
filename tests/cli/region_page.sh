#!/usr/bin/env bash
# `ejtune region --out DIR` on a small plane, opened as a person would: report.html in headless
# Chromium (Debian `chromium`), and the screenshot must show the figures — far more non-white
# pixels than the same page with its images taken out. Also: the page is self-contained (every
# image embedded, nothing fetched), region.json has SPEC §8's keys, samples.csv every sample.
# Usage: region_page.sh EJTUNE SOURCE_DIR
set -euo pipefail
EJTUNE="$1"
SRC="$2"
PY=/usr/bin/python3
WORK="$(mktemp -d "${TMPDIR:-/tmp}/region_page.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$SRC/tests/cli/lib/page_check.sh"
require_chromium

"$EJTUNE" region "$SRC/arms/seed-3r.yaml" --stiffness 2100,4500,1500 --kp 200 --kd 150 --beta 0.3 \
  --q0=-pi/2,0,0 --qd=0,0,0 --duration 24 \
  --x stiffness_scale:0.2:4 --y kp_scale:0.5:4 --resolution 12 --coarse 5 --threads 2 \
  --out "$WORK/out" --json > "$WORK/region.json.out" 2> "$WORK/region.err" || { cat "$WORK/region.err"; fail "region exited $?"; }

"$PY" - "$WORK/out" "$WORK/region.json.out" <<'PYEOF' || fail "outputs"
import csv, json, os, re, sys
out, printed = sys.argv[1], json.load(open(sys.argv[2]))
r = json.load(open(os.path.join(out, "region.json")))
for key in ("theory", "static", "simulated"):
    assert isinstance(r[key]["area"], float), key
    assert 0.0 <= r[key]["area"] <= r["domain_area"] + 1e-9, key
assert "overlap" in r and "theory_simulated" in r["overlap"]
assert r["overlap"]["theory_simulated"] <= min(r["theory"]["area"], r["simulated"]["area"]) + 1e-9
assert r["simulations"]["full_grid"] == 144
assert printed["theory"]["area"] == r["theory"]["area"]
# α computed (no --alpha): the certified upper end of the bracket, the seed arm's 339.44 (SPEC §1)
assert r["alpha"]["source"].startswith("certified"), r["alpha"]
assert abs(r["alpha"]["value"] - 339.44) < 0.01, r["alpha"]
rows = list(csv.DictReader(open(os.path.join(out, "samples.csv"))))
assert len(rows) == r["samples"], (len(rows), r["samples"])
assert sum(row["simulated"] == "1" for row in rows) == r["simulations"]["used"]
html = open(os.path.join(out, "report.html")).read()
images = re.findall(r'<img [^>]*src="([^"]*)"', html)
assert len(images) >= 3, len(images)
assert all(src.startswith("data:image/png;base64,") for src in images), "an image is not embedded"
assert not re.search(r'(src|href)="(https?:|//)', html), "the page fetches something"
for name in ("convergence-time", "iterations", "samples", "point1-errors", "point1-pd-vs-iterative"):
    for ext in (".gp", ".svg", ".png"):
        assert os.path.exists(os.path.join(out, name + ext)), name + ext
for data in ("convergence-time.dat", "iterations.dat", "samples-converged.dat", "point1-errors.dat"):
    assert os.path.exists(os.path.join(out, data)), data
assert os.path.exists(os.path.join(out, "report.md"))
PYEOF

page_shows_figures "$WORK/out/report.html"
echo "region_page: ok"
