/* Frequency weightings: analog response against the standards' tabulated factors and an
 * independent transcription of the formula; digital filters against the analog response with
 * steady sines; streaming behaviour; every error path. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_weighting.h"

#define TWO_PI 6.283185307179586476925286766559

/* Nominal one-third-octave frequencies of band numbers n = -17 .. 26 (exact 10^(n/10) Hz). */
static const double nominal_hz[] = {0.02, 0.025, 0.0315, 0.04, 0.05, 0.063, 0.08, 0.1, 0.125,
                                    0.16, 0.2,   0.25,  0.315,  0.4,  0.5,  0.63,  0.8,  1.0,
                                    1.25, 1.6,   2.0,   2.5,    3.15, 4.0,  5.0,   6.3,  8.0,
                                    10.0, 12.5,  16.0,  20.0,   25.0, 31.5, 40.0,  50.0, 63.0,
                                    80.0, 100.0, 125.0, 160.0,  200.0, 250.0, 315.0, 400.0};
#define BAND_MIN (-17)

/* ISO 2631-1:1997 Table 3, weighting factors x 1000, as printed (3 significant figures), from
 * band -10 (0.1 Hz) to 26 (400 Hz) for Wk and Wd and from band -17 (0.02 Hz) to 6 (4 Hz) for Wf.
 * Transcribed from public copies of the table (e.g. whole-body-vibration code on GitHub that
 * carries the full 37-band Wk/Wd columns and the 24-band Wf column); the copies agree with each
 * other, and with the Annex A formula evaluated at the NOMINAL band frequencies to within the
 * printed rounding, except the entries flagged below. (Some public tables start these columns
 * three bands too late, i.e. list 0.482 for Wk at 0.5 Hz instead of at 1 Hz; this transcription
 * puts 482 at 1 Hz, where the formula gives 482.47.) */
static const char *const table3_wk[] = {
    "31.2", "48.6", "79.0", "121", "182", "263", "352", "418", "459", "477", "482", "484", "494",
    "531",  "631",  "804",  "967", "1039", "1054", "1036", "988", "902", "768", "636", "513",
    "405",  "314",  "246",  "186", "132", "88.7", "54.0", "28.5", "15.2", "7.90", "3.98", "1.95"};
static const char *const table3_wd[] = {
    "62.4", "97.3", "158", "243", "365", "530", "713", "853", "944", "992", "1011", "1008", "968",
    "890",  "776",  "642", "512", "409", "323", "253", "212", "161", "125", "100", "80.0", "63.2",
    "49.4", "38.8", "29.5", "21.1", "14.1", "8.63", "4.55", "2.43", "1.26", "0.64", "0.31"};
static const char *const table3_wf[] = {
    "24.2", "37.7", "59.7", "97.1", "157", "267", "461", "695", "895", "1006", "992", "854",
    "619",  "384",  "224",  "116",  "53.0", "23.5", "9.98", "3.77", "1.55", "0.64", "0.25",
    "0.097"};
/* ISO 2631-1:1997 Table 4, Wc x 1000, bands -3 (0.5 Hz) .. 19 (80 Hz), public transcription. */
static const char *const table4_wc[] = {"843", "929",  "972", "991", "1000", "1007", "1012", "1017",
                                        "1022", "1024", "1013", "974", "891", "776", "647", "512",
                                        "409", "325",  "256", "199", "156",  "118",  "84.4"};

/* Unit of the last printed digit of a decimal string ("88.7" -> 0.1, "1039" -> 1). */
static double last_digit_unit(const char *s) {
  const char *dot = strchr(s, '.');
  return dot ? pow(10.0, -(double)strlen(dot + 1)) : 1.0;
}

/* Allowed deviation, in units of the last printed digit, of the formula at the nominal
 * frequency from a Table 3 entry: half a unit (the printed rounding), except where ISO's own
 * rounding is slightly off. */
static double allowed_units(char w, double f) {
  if (w == 'k' && (f == 1.25 || f == 16.0)) return 0.75; /* 484.55 printed 484; 768.70 -> 768 */
  return 0.5;
}

