/* The readers of a run's files (reports/lhd_report_data.h): CSV with quoting, CRLF, empty cells
 * and lines, extra columns found by name, malformed rows located; JSON paths into mappings and
 * sequences, text kept as written. Also the figure writer (reports/lhd_plot.h): PNG and SVG
 * files with their signatures, and a figure with nothing to draw refused. The expected values
 * are those written into the inputs by hand. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_plot.h"
#include "lhd_report_data.h"
#include "test_helpers.h"

static lhd_csv_table parse_ok(const char *text) {
  lhd_csv_table t;
  lhd_diag d = {0};
  int status = lhd_csv_table_parse(text, strlen(text), "t.csv", &t, &d);
  if (status) print_error("%s\n", d.text);
  assert_int_equal(status, LHD_OK);
  return t;
}

static void test_csv_quoting(void **state) {
  (void)state;
  lhd_csv_table t = parse_ok("option,a8_m_per_s2,reason\r\n"
                             "\"mechanical, 2.2 Hz\",0.8748565527485745,\r\n"
                             "\r\n"
                             "\"say \"\"hi\"\"\",,\"two\nlines\"\n"
                             "plain,1e-3,x");
  assert_int_equal(t.n_columns, 3);
  assert_int_equal(t.n_rows, 3);
  assert_string_equal(t.names[1], "a8_m_per_s2");
  assert_string_equal(lhd_csv_table_cell(&t, 0, 0), "mechanical, 2.2 Hz");
  assert_string_equal(lhd_csv_table_cell(&t, 0, 1), "0.8748565527485745"); /* as written */
  assert_string_equal(lhd_csv_table_cell(&t, 0, 2), "");
  assert_string_equal(lhd_csv_table_cell(&t, 1, 0), "say \"hi\"");
  assert_string_equal(lhd_csv_table_cell(&t, 1, 2), "two\nlines");
  assert_true(isnan(lhd_csv_table_number(&t, 1, 1))); /* empty: not computed */
  assert_true(lhd_csv_table_number(&t, 2, 1) == 1e-3);
  assert_true(isnan(lhd_csv_table_number(&t, 2, 2)));  /* not a number */
  assert_int_equal(lhd_csv_table_column(&t, "reason"), 2);
  assert_int_equal(lhd_csv_table_column(&t, "missing"), -1);
  assert_string_equal(lhd_csv_table_cell(&t, 0, -1), "");
  assert_string_equal(lhd_csv_table_cell(&t, 9, 0), "");
  double *v = lhd_csv_table_numbers(&t, 1);
  assert_non_null(v);
  assert_true(v[0] == 0.8748565527485745 && isnan(v[1]) && v[2] == 1e-3);
  free(v);
  lhd_csv_table_free(&t);
  lhd_csv_table_free(&t); /* zeroed: safe */
  lhd_csv_table_free(NULL);
}

static void test_csv_header_only(void **state) {
  (void)state;
  lhd_csv_table t = parse_ok("a,b\n");
  assert_int_equal(t.n_columns, 2);
  assert_int_equal(t.n_rows, 0);
  assert_null(lhd_csv_table_numbers(&t, 0));
  lhd_csv_table_free(&t);
}

static void check_error(const char *text, const char *message) {
  lhd_csv_table t;
  lhd_diag d = {0};
  assert_int_equal(lhd_csv_table_parse(text, strlen(text), "t.csv", &t, &d), LHD_EPARSE);
  assert_string_equal(d.text, message);
  assert_int_equal(t.n_columns, 0);
  assert_null(t.names);
}

static void test_csv_errors(void **state) {
  (void)state;
  check_error("a,b,c\n1,2,3\n4,5\n", "t.csv:3:1: error: 2 fields, the header has 3");
  check_error("a,b\n1,2,3\n", "t.csv:2:1: error: 3 fields, the header has 2");
  check_error("a,b\n\"1,2\n", "t.csv:2:1: error: unterminated quoted field");
  check_error("a,b\n\"1\"x,2\n", "t.csv:2:4: error: text after a quoted field");
  check_error("", "t.csv:1:1: error: no header row");
  lhd_csv_table t;
  lhd_diag d = {0};
  assert_int_equal(lhd_csv_table_read("/nonexistent/x.csv", &t, &d), LHD_EIO);
  assert_non_null(strstr(d.text, "/nonexistent/x.csv: error: cannot read"));
}

