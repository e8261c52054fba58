/* lhdopt optimize - NLopt search of seat, cab-mount and suspension parameters over a study's
 * ensemble: the best design for the primary objective and the Pareto front against the second. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_error.h"
#include "lhd_json.h"
#include "lhd_optimization_file.h"
#include "lhd_optimize_run.h"
#include "lhd_output_dir.h"
#include "lhd_parallel.h"
#include "lhd_table.h"
#include "lhd_vehicle_yaml.h"

static const char usage_text[] =
    "usage: lhdopt optimize STUDY.yaml [--out DIR] [--threads N] [--seed S] [--report]\n\n"
    "Minimize the study's primary objective (e.g. the daily exposure A(8)) over its design\n"
    "variables under its constraints with NLopt, then trace the Pareto front against the\n"
    "second objective by an epsilon-constraint sweep (docs/optimization.md).\n\n"
    "  --out DIR    output directory (default out/<study name>): pareto.csv, best.csv,\n"
    "               history.csv, summary.json, best-vehicle.yaml (the vehicle file with the\n"
    "               best design applied), polished.csv and polished-vehicle.yaml (the\n"
    "               time-domain polish, when the study's time_domain section has one)\n"
    "  --threads N  OpenMP threads across scenarios (results do not depend on N)\n"
    "  --seed S     seed of the start points and of NLopt's random numbers (default: the\n"
    "               study's optimizer.seed)\n"
    "  --report     also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n\n"
    "Ctrl-C stops the search and writes what has been found so far.\n";

static volatile sig_atomic_t interrupted = 0;
static void on_interrupt(int sig) {
  (void)sig;
  interrupted = 1;
}

static void show_progress(void *user, const char *message) {
  cli_progress_update(user, "optimize: %s", message);
}

/* ---- writers */

/* What the writers take: the study, its optimization and the run's result. */
typedef struct {
  const lhd_study *study;
  const lhd_optimization *opt;
  const lhd_optimize_run_result *run;
} results;

/* The columns of a design: variables, objectives, constraints (with margins on request). A
 * constraint without a frequency-domain estimate (mtvv, dzd, sd) has none here: its value is the
 * time domain's td_<name>. */
static void design_columns(lhd_table *t, const lhd_design_problem *p, int margins) {
  for (size_t i = 0; i < p->n_vars; i++) lhd_table_column(t, p->vars[i].column, NULL);
  for (size_t k = 0; k < p->n_objectives; k++) lhd_table_column(t, p->objectives[k].column, NULL);
  for (size_t j = 0; j < p->n_constraints; j++) {
    if (!lhd_constraint_estimated(&p->constraints[j])) continue;
    lhd_table_column(t, p->constraints[j].column, NULL);
    if (!margins) continue;
    char margin[LHD_COLUMN_MAX + 16];
    snprintf(margin, sizeof margin, "%s_margin", p->constraints[j].name);
    lhd_table_column(t, margin, lhd_constraint_unit(&p->constraints[j]));
  }
}

static void design_cells(lhd_table *t, const lhd_design_problem *p, const double *x,
                         const lhd_design_eval *e, int margins) {
  int ok = e->status == LHD_OK;
  for (size_t i = 0; i < p->n_vars; i++) lhd_table_number(t, x[i]);
  for (size_t k = 0; k < p->n_objectives; k++) lhd_table_number(t, ok ? e->f[k] : NAN);
  for (size_t j = 0; j < p->n_constraints; j++) {
    if (!lhd_constraint_estimated(&p->constraints[j])) continue;
    lhd_table_number(t, ok ? e->g[j] : NAN);
    if (margins) lhd_table_number(t, ok ? -e->g[j] : NAN);
  }
}

/* The per-axis A(8) columns a8_x/y/z_m_per_s2 (each unless an objective already has that
 * column) and a8_axis, after the existing columns; with an operator population,
 * governing_operator_kg (the operator with the highest primary objective). */
static const char *const axis_names[3] = {"x", "y", "z"};

static int axis_is_objective(const lhd_design_problem *p, int axis) {
  enum lhd_metric_kind kind = (enum lhd_metric_kind)(LHD_METRIC_A8_X + axis);
  return p->objectives[0].kind == kind || p->objectives[1].kind == kind;
}

static void axes_columns(lhd_table *t, const lhd_design_problem *p) {
  for (int a = 0; a < 3; a++)
    if (!axis_is_objective(p, a))
      lhd_table_column(t, lhd_metric_info_of((enum lhd_metric_kind)(LHD_METRIC_A8_X + a))->column,
                       NULL);
  lhd_table_column(t, "a8_axis", NULL);
  if (p->ensemble->operators.n) lhd_table_column(t, "governing_operator", "kg");
}

