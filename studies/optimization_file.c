#include "lhd_optimization_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "column_csv_impl.h"
#include "design_variable_impl.h"
#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_sampling.h"
#include "lhd_seat_fit.h"
#include "lhd_seat_test.h"
#include "yaml_reader_impl.h"

/* Largest seed a file may give: every integer up to 2^53 is exact in a double. */
#define LHD_SEED_MAX 9007199254740992.0

/* An optional positive number: left unchanged when absent. */
static int opt_positive(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                        double *out) {
  lhd_yaml_cursor v;
  int status = lhd_yaml_child(r, c, key, false, &v);
  if (status || !v.node) return status;
  return lhd_yaml_positive(r, &v, out);
}

static int parse_axis(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, int *dir) {
  lhd_yaml_cursor v;
  char name[8];
  int status = lhd_yaml_child(r, c, key, false, &v);
  if (status || !v.node) return status;
  status = lhd_yaml_string(r, &v, name, sizeof name);
  if (status) return status;
  for (int d = 0; d < 3; d++)
    if (!strcmp(name, lhd_dof_name(d))) {
      *dir = d;
      return LHD_OK;
    }
  return lhd_yaml_error(r, &v, "direction must be x, y or z, found '%s'", name);
}

/* A connection parameter prefix that some connection of the vehicle carries. */
static int parse_group(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                       char *out) {
  lhd_yaml_cursor v;
  int status = lhd_yaml_child(r, c, "connection", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, out, LHD_NAME_MAX);
  if (status) return status;
  for (size_t i = 0; i < veh->n_connections; i++)
    if (!strcmp(veh->connections[i].param, out)) return LHD_OK;
  return lhd_yaml_error(r, &v, "vehicle %s has no connection (or parameter group) '%s'", veh->name,
                        out);
}

int lhd_yaml_design_variable(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                             const lhd_vehicle *veh, const lhd_ensemble *ens,
                             lhd_design_variable *var) {
  static const char *const keys[] = {"param", "lower", "upper", "scale", "source", NULL};
  lhd_yaml_cursor v, lo, scale;
  double baseline;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "param", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, var->param, sizeof var->param);
  int road = !status && !strcmp(var->param, LHD_ROAD_CLASS_OFFSET);
  int study_level = !status && lhd_design_param_is_ensemble(var->param);
  if (!status && lhd_design_param_baseline(veh, ens, var->param, &baseline))
    status = study_level
                 ? lhd_yaml_error(r, &v, "the study has no scenario named in '%s'", var->param)
                 : lhd_yaml_error(r, &v, "vehicle %s has no parameter '%s'", veh->name, var->param);
  if (!status) status = lhd_yaml_child(r, c, "lower", true, &lo);
  if (!status)
    status =
        road ? lhd_yaml_number(r, &lo, &var->lower) : lhd_yaml_nonnegative(r, &lo, &var->lower);
  if (!status) status = lhd_yaml_child(r, c, "upper", true, &v);
  if (!status)
    status = road ? lhd_yaml_number(r, &v, &var->upper) : lhd_yaml_positive(r, &v, &var->upper);
  if (!status && !(var->lower < var->upper))
    status = lhd_yaml_error(r, &v, "upper bound %g is not above the lower bound %g", var->upper,
                            var->lower);
  if (!status && study_level && !road && !(var->lower > 0))
    status = lhd_yaml_error(r, &lo, "a speed or speed scale needs a positive lower bound");
  /* stiffness and damping default to log scaling (they span decades); the road offset is
     already logarithmic in Gd(n0), speeds vary over a factor of a few */
  var->scale = study_level ? LHD_SCALE_LINEAR : LHD_SCALE_LOG;
  if (!status) status = lhd_yaml_child(r, c, "scale", false, &scale);
  if (!status && scale.node) {
    char name[16];
    status = lhd_yaml_string(r, &scale, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "log")) var->scale = LHD_SCALE_LOG;
      else if (!strcmp(name, "linear")) var->scale = LHD_SCALE_LINEAR;
      else status = lhd_yaml_error(r, &scale, "scale must be log or linear, found '%s'", name);
    }
  }
  if (!status && var->scale == LHD_SCALE_LOG && !(var->lower > 0))
    status = lhd_yaml_error(r, &lo, road ? "the road class offset takes scale: linear"
                                     : "a log-scaled variable needs a positive lower bound");
  return status;
}

/* "a8, a8_vector, ..." - the names of the metrics table (only the ensemble-wide ones, those
 * with a fixed column, when ensemble_only), for messages. */
static const char *metric_names(int ensemble_only, char *buf, size_t size) {
  size_t len = 0;
  buf[0] = '\0';
  for (size_t k = 0; k < LHD_METRIC_COUNT; k++) {
    const lhd_metric_info *m = lhd_metric_info_of((enum lhd_metric_kind)k);
    if (ensemble_only && !m->column) continue;
    int w = snprintf(buf + len, size - len, "%s%s", len ? ", " : "", m->name);
    if (w < 0 || (size_t)w >= size - len) break;
    len += (size_t)w;
  }
  return buf;
}

static int parse_metric(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                        lhd_metric *m) {
  static const char *const keys[] = {"metric", "connection", "direction", "sigma", NULL};
  char name[32];
  lhd_yaml_cursor v = *c;
  int status = LHD_OK;
  m->direction = LHD_DOF_Z;
  m->sigma = 3.0;
  if (lhd_yaml_is_mapping(c)) {
    status = lhd_yaml_expect_mapping(r, c, keys);
    if (!status) status = lhd_yaml_child(r, c, "metric", true, &v);
  }
  if (!status) status = lhd_yaml_string(r, &v, name, sizeof name);
  if (status) return status;
  const lhd_metric_info *info = lhd_metric_lookup(name);
  char list[256];
  if (!info) return lhd_yaml_error(r, &v, "unknown objective '%s' (%s)", name,
                               metric_names(0, list, sizeof list));
  m->kind = info->kind;
  if (m->kind == LHD_METRIC_TRAVEL) {
    if (!lhd_yaml_is_mapping(c)) return lhd_yaml_error(r, c, "objective travel needs a connection");
    status = parse_group(r, c, veh, m->connection);
  }
  if (!status && lhd_yaml_is_mapping(c)) status = parse_axis(r, c, "direction", &m->direction);
  if (!status && lhd_yaml_is_mapping(c)) status = opt_positive(r, c, "sigma", &m->sigma);
  return status;
}

