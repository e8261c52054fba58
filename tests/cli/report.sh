# End-to-end: the report of each command's bundled example (lhdopt report DIR and --report):
# the page is produced and self-contained, every <img> is an embedded PNG, every PNG decodes
# and is not blank, every number traced to a file (data-src) equals that file's value, and a
# folder that is not lhdopt's is an error that writes nothing.
source "$(dirname "$0")/lib.bash" "$@"
export OMP_NUM_THREADS=2

cat > "$WORK/opt.yaml" <<Y
name: seed-seat
vehicle: $SRC/studies/vehicles/seed-6dof.yaml
ensemble:
  scenarios:
    - {name: loaded, load_case: loaded, road: C, speed_kmh: 10, hours: 4}
    - {name: empty, load_case: empty, road: C, speed_kmh: 14, hours: 3}
design:
  - {param: seat.kz, lower: 2000, upper: 60000}
  - {param: seat.cz, lower: 50, upper: 5000}
objectives:
  - a8
  - {metric: travel, connection: seat, sigma: 3}
constraints:
  - {name: seat_travel, type: travel, connection: seat, sigma: 3, limit: 0.03}
optimizer: {algorithm: slsqp, starts: 2, seed: 7, max_evaluations: 200, pareto_points: 5}
Y

expect_status 0 -- "$LHDOPT" report --help
expect_grep "$WORK/out" "usage: lhdopt report DIR"
expect_status 2 -- "$LHDOPT" report

# the commands that take --report, and lhdopt report on the others' folders (the examples
# the tests of each command run)
expect_status 0 -- "$LHDOPT" optimize "$WORK/opt.yaml" --out "$WORK/optimize" --report
expect_status 0 -- "$LHDOPT" modes r1700g.yaml --export "$WORK/modes" --report
expect_status 0 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration 4 \
  --out "$WORK/simulate" --report
expect_status 0 -- "$LHDOPT" doe doe-seat.yaml --out "$WORK/doe" --report
expect_status 0 -- "$LHDOPT" sensitivity sensitivity-seat.yaml --out "$WORK/sensitivity" --report
expect_status 0 -- "$LHDOPT" seattest retrofit-seat.yaml --out "$WORK/seattest" --report
expect_status 0 -- "$LHDOPT" response default.yaml --out "$WORK/response"
expect_status 0 -- "$LHDOPT" report "$WORK/response"
expect_grep "$WORK/out" "$WORK/response/report.html"
# retrofit's bundled example takes too long for this test: a folder as it writes one (the
# first options of retrofit-seat.yaml)
mkdir -p "$WORK/retrofit"
cat > "$WORK/retrofit/retrofit.csv" <<'CSV'
option,seat_kz_N_per_m,seat_cz_N_s_per_m,seat_kx_N_per_m,seat_cx_N_s_per_m,stroke_m,a8_m_per_s2,a8_change_percent,a8_vector_m_per_s2,vdv8_m_per_s1_75,sigma,travel_m,travel_limit_m,feasible,eu_action_exceeded,eu_limit_exceeded,hours_to_action_h,hours_to_limit_h,status,seat_ky_N_per_m,seat_cy_N_s_per_m,a8_x_m_per_s2,a8_y_m_per_s2,a8_z_m_per_s2,a8_axis,reason
current seat,15476,820,76430,1217,0.1,0.8745166825617237,0,1.2910378608771191,17.192822750848823,3,0.030592454057276754,0.05,1,1,0,2.2882414664268045,12.104797357397791,ok,76430,1217,0.8745166825617237,0.6953278784687906,0.6469300360653351,x,
"mechanical, 2.2 Hz, zeta 0.3",23120.140485815893,1003.5503572627235,76430,1217,0.08,0.8748565527485745,0.038863773971153925,1.3620464640183532,17.19711539107496,3,0.02556865045296624,0.04,1,1,0,2.286463908750055,12.095394077287787,ok,76430,1217,0.8748565527485745,0.6952908671404033,0.778695827861512,x,
"mechanical, 1.6 Hz, zeta 0.35",12228.83463712576,851.4972728289774,76430,1217,0.1,0.8745742683173183,0.006584866446002202,1.2307665298970276,17.193506025522122,3,0.02750979909038792,0.05,1,1,0,2.2879401409009033,12.103203345365776,ok,76430,1217,0.8745742683173183,0.6952205625366602,0.5163085024849078,x,
CSV
expect_status 0 -- "$LHDOPT" report "$WORK/retrofit"
expect_status 0 -- "$LHDOPT" calibrate calibration-example.yaml --out "$WORK/calibrate"
expect_status 0 -- "$LHDOPT" report "$WORK/calibrate"
expect_status 0 -- "$LHDOPT" wbv "$SRC/studies/calibration/haul_loaded.csv" --hours 2.5 --bands --out "$WORK/wbv"
expect_status 0 -- "$LHDOPT" report "$WORK/wbv"
# a second report replaces the first whole
touch "$WORK/retrofit/figures/stale.png"
expect_status 0 -- "$LHDOPT" report "$WORK/retrofit"
expect_no_file "$WORK/retrofit/figures/stale.png"
expect_status 2 -- "$LHDOPT" modes r1700g.yaml --report
expect_status 2 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --report

