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
  expect_status 1 -- "$LHDOPT" wbv "$file" --hours 1 "$@"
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
# two logs are two tasks; each needs its hours
expect_status 2 -- "$LHDOPT" wbv a.csv b.csv
expect_grep "$WORK/err" "lhdopt: wbv: a.csv: no daily exposure: give a.csv:HOURS"
expect_status 2 -- "$LHDOPT" wbv a.csv:0 --hours 2
expect_grep "$WORK/err" "the hours after ':' want 0 < HOURS <= 24"
expect_status 2 -- "$LHDOPT" wbv a.csv:20 b.csv:5
expect_grep "$WORK/err" "the tasks' hours add up to 25 h, more than a day"
expect_status 2 -- "$LHDOPT" wbv a.csv --hours 2 --unit furlong
expect_grep "$WORK/err" "--unit wants m/s2 or g"
expect_status 2 -- "$LHDOPT" wbv a.csv --hours 2 --gaps ignore
expect_grep "$WORK/err" "--gaps wants interpolate or split"
expect_status 2 -- "$LHDOPT" wbv a.csv --hours 2 --sex other
expect_grep "$WORK/err" "--sex wants male or female, not 'other'"
expect_status 2 -- "$LHDOPT" wbv a.csv --hours 2 --years 2.5
expect_grep "$WORK/err" "--years wants a whole number of years, 1 to 80"
expect_status 2 -- "$LHDOPT" wbv a.csv:1 b.csv:1 --bands
expect_grep "$WORK/err" "--bands takes one log"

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

# no hours: an error, not the log's 60 s taken as the day (that was the old default)
expect_status 2 -- "$LHDOPT" wbv "$WORK/good.csv" --format json
expect_empty "$WORK/out"
expect_grep "$WORK/err" "good.csv: no daily exposure"
# FILE:HOURS is the same as --hours for one log
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv:8" --format json
expect_near "a8 FILE:8" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-12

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
  expect_status 1 -- timeout 10 "$LHDOPT" wbv /dev/zero --hours 1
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

# ---- one-third-octave bands (--bands) ------------------------------------------------------
# the good log's sines (x 0.5 at 2 Hz, y 0.3 at 1 Hz, z 1.0 at 8 Hz) each in its own band with
# r.m.s. A / sqrt 2; the weighted value is A / sqrt 2 times |W| of the analog weighting there
# (Wd at 2 Hz 0.8902, Wk at 8 Hz 1.0363 by the ISO 8041 formulas)
# bandrow AXIS BAND_PREFIX COLUMN FILE: column COLUMN of the row of AXIS whose band starts so
bandrow() {
  awk -F, -v a="$1" -v b="$2" -v c="$3" '$1 == a && index($2, b) == 1 { print $c; exit }' "$4"
}
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8 --bands --out "$WORK/bands"
expect_grep "$WORK/out" "one-third-octave bands"
expect_grep "$WORK/bands/bands.csv" "axis,band_hz,rms_m_per_s2,weighted_rms_m_per_s2"
expect_near "x 2 Hz band" "$(bandrow x 1.99526 3 "$WORK/bands/bands.csv")" 0.35355339 1e-4
expect_near "y 1 Hz band" "$(bandrow y 1 3 "$WORK/bands/bands.csv")" 0.21213203 1e-4
expect_near "z 8 Hz band" "$(bandrow z 7.94328 3 "$WORK/bands/bands.csv")" 0.70710678 1e-4
expect_near "x 2 Hz weighted" "$(bandrow x 1.99526 4 "$WORK/bands/bands.csv")" 0.31473 2e-3
expect_near "z 8 Hz weighted" "$(bandrow z 7.94328 4 "$WORK/bands/bands.csv")" 0.73277 2e-3
if [ "$(wc -l < "$WORK/bands/bands.csv")" = 70 ]; then PASSES=$((PASSES + 1)); else
  echo "FAIL: bands.csv wants 1 + 3 x 23 lines"; FAILS=$((FAILS + 1)); fi
# the same rows under "bands" in JSON, and the rest of the JSON unchanged
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --bands --out "$WORK/bands" --format json --hours 8
expect_grep "$WORK/out" '"bands": ['
expect_grep "$WORK/out" '"band_hz": 7.943282347242'
expect_near "a8 with bands" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-12
# a narrower range; default folder out/<log name>-bands
mkdir -p "$WORK/cwd" && cp "$WORK/good.csv" "$WORK/cwd/"
(cd "$WORK/cwd" && "$LHDOPT" wbv good.csv --hours 8 --bands --band-limits 1,10 > /dev/null)
if [ "$(wc -l < "$WORK/cwd/out/good-bands/bands.csv")" = 34 ]; then PASSES=$((PASSES + 1)); else
  echo "FAIL: --band-limits 1,10 wants 11 bands per axis"; FAILS=$((FAILS + 1)); fi
