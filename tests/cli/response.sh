# End-to-end: lhdopt response on the bundled default study; file contracts; errors; threads.
source "$(dirname "$0")/lib.bash" "$@"

expect_status 0 -- "$LHDOPT" response --help
expect_grep "$WORK/out" "usage: lhdopt response STUDY.yaml"
expect_status 2 -- "$LHDOPT" response
expect_status 2 -- "$LHDOPT" response default.yaml --method guess

expect_status 0 -- "$LHDOPT" response default.yaml --out "$WORK/out1" --threads 1
expect_grep "$WORK/out" "daily exposure over 7.00 h"
for f in scenarios.csv psd.csv summary.json; do
  [ -s "$WORK/out1/$f" ] && PASSES=$((PASSES + 1)) || { echo "FAIL: no $f"; FAILS=$((FAILS + 1)); }
done
expect_grep "$WORK/out1/scenarios.csv" \
  "scenario,load_case,road,speed_kmh,hours,awx_m_per_s2,awy_m_per_s2,awz_m_per_s2,av_m_per_s2,"
expect_grep "$WORK/out1/scenarios.csv" "seat_dz_rms_m"
expect_grep "$WORK/out1/scenarios.csv" "tyre_fl_load_rms_N"
expect_grep "$WORK/out1/psd.csv" "scenario,freq_hz,ax_psd_m2_per_s4_per_hz"
for key in '"a8_m_per_s2"' '"a8_vector_m_per_s2"' '"eu_2002_44_ec"' '"iso2631_caution_zone"' '"scenarios"'; do
  expect_grep "$WORK/out1/summary.json" "$key"
done
# each scenario says which path gave its numbers: a critically damped seat (a defective state
# matrix) is handed from the covariance path to the frequency path
python3 -c 'import math; print("name: critical\nbodies:\n  - {name: seat, mass: 100, cg: [0, 0, 1], dofs: [z]}\nconnections:\n  - {name: spring, a: seat, b: road, point: [0, 0, 0], kz: 1.0e5, cz: %.17g}\nseat: {body: seat, point: [0, 0, 1]}" % (2 * math.sqrt(1.0e5 * 100)))' > "$WORK/critical.yaml"
printf 'name: critical\nvehicle: %s\nensemble:\n  scenarios:\n    - {name: s, load_case: empty, road: C, speed_kmh: 18, hours: 1}\n' "$WORK/critical.yaml" > "$WORK/critical-study.yaml"
expect_status 0 -- "$LHDOPT" response "$WORK/critical-study.yaml" --format json
python3 - "$WORK/out" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: method used"; FAILS=$((FAILS + 1)); }
import json, sys
d = json.load(open(sys.argv[1]))
assert d["method"] == "covariance" and d["scenarios"][0]["method"] == "frequency", d["scenarios"][0]
PY
# a failed scenario says why: the model's own message reaches the table, the summary and stderr
printf 'name: free\nbodies:\n  - {name: box, mass: 10, cg: [0, 0, 1], dofs: [x, z]}\nconnections:\n  - {name: s, a: box, b: road, point: [0, 0, 0], kz: 1e4}\nseat: {body: box, point: [0, 0, 1]}\n' > "$WORK/free.yaml"
printf 'name: free-study\nvehicle: %s\nensemble:\n  scenarios:\n    - {name: s, load_case: empty, road: C, speed_kmh: 10, hours: 1}\n' "$WORK/free.yaml" > "$WORK/free-study.yaml"
expect_status 1 -- "$LHDOPT" response "$WORK/free-study.yaml"
expect_grep "$WORK/out" "load case empty: stiffness matrix is singular: nothing restrains motion along box.x"
expect_grep "$WORK/err" "lhdopt: response: scenario s: load case empty: stiffness matrix is singular"
# A(8) in the summary equals the hand aggregation of the rows: 1.4 sqrt(sum awx^2 T / 8 h) etc.
python3 - "$WORK/out1" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: A(8) aggregation"; FAILS=$((FAILS + 1)); }
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/scenarios.csv")))
s = json.load(open(d + "/summary.json"))
k = {"x": 1.4, "y": 1.4, "z": 1.0}
a8 = {ax: k[ax] * math.sqrt(sum(float(r["aw%s_m_per_s2" % ax]) ** 2 * float(r["hours"]) for r in rows) / 8)
      for ax in "xyz"}
