/* The calibrate runner (studies/lhd_calibrate_run.h):
 *  - an aw target and one road parameter: the fit recovers the truth, and its standard error is
 *    the closed form sd / (aw ln 2) (aw grows as 2^offset);
 *  - a point target: the predicted band r.m.s. equal lhd_body_response_band at that point;
 *  - synthetic truth: Gaussian seat logs of the quarter car synthesized from its PSD at known
 *    parameters (random-amplitude lines, independent of the runner's band integration), read
 *    through the calibration file; the fit recovers the truth within two of its standard
 *    errors, and the standard errors agree with the spread of the fits over 8 seeds within a
 *    factor of 1.5;
 *  - a cab-mount damping seen only through a frame-level target below the cab modes is flagged
 *    not identifiable, while the road roughness beside it is recovered.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "lhd_body_response.h"
#include "lhd_calibrate_run.h"
#include "lhd_calibration_file.h"
#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_response.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

/* Write study.yaml on a bundled vehicle with one scenario line and load it. */
static void load_study(const char *vehicle_file, const char *scenario, lhd_study *st) {
  char vehicle[1024], text[4096];
  lhd_diag diag = {0};
  assert_int_equal(enter_scratch_dir(), 0);
  snprintf(text, sizeof text,
           "name: cal\nvehicle: %s\nensemble:\n  scenarios:\n    - %s\n",
           bundled_vehicle(vehicle_file, vehicle, sizeof vehicle), scenario);
  write_text_file("study.yaml", text);
  int rc = lhd_study_file_load("study.yaml", st, &diag);
  if (rc) fail_msg("%s", diag.text);
}

/* A problem with one variable per (param, lower, upper, scale). */
static void add_var(lhd_calibration *c, const char *param, double lo, double hi,
                    enum lhd_scale scale) {
  lhd_design_variable *v = &c->problem.vars[c->problem.n_vars++];
  snprintf(v->param, sizeof v->param, "%s", param);
  v->lower = lo;
  v->upper = hi;
  v->scale = scale;
}

static void test_aw_closed_form(void **state) {
  (void)state;
  lhd_study st;
  load_study("quarter-car.yaml", "{name: c40, load_case: empty, road: C, speed_kmh: 40, hours: 2}",
             &st);
  lhd_calibration *c = calloc(1, sizeof *c);
  lhd_design_problem_init(&c->problem, &st.vehicle, &st.ensemble);
  add_var(c, LHD_ROAD_CLASS_OFFSET, -2, 2, LHD_SCALE_LINEAR);
  c->starts = 2;
  c->seed = 3;
  c->max_iterations = 50;
  c->n_targets = 1;
  lhd_calibration_target *t = &c->targets[0];
  t->kind = LHD_CALIBRATION_AW;
  t->point_body = -1;
  t->axis_used[2] = 1;
  double aw[3], truth = 0.6;
  assert_int_equal(lhd_calibrate_predict(c, &truth, 0, NULL, aw, NULL), 0);
  t->aw_m_s2[2] = aw[2];
  t->sd_m_s2[2] = 0.05;
  lhd_calibrate_run_result r;
  lhd_diag d = {0};
  assert_int_equal(lhd_calibrate_run(&st, c, NULL, &r, &d), 0);
  assert_close_abs(r.params[0].value, truth, 1e-6);
  /* aw(offset) = aw(truth) 2^(offset - truth): d aw / d offset = aw ln 2 */
  assert_close(r.params[0].std_error, 0.05 / (aw[2] * log(2.0)), 1e-4);
  assert_true(r.params[0].identifiable);
  assert_int_equal(r.n_residuals, 1);
  assert_int_equal(r.dof, 0);
  assert_true(isnan(r.chi2_per_dof));
  assert_true(r.n_history > 4);
  lhd_calibrate_run_result_free(&r);
  lhd_calibrate_run_result_free(&r); /* safe twice */
  free(c);
  lhd_study_free(&st);
}

