# End-to-end: lhdopt simulate on a working cycle (the bundled cycle-default.yaml and small
# studies): the three files and their contracts, the cycle's metrics recomputed by hand from
# phases.csv and against `lhdopt wbv` on the whole written time series, the daily values,
# --cycle as an alias, determinism, and bad input (FILE:LINE:COL, exit 1, no files).
source "$(dirname "$0")/lib.bash" "$@"

# the README-style command on the bundled cycle
expect_status 0 -- "$LHDOPT" simulate cycle-default.yaml --scenario lhd_cycle --out "$WORK/c1"
cp "$WORK/out" "$WORK/c1.out"
expect_grep "$WORK/c1.out" "study cycle-default, vehicle r1700g, cycle lhd_cycle: 7 phases, 177 s"
expect_grep "$WORK/c1.out" "a day of 7 h of this cycle"
expect_grep "$WORK/c1.out" "ISO 2631-5 (z): Dz"
expect_grep "$WORK/c1/timeseries.csv" \
  "t_s,ax_m_per_s2,ay_m_per_s2,az_m_per_s2,seat_dz_m,seat_dz_stop_force_N,tyre_fl_load_N,tyre_fr_load_N,tyre_rl_load_N,tyre_rr_load_N,bucket_force_N,phase"
expect_grep "$WORK/c1/phases.csv" "phase,index,load_case,start_s,duration_s,speed_m_per_s,distance_m,obstacles,aw_x_m_per_s2"
python3 - "$WORK/c1" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: cycle files and their combination"; FAILS=$((FAILS + 1)); }
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.reader(open(d + "/timeseries.csv")))
head, rows = rows[0], rows[1:]
assert len(rows) == 177 * 500, len(rows)
assert all(all(c != "" for c in r) for r in rows)
# the cycle clock is continuous and the phase index runs 1..7 in order
for i in (0, 1, 2999, 3000, 50000, len(rows) - 1):
    assert abs(float(rows[i][0]) - i / 500) < 1e-9, (i, rows[i][0])
ph = [int(r[-1]) for r in rows]
assert ph[0] == 1 and ph[-1] == 7 and all(b - a in (0, 1) for a, b in zip(ph, ph[1:]))
with open(d + "/wbv_input.csv", "w") as f:
    f.write("t,ax,ay,az\n")
    for r in rows:
        f.write(",".join(r[:4]) + "\n")
P = list(csv.DictReader(open(d + "/phases.csv")))
assert [p["phase"] for p in P] == ["enter_pile", "dig", "reverse_out", "haul_loaded",
                                   "brake_to_dump", "dump", "return_empty", "cycle"]
ph, cy = P[:-1], P[-1]
T = sum(float(p["duration_s"]) for p in ph)
assert abs(T - float(cy["duration_s"])) < 1e-9 and abs(T - 177) < 1e-9
for a in "xyz":
    aw = math.sqrt(sum(float(p[f"aw_{a}_m_per_s2"]) ** 2 * float(p["duration_s"]) for p in ph) / T)
    vdv = sum(float(p[f"vdv_{a}_m_per_s1_75"]) ** 4 for p in ph) ** 0.25
    mtvv = max(float(p[f"mtvv_{a}_m_per_s2"]) for p in ph)
    assert abs(aw / float(cy[f"aw_{a}_m_per_s2"]) - 1) < 1e-12, a
    assert abs(vdv / float(cy[f"vdv_{a}_m_per_s1_75"]) - 1) < 1e-12, a
    assert mtvv == float(cy[f"mtvv_{a}_m_per_s2"]), a
dz = sum(float(p["dz_m_per_s2"]) ** 6 for p in ph) ** (1 / 6)
assert abs(dz / float(cy["dz_m_per_s2"]) - 1) < 1e-12
assert sum(int(p["end_stop_impacts"]) for p in ph) == int(cy["end_stop_impacts"])
assert int(cy["obstacles"]) > 0
# daily values over the cycle's 7 h
m = json.load(open(d + "/metrics.json"))
assert m["cycle"]["name"] == "lhd_cycle" and len(m["phases"]) == 7 and m["samples"] == 177 * 500
day, td = m["daily"], 7 * 3600.0
k = {"x": 1.4, "y": 1.4, "z": 1.0}
a8 = {a: k[a] * float(cy[f"aw_{a}_m_per_s2"]) * math.sqrt(td / 28800) for a in "xyz"}
v8 = {a: k[a] * float(cy[f"vdv_{a}_m_per_s1_75"]) * (td / T) ** 0.25 for a in "xyz"}
assert abs(day["a8"] / max(a8.values()) - 1) < 1e-12 and day["a8_axis"] == max(a8, key=a8.get)
assert abs(day["vdv8"] / max(v8.values()) - 1) < 1e-12
for a in "xyz":
    assert abs(day["axes"][a]["a8"] / a8[a] - 1) < 1e-12
