# End-to-end: lhdopt doe on the bundled example; resume after a kill gives byte-identical output.
source "$(dirname "$0")/lib.bash" "$@"

expect_status 0 -- "$LHDOPT" doe --help
expect_grep "$WORK/out" "usage: lhdopt doe STUDY.yaml"
expect_status 0 -- "$LHDOPT" doe doe-seat.yaml --out "$WORK/small"
expect_grep "$WORK/small/doe.csv" "point,seat_kz_N_per_m,seat_cz_N_s_per_m,seat_mass_kg,tyre_kz_N_per_m,road_class_offset_classes,a8_m_per_s2"
expect_grep "$WORK/small/doe.csv" ",seat_travel_m,seat_travel_margin_m,feasible,status"
[ "$(wc -l < "$WORK/small/doe.csv")" = 25 ] && PASSES=$((PASSES + 1)) || { echo "FAIL: 24 rows"; FAILS=$((FAILS + 1)); }
# running again evaluates nothing and rewrites the same file
cp "$WORK/small/doe.csv" "$WORK/small.csv"
expect_status 0 -- "$LHDOPT" doe doe-seat.yaml --out "$WORK/small" --threads 1
expect_grep "$WORK/out" "(24 from the journal, 0 evaluated"
expect_same "$WORK/small/doe.csv" "$WORK/small.csv"

# a larger plan, killed mid-run, then resumed: identical to an uninterrupted run
sed 's/points: 24/points: 1500/; s/name: doe-seat/name: doe-big/' "$SRC/studies/doe-seat.yaml" > "$WORK/big.yaml"
cp -r "$SRC/studies/vehicles" "$WORK/vehicles"
expect_status 0 -- "$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/full" --threads 2
# kill with SIGKILL as soon as 100 points are journaled (never before, whatever the speed)
"$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/resumed" --threads 2 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 2000); do
  [ -f "$WORK/resumed/journal.txt" ] && [ "$(wc -l < "$WORK/resumed/journal.txt")" -gt 100 ] && break
  sleep 0.005
done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
done_lines=$(($(wc -l < "$WORK/resumed/journal.txt") - 1))
if [ "$done_lines" -gt 0 ] && [ "$done_lines" -lt 1500 ]; then PASSES=$((PASSES + 1)); else
  echo "FAIL: the kill did not land mid-run ($done_lines of 1500 points journaled)"; FAILS=$((FAILS + 1)); fi
expect_no_file "$WORK/resumed/doe.csv"
expect_status 0 -- "$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/resumed" --threads 1
expect_grep "$WORK/out" "($done_lines from the journal"
expect_same "$WORK/resumed/doe.csv" "$WORK/full/doe.csv"

# road uncertainty: one ISO 8608 class is 4x Gd(n0), so a linear model's A(8) doubles per class
# when the road is its only input (the vehicle's operating forces switched off)
cat > "$WORK/road.yaml" <<Y
name: road-factorial
vehicle: $SRC/studies/vehicles/r1700g.yaml
ensemble:
  scenarios:
    - {name: haul, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 4,
       operating_forces: {traction: 0, lateral: 0}}
doe:
  method: factorial
  levels: 3
  variables:
    - {param: road.class_offset, lower: -1, upper: 1, scale: linear}
Y
expect_status 0 -- "$LHDOPT" doe "$WORK/road.yaml" --out "$WORK/road"
python3 - "$WORK/road/doe.csv" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: road class offset"; FAILS=$((FAILS + 1)); }
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert [float(x["road_class_offset_classes"]) for x in r] == [-1.0, 0.0, 1.0]
a = [float(x["a8_m_per_s2"]) for x in r]
assert abs(a[0] / a[1] - 0.5) < 1e-9 and abs(a[2] / a[1] - 2.0) < 1e-9, a
PY

# a changed study refuses the old journal
sed -i 's/seed: 3/seed: 4/' "$WORK/big.yaml"
expect_status 1 -- "$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/resumed"
expect_grep "$WORK/err" "belongs to other study inputs"
# bad input: no doe section
expect_status 1 -- "$LHDOPT" doe default.yaml --out "$WORK/none"
expect_grep "$WORK/err" "missing key 'doe'"
finish
