/* One-third-octave bands (core/lhd_octave_bands.h): the IEC 61260 base-10 band edges, the band
 * r.m.s. of a pure sine (A / sqrt 2 in its band) and of band-limited noise made of known lines
 * (the sum of their mean squares per band), the band energies adding up to the time-domain mean
 * square, the weighting applied per bin, the statistical error 1 / sqrt(B T_e) of a band power
 * of white Gaussian noise against the scatter over independent records, the integration of a
 * tabulated PSD against closed forms, and the refusal of bands a log cannot support. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_octave_bands.h"
#include "lhd_weighting.h"
#include "test_helpers.h"

static void test_band_edges(void **state) {
  (void)state;
  lhd_octave_band b[LHD_OCTAVE_BANDS_MAX];
  size_t n = 0;
  assert_int_equal(lhd_octave_bands_between(0.5, 80, b, LHD_OCTAVE_BANDS_MAX, &n), LHD_OK);
  assert_int_equal(n, 23);
  assert_int_equal(b[0].n, -33);
  assert_int_equal(b[22].n, -11);
  assert_close(b[0].center_hz, 0.50118723362727224, 1e-14); /* 10^(-0.3) */
  assert_close(b[9].center_hz, 3.9810717055349722, 1e-14);  /* 10^0.6 */
  assert_close(b[22].center_hz, 79.432823472428154, 1e-14); /* 10^1.9 */
  for (size_t k = 0; k < n; k++) {
    assert_close(b[k].upper_hz / b[k].lower_hz, pow(10.0, 0.1), 1e-13);
    assert_close(b[k].center_hz, sqrt(b[k].lower_hz * b[k].upper_hz), 1e-13);
    if (k) assert_true(b[k].lower_hz == b[k - 1].upper_hz); /* contiguous, no gap */
  }
  assert_int_equal(lhd_octave_bands_between(0.5, 80, b, 10, &n), LHD_ERANGE);
  assert_int_equal(lhd_octave_bands_between(0, 80, b, LHD_OCTAVE_BANDS_MAX, &n), LHD_EINVAL);
  assert_int_equal(lhd_octave_bands_between(8, 4, b, LHD_OCTAVE_BANDS_MAX, &n), LHD_EINVAL);
}

/* Index of the band holding f. */
static size_t band_of(const lhd_octave_band *b, size_t n, double f) {
  for (size_t k = 0; k < n; k++)
    if (f >= b[k].lower_hz && f < b[k].upper_hz) return k;
  fail_msg("%g Hz in no band", f);
  return 0;
}

static void test_sine(void **state) {
  (void)state;
  const double rate = 250, amp = 0.8, f0 = 1.0, T = 120;
  size_t n = (size_t)(rate * T);
  double *x = malloc(n * sizeof *x);
  for (size_t i = 0; i < n; i++) x[i] = 9.81 + amp * sin(2 * LHD_PI * f0 * (double)i / rate + 0.3);
  lhd_octave_band b[LHD_OCTAVE_BANDS_MAX];
  size_t nb = 0;
  double p[LHD_OCTAVE_BANDS_MAX], pw[LHD_OCTAVE_BANDS_MAX];
  lhd_octave_bands_between(0.5, 80, b, LHD_OCTAVE_BANDS_MAX, &nb);
  assert_int_equal(lhd_octave_bands_signal(x, n, rate, b, nb, LHD_WEIGHTING_WK, p, pw, NULL), 0);
  size_t k0 = band_of(b, nb, f0);
  /* the mean (gravity) removed, the sine's mean square amp^2 / 2 in its own band */
  assert_close(sqrt(p[k0]), amp / sqrt(2.0), 1e-4);
  double wk = lhd_weighting_magnitude(LHD_WEIGHTING_WK, f0);
  assert_close(sqrt(pw[k0]), wk * amp / sqrt(2.0), 2e-4);
  for (size_t k = 0; k < nb; k++)
    if (k != k0) assert_true(sqrt(p[k]) < 1e-3 * amp); /* Hann leakage beyond the neighbours */
  free(x);
}

