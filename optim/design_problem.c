#include "lhd_design_problem.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_modes.h"
#include "lhd_operator.h"

const char *lhd_param_unit(const char *param) {
  if (!strcmp(param, LHD_ROAD_CLASS_OFFSET)) return "classes";
  if (!strcmp(param, LHD_SPEED_SCALE)) return "1";
  const char *dot = strrchr(param, '.');
  const char *field = dot ? dot + 1 : param;
  if (!strcmp(field, "speed_kmh")) return "km_per_h";
  if (!strcmp(field, "mass") || !strcmp(field, "payload_mass")) return "kg";
  if (!strcmp(field, "rms_force")) return "N";
  if (!strcmp(field, "stroke")) return "m";
  if (!strncmp(field, "carcass_k", 9)) return "N_per_m";
  if (!strcmp(field, "c_kappa_per_load")) return "1";
  if (!strcmp(field, "c_alpha_per_load")) return "per_rad";
  if (!strncmp(field, "series_", 7)) field += 7;
  int rotational = field[1] == 'r';
  if (field[0] == 'k') return rotational ? "N_m_per_rad" : "N_per_m";
  if (field[0] == 'c') return rotational ? "N_m_s_per_rad" : "N_s_per_m";
  return "1";
}

/* What a study-level (ensemble) parameter addresses; the vehicle's own parameters are
 * ENSEMBLE_NONE. */
enum ensemble_param { ENSEMBLE_NONE, ENSEMBLE_ROAD_OFFSET, ENSEMBLE_SPEED_SCALE, ENSEMBLE_SPEED };

#define SCENARIO_PREFIX "scenario."
#define SPEED_FIELD ".speed_kmh"

/* "scenario.<name>.speed_kmh" with a non-empty name. */
static int is_scenario_speed(const char *param) {
  size_t np = strlen(SCENARIO_PREFIX), nf = strlen(SPEED_FIELD), n = strlen(param);
  return n > np + nf && !strncmp(param, SCENARIO_PREFIX, np) &&
         !strcmp(param + n - nf, SPEED_FIELD);
}

/* The kind of `param` and, for a scenario's speed, the scenario's index (*scenario). */
static enum ensemble_param ensemble_param_of(const lhd_ensemble *e, const char *param,
                                             size_t *scenario) {
  if (!strcmp(param, LHD_ROAD_CLASS_OFFSET)) return ENSEMBLE_ROAD_OFFSET;
  if (!strcmp(param, LHD_SPEED_SCALE)) return ENSEMBLE_SPEED_SCALE;
  if (!is_scenario_speed(param)) return ENSEMBLE_NONE;
  size_t np = strlen(SCENARIO_PREFIX), len = strlen(param) - np - strlen(SPEED_FIELD);
  for (size_t s = 0; e && s < e->n_scenarios; s++)
    if (strlen(e->scenarios[s].name) == len && !strncmp(e->scenarios[s].name, param + np, len)) {
      *scenario = s;
      return ENSEMBLE_SPEED;
    }
  return ENSEMBLE_NONE; /* a scenario the ensemble does not have: not found */
}

int lhd_design_param_baseline(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                              const char *param, double *value) {
  size_t s = 0;
  switch (ensemble_param_of(ensemble, param, &s)) {
  case ENSEMBLE_ROAD_OFFSET: *value = 0.0; return LHD_OK;
  case ENSEMBLE_SPEED_SCALE: *value = 1.0; return LHD_OK;
  case ENSEMBLE_SPEED: *value = ensemble->scenarios[s].speed_m_s * 3.6; return LHD_OK;
  case ENSEMBLE_NONE: break;
  }
  return lhd_vehicle_param_get(vehicle, param, value);
}

int lhd_design_param_is_ensemble(const char *param) {
  return !strcmp(param, LHD_ROAD_CLASS_OFFSET) || !strcmp(param, LHD_SPEED_SCALE) ||
         is_scenario_speed(param);
}

static const lhd_metric_info metric_table[LHD_METRIC_COUNT] = {
    {LHD_METRIC_A8, "a8", "a8_m_per_s2", "m_per_s2"},
    {LHD_METRIC_A8_VECTOR, "a8_vector", "a8_vector_m_per_s2", "m_per_s2"},
    {LHD_METRIC_A8_X, "a8_x", "a8_x_m_per_s2", "m_per_s2"},
    {LHD_METRIC_A8_Y, "a8_y", "a8_y_m_per_s2", "m_per_s2"},
    {LHD_METRIC_A8_Z, "a8_z", "a8_z_m_per_s2", "m_per_s2"},
    {LHD_METRIC_VDV8, "vdv8", "vdv8_m_per_s1_75", "m_per_s1_75"},
    {LHD_METRIC_WORST_AV, "worst_av", "worst_av_m_per_s2", "m_per_s2"},
    {LHD_METRIC_TRAVEL, "travel", NULL, "m"},
    {LHD_METRIC_TYRE_LOAD_RATIO, "tyre_load_ratio", NULL, "1"},
};

const lhd_metric_info *lhd_metric_info_of(enum lhd_metric_kind kind) {
  return &metric_table[kind];
}

const lhd_metric_info *lhd_metric_lookup(const char *name) {
  for (size_t k = 0; k < LHD_METRIC_COUNT; k++)
    if (!strcmp(metric_table[k].name, name)) return &metric_table[k];
  return NULL;
}

const char *lhd_metric_unit(const lhd_metric *m) { return metric_table[m->kind].unit; }

const char *lhd_constraint_unit(const lhd_constraint *c) {
  switch (c->kind) {
  case LHD_CONSTRAINT_TYRE_LIFT_OFF: return "N";
  case LHD_CONSTRAINT_FREQUENCY_BAND: return "Hz";
  case LHD_CONSTRAINT_DAMPING_RATIO: return "1";
  case LHD_CONSTRAINT_END_STOP_IMPACTS: return "per_day";
  case LHD_CONSTRAINT_VDV8: return "m_per_s1_75";
  case LHD_CONSTRAINT_MTVV:
  case LHD_CONSTRAINT_DZD: return "m_per_s2";
  case LHD_CONSTRAINT_SD: return "mpa";
  default: return "m";
  }
}

int lhd_constraint_estimated(const lhd_constraint *c) {
  return c && c->kind != LHD_CONSTRAINT_MTVV && c->kind != LHD_CONSTRAINT_DZD &&
         c->kind != LHD_CONSTRAINT_SD;
}

void lhd_design_problem_init(lhd_design_problem *p, const lhd_vehicle *vehicle,
                             const lhd_ensemble *ensemble) {
  memset(p, 0, sizeof *p);
  p->vehicle = vehicle;
  p->ensemble = ensemble;
  p->method = LHD_RESPONSE_COVARIANCE;
  p->objectives[0].kind = LHD_METRIC_A8;
  p->objectives[1].kind = LHD_METRIC_A8_VECTOR;
  p->n_objectives = 2;
}

void lhd_design_problem_name_columns(lhd_design_problem *p) {
  for (size_t i = 0; i < p->n_vars; i++) {
    char name[2 * LHD_NAME_MAX];
    snprintf(name, sizeof name, "%s", p->vars[i].param);
    for (char *c = name; *c; c++)
      if (*c == '.') *c = '_';
    snprintf(p->vars[i].column, LHD_COLUMN_MAX, "%.60s_%s", name, lhd_param_unit(p->vars[i].param));
  }
  for (int k = 0; k < 2; k++) {
    lhd_metric *m = &p->objectives[k];
    char column[LHD_COLUMN_MAX]; /* built apart: the struct's own fields are the inputs */
    if (m->kind == LHD_METRIC_TRAVEL)
      snprintf(column, sizeof column, "%.60s_d%s_%gsigma_m", m->connection,
               lhd_dof_name(m->direction), m->sigma);
    else if (m->kind == LHD_METRIC_TYRE_LOAD_RATIO)
      snprintf(column, sizeof column, "tyre_load_%gsigma_ratio", m->sigma);
    else
      snprintf(column, sizeof column, "%s", metric_table[m->kind].column);
    memcpy(m->column, column, sizeof column);
  }
  for (size_t j = 0; j < p->n_constraints; j++) {
    char column[LHD_COLUMN_MAX];
    snprintf(column, sizeof column, "%.60s_%s", p->constraints[j].name,
             lhd_constraint_unit(&p->constraints[j]));
    memcpy(p->constraints[j].column, column, sizeof column);
  }
}

/* The tolerance of lhd_design_at_bound, a fraction of the scaled range. */
#define AT_BOUND_FRACTION 1e-3

int lhd_design_at_bound(const lhd_design_problem *p, size_t i, double x) {
  if (i >= p->n_vars) return 0;
  const lhd_design_variable *v = &p->vars[i];
  int log_scale = v->scale == LHD_SCALE_LOG && v->lower > 0 && x > 0;
  double lo = log_scale ? log10(v->lower) : v->lower, hi = log_scale ? log10(v->upper) : v->upper;
  double u = log_scale ? log10(x) : x, tol = AT_BOUND_FRACTION * (hi - lo);
  if (u <= lo + tol) return -1;
  if (u >= hi - tol) return 1;
  return 0;
}

void lhd_design_to_scaled(const lhd_design_problem *p, const double *x, double *u) {
  for (size_t i = 0; i < p->n_vars; i++)
    u[i] = p->vars[i].scale == LHD_SCALE_LOG ? log10(x[i]) : x[i];
}

void lhd_design_from_scaled(const lhd_design_problem *p, const double *u, double *x) {
  for (size_t i = 0; i < p->n_vars; i++)
    x[i] = p->vars[i].scale == LHD_SCALE_LOG ? pow(10.0, u[i]) : u[i];
}

int lhd_design_baseline(const lhd_design_problem *p, size_t i, double *value) {
  if (i >= p->n_vars) return LHD_EINVAL;
  return lhd_design_param_baseline(p->vehicle, p->ensemble, p->vars[i].param, value);
}

int lhd_design_apply(const lhd_design_problem *p, const double *x, lhd_vehicle *out) {
  if (out) memset(out, 0, sizeof *out);
  lhd_vehicle v;
  int status = lhd_vehicle_copy(p->vehicle, &v);
  /* A variable on a rigid direction (an absent retrofit suspension) makes it a spring-damper
   * while designs are evaluated; the baseline (x = NULL) keeps the machine as built. */
  for (size_t i = 0; x && i < p->n_vars && !status; i++) {
    if (lhd_design_param_is_ensemble(p->vars[i].param)) continue;
    int released = lhd_vehicle_param_release(&v, p->vars[i].param);
    if (released < 0) status = released;
  }
  for (size_t i = 0; x && i < p->n_vars && !status; i++)
    if (!lhd_design_param_is_ensemble(p->vars[i].param))
      status = lhd_vehicle_param_set(&v, p->vars[i].param, x[i]);
  if (status) {
    lhd_vehicle_free(&v);
    return status;
  }
  *out = v;
  return LHD_OK;
}

