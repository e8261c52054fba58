/* The response runner (studies/lhd_response_run.h): its per-scenario numbers against a separate
 * lhd_ensemble_evaluate, its seat PSD table integrated over frequency against the exact
 * covariance r.m.s., and, on a single mass on a spring and damper, the PSD table and the
 * body-response table against the hand-derived transfer function and ISO 8608 road spectrum;
 * failure reasons per scenario and the stop flag.
 */
#include <complex.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_response_run.h"
#include "lhd_road.h"
#include "lhd_seat_transmission.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

static void load_study(const char *path, const char *vehicle, const char *scenarios,
                       lhd_study *st) {
  char text[4096];
  lhd_diag diag = {0};
  assert_int_equal(enter_scratch_dir(), 0);
  snprintf(text, sizeof text, "name: s\nvehicle: %s\nensemble:\n  scenarios:\n%s", vehicle,
           scenarios);
  assert_non_null(write_text_file(path, text));
  int rc = lhd_study_file_load(path, st, &diag);
  if (rc) print_error("%s\n", diag.text);
  assert_int_equal(rc, LHD_OK);
}

static const char qc_scenarios[] =
    "    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: 3}\n"
    "    - {name: d20, load_case: empty, road: D, speed_kmh: 20, hours: 1}\n";

/* Trapezoid of column j of a PSD table over the runner's grid, (m/s^2)^2. */
static double integrate(const lhd_response_run_result *r, size_t s, size_t j) {
  const double *p = r->psd + s * LHD_RESPONSE_RUN_PSD_POINTS * LHD_RESPONSE_RUN_PSD_COLUMNS;
  double sum = 0.0;
  for (size_t k = 1; k < LHD_RESPONSE_RUN_PSD_POINTS; k++)
    sum += 0.5 * (p[6 * k + j] + p[6 * (k - 1) + j]) * (r->psd_freq_hz[k] - r->psd_freq_hz[k - 1]);
  return sum;
}

static void test_quarter_car(void **state) {
  (void)state;
  char vehicle[1024];
  lhd_study st;
  load_study("qc.yaml", bundled_vehicle("quarter-car.yaml", vehicle, sizeof vehicle),
             qc_scenarios, &st);
  lhd_response_run_options opt = {.control = {.threads = 2}, .psd = 1, .bodies = 1};
  lhd_response_run_result r;
  lhd_diag diag = {0};
  assert_int_equal(lhd_response_run(&st, &opt, &r, &diag), LHD_OK);
  lhd_ensemble_result ref;
  assert_int_equal(lhd_ensemble_evaluate(&st.vehicle, &st.ensemble, LHD_RESPONSE_COVARIANCE, 1,
                                         &ref),
                   LHD_OK);
  assert_int_equal(r.ensemble.n_scenarios, 2);
  assert_int_equal(r.ensemble.n_outputs, ref.n_outputs);
  assert_true(r.ensemble.exposure_valid);
  for (size_t s = 0; s < 2; s++) {
    assert_int_equal(r.ensemble.status[s], LHD_OK);
    for (size_t a = 0; a < 3; a++) assert_true(r.ensemble.aw_m_s2[s][a] == ref.aw_m_s2[s][a]);
    for (size_t o = 0; o < ref.n_outputs; o++)
      assert_true(r.ensemble.output_rms[s * ref.n_outputs + o] ==
                  ref.output_rms[s * ref.n_outputs + o]);
    /* The weighted z PSD integrated by the trapezoidal rule over 0.1-100 Hz against the exact
     * mean square. The grid steps by a factor 10^(1/50) (h = 4.7 %); the trapezoid in f on such
     * steps errs by about h^2 / 12 |p (p - 1)| = 2e-4 |p (p - 1)| relative, p the local slope
     * d ln(integrand) / d ln f, which is of order 1 across the weighted spectrum (the peaks
     * are wide: damping ratios about 0.25 and 0.2). Outside the grid Wk's second-order band
     * limits at 0.4 and 100 Hz leave below 1e-6 of the mean square. Hence 0.2 %. */
    assert_int_equal(r.psd_status[s], LHD_OK);
    double ms = ref.aw_m_s2[s][2] * ref.aw_m_s2[s][2];
    print_message("%s: PSD integral %.6g vs aw^2 %.6g (%+.3f %%)\n", st.ensemble.scenarios[s].name,
                  integrate(&r, s, 5), ms, 100 * (integrate(&r, s, 5) / ms - 1));
    assert_close(integrate(&r, s, 5), ms, 2e-3);
    /* only vertical motion */
    assert_true(integrate(&r, s, 0) == 0.0 && integrate(&r, s, 4) == 0.0);
    /* the seat pad's row (lhd_body_response) is the seat result (lhd_response_evaluate) */
    assert_int_equal(r.n_points, 3);
    assert_int_equal(r.point_status[s], LHD_OK);
    const lhd_response_run_point *pad = &r.points[s * r.n_points + 2];
    assert_close(pad->aw_m_s2[2], ref.aw_m_s2[s][2], 1e-10);
    assert_close(pad->point_m[2], st.vehicle.seat_point_m[2], 1e-15);
    /* the seat is on the sprung mass, which moves as a whole */
    assert_close(r.points[s * r.n_points].aw_m_s2[2], pad->aw_m_s2[2], 1e-10);
    assert_close(r.points[s * r.n_points].band_rms_m_s2[2], pad->band_rms_m_s2[2], 1e-10);
  }
  /* the results do not depend on the threads */
  assert_true(r.ensemble.exposure.a8_m_s2 == ref.exposure.a8_m_s2);
  /* the quarter car's seat has no base: no transmission */
  assert_false(r.has_transmission);
  assert_null(r.transmission.scenarios);
  lhd_ensemble_result_free(&ref);
  lhd_response_run_result_free(&r);
  /* without the tables: the same ensemble, no tables */
  opt.psd = opt.bodies = 0;
  assert_int_equal(lhd_response_run(&st, &opt, &r, &diag), LHD_OK);
  assert_null(r.psd);
  assert_null(r.points);
  lhd_response_run_result_free(&r);
  lhd_study_free(&st);
}

