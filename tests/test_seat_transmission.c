/* Seat transmission on the machine (core/lhd_seat_transmission.h).
 *
 * Oracles: a seat that is one mass on a vertical spring and damper carried by the cab has the
 * closed-form transmissibility (k + i w c) / (k - m w^2 + i w c) from the cab point under it to
 * the pad, whatever the cab does; its SEAT value is the quadrature of that closed form against
 * the base's own weighted spectrum; the covariance and frequency paths agree; the day's values
 * are the hand aggregation of the scenarios' rows; the thread count changes no bit; a vehicle
 * without a seat base is refused with a reason.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_seat_transmission.h"
#include "lhd_study_file.h"
#include "lhd_weighting.h"
#include "test_helpers.h"

/* The seat: m on k, c in z only, on a cab that pitches and surges on its mount over a frame
 * that heaves and pitches on two tyres. */
#define SEAT_M 120.0
#define SEAT_K 15000.0
#define SEAT_C 800.0

static const char machine[] =
    "name: seat_on_cab\n"
    "bodies:\n"
    "  - {name: frame, mass: 8000, cg: [0, 0, 1.0], inertia: [5000, 20000, 20000], "
    "dofs: [z, ry]}\n"
    "  - {name: cab, mass: 700, cg: [-1.0, 0, 2.0], inertia: [200, 250, 200], "
    "dofs: [x, z, ry]}\n"
    "  - {name: seat, mass: 120, cg: [-1.3, 0, 2.2], dofs: [z]}\n"
    "connections:\n"
    "  - {name: tyre_f, a: frame, b: road, point: [1.5, 0, 0], kz: 1.0e6, cz: 5000}\n"
    "  - {name: tyre_r, a: frame, b: road, point: [-1.5, 0, 0], kz: 1.0e6, cz: 5000}\n"
    "  - {name: mount, a: cab, b: frame, point: [-1.0, 0, 1.5], kx: 2.0e5, cx: 1000, kz: 4.0e5, "
    "cz: 2000, kry: 5.0e4, cry: 200}\n"
    "  - {name: seat, a: seat, b: cab, point: [-1.3, 0, 1.9], kz: 15000, cz: 800}\n"
    "load_cases:\n"
    "  - name: empty\n"
    "seat:\n"
    "  body: seat\n"
    "  point: [-1.3, 0, 2.2]\n"
    "  base: {body: cab, point: [-1.3, 0, 1.6]}\n";

static const char scenarios[] =
    "    - {name: c20, load_case: empty, road: C, speed_kmh: 20, hours: 3}\n"
    "    - {name: d8, load_case: empty, road: D, speed_kmh: 8, hours: 1.5}\n"
    "    - {name: b30, load_case: empty, road: B, speed_kmh: 30, hours: 0.5}\n";

static void load_study(const char *vehicle_path, lhd_study *st) {
  char text[4096];
  lhd_diag diag = {0};
  snprintf(text, sizeof text, "name: s\nvehicle: %s\nensemble:\n  scenarios:\n%s", vehicle_path,
           scenarios);
  assert_non_null(write_text_file("study.yaml", text));
  int rc = lhd_study_file_load("study.yaml", st, &diag);
  if (rc) print_error("%s\n", diag.text);
  assert_int_equal(rc, LHD_OK);
}

static void load_machine(lhd_study *st) {
  assert_non_null(write_text_file("machine.yaml", machine));
  load_study("machine.yaml", st);
}

static lhd_response_input scenario_input(const lhd_scenario *sc) {
  return (lhd_response_input){.speed_m_s = sc->speed_m_s, .road = &sc->road,
                              .force_scale = sc->force_scale};
}

static double closed_form(double f_hz) {
  double w = 2.0 * LHD_PI * f_hz, wc = w * SEAT_C, d = SEAT_K - SEAT_M * w * w;
  return sqrt((SEAT_K * SEAT_K + wc * wc) / (d * d + wc * wc));
}

static void scenario_model(const lhd_study *st, size_t s, lhd_model *m) {
  assert_int_equal(lhd_model_assemble(&st->vehicle, st->ensemble.scenarios[s].load_case, m, NULL),
                   LHD_OK);
}