/* Connection parameter prefix of an output. */
static const char *output_group(const lhd_vehicle *v, const lhd_output *o) {
  return v->connections[o->connection].param;
}

/* Travel limit of connection i under constraint c: the given limit or a fraction of its stroke. */
static double travel_limit(const lhd_vehicle *v, size_t i, const lhd_constraint *c) {
  return c->limit > 0 ? c->limit : c->fraction_of_stroke * v->connections[i].stroke_m;
}

/* max over scenarios and matching deflection outputs of sigma * rms - limit (constraint c),
 * or of sigma * rms itself (a metric: c = NULL). *found: some output matched. */
/* The output a travel metric or constraint reads: a deflection of `group` along `direction`. */
static int is_travel_output(const lhd_vehicle *v, const lhd_output *out, const char *group,
                            int direction) {
  return out->kind == LHD_OUTPUT_DEFLECTION && out->direction == direction &&
         !strcmp(output_group(v, out), group);
}

/* max over scenarios and matching deflection outputs of sigma * rms - limit (constraint c),
 * or of sigma * rms itself (a metric: c = NULL). *found: some output matched. at (may be NULL)
 * receives the entry s * n_outputs + o that sets it (the first of equal ones). */
static double worst_travel(const lhd_vehicle *v, const lhd_ensemble_result *r, const char *group,
                           int direction, double sigma, const lhd_constraint *con, int *found,
                           size_t *at) {
  double worst = -INFINITY;
  *found = 0;
  for (size_t o = 0; o < r->n_outputs; o++) {
    const lhd_output *out = &r->outputs[o];
    if (!is_travel_output(v, out, group, direction)) continue;
    double limit = con ? travel_limit(v, (size_t)out->connection, con) : 0.0;
    for (size_t s = 0; s < r->n_scenarios; s++) {
      double t = sigma * r->output_rms[s * r->n_outputs + o] - limit;
      if (at && (!*found || t > worst)) *at = s * r->n_outputs + o;
      worst = fmax(worst, t);
      *found = 1;
    }
  }
  return worst;
}

/* max over scenarios and contacts of sigma * rms load - static load (ratio: divided by it);
 * at as for worst_travel (unchanged when there is no tyre). */
static double worst_tyre(const lhd_ensemble_result *r, double sigma, int ratio, size_t *at) {
  double worst = -INFINITY;
  int first = 1;
  for (size_t o = 0; o < r->n_outputs; o++) {
    if (r->outputs[o].kind != LHD_OUTPUT_TYRE_LOAD) continue;
    for (size_t s = 0; s < r->n_scenarios; s++) {
      double dyn = sigma * r->output_rms[s * r->n_outputs + o];
      double stat = r->output_static[s * r->n_outputs + o];
      double t = ratio ? dyn / stat : dyn - stat;
      if (at && (first || t > worst)) *at = s * r->n_outputs + o;
      worst = fmax(worst, t);
      first = 0;
    }
  }
  return worst;
}

int lhd_metric_value(const lhd_vehicle *v, const lhd_ensemble_result *r, const lhd_metric *m,
                     double *value) {
  if (!v || !r || !m || !value || (int)m->kind >= LHD_METRIC_COUNT) return LHD_EINVAL;
  const lhd_wbv_exposure *e = &r->exposure;
  int found = 1;
  double x = NAN;
  switch (m->kind) {
  case LHD_METRIC_A8: x = e->a8_m_s2; break;
  case LHD_METRIC_A8_VECTOR: x = e->a8_vector_m_s2; break;
  case LHD_METRIC_A8_X: x = e->a8_axis_m_s2[0]; break;
  case LHD_METRIC_A8_Y: x = e->a8_axis_m_s2[1]; break;
  case LHD_METRIC_A8_Z: x = e->a8_axis_m_s2[2]; break;
  case LHD_METRIC_VDV8: x = e->vdv_m_s175; break;
  case LHD_METRIC_WORST_AV:
    x = 0.0;
    for (size_t s = 0; s < r->n_scenarios; s++) x = fmax(x, r->av_m_s2[s]);
    break;
  case LHD_METRIC_TRAVEL:
    x = worst_travel(v, r, m->connection, m->direction, m->sigma, NULL, &found, NULL);
    break;
  case LHD_METRIC_TYRE_LOAD_RATIO: x = worst_tyre(r, m->sigma, 1, NULL); break;
  }
  if (!found || !isfinite(x)) return LHD_EINVAL;
  *value = x;
  return LHD_OK;
}

/* d A(8)_a / d theta_p (seated-health factor included) from the derivatives of r (the
 * ensemble `ens`): A(8)_a = k_a sqrt(sum_s aw_sa^2 T_s / 8 h). */
static double a8_axis_derivative(const lhd_ensemble_result *r, const lhd_ensemble *ens,
                                 size_t a, size_t p) {
  double k = lhd_wbv_health_k[a], A = r->exposure.a8_axis_m_s2[a], sum = 0.0;
  if (!(A > 0.0)) return 0.0;
  for (size_t s = 0; s < r->n_scenarios; s++)
    sum += r->aw_m_s2[s][a] * ens->scenarios[s].hours * 3600.0 *
           r->d_aw_m_s2[(p * r->n_scenarios + s) * 3 + a];
  return k * k * sum / (LHD_WBV_T8_S * A);
}

/* d value / d theta_p of metric m (lhd_metric_value) from the derivatives of r (evaluated on
 * the ensemble `ens`): the active axis, scenario or output of a maximum. */
static double metric_derivative(const lhd_vehicle *v, const lhd_ensemble_result *r,
                                const lhd_ensemble *ens, const lhd_metric *m, size_t p) {
  const lhd_wbv_exposure *e = &r->exposure;
  size_t ns = r->n_scenarios, no = r->n_outputs, at = 0;
  const double *k = lhd_wbv_health_k;
  int found = 0;
  switch (m->kind) {
  case LHD_METRIC_A8: return a8_axis_derivative(r, ens, e->a8_axis, p);
  case LHD_METRIC_A8_X: return a8_axis_derivative(r, ens, 0, p);
  case LHD_METRIC_A8_Y: return a8_axis_derivative(r, ens, 1, p);
  case LHD_METRIC_A8_Z: return a8_axis_derivative(r, ens, 2, p);
  case LHD_METRIC_A8_VECTOR: {
    double d = 0.0;
    for (size_t a = 0; a < 3; a++) d += e->a8_axis_m_s2[a] * a8_axis_derivative(r, ens, a, p);
    return e->a8_vector_m_s2 > 0.0 ? d / e->a8_vector_m_s2 : 0.0;
  }
  case LHD_METRIC_VDV8: { /* k^4 sum 3 T aw^3 daw / VDV^3 on the highest axis */
    size_t a = e->vdv_axis;
    double d = 0.0, vdv = e->vdv_axis_m_s175[a];
    for (size_t s = 0; s < ns; s++) {
      double aw = r->aw_m_s2[s][a], T = ens->scenarios[s].hours * 3600.0;
      d += 3.0 * T * aw * aw * aw * r->d_aw_m_s2[(p * ns + s) * 3 + a];
    }
    return vdv > 0.0 ? pow(k[a], 4) * d / (vdv * vdv * vdv) : 0.0;
  }
  case LHD_METRIC_WORST_AV: {
    double x = 0.0;
    for (size_t s = 0; s < ns; s++)
      if (r->av_m_s2[s] > x) {
        x = r->av_m_s2[s];
        at = s;
        found = 1;
      }
    if (!found) return 0.0;
    double d = 0.0;
    for (size_t a = 0; a < 3; a++)
      d += k[a] * k[a] * r->aw_m_s2[at][a] * r->d_aw_m_s2[(p * ns + at) * 3 + a];
    return d / x;
  }
  case LHD_METRIC_TRAVEL:
    worst_travel(v, r, m->connection, m->direction, m->sigma, NULL, &found, &at);
    return found ? m->sigma * r->d_output_rms[p * ns * no + at] : 0.0;
  case LHD_METRIC_TYRE_LOAD_RATIO: {
    if (!isfinite(worst_tyre(r, m->sigma, 1, &at))) return 0.0;
    double rms = r->output_rms[at], stat = r->output_static[at];
    double drms = r->d_output_rms[p * ns * no + at], dstat = r->d_output_static[p * ns * no + at];
    return m->sigma * (drms * stat - rms * dstat) / (stat * stat);
  }
  }
  return 0.0;
}

/* 1 when a scenario of the ensemble runs load case l. */
static int load_case_used(const lhd_ensemble *ens, size_t l) {
  for (size_t s = 0; s < ens->n_scenarios; s++)
    if (ens->scenarios[s].load_case == l) return 1;
  return 0;
}

/* The models and modes of the load cases, each computed once per design evaluation however
 * many constraints read it. */
typedef struct {
  const lhd_vehicle *v;
  lhd_model *models;             /* [n] */
  lhd_modes *modes;              /* [n] */
  unsigned char *state;          /* [n] 0 none, 1 model, 2 and its undamped modes, 3 and its
                                    damped modes (at the modes' default speed) */
  size_t n;
  lhd_response_basis *const *bases; /* [n] or NULL: the models' decompositions at the modes'
                                       default speed, borrowed (lhd_ensemble_models) */
} load_cases;

static int load_cases_init(load_cases *lc, const lhd_vehicle *v) {
  lc->v = v;
  lc->bases = NULL;
  lc->n = v->n_load_cases;
  lc->models = calloc(lc->n, sizeof *lc->models);
  lc->modes = calloc(lc->n, sizeof *lc->modes);
  lc->state = calloc(lc->n, sizeof *lc->state);
  return lc->models && lc->modes && lc->state ? LHD_OK : LHD_ENOMEM;
}

static void load_cases_free(load_cases *lc) {
  for (size_t l = 0; lc->state && l < lc->n; l++) {
    if (lc->state[l] >= 2) lhd_modes_free(&lc->modes[l]);
    if (lc->state[l] >= 1) lhd_model_free(&lc->models[l]);
  }
  free(lc->models);
  free(lc->modes);
  free(lc->state);
}

/* Take over the models an ensemble evaluation assembled: models[l * stride] for load case l
 * when assembled[l * stride] (then cleared: the load cases own it). The same models as
 * lhd_model_assemble would give here (the same vehicle and load case). */
static void load_cases_adopt(load_cases *lc, lhd_model *models, unsigned char *assembled,
                             size_t stride) {
  for (size_t l = 0; l < lc->n; l++) {
    if (lc->state[l] || !assembled[l * stride]) continue;
    lc->models[l] = models[l * stride];
    lc->state[l] = 1;
    assembled[l * stride] = 0;
  }
}

/* The model of load case l and, when `modes` is not NULL, its modes: undamped ones only unless
 * `damped` (a frequency needs no damped modes: no eigenvalue problem of the state matrix). */