static void axes_cells(lhd_table *t, const lhd_design_problem *p, const lhd_design_eval *e) {
  int ok = e->status == LHD_OK;
  for (int a = 0; a < 3; a++)
    if (!axis_is_objective(p, a)) lhd_table_number(t, ok ? e->a8_axis_m_s2[a] : NAN);
  lhd_table_text(t, ok ? axis_names[e->a8_axis] : "");
  const lhd_operator_population *pop = &p->ensemble->operators;
  if (pop->n) lhd_table_number(t, ok ? pop->operators[e->governing_operator].mass_kg : NAN);
}

/* The time-domain columns of pareto.csv and polished.csv (only with a time_domain section):
 * the day's metrics, each end_stop_impacts constraint's count, then each mtvv, dzd and sd
 * constraint's value (td_<name>, which has no frequency-domain column), td_feasible and
 * td_status. A design that was not simulated (verify: best) has empty cells and status
 * not_simulated; one whose run failed has empty cells and the error's name. */
static void td_columns(lhd_table *t, const lhd_design_problem *p) {
  static const lhd_table_column_spec cols[] = {
      {"td_a8", "m_per_s2"},    {"td_vdv8", "m_per_s1_75"}, {"td_mtvv", "m_per_s2"},
      {"td_dzd", "m_per_s2"},   {"td_sd", "mpa"},           {"td_end_stop_impacts", "per_day"},
      {NULL, NULL}};
  lhd_table_columns(t, cols);
  for (size_t j = 0; j < p->n_constraints; j++)
    if (p->constraints[j].kind == LHD_CONSTRAINT_END_STOP_IMPACTS) {
      char name[LHD_COLUMN_MAX + 8];
      snprintf(name, sizeof name, "td_%s", p->constraints[j].name);
      lhd_table_column(t, name, "per_day");
    }
  for (size_t j = 0; j < p->n_constraints; j++)
    if (!lhd_constraint_estimated(&p->constraints[j])) {
      char name[LHD_COLUMN_MAX + 8];
      snprintf(name, sizeof name, "td_%s", p->constraints[j].name);
      lhd_table_column(t, name, lhd_constraint_unit(&p->constraints[j]));
    }
  lhd_table_column(t, "td_feasible", NULL);
  lhd_table_column(t, "td_status", NULL);
}

/* fd_feasible: the design's frequency-domain feasibility, the estimates of the constraints the
 * time domain judges aside. */
static void td_cells(lhd_table *t, const lhd_design_problem *p, const lhd_shock_metrics *m,
                     int simulated, int fd_feasible, double tol) {
  int ok = simulated && m->status == LHD_OK;
  const double v[6] = {m->a8_m_s2,  m->vdv8_m_s175, m->mtvv_m_s2,
                       m->dzd_m_s2, m->sd_mpa,      m->impacts_per_day};
  for (int k = 0; k < 6; k++) ok ? lhd_table_number(t, v[k]) : lhd_table_missing(t);
  for (size_t j = 0; j < p->n_constraints; j++)
    if (p->constraints[j].kind == LHD_CONSTRAINT_END_STOP_IMPACTS)
      ok ? lhd_table_number(t, m->constraint_per_day[j]) : lhd_table_missing(t);
  for (size_t j = 0; j < p->n_constraints; j++) {
    double value;
    if (lhd_constraint_estimated(&p->constraints[j])) continue;
    ok && !lhd_shock_constraint_value(p, j, m, &value) ? lhd_table_number(t, value)
                                                       : lhd_table_missing(t);
  }
  if (ok) lhd_table_integer(t, fd_feasible && lhd_shock_violation(p, m) <= tol);
  else lhd_table_missing(t);
  lhd_table_text(t, !simulated ? "not_simulated" : ok ? "ok" : lhd_strerror_name(m->status));
}

/* Write a built table and free it. */
static int write_table(lhd_table *t, FILE *out) {
  int status = lhd_table_write_csv(t, out);
  lhd_table_free(t);
  return status;
}

static int write_pareto(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->opt->problem;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "point", NULL);
  design_columns(&t, p, 1);
  static const lhd_table_column_spec tail[] = {
      {"feasible", NULL}, {"nlopt_code", NULL}, {"nlopt_result", NULL}, {"evaluations", NULL},
      {NULL, NULL}};
  lhd_table_columns(&t, tail);
  axes_columns(&t, p);
  const lhd_optimize_time_domain *td = &res->run->td;
  if (td->present) td_columns(&t, p);
  for (size_t i = 0; i < res->run->n_front; i++) {
    const lhd_optimize_front_point *fp = &res->run->front[i];
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)i + 1);
    design_cells(&t, p, fp->design.x, &fp->design.eval, 1);
    lhd_table_integer(&t, fp->design.feasible);
    lhd_table_integer(&t, fp->point.nlopt_code);
    lhd_table_text(&t, lhd_opt_code_name(fp->point.nlopt_code));
    lhd_table_integer(&t, (long long)fp->point.evaluations);
    axes_cells(&t, p, &fp->design.eval);
    if (td->present)
      td_cells(&t, p, &td->front[i], td->verified[i],
               lhd_optimize_fd_feasible(p, &fp->design.eval, res->opt->settings.feasibility_tol),
               res->opt->settings.feasibility_tol);
  }
  return write_table(&t, out);
}