/* |T| seat/base against the closed form; y (no motion at all in this model) has no SEAT. */
static void test_closed_form(void **state) {
  (void)state;
  lhd_study st;
  load_machine(&st);
  static const double freq[] = {0.3, 0.8, 1.5, 1.8, 2.5, 4.0, 7.9, 12.0, 30.0, 80.0};
  const size_t nf = sizeof freq / sizeof *freq;
  lhd_model m;
  scenario_model(&st, 0, &m);
  lhd_response_input in = scenario_input(&st.ensemble.scenarios[0]);
  lhd_seat_transmission t;
  lhd_diag diag = {0};
  assert_int_equal(lhd_seat_transmission_evaluate(&st.vehicle, &m, &in, LHD_RESPONSE_COVARIANCE,
                                                  freq, nf, &t, &diag),
                   LHD_OK);
  for (size_t k = 0; k < nf; k++) {
    double exact = closed_form(freq[k]);
    print_message("f %6.2f Hz: |T| %.12f, closed form %.12f\n", freq[k],
                  t.transmissibility[3 * k + 2], exact);
    assert_close(t.transmissibility[3 * k + 2], exact, 1e-9);
    assert_true(t.psd_base[3 * k + 2] > 0.0);
    /* the seat has no x freedom: it transmits none of the cab's surge and pitch */
    assert_true(t.psd_base[3 * k] > 0.0 && t.psd_seat[3 * k] == 0.0);
    assert_true(t.transmissibility[3 * k] == 0.0);
    assert_true(isnan(t.transmissibility[3 * k + 1]));
  }
  assert_true(t.seat_defined[0] && t.seat_defined[2]);
  assert_false(t.seat_defined[1]);
  assert_true(isnan(t.seat[1]) && t.aw_base_m_s2[1] == 0.0);
  assert_true(t.seat[0] == 0.0);
  lhd_seat_transmission_free(&t);
  lhd_seat_transmission_free(&t); /* safe twice */
  lhd_model_free(&m);
  lhd_study_free(&st);
}

/* SEAT z against sqrt(int |T|^2 Wk^2 G_base df / int Wk^2 G_base df), |T| the closed form and
 * G_base the base PSD, by Simpson's rule in ln f over 0.01-1000 Hz. */
static void test_seat_quadrature(void **state) {
  (void)state;
  lhd_study st;
  load_machine(&st);
  const size_t n = 4001; /* odd: Simpson, 400 points per decade */
  double *freq = malloc(n * sizeof *freq);
  assert_non_null(freq);
  const double lo = log(0.01), hi = log(1000.0), h = (hi - lo) / (double)(n - 1);
  for (size_t k = 0; k < n; k++) freq[k] = exp(lo + h * (double)k);
  for (size_t s = 0; s < st.ensemble.n_scenarios; s++) {
    lhd_model m;
    scenario_model(&st, s, &m);
    lhd_response_input in = scenario_input(&st.ensemble.scenarios[s]);
    lhd_seat_transmission t;
    assert_int_equal(lhd_seat_transmission_evaluate(&st.vehicle, &m, &in,
                                                    LHD_RESPONSE_COVARIANCE, freq, n, &t, NULL),
                     LHD_OK);
    double num = 0.0, den = 0.0;
    for (size_t k = 0; k < n; k++) {
      double wt = k == 0 || k == n - 1 ? 1.0 : k % 2 ? 4.0 : 2.0;
      double W = lhd_weighting_magnitude(LHD_WEIGHTING_WK, freq[k]);
      double g = W * W * t.psd_base[3 * k + 2] * freq[k]; /* df = f d(ln f) */
      double T = closed_form(freq[k]);
      num += wt * T * T * g;
      den += wt * g;
    }
    double seat_q = sqrt(num / den);
    double aw_base_q = sqrt(den * h / 3.0);
    print_message("%s: SEAT z %.10f, quadrature %.10f (%+.2e); aw base %.6f vs %.6f\n",
                  st.ensemble.scenarios[s].name, t.seat[2], seat_q, t.seat[2] / seat_q - 1.0,
                  t.aw_base_m_s2[2], aw_base_q);
    /* Simpson in ln f converges fast on these smooth integrands (damping ratios 0.3 for the
     * seat, 0.1 and more for the machine's modes): with 100 points per decade the ratio is off
     * by 3e-6, with 200 by 3e-10, with 400 by less than 1e-11 (all three checked while
     * writing this test). Outside 0.01-1000 Hz Wk's band limits leave well below 1e-10 of either
     * integral. The covariance r.m.s. is exact, hence 1e-9. */
    assert_close(t.seat[2], seat_q, 1e-9);
    assert_close(t.aw_base_m_s2[2], aw_base_q, 1e-9);
    lhd_seat_transmission_free(&t);
    lhd_model_free(&m);
  }
  free(freq);
  lhd_study_free(&st);
}

