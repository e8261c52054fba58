/* The 1-DOF fit of a measured seat transmissibility curve (lhd_seat_fit.h). */
#include "lhd_seat_fit.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_seat_test.h"

/* A step that moves both ln f_n and ln zeta by less than this ends the iteration. */
#define STEP_TOL 1e-10
/* Levenberg-Marquardt damping: start, and the largest before the solve is given up. */
#define LAMBDA_START 1e-3
#define LAMBDA_MAX 1e30
/* Bracket of the damping ratio when the start is read from the peak height. */
#define ZETA_LO 1e-4
#define ZETA_HI 1e2

/* Resonance of the 1-DOF base-excited seat as a fraction of f_n: r^2 = 2 / (1 + sqrt(1 + 8
 * zeta^2)), the maximum of |T| (written so that it holds to zeta -> 0). */
static double resonance_ratio(double zeta) {
  return sqrt(2.0 / (1.0 + sqrt(1.0 + 8.0 * zeta * zeta)));
}

/* The peak of |T| for damping ratio zeta (independent of f_n and m). */
static double peak_of(double zeta) {
  double r2 = resonance_ratio(zeta) * resonance_ratio(zeta), x = 4.0 * zeta * zeta * r2;
  return sqrt((1.0 + x) / ((1.0 - r2) * (1.0 - r2) + x));
}

/* The damping ratio whose peak is t_peak (> 1): bisection on ln zeta, peak_of decreasing. */
static double zeta_of_peak(double t_peak) {
  double lo = log(ZETA_LO), hi = log(ZETA_HI);
  for (int i = 0; i < 100; i++) {
    double mid = 0.5 * (lo + hi);
    if (peak_of(exp(mid)) > t_peak) lo = mid;
    else hi = mid;
  }
  return exp(0.5 * (lo + hi));
}

/* The seat with natural circular frequency wn and damping ratio zeta on mass m. */
static lhd_seat_1dof seat_of(double m, double wn, double zeta) {
  return (lhd_seat_1dof){m, m * wn * wn, 2.0 * zeta * m * wn};
}

/* Weight of point i: half the span of ln f to its neighbours (the ends: half their one
 * interval), scaled to a mean of 1 over the n points. */
static double weight(const lhd_seat_fit_input *in, size_t i) {
  const double *f = in->freq_hz;
  size_t lo = i ? i - 1 : 0, hi = i + 1 < in->n ? i + 1 : i;
  double span = log(f[in->n - 1] / f[0]);
  return 0.5 * log(f[hi] / f[lo]) * (double)in->n / span;
}

/* The weighted cost sum w_i (ln|T(f_i)| - ln T_i)^2 at theta = (ln wn, ln zeta); and, when A
 * and g are given, the Gauss-Newton matrix J^T W J (A[4], column-major) and gradient J^T W r.
 * With a = wn^2, b = 2 zeta wn and W = w^2:
 *   ln|T| = ln(a^2 + W b^2) / 2 - ln((a - W)^2 + W b^2) / 2,
 *   d/da = a / D1 - (a - W) / D2,   d/db = W b / D1 - W b / D2,
 * D1, D2 the two sums, and da/d ln wn = 2a, db/d ln wn = db/d ln zeta = b. */
static double cost(const lhd_seat_fit_input *in, const double theta[2], double A[4], double g[2]) {
  double wn = exp(theta[0]), zeta = exp(theta[1]), a = wn * wn, b = 2.0 * zeta * wn;
  lhd_seat_1dof seat = seat_of(in->mass_kg, wn, zeta);
  double sum = 0.0;
  if (A) A[0] = A[1] = A[2] = A[3] = g[0] = g[1] = 0.0;
  for (size_t i = 0; i < in->n; i++) {
    double wi = weight(in, i);
    double r = log(lhd_seat_transmissibility(&seat, in->freq_hz[i]) / in->transmissibility[i]);
    sum += wi * r * r;
    if (!A) continue;
    double w = 2.0 * LHD_PI * in->freq_hz[i], W = w * w;
    double d1 = a * a + W * b * b, d2 = (a - W) * (a - W) + W * b * b;
    double da = a / d1 - (a - W) / d2, db = W * b / d1 - W * b / d2;
    double ju = 2.0 * a * da + b * db, jv = b * db;
    A[0] += wi * ju * ju;
    A[1] += wi * ju * jv;
    A[3] += wi * jv * jv;
    g[0] += wi * ju * r;
    g[1] += wi * jv * r;
  }
  if (A) A[2] = A[1];
  return sum;
}