static int parse_constraint(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_study *st,
                            lhd_constraint *con) {
  static const char *const keys[] = {"name", "type", "connection", "body", "direction", "sigma",
                                     "limit", "fraction_of_stroke", "load_case", "lower_hz",
                                     "upper_hz", "lower", "upper", "compression", "extension",
                                     "source", NULL};
  enum { N_TYPES = 10 };
  static const char *const types[N_TYPES] = {"travel",         "tyre_lift_off",
                                             "static_deflection", "frequency_band",
                                             "damping_ratio", "end_stop_impacts", "vdv8",
                                             "mtvv",           "dzd", "sd"};
  const lhd_vehicle *veh = &st->vehicle;
  lhd_yaml_cursor v;
  char type[32];
  con->direction = LHD_DOF_Z;
  con->sigma = 3.0;
  con->load_case = -1;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, con->name, sizeof con->name);
  if (!status) status = lhd_yaml_child(r, c, "type", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, type, sizeof type);
  if (status) return status;
  size_t k = 0;
  while (k < N_TYPES && strcmp(types[k], type)) k++;
  if (k == N_TYPES)
    return lhd_yaml_error(r, &v, "unknown constraint type '%s' (travel, tyre_lift_off, "
                             "static_deflection, frequency_band, damping_ratio, "
                             "end_stop_impacts, vdv8, mtvv, dzd, sd)", type);
  con->kind = (enum lhd_constraint_kind)k;
  /* each type takes only its own keys: one that does not apply is an error, not ignored */
  static const char *const type_keys[N_TYPES][9] = {
      {"name", "type", "connection", "direction", "sigma", "limit", "fraction_of_stroke", "source",
       NULL},
      {"name", "type", "sigma", "source", NULL},
      {"name", "type", "connection", "direction", "limit", "load_case", "source", NULL},
      {"name", "type", "body", "direction", "lower_hz", "upper_hz", "source", NULL},
      {"name", "type", "connection", "direction", "lower", "upper", "source", NULL},
      {"name", "type", "connection", "direction", "limit", "compression", "extension", "source",
       NULL},
      {"name", "type", "limit", "source", NULL},
      {"name", "type", "limit", "source", NULL},
      {"name", "type", "limit", "source", NULL},
      {"name", "type", "limit", "source", NULL}};
  status = lhd_yaml_expect_mapping(r, c, type_keys[k]);
  if (!status) status = parse_axis(r, c, "direction", &con->direction);
  if (!status) status = opt_positive(r, c, "sigma", &con->sigma);
  if (status) return status;
  switch (con->kind) {
  case LHD_CONSTRAINT_TRAVEL:
    status = parse_group(r, c, veh, con->target);
    if (!status) status = lhd_yaml_opt_nonnegative(r, c, "limit", &con->limit);
    if (!status)
      status = lhd_yaml_opt_nonnegative(r, c, "fraction_of_stroke", &con->fraction_of_stroke);
    if (!status && !(con->limit > 0) && !(con->fraction_of_stroke > 0))
      status =
          lhd_yaml_error(r, c, "a travel constraint needs 'limit' (m) or 'fraction_of_stroke'");
    if (!status && con->limit > 0 && con->fraction_of_stroke > 0)
      status = lhd_yaml_error(r, c, "give 'limit' or 'fraction_of_stroke', not both");
    for (size_t i = 0; !status && !(con->limit > 0) && i < veh->n_connections; i++)
      if (!strcmp(veh->connections[i].param, con->target) && !(veh->connections[i].stroke_m > 0))
        status =
            lhd_yaml_error(r, c, "connection %s has no stroke in the vehicle file: give 'limit'",
                           veh->connections[i].name);
    break;
  case LHD_CONSTRAINT_TYRE_LIFT_OFF: break;
  case LHD_CONSTRAINT_STATIC_DEFLECTION:
    status = parse_group(r, c, veh, con->target);
    if (!status) status = lhd_yaml_child(r, c, "limit", true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, &con->limit);
    if (!status) status = lhd_yaml_child(r, c, "load_case", false, &v);
    if (!status && v.node) {
      char lc[LHD_NAME_MAX];
      status = lhd_yaml_string(r, &v, lc, sizeof lc);
      if (!status && (con->load_case = lhd_vehicle_load_case_index(veh, lc)) < 0)
        status = lhd_yaml_error(r, &v, "vehicle %s has no load case '%s'", veh->name, lc);
    }
    break;
  case LHD_CONSTRAINT_FREQUENCY_BAND:
    status = lhd_yaml_child(r, c, "body", true, &v);
    if (!status) status = lhd_yaml_string(r, &v, con->target, sizeof con->target);
    if (!status && lhd_vehicle_body_index(veh, con->target) < 0)
      status = lhd_yaml_error(r, &v, "vehicle %s has no body '%s'", veh->name, con->target);
    if (!status) status = lhd_yaml_child(r, c, "lower_hz", true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, &con->lower_hz);
    if (!status) status = lhd_yaml_child(r, c, "upper_hz", true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, &con->upper_hz);
    if (!status && !(con->lower_hz < con->upper_hz))
      status = lhd_yaml_error(r, &v, "upper_hz must be above lower_hz");
    break;
  case LHD_CONSTRAINT_DAMPING_RATIO: {
    lhd_yaml_cursor lo, hi;
    con->lower = -INFINITY;
    con->upper = INFINITY;
    status = parse_group(r, c, veh, con->target);
    if (!status) status = lhd_yaml_child(r, c, "lower", false, &lo);
    if (!status && lo.node) status = lhd_yaml_nonnegative(r, &lo, &con->lower);
    if (!status) status = lhd_yaml_child(r, c, "upper", false, &hi);
    if (!status && hi.node) status = lhd_yaml_positive(r, &hi, &con->upper);
    if (!status && !lo.node && !hi.node)
      status = lhd_yaml_error(r, c, "a damping_ratio constraint needs 'lower', 'upper' or both");
    if (!status && lo.node && hi.node && !(con->lower < con->upper))
      status = lhd_yaml_error(r, &hi, "upper must be above lower");
    break;
  }
  case LHD_CONSTRAINT_END_STOP_IMPACTS:
    status = parse_group(r, c, veh, con->target);
    if (!status) status = lhd_yaml_child(r, c, "limit", true, &v);
    if (!status) status = lhd_yaml_nonnegative(r, &v, &con->impacts_per_day);
    if (!status) status = opt_positive(r, c, "compression", &con->compression_m);
    if (!status) status = opt_positive(r, c, "extension", &con->extension_m);
    break;
  case LHD_CONSTRAINT_VDV8:
  case LHD_CONSTRAINT_MTVV:
  case LHD_CONSTRAINT_DZD:
  case LHD_CONSTRAINT_SD:
    status = lhd_yaml_child(r, c, "limit", true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, &con->limit);
    break;
  }
  return status;
}