# a log too short for the 0.5 Hz band: an error, nothing written
gen 500 30 "t,ax,ay,az" > "$WORK/short.csv"
expect_status 1 -- "$LHDOPT" wbv "$WORK/short.csv" --hours 8 --bands --out "$WORK/short_bands"
expect_grep "$WORK/err" "short.csv: error: --bands: the 0.501 Hz band needs a log of at least 43.2 s"
expect_no_file "$WORK/short_bands"
expect_status 0 -- "$LHDOPT" wbv "$WORK/short.csv" --hours 8 --bands --band-limits 1,80 --out "$WORK/short_bands"
expect_status 2 -- "$LHDOPT" wbv "$WORK/good.csv" --out "$WORK/x"
expect_grep "$WORK/err" "--out goes with --bands"
expect_status 2 -- "$LHDOPT" wbv "$WORK/good.csv" --bands --band-limits 10
expect_grep "$WORK/err" "--band-limits wants LO,HI"


# ---- the day's tasks, units, separators, gaps, ISO 2631-5 -------------------------------------
# a second task: the good log's accelerations times 1.5 (gravity included, it is weighted out)
awk -F, 'NR == 1 { print; next } { printf "%s,%.9g,%.9g,%.9g\n", $1, 1.5 * $2, 1.5 * $3, 1.5 * $4 }' \
  "$WORK/good.csv" > "$WORK/rough.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv:2.5" "$WORK/rough.csv:4" --format json
cp "$WORK/out" "$WORK/day.json"
# by hand from each task's own metrics: A(8)_j = k_j sqrt(sum a_ij^2 T_i / 8 h), VDV(8)_j =
# k_j (sum (VDV_ij (T_i / T_meas,i)^1/4)^4)^1/4, the day's values those of the highest axis; the
# partial values of each task alone; ISO 2631-5 Dzd = (sum Dz_i^6 T_i / T_meas,i)^1/6 and Annex C
# (male, 20, 40 years, 240 days: Sd = 0.029 Dzd, R = (sum_i (Sd N^1/6 / (6.75 - 0.052 (20 + i)
# - 0.029 9.81))^6)^1/6 over i = 0..39, P = 1 - exp(-(R / 1.613)^2.799))
python3 - "$WORK/day.json" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: multi-task by hand"; FAILS=$((FAILS + 1)); }
import json, math, sys
d = json.load(open(sys.argv[1]))
tasks = d["tasks"]
assert len(tasks) == 2 and "axes" not in d and "input" not in d
close = lambda a, b, t=1e-9: abs(a - b) <= t * abs(b)
a8, vdv = {}, {}
for ax in "xyz":
    k = tasks[0]["axes"][ax]["k"]
    s2 = sum(t["axes"][ax]["weighted_rms"] ** 2 * t["exposure_hours"] * 3600 for t in tasks)
    a8[ax] = k * math.sqrt(s2 / 28800)
    v4 = sum((t["axes"][ax]["vdv"] * (t["exposure_hours"] * 3600 / t["input"]["duration_s"]) ** 0.25) ** 4
             for t in tasks)
    vdv[ax] = k * v4 ** 0.25
    for t in tasks:
        part = k * t["axes"][ax]["weighted_rms"] * math.sqrt(t["exposure_hours"] * 3600 / 28800)
        assert close(t["axes"][ax]["a8"], part), (ax, t["axes"][ax]["a8"], part)
hi = max(a8, key=a8.get)
assert d["a8_axis"] == hi and close(d["a8"], a8[hi]), (d["a8"], a8)
assert close(d["vdv8"], max(vdv.values())), (d["vdv8"], vdv)
assert close(d["exposure_hours"], 6.5)
iso = d["iso2631_5"]
dzd = sum(t["iso2631_5"]["dz_m_per_s2"] ** 6 * t["exposure_hours"] * 3600 / t["iso2631_5"]["measured_s"]
          for t in tasks) ** (1 / 6)
