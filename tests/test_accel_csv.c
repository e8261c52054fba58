/* The accelerometer CSV reader: line handling (CRLF, no final newline, lines longer than any
 * buffer, rows across the reader's 64 KiB input blocks), numbers of any length, and every
 * input error with its line:col - empty and header-only files, NUL bytes (which once dropped
 * or merged rows silently, and made /dev/zero loop forever), over-long lines, bad cells; units
 * in the header or the options, the three separators, missing samples interpolated (against the
 * straight line by hand) or split into segments, and the day's task file. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "lhd_accel_csv.h"
#include "lhd_error.h"
#include "test_helpers.h"

#define MAXN 64

static const lhd_accel_csv_options from_t = {0.0, 0.0};
static const lhd_accel_csv_options at_500 = {500.0, 0.0};

/* Write n bytes (NULs allowed) to path. */
static const char *write_bytes(const char *path, const char *bytes, size_t n) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(bytes, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
  return path;
}

typedef struct {
  double ax[MAXN], ay[MAXN], az[MAXN];
  size_t n;
} samples;

/* Read the whole file in calls of `chunk` samples; returns the status of open or read. */
static int read_all(const char *path, const lhd_accel_csv_options *o, size_t chunk, samples *s,
                    lhd_diag *diag) {
  lhd_accel_csv *r = NULL;
  memset(s, 0, sizeof *s);
  int rc = lhd_accel_csv_open(path, o, &r, diag);
  if (rc) {
    assert_null(r);
    return rc;
  }
  for (;;) {
    size_t n = 0, want = MAXN - s->n < chunk ? MAXN - s->n : chunk;
    assert_true(want > 0);
    rc = lhd_accel_csv_read(r, s->ax + s->n, s->ay + s->n, s->az + s->n, want, &n, diag);
    s->n += n;
    if (rc || n == 0) break;
  }
  if (!rc) assert_int_equal(lhd_accel_csv_rows(r), s->n);
  lhd_accel_csv_close(r);
  return rc;
}

/* Read the whole file as `reading` says, segment of every sample into seg (may be NULL). */
static int read_with(const char *path, const lhd_accel_csv_options *o,
                     const lhd_accel_csv_reading *reading, size_t chunk, samples *s,
                     size_t *seg, lhd_accel_csv_gaps_seen *gaps, lhd_diag *diag) {
  lhd_accel_csv *r = NULL;
  memset(s, 0, sizeof *s);
  int rc = lhd_accel_csv_open_with(path, o, reading, &r, diag);
  if (rc) return rc;
  for (;;) {
    size_t n = 0, want = MAXN - s->n < chunk ? MAXN - s->n : chunk;
    assert_true(want > 0);
    rc = lhd_accel_csv_read(r, s->ax + s->n, s->ay + s->n, s->az + s->n, want, &n, diag);
    for (size_t i = 0; seg && i < n; i++) seg[s->n + i] = lhd_accel_csv_segment(r);
    s->n += n;
    if (rc || n == 0) break;
  }
  if (gaps) lhd_accel_csv_gap_info(r, gaps);
  lhd_accel_csv_close(r);
  return rc;
}

/* The file fails with status `want` and a message containing `text`. */
static void expect_error(const char *path, const lhd_accel_csv_options *o, int want,
                         const char *text, size_t line, size_t col) {
  samples s;
  lhd_diag diag;
  memset(&diag, 0, sizeof diag);
  assert_int_equal(read_all(path, o, 5, &s, &diag), want);
  if (!strstr(diag.text, text)) fail_msg("message '%s' lacks '%s'", diag.text, text);
  assert_int_equal(diag.line, line);
  assert_int_equal(diag.column, col);
}

static int setup(void **state) {
  (void)state;
  return enter_scratch_dir();
}

