# End-to-end: lhdopt simulate on the bundled default study; file contracts; the metrics agree
# with `lhdopt wbv` on the written time series; determinism per seed; errors leave no output.
source "$(dirname "$0")/lib.bash" "$@"

expect_status 0 -- "$LHDOPT" simulate --help
expect_grep "$WORK/out" "usage: lhdopt simulate STUDY.yaml --scenario NAME"
expect_status 2 -- "$LHDOPT" simulate
expect_status 2 -- "$LHDOPT" simulate default.yaml
expect_status 2 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration -3
expect_status 2 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --seed -1
expect_status 2 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --bogus 1

# a short run of the default study (no simulation section: documented defaults)
expect_status 0 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration 4 --out "$WORK/o1"
expect_grep "$WORK/out" "scenario haul_loaded (loaded_tramming, road C, 10.0 km/h): 4 s at 500 Hz, seed 1"
expect_grep "$WORK/out" "end-stop impacts: 0 (seat z 0)"
expect_grep "$WORK/o1/timeseries.csv" \
  "t_s,ax_m_per_s2,ay_m_per_s2,az_m_per_s2,seat_dz_m,seat_dz_stop_force_N,tyre_fl_load_N,tyre_fr_load_N,tyre_rl_load_N,tyre_rr_load_N"
for key in '"axes"' '"weighting": "Wk"' '"end_stop_impacts": 0' '"min_tyre_load_N"' '"crest_factor"' \
           '"vdv"' '"mtvv"' '"integrator"' '"road_profile"'; do
  expect_grep "$WORK/o1/metrics.json" "$key"
done
# 2000 rows at 500 Hz, no empty cell (never NaN), and the axes equal `lhdopt wbv` on the same data
python3 - "$WORK/o1" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: time series contract"; FAILS=$((FAILS + 1)); }
import csv, json, sys
d = sys.argv[1]
rows = list(csv.reader(open(d + "/timeseries.csv")))
assert len(rows) == 2001, len(rows)
assert all(all(c != "" for c in r) for r in rows[1:])
assert abs(float(rows[1][0])) == 0 and abs(float(rows[2][0]) - 0.002) < 1e-15
with open(d + "/wbv_input.csv", "w") as f:
    f.write("t,ax,ay,az\n")
    for r in rows[1:]:
        f.write(",".join(r[:4]) + "\n")
m = json.load(open(d + "/metrics.json"))
assert set(m["axes"]) == {"x", "y", "z"}
assert m["samples"] == 2000 and m["duration_s"] == 4 and m["seed"] == 1
assert m["tyres"]["min_load_N"] > 0 and m["min_tyre_load_N"] == m["tyres"]["min_load_N"]
assert m["end_stops"][0]["connection"] == "seat" and m["end_stops"][0]["compression_m"] == 0.05
PY
expect_status 0 -- "$LHDOPT" wbv "$WORK/o1/wbv_input.csv" --hours 2.5 --format json
python3 - "$WORK/o1/metrics.json" "$WORK/out" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: metrics differ from lhdopt wbv"; FAILS=$((FAILS + 1)); }
import json, sys
sim = json.load(open(sys.argv[1]))["axes"]
wbv = json.load(open(sys.argv[2]))["axes"]
for a in "xyz":
    assert set(sim[a]) == set(wbv[a]), (set(sim[a]) ^ set(wbv[a]))
    for k in ("weighting", "k", "rms", "weighted_rms", "peak", "crest_factor", "vdv", "mtvv"):
        x, y = sim[a][k], wbv[a][k]
        assert x == y or abs(x - y) <= 1e-9 * abs(y), (a, k, x, y)
PY

# ISO 2631-5 of the seat z acceleration: Dzd = Dz (T_d / T_m)^(1/6) over the scenario's 2.5 h,
# Annex C by hand for the default person (male, 20, 40 years, 240 days); the dose agrees with
# lhdopt wbv on the written time series (which conditions the log with its 0.01 Hz high-pass,
# so only closely); the summary prints it
python3 - "$WORK/o1/metrics.json" "$WORK/out" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: simulate ISO 2631-5"; FAILS=$((FAILS + 1)); }
import json, math, sys
m = json.load(open(sys.argv[1]))["iso2631_5"]
w = json.load(open(sys.argv[2]))["iso2631_5"]
assert m["peaks"] > 0 and m["measured_s"] == 4
assert abs(m["dzd_m_per_s2"] / (m["dz_m_per_s2"] * (2.5 * 3600 / 4) ** (1 / 6)) - 1) < 1e-12
sd = 0.029 * m["dzd_m_per_s2"]
r = sum((sd * 240 ** (1 / 6) / (6.75 - 0.052 * (20 + i) - 0.029 * 9.81)) ** 6 for i in range(40)) ** (1 / 6)
assert abs(m["sd_mpa"] / sd - 1) < 1e-12 and abs(m["r"] / r - 1) < 1e-12
assert abs(m["p_injury"] - (1 - math.exp(-(r / 1.613) ** 2.799))) < 1e-12
assert abs(w["dz_m_per_s2"] / m["dz_m_per_s2"] - 1) < 0.05, (w["dz_m_per_s2"], m["dz_m_per_s2"])
PY
expect_status 0 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration 4 --sex female --years 10
expect_grep "$WORK/out" "ISO 2631-5 (z): Dz "
expect_grep "$WORK/out" "female from 20 for 10 years at 240 days"
expect_status 2 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --days-per-year 0
expect_grep "$WORK/err" "--days-per-year wants a number of days, 1 to 366, not '0'"
expect_status 2 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --sex
expect_grep "$WORK/err" "option --sex needs a value"