static void assert_same_transmission(const lhd_seat_transmission *a,
                                     const lhd_seat_transmission *b) {
  assert_memory_equal(a->aw_seat_m_s2, b->aw_seat_m_s2, sizeof a->aw_seat_m_s2);
  assert_memory_equal(a->aw_base_m_s2, b->aw_base_m_s2, sizeof a->aw_base_m_s2);
  assert_memory_equal(a->seat_defined, b->seat_defined, sizeof a->seat_defined);
  for (int x = 0; x < 3; x++)
    assert_true(a->seat[x] == b->seat[x] || (isnan(a->seat[x]) && isnan(b->seat[x])));
  assert_int_equal(a->n_freq, b->n_freq);
  if (a->n_freq) {
    assert_memory_equal(a->psd_seat, b->psd_seat, 3 * a->n_freq * sizeof *a->psd_seat);
    assert_memory_equal(a->psd_base, b->psd_base, 3 * a->n_freq * sizeof *a->psd_base);
    assert_memory_equal(a->transmissibility, b->transmissibility,
                        3 * a->n_freq * sizeof *a->transmissibility);
  }
}

/* On the bundled R1700G over the default study's kind of day: the two paths agree to their
 * known 3e-4; the day against the hand aggregation of the rows; the ensemble's rows equal the
 * single-scenario function's; 1 and 2 threads give the same bits. */