assert abs(max(a8.values()) - s["a8_m_per_s2"]) < 1e-12 * s["a8_m_per_s2"], (a8, s["a8_m_per_s2"])
assert abs(math.sqrt(sum(v * v for v in a8.values())) - s["a8_vector_m_per_s2"]) < 1e-12
assert len(s["scenarios"]) == len(rows) == 5
PY
# Two threads: identical files
expect_status 0 -- "$LHDOPT" response default.yaml --out "$WORK/out2" --threads 2
expect_same "$WORK/out2/scenarios.csv" "$WORK/out1/scenarios.csv"
expect_same "$WORK/out2/summary.json" "$WORK/out1/summary.json"
# The frequency-domain path gives the same A(8) to 0.5 %
expect_status 0 -- "$LHDOPT" response default.yaml --method frequency --format json
python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["a8_m_per_s2"]; b=json.load(open(sys.argv[2]))["a8_m_per_s2"]; assert abs(a/b-1) < 5e-3, (a, b)' \
  "$WORK/out" "$WORK/out1/summary.json" && PASSES=$((PASSES + 1)) || { echo "FAIL: methods disagree"; FAILS=$((FAILS + 1)); }

# --bodies: a row per body CG and the seat pad; the seat-pad row (computed through
# lhd_body_response) equals the seat columns of scenarios.csv (lhd_response_evaluate)
expect_status 0 -- "$LHDOPT" response default.yaml --out "$WORK/out3" --bodies
expect_grep "$WORK/out" "acceleration at each body's CG and the seat pad"
expect_grep "$WORK/out3/bodies.csv" "scenario,point,x_m,y_m,z_m,awx_m_per_s2,awy_m_per_s2,awz_m_per_s2,ax_rms_0p4_100hz_m_per_s2"
python3 - "$WORK/out3" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: bodies.csv"; FAILS=$((FAILS + 1)); }
import csv, sys
d = sys.argv[1]
rows = {r["scenario"]: r for r in csv.DictReader(open(d + "/scenarios.csv"))}
pads = [r for r in csv.DictReader(open(d + "/bodies.csv")) if r["point"] == "seat_pad"]
assert len(pads) == len(rows) == 5
for p in pads:
    for ax in "xyz":
        a, b = float(p["aw%s_m_per_s2" % ax]), float(rows[p["scenario"]]["aw%s_m_per_s2" % ax])
        assert abs(a / b - 1) < 1e-10, (p["scenario"], ax, a, b)
PY

# The seat on the machine (the default vehicle's seat has a base on the cab floor): SEAT per axis
# in scenarios.csv, |T(f)| and both PSDs in transmissibility.csv, the day in summary.json and
# in one printed line
expect_status 0 -- "$LHDOPT" response default.yaml
expect_grep "$WORK/out" "SEAT on the machine (seat pad over the base at [-2.4, 0.55, 1.25] on cab"
expect_grep "$WORK/out1/scenarios.csv" \
  ",status,seat_x,seat_y,seat_z,base_awx_m_per_s2,base_awy_m_per_s2,base_awz_m_per_s2"
expect_grep "$WORK/out1/transmissibility.csv" \
  "scenario,freq_hz,transmissibility_x,transmissibility_y,transmissibility_z,seat_ax_psd_m2_per_s4"
expect_same "$WORK/out2/transmissibility.csv" "$WORK/out1/transmissibility.csv"
python3 - "$WORK/out1" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: SEAT"; FAILS=$((FAILS + 1)); }
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/scenarios.csv")))
tr = json.load(open(d + "/summary.json"))
day = tr["seat_transmission"]
assert day["base"] == {"body": "cab", "point_m": [-2.4, 0.55, 1.25]}, day["base"]
T = {r["scenario"]: float(r["hours"]) for r in rows}
for ax in "xyz":
    # the seat pad's r.m.s. is the scenario's own awx/awy/awz: SEAT x base = aw
    for r in rows:
        seat, base, aw = (float(r[k]) for k in ("seat_" + ax, "base_aw%s_m_per_s2" % ax,
                                                  "aw%s_m_per_s2" % ax))
        assert abs(seat * base / aw - 1) < 1e-12, (r["scenario"], ax, seat * base, aw)
    # the day: sqrt(sum T aw_seat^2) / sqrt(sum T aw_base^2)
    num = sum(T[r["scenario"]] * float(r["aw%s_m_per_s2" % ax]) ** 2 for r in rows)
    den = sum(T[r["scenario"]] * float(r["base_aw%s_m_per_s2" % ax]) ** 2 for r in rows)
    assert abs(day["seat_value"][ax] / math.sqrt(num / den) - 1) < 1e-12, ax
for s, r in zip(tr["scenarios"], rows):
    assert s["seat_value"] == {ax: float(r["seat_" + ax]) for ax in "xyz"}, s["scenario"]
# |T| is sqrt(G_seat / G_base); the ensemble rows are the hours-weighted PSDs' ratio; the seat
# pad's PSD is that of psd.csv
t = list(csv.DictReader(open(d + "/transmissibility.csv")))
psd = {(r["scenario"], r["freq_hz"]): r for r in csv.DictReader(open(d + "/psd.csv"))}
names = [r["scenario"] for r in rows]
assert sorted(set(r["scenario"] for r in t)) == sorted(names + ["ensemble"])
by = {}
for r in t:
    by.setdefault(r["freq_hz"], {})[r["scenario"]] = r