static void good_file(void **state) {
  (void)state;
  write_text_file("good.csv", "# seat pad\n\nt,ax,ay,az\n0,0.5,-1,9.81\n0.002, 1.5 ,2e-3,9.8\n"
                              "0.004,\"x\"0,3,4\n");
  samples s;
  lhd_diag diag;
  /* a quoted cell is not a number (only the header may be quoted) */
  expect_error("good.csv", &from_t, LHD_EPARSE, "good.csv:6:7: error: column 'ax': not a number: "
               "'\"x\"0'", 6, 7);
  write_text_file("good.csv", "# seat pad\n\nt,ax,ay,az\n0,0.5,-1,9.81\n0.002, 1.5 ,2e-3,9.8\n"
                              "0.004,0x1p-2,3,4\n");
  for (size_t chunk = 1; chunk <= 4; chunk++) {
    assert_int_equal(read_all("good.csv", &from_t, chunk, &s, &diag), LHD_OK);
    assert_int_equal(s.n, 3);
    assert_close(s.ax[0], 0.5, 0);
    assert_close(s.ax[1], 1.5, 0);
    assert_close(s.ay[1], 2e-3, 0);
    assert_close(s.ax[2], 0.25, 0);
    assert_close(s.az[2], 4.0, 0);
  }
  lhd_accel_csv *r = NULL;
  assert_int_equal(lhd_accel_csv_open("good.csv", &from_t, &r, NULL), LHD_OK);
  assert_close(lhd_accel_csv_rate(r), 500.0, 1e-12);
  lhd_accel_csv_close(r);
}

static void crlf_and_no_final_newline(void **state) {
  (void)state;
  samples s;
  lhd_diag diag;
  write_text_file("crlf.csv", "t,ax,ay,az\r\n0,1,2,3\r\n\r\n0.002,4,5,6\r\n0.004,7,8,9\r\n");
  assert_int_equal(read_all("crlf.csv", &from_t, 8, &s, &diag), LHD_OK);
  assert_int_equal(s.n, 3);
  assert_close(s.az[2], 9.0, 0);
  write_text_file("nofinal.csv", "t,ax,ay,az\n0,1,2,3\n0.002,4,5,6\n0.004,7,8,9.5");
  assert_int_equal(read_all("nofinal.csv", &from_t, 8, &s, &diag), LHD_OK);
  assert_int_equal(s.n, 3);
  assert_close(s.az[2], 9.5, 0);
  write_text_file("nofinal_crlf.csv", "t,ax,ay,az\r\n0,1,2,3\r\n0.002,4,5,6\r\n0.004,7,8,9.5\r");
  assert_int_equal(read_all("nofinal_crlf.csv", &from_t, 8, &s, &diag), LHD_OK);
  assert_int_equal(s.n, 3);
  assert_close(s.az[2], 9.5, 0);
  /* a CRLF row with a bad last cell still names the right column */
  write_text_file("crlf_bad.csv", "t,ax,ay,az\r\n0,1,2,3\r\n0.002,4,5,x\r\n");
  expect_error("crlf_bad.csv", &from_t, LHD_EPARSE, "crlf_bad.csv:3:11: error: column 'az': "
               "not a number: 'x'", 3, 11);
}

static void empty_and_header_only(void **state) {
  (void)state;
  write_text_file("empty.csv", "");
  expect_error("empty.csv", &from_t, LHD_EPARSE, "empty.csv:1:1: error: no header row (empty "
               "file)", 1, 1);
  write_text_file("comments.csv", "# only\n\n# comments\n");
  expect_error("comments.csv", &from_t, LHD_EPARSE, "comments.csv:4:1: error: no header row "
               "(only blank or comment lines)", 4, 1);
  write_text_file("header.csv", "t,ax,ay,az\n");
  expect_error("header.csv", &from_t, LHD_EPARSE, "header.csv:2:1: error: no data rows", 2, 1);
  /* with a given rate the header alone opens, and the first read says there are no rows */
  write_text_file("header_rate.csv", "ax,ay,az\n# nothing\n");
  expect_error("header_rate.csv", &at_500, LHD_EPARSE, "header_rate.csv:3:1: error: no data rows",
               3, 1);
  write_text_file("header_nonl.csv", "ax,ay,az");
  expect_error("header_nonl.csv", &at_500, LHD_EPARSE, "header_nonl.csv:2:1: error: no data rows",
               2, 1);
  /* the failure is sticky */
  lhd_accel_csv *r = NULL;
  assert_int_equal(lhd_accel_csv_open("header_rate.csv", &at_500, &r, NULL), LHD_OK);
  double a[4], b[4], c[4];
  size_t n = 9;
  lhd_diag diag;
  assert_int_equal(lhd_accel_csv_read(r, a, b, c, 4, &n, NULL), LHD_EPARSE);
  assert_int_equal(n, 0);
  assert_int_equal(lhd_accel_csv_read(r, a, b, c, 4, &n, &diag), LHD_EPARSE);
  assert_non_null(strstr(diag.text, "header_rate.csv:3:1: error: no data rows"));
  lhd_accel_csv_close(r);
}