static void test_json(void **state) {
  (void)state;
  char path[512];
  snprintf(path, sizeof path, "%s", LHD_TEST_SCRATCH);
  mkdir(path, 0755);
  snprintf(path, sizeof path, "%s/s.json", LHD_TEST_SCRATCH);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("{\"study\": \"default\", \"a8_m_per_s2\": 0.8745166825617237, \"n\": 7,\n"
        " \"eu\": {\"action_exceeded\": true, \"hours\": null},\n"
        " \"scenarios\": [{\"scenario\": \"haul\", \"speed_kmh\": 10}, {\"scenario\": \"ret\"}]}\n",
        f);
  fclose(f);
  lhd_json_doc *doc;
  lhd_diag d = {0};
  assert_int_equal(lhd_json_doc_read(path, &doc, &d), LHD_OK);
  assert_string_equal(lhd_json_doc_text(doc, "/a8_m_per_s2"), "0.8745166825617237");
  assert_true(lhd_json_doc_number(doc, "/a8_m_per_s2") == 0.8745166825617237);
  assert_true(lhd_json_doc_number(doc, "/n") == 7);
  assert_string_equal(lhd_json_doc_text(doc, "/eu/action_exceeded"), "true");
  assert_null(lhd_json_doc_text(doc, "/eu/hours")); /* null: nothing to show */
  assert_true(lhd_json_doc_has(doc, "/eu/hours"));
  assert_true(isnan(lhd_json_doc_number(doc, "/eu/hours")));
  assert_true(isnan(lhd_json_doc_number(doc, "/study")));
  assert_null(lhd_json_doc_text(doc, "/eu"));     /* a mapping is no scalar */
  assert_null(lhd_json_doc_text(doc, "/nothing"));
  assert_false(lhd_json_doc_has(doc, "/nothing"));
  assert_int_equal(lhd_json_doc_count(doc, "/scenarios"), 2);
  assert_int_equal(lhd_json_doc_count(doc, "/eu"), 2);
  assert_int_equal(lhd_json_doc_count(doc, "/study"), 0);
  assert_int_equal(lhd_json_doc_count(doc, "/"), 5);
  assert_string_equal(lhd_json_doc_key(doc, "/", 1), "a8_m_per_s2");
  assert_null(lhd_json_doc_key(doc, "/", 5));
  assert_string_equal(lhd_json_doc_text(doc, "/scenarios/1/scenario"), "ret");
  assert_true(lhd_json_doc_number(doc, "/scenarios/0/speed_kmh") == 10);
  lhd_json_doc_free(doc);
  lhd_json_doc_free(NULL);
  f = fopen(path, "w");
  fputs("{\"a\": [1, 2}\n", f);
  fclose(f);
  assert_int_equal(lhd_json_doc_read(path, &doc, &d), LHD_EPARSE);
  assert_null(doc);
  assert_non_null(strstr(d.text, "s.json:1:"));
  assert_non_null(strstr(d.text, ": error: "));
}

static int file_starts(const char *path, const char *head, size_t n) {
  char buf[256] = {0};
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  size_t got = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  return got >= n && (memcmp(buf, head, n) == 0 || strstr(buf, head) != NULL);
}

static void test_plot_files(void **state) {
  (void)state;
  char png[512], svg[512];
  mkdir(LHD_TEST_SCRATCH, 0755);
  snprintf(png, sizeof png, "%s/f.png", LHD_TEST_SCRATCH);
  snprintf(svg, sizeof svg, "%s/f.svg", LHD_TEST_SCRATCH);
  lhd_plot *p;
  assert_int_equal(lhd_plot_create("T #1", "frequency, Hz", "PSD, (m/s²)²/Hz", &p), LHD_OK);
  assert_int_equal(lhd_plot_write(p, png, svg, 400, 300), LHD_EINVAL); /* nothing to draw */
  double x[4] = {0.1, 1, 10, 100}, y[4] = {1e-4, NAN, 1e-2, 0};
  lhd_plot_log_axes(p, 1, 1);
  assert_int_equal(lhd_plot_line(p, "a", x, y, 4, 0), LHD_OK);
  assert_int_equal(lhd_plot_hline(p, "limit", 0.5), LHD_OK);
  assert_int_equal(lhd_plot_hline(p, "bad", NAN), LHD_EINVAL);
  static const char *const cats[] = {"a", "b"};
  assert_int_equal(lhd_plot_categories(p, cats, 2), LHD_EINVAL); /* not after series */
  assert_int_equal(lhd_plot_write(p, png, svg, 400, 300), LHD_OK);
  assert_true(file_starts(png, "\x89PNG\r\n\x1a\n", 8));
  assert_true(file_starts(svg, "<svg", 4));
  lhd_plot_free(p);
  assert_int_equal(lhd_plot_create("bars", "x", "y", &p), LHD_OK);
  assert_int_equal(lhd_plot_categories(p, cats, 2), LHD_OK);
  double v[2] = {1, 2}, lo[2] = {0.5, 1.5}, hi[2] = {1.5, 2.5};
  assert_int_equal(lhd_plot_bars(p, "v", v, lo, hi, 2), LHD_OK);
  assert_int_equal(lhd_plot_bars(p, "v", v, lo, NULL, 2), LHD_EINVAL);
  assert_int_equal(lhd_plot_bars(p, "v", v, NULL, NULL, 3), LHD_EINVAL);
  assert_int_equal(lhd_plot_write(p, png, NULL, 400, 300), LHD_OK);
  assert_int_equal(lhd_plot_write(p, "/nonexistent/dir/f.png", NULL, 400, 300), LHD_EIO);
  lhd_plot_free(p);
  lhd_plot_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_csv_quoting), cmocka_unit_test(test_csv_header_only),
      cmocka_unit_test(test_csv_errors),  cmocka_unit_test(test_json),
      cmocka_unit_test(test_plot_files),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