/* Single mass m on a spring k and damper c to the road. From m z'' = k (u - z) + c (u' - z'),
 * the seat acceleration per road displacement is A(w) = -w^2 (k + i w c) / (k - m w^2 + i w c).
 * The road (ISO 8608, w = 2, lhd_road.h): G(f) = Gd n0^2 / (v (n^2 + n_min^2)), n = f / v. */
static const double M = 500, K = 5.0e4, C = 3000, V = 10.0; /* 1.59 Hz, zeta 0.3 */

static double accel_psd(double f, double gd) {
  double w = 2 * LHD_PI * f, n = f / V;
  double complex A = -w * w * (K + I * w * C) / (K - M * w * w + I * w * C);
  double G = gd * LHD_ROAD_N0 * LHD_ROAD_N0 / (V * (n * n + LHD_ROAD_NMIN_DEFAULT *
                                                           LHD_ROAD_NMIN_DEFAULT));
  double a = cabs(A);
  return a * a * G;
}

static void test_single_mass(void **state) {
  (void)state;
  lhd_study st;
  char vehicle[256];
  snprintf(vehicle, sizeof vehicle, "%s/mass.yaml", LHD_TEST_SCRATCH);
  assert_int_equal(enter_scratch_dir(), 0);
  assert_non_null(write_text_file(
      vehicle, "name: mass\n"
               "bodies:\n"
               "  - {name: mass, mass: 500, cg: [0, 0, 1], dofs: [z]}\n"
               "connections:\n"
               "  - {name: spring, a: mass, b: road, point: [0, 0, 0], kz: 5.0e4, cz: 3000}\n"
               "seat: {body: mass, point: [0.4, 0.2, 1.1]}\n"));
  load_study("mass-study.yaml", vehicle,
             "    - {name: c, load_case: empty, road: C, speed_kmh: 36, hours: 1}\n", &st);
  lhd_response_run_options opt = {.psd = 1, .bodies = 1};
  lhd_response_run_result r;
  lhd_diag diag = {0};
  assert_int_equal(lhd_response_run(&st, &opt, &r, &diag), LHD_OK);
  double gd = 256e-6; /* class C: 16e-6 m^3 x 4^2 */
  assert_close(st.ensemble.scenarios[0].road.gd_n0_m3, gd, 1e-12);
  /* the PSD table against the closed form at every grid frequency */
  for (size_t k = 0; k < LHD_RESPONSE_RUN_PSD_POINTS; k++)
    assert_close(r.psd[6 * k + 2], accel_psd(r.psd_freq_hz[k], gd), 1e-9);
  assert_close(r.psd_freq_hz[0], 0.1, 1e-15);
  assert_close(r.psd_freq_hz[LHD_RESPONSE_RUN_PSD_POINTS - 1], 100.0, 1e-13);
  /* The unweighted 0.4-100 Hz band r.m.s. of the body table against the closed-form PSD
   * integrated by Simpson's rule on 20000 log-spaced intervals (converged far below 1e-6).
   * The table integrates on 50 points per decade: about 2e-4 |p (p - 1)| on the mean square
   * (as above; p of order 1 for a peak of damping ratio 0.3), so 0.1 % on the r.m.s. */
  size_t n = 20000;
  double lo = log(0.4), hi = log(100.0), h = (hi - lo) / (double)n, sum = 0.0;
  for (size_t i = 0; i <= n; i++) {
    double f = exp(lo + h * (double)i);
    sum += (i == 0 || i == n ? 1.0 : i % 2 ? 4.0 : 2.0) * accel_psd(f, gd) * f;
  }
  double band = sqrt(sum * h / 3.0);
  assert_int_equal(r.n_points, 2);
  for (size_t b = 0; b < 2; b++) {
    const lhd_response_run_point *p = &r.points[b];
    print_message("%s: band r.m.s. %.6g vs %.6g (%+.3f %%)\n", b ? "seat_pad" : "mass",
                  p->band_rms_m_s2[2], band, 100 * (p->band_rms_m_s2[2] / band - 1));
    assert_close(p->band_rms_m_s2[2], band, 1e-3);
    assert_true(p->band_rms_m_s2[0] == 0.0 && p->band_rms_m_s2[1] == 0.0);
    /* a z-only body: every point of it has the same weighted r.m.s., the seat's */
    assert_close(p->aw_m_s2[2], r.ensemble.aw_m_s2[0][2], 1e-10);
  }
  assert_close(r.points[0].point_m[2], 1.0, 1e-15);  /* the CG */
  assert_close(r.points[1].point_m[0], 0.4, 1e-15);  /* the seat point */
  lhd_response_run_result_free(&r);
  lhd_study_free(&st);
}

