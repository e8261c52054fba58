# End-to-end: output folders are all or nothing (reports/lhd_output_dir.h). A run over an old
# folder leaves no old file; a killed run leaves the old folder or nothing, and the next run no
# staging leftovers; a failed run writes nothing; a write error names its system cause.
source "$(dirname "$0")/lib.bash" "$@"
V=$SRC/studies/vehicles

# expect_files DIR NAME...: DIR holds exactly these files
expect_files() {
  local dir=$1; shift
  local got want
  got=$(cd "$dir" 2>/dev/null && ls -A | sort | tr '\n' ' ')
  want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
  if [ "$got" = "$want" ]; then PASSES=$((PASSES + 1)); else
    echo "FAIL: $dir holds '$got', want '$want'"; FAILS=$((FAILS + 1)); fi
}

# expect_no_leftovers: no staging, aside or temporary file anywhere under $WORK
expect_no_leftovers() {
  local left
  left=$(find "$WORK" \( -name '*.tmp.*' -o -name '*.old.*' \) -print)
  if [ -z "$left" ]; then PASSES=$((PASSES + 1)); else
    echo "FAIL: leftovers: $left"; FAILS=$((FAILS + 1)); fi
}

# old_folder DIR: a folder as an earlier run (or an older lhdopt) may have left it
old_folder() {
  rm -rf "$1" && mkdir -p "$1/sub" && echo stale > "$1/stale.csv" && echo stale > "$1/sub/x" &&
    echo torn > "$1/pareto.csv.tmp.Ab12Cd"
}

# ---- a rerun over an old folder replaces it entirely
old_folder "$WORK/resp"
expect_status 0 -- "$LHDOPT" response default.yaml --out "$WORK/resp"
expect_files "$WORK/resp" psd.csv scenarios.csv summary.json transmissibility.csv
old_folder "$WORK/resp"
expect_status 0 -- "$LHDOPT" response default.yaml --out "$WORK/resp/" --bodies
expect_files "$WORK/resp" bodies.csv psd.csv scenarios.csv summary.json transmissibility.csv

old_folder "$WORK/export"
expect_status 0 -- "$LHDOPT" modes quarter-car.yaml --export "$WORK/export"
expect_grep "$WORK/export/dofs.csv" "index,body,dof,unit"
for f in stale.csv sub pareto.csv.tmp.Ab12Cd; do expect_no_file "$WORK/export/$f"; done

old_folder "$WORK/sim"
expect_status 0 -- "$LHDOPT" simulate default.yaml --scenario haul_loaded --duration 1 --out "$WORK/sim"
expect_files "$WORK/sim" metrics.json timeseries.csv

old_folder "$WORK/retrofit"
expect_status 0 -- "$LHDOPT" retrofit retrofit-seat.yaml --out "$WORK/retrofit" --threads 2
expect_files "$WORK/retrofit" best-vehicle.yaml retrofit-operators.csv retrofit.csv

# doe and sensitivity keep their journal (live in DIR, carried over) and nothing else
old_folder "$WORK/doe"
expect_status 0 -- "$LHDOPT" doe doe-seat.yaml --out "$WORK/doe"
expect_files "$WORK/doe" doe.csv journal.txt
cp "$WORK/doe/doe.csv" "$WORK/doe-first.csv"
echo stale > "$WORK/doe/stale.csv"
expect_status 0 -- "$LHDOPT" doe doe-seat.yaml --out "$WORK/doe"
expect_grep "$WORK/out" "(24 from the journal, 0 evaluated"
expect_files "$WORK/doe" doe.csv journal.txt
expect_same "$WORK/doe/doe.csv" "$WORK/doe-first.csv"
old_folder "$WORK/sens"
expect_status 0 -- "$LHDOPT" sensitivity sensitivity-seat.yaml --out "$WORK/sens" --threads 2
expect_files "$WORK/sens" journal.txt oat.csv sensitivity.csv
expect_no_leftovers

# ---- optimize killed with SIGKILL: the old folder or the complete new one, never a mix
cat > "$WORK/study.yaml" <<Y
name: seed-seat
vehicle: $V/seed-6dof.yaml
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
optimizer: {algorithm: slsqp, starts: 8, seed: 7, max_evaluations: 2000, pareto_points: 20}
Y
OPT_FILES="best-vehicle.yaml best.csv history.csv pareto.csv summary.json"
expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/opt" --seed 3 --threads 1
expect_files "$WORK/opt" $OPT_FILES
rm -rf "$WORK/opt-old" && cp -r "$WORK/opt" "$WORK/opt-old"

# check_opt_folder: $WORK/opt is absent, or the old run's files, or a complete new set
check_opt_folder() {
  local what=$1 same=0 f
  if [ ! -e "$WORK/opt" ]; then PASSES=$((PASSES + 1)); return; fi
  expect_files "$WORK/opt" $OPT_FILES
  for f in $OPT_FILES; do cmp -s "$WORK/opt/$f" "$WORK/opt-old/$f" && same=$((same + 1)); done
  local n_files
  n_files=$(echo $OPT_FILES | wc -w)
  if [ "$same" = "$n_files" ]; then PASSES=$((PASSES + 1)); return; fi
  if [ "$same" = 0 ] && grep -q '"seed": 5,' "$WORK/opt/summary.json"; then PASSES=$((PASSES + 1)); else
    echo "FAIL: $what: a partial set ($same of $n_files files of the old run)"; FAILS=$((FAILS + 1)); fi
}

