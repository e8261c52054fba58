/* The retrofit runner (lhd_retrofit_run.h). */
#include "lhd_retrofit_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_design_problem.h"
#include "lhd_constants.h"
#include "lhd_operator.h"
#include "lhd_seat_transmission.h"
#include "lhd_optimizer.h"

/* The seat suspension's rates a fitted option sets, in this order. */
static const char *const seat_fields[6] = {"kz", "cz", "kx", "cx", "ky", "cy"};

static double *option_rate(lhd_retrofit_option *o, int f) {
  double *rates[6] = {&o->kz_N_per_m, &o->cz_N_s_per_m, &o->kx_N_per_m,
                      &o->cx_N_s_per_m, &o->ky_N_per_m, &o->cy_N_s_per_m};
  return rates[f];
}

/* The machine with the seat of option o fitted. */
static int fit_seat(const lhd_vehicle *base, const char *group, const lhd_retrofit_option *o,
                    lhd_vehicle *out) {
  char name[2 * LHD_NAME_MAX];
  int status = lhd_vehicle_copy(base, out);
  lhd_retrofit_option rates = *o;
  for (int f = 0; f < 6 && !status; f++) {
    double value = *option_rate(&rates, f);
    if (!(value > 0)) continue; /* keep the vehicle's */
    snprintf(name, sizeof name, "%s.%s", group, seat_fields[f]);
    status = lhd_vehicle_param_set(out, name, value);
  }
  if (!status && o->stroke_m > 0) {
    snprintf(name, sizeof name, "%s.stroke", group);
    status = lhd_vehicle_param_set(out, name, o->stroke_m);
  }
  if (status) lhd_vehicle_free(out);
  return status;
}

/* Design problem on a fitted machine: variables kz, cz (and kx, cx with fore-aft bounds);
 * objectives a8, vdv8; the travel limit; an air seat re-levels to each operator. */
static void make_problem(const lhd_vehicle *veh, const lhd_ensemble *ens,
                         const lhd_retrofit_study *rs, int threads, int air,
                         lhd_design_problem *p) {
  lhd_design_problem_init(p, veh, ens);
  p->method = rs->method;
  p->threads = threads;
  if (air) snprintf(p->air_suspension, sizeof p->air_suspension, "%s", rs->seat);
  static const char *const fields[4] = {"kz", "cz", "kx", "cx"};
  const double *bounds[4] = {rs->kz_bounds, rs->cz_bounds, rs->kx_bounds, rs->cx_bounds};
  p->n_vars = rs->fore_aft ? 4 : 2;
  for (size_t i = 0; i < p->n_vars; i++) {
    snprintf(p->vars[i].param, sizeof p->vars[i].param, "%s.%s", rs->seat, fields[i]);
    p->vars[i].scale = LHD_SCALE_LOG;
    p->vars[i].lower = rs->continuous ? bounds[i][0] : 1.0;
    p->vars[i].upper = rs->continuous ? bounds[i][1] : 1e9;
  }
  p->objectives[0].kind = LHD_METRIC_A8;
  p->objectives[1].kind = LHD_METRIC_VDV8;
  p->n_constraints = 1;
  lhd_constraint *c = &p->constraints[0];
  snprintf(c->name, sizeof c->name, "seat_travel");
  c->kind = LHD_CONSTRAINT_TRAVEL;
  snprintf(c->target, sizeof c->target, "%s", rs->seat);
  c->direction = LHD_DOF_Z;
  c->sigma = rs->sigma;
  c->fraction_of_stroke = rs->fraction_of_stroke;
  lhd_design_problem_name_columns(p);
}

/* The fitted machine veh judged over `ens` (with its population): the objectives as the
 * population combines them, the travel of the worst operator, the EU verdict of the operator
 * with the highest A(8). */
static int judge(const lhd_vehicle *veh, const lhd_ensemble *ens, const lhd_retrofit_study *rs,
                 int threads, int air, double travel_limit_m, lhd_retrofit_outcome *out,
                 size_t *governing, lhd_diag *why) {
  lhd_design_problem p;
  make_problem(veh, ens, rs, threads, air, &p);
  lhd_design_eval e;
  lhd_ensemble_result r;
  int status = lhd_design_evaluate(&p, NULL, &e, &r, why);
  if (status) return status;
  out->a8_m_s2 = e.f[0];
  out->vdv8_m_s175 = e.f[1];
  out->a8_vector_m_s2 = r.exposure.a8_vector_m_s2;
  memcpy(out->a8_axis_m_s2, e.a8_axis_m_s2, sizeof out->a8_axis_m_s2);
  out->a8_axis = e.a8_axis;
  out->travel_m = e.g[0] + travel_limit_m;
  /* the optimizer's tolerance: its optimum sits on the limit */
  out->feasible = e.g[0] <= 1e-6 * e.g_scale[0];
  if (governing) *governing = e.governing_operator;
  status = lhd_wbv_eu_assess(&r.exposure, NULL, &out->eu);
  if (status) lhd_diag_set(why, "EU verdict: %s", lhd_strerror(status));
  lhd_ensemble_result_free(&r);
  return status;
}