iso = day["iso2631_5"]
assert abs(iso["dzd_m_per_s2"] / (dz * (td / T) ** (1 / 6)) - 1) < 1e-12
assert abs(day["end_stop_impacts_per_day"] - int(cy["end_stop_impacts"]) * td / T) < 1e-9
PY
# one weighting filter through the cycle: the cycle's metrics are those of the whole record
expect_status 0 -- "$LHDOPT" wbv "$WORK/c1/wbv_input.csv" --hours 7 --format json
python3 - "$WORK/out" "$WORK/c1/phases.csv" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: cycle metrics differ from lhdopt wbv"; FAILS=$((FAILS + 1)); }
import csv, json, sys
w = json.load(open(sys.argv[1]))["axes"]
cy = list(csv.DictReader(open(sys.argv[2])))[-1]
for a in "xyz":
    for key, col in (("weighted_rms", f"aw_{a}_m_per_s2"), ("vdv", f"vdv_{a}_m_per_s1_75"),
                     ("mtvv", f"mtvv_{a}_m_per_s2"), ("peak", f"peak_{a}_m_per_s2")):
        x, y = float(cy[col]), w[a][key]
        assert abs(x - y) <= 1e-9 * abs(y), (a, key, x, y)
PY

# a small cycle: --cycle is an alias, the output is deterministic
mkdir -p "$WORK/study"
cat > "$WORK/study/study.yaml" <<Y
name: small
vehicle: $SRC/studies/vehicles/r1700g.yaml
ensemble:
  scenarios:
    - {name: haul, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2}
cycles:
  - name: shuttle
    hours: 2
    road: C
    phases:
      - {name: go, duration: 2, load_case: loaded_tramming, speed_kmh: 8,
         events: [{shape: half_sine, height: -0.03, length: 1.2, at: [1.0, 3.0]}],
         braking: {deceleration: 1.5, start: 0.5, duration: 1.0, rise: 0.2}}
      - {name: stop, duration: 1, load_case: empty, speed_kmh: 0}
Y
expect_status 0 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --cycle shuttle --out "$WORK/s1"
cp "$WORK/out" "$WORK/s1.out"
expect_status 0 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --scenario shuttle --out "$WORK/s2"
expect_same "$WORK/out" "$WORK/s1.out"
for f in timeseries.csv phases.csv metrics.json; do expect_same "$WORK/s2/$f" "$WORK/s1/$f"; done
expect_grep "$WORK/s1/phases.csv" "go,1,loaded_tramming,0,2,2.2222222222222223,4.444444444444445,2,"
# the scenario of the same study still runs as before
expect_status 0 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --scenario haul --duration 1
expect_grep "$WORK/out" "scenario haul (loaded_tramming, road C, 10.0 km/h): 1 s at 500 Hz"

# usage and input errors: exit 2 / 1, a located message, nothing written
expect_status 2 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --cycle shuttle --duration 3
expect_status 1 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --cycle nowhere --out "$WORK/bad0"
expect_grep "$WORK/err" "study small has no cycle 'nowhere'"
expect_no_file "$WORK/bad0"
# a name that is neither: the message lists the scenarios and the cycles
expect_status 1 -- "$LHDOPT" simulate "$WORK/study/study.yaml" --scenario nowhere --out "$WORK/bad0"
expect_grep "$WORK/err" "study small has no scenario 'nowhere'; it has: haul; and the cycles: shuttle"
expect_no_file "$WORK/bad0"
sed 's/rise: 0.2}}/rise: 0.2, push: 1}}/' "$WORK/study/study.yaml" > "$WORK/study/bad.yaml"
expect_status 1 -- "$LHDOPT" simulate "$WORK/study/bad.yaml" --scenario shuttle --out "$WORK/bad1"
expect_grep "$WORK/err" "bad.yaml:13:"
expect_grep "$WORK/err" "(key cycles[0].phases[0].braking)"
expect_no_file "$WORK/bad1"
sed 's/speed_kmh: 8,/speed_kmh: -8,/' "$WORK/study/study.yaml" > "$WORK/study/bad2.yaml"
expect_status 1 -- "$LHDOPT" simulate "$WORK/study/bad2.yaml" --scenario shuttle --out "$WORK/bad2"
expect_grep "$WORK/err" "bad2.yaml:11:"
expect_grep "$WORK/err" "(key cycles[0].phases[0].speed_kmh)"
expect_no_file "$WORK/bad2"
# an obstacle beyond the phase's 4.44 m of path, a deceleration no tyre delivers, a pulse
# starting after its phase
for edit in "s/at: \[1.0, 3.0\]/at: [1.0, 4.0]/|12:|events[0].at[1]|ends after the phase's" \
            "s/deceleration: 1.5,/deceleration: 90,/|13:|braking.deceleration|outside -9.80665 .. 9.80665" \
            "s/start: 0.5, duration: 1.0,/start: 2.5,/|13:|braking|not within the phase"; do
  IFS='|' read -r expr where key what <<< "$edit"
  sed "$expr" "$WORK/study/study.yaml" > "$WORK/study/bad3.yaml"
  expect_status 1 -- "$LHDOPT" simulate "$WORK/study/bad3.yaml" --scenario shuttle --out "$WORK/bad3"
  expect_grep "$WORK/err" "bad3.yaml:$where"
  expect_grep "$WORK/err" "(key cycles[0].phases[0].$key)"
  expect_grep "$WORK/err" "$what"
  expect_no_file "$WORK/bad3"
done
finish