assert close(iso["dzd_m_per_s2"], dzd), (iso["dzd_m_per_s2"], dzd)
sd = 0.029 * dzd
assert close(iso["sd_mpa"], sd)
r = sum((sd * 240 ** (1 / 6) / (6.75 - 0.052 * (20 + i) - 0.029 * 9.81)) ** 6 for i in range(40)) ** (1 / 6)
assert close(iso["r"], r) and close(iso["p_injury"], 1 - math.exp(-(r / 1.613) ** 2.799))
assert iso["sex"] == "male" and iso["years"] == 40 and "not provided" in iso["horizontal"]
PY
# one log: Dzd = Dz (T_d / T_m)^(1/6); the Annex C person from the options
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8 --format json --sex female --start-age 25 \
  --years 10 --days-per-year 200
python3 - "$WORK/out" <<'PY' && PASSES=$((PASSES + 1)) || { echo "FAIL: one-log ISO 2631-5"; FAILS=$((FAILS + 1)); }
import json, math, sys
d = json.load(open(sys.argv[1]))
iso = d["iso2631_5"]
assert abs(iso["dzd_m_per_s2"] / (iso["dz_m_per_s2"] * (28800 / 60) ** (1 / 6)) - 1) < 1e-12
r = sum((0.025 * iso["dzd_m_per_s2"] * 200 ** (1 / 6) / (6.75 - 0.039 * (25 + i) - 0.025 * 9.81)) ** 6
        for i in range(10)) ** (1 / 6)
assert abs(iso["r"] / r - 1) < 1e-12 and iso["sex"] == "female" and iso["r_50"] == 0.87
assert abs(iso["p_injury"] - (1 - math.exp(-(r / 0.959) ** 3.709))) < 1e-12
assert d["tasks"][0]["iso2631_5"]["dz_m_per_s2"] == iso["dz_m_per_s2"] and iso["peaks"] > 0
PY
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8
expect_grep "$WORK/out" "ISO 2631-5:2018 (z; x and y not provided): Dz "
expect_grep "$WORK/out" "Annex C, male from 20 for 40 years at 240 days a year: Sd "
expect_status 2 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8 --start-age 100 --years 80
expect_grep "$WORK/err" "beyond the strength model"

# a task file gives the same day (logs relative to the file's folder); --hours fills a task
# without hours
mkdir -p "$WORK/day"
cp "$WORK/good.csv" "$WORK/rough.csv" "$WORK/day/"
printf 'tasks:\n  - {log: good.csv, hours: 2.5}\n  - {log: rough.csv}\n' > "$WORK/day/tasks.yaml"
expect_status 0 -- "$LHDOPT" wbv --tasks "$WORK/day/tasks.yaml" --hours 4 --format json
expect_near "a8 task file" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$WORK/day.json")" 1e-12
expect_status 2 -- "$LHDOPT" wbv --tasks "$WORK/day/tasks.yaml"
expect_grep "$WORK/err" "rough.csv: no daily exposure"
printf 'tasks:\n  - {log: good.csv, hours: 30}\n' > "$WORK/day/bad.yaml"
expect_status 1 -- "$LHDOPT" wbv --tasks "$WORK/day/bad.yaml"
expect_grep "$WORK/err" "bad.yaml:2:28: error: hours must be at most 24, found 30 (key tasks[0].hours)"
printf 'tasks:\n  - {file: good.csv}\n' > "$WORK/day/bad2.yaml"
expect_status 1 -- "$LHDOPT" wbv --tasks "$WORK/day/bad2.yaml"
expect_grep "$WORK/err" "bad2.yaml:2:"

# units: a log in g (named az_g, or bare names with --unit g) reads as the m/s^2 log
awk -F, 'NR == 1 { print "t,ax_g,ay_g,az_g"; next }
         { printf "%s,%.17g,%.17g,%.17g\n", $1, $2 / 9.80665, $3 / 9.80665, $4 / 9.80665 }' \
  "$WORK/good.csv" > "$WORK/good_g.csv"
sed '1s/.*/t,ax,ay,az/' "$WORK/good_g.csv" > "$WORK/good_bare_g.csv"
sed '1s/.*/t_s,ax_m_per_s2,ay_m_s2,az/' "$WORK/good.csv" > "$WORK/good_named.csv"
for v in "good_g.csv" "good_bare_g.csv --unit g" "good_named.csv --unit m/s2"; do
  set -- $v
  expect_status 0 -- "$LHDOPT" wbv "$WORK/$1" "${@:2}" --hours 8 --format json
  for key in a8 vdv8 dz_m_per_s2; do
    expect_near "$key $v" "$(jnum $key 1 "$WORK/out")" "$(jnum $key 1 "$J")" 1e-9
  done
  expect_near "z rms $v" "$(jnum rms 3 "$WORK/out")" 9.83545 1e-6
