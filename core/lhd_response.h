/* lhd_response.h - stationary random response of a vehicle model to an ISO 8608 road:
 * ISO 2631-1 weighted r.m.s. seat acceleration per axis (x, y: Wd; z: Wk) and the r.m.s. of
 * every constraint output (connection deflections, dynamic tyre loads).
 *
 * Two independent evaluations of the same quantities (docs/study-format.md):
 *  - frequency domain: H(w) = (K - w^2 M + i w C)^-1 (Bk + i w Bc) u(w) with the road's cross
 *    spectra (track coherence, wheelbase delay e^{-i w tau}), weighted by |W(f)|^2 and integrated
 *    in ln f by Simpson's rule (with the power-law tail beyond the grid) on a grid refined
 *    around every lightly damped mode and fine enough for the delay's cos(w tau) ripple;
 *  - covariance (exact): vehicle + road shaping filters + weighting filters as one state space
 *    driven by white noise; the wheelbase delay is exact, not a Pade approximation: the
 *    covariance is sum_gh P_gh with P_gh = e^{A (tau_h - tau_g)} X_gh, A X_gh + X_gh A^T +
 *    B_g B_h^T = 0, all solved in the eigenbasis of A. Needs road waviness 2. When that
 *    eigenbasis is too ill-conditioned for 1e-4 (condition number above 1e6, e.g. an exactly
 *    critically damped mode) the evaluation is done by the frequency path instead
 *    (lhd_response_result.grid_points > 0 then says so).
 *
 * Operating forces (lhd_vehicle.h) are inputs beside the road, independent of it and of each
 * other: a band-pass PSD in the frequency path, a two-state shaping filter in the covariance path.
 *
 * Constraint outputs: for every connection that is not a road contact, the relative
 * displacement along each translational direction with stiffness ("seat_dz", m); for every road
 * contact, the dynamic tyre load k_z * (tyre deflection) ("tyre_fl_load", N; the tyre's spring
 * force - its damping force has no finite r.m.s. on a white-velocity road).
 */
#ifndef LHD_RESPONSE_H
#define LHD_RESPONSE_H

#include <stddef.h>

#include "lhd_model.h"
#include "lhd_road.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

enum lhd_response_method { LHD_RESPONSE_COVARIANCE, LHD_RESPONSE_FREQUENCY };

/* An axis with no frequency weighting: its r.m.s. is finite only where no white noise reaches
 * the acceleration directly (no tyre damping on a w = 2 road); the covariance path refuses
 * otherwise with LHD_EINVAL. */
#define LHD_RESPONSE_UNWEIGHTED (-1)

enum lhd_output_kind { LHD_OUTPUT_DEFLECTION, LHD_OUTPUT_TYRE_LOAD };

#define LHD_OUTPUT_NAME_MAX (LHD_NAME_MAX + 16)

typedef struct {
  char name[LHD_OUTPUT_NAME_MAX];   /* "seat_dz", "tyre_fl_load" */
  char column[LHD_OUTPUT_NAME_MAX + 16]; /* CSV column: "seat_dz_rms_m", "tyre_fl_load_rms_N" */
  enum lhd_output_kind kind;
  int connection;                   /* connection index */
  int direction;                    /* enum lhd_dof (translations) */
  double static_value;              /* deflection: static deflection (m); tyre: static load (N) */
  double limit;                     /* deflection: the connection's stroke (m, 0 = none) */
} lhd_output;

/* The constraint outputs of a model (in connection order). *outputs is allocated (free()).
 * Errors: LHD_ENOMEM. */
int lhd_response_outputs(const lhd_vehicle *vehicle, const lhd_model *model,
                         lhd_output **outputs, size_t *count);

/* The eigen-decomposition of a model's own state matrix at a speed (lhd_state_space.h): what
 * the covariance evaluations of scenarios with the same model at the same speed - or at any
 * speed when the model does not depend on it (lhd_model_speed_dependent) - share, one LAPACK
 * dgeev for all of them; the results are those of each computing its own. */
typedef struct lhd_response_basis lhd_response_basis;

