/* ISO 2631-5:2018: the transfer function against its factors evaluated by hand, the digital
 * filter against the analog function, the dose of sines and of half-sine shock trains against
 * the closed form of the peak sum, the daily-dose scaling, and Annex C against its worked
 * example and Table C.2. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_iso2631_5.h"

#define TWO_PI 6.283185307179586476925286766559

static void assert_close(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want)))
    fail_msg("got %.15g, want %.15g (rel %.3g)", got, want, fabs(got - want) / fabs(want));
}

/* H at 0 Hz is 1; at the first pole's frequency (w = 31 rad/s) and at 10 Hz, the product of the
 * factors written out with the published numbers. */
static void transfer_by_hand(void **state) {
  (void)state;
  double re, im;
  assert_int_equal(lhd_iso2631_5_transfer(0.0, &re, &im), LHD_OK);
  assert_close(re, 1.0, 1e-15);
  assert_true(fabs(im) < 1e-15);
  const double f[] = {31.0 / TWO_PI, 10.0, 2.0};
  for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
    double complex s = I * TWO_PI * f[i];
    double complex h = 1.0 + 2.0 * 0.35 * s / 34.0 + (s / 34.0) * (s / 34.0);
    h /= 1.0 + 2.0 * 0.21 * s / 31.0 + (s / 31.0) * (s / 31.0);
    h /= 1.0 + 2.0 * 0.88 * s / 230.0 + (s / 230.0) * (s / 230.0);
    h /= 1.0 + 2.0 * 0.80 * s / 260.0 + (s / 260.0) * (s / 260.0);
    h /= 1.0 + 2.0 * 0.40 * s / 320.0 + (s / 320.0) * (s / 320.0);
    h /= 1.0 + 2.0 * 0.75 * s / 380.0 + (s / 380.0) * (s / 380.0);
    h /= 1.0 + 2.0 * 0.65 * s / 420.0 + (s / 420.0) * (s / 420.0);
    assert_int_equal(lhd_iso2631_5_transfer(f[i], &re, &im), LHD_OK);
    assert_close(re, creal(h), 1e-12);
    assert_close(im, cimag(h), 1e-12);
  }
  /* at w = 31 rad/s the first pole factor is j 0.42 alone: |H| there is about 1/0.42 times the
     zero factor's magnitude, the other factors being near 1 */
  assert_int_equal(lhd_iso2631_5_transfer(31.0 / TWO_PI, &re, &im), LHD_OK);
  double zero_mag = cabs(1.0 - (31.0 / 34.0) * (31.0 / 34.0) + I * 0.7 * 31.0 / 34.0);
  assert_close(hypot(re, im), zero_mag / 0.42, 0.02);
}

/* The digital filter against the analog H up to 20 Hz: within 3.5 % in magnitude at 160 Hz,
 * 1.5 % at 250 Hz, 0.4 % at 500 Hz and 0.1 % at 1 kHz (the bound lhd_iso2631_5.h states). */
static void digital_matches_analog(void **state) {
  (void)state;
  const double rates[] = {160.0, 250.0, 500.0, 1000.0};
  const double tol[] = {3.5e-2, 1.5e-2, 4e-3, 1e-3};
  for (size_t r = 0; r < 4; r++) {
    lhd_iso2631_5_z *z = NULL;
    assert_int_equal(lhd_iso2631_5_z_create(rates[r], false, &z), LHD_OK);
    for (double f = 0.0; f <= 20.0; f += 0.25) {
      double dr, di, ar, ai;
      assert_int_equal(lhd_iso2631_5_z_response(z, f, &dr, &di), LHD_OK);
      assert_int_equal(lhd_iso2631_5_transfer(f, &ar, &ai), LHD_OK);
      if (fabs(hypot(dr, di) - hypot(ar, ai)) > tol[r] * hypot(ar, ai))
        fail_msg("rate %g Hz, f %g Hz: |Hd| %.6g, |H| %.6g", rates[r], f, hypot(dr, di),
                 hypot(ar, ai));
    }
    lhd_iso2631_5_z_destroy(z);
  }
  /* the conditioning high-pass: 0 at 0 Hz, 1/sqrt 2 at its corner (relative to the rest) */
  lhd_iso2631_5_z *c = NULL, *p = NULL;
  assert_int_equal(lhd_iso2631_5_z_create(500.0, true, &c), LHD_OK);
  assert_int_equal(lhd_iso2631_5_z_create(500.0, false, &p), LHD_OK);
  double cr, ci, pr, pi;
  lhd_iso2631_5_z_response(c, 0.0, &cr, &ci);
  assert_true(hypot(cr, ci) < 1e-12);
  lhd_iso2631_5_z_response(c, LHD_ISO2631_5_HIGHPASS_HZ, &cr, &ci);
  lhd_iso2631_5_z_response(p, LHD_ISO2631_5_HIGHPASS_HZ, &pr, &pi);
  assert_close(hypot(cr, ci) / hypot(pr, pi), sqrt(0.5), 1e-6);
  lhd_iso2631_5_z_destroy(c);
  lhd_iso2631_5_z_destroy(p);
}