static void nul_bytes(void **state) {
  (void)state;
  /* a NUL before the newline once made fgets + strlen merge line 3 with line 4 */
  static const char merged[] = "t,ax,ay,az\n0,1,2,3\n0.002,4,5,6\0junk\n0.004,7,8,9\n0.006,1,1,1\n";
  write_bytes("nul_end.csv", merged, sizeof merged - 1);
  expect_error("nul_end.csv", &from_t, LHD_EPARSE, "nul_end.csv:3:12: error: NUL byte", 3, 12);
  static const char start[] = "t,ax,ay,az\n0,1,2,3\n\0\n0.002,4,5,6\n";
  write_bytes("nul_start.csv", start, sizeof start - 1);
  expect_error("nul_start.csv", &from_t, LHD_EPARSE, "nul_start.csv:3:1: error: NUL byte", 3, 1);
  static const char header[] = "t,ax\0,ay,az\n0,1,2,3\n0.002,4,5,6\n";
  write_bytes("nul_header.csv", header, sizeof header - 1);
  expect_error("nul_header.csv", &from_t, LHD_EPARSE, "nul_header.csv:1:5: error: NUL byte", 1, 5);
  static const char last[] = "ax,ay,az\n1,2,3\n4,5,6\0";
  write_bytes("nul_last.csv", last, sizeof last - 1);
  expect_error("nul_last.csv", &at_500, LHD_EPARSE, "nul_last.csv:3:6: error: NUL byte", 3, 6);
  /* deep in the file, past the first input blocks */
  size_t rows = 20000, cap = 32 * rows + 64, len = 0;
  char *big = malloc(cap);
  assert_non_null(big);
  len += (size_t)snprintf(big + len, cap - len, "ax,ay,az\n");
  for (size_t i = 0; i < rows; i++) len += (size_t)snprintf(big + len, cap - len, "%zu,2,3\n", i);
  big[len - 2] = '\0'; /* the "3" of the last row */
  write_bytes("nul_deep.csv", big, len);
  free(big);
  lhd_accel_csv *r = NULL;
  assert_int_equal(lhd_accel_csv_open("nul_deep.csv", &at_500, &r, NULL), LHD_OK);
  static double a[4096], b[4096], c[4096];
  size_t n, total = 0;
  int rc;
  lhd_diag diag;
  while ((rc = lhd_accel_csv_read(r, a, b, c, 4096, &n, &diag)) == LHD_OK && n > 0) total += n;
  assert_int_equal(rc, LHD_EPARSE);
  total += n;
  assert_int_equal(total, rows - 1);
  char want[64];
  snprintf(want, sizeof want, "nul_deep.csv:%zu:%zu: error: NUL byte", rows + 1,
           strlen("19999,2,") + 1);
  if (!strstr(diag.text, want)) fail_msg("message '%s' lacks '%s'", diag.text, want);
  lhd_accel_csv_close(r);
}

static void on_alarm(int sig) {
  (void)sig;
  static const char msg[] = "dev_zero: the reader did not stop within 10 s\n";
  if (write(2, msg, sizeof msg - 1)) _exit(1);
  _exit(1);
}

static void dev_zero(void **state) {
  (void)state;
  if (access("/dev/zero", R_OK)) skip();
  signal(SIGALRM, on_alarm); /* it used to loop forever */
  alarm(10);
  expect_error("/dev/zero", &from_t, LHD_EPARSE, "/dev/zero:1:1: error: NUL byte", 1, 1);
  expect_error("/dev/zero", &at_500, LHD_EPARSE, "/dev/zero:1:1: error: NUL byte", 1, 1);
  alarm(0);
}

