# End-to-end: the 3-D R1700G model, the wheel loader and the Eger validation study run through
# the CLI Numbers are checked in tests/test_vehicle3d.c; here: they run, with the
# documented DOF counts and outputs.
source "$(dirname "$0")/lib.bash" "$@"
V=$SRC/studies/vehicles

for lc in empty loaded loaded_tramming; do
  expect_status 0 -- "$LHDOPT" modes "$V/r1700g-3d.yaml" --load-case "$lc"
  expect_grep "$WORK/out" "load case $lc: 28 DOFs"
  expect_grep "$WORK/out" "tyre_rr"
done
expect_status 0 -- "$LHDOPT" modes r1700g-3d.yaml --format csv
[ "$(wc -l < "$WORK/out")" = 29 ] && PASSES=$((PASSES + 1)) || { echo "FAIL: csv rows"; FAILS=$((FAILS + 1)); }

for lc in empty loaded; do
  expect_status 0 -- "$LHDOPT" modes "$V/wheel-loader-23t.yaml" --load-case "$lc"
  expect_grep "$WORK/out" "load case $lc: 17 DOFs"
done

expect_status 0 -- "$LHDOPT" response "$SRC/studies/validation-eger.yaml" --out "$WORK/eger"
expect_grep "$WORK/out" "fleet_haul_loaded"
expect_grep "$WORK/out" "0.7210"
expect_grep "$WORK/eger/scenarios.csv" "awz_m_per_s2"
expect_status 0 -- "$LHDOPT" response "$SRC/studies/validation-eger.yaml" --method frequency
expect_grep "$WORK/out" "0.7210"

finish
