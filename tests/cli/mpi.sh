# End-to-end under MPI (docs/mpi.md): `mpirun -n 2` of doe, sensitivity, calibrate and optimize
# writes the same folders as the serial runs with 1 and 2 threads (byte for byte; the journal
# holds the same lines, in the order they finished); a killed mpirun resumes to the same files;
# a bad input fails with one message, exit 1, no files and no hang. Registered only when MPI was
# found; the fourth argument is the launcher.
source "$(dirname "$0")/lib.bash" "$@"
MPIEXEC=$4
# root in CI needs Open MPI's consent; two ranks on any machine
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN=(timeout 300 "$MPIEXEC" -n 2 --oversubscribe)

# expect_same_folder DIR EXPECTED: the same files, byte-identical but for the journal's order
expect_same_folder() {
  if diff -r -x journal.txt "$2" "$1" >"$WORK/diff" &&
     { [ ! -e "$2/journal.txt" ] || cmp -s <(sort "$2/journal.txt") <(sort "$1/journal.txt"); }; then
    PASSES=$((PASSES + 1))
  else
    echo "FAIL: $1 differs from $2"; head -10 "$WORK/diff"; FAILS=$((FAILS + 1))
  fi
}

# expect_count FILE PATTERN N: N lines of FILE contain the fixed string PATTERN
expect_count() {
  local got; got=$(grep -cF -- "$2" "$1")
  if [ "$got" = "$3" ]; then PASSES=$((PASSES + 1)); else
    echo "FAIL: $1 has $got lines with '$2', want $3"; sed 's/^/  | /' "$1" | head -8
    FAILS=$((FAILS + 1)); fi
}

for run in doe:doe-seat.yaml sensitivity:sensitivity-seat.yaml calibrate:calibration-example.yaml; do
  cmd=${run%%:*} study=${run#*:}
  expect_status 0 -- "$LHDOPT" "$cmd" "$study" --out "$WORK/$cmd-1" --threads 1
  expect_status 0 -- "$LHDOPT" "$cmd" "$study" --out "$WORK/$cmd-2" --threads 2
  expect_status 0 -- "${MPIRUN[@]}" "$LHDOPT" "$cmd" "$study" --out "$WORK/$cmd-mpi"
  # rank 0 alone prints: one summary line
  expect_count "$WORK/out" "study ${study%.yaml}:" 1
  expect_same_folder "$WORK/$cmd-mpi" "$WORK/$cmd-1"
  expect_same_folder "$WORK/$cmd-2" "$WORK/$cmd-1"
done
# one thread per rank given explicitly, and a rank count that does not divide the plan
expect_status 0 -- "${MPIRUN[@]}" "$LHDOPT" doe doe-seat.yaml --out "$WORK/doe-mpi-t1" --threads 1
expect_same_folder "$WORK/doe-mpi-t1" "$WORK/doe-1"
expect_status 0 -- timeout 300 "$MPIEXEC" -n 5 --oversubscribe "$LHDOPT" doe doe-seat.yaml \
  --out "$WORK/doe-mpi-5" --threads 1
expect_same_folder "$WORK/doe-mpi-5" "$WORK/doe-1"

# optimize: its multi-starts and time-domain runs are the ranks' tasks, the Pareto sweep runs
# on rank 0; the same folder as the serial runs (summary.json but for its wall-clock times)
cat > "$WORK/opt.yaml" <<Y
name: opt-seat
vehicle: $SRC/studies/vehicles/r1700g.yaml
ensemble:
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 4}
    - {name: return_empty, load_case: empty, road: C, speed_kmh: 14, hours: 3}
design:
  - {param: seat.kz, lower: 5000, upper: 60000}
  - {param: seat.cz, lower: 200, upper: 5000}
  - {param: seat.kx, lower: 4000, upper: 200000}
objectives: [a8, {metric: travel, connection: seat, direction: x, sigma: 3}]
constraints:
  - {name: seat_travel, type: travel, connection: seat, direction: z, sigma: 3,
     fraction_of_stroke: 0.5}
optimizer: {algorithm: slsqp, starts: 3, seed: 1, max_evaluations: 100, pareto_points: 4}
time_domain: {scenarios: [haul_loaded], duration: 1, verify: pareto, polish: {max_evaluations: 2}}
Y
# expect_same_optimize DIR EXPECTED
expect_same_optimize() {
  if diff -r -x summary.json "$2" "$1" >"$WORK/diff" &&
     diff <(grep -v '"elapsed_s"' "$2/summary.json") <(grep -v '"elapsed_s"' "$1/summary.json") \
       >>"$WORK/diff"; then
    PASSES=$((PASSES + 1))
  else
    echo "FAIL: $1 differs from $2"; head -10 "$WORK/diff"; FAILS=$((FAILS + 1))
  fi
}
expect_status 0 -- "$LHDOPT" optimize "$WORK/opt.yaml" --out "$WORK/opt-1" --threads 1
expect_status 0 -- "$LHDOPT" optimize "$WORK/opt.yaml" --out "$WORK/opt-2" --threads 2
expect_same_optimize "$WORK/opt-2" "$WORK/opt-1"
expect_status 0 -- "${MPIRUN[@]}" "$LHDOPT" optimize "$WORK/opt.yaml" --out "$WORK/opt-mpi"
expect_count "$WORK/out" "study opt-seat, vehicle r1700g:" 1
expect_same_optimize "$WORK/opt-mpi" "$WORK/opt-1"
# more ranks than starts
expect_status 0 -- timeout 300 "$MPIEXEC" -n 3 --oversubscribe "$LHDOPT" optimize \
  "$WORK/opt.yaml" --out "$WORK/opt-mpi-3"