/* Errors: LHD_EINVAL, LHD_ENOMEM, LHD_ELAPACK, LHD_EUNSTABLE, LHD_ENUMERIC. */
int lhd_response_basis_compute(const lhd_model *model, double speed_m_s,
                               lhd_response_basis **out);
void lhd_response_basis_free(lhd_response_basis *basis);
/* The decomposition as LAPACK's dgeev of the model's n x n state matrix returned it: wr [n],
 * wi [n], then vr [n x n] (a complex pair k, k + 1 as the columns re, im) - what
 * lhd_modes_add_damped_from reads; NULL when the basis is of another order. */
const double *lhd_response_basis_dgeev(const lhd_response_basis *basis, size_t n);

/* 1 when the model's state matrix depends on the speed (a rolling tyre's slip damper). */
int lhd_model_speed_dependent(const lhd_model *model);

typedef struct {
  double speed_m_s;       /* > 0 */
  const lhd_road *road;
  double grid_refine;     /* frequency path: grid density multiplier (1 = default; 2 halves
                             every step, used to check convergence) */
  const int *weightings;  /* [3] per-axis enum lhd_weighting, or LHD_RESPONSE_UNWEIGHTED;
                             NULL = ISO 2631-1 seated health: Wd, Wd, Wk */
  const double *force_scale; /* [n_forces] multiplier of each operating force's r.m.s., >= 0;
                                NULL = 1 (the vehicle's intensities) */
  const lhd_response_basis *basis; /* covariance path: this model's decomposition at this speed
                                (lhd_response_basis_compute), NULL = computed here */
} lhd_response_input;

typedef struct {
  double aw_m_s2[3];      /* weighted r.m.s. seat acceleration x, y, z (default Wd, Wd, Wk), m/s^2 */
  double *output_rms;     /* [n_outputs] r.m.s. of each constraint output (m or N); caller's
                             array of lhd_response_outputs' length, may be NULL */
  size_t grid_points;     /* frequencies used by the frequency path; 0 when the covariance path
                             gave the result (> 0 after its ill-conditioning fallback too) */
} lhd_response_result;

/* Evaluate one scenario. `outputs` as returned by lhd_response_outputs for this model.
 * Errors: LHD_EINVAL (no seat point, bad speed, waviness other than 2 for the covariance path),
 * LHD_ENOMEM, LHD_ELAPACK, LHD_ENUMERIC (a result that is not finite). */
int lhd_response_evaluate(const lhd_vehicle *vehicle, const lhd_model *model,
                          const lhd_output *outputs, size_t n_outputs,
                          const lhd_response_input *input, enum lhd_response_method method,
                          lhd_response_result *result);

/* One parameter for lhd_response_tangent: the model (and its vehicle) assembled with the
 * parameter at theta - h and at theta + h, everything else as in the evaluated model. */
typedef struct {
  const lhd_vehicle *vehicle_lo, *vehicle_hi;
  const lhd_model *model_lo, *model_hi;
  double span;                      /* (theta + h) - (theta - h), in the parameter's unit */
} lhd_response_param;

/* The covariance path's result (bit-identical to lhd_response_evaluate's) and the derivatives
 * of its r.m.s. values with respect to n_params parameters: d_rms[p * (3 + n_outputs) + y] for
 * y = the three weighted seat axes (m/s^2 per unit), then the outputs (m or N per unit), where
 * need[y] is non-zero (need NULL: all; 0 elsewhere). The derivative is that of the covariance
 * solution with respect to the state-space matrices, exact (the Lyapunov solves and the
 * wheelbase delay's e^{A tau} differentiated in the same eigenbasis), times the matrices'
 * derivative, which is the central difference of the two assembled models: exact up to
 * rounding for a parameter the matrices are linear in (a stiffness, a damping), second-order
 * (relative error of order h^2) otherwise (a mass). No eigenvalue problem is solved again.
 * Errors: those of lhd_response_evaluate; LHD_ENUMERIC also when the covariance path cannot
 * give the scenario (an ill-conditioned eigenbasis, which lhd_response_evaluate hands to the
 * frequency path); LHD_EINVAL when a perturbed model differs in size. */
