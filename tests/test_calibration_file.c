/* The `calibration` section (studies/calibration_file.c): the values and defaults it reads, the
 * log it loads (rate, duration, band powers of a known sine), and each kind of error with its
 * file:line:col and key - a parameter the vehicle does not have, a scenario or body the study
 * does not have, a log too short or too slowly sampled for its bands, a broken log (located in
 * the log itself), an aw without sd. The expected column is where the token stands in the text
 * the test wrote. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_calibration_file.h"
#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

static lhd_study study;

static int setup(void **state) {
  (void)state;
  char text[2048], vpath[1024];
  lhd_diag d = {0};
  if (enter_scratch_dir()) return -1;
  snprintf(text, sizeof text,
           "name: s\nvehicle: %s\nensemble:\n  scenarios:\n"
           "    - {name: haul, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2}\n",
           bundled_vehicle("r1700g.yaml", vpath, sizeof vpath));
  write_text_file("study.yaml", text);
  return lhd_study_file_load("study.yaml", &study, &d) ? -1 : 0;
}

static int teardown(void **state) {
  (void)state;
  lhd_study_free(&study);
  return 0;
}

/* A log of `seconds` at `rate`: z = 0.5 sin(2 pi 4 t), x and y small sines. */
static void write_log(const char *path, double rate, double seconds) {
  FILE *f = fopen(path, "w");
  fprintf(f, "t,ax,ay,az\n");
  for (size_t i = 0; i < (size_t)(rate * seconds); i++) {
    double t = (double)i / rate;
    fprintf(f, "%.6f,%.9g,%.9g,%.9g\n", t, 0.1 * sin(2 * LHD_PI * 1.0 * t),
            0.05 * sin(2 * LHD_PI * 2.0 * t), 9.81 + 0.5 * sin(2 * LHD_PI * 4.0 * t));
  }
  fclose(f);
}

/* Lines 1-2 of every file; the targets follow from line 3. */
#define HEAD "calibration:\n  parameters: [{param: road.class_offset, lower: -2, upper: 2}]\n"

static int load(const char *text, lhd_calibration *c, lhd_diag *d) {
  write_text_file("cal.yaml", text);
  return lhd_calibration_file_load("cal.yaml", &study, c, d);
}

/* The error is at `line`, at the column where `token` stands on that line of `text`. */
static void expect_error(const char *text, int line, const char *token, const char *message,
                         const char *key) {
  lhd_calibration *c = malloc(sizeof *c);
  lhd_diag d = {0};
  assert_int_equal(load(text, c, &d), LHD_EPARSE);
  const char *p = text;
  for (int l = 1; l < line; l++) p = strchr(p, '\n') + 1;
  const char *at = strstr(p, token);
  assert_non_null(at);
  char where[64];
  snprintf(where, sizeof where, "cal.yaml:%d:%d: error: ", line, (int)(at - p) + 1);
  if (strncmp(d.text, where, strlen(where)) || !strstr(d.text, message) ||
      (key && !strstr(d.text, key)))
    fail_msg("got '%s', want '%s...%s... (key %s)'", d.text, where, message, key ? key : "");
  free(c);
}

