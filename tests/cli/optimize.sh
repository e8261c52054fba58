# End-to-end: lhdopt optimize on a small study (seed 6-DOF, seat spring and damper); the file
# contracts, thread-count independence, feasibility of the reported designs, input errors.
source "$(dirname "$0")/lib.bash" "$@"

cat > "$WORK/study.yaml" <<Y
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
  - {name: seat_band, type: frequency_band, body: seat, lower_hz: 4, upper_hz: 8}
optimizer: {algorithm: slsqp, starts: 2, seed: 7, max_evaluations: 200, pareto_points: 5}
Y

expect_status 0 -- "$LHDOPT" optimize --help
expect_grep "$WORK/out" "usage: lhdopt optimize STUDY.yaml"
expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/o1" --threads 1
expect_grep "$WORK/out" "a8_m_per_s2"
for f in pareto.csv best.csv history.csv summary.json; do
  [ -s "$WORK/o1/$f" ] && PASSES=$((PASSES + 1)) || { echo "FAIL: no $f"; FAILS=$((FAILS + 1)); }
done
expect_grep "$WORK/o1/pareto.csv" \
  "point,seat_kz_N_per_m,seat_cz_N_s_per_m,a8_m_per_s2,seat_dz_3sigma_m,seat_travel_m,seat_travel_margin_m,seat_band_Hz,seat_band_margin_Hz,feasible,nlopt_code,nlopt_result,evaluations"
expect_grep "$WORK/o1/best.csv" "design,scenario,load_case,road,speed_kmh,hours,seat_kz_N_per_m"
expect_grep "$WORK/o1/history.csv" "evaluation,run,seat_kz_N_per_m"
# summary names the two objective columns of pareto.csv; every front point is feasible and
# non-dominated; the best design is no worse than the baseline when the baseline is feasible
python3 - "$WORK/o1" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: optimize results"; FAILS=$((FAILS + 1)); }
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
f1, f2 = s["objectives"]
rows = list(csv.DictReader(open(d + "/pareto.csv")))
assert rows and f1 in rows[0] and f2 in rows[0], s["objectives"]
pts = [(float(r[f1]), float(r[f2])) for r in rows]
for r in rows:
    assert r["feasible"] == "1"
    assert float(r["seat_travel_m"]) <= 1e-6 * 0.03 and float(r["seat_band_Hz"]) <= 1e-6 * 4
    assert abs(float(r["seat_travel_m"]) + float(r["seat_travel_margin_m"])) == 0
for i, a in enumerate(pts):
    for j, b in enumerate(pts):
        assert i == j or not (b[0] <= a[0] and b[1] <= a[1]), (a, b)
assert all(pts[i][1] < pts[i + 1][1] for i in range(len(pts) - 1))
best = s["best"]["objectives"][f1]
assert abs(best - min(p[0] for p in pts)) <= 1e-12 * best
if s["baseline"]["feasible"]:
    assert best <= s["baseline"]["objectives"][f1]
hist = list(csv.DictReader(open(d + "/history.csv")))
assert len(hist) == s["evaluations"]
PY
# identical results with two threads
expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/o2" --threads 2
expect_same "$WORK/o2/pareto.csv" "$WORK/o1/pareto.csv"
expect_same "$WORK/o2/history.csv" "$WORK/o1/history.csv"
# a different seed is accepted and recorded
expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/o3" --seed 11
expect_grep "$WORK/o3/summary.json" '"seed": 11'

# input errors: file:line:col and key, nothing written
sed 's/param: seat.kz/param: seat.kq/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "bad.yaml:8:13: error: vehicle seed-6dof has no parameter 'seat.kq' (key design[0].param)"
expect_no_file "$WORK/bad"
sed 's/algorithm: slsqp/algorithm: neldermead/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "unknown algorithm 'neldermead' (slsqp, mma, cobyla, isres)"
sed 's/type: travel, connection: seat, sigma: 3, limit: 0.03/type: travel, connection: seat, sigma: 3/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml"
expect_grep "$WORK/err" "a travel constraint needs 'limit' (m) or 'fraction_of_stroke'"
sed 's/type: travel, connection: seat, sigma: 3, limit: 0.03/type: travel, connection: seat, sigma: 3, limit: 0.03, load_case: empty/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/bad.yaml"
expect_grep "$WORK/err" "unknown key 'load_case' (expected one of: name, type, connection, direction, sigma, limit, fraction_of_stroke, source) (key constraints[0])"
expect_status 2 -- "$LHDOPT" optimize "$WORK/study.yaml" --seed minus
# why a design cannot be evaluated reaches stderr: the baseline's failing scenario by name, and
# the designs of a search that fail counted, with the first one's reason (on the quarter car the
# travel falls with a softer spring: its minimization goes down to kz = 0, which nothing holds)
wavy='    - {name: wavy, load_case: empty, road: {class: C, waviness: 2.5}, speed_kmh: 14, hours: 1}'
sed "s/^    - {name: empty, .*\$/&\\n$wavy/" "$WORK/study.yaml" > "$WORK/wavy.yaml"
expect_status 1 -- "$LHDOPT" optimize "$WORK/wavy.yaml" --out "$WORK/wavy"
expect_grep "$WORK/err" "optimize: the baseline design cannot be evaluated: scenario wavy: "
expect_no_file "$WORK/wavy"
cat > "$WORK/qc.yaml" <<Y
name: qc-spring
vehicle: $SRC/studies/vehicles/quarter-car.yaml
ensemble:
  scenarios:
    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: 8}