/* Lines at chosen frequencies (each well inside a band), random phases: each band's power is the
 * sum of its lines' A^2 / 2, and all bands together the time-domain variance. */
static void test_band_limited_noise(void **state) {
  (void)state;
  const double rate = 500, T = 120;
  size_t n = (size_t)(rate * T);
  lhd_octave_band b[LHD_OCTAVE_BANDS_MAX];
  size_t nb = 0;
  lhd_octave_bands_between(0.8, 40, b, LHD_OCTAVE_BANDS_MAX, &nb);
  double expect[LHD_OCTAVE_BANDS_MAX] = {0}, *x = calloc(n, sizeof *x);
  uint64_t s = 12345;
  for (size_t k = 0; k < nb; k++)
    for (int line = 0; line < 3; line++) { /* three lines per band, a quarter apart */
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      double u = (double)(s >> 11) / 9007199254740992.0;
      double f = b[k].lower_hz + (0.25 + 0.25 * line) * (b[k].upper_hz - b[k].lower_hz);
      double amp = 0.05 + 0.1 * u, phase = 2 * LHD_PI * u;
      expect[k] += amp * amp / 2;
      for (size_t i = 0; i < n; i++) x[i] += amp * cos(2 * LHD_PI * f * (double)i / rate + phase);
    }
  double p[LHD_OCTAVE_BANDS_MAX], mean = 0, var = 0, total = 0;
  assert_int_equal(lhd_octave_bands_signal(x, n, rate, b, nb, 0, p, NULL, NULL), 0);
  for (size_t k = 0; k < nb; k++) {
    assert_close(p[k], expect[k], 0.01);
    total += p[k];
  }
  for (size_t i = 0; i < n; i++) mean += x[i] / (double)n;
  for (size_t i = 0; i < n; i++) var += (x[i] - mean) * (x[i] - mean) / (double)n;
  assert_close(total, var, 0.005);
  free(x);
}

/* Box-Muller standard normal from a 64-bit LCG. */
static double gauss(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  double u1 = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  double u2 = (double)(*s >> 11) / 9007199254740992.0;
  return sqrt(-2 * log(u1)) * cos(2 * LHD_PI * u2);
}

/* White noise of variance 1 at rate fs has the one-sided PSD 2 / fs: E[P] = 2 B / fs. The
 * relative scatter of P over records, pooled over bands 1-10 Hz, against 1 / sqrt(B T_e). */
static void test_statistical_error(void **state) {
  (void)state;
  const double rate = 250, T = 40;
  const int records = 40;
  size_t n = (size_t)(rate * T), nb = 0;
  lhd_octave_band b[LHD_OCTAVE_BANDS_MAX];
  lhd_octave_bands_between(1, 10, b, LHD_OCTAVE_BANDS_MAX, &nb);
  double te = lhd_octave_effective_duration(n, rate);
  /* long-record limit of the Hann window: T (3/8)^2 / (35/128) */
  assert_close(te, T * (9.0 / 64.0) / (35.0 / 128.0), 1e-3);
  double *x = malloc(n * sizeof *x), ratio_sum = 0;
  uint64_t s = 7;
  size_t count = 0;
  for (int r = 0; r < records; r++) {
    for (size_t i = 0; i < n; i++) x[i] = gauss(&s);
    double p[LHD_OCTAVE_BANDS_MAX];
    assert_int_equal(lhd_octave_bands_signal(x, n, rate, b, nb, 0, p, NULL, NULL), 0);
    for (size_t k = 0; k < nb; k++) {
      double width = b[k].upper_hz - b[k].lower_hz, expect = 2 * width / rate;
      double rel = p[k] / expect - 1, predicted = 1 / sqrt(width * te);
      ratio_sum += rel * rel / (predicted * predicted);
      count++;
    }
  }
  /* chi-square-like: mean of (error / predicted sigma)^2 is 1 within the pooled scatter
     (sqrt(2 / 400) = 7 % for 400 band records; the bands' records are independent) */
  double ratio = ratio_sum / (double)count;
  print_message("band power scatter / predicted, squared: %.3f over %zu band records\n", ratio,
                count);
  assert_true(ratio > 0.75 && ratio < 1.25);
  free(x);
}

