/* Whole-body vibration metrics against closed forms (sines, sine bursts, square pulses), the
 * weighting through the axis evaluator, A(8)/VDV of a multi-phase day against a hand
 * calculation, EU verdicts on both sides of every value, caution zone, comfort classes, errors. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_wbv.h"

#define TWO_PI 6.283185307179586476925286766559
#define RATE 500.0

static void assert_close(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want)))
    fail_msg("got %.15g, want %.15g (rel %.3g)", got, want, fabs(got - want) / fabs(want));
}

/* An axis that takes already-weighted samples (the metrics then apply to the input itself). */
static lhd_wbv_axis *raw_axis(double window_s) {
  lhd_wbv_axis_config cfg = {LHD_WEIGHTING_WK, false, RATE, window_s};
  lhd_wbv_axis *a = NULL;
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_OK);
  return a;
}

/* Feed x[0..n) in blocks of `block`. */
static void feed(lhd_wbv_axis *a, const double *x, size_t n, size_t block) {
  for (size_t off = 0; off < n; off += block)
    assert_int_equal(lhd_wbv_axis_feed(a, x + off, n - off < block ? n - off : block), LHD_OK);
}

static lhd_wbv_axis_metrics metrics_of(const double *x, size_t n, size_t block) {
  lhd_wbv_axis *a = raw_axis(1.0);
  feed(a, x, n, block);
  lhd_wbv_axis_metrics m;
  assert_int_equal(lhd_wbv_axis_metrics_get(a, &m), LHD_OK);
  lhd_wbv_axis_destroy(a);
  return m;
}

/* Sine A sin(2 pi f t), f = 5 Hz (100 samples per period, a sample on each crest), T = 10 s:
 * rms A/sqrt2, VDV = A (3T/8)^(1/4) (exact for whole periods), peak A, CF sqrt2, MTVV = A/sqrt2
 * (every 1 s window holds 5 whole periods), ratios 1 and sqrt2 (3/8)^(1/4). */
static void test_sine(void **state) {
  (void)state;
  const double A = 2.0, f = 5.0, T = 10.0;
  size_t n = (size_t)(T * RATE);
  double *x = malloc(n * sizeof *x);
  assert_non_null(x);
  for (size_t i = 0; i < n; i++) x[i] = A * sin(TWO_PI * f * (double)i / RATE);
  lhd_wbv_axis_metrics m = metrics_of(x, n, 333);
  assert_int_equal(m.samples, n);
  assert_close(m.duration_s, T, 1e-15);
  assert_close(m.rms_m_s2, A / sqrt(2.0), 1e-12);
  assert_close(m.weighted_rms_m_s2, A / sqrt(2.0), 1e-12);
  assert_true(fabs(m.mean_m_s2) < 1e-12);
  assert_close(m.vdv_m_s175, A * pow(3.0 * T / 8.0, 0.25), 1e-12);
  assert_close(m.peak_m_s2, A, 1e-12);
  assert_close(m.crest_factor, sqrt(2.0), 1e-12);
  assert_close(m.mtvv_m_s2, A / sqrt(2.0), 1e-9);
  assert_close(m.mtvv_ratio, 1.0, 1e-9);
  assert_close(m.vdv_ratio, sqrt(2.0) * pow(3.0 / 8.0, 0.25), 1e-12);
  assert_true(m.basic_method_adequate);
  assert_false(m.crest_factor_exceeded || m.mtvv_ratio_exceeded || m.vdv_ratio_exceeded);
  free(x);
}

/* Burst of 3 periods at 2.5 Hz (1.2 s, 200 samples per period) in 20 s of zeros:
 * rms = A sqrt(1.2 / (2 * 20)), VDV = A (3 * 1.2 / 8)^(1/4), MTVV = A/sqrt2 (a 1-s window
 * inside the burst holds 5 whole periods of sin^2), peak A. */
