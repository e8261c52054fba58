/* lhd_octave_bands.h - one-third-octave band r.m.s. of a sampled signal and of a model PSD, in
 * the same bands, so that a measured log and the model can be compared band by band.
 *
 * Bands (IEC 61260-1, base 10): band number n has the exact mid-band frequency
 * f_m = 1000 * 10^(n/10) Hz and the edges f_m * 10^(-1/20) and f_m * 10^(+1/20); neighbouring
 * bands share their edge, so a run of bands covers its range without gap or overlap. The nominal
 * "0.5 Hz" band is n = -33 (f_m 0.501 Hz), the "80 Hz" band n = -11 (f_m 79.4 Hz).
 *
 * A signal's band powers come from one periodogram of the whole record: the mean is removed,
 * a Hann window w applied, the record zero-padded to a power of two M and transformed; the
 * one-sided PSD P_k = 2 |X_k|^2 / (rate sum w^2) at f_k = k rate / M is summed over the band,
 * the bins at the edges counted with the fraction of their width [f_k - df/2, f_k + df/2] that
 * lies inside (df = rate / M). The sum over all bins is the mean square of the record (window
 * energy normalised), so the band energies of contiguous bands add up to the total of their
 * range. The weighted band power is the same sum with each bin multiplied by |W(f_k)|^2 of the
 * analog ISO 2631-1 weighting (not the digital filter).
 *
 * What a log can support: its duration T sets the bin width 1/T and the Hann main lobe is four
 * bins wide, so a band needs B T >= LHD_OCTAVE_MIN_BINS (B = upper - lower edge); its upper edge
 * must lie below the Nyquist frequency rate / 2. At 0.5 Hz (B = 0.116 Hz) that is 43 s; at 80 Hz
 * the upper edge is 89.1 Hz, so 0.5-80 Hz needs at least 43 s at a rate above 178 Hz.
 *
 * Statistical error of a band power of a stationary Gaussian signal: relative standard error
 * 1 / sqrt(B T_e), with the effective duration T_e = T (sum w^2)^2 / (N sum w^4) of the Hann
 * window (T / 1.944 for a long record); the error of the log of the band r.m.s. is half of it.
 * Memory: 16 bytes per padded sample (about 32 MB for an hour at 500 Hz).
 */
#ifndef LHD_OCTAVE_BANDS_H
#define LHD_OCTAVE_BANDS_H

#include <stddef.h>

#include "lhd_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most bands a range may hold (0.5-80 Hz has 23). */
#define LHD_OCTAVE_BANDS_MAX 64

/* Least number of periodogram bins (B T) a band must span. */
#define LHD_OCTAVE_MIN_BINS 5.0

typedef struct {
  int n;            /* band number */
  double center_hz; /* exact mid-band frequency 1000 * 10^(n/10), Hz */
  double lower_hz;  /* lower edge center * 10^(-1/20), Hz */
  double upper_hz;  /* upper edge center * 10^(+1/20), Hz */
} lhd_octave_band;

/* Band number n. */
lhd_octave_band lhd_octave_band_of(int n);

/* The contiguous bands from the one whose mid-band is nearest f_lo_hz to the one nearest f_hi_hz
 * (0.5 and 80 give the 23 bands 0.501-79.4 Hz) into bands[max]; *count receives how many.
 * Errors: LHD_EINVAL (NULL, not 0 < f_lo <= f_hi, both finite), LHD_ERANGE (more than max). */
int lhd_octave_bands_between(double f_lo_hz, double f_hi_hz, lhd_octave_band *bands, size_t max,
                             size_t *count);

/* Whether a record of `samples` samples at rate_hz supports `band` (B T >= LHD_OCTAVE_MIN_BINS,
 * upper edge below rate / 2). Errors: LHD_EINVAL (NULL band, rate not finite and > 0),
 * LHD_ERANGE (not supported; diag, may be NULL: "the 0.501 Hz band needs a log of at least
 * 43.2 s (this one has 20 s)" or "the 79.4 Hz band reaches 89.1 Hz, above the Nyquist frequency
 * 62.5 Hz of a 125 Hz log"). */
int lhd_octave_band_supported(const lhd_octave_band *band, double rate_hz, size_t samples,
                              lhd_diag *diag);

/* Effective duration T_e (s) of a Hann-windowed record of `samples` samples at rate_hz:
 * T (sum w^2)^2 / (N sum w^4). NaN when samples < 2 or the rate is not > 0. */
double lhd_octave_effective_duration(size_t samples, double rate_hz);

/* Band powers (mean squares, (m/s^2)^2 for an acceleration) of signal x[n] sampled at rate_hz in
 * the n_bands bands: power[b] unweighted, weighted_power[b] with the analog weighting
 * `weighting` (enum lhd_weighting; either output may be NULL). Every band must be supported
 * (lhd_octave_band_supported). Errors: LHD_EINVAL (NULL, n < 2, rate not > 0, a non-finite
 * sample, a weighting out of range), LHD_ERANGE (a band not supported; diag says which and why),
 * LHD_ENOMEM. */
int lhd_octave_bands_signal(const double *x, size_t n, double rate_hz,
                            const lhd_octave_band *bands, size_t n_bands, int weighting,
                            double *power, double *weighted_power, lhd_diag *diag);

/* Log-spaced frequencies for integrating a model PSD over contiguous bands: per_band intervals
 * in each band, the band edges included, n_bands * per_band + 1 points into freq_hz.
 * Errors: LHD_EINVAL (NULL, n_bands or per_band 0). */
int lhd_octave_bands_grid(const lhd_octave_band *bands, size_t n_bands, size_t per_band,
                          double *freq_hz);

/* Band powers of a tabulated one-sided PSD (unit^2/Hz, linear between the points, zero outside
 * them): psd[k * stride] at freq_hz[k] (increasing), trapezoidal rule with the band edges
 * interpolated. Errors: LHD_EINVAL (NULL, n < 2, stride 0, frequencies not increasing). */
int lhd_octave_bands_integrate(const double *freq_hz, const double *psd, size_t n, size_t stride,
                               const lhd_octave_band *bands, size_t n_bands, double *power);

#ifdef __cplusplus
}
#endif

#endif