design:
  - {param: suspension.kz, lower: 0, upper: 30000, scale: linear}
objectives: [a8, {metric: travel, connection: suspension, sigma: 3}]
optimizer: {algorithm: slsqp, starts: 4, seed: 3, max_evaluations: 40, pareto_points: 2, gradient: finite_difference}
Y
expect_status 0 -- "$LHDOPT" optimize "$WORK/qc.yaml" --out "$WORK/qc"
expect_grep "$WORK/err" "designs could not be evaluated (history.csv); the first, evaluation "
expect_grep "$WORK/err" ": scenario c36: load case empty: stiffness matrix is singular"
expect_grep "$WORK/qc/history.csv" ",LHD_ESINGULAR"
# best-vehicle.yaml is a vehicle file with the best design applied: the study run on it with
# lhdopt response gives the optimizer's own re-evaluation of the best design
sed "s|^vehicle: .*|vehicle: $WORK/o1/best-vehicle.yaml|" "$WORK/study.yaml" > "$WORK/best.yaml"
expect_status 0 -- "$LHDOPT" response "$WORK/best.yaml" --format json
python3 - "$WORK/out" "$WORK/o1/summary.json" "$WORK/o1/best-vehicle.yaml" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: best-vehicle.yaml round trip"; FAILS=$((FAILS + 1)); }
import json, sys
resp, summary = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
best = summary["best"]["objectives"]["a8_m_per_s2"]
assert abs(resp["a8_m_per_s2"] - best) <= 1e-12 * best, (resp["a8_m_per_s2"], best)
text = open(sys.argv[3]).read()
assert "optimize: best design of study seed-seat" in text and "seat.kz = " in text
PY
# one objective: no Pareto sweep, the same optimum as the front's primary end (same starts)
sed '/^objectives:/,/^constraints:/{/^  - {metric: travel/d}' "$WORK/study.yaml" > "$WORK/single.yaml"
expect_status 0 -- "$LHDOPT" optimize "$WORK/single.yaml" --out "$WORK/single"
expect_grep "$WORK/out" "one objective, no Pareto front"
python3 - "$WORK/single" "$WORK/o1" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: one objective"; FAILS=$((FAILS + 1)); }
import csv, json, sys
one, two = json.load(open(sys.argv[1] + "/summary.json")), json.load(open(sys.argv[2] + "/summary.json"))
assert one["objectives"] == ["a8_m_per_s2"], one["objectives"]
rows = list(csv.DictReader(open(sys.argv[1] + "/pareto.csv")))
assert len(rows) == 1 and list(rows[0]).count("a8_m_per_s2") == 1
a, b = one["best"]["objectives"]["a8_m_per_s2"], two["best"]["objectives"]["a8_m_per_s2"]
assert abs(a - b) <= 1e-9 * b, (a, b)
PY
# --set applies one design on the command line: the best design's values give its A(8)
sets=$(python3 -c "
import json, sys
v = json.load(open('$WORK/o1/summary.json'))['best']['variables']
print(' '.join('--set seat.%s=%r' % (k.split('_')[1], x) for k, x in v.items()))")
expect_status 0 -- "$LHDOPT" response "$WORK/study.yaml" --format json $sets
python3 - "$WORK/out" "$WORK/o1/summary.json" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: --set"; FAILS=$((FAILS + 1)); }
import json, sys
resp, summary = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
best = summary["best"]["objectives"]["a8_m_per_s2"]
assert abs(resp["a8_m_per_s2"] - best) <= 1e-12 * best, (resp["a8_m_per_s2"], best)
PY
expect_status 0 -- "$LHDOPT" modes "$SRC/studies/vehicles/seed-6dof.yaml" --set seat.kz=5000 --format csv
expect_status 1 -- "$LHDOPT" response "$WORK/study.yaml" --set chair.kz=5000
expect_grep "$WORK/err" "response: --set chair.kz=5000: the vehicle has no such parameter"
expect_status 2 -- "$LHDOPT" simulate "$WORK/study.yaml" --scenario loaded --set seat.kz
expect_grep "$WORK/err" "simulate: --set wants NAME=VALUE with a finite number, not 'seat.kz'"
expect_status 1 -- "$LHDOPT" modes "$SRC/studies/vehicles/seed-6dof.yaml" --set seat.mass=0
expect_grep "$WORK/err" "modes: --set seat.mass=0: value not allowed for this parameter"
finish
