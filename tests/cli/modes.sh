# End-to-end: lhdopt modes on the bundled vehicles, its formats, --export and its errors.
source "$(dirname "$0")/lib.bash" "$@"
V=$SRC/studies/vehicles

expect_status 0 -- "$LHDOPT" --version
expect_grep "$WORK/out" "lhdopt "
expect_status 0 -- "$LHDOPT" --help
expect_grep "$WORK/out" "modes"
expect_status 0 -- "$LHDOPT" modes --help
expect_grep "$WORK/out" "usage: lhdopt modes VEHICLE.yaml"
expect_status 2 -- "$LHDOPT" modes
expect_status 2 -- "$LHDOPT" modes "$V/quarter-car.yaml" --format xml
expect_grep "$WORK/err" "lhdopt: modes: unknown format 'xml'"
expect_status 2 -- "$LHDOPT" nosuchcommand

# CSV: the contract columns, two modes of the quarter car; frequencies checked in test_model
expect_status 0 -- "$LHDOPT" modes "$V/quarter-car.yaml" --format csv
expect_grep "$WORK/out" "mode,freq_hz,damped_freq_hz,damping_ratio,dominant_body"
[ "$(wc -l < "$WORK/out")" = 3 ] && PASSES=$((PASSES + 1)) || { echo "FAIL: csv rows"; FAILS=$((FAILS + 1)); }

# Bundled names resolve without a path; JSON carries the contract keys
expect_status 0 -- "$LHDOPT" modes seed-6dof.yaml --format json --load-case loaded
for key in '"modes"' '"freq_hz"' '"damped_freq_hz"' '"damping_ratio"' '"kinetic_energy_share"' \
           '"strain_energy_share"' '"load_case": "loaded"'; do
  expect_grep "$WORK/out" "$key"
done
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["modes"]) == 6' "$WORK/out" \
  && PASSES=$((PASSES + 1)) || { echo "FAIL: json does not parse"; FAILS=$((FAILS + 1)); }

# Table of the default vehicle: static tyre loads listed
expect_status 0 -- "$LHDOPT" modes "$V/r1700g.yaml"
expect_grep "$WORK/out" "static equilibrium"
expect_grep "$WORK/out" "tyre_fl"

# Export: M, K, C square in DOF order, dofs.csv header, point maps for seat and contacts
expect_status 0 -- "$LHDOPT" modes "$V/r1700g.yaml" --export "$WORK/export" --format csv
for f in M.csv K.csv C.csv Bk.csv Bc.csv gravity.csv dofs.csv point_maps.csv; do
  [ -s "$WORK/export/$f" ] && PASSES=$((PASSES + 1)) || { echo "FAIL: no $f"; FAILS=$((FAILS + 1)); }
done
expect_grep "$WORK/export/dofs.csv" "index,body,dof,unit"
expect_grep "$WORK/export/dofs.csv" "1,frame,x,m"
expect_grep "$WORK/export/point_maps.csv" "seat,z,"
expect_grep "$WORK/export/point_maps.csv" "tyre_rl,z,"
n=$(($(wc -l < "$WORK/export/dofs.csv") - 1))
[ "$(wc -l < "$WORK/export/K.csv")" = "$n" ] && [ "$(head -1 "$WORK/export/K.csv" | tr ',' '\n' | wc -l)" = "$n" ] \
  && PASSES=$((PASSES + 1)) || { echo "FAIL: K.csv is not $n x $n"; FAILS=$((FAILS + 1)); }