static void long_numbers(void **state) {
  (void)state;
  /* 70 digits: 0.000...01 = 1e-69 and 1234567890 x 7 = 1.23456789e69 (once "not a number") */
  char tiny[80], big[80], text[512];
  snprintf(tiny, sizeof tiny, "0.%069d", 1);
  assert_int_equal(strlen(tiny), 71);
  big[0] = '\0';
  for (int i = 0; i < 7; i++) strcat(big, "1234567890");
  snprintf(text, sizeof text, "t,ax,ay,az\n0,%s,  %s ,1\n0.002,-%s,1,%s\n", tiny, big, big, tiny);
  write_text_file("long.csv", text);
  samples s;
  lhd_diag diag;
  assert_int_equal(read_all("long.csv", &from_t, 8, &s, &diag), LHD_OK);
  assert_int_equal(s.n, 2);
  assert_close(s.ax[0], 1e-69, 1e-15);
  assert_close(s.ay[0], 1.234567890123456789e69, 1e-15);
  assert_close(s.ax[1], -1.234567890123456789e69, 1e-15);
  assert_close(s.az[1], 1e-69, 1e-15);
  /* 70 characters that are not a number: the message quotes the first 40 */
  snprintf(text, sizeof text, "t,ax,ay,az\n0,1,1,1\n0.002,1,%sx,1\n", big);
  write_text_file("long_bad.csv", text);
  char want[128];
  snprintf(want, sizeof want, "long_bad.csv:3:9: error: column 'ay': not a number: '%.40s...'",
           big);
  expect_error("long_bad.csv", &from_t, LHD_EPARSE, want, 3, 9);
  /* too large for a double: not finite */
  write_text_file("huge.csv", "t,ax,ay,az\n0,1,1,1\n0.002,1e999,1,1\n");
  expect_error("huge.csv", &from_t, LHD_EPARSE, "huge.csv:3:7: error: column 'ax': not a finite "
               "number: '1e999'", 3, 7);
}

/* A row with a 300 000-character number (longer than the input block and any line buffer's
 * first size), then rows straddling many 64 KiB block boundaries. */
static void long_lines_and_blocks(void **state) {
  (void)state;
  size_t digits = 300000, rows = 30000, cap = digits + 40 * rows + 256, len = 0;
  char *text = malloc(cap);
  assert_non_null(text);
  len += (size_t)snprintf(text + len, cap - len, "ax,ay,az\n1.");
  memset(text + len, '0', digits);
  len += digits;
  len += (size_t)snprintf(text + len, cap - len, "25,2,3\n");
  for (size_t i = 1; i < rows; i++)
    len += (size_t)snprintf(text + len, cap - len, "%zu.5,%zu,-%zu\r\n", i, 2 * i, i);
  write_bytes("long_line.csv", text, len);
  lhd_accel_csv *r = NULL;
  lhd_diag diag;
  assert_int_equal(lhd_accel_csv_open("long_line.csv", &at_500, &r, &diag), LHD_OK);
  static double a[1000], b[1000], c[1000];
  size_t n, total = 0;
  int rc, ok = 1;
  while ((rc = lhd_accel_csv_read(r, a, b, c, 1000, &n, &diag)) == LHD_OK && n > 0) {
    for (size_t k = 0; k < n; k++) {
      size_t i = total + k;
      double want_a = i == 0 ? 1.0 : (double)i + 0.5, want_b = i == 0 ? 2.0 : 2.0 * (double)i;
      double want_c = i == 0 ? 3.0 : -(double)i;
      ok &= a[k] == want_a && b[k] == want_b && c[k] == want_c;
    }
    total += n;
  }
  assert_int_equal(rc, LHD_OK);
  assert_true(ok);
  assert_int_equal(total, rows);
  lhd_accel_csv_close(r);
  free(text);
}

