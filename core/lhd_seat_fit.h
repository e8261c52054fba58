/* lhd_seat_fit.h - a seat suspension's vertical spring and damper from a vendor's measured
 * transmissibility curve.
 *
 * Vendors publish |T(f)|, the vertical acceleration of the seat pad over that of the platform,
 * measured with a stated test mass m on the seat. The seat is modelled as in lhd_seat_test.h,
 * one degree of freedom on its base:
 *   |T(f)| = sqrt((k^2 + (w c)^2) / ((k - m w^2)^2 + (w c)^2)),  w = 2 pi f,
 * and k, c are fitted to the points (f_i, T_i) by weighted least squares on ln|T|:
 *   minimise sum_i w_i (ln|T(f_i)| - ln T_i)^2,
 * so that a relative misfit counts the same at the resonance peak (|T| ~ 2) and deep in the
 * isolation region (|T| ~ 0.1). w_i is the span of ln f the point stands for (half the distance
 * in ln f to its neighbours, the end points half a span), normalised to a mean of 1: a curve
 * sampled densely around its peak does not outweigh its isolation region.
 *
 * The parameters are ln f_n and ln zeta (f_n = sqrt(k/m) / 2 pi, zeta = c / (2 sqrt(k m))),
 * positive by construction. The start is read from the curve: its highest point, refined by a
 * parabola through it and its neighbours in (ln f, ln|T|), gives the peak height, which fixes
 * zeta through the 1-DOF peak |T|max(zeta) (at the resonance r = f/f_n =
 * sqrt(2 / (1 + sqrt(1 + 8 zeta^2)))), and the peak frequency, which gives f_n = f_peak / r.
 * Levenberg-Marquardt (analytic Jacobian, Marquardt's diagonal scaling, the 2x2 damped normal
 * equations solved by LAPACK's Cholesky) then converges when a step moves both parameters by
 * less than 1e-10 (relative).
 *
 * A 1-DOF model has one resonance and a -20 dB/decade isolation tail: a real seat's cushion (a
 * second resonance at 4-8 Hz) and friction show up as the fit's error, which the result reports
 * as the r.m.s. and the maximum over the points of |T_fit / T_i - 1|.
 */
#ifndef LHD_SEAT_FIT_H
#define LHD_SEAT_FIT_H

#include <stddef.h>

#include "lhd_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fewest points of a curve: two parameters, and a peak with points on both sides of it. */
#define LHD_SEAT_FIT_MIN_POINTS 5

/* An r.m.s. error above this (10 %) means the 1-DOF seat is a poor account of the curve (a
 * strong cushion resonance, a curve that is not a seat's): not an error, but reports show it. */
#define LHD_SEAT_FIT_RMS_LARGE 0.10

/* Levenberg-Marquardt iterations allowed when the input gives none. */
#define LHD_SEAT_FIT_MAX_ITERATIONS 200

typedef struct {
  const double *freq_hz;          /* [n] measurement frequencies, > 0, strictly increasing, Hz */
  const double *transmissibility; /* [n] measured |T|, > 0, 1 */
  size_t n;                       /* points, >= LHD_SEAT_FIT_MIN_POINTS */
  double mass_kg;                 /* the test mass the curve was measured with, > 0, kg */
  size_t max_iterations;          /* 0: LHD_SEAT_FIT_MAX_ITERATIONS */
} lhd_seat_fit_input;

typedef struct {
  double k_N_per_m;               /* fitted vertical spring, N/m */
  double c_N_s_per_m;             /* fitted vertical damper, N s/m */
  double natural_frequency_hz;    /* sqrt(k/m) / 2 pi with the test mass, Hz */
  double damping_ratio;           /* c / (2 sqrt(k m)), 1 */
  double resonance_hz;            /* frequency of the fitted curve's peak, Hz */
  double rms_error;               /* r.m.s. over the points of |T_fit/T_i - 1|, 1 */
  double max_error;               /* largest |T_fit/T_i - 1| over the points, 1 */
  size_t points;                  /* points fitted (n), 1 */
  size_t iterations;              /* Levenberg-Marquardt iterations taken */
} lhd_seat_fit_result;

/* Fit the 1-DOF seat to the curve `in`. *out is zeroed first; it holds no allocation.
 * Errors (diag says which point and why):
 *  LHD_EINVAL    NULL arguments, fewer than LHD_SEAT_FIT_MIN_POINTS points, a test mass that is
 *                not a positive finite number, a frequency that is not positive and finite or
 *                does not increase, |T| that is not positive and finite;
 *  LHD_ERANGE    no resonance inside the curve - |T| never exceeds 1, its highest point is the
 *                first or the last, or the fitted resonance lies outside the measured band: the
 *                spring and damper are then not identifiable from it;
 *  LHD_EOPTIMIZER  no convergence within the iterations allowed;
 *  LHD_ELAPACK   the normal equations could not be solved at any damping;
 *  LHD_ENUMERIC  a non-finite result. */
int lhd_seat_fit(const lhd_seat_fit_input *in, lhd_seat_fit_result *out, lhd_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