done
expect_status 1 -- "$LHDOPT" wbv "$WORK/good_g.csv" --hours 8 --unit m/s2
expect_grep "$WORK/err" "good_g.csv:1:3: error: column 'ax_g' is in g but --unit says m/s2"
# separators: ';' and tab give the same numbers
sed 's/,/;/g' "$WORK/good.csv" > "$WORK/good_semicolon.csv"
tr ',' '\t' < "$WORK/good.csv" > "$WORK/good_tab.csv"
for f in good_semicolon.csv good_tab.csv; do
  expect_status 0 -- "$LHDOPT" wbv "$WORK/$f" --hours 8 --format json
  for key in a8 vdv8 dz_m_per_s2 mtvv; do
    expect_near "$key $f" "$(jnum $key 1 "$WORK/out")" "$(jnum $key 1 "$J")" 1e-12
  done
done
printf 't;ax;ay;az\n0;0.1;0.1;9.81\n0.002;0.1;x;9.81\n' > "$B/semi_bad.csv"
expect_input_error "$B/semi_bad.csv" "semi_bad.csv:3:11: error: column 'ay': not a number: 'x'"

# gaps: one dropped sample (line 101, t = 0.198 s) and one empty cell (line 2001)
gen 500 60 "t,ax,ay,az" | sed '101d' | awk -F, -v OFS=, 'NR == 2000 { $3 = "" } { print }' \
  > "$WORK/gappy.csv"
expect_input_error "$WORK/gappy.csv" "gappy.csv:101:1: error: column 't': uneven time step 0.004 s"
expect_status 0 -- "$LHDOPT" wbv "$WORK/gappy.csv" --hours 8 --gaps interpolate --format json
expect_grep "$WORK/out" '"gaps": 2,'
expect_grep "$WORK/out" '"missing_samples": 2,'
expect_grep "$WORK/out" '"first_gap_line": 101'
expect_grep "$WORK/out" '"samples": 30000'
expect_near "a8 interpolated" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 1e-4
expect_status 0 -- "$LHDOPT" wbv "$WORK/gappy.csv" --hours 8 --gaps split --format json
expect_grep "$WORK/out" '"segments": 3,'
expect_grep "$WORK/out" '"samples": 29998'
expect_near "a8 split" "$(jnum a8 4 "$WORK/out")" "$(jnum a8 4 "$J")" 2e-3
expect_status 0 -- "$LHDOPT" wbv "$WORK/gappy.csv" --hours 8 --gaps split
expect_grep "$WORK/out" "gaps: 2 (2 missing samples, first at line 101), split"
# without a t column each empty-cell row is one missing sample
gen 500 60 "ax,ay,az" | awk -F, -v OFS=, 'NR == 50 || NR == 51 { $1 = "" } { print }' > "$WORK/gappy_rate.csv"
expect_status 0 -- "$LHDOPT" wbv "$WORK/gappy_rate.csv" --rate 500 --hours 8 --gaps interpolate --format json
expect_grep "$WORK/out" '"gaps": 1,'
expect_grep "$WORK/out" '"missing_samples": 2,'
expect_grep "$WORK/out" '"samples": 30000'
# a step that is no whole number of steps stays an error
gen 500 2 "t,ax,ay,az" | awk -F, -v OFS=, 'NR == 101 { $1 = $1 + 0.001 } { print }' > "$B/jitter.csv"
expect_input_error "$B/jitter.csv" "jitter.csv:101:1: error: column 't': uneven time step" --gaps interpolate


# ---- progress ----------------------------------------------------------------------------
# stderr not a terminal: plain lines at most every LHDOPT_PROGRESS_INTERVAL s (default 10, so a
# short run logs nothing); 0 prints one per block of 4096 samples
expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8
if [ -s "$WORK/err" ]; then echo "FAIL: a short run printed progress"; FAILS=$((FAILS + 1)); else
  PASSES=$((PASSES + 1)); fi
LHDOPT_PROGRESS_INTERVAL=0 expect_status 0 -- "$LHDOPT" wbv "$WORK/good.csv" --hours 8
expect_grep "$WORK/err" "lhdopt: wbv: $WORK/good.csv: 4096 samples read (8 s of signal), "
expect_grep "$WORK/err" "lhdopt: wbv: $WORK/good.csv: 30000 samples read (60 s of signal), "
if [ "$(grep -c 'samples read' "$WORK/err")" = 8 ] && ! grep -q $'\r' "$WORK/err"; then
  PASSES=$((PASSES + 1)); else echo "FAIL: want 8 plain progress lines"; head -3 "$WORK/err"; FAILS=$((FAILS + 1)); fi

finish
