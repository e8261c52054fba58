#include "lhd_octave_bands.h"

#include <math.h>
#include <stdlib.h>

#include "fft_impl.h"
#include "lhd_constants.h"
#include "lhd_weighting.h"

lhd_octave_band lhd_octave_band_of(int n) {
  lhd_octave_band b;
  b.n = n;
  b.center_hz = 1000.0 * pow(10.0, n / 10.0);
  b.lower_hz = b.center_hz * pow(10.0, -0.05);
  b.upper_hz = b.center_hz * pow(10.0, 0.05);
  return b;
}

int lhd_octave_bands_between(double f_lo_hz, double f_hi_hz, lhd_octave_band *bands, size_t max,
                             size_t *count) {
  if (count) *count = 0;
  if (!bands || !count || !isfinite(f_lo_hz) || !isfinite(f_hi_hz) || !(f_lo_hz > 0) ||
      !(f_lo_hz <= f_hi_hz))
    return LHD_EINVAL;
  int lo = (int)lround(10.0 * log10(f_lo_hz / 1000.0));
  int hi = (int)lround(10.0 * log10(f_hi_hz / 1000.0));
  if ((size_t)(hi - lo + 1) > max) return LHD_ERANGE;
  for (int n = lo; n <= hi; n++) bands[n - lo] = lhd_octave_band_of(n);
  /* one edge value for both neighbours, so that contiguous bands share it bit for bit */
  for (int n = lo + 1; n <= hi; n++) bands[n - lo].lower_hz = bands[n - lo - 1].upper_hz;
  *count = (size_t)(hi - lo + 1);
  return LHD_OK;
}

int lhd_octave_band_supported(const lhd_octave_band *band, double rate_hz, size_t samples,
                              lhd_diag *diag) {
  if (!band || !isfinite(rate_hz) || !(rate_hz > 0)) return LHD_EINVAL;
  double duration = (double)samples / rate_hz, width = band->upper_hz - band->lower_hz;
  if (!(band->upper_hz < 0.5 * rate_hz)) {
    lhd_diag_set(diag,
                 "the %.3g Hz band reaches %.3g Hz, above the Nyquist frequency %.4g Hz of a "
                 "%.4g Hz log",
                 band->center_hz, band->upper_hz, 0.5 * rate_hz, rate_hz);
    return LHD_ERANGE;
  }
  if (!(width * duration >= LHD_OCTAVE_MIN_BINS)) {
    lhd_diag_set(diag,
                 "the %.3g Hz band needs a log of at least %.3g s (this one has %.4g s): its "
                 "%.3g Hz width must span %g periodogram bins of 1/T",
                 band->center_hz, LHD_OCTAVE_MIN_BINS / width, duration, width,
                 LHD_OCTAVE_MIN_BINS);
    return LHD_ERANGE;
  }
  return LHD_OK;
}

/* Hann window over n samples (periodic in n + 1, so neither end is exactly zero). */
static double hann(size_t i, size_t n) {
  return 0.5 - 0.5 * cos(2.0 * LHD_PI * ((double)i + 1.0) / ((double)n + 1.0));
}

double lhd_octave_effective_duration(size_t samples, double rate_hz) {
  if (samples < 2 || !(rate_hz > 0)) return NAN;
  double s2 = 0.0, s4 = 0.0;
  for (size_t i = 0; i < samples; i++) {
    double w2 = hann(i, samples) * hann(i, samples);
    s2 += w2;
    s4 += w2 * w2;
  }
  return (double)samples / rate_hz * s2 * s2 / ((double)samples * s4);
}

