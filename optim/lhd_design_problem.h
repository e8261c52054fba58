/* lhd_design_problem.h - the study-level design problem: named model parameters as design
 * variables, two objectives and named constraints evaluated over a scenario ensemble.
 *
 * Objectives (metrics): "a8" (EU highest-axis A(8)), "a8_vector", "a8_x" / "a8_y" / "a8_z",
 * "vdv8" (Gaussian estimate), "worst_av" (largest scenario vector sum), "travel" (largest
 * sigma x r.m.s. deflection of a connection group along an axis), "tyre_load_ratio" (largest
 * sigma x r.m.s. dynamic tyre load over its static load).
 *
 * Constraints g <= 0, each in its own unit:
 *  - travel (m): sigma x r.m.s. deflection - limit, the limit given or a fraction of the stroke;
 *  - tyre_lift_off (N): sigma x r.m.s. dynamic tyre load - static tyre load (no lift-off);
 *  - static_deflection (m): |static deflection| under gravity (with payload) - limit;
 *  - frequency_band (Hz): min(f - lower, upper - f) for the lowest mode with at least half the
 *    largest share of a body's motion along an axis (the seat's vertical suspension mode, also
 *    when an operator model rides on the seat), i.e. positive while the frequency is inside the
 *    band that must be avoided;
 *  - damping_ratio (1): max(lower - zeta, zeta - upper) for the damping ratio zeta of the
 *    connection group's own mode along an axis: the mode that stores the largest share of its
 *    strain energy in those connections' springs along that axis (the seat's vertical
 *    suspension mode for seat, z), at the modes' default speed. It keeps a design to damping a
 *    real part can deliver (a seat damper near 0.2-0.5, an elastomer mount below about 0.2);
 *  - end_stop_impacts (1/day): expected end-stop impacts of a connection group along an axis
 *    per working day - the allowed number, the frequency-domain estimate of the time-domain
 *    impact count: Rice's level-crossing rate of a Gaussian travel, nu = sigma_v / (2 pi sigma)
 *    (exp(-b_c^2 / 2 sigma^2) + exp(-b_e^2 / 2 sigma^2)) per second (b_c, b_e the free travels
 *    in compression and extension, sigma the r.m.s. travel, sigma_v that of its rate), summed
 *    over the group's connections and over the scenarios times their hours. sigma_v comes from
 *    a rate probe the evaluation adds across each such connection (a spring and a damper in
 *    series, time constant 0.2 ms, at 1e-4 of the connection's damping, whose spring
 *    deflection is 0.2 ms x the rate); ensemble results handed back leave its outputs out.
 *  - vdv8 (m/s^1.75): the daily VDV's Gaussian estimate (highest axis) - limit, the
 *    frequency-domain estimate of the time-domain VDV(8) (with the operator population, the
 *    worst operator's);
 *  - mtvv (m/s^2), dzd (m/s^2), sd (MPa): the simulated MTVV (largest 1 s running r.m.s. with
 *    the seated-health factors), ISO 2631-5 daily dose Dzd and daily compressive stress Sd -
 *    limit. They have no frequency-domain estimate (lhd_constraint_estimated is 0): the
 *    evaluation gives g = 0 and g_scale = limit, the search leaves them out and only the time
 *    domain (lhd_shock_eval.h) judges them.
 * Each is the worst case over the scenarios (or load cases) of the ensemble (end_stop_impacts:
 * their sum).
 *
 * With an operator population (lhd_ensemble.operators, lhd_operator.h) every design is evaluated
 * for each operator's seated mass: the objectives are the worst operator's or the weighted mean,
 * as the population says; each constraint is the worst over the operators.
 */
#ifndef LHD_DESIGN_PROBLEM_H
#define LHD_DESIGN_PROBLEM_H

#include <stddef.h>

#include "lhd_ensemble.h"
#include "lhd_optimizer.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_COLUMN_MAX 96

