/* lhd_calibrate_run.h - the calibrate runner: named parameters fitted to measurements by
 * weighted least squares (docs/calibration.md).
 *
 * Residuals. A log target contributes one residual per compared axis and band:
 *   r = (ln a_model - ln a_meas) / sigma,   sigma = 1 / (2 sqrt(B T_e))
 * with a the band r.m.s. (the model's from lhd_response_psd at the seat, or at the target's
 * point, integrated over the band on LHD_CALIBRATE_PER_BAND log-spaced intervals; the log's from
 * its Hann periodogram), B the band's width and T_e the log's effective duration
 * (lhd_octave_bands.h): the standard error of the log of a band r.m.s. of a stationary Gaussian
 * signal. An aw target contributes (aw_model - aw) / sd per axis given (covariance path).
 * A point target is evaluated as a copy of the vehicle with its seat point moved there, so the
 * axes (the operator's, turned by the seat's yaw) and the path are those of the seat.
 *
 * Search. Levenberg-Marquardt in the parameters' scaled coordinates mapped onto [0, 1] (log10
 * for scale: log), steps projected onto the bounds, a forward-difference Jacobian (step 1e-6 of
 * the range; its columns evaluated in parallel, control->threads, and across the ranks of an MPI
 * job, lhd_parallel.h: every rank runs the same search, rank 0's stop flag stops them all) and
 * the normal equations solved with LAPACKE; from the baseline (clamped into the bounds) and
 * starts - 1 points drawn uniformly in the box (deterministic for a seed). The best end point
 * over the starts wins.
 *
 * Uncertainty at the optimum: covariance (J^T J)^-1 of the weighted residuals (not scaled by
 * the chi-square: the sigmas are taken as the true errors), by an eigen-decomposition; a
 * direction with an eigenvalue below 1e-12 of the largest has no finite variance (std_error
 * +inf). A parameter is flagged not identifiable when its standard error exceeds half its
 * search range (the targets cannot see it: near-zero sensitivity) or its correlation with
 * another parameter exceeds 0.95 in magnitude.
 */
#ifndef LHD_CALIBRATE_RUN_H
#define LHD_CALIBRATE_RUN_H

#include <stddef.h>

#include "lhd_calibration_file.h"
#include "lhd_error.h"
#include "lhd_run.h"
#include "lhd_study_file.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Intervals per band of the model PSD's integration grid. */
#define LHD_CALIBRATE_PER_BAND 48

/* |correlation| above which two parameters are flagged. */
#define LHD_CALIBRATE_CORRELATION_LIMIT 0.95

typedef struct {
  double value;       /* fitted value, SI (the parameter's unit) */
  double std_error;   /* its standard error, same unit (+inf: not determined) */
  double lower, upper;
  int at_bound;       /* lhd_design_at_bound: -1 lower, +1 upper, 0 inside */
  double sensitivity; /* norm of its Jacobian column: change of the residual vector per unit
                         of the scaled range, 1 */
  int identifiable;   /* 0 when flagged (see above) */
} lhd_calibrate_param;

typedef struct {
  size_t target;      /* index into calibration->targets */
  int axis;           /* 0 x, 1 y, 2 z */
  double band_hz;     /* mid-band frequency, Hz; NaN for an aw target */
  double measured;    /* band r.m.s. or aw, m/s^2 */
  double predicted;   /* the model's at the optimum, m/s^2 */
  double sigma;       /* band: standard error of ln a, 1; aw: sd, m/s^2 */
  double residual;    /* weighted residual, 1 */
} lhd_calibrate_residual;

typedef struct {
  size_t start;       /* 0 = from the baseline */
  size_t iteration;   /* Levenberg-Marquardt iteration of that start */
  int kind;           /* 0 a trial point, 1 a Jacobian point, 2 an accepted step */
  double *x;          /* [n_params] physical values (into result.history_x) */
  double chi2;        /* sum of squared weighted residuals (NaN: the evaluation failed) */
} lhd_calibrate_point;

typedef struct {
  size_t n_params;
  lhd_calibrate_param *params;  /* [n_params] */
  double *correlation;          /* [n_params x n_params] row-major; NaN where undetermined */
  size_t n_residuals;
  lhd_calibrate_residual *residuals; /* [n_residuals] at the optimum, targets in order */
  double chi2;                  /* at the optimum */
  size_t dof;                   /* n_residuals - n_params (0 when not positive) */
  double chi2_per_dof;          /* chi2 / dof (NaN when dof is 0) */
  size_t best_start;
  size_t n_history;
  lhd_calibrate_point *history; /* [n_history] every evaluated point, in search order */
  double *history_x;            /* storage of history[k].x */
  size_t n_warnings;
  char (*warnings)[256];        /* [n_warnings] one line each */
} lhd_calibrate_run_result;

/* Fit calibration->problem's parameters to the targets. control may be NULL (progress: one
 * message per iteration). Errors: LHD_EINVAL (NULL, no residual), LHD_ENOMEM, LHD_ELAPACK,
 * LHD_EINTERRUPTED, and the model's errors when the baseline itself cannot be evaluated
 * (diag: "target N (scenario S): WHY"); a trial point that fails is rejected by the search. */
int lhd_calibrate_run(const lhd_study *study, const lhd_calibration *calibration,
                      const lhd_run_control *control, lhd_calibrate_run_result *out,
                      lhd_diag *diag);

/* Free a result and zero it; NULL is a no-op. */
void lhd_calibrate_run_result_free(lhd_calibrate_run_result *result);

/* The model's prediction for target t at parameters x (physical, [n_params]; NULL: baseline):
 * band r.m.s. per axis into band_rms[3][LHD_OCTAVE_BANDS_MAX] for a log target, or aw per axis
 * into aw_m_s2[3] (either may be NULL when not needed). Errors: those of the model's assembly
 * and evaluation (diag says which). */
int lhd_calibrate_predict(const lhd_calibration *calibration, const double *x, size_t t,
                          double band_rms[3][LHD_OCTAVE_BANDS_MAX], double aw_m_s2[3],
                          lhd_diag *diag);

/* Scenario s of the study with x's study-level parameters applied (x physical, NULL: as the
 * study gives it): a scenario's speed first, then the speed scale and the road class offset, as
 * lhd_design_evaluate applies them. Errors: LHD_EINVAL (a speed that is not positive). */
int lhd_calibrate_scenario(const lhd_calibration *calibration, const double *x, size_t s,
                           lhd_scenario *out);

#ifdef __cplusplus
}
#endif

#endif