/* The day's SEAT on the machine, per axis, of the seated vehicle (NaN where undefined, all NaN
 * when its seat has no base point). */
static int seat_values(const lhd_vehicle *seated, const lhd_ensemble *ens,
                       const lhd_retrofit_study *rs, int threads, double seat[3], lhd_diag *why) {
  for (int a = 0; a < 3; a++) seat[a] = NAN;
  if (seated->seat_base_body < 0) return LHD_OK;
  lhd_seat_transmission_ensemble tr;
  int status = lhd_seat_transmission_ensemble_evaluate(seated, ens, rs->method, NULL, 0, threads,
                                                       &tr, why);
  if (status) return status;
  for (size_t s = 0; s < tr.n_scenarios && !status; s++)
    if ((status = tr.status[s]))
      lhd_diag_set(why, "SEAT, scenario %s: %s", ens->scenarios[s].name,
                   lhd_diag_text(&tr.reason[s], status));
  for (int a = 0; a < 3 && !status; a++)
    if (tr.day.seat_defined[a]) seat[a] = tr.day.seat[a];
  lhd_seat_transmission_ensemble_free(&tr);
  return status;
}

/* Each operator of the population alone on option o's seat (veh): the rate it rides on, the
 * seat's natural frequency and damping ratio under it, its outcome. */
static int judge_operators(const lhd_ensemble *ens, const lhd_retrofit_study *rs, int threads,
                           const lhd_vehicle *veh, lhd_retrofit_option *o, lhd_diag *why) {
  const lhd_operator_population *pop = &ens->operators;
  double wsum = 0.0;
  for (size_t j = 0; j < pop->n; j++) wsum += pop->operators[j].weight;
  for (size_t j = 0; j < pop->n; j++) {
    lhd_retrofit_operator *op = &o->operators[j];
    lhd_ensemble one = *ens;
    one.operators.n = 1;
    one.operators.operators[0] = pop->operators[j];
    op->mass_kg = pop->operators[j].mass_kg;
    op->weight = pop->operators[j].weight / wsum;
    lhd_vehicle seated;
    double carried = 0.0;
    char kz_name[2 * LHD_NAME_MAX];
    snprintf(kz_name, sizeof kz_name, "%s.kz", rs->seat);
    int status = lhd_operator_fit(veh, op->mass_kg, o->air ? rs->seat : NULL, &seated, why);
    if (status) return status;
    status = lhd_operator_suspended_mass(&seated, rs->seat, &carried, why);
    if (!status) status = lhd_vehicle_param_get(&seated, kz_name, &op->kz_N_per_m);
    if (!status && !(carried > 0)) status = LHD_EINVAL;
    if (status) {
      lhd_vehicle_free(&seated);
      return status;
    }
    op->natural_frequency_hz = sqrt(op->kz_N_per_m / carried) / (2.0 * LHD_PI);
    op->damping_ratio = o->cz_N_s_per_m / (2.0 * sqrt(op->kz_N_per_m * carried));
    status = seat_values(&seated, &one, rs, threads, op->seat_value, why);
    lhd_vehicle_free(&seated);
    if (!status)
      status = judge(veh, &one, rs, threads, o->air, o->travel_limit_m, &op->outcome, NULL, why);
    if (status) {
      lhd_diag detail = *why;
      lhd_diag_set(why, "operator of %g kg: %s", op->mass_kg, lhd_diag_text(&detail, status));
      return status;
    }
    o->n_operators = j + 1;
  }
  return LHD_OK;
}

/* The scenarios of `st` for option o, in *out (NULL when they are the study's own): where the
 * study locks the seat's isolators and o's can be locked, the fore-aft and lateral rates go back
 * to the current seat's (its structure without the isolator). */