static void check_table(enum lhd_weighting w, char tag, const char *const *printed, size_t n,
                        int first_band) {
  double worst = 0.0;
  for (size_t i = 0; i < n; i++) {
    double f = nominal_hz[(size_t)(first_band - BAND_MIN) + i];
    if (w == LHD_WEIGHTING_WD && f == 10.0) continue; /* misprint, test_table3_wd_misprint */
    double v = strtod(printed[i], NULL), unit = last_digit_unit(printed[i]);
    double got = 1000.0 * lhd_weighting_magnitude(w, f);
    double dev = fabs(got - v) / unit;
    if (dev > worst) worst = dev;
    if (dev > allowed_units(tag, f))
      fail_msg("%s at %g Hz: formula %.4f, table %s (%.2f units of the last digit)",
               lhd_weighting_name(w), f, got, printed[i], dev);
  }
  printf("  %s: %zu tabulated factors, worst deviation %.2f units of the last printed digit\n",
         lhd_weighting_name(w), n, worst);
}

static void test_table3(void **state) {
  (void)state;
  check_table(LHD_WEIGHTING_WK, 'k', table3_wk, sizeof table3_wk / sizeof *table3_wk, -10);
  check_table(LHD_WEIGHTING_WD, 'd', table3_wd, sizeof table3_wd / sizeof *table3_wd, -10);
  check_table(LHD_WEIGHTING_WF, 'f', table3_wf, sizeof table3_wf / sizeof *table3_wf, -17);
  check_table(LHD_WEIGHTING_WC, 'c', table4_wc, sizeof table4_wc / sizeof *table4_wc, -3);
}

/* The public copies of Table 3 give 212 for Wd at 10 Hz. The formula gives 201.7; so does the
 * smooth -2 dB-per-band slope of the neighbours (253 at 8 Hz, 161 at 12.5 Hz: their geometric
 * mean is 201.8), and exact-frequency tabulations (ISO 8041 style) give 0.202. We hold the
 * formula to 202 and record that 212 is off by 5 %. */
static void test_table3_wd_misprint(void **state) {
  (void)state;
  double got = 1000.0 * lhd_weighting_magnitude(LHD_WEIGHTING_WD, 10.0);
  assert_true(fabs(got - 202.0) <= 0.5);
  assert_true(fabs(got - sqrt(253.0 * 161.0)) <= 0.5);
  assert_true(fabs(got - 212.0) > 10.0);
}

/* Table 3 is computed at nominal frequencies: at band -9 the table's 48.6 is the formula at
 * 0.125 Hz (48.62), not at the exact 10^-0.9 = 0.12589 Hz (49.31, 1.4 % higher). Comparing a
 * nominal-frequency table at exact frequencies would need a tolerance of ~3 %, far above the
 * printed precision; ISO 8041 exact-frequency tables must be compared at 10^(n/10) Hz. */
static void test_table3_uses_nominal_frequencies(void **state) {
  (void)state;
  double nominal = 1000.0 * lhd_weighting_magnitude(LHD_WEIGHTING_WK, 0.125);
  double exact = 1000.0 * lhd_weighting_magnitude(LHD_WEIGHTING_WK, pow(10.0, -0.9));
  assert_true(fabs(nominal - 48.6) <= 0.05);
  assert_true(fabs(exact - 48.6) > 0.5);
  assert_true(fabs(exact - 49.31) <= 0.01);
}

/* ISO 8041 reference values: the weighting factor at the reference frequency 100 rad/s
 * (15.915 Hz), 4 significant figures, as listed by an instrument vendor quoting ISO 8041
 * (ZETLAB "frequency weighting functions"): Wb 0.8126, Wc 0.5145, Wd 0.1261, We 0.06287,
 * Wj 1.019. These cover the weightings without a Table 3 column. */
static void test_iso8041_reference_values(void **state) {
  (void)state;
  static const struct {
    enum lhd_weighting w;
    double value, unit;
  } ref[] = {{LHD_WEIGHTING_WB, 0.8126, 1e-4}, {LHD_WEIGHTING_WC, 0.5145, 1e-4},
             {LHD_WEIGHTING_WD, 0.1261, 1e-4}, {LHD_WEIGHTING_WE, 0.06287, 1e-5},
             {LHD_WEIGHTING_WJ, 1.019, 1e-3}};
  double f = 100.0 / TWO_PI;
  for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
    double got = lhd_weighting_magnitude(ref[i].w, f);
    if (fabs(got - ref[i].value) > 0.5 * ref[i].unit)
      fail_msg("%s at 100 rad/s: %.6f, ISO 8041 %.5g", lhd_weighting_name(ref[i].w), got,
               ref[i].value);
  }
}

