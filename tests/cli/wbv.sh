#!/bin/bash
# End-to-end tests of `lhdopt wbv`: usage errors, a synthetic log checked against ISO 2631-1
# Table 3 factors, and every input error (message names file:line:col and the column; no output).
source "$(dirname "$0")/lib.bash" "$@"

# expect_empty FILE: FILE exists and is empty
expect_empty() {
  if [ -s "$1" ]; then echo "FAIL: $1 is not empty"; head -3 "$1" | sed 's/^/  | /'; FAILS=$((FAILS + 1)); else
    PASSES=$((PASSES + 1)); fi
}

# jnum KEY N FILE: the number after the N-th occurrence of "KEY": in the JSON FILE
jnum() {
  awk -v key="\"$1\":" -v n="$2" '$1 == key { if (++seen == n) { v = $2; sub(/,$/, "", v); print v; exit } }' "$3"
}

# expect_near WHAT GOT WANT RELTOL
expect_near() {
  if awk -v a="$2" -v b="$3" -v t="$4" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= t * m) }'; then
    PASSES=$((PASSES + 1))
  else
    echo "FAIL: $1 = '$2', want $3 within $4"; FAILS=$((FAILS + 1))
  fi
}

# expect_input_error FILE MESSAGE [ARGS...]: exit 1, no stdout, MESSAGE on stderr
expect_input_error() {
  local file=$1 msg=$2; shift 2
  expect_status 1 -- "$LHDOPT" wbv "$file" "$@"
  expect_empty "$WORK/out"
  expect_grep "$WORK/err" "lhdopt: "
  expect_grep "$WORK/err" "$msg"
}

# gen RATE SECONDS HEADER: synthetic log; x 0.5 sin(2 pi 2 t), y 0.3 sin(2 pi t), z g + sin(2 pi 8 t)
gen() {
  awk -v rate="$1" -v secs="$2" -v header="$3" 'BEGIN {
    pi = atan2(0, -1); print header; n = int(rate * secs + 0.5)
    split(header, col, ",")
    for (i = 0; i < n; i++) {
      t = i / rate
      v["t"] = sprintf("%.6f", t); v["ax"] = sprintf("%.9g", 0.5 * sin(2 * pi * 2 * t))
      v["ay"] = sprintf("%.9g", 0.3 * sin(2 * pi * t)); v["az"] = sprintf("%.9g", 9.81 + sin(2 * pi * 8 * t))
      v["temp"] = "21.5"
      line = ""
      for (c = 1; c in col; c++) line = line (c > 1 ? "," : "") v[col[c]]
      print line
    }
  }'
}

# ---- usage -------------------------------------------------------------------------------
expect_status 0 -- "$LHDOPT" wbv --help
expect_grep "$WORK/out" "usage: lhdopt wbv ACCEL.csv"
expect_status 2 -- "$LHDOPT" wbv
expect_grep "$WORK/err" "lhdopt: wbv: missing input file"
expect_status 2 -- "$LHDOPT" wbv x.csv --bogus
expect_grep "$WORK/err" "unknown option '--bogus'"
expect_status 2 -- "$LHDOPT" wbv x.csv --format xml
expect_grep "$WORK/err" "--format wants table or json"
for h in 0 -1 abc 25 nan; do
  expect_status 2 -- "$LHDOPT" wbv x.csv --hours "$h"
  expect_grep "$WORK/err" "--hours wants"
done
expect_status 2 -- "$LHDOPT" wbv x.csv --hours
expect_grep "$WORK/err" "needs a value"
expect_status 2 -- "$LHDOPT" wbv x.csv --rate=-5
expect_grep "$WORK/err" "--rate wants"
expect_status 2 -- "$LHDOPT" wbv x.csv --caution-lower 1 --caution-upper 0.5
expect_grep "$WORK/err" "--caution-lower must be below --caution-upper"
expect_status 2 -- "$LHDOPT" wbv a.csv b.csv
expect_grep "$WORK/err" "more than one input file"

# ---- a good log --------------------------------------------------------------------------
# Oracle: ISO 2631-1 Table 3 factors Wk(8 Hz) = 1.036, Wd(2 Hz) = 0.890, Wd(1 Hz) = 1.011, so
# a_wz = 1.036/sqrt2 = 0.73256, a_wx = 0.5 * 0.890/sqrt2 = 0.31466, a_wy = 0.3 * 1.011/sqrt2 =
# 0.21447; unweighted z r.m.s. sqrt(9.81^2 + 1/2) = 9.83545. With --hours 8, A(8) = the highest
# of 1.4 a_wx = 0.4405 and a_wz: z, 0.7326 -> action exceeded, limit not, hours to the action
# value 8 (0.5/0.73256)^2 = 3.727 h, caution zone "within" 0.45-0.90.
gen 500 60 "t,ax,ay,az" > "$WORK/good.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --format json --hours 8
cp "$WORK/out" "$WORK/good.json"
J="$WORK/good.json"
for key in '"axes": {' '"x": {' '"y": {' '"z": {' '"weighting": "Wd"' '"weighting": "Wk"' \
  '"k": 1.4' '"k": 1,' '"rms":' '"weighted_rms":' '"peak":' '"crest_factor":' '"vdv":' '"mtvv":' \
  '"vector_sum":' '"a8":' '"vdv8":' '"a8_axis": "z"' '"a8_action_exceeded": true' \
  '"a8_limit_exceeded": false' '"vdv_action_exceeded": true' '"vdv_limit_exceeded": false' \
  '"a8_zone": "within"' \
  '"samples": 30000' '"rate_hz": 500'; do
  expect_grep "$J" "$key"