static void test_sine_burst(void **state) {
  (void)state;
  const double A = 3.0, f = 2.5, T = 20.0, start = 7.0, len = 1.2;
  size_t n = (size_t)(T * RATE), i0 = (size_t)(start * RATE), nb = (size_t)(len * RATE);
  double *x = calloc(n, sizeof *x);
  assert_non_null(x);
  for (size_t i = 0; i < nb; i++) x[i0 + i] = A * sin(TWO_PI * f * (double)i / RATE);
  lhd_wbv_axis_metrics m = metrics_of(x, n, 4096);
  double rms = A * sqrt(len / (2.0 * T));
  assert_close(m.weighted_rms_m_s2, rms, 1e-12);
  assert_close(m.vdv_m_s175, A * pow(3.0 * len / 8.0, 0.25), 1e-12);
  assert_close(m.peak_m_s2, A, 1e-12);
  assert_close(m.crest_factor, A / rms, 1e-12);
  assert_close(m.mtvv_m_s2, A / sqrt(2.0), 1e-9);
  assert_close(m.mtvv_ratio, (A / sqrt(2.0)) / rms, 1e-9); /* sqrt(T/len) = 4.08 > 1.5 */
  assert_true(m.mtvv_ratio_exceeded);
  assert_close(m.vdv_ratio, pow(3.0 * len / 8.0, 0.25) / (sqrt(len / (2.0 * T)) * pow(T, 0.25)),
               1e-12);
  assert_true(m.vdv_ratio_exceeded); /* 2.24 > 1.75 */
  assert_false(m.basic_method_adequate);
  free(x);
}

/* Square pulses: height P for d seconds. One pulse of 0.2 s in 10 s: rms = P sqrt(d/T),
 * VDV = P d^(1/4), CF = sqrt(T/d) = 7.07 (<= 9), MTVV = P sqrt(d / 1 s). Two pulses of 0.05 s
 * and height P and 2P in 60 s: VDV^4 = P^4 0.05 (1 + 16), CF = 2P / (P sqrt(0.05 * 5 / 60))
 * = 31 > 9, MTVV = 2P sqrt(0.05). */
static void test_square_pulses(void **state) {
  (void)state;
  const double P = 1.5;
  size_t n = (size_t)(10.0 * RATE);
  double *x = calloc((size_t)(60.0 * RATE), sizeof *x);
  assert_non_null(x);
  for (size_t i = 0; i < 100; i++) x[2000 + i] = P; /* 0.2 s */
  lhd_wbv_axis_metrics m = metrics_of(x, n, 1);
  assert_close(m.weighted_rms_m_s2, P * sqrt(0.2 / 10.0), 1e-12);
  assert_close(m.vdv_m_s175, P * pow(0.2, 0.25), 1e-12);
  assert_close(m.peak_m_s2, P, 0.0);
  assert_close(m.crest_factor, sqrt(50.0), 1e-12);
  assert_false(m.crest_factor_exceeded);
  assert_close(m.mtvv_m_s2, P * sqrt(0.2), 1e-12);
  assert_close(m.mtvv_ratio, sqrt(10.0), 1e-12);

  n = (size_t)(60.0 * RATE);
  memset(x, 0, n * sizeof *x);
  for (size_t i = 0; i < 25; i++) {
    x[5000 + i] = P;
    x[20000 + i] = 2.0 * P;
  }
  m = metrics_of(x, n, 777);
  double rms = sqrt((P * P + 4.0 * P * P) * 0.05 / 60.0);
  assert_close(m.weighted_rms_m_s2, rms, 1e-12);
  assert_close(m.vdv_m_s175, P * pow(0.05 * 17.0, 0.25), 1e-12);
  assert_close(m.crest_factor, 2.0 * P / rms, 1e-12);
  assert_true(m.crest_factor_exceeded);
  assert_false(m.basic_method_adequate);
  assert_close(m.mtvv_m_s2, 2.0 * P * sqrt(0.05), 1e-12);
  free(x);
}