static int load_case_get(load_cases *lc, size_t l, const lhd_model **model,
                         const lhd_modes **modes, int damped, lhd_diag *diag) {
  int status = LHD_OK;
  if (lc->state[l] < 1 && !(status = lhd_model_assemble(lc->v, l, &lc->models[l], diag)))
    lc->state[l] = 1;
  if (!status && modes && lc->state[l] < 2 &&
      !(status = lhd_modes_compute_undamped(&lc->models[l], &lc->modes[l], diag)))
    lc->state[l] = 2;
  if (!status && modes && damped && lc->state[l] < 3) {
    status = lhd_modes_add_damped_from(&lc->models[l], LHD_MODES_DEFAULT_SPEED_M_S,
                                       lc->bases ? lc->bases[l] : NULL, &lc->modes[l], diag);
    lc->state[l] = status ? 1 : 3; /* a failure has freed the modes */
  }
  if (status) return status;
  *model = &lc->models[l];
  if (modes) *modes = &lc->modes[l];
  return LHD_OK;
}

/* Kinetic energy of `body` moving along translation `dof` in mode shape phi (independent
 * DOFs), per unit modal amplitude: m (T phi)_d^2. */
static double body_axis_energy(const lhd_model *m, int body, int dof, const double *phi) {
  for (size_t a = 0; a < m->n_full; a++) {
    if (m->full_body[a] != body || m->full_kind[a] != dof) continue;
    double q = 0.0;
    for (size_t j = 0; j < m->n; j++) q += m->T[a + m->n_full * j] * phi[j];
    return m->bodies[body].mass_kg * q * q;
  }
  return 0.0;
}

/* The mode a frequency-band or damping-ratio constraint reads where it is largest: its load
 * case and mode, and the sign with which the mode's frequency or damping ratio enters g. */
typedef struct {
  size_t load_case, mode;
  double sign;
} active_mode;

/* Frequency of the lowest mode with at least half the largest share of `body`'s motion along
 * the constraint's axis (the seat's vertical suspension mode for body seat, axis z), in each
 * load case used;
 * g = max over them of min(f - lower, upper - f). at (may be NULL): the mode that sets g. */
static int band_constraint(load_cases *lc, const lhd_ensemble *ens, const lhd_constraint *c,
                           double *g, active_mode *at, lhd_diag *diag) {
  int body = lhd_vehicle_body_index(lc->v, c->target);
  if (body < 0) return LHD_EINVAL;
  double worst = -INFINITY;
  for (size_t l = 0; l < lc->n; l++) {
    if (!load_case_used(ens, l)) continue;
    const lhd_model *model;
    const lhd_modes *modes;
    int status = load_case_get(lc, l, &model, &modes, 0, diag);
    if (status) return status;
    /* the lowest mode carrying at least half the largest share of the body's motion along the
       axis: the seat suspension's mode, not a stiffer mode of an operator model riding on it */
    double top = 0.0;
    for (size_t j = 0; j < modes->n; j++)
      top = fmax(top, body_axis_energy(model, body, c->direction, modes->shape + j * modes->n));
    size_t best = 0;
    double best_e = -1.0;
    for (size_t j = 0; j < modes->n && best_e < 0.5 * top; j++) {
      best = j;
      best_e = body_axis_energy(model, body, c->direction, modes->shape + j * modes->n);
    }
    double f = modes->freq_hz[best];
    if (!(best_e > 0)) return LHD_EINVAL; /* the body cannot move along that axis */
    double here = fmin(f - c->lower_hz, c->upper_hz - f);
    if (at && here > worst)
      *at = (active_mode){l, best, f - c->lower_hz <= c->upper_hz - f ? 1.0 : -1.0};
    worst = fmax(worst, here);
  }
  *g = worst;
  return LHD_OK;
}

/* Strain energy of mode shape phi stored in the springs of the connections named `target`
 * (parameter prefix) along relative direction `dir`: sum k (D_dir phi)^2 / 2. */
static double group_strain_energy(const lhd_model *m, const lhd_vehicle *v, const char *target,
                                  int dir, const double *phi) {
  double e = 0.0;
  for (size_t i = 0; i < m->n_connections; i++) {
    if (strcmp(v->connections[i].param, target)) continue;
    const double *D = m->conn_map + i * 6 * m->n;
    double d = 0.0;
    for (size_t j = 0; j < m->n; j++) d += D[(size_t)dir + 6 * j] * phi[j];
    e += 0.5 * m->conn_k[i * 6 + (size_t)dir] * d * d;
  }
  return e;
}

/* The connection group's own mode along an axis: the mode with the largest share of its strain
 * energy (omega^2 / 2 for a mass-normalized shape) in the group's springs along the axis.
 * Errors: LHD_EINVAL (no mode strains them; diag says so). */
static int group_mode(const lhd_model *model, const lhd_modes *modes, const lhd_vehicle *v,
                      const char *target, int direction, size_t *mode, lhd_diag *diag) {
  size_t best = modes->n;
  double best_share = 0.0;
  for (size_t j = 0; j < modes->n; j++) {
    double w = 2.0 * LHD_PI * modes->freq_hz[j];
    double share =
        group_strain_energy(model, v, target, direction, modes->shape + j * modes->n) /
        (0.5 * w * w);
    if (share > best_share) {
      best_share = share;
      best = j;
    }
  }
  if (best == modes->n) {
    lhd_diag_set(diag, "no mode strains %s along %s (no stiffness there?)", target,
                 lhd_dof_name(direction));
    return LHD_EINVAL;
  }
  *mode = best;
  return LHD_OK;
}

/* Damping ratio of the connection group's own mode (group_mode) in each load case used;
 * g = the worst of max(lower - zeta, zeta - upper). at as for band_constraint. */
static int damping_constraint(load_cases *lc, const lhd_ensemble *ens,
                              const lhd_constraint *c, double *g, active_mode *at,
                              lhd_diag *diag) {
  double worst = -INFINITY;
  for (size_t l = 0; l < lc->n; l++) {
    if (!load_case_used(ens, l)) continue;
    const lhd_model *model;
    const lhd_modes *modes;
    int status = load_case_get(lc, l, &model, &modes, 1, diag);
    size_t best = 0;
    if (!status) status = group_mode(model, modes, lc->v, c->target, c->direction, &best, diag);
    if (status) return status;
    double zeta = modes->damping_ratio[best];
    double here = fmax(c->lower - zeta, zeta - c->upper);
    if (at && here > worst)
      *at = (active_mode){l, best, c->lower - zeta >= zeta - c->upper ? -1.0 : 1.0};
    worst = fmax(worst, here);
  }
  *g = worst;
  return LHD_OK;
}

/* Static deflection of a connection group along an axis, largest over the load cases asked. */
static int static_constraint(load_cases *lc, const lhd_ensemble *ens, const lhd_constraint *c,
                             double *g, lhd_diag *diag) {
  double worst = -INFINITY;
  int found = 0;
  for (size_t l = 0; l < lc->n; l++) {
    int used = c->load_case >= 0 ? (size_t)c->load_case == l : load_case_used(ens, l);
    if (!used) continue;
    const lhd_model *model;
    int status = load_case_get(lc, l, &model, NULL, 0, diag);
    if (status) return status;
    for (size_t i = 0; i < lc->v->n_connections; i++) {
      size_t d = (size_t)c->direction;
      double k = model->conn_k[i * 6 + d];
      if (strcmp(lc->v->connections[i].param, c->target) || k <= 0) continue;
      worst = fmax(worst, fabs(model->static_force[i * 6 + d] / k) - c->limit);
      found = 1;
    }
  }
  if (!found) return LHD_EINVAL;
  *g = worst;
  return LHD_OK;
}

/* The travel-rate probe of an end_stop_impacts constraint (Rice's formula needs the r.m.s.
 * of the travel's rate, which the response does not give): a Maxwell element of time constant
 * RATE_PROBE_TAU - a spring k_p to body b in series with a damper c_p = k_p tau to body a,
 * joined at a probe body of mass m_p with one DOF along the axis - whose spring deflection y is
 * a constraint output. Below 1 / tau, y = tau (the travel's rate) to O((w tau)^2)
 * (6e-4 at 20 Hz); c_p is 1e-4 of the connection's own damping, so the probe takes no
 * noticeable force; m_p = c_p tau / 10 puts the probe's two real poles near -5.6e3 and
 * -4.4e4 1/s, far above the vehicle's modes and without an oscillating mode of its own. */
#define RATE_PROBE_TAU 2e-4           /* s */
#define RATE_PROBE_DAMPING_SHARE 1e-4 /* c_p / the connection's c (at least 10 N s/m) */
#define RATE_PROBE_PREFIX "lhd_rate_probe_"

/* The probe connection (its spring) of connection i along dir: "lhd_rate_probe_<i><axis>". */
static void rate_probe_name(size_t i, int dir, char *buf, size_t size) {
  snprintf(buf, size, RATE_PROBE_PREFIX "%zu%s", i, lhd_dof_name(dir));
}

/* 1 when the problem has an end_stop_impacts constraint (its vehicles carry rate probes). */
static int needs_rate_probes(const lhd_design_problem *p) {
  for (size_t j = 0; j < p->n_constraints; j++)
    if (p->constraints[j].kind == LHD_CONSTRAINT_END_STOP_IMPACTS) return 1;
  return 0;
}

/* Add to v (owned) a rate probe for every connection and axis an end_stop_impacts constraint
 * reads. Errors: LHD_ENOMEM, LHD_EINVAL (a road contact). */
