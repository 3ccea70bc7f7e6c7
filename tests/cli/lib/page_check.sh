# Sourced by the page tests (region_page.sh, reproduce_page.sh); not a test itself (the test glob
# in tests/CMakeLists.txt takes tests/cli/*.sh only). Opens an HTML page as a person would, in
# headless Chromium (Debian `chromium`), and asks whether its figures show: the screenshot must
# have far more coloured pixels than one of the same page with its images taken out.
# The caller defines WORK (a scratch directory), PY (the Python interpreter) and fail MESSAGE.

# Fails at once when there is no Chromium to open the page with.
require_chromium() {
  command -v chromium > /dev/null || fail "chromium is not installed (scripts/install-deps.sh installs it)"
}

# shot PAGE PNG: a 1200×2000 screenshot of PAGE, nothing fetched, a fresh profile each time.
shot() {
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$(mktemp -d "$WORK/profile.XXXXXX")" \
    --screenshot="$2" --window-size=1200,2000 "file://$1" > /dev/null 2>&1 || true
  [[ -s "$2" ]] || fail "chromium wrote no screenshot of $1"
}

# page_shows_figures PAGE: fails unless PAGE's screenshot shows its figures.
page_shows_figures() {
  # The same page without its images: the reference for "the figures show".
  "$PY" - "$1" "$WORK/bare.html" <<'PYEOF'
import re, sys
html = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r'<img [^>]*>', '', html))
PYEOF
  shot "$1" "$WORK/page.png"
  shot "$WORK/bare.html" "$WORK/bare.png"

  # Counts the coloured pixels of a PNG (channel spread > 60: plot lines and maps, not black or
  # grey text nor the page's pale table shading), with the standard library only (zlib + PNG filters).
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
}
