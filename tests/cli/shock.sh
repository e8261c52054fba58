# End-to-end: lhdopt optimize with a time_domain section on the quarter car with a suspended
# seat: the td_* columns of pareto.csv equal lhdopt simulate of each design (--set) for the same
# scenarios and seeds, aggregated over them by hand; polished.csv; identical files with one and
# two threads; a study without the section writes no td columns; mtvv, dzd and sd constraints;
# input errors.
source "$(dirname "$0")/lib.bash" "$@"

cat > "$WORK/study.yaml" <<Y
name: shock-cli
vehicle: $SRC/studies/vehicles/quarter-car-seat.yaml
ensemble:
  scenarios:
    - {name: rough, load_case: empty, road: D, speed_kmh: 30, hours: 3}
    - {name: smooth, load_case: empty, road: C, speed_kmh: 40, hours: 2}
design:
  - {param: seat.kz, lower: 2000, upper: 40000}
  - {param: seat.cz, lower: 100, upper: 4000}
objectives:
  - a8
  - {metric: travel, connection: seat, sigma: 3}
constraints:
  - {name: seat_stops, type: end_stop_impacts, connection: seat, limit: 3000}
optimizer: {algorithm: slsqp, starts: 2, seed: 1, max_evaluations: 100, pareto_points: 3}
simulation:
  end_stops:
    - {connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, compression: 0.04, extension: 0.04}
time_domain:
  duration: 6
  seeds: [4, 9]
  verify: pareto
  polish: {max_evaluations: 6}
Y

expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/o1" --threads 1
expect_grep "$WORK/out" "time domain (2 scenarios x 2 seeds x 6 s;"
expect_grep "$WORK/o1/pareto.csv" "td_a8_m_per_s2,td_vdv8_m_per_s1_75,td_mtvv_m_per_s2,td_dzd_m_per_s2,td_sd_mpa,td_end_stop_impacts_per_day,td_seat_stops_per_day,td_feasible,td_status"
expect_grep "$WORK/o1/polished.csv" "design,seat_kz_N_per_m,seat_cz_N_s_per_m"
expect_grep "$WORK/o1/summary.json" '"time_domain": {'