/* The seat's transmission on the R1700G (its seat has a base): the runner's numbers are those
 * of lhd_seat_transmission_ensemble_evaluate on the study, bit for bit; its seat-pad PSDs are
 * the unweighted columns of the PSD table and its seat-pad r.m.s. the ensemble's; without the
 * tables the same SEAT and no grid. */
static void test_transmission(void **state) {
  (void)state;
  char vehicle[1024];
  lhd_study st;
  load_study("r1700g.yaml", bundled_vehicle("r1700g.yaml", vehicle, sizeof vehicle), qc_scenarios,
             &st);
  lhd_response_run_options opt = {.control = {.threads = 2}, .psd = 1};
  lhd_response_run_result r, bare;
  lhd_diag diag = {0};
  assert_int_equal(lhd_response_run(&st, &opt, &r, &diag), LHD_OK);
  lhd_seat_transmission_ensemble ref;
  assert_int_equal(lhd_seat_transmission_ensemble_evaluate(
                       &st.vehicle, &st.ensemble, LHD_RESPONSE_COVARIANCE, r.psd_freq_hz,
                       LHD_RESPONSE_RUN_PSD_POINTS, 1, &ref, &diag),
                   LHD_OK);
  opt.psd = 0;
  assert_int_equal(lhd_response_run(&st, &opt, &bare, &diag), LHD_OK);
  assert_true(r.has_transmission && bare.has_transmission);
  const lhd_seat_transmission_ensemble *t = &r.transmission;
  assert_true(t->valid && ref.valid);
  assert_int_equal(t->n_freq, LHD_RESPONSE_RUN_PSD_POINTS);
  assert_int_equal(bare.transmission.n_freq, 0);
  const size_t nf = LHD_RESPONSE_RUN_PSD_POINTS, row = nf * LHD_RESPONSE_RUN_PSD_COLUMNS;
  for (size_t s = 0; s <= t->n_scenarios; s++) {
    /* the scenarios, then the day */
    const lhd_seat_transmission *a = s < t->n_scenarios ? &t->scenarios[s] : &t->day;
    const lhd_seat_transmission *b = s < t->n_scenarios ? &ref.scenarios[s] : &ref.day;
    const lhd_seat_transmission *c = s < t->n_scenarios ? &bare.transmission.scenarios[s]
                                                        : &bare.transmission.day;
    assert_memory_equal(a->seat, b->seat, sizeof a->seat);
    assert_memory_equal(a->seat, c->seat, sizeof a->seat);
    assert_memory_equal(a->aw_base_m_s2, b->aw_base_m_s2, sizeof a->aw_base_m_s2);
    assert_memory_equal(a->transmissibility, b->transmissibility,
                        3 * nf * sizeof *a->transmissibility);
    if (s == t->n_scenarios) break;
    const double *table = r.psd + s * row;
    for (size_t k = 0; k < nf; k++)
      for (size_t x = 0; x < 3; x++)
        assert_true(a->psd_seat[3 * k + x] == table[LHD_RESPONSE_RUN_PSD_COLUMNS * k + x]);
    for (size_t x = 0; x < 3; x++)
      assert_close(a->aw_seat_m_s2[x], r.ensemble.aw_m_s2[s][x], 1e-12);
  }
  lhd_seat_transmission_ensemble_free(&ref);
  lhd_response_run_result_free(&r);
  lhd_response_run_result_free(&bare);
  lhd_study_free(&st);
}