static void test_ensemble(void **state) {
  (void)state;
  char path[1024];
  lhd_study st;
  load_study(bundled_vehicle("r1700g.yaml", path, sizeof path), &st);
  static const double freq[] = {0.5, 1.0, 2.0, 4.0, 8.0, 16.0};
  const size_t nf = sizeof freq / sizeof *freq;
  lhd_seat_transmission_ensemble cov, cov2, fr;
  lhd_diag diag = {0};
  assert_int_equal(lhd_seat_transmission_ensemble_evaluate(&st.vehicle, &st.ensemble,
                                                           LHD_RESPONSE_COVARIANCE, freq, nf, 1,
                                                           &cov, &diag),
                   LHD_OK);
  assert_int_equal(lhd_seat_transmission_ensemble_evaluate(&st.vehicle, &st.ensemble,
                                                           LHD_RESPONSE_COVARIANCE, freq, nf, 2,
                                                           &cov2, &diag),
                   LHD_OK);
  assert_int_equal(lhd_seat_transmission_ensemble_evaluate(&st.vehicle, &st.ensemble,
                                                           LHD_RESPONSE_FREQUENCY, NULL, 0, 2,
                                                           &fr, &diag),
                   LHD_OK);
  assert_true(cov.valid && cov2.valid && fr.valid);
  size_t ns = st.ensemble.n_scenarios;
  for (size_t s = 0; s < ns; s++) {
    assert_int_equal(cov.status[s], LHD_OK);
    assert_same_transmission(&cov.scenarios[s], &cov2.scenarios[s]);
    lhd_model m;
    scenario_model(&st, s, &m);
    lhd_response_input in = scenario_input(&st.ensemble.scenarios[s]);
    lhd_seat_transmission one;
    assert_int_equal(lhd_seat_transmission_evaluate(&st.vehicle, &m, &in,
                                                    LHD_RESPONSE_COVARIANCE, freq, nf, &one,
                                                    NULL),
                     LHD_OK);
    assert_same_transmission(&cov.scenarios[s], &one);
    lhd_seat_transmission_free(&one);
    lhd_model_free(&m);
    for (int a = 0; a < 3; a++) {
      assert_true(cov.scenarios[s].seat_defined[a]);
      assert_close(fr.scenarios[s].seat[a], cov.scenarios[s].seat[a], 3e-4);
    }
  }
  assert_same_transmission(&cov.day, &cov2.day);
  /* the day by hand: sqrt(sum T_i aw_seat^2) / sqrt(sum T_i aw_base^2); PSDs time-weighted */
  for (int a = 0; a < 3; a++) {
    double seat2 = 0.0, base2 = 0.0, hours = 0.0;
    for (size_t s = 0; s < ns; s++) {
      double T = st.ensemble.scenarios[s].hours;
      hours += T;
      seat2 += T * pow(cov.scenarios[s].aw_seat_m_s2[a], 2);
      base2 += T * pow(cov.scenarios[s].aw_base_m_s2[a], 2);
    }
    assert_close(cov.day.seat[a], sqrt(seat2) / sqrt(base2), 1e-14);
    assert_close(cov.day.aw_base_m_s2[a], sqrt(base2 / hours), 1e-14);
    assert_close(fr.day.seat[a], cov.day.seat[a], 3e-4);
    print_message("axis %c: SEAT of the day %.4f (frequency path %.4f)\n", "xyz"[a],
                  cov.day.seat[a], fr.day.seat[a]);
    for (size_t k = 0; k < nf; k++) {
      double gs = 0.0, gb = 0.0;
      for (size_t s = 0; s < ns; s++) {
        double T = st.ensemble.scenarios[s].hours;
        gs += T * cov.scenarios[s].psd_seat[3 * k + (size_t)a];
        gb += T * cov.scenarios[s].psd_base[3 * k + (size_t)a];
      }
      assert_close(cov.day.transmissibility[3 * k + (size_t)a], sqrt(gs / gb), 1e-14);
    }
  }
  lhd_seat_transmission_ensemble_free(&cov);
  lhd_seat_transmission_ensemble_free(&cov2);
  lhd_seat_transmission_ensemble_free(&fr);
  lhd_seat_transmission_ensemble_free(&fr); /* safe twice */
  lhd_study_free(&st);
}

/* A vehicle whose seat has no base: refused, with the reason. */
static void test_no_base(void **state) {
  (void)state;
  lhd_study st;
  load_machine(&st);
  st.vehicle.seat_base_body = -1;
  lhd_model m;
  scenario_model(&st, 0, &m);
  lhd_response_input in = scenario_input(&st.ensemble.scenarios[0]);
  lhd_seat_transmission t;
  lhd_diag diag = {0};
  assert_int_equal(lhd_seat_transmission_evaluate(&st.vehicle, &m, &in, LHD_RESPONSE_COVARIANCE,
                                                  NULL, 0, &t, &diag),
                   LHD_EINVAL);
  assert_non_null(strstr(diag.text, "has no base"));
  lhd_seat_transmission_ensemble e;
  diag.text[0] = '\0';
  assert_int_equal(lhd_seat_transmission_ensemble_evaluate(&st.vehicle, &st.ensemble,
                                                           LHD_RESPONSE_COVARIANCE, NULL, 0, 1,
                                                           &e, &diag),
                   LHD_EINVAL);
  assert_non_null(strstr(diag.text, "has no base"));
  assert_null(e.scenarios);
  static const double bad[] = {1.0, -2.0};
  st.vehicle.seat_base_body = 1;
  assert_int_equal(lhd_seat_transmission_evaluate(&st.vehicle, &m, &in, LHD_RESPONSE_COVARIANCE,
                                                  bad, 2, &t, &diag),
                   LHD_EINVAL);
  lhd_model_free(&m);
  lhd_study_free(&st);
}

int main(void) {
  if (enter_scratch_dir()) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_closed_form),
      cmocka_unit_test(test_seat_quadrature),
      cmocka_unit_test(test_ensemble),
      cmocka_unit_test(test_no_base),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