enum lhd_scale { LHD_SCALE_LINEAR, LHD_SCALE_LOG };

typedef struct {
  char param[2 * LHD_NAME_MAX]; /* named model parameter, e.g. "seat.kz" */
  double lower, upper;          /* bounds in SI units (> 0 for log scale) */
  enum lhd_scale scale;         /* log: the optimizer works on log10 of the value */
  char column[LHD_COLUMN_MAX];  /* CSV column, e.g. "seat_kz_N_per_m" */
} lhd_design_variable;

enum lhd_metric_kind {
  LHD_METRIC_A8, LHD_METRIC_A8_VECTOR, LHD_METRIC_A8_X, LHD_METRIC_A8_Y, LHD_METRIC_A8_Z,
  LHD_METRIC_VDV8, LHD_METRIC_WORST_AV, LHD_METRIC_TRAVEL, LHD_METRIC_TYRE_LOAD_RATIO
};

/* The metrics, one row each: the name a study file uses, the CSV column of the ensemble-wide
 * ones ("a8_m_per_s2"; NULL for travel and tyre_load_ratio, whose column names their
 * parameters) and the unit. The one list every other place takes them from. */
typedef struct {
  enum lhd_metric_kind kind;
  const char *name;
  const char *column;
  const char *unit;
} lhd_metric_info;

#define LHD_METRIC_COUNT 9

/* Row `kind` of the table (kind < LHD_METRIC_COUNT). */
const lhd_metric_info *lhd_metric_info_of(enum lhd_metric_kind kind);

/* The row named `name`, or NULL. */
const lhd_metric_info *lhd_metric_lookup(const char *name);

typedef struct {
  enum lhd_metric_kind kind;
  char connection[LHD_NAME_MAX]; /* travel: connection parameter prefix ("seat", "cab_mount") */
  int direction;                 /* travel: enum lhd_dof, default z */
  double sigma;                  /* travel / tyre: multiple of the r.m.s., default 3 */
  char column[LHD_COLUMN_MAX];   /* "a8_m_per_s2", "seat_dz_3sigma_m", ... */
} lhd_metric;

/* The value of metric m on vehicle v's ensemble result r, in the metric's unit. Errors:
 * LHD_EINVAL (NULL, no output for a travel metric's connection, a non-finite value). */
int lhd_metric_value(const lhd_vehicle *v, const lhd_ensemble_result *r, const lhd_metric *m,
                     double *value);

enum lhd_constraint_kind {
  LHD_CONSTRAINT_TRAVEL, LHD_CONSTRAINT_TYRE_LIFT_OFF, LHD_CONSTRAINT_STATIC_DEFLECTION,
  LHD_CONSTRAINT_FREQUENCY_BAND, LHD_CONSTRAINT_DAMPING_RATIO, LHD_CONSTRAINT_END_STOP_IMPACTS,
  LHD_CONSTRAINT_VDV8, LHD_CONSTRAINT_MTVV, LHD_CONSTRAINT_DZD, LHD_CONSTRAINT_SD
};

typedef struct {
  char name[LHD_NAME_MAX];
  enum lhd_constraint_kind kind;
  char target[LHD_NAME_MAX];     /* connection parameter prefix, or body (frequency_band) */
  int direction;                 /* enum lhd_dof, default z */
  double sigma;                  /* travel / tyre, default 3 */
  double limit;                  /* travel / static deflection, m (0: use fraction_of_stroke);
                                    vdv8: m/s^1.75; mtvv, dzd: m/s^2; sd: MPa */
  double fraction_of_stroke;     /* travel: limit = fraction x the connection's stroke */
  int load_case;                 /* static deflection: load case index, -1 = every one used */
  double lower_hz, upper_hz;     /* frequency band to stay out of */
  double lower, upper;           /* damping ratio: the band to stay in (-inf / +inf: no bound) */
  double impacts_per_day;        /* end_stop_impacts: the impacts allowed per day, >= 0 */
  double compression_m, extension_m; /* end_stop_impacts: free travel from the static position
                                    to the stop, m (0: half the connection's stroke, as the
                                    simulation's default end-stops) */
  char column[LHD_COLUMN_MAX];   /* "seat_travel_m" */
} lhd_constraint;

