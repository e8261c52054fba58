/* fft_impl.h - the radix-2 FFT that core's spectral code shares (road profiles, band spectra of
 * logs). Internal to core: not installed, not part of the library's interface.
 */
#ifndef LHD_FFT_IMPL_H
#define LHD_FFT_IMPL_H

#include <stddef.h>

/* tc[m] = cos(2 pi m / n), ts[m] = sin(2 pi m / n) for m < n / 2. */
void lhd_fft_twiddles(size_t n, double *tc, double *ts);

/* In-place iterative radix-2 FFT with the +i sign (the inverse DFT without 1/n):
 * z_j = sum_k Z_k exp(+2 pi i j k / n), n a power of two, tc and ts from lhd_fft_twiddles.
 * A periodogram may use it too: |DFT|^2 does not depend on the sign. */
void lhd_fft_inverse(double *re, double *im, size_t n, const double *tc, const double *ts);

#endif