/* polished.csv: the polish's start (the best front design) and its result, each with its
 * frequency-domain values and its time-domain metrics. */
static int write_polished(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->opt->problem;
  const lhd_optimize_time_domain *td = &res->run->td;
  double tol = res->opt->settings.feasibility_tol;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "design", NULL);
  design_columns(&t, p, 1);
  lhd_table_column(&t, "feasible", NULL);
  axes_columns(&t, p);
  td_columns(&t, p);
  lhd_table_column(&t, "polish_evaluations", NULL);
  lhd_table_column(&t, "polish_moves", NULL);
  const lhd_optimize_design *d[2] = {&td->polish_start, &td->polish_result};
  const lhd_shock_metrics *m[2] = {&td->polish_start_td, &td->polish_result_td};
  static const char *const labels[2] = {"start", "polished"};
  for (int k = 0; k < 2; k++) {
    lhd_table_row(&t);
    lhd_table_text(&t, labels[k]);
    design_cells(&t, p, d[k]->x, &d[k]->eval, 1);
    lhd_table_integer(&t, d[k]->feasible);
    axes_cells(&t, p, &d[k]->eval);
    td_cells(&t, p, m[k], 1, lhd_optimize_fd_feasible(p, &d[k]->eval, tol), tol);
    lhd_table_integer(&t, k ? (long long)td->polish_evaluations : 0);
    lhd_table_integer(&t, k ? (long long)td->polish_moves : 0);
  }
  return write_table(&t, out);
}

static int write_history(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->opt->problem;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "evaluation", NULL);
  lhd_table_column(&t, "run", NULL);
  design_columns(&t, p, 0);
  lhd_table_column(&t, "status", NULL);
  axes_columns(&t, p);
  lhd_table_column(&t, "reason", NULL);
  for (size_t i = 0; i < res->run->n_history; i++) {
    const lhd_optimize_history_row *row = &res->run->history[i];
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)i + 1);
    lhd_table_integer(&t, (long long)row->run);
    design_cells(&t, p, row->x, &row->eval, 0);
    lhd_table_text(&t, row->eval.status ? lhd_strerror_name(row->eval.status) : "ok");
    axes_cells(&t, p, &row->eval);
    lhd_table_text(&t, row->reason ? row->reason : "");
  }
  return write_table(&t, out);
}