static void line_too_long(void **state) {
  (void)state;
  size_t len = 2u * LHD_ACCEL_CSV_LINE_MAX;
  char *text = malloc(len);
  assert_non_null(text);
  memcpy(text, "ax,ay,az\n1,2,", 13);
  memset(text + 13, '7', len - 13); /* no newline at all: must not swallow memory */
  write_bytes("too_long.csv", text, len);
  free(text);
  char want[96];
  snprintf(want, sizeof want, "too_long.csv:2:%lu: error: line longer than %lu bytes",
           (unsigned long)LHD_ACCEL_CSV_LINE_MAX + 1, (unsigned long)LHD_ACCEL_CSV_LINE_MAX);
  expect_error("too_long.csv", &at_500, LHD_EPARSE, want, 2, LHD_ACCEL_CSV_LINE_MAX + 1);
  /* a header that long fails in open */
  text = malloc(LHD_ACCEL_CSV_LINE_MAX + 16);
  assert_non_null(text);
  memset(text, ' ', LHD_ACCEL_CSV_LINE_MAX + 16);
  write_bytes("too_long_header.csv", text, LHD_ACCEL_CSV_LINE_MAX + 16);
  free(text);
  expect_error("too_long_header.csv", &at_500, LHD_EPARSE, "too_long_header.csv:1:", 1,
               LHD_ACCEL_CSV_LINE_MAX + 1);
  /* exactly the limit is fine */
  len = LHD_ACCEL_CSV_LINE_MAX + 32;
  text = malloc(len);
  assert_non_null(text);
  size_t k = (size_t)snprintf(text, len, "ax,ay,az\n1,2,3");
  memset(text + k, ' ', LHD_ACCEL_CSV_LINE_MAX - 5);
  k += LHD_ACCEL_CSV_LINE_MAX - 5;
  text[k++] = '\n';
  write_bytes("at_limit.csv", text, k);
  free(text);
  samples s;
  lhd_diag diag;
  assert_int_equal(read_all("at_limit.csv", &at_500, 8, &s, &diag), LHD_OK);
  assert_int_equal(s.n, 1);
  assert_close(s.az[0], 3.0, 0);
}

static void cell_errors(void **state) {
  (void)state;
  write_text_file("cells.csv", "t,ax,ay,az\n0,1,1,1\n0.002,1, ,1\n");
  expect_error("cells.csv", &from_t, LHD_EPARSE, "cells.csv:3:10: error: column 'ay': empty cell",
               3, 10);
  write_text_file("cells.csv", "t,ax,ay,az\n0,1,1,1\n0.002,1,1,1,9\n");
  expect_error("cells.csv", &from_t, LHD_EPARSE, "cells.csv:3:14: error: row has 5 cells, the "
               "header has 4", 3, 14);
  write_text_file("cells.csv", "t,ax,ay,az\n0,1,1,1\n0.002,1 2,1,1\n");
  expect_error("cells.csv", &from_t, LHD_EPARSE, "cells.csv:3:7: error: column 'ax': not a "
               "number: '1 2'", 3, 7);
  expect_error("missing.csv", &from_t, LHD_EIO, "missing.csv: error: cannot open", 0, 0);
  expect_error(".", &from_t, LHD_EIO, ".: error: read failed", 0, 0);
}