/* 1 when the frequency-domain evaluation estimates constraint c (every kind but mtvv, dzd and
 * sd, which only a time-domain run measures), else 0. */
int lhd_constraint_estimated(const lhd_constraint *c);

typedef struct {
  const lhd_vehicle *vehicle;    /* baseline machine (not modified) */
  const lhd_ensemble *ensemble;
  lhd_design_variable vars[LHD_OPT_MAX_VARIABLES];
  size_t n_vars;
  lhd_metric objectives[2];      /* primary, secondary (Pareto axis) */
  size_t n_objectives;           /* 2, or 1: a single objective (objectives[1] repeats it and
                                    no Pareto front is traced) */
  lhd_constraint constraints[LHD_OPT_MAX_CONSTRAINTS];
  size_t n_constraints;
  enum lhd_response_method method;
  int threads;                   /* OpenMP threads across scenarios, 0 = default */
  char air_suspension[LHD_NAME_MAX]; /* connection parameter prefix of an air seat suspension
                                    that re-levels to each operator ("" = none: a mechanical
                                    seat keeps its rates) */
} lhd_design_problem;

typedef struct {
  int status;                    /* 0, or why the design could not be evaluated */
  double f[2];                   /* objective values in their units */
  double g[LHD_OPT_MAX_CONSTRAINTS]; /* constraint values g <= 0, in their units */
  double g_scale[LHD_OPT_MAX_CONSTRAINTS]; /* the unit of each constraint's normalization */
  double a8_axis_m_s2[3];        /* the ensemble's A(8) per axis with the seated-health factors
                                    (1.4 A(8)x, 1.4 A(8)y, A(8)z), m/s^2 */
  size_t a8_axis;                /* the axis that sets the EU A(8): 0 x, 1 y, 2 z */
  /* the operator population (all 0 without one) */
  size_t n_operators;            /* operators evaluated */
  size_t governing_operator;     /* the operator with the highest primary objective; its
                                    ensemble result is the one handed back */
  double operator_f[LHD_OPERATORS_MAX][2]; /* each operator's objectives, their units (f: the
                                    worst of each over the operators, or the weighted mean) */
  double operator_a8_axis_m_s2[LHD_OPERATORS_MAX][3]; /* each operator's A(8) per axis, m/s^2 */
} lhd_design_eval;

/* Evaluate design x (physical values of the variables, [n_vars]); NULL x = the baseline.
 * If ensemble_out is not NULL it receives the ensemble result on success (caller frees; zeroed
 * otherwise): with an operator population, the governing operator's. a8_axis_m_s2 and a8_axis
 * are the governing operator's too for the worst-operator objective, the weighted means (and
 * their highest axis) for the weighted one. Errors (returned and in out->status): LHD_EINVAL,
 * LHD_ENOMEM, and any evaluation status (unstable model, failed scenario: LHD_ENUMERIC...); diag
 * (may be NULL) says which scenario, objective or constraint failed and why. */
int lhd_design_evaluate(const lhd_design_problem *problem, const double *x, lhd_design_eval *out,
                        lhd_ensemble_result *ensemble_out, lhd_diag *diag);

/* n designs x[n x n_vars] that differ only in the road.class_offset variable (a roughness
 * sweep) evaluated at once: out[k] (and ensembles_out[k], diags[k] when not NULL) as
 * lhd_design_evaluate gives them for design k, from one ensemble solve per scenario and
 * operator (lhd_ensemble_evaluate_road_levels, Gd(n0) x 4^offset) and the models and modes
 * of the load cases once: the same values to rounding (not bit for bit; 1e-12 relative, tests/
 * test_plan_road_levels.c), statuses and reasons alike. A design's values do not depend on the
 * others evaluated with it. Returns LHD_OK when each design's status is in out[k].status;
 * LHD_EINVAL (NULL, n 0, no single road.class_offset variable, designs differing elsewhere),
 * LHD_ENOMEM. */