/* The split into blocks does not change any metric (bitwise). */
static void test_block_invariance(void **state) {
  (void)state;
  size_t n = 12345;
  double *x = malloc(n * sizeof *x);
  assert_non_null(x);
  unsigned s = 1u;
  for (size_t i = 0; i < n; i++) {
    s = s * 1664525u + 1013904223u;
    x[i] = 9.81 + 2.0 * ((double)(s >> 8) / 16777216.0 - 0.5);
  }
  lhd_wbv_axis_metrics ref;
  memset(&ref, 0, sizeof ref);
  static const size_t blocks[] = {1, 7, 1024, 1025, 100000};
  for (size_t b = 0; b < sizeof blocks / sizeof *blocks; b++) {
    lhd_wbv_axis_config cfg = {LHD_WEIGHTING_WK, true, RATE, 1.0};
    lhd_wbv_axis *a;
    assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_OK);
    feed(a, x, n, blocks[b]);
    lhd_wbv_axis_metrics m;
    assert_int_equal(lhd_wbv_axis_metrics_get(a, &m), LHD_OK);
    if (b == 0) ref = m;
    else assert_memory_equal(&m, &ref, sizeof m);
    lhd_wbv_axis_destroy(a);
  }
  assert_close(ref.mean_m_s2, 9.81, 1e-3);
  free(x);
}

/* Through the weighting: 8 Hz, amplitude 1.2 on top of gravity, 60 s, Wk. Unweighted r.m.s.
 * = sqrt(g^2 + A^2/2) exactly; weighted r.m.s. = A |Wk(8)| / sqrt2 (the first sample primes the
 * filter with gravity, and the 8 Hz start-up transient is negligible over 60 s). */
static void test_weighted_sine(void **state) {
  (void)state;
  const double A = 1.2, f = 8.0, g = 9.81;
  size_t n = (size_t)(60.0 * RATE);
  double *x = malloc(n * sizeof *x);
  assert_non_null(x);
  for (size_t i = 0; i < n; i++) x[i] = g + A * sin(TWO_PI * f * (double)i / RATE);
  lhd_wbv_axis_config cfg = {LHD_WEIGHTING_WK, true, RATE, 0.0 /* default 1 s */};
  lhd_wbv_axis *a;
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_OK);
  feed(a, x, n, 4096);
  lhd_wbv_axis_metrics m;
  assert_int_equal(lhd_wbv_axis_metrics_get(a, &m), LHD_OK);
  double w8 = lhd_weighting_magnitude(LHD_WEIGHTING_WK, f);
  assert_close(m.rms_m_s2, sqrt(g * g + A * A / 2.0), 1e-12);
  assert_close(m.mean_m_s2, g, 1e-12);
  assert_close(m.weighted_rms_m_s2, A * w8 / sqrt(2.0), 2e-3);
  assert_close(m.vdv_m_s175, A * w8 * pow(3.0 * 60.0 / 8.0, 0.25), 2e-3);
  assert_close(m.mtvv_m_s2, A * w8 / sqrt(2.0), 1e-2);
  lhd_wbv_axis_destroy(a);
  free(x);
}

static void test_vector_sum(void **state) {
  (void)state;
  const double a[3] = {0.3, 0.4, 0.5};
  const double *kh = lhd_wbv_health_k;
  const double kc[3] = {1.0, 1.0, 1.0};
  /* (1.4 * 0.3)^2 + (1.4 * 0.4)^2 + 0.5^2 = 0.1764 + 0.3136 + 0.25 = 0.74 */
  assert_close(lhd_wbv_vector_sum(a, kh), sqrt(0.74), 1e-15);
  assert_close(lhd_wbv_vector_sum(a, kc), sqrt(0.5), 1e-15);
  assert_true(isnan(lhd_wbv_vector_sum(NULL, kc)));
}

