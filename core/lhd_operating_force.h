/* lhd_operating_force.h - the spectrum of an operating force (lhd_vehicle.h: a second-order
 * band-pass of white noise scaled to a given r.m.s.) for the three evaluation paths: its one-sided
 * PSD (frequency path), its shaping filter (covariance path) and the same PSD sampled for
 * synthesis (time domain).
 */
#ifndef LHD_OPERATING_FORCE_H
#define LHD_OPERATING_FORCE_H

#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One-sided PSD of the force at f_hz, N^2/Hz: 2 q |H(i 2 pi f)|^2, q = rms^2 / (zeta w_c). Its
 * integral over 0 < f < infinity is rms^2. */
double lhd_operating_force_psd(const lhd_operating_force *force, double f_hz);

/* Shaping filter x' = A x + B w, F = c x with w a unit-intensity white noise (E[w(t) w(t')] =
 * delta(t - t')): A [2 x 2] column-major, B [2], c [2]. */
void lhd_operating_force_filter(const lhd_operating_force *force, double A[4], double B[2],
                                double c[2]);

#ifdef __cplusplus
}
#endif

#endif
