/* lhd_sensitivity.h - global sensitivity analysis on the unit hypercube: plans (points to
 * evaluate) and estimators, separated so that the evaluations can run in parallel and resume
 * through a journal.
 *
 *  - Sobol indices (Saltelli et al. 2010): matrices A, B (N x d, from a 2d-dimensional Sobol
 *    sequence) and AB_i (A with column i from B): N (d + 2) points. First order
 *    S_i = mean(f_B (f_ABi - f_A)) / V (Saltelli 2010), total ST_i = mean((f_A - f_ABi)^2) / (2 V)
 *    (Jansen 1999), V the variance of f over A and B; percentile bootstrap intervals.
 *  - Morris elementary effects (Morris 1991; mu* of Campolongo et al. 2007): r trajectories of
 *    d + 1 points on a p-level grid with step Delta = p / (2 (p - 1)).
 */
#ifndef LHD_SENSITIVITY_H
#define LHD_SENSITIVITY_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Points of a Sobol-index plan: [n_base (d + 2) x d] row-major, rows A (n_base), B (n_base),
 * then AB_1 (n_base), ..., AB_d. Needs 2 d <= LHD_SOBOL_MAX_DIM. Errors: LHD_EINVAL. */
size_t lhd_sobol_plan_size(size_t n_base, size_t d);
int lhd_sobol_plan(size_t n_base, size_t d, double *points);

typedef struct {
  double s1, s1_lo, s1_hi;   /* first-order index and its bootstrap interval */
  double st, st_lo, st_hi;   /* total index and interval */
} lhd_sobol_index;

/* Estimate the indices from f evaluated on the plan (same order), with `resamples` bootstrap
 * resamples (seeded) for a `confidence` interval (e.g. 0.95). out: [d]. Errors: LHD_EINVAL
 * (zero variance), LHD_ENOMEM. */
int lhd_sobol_analyze(size_t n_base, size_t d, const double *f, size_t resamples,
                      double confidence, uint64_t seed, lhd_sobol_index *out);

/* Morris plan: r trajectories of d + 1 points on `levels` levels (even, >= 2), seeded:
 * [r (d + 1) x d]. Errors: LHD_EINVAL. */
int lhd_morris_plan(size_t r, size_t d, size_t levels, uint64_t seed, double *points);

typedef struct {
  double mu, mu_star, sigma; /* mean, mean absolute and standard deviation of the effects */
} lhd_morris_effect;

/* Elementary effects from f on the plan (same order). out: [d]. Errors: LHD_EINVAL. */
int lhd_morris_analyze(size_t r, size_t d, const double *points, const double *f,
                       lhd_morris_effect *out);

#ifdef __cplusplus
}
#endif

#endif