static void test_point_prediction(void **state) {
  (void)state;
  lhd_study st;
  load_study("r1700g.yaml",
             "{name: haul, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2}", &st);
  lhd_calibration *c = calloc(1, sizeof *c);
  lhd_design_problem_init(&c->problem, &st.vehicle, &st.ensemble);
  add_var(c, LHD_ROAD_CLASS_OFFSET, -2, 2, LHD_SCALE_LINEAR);
  c->n_targets = 1;
  lhd_calibration_target *t = &c->targets[0];
  t->kind = LHD_CALIBRATION_LOG;
  t->point_body = lhd_vehicle_body_index(&st.vehicle, "frame");
  double p[3] = {-1.0, 0.3, 1.4};
  memcpy(t->point_m, p, sizeof p);
  lhd_octave_bands_between(1, 20, t->bands, LHD_OCTAVE_BANDS_MAX, &t->n_bands);
  static double rms[3][LHD_OCTAVE_BANDS_MAX];
  assert_int_equal(lhd_calibrate_predict(c, NULL, 0, rms, NULL, NULL), 0);
  lhd_model m;
  assert_int_equal(lhd_model_assemble(&st.vehicle, st.ensemble.scenarios[0].load_case, &m, NULL),
                   0);
  const lhd_scenario *sc = &st.ensemble.scenarios[0];
  lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                           .force_scale = sc->force_scale};
  for (size_t b = 0; b < t->n_bands; b += 4) {
    double un[3];
    assert_int_equal(lhd_body_response_band(&st.vehicle, &m, t->point_body, p, &in,
                                            t->bands[b].lower_hz, t->bands[b].upper_hz, 4000, un,
                                            NULL),
                     0);
    for (int j = 0; j < 3; j++) assert_close(rms[j][b], un[j], 2e-3);
  }
  lhd_model_free(&m);
  free(c);
  lhd_study_free(&st);
}

/* Standard normal (Box-Muller on a 64-bit LCG). */
static double gauss(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  double u1 = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  double u2 = (double)(*s >> 11) / 9007199254740992.0;
  return sqrt(-2 * log(u1)) * cos(2 * LHD_PI * u2);
}

#define LOG_RATE 250.0
#define LOG_T 60.0
#define LOG_FMAX 100.0

/* A Gaussian seat log (z only) of the quarter car at suspension.cz = cz on the scenario's road
 * made rougher by `offset` classes: lines f_k = k / T up to 100 Hz with independent normal
 * cosine and sine amplitudes of variance S(f_k) / T each, written as t,ax,ay,az. */
static void write_log(const lhd_study *st, double cz, double offset, uint64_t seed,
                      const char *path) {
  lhd_vehicle v;
  assert_int_equal(lhd_vehicle_copy(&st->vehicle, &v), 0);
  assert_int_equal(lhd_vehicle_param_set(&v, "suspension.cz", cz), 0);
  lhd_scenario sc = st->ensemble.scenarios[0];
  sc.road.gd_n0_m3 *= pow(4.0, offset);
  lhd_model m;
  assert_int_equal(lhd_model_assemble(&v, sc.load_case, &m, NULL), 0);
  size_t K = (size_t)(LOG_FMAX * LOG_T), n = (size_t)(LOG_RATE * LOG_T);
  double *f = malloc(K * sizeof *f), *psd = malloc(6 * K * sizeof *psd);
  double *z = calloc(n, sizeof *z);
  for (size_t k = 0; k < K; k++) f[k] = (double)(k + 1) / LOG_T;
  lhd_response_input in = {.speed_m_s = sc.speed_m_s, .road = &sc.road};
  assert_int_equal(lhd_response_psd(&v, &m, &in, f, K, psd), 0);
  for (size_t k = 0; k < K; k++) {
    double sd = sqrt(psd[6 * k + 2] / LOG_T), a = sd * gauss(&seed), b = sd * gauss(&seed);
    /* phasor recurrence: exp(i w t) advanced by exp(i w / rate) per sample */
    double cr = cos(2 * LHD_PI * f[k] / LOG_RATE), ci = sin(2 * LHD_PI * f[k] / LOG_RATE);
    double re = 1.0, im = 0.0;
    for (size_t i = 0; i < n; i++) {
      z[i] += a * re + b * im;
      double t = re * cr - im * ci;
      im = re * ci + im * cr;
      re = t;
      if ((i & 1023) == 1023) { /* renormalise the rotation's rounding */
        double h = hypot(re, im);
        re /= h;
        im /= h;
      }
    }
  }
  FILE *out = fopen(path, "w");
  fprintf(out, "t,ax,ay,az\n");
  for (size_t i = 0; i < n; i++) fprintf(out, "%.4f,0,0,%.9g\n", (double)i / LOG_RATE, z[i]);
  fclose(out);
  free(f);
  free(psd);
  free(z);
  lhd_model_free(&m);
  lhd_vehicle_free(&v);
}