static void test_failures_and_stop(void **state) {
  (void)state;
  lhd_study st;
  char vehicle[256];
  snprintf(vehicle, sizeof vehicle, "%s/free.yaml", LHD_TEST_SCRATCH);
  assert_int_equal(enter_scratch_dir(), 0);
  /* nothing restrains x */
  assert_non_null(write_text_file(
      vehicle, "name: free\n"
               "bodies:\n"
               "  - {name: box, mass: 10, cg: [0, 0, 1], dofs: [x, z]}\n"
               "connections:\n"
               "  - {name: s, a: box, b: road, point: [0, 0, 0], kz: 1e4}\n"
               "seat: {body: box, point: [0, 0, 1], base: {body: box, point: [0, 0, 0.5]}}\n"));
  load_study("free-study.yaml", vehicle,
             "    - {name: s, load_case: empty, road: C, speed_kmh: 10, hours: 1}\n", &st);
  lhd_response_run_options opt = {.psd = 1, .bodies = 1};
  lhd_response_run_result r;
  lhd_diag diag = {0};
  assert_int_equal(lhd_response_run(&st, &opt, &r, &diag), LHD_OK);
  assert_int_equal(r.ensemble.status[0], LHD_ESINGULAR);
  assert_false(r.ensemble.exposure_valid);
  assert_non_null(strstr(r.ensemble.reason[0].text,
                         "load case empty: stiffness matrix is singular: nothing restrains "
                         "motion along box.x"));
  assert_int_equal(r.psd_status[0], LHD_ESINGULAR);
  assert_true(isnan(r.psd[0]));
  assert_int_equal(r.point_status[0], LHD_ESINGULAR);
  /* the seat transmission records the same failure and has no day */
  assert_true(r.has_transmission);
  assert_int_equal(r.transmission.status[0], LHD_ESINGULAR);
  assert_non_null(strstr(r.transmission.reason[0].text, "nothing restrains motion along box.x"));
  assert_false(r.transmission.valid);
  assert_null(r.transmission.day.psd_seat);
  lhd_response_run_result_free(&r);
  lhd_study_free(&st);
  /* the stop flag: the ensemble is evaluated, the tables are not */
  char qc[1024];
  load_study("qc.yaml", bundled_vehicle("quarter-car.yaml", qc, sizeof qc), qc_scenarios, &st);
  volatile sig_atomic_t stop = 1;
  opt.control.stop = &stop;
  assert_int_equal(lhd_response_run(&st, &opt, &r, &diag), LHD_EINTERRUPTED);
  assert_string_equal(diag.text, lhd_strerror(LHD_EINTERRUPTED));
  assert_null(r.ensemble.status);
  assert_null(r.psd);
  lhd_response_run_result_free(&r);
  lhd_study_free(&st);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_quarter_car),
      cmocka_unit_test(test_single_mass),
      cmocka_unit_test(test_transmission),
      cmocka_unit_test(test_failures_and_stop),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