static int add_rate_probes(const lhd_design_problem *p, lhd_vehicle *v) {
  size_t n_conn = v->n_connections;
  for (size_t j = 0; j < p->n_constraints; j++) {
    const lhd_constraint *c = &p->constraints[j];
    if (c->kind != LHD_CONSTRAINT_END_STOP_IMPACTS) continue;
    for (size_t i = 0; i < n_conn; i++) {
      if (strcmp(v->connections[i].param, c->target)) continue;
      char name[LHD_NAME_MAX];
      rate_probe_name(i, c->direction, name, sizeof name);
      int have = 0;
      for (size_t k = n_conn; k < v->n_connections && !have; k++)
        have = !strcmp(v->connections[k].name, name);
      if (have) continue; /* two constraints on the same travel share a probe */
      if (v->connections[i].body_b == LHD_ROAD) return LHD_EINVAL;
      lhd_body *bodies = realloc(v->bodies, (v->n_bodies + 1) * sizeof *bodies);
      if (!bodies) return LHD_ENOMEM;
      v->bodies = bodies;
      lhd_connection *conns = realloc(v->connections, (v->n_connections + 2) * sizeof *conns);
      if (!conns) return LHD_ENOMEM;
      v->connections = conns;
      const lhd_connection *con = &conns[i];
      double cp = RATE_PROBE_DAMPING_SHARE * fmax(con->c[c->direction], 10.0);
      double mp = cp * RATE_PROBE_TAU / 10.0;
      lhd_body *probe = &bodies[v->n_bodies];
      memset(probe, 0, sizeof *probe);
      snprintf(probe->name, sizeof probe->name, "%s", name);
      probe->mass_kg = mp;
      for (int a = 0; a < 3; a++) {
        probe->inertia_kg_m2[a][a] = mp;
        probe->cg_m[a] = con->point_b_m[a];
      }
      probe->dof_mask = 1u << c->direction;
      lhd_connection *spring = &conns[v->n_connections], *damper = spring + 1;
      memset(spring, 0, 2 * sizeof *spring);
      snprintf(spring->name, sizeof spring->name, "%s", name);
      snprintf(spring->param, sizeof spring->param, "%s", name);
      snprintf(damper->name, sizeof damper->name, "%.50s_damper", name);
      snprintf(damper->param, sizeof damper->param, "%.50s_damper", name);
      spring->body_a = damper->body_a = (int)v->n_bodies;
      spring->body_b = con->body_b;
      damper->body_b = con->body_a;
      memcpy(spring->point_a_m, con->point_b_m, sizeof spring->point_a_m);
      memcpy(spring->point_b_m, con->point_b_m, sizeof spring->point_b_m);
      memcpy(damper->point_a_m, con->point_a_m, sizeof damper->point_a_m);
      memcpy(damper->point_b_m, con->point_a_m, sizeof damper->point_b_m);
      spring->k[c->direction] = cp / RATE_PROBE_TAU;
      damper->c[c->direction] = cp;
      v->n_bodies++;
      v->n_connections += 2;
    }
  }
  return LHD_OK;
}

/* The output of connection `name`'s deflection along dir in r, or r->n_outputs. */
static size_t output_of(const lhd_vehicle *v, const lhd_ensemble_result *r, const char *name,
                        int dir) {
  for (size_t o = 0; o < r->n_outputs; o++)
    if (r->outputs[o].kind == LHD_OUTPUT_DEFLECTION && r->outputs[o].direction == dir &&
        !strcmp(v->connections[r->outputs[o].connection].name, name))
      return o;
  return r->n_outputs;
}

/* The expected end-stop impacts per day of constraint c (Rice, lhd_design_problem.h) on the
 * ensemble result r of vehicle v (its rate probes in), minus the allowed number, in *g:
 * N = sum 3600 h (sigma_v / 2 pi sigma) E, E = sum over both stops of exp(-b^2 / 2 sigma^2).
 * With n_params > 0 (r carries derivatives) also dg[p] through the r.m.s. travels and rates. */
static int impact_constraint(const lhd_vehicle *v, const lhd_ensemble_result *r,
                             const lhd_ensemble *ens, const lhd_constraint *c, double *g,
                             size_t n_params, double *dg, lhd_diag *diag) {
  size_t ns = r->n_scenarios, no = r->n_outputs;
  double total = 0.0;
  int found = 0;
  for (size_t q = 0; q < n_params; q++) dg[q] = 0.0;
  for (size_t o = 0; o < no; o++) {
    const lhd_output *out = &r->outputs[o];
    if (!is_travel_output(v, out, c->target, c->direction)) continue;
    const lhd_connection *con = &v->connections[out->connection];
    char name[LHD_NAME_MAX];
    rate_probe_name((size_t)out->connection, c->direction, name, sizeof name);
    size_t po = output_of(v, r, name, c->direction);
    if (po == no) {
      lhd_diag_set(diag, "no travel-rate probe on %s", con->name);
      return LHD_EINVAL;
    }
    double half = 0.5 * con->stroke_m;
    double b[2] = {c->compression_m > 0 ? c->compression_m : half,
                   c->extension_m > 0 ? c->extension_m : half};
    if (!(b[0] > 0 && b[1] > 0)) {
      lhd_diag_set(diag, "connection %s has no stroke: give compression and extension",
                   con->name);
      return LHD_EINVAL;
    }
    found = 1;
    for (size_t s = 0; s < ns; s++) {
      double sigma = r->output_rms[s * no + o], sv = r->output_rms[s * no + po] / RATE_PROBE_TAU;
      double day_s = 3600.0 * ens->scenarios[s].hours;
      if (!(sigma > 0)) continue; /* a travel that does not move never reaches a stop */
      double e = 0.0, de = 0.0;   /* sum of exp(-b^2 / 2 sigma^2) and its d / d sigma */
      for (int k = 0; k < 2; k++) {
        double x = b[k] / sigma, ek = exp(-0.5 * x * x);
        e += ek;
        de += ek * x * x / sigma;
      }
      double nu0 = sv / (2.0 * LHD_PI * sigma); /* mean zero up-crossings per second */
      total += day_s * nu0 * e;
      for (size_t q = 0; q < n_params; q++) {
        double ds = r->d_output_rms[(q * ns + s) * no + o];
        double dsv = r->d_output_rms[(q * ns + s) * no + po] / RATE_PROBE_TAU;
        double dnu0 = (dsv - nu0 * 2.0 * LHD_PI * ds) / (2.0 * LHD_PI * sigma);
        dg[q] += day_s * (dnu0 * e + nu0 * de * ds);
      }
    }
  }
  if (!found) return LHD_EINVAL;
  *g = total - c->impacts_per_day;
  return LHD_OK;
}

/* A constraint that reads the load cases' models and modes, not the ensemble. */
static int model_constraint(load_cases *lc, const lhd_ensemble *ens, const lhd_constraint *c,
                            double *g, lhd_diag *diag) {
  switch (c->kind) {
  case LHD_CONSTRAINT_STATIC_DEFLECTION: return static_constraint(lc, ens, c, g, diag);
  case LHD_CONSTRAINT_FREQUENCY_BAND: return band_constraint(lc, ens, c, g, NULL, diag);
  case LHD_CONSTRAINT_DAMPING_RATIO: return damping_constraint(lc, ens, c, g, NULL, diag);
  default: return LHD_EINVAL;
  }
}

int lhd_design_apply_ensemble(const lhd_design_problem *p, const double *x,
                              lhd_scenario **out) {
  if (!out) return LHD_EINVAL;
  *out = NULL;
  if (!p) return LHD_EINVAL;
  for (int pass = 0; pass < 2 && x; pass++)
    for (size_t i = 0; i < p->n_vars; i++) {
      size_t s = 0;
      enum ensemble_param kind = ensemble_param_of(p->ensemble, p->vars[i].param, &s);
      if (kind == ENSEMBLE_NONE || (pass == 0) != (kind == ENSEMBLE_SPEED)) continue;
      if (!(x[i] > 0) && kind != ENSEMBLE_ROAD_OFFSET) return LHD_EINVAL;
      if (!*out) {
        size_t n = p->ensemble->n_scenarios;
        if (!(*out = malloc(n * sizeof **out))) return LHD_ENOMEM;
        memcpy(*out, p->ensemble->scenarios, n * sizeof **out);
      }
      lhd_scenario *sc = *out;
      for (size_t k = 0; k < p->ensemble->n_scenarios; k++) {
        if (kind == ENSEMBLE_ROAD_OFFSET) sc[k].road.gd_n0_m3 *= pow(4.0, x[i]);
        if (kind == ENSEMBLE_SPEED_SCALE) sc[k].speed_m_s *= x[i];
      }
      if (kind == ENSEMBLE_SPEED) sc[s].speed_m_s = x[i] / 3.6;
    }
  return LHD_OK;
}

/* The derivatives of one vehicle's objectives and constraints with respect to some of the
 * problem's vehicle variables: their perturbed vehicles in, the derivatives out. */
typedef struct {
  size_t n;                                        /* variables differentiated */
  lhd_ensemble_param param[LHD_OPT_MAX_VARIABLES]; /* the vehicle at x -/+ h, the span */
  double df[2][LHD_OPT_MAX_VARIABLES];             /* d f_k / d x_q, the metric's unit per
                                                      the variable's */
  double dg[LHD_OPT_MAX_CONSTRAINTS][LHD_OPT_MAX_VARIABLES]; /* d g_j / d x_q */
  double da8[3][LHD_OPT_MAX_VARIABLES];            /* d A(8)_a / d x_q per axis, m/s^2 per
                                                      the variable's unit (health factors in) */
  double dc[2 * LHD_DESIGN_COMPONENTS_MAX][LHD_OPT_MAX_VARIABLES]; /* the objectives'
                                                      components (lhd_design_components) */
  int valid;                                       /* every derivative was had */
} vehicle_tangent;

/* The outputs a problem's travel and tyre metrics and constraints read (an lhd_output_filter). */
static int output_needed(const lhd_output *o, void *user) {
  const lhd_design_problem *p = ((const lhd_design_problem *const *)user)[0];
  const lhd_vehicle *v = ((const lhd_vehicle *const *)user)[1];
  for (size_t k = 0; k < 2; k++) {
    const lhd_metric *m = &p->objectives[k];
    if (m->kind == LHD_METRIC_TRAVEL && is_travel_output(v, o, m->connection, m->direction))
      return 1;
    if (m->kind == LHD_METRIC_TYRE_LOAD_RATIO && o->kind == LHD_OUTPUT_TYRE_LOAD) return 1;
  }
  for (size_t j = 0; j < p->n_constraints; j++) {
    const lhd_constraint *c = &p->constraints[j];
    if ((c->kind == LHD_CONSTRAINT_TRAVEL || c->kind == LHD_CONSTRAINT_END_STOP_IMPACTS) &&
        is_travel_output(v, o, c->target, c->direction))
      return 1;
    if (c->kind == LHD_CONSTRAINT_END_STOP_IMPACTS && o->kind == LHD_OUTPUT_DEFLECTION &&
        !strncmp(v->connections[o->connection].name, RATE_PROBE_PREFIX,
                 strlen(RATE_PROBE_PREFIX)))
      return 1;
    if (c->kind == LHD_CONSTRAINT_TYRE_LIFT_OFF && o->kind == LHD_OUTPUT_TYRE_LOAD) return 1;
  }
  return 0;
}

static int model_constraint(load_cases *lc, const lhd_ensemble *ens, const lhd_constraint *c,
                            double *g, lhd_diag *diag);

/* phi^T (K + sum_m d_m k_m d_m^T) phi and phi^T M phi: the locked stiffness and the mass of a
 * model along a shape. */
static void locked_forms(const lhd_model *m, const double *phi, double *k, double *mass) {
  size_t n = m->n;
  *k = *mass = 0.0;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      *k += phi[i] * m->K[i + n * j] * phi[j];
      *mass += phi[i] * m->M[i + n * j] * phi[j];
    }
  for (size_t b = 0; b < m->n_series; b++) {
    double d = 0.0;
    for (size_t j = 0; j < n; j++) d += m->series_map[b * n + j] * phi[j];
    *k += m->series[b].k * d * d;
  }
}

