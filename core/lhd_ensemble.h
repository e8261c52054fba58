/* lhd_ensemble.h - a working day as an ensemble of scenarios (load case, road, speed, hours),
 * evaluated scenario by scenario (OpenMP across scenarios; results do not depend on the thread
 * count) and aggregated into the daily exposure A(8) (docs/study-format.md).
 */
#ifndef LHD_ENSEMBLE_H
#define LHD_ENSEMBLE_H

#include <stddef.h>

#include "lhd_response.h"
#include "lhd_operator.h"
#include "lhd_road.h"
#include "lhd_vehicle.h"
#include "lhd_wbv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most vehicle parameters a scenario may set for itself. */
#define LHD_SCENARIO_OVERRIDES_MAX 8

/* A named vehicle parameter (lhd_vehicle_param_set) and its value in SI units. */
typedef struct {
  char param[2 * LHD_NAME_MAX];
  double value;
} lhd_param_value;

typedef struct {
  char name[LHD_NAME_MAX];
  size_t load_case;         /* index into the vehicle's load cases */
  lhd_road road;
  double speed_m_s;         /* > 0 */
  double hours;             /* daily exposure in this scenario, h (> 0) */
  double force_scale[LHD_OPERATING_FORCES_MAX]; /* multiplier of each operating force's r.m.s.
                               in this scenario (vehicle order; 1 unless the study says) */
  int isolators_locked;     /* the seat's lockable fore-aft and lateral isolators are locked in
                               this scenario (e.g. while digging); acted on by the retrofit */
  lhd_param_value overrides[LHD_SCENARIO_OVERRIDES_MAX]; /* [n_overrides] vehicle parameters
                               that differ in this scenario, applied over the vehicle given to
                               the evaluation (over a design too) */
  size_t n_overrides;
} lhd_scenario;

typedef struct {
  lhd_scenario *scenarios;  /* [n_scenarios], owned */
  size_t n_scenarios;
  lhd_operator_population operators; /* who works the day; lhd_ensemble_evaluate evaluates the
                               vehicle as given (its own operator), the design evaluation
                               (lhd_design_problem.h) every operator of the population */
} lhd_ensemble;

typedef struct {
  size_t n_scenarios;
  size_t n_outputs;
  lhd_output *outputs;      /* [n_outputs] constraint outputs (static values of load case 0) */
  int *status;              /* [n_scenarios] LHD_OK or the scenario's error */
  lhd_diag *reason;         /* [n_scenarios] why a scenario failed (its model's
                               assembly message, else lhd_strerror of its status); "" if ok */
  int *method_used;         /* [n_scenarios] enum lhd_response_method that gave the result: the
                               frequency path when the covariance path handed an
                               ill-conditioned scenario over to it */
  double (*aw_m_s2)[3];     /* [n_scenarios] weighted r.m.s. x, y, z (Wd, Wd, Wk) */
  double *av_m_s2;          /* [n_scenarios] vector sum with seated-health k (1.4, 1.4, 1) */
  double *output_rms;       /* [n_scenarios x n_outputs] row-major r.m.s. of each output */
  double *output_static;    /* [n_scenarios x n_outputs] static value in the scenario's load
                               case (deflection m, tyre load N) */
  int exposure_valid;       /* 1 when every scenario succeeded */
  lhd_wbv_exposure exposure;/* daily exposure (A(8), Gaussian-estimate VDV) over the ensemble */
  /* derivatives (lhd_ensemble_evaluate_tangent; n_params 0 and NULL otherwise) */
  size_t n_params;
  int tangent_valid;        /* 1 when every scenario's derivatives were computed */
  double *d_aw_m_s2;        /* [n_params x n_scenarios x 3] d aw / d theta_p, m/s^2 per unit */
  double *d_output_rms;     /* [n_params x n_scenarios x n_outputs] d rms / d theta_p of the
                               outputs asked for (0 for the others), m or N per unit */
  double *d_output_static;  /* [n_params x n_scenarios x n_outputs] d static value / d theta_p
                               (central difference of the assembled models), m or N per unit */
} lhd_ensemble_result;

/* One parameter of lhd_ensemble_evaluate_tangent: the vehicle with the parameter at theta - h
 * and at theta + h (everything else as the evaluated vehicle). */
typedef struct {
  const lhd_vehicle *lo, *hi;
  double span;              /* (theta + h) - (theta - h), in the parameter's unit */
} lhd_ensemble_param;

/* The vehicle a scenario runs on: a copy of `vehicle` (*out, zeroed first; lhd_vehicle_free)
 * with the scenario's overrides applied, a rigid direction released as a design variable
 * releases it. Errors: LHD_EINVAL, LHD_ENOMEM, LHD_ENOTFOUND (an unknown parameter; diag names
 * it). */
int lhd_scenario_vehicle(const lhd_vehicle *vehicle, const lhd_scenario *scenario,
                         lhd_vehicle *out, lhd_diag *diag);

