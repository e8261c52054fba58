# End-to-end: lhdopt retrofit; the recommended seat meets the travel constraint and lowers A(8).
source "$(dirname "$0")/lib.bash" "$@"

expect_status 0 -- "$LHDOPT" retrofit --help
expect_grep "$WORK/out" "usage: lhdopt retrofit STUDY.yaml"
# the bundled example, on two of its scenarios to keep the test short
cp -r "$SRC/studies/vehicles" "$WORK/vehicles"
cp -r "$SRC/studies/seats" "$WORK/seats" # the catalogue's measured transmissibility curves
python3 - "$SRC/studies/retrofit-seat.yaml" "$WORK/study.yaml" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
out = [l for l in lines if not any(s in l for s in ("main_drive_loaded", "main_drive_empty", "draw_point"))]
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
expect_status 0 -- "$LHDOPT" retrofit "$WORK/study.yaml" --out "$WORK/r"
expect_grep "$WORK/out" "recommended:"
expect_grep "$WORK/r/retrofit.csv" \
  "option,seat_kz_N_per_m,seat_cz_N_s_per_m,seat_kx_N_per_m,seat_cx_N_s_per_m,stroke_m,a8_m_per_s2,a8_change_percent,a8_vector_m_per_s2,vdv8_m_per_s1_75,sigma,travel_m,travel_limit_m,feasible,eu_action_exceeded,eu_limit_exceeded,hours_to_action_h,hours_to_limit_h,status"
python3 - "$WORK/r/retrofit.csv" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: retrofit result"; FAILS=$((FAILS + 1)); }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
base = rows[0]
assert base["option"] == "current seat"
feasible = [r for r in rows[1:] if r["feasible"] == "1"]
best = min(feasible, key=lambda r: float(r["a8_m_per_s2"]))
# meets the constraint: 3 sigma travel within half the stroke, and lowers A(8)
assert float(best["sigma"]) == 3
assert float(best["travel_m"]) <= float(best["travel_limit_m"]) * (1 + 1e-6)
assert abs(float(best["travel_limit_m"]) - 0.5 * float(best["stroke_m"])) < 1e-12
assert float(best["a8_m_per_s2"]) < float(base["a8_m_per_s2"])
# the seat given by its transmissibility curve is evaluated like the others
curve = [r for r in rows if r["option"] == "air, vendor curve"]
assert len(curve) == 1 and curve[0]["status"] == "ok", curve
assert float(curve[0]["seat_kz_N_per_m"]) > 0, curve
# hours to the EU action value at the same vibration: T (0.5 / A(8))^2, T = 4.5 h of exposure
for r in rows:
    h = 4.5 * (0.5 / float(r["a8_m_per_s2"])) ** 2
    assert abs(float(r["hours_to_action_h"]) / h - 1) < 1e-9, (r["hours_to_action_h"], h)
PY
# the continuous search takes the study's optimizer settings: one start of 4 evaluations stops
# at NLopt's evaluation limit
cp "$WORK/study.yaml" "$WORK/limited.yaml"
printf 'optimizer: {algorithm: slsqp, starts: 1, max_evaluations: 4}\n' >> "$WORK/limited.yaml"
expect_status 0 -- "$LHDOPT" retrofit "$WORK/limited.yaml" --out "$WORK/limited"
expect_grep "$WORK/limited/retrofit.csv" "optimal (MAXEVAL_REACHED)"
# best-vehicle.yaml: the machine with the recommended seat fitted; the study on it gives the
# recommended option's A(8)
sed -n '/^retrofit:/q;p' "$WORK/study.yaml" | sed "s|^vehicle: .*|vehicle: $WORK/r/best-vehicle.yaml|" > "$WORK/fitted.yaml"
expect_status 0 -- "$LHDOPT" response "$WORK/fitted.yaml" --format json
python3 - "$WORK/out" "$WORK/r/retrofit.csv" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: best-vehicle.yaml"; FAILS=$((FAILS + 1)); }
import csv, json, sys
a8 = json.load(open(sys.argv[1]))["a8_m_per_s2"]
rows = list(csv.DictReader(open(sys.argv[2])))
feasible = [r for r in rows[1:] if r["feasible"] == "1"]
best = min(feasible, key=lambda r: float(r["a8_m_per_s2"]))
assert abs(a8 / float(best["a8_m_per_s2"]) - 1) < 1e-12, (a8, best["a8_m_per_s2"])
PY
# errors
sed 's/seat: seat/seat: chair/' "$WORK/study.yaml" > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" retrofit "$WORK/bad.yaml" --out "$WORK/bad"
expect_grep "$WORK/err" "vehicle r1700g has no seat suspension 'chair' (key retrofit.seat)"
expect_no_file "$WORK/bad"
# a bad curve: its own file:line:col, exit 1, nothing written
sed '3s/,.*/,x/' "$WORK/seats/air-seat.csv" > "$WORK/seats/bad.csv"
sed 's|seats/air-seat.csv|seats/bad.csv|' "$WORK/study.yaml" > "$WORK/badcurve.yaml"
expect_status 1 -- "$LHDOPT" retrofit "$WORK/badcurve.yaml" --out "$WORK/badcurve"
expect_grep "$WORK/err" "$WORK/seats/bad.csv:3:"
expect_grep "$WORK/err" "error: not a finite number"
expect_no_file "$WORK/badcurve"
finish