int lhd_design_evaluate_road_levels(const lhd_design_problem *problem, const double *x, size_t n,
                                    lhd_design_eval *out, lhd_ensemble_result *ensembles_out,
                                    lhd_diag *diags);

/* Design x evaluated (*out exactly as lhd_design_evaluate gives it) with the gradient of its
 * objectives and constraints with respect to the scaled variables u (lhd_design_to_scaled):
 * df[k * n_vars + i] = d f_k / d u_i, dg[j * n_vars + i] = d g_j / d u_i, in the units of f
 * and g (g not normalized by g_scale). On the covariance path a vehicle parameter's derivative
 * is analytic: the covariance solution differentiated in its eigenbasis (lhd_response_tangent),
 * chained through the weighted r.m.s., A(8) and VDV, the largest travel or tyre load (the
 * scenario and output that set it) and the operator population (the operator that sets a
 * maximum, or the weighted mean); the static-deflection, frequency-band and damping-ratio
 * constraints, which read models and modes and no response, by central differences of those
 * constraints on the vehicle with the parameter at x (1 -/+ 1e-4) (an assembly and a modal
 * analysis each). Where two operators, scenarios or outputs tie for a maximum the derivative is
 * the first one's: a one-sided derivative at a kink, left to the optimizer like any kink.
 * Study-level parameters (road.class_offset, speeds), the frequency path and a scenario the
 * covariance path hands to the frequency path get central differences of lhd_design_evaluate
 * in u with step fd_step x max(1, |u_i|) (one-sided at a bound), and so do all variables when
 * a perturbed design cannot be built (a variable at 0); a component whose steps cannot be
 * evaluated is 0. The status is that of evaluating x: LHD_EINVAL (NULL arguments, fd_step not
 * positive), LHD_ENOMEM, and lhd_design_evaluate's (in out->status, diag as it says). */
int lhd_design_gradient(const lhd_design_problem *problem, const double *x, double fd_step,
                        lhd_design_eval *out, double *df, double *dg, lhd_diag *diag);

/* The most components an objective splits into (lhd_design_components). */
#define LHD_DESIGN_COMPONENTS_MAX (3 * LHD_OPERATORS_MAX)

/* Objective k (0 or 1) of evaluated design e as the maximum of smooth parts, each the value of
 * a part in the objective's unit, into c (lhd_design_components(p, NULL, k, NULL) of them):
 * with the worst-operator objective (or no population) each operator's value, and for the EU
 * A(8) each operator's three axes (1.4 A(8)x, 1.4 A(8)y, A(8)z of operator 0, then operator
 * 1 ...). f[k] is exactly their largest. Where two parts tie f[k] has a kink that a gradient
 * method converges on only when it sees the parts (the optimizer's epigraph form). Returns the
 * count (at most LHD_DESIGN_COMPONENTS_MAX), 0 when f[k] is not such a maximum (a weighted
 * mean over operators, or a single part) or p is NULL. */
size_t lhd_design_components(const lhd_design_problem *problem, const lhd_design_eval *e, int k,
                             double *c);

/* lhd_design_gradient with, when dc is not NULL, the gradients of the objectives' components
 * (those of f[0], then those of f[1], lhd_design_components' order) with respect to u:
 * dc[r * n_vars + i], derived as the objectives' are. */
int lhd_design_gradient_components(const lhd_design_problem *problem, const double *x,
                                   double fd_step, lhd_design_eval *out, double *df, double *dg,
                                   double *dc, lhd_diag *diag);