# killed after ~0.5 s (in the search), then killed as soon as its staging directory appears
# (while it writes or commits)
for when in 0.5 staging; do
  rm -rf "$WORK/opt" && cp -r "$WORK/opt-old" "$WORK/opt"
  "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/opt" --seed 5 --threads 1 >/dev/null 2>&1 &
  pid=$!
  if [ "$when" = staging ]; then
    for _ in $(seq 1 4000); do [ -e "$WORK/opt.tmp.$pid" ] && break; sleep 0.001; done
  else
    sleep "$when"
  fi
  kill -KILL $pid 2>/dev/null
  wait $pid 2>/dev/null
  check_opt_folder "killed ($when)"
  # the next run over it: the complete new set, and no staging directory or torn file left
  expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/opt" --seed 5 --threads 1
  expect_files "$WORK/opt" $OPT_FILES
  expect_no_leftovers
done
# a staging directory of a dead process is removed by the next run next to it
mkdir -p "$WORK/opt.tmp.999999999/x" && touch "$WORK/opt.tmp.999999999/pareto.csv"
expect_status 0 -- "$LHDOPT" optimize "$WORK/study.yaml" --out "$WORK/opt" --seed 5 --threads 1
expect_no_file "$WORK/opt.tmp.999999999"

# ---- response on a singular vehicle (nothing restrains fore-aft motion): exit 1, nothing
# written, and an old folder is left as it was
cat > "$WORK/singular.yaml" <<'Y'
name: singular-quarter-car
bodies:
  - {name: sprung, mass: 250, cg: [0, 0, 0.6], dofs: [x, z]}
  - {name: unsprung, mass: 35, cg: [0, 0, 0.3], dofs: [z]}
connections:
  - {name: suspension, a: sprung, b: unsprung, point: [0, 0, 0.45], axis: z, k: 16000, c: 1000,
     stroke: 0.16}
  - {name: tyre, a: unsprung, b: road, point: [0, 0, 0], axis: z, k: 160000}
seat: {body: sprung, point: [0, 0, 0.6]}
Y
cat > "$WORK/singular-study.yaml" <<Y
name: singular
vehicle: $WORK/singular.yaml
ensemble:
  scenarios:
    - {name: a, load_case: empty, road: C, speed_kmh: 10, hours: 2}
Y
expect_status 1 -- "$LHDOPT" response "$WORK/singular-study.yaml" --out "$WORK/sing"
expect_grep "$WORK/err" "lhdopt: response: scenario a: load case empty: stiffness matrix is singular"
expect_grep "$WORK/err" "lhdopt: response: nothing written to $WORK/sing"
expect_no_file "$WORK/sing"
expect_status 1 -- "$LHDOPT" response "$WORK/singular-study.yaml" --out "$WORK/sing" --bodies
expect_no_file "$WORK/sing"
old_folder "$WORK/sing"
expect_status 1 -- "$LHDOPT" response "$WORK/singular-study.yaml" --out "$WORK/sing"
expect_files "$WORK/sing" pareto.csv.tmp.Ab12Cd stale.csv sub
rm -rf "$WORK/sing"
expect_no_leftovers

# ---- a write that fails names its cause (a file size limit: "File too large", as a full disk
# gives "No space left on device"), leaves no file and an old folder as it was
expect_status 1 -- bash -c "trap '' XFSZ; ulimit -f 2; exec \"\$0\" modes r1700g.yaml --export \"\$1\"" \
  "$LHDOPT" "$WORK/full"
expect_grep "$WORK/err" "lhdopt: modes: cannot write $WORK/full/K.csv: File too large"
expect_no_file "$WORK/full"
old_folder "$WORK/full"
expect_status 1 -- bash -c "trap '' XFSZ; ulimit -f 2; exec \"\$0\" modes r1700g.yaml --export \"\$1\"" \
  "$LHDOPT" "$WORK/full"
expect_grep "$WORK/err" "File too large"
expect_files "$WORK/full" pareto.csv.tmp.Ab12Cd stale.csv sub
rm -rf "$WORK/full"
rm -rf "$WORK/opt" && cp -r "$WORK/opt-old" "$WORK/opt"
expect_status 1 -- bash -c "trap '' XFSZ; ulimit -f 8; exec \"\$0\" optimize \"\$1\" --out \"\$2\"" \
  "$LHDOPT" "$WORK/study.yaml" "$WORK/opt"
expect_grep "$WORK/err" "lhdopt: optimize: cannot write $WORK/opt/history.csv: File too large"
expect_files "$WORK/opt" $OPT_FILES
for f in $OPT_FILES; do expect_same "$WORK/opt/$f" "$WORK/opt-old/$f"; done
# an output folder where a file is
echo x > "$WORK/afile"
expect_status 1 -- "$LHDOPT" modes quarter-car.yaml --export "$WORK/afile/sub"
expect_grep "$WORK/err" "lhdopt: modes: cannot create directory $WORK/afile/sub: Not a directory"
expect_no_leftovers
finish