static int check_input(const lhd_seat_fit_input *in, lhd_diag *diag) {
  if (in->n < LHD_SEAT_FIT_MIN_POINTS) {
    lhd_diag_set(diag, "a transmissibility curve needs at least %d points, found %zu",
                 LHD_SEAT_FIT_MIN_POINTS, in->n);
    return LHD_EINVAL;
  }
  if (!(in->mass_kg > 0) || !isfinite(in->mass_kg)) {
    lhd_diag_set(diag, "the test mass must be a positive number of kg, found %g", in->mass_kg);
    return LHD_EINVAL;
  }
  for (size_t i = 0; i < in->n; i++) {
    double f = in->freq_hz[i], t = in->transmissibility[i];
    if (!(f > 0) || !isfinite(f)) {
      lhd_diag_set(diag, "point %zu: frequency %g Hz is not positive", i + 1, f);
      return LHD_EINVAL;
    }
    if (i && !(f > in->freq_hz[i - 1])) {
      lhd_diag_set(diag, "point %zu: frequency %g Hz does not increase (after %g Hz)", i + 1, f,
                   in->freq_hz[i - 1]);
      return LHD_EINVAL;
    }
    if (!(t > 0) || !isfinite(t)) {
      lhd_diag_set(diag, "point %zu: |T| = %g at %g Hz is not positive", i + 1, t, f);
      return LHD_EINVAL;
    }
  }
  return LHD_OK;
}

/* The start (ln wn, ln zeta) from the curve's peak; LHD_ERANGE when it has none inside. */
static int start_from_peak(const lhd_seat_fit_input *in, double theta[2], lhd_diag *diag) {
  const double *f = in->freq_hz, *t = in->transmissibility;
  size_t p = 0;
  for (size_t i = 1; i < in->n; i++)
    if (t[i] > t[p]) p = i;
  if (!(t[p] > 1.0)) {
    lhd_diag_set(diag, "|T| never exceeds 1 (at most %g, at %g Hz): the curve shows no "
                 "resonance, so the spring and damper cannot be identified from it", t[p], f[p]);
    return LHD_ERANGE;
  }
  if (p == 0 || p == in->n - 1) {
    lhd_diag_set(diag, "the curve is highest at its %s point (|T| = %g at %g Hz): its resonance "
                 "lies outside the measured band, so the spring and damper cannot be identified "
                 "from it", p ? "last" : "first", t[p], f[p]);
    return LHD_ERANGE;
  }
  /* parabola through the peak and its neighbours in (ln f, ln|T|) */
  double x0 = log(f[p - 1]), x1 = log(f[p]), x2 = log(f[p + 1]);
  double y0 = log(t[p - 1]), y1 = log(t[p]), y2 = log(t[p + 1]);
  double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1), curv = (d2 - d1) / (x2 - x0);
  double xp = x1, yp = y1;
  if (curv < 0) {
    xp = 0.5 * (x0 + x1) - d1 / (2.0 * curv);
    if (xp < x0) xp = x0;
    if (xp > x2) xp = x2;
    yp = y0 + d1 * (xp - x0) + curv * (xp - x0) * (xp - x1);
  }
  double zeta = zeta_of_peak(exp(yp));
  theta[0] = log(2.0 * LHD_PI * exp(xp) / resonance_ratio(zeta));
  theta[1] = log(zeta);
  return LHD_OK;
}