/* Independent transcription of the weighting definition (docs/architecture.md) in complex arithmetic. */
static double complex formula(const double p[10], double f) {
  double complex s = I * TWO_PI * f;
  double w1 = TWO_PI * p[0], w2 = TWO_PI * p[1], w3 = TWO_PI * p[2], w4 = TWO_PI * p[3];
  double w5 = TWO_PI * p[5], w6 = TWO_PI * p[7];
  double complex h = 1.0 / (1.0 + sqrt(2.0) * w1 / s + (w1 / s) * (w1 / s));
  h *= 1.0 / (1.0 + sqrt(2.0) * s / w2 + (s / w2) * (s / w2));
  if (isfinite(p[3])) {
    double complex num = isfinite(p[2]) ? 1.0 + s / w3 : 1.0;
    h *= p[9] * num / (1.0 + s / (p[4] * w4) + (s / w4) * (s / w4));
  } else {
    h *= p[9];
  }
  if (isfinite(p[5]))
    h *= (w5 / w6) * (w5 / w6) * (1.0 + s / (p[6] * w5) + (s / w5) * (s / w5)) /
         (1.0 + s / (p[8] * w6) + (s / w6) * (s / w6));
  return h;
}

static void test_response_matches_formula(void **state) {
  (void)state;
  /* f1 f2 f3 f4 Q4 f5 Q5 f6 Q6 K, typed from ISO 8041 Table 3.1 (docs/architecture.md) */
  static const double p[LHD_WEIGHTING_COUNT][10] = {
      [LHD_WEIGHTING_WK] = {0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1},
      [LHD_WEIGHTING_WD] = {0.4, 100, 2, 2, 0.63, INFINITY, 1, INFINITY, 1, 1},
      [LHD_WEIGHTING_WF] = {0.08, 0.63, INFINITY, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1},
      [LHD_WEIGHTING_WC] = {0.4, 100, 8, 8, 0.63, INFINITY, 1, INFINITY, 1, 1},
      [LHD_WEIGHTING_WE] = {0.4, 100, 1, 1, 0.63, INFINITY, 1, INFINITY, 1, 1},
      [LHD_WEIGHTING_WJ] = {0.4, 100, INFINITY, INFINITY, 1, 3.75, 0.91, 5.32, 0.91, 1},
      [LHD_WEIGHTING_WB] = {0.4, 100, 16, 16, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024},
  };
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
    lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
    size_t n = 0;
    assert_int_equal(lhd_weighting_analog_sections((enum lhd_weighting)w, sec, &n), LHD_OK);
    assert_true(n >= 3 && n <= LHD_WEIGHTING_MAX_SECTIONS);
    for (size_t k = 0; k < n; k++) /* monic, Hurwitz */
      assert_true(sec[k].a[0] == 1.0 && sec[k].a[1] > 0.0 && sec[k].a[2] > 0.0);
    for (int i = 0; i <= 120; i++) {
      double f = 0.01 * pow(10.0, i / 24.0); /* 0.01 .. 1e3 Hz */
      double re, im;
      assert_int_equal(lhd_weighting_response((enum lhd_weighting)w, f, &re, &im), LHD_OK);
      double complex ref = formula(p[w], f);
      assert_true(cabs((re + I * im) - ref) <= 1e-12 * cabs(ref));
      double complex prod = 1.0;
      for (size_t k = 0; k < n; k++) {
        double complex s = I * TWO_PI * f;
        prod *= (sec[k].b[0] * s * s + sec[k].b[1] * s + sec[k].b[2]) /
                (sec[k].a[0] * s * s + sec[k].a[1] * s + sec[k].a[2]);
      }
      assert_true(cabs(prod - ref) <= 1e-12 * cabs(ref));
      /* negative frequency: the conjugate */
      double re2, im2;
      lhd_weighting_response((enum lhd_weighting)w, -f, &re2, &im2);
      assert_true(fabs(re2 - re) <= 1e-14 * cabs(ref) && fabs(im2 + im) <= 1e-14 * cabs(ref));
    }
  }
  /* closed forms: Wd at 0 Hz is 0, and Hh alone at f1 is j/sqrt2 (phase +90 degrees) */
  double re, im;
  lhd_weighting_response(LHD_WEIGHTING_WD, 0.0, &re, &im);
  assert_true(re == 0.0 && im == 0.0);
  lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
  size_t n;
  lhd_weighting_analog_sections(LHD_WEIGHTING_WK, sec, &n);
  double complex s = I * TWO_PI * 0.4;
  double complex hh = s * s / (s * s + sec[0].a[1] * s + sec[0].a[2]);
  assert_true(cabs(hh - I / sqrt(2.0)) < 1e-15);
}