/* A sine of amplitude A at f: once settled every positive half-wave of the response is one peak
 * A |H(f)|, so 100 cycles add 100 (A |H|)^6 to the peak sum. */
static void sine_peaks(void **state) {
  (void)state;
  const double rate = 500.0, A = 3.0, fs[] = {2.0, 5.0};
  for (size_t i = 0; i < 2; i++) {
    double f = fs[i], hr, hi;
    lhd_iso2631_5_transfer(f, &hr, &hi);
    double mag = hypot(hr, hi), phase = atan2(hi, hr);
    /* settle for 5 s plus the part of a cycle after which the response is at its minimum */
    double t_b = 5.0 + (0.75 - phase / TWO_PI) / f;
    size_t n1 = (size_t)llround(t_b * rate), n2 = (size_t)llround(100.0 * rate / f);
    double *x = malloc((n1 + n2) * sizeof *x);
    assert_non_null(x);
    for (size_t k = 0; k < n1 + n2; k++) x[k] = A * sin(TWO_PI * f * (double)k / rate);
    lhd_iso2631_5_z *z = NULL;
    assert_int_equal(lhd_iso2631_5_z_create(rate, false, &z), LHD_OK);
    lhd_iso2631_5_dose d1, d2;
    assert_int_equal(lhd_iso2631_5_z_feed(z, x, n1), LHD_OK);
    assert_int_equal(lhd_iso2631_5_z_dose(z, &d1), LHD_OK);
    assert_int_equal(lhd_iso2631_5_z_feed(z, x + n1, n2), LHD_OK);
    assert_int_equal(lhd_iso2631_5_z_dose(z, &d2), LHD_OK);
    assert_int_equal(d2.peaks - d1.peaks, 100);
    assert_close(pow((d2.sum_peak6 - d1.sum_peak6) / 100.0, 1.0 / 6.0), A * mag, 2e-3);
    assert_close(d2.duration_s, (double)(n1 + n2) / rate, 1e-15);
    lhd_iso2631_5_z_destroy(z);
    free(x);
  }
}

/* n identical half-sine shocks far apart: the peak sum is n times one shock's, so
 * Dz_n = Dz_1 n^(1/6); each shock has one dominant peak, so Dz_n = 1.07 P n^(1/6) with P the
 * largest response peak. A slow shock (0.5 s, well below the 4.9 Hz resonance) is passed
 * nearly unchanged: P is close to its amplitude. */
static void half_sine_train(void **state) {
  (void)state;
  const double rate = 500.0, A = 20.0, tau = 0.5, spacing = 3.0;
  const size_t n_shocks = 7, per = (size_t)(spacing * rate);
  double *x = calloc(per * n_shocks, sizeof *x);
  assert_non_null(x);
  for (size_t s = 0; s < n_shocks; s++)
    for (size_t k = 0; k < (size_t)(tau * rate); k++)
      x[s * per + 100 + k] = A * sin((TWO_PI / 2.0) * (double)k / (tau * rate));
  lhd_iso2631_5_dose one, train;
  assert_int_equal(lhd_iso2631_5_dose_of(x, per, rate, false, &one), LHD_OK);
  assert_int_equal(lhd_iso2631_5_dose_of(x, per * n_shocks, rate, false, &train), LHD_OK);
  assert_close(train.dz_m_s2, one.dz_m_s2 * pow((double)n_shocks, 1.0 / 6.0), 1e-6);
  assert_close(train.dz_m_s2, 1.07 * train.max_peak_m_s2 * pow((double)n_shocks, 1.0 / 6.0),
               1e-3);
  assert_close(train.max_peak_m_s2, A, 0.05);
  free(x);
}