/* A day of three phases, by hand:
 *   phase 1: 3 h, aw = (0.2, 0.3, 0.6), VDV (1, 1, 5) measured over 600 s
 *   phase 2: 2.5 h, aw = (0.4, 0.1, 0.3), VDV (1, NaN, 3) over 300 s
 *   phase 3: 1 h, aw = (0.1, 0.1, 1.1), VDV (1, 1, 9) over 1800 s
 * A8_z = sqrt((0.36*3 + 0.09*2.5 + 1.21*1) / 8) = sqrt(2.515/8) = 0.5606915373
 * A8_x = 1.4 sqrt((0.04*3 + 0.16*2.5 + 0.01) / 8) = 1.4 sqrt(0.06625) = 0.3603470549
 * A8_y = 1.4 sqrt((0.09*3 + 0.01*2.5 + 0.01) / 8) = 1.4 sqrt(0.038125) = 0.2733587387
 * VDV_z^4 = 5^4 (10800/600) + 3^4 (9000/300) + 9^4 (3600/1800) = 11250 + 2430 + 13122 = 26802
 * VDV_x^4 = 1.4^4 (18 + 30 + 2) = 1.4^4 * 50; VDV_y unknown (NaN).
 * Highest A(8): z, 0.5607 > 0.5 (action exceeded), < 1.15; hours to action 6.5 (0.5/A8)^2. */
static void test_multi_phase_day(void **state) {
  (void)state;
  lhd_wbv_phase ph[3] = {
      {3.0 * 3600.0, {0.2, 0.3, 0.6}, {1.0, 1.0, 5.0}, 600.0},
      {2.5 * 3600.0, {0.4, 0.1, 0.3}, {1.0, NAN, 3.0}, 300.0},
      {1.0 * 3600.0, {0.1, 0.1, 1.1}, {1.0, 1.0, 9.0}, 1800.0},
  };
  lhd_wbv_exposure e;
  assert_int_equal(lhd_wbv_exposure_compute(ph, 3, NULL, &e), LHD_OK);
  assert_close(e.exposure_s, 6.5 * 3600.0, 1e-15);
  assert_close(e.a8_axis_m_s2[2], sqrt(2.515 / 8.0), 1e-14);
  assert_close(e.a8_axis_m_s2[0], 1.4 * sqrt(0.06625), 1e-14);
  assert_close(e.a8_axis_m_s2[1], 1.4 * sqrt(0.038125), 1e-14);
  assert_close(e.a8_m_s2, 0.5606915373, 1e-9);
  assert_int_equal(e.a8_axis, 2);
  assert_close(e.a8_vector_m_s2, sqrt(2.515 / 8.0 + 1.96 * 0.06625 + 1.96 * 0.038125), 1e-14);
  assert_close(e.vdv_axis_m_s175[2], pow(26802.0, 0.25), 1e-14);
  assert_close(e.vdv_axis_m_s175[0], 1.4 * pow(50.0, 0.25), 1e-14);
  assert_true(isnan(e.vdv_axis_m_s175[1]));
  assert_true(isnan(e.vdv_m_s175)); /* the highest axis is unknown while y is */

  lhd_wbv_eu_verdict v;
  assert_int_equal(lhd_wbv_eu_assess(&e, NULL, &v), LHD_OK);
  assert_true(v.a8_action_exceeded);
  assert_false(v.a8_limit_exceeded);
  assert_close(v.hours_to_a8_action, 6.5 * 0.25 / (2.515 / 8.0), 1e-13); /* 5.169 h */
  assert_close(v.hours_to_a8_limit, 6.5 * 1.3225 / (2.515 / 8.0), 1e-13);
  assert_false(v.vdv_action_exceeded);
  assert_true(isnan(v.hours_to_vdv_action));

  ph[1].vdv_m_s175[1] = 1.0; /* now every axis has a VDV: z governs with 26802^(1/4) = 12.795 */
  assert_int_equal(lhd_wbv_exposure_compute(ph, 3, NULL, &e), LHD_OK);
  assert_close(e.vdv_m_s175, pow(26802.0, 0.25), 1e-14);
  assert_int_equal(e.vdv_axis, 2);
  assert_int_equal(lhd_wbv_eu_assess(&e, NULL, &v), LHD_OK);
  assert_true(v.vdv_action_exceeded);
  assert_false(v.vdv_limit_exceeded);
  assert_close(v.hours_to_vdv_action, 6.5 * pow(9.1, 4) / 26802.0, 1e-13);  /* 1.663 h */
  assert_close(v.hours_to_vdv_limit, 6.5 * pow(21.0, 4) / 26802.0, 1e-13);  /* 47.17 h */

  /* comfort factors: k = 1 everywhere, the highest axis is still z */
  const double k1[3] = {1.0, 1.0, 1.0};
  assert_int_equal(lhd_wbv_exposure_compute(ph, 3, k1, &e), LHD_OK);
  assert_close(e.a8_axis_m_s2[0], sqrt(0.06625), 1e-14);
}

