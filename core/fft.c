/* The shared radix-2 FFT (fft_impl.h). */
#include "fft_impl.h"

#include <math.h>

#include "lhd_constants.h"

void lhd_fft_twiddles(size_t n, double *tc, double *ts) {
  for (size_t m = 0; m < n / 2; m++) {
    double a = 2.0 * LHD_PI * (double)m / (double)n;
    tc[m] = cos(a);
    ts[m] = sin(a);
  }
}

void lhd_fft_inverse(double *re, double *im, size_t n, const double *tc, const double *ts) {
  for (size_t i = 1, j = 0; i < n; i++) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i];
      re[i] = re[j];
      re[j] = t;
      t = im[i];
      im[i] = im[j];
      im[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    size_t half = len >> 1, step = n / len;
    for (size_t i = 0; i < n; i += len)
      for (size_t k = 0; k < half; k++) {
        double wr = tc[k * step], wi = ts[k * step];
        size_t a = i + k, b = a + half;
        double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
  }
}