static int lock_isolators(const lhd_study *st, const lhd_retrofit_study *rs,
                          const lhd_retrofit_option *o, lhd_scenario **out) {
  static const char *const fields[4] = {"kx", "cx", "ky", "cy"};
  *out = NULL;
  size_t n = st->ensemble.n_scenarios;
  int any = 0;
  for (size_t i = 0; i < n; i++) any |= st->ensemble.scenarios[i].isolators_locked;
  if (!o->lockable || !any) return LHD_OK;
  lhd_scenario *sc = malloc(n * sizeof *sc);
  if (!sc) return LHD_ENOMEM;
  memcpy(sc, st->ensemble.scenarios, n * sizeof *sc);
  for (size_t i = 0; i < n; i++)
    for (int f = 0; f < 4 && sc[i].isolators_locked; f++) {
      lhd_param_value *pv = &sc[i].overrides[sc[i].n_overrides];
      snprintf(pv->param, sizeof pv->param, "%s.%s", rs->seat, fields[f]);
      if (lhd_vehicle_param_get(&st->vehicle, pv->param, &pv->value) || !(pv->value > 0) ||
          sc[i].n_overrides == LHD_SCENARIO_OVERRIDES_MAX)
        continue; /* the current seat has no such rate: the isolator's stays */
      sc[i].n_overrides++;
    }
  *out = sc;
  return LHD_OK;
}

/* Fit option o and judge it over the ensemble; a failure stays in o (status, reason). */
static void evaluate_option(const lhd_study *st, const lhd_retrofit_study *rs, int threads,
                            lhd_retrofit_option *o) {
  lhd_vehicle veh;
  o->reason[0] = '\0';
  o->status = fit_seat(&st->vehicle, rs->seat, o, &veh);
  if (o->status) {
    snprintf(o->reason, sizeof o->reason, "cannot fit the seat: %s", lhd_strerror(o->status));
    return;
  }
  if (!(o->stroke_m > 0))
    for (size_t i = 0; i < veh.n_connections; i++)
      if (!strcmp(veh.connections[i].param, rs->seat)) o->stroke_m = veh.connections[i].stroke_m;
  o->travel_limit_m = rs->fraction_of_stroke * o->stroke_m;
  lhd_diag why;
  lhd_diag_clear(&why);
  lhd_ensemble ens = st->ensemble;
  lhd_scenario *locked = NULL;
  o->status = lock_isolators(st, rs, o, &locked);
  if (locked) ens.scenarios = locked;
  if (!o->status && !(o->stroke_m > 0)) {
    o->status = LHD_EINVAL;
    lhd_diag_set(&why, "seat suspension '%s' has no stroke in the vehicle file", rs->seat);
  }
  if (!o->status)
    o->status = judge(&veh, &ens, rs, threads, o->air, o->travel_limit_m, &o->outcome,
                      &o->governing_operator, &why);
  if (!o->status) o->status = judge_operators(&ens, rs, threads, &veh, o, &why);
  if (!o->status && o->n_operators)
    memcpy(o->seat_value, o->operators[o->governing_operator].seat_value, sizeof o->seat_value);
  else if (!o->status)
    o->status = seat_values(&veh, &ens, rs, threads, o->seat_value, &why);
  if (o->status) snprintf(o->reason, sizeof o->reason, "%s", lhd_diag_text(&why, o->status));
  free(locked);
  lhd_vehicle_free(&veh);
}

/* The continuous optimum of kz, cz (and kx, cx) for minimum A(8) under the travel limit. When
 * A(8) is set by a horizontal axis the vertical spring and damper barely move it, and the search
 * leaves them anywhere - on a bound, or at a damping ratio no seat has (1.7 on the bundled
 * example). So the current seat's vertical spring and damper are kept when, with the optimum's
 * other values, they meet the travel limit and give an A(8) within A8_TIE of the optimum's:
 * a retrofit changes only what helps. 1 % of A(8) is far below what the model can tell apart
 * (its leave-one-out errors on measured LHDs are 10-30 %, docs/validation-eger.md). */
#define A8_TIE 1e-2

typedef struct {
  lhd_design_problem *p;
  double a8_base;
} search_ctx;

static int search_eval(void *ctx, const double *u, double f[2], double *g) {
  search_ctx *sc = ctx;
  double x[4];
  lhd_design_eval e;
  lhd_design_from_scaled(sc->p, u, x);
  int status = lhd_design_evaluate(sc->p, x, &e, NULL, NULL);
  if (status) return status;
  f[0] = e.f[0] / sc->a8_base;
  f[1] = e.f[1];
  g[0] = e.g[0] / e.g_scale[0];
  return LHD_OK;
}