/* A list of design variables (the `design` section, or `doe.variables`). */
static int parse_variables(lhd_yaml_reader *r, const lhd_yaml_cursor *list, const lhd_vehicle *veh,
                           lhd_design_problem *p) {
  size_t n = 0;
  int status = lhd_yaml_expect_sequence(r, list, &n);
  if (!status && (n == 0 || n > LHD_OPT_MAX_VARIABLES))
    status = lhd_yaml_error(r, list, "give 1 to %d variables", LHD_OPT_MAX_VARIABLES);
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(r, list, i, &item);
    if (!status) status = lhd_yaml_design_variable(r, &item, veh, p->ensemble, &p->vars[i]);
    for (size_t j = 0; j < i && !status; j++)
      if (!strcmp(p->vars[i].param, p->vars[j].param)) {
        lhd_yaml_cursor param;
        lhd_yaml_child(r, &item, "param", true, &param);
        status = lhd_yaml_error(r, &param, "design variable '%s' given twice (also item %zu)",
                            p->vars[i].param, j);
      }
  }
  p->n_vars = n;
  return status;
}

/* The optional `constraints` section. */
static int parse_constraints(lhd_yaml_reader *r, const lhd_yaml_cursor *root, const lhd_study *st,
                             lhd_design_problem *p) {
  lhd_yaml_cursor v;
  size_t n = 0;
  int status = lhd_yaml_child(r, root, "constraints", false, &v);
  if (!status && v.node) status = lhd_yaml_expect_sequence(r, &v, &n);
  if (!status && n > LHD_OPT_MAX_CONSTRAINTS)
    status = lhd_yaml_error(r, &v, "at most %d constraints", LHD_OPT_MAX_CONSTRAINTS);
  for (size_t j = 0; j < n && !status; j++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(r, &v, j, &item);
    if (!status) status = parse_constraint(r, &item, st, &p->constraints[j]);
  }
  p->n_constraints = n;
  return status;
}

/* mtvv, dzd and sd constraints have no frequency-domain estimate: only a time_domain section
 * (`present`) can judge them; without one, an error at the first one's type. */
static int require_time_domain(lhd_yaml_reader *r, const lhd_yaml_cursor *root,
                               const lhd_design_problem *p, bool present, const char *why) {
  for (size_t j = 0; j < p->n_constraints && !present; j++) {
    if (lhd_constraint_estimated(&p->constraints[j])) continue;
    /* the constraint's type, found again in the file for its line and column */
    lhd_yaml_cursor list, item, type;
    char name[32] = "";
    int status = lhd_yaml_child(r, root, "constraints", true, &list);
    if (!status) status = lhd_yaml_item(r, &list, j, &item);
    if (!status) status = lhd_yaml_child(r, &item, "type", true, &type);
    if (!status) status = lhd_yaml_string(r, &type, name, sizeof name);
    if (status) return status;
    return lhd_yaml_error(r, &type, "a %s constraint has no frequency-domain estimate: %s",
                          name, why);
  }
  return LHD_OK;
}

static int parse_optimizer(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_optimization *o) {
  static const char *const keys[] = {"algorithm", "starts", "seed", "max_evaluations",
                                     "pareto_points", "method", "gradient", "source", NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "algorithm", false, &v);
  if (!status && v.node) {
    char name[16];
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (!status && lhd_opt_algorithm_parse(name, &o->settings.algorithm))
      status = lhd_yaml_error(r, &v, "unknown algorithm '%s' (slsqp, mma, cobyla, isres)", name);
  }
  double starts = (double)o->settings.starts, seed = (double)o->settings.seed;
  double maxeval = (double)o->settings.max_evaluations, points = (double)o->pareto_points;
  const char *ints[4] = {"starts", "seed", "max_evaluations", "pareto_points"};
  double *dst[4] = {&starts, &seed, &maxeval, &points};
  static const double mins[4] = {1, 0, 1, 2};
  for (int i = 0; i < 4 && !status; i++) {
    status = lhd_yaml_child(r, c, ints[i], false, &v);
    if (!status && v.node) {
      status = lhd_yaml_number(r, &v, dst[i]);
      if (!status && (*dst[i] != floor(*dst[i]) || *dst[i] < mins[i] || *dst[i] > 1e9))
        status = lhd_yaml_error(r, &v, "%s must be an integer >= %g", ints[i], mins[i]);
    }
  }
  if (!status) { /* each checked to be a whole number in [min, 1e9] before the cast */
    o->settings.starts = (size_t)starts;
    o->settings.seed = (unsigned long)seed;
    o->settings.max_evaluations = (size_t)maxeval;
    o->pareto_points = (size_t)points;
  }
  if (!status) status = lhd_yaml_child(r, c, "method", false, &v);
  if (!status && v.node) {
    char name[16];
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "covariance")) o->problem.method = LHD_RESPONSE_COVARIANCE;
      else if (!strcmp(name, "frequency")) o->problem.method = LHD_RESPONSE_FREQUENCY;
      else status = lhd_yaml_error(r, &v, "method must be covariance or frequency");
    }
  }
  if (!status) status = lhd_yaml_child(r, c, "gradient", false, &v);
  if (!status && v.node) {
    char name[24];
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (!status && lhd_opt_gradient_parse(name, &o->settings.gradient))
      status = lhd_yaml_error(r, &v, "gradient must be analytic or finite_difference");
  }
  return status;
}