int lhd_response_tangent(const lhd_vehicle *vehicle, const lhd_model *model,
                         const lhd_output *outputs, size_t n_outputs,
                         const lhd_response_input *input, const lhd_response_param *params,
                         size_t n_params, const unsigned char *need,
                         lhd_response_result *result, double *d_rms);

/* Frequency-domain seat acceleration PSDs (one-sided, (m/s^2)^2/Hz) on a caller-given grid:
 * psd[6 * k + j] for frequency k: j = 0..2 unweighted x y z, 3..5 weighted. Errors as above. */
int lhd_response_psd(const lhd_vehicle *vehicle, const lhd_model *model,
                     const lhd_response_input *input, const double *freq_hz, size_t n_freq,
                     double *psd);

/* The variances of lhd_response_evaluate's r.m.s. values split by input, y = the three weighted
 * seat axes, then the outputs ([3 + n_outputs] each): var_road[y] driven by the road,
 * var_force[y] by the operating forces. The two are independent inputs, so a variance is their
 * sum, and the road's part is proportional to its Gd(n0): the scenario on a road scaled by s
 * (ISO 8608 classes: s = 4^offset) has the variance s var_road[y] + var_force[y] - a road
 * roughness sweep from one solve (lhd_ensemble_evaluate_road_levels). The covariance path
 * splits its one solve (the sums of the two parts equal lhd_response_evaluate's variances to
 * rounding, 1e-15 relative, not bit for bit); the frequency path, and the covariance path's
 * ill-conditioning fallback (*grid_points > 0 then, when grid_points is not NULL), evaluates
 * the road and the forces separately on the same grid (its power-law tail beyond the grid is
 * then fitted to each part, not to their sum: the same to rounding on the default study, and
 * at most a share of that tail, below 0.02 % of an r.m.s., where the parts fall there with
 * different powers). Errors as lhd_response_evaluate. */
int lhd_response_variance_parts(const lhd_vehicle *vehicle, const lhd_model *model,
                                const lhd_output *outputs, size_t n_outputs,
                                const lhd_response_input *input, enum lhd_response_method method,
                                double *var_road, double *var_force, size_t *grid_points);

/* Scenario solves (covariance or frequency path, any of the calls above; a covariance solve
 * that falls back to the frequency path counts twice) since the process started, from every
 * thread: what a test or a benchmark counts to see work shared. */
unsigned long long lhd_response_solves(void);

/* The covariance path's linear system of one scenario, for other solvers to compare with
 * (bench/): z' = A z + B w driven by unit white noises w, the output rows y = C z (the three
 * weighted seat axes, then the outputs). Noise columns 2 g and 2 g + 1 are the two road
 * components (symmetric, antisymmetric) of contact group g, the same noises delayed by
 * group_delay_s[g] behind the leading contacts (so the covariance is sum_g X_gg plus, for each
 * pair with tau_h > tau_g, e^{A (tau_h - tau_g)} X_gh and its transpose, A X_gh + X_gh A^T +
 * B_g B_h^T = 0); then one column per operating force, independent of the road. */
typedef struct {
  size_t n_states, n_noises, n_rows, n_groups;
  double *A;              /* [n_states x n_states] column-major, 1/s */
  double *B;              /* [n_states x n_noises] column-major */
  double *C;              /* [n_rows x n_states] column-major: m/s^2, m or N per state unit */
  double group_delay_s[LHD_MODEL_ROAD_CONTACTS_MAX]; /* [n_groups] delay behind the lead, s */
} lhd_response_system;

/* Errors: those of lhd_response_evaluate's covariance path before its solve. */
int lhd_response_system_build(const lhd_vehicle *vehicle, const lhd_model *model,
                              const lhd_output *outputs, size_t n_outputs,
                              const lhd_response_input *input, lhd_response_system *out);
void lhd_response_system_free(lhd_response_system *system);

#ifdef __cplusplus
}
#endif

#endif