done
expect_near "z weighted_rms" "$(jnum weighted_rms 3 "$J")" 0.73256 0.003
expect_near "x weighted_rms" "$(jnum weighted_rms 1 "$J")" 0.31466 0.005
expect_near "y weighted_rms" "$(jnum weighted_rms 2 "$J")" 0.21447 0.01
expect_near "z rms" "$(jnum rms 3 "$J")" 9.83545 1e-6
expect_near "x rms" "$(jnum rms 1 "$J")" 0.3535534 1e-6
expect_near "a8" "$(jnum a8 4 "$J")" 0.73256 0.003
expect_near "hours to action" "$(jnum hours_to_a8_action 1 "$J")" 3.727 0.006
# z VDV of a steady sine, 60 s: a_w sqrt2 (3 T / 8)^(1/4) = 1.036 (22.5)^(1/4) = 2.2578; VDV(8)
# scales by (8 h / 60 s)^(1/4) to 10.57 > 9.1 (action exceeded), < 21. ("vdv" occurrence 1 is
# the units entry.)
expect_near "z vdv" "$(jnum vdv 4 "$J")" 2.2578 0.003
expect_near "vdv8" "$(jnum vdv8 4 "$J")" "$(awk 'BEGIN { print 2.2578 * (28800 / 60) ^ 0.25 }')" 0.003

# default exposure = measured duration (60 s): A(8) = a_wz sqrt(60 / 28800)
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --format json
expect_near "a8 (60 s)" "$(jnum a8 4 "$WORK/out")" "$(awk 'BEGIN { print 0.73256 * sqrt(60 / 28800) }')" 0.003
expect_grep "$WORK/out" '"a8_action_exceeded": false'

# table format
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8
for key in "30000 samples at 500 Hz" "A(8)   0.73" "EU 2002/44/EC" "caution zone: A(8) within" \
  "Wk" "Wd" "comfort"; do
  expect_grep "$WORK/out" "$key"
done

# columns in another order, an extra column: same answer
gen 500 60 "az,temp,t,ay,ax" > "$WORK/reordered.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/reordered.csv" --format json --hours 8
expect_near "a8 reordered" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-12
# no t column, --rate given; a t column is ignored with --rate
gen 500 60 "ax,ay,az" > "$WORK/not.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/not.csv" --rate 500 --format json --hours 8
expect_near "a8 --rate" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-12
# custom caution bounds move the zone verdict
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8 --format json --caution-lower 0.2 --caution-upper 0.6
expect_grep "$WORK/out" '"a8_zone": "above"'
expect_grep "$WORK/out" '"a8_upper": 0.6'

# ---- input errors ------------------------------------------------------------------------
expect_input_error "$WORK/nonexistent.csv" "nonexistent.csv: error: cannot open"
B="$WORK/bad"
mkdir -p "$B"
: > "$B/empty.csv"
expect_input_error "$B/empty.csv" "empty.csv:1:1: error: no header row"
echo "t,ax,ay,az" > "$B/header_only.csv"
expect_input_error "$B/header_only.csv" "header_only.csv:2:1: error: no data rows"
printf 't,ax,ay,az\n0,0,0,9.81\n' > "$B/one_row.csv"
expect_input_error "$B/one_row.csv" "one_row.csv:3:1: error: only one data row"
gen 500 1 "t,ax,az" > "$B/missing_col.csv"
expect_input_error "$B/missing_col.csv" "missing_col.csv:1:1: error: missing column 'ay'"
gen 500 2 "ax,ay,az" > "$B/no_t.csv"
expect_input_error "$B/no_t.csv" "no_t.csv:1:1: error: missing column 't'"
printf 't,ax,ay,ax\n' > "$B/dup.csv"
expect_input_error "$B/dup.csv" "dup.csv:1:9: error: duplicate column 'ax'"
printf '# seat pad log\nt,ax,ay,az\n0.000,0.1,0.1,9.81\n0.002,0.1,0.1,9.81\n0.004,0.1,abc,9.81\n' > "$B/cell.csv"
expect_input_error "$B/cell.csv" "cell.csv:5:11: error: column 'ay': not a number: 'abc'"
printf 't,ax,ay,az\n0.000,0.1,0.1,9.81\n0.002,nan,0.1,9.81\n' > "$B/nan.csv"
expect_input_error "$B/nan.csv" "nan.csv:3:7: error: column 'ax': not a finite number: 'nan'"
printf 't,ax,ay,az\n0.000,0.1,0.1,9.81\n0.002,0.1,0.1,9.81\n0.004,0.1,0.1,\n' > "$B/empty_cell.csv"
expect_input_error "$B/empty_cell.csv" "empty_cell.csv:4:15: error: column 'az': empty cell"
printf 't,ax,ay,az\n0.000,0.1,0.1,9.81\n0.002,0.1,0.1\n' > "$B/short_row.csv"
expect_input_error "$B/short_row.csv" "short_row.csv:3:14: error: row has 3 cells, the header has 4"
printf 't,ax,ay,az\n0.000,0.1,0.1,9.81\n0.002,0.1,0.1,9.81\n0.004,0.1,0.1,9.81\n0.003,0.1,0.1,9.81\n' > "$B/backwards.csv"
expect_input_error "$B/backwards.csv" "backwards.csv:5:1: error: column 't': time not increasing: 0.003 s after 0.004 s"
printf 't,ax,ay,az\n0.000,0.1,0.1,9.81\n0.000,0.1,0.1,9.81\n' > "$B/repeat.csv"
expect_input_error "$B/repeat.csv" "repeat.csv:3:1: error: column 't': time not increasing"
gen 500 2 "t,ax,ay,az" | sed '101d' > "$B/gap.csv"   # drop one sample (t = 0.198 s)
expect_input_error "$B/gap.csv" "gap.csv:101:1: error: column 't': uneven time step 0.004 s"
gen 100 20 "t,ax,ay,az" > "$B/slow.csv"
expect_input_error "$B/slow.csv" "slow.csv:3:1: error: column 't': sample rate 100 Hz (step 0.01 s) is below the minimum 250 Hz"
expect_input_error "$WORK/not.csv" "not.csv: error: sample rate 100 Hz is below the minimum 250 Hz" --rate 100
gen 500 0.5 "t,ax,ay,az" > "$B/short.csv"
expect_input_error "$B/short.csv" "short.csv: error: log too short: 250 samples"