/* The `time_domain` section (docs/optimization.md); the simulation section is read later. */
static int parse_time_domain(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_study *st,
                             lhd_optimization *o) {
  static const char *const keys[] = {"scenarios", "duration", "seeds", "verify", "polish",
                                     "source", NULL};
  static const char *const polish_keys[] = {"max_evaluations", "step", "min_step", "source",
                                            NULL};
  lhd_time_domain *td = &o->time_domain;
  td->present = true;
  td->duration_s = LHD_SHOCK_DURATION_DEFAULT;
  td->verify = LHD_SHOCK_VERIFY_PARETO;
  td->polish_step = 0.125;
  td->polish_min_step = 1.0 / 64.0;
  int judged = 0; /* a constraint the time domain judges: polish by default */
  for (size_t j = 0; j < o->problem.n_constraints; j++)
    judged |= lhd_shock_judges(&o->problem.constraints[j]);
  td->polish_max_evaluations = judged ? 30 : 0;
  lhd_yaml_cursor v, item;
  size_t n = 0;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "scenarios", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_expect_sequence(r, &v, &n);
    if (!status && (n == 0 || n > LHD_SHOCK_SCENARIOS_MAX))
      status = lhd_yaml_error(r, &v, "give 1 to %d scenarios", LHD_SHOCK_SCENARIOS_MAX);
    for (size_t i = 0; i < n && !status; i++) {
      char name[LHD_NAME_MAX];
      status = lhd_yaml_item(r, &v, i, &item);
      if (!status) status = lhd_yaml_string(r, &item, name, sizeof name);
      size_t s = 0;
      while (!status && s < st->ensemble.n_scenarios &&
             strcmp(st->ensemble.scenarios[s].name, name))
        s++;
      if (!status && s == st->ensemble.n_scenarios)
        status = lhd_yaml_error(r, &item, "the study has no scenario '%s'", name);
      for (size_t k = 0; k < i && !status; k++)
        if (td->scenarios[k] == s)
          status = lhd_yaml_error(r, &item, "scenario '%s' given twice", name);
      td->scenarios[i] = s;
    }
    td->n_scenarios = n;
  } else if (!status) {
    if (st->ensemble.n_scenarios > LHD_SHOCK_SCENARIOS_MAX)
      status = lhd_yaml_error(r, c, "the study has more than %d scenarios: name those to simulate "
                              "in time_domain.scenarios", LHD_SHOCK_SCENARIOS_MAX);
    for (size_t s = 0; !status && s < st->ensemble.n_scenarios; s++) td->scenarios[s] = s;
    td->n_scenarios = st->ensemble.n_scenarios;
  }
  if (!status) status = opt_positive(r, c, "duration", &td->duration_s);
  if (!status) status = lhd_yaml_child(r, c, "seeds", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_expect_sequence(r, &v, &n);
    if (!status && (n == 0 || n > LHD_SHOCK_SEEDS_MAX))
      status = lhd_yaml_error(r, &v, "give 1 to %d seeds", LHD_SHOCK_SEEDS_MAX);
    for (size_t i = 0; i < n && !status; i++) {
      double seed = 0;
      status = lhd_yaml_item(r, &v, i, &item);
      if (!status) status = lhd_yaml_number(r, &item, &seed);
      if (!status && (seed != floor(seed) || seed < 0 || seed > LHD_SEED_MAX))
        status = lhd_yaml_error(r, &item, "a seed is an integer from 0 to 2^53");
      td->seeds[i] = (uint64_t)seed;
      for (size_t k = 0; k < i && !status; k++)
        if (td->seeds[k] == td->seeds[i])
          status = lhd_yaml_error(r, &item, "seed %g given twice", seed);
    }
    td->n_seeds = n;
  }
  if (!status) status = lhd_yaml_child(r, c, "verify", false, &v);
  if (!status && v.node) {
    char name[16];
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "pareto")) td->verify = LHD_SHOCK_VERIFY_PARETO;
      else if (!strcmp(name, "best")) td->verify = LHD_SHOCK_VERIFY_BEST;
      else if (!strcmp(name, "none")) td->verify = LHD_SHOCK_VERIFY_NONE;
      else status = lhd_yaml_error(r, &v, "verify must be pareto, best or none, found '%s'", name);
    }
  }
  lhd_yaml_cursor polish;
  if (!status) status = lhd_yaml_child(r, c, "polish", false, &polish);
  if (!status && polish.node) {
    double evals = (double)td->polish_max_evaluations;
    status = lhd_yaml_expect_mapping(r, &polish, polish_keys);
    if (!status)
      status = lhd_yaml_opt_integer(r, &polish, "max_evaluations", 0, 1e6, "0 to 1e6", &evals);
    if (!status) td->polish_max_evaluations = (size_t)evals;
    if (!status) status = opt_positive(r, &polish, "step", &td->polish_step);
    if (!status && td->polish_step > 1)
      status = lhd_yaml_error(r, &polish, "polish.step is a fraction of each variable's range "
                              "(0 to 1)");
    if (!status) status = opt_positive(r, &polish, "min_step", &td->polish_min_step);
    if (!status && !(td->polish_min_step <= td->polish_step))
      status = lhd_yaml_error(r, &polish, "polish.min_step must not exceed polish.step");
  }
  const lhd_metric *f0 = &o->problem.objectives[0];
  if (!status && td->polish_max_evaluations > 0 && f0->kind != LHD_METRIC_A8 &&
      f0->kind != LHD_METRIC_VDV8)
    status = lhd_yaml_error(r, polish.node ? &polish : c,
                            "the time-domain polish minimizes a8 or vdv8: the primary objective "
                            "is %s (set polish: {max_evaluations: 0})",
                            lhd_metric_info_of(f0->kind)->name);
  return status;
}

/* The simulation section for the time domain and the end_stop_impacts constraints: a
 * constraint's free travels default to those of the simulation's end-stop on its connections
 * and axis; with a time_domain section that end-stop must exist (else nothing would count). */
static int resolve_end_stops(lhd_yaml_reader *r, const lhd_yaml_cursor *root, const char *path,
                             const lhd_study *st, lhd_optimization *o, lhd_diag *diag) {
  lhd_time_domain *td = &o->time_domain;
  lhd_design_problem *p = &o->problem;
  int needed = td->present;
  for (size_t j = 0; j < p->n_constraints; j++)
    needed |= p->constraints[j].kind == LHD_CONSTRAINT_END_STOP_IMPACTS;
  if (!needed) return LHD_OK;
  int status = lhd_simulation_file_load(path, &st->vehicle, &td->simulation, diag);
  if (status) return status;
  if (td->present && td->n_seeds == 0) {
    td->seeds[0] = td->simulation.seed;
    td->n_seeds = 1;
  }
  lhd_yaml_cursor list, item;
  if (td->simulation.n_end_stops > LHD_SHOCK_STOPS_MAX) {
    lhd_yaml_child(r, root, "simulation", true, &list);
    return lhd_yaml_error(r, &list, "the time domain counts at most %d end-stops",
                          LHD_SHOCK_STOPS_MAX);
  }
  status = lhd_yaml_child(r, root, "constraints", false, &list);
  for (size_t j = 0; j < p->n_constraints && !status; j++) {
    lhd_constraint *c = &p->constraints[j];
    if (c->kind != LHD_CONSTRAINT_END_STOP_IMPACTS) continue;
    const lhd_simulate_end_stop *stop = NULL;
    for (size_t e = 0; e < td->simulation.n_end_stops && !stop; e++) {
      const lhd_simulate_end_stop *s = &td->simulation.end_stops[e];
      if (s->axis == c->direction &&
          !strcmp(st->vehicle.connections[s->connection].param, c->target))
        stop = s;
    }
    status = lhd_yaml_item(r, &list, j, &item);
    if (!status && !stop && td->present)
      status = lhd_yaml_error(r, &item, "the simulation section has no end-stop on %s along %s: "
                              "the time domain would count no impacts", c->target,
                              lhd_dof_name(c->direction));
    if (!status && stop && !(c->compression_m > 0)) c->compression_m = stop->compression_m;
    if (!status && stop && !(c->extension_m > 0)) c->extension_m = stop->extension_m;
    for (size_t i = 0; !status && i < st->vehicle.n_connections; i++)
      if (!strcmp(st->vehicle.connections[i].param, c->target) &&
          !(c->compression_m > 0 && c->extension_m > 0) &&
          !(st->vehicle.connections[i].stroke_m > 0))
        status = lhd_yaml_error(r, &item, "connection %s has no stroke and no end-stop: give "
                                "compression and extension (m)", st->vehicle.connections[i].name);
  }
  return status;
}