/* Units: az_g in g, bare names in the options' unit; a contradiction is an error. */
static void units(void **state) {
  (void)state;
  samples s;
  lhd_diag diag;
  const lhd_accel_csv_reading g = {LHD_ACCEL_UNIT_G, LHD_ACCEL_GAPS_ERROR};
  const lhd_accel_csv_reading ms2 = {LHD_ACCEL_UNIT_M_S2, LHD_ACCEL_GAPS_ERROR};
  write_text_file("units.csv", "t_s,AX_G,ay_m_per_s2,az_m_s2\n0,1,2,3\n0.002,0.5,1,1\n");
  assert_int_equal(read_with("units.csv", &from_t, NULL, 4, &s, NULL, NULL, &diag), LHD_OK);
  assert_close(s.ax[0], 9.80665, 1e-15);
  assert_close(s.ax[1], 0.5 * 9.80665, 1e-15);
  assert_close(s.ay[0], 2.0, 0);
  assert_close(s.az[0], 3.0, 0);
  write_text_file("bare.csv", "t,ax,ay,az\n0,1,2,3\n0.002,0.5,1,1\n");
  assert_int_equal(read_with("bare.csv", &from_t, &g, 4, &s, NULL, NULL, &diag), LHD_OK);
  assert_close(s.az[0], 3.0 * 9.80665, 1e-15);
  assert_int_equal(read_with("bare.csv", &from_t, &ms2, 4, &s, NULL, NULL, &diag), LHD_OK);
  assert_close(s.az[0], 3.0, 0);
  assert_int_equal(read_with("units.csv", &from_t, &ms2, 4, &s, NULL, NULL, &diag), LHD_EPARSE);
  assert_non_null(strstr(diag.text, "units.csv:1:5: error: column 'AX_G' is in g but --unit "
                                    "says m/s2"));
  /* a time suffix on an acceleration, or g on the time, names no column */
  write_text_file("odd.csv", "t_g,ax,ay,az\n0,1,2,3\n0.002,0.5,1,1\n");
  expect_error("odd.csv", &from_t, LHD_EPARSE, "missing column 't'", 1, 1);
}

/* ';' and tab separators read the same numbers as ','. */
static void separators(void **state) {
  (void)state;
  samples a, b, c;
  lhd_diag diag;
  write_text_file("comma.csv", "t,ax,ay,az\n0,1,2,3\n0.002,4,5,6\n0.004,7,8,9\n");
  write_text_file("semi.csv", "t;ax;ay;az\n0;1;2;3\n0.002;4;5;6\n0.004;7;8;9\n");
  write_text_file("tab.csv", "t\tax\t ay\taz\n0\t1\t2\t3\n0.002\t4\t5\t6\n0.004\t7\t 8 \t9\n");
  assert_int_equal(read_all("comma.csv", &from_t, 2, &a, &diag), LHD_OK);
  assert_int_equal(read_all("semi.csv", &from_t, 2, &b, &diag), LHD_OK);
  assert_int_equal(read_all("tab.csv", &from_t, 2, &c, &diag), LHD_OK);
  assert_int_equal(a.n, 3);
  assert_int_equal(b.n, 3);
  assert_int_equal(c.n, 3);
  assert_memory_equal(a.ay, b.ay, sizeof a.ay);
  assert_memory_equal(a.az, c.az, sizeof a.az);
  write_text_file("semi_short.csv", "t;ax;ay;az\n0;1;2;3\n0.002;4;5\n");
  expect_error("semi_short.csv", &from_t, LHD_EPARSE, "row has 3 cells, the header has 4", 3, 10);
}

/* Missing samples: a step of three (two samples missing) and an empty cell, interpolated on
 * the straight line between their neighbours, counted; split cuts the log into segments. */