/* ---- digital filters --------------------------------------------------------------------- */

/* Nominal range of the weighting for the digital checks. */
static void nominal_range(enum lhd_weighting w, double *lo, double *hi) {
  if (w == LHD_WEIGHTING_WF) {
    *lo = 0.02; /* Table 3 column start; up to the band limit f2 */
    *hi = 0.63;
  } else {
    *lo = 0.5;
    *hi = 80.0;
  }
}

/* Worst relative magnitude error of the digital response over [lo, hi] (1000 log points). */
static double worst_response_error(const lhd_weighting_filter *filt, enum lhd_weighting w,
                                   double lo, double hi, double *at_hz) {
  double worst = 0.0;
  for (int i = 0; i < 1000; i++) {
    double f = lo * pow(hi / lo, i / 999.0), re, im;
    assert_int_equal(lhd_weighting_filter_response(filt, f, &re, &im), LHD_OK);
    double e = fabs(hypot(re, im) / lhd_weighting_magnitude(w, f) - 1.0);
    if (e > worst) {
      worst = e;
      if (at_hz) *at_hz = f;
    }
  }
  return worst;
}

/* ISO 8041 tolerance on frequency weighting inside the nominal frequency range, +12 % / -11 %
 * (about +-1 dB); applied here to every tested frequency, which is at least as strict as the
 * standard's table (it widens the band outside the nominal range). */
#define ISO8041_TOL_HI 0.12
#define ISO8041_TOL_LO 0.11

/* Steady sine of amplitude amp at f through the filter: the r.m.s. of the output after the
 * transient has died, over an integer number of periods, against amp/sqrt2 |W(f)|. */
static double sine_ratio(enum lhd_weighting w, double rate, double f) {
  lhd_weighting_filter *filt;
  assert_int_equal(lhd_weighting_filter_create(w, rate, &filt), LHD_OK);
  const double amp = 2.5;
  double settle_s = w == LHD_WEIGHTING_WF ? 80.0 : 15.0;
  size_t settle = (size_t)(settle_s * rate);
  double periods = ceil(10.0 * f) < 10.0 ? 10.0 : ceil(10.0 * f); /* >= 10 periods, >= 10 s */
  size_t window = (size_t)llround(periods * rate / f);
  double buf[1024], sum = 0.0;
  size_t total = settle + window, done = 0;
  while (done < total) {
    size_t m = total - done < 1024 ? total - done : 1024;
    for (size_t i = 0; i < m; i++) buf[i] = amp * sin(TWO_PI * f * (double)(done + i) / rate);
    assert_int_equal(lhd_weighting_filter_process(filt, buf, buf, m), LHD_OK);
    for (size_t i = 0; i < m; i++)
      if (done + i >= settle) sum += buf[i] * buf[i];
    done += m;
  }
  lhd_weighting_filter_destroy(filt);
  double rms = sqrt(sum / (double)window);
  return rms / (amp / sqrt(2.0) * lhd_weighting_magnitude(w, f));
}