/* The dynamic stiffness Z(s) = s^2 M + s C + K + sum_m d_m d_m^T k c s / (k + c s) (the series
 * branches at the modes' speed) as q^T Z q (and q^T Z'(s) q in *dz when not NULL). */
static double complex dynamic_form(const lhd_model *m, double complex s, const double complex *q,
                                   double complex *dz) {
  size_t n = m->n;
  double complex z = 0.0, zp = 0.0;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double complex qq = q[i] * q[j];
      z += qq * (s * s * m->M[i + n * j] + s * m->C[i + n * j] + m->K[i + n * j]);
      zp += qq * (2.0 * s * m->M[i + n * j] + m->C[i + n * j]);
    }
  for (size_t b = 0; b < m->n_series; b++) {
    const lhd_model_series *br = &m->series[b];
    double c = br->c + br->c_speed / LHD_MODES_DEFAULT_SPEED_M_S, k = br->k;
    double complex d = 0.0;
    for (size_t j = 0; j < n; j++) d += m->series_map[b * n + j] * q[j];
    z += d * d * k * c * s / (k + c * s);
    zp += d * d * k * k * c / ((k + c * s) * (k + c * s));
  }
  if (dz) *dz = zp;
  return z;
}

/* d zeta / d theta of the damped mode `mode` of the reference model from the two perturbed
 * models: the eigenvalue's sensitivity ds = -q^T dZ(s) q / q^T Z'(s) q, q the mode's shape
 * (Z(s) q = 0, Z symmetric: q is its own left vector), found by inverse iteration from the
 * undamped shape. Errors: LHD_ENOMEM, LHD_ELAPACK, LHD_EINVAL (an overdamped mode). */
static int damping_derivative(const lhd_model *m, const lhd_modes *modes, size_t mode,
                              const lhd_model *lo, const lhd_model *hi, double span,
                              double *dzeta) {
  size_t n = m->n;
  double zeta = modes->damping_ratio[mode], wd = 2.0 * LHD_PI * modes->damped_freq_hz[mode];
  if (modes->overdamped[mode] || !(wd > 0.0) || !(zeta < 1.0) || lo->n != n || hi->n != n)
    return LHD_EINVAL;
  double wn = wd / sqrt(1.0 - zeta * zeta);
  double complex s = -zeta * wn + I * wd;
  double complex *Z = malloc((n * n + n) * sizeof *Z), *q = Z + n * n;
  lapack_int *piv = malloc(n * sizeof *piv);
  int status = Z && piv ? LHD_OK : LHD_ENOMEM;
  for (size_t j = 0; !status && j < n; j++)
    for (size_t i = 0; i < n; i++)
      Z[i + n * j] = s * s * m->M[i + n * j] + s * m->C[i + n * j] + m->K[i + n * j];
  for (size_t b = 0; !status && b < m->n_series; b++) {
    const lhd_model_series *br = &m->series[b];
    double c = br->c + br->c_speed / LHD_MODES_DEFAULT_SPEED_M_S;
    double complex y = br->k * c * s / (br->k + c * s);
    const double *d = m->series_map + b * n;
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++) Z[i + n * j] += d[i] * y * d[j];
  }
  for (size_t i = 0; !status && i < n; i++) {
    double sum = 0.0; /* M phi: the undamped shape's force */
    for (size_t j = 0; j < n; j++) sum += m->M[i + n * j] * modes->shape[mode * n + j];
    q[i] = sum;
  }
  if (!status && LAPACKE_zgetrf(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n,
                                (lapack_complex_double *)Z, (lapack_int)n, piv) < 0)
    status = LHD_ELAPACK;
  for (int it = 0; it < 2 && !status; it++) { /* two steps of inverse iteration */
    if (LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', (lapack_int)n, 1, (lapack_complex_double *)Z,
                       (lapack_int)n, piv, (lapack_complex_double *)q, (lapack_int)n))
      status = LHD_ELAPACK;
    double norm = 0.0;
    for (size_t i = 0; i < n; i++) norm = fmax(norm, cabs(q[i]));
    if (!(norm > 0.0) || !isfinite(norm)) status = LHD_ELAPACK;
    for (size_t i = 0; !status && i < n; i++) q[i] /= norm;
  }
  if (!status) {
    double complex zp;
    dynamic_form(m, s, q, &zp);
    double complex dz = (dynamic_form(hi, s, q, NULL) - dynamic_form(lo, s, q, NULL)) / span;
    double complex ds = -dz / zp;
    double as = cabs(s);
    /* zeta = -Re s / |s| */
    *dzeta = -(creal(ds) * as * as - creal(s) * creal(conj(s) * ds)) / (as * as * as);
    if (!isfinite(*dzeta)) status = LHD_ENUMERIC;
  }
  free(Z);
  free(piv);
  return status;
}

/* d g / d x_q of the constraints that read models and modes, not the ensemble, from the
 * perturbed vehicles' models alone (no modes, no response): the static deflection by the
 * central difference of its static solution; the frequency band by the undamped eigenvalue's
 * sensitivity dlambda = phi^T (dK - lambda dM) phi; the damping ratio by the damped
 * eigenvalue's (damping_derivative; an overdamped mode by central differences of its modes).
 * lc: the reference vehicle's load cases, their modes computed. */
static int model_constraint_derivatives(const lhd_design_problem *p, load_cases *lc,
                                        lhd_ensemble_models *km, vehicle_tangent *t) {
  int any = 0;
  for (size_t j = 0; j < p->n_constraints; j++)
    any |= p->constraints[j].kind == LHD_CONSTRAINT_STATIC_DEFLECTION ||
           p->constraints[j].kind == LHD_CONSTRAINT_FREQUENCY_BAND ||
           p->constraints[j].kind == LHD_CONSTRAINT_DAMPING_RATIO;
  active_mode at[LHD_OPT_MAX_CONSTRAINTS];
  memset(at, 0, sizeof at);
  int status = LHD_OK;
  for (size_t j = 0; any && j < p->n_constraints && !status; j++) {
    const lhd_constraint *c = &p->constraints[j];
    double g;
    if (c->kind == LHD_CONSTRAINT_FREQUENCY_BAND)
      status = band_constraint(lc, p->ensemble, c, &g, &at[j], NULL);
    if (c->kind == LHD_CONSTRAINT_DAMPING_RATIO)
      status = damping_constraint(lc, p->ensemble, c, &g, &at[j], NULL);
  }
  for (size_t q = 0; any && q < t->n && !status; q++) {
    load_cases lo, hi;
    int s_lo = load_cases_init(&lo, t->param[q].lo), s_hi = load_cases_init(&hi, t->param[q].hi);
    status = s_lo ? s_lo : s_hi;
    if (!status && km->n_params == t->n && km->n_load_cases == lo.n) {
      load_cases_adopt(&lo, km->perturbed + 2 * q, km->perturbed_assembled + 2 * q, 2 * t->n);
      load_cases_adopt(&hi, km->perturbed + 2 * q + 1, km->perturbed_assembled + 2 * q + 1,
                       2 * t->n);
    }
    double span = t->param[q].span;
    for (size_t j = 0; j < p->n_constraints && !status; j++) {
      const lhd_constraint *c = &p->constraints[j];
      if (c->kind == LHD_CONSTRAINT_TRAVEL || c->kind == LHD_CONSTRAINT_TYRE_LIFT_OFF ||
          c->kind == LHD_CONSTRAINT_END_STOP_IMPACTS || c->kind == LHD_CONSTRAINT_VDV8 ||
          !lhd_constraint_estimated(c))
        continue;
      const lhd_model *m = NULL, *m_lo = NULL, *m_hi = NULL;
      const lhd_modes *modes = NULL;
      if (c->kind != LHD_CONSTRAINT_STATIC_DEFLECTION) {
        size_t l = at[j].load_case;
        status = load_case_get(lc, l, &m, &modes, c->kind == LHD_CONSTRAINT_DAMPING_RATIO, NULL);
        if (!status) status = load_case_get(&lo, l, &m_lo, NULL, 0, NULL);
        if (!status) status = load_case_get(&hi, l, &m_hi, NULL, 0, NULL);
        if (status) break;
      }
      if (c->kind == LHD_CONSTRAINT_FREQUENCY_BAND) {
        const double *phi = modes->shape + at[j].mode * modes->n;
        double f = modes->freq_hz[at[j].mode], w = 2.0 * LHD_PI * f, k_lo, k_hi, m_l, m_h;
        locked_forms(m_lo, phi, &k_lo, &m_l);
        locked_forms(m_hi, phi, &k_hi, &m_h);
        double dlambda = (k_hi - k_lo - w * w * (m_h - m_l)) / span;
        t->dg[j][q] = at[j].sign * dlambda / (2.0 * w * 2.0 * LHD_PI);
        continue;
      }
      double dzeta;
      if (c->kind == LHD_CONSTRAINT_DAMPING_RATIO &&
          !damping_derivative(m, modes, at[j].mode, m_lo, m_hi, span, &dzeta)) {
        t->dg[j][q] = at[j].sign * dzeta;
        continue;
      }
      double g_lo, g_hi; /* the static deflection, an overdamped mode */
      status = model_constraint(&lo, p->ensemble, c, &g_lo, NULL);
      if (!status) status = model_constraint(&hi, p->ensemble, c, &g_hi, NULL);
      if (!status) t->dg[j][q] = (g_hi - g_lo) / span;
    }
    load_cases_free(&lo);
    load_cases_free(&hi);
  }
  return status;
}

/* Objectives and constraints of one vehicle (the design applied, one operator seated) on the
 * ensemble `ens` (study-level parameters applied). The ensemble result goes to *r_out on
 * success when r_out is not NULL. With t (covariance path only), also their derivatives; a
 * derivative that cannot be had clears t->valid, the values stand. */
/* The objectives and constraints of one vehicle from its ensemble result rp (evaluate_vehicle's
 * part after the ensemble; lc its load cases, lc_status how their initialization went). */