/* One 8-h phase with weighted r.m.s. (x, y, z); returns the EU verdict. */
static lhd_wbv_eu_verdict eu_of(double ax, double ay, double az, double vdv_z) {
  lhd_wbv_phase p = {LHD_WBV_T8_S, {ax, ay, az}, {0.0, 0.0, vdv_z}, LHD_WBV_T8_S};
  lhd_wbv_exposure e;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_OK);
  lhd_wbv_eu_verdict v;
  assert_int_equal(lhd_wbv_eu_assess(&e, NULL, &v), LHD_OK);
  return v;
}

static void test_eu_both_sides(void **state) {
  (void)state;
  /* z alone around 0.5 and 1.15 */
  assert_false(eu_of(0.0, 0.0, 0.499, 0.0).a8_action_exceeded);
  assert_true(eu_of(0.0, 0.0, 0.501, 0.0).a8_action_exceeded);
  assert_false(eu_of(0.0, 0.0, 1.149, 0.0).a8_limit_exceeded);
  assert_true(eu_of(0.0, 0.0, 1.151, 0.0).a8_limit_exceeded);
  /* x with k = 1.4: 0.5/1.4 = 0.35714 and 1.15/1.4 = 0.82143 */
  assert_false(eu_of(0.357, 0.0, 0.0, 0.0).a8_action_exceeded);
  assert_true(eu_of(0.358, 0.0, 0.0, 0.0).a8_action_exceeded);
  assert_false(eu_of(0.0, 0.821, 0.0, 0.0).a8_limit_exceeded);
  assert_true(eu_of(0.0, 0.822, 0.0, 0.0).a8_limit_exceeded);
  /* highest single axis, not the vector sum: 1.4 * 0.3 = 0.42 on x and y, 0.45 on z; the
   * health vector sum would be 0.745 */
  lhd_wbv_eu_verdict v = eu_of(0.3, 0.3, 0.45, 0.0);
  assert_false(v.a8_action_exceeded);
  /* VDV around 9.1 and 21 */
  assert_false(eu_of(0.1, 0.1, 0.1, 9.09).vdv_action_exceeded);
  assert_true(eu_of(0.1, 0.1, 0.1, 9.11).vdv_action_exceeded);
  assert_false(eu_of(0.1, 0.1, 0.1, 20.99).vdv_limit_exceeded);
  assert_true(eu_of(0.1, 0.1, 0.1, 21.01).vdv_limit_exceeded);
  /* hours: one 8-h phase at aw_z = 1: T = 8 (0.5/1)^2 = 2 h, 8 (1.15)^2 = 10.58 h;
   * VDV 10 over 8 h: T = 8 (9.1/10)^4 = 5.4863 h */
  v = eu_of(0.0, 0.0, 1.0, 10.0);
  assert_close(v.hours_to_a8_action, 2.0, 1e-14);
  assert_close(v.hours_to_a8_limit, 10.58, 1e-14);
  assert_close(v.hours_to_vdv_action, 8.0 * 0.68574961, 1e-8);
  /* no vibration: never reached */
  v = eu_of(0.0, 0.0, 0.0, 0.0);
  assert_true(isinf(v.hours_to_a8_action) && isinf(v.hours_to_vdv_limit));
  /* custom values */
  lhd_wbv_phase p = {LHD_WBV_T8_S, {0.0, 0.0, 0.6}, {0.0, 0.0, 1.0}, LHD_WBV_T8_S};
  lhd_wbv_exposure e;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_OK);
  lhd_wbv_eu_values custom = {0.7, 1.0, 9.1, 21.0};
  assert_int_equal(lhd_wbv_eu_assess(&e, &custom, &v), LHD_OK);
  assert_false(v.a8_action_exceeded);
  assert_close(v.hours_to_a8_action, 8.0 * (0.7 / 0.6) * (0.7 / 0.6), 1e-14);
  custom.a8_limit_m_s2 = 0.0;
  assert_int_equal(lhd_wbv_eu_assess(&e, &custom, &v), LHD_EINVAL);
  assert_int_equal(lhd_wbv_eu_assess(NULL, NULL, &v), LHD_EINVAL);
}