# First-order form: A (N x N) over the states of states.csv; for the quarter car (no series
# branches, K positive definite) A = [0 I; -M^-1 K  -M^-1 C] from the exported M, K, C
expect_status 0 -- "$LHDOPT" modes "$V/quarter-car.yaml" --export "$WORK/qc"
python3 - "$WORK/qc" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: quarter-car A.csv"; FAILS=$((FAILS + 1)); }
import csv, sys
rd = lambda f: [[float(x) for x in r] for r in csv.reader(open(sys.argv[1] + "/" + f))]
A, M, K, C = rd("A.csv"), rd("M.csv"), rd("K.csv"), rd("C.csv")
assert len(A) == 4 and all(len(r) == 4 for r in A)
for i in range(2):
    for j in range(2):
        assert A[i][2 + j] == (1.0 if i == j else 0.0) and A[i][j] == 0.0
        assert abs(A[2 + i][j] + K[i][j] / M[i][i]) <= 1e-12 * abs(K[i][j] / M[i][i]) + 1e-300
        assert abs(A[2 + i][2 + j] + C[i][j] / M[i][i]) <= 1e-12 * abs(C[i][j] / M[i][i]) + 1e-300
PY
# The default vehicle on rolling tyres: fore-aft, lateral and yaw positions drop out (13 of 16),
# 8 series states, relaxation poles listed, and the slip dampers follow --speed
expect_status 0 -- "$LHDOPT" modes "$V/r1700g.yaml" --speed 10 --export "$WORK/roll"
expect_grep "$WORK/out" "damped modes at 10 km/h"
expect_grep "$WORK/out" "relaxation poles (real eigenvalues):"
[ "$(($(wc -l < "$WORK/roll/states.csv") - 1))" = 37 ] && [ "$(wc -l < "$WORK/roll/A.csv")" = 37 ] \
  && PASSES=$((PASSES + 1)) || { echo "FAIL: 13 + 16 + 8 states"; FAILS=$((FAILS + 1)); }
expect_grep "$WORK/roll/states.csv" "series_deflection,tyre_fl.x,m"
expect_grep "$WORK/roll/series.csv" "state,connection,direction,road_contact,k_N_per_m,c_N_s_per_m,c_speed_N"
for f in B_road.csv B_rate.csv B_force.csv Bf.csv pos_basis.csv; do
  [ -s "$WORK/roll/$f" ] && PASSES=$((PASSES + 1)) || { echo "FAIL: no $f"; FAILS=$((FAILS + 1)); }
done
expect_status 0 -- "$LHDOPT" modes "$V/r1700g.yaml" --speed 20 --format json
python3 - "$WORK/out" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: json speed and poles"; FAILS=$((FAILS + 1)); }
import json, sys
d = json.load(open(sys.argv[1]))
assert d["speed_kmh"] == 20 and d["relaxation_poles"] and all(p["time_constant_s"] > 0 for p in d["relaxation_poles"])
assert all("overdamped" in m and 0 <= m["series_strain_share"] <= 1 for m in d["modes"])
PY
expect_status 2 -- "$LHDOPT" modes "$V/r1700g.yaml" --speed -3
expect_grep "$WORK/err" "--speed must be a positive speed in km/h"

# Errors: a bad vehicle file names file:line:col and key; no export written on failure
printf 'name: bad\nbodies:\n  - {name: b, mass: -1, cg: [0, 0, 1], dofs: [z]}\nconnections: []\n' > "$WORK/bad.yaml"
expect_status 1 -- "$LHDOPT" modes "$WORK/bad.yaml" --export "$WORK/bad-export"
expect_grep "$WORK/err" "lhdopt: $WORK/bad.yaml:3:21: error: must be positive, found -1 (key bodies[0].mass)"
expect_no_file "$WORK/bad-export"
expect_status 1 -- "$LHDOPT" modes "$WORK/missing.yaml"
expect_grep "$WORK/err" "cannot read"
expect_status 1 -- "$LHDOPT" modes "$V/quarter-car.yaml" --load-case heavy
expect_grep "$WORK/err" "has no load case 'heavy'"
printf 'name: free\nbodies:\n  - {name: box, mass: 10, cg: [0, 0, 1], dofs: [x, z]}\nconnections:\n  - {name: s, a: box, b: road, point: [0, 0, 0], kz: 1e4}\n' > "$WORK/free.yaml"
expect_status 1 -- "$LHDOPT" modes "$WORK/free.yaml"
expect_grep "$WORK/err" "nothing restrains motion along box.x"
finish