static int vehicle_values(const lhd_design_problem *p, const lhd_vehicle *vp,
                          const lhd_ensemble *ens, const lhd_ensemble_result *rp,
                          load_cases *lc, int lc_status, lhd_design_eval *out,
                          vehicle_tangent *t, lhd_diag *diag) {
  lhd_vehicle v = *vp;            /* shallow: read only */
  lhd_ensemble_result r = *rp;    /* shallow: read only */
  int status = LHD_OK;
  for (size_t s = 0; s < r.n_scenarios && !status; s++)
    if ((status = r.status[s]))
      lhd_diag_set(diag, "scenario %s: %s", p->ensemble->scenarios[s].name,
                   lhd_diag_text(&r.reason[s], status));
  if (!status) {
    memcpy(out->a8_axis_m_s2, r.exposure.a8_axis_m_s2, sizeof out->a8_axis_m_s2);
    out->a8_axis = r.exposure.a8_axis;
  }
  for (int k = 0; k < 2 && !status; k++) {
    status = lhd_metric_value(&v, &r, &p->objectives[k], &out->f[k]);
    if (status)
      lhd_diag_set(diag, "objective %s: %s", p->objectives[k].column, lhd_strerror(status));
    for (size_t q = 0; t && t->valid && !status && q < t->n; q++)
      t->df[k][q] = metric_derivative(&v, &r, ens, &p->objectives[k], q);
  }
  for (size_t a = 0; a < 3 && !status; a++)
    for (size_t q = 0; t && t->valid && q < t->n; q++)
      t->da8[a][q] = a8_axis_derivative(&r, ens, a, q);
  if (!status && lc_status) status = lc_status;
  for (size_t j = 0; j < p->n_constraints && !status; j++) {
    const lhd_constraint *c = &p->constraints[j];
    int found = 1;
    switch (c->kind) {
    case LHD_CONSTRAINT_TRAVEL: {
      size_t at = 0, ns = r.n_scenarios, no = r.n_outputs;
      out->g[j] = worst_travel(&v, &r, c->target, c->direction, c->sigma, c, &found, &at);
      if (!found) status = LHD_EINVAL;
      for (size_t q = 0; t && t->valid && !status && q < t->n; q++)
        t->dg[j][q] = c->sigma * r.d_output_rms[q * ns * no + at];
      for (size_t i = 0; i < v.n_connections && !status; i++)
        if (!strcmp(v.connections[i].param, c->target)) {
          out->g_scale[j] = travel_limit(&v, i, c);
          break;
        }
      break;
    }
    case LHD_CONSTRAINT_TYRE_LIFT_OFF: {
      size_t at = 0, ns = r.n_scenarios, no = r.n_outputs;
      out->g[j] = worst_tyre(&r, c->sigma, 0, &at);
      for (size_t q = 0; t && t->valid && q < t->n && isfinite(out->g[j]); q++)
        t->dg[j][q] = c->sigma * r.d_output_rms[q * ns * no + at] -
                      r.d_output_static[q * ns * no + at];
      double smallest = INFINITY;
      for (size_t o = 0; o < r.n_outputs; o++)
        if (r.outputs[o].kind == LHD_OUTPUT_TYRE_LOAD)
          for (size_t s = 0; s < r.n_scenarios; s++)
            smallest = fmin(smallest, r.output_static[s * r.n_outputs + o]);
      out->g_scale[j] = smallest;
      if (!isfinite(out->g[j])) status = LHD_EINVAL;
      break;
    }
    case LHD_CONSTRAINT_STATIC_DEFLECTION:
      status = model_constraint(lc, p->ensemble, c, &out->g[j], diag);
      out->g_scale[j] = c->limit;
      break;
    case LHD_CONSTRAINT_FREQUENCY_BAND:
      status = model_constraint(lc, p->ensemble, c, &out->g[j], diag);
      out->g_scale[j] = c->upper_hz - c->lower_hz;
      break;
    case LHD_CONSTRAINT_END_STOP_IMPACTS: {
      int with_t = t && t->valid;
      status = impact_constraint(&v, &r, ens, c, &out->g[j], with_t ? t->n : 0, t ? t->dg[j] : NULL,
                                 diag);
      /* of order one at one impact a day when none are allowed */
      out->g_scale[j] = fmax(c->impacts_per_day, 1.0);
      break;
    }
    case LHD_CONSTRAINT_VDV8: {
      const lhd_metric vdv = {.kind = LHD_METRIC_VDV8};
      out->g[j] = r.exposure.vdv_m_s175 - c->limit;
      if (!isfinite(out->g[j])) status = LHD_EINVAL;
      for (size_t q = 0; t && t->valid && !status && q < t->n; q++)
        t->dg[j][q] = metric_derivative(&v, &r, ens, &vdv, q);
      out->g_scale[j] = c->limit;
      break;
    }
    case LHD_CONSTRAINT_MTVV:
    case LHD_CONSTRAINT_DZD:
    case LHD_CONSTRAINT_SD: /* no estimate: the time domain alone judges them */
      out->g[j] = 0.0;
      out->g_scale[j] = c->limit;
      break;
    case LHD_CONSTRAINT_DAMPING_RATIO:
      status = model_constraint(lc, p->ensemble, c, &out->g[j], diag);
      /* the band's width, or the one bound given */
      out->g_scale[j] = isfinite(c->lower) && isfinite(c->upper) ? c->upper - c->lower
                        : isfinite(c->upper)                      ? c->upper
                                                                  : c->lower;
      break;
    }
    if (!status && !(out->g_scale[j] > 0)) status = LHD_EINVAL;
    if (status) {
      lhd_diag detail = {0};
      if (diag) detail = *diag;
      lhd_diag_set(diag, "constraint %s: %s", c->column, lhd_diag_text(&detail, status));
    }
  }
  return status;
}

static int evaluate_vehicle(const lhd_design_problem *p, const lhd_vehicle *vp,
                            const lhd_ensemble *ens, lhd_design_eval *out,
                            lhd_ensemble_result *r_out, vehicle_tangent *t, lhd_diag *diag) {
  lhd_vehicle v = *vp; /* shallow: read only */
  lhd_ensemble_result r;
  lhd_ensemble_models km; /* the ensemble's models, which the constraints read too */
  const void *who[2] = {p, &v};
  int status = lhd_ensemble_evaluate_models(&v, ens, t ? LHD_RESPONSE_COVARIANCE : p->method,
                                            p->threads, t ? t->param : NULL, t ? t->n : 0,
                                            output_needed, (void *)who,
                                            LHD_MODES_DEFAULT_SPEED_M_S, &r, &km);
  if (status) {
    lhd_ensemble_models_free(&km);
    return status;
  }
  if (t) t->valid = r.tangent_valid;
  load_cases lc;
  int lc_status = load_cases_init(&lc, &v);
  if (!lc_status && km.n_load_cases == lc.n) {
    load_cases_adopt(&lc, km.models, km.assembled, 1);
    lc.bases = km.bases;
  }
  status = vehicle_values(p, &v, ens, &r, &lc, lc_status, out, t, diag);
  if (!status && t && t->valid && model_constraint_derivatives(p, &lc, &km, t)) t->valid = 0;
  lhd_ensemble_models_free(&km);
  load_cases_free(&lc);
  if (r_out && !status) *r_out = r;
  else lhd_ensemble_result_free(&r);
  return status;
}

/* How objective k is a maximum of smooth parts: over n_ops operators (1 without a population)
 * and, for the EU A(8), over the three axes within each (`axes`). Returns the number of parts,
 * 0 when the objective is not such a maximum (a weighted mean over operators, one part). */
static size_t component_layout(const lhd_design_problem *p, int k, size_t *n_ops, int *axes) {
  const lhd_operator_population *pop = &p->ensemble->operators;
  *n_ops = pop->n ? pop->n : 1;
  *axes = p->objectives[k].kind == LHD_METRIC_A8;
  if (pop->n && pop->objective != LHD_OPERATORS_WORST) return 0;
  size_t count = *n_ops * (*axes ? 3 : 1);
  return count > 1 ? count : 0;
}

size_t lhd_design_components(const lhd_design_problem *p, const lhd_design_eval *e, int k,
                             double *c) {
  if (!p || !p->ensemble || (k != 0 && k != 1)) return 0;
  size_t n_ops;
  int axes;
  size_t count = component_layout(p, k, &n_ops, &axes), per = axes ? 3 : 1;
  int pop = p->ensemble->operators.n > 0;
  for (size_t j = 0; e && c && count && j < n_ops; j++)
    for (size_t a = 0; a < per; a++)
      c[j * per + a] = !axes ? e->operator_f[j][k]
                       : pop ? e->operator_a8_axis_m_s2[j][a]
                             : e->a8_axis_m_s2[a];
  return count;
}

/* Operator j's derivatives of the objectives' components (tj) into their rows of t->dc: the
 * components of f[0], then those of f[1], in lhd_design_components' order. */
static void component_tangent(const lhd_design_problem *p, size_t j, const vehicle_tangent *tj,
                              vehicle_tangent *t) {
  size_t row = 0;
  for (int k = 0; k < 2; k++) {
    size_t n_ops;
    int axes;
    size_t count = component_layout(p, k, &n_ops, &axes), per = axes ? 3 : 1;
    for (size_t a = 0; count && a < per; a++)
      for (size_t q = 0; q < tj->n; q++)
        t->dc[row + j * per + a][q] = axes ? tj->da8[a][q] : tj->df[k][q];
    row += count;
  }
}

/* Fold operator j's evaluation e into the population's (out): each objective the worst over
 * the operators or the weighted mean, each constraint the worst. */
static void combine_operator(const lhd_design_problem *p, size_t j, const lhd_design_eval *e,
                             lhd_design_eval *out) {
  const lhd_operator_population *pop = &p->ensemble->operators;
  double wsum = 0.0;
  for (size_t i = 0; i < pop->n; i++) wsum += pop->operators[i].weight;
  double w = pop->operators[j].weight / wsum;
  int worst = pop->objective == LHD_OPERATORS_WORST;
  int governs = j == 0 || e->f[0] > out->operator_f[out->governing_operator][0];
  memcpy(out->operator_f[j], e->f, sizeof e->f);
  memcpy(out->operator_a8_axis_m_s2[j], e->a8_axis_m_s2, sizeof e->a8_axis_m_s2);
  out->n_operators = j + 1;
  if (governs) out->governing_operator = j;
  for (int k = 0; k < 2; k++)
    out->f[k] = !worst ? out->f[k] + w * e->f[k] : j == 0 ? e->f[k] : fmax(out->f[k], e->f[k]);
  for (size_t c = 0; c < p->n_constraints; c++) {
    out->g[c] = j == 0 ? e->g[c] : fmax(out->g[c], e->g[c]);
    out->g_scale[c] = e->g_scale[c];
  }
  for (int a = 0; a < 3; a++)
    out->a8_axis_m_s2[a] = worst ? (governs ? e->a8_axis_m_s2[a] : out->a8_axis_m_s2[a])
                                 : out->a8_axis_m_s2[a] + w * e->a8_axis_m_s2[a];
  if (worst && governs) out->a8_axis = e->a8_axis;
  if (!worst) {
    out->a8_axis = 0;
    for (size_t a = 1; a < 3; a++)
      if (out->a8_axis_m_s2[a] > out->a8_axis_m_s2[out->a8_axis]) out->a8_axis = a;
  }
}

/* The design's vehicle variables, perturbed: vehicles[2 q], [2 q + 1] the design with
 * variable var[q] at x (1 -/+ GRADIENT_STEP) (an absolute step at 0), span their difference. */
#define GRADIENT_STEP 1e-4

typedef struct {
  size_t n;
  size_t var[LHD_OPT_MAX_VARIABLES];
  double span[LHD_OPT_MAX_VARIABLES];
  lhd_vehicle vehicles[2 * LHD_OPT_MAX_VARIABLES];
} perturbed_designs;