/* Per-scenario metrics of the baseline and of the best design, side by side. */
static int write_best(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->opt->problem;
  const lhd_optimize_run_result *run = res->run;
  int have = run->best < run->n_front;
  const double *designs[2] = {run->baseline.x, have ? run->front[run->best].design.x : NULL};
  const lhd_ensemble_result *r[2] = {&run->baseline_scenarios, &run->best_scenarios};
  static const char *const labels[2] = {"baseline", "best"};
  /* A released rigid direction (a retrofit suspension) gives the best design outputs the
   * baseline lacks: the columns are the best design's, each looked up by name. */
  const lhd_ensemble_result *cols = have ? r[1] : r[0];
  static const lhd_table_column_spec head[] = {
      {"design", NULL}, {"scenario", NULL}, {"load_case", NULL}, {"road", NULL},
      {"speed", "kmh"}, {"hours", NULL}, {NULL, NULL}};
  static const lhd_table_column_spec seat[] = {
      {"awx", "m_per_s2"}, {"awy", "m_per_s2"}, {"awz", "m_per_s2"}, {"av", "m_per_s2"},
      {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, head);
  for (size_t i = 0; i < p->n_vars; i++) lhd_table_column(&t, p->vars[i].column, NULL);
  lhd_table_columns(&t, seat);
  for (size_t o = 0; o < cols->n_outputs; o++)
    lhd_table_column(&t, cols->outputs[o].column, NULL);
  for (int d = 0; d < 1 + have; d++) {
    for (size_t s = 0; s < r[d]->n_scenarios; s++) {
      const lhd_scenario *sc = &p->ensemble->scenarios[s];
      lhd_table_row(&t);
      lhd_table_text(&t, labels[d]);
      lhd_table_text(&t, sc->name);
      lhd_table_text(&t, p->vehicle->load_cases[sc->load_case].name);
      lhd_table_text(&t, res->study->road_labels[s]);
      lhd_table_number(&t, sc->speed_m_s * 3.6);
      lhd_table_number(&t, sc->hours);
      for (size_t i = 0; i < p->n_vars; i++) lhd_table_number(&t, designs[d][i]);
      for (int a = 0; a < 3; a++) lhd_table_number(&t, r[d]->aw_m_s2[s][a]);
      lhd_table_number(&t, r[d]->av_m_s2[s]);
      for (size_t o = 0; o < cols->n_outputs; o++) {
        size_t k = 0;
        while (k < r[d]->n_outputs && strcmp(r[d]->outputs[k].column, cols->outputs[o].column))
          k++;
        lhd_table_number(&t, k < r[d]->n_outputs ? r[d]->output_rms[s * r[d]->n_outputs + k]
                                                 : NAN);
      }
    }
  }
  return write_table(&t, out);
}

static void json_design(lhd_json *json, const lhd_design_problem *p,
                        const lhd_optimize_design *d) {
  const lhd_design_eval *e = &d->eval;
  lhd_json_object_begin(json);
  lhd_json_key(json, "variables");
  lhd_json_object_begin(json);
  for (size_t i = 0; i < p->n_vars; i++) {
    lhd_json_key(json, p->vars[i].column);
    lhd_json_number(json, d->x[i]);
  }
  lhd_json_object_end(json);
  lhd_json_key(json, "objectives");
  lhd_json_object_begin(json);
  for (size_t k = 0; k < p->n_objectives; k++) {
    lhd_json_key(json, p->objectives[k].column);
    lhd_json_number(json, e->status ? NAN : e->f[k]);
  }
  lhd_json_object_end(json);
  lhd_json_key(json, "constraints");
  lhd_json_object_begin(json);
  for (size_t j = 0; j < p->n_constraints; j++) {
    if (!lhd_constraint_estimated(&p->constraints[j])) continue; /* the time domain's */
    lhd_json_key(json, p->constraints[j].column);
    lhd_json_number(json, e->status ? NAN : e->g[j]);
  }
  lhd_json_object_end(json);
  lhd_json_key(json, "feasible");
  lhd_json_bool(json, d->feasible);
  lhd_json_key(json, "a8_axis_m_per_s2");
  lhd_json_object_begin(json);
  for (int a = 0; a < 3; a++) {
    lhd_json_key(json, axis_names[a]);
    lhd_json_number(json, e->status ? NAN : e->a8_axis_m_s2[a]);
  }
  lhd_json_object_end(json);
  lhd_json_key(json, "a8_axis");
  if (e->status) lhd_json_null(json);
  else lhd_json_string(json, axis_names[e->a8_axis]);
  const lhd_operator_population *pop = &p->ensemble->operators;
  if (pop->n) {
    lhd_json_key(json, "operators");
    lhd_json_array_begin(json);
    for (size_t j = 0; j < pop->n; j++) {
      lhd_json_object_begin(json);
      lhd_json_key(json, "mass_kg");
      lhd_json_number(json, pop->operators[j].mass_kg);
      lhd_json_key(json, "objectives");
      lhd_json_object_begin(json);
      for (size_t k = 0; k < p->n_objectives; k++) {
        lhd_json_key(json, p->objectives[k].column);
        lhd_json_number(json, e->status ? NAN : e->operator_f[j][k]);
      }
      lhd_json_object_end(json);
      lhd_json_key(json, "a8_axis_m_per_s2");
      lhd_json_object_begin(json);
      for (int a = 0; a < 3; a++) {
        lhd_json_key(json, axis_names[a]);
        lhd_json_number(json, e->status ? NAN : e->operator_a8_axis_m_s2[j][a]);
      }
      lhd_json_object_end(json);
      lhd_json_object_end(json);
    }
    lhd_json_array_end(json);
  }
  lhd_json_key(json, "at_bound");
  lhd_json_object_begin(json);
  for (size_t i = 0; i < p->n_vars; i++) {
    int side = lhd_design_at_bound(p, i, d->x[i]);
    if (!side) continue;
    lhd_json_key(json, p->vars[i].column);
    lhd_json_string(json, side < 0 ? "lower" : "upper");
  }
  lhd_json_object_end(json);
  lhd_json_object_end(json);
}

/* One design's time-domain metrics with "status": "ok"; when not simulated or failed, only its
 * status and the reason. */
static void json_td_metrics(lhd_json *json, const lhd_design_problem *p,
                            const lhd_shock_metrics *m, int simulated) {
  if (!simulated || m->status) {
    lhd_json_object_begin(json);
    lhd_json_key(json, "status");
    lhd_json_string(json, !simulated ? "not_simulated" : lhd_strerror_name(m->status));
    lhd_json_key(json, "reason");
    if (simulated) lhd_json_string(json, m->reason.text);
    else lhd_json_null(json);
    lhd_json_object_end(json);
    return;
  }
  lhd_json_object_begin(json);
  lhd_json_key(json, "status");
  lhd_json_string(json, "ok");
  static const char *const keys[6] = {"a8_m_per_s2",  "vdv8_m_per_s1_75", "mtvv_m_per_s2",
                                      "dzd_m_per_s2", "sd_mpa", "end_stop_impacts_per_day"};
  const double v[6] = {m->a8_m_s2,  m->vdv8_m_s175, m->mtvv_m_s2,
                       m->dzd_m_s2, m->sd_mpa,      m->impacts_per_day};
  for (int k = 0; k < 6; k++) {
    lhd_json_key(json, keys[k]);
    lhd_json_number(json, v[k]);
  }
  lhd_json_key(json, "end_stop_impacts_constraints_per_day");
  lhd_json_object_begin(json);
  for (size_t j = 0; j < p->n_constraints; j++)
    if (p->constraints[j].kind == LHD_CONSTRAINT_END_STOP_IMPACTS) {
      lhd_json_key(json, p->constraints[j].name);
      lhd_json_number(json, m->constraint_per_day[j]);
    }
  lhd_json_object_end(json);
  lhd_json_object_end(json);
}

/* summary.json's time_domain: the set-up, what it cost, the baseline, the best front design,
 * the polish. */
static void json_time_domain(lhd_json *json, const results *res) {
  const lhd_design_problem *p = &res->opt->problem;
  const lhd_time_domain *spec = &res->opt->time_domain;
  const lhd_optimize_run_result *run = res->run;
  const lhd_optimize_time_domain *td = &run->td;
  lhd_json_key(json, "time_domain");
  lhd_json_object_begin(json);
  lhd_json_key(json, "scenarios");
  lhd_json_array_begin(json);
  for (size_t s = 0; s < spec->n_scenarios; s++)
    lhd_json_string(json, p->ensemble->scenarios[spec->scenarios[s]].name);
  lhd_json_array_end(json);
  lhd_json_key(json, "duration_s");
  lhd_json_number(json, spec->duration_s);
  lhd_json_key(json, "seeds");
  lhd_json_array_begin(json);
  for (size_t k = 0; k < spec->n_seeds; k++) lhd_json_integer(json, (long long)spec->seeds[k]);
  lhd_json_array_end(json);
  lhd_json_key(json, "designs");
  lhd_json_integer(json, (long long)td->designs);
  lhd_json_key(json, "runs");
  lhd_json_integer(json, (long long)td->runs);
  lhd_json_key(json, "elapsed_s");
  lhd_json_number(json, td->elapsed_s);
  lhd_json_key(json, "baseline");
  json_td_metrics(json, p, &td->baseline, 1);
  lhd_json_key(json, "best");
  if (run->best < run->n_front)
    json_td_metrics(json, p, &td->front[run->best], td->verified[run->best]);
  else lhd_json_null(json);
  lhd_json_key(json, "polished");
  if (td->polished) {
    lhd_json_object_begin(json);
    lhd_json_key(json, "design");
    json_design(json, p, &td->polish_result);
    lhd_json_key(json, "td_feasible");
    lhd_json_bool(json, td->polish_feasible);
    lhd_json_key(json, "time_domain");
    json_td_metrics(json, p, &td->polish_result_td, 1);
    lhd_json_key(json, "evaluations");
    lhd_json_integer(json, (long long)td->polish_evaluations);
    lhd_json_key(json, "moves");
    lhd_json_integer(json, (long long)td->polish_moves);
    lhd_json_key(json, "final_step");
    lhd_json_number(json, td->polish_final_step);
    lhd_json_object_end(json);
  } else {
    lhd_json_null(json);
  }
  lhd_json_object_end(json);
}

static int write_summary(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->opt->problem;
  const lhd_opt_settings *s = &res->opt->settings;
  const lhd_optimize_run_result *run = res->run;
  int have = run->best < run->n_front;
  lhd_json json;
  lhd_json_init(&json, out);
  lhd_json_object_begin(&json);
  lhd_json_key(&json, "study");
  lhd_json_string(&json, res->study->name);
  lhd_json_key(&json, "vehicle");
  lhd_json_string(&json, p->vehicle->name);
  lhd_json_key(&json, "objectives");
  lhd_json_array_begin(&json);
  for (size_t k = 0; k < p->n_objectives; k++) lhd_json_string(&json, p->objectives[k].column);
  lhd_json_array_end(&json);
  lhd_json_key(&json, "algorithm");
  lhd_json_string(&json, lhd_opt_algorithm_name(s->algorithm));
  lhd_json_key(&json, "seed");
  lhd_json_integer(&json, (long long)run->seed);
  lhd_json_key(&json, "starts");
  lhd_json_integer(&json, (long long)s->starts);
  lhd_json_key(&json, "evaluations");
  lhd_json_integer(&json, (long long)run->n_history);
  lhd_json_key(&json, "pareto_points");
  lhd_json_integer(&json, (long long)run->n_front);
  lhd_json_key(&json, "interrupted");
  lhd_json_bool(&json, run->interrupted);
  lhd_json_key(&json, "elapsed_s");
  lhd_json_number(&json, run->elapsed_s);
  lhd_json_key(&json, "baseline");
  json_design(&json, p, &run->baseline);
  lhd_json_key(&json, "best");
  if (have) json_design(&json, p, &run->front[run->best].design);
  else lhd_json_null(&json);
  lhd_json_key(&json, "best_nlopt_result");
  if (have) lhd_json_string(&json, lhd_opt_code_name(run->front[run->best].point.nlopt_code));
  else lhd_json_null(&json);
  if (run->td.present) json_time_domain(&json, res);
  lhd_json_object_end(&json);
  return lhd_json_finish(&json);
}

/* Each operator of the population: the primary objective and the per-axis A(8), baseline and
 * best (be NULL: none). */
static void print_operators(const lhd_design_problem *p, const lhd_design_eval *base,
                            const lhd_design_eval *be) {
  const lhd_operator_population *pop = &p->ensemble->operators;
  if (!pop->n) return;
  printf("\noperators (%s): %s, and 1.4 A(8)x, 1.4 A(8)y, A(8)z in m/s^2, baseline -> best\n",
         pop->objective == LHD_OPERATORS_WORST ? "the worst governs" : "weighted mean",
         p->objectives[0].column);
  for (size_t j = 0; j < pop->n; j++) {
    printf("  %5.0f kg: %.4g", pop->operators[j].mass_kg, base->operator_f[j][0]);
    if (be) printf(" -> %.4g", be->operator_f[j][0]);
    for (int a = 0; a < 3; a++) {
      printf("%s %.3f", a ? "," : "  ", base->operator_a8_axis_m_s2[j][a]);
      if (be) printf(" -> %.3f", be->operator_a8_axis_m_s2[j][a]);
    }
    printf("%s\n", be && j == be->governing_operator ? "   (governs the best design)" : "");
  }
}

/* One line of time-domain metrics. */
static void print_td_line(const char *label, const lhd_shock_metrics *m) {
  if (m->status) {
    printf("  %-10s %s: %s\n", label, lhd_strerror_name(m->status), m->reason.text);
    return;
  }
  printf("  %-10s A(8) %.3f, VDV(8) %.2f, MTVV %.3f, Dzd %.3g m/s^2, Sd %.3g MPa, %.4g end-stop "
         "impacts a day\n",
         label, m->a8_m_s2, m->vdv8_m_s175, m->mtvv_m_s2, m->dzd_m_s2, m->sd_mpa,
         m->impacts_per_day);
}

/* The time-domain verification and polish, when the study has them. */
static void print_time_domain(const results *res) {
  const lhd_optimize_run_result *run = res->run;
  const lhd_optimize_time_domain *td = &run->td;
  const lhd_time_domain *spec = &res->opt->time_domain;
  if (!td->present) return;
  printf("\ntime domain (%zu scenarios x %zu seeds x %.3g s; %zu designs, %zu runs in %.1f s, "
         "%.2f s a design):\n",
         spec->n_scenarios, spec->n_seeds, spec->duration_s, td->designs, td->runs,
         td->elapsed_s, td->designs ? td->elapsed_s / (double)td->designs : 0.0);
  print_td_line("baseline", &td->baseline);
  if (run->best < run->n_front && td->verified[run->best])
    print_td_line("best", &td->front[run->best]);
  size_t verified = 0, feasible = 0;
  for (size_t i = 0; i < run->n_front; i++)
    if (td->verified[i] && !td->front[i].status) {
      verified++;
      feasible += lhd_shock_violation(&res->opt->problem, &td->front[i]) <=
                  res->opt->settings.feasibility_tol;
    }
  const lhd_design_problem *problem = &res->opt->problem;
  size_t judged = 0;
  char names[LHD_OPT_MAX_CONSTRAINTS * (LHD_NAME_MAX + 2)] = "";
  for (size_t c = 0; c < problem->n_constraints; c++)
    if (lhd_shock_judges(&problem->constraints[c])) {
      size_t used = strlen(names);
      snprintf(names + used, sizeof names - used, "%s%s", judged++ ? ", " : "",
               problem->constraints[c].name);
    }
  if (judged)
    printf("  front: %zu of %zu designs simulated without a failed run, %zu of them hold the "
           "time-domain constraints (%s)\n", verified, run->n_front, feasible, names);
  else
    printf("  front: %zu of %zu designs simulated without a failed run (no time-domain "
           "constraint in the study)\n", verified, run->n_front);
  if (!td->polished) return;
  print_td_line("polished", &td->polish_result_td);
  printf("  polish: %zu designs simulated, %zu moves, final step %.3g of the range; %s\n",
         td->polish_evaluations, td->polish_moves, td->polish_final_step,
         td->polish_feasible ? "feasible" : "NOT feasible (polished.csv)");
  for (size_t i = 0; i < problem->n_vars; i++)
    printf("    %-30s %14.6g -> %14.6g\n", problem->vars[i].column, td->polish_start.x[i],
           td->polish_result.x[i]);
}

/* The recommendation on stdout: baseline beside best, then the front's extent. */
static void print_report(const results *res, const char *out_dir) {
  const lhd_design_problem *p = &res->opt->problem;
  const lhd_optimize_run_result *run = res->run;
  const lhd_optimize_design *base = &run->baseline;
  int have = run->best < run->n_front;
  const double *bx = have ? run->front[run->best].design.x : NULL;
  const lhd_design_eval *be = have ? &run->front[run->best].design.eval : NULL;
  printf("study %s, vehicle %s: %zu evaluations in %.1f s (%s, %zu starts, seed %lu)%s\n\n",
         res->study->name, p->vehicle->name, run->n_history, run->elapsed_s,
         lhd_opt_algorithm_name(res->opt->settings.algorithm), res->opt->settings.starts,
         run->seed, run->interrupted ? " - interrupted" : "");
  printf("%-34s %14s %14s\n", "", "baseline", "best");
  for (size_t i = 0; i < p->n_vars; i++) {
    printf("%-34s %14.6g", p->vars[i].column, base->x[i]);
    if (have) printf(" %14.6g", bx[i]);
    printf("\n");
  }
  for (size_t k = 0; k < p->n_objectives; k++) {
    printf("%-34s %14.6g", p->objectives[k].column, base->eval.f[k]);
    if (have) printf(" %14.6g", be->f[k]);
    printf("%s\n", k == 0 ? "   (minimized)" : "   (Pareto axis)");
  }
  for (size_t j = 0; j < p->n_constraints; j++) {
    if (!lhd_constraint_estimated(&p->constraints[j])) continue; /* the time domain's */
    printf("%-34s %14.6g", p->constraints[j].column, base->eval.g[j]);
    if (have) printf(" %14.6g", be->g[j]);
    printf("   (<= 0 required)\n");
  }
  printf("%-34s %14s %14s\n", "feasible", base->feasible ? "yes" : "no", have ? "yes" : "-");
  static const char *const axis_labels[3] = {"1.4 A(8)x, m/s^2", "1.4 A(8)y, m/s^2",
                                              "A(8)z, m/s^2"};
  for (int a = 0; a < 3; a++) {
    printf("%-34s %14.4f", axis_labels[a], base->eval.a8_axis_m_s2[a]);
    if (have) printf(" %14.4f", be->a8_axis_m_s2[a]);
    printf("%s\n", a == (int)base->eval.a8_axis ? "   (governs the baseline)" : "");
  }
  if (have && base->eval.f[0] > 0)
    printf("\n%s: %.4g -> %.4g (%+.1f %%); A(8) set by %s, then by %s\n",
           p->objectives[0].column, base->eval.f[0], be->f[0],
           100.0 * (be->f[0] / base->eval.f[0] - 1.0), axis_names[base->eval.a8_axis],
           axis_names[be->a8_axis]);
  print_operators(p, &base->eval, be);
  for (size_t i = 0; have && i < p->n_vars; i++) {
    int side = lhd_design_at_bound(p, i, bx[i]);
    if (side)
      printf("note: %s is on its %s bound: the bound, not the physics, stops the search there\n",
             p->vars[i].column, side < 0 ? "lower" : "upper");
  }
  print_time_domain(res);
  if (p->n_objectives == 1) printf("one objective, no Pareto front; files in %s/\n", out_dir);
  else printf("Pareto front: %zu non-dominated designs; files in %s/\n", run->n_front, out_dir);
}

/* Designs the search could not evaluate, on stderr: how many, and why the first one failed
 * (history.csv has each one's status). */
static void report_failures(const lhd_optimize_run_result *run) {
  size_t failed = 0, first = 0;
  for (size_t i = 0; i < run->n_history; i++)
    if (run->history[i].eval.status && !failed++) first = i;
  if (failed)
    cli_error("optimize: %zu of %zu designs could not be evaluated (history.csv); the first, "
              "evaluation %zu: %s", failed, run->n_history, first + 1, run->history[first].reason);
}

/* A vehicle file with a design applied, so that modes, response and simulate take it like any
 * other; its source says what was set and by which run (`which`: "best", "polished"). */
static int write_design_vehicle(FILE *out, const results *res, const lhd_optimize_design *d,
                                const char *which) {
  const lhd_design_problem *p = &res->opt->problem;
  lhd_vehicle v;
  int status = lhd_design_apply(p, d->x, &v);
  if (status) return status;
  char source[LHD_NAME_MAX + 64];
  snprintf(source, sizeof source, "optimize: %s design of study %s", which, res->study->name);
  for (size_t i = 0; i < p->n_vars && !status; i++)
    if (!lhd_design_param_is_ensemble(p->vars[i].param))
      status = lhd_vehicle_param_set_source(&v, p->vars[i].param, source);
  char note[2048];
  int used = snprintf(note, sizeof note, "lhdopt optimize, study %s, %s design for %s:",
                      res->study->name, which, p->objectives[0].column);
  for (size_t i = 0; i < p->n_vars && used > 0 && (size_t)used < sizeof note; i++)
    used += snprintf(note + used, sizeof note - (size_t)used, "%s %s = %.6g", i ? "," : "",
                     p->vars[i].param, d->x[i]);
  if (!status) status = lhd_vehicle_yaml_write(out, &v, note);
  lhd_vehicle_free(&v);
  return status;
}

/* best-vehicle.yaml: the best front design (frequency domain). */
static int write_best_vehicle(FILE *out, const void *ctx) {
  const results *res = ctx;
  return write_design_vehicle(out, res, &res->run->front[res->run->best].design, "best");
}

/* polished-vehicle.yaml: the time-domain polish's result, which holds the constraints the
 * simulation judges where the best front design may not. */
static int write_polished_vehicle(FILE *out, const void *ctx) {
  const results *res = ctx;
  return write_design_vehicle(out, res, &res->run->td.polish_result, "polished");
}

int lhd_cmd_optimize(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  cli_study_args args;
  int parsed = cli_parse_study_args("optimize", argc, argv, usage_text, 1, &args);
  if (parsed >= 0) return parsed;
  const char *study_path = args.study_path, *out_dir = args.out_dir;
  lhd_diag message;
  char resolved[4096], default_out[LHD_NAME_MAX + 8];
  const char *path = cli_resolve_input(study_path, resolved, sizeof resolved);
  lhd_study st;
  lhd_optimization opt;
  int failed = lhd_study_file_load(path, &st, &message);
  if (!failed && (failed = lhd_optimization_file_load(path, &st, &opt, &message)))
    lhd_study_free(&st);
  if (failed) cli_error("%s", message.text);
  /* every rank reads the inputs; one that cannot (a file its node does not see) must not
     leave the others alone in the search: then all fail */
  if (lhd_parallel_any(failed)) {
    if (failed) return LHD_EXIT_FAILURE;
    cli_error("optimize: another rank of the MPI job cannot load %s (its message is not shown)",
              path);
    lhd_optimization_free(&opt);
    lhd_study_free(&st);
    return LHD_EXIT_FAILURE;
  }
  if (!out_dir) {
    snprintf(default_out, sizeof default_out, "out/%s", st.name);
    out_dir = default_out;
  }

  /* under MPI every rank runs the search and its share of the evaluations (docs/mpi.md);
     rank 0 alone shows progress and writes the files */
  int root = lhd_parallel_rank() == 0;
  cli_progress progress;
  lhd_optimize_run_options options = {
      .control = {.threads = (int)args.threads, .progress = root ? show_progress : NULL,
                  .progress_user = &progress, .stop = &interrupted},
      .override_seed = args.seed >= 0, .seed = (unsigned long)(args.seed >= 0 ? args.seed : 0)};
  lhd_optimize_run_result run;
  results res = {.study = &st, .opt = &opt, .run = &run};
  struct sigaction sa, old;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_interrupt;
  sigaction(SIGINT, &sa, &old);
  cli_progress_start(&progress);
  int status = lhd_optimize_run(&st, &opt, &options, &run, &message);
  cli_progress_end(&progress);
  sigaction(SIGINT, &old, NULL);
  int exit_code = LHD_EXIT_FAILURE;
  if (status) {
    cli_error("optimize: %s", lhd_diag_text(&message, status));
    goto done;
  }
  if (!root) { /* the result is rank 0's to write and its exit status the job's */
    exit_code = LHD_EXIT_OK;
    goto done;
  }
  report_failures(&run);
  /* the files replace the folder together, or not at all */
  lhd_output_dir *od;
  status = lhd_output_dir_begin(out_dir, &od);
  if (status) {
    cli_error("optimize: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  if (cli_stage_file(od, "optimize", "pareto.csv", write_pareto, &res) ||
      cli_stage_file(od, "optimize", "history.csv", write_history, &res) ||
      cli_stage_file(od, "optimize", "best.csv", write_best, &res) ||
      cli_stage_file(od, "optimize", "summary.json", write_summary, &res) ||
      (run.td.polished &&
       (cli_stage_file(od, "optimize", "polished.csv", write_polished, &res) ||
        cli_stage_file(od, "optimize", "polished-vehicle.yaml", write_polished_vehicle, &res))) ||
      (run.best < run.n_front &&
       cli_stage_file(od, "optimize", "best-vehicle.yaml", write_best_vehicle, &res))) {
    lhd_output_dir_abort(od);
    goto done;
  }
  if ((status = lhd_output_dir_commit(od))) {
    cli_error("optimize: cannot replace %s: %s", out_dir, lhd_atomic_file_strerror(status, errno));
    goto done;
  }

  print_report(&res, out_dir);
  exit_code = run.best < run.n_front ? LHD_EXIT_OK : LHD_EXIT_FAILURE;
  if (exit_code) cli_error("optimize: no feasible design found (see %s/history.csv)", out_dir);
  if (report && cli_report_after("optimize", out_dir)) exit_code = LHD_EXIT_FAILURE;
done:
  lhd_optimize_run_result_free(&run);
  lhd_optimization_free(&opt);
  lhd_study_free(&st);
  return exit_code;
}