static void check_rate(enum lhd_weighting w, double rate, double design_tol, double tol63) {
  lhd_weighting_filter *filt;
  assert_int_equal(lhd_weighting_filter_create(w, rate, &filt), LHD_OK);
  double lo, hi;
  nominal_range(w, &lo, &hi);
  double analytic = worst_response_error(filt, w, lo, hi, NULL);
  double analytic63 =
      w == LHD_WEIGHTING_WF ? analytic : worst_response_error(filt, w, 0.5, 63.0, NULL);
  lhd_weighting_filter_destroy(filt);
  /* steady sines at the one-third-octave frequencies of the range */
  double worst_sine = 0.0, worst_sine63 = 0.0, worst_f = 0.0;
  for (size_t i = 0; i < sizeof nominal_hz / sizeof *nominal_hz; i++) {
    double f = nominal_hz[i];
    if (f < lo * 0.999 || f > hi * 1.001) continue;
    double r = sine_ratio(w, rate, f);
    if (r - 1.0 > ISO8041_TOL_HI || 1.0 - r > ISO8041_TOL_LO)
      fail_msg("%s at %g Hz, rate %g Hz: output/expected %.4f outside ISO 8041 tolerance",
               lhd_weighting_name(w), f, rate, r);
    if (fabs(r - 1.0) > worst_sine) {
      worst_sine = fabs(r - 1.0);
      worst_f = f;
    }
    if (f <= 63.0 && fabs(r - 1.0) > worst_sine63) worst_sine63 = fabs(r - 1.0);
  }
  if (w == LHD_WEIGHTING_WF)
    printf("  %s at %6g Hz: analytic worst %.4f %%, steady sines worst %.4f %% at %g Hz\n",
           lhd_weighting_name(w), rate, 100.0 * analytic, 100.0 * worst_sine, worst_f);
  else
    printf("  %s at %6g Hz: analytic worst %.4f %% (%.4f %% to 63 Hz), steady sines worst "
           "%.4f %% at %g Hz (%.4f %% to 63 Hz)\n",
           lhd_weighting_name(w), rate, 100.0 * analytic, 100.0 * analytic63, 100.0 * worst_sine,
           worst_f, 100.0 * worst_sine63);
  if (analytic > design_tol || worst_sine > design_tol + 1e-4 || analytic63 > tol63 ||
      worst_sine63 > tol63 + 1e-4)
    fail_msg("%s at %g Hz: error above the design goal", lhd_weighting_name(w), rate);
}

static void test_digital_500(void **state) {
  (void)state;
  /* Design goal: 1 % over 0.5-63 Hz at 500 Hz; achieved ~0.06 %, so hold it to 0.1 %. */
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++)
    check_rate((enum lhd_weighting)w, 500.0, 0.001, 0.001);
}

static void test_digital_min_rate(void **state) {
  (void)state;
  /* At the minimum rate 2.5 f2 (250 Hz; Wf 1.575 Hz): within 1.5 % up to 80 Hz (1.45 %
   * measured; 1.35 % up to 63 Hz); Wf (2.5 samples per period at f2) within 2.5 %. */
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
    enum lhd_weighting ww = (enum lhd_weighting)w;
    if (ww == LHD_WEIGHTING_WF) check_rate(ww, lhd_weighting_min_rate(ww), 0.025, 0.025);
    else check_rate(ww, lhd_weighting_min_rate(ww), 0.015, 0.015);
  }
}

static void test_digital_other_rates(void **state) {
  (void)state;
  /* error falls off fast with the rate and stays small up to very high rates */
  static const double rates[] = {300.0, 1000.0, 2048.0, 10000.0, 100000.0, 1e6 /* max */};
  static const double tol[] = {0.006, 0.0001, 1e-5, 1e-5, 1e-5, 2e-5};
  for (size_t r = 0; r < sizeof rates / sizeof *rates; r++) {
    for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
      if (w == LHD_WEIGHTING_WF) continue;
      lhd_weighting_filter *filt;
      assert_int_equal(lhd_weighting_filter_create((enum lhd_weighting)w, rates[r], &filt),
                       LHD_OK);
      double e = worst_response_error(filt, (enum lhd_weighting)w, 0.5, 80.0, NULL);
      if (e > tol[r]) fail_msg("%s at %g Hz: %.5f %%", lhd_weighting_name((enum lhd_weighting)w),
                               rates[r], 100.0 * e);
      lhd_weighting_filter_destroy(filt);
    }
  }
}