static void perturbed_free(perturbed_designs *pd) {
  for (size_t i = 0; i < 2 * pd->n; i++) lhd_vehicle_free(&pd->vehicles[i]);
  pd->n = 0;
}

/* Remove the rate probes' outputs (connections from n_connections on) from an ensemble result
 * without derivatives: what a caller gets are the vehicle's own outputs. */
static void drop_rate_probes(lhd_ensemble_result *r, size_t n_connections) {
  size_t no = r->n_outputs, kept = 0;
  for (size_t o = 0; o < no; o++) {
    if ((size_t)r->outputs[o].connection >= n_connections) continue;
    r->outputs[kept] = r->outputs[o];
    for (size_t s = 0; s < r->n_scenarios; s++) {
      r->output_rms[s * no + kept] = r->output_rms[s * no + o];
      r->output_static[s * no + kept] = r->output_static[s * no + o];
    }
    kept++;
  }
  /* rows of `no` entries to rows of `kept` */
  for (size_t s = 1; s < r->n_scenarios && kept < no; s++)
    for (size_t o = 0; o < kept; o++) {
      r->output_rms[s * kept + o] = r->output_rms[s * no + o];
      r->output_static[s * kept + o] = r->output_static[s * no + o];
    }
  r->n_outputs = kept;
}

/* The vehicle a design is evaluated on: design x applied and, for an end_stop_impacts
 * constraint, the rate probes added. */
static int evaluated_vehicle(const lhd_design_problem *p, const double *x, lhd_vehicle *out) {
  int status = lhd_design_apply(p, x, out);
  if (!status && needs_rate_probes(p) && (status = add_rate_probes(p, out)))
    lhd_vehicle_free(out);
  return status;
}

static int perturbed_build(const lhd_design_problem *p, const double *x, perturbed_designs *pd) {
  memset(pd, 0, sizeof *pd);
  int status = LHD_OK;
  for (size_t i = 0; i < p->n_vars && !status; i++) {
    if (lhd_design_param_is_ensemble(p->vars[i].param)) continue;
    double xs[LHD_OPT_MAX_VARIABLES], h = x[i] != 0.0 ? GRADIENT_STEP * fabs(x[i]) : GRADIENT_STEP;
    memcpy(xs, x, p->n_vars * sizeof *xs);
    size_t q = pd->n++;
    pd->var[q] = i;
    xs[i] = x[i] - h;
    status = evaluated_vehicle(p, xs, &pd->vehicles[2 * q]);
    pd->span[q] = -xs[i];
    xs[i] = x[i] + h;
    if (!status) status = evaluated_vehicle(p, xs, &pd->vehicles[2 * q + 1]);
    pd->span[q] += xs[i];
  }
  if (status) perturbed_free(pd);
  return status;
}

/* The seated vehicles of operator `kg` for every perturbed design (t's params; free with
 * seated_free). */
static int seated_build(const lhd_design_problem *p, const perturbed_designs *pd, double kg,
                        lhd_vehicle *seated, vehicle_tangent *t, lhd_diag *diag) {
  memset(t, 0, sizeof *t);
  int status = LHD_OK;
  for (size_t i = 0; i < 2 * pd->n && !status; i++) {
    status = kg > 0 ? lhd_operator_fit(&pd->vehicles[i], kg, p->air_suspension, &seated[i], diag)
                    : lhd_vehicle_copy(&pd->vehicles[i], &seated[i]);
    if (status) memset(&seated[i], 0, sizeof seated[i]);
  }
  t->n = pd->n;
  for (size_t q = 0; q < pd->n; q++)
    t->param[q] = (lhd_ensemble_param){&seated[2 * q], &seated[2 * q + 1], pd->span[q]};
  return status;
}

static void seated_free(lhd_vehicle *seated, size_t n) {
  for (size_t i = 0; i < 2 * n; i++) lhd_vehicle_free(&seated[i]);
}

/* Fold operator j's derivatives into the population's, as combine_operator folds the values
 * (before it does: `out` still holds the operators before j): the maximum's derivative is the
 * active operator's (the first of equal ones), the weighted mean's the weighted mean. */
static void combine_tangent(const lhd_design_problem *p, size_t j, const lhd_design_eval *e,
                            const lhd_design_eval *out, const vehicle_tangent *t,
                            vehicle_tangent *sum) {
  const lhd_operator_population *pop = &p->ensemble->operators;
  double wsum = 0.0;
  for (size_t i = 0; i < pop->n; i++) wsum += pop->operators[i].weight;
  double w = pop->n ? pop->operators[j].weight / wsum : 1.0;
  int worst = pop->n == 0 || pop->objective == LHD_OPERATORS_WORST;
  sum->n = t->n;
  for (size_t q = 0; q < t->n; q++) {
    for (int k = 0; k < 2; k++)
      sum->df[k][q] = !worst ? (j ? sum->df[k][q] : 0.0) + w * t->df[k][q]
                      : j == 0 || e->f[k] > out->f[k] ? t->df[k][q] : sum->df[k][q];
    for (size_t c = 0; c < p->n_constraints; c++)
      sum->dg[c][q] = j == 0 || e->g[c] > out->g[c] ? t->dg[c][q] : sum->dg[c][q];
  }
}

/* lhd_design_evaluate; with t (vehicle variables perturbed as pd says), also the derivatives
 * with respect to them in t (t->valid cleared when some cannot be had). */
static int design_evaluate(const lhd_design_problem *p, const double *x, lhd_design_eval *out,
                           lhd_ensemble_result *ensemble_out, const perturbed_designs *pd,
                           vehicle_tangent *t, lhd_diag *diag) {
  if (ensemble_out) memset(ensemble_out, 0, sizeof *ensemble_out);
  lhd_diag_clear(diag);
  if (!p || !out) return LHD_EINVAL;
  memset(out, 0, sizeof *out);
  lhd_vehicle v;
  int status = evaluated_vehicle(p, x, &v);
  if (status) {
    lhd_diag_set(diag, "cannot apply the design to the vehicle: %s", lhd_strerror(status));
    return out->status = status;
  }
  lhd_ensemble ens = *p->ensemble;
  lhd_scenario *scaled = NULL;
  status = lhd_design_apply_ensemble(p, x, &scaled);
  if (scaled) ens.scenarios = scaled;
  const lhd_operator_population *pop = &p->ensemble->operators;
  lhd_vehicle *seated_t = NULL;
  vehicle_tangent *tj = NULL;
  if (t) {
    memset(t, 0, sizeof *t);
    t->valid = 1;
    seated_t = calloc(2 * LHD_OPT_MAX_VARIABLES, sizeof *seated_t);
    tj = malloc(sizeof *tj);
    if (!status && (!seated_t || !tj)) status = LHD_ENOMEM;
  }
  /* a perturbed vehicle that cannot be built costs the derivatives (t->valid), not the value */
  if (!status && pop->n == 0) {
    lhd_design_eval e;
    memset(&e, 0, sizeof e);
    int with_t = t && !seated_build(p, pd, 0.0, seated_t, tj, NULL);
    status = evaluate_vehicle(p, &v, &ens, out, ensemble_out, with_t ? tj : NULL, diag);
    if (!status && with_t) {
      combine_tangent(p, 0, out, &e, tj, t);
      component_tangent(p, 0, tj, t);
    }
    if (t) t->valid = with_t && tj->valid;
    if (t) seated_free(seated_t, pd->n);
  }
  lhd_ensemble_result governing;
  memset(&governing, 0, sizeof governing);
  for (size_t j = 0; j < pop->n && !status; j++) {
    lhd_vehicle seated;
    lhd_design_eval e;
    lhd_ensemble_result r;
    memset(&e, 0, sizeof e);
    double kg = pop->operators[j].mass_kg;
    status = lhd_operator_fit(&v, kg, p->air_suspension, &seated, diag);
    int with_t = !status && t && !seated_build(p, pd, kg, seated_t, tj, NULL);
    if (!status)
      status = evaluate_vehicle(p, &seated, &ens, &e, ensemble_out ? &r : NULL,
                                with_t ? tj : NULL, diag);
    lhd_vehicle_free(&seated);
    if (t) seated_free(seated_t, pd->n);
    if (t && !with_t) t->valid = 0;
    if (status) {
      lhd_diag detail = {0};
      if (diag) detail = *diag;
      lhd_diag_set(diag, "operator of %g kg: %s", kg, lhd_diag_text(&detail, status));
      break;
    }
    if (with_t) {
      combine_tangent(p, j, &e, out, tj, t);
      component_tangent(p, j, tj, t);
      t->valid &= tj->valid;
    }
    combine_operator(p, j, &e, out);
    if (ensemble_out) {
      if (out->governing_operator == j) {
        lhd_ensemble_result_free(&governing);
        governing = r;
      } else {
        lhd_ensemble_result_free(&r);
      }
    }
  }
  free(seated_t);
  free(tj);
  free(scaled);
  lhd_vehicle_free(&v);
  if (ensemble_out && pop->n) {
    if (status) lhd_ensemble_result_free(&governing);
    else *ensemble_out = governing;
  }
  if (ensemble_out && !status) drop_rate_probes(ensemble_out, p->vehicle->n_connections);
  return out->status = status;
}

int lhd_design_evaluate(const lhd_design_problem *p, const double *x, lhd_design_eval *out,
                        lhd_ensemble_result *ensemble_out, lhd_diag *diag) {
  return design_evaluate(p, x, out, ensemble_out, NULL, NULL, diag);
}

/* One vehicle (the design applied, one operator seated) on n road roughness levels: the
 * ensemble from one solve per scenario (lhd_ensemble_evaluate_road_levels, Gd(n0) x scale[k]),
 * the load cases' models and modes once for all levels; level k's values into e[k], status[k],
 * diags[k] (may be NULL) and, when r_out is not NULL, its ensemble result (on success). */
static void evaluate_vehicle_levels(const lhd_design_problem *p, const lhd_vehicle *v,
                                    const lhd_ensemble *ens, const double *scale, size_t n,
                                    lhd_design_eval *e, lhd_ensemble_result *r_out,
                                    int *status, lhd_diag *diags) {
  lhd_ensemble_result *r = calloc(n, sizeof *r);
  int st = r ? lhd_ensemble_evaluate_road_levels(v, ens, p->method, p->threads, scale, n, r)
             : LHD_ENOMEM;
  if (st) {
    for (size_t k = 0; k < n; k++) status[k] = st;
    free(r);
    return;
  }
  load_cases lc;
  int lc_status = load_cases_init(&lc, v);
  for (size_t k = 0; k < n; k++) {
    status[k] = vehicle_values(p, v, ens, &r[k], &lc, lc_status, &e[k], NULL,
                               diags ? &diags[k] : NULL);
    if (r_out && !status[k]) r_out[k] = r[k];
    else lhd_ensemble_result_free(&r[k]);
  }
  load_cases_free(&lc);
  free(r);
}