static void test_integrate(void **state) {
  (void)state;
  lhd_octave_band b[LHD_OCTAVE_BANDS_MAX];
  size_t nb = 0;
  lhd_octave_bands_between(1, 10, b, LHD_OCTAVE_BANDS_MAX, &nb);
  size_t per = 8, n = nb * per + 1;
  double f[256], psd[256], p[LHD_OCTAVE_BANDS_MAX];
  assert_int_equal(lhd_octave_bands_grid(b, nb, per, f), 0);
  assert_close(f[0], b[0].lower_hz, 1e-14);
  assert_close(f[n - 1], b[nb - 1].upper_hz, 1e-14);
  for (size_t k = 0; k < n; k++) psd[k] = 3.0 + 2.0 * f[k]; /* linear: trapezoid is exact */
  assert_int_equal(lhd_octave_bands_integrate(f, psd, n, 1, b, nb, p), 0);
  for (size_t k = 0; k < nb; k++) {
    double lo = b[k].lower_hz, hi = b[k].upper_hz;
    assert_close(p[k], 3.0 * (hi - lo) + (hi * hi - lo * lo), 1e-12);
  }
  /* a coarse grid that does not hit the edges: edges interpolated, still exact for a line */
  double g[3] = {0.5, 4.0, 20.0}, q[3];
  for (int k = 0; k < 3; k++) q[k] = 1.0 + g[k];
  assert_int_equal(lhd_octave_bands_integrate(g, q, 3, 1, b, nb, p), 0);
  for (size_t k = 0; k < nb; k++) {
    double lo = b[k].lower_hz, hi = b[k].upper_hz;
    assert_close(p[k], (hi - lo) + 0.5 * (hi * hi - lo * lo), 1e-12);
  }
  double bad[2] = {2.0, 1.0};
  assert_int_equal(lhd_octave_bands_integrate(bad, q, 2, 1, b, nb, p), LHD_EINVAL);
}

static void test_supported(void **state) {
  (void)state;
  lhd_diag d = {0};
  lhd_octave_band lo = lhd_octave_band_of(-33), hi = lhd_octave_band_of(-11);
  /* 0.501 Hz band, width 0.1157 Hz: needs 5 / 0.1157 = 43.2 s */
  assert_int_equal(lhd_octave_band_supported(&lo, 250, 250 * 44, &d), LHD_OK);
  assert_int_equal(lhd_octave_band_supported(&lo, 250, 250 * 43, &d), LHD_ERANGE);
  assert_non_null(strstr(d.text, "needs a log of at least 43.2 s"));
  /* 79.4 Hz band reaches 89.1 Hz: a 170 Hz log (Nyquist 85 Hz) cannot hold it */
  assert_int_equal(lhd_octave_band_supported(&hi, 180, 180 * 60, &d), LHD_OK);
  assert_int_equal(lhd_octave_band_supported(&hi, 170, 170 * 60, &d), LHD_ERANGE);
  assert_non_null(strstr(d.text, "above the Nyquist frequency 85 Hz"));
  double x[100] = {0};
  assert_int_equal(lhd_octave_bands_signal(x, 100, 250, &lo, 1, 0, x, NULL, &d), LHD_ERANGE);
  x[3] = NAN;
  assert_int_equal(lhd_octave_bands_signal(x, 100, 250, &lo, 0, 0, x + 50, NULL, NULL),
                   LHD_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_band_edges),         cmocka_unit_test(test_sine),
      cmocka_unit_test(test_band_limited_noise), cmocka_unit_test(test_statistical_error),
      cmocka_unit_test(test_integrate),          cmocka_unit_test(test_supported),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
