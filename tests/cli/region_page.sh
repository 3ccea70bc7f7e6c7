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
command -v chromium > /dev/null || fail "chromium is not installed (scripts/install-deps.sh installs it)"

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

# The same page without its images: the reference for "the figures show".
"$PY" - "$WORK/out/report.html" "$WORK/bare.html" <<'PYEOF'
import re, sys
html = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r'<img [^>]*>', '', html))
PYEOF

shot() {
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$(mktemp -d "$WORK/profile.XXXXXX")" \
    --screenshot="$2" --window-size=1200,2000 "file://$1" > /dev/null 2>&1 || true
  [[ -s "$2" ]] || fail "chromium wrote no screenshot of $1"
}
shot "$WORK/out/report.html" "$WORK/page.png"
shot "$WORK/bare.html" "$WORK/bare.png"

# Counts the coloured pixels of a PNG (channel spread > 60: plot lines and maps, not black or grey
# text nor the page's pale table shading), with the standard library only (zlib + PNG filters).
"$PY" - "$WORK/page.png" "$WORK/bare.png" <<'PYEOF' || fail "the screenshot does not show the figures"
import struct, sys, zlib
def coloured(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    assert depth == 8 and color in (2, 6), (depth, color)
    bpp = 3 if color == 2 else 4
    raw, stride = zlib.decompress(idat), width * bpp
    prev, count, k = bytearray(stride), 0, 0
    for _ in range(height):
        f, line = raw[k], bytearray(raw[k + 1:k + 1 + stride])
        k += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for i in range(0, stride, bpp):
            if max(line[i], line[i + 1], line[i + 2]) - min(line[i], line[i + 1], line[i + 2]) > 60:
                count += 1
        prev = line
    return count, width * height
page, total = coloured(sys.argv[1])
bare, _ = coloured(sys.argv[2])
print(f"coloured pixels: page {page} of {total}, without images {bare}")
assert page - bare > 10000, "no figure shows"
assert page > 5 * max(bare, 1), "the figures add too little"
PYEOF
echo "region_page: ok"