/* A constant (gravity) through the conditioned evaluator gives no dose; added to a shock train,
 * it changes the dose little. A restart between pieces keeps the peaks: the dose of two pieces
 * is the dose of their summed peak sums. */
static void conditioning_and_restart(void **state) {
  (void)state;
  const double rate = 500.0;
  const size_t n = 20000;
  double *x = malloc(n * sizeof *x), *g = malloc(n * sizeof *g);
  assert_non_null(x);
  assert_non_null(g);
  for (size_t k = 0; k < n; k++) {
    double t = (double)k / rate;
    x[k] = 5.0 * sin(TWO_PI * 5.0 * t) * (fmod(t, 2.0) < 0.2 ? 1.0 : 0.0);
    g[k] = 9.81 + x[k];
  }
  lhd_iso2631_5_dose d, dg, dc;
  double *c = malloc(n * sizeof *c);
  assert_non_null(c);
  for (size_t k = 0; k < n; k++) c[k] = 9.81;
  assert_int_equal(lhd_iso2631_5_dose_of(c, n, rate, true, &dc), LHD_OK);
  assert_true(dc.dz_m_s2 < 1e-9);
  assert_int_equal(lhd_iso2631_5_dose_of(x, n, rate, false, &d), LHD_OK);
  assert_int_equal(lhd_iso2631_5_dose_of(g, n, rate, true, &dg), LHD_OK);
  assert_close(dg.dz_m_s2, d.dz_m_s2, 0.01);
  lhd_iso2631_5_dose a, b, ab;
  lhd_iso2631_5_dose_of(x, n / 2, rate, false, &a);
  lhd_iso2631_5_dose_of(x + n / 2, n / 2, rate, false, &b);
  lhd_iso2631_5_z *z = NULL;
  assert_int_equal(lhd_iso2631_5_z_create(rate, false, &z), LHD_OK);
  lhd_iso2631_5_z_feed(z, x, n / 2);
  lhd_iso2631_5_z_restart(z);
  lhd_iso2631_5_z_feed(z, x + n / 2, n / 2);
  lhd_iso2631_5_z_dose(z, &ab);
  assert_int_equal(ab.peaks, a.peaks + b.peaks);
  assert_close(ab.sum_peak6, a.sum_peak6 + b.sum_peak6, 1e-12);
  lhd_iso2631_5_z_destroy(z);
  free(x);
  free(g);
  free(c);
}

/* Formula 4: a day 64 times the measurement doubles Dz; formula 5 by hand for two tasks. */
static void daily_dose(void **state) {
  (void)state;
  lhd_iso2631_5_task t = {10.0, 600.0, 64.0 * 600.0};
  double dzd;
  assert_int_equal(lhd_iso2631_5_daily_dose(&t, 1, &dzd), LHD_OK);
  assert_close(dzd, 20.0, 1e-14);
  t.daily_s = 3600.0;
  assert_int_equal(lhd_iso2631_5_daily_dose(&t, 1, &dzd), LHD_OK);
  assert_close(dzd, 10.0 * pow(6.0, 1.0 / 6.0), 1e-14);
  lhd_iso2631_5_task two[2] = {{10.0, 600.0, 2.5 * 3600.0}, {4.0, 300.0, 4.0 * 3600.0}};
  assert_int_equal(lhd_iso2631_5_daily_dose(two, 2, &dzd), LHD_OK);
  assert_close(dzd, pow(1e6 * 15.0 + 4096.0 * 48.0, 1.0 / 6.0), 1e-14);
  two[1].measured_s = 0.0;
  assert_int_equal(lhd_iso2631_5_daily_dose(two, 2, &dzd), LHD_EINVAL);
  assert_int_equal(lhd_iso2631_5_daily_dose(two, 0, &dzd), LHD_EINVAL);
}

/* Annex C worked example (as quoted with the values of lhd_iso2631_5.h): five response peaks of
 * 40 m/s^2 a day give Dzd 55.97 m/s^2; a male exposed from 20 for 20 years at 120 days a year
 * has R 1.22 and P 0.37; a female's Sd is 1.40 MPa. Table C.2: the R listed for 10, 50 and 90 %
 * risk give P = 0.10, 0.50, 0.90 (to the table's two decimals of R). */
