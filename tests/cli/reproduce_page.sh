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
command -v chromium > /dev/null || fail "chromium is not installed (scripts/install-deps.sh installs it)"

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
open(os.path.join(sys.argv[1], "..", "bare.html"), "w").write(re.sub(r'<img [^>]*>', '', html))
PYEOF

shot() {
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$(mktemp -d "$WORK/profile.XXXXXX")" \
    --screenshot="$2" --window-size=1200,2000 "file://$1" > /dev/null 2>&1 || true
  [[ -s "$2" ]] || fail "chromium wrote no screenshot of $1"
}

shot "$WORK/out/index.html" "$WORK/page.png"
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
echo "reproduce_page: ok"
