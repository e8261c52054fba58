#!/usr/bin/env bash
# Run the libFuzzer harnesses of a build made with -DLHD_FUZZ=ON (./setup.sh fuzz does both):
#
#   tests/fuzz/run.sh BUILD_DIR SECONDS [HARNESS...]
#
# Each harness (default: all three) runs for SECONDS on its seeds: tests/data/fuzz (the inputs
# that once hung, crashed or fooled the loaders: every file there for the YAML harnesses, the
# .csv ones for the CSV reader; and any reproducer under tests/data/fuzz/HARNESS/), the bundled
# studies and vehicles (YAML harnesses) and tests/fuzz/seeds. New coverage accumulates
# in BUILD_DIR/fuzz/corpus/HARNESS (kept between runs); a crash, leak, undefined behaviour,
# timeout (10 s for one input) or an input needing more than 2 GB fails the run and is saved
# under BUILD_DIR/fuzz/crashes/HARNESS/. Exit 0 only if every harness ran clean.
set -uo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 2 ] || ! [[ $2 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: tests/fuzz/run.sh BUILD_DIR SECONDS [fuzz_vehicle|fuzz_study|fuzz_accel_csv...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd) || exit 2
secs=$2
shift 2
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(fuzz_vehicle fuzz_study fuzz_accel_csv)

# seeds HARNESS: the seed files of a harness, one a line
seeds() {
  local data=tests/data/fuzz
  case $1 in
    fuzz_vehicle | fuzz_study)
      find "$data" -maxdepth 1 -type f
      ls studies/*.yaml studies/vehicles/*.yaml tests/fuzz/seeds/study/*.yaml
      ;;
    fuzz_accel_csv) ls tests/fuzz/seeds/accel_csv/* "$data"/*.csv ;;
  esac
  [ -d "$data/$1" ] && find "$data/$1" -type f
  return 0
}

failed=0
for h in "${harnesses[@]}"; do
  bin=$build/tests/fuzz/$h
  if [ ! -x "$bin" ]; then
    echo "fuzz: no $bin (configure with CC=clang -DLHD_FUZZ=ON)" >&2
    exit 2
  fi
  work=$build/fuzz
  rm -rf "$work/seeds/$h" && mkdir -p "$work/seeds/$h" "$work/corpus/$h" "$work/crashes/$h"
  seeds "$h" | while read -r f; do cp "$f" "$work/seeds/$h/$(echo "$f" | tr / _)"; done
  dict=tests/fuzz/yaml.dict
  [ "$h" = fuzz_accel_csv ] && dict=tests/fuzz/csv.dict
  log=$work/$h.log
  echo "fuzz: $h for $secs s ($(ls "$work/seeds/$h" | wc -l) seeds," \
       "$(ls "$work/corpus/$h" | wc -l) in the corpus)"
  # stdin from /dev/null: an input naming /dev/stdin as its vehicle must not wait for a terminal
  # lsan.supp: a leak inside libfyaml itself (the file says which)
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} \
    LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS} \
    "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="$dict" -artifact_prefix="$work/crashes/$h/" \
    "$work/corpus/$h" "$work/seeds/$h" </dev/null >"$log" 2>&1
  status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  if [ $status = 0 ]; then
    echo "fuzz: $h clean: ${runs:-?} inputs, ${rate:-?}/s, $cov"
  else
    failed=1
    echo "fuzz: $h FAILED (exit $status) after ${runs:-?} inputs; log $log" >&2
    grep -E 'ERROR: |SUMMARY: |runtime error|fuzz: |Test unit written' "$log" | head -20 >&2
    echo "fuzz: minimize with $bin -minimize_crash=1 -runs=100000 CRASH_FILE and keep the" \
         "result as a seed (tests/fuzz/README.md)" >&2
  fi
done
exit $failed