# every front point against lhdopt simulate of its design, scenario by scenario and seed by
# seed, aggregated by hand: energy (A(8)), fourth powers (VDV(8)), sixth powers (Dzd), the
# largest MTVV, impacts scaled to the hours; each seed an equal share of the scenario's hours
python3 - "$LHDOPT" "$WORK" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: td columns against simulate"; FAILS=$((FAILS + 1)); }
import csv, json, subprocess, sys
lhdopt, work = sys.argv[1], sys.argv[2]
hours = {"rough": 3.0, "smooth": 2.0}
seeds, k = [4, 9], {"x": 1.4, "y": 1.4, "z": 1.0}
rows = list(csv.DictReader(open(work + "/o1/pareto.csv")))
assert len(rows) >= 2, len(rows)
for row in rows:
    assert row["td_status"] == "ok", row["td_status"]
    e2 = {a: 0.0 for a in k}; v4 = {a: 0.0 for a in k}; d6 = 0.0; mtvv = 0.0; impacts = 0.0
    sd_per_dzd = None
    for sc, h in hours.items():
        for seed in seeds:
            out = "%s/sim_%s_%d" % (work, sc, seed)
            subprocess.run([lhdopt, "simulate", work + "/study.yaml", "--scenario", sc,
                            "--duration", "6", "--seed", str(seed), "--out", out,
                            "--set", "seat.kz=" + row["seat_kz_N_per_m"],
                            "--set", "seat.cz=" + row["seat_cz_N_s_per_m"]],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            m = json.load(open(out + "/metrics.json"))
            share, T = h * 3600.0 / len(seeds), m["duration_s"]
            for a in k:
                ax = m["axes"][a]
                e2[a] += ax["weighted_rms"] ** 2 * share
                v4[a] += ax["vdv"] ** 4 * share / T
                mtvv = max(mtvv, k[a] * ax["mtvv"])
            iso = m["iso2631_5"]
            d6 += iso["dz_m_per_s2"] ** 6 * share / iso["measured_s"]
            sd_per_dzd = iso["sd_mpa"] / iso["dzd_m_per_s2"]
            impacts += m["end_stop_impacts"] * share / T
    a8 = max(k[a] * (e2[a] / 28800.0) ** 0.5 for a in k)
    vdv8 = max(k[a] * v4[a] ** 0.25 for a in k)
    dzd = d6 ** (1.0 / 6.0)
    want = {"td_a8_m_per_s2": a8, "td_vdv8_m_per_s1_75": vdv8, "td_mtvv_m_per_s2": mtvv,
            "td_dzd_m_per_s2": dzd, "td_sd_mpa": sd_per_dzd * dzd,
            "td_end_stop_impacts_per_day": impacts, "td_seat_stops_per_day": impacts}
    for col, v in want.items():
        got = float(row[col])
        assert abs(got - v) <= 1e-9 * max(abs(v), 1e-12), (row["point"], col, got, v)
    # the study's one constraint is judged by the time domain, so its Rice estimate (column
    # feasible) does not enter td_feasible
    feasible = impacts <= 3000
    assert row["td_feasible"] == ("1" if feasible else "0"), (row["td_feasible"], impacts)
# the polished design is no worse in the time domain than its start, and holds the limit
pol = list(csv.DictReader(open(work + "/o1/polished.csv")))
assert [r["design"] for r in pol] == ["start", "polished"]
start, end = pol
if end["td_feasible"] == "1" and start["td_feasible"] == "1":
    assert float(end["td_a8_m_per_s2"]) <= float(start["td_a8_m_per_s2"])
assert end["td_feasible"] == "1" and float(end["td_seat_stops_per_day"]) <= 3000
# polished-vehicle.yaml carries the polished design's values
veh = open(work + "/o1/polished-vehicle.yaml").read()
for col, key in (("seat_kz_N_per_m", "kz"), ("seat_cz_N_s_per_m", "cz")):
    want = float(end[col])
    got = [float(l.split("value:")[1].split(",")[0]) for l in veh.splitlines()
           if l.strip().startswith(key + ":") and "polished design" in l]
    assert len(got) == 1 and abs(got[0] - want) <= 1e-12 * want, (key, got, want)
PY

# identical files with two threads
expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/o2" --threads 2
expect_same "$WORK/o2/pareto.csv" "$WORK/o1/pareto.csv"
expect_same "$WORK/o2/polished.csv" "$WORK/o1/polished.csv"
expect_same "$WORK/o2/history.csv" "$WORK/o1/history.csv"

# verify: best simulates the best design only; the others say so, without numbers
sed 's/verify: pareto/verify: best/' "$WORK/study.yaml" > "$WORK/best.yaml"
expect_status 0 -- "$LHDOPT" optimize "$WORK/best.yaml" --out "$WORK/b"
python3 - "$WORK/b/pareto.csv" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: verify best"; FAILS=$((FAILS + 1)); }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
best = min(rows, key=lambda r: float(r["a8_m_per_s2"]))
for r in rows:
    if r is best:
        assert r["td_status"] == "ok" and float(r["td_a8_m_per_s2"]) > 0
    else:
        assert r["td_status"] == "not_simulated" and r["td_a8_m_per_s2"] == "", r
PY

# without the section: no td columns, no polished.csv
sed '/^time_domain:/,$d' "$WORK/study.yaml" > "$WORK/plain.yaml"
expect_status 0 -- "$LHDOPT" optimize "$WORK/plain.yaml" --out "$WORK/p"
if grep -q td_ "$WORK/p/pareto.csv" || [ -e "$WORK/p/polished.csv" ]; then
  echo "FAIL: time-domain output without the section"; FAILS=$((FAILS + 1))
else PASSES=$((PASSES + 1)); fi

# a run CVODE cannot finish (a maximum step far too small for its step budget) marks its design:
# empty metric cells and the error's name, never NaN; the search's results stand
sed 's/^simulation:/simulation:\n  max_step: 1.0e-8/; s/duration: 6/duration: 2/' "$WORK/study.yaml" > "$WORK/fail.yaml"
expect_status 0 -- "$LHDOPT" optimize "$WORK/fail.yaml" --out "$WORK/f"
expect_grep "$WORK/out" "  baseline   LHD_EINTEGRATOR: seed 4: scenario rough: CVODE failed at t = "
python3 - "$WORK/f" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: failed runs"; FAILS=$((FAILS + 1)); }
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/pareto.csv")))
assert rows
for r in rows:
    assert r["td_status"] == "LHD_EINTEGRATOR" and r["td_a8_m_per_s2"] == "" and r["td_feasible"] == ""
    assert r["feasible"] == "1" and float(r["a8_m_per_s2"]) > 0
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["time_domain"]["baseline"]["status"] == "LHD_EINTEGRATOR"
assert "CV_TOO_MUCH_WORK" in s["time_domain"]["baseline"]["reason"]
assert "nan" not in open(sys.argv[1] + "/pareto.csv").read().lower()
PY

# MTVV, Dzd and Sd limits: no frequency-domain column (history.csv, pareto.csv), their
# time-domain value td_<name> equals the day's td_mtvv / td_dzd / td_sd of the same row, and
# td_feasible says whether every time-domain constraint holds with those values
sed 's/^  - {name: seat_stops, type: end_stop_impacts, connection: seat, limit: 3000}$/&\n  - {name: shock, type: mtvv, limit: 1.5}\n  - {name: dose, type: dzd, limit: 12}\n  - {name: spine, type: sd, limit: 0.5}/' "$WORK/study.yaml" > "$WORK/dose.yaml"
expect_status 0 -- "$LHDOPT" optimize "$WORK/dose.yaml" --out "$WORK/d"
expect_grep "$WORK/out" "hold the time-domain constraints (seat_stops, shock, dose, spine)"
python3 - "$WORK/d" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: mtvv, dzd and sd constraints"; FAILS=$((FAILS + 1)); }
import csv, json, sys
d = sys.argv[1]
for f in ("history.csv", "pareto.csv"):
    head = next(csv.reader(open(d + "/" + f)))
    assert "seat_stops_per_day" in head, head
    assert not any(c.startswith(("shock", "dose", "spine")) for c in head), (f, head)
limits = {"shock": 1.5, "dose": 12.0, "spine": 0.5}
same = {"shock": "td_mtvv_m_per_s2", "dose": "td_dzd_m_per_s2", "spine": "td_sd_mpa"}
units = {"shock": "m_per_s2", "dose": "m_per_s2", "spine": "mpa"}
rows = list(csv.DictReader(open(d + "/pareto.csv"))) + list(csv.DictReader(open(d + "/polished.csv")))
for r in rows:
    assert r["td_status"] == "ok", r["td_status"]
    for n in limits:
        assert r["td_%s_%s" % (n, units[n])] == r[same[n]], (n, r)
    holds = float(r["td_seat_stops_per_day"]) <= 3000 and all(
        float(r[same[n]]) <= limits[n] for n in limits)
    assert r["td_feasible"] == ("1" if holds else "0"), r
s = json.load(open(d + "/summary.json"))
assert list(s["best"]["constraints"]) == ["seat_stops_per_day"], s["best"]["constraints"]
PY
sed '/^time_domain:/,$d' "$WORK/dose.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "bad.yaml:15:25: error: a mtvv constraint has no frequency-domain estimate: give the study a time_domain section, which judges it (key constraints[1].type)"
expect_no_file "$WORK/bad"

# input errors: file:line:col and key, nothing written
sed 's/verify: pareto/verify: all/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "bad.yaml:22:11: error: verify must be pareto, best or none, found 'all' (key time_domain.verify)"
expect_no_file "$WORK/bad"
sed 's/  duration: 6/  scenarios: [rough, gravel]/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "error: the study has no scenario 'gravel' (key time_domain.scenarios[1])"
sed 's/    - {connection: seat, axis: z, stiffness.*$/    - {connection: suspension, axis: z}/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "error: the simulation section has no end-stop on seat along z: the time domain would count no impacts (key constraints[0])"
sed 's/^  - a8$/  - a8_z/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "error: the time-domain polish minimizes a8 or vdv8: the primary objective is a8_z (set polish: {max_evaluations: 0}) (key time_domain.polish)"
sed 's/seeds: \[4, 9\]/seeds: [4, 4]/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "error: seed 4 given twice (key time_domain.seeds[1])"

finish