# ---- damaged and unusual files -------------------------------------------------------------
# a NUL byte: an error naming line and column (it once dropped or merged rows, exit 0)
{ printf 't,ax,ay,az\n'; gen 500 2 "t,ax,ay,az" | sed -n '2,500p'; printf '0.998,0.1,0.1\0009.81\n'
  gen 500 4 "t,ax,ay,az" | sed -n '502,2000p'; } > "$B/nul.csv"
expect_input_error "$B/nul.csv" "nul.csv:501:14: error: NUL byte"
# a line of NULs (a logger's padding after a crash) was dropped silently
{ gen 500 2 "t,ax,ay,az" | sed -n '1,300p'; printf '\0\0\0\0\n'; gen 500 2 "t,ax,ay,az" | sed -n '301,$p'; } \
  > "$B/nul_line.csv"
expect_input_error "$B/nul_line.csv" "nul_line.csv:301:1: error: NUL byte"
# /dev/zero fails at once instead of looping forever
if [ -r /dev/zero ]; then
  expect_input_error /dev/zero "/dev/zero:1:1: error: NUL byte" --rate 500
  expect_status 1 -- timeout 10 "$LHDOPT" wbv /dev/zero
fi
printf 'ax,ay,az\n' > "$B/header_rate.csv"
expect_input_error "$B/header_rate.csv" "header_rate.csv:2:1: error: no data rows" --rate 500
# CRLF line ends, no final newline, 70-digit numbers: the same answer as the good log
gen 500 60 "t,ax,ay,az" | sed 's/$/\r/' > "$WORK/crlf.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/crlf.csv" --format json --hours 8
expect_near "a8 crlf" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-12
head -c -1 "$WORK/good.csv" > "$WORK/nofinal.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/nofinal.csv" --format json --hours 8
expect_grep "$WORK/out" '"samples": 30000'
zeros=$(printf '%060d' 0)
awk -F, -v z="$zeros" 'NR == 1 { print; next } { OFS = ","; $4 = $4 z; if ($2 !~ /e/) $2 = $2 z; print }' \
  "$WORK/good.csv" > "$WORK/long_digits.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/long_digits.csv" --format json --hours 8
expect_near "a8 long digits" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-12


# ---- progress ----------------------------------------------------------------------------
# stderr not a terminal: plain lines at most every LHDOPT_PROGRESS_INTERVAL s (default 10, so a
# short run logs nothing); 0 prints one per block of 4096 samples
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv"
if [ -s "$WORK/err" ]; then echo "FAIL: a short run printed progress"; FAILS=$((FAILS + 1)); else
  PASSES=$((PASSES + 1)); fi
LHDOPT_PROGRESS_INTERVAL=0 expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv"
expect_grep "$WORK/err" "lhdopt: wbv: $WORK/good.csv: 4096 samples read (8 s of signal), "
expect_grep "$WORK/err" "lhdopt: wbv: $WORK/good.csv: 30000 samples read (60 s of signal), "
if [ "$(grep -c 'samples read' "$WORK/err")" = 8 ] && ! grep -q $'\r' "$WORK/err"; then
  PASSES=$((PASSES + 1)); else echo "FAIL: want 8 plain progress lines"; head -3 "$WORK/err"; FAILS=$((FAILS + 1)); fi

finish