static enum lhd_wbv_zone zone_a8(double az, const lhd_wbv_caution_bounds *b) {
  lhd_wbv_phase p = {LHD_WBV_T8_S, {0.0, 0.0, az}, {0.0, 0.0, 1.0}, LHD_WBV_T8_S};
  lhd_wbv_exposure e;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_OK);
  lhd_wbv_caution_verdict c;
  assert_int_equal(lhd_wbv_caution_assess(&e, b, &c), LHD_OK);
  return c.a8_zone;
}

static void test_caution_zone(void **state) {
  (void)state;
  assert_int_equal(zone_a8(0.449, NULL), LHD_WBV_ZONE_BELOW);
  assert_int_equal(zone_a8(0.45, NULL), LHD_WBV_ZONE_WITHIN);
  assert_int_equal(zone_a8(0.9, NULL), LHD_WBV_ZONE_WITHIN);
  assert_int_equal(zone_a8(0.901, NULL), LHD_WBV_ZONE_ABOVE);
  lhd_wbv_caution_bounds b = {0.43, 0.87, 8.5, 17.0};
  assert_int_equal(zone_a8(0.44, &b), LHD_WBV_ZONE_WITHIN);
  assert_int_equal(zone_a8(0.88, &b), LHD_WBV_ZONE_ABOVE);
  /* 4 h at 0.6 m/s^2: A(8) = 0.6 sqrt(1/2) = 0.424 -> below (equation B.1 scaling) */
  lhd_wbv_phase p = {4.0 * 3600.0, {0.0, 0.0, 0.6}, {0.0, 0.0, 12.0}, 4.0 * 3600.0};
  lhd_wbv_exposure e;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_OK);
  lhd_wbv_caution_verdict c;
  assert_int_equal(lhd_wbv_caution_assess(&e, NULL, &c), LHD_OK);
  assert_int_equal(c.a8_zone, LHD_WBV_ZONE_BELOW);
  assert_int_equal(c.vdv_zone, LHD_WBV_ZONE_WITHIN); /* 12 in 8.5-17 */
  assert_true(c.bounds.a8_lower_m_s2 == 0.45 && c.bounds.a8_upper_m_s2 == 0.90);
  assert_string_equal(lhd_wbv_zone_name(c.a8_zone), "below");
  assert_string_equal(lhd_wbv_zone_name(LHD_WBV_ZONE_WITHIN), "within");
  assert_string_equal(lhd_wbv_zone_name(LHD_WBV_ZONE_ABOVE), "above");
  assert_string_equal(lhd_wbv_zone_name(LHD_WBV_ZONE_UNKNOWN), "unknown");
  p.vdv_m_s175[0] = NAN;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_OK);
  assert_int_equal(lhd_wbv_caution_assess(&e, NULL, &c), LHD_OK);
  assert_int_equal(c.vdv_zone, LHD_WBV_ZONE_UNKNOWN);
  b.a8_lower_m_s2 = 0.9; /* lower > upper */
  assert_int_equal(lhd_wbv_caution_assess(&e, &b, &c), LHD_EINVAL);
  b = (lhd_wbv_caution_bounds){0.45, 0.9, NAN, 17.0};
  assert_int_equal(lhd_wbv_caution_assess(&e, &b, &c), LHD_EINVAL);
}