static void gaps(void **state) {
  (void)state;
  samples s;
  size_t seg[MAXN];
  lhd_diag diag;
  lhd_accel_csv_gaps_seen g;
  const lhd_accel_csv_reading interp = {LHD_ACCEL_UNIT_AUTO, LHD_ACCEL_GAPS_INTERPOLATE};
  const lhd_accel_csv_reading split = {LHD_ACCEL_UNIT_AUTO, LHD_ACCEL_GAPS_SPLIT};
  write_text_file("gaps.csv", "t,ax,ay,az\n0,0,0,0\n0.002,1,10,100\n0.008,4,40,400\n"
                              "0.010,,50,500\n0.012,6,60,600\n");
  expect_error("gaps.csv", &from_t, LHD_EPARSE, "uneven time step 0.006 s", 4, 1);
  for (size_t chunk = 1; chunk <= 8; chunk++) {
    assert_int_equal(read_with("gaps.csv", &from_t, &interp, chunk, &s, seg, &g, &diag), LHD_OK);
    assert_int_equal(s.n, 7); /* t = 0 .. 0.012 every 2 ms */
    for (size_t i = 0; i < s.n; i++) {
      assert_close(s.ax[i], (double)i, 1e-12);
      assert_close(s.az[i], 100.0 * (double)i, 1e-12);
      assert_int_equal(seg[i], 0);
    }
    assert_int_equal(g.gaps, 2);
    assert_int_equal(g.missing_samples, 3);
    assert_int_equal(g.first_gap_line, 4);
    assert_int_equal(g.segments, 1);
    assert_int_equal(read_with("gaps.csv", &from_t, &split, chunk, &s, seg, &g, &diag), LHD_OK);
    assert_int_equal(s.n, 4);
    const double want_ax[4] = {0, 1, 4, 6};
    const size_t want_seg[4] = {0, 0, 1, 2};
    for (size_t i = 0; i < 4; i++) {
      assert_close(s.ax[i], want_ax[i], 0);
      assert_int_equal(seg[i], want_seg[i]);
    }
    assert_int_equal(g.segments, 3);
    assert_int_equal(g.missing_samples, 3);
  }
  /* without t: each empty-cell row is one sample; missing at the end are dropped */
  write_text_file("gaps_rate.csv", "ax,ay,az\n0,0,0\n,1,1\n ,2,2\n3,3,3\n4,4,\n");
  assert_int_equal(read_with("gaps_rate.csv", &at_500, &interp, 3, &s, NULL, &g, &diag), LHD_OK);
  assert_int_equal(s.n, 4);
  assert_close(s.ax[1], 1.0, 1e-12);
  assert_close(s.ay[2], 2.0, 1e-12);
  assert_int_equal(g.gaps, 2);
  assert_int_equal(g.missing_samples, 3);
  /* the first two rows fix the step: an empty cell there is an error */
  write_text_file("gap_start.csv", "t,ax,ay,az\n0,0,0,0\n0.002,,1,1\n0.004,2,2,2\n");
  lhd_accel_csv *r = NULL;
  assert_int_equal(lhd_accel_csv_open_with("gap_start.csv", &from_t, &interp, &r, &diag),
                   LHD_EPARSE);
  assert_null(r);
  assert_non_null(strstr(diag.text, "gap_start.csv:3:1: error: an empty cell in the first two"));
}

/* The task file: relative logs resolved against its folder, hours optional, errors located. */
static void task_file(void **state) {
  (void)state;
  assert_int_equal(mkdir("day", 0755) == 0 || access("day", F_OK) == 0, 1);
  write_text_file("day/tasks.yaml", "tasks:\n  - {log: a.csv, hours: 2.5}\n  - log: /abs/b.csv\n");
  lhd_accel_task *t = NULL;
  size_t n = 0;
  lhd_diag diag;
  assert_int_equal(lhd_accel_tasks_load("day/tasks.yaml", &t, &n, &diag), LHD_OK);
  assert_int_equal(n, 2);
  assert_string_equal(t[0].log, "day/a.csv");
  assert_close(t[0].hours, 2.5, 0);
  assert_string_equal(t[1].log, "/abs/b.csv");
  assert_true(t[1].hours == 0.0);
  free(t);
  write_text_file("day/empty.yaml", "tasks: []\n");
  assert_int_equal(lhd_accel_tasks_load("day/empty.yaml", &t, &n, &diag), LHD_EPARSE);
  assert_null(t);
  assert_non_null(strstr(diag.text, "give at least one task"));
  write_text_file("day/neg.yaml", "tasks:\n  - {log: a.csv, hours: -1}\n");
  assert_int_equal(lhd_accel_tasks_load("day/neg.yaml", &t, &n, &diag), LHD_EPARSE);
  assert_non_null(strstr(diag.text, "(key tasks[0].hours)"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(good_file),
      cmocka_unit_test(crlf_and_no_final_newline),
      cmocka_unit_test(empty_and_header_only),
      cmocka_unit_test(nul_bytes),
      cmocka_unit_test(dev_zero),
      cmocka_unit_test(long_numbers),
      cmocka_unit_test(long_lines_and_blocks),
      cmocka_unit_test(line_too_long),
      cmocka_unit_test(cell_errors),
      cmocka_unit_test(units),
      cmocka_unit_test(separators),
      cmocka_unit_test(gaps),
      cmocka_unit_test(task_file),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