int lhd_octave_bands_signal(const double *x, size_t n, double rate_hz,
                            const lhd_octave_band *bands, size_t n_bands, int weighting,
                            double *power, double *weighted_power, lhd_diag *diag) {
  if (!x || n < 2 || !bands || !isfinite(rate_hz) || !(rate_hz > 0)) return LHD_EINVAL;
  if (weighted_power && (weighting < 0 || weighting >= LHD_WEIGHTING_COUNT)) return LHD_EINVAL;
  for (size_t b = 0; b < n_bands; b++) {
    int status = lhd_octave_band_supported(&bands[b], rate_hz, n, diag);
    if (status) return status;
  }
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(x[i])) return LHD_EINVAL;
    mean += x[i];
  }
  mean /= (double)n;
  size_t m = 1;
  while (m < n) m <<= 1;
  double *re = calloc(3 * m, sizeof *re); /* re, im, and the twiddles (m / 2 each) */
  if (!re) return LHD_ENOMEM;
  double *im = re + m, *tc = im + m, *ts = tc + m / 2, s2 = 0.0;
  lhd_fft_twiddles(m, tc, ts);
  for (size_t i = 0; i < n; i++) {
    double w = hann(i, n);
    re[i] = w * (x[i] - mean);
    s2 += w * w;
  }
  lhd_fft_inverse(re, im, m, tc, ts);
  double df = rate_hz / (double)m, scale = 2.0 / (rate_hz * s2);
  for (size_t b = 0; b < n_bands; b++) {
    double lo = bands[b].lower_hz, hi = bands[b].upper_hz, p = 0.0, pw = 0.0;
    size_t k0 = (size_t)floor(lo / df + 0.5), k1 = (size_t)ceil(hi / df + 0.5);
    for (size_t k = k0 ? k0 : 1; k <= k1 && k < m / 2; k++) {
      double f = (double)k * df;
      double inside = fmin(hi, f + 0.5 * df) - fmax(lo, f - 0.5 * df);
      if (!(inside > 0)) continue;
      double pk = scale * (re[k] * re[k] + im[k] * im[k]) * inside;
      p += pk;
      if (weighted_power) {
        double wm = lhd_weighting_magnitude((enum lhd_weighting)weighting, f);
        pw += pk * wm * wm;
      }
    }
    if (power) power[b] = p;
    if (weighted_power) weighted_power[b] = pw;
  }
  free(re);
  return LHD_OK;
}

int lhd_octave_bands_grid(const lhd_octave_band *bands, size_t n_bands, size_t per_band,
                          double *freq_hz) {
  if (!bands || !freq_hz || !n_bands || !per_band) return LHD_EINVAL;
  for (size_t b = 0; b < n_bands; b++) {
    double ratio = bands[b].upper_hz / bands[b].lower_hz;
    for (size_t k = 0; k < per_band; k++)
      freq_hz[b * per_band + k] = bands[b].lower_hz * pow(ratio, (double)k / (double)per_band);
  }
  freq_hz[n_bands * per_band] = bands[n_bands - 1].upper_hz;
  return LHD_OK;
}

/* Integral of the piecewise-linear PSD over [a, b] within the interval [f0, f1]. */
static double segment(double f0, double p0, double f1, double p1, double a, double b) {
  double lo = fmax(a, f0), hi = fmin(b, f1);
  if (!(hi > lo)) return 0.0;
  double slope = (p1 - p0) / (f1 - f0);
  double plo = p0 + slope * (lo - f0), phi = p0 + slope * (hi - f0);
  return 0.5 * (plo + phi) * (hi - lo);
}

int lhd_octave_bands_integrate(const double *freq_hz, const double *psd, size_t n, size_t stride,
                               const lhd_octave_band *bands, size_t n_bands, double *power) {
  if (!freq_hz || !psd || n < 2 || !stride || !bands || !power) return LHD_EINVAL;
  for (size_t k = 1; k < n; k++)
    if (!(freq_hz[k] > freq_hz[k - 1])) return LHD_EINVAL;
  size_t k = 0;
  for (size_t b = 0; b < n_bands; b++) {
    double lo = bands[b].lower_hz, hi = bands[b].upper_hz, p = 0.0;
    while (k + 1 < n && freq_hz[k + 1] <= lo) k++;
    for (size_t j = k; j + 1 < n && freq_hz[j] < hi; j++)
      p += segment(freq_hz[j], psd[j * stride], freq_hz[j + 1], psd[(j + 1) * stride], lo, hi);
    power[b] = p;
  }
  return LHD_OK;
}