static void expect_classes(double a, size_t n, const char *l1, const char *l2) {
  const char *labels[6] = {NULL};
  assert_int_equal(lhd_wbv_comfort_classes(a, labels, 6), n);
  if (n >= 1) assert_string_equal(labels[0], l1);
  if (n >= 2) assert_string_equal(labels[1], l2);
}

static void test_comfort_classes(void **state) {
  (void)state;
  expect_classes(0.2, 1, "not uncomfortable", NULL);
  expect_classes(0.315, 1, "a little uncomfortable", NULL);
  expect_classes(0.4, 1, "a little uncomfortable", NULL);
  expect_classes(0.55, 2, "a little uncomfortable", "fairly uncomfortable");
  expect_classes(0.7, 1, "fairly uncomfortable", NULL);
  expect_classes(0.9, 2, "fairly uncomfortable", "uncomfortable");
  expect_classes(1.1, 1, "uncomfortable", NULL);
  expect_classes(1.3, 2, "uncomfortable", "very uncomfortable");
  expect_classes(2.0, 1, "very uncomfortable", NULL); /* "greater than 2" is strict */
  expect_classes(2.2, 2, "very uncomfortable", "extremely uncomfortable");
  expect_classes(3.0, 1, "extremely uncomfortable", NULL);
  const char *one[1] = {NULL};
  assert_int_equal(lhd_wbv_comfort_classes(0.9, one, 1), 2); /* counts beyond max */
  assert_string_equal(one[0], "fairly uncomfortable");
  assert_int_equal(lhd_wbv_comfort_classes(0.9, NULL, 0), 2);
  assert_int_equal(lhd_wbv_comfort_classes(NAN, one, 1), 0);
  assert_int_equal(lhd_wbv_comfort_classes(-1.0, one, 1), 0);
}

static void test_errors(void **state) {
  (void)state;
  lhd_wbv_axis *a = NULL;
  lhd_wbv_axis_config cfg = {LHD_WEIGHTING_WK, true, 100.0, 1.0};
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_ERANGE); /* below 250 Hz */
  cfg.rate_hz = NAN;
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_EINVAL);
  cfg.rate_hz = RATE;
  cfg.mtvv_window_s = -1.0;
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_EINVAL);
  cfg.mtvv_window_s = 1e-4; /* shorter than a sample */
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_EINVAL);
  assert_int_equal(lhd_wbv_axis_create(NULL, &a), LHD_EINVAL);
  assert_null(a);
  cfg.mtvv_window_s = 1.0;
  assert_int_equal(lhd_wbv_axis_create(&cfg, &a), LHD_OK);
  lhd_wbv_axis_metrics m;
  assert_int_equal(lhd_wbv_axis_metrics_get(a, &m), LHD_EINVAL); /* nothing fed yet */
  double bad[3] = {1.0, NAN, 2.0};
  assert_int_equal(lhd_wbv_axis_feed(a, bad, 3), LHD_EINVAL);
  assert_int_equal(lhd_wbv_axis_feed(a, NULL, 3), LHD_EINVAL);
  assert_int_equal(lhd_wbv_axis_feed(a, NULL, 0), LHD_OK);
  assert_int_equal(lhd_wbv_axis_metrics_get(a, &m), LHD_EINVAL); /* the bad block was dropped */
  double ok[3] = {0.0, 0.0, 0.0};
  assert_int_equal(lhd_wbv_axis_feed(a, ok, 3), LHD_OK);
  assert_int_equal(lhd_wbv_axis_metrics_get(a, &m), LHD_OK);
  assert_int_equal(m.samples, 3);
  assert_true(isnan(m.mtvv_m_s2));   /* shorter than one window */
  assert_true(isnan(m.crest_factor)); /* no vibration */
  lhd_wbv_axis_destroy(a);
  lhd_wbv_axis_destroy(NULL);

  lhd_wbv_exposure e;
  lhd_wbv_phase p = {0.0, {0.1, 0.1, 0.1}, {1.0, 1.0, 1.0}, 10.0};
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_EINVAL); /* duration 0 */
  p.duration_s = 100.0;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 0, NULL, &e), LHD_EINVAL);
  assert_int_equal(lhd_wbv_exposure_compute(NULL, 1, NULL, &e), LHD_EINVAL);
  p.aw_m_s2[1] = -0.1;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_EINVAL);
  p.aw_m_s2[1] = 0.1;
  p.measured_s = 0.0;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_EINVAL);
  p.measured_s = 10.0;
  p.vdv_m_s175[2] = INFINITY;
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_EINVAL);
  p.vdv_m_s175[2] = 1.0;
  const double kbad[3] = {1.0, NAN, 1.0};
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, kbad, &e), LHD_EINVAL);
  assert_int_equal(lhd_wbv_exposure_compute(&p, 1, NULL, &e), LHD_OK);
  lhd_wbv_caution_verdict c;
  assert_int_equal(lhd_wbv_caution_assess(NULL, NULL, &c), LHD_EINVAL);
}