/* Free an ensemble's scenarios; NULL is a no-op. */
void lhd_ensemble_free(lhd_ensemble *ensemble);

/* Evaluate every scenario with `method` (threads: OpenMP team size, 0 = the OpenMP default).
 * A scenario with overrides is evaluated on its own copy of the vehicle with them applied.
 * A scenario that fails - also one whose load case cannot be assembled - is recorded in
 * status[] and the others go on; the call itself fails only on bad arguments (LHD_EINVAL) or
 * memory (LHD_ENOMEM).
 * The daily VDV is the Gaussian estimate VDV_i = a_w (3 T_i)^(1/4) (E a^4 = 3 sigma^4). */
int lhd_ensemble_evaluate(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                          enum lhd_response_method method, int threads,
                          lhd_ensemble_result *result);

/* Which constraint outputs lhd_ensemble_evaluate_tangent differentiates (non-zero: this one). */
typedef int (*lhd_output_filter)(const lhd_output *output, void *user);

/* lhd_ensemble_evaluate on the covariance path, with the derivatives of every scenario's
 * weighted r.m.s. and of the outputs `needed` accepts (NULL: all) with respect to n_params
 * parameters (lhd_response_tangent; the result's values are those of
 * lhd_ensemble_evaluate, bit for bit). A scenario whose derivatives cannot be had (the
 * covariance path hands it to the frequency path) keeps its value and clears tangent_valid.
 * Errors as lhd_ensemble_evaluate; LHD_EINVAL also for a parameter without both vehicles. */
int lhd_ensemble_evaluate_tangent(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                                  int threads, const lhd_ensemble_param *params,
                                  size_t n_params, lhd_output_filter needed, void *user,
                                  lhd_ensemble_result *result);

/* lhd_ensemble_evaluate of the ensemble on n_levels road roughness levels at once: results[k]
 * (n_levels of them, each freed with lhd_ensemble_result_free) is the ensemble with every
 * scenario's Gd(n0) multiplied by road_scale[k] (>= 0; 4^offset for a road.class_offset), from
 * one solve per scenario: the road's part of every variance is proportional to Gd(n0), the
 * operating forces' part does not depend on it (lhd_response_variance_parts). The values equal
 * those of n_levels lhd_ensemble_evaluate calls to rounding, not bit for bit (the split solve
 * sums its terms in another order): 2e-15 relative on the default study
 * (tests/test_road_levels.c); statuses, methods, outputs and static values are the same. Errors as lhd_ensemble_evaluate;
 * LHD_EINVAL also for no levels or a scale that is negative or not finite. */
int lhd_ensemble_evaluate_road_levels(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                                      enum lhd_response_method method, int threads,
                                      const double *road_scale, size_t n_levels,
                                      lhd_ensemble_result *results);

/* Free a result's arrays and zero it; NULL is a no-op. */
void lhd_ensemble_result_free(lhd_ensemble_result *result);

/* The load cases' models an evaluation assembled, handed to the caller, which need not
 * assemble them again (a design evaluation's model constraints read the same ones):
 * models[l] when assembled[l], and with parameters the perturbed ones, perturbed[2 * (l *
 * n_params + p) + k] (k 0: theta - h, 1: theta + h) when perturbed_assembled[...] is set. A
 * caller may move a model out (clearing its flag). bases[l]: the decomposition of load case
 * l's state matrix at the speed asked for (NULL: no scenario ran it there, or not on the
 * covariance path), for its damped modes (lhd_modes_add_damped_from). */
typedef struct {
  size_t n_load_cases, n_params;
  lhd_model *models;                  /* [n_load_cases] */
  unsigned char *assembled;           /* [n_load_cases] */
  lhd_model *perturbed;               /* [2 x n_load_cases x n_params] */
  unsigned char *perturbed_assembled; /* [2 x n_load_cases x n_params] */
  lhd_response_basis **bases;         /* [n_load_cases] */
} lhd_ensemble_models;

/* lhd_ensemble_evaluate (n_params 0) or lhd_ensemble_evaluate_tangent (n_params > 0, the
 * covariance path) that also hands over the load cases' models in *models (zeroed first; free
 * with lhd_ensemble_models_free, also after a failure), and with basis_speed_m_s > 0 the
 * decompositions the scenarios that run at that speed used. Errors as those two. */
int lhd_ensemble_evaluate_models(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                                 enum lhd_response_method method, int threads,
                                 const lhd_ensemble_param *params, size_t n_params,
                                 lhd_output_filter needed, void *user, double basis_speed_m_s,
                                 lhd_ensemble_result *result, lhd_ensemble_models *models);

/* Free the models still flagged and the arrays, and zero *models; NULL is a no-op. */
void lhd_ensemble_models_free(lhd_ensemble_models *models);

#ifdef __cplusplus
}
#endif

#endif