void lhd_optimization_free(lhd_optimization *o) {
  if (!o) return;
  lhd_time_domain_free(&o->time_domain);
  memset(o, 0, sizeof *o);
}

int lhd_optimization_file_load(const char *path, const lhd_study *st, lhd_optimization *out,
                               lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  lhd_yaml_reader r;
  lhd_yaml_cursor root, v;
  lhd_optimization o;
  memset(&o, 0, sizeof o);
  lhd_design_problem_init(&o.problem, &st->vehicle, &st->ensemble);
  lhd_opt_settings_default(&o.settings);
  o.pareto_points = 15;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  size_t n = 0;
  if (!status) status = lhd_yaml_child(&r, &root, "design", true, &v);
  if (!status) status = parse_variables(&r, &v, &st->vehicle, &o.problem);
  if (!status) status = lhd_yaml_child(&r, &root, "objectives", true, &v);
  if (!status) status = lhd_yaml_expect_sequence(&r, &v, &n);
  if (!status && n != 1 && n != 2)
    status = lhd_yaml_error(&r, &v, "give one objective, or two: the primary and the Pareto axis");
  for (size_t k = 0; k < n && !status; k++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(&r, &v, k, &item);
    if (!status) status = parse_metric(&r, &item, &st->vehicle, &o.problem.objectives[k]);
  }
  if (!status && n == 1) { /* no Pareto axis: the second objective repeats the first */
    o.problem.objectives[1] = o.problem.objectives[0];
    o.problem.n_objectives = 1;
  }
  if (!status) status = parse_constraints(&r, &root, st, &o.problem);
  if (!status) status = lhd_yaml_child(&r, &root, "optimizer", false, &v);
  if (!status && v.node) status = parse_optimizer(&r, &v, &o);
  if (!status) status = lhd_yaml_child(&r, &root, "time_domain", false, &v);
  if (!status && v.node) status = parse_time_domain(&r, &v, st, &o);
  if (!status)
    status = require_time_domain(&r, &root, &o.problem, o.time_domain.present,
                                 "give the study a time_domain section, which judges it");
  if (!status) status = resolve_end_stops(&r, &root, path, st, &o, diag);
  lhd_yaml_reader_close(&r);
  if (status) {
    lhd_time_domain_free(&o.time_domain);
    return status;
  }
  lhd_design_problem_name_columns(&o.problem);
  *out = o;
  return LHD_OK;
}

int lhd_doe_file_load(const char *path, const lhd_study *st, lhd_doe *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  static const char *const keys[] = {"method", "points", "levels", "seed", "variables",
                                     "source", NULL};
  lhd_yaml_reader r;
  lhd_yaml_cursor root, doe, v;
  lhd_doe d;
  memset(&d, 0, sizeof d);
  lhd_design_problem_init(&d.problem, &st->vehicle, &st->ensemble);
  d.method = LHD_DOE_LHS;
  d.points = 32;
  d.seed = 1;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_child(&r, &root, "doe", true, &doe);
  if (!status) status = lhd_yaml_expect_mapping(&r, &doe, keys);
  if (!status) status = lhd_yaml_child(&r, &doe, "variables", false, &v);
  if (!status && !v.node) status = lhd_yaml_child(&r, &root, "design", false, &v);
  if (!status && !v.node)
    status = lhd_yaml_error(&r, &doe, "give doe.variables (or a design section)");
  if (!status) status = parse_variables(&r, &v, &st->vehicle, &d.problem);
  if (!status) status = parse_constraints(&r, &root, st, &d.problem);
  if (!status)
    status = require_time_domain(&r, &root, &d.problem, false,
                                 "a design of experiments cannot evaluate it");
  if (!status) status = lhd_yaml_child(&r, &doe, "method", false, &v);
  if (!status && v.node) {
    char name[16];
    status = lhd_yaml_string(&r, &v, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "lhs")) d.method = LHD_DOE_LHS;
      else if (!strcmp(name, "sobol")) d.method = LHD_DOE_SOBOL;
      else if (!strcmp(name, "factorial")) d.method = LHD_DOE_FACTORIAL;
      else status = lhd_yaml_error(&r, &v, "method must be lhs, sobol or factorial");
    }
  }
  double points = (double)d.points, seed = (double)d.seed, levels = 3;
  if (!status) status = lhd_yaml_opt_integer(&r, &doe, "points", 1, 1e7, "1 to 1e7", &points);
  if (!status) status = lhd_yaml_opt_integer(&r, &doe, "seed", 0, LHD_SEED_MAX, "0 to 2^53", &seed);
  if (!status) status = lhd_yaml_opt_integer(&r, &doe, "levels", 1, 1000, "1 to 1000", &levels);
  if (!status && d.method == LHD_DOE_SOBOL && d.problem.n_vars > LHD_SOBOL_MAX_DIM)
    status =
        lhd_yaml_error(&r, &doe, "a Sobol design takes at most %d variables", LHD_SOBOL_MAX_DIM);
  if (!status) { /* each range-checked above before the cast */
    d.points = (size_t)points;
    d.seed = (unsigned long)seed;
    for (size_t i = 0; i < d.problem.n_vars; i++) d.levels[i] = (size_t)levels;
  }
  lhd_yaml_reader_close(&r);
  if (status) return status;
  lhd_design_problem_name_columns(&d.problem);
  *out = d;
  return LHD_OK;
}

/* A count option of a mapping (min to 1e7), left unchanged when absent. */
static int opt_count(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, double min,
                     size_t *out) {
  char range[32];
  snprintf(range, sizeof range, "%g to 1e7", min);
  double x = (double)*out;
  int status = lhd_yaml_opt_integer(r, c, key, min, 1e7, range, &x);
  if (!status) *out = (size_t)x;
  return status;
}