assert len(by) == 151
for f, at in by.items():
    for ax in "xyz":
        for n in names:
            r = at[n]
            g_seat = float(r["seat_a%s_psd_m2_per_s4_per_hz" % ax])
            g_base = float(r["base_a%s_psd_m2_per_s4_per_hz" % ax])
            assert abs(float(r["transmissibility_" + ax]) / math.sqrt(g_seat / g_base) - 1) < 1e-12
            assert g_seat == float(psd[(n, f)]["a%s_psd_m2_per_s4_per_hz" % ax])
        gs = sum(T[n] * float(at[n]["seat_a%s_psd_m2_per_s4_per_hz" % ax]) for n in names)
        gb = sum(T[n] * float(at[n]["base_a%s_psd_m2_per_s4_per_hz" % ax]) for n in names)
        assert abs(float(at["ensemble"]["transmissibility_" + ax]) / math.sqrt(gs / gb) - 1) < 1e-12
PY
# Without a base the outputs are those of a vehicle without the feature: the columns up to
# status the same, no transmissibility.csv, no seat_transmission key, no SEAT line
mkdir -p "$WORK/nobase"
python3 - "$SRC/studies/vehicles/r1700g.yaml" "$WORK/nobase/r1700g.yaml" <<'PY'
import sys
s = open(sys.argv[1]).read()
a = s.index("  base:\n")
b = s.index("  operator_mass_kg:", a)
open(sys.argv[2], "w").write(s[:a] + s[b:])
PY
sed 's|vehicle: vehicles/r1700g.yaml|vehicle: r1700g.yaml|' "$SRC/studies/default.yaml" \
  > "$WORK/nobase/default.yaml"
expect_status 0 -- "$LHDOPT" response "$WORK/nobase/default.yaml" --out "$WORK/nobase/out"
expect_no_file "$WORK/nobase/out/transmissibility.csv"
awk -F, -v OFS=, '{ NF -= 6; print }' "$WORK/out1/scenarios.csv" > "$WORK/nobase/cut.csv"
expect_same "$WORK/nobase/out/scenarios.csv" "$WORK/nobase/cut.csv"
expect_same "$WORK/nobase/out/psd.csv" "$WORK/out1/psd.csv"
if grep -q "seat_transmission\|seat_value\|SEAT" "$WORK/nobase/out/summary.json" "$WORK/out"; then
  echo "FAIL: seat transmission without a base"; FAILS=$((FAILS + 1))
else PASSES=$((PASSES + 1)); fi
# A base on a body the vehicle does not have: file:line:col and key, nothing written
sed 's/^    body: cab$/    body: cabin/' "$SRC/studies/vehicles/r1700g.yaml" \
  > "$WORK/nobase/r1700g.yaml"
expect_status 1 -- "$LHDOPT" response "$WORK/nobase/default.yaml" --out "$WORK/nobase/bad"
expect_grep "$WORK/err" \
  "r1700g.yaml:161:11: error: seat base on unknown body 'cabin' (key seat.base.body)"
expect_no_file "$WORK/nobase/bad"

# Errors name file:line:col and key; nothing is written
mkdir -p "$WORK/bad"
cp "$SRC/studies/vehicles/r1700g.yaml" "$WORK/bad/r1700g.yaml"
cat > "$WORK/bad/study.yaml" <<'Y'
name: bad
vehicle: r1700g.yaml
ensemble:
  scenarios:
    - {name: a, load_case: loaded, road: Q, speed_kmh: 10, hours: 2}
Y
expect_status 1 -- "$LHDOPT" response "$WORK/bad/study.yaml" --out "$WORK/bad/out"
expect_grep "$WORK/err" "study.yaml:5:42: error: unknown ISO 8608 road class 'Q' (A-H) (key ensemble.scenarios[0].road)"
expect_no_file "$WORK/bad/out"
sed -i 's/road: Q/road: C/; s/load_case: loaded/load_case: heavy/' "$WORK/bad/study.yaml"
expect_status 1 -- "$LHDOPT" response "$WORK/bad/study.yaml"
expect_grep "$WORK/err" "vehicle r1700g has no load case 'heavy' (key ensemble.scenarios[0].load_case)"
sed -i 's/load_case: heavy/load_case: loaded/; s/hours: 2/hours: -2/' "$WORK/bad/study.yaml"
expect_status 1 -- "$LHDOPT" response "$WORK/bad/study.yaml"
expect_grep "$WORK/err" "must be positive, found -2 (key ensemble.scenarios[0].hours)"
sed -i 's/vehicle: r1700g.yaml/vehicle: nowhere.yaml/' "$WORK/bad/study.yaml"
expect_status 1 -- "$LHDOPT" response "$WORK/bad/study.yaml"
expect_grep "$WORK/err" "study.yaml:2:10: error: cannot read vehicle file"
finish