static int continuous_optimum(const lhd_study *st, const lhd_retrofit_study *rs,
                              const lhd_run_control *control, const lhd_retrofit_option *base,
                              lhd_retrofit_option *o, int *interrupted) {
  lhd_design_problem p;
  make_problem(&st->vehicle, &st->ensemble, rs, control->threads, 0, &p);
  search_ctx sc = {&p, base->outcome.a8_m_s2};
  lhd_opt_problem prob = {.n = p.n_vars, .n_constraints = 1, .eval = search_eval, .ctx = &sc};
  double lo[4] = {rs->kz_bounds[0], rs->cz_bounds[0], rs->kx_bounds[0], rs->cx_bounds[0]};
  double hi[4] = {rs->kz_bounds[1], rs->cz_bounds[1], rs->kx_bounds[1], rs->cx_bounds[1]};
  double start[4] = {base->kz_N_per_m, base->cz_N_s_per_m, base->kx_N_per_m, base->cx_N_s_per_m};
  lhd_design_to_scaled(&p, lo, prob.lower);
  lhd_design_to_scaled(&p, hi, prob.upper);
  lhd_design_to_scaled(&p, start, prob.start);
  lhd_opt_settings settings = rs->settings; /* the study's optimizer section */
  if (control->stop) settings.stop = control->stop;
  lhd_opt_point best;
  int status = lhd_opt_minimize(&prob, &settings, 0, NAN, 0, &best);
  if (status) return status;
  *interrupted = best.interrupted;
  double x[4] = {0, 0, 0, 0};
  lhd_design_from_scaled(&p, best.u, x);
  int vertical_kept = 0;
  if (best.feasible && base->kz_N_per_m >= lo[0] && base->kz_N_per_m <= hi[0] &&
      base->cz_N_s_per_m >= lo[1] && base->cz_N_s_per_m <= hi[1]) {
    double keep[4], u[LHD_OPT_MAX_VARIABLES], f[2], g[1];
    memcpy(keep, x, sizeof keep);
    keep[0] = base->kz_N_per_m;
    keep[1] = base->cz_N_s_per_m;
    lhd_design_to_scaled(&p, keep, u);
    if (!search_eval(&sc, u, f, g) && g[0] <= settings.feasibility_tol &&
        f[0] <= best.f[0] * (1.0 + A8_TIE)) {
      memcpy(x, keep, sizeof x);
      vertical_kept = 1;
    }
  }
  snprintf(o->name, sizeof o->name, "optimal (%s)%s", lhd_opt_code_name(best.nlopt_code),
           vertical_kept ? ", vertical kept" : "");
  o->kz_N_per_m = x[0];
  o->cz_N_s_per_m = x[1];
  o->kx_N_per_m = x[2];
  o->cx_N_s_per_m = x[3];
  o->stroke_m = base->stroke_m;
  evaluate_option(st, rs, control->threads, o);
  return LHD_OK;
}

/* A catalogue seat's vertical spring on this machine: a mechanical spring keeps its rate, an air
 * spring re-levels to the suspended mass, k = k_rated m / m_rated (same natural frequency). */
static double seat_stiffness(const lhd_retrofit_seat *seat, double suspended_kg) {
  if (seat->type == LHD_SEAT_AIR && seat->rated_mass_kg > 0 && suspended_kg > 0)
    return seat->kz_N_per_m * suspended_kg / seat->rated_mass_kg;
  return seat->kz_N_per_m;
}

