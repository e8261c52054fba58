#!/bin/bash
# Output that cannot be written is an error: with stdout on /dev/full (ENOSPC on every write)
# each command exits 1 with "lhdopt: cannot write standard output: No space left on device",
# for table and JSON output alike (the JSON writers once failed without a message, the tables
# exited 0 with the output lost).
source "$(dirname "$0")/lib.bash" "$@"

if [ ! -w /dev/full ]; then
  echo "SKIP: no /dev/full"
  exit 0
fi
V="$SRC/studies/vehicles"
MSG="lhdopt: cannot write standard output: No space left on device"

# expect_full CMD...: CMD with stdout on /dev/full exits 1 and says why, once
expect_full() {
  "$@" >/dev/full 2>"$WORK/err"
  local got=$?
  if [ "$got" != 1 ]; then
    echo "FAIL: '$*' > /dev/full exited $got, want 1"; sed 's/^/  stderr: /' "$WORK/err" | head -5
    FAILS=$((FAILS + 1))
  else
    PASSES=$((PASSES + 1))
  fi
  expect_grep "$WORK/err" "$MSG"
  local n
  n=$(grep -c "standard output" "$WORK/err")
  if [ "$n" = 1 ]; then PASSES=$((PASSES + 1)); else
    echo "FAIL: '$*': $n stdout messages, want 1"; FAILS=$((FAILS + 1)); fi
}

expect_full "$LHDOPT" --help
expect_full "$LHDOPT" --version
expect_full "$LHDOPT" modes --help
expect_full "$LHDOPT" modes "$V/r1700g.yaml"
expect_full "$LHDOPT" modes "$V/r1700g.yaml" --format csv
expect_full "$LHDOPT" modes "$V/r1700g.yaml" --format json
expect_full "$LHDOPT" response default.yaml --threads 2
expect_full "$LHDOPT" response default.yaml --threads 2 --format json
expect_full "$LHDOPT" wbv --help
printf 'ax,ay,az\n' > "$WORK/log.csv"
awk 'BEGIN { for (i = 0; i < 1000; i++) printf "%.6f,0.1,%.6f\n", sin(i / 10), 9.81 + cos(i / 7) }' >> "$WORK/log.csv"
expect_full "$LHDOPT" wbv "$WORK/log.csv" --rate 500 --hours 8
expect_full "$LHDOPT" wbv "$WORK/log.csv" --rate 500 --hours 8 --format json

# a failed command keeps its status and message; stdout is still checked
"$LHDOPT" modes "$WORK/missing.yaml" >/dev/full 2>"$WORK/err"
if [ $? = 1 ]; then PASSES=$((PASSES + 1)); else echo "FAIL: modes missing.yaml status"; FAILS=$((FAILS + 1)); fi
expect_grep "$WORK/err" "missing.yaml"
# a usage error (stdout unused) stays exit 2 without the stdout message
"$LHDOPT" modes --bogus >/dev/full 2>"$WORK/err"
if [ $? = 2 ]; then PASSES=$((PASSES + 1)); else echo "FAIL: modes --bogus status"; FAILS=$((FAILS + 1)); fi
if grep -q "standard output" "$WORK/err"; then echo "FAIL: usage error mentions stdout"; FAILS=$((FAILS + 1)); else
  PASSES=$((PASSES + 1)); fi

# writable stdout: unchanged
expect_status 0 -- "$LHDOPT" modes "$V/r1700g.yaml" --format json
expect_grep "$WORK/out" '"modes"'

finish