int lhd_sensitivity_file_load(const char *path, const lhd_study *st, lhd_sensitivity_study *out,
                              lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  static const char *const keys[] = {"output", "methods", "oat_points", "morris", "sobol",
                                     "variables", "source", NULL};
  static const char *const morris_keys[] = {"trajectories", "levels", "seed", NULL};
  static const char *const sobol_keys[] = {"samples", "bootstrap", "seed", NULL};
  lhd_yaml_reader r;
  lhd_yaml_cursor root, sec, v, m;
  lhd_sensitivity_study d;
  memset(&d, 0, sizeof d);
  lhd_design_problem_init(&d.problem, &st->vehicle, &st->ensemble);
  snprintf(d.output, sizeof d.output, "a8");
  d.oat_points = 7;
  d.morris_trajectories = 20;
  d.morris_levels = 4;
  d.morris_seed = 1;
  d.sobol_samples = 128;
  d.sobol_bootstrap = 200;
  d.sobol_seed = 1;
  size_t seed = 1;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_child(&r, &root, "sensitivity", true, &sec);
  if (!status) status = lhd_yaml_expect_mapping(&r, &sec, keys);
  if (!status) status = lhd_yaml_child(&r, &sec, "variables", false, &v);
  if (!status && !v.node) status = lhd_yaml_child(&r, &root, "design", false, &v);
  if (!status && !v.node)
    status = lhd_yaml_error(&r, &sec, "give sensitivity.variables (or a design section)");
  if (!status) status = parse_variables(&r, &v, &st->vehicle, &d.problem);
  if (!status) status = parse_constraints(&r, &root, st, &d.problem);
  if (!status)
    status = require_time_domain(&r, &root, &d.problem, false,
                                 "a sensitivity study cannot evaluate it");
  if (!status) status = lhd_yaml_opt_string(&r, &sec, "output", d.output, sizeof d.output);
  if (!status) {
    const lhd_metric_info *info = lhd_metric_lookup(d.output);
    int known = info && info->column;
    for (size_t j = 0; j < d.problem.n_constraints; j++)
      known |= !strcmp(d.problem.constraints[j].name, d.output);
    if (!known) {
      char list[256];
      lhd_yaml_child(&r, &sec, "output", true, &v);
      status = lhd_yaml_error(&r, &v, "output '%s' is neither a metric (%s) nor a constraint name",
                          d.output, metric_names(1, list, sizeof list));
    }
  }
  if (!status) status = lhd_yaml_child(&r, &sec, "methods", false, &v);
  if (!status && v.node) {
    size_t n = 0;
    status = lhd_yaml_expect_sequence(&r, &v, &n);
    for (size_t i = 0; i < n && !status; i++) {
      lhd_yaml_cursor item;
      char name[16];
      status = lhd_yaml_item(&r, &v, i, &item);
      if (!status) status = lhd_yaml_string(&r, &item, name, sizeof name);
      if (status) break;
      if (!strcmp(name, "oat")) d.run_oat = 1;
      else if (!strcmp(name, "morris")) d.run_morris = 1;
      else if (!strcmp(name, "sobol")) d.run_sobol = 1;
      else status = lhd_yaml_error(&r, &item, "unknown method '%s' (oat, morris, sobol)", name);
    }
  } else if (!status) {
    d.run_oat = d.run_morris = d.run_sobol = 1;
  }
  if (!status) status = opt_count(&r, &sec, "oat_points", 2, &d.oat_points);
  if (!status) status = lhd_yaml_child(&r, &sec, "morris", false, &m);
  if (!status && m.node) {
    status = lhd_yaml_expect_mapping(&r, &m, morris_keys);
    if (!status) status = opt_count(&r, &m, "trajectories", 2, &d.morris_trajectories);
    if (!status) status = opt_count(&r, &m, "levels", 2, &d.morris_levels);
    if (!status && d.morris_levels % 2)
      status = lhd_yaml_error(&r, &m, "morris levels must be even");
    seed = d.morris_seed;
    if (!status) status = opt_count(&r, &m, "seed", 0, &seed);
    d.morris_seed = seed;
  }
  if (!status) status = lhd_yaml_child(&r, &sec, "sobol", false, &m);
  if (!status && m.node) {
    status = lhd_yaml_expect_mapping(&r, &m, sobol_keys);
    if (!status) status = opt_count(&r, &m, "samples", 4, &d.sobol_samples);
    if (!status) status = opt_count(&r, &m, "bootstrap", 0, &d.sobol_bootstrap);
    seed = d.sobol_seed;
    if (!status) status = opt_count(&r, &m, "seed", 0, &seed);
    d.sobol_seed = seed;
  }
  if (!status && d.run_sobol && 2 * d.problem.n_vars > LHD_SOBOL_MAX_DIM)
    status =
        lhd_yaml_error(&r, &sec, "Sobol indices take at most %d variables", LHD_SOBOL_MAX_DIM / 2);
  lhd_yaml_reader_close(&r);
  if (status) return status;
  lhd_design_problem_name_columns(&d.problem);
  *out = d;
  return LHD_OK;
}

static int parse_bounds(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                        double out[2]) {
  lhd_yaml_cursor v, item;
  size_t n = 0;
  int status = lhd_yaml_child(r, c, key, true, &v);
  if (!status) status = lhd_yaml_expect_sequence(r, &v, &n);
  if (!status && n != 2) status = lhd_yaml_error(r, &v, "%s: give [lower, upper]", key);
  for (size_t i = 0; i < 2 && !status; i++) {
    status = lhd_yaml_item(r, &v, i, &item);
    if (!status) status = lhd_yaml_positive(r, &item, &out[i]);
  }
  if (!status && !(out[0] < out[1]))
    status = lhd_yaml_error(r, &v, "%s: lower must be below upper", key);
  return status;
}

/* `rel` seen from the directory of the study file `study` (as it is when absolute, or when the
 * study file has no directory part); 0 when it does not fit in out[size]. */
static int beside_study(const char *study, const char *rel, char *out, size_t size) {
  const char *slash = strrchr(study, '/');
  int len = rel[0] == '/' || !slash ? snprintf(out, size, "%s", rel)
                                    : snprintf(out, size, "%.*s/%s", (int)(slash - study), study,
                                               rel);
  return len >= 0 && (size_t)len < size;
}

/* A catalogue seat given by its measured transmissibility curve (`transmissibility`: a CSV
 * `freq_hz,transmissibility` beside the study file; `mass_kg`: the test mass it was measured
 * with): kz, cz, the natural frequency and damping ratio fitted to it (core/lhd_seat_fit.h),
 * the fit's error kept however large. The curve replaces the other ways of giving the rates. */