int lhd_retrofit_run(const lhd_study *study, const lhd_retrofit_study *rs,
                     const lhd_run_control *control, lhd_retrofit_run_result *out,
                     lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (out) memset(out, 0, sizeof *out);
  if (!study || !rs || !out) return LHD_EINVAL;
  static const lhd_run_control defaults = {0, NULL, NULL, NULL};
  if (!control) control = &defaults;
  size_t n_max = 1 + rs->n_catalogue + (rs->continuous ? 1 : 0);
  lhd_retrofit_option *opts = calloc(n_max, sizeof *opts);
  if (!opts) return LHD_ENOMEM;
  out->options = opts;
  size_t n = 0;
  int status;

  lhd_retrofit_option *base = &opts[n++];
  out->n_options = n;
  snprintf(base->name, sizeof base->name, "current seat");
  for (int f = 0; f < 6; f++) {
    char name[2 * LHD_NAME_MAX];
    snprintf(name, sizeof name, "%s.%s", rs->seat, seat_fields[f]);
    lhd_vehicle_param_get(&study->vehicle, name, option_rate(base, f)); /* absent: 0 */
  }
  double suspended_kg;
  status = lhd_operator_suspended_mass(&study->vehicle, rs->seat, &suspended_kg, diag);
  if (status) goto fail;
  evaluate_option(study, rs, control->threads, base);
  status = base->status;
  if (status) {
    lhd_diag_set(diag, "the current seat cannot be evaluated: %s", base->reason);
    goto fail;
  }
  for (size_t i = 0; i < rs->n_catalogue; i++) {
    const lhd_retrofit_seat *seat = &rs->catalogue[i];
    lhd_retrofit_option *o = &opts[n++];
    snprintf(o->name, sizeof o->name, "%s", seat->name);
    o->air = seat->type == LHD_SEAT_AIR;
    o->lockable = seat->lockable;
    o->fit_rms_error = seat->fit_rms_error;
    o->fit_max_error = seat->fit_max_error;
    o->kz_N_per_m = seat_stiffness(seat, suspended_kg);
    o->cz_N_s_per_m = seat->cz_N_s_per_m;
    o->kx_N_per_m = seat->kx_N_per_m > 0 ? seat->kx_N_per_m : base->kx_N_per_m;
    o->cx_N_s_per_m = seat->cx_N_s_per_m > 0 ? seat->cx_N_s_per_m : base->cx_N_s_per_m;
    o->ky_N_per_m = seat->ky_N_per_m > 0 ? seat->ky_N_per_m : base->ky_N_per_m;
    o->cy_N_s_per_m = seat->cy_N_s_per_m > 0 ? seat->cy_N_s_per_m : base->cy_N_s_per_m;
    o->stroke_m = seat->stroke_m;
    evaluate_option(study, rs, control->threads, o);
    out->n_options = n;
  }
  if (rs->continuous) {
    status = continuous_optimum(study, rs, control, base, &opts[n], &out->interrupted);
    if (status) {
      lhd_diag_set(diag, "the continuous search failed: %s", lhd_strerror(status));
      goto fail;
    }
    out->n_options = ++n;
  }
  for (size_t i = 0; i < n; i++) {
    if (opts[i].status) continue;
    opts[i].outcome.a8_change_percent =
        100.0 * (opts[i].outcome.a8_m_s2 / base->outcome.a8_m_s2 - 1.0);
    for (size_t j = 0; j < opts[i].n_operators; j++)
      opts[i].operators[j].outcome.a8_change_percent =
          100.0 * (opts[i].operators[j].outcome.a8_m_s2 / base->operators[j].outcome.a8_m_s2 -
                   1.0);
  }
  /* a seat that can be bought first: the catalogue's best, the continuous optimum only when no
     catalogue seat meets the travel limit */
  out->recommended = out->best_overall = n;
  size_t n_catalogue_end = 1 + rs->n_catalogue;
  for (size_t i = 1; i < n; i++) {
    if (opts[i].status || !opts[i].outcome.feasible) continue;
    double a8 = opts[i].outcome.a8_m_s2;
    if (out->best_overall == n || a8 < opts[out->best_overall].outcome.a8_m_s2)
      out->best_overall = i;
    if (i < n_catalogue_end &&
        (out->recommended == n || a8 < opts[out->recommended].outcome.a8_m_s2))
      out->recommended = i;
  }
  if (out->recommended == n) out->recommended = out->best_overall;
  return LHD_OK;
fail:
  lhd_retrofit_run_result_free(out);
  return status;
}

int lhd_retrofit_fit(const lhd_study *study, const lhd_retrofit_study *rs,
                     const lhd_retrofit_option *option, lhd_vehicle *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!study || !rs || !option || !out) return LHD_EINVAL;
  int status = fit_seat(&study->vehicle, rs->seat, option, out);
  char name[2 * LHD_NAME_MAX], source[LHD_NAME_MAX + 64];
  snprintf(source, sizeof source, "retrofit: seat '%s'", option->name);
  lhd_retrofit_option rates = *option;
  for (int f = 0; f < 6 && !status; f++) {
    if (!(*option_rate(&rates, f) > 0)) continue;
    snprintf(name, sizeof name, "%s.%s", rs->seat, seat_fields[f]);
    status = lhd_vehicle_param_set_source(out, name, source);
  }
  if (!status && option->stroke_m > 0) {
    snprintf(name, sizeof name, "%s.stroke", rs->seat);
    status = lhd_vehicle_param_set_source(out, name, source);
  }
  if (status) lhd_vehicle_free(out);
  return status;
}

void lhd_retrofit_run_result_free(lhd_retrofit_run_result *result) {
  if (!result) return;
  free(result->options);
  memset(result, 0, sizeof *result);
}
