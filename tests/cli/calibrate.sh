#!/bin/bash
# End-to-end tests of `lhdopt calibrate`: the bundled example recovers the true values it was
# made with (studies/calibration/truth.yaml) within two standard errors, its calibrated study
# and vehicle run as they are (response, modes, optimize), the thread count changes nothing,
# and input errors name file:line:col and write nothing.
source "$(dirname "$0")/lib.bash" "$@"

# param FIELD NAME FILE: FIELD ("value", "std_error") of parameter NAME in calibration.json
param() {
  awk -v name="\"$2\": {" -v key="\"$1\":" '$0 ~ name { on = 1; next }
    on && $1 == key { v = $2; sub(/,$/, "", v); print v; exit }' "$3"
}

# within2se NAME TRUTH FILE: |value - truth| < 2 std_error
within2se() {
  local v se
  v=$(param value "$1" "$3"); se=$(param std_error "$1" "$3")
  if awk -v v="$v" -v t="$2" -v s="$se" 'BEGIN { d = v - t; if (d < 0) d = -d; exit !(v != "" && s > 0 && d < 2 * s) }'; then
    PASSES=$((PASSES + 1))
  else
    echo "FAIL: $1 = $v +- $se, truth $2 not within 2 standard errors"; FAILS=$((FAILS + 1))
  fi
}

# ---- usage -------------------------------------------------------------------------------
expect_status 0 -- "$LHDOPT" calibrate --help
expect_grep "$WORK/out" "usage: lhdopt calibrate STUDY.yaml"
expect_status 2 -- "$LHDOPT" calibrate
expect_status 0 -- "$LHDOPT" --help
expect_grep "$WORK/out" "calibrate"

# ---- the bundled example -----------------------------------------------------------------
EX="$SRC/studies/calibration-example.yaml"
expect_status 0 -- "$LHDOPT" calibrate "$EX" --out "$WORK/c1" --threads 1
expect_grep "$WORK/out" "3 parameters fitted to 2 targets"
for f in calibration.json fit.csv history.csv calibrated-vehicle.yaml calibrated-study.yaml; do
  if [ -s "$WORK/c1/$f" ]; then PASSES=$((PASSES + 1)); else echo "FAIL: no $f"; FAILS=$((FAILS + 1)); fi
done
J="$WORK/c1/calibration.json"
within2se road.class_offset 0.5 "$J"
within2se seat.cz 1300 "$J"
within2se traction.rms_force 5000 "$J"
expect_grep "$J" '"warnings": []'
expect_grep "$WORK/c1/fit.csv" "target,scenario,kind,axis,band_hz,measured_m_per_s2,predicted_m_per_s2,sigma,residual"
expect_grep "$WORK/c1/history.csv" "evaluation,start,iteration,kind,road_class_offset_classes,seat_cz_N_s_per_m,traction_rms_force_N,chi2"
# chi-square per degree of freedom near 1: the log-band sigmas describe the logs' scatter
chi=$(awk '$1 == "\"chi2_per_dof\":" { v = $2; sub(/,$/, "", v); print v }' "$J")
if awk -v c="$chi" 'BEGIN { exit !(c > 0.6 && c < 1.5) }'; then PASSES=$((PASSES + 1)); else
  echo "FAIL: chi2 per dof $chi"; FAILS=$((FAILS + 1)); fi
# threads change nothing
expect_status 0 -- "$LHDOPT" calibrate "$EX" --out "$WORK/c2" --threads 2
expect_same "$WORK/c2/calibration.json" "$J"
expect_same "$WORK/c2/history.csv" "$WORK/c1/history.csv"
# the calibrated files run as they are
expect_status 0 -- "$LHDOPT" response "$WORK/c1/calibrated-study.yaml" --format json
expect_status 0 -- "$LHDOPT" modes "$WORK/c1/calibrated-vehicle.yaml" --format csv
expect_status 0 -- "$LHDOPT" optimize "$WORK/c1/calibrated-study.yaml" --out "$WORK/o1"
expect_grep "$WORK/c1/calibrated-vehicle.yaml" 'source: "calibrate: fitted in study calibration-example"'
# the model with the fitted values predicts the bands it was fitted to: calibrating the
# calibrated study again (its logs re-attached) moves nothing by more than a tenth of a sigma
{ sed -n '/^calibration:/,/^design:/p' "$EX" | sed '$d' | sed "s|log: calibration/|log: $SRC/studies/calibration/|"
  cat "$WORK/c1/calibrated-study.yaml"; } > "$WORK/again.yaml"
sed -i "s|^vehicle: calibrated-vehicle.yaml|vehicle: $WORK/c1/calibrated-vehicle.yaml|" "$WORK/again.yaml"
sed -i 's/{param: road.class_offset, lower: -2, upper: 2}/{param: road.class_offset, lower: -1, upper: 1}/' "$WORK/again.yaml"
expect_status 0 -- "$LHDOPT" calibrate "$WORK/again.yaml" --out "$WORK/c3"
v=$(param value road.class_offset "$WORK/c3/calibration.json")
se=$(param std_error road.class_offset "$J")
if awk -v v="$v" -v s="$se" 'BEGIN { if (v < 0) v = -v; exit !(v != "" && v < 0.1 * s) }'; then
  PASSES=$((PASSES + 1)); else echo "FAIL: recalibrated road offset $v"; FAILS=$((FAILS + 1)); fi

# ---- input errors: file:line:col, nothing written -----------------------------------------
mkdir -p "$WORK/bad"
cp "$SRC/studies/calibration/haul_loaded.csv" "$WORK/bad/"
head -5000 "$SRC/studies/calibration/haul_loaded.csv" > "$WORK/bad/short.csv"
study() {
  cat <<EOS
name: bad
vehicle: $SRC/studies/vehicles/r1700g.yaml
ensemble:
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2.5}
calibration:
  parameters:
    - {param: $1, lower: 200, upper: 5000, scale: log}
  targets:
    - {scenario: $2, log: $3}
EOS
}
study seat.cq haul_loaded haul_loaded.csv > "$WORK/bad/p.yaml"
expect_status 1 -- "$LHDOPT" calibrate "$WORK/bad/p.yaml" --out "$WORK/bad/out"
expect_grep "$WORK/err" "p.yaml:8:15: error: vehicle r1700g has no parameter 'seat.cq' (key calibration.parameters[0].param)"
study seat.cz dig haul_loaded.csv > "$WORK/bad/s.yaml"
expect_status 1 -- "$LHDOPT" calibrate "$WORK/bad/s.yaml" --out "$WORK/bad/out"
expect_grep "$WORK/err" "s.yaml:10:18: error: the study has no scenario 'dig' (key calibration.targets[0].scenario)"
study seat.cz haul_loaded short.csv > "$WORK/bad/l.yaml"
expect_status 1 -- "$LHDOPT" calibrate "$WORK/bad/l.yaml" --out "$WORK/bad/out"
expect_grep "$WORK/err" "l.yaml:10:36: error: log '$WORK/bad/short.csv' (4999 samples at 250 Hz) cannot support the bands asked for: the 0.501 Hz band needs a log of at least 43.2 s"
expect_no_file "$WORK/bad/out"
ls "$WORK/bad" | grep -q tmp && { echo "FAIL: a working copy was left behind"; FAILS=$((FAILS + 1)); }

finish