# deterministic for a seed; another seed gives another road
expect_status 0 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration 4 --out "$WORK/o2"
expect_same "$WORK/o2/timeseries.csv" "$WORK/o1/timeseries.csv"
expect_same "$WORK/o2/metrics.json" "$WORK/o1/metrics.json"
expect_status 0 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration 4 --seed 2 --out "$WORK/o3"
if cmp -s "$WORK/o3/timeseries.csv" "$WORK/o1/timeseries.csv"; then
  echo "FAIL: seed 2 gives the same run"; FAILS=$((FAILS + 1)); else PASSES=$((PASSES + 1)); fi

# a simulation section: bucket impacts and a soft, lightly damped seat that hits its stops
mkdir -p "$WORK/study"
cp "$SRC/studies/vehicles/r1700g.yaml" "$WORK/study/r1700g.yaml"
sed -i 's/kz: {value: 15476,/kz: {value: 3000,/; s/cz: {value: 820,/cz: {value: 150,/' "$WORK/study/r1700g.yaml"
cat > "$WORK/study/study.yaml" <<'Y'
name: loading
vehicle: r1700g.yaml
ensemble:
  scenarios:
    - {name: loading, load_case: empty, road: B, speed_kmh: 2, hours: 1}
simulation:
  duration: 6
  bucket: {passes: 2, mass_per_pass: 3000, drop_height: 1.2, contact_time: 0.08, first: 1, interval: 2.5}
Y
expect_status 0 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --scenario loading --out "$WORK/o4"
expect_grep "$WORK/out" "bucket: 2 passes of 3000 kg from 1.2 m, half-sine 0.08 s"
expect_grep "$WORK/o4/timeseries.csv" ",bucket_force_N"
python3 - "$WORK/o4/metrics.json" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: bucket run"; FAILS=$((FAILS + 1)); }
import json, math, sys
m = json.load(open(sys.argv[1]))
b = m["bucket"]
J = 3000 * math.sqrt(2 * 9.80665 * 1.2)
assert abs(b["impulse_N_s"] - J) < 1e-9 * J and abs(b["peak_force_N"] - math.pi * J / 0.16) < 1e-6 * J
assert b["body"] == "frame" and b["point_m"] == [2.248, 0, 1.2]
assert m["end_stop_impacts"] > 0 and m["max_stop_force_N"] > 0, m["end_stop_impacts"]
PY

# lhdopt wbv reads timeseries.csv (its unit-suffixed column names) and gets the metrics that
# simulate wrote: the same weighting and metrics code on the same samples
expect_status 0 -- "$LHDOPT" wbv "$WORK/o1/timeseries.csv" --hours 2.5 --format json
python3 - "$WORK/out" "$WORK/o1/metrics.json" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: wbv of timeseries"; FAILS=$((FAILS + 1)); }
import json, sys
w, m = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for ax in "xyz":
    a, b = w["axes"][ax]["weighted_rms"], m["axes"][ax]["weighted_rms"]
    assert abs(a / b - 1) < 1e-6, (ax, a, b)
PY

# input errors: message, exit 1, nothing written
expect_status 1 -- "$LHDOPT" simulate default.yaml --scenario nowhere --out "$WORK/bad1"
expect_grep "$WORK/err" "study default has no scenario 'nowhere'; it has: haul_loaded"
expect_no_file "$WORK/bad1"
cat >> "$WORK/study/study.yaml" <<'Y'
  end_stops:
    - {connection: seats}
Y
expect_status 1 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --scenario loading --out "$WORK/bad2"
expect_grep "$WORK/err" "study.yaml:10:20: error: vehicle r1700g has no connection 'seats' (key simulation.end_stops[0].connection)"
expect_no_file "$WORK/bad2"
finish