/* Every rate from the minimum to the maximum designs (the real-factor step never fails) and
 * meets the minimum-rate accuracy. */
static void test_rate_sweep(void **state) {
  (void)state;
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
    enum lhd_weighting ww = (enum lhd_weighting)w;
    double lo_rate = lhd_weighting_min_rate(ww), hi_rate = lhd_weighting_max_rate(ww), lo, hi;
    nominal_range(ww, &lo, &hi);
    for (int i = 0; i <= 80; i++) {
      double rate = lo_rate * pow(hi_rate / lo_rate, i / 80.0);
      lhd_weighting_filter *filt = NULL;
      assert_int_equal(lhd_weighting_filter_create(ww, rate, &filt), LHD_OK);
      double e = worst_response_error(filt, ww, lo, hi, NULL);
      if (e > (ww == LHD_WEIGHTING_WF ? 0.022 : 0.015))
        fail_msg("%s at %g Hz: %.4f %%", lhd_weighting_name(ww), rate, 100.0 * e);
      lhd_weighting_filter_destroy(filt);
    }
  }
}

/* Phase: matched poles with a fitted numerator behave much like impulse invariance, so the
 * digital filter leads the analog one by a nearly constant time (0.6-1.6 samples at 500 Hz: about
 * 0.64 sample per strictly proper section, 0.4 for one with a zero); a pure time shift changes no
 * metric. After removing the best-fitting constant lead the phase agrees within 1.5 degrees over
 * the nominal range at 500 Hz. */
static void test_digital_phase(void **state) {
  (void)state;
  enum { NP = 200 };
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
    enum lhd_weighting ww = (enum lhd_weighting)w;
    lhd_weighting_filter *filt;
    assert_int_equal(lhd_weighting_filter_create(ww, 500.0, &filt), LHD_OK);
    double lo, hi, f[NP], d[NP], sxy = 0.0, sxx = 0.0;
    nominal_range(ww, &lo, &hi);
    for (int i = 0; i < NP; i++) {
      double re, im, ar, ai;
      f[i] = lo * pow(hi / lo, i / (NP - 1.0));
      lhd_weighting_filter_response(filt, f[i], &re, &im);
      lhd_weighting_response(ww, f[i], &ar, &ai);
      d[i] = remainder(atan2(im, re) - atan2(ai, ar), TWO_PI); /* < 180 degrees here */
      sxy += TWO_PI * f[i] * d[i];
      sxx += TWO_PI * f[i] * TWO_PI * f[i];
    }
    double lead_s = sxy / sxx, worst = 0.0;
    for (int i = 0; i < NP; i++) {
      double r = fabs(d[i] - TWO_PI * f[i] * lead_s) * 360.0 / TWO_PI;
      if (r > worst) worst = r;
    }
    printf("  %s at 500 Hz: lead %.3f samples, residual phase worst %.2f degrees\n",
           lhd_weighting_name(ww), lead_s * 500.0, worst);
    if (worst > 1.5 || !(lead_s * 500.0 > 0.0 && lead_s * 500.0 < 2.0))
      fail_msg("%s: phase not a constant lead", lhd_weighting_name(ww));
    lhd_weighting_filter_destroy(filt);
  }
}

static void fill_noise(double *x, size_t n, unsigned seed) {
  unsigned s = seed;
  for (size_t i = 0; i < n; i++) {
    s = s * 1103515245u + 12345u;
    x[i] = 9.81 + (double)(s >> 8) / 16777216.0 - 0.5;
  }
}