static int parse_curve(lhd_yaml_reader *r, const lhd_yaml_cursor *item, const lhd_yaml_cursor *tr,
                       lhd_retrofit_seat *seat) {
  static const char *const replaced[] = {"kz", "cz", "natural_frequency_hz", "damping_ratio",
                                          NULL};
  static const lhd_column_csv_column columns[2] = {
      {"freq_hz", LHD_COLUMN_POSITIVE, "freq_hz must be positive", 1},
      {"transmissibility", LHD_COLUMN_POSITIVE, "transmissibility must be positive", 0},
  };
  lhd_yaml_cursor v;
  int status = LHD_OK;
  for (size_t i = 0; replaced[i] && !status; i++) {
    status = lhd_yaml_child(r, item, replaced[i], false, &v);
    if (!status && v.node)
      status = lhd_yaml_error(r, &v, "%s does not go with transmissibility: the vertical spring "
                              "and damper are fitted to the curve", replaced[i]);
  }
  if (!status) status = lhd_yaml_string(r, tr, seat->transmissibility_path,
                                        sizeof seat->transmissibility_path);
  if (!status) status = lhd_yaml_child(r, item, "mass_kg", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &seat->rated_mass_kg);
  char file[4096];
  if (!status && !beside_study(r->file, seat->transmissibility_path, file, sizeof file))
    status = lhd_yaml_error(r, tr, "transmissibility: path too long");
  if (status) return status;
  double *values[2];
  size_t n = 0;
  lhd_diag detail;
  status = lhd_column_csv_load(file, columns, 2, LHD_SEAT_FIT_MIN_POINTS, values, &n, &detail);
  if (status == LHD_EIO)
    return lhd_yaml_error(r, tr, "cannot read the transmissibility curve '%s'", file);
  if (status) { /* the curve's own file:line:col */
    if (r->diag) *r->diag = detail;
    r->failed = true;
    return status;
  }
  lhd_seat_fit_input in = {values[0], values[1], n, seat->rated_mass_kg, 0};
  lhd_seat_fit_result fit;
  status = lhd_seat_fit(&in, &fit, &detail);
  free(values[0]);
  free(values[1]);
  if (status) return lhd_yaml_error(r, tr, "%s: %s", file, lhd_diag_text(&detail, status));
  seat->kz_N_per_m = fit.k_N_per_m;
  seat->cz_N_s_per_m = fit.c_N_s_per_m;
  seat->natural_frequency_hz = fit.natural_frequency_hz;
  seat->damping_ratio = fit.damping_ratio;
  seat->fit_rms_error = fit.rms_error;
  seat->fit_max_error = fit.max_error;
  seat->fit_points = fit.points;
  return LHD_OK;
}

/* A catalogue seat's vertical suspension as the vendor gives it: kz and cz, the natural
 * frequency and damping ratio at a suspended mass (kz = m (2 pi fn)^2, cz = 2 zeta sqrt(kz m)),
 * or a measured transmissibility curve (parse_curve); `type` mechanical (default) or air, which
 * needs the mass its rates refer to. */
static int parse_catalogue_rates(lhd_yaml_reader *r, const lhd_yaml_cursor *item,
                                 lhd_retrofit_seat *seat) {
  lhd_yaml_cursor kz, fn, tr, type;
  int status = lhd_yaml_child(r, item, "type", false, &type);
  if (!status && type.node) {
    char name[16];
    status = lhd_yaml_string(r, &type, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "air")) seat->type = LHD_SEAT_AIR;
      else if (!strcmp(name, "mechanical")) seat->type = LHD_SEAT_MECHANICAL;
      else status = lhd_yaml_error(r, &type, "type must be air or mechanical, found '%s'", name);
    }
  }
  if (!status) status = lhd_yaml_child(r, item, "kz", false, &kz);
  if (!status) status = lhd_yaml_child(r, item, "natural_frequency_hz", false, &fn);
  if (!status) status = lhd_yaml_child(r, item, "transmissibility", false, &tr);
  if (status) return status;
  if (tr.node) return parse_curve(r, item, &tr, seat);
  if (!!kz.node == !!fn.node)
    return lhd_yaml_error(r, item, "give kz and cz, or natural_frequency_hz, damping_ratio and "
                                   "mass_kg, or transmissibility and mass_kg");
  status = lhd_yaml_opt_nonnegative(r, item, "mass_kg", &seat->rated_mass_kg);
  if (!status && kz.node) {
    lhd_yaml_cursor cz;
    status = lhd_yaml_positive(r, &kz, &seat->kz_N_per_m);
    if (!status) status = lhd_yaml_child(r, item, "cz", true, &cz);
    if (!status) status = lhd_yaml_positive(r, &cz, &seat->cz_N_s_per_m);
    lhd_yaml_cursor zeta;
    if (!status) status = lhd_yaml_child(r, item, "damping_ratio", false, &zeta);
    if (!status && zeta.node)
      status = lhd_yaml_error(r, &zeta, "damping_ratio goes with natural_frequency_hz, not kz");
  } else if (!status) {
    lhd_yaml_cursor zeta, mass;
    status = lhd_yaml_positive(r, &fn, &seat->natural_frequency_hz);
    if (!status) status = lhd_yaml_child(r, item, "damping_ratio", true, &zeta);
    if (!status) status = lhd_yaml_positive(r, &zeta, &seat->damping_ratio);
    lhd_yaml_cursor cz;
    if (!status) status = lhd_yaml_child(r, item, "cz", false, &cz);
    if (!status && cz.node)
      status = lhd_yaml_error(r, &cz, "cz goes with kz, not natural_frequency_hz");
    if (!status) status = lhd_yaml_child(r, item, "mass_kg", true, &mass);
    if (!status && !(seat->rated_mass_kg > 0))
      status = lhd_yaml_error(r, &mass, "mass_kg must be positive");
    if (!status) {
      double w = 2.0 * LHD_PI * seat->natural_frequency_hz, m = seat->rated_mass_kg;
      seat->kz_N_per_m = m * w * w;
      seat->cz_N_s_per_m = 2.0 * seat->damping_ratio * m * w;
    }
  }
  if (!status && seat->type == LHD_SEAT_AIR && !(seat->rated_mass_kg > 0))
    status = lhd_yaml_error(r, item, "an air seat needs mass_kg: its rate follows the mass");
  return status;
}

/* `lockable: true|false`: the seat's fore-aft and lateral isolators can be locked. Only a seat
 * that has one (kx or ky) has something to lock. */
static int parse_lockable(lhd_yaml_reader *r, const lhd_yaml_cursor *item,
                          lhd_retrofit_seat *seat) {
  lhd_yaml_cursor v;
  bool on = false;
  int status = lhd_yaml_child(r, item, "lockable", false, &v);
  if (status || !v.node) return status;
  status = lhd_yaml_bool(r, &v, &on);
  if (!status && !(seat->kx_N_per_m > 0) && !(seat->ky_N_per_m > 0))
    status = lhd_yaml_error(r, &v, "lockable needs kx or ky: only a fore-aft or lateral isolator "
                            "can be locked");
  seat->lockable = on;
  return status;
}

/* The laboratory test of the catalogue (lhdopt seattest): `test_masses_kg` (default the light
 * and heavy operator of ISO 7096, 55 and 98 kg) and `input_classes` (ISO 7096 EM1-EM9, default
 * all). */