# not an output folder: an error, nothing written
mkdir -p "$WORK/empty"
echo "a,b" > "$WORK/empty/other.csv"
expect_status 1 -- "$LHDOPT" report "$WORK/empty"
expect_grep "$WORK/err" "no output folder of lhdopt"
expect_no_file "$WORK/empty/report.html"
expect_no_file "$WORK/empty/figures"
expect_status 1 -- "$LHDOPT" report "$WORK/missing"
# a malformed file: its location, nothing written
mkdir -p "$WORK/bad"
printf 'point,seat_kz_N_per_m,a8_m_per_s2\n1,2\n' > "$WORK/bad/doe.csv"
expect_status 1 -- "$LHDOPT" report "$WORK/bad"
expect_grep "$WORK/err" "doe.csv:2:1: error: 2 fields, the header has 3"
expect_no_file "$WORK/bad/report.html"
expect_no_file "$WORK/bad/figures"

# the pages themselves
for d in optimize modes simulate doe sensitivity seattest response retrofit calibrate wbv; do
  if python3 - "$WORK/$d" >"$WORK/check" 2>&1 <<'PY'
import csv, json, math, os, re, struct, sys, zlib, base64

folder = sys.argv[1]
page = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
fail = []

def png_pixels(data):
    """Decode an 8-bit RGB(A)/grey PNG (stdlib only); returns (width, height, luminances of
    every fourth pixel of every fourth row)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (0, 2, 4, 6), "unsupported PNG %d/%d" % (depth, ctype)
            bpp = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    assert len(raw) == h * (stride + 1), "truncated image data"
    # bytewise addition mod 256 of whole rows at once (the Up filter): 7-bit lanes plus the
    # top bit by exclusive or, so that no carry crosses a byte
    m7 = int.from_bytes(b"\x7f" * stride, "big")
    m8 = int.from_bytes(b"\x80" * stride, "big")
    prev = bytes(stride)
    lum = []
    for y in range(h):
        f = raw[y * (stride + 1)]
        cur = raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)]
        if f == 0:
            line = cur
        elif f == 2:
            a, b = int.from_bytes(cur, "big"), int.from_bytes(prev, "big")
            line = (((a & m7) + (b & m7)) ^ ((a ^ b) & m8)).to_bytes(stride, "big")
        elif f in (1, 3, 4):
            line = bytearray(cur)
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = prev[i]
                if f == 1: line[i] = (line[i] + a) & 255
                elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
                else:
                    c = prev[i - bpp] if i >= bpp else 0
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pick = a if pa <= pb and pa <= pc else b if pb <= pc else c
                    line[i] = (line[i] + pick) & 255
            line = bytes(line)
        else:
            raise AssertionError("bad filter %d in row %d" % (f, y))
        prev = line
        if y % 4 == 0:
            for x in range(0, w, 4):
                px = line[x * bpp:x * bpp + 3] if bpp >= 3 else line[x * bpp:x * bpp + 1] * 3
                lum.append(0.299 * px[0] + 0.587 * px[1] + 0.114 * px[2])
    return w, h, lum

def not_blank(data, what):
    w, h, lum = png_pixels(data)
    mean = sum(lum) / len(lum)
    var = sum((v - mean) ** 2 for v in lum) / len(lum)
    dark = sum(1 for v in lum if v < 128) / len(lum)
    if w < 300 or h < 200 or var < 100 or dark < 0.003:
        fail.append("%s: blank or tiny (%dx%d, variance %.1f, dark %.4f)" % (what, w, h, var, dark))

# self-contained: no script, nothing fetched from elsewhere
if re.search(r"<script|<link |\ssrc=\"(?!data:)|url\(", page):
    fail.append("the page loads something from outside")
imgs = re.findall(r"<img [^>]*src=\"([^\"]*)\"", page)
if not imgs and not folder.endswith("modes"):
    fail.append("no figure")
figs = os.path.join(folder, "figures")
names = sorted(os.listdir(figs)) if os.path.isdir(figs) else []
pngs = {n: open(os.path.join(figs, n), "rb").read() for n in names if n.endswith(".png")}
if len(pngs) != len(imgs):
    fail.append("%d PNG files, %d figures on the page" % (len(pngs), len(imgs)))
files = set(pngs.values())
for i, src in enumerate(imgs):
    if not src.startswith("data:image/png;base64,"):
        fail.append("img %d is not an embedded PNG" % i)
    elif base64.b64decode(src.split(",", 1)[1]) not in files:
        fail.append("img %d is none of the figures' PNG files" % i)
for n, data in pngs.items():
    not_blank(data, n)
    svg = os.path.join(figs, n[:-4] + ".svg")
    if not os.path.exists(svg) or b"<svg" not in open(svg, "rb").read(2000):
        fail.append(n + ": no SVG beside it")

# every traced number: the title is the file's text, the shown text its rounding
def shown(v, text):
    if re.fullmatch(r"-?[0-9]{1,7}", text): return text
    if v == 0: return "0"
    e = math.floor(math.log10(abs(v)))
    return "%.*f" % (3 - e if e < 3 else 0, v) if -3 <= e < 7 else "%.3e" % v

def unescape(t):
    return (t.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", '"')
             .replace("&#39;", "'").replace("&amp;", "&"))

tables, docs, checked = {}, {}, 0
for src, title, text in re.findall(
        r"<span class=\"num\" data-src=\"([^\"]*)\" title=\"([^\"]*)\">([^<]*)</span>", page):
    src, title, text = unescape(src), unescape(title), unescape(text)
    if src.count(":") == 1 and src.split(":")[0].endswith(".json"):
        name, path = src.split(":")
        if name not in docs:
            docs[name] = json.load(open(os.path.join(folder, name)))
        v = docs[name]
        for key in path.strip("/").split("/"):
            v = v[int(key)] if isinstance(v, list) else v[key]
    else:
        name, row, col = src.rsplit(":", 2)
        if name not in tables:
            tables[name] = list(csv.DictReader(open(os.path.join(folder, name), newline="")))
        v = tables[name][int(row) - 1][col]
    if isinstance(v, bool) or v is None:
        fail.append("%s: a number on the page, %r in the file" % (src, v))
        continue
    if float(title) != float(v) or text != shown(float(v), title):
        fail.append("%s: page shows %s (title %s), the file has %r" % (src, text, title, v))
    checked += 1
if folder.endswith(("optimize", "response", "simulate")) and checked < 10:
    fail.append("only %d numbers traced to the files" % checked)
for f in fail:
    print("  " + f)
sys.exit(1 if fail else 0)
PY
  then PASSES=$((PASSES + 1))
  else echo "FAIL: report of $d"; cat "$WORK/check"; FAILS=$((FAILS + 1))
  fi
done
# the JSON numbers of the response page include the shift's A(8) and the hours to the EU values
expect_grep "$WORK/response/report.html" 'data-src="summary.json:/a8_m_per_s2"'
expect_grep "$WORK/response/report.html" 'data-src="summary.json:/eu_2002_44_ec/hours_to_action"'
expect_grep "$WORK/optimize/report.html" 'data-src="summary.json:/best/objectives/a8_m_per_s2"'
expect_grep "$WORK/optimize/report.html" "source"
finish