static void test_streaming(void **state) {
  (void)state;
  enum { N = 5000 };
  double *x = malloc(N * sizeof *x), *a = malloc(N * sizeof *a), *b = malloc(N * sizeof *b);
  assert_non_null(x);
  assert_non_null(a);
  assert_non_null(b);
  fill_noise(x, N, 7u);
  lhd_weighting_filter *f1, *f2;
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 500.0, &f1), LHD_OK);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 500.0, &f2), LHD_OK);
  assert_int_equal(lhd_weighting_filter_process(f1, x, a, N), LHD_OK);
  /* the same signal in uneven blocks, in place: bit-identical */
  memcpy(b, x, N * sizeof *b);
  static const size_t blocks[] = {1, 2, 3, 997, 1, 1000, 0, 2996};
  size_t off = 0;
  for (size_t i = 0; i < sizeof blocks / sizeof *blocks; i++) {
    assert_int_equal(lhd_weighting_filter_process(f2, b + off, b + off, blocks[i]), LHD_OK);
    off += blocks[i];
  }
  assert_int_equal(off, N);
  assert_memory_equal(a, b, N * sizeof *a);
  /* reset: behaves as a fresh filter */
  lhd_weighting_filter_reset(f2);
  assert_int_equal(lhd_weighting_filter_process(f2, x, b, N), LHD_OK);
  assert_memory_equal(a, b, N * sizeof *a);
  /* a non-finite sample: rejected, nothing changed */
  double saved[4] = {1, 2, 3, 4}, bad[4] = {0.1, NAN, 0.2, 0.3};
  memcpy(b, saved, sizeof saved);
  assert_int_equal(lhd_weighting_filter_process(f1, bad, b, 4), LHD_EINVAL);
  assert_memory_equal(b, saved, sizeof saved);
  bad[1] = INFINITY;
  assert_int_equal(lhd_weighting_filter_process(f1, bad, b, 4), LHD_EINVAL);
  /* f1 continues exactly as f2 fed the same continuation */
  lhd_weighting_filter_reset(f2);
  assert_int_equal(lhd_weighting_filter_process(f2, x, b, N), LHD_OK);
  double c1[16], c2[16];
  assert_int_equal(lhd_weighting_filter_process(f1, x, c1, 16), LHD_OK);
  assert_int_equal(lhd_weighting_filter_process(f2, x, c2, 16), LHD_OK);
  assert_memory_equal(c1, c2, sizeof c1);
  lhd_weighting_filter_destroy(f1);
  lhd_weighting_filter_destroy(f2);
  free(x);
  free(a);
  free(b);
}

/* A constant input (gravity) gives exactly zero: the first sample primes the steady state. */
static void test_priming(void **state) {
  (void)state;
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
    lhd_weighting_filter *f;
    enum lhd_weighting ww = (enum lhd_weighting)w;
    assert_int_equal(lhd_weighting_filter_create(ww, 2.0 * lhd_weighting_min_rate(ww), &f),
                     LHD_OK);
    double x[256];
    for (int i = 0; i < 256; i++) x[i] = 9.80665;
    assert_int_equal(lhd_weighting_filter_process(f, x, x, 256), LHD_OK);
    for (int i = 0; i < 256; i++) assert_true(fabs(x[i]) < 1e-12);
    lhd_weighting_filter_destroy(f);
  }
}