static void test_synthetic_truth(void **state) {
  (void)state;
  lhd_study st;
  load_study("quarter-car.yaml", "{name: c40, load_case: empty, road: C, speed_kmh: 40, hours: 2}",
             &st);
  const double cz_true = 1500, offset_true = 0.6;
  enum { SEEDS = 8 };
  double value[SEEDS][2], se[SEEDS][2];
  for (int s = 0; s < SEEDS; s++) {
    char log[64], cal[64], text[1024];
    snprintf(log, sizeof log, "log%d.csv", s);
    snprintf(cal, sizeof cal, "cal%d.yaml", s);
    write_log(&st, cz_true, offset_true, 1000 + (uint64_t)s, log);
    snprintf(text, sizeof text,
             "calibration:\n"
             "  parameters:\n"
             "    - {param: road.class_offset, lower: -2, upper: 2}\n"
             "    - {param: suspension.cz, lower: 300, upper: 6000, scale: log}\n"
             "  targets:\n"
             "    - {scenario: c40, log: %s}\n"
             "  starts: 1\n",
             log);
    write_text_file(cal, text);
    lhd_calibration *c = malloc(sizeof *c);
    lhd_diag d = {0};
    int rc = lhd_calibration_file_load(cal, &st, c, &d);
    if (rc) fail_msg("%s", d.text);
    assert_false(c->targets[0].axis_used[0]); /* no power: not compared */
    assert_true(c->targets[0].axis_used[2]);
    lhd_calibrate_run_result r;
    rc = lhd_calibrate_run(&st, c, NULL, &r, &d);
    if (rc) fail_msg("%s", lhd_diag_text(&d, rc));
    for (int i = 0; i < 2; i++) {
      value[s][i] = r.params[i].value;
      se[s][i] = r.params[i].std_error;
    }
    assert_int_equal(r.n_residuals, 23);
    lhd_calibrate_run_result_free(&r);
    free(c);
    remove(log);
  }
  const double truth[2] = {offset_true, cz_true};
  for (int i = 0; i < 2; i++) {
    double mean = 0, sd = 0, mean_se = 0;
    for (int s = 0; s < SEEDS; s++) {
      mean += value[s][i] / SEEDS;
      mean_se += se[s][i] / SEEDS;
    }
    for (int s = 0; s < SEEDS; s++) sd += (value[s][i] - mean) * (value[s][i] - mean);
    sd = sqrt(sd / (SEEDS - 1));
    print_message("parameter %d: truth %g, seed 0 %.4g +- %.3g, mean %.4g, spread %.3g, "
                  "mean standard error %.3g\n",
                  i, truth[i], value[0][i], se[0][i], mean, sd, mean_se);
    assert_true(fabs(value[0][i] - truth[i]) < 2 * se[0][i]);
    assert_true(fabs(mean - truth[i]) < 2 * sd / sqrt((double)SEEDS) + 0.2 * mean_se);
    assert_true(sd / mean_se < 1.5 && mean_se / sd < 1.5);
  }
  lhd_study_free(&st);
}

static void test_unidentifiable(void **state) {
  (void)state;
  lhd_study st;
  load_study("r1700g.yaml",
             "{name: haul, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2}", &st);
  lhd_calibration *c = calloc(1, sizeof *c);
  lhd_design_problem_init(&c->problem, &st.vehicle, &st.ensemble);
  add_var(c, LHD_ROAD_CLASS_OFFSET, -2, 2, LHD_SCALE_LINEAR);
  add_var(c, "cab_mount.cz", 200, 20000, LHD_SCALE_LOG);
  c->starts = 1;
  c->max_iterations = 30;
  c->n_targets = 1;
  lhd_calibration_target *t = &c->targets[0];
  t->kind = LHD_CALIBRATION_LOG;
  t->point_body = lhd_vehicle_body_index(&st.vehicle, "frame");
  t->point_m[2] = 1.2;
  t->point_m[0] = -1.8;
  t->axis_used[2] = 1;
  t->effective_s = 300;
  /* frame vertical, 0.5-2 Hz: the cab's modes on its mounts lie at 3-10 Hz */
  lhd_octave_bands_between(0.5, 2, t->bands, LHD_OCTAVE_BANDS_MAX, &t->n_bands);
  static double rms[3][LHD_OCTAVE_BANDS_MAX];
  double truth[2] = {0.3, 1760};
  assert_int_equal(lhd_calibrate_predict(c, truth, 0, rms, NULL, NULL), 0);
  for (size_t b = 0; b < t->n_bands; b++) t->power[2][b] = rms[2][b] * rms[2][b];
  lhd_calibrate_run_result r;
  lhd_diag d = {0};
  int rc = lhd_calibrate_run(&st, c, NULL, &r, &d);
  if (rc) fail_msg("%s", lhd_diag_text(&d, rc));
  assert_close_abs(r.params[0].value, 0.3, 0.01);
  assert_true(r.params[0].identifiable);
  assert_false(r.params[1].identifiable);
  int warned = 0;
  for (size_t k = 0; k < r.n_warnings; k++)
    warned |= strstr(r.warnings[k], "cab_mount.cz is not identifiable") != NULL;
  assert_true(warned);
  lhd_calibrate_run_result_free(&r);
  free(c);
  lhd_study_free(&st);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_aw_closed_form),
      cmocka_unit_test(test_point_prediction),
      cmocka_unit_test(test_synthetic_truth),
      cmocka_unit_test(test_unidentifiable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