/* A record in two pieces, each evaluated on its own and combined, against the whole record:
 * r.m.s., weighted r.m.s. and VDV are sums of squares and fourth powers, so they agree to
 * rounding; peak and MTVV are the larger piece's (the loud window lies inside piece 2). */
static void combine_pieces(void **state) {
  (void)state;
  const size_t n1 = 3000, n2 = 5000;
  double *x = malloc((n1 + n2) * sizeof *x);
  assert_non_null(x);
  for (size_t k = 0; k < n1 + n2; k++) {
    double t = (double)k / RATE;
    x[k] = 0.2 + sin(TWO_PI * 3.0 * t) * (k > n1 + 1000 && k < n1 + 1500 ? 4.0 : 1.0);
  }
  lhd_wbv_axis_metrics whole = metrics_of(x, n1 + n2, 512), parts[2], both;
  parts[0] = metrics_of(x, n1, 512);
  parts[1] = metrics_of(x + n1, n2, 512);
  assert_int_equal(lhd_wbv_axis_metrics_combine(parts, 2, &both), LHD_OK);
  assert_int_equal(both.samples, n1 + n2);
  assert_close(both.duration_s, whole.duration_s, 1e-15);
  assert_close(both.mean_m_s2, whole.mean_m_s2, 1e-12);
  assert_close(both.rms_m_s2, whole.rms_m_s2, 1e-12);
  assert_close(both.weighted_rms_m_s2, whole.weighted_rms_m_s2, 1e-12);
  assert_close(both.vdv_m_s175, whole.vdv_m_s175, 1e-12);
  assert_close(both.peak_m_s2, whole.peak_m_s2, 0);
  assert_close(both.mtvv_m_s2, whole.mtvv_m_s2, 1e-12);
  assert_close(both.crest_factor, whole.peak_m_s2 / whole.weighted_rms_m_s2, 1e-12);
  assert_int_equal(both.crest_factor_exceeded, whole.crest_factor_exceeded);
  assert_int_equal(lhd_wbv_axis_metrics_combine(parts, 0, &both), LHD_EINVAL);
  free(x);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(combine_pieces),
      cmocka_unit_test(test_sine),          cmocka_unit_test(test_sine_burst),
      cmocka_unit_test(test_square_pulses), cmocka_unit_test(test_block_invariance),
      cmocka_unit_test(test_weighted_sine), cmocka_unit_test(test_vector_sum),
      cmocka_unit_test(test_multi_phase_day), cmocka_unit_test(test_eu_both_sides),
      cmocka_unit_test(test_caution_zone),  cmocka_unit_test(test_comfort_classes),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