static void annex_c(void **state) {
  (void)state;
  const double peaks[5] = {40.0, 40.0, 40.0, 40.0, 40.0};
  double dz = lhd_iso2631_5_dz_from_peaks(peaks, 5);
  assert_true(fabs(dz - 55.97) < 0.005);
  lhd_iso2631_5_person male = {LHD_ISO2631_5_MALE, 20.0, 20, 120.0};
  lhd_iso2631_5_risk r;
  assert_int_equal(lhd_iso2631_5_assess(dz, &male, &r), LHD_OK);
  assert_true(fabs(r.r - 1.22) < 0.005);
  assert_true(fabs(r.p_injury - 0.37) < 0.005);
  assert_close(r.sd_mpa, 0.029 * dz, 1e-15);
  assert_close(r.s_stat_mpa, 0.029 * 9.81, 1e-15);
  lhd_iso2631_5_person female = {LHD_ISO2631_5_FEMALE, 20.0, 20, 120.0};
  assert_int_equal(lhd_iso2631_5_assess(dz, &female, &r), LHD_OK);
  assert_true(fabs(r.sd_mpa - 1.40) < 0.005);
  const double rm[3] = {0.72, 1.42, 2.17}, rf[3] = {0.52, 0.87, 1.20}, p[3] = {0.1, 0.5, 0.9};
  for (int i = 0; i < 3; i++) {
    assert_true(fabs(lhd_iso2631_5_probability(rm[i], LHD_ISO2631_5_MALE) - p[i]) < 0.01);
    assert_true(fabs(lhd_iso2631_5_probability(rf[i], LHD_ISO2631_5_FEMALE) - p[i]) < 0.01);
  }
  assert_true(lhd_iso2631_5_probability(0.0, LHD_ISO2631_5_MALE) == 0.0);
  /* R by hand for one year: Sd N^(1/6) / (6.75 - 0.052 b - 0.029 9.81) */
  lhd_iso2631_5_person one = {LHD_ISO2631_5_MALE, 30.0, 1, 200.0};
  assert_int_equal(lhd_iso2631_5_assess(10.0, &one, &r), LHD_OK);
  assert_close(r.r, 0.29 * pow(200.0, 1.0 / 6.0) / (6.75 - 0.052 * 30.0 - 0.029 * 9.81), 1e-14);
  /* the strength runs out before 124 years of age: beyond the model */
  lhd_iso2631_5_person old = {LHD_ISO2631_5_MALE, 100.0, 40, 200.0};
  assert_int_equal(lhd_iso2631_5_assess(10.0, &old, &r), LHD_ERANGE);
  old.years = 0;
  assert_int_equal(lhd_iso2631_5_assess(10.0, &old, &r), LHD_EINVAL);
}

static void errors(void **state) {
  (void)state;
  lhd_iso2631_5_z *z = NULL;
  assert_int_equal(lhd_iso2631_5_z_create(100.0, true, &z), LHD_ERANGE);
  assert_int_equal(lhd_iso2631_5_z_create(NAN, true, &z), LHD_EINVAL);
  assert_null(z);
  assert_int_equal(lhd_iso2631_5_z_create(500.0, true, &z), LHD_OK);
  double bad[2] = {1.0, NAN};
  assert_int_equal(lhd_iso2631_5_z_feed(z, bad, 2), LHD_EINVAL);
  lhd_iso2631_5_dose d;
  assert_int_equal(lhd_iso2631_5_z_dose(z, &d), LHD_OK);
  assert_int_equal(d.samples, 0);
  assert_true(d.dz_m_s2 == 0.0);
  lhd_iso2631_5_z_destroy(z);
  lhd_iso2631_5_z_destroy(NULL);
  enum lhd_iso2631_5_sex s;
  assert_int_equal(lhd_iso2631_5_sex_parse("female", &s), LHD_OK);
  assert_int_equal(s, LHD_ISO2631_5_FEMALE);
  assert_int_equal(lhd_iso2631_5_sex_parse("x", &s), LHD_EINVAL);
  assert_true(isnan(lhd_iso2631_5_dz_from_peaks(bad, 2)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(transfer_by_hand),   cmocka_unit_test(digital_matches_analog),
      cmocka_unit_test(sine_peaks),         cmocka_unit_test(half_sine_train),
      cmocka_unit_test(conditioning_and_restart), cmocka_unit_test(daily_dose),
      cmocka_unit_test(annex_c),            cmocka_unit_test(errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
