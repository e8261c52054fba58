#include "lhd_operating_force.h"

#include <math.h>

#include "lhd_constants.h"

/* q, the white-noise intensity that gives the r.m.s.: var F = zeta w_c q for the band-pass. */
static double intensity(const lhd_operating_force *force, double wc) {
  return force->rms_N * force->rms_N / (force->damping_ratio * wc);
}

double lhd_operating_force_psd(const lhd_operating_force *force, double f_hz) {
  double wc = 2.0 * LHD_PI * force->centre_hz, w = 2.0 * LHD_PI * f_hz;
  double zeta = force->damping_ratio;
  double re = wc * wc - w * w, im = 2.0 * zeta * wc * w;
  double h2 = im * im / (re * re + im * im); /* |2 zeta wc i w / (wc^2 - w^2 + 2 zeta wc i w)|^2 */
  return 2.0 * intensity(force, wc) * h2;
}

void lhd_operating_force_filter(const lhd_operating_force *force, double A[4], double B[2],
                                double c[2]) {
  double wc = 2.0 * LHD_PI * force->centre_hz, zeta = force->damping_ratio;
  /* x1' = x2, x2' = -wc^2 x1 - 2 zeta wc x2 + sqrt(q) w, F = 2 zeta wc x2 */
  A[0] = 0.0;
  A[1] = -wc * wc;
  A[2] = 1.0;
  A[3] = -2.0 * zeta * wc;
  B[0] = 0.0;
  B[1] = sqrt(intensity(force, wc));
  c[0] = 0.0;
  c[1] = 2.0 * zeta * wc;
}