static int parse_laboratory(lhd_yaml_reader *r, const lhd_yaml_cursor *sec,
                            lhd_retrofit_study *d) {
  lhd_yaml_cursor v, item;
  size_t n = 0;
  d->test_masses_kg[0] = 55.0;
  d->test_masses_kg[1] = 98.0;
  d->n_test_masses = 2;
  d->input_classes = (1u << LHD_EM_CLASS_COUNT) - 1;
  int status = lhd_yaml_child(r, sec, "test_masses_kg", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_expect_sequence(r, &v, &n);
    if (!status && (n < 1 || n > LHD_RETROFIT_MAX_TEST_MASSES))
      status = lhd_yaml_error(r, &v, "give 1 to %d test masses", LHD_RETROFIT_MAX_TEST_MASSES);
    for (size_t i = 0; i < n && !status; i++) {
      status = lhd_yaml_item(r, &v, i, &item);
      if (!status) status = lhd_yaml_positive(r, &item, &d->test_masses_kg[i]);
    }
    d->n_test_masses = n;
  }
  if (!status) status = lhd_yaml_child(r, sec, "input_classes", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_expect_sequence(r, &v, &n);
    d->input_classes = 0;
    for (size_t i = 0; i < n && !status; i++) {
      char name[16];
      status = lhd_yaml_item(r, &v, i, &item);
      if (!status) status = lhd_yaml_string(r, &item, name, sizeof name);
      const lhd_em_class *em = status ? NULL : lhd_em_class_find(name);
      if (!status && !em)
        status = lhd_yaml_error(r, &item, "unknown input class '%s' (EM1 to EM9)", name);
      for (size_t k = 0; em && k < LHD_EM_CLASS_COUNT; k++)
        if (lhd_em_class_at(k) == em) d->input_classes |= 1u << k;
    }
    if (!status && !d->input_classes)
      status = lhd_yaml_error(r, &v, "give at least one input class");
  }
  return status;
}

int lhd_retrofit_file_load(const char *path, const lhd_study *st, lhd_retrofit_study *out,
                           lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  static const char *const keys[] = {"seat", "catalogue", "continuous", "sigma",
                                     "fraction_of_stroke", "test_masses_kg", "input_classes",
                                     "source", NULL};
  static const char *const seat_keys[] = {"name", "type", "kz", "cz", "natural_frequency_hz",
                                          "damping_ratio", "mass_kg", "transmissibility",
                                          "kx", "cx", "ky", "cy", "stroke", "lockable",
                                          "source", NULL};
  static const char *const cont_keys[] = {"kz", "cz", "kx", "cx", NULL};
  lhd_yaml_reader r;
  lhd_yaml_cursor root, sec, v;
  lhd_retrofit_study d;
  memset(&d, 0, sizeof d);
  snprintf(d.seat, sizeof d.seat, "seat");
  d.sigma = 3.0;
  d.fraction_of_stroke = 0.5;
  lhd_opt_settings_default(&d.settings);
  d.settings.starts = 3;
  d.method = LHD_RESPONSE_COVARIANCE;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_child(&r, &root, "optimizer", false, &v);
  if (!status && v.node) { /* the same settings the study's optimize run uses */
    lhd_optimization *o = calloc(1, sizeof *o);
    if (!o) status = LHD_ENOMEM;
    if (o) {
      o->settings = d.settings;
      o->problem.method = d.method;
      status = parse_optimizer(&r, &v, o);
      d.settings = o->settings;
      d.method = o->problem.method;
      free(o);
    }
  }
  if (!status) status = lhd_yaml_child(&r, &root, "retrofit", true, &sec);
  if (!status) status = lhd_yaml_expect_mapping(&r, &sec, keys);
  if (!status) status = lhd_yaml_opt_string(&r, &sec, "seat", d.seat, sizeof d.seat);
  if (!status) {
    double k;
    char name[2 * LHD_NAME_MAX];
    snprintf(name, sizeof name, "%s.kz", d.seat);
    if (lhd_vehicle_param_get(&st->vehicle, name, &k)) {
      lhd_yaml_child(&r, &sec, "seat", false, &v);
      status = lhd_yaml_error(&r, v.node ? &v : &sec, "vehicle %s has no seat suspension '%s'",
                          st->vehicle.name, d.seat);
    }
  }
  if (!status) status = opt_positive(&r, &sec, "sigma", &d.sigma);
  if (!status) status = opt_positive(&r, &sec, "fraction_of_stroke", &d.fraction_of_stroke);
  if (!status) status = parse_laboratory(&r, &sec, &d);
  if (!status) status = lhd_yaml_child(&r, &sec, "catalogue", false, &v);
  if (!status && v.node) {
    size_t n = 0;
    status = lhd_yaml_expect_sequence(&r, &v, &n);
    if (!status && n > LHD_RETROFIT_MAX_SEATS)
      status = lhd_yaml_error(&r, &v, "at most %d catalogue seats", LHD_RETROFIT_MAX_SEATS);
    for (size_t i = 0; i < n && !status; i++) {
      lhd_yaml_cursor item, x;
      lhd_retrofit_seat *seat = &d.catalogue[i];
      status = lhd_yaml_item(&r, &v, i, &item);
      if (!status) status = lhd_yaml_expect_mapping(&r, &item, seat_keys);
      if (!status) status = lhd_yaml_child(&r, &item, "name", true, &x);
      if (!status) status = lhd_yaml_string(&r, &x, seat->name, sizeof seat->name);
      if (!status) status = parse_catalogue_rates(&r, &item, seat);
      if (!status) status = lhd_yaml_opt_nonnegative(&r, &item, "kx", &seat->kx_N_per_m);
      if (!status) status = lhd_yaml_opt_nonnegative(&r, &item, "cx", &seat->cx_N_s_per_m);
      if (!status) status = lhd_yaml_opt_nonnegative(&r, &item, "ky", &seat->ky_N_per_m);
      if (!status) status = lhd_yaml_opt_nonnegative(&r, &item, "cy", &seat->cy_N_s_per_m);
      if (!status) status = lhd_yaml_opt_nonnegative(&r, &item, "stroke", &seat->stroke_m);
      if (!status) status = parse_lockable(&r, &item, seat);
    }
    d.n_catalogue = n;
  }
  if (!status) status = lhd_yaml_child(&r, &sec, "continuous", false, &v);
  if (!status && v.node) {
    d.continuous = 1;
    status = lhd_yaml_expect_mapping(&r, &v, cont_keys);
    if (!status) status = parse_bounds(&r, &v, "kz", d.kz_bounds);
    if (!status) status = parse_bounds(&r, &v, "cz", d.cz_bounds);
    lhd_yaml_cursor kx;
    if (!status) status = lhd_yaml_child(&r, &v, "kx", false, &kx);
    if (!status && kx.node) {
      d.fore_aft = 1;
      status = parse_bounds(&r, &v, "kx", d.kx_bounds);
      if (!status) status = parse_bounds(&r, &v, "cx", d.cx_bounds);
    }
  }
  if (!status && !d.continuous && !d.n_catalogue)
    status = lhd_yaml_error(&r, &sec, "give a catalogue of seats, continuous bounds, or both");
  lhd_yaml_reader_close(&r);
  if (status) return status;
  *out = d;
  return LHD_OK;
}