static void test_values(void **state) {
  (void)state;
  write_log("good.csv", 250, 60);
  lhd_calibration *c = malloc(sizeof *c);
  lhd_diag d = {0};
  int rc = load("calibration:\n"
                "  parameters:\n"
                "    - {param: road.class_offset, lower: -2, upper: 2}\n"
                "    - {param: seat.cz, lower: 200, upper: 5000, scale: log}\n"
                "  targets:\n"
                "    - {scenario: haul, log: good.csv}\n"
                "    - {scenario: haul, log: good.csv, point: {body: cab, point: [-2.4, 0.55, "
                "1.25]}, bands: [1, 10], axes: [z]}\n"
                "    - {scenario: haul, aw: {x: 0.6, z: 0.9}, sd: {x: 0.1, z: 0.2}}\n",
                c, &d);
  if (rc) fail_msg("%s", d.text);
  assert_int_equal(c->problem.n_vars, 2);
  assert_int_equal(c->problem.vars[0].scale, LHD_SCALE_LINEAR);
  assert_int_equal(c->problem.vars[1].scale, LHD_SCALE_LOG);
  assert_int_equal(c->starts, 3);
  assert_int_equal(c->seed, 1);
  assert_int_equal(c->max_iterations, 50);
  assert_int_equal(c->n_targets, 3);
  const lhd_calibration_target *t = &c->targets[0];
  assert_int_equal(t->kind, LHD_CALIBRATION_LOG);
  assert_int_equal(t->point_body, -1);
  assert_close(t->rate_hz, 250, 1e-9);
  assert_int_equal(t->samples, 15000);
  assert_close(t->duration_s, 60, 1e-12);
  assert_int_equal(t->n_bands, 23);
  /* the 4 Hz sine (band n = -24, 3.98 Hz) holds 0.5^2 / 2 of z's power */
  assert_close(t->power[2][9], 0.125, 1e-3);
  assert_true(t->axis_used[0] && t->axis_used[1] && t->axis_used[2]);
  t = &c->targets[1];
  assert_int_equal(t->point_body, lhd_vehicle_body_index(&study.vehicle, "cab"));
  assert_close(t->point_m[2], 1.25, 1e-15);
  assert_int_equal(t->n_bands, 11);
  assert_true(!t->axis_used[0] && !t->axis_used[1] && t->axis_used[2]);
  t = &c->targets[2];
  assert_int_equal(t->kind, LHD_CALIBRATION_AW);
  assert_true(t->axis_used[0] && !t->axis_used[1] && t->axis_used[2]);
  assert_close(t->aw_m_s2[2], 0.9, 1e-15);
  assert_close(t->sd_m_s2[0], 0.1, 1e-15);
  free(c);
}

static void test_errors(void **state) {
  (void)state;
  write_log("good.csv", 250, 60);
  write_log("short.csv", 250, 30);
  expect_error("calibration:\n  parameters: [{param: seat.kq, lower: 1, upper: 2}]\n"
               "  targets: [{scenario: haul, log: good.csv}]\n",
               2, "seat.kq", "vehicle r1700g has no parameter 'seat.kq'",
               "calibration.parameters[0].param");
  expect_error(HEAD "  targets: [{scenario: dig, log: good.csv}]\n", 3, "dig",
               "the study has no scenario 'dig'", "calibration.targets[0].scenario");
  expect_error(HEAD "  targets:\n    - {scenario: haul, log: good.csv, point: {body: boom, "
                    "point: [0, 0, 1]}}\n",
               4, "boom", "vehicle r1700g has no body 'boom'", "point.body");
  expect_error(HEAD "  targets: [{scenario: haul, log: short.csv}]\n", 3, "short.csv",
               "the 0.501 Hz band needs a log of at least 43.2 s (this one has 30 s)",
               "calibration.targets[0].log");
  expect_error(HEAD "  targets: [{scenario: haul, log: good.csv, bands: [0.5, 125]}]\n", 3,
               "good.csv", "above the Nyquist frequency 125 Hz", "calibration.targets[0].log");
  expect_error(HEAD "  targets: [{scenario: haul, aw: {z: 0.9}}]\n", 3, "aw:",
               "aw needs its standard deviations sd", "calibration.targets[0].aw");
  expect_error(HEAD "  targets: [{scenario: haul, log: none.csv}]\n", 3, "none.csv",
               "cannot use log", "calibration.targets[0].log");
  /* a broken log is reported where it is broken */
  write_text_file("bad.csv", "t,ax,ay,az\n0,0,0,1\n0.004,0,zero,1\n");
  lhd_calibration *c = malloc(sizeof *c);
  lhd_diag d = {0};
  assert_int_equal(load(HEAD "  targets: [{scenario: haul, log: bad.csv}]\n", c, &d),
                   LHD_EPARSE);
  assert_non_null(strstr(d.text, "bad.csv:3:"));
  free(c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_values),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