int lhd_seat_fit(const lhd_seat_fit_input *in, lhd_seat_fit_result *out, lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (out) memset(out, 0, sizeof *out);
  if (!in || !out || (in->n && (!in->freq_hz || !in->transmissibility))) {
    lhd_diag_set(diag, "no transmissibility curve given");
    return LHD_EINVAL;
  }
  int status = check_input(in, diag);
  double theta[2];
  if (!status) status = start_from_peak(in, theta, diag);
  if (status) return status;
  size_t max_it = in->max_iterations ? in->max_iterations : LHD_SEAT_FIT_MAX_ITERATIONS, it = 0;
  double A[4], g[2], lambda = LAMBDA_START;
  double c0 = cost(in, theta, A, g);
  int converged = 0;
  while (!converged && it < max_it) {
    it++;
    /* (A + lambda diag(A)) delta = -g, Marquardt's scaling */
    double M[4] = {A[0] * (1.0 + lambda), A[1], A[2], A[3] * (1.0 + lambda)};
    double delta[2] = {-g[0], -g[1]};
    if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', 2, 1, M, 2, delta, 2) != 0) {
      lambda *= 10.0;
      if (lambda > LAMBDA_MAX) {
        lhd_diag_set(diag, "the fit's normal equations are singular at %g Hz, zeta %g",
                     exp(theta[0]) / (2.0 * LHD_PI), exp(theta[1]));
        return LHD_ELAPACK;
      }
      continue;
    }
    double trial[2] = {theta[0] + delta[0], theta[1] + delta[1]};
    double step = fmax(fabs(delta[0]), fabs(delta[1]));
    double c1 = cost(in, trial, NULL, NULL);
    if (isfinite(c1) && c1 <= c0) {
      theta[0] = trial[0];
      theta[1] = trial[1];
      c0 = cost(in, theta, A, g);
      lambda = fmax(lambda / 10.0, 1e-15);
    } else {
      lambda *= 10.0;
    }
    /* a step this small, taken or not, leaves the parameters where they are to precision */
    converged = step < STEP_TOL;
  }
  double wn = exp(theta[0]), zeta = exp(theta[1]);
  if (!converged) {
    lhd_diag_set(diag, "the fit did not converge in %zu iteration%s (at f_n %g Hz, zeta %g)", it,
                 it == 1 ? "" : "s", wn / (2.0 * LHD_PI), zeta);
    return LHD_EOPTIMIZER;
  }
  lhd_seat_1dof seat = seat_of(in->mass_kg, wn, zeta);
  out->k_N_per_m = seat.k_N_per_m;
  out->c_N_s_per_m = seat.c_N_s_per_m;
  out->natural_frequency_hz = wn / (2.0 * LHD_PI);
  out->damping_ratio = zeta;
  out->resonance_hz = out->natural_frequency_hz * resonance_ratio(zeta);
  out->points = in->n;
  out->iterations = it;
  double sum = 0.0;
  for (size_t i = 0; i < in->n; i++) {
    double e = fabs(lhd_seat_transmissibility(&seat, in->freq_hz[i]) / in->transmissibility[i] -
                    1.0);
    sum += e * e;
    out->max_error = fmax(out->max_error, e);
  }
  out->rms_error = sqrt(sum / (double)in->n);
  int finite = isfinite(out->k_N_per_m) && isfinite(out->c_N_s_per_m) && out->k_N_per_m > 0 &&
               out->c_N_s_per_m > 0 && isfinite(out->rms_error) && isfinite(out->max_error);
  if (!finite) {
    lhd_diag_set(diag, "the fit gave no finite spring and damper");
    memset(out, 0, sizeof *out);
    return LHD_ENUMERIC;
  }
  if (out->resonance_hz < in->freq_hz[0] || out->resonance_hz > in->freq_hz[in->n - 1]) {
    lhd_diag_set(diag, "the fitted resonance (%g Hz) lies outside the measured band %g-%g Hz: the "
                 "spring and damper cannot be identified from this curve", out->resonance_hz,
                 in->freq_hz[0], in->freq_hz[in->n - 1]);
    memset(out, 0, sizeof *out);
    return LHD_ERANGE;
  }
  return LHD_OK;
}