expect_same_optimize "$WORK/opt-mpi-3" "$WORK/opt-1"
for f in pareto.csv history.csv best.csv best-vehicle.yaml polished.csv polished-vehicle.yaml; do
  [ -s "$WORK/opt-mpi/$f" ] && PASSES=$((PASSES + 1)) ||
    { echo "FAIL: no $f"; FAILS=$((FAILS + 1)); }
done

# a larger plan: the job killed mid-run (SIGTERM to mpirun, which ends its ranks), then resumed
# under mpirun: identical to an uninterrupted serial run
sed 's/points: 24/points: 1500/; s/name: doe-seat/name: doe-big/' "$SRC/studies/doe-seat.yaml" > "$WORK/big.yaml"
cp -r "$SRC/studies/vehicles" "$WORK/vehicles"
expect_status 0 -- "$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/full" --threads 2
"${MPIRUN[@]}" "$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/resumed" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 4000); do
  [ -f "$WORK/resumed/journal.txt" ] && [ "$(wc -l < "$WORK/resumed/journal.txt")" -gt 100 ] && break
  sleep 0.005
done
kill -TERM $pid 2>/dev/null
wait $pid 2>/dev/null
# mpirun may exit before its ranks have: wait for them (a resumed run beside a live one would
# share its journal)
for _ in $(seq 1 300); do pgrep -f -- "--out $WORK/resumed" >/dev/null || break; sleep 0.1; done
done_lines=$(($(wc -l < "$WORK/resumed/journal.txt") - 1))
if [ "$done_lines" -gt 0 ] && [ "$done_lines" -lt 1500 ]; then PASSES=$((PASSES + 1)); else
  echo "FAIL: the kill did not land mid-run ($done_lines of 1500 points journaled)"; FAILS=$((FAILS + 1)); fi
expect_no_file "$WORK/resumed/doe.csv"
expect_status 0 -- "${MPIRUN[@]}" "$LHDOPT" doe "$WORK/big.yaml" --out "$WORK/resumed"
expect_grep "$WORK/out" "($done_lines from the journal"
expect_same_folder "$WORK/resumed" "$WORK/full"

# bad input: every rank reads it and fails; rank 0 alone says so, nothing is written
sed 's/hours: 4}/hours: 4, bogus: 1}/' "$SRC/studies/doe-seat.yaml" > "$WORK/bad.yaml"
for cmd in doe sensitivity calibrate optimize; do
  expect_status 1 -- "${MPIRUN[@]}" "$LHDOPT" "$cmd" "$WORK/bad.yaml" --out "$WORK/bad-$cmd"
  expect_count "$WORK/err" "lhdopt: $WORK/bad.yaml:" 1
  expect_count "$WORK/err" "error: unknown key 'bogus'" 1
  expect_no_file "$WORK/bad-$cmd"
done
# an input one rank alone cannot read (rank 1 is given a missing file): every rank fails, and
# rank 0 says why, no hang
expect_status 1 -- timeout 60 "$MPIEXEC" -n 1 --oversubscribe "$LHDOPT" optimize "$WORK/opt.yaml" \
  --out "$WORK/opt-unread" : -n 1 "$LHDOPT" optimize "$WORK/missing.yaml" --out "$WORK/opt-unread"
expect_count "$WORK/err" "another rank of the MPI job cannot load" 1
expect_no_file "$WORK/opt-unread"
# a failure rank 0 alone sees (a journal of other inputs): the others follow it, no hang
mkdir -p "$WORK/other"
printf 'lhdopt-journal 1 0123456789abcdef\n' > "$WORK/other/journal.txt"
expect_status 1 -- "${MPIRUN[@]}" "$LHDOPT" doe doe-seat.yaml --out "$WORK/other"
expect_count "$WORK/err" "belongs to other study inputs" 1
expect_no_file "$WORK/other/doe.csv"
# a command that does not share work runs on rank 0 alone: its files and report once
expect_status 0 -- "${MPIRUN[@]}" "$LHDOPT" response doe-seat.yaml --out "$WORK/response-mpi"
expect_count "$WORK/out" "daily exposure over" 1
expect_status 0 -- "$LHDOPT" response doe-seat.yaml --out "$WORK/response-1"
expect_same_folder "$WORK/response-mpi" "$WORK/response-1"
finish