int lhd_design_evaluate_road_levels(const lhd_design_problem *p, const double *x, size_t n,
                                    lhd_design_eval *out, lhd_ensemble_result *ensembles_out,
                                    lhd_diag *diags) {
  if (ensembles_out) memset(ensembles_out, 0, n * sizeof *ensembles_out);
  for (size_t k = 0; diags && k < n; k++) lhd_diag_clear(&diags[k]);
  if (!p || !x || !out || !n) return LHD_EINVAL;
  memset(out, 0, n * sizeof *out);
  size_t nv = p->n_vars, ro = nv;
  for (size_t i = 0; i < nv; i++)
    if (!strcmp(p->vars[i].param, LHD_ROAD_CLASS_OFFSET)) {
      if (ro < nv) return LHD_EINVAL; /* two offsets: no single scale per level */
      ro = i;
    }
  if (ro == nv) return LHD_EINVAL;
  for (size_t k = 1; k < n; k++)
    for (size_t i = 0; i < nv; i++)
      if (i != ro && memcmp(&x[k * nv + i], &x[i], sizeof *x)) return LHD_EINVAL;
  /* the design at offset 0 (Gd(n0) x 4^0, exactly the study's roads), each level's 4^offset
     applied by the ensemble as lhd_design_apply_ensemble applies it to a single design */
  double x0[LHD_OPT_MAX_VARIABLES];
  memcpy(x0, x, nv * sizeof *x0);
  x0[ro] = 0.0;
  double *scale = malloc(n * sizeof *scale);
  int *status = malloc(n * sizeof *status), *st = malloc(n * sizeof *st);
  lhd_design_eval *e = malloc(n * sizeof *e);
  lhd_ensemble_result *r = ensembles_out ? calloc(n, sizeof *r) : NULL;
  lhd_ensemble_result *governing = ensembles_out ? calloc(n, sizeof *governing) : NULL;
  lhd_diag *why = calloc(n, sizeof *why), *level_why = calloc(n, sizeof *level_why);
  if (!scale || !status || !st || !e || !why || !level_why ||
      (ensembles_out && (!r || !governing))) {
    free(scale), free(status), free(st), free(e), free(r), free(governing), free(why);
    free(level_why);
    return LHD_ENOMEM;
  }
  for (size_t k = 0; k < n; k++) scale[k] = pow(4.0, x[k * nv + ro]);
  lhd_vehicle v;
  int s0 = evaluated_vehicle(p, x0, &v);
  lhd_ensemble ens = *p->ensemble;
  lhd_scenario *scaled = NULL;
  if (s0) {
    for (size_t k = 0; k < n; k++)
      lhd_diag_set(&why[k], "cannot apply the design to the vehicle: %s", lhd_strerror(s0));
  } else {
    s0 = lhd_design_apply_ensemble(p, x0, &scaled);
    if (scaled) ens.scenarios = scaled;
  }
  for (size_t k = 0; k < n; k++) status[k] = s0;
  const lhd_operator_population *pop = &p->ensemble->operators;
  if (!s0 && pop->n == 0) evaluate_vehicle_levels(p, &v, &ens, scale, n, out, ensembles_out,
                                                  status, why);
  int any_ok = !s0;
  for (size_t j = 0; j < pop->n && any_ok; j++) {
    lhd_vehicle seated;
    double kg = pop->operators[j].mass_kg;
    lhd_diag fit_why = {0};
    int fit = lhd_operator_fit(&v, kg, p->air_suspension, &seated, &fit_why);
    for (size_t k = 0; k < n; k++) {
      memset(&e[k], 0, sizeof e[k]);
      st[k] = fit;
      level_why[k] = fit_why;
    }
    if (!fit) {
      evaluate_vehicle_levels(p, &seated, &ens, scale, n, e, r, st, level_why);
      lhd_vehicle_free(&seated);
    }
    any_ok = 0;
    for (size_t k = 0; k < n; k++) {
      if (status[k]) continue;
      if (st[k]) {
        status[k] = st[k];
        lhd_diag_set(&why[k], "operator of %g kg: %s", kg, lhd_diag_text(&level_why[k], st[k]));
        continue;
      }
      any_ok = 1;
      combine_operator(p, j, &e[k], &out[k]);
      if (!r) continue;
      if (out[k].governing_operator == j) {
        lhd_ensemble_result_free(&governing[k]);
        governing[k] = r[k];
      } else {
        lhd_ensemble_result_free(&r[k]);
      }
    }
  }
  for (size_t k = 0; k < n; k++) {
    out[k].status = status[k];
    if (ensembles_out && pop->n) {
      if (status[k]) lhd_ensemble_result_free(&governing[k]);
      else ensembles_out[k] = governing[k];
    }
    if (ensembles_out && !status[k])
      drop_rate_probes(&ensembles_out[k], p->vehicle->n_connections);
    if (diags) diags[k] = why[k];
  }
  if (!s0) lhd_vehicle_free(&v);
  free(scaled);
  free(scale), free(status), free(st), free(e), free(r), free(governing), free(why);
  free(level_why);
  return LHD_OK;
}

/* Central difference in the scaled variable i (one-sided at a bound) of f, g and (dc not NULL)
 * the objectives' components. */
static int fd_component(const lhd_design_problem *p, const double *u, size_t i, double step,
                        double *df, double *dg, double *dc) {
  size_t nc = lhd_design_components(p, NULL, 0, NULL) + lhd_design_components(p, NULL, 1, NULL);
  size_t n = p->n_vars;
  double lower, upper, us[LHD_OPT_MAX_VARIABLES], x[LHD_OPT_MAX_VARIABLES];
  double bx[LHD_OPT_MAX_VARIABLES], bu[LHD_OPT_MAX_VARIABLES]; /* the bounds, scaled */
  for (size_t k = 0; k < n; k++) bx[k] = p->vars[k].lower;
  lhd_design_to_scaled(p, bx, bu);
  lower = bu[i];
  for (size_t k = 0; k < n; k++) bx[k] = p->vars[k].upper;
  lhd_design_to_scaled(p, bx, bu);
  upper = bu[i];
  double h = step * fmax(1.0, fabs(u[i]));
  double hi = fmin(h, upper - u[i]), lo = fmin(h, u[i] - lower);
  if (!(hi > 0)) hi = 0.0;
  if (!(lo > 0)) lo = 0.0;
  if (!(hi + lo > 0)) {
    df[i] = df[n + i] = 0.0;
    for (size_t j = 0; j < p->n_constraints; j++) dg[j * n + i] = 0.0;
    for (size_t r = 0; dc && r < nc; r++) dc[r * n + i] = 0.0;
    return LHD_OK;
  }
  lhd_design_eval ep, em;
  memcpy(us, u, n * sizeof *us);
  us[i] = u[i] + hi;
  lhd_design_from_scaled(p, us, x);
  int status = lhd_design_evaluate(p, x, &ep, NULL, NULL);
  us[i] = u[i] - lo;
  lhd_design_from_scaled(p, us, x);
  if (!status) status = lhd_design_evaluate(p, x, &em, NULL, NULL);
  if (status) return status;
  for (size_t k = 0; k < 2; k++) df[k * n + i] = (ep.f[k] - em.f[k]) / (hi + lo);
  for (size_t j = 0; j < p->n_constraints; j++) dg[j * n + i] = (ep.g[j] - em.g[j]) / (hi + lo);
  if (dc) {
    double cp[2 * LHD_DESIGN_COMPONENTS_MAX], cm[2 * LHD_DESIGN_COMPONENTS_MAX];
    size_t n0 = lhd_design_components(p, &ep, 0, cp);
    lhd_design_components(p, &ep, 1, cp + n0);
    lhd_design_components(p, &em, 0, cm);
    lhd_design_components(p, &em, 1, cm + n0);
    for (size_t r = 0; r < nc; r++) dc[r * n + i] = (cp[r] - cm[r]) / (hi + lo);
  }
  return LHD_OK;
}

int lhd_design_gradient(const lhd_design_problem *p, const double *x, double fd_step,
                        lhd_design_eval *out, double *df, double *dg, lhd_diag *diag) {
  return lhd_design_gradient_components(p, x, fd_step, out, df, dg, NULL, diag);
}

int lhd_design_gradient_components(const lhd_design_problem *p, const double *x,
                                   double fd_step, lhd_design_eval *out, double *df, double *dg,
                                   double *dc, lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (out) memset(out, 0, sizeof *out);
  if (!p || !x || !out || !df || (p->n_constraints && !dg) || !(fd_step > 0)) return LHD_EINVAL;
  size_t n = p->n_vars, m = p->n_constraints;
  size_t nc = lhd_design_components(p, NULL, 0, NULL) + lhd_design_components(p, NULL, 1, NULL);
  perturbed_designs *pd = malloc(sizeof *pd);
  vehicle_tangent *t = malloc(sizeof *t);
  int status = pd && t ? LHD_OK : LHD_ENOMEM;
  /* a perturbed design that cannot be applied (a variable at 0 stepped below it): all by
     finite differences, one-sided at the bound */
  int analytic = !status && p->method == LHD_RESPONSE_COVARIANCE && !perturbed_build(p, x, pd);
  if (pd && !analytic) pd->n = 0;
  if (!status)
    status = design_evaluate(p, x, out, NULL, analytic ? pd : NULL, analytic ? t : NULL, diag);
  if (status) {
    if (pd && analytic) perturbed_free(pd);
    free(pd);
    free(t);
    return status;
  }
  int done[LHD_OPT_MAX_VARIABLES] = {0};
  if (analytic && t->valid)
    for (size_t q = 0; q < pd->n; q++) {
      size_t i = pd->var[q];
      /* d/du = d/dx dx/du: x = 10^u on a log scale */
      double dxdu = p->vars[i].scale == LHD_SCALE_LOG ? x[i] * log(10.0) : 1.0;
      for (size_t k = 0; k < 2; k++) df[k * n + i] = t->df[k][q] * dxdu;
      for (size_t j = 0; j < m; j++) dg[j * n + i] = t->dg[j][q] * dxdu;
      for (size_t r = 0; dc && r < nc; r++) dc[r * n + i] = t->dc[r][q] * dxdu;
      done[i] = 1;
    }
  if (analytic) perturbed_free(pd);
  free(pd);
  free(t);
  /* the rest by central differences of the evaluation; a step that cannot be evaluated gives
     a zero component (the point itself could be) */
  double u[LHD_OPT_MAX_VARIABLES];
  lhd_design_to_scaled(p, x, u);
  for (size_t i = 0; i < n; i++)
    if (!done[i] && fd_component(p, u, i, fd_step, df, dg, dc)) {
      for (size_t k = 0; k < 2; k++) df[k * n + i] = 0.0;
      for (size_t j = 0; j < m; j++) dg[j * n + i] = 0.0;
      for (size_t r = 0; dc && r < nc; r++) dc[r * n + i] = 0.0;
    }
  return LHD_OK;
}