/* The vehicle with design x applied (a deep copy; free with lhd_vehicle_free). A variable on a
 * direction that is rigid in the vehicle file (an absent retrofit suspension, e.g.
 * axle_rear.kz) releases that direction into a spring-damper for every design x; x = NULL is
 * the machine as built, so the baseline is the "absent" option. */
int lhd_design_apply(const lhd_design_problem *problem, const double *x, lhd_vehicle *out);

/* The ensemble's scenarios with design x's study-level parameters applied, in *out (a copy of
 * all n_scenarios, free() it; NULL when x sets none - the ensemble's own apply): a scenario's
 * speed first, then the speed scale on every speed and the road class offset on every
 * roughness (Gd(n0) x 4^offset). Errors: LHD_EINVAL (a speed or scale that is not positive),
 * LHD_ENOMEM. */
int lhd_design_apply_ensemble(const lhd_design_problem *problem, const double *x,
                              lhd_scenario **out);

/* Where variable i's value x sits: -1 on its lower bound, +1 on its upper bound (within 1e-3
 * of the scaled range), 0 inside. A design on a bound is the search telling that the bound,
 * not the physics, decides: widen it, or ask whether a part with that value exists. */
int lhd_design_at_bound(const lhd_design_problem *problem, size_t i, double x);

/* Scaled <-> physical values of the variables. */
void lhd_design_to_scaled(const lhd_design_problem *problem, const double *x, double *u);
void lhd_design_from_scaled(const lhd_design_problem *problem, const double *u, double *x);

/* Study-level parameters, usable as design, DOE or sensitivity variables like the vehicle's own
 * (lhd_vehicle_param_get: "seat.kz", "loaded.payload_mass" ...), for what the operation varies:
 *  - LHD_ROAD_CLASS_OFFSET: all the ensemble's roads made rougher by this many ISO 8608 classes
 *    (Gd(n0) x 4^offset; baseline 0, may be fractional or negative; linear scale);
 *  - LHD_SPEED_SCALE: every scenario's speed times this factor (baseline 1, > 0);
 *  - "scenario.<name>.speed_kmh": one scenario's speed, km/h (baseline the study's, > 0).
 * A scenario's speed is applied first, then the scale. */
#define LHD_ROAD_CLASS_OFFSET "road.class_offset"
#define LHD_SPEED_SCALE "speed.scale"

/* 1 when `param` names a study-level parameter (whatever the ensemble holds), else 0. */
int lhd_design_param_is_ensemble(const char *param);

/* Baseline value of a parameter: the vehicle's, or the study-level one's above.
 * Errors: LHD_ENOTFOUND (no such parameter, or no such scenario). */
int lhd_design_param_baseline(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                              const char *param, double *value);

/* Baseline value of variable i (lhd_design_param_baseline). Errors: LHD_EINVAL, LHD_ENOTFOUND. */
int lhd_design_baseline(const lhd_design_problem *problem, size_t i, double *value);

/* Unit suffix of a parameter's CSV column: "N_per_m" for kz and carcass_kx, "kg" for mass and
 * payload_mass, "N" for rms_force, "km_per_h" for a scenario's speed, ... */
const char *lhd_param_unit(const char *param);

/* Unit of a metric ("m_per_s2", "m", "1") and of a constraint ("m", "N", "Hz"). */
const char *lhd_metric_unit(const lhd_metric *metric);
const char *lhd_constraint_unit(const lhd_constraint *constraint);

/* A problem on `vehicle` and `ensemble` (both kept by reference) with the defaults every study
 * section starts from: no variables or constraints, the covariance path, objectives A(8) and
 * the vector-sum A(8), the OpenMP default thread count. */
void lhd_design_problem_init(lhd_design_problem *problem, const lhd_vehicle *vehicle,
                             const lhd_ensemble *ensemble);

/* Fill column names (vars, objectives, constraints) from the other fields. */
void lhd_design_problem_name_columns(lhd_design_problem *problem);

#ifdef __cplusplus
}
#endif

#endif