static void test_errors_and_names(void **state) {
  (void)state;
  lhd_weighting_filter *f = NULL;
  double re = 7.0, im = 7.0;
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 249.0, &f), LHD_ERANGE);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 1.001e6, &f), LHD_ERANGE);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WF, 6400.0, &f), LHD_ERANGE);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WF, 1.5, &f), LHD_ERANGE);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, NAN, &f), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 0.0, &f), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, -500.0, &f), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_create((enum lhd_weighting)99, 500.0, &f), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 500.0, NULL), LHD_EINVAL);
  assert_null(f);
  assert_int_equal(lhd_weighting_filter_create(LHD_WEIGHTING_WK, 250.0, &f), LHD_OK);
  assert_true(lhd_weighting_filter_rate(f) == 250.0);
  lhd_zbiquad z[LHD_WEIGHTING_MAX_SECTIONS];
  size_t nz = 0;
  assert_int_equal(lhd_weighting_filter_sections(f, z, &nz), LHD_OK);
  assert_int_equal(nz, 4);
  assert_int_equal(lhd_weighting_filter_sections(NULL, z, &nz), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_process(NULL, &re, &re, 1), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_process(f, NULL, &re, 1), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_process(f, NULL, NULL, 0), LHD_OK);
  assert_int_equal(lhd_weighting_filter_response(f, NAN, &re, &im), LHD_EINVAL);
  assert_int_equal(lhd_weighting_filter_response(NULL, 1.0, &re, &im), LHD_EINVAL);
  lhd_weighting_filter_destroy(f);
  lhd_weighting_filter_destroy(NULL);
  lhd_weighting_filter_reset(NULL);
  assert_true(isnan(lhd_weighting_filter_rate(NULL)));

  assert_int_equal(lhd_weighting_response(LHD_WEIGHTING_WK, INFINITY, &re, &im), LHD_EINVAL);
  assert_int_equal(lhd_weighting_response((enum lhd_weighting)-1, 1.0, &re, &im), LHD_EINVAL);
  assert_int_equal(lhd_weighting_response(LHD_WEIGHTING_WK, 1.0, NULL, &im), LHD_EINVAL);
  assert_true(re == 7.0 && im == 7.0); /* untouched on failure */
  assert_true(isnan(lhd_weighting_magnitude(LHD_WEIGHTING_COUNT, 1.0)));
  assert_true(isnan(lhd_weighting_min_rate(LHD_WEIGHTING_COUNT)));
  assert_true(isnan(lhd_weighting_max_rate(LHD_WEIGHTING_COUNT)));
  assert_true(lhd_weighting_max_rate(LHD_WEIGHTING_WK) == 1e6);
  assert_true(lhd_weighting_min_rate(LHD_WEIGHTING_WK) == 250.0);
  assert_true(fabs(lhd_weighting_min_rate(LHD_WEIGHTING_WF) - 1.575) < 1e-12);
  lhd_sbiquad s[LHD_WEIGHTING_MAX_SECTIONS];
  size_t ns;
  assert_int_equal(lhd_weighting_analog_sections(LHD_WEIGHTING_COUNT, s, &ns), LHD_EINVAL);
  assert_int_equal(lhd_weighting_analog_sections(LHD_WEIGHTING_WJ, s, &ns), LHD_OK);
  assert_int_equal(ns, 3); /* Wj has no a-v transition */

  lhd_weighting_params p;
  assert_int_equal(lhd_weighting_get_params(LHD_WEIGHTING_WB, &p), LHD_OK);
  assert_true(p.gain == 1.024 && p.q4 == 0.55 && p.f6_hz == 4.0);
  assert_int_equal(lhd_weighting_get_params(LHD_WEIGHTING_COUNT, &p), LHD_EINVAL);

  static const char *const names[] = {"Wk", "Wd", "Wf", "Wc", "We", "Wj", "Wb"};
  for (int w = 0; w < LHD_WEIGHTING_COUNT; w++) {
    enum lhd_weighting got = LHD_WEIGHTING_COUNT;
    assert_string_equal(lhd_weighting_name((enum lhd_weighting)w), names[w]);
    assert_int_equal(lhd_weighting_parse(names[w], &got), LHD_OK);
    assert_int_equal(got, w);
  }
  enum lhd_weighting got = LHD_WEIGHTING_COUNT;
  assert_int_equal(lhd_weighting_parse("WB", &got), LHD_OK);
  assert_int_equal(got, LHD_WEIGHTING_WB);
  assert_int_equal(lhd_weighting_parse("k", &got), LHD_OK);
  assert_int_equal(got, LHD_WEIGHTING_WK);
  assert_int_equal(lhd_weighting_parse("Wx", &got), LHD_EINVAL);
  assert_int_equal(lhd_weighting_parse("", &got), LHD_EINVAL);
  assert_int_equal(lhd_weighting_parse("Wkk", &got), LHD_EINVAL);
  assert_int_equal(lhd_weighting_parse(NULL, &got), LHD_EINVAL);
  assert_string_equal(lhd_weighting_name(LHD_WEIGHTING_COUNT), "?");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table3),
      cmocka_unit_test(test_table3_wd_misprint),
      cmocka_unit_test(test_table3_uses_nominal_frequencies),
      cmocka_unit_test(test_iso8041_reference_values),
      cmocka_unit_test(test_response_matches_formula),
      cmocka_unit_test(test_digital_500),
      cmocka_unit_test(test_digital_min_rate),
      cmocka_unit_test(test_digital_other_rates),
      cmocka_unit_test(test_rate_sweep),
      cmocka_unit_test(test_digital_phase),
      cmocka_unit_test(test_streaming),
      cmocka_unit_test(test_priming),
      cmocka_unit_test(test_errors_and_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
