# End-to-end: the operator population in retrofit. Each operator's row of
# retrofit-operators.csv is checked against `lhdopt response` on the machine with that
# operator's seated mass set by hand (--set seat.mass), a second path through the program, and
# each retrofit.csv row against the worst of its operators.
source "$(dirname "$0")/lib.bash" "$@"

cp -r "$SRC/studies/vehicles" "$WORK/vehicles"
# the bundled example on two of its scenarios, its catalogue cut to the current seat and one
# air seat to keep the test short
python3 - "$SRC/studies/retrofit-seat.yaml" "$WORK/study.yaml" <<'PY'
import sys
text = open(sys.argv[1]).read()
head, _, _ = text.partition("retrofit:")
keep = [l for l in head.splitlines()
        if not any(s in l for s in ("main_drive_loaded", "main_drive_empty", "draw_point"))]
keep += ["retrofit:", "  seat: seat", "  catalogue:",
         '    - {name: "air 1.2 Hz", type: air, natural_frequency_hz: 1.2, damping_ratio: 0.3,',
         "       mass_kg: 121, stroke: 0.12}"]
open(sys.argv[2], "w").write("\n".join(keep) + "\n")
PY
expect_status 0 -- "$LHDOPT" retrofit "$WORK/study.yaml" --out "$WORK/r"
expect_grep "$WORK/out" "operators 55 kg, 75 kg, 98 kg"
expect_grep "$WORK/out" "per operator"
expect_grep "$WORK/r/retrofit-operators.csv" \
  "option,operator_mass_kg,weight,seat_kz_N_per_m,natural_frequency_hz,damping_ratio,a8_m_per_s2,a8_change_percent,a8_x_m_per_s2,a8_y_m_per_s2,a8_z_m_per_s2,a8_axis,vdv8_m_per_s1_75,travel_m,feasible"
# the seat body is 121 kg with a 98 kg operator: 78 kg with 55 kg, 98 kg with 75 kg; the air
# seat's rate follows the mass it carries (121 kg at the rated 1.2 Hz)
for m in 55 75 98; do
  seat=$((121 + m - 98))
  expect_status 0 -- "$LHDOPT" response "$WORK/study.yaml" --set seat.mass=$seat --format json
  cp "$WORK/out" "$WORK/current_$m.json"
  kz=$(python3 -c "import math; print(repr($seat * (2 * math.pi * 1.2) ** 2))")
  cz=$(python3 -c "import math; w = 2 * math.pi * 1.2; print(repr(2 * 0.3 * 121 * w))")
  expect_status 0 -- "$LHDOPT" response "$WORK/study.yaml" --set seat.mass=$seat \
    --set seat.kz=$kz --set seat.cz=$cz --set seat.stroke=0.12 --format json
  cp "$WORK/out" "$WORK/air_$m.json"
done
python3 - "$WORK" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: per-operator rows"; FAILS=$((FAILS + 1)); }
import csv, json, math, sys
work = sys.argv[1]
ops = list(csv.DictReader(open(work + "/r/retrofit-operators.csv")))
rows = {r["option"]: r for r in csv.DictReader(open(work + "/r/retrofit.csv"))}
for r in ops:
    m = int(float(r["operator_mass_kg"]))
    kind = "current" if r["option"] == "current seat" else "air"
    ref = json.load(open("%s/%s_%d.json" % (work, kind, m)))
    if kind == "air":
        assert abs(float(r["natural_frequency_hz"]) - 1.2) < 1e-9, r
    # the hand run's rates are the catalogue's formulas evaluated in Python: equal to rounding
    tol = 1e-12 if kind == "current" else 1e-10
    for a in "xyz":
        got, want = float(r["a8_%s_m_per_s2" % a]), ref["a8_axes_m_per_s2"][a]
        assert abs(got / want - 1) < tol, (r["option"], m, a, got, want)
    assert abs(float(r["a8_m_per_s2"]) / ref["a8_m_per_s2"] - 1) < tol
# each option's row: the worst operator's A(8), travel the worst, the governing operator named
for name, row in rows.items():
    mine = [r for r in ops if r["option"] == name]
    worst = max(mine, key=lambda r: float(r["a8_m_per_s2"]))
    assert float(row["a8_m_per_s2"]) == float(worst["a8_m_per_s2"])
    assert float(row["travel_m"]) == max(float(r["travel_m"]) for r in mine)
    assert float(row["governing_operator_kg"]) == float(worst["operator_mass_kg"])
assert rows["current seat"]["seat_type"] == "mechanical" and rows["air 1.2 Hz"]["seat_type"] == "air"
PY
# weighted: the mean of the operators' A(8) with the weights given
cp "$WORK/study.yaml" "$WORK/weighted.yaml"
printf 'operators: [{mass_kg: 55, weight: 1}, {mass_kg: 98, weight: 3}]\noperator_objective: weighted\n' \
  >> "$WORK/weighted.yaml"
expect_status 0 -- "$LHDOPT" retrofit "$WORK/weighted.yaml" --out "$WORK/w"
python3 - "$WORK/w" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: weighted population"; FAILS=$((FAILS + 1)); }
import csv, sys
ops = list(csv.DictReader(open(sys.argv[1] + "/retrofit-operators.csv")))
for row in csv.DictReader(open(sys.argv[1] + "/retrofit.csv")):
    mine = {float(r["operator_mass_kg"]): r for r in ops if r["option"] == row["option"]}
    mean = 0.25 * float(mine[55]["a8_m_per_s2"]) + 0.75 * float(mine[98]["a8_m_per_s2"])
    assert abs(float(row["a8_m_per_s2"]) / mean - 1) < 1e-12, (row["option"], mean)
PY
# a population on a vehicle whose seat does not say its operator's mass is refused
cat > "$WORK/qc.yaml" <<EOF2
name: qc
vehicle: $SRC/studies/vehicles/quarter-car.yaml
ensemble:
  scenarios:
    - {name: a, load_case: empty, road: C, speed_kmh: 10, hours: 2}
operators: [{mass_kg: 70}]
retrofit: {seat: suspension}
EOF2
expect_status 1 -- "$LHDOPT" retrofit "$WORK/qc.yaml" --out "$WORK/qc"
expect_grep "$WORK/err" "does not say which operator mass its seat body includes"
expect_no_file "$WORK/qc"
finish
