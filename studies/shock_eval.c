/* The time-domain evaluation of designs (lhd_shock_eval.h). */
#include "lhd_shock_eval.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_iso2631_5.h"
#include "lhd_operator.h"
#include "lhd_parallel.h"
#include "lhd_simulate_run.h"
#include "lhd_wbv.h"

/* What one run hands to the aggregation. */
typedef struct {
  int status;
  lhd_diag reason;
  double duration_s;                     /* simulated time of the samples, s */
  double aw_m_s2[3], vdv_m_s175[3], mtvv_m_s2[3];
  double dz_m_s2, dose_s;                /* ISO 2631-5 Dz of the run and its t_m */
  size_t impacts;                        /* all stops */
  size_t stop_impacts[LHD_SHOCK_STOPS_MAX];
  double mz_mpa_per_m_s2;                /* Sd / Dzd of the default person */
} run_outcome;

/* A run's outcome as a record of lhd_parallel_map (its status and reason travel beside): the
 * duration, the 3 per-axis metrics of 3 axes, Dz, its t_m, m_z, the impacts, those per stop. */
#define OUTCOME_VALUES (14 + LHD_SHOCK_STOPS_MAX)

static void outcome_to_record(const run_outcome *o, double *v) {
  v[0] = o->duration_s;
  for (int a = 0; a < 3; a++) {
    v[1 + a] = o->aw_m_s2[a];
    v[4 + a] = o->vdv_m_s175[a];
    v[7 + a] = o->mtvv_m_s2[a];
  }
  v[10] = o->dz_m_s2;
  v[11] = o->dose_s;
  v[12] = o->mz_mpa_per_m_s2;
  v[13] = (double)o->impacts;
  for (size_t e = 0; e < LHD_SHOCK_STOPS_MAX; e++) v[14 + e] = (double)o->stop_impacts[e];
}

static void outcome_of_record(const double *v, int status, const char *reason, run_outcome *o) {
  memset(o, 0, sizeof *o);
  o->status = status;
  if (status) {
    lhd_diag_set(&o->reason, "%s", reason ? reason : "");
    return;
  }
  o->duration_s = v[0];
  for (int a = 0; a < 3; a++) {
    o->aw_m_s2[a] = v[1 + a];
    o->vdv_m_s175[a] = v[4 + a];
    o->mtvv_m_s2[a] = v[7 + a];
  }
  o->dz_m_s2 = v[10];
  o->dose_s = v[11];
  o->mz_mpa_per_m_s2 = v[12];
  o->impacts = (size_t)v[13];
  for (size_t e = 0; e < LHD_SHOCK_STOPS_MAX; e++) o->stop_impacts[e] = (size_t)v[14 + e];
}

/* The vehicle of one run: design x applied, the operator of kg seated (0: as written), the
 * scenario's overrides applied. */
static int run_vehicle(const lhd_design_problem *p, const double *x, double kg,
                       const lhd_scenario *sc, lhd_vehicle *out, lhd_diag *diag) {
  lhd_vehicle designed, seated;
  int status = lhd_design_apply(p, x, &designed);
  if (status) {
    lhd_diag_set(diag, "cannot apply the design to the vehicle: %s", lhd_strerror(status));
    return status;
  }
  status = kg > 0 ? lhd_operator_fit(&designed, kg, p->air_suspension, &seated, diag)
                  : lhd_vehicle_copy(&designed, &seated);
  lhd_vehicle_free(&designed);
  if (status) return status;
  status = lhd_scenario_vehicle(&seated, sc, out, diag);
  lhd_vehicle_free(&seated);
  return status;
}

/* One run: design x, operator kg, scenario s of `scenarios` (the design's study-level
 * parameters applied), the seed. */
static void simulate_one(const lhd_study *study, const lhd_time_domain *td,
                         const lhd_design_problem *p, const double *x, double kg,
                         const lhd_scenario *scenarios, size_t s, uint64_t seed,
                         const volatile sig_atomic_t *stop, run_outcome *o) {
  memset(o, 0, sizeof *o);
  lhd_study st = *study; /* shallow: the run's vehicle and scenarios, read only */
  lhd_diag why = {0};
  memset(&st.vehicle, 0, sizeof st.vehicle); /* never the study's own, which is not ours to free */
  o->status = run_vehicle(p, x, kg, &scenarios[s], &st.vehicle, &why);
  st.ensemble.scenarios = (lhd_scenario *)scenarios;
  lhd_simulate_run_setup setup;
  lhd_simulate_run_result r;
  memset(&setup, 0, sizeof setup);
  memset(&r, 0, sizeof r);
  lhd_simulate_run_options options = {.scenario = s, .duration_s = td->duration_s,
                                      .override_seed = 1, .seed = seed};
  lhd_run_control control = {.stop = stop};
  if (!o->status)
    o->status = lhd_simulate_run_prepare(&st, &td->simulation, &options, &setup, &why);
  if (!o->status) o->status = lhd_simulate_run_execute(&setup, &control, NULL, NULL, &r, &why);
  if (!o->status) {
    o->duration_s = r.sim.duration_s;
    for (int a = 0; a < 3; a++) {
      o->aw_m_s2[a] = r.sim.axis[a].weighted_rms_m_s2;
      o->vdv_m_s175[a] = r.sim.axis[a].vdv_m_s175;
      o->mtvv_m_s2[a] = r.sim.axis[a].mtvv_m_s2;
    }
    o->dz_m_s2 = r.dose_z.dz_m_s2;
    o->dose_s = r.dose_z.duration_s;
    o->impacts = r.sim.end_stop_impacts;
    for (size_t e = 0; e < setup.config.n_end_stops && e < LHD_SHOCK_STOPS_MAX; e++)
      o->stop_impacts[e] = r.stop_impacts[e];
    o->mz_mpa_per_m_s2 = r.iso2631_5.mz_mpa_per_m_s2;
  } else {
    o->reason = why;
  }
  lhd_simulate_run_result_free(&r);
  lhd_simulate_run_setup_free(&setup);
  lhd_vehicle_free(&st.vehicle);
}

/* The day of one operator from its runs o[s * n_seeds + k] (the section's scenarios in order,
 * each with every seed) into m; the worst over the operators is folded in by the caller. */
static int aggregate_operator(const lhd_study *study, const lhd_time_domain *td,
                              const lhd_design_problem *p, const lhd_scenario *scenarios,
                              const run_outcome *o, lhd_shock_metrics *m) {
  size_t n = td->n_scenarios * td->n_seeds;
  lhd_wbv_phase phases[LHD_SHOCK_SCENARIOS_MAX * LHD_SHOCK_SEEDS_MAX];
  lhd_iso2631_5_task tasks[LHD_SHOCK_SCENARIOS_MAX * LHD_SHOCK_SEEDS_MAX];
  size_t n_tasks = 0;
  memset(phases, 0, sizeof phases);
  memset(m, 0, sizeof *m);
  for (size_t i = 0; i < n; i++) {
    const lhd_scenario *sc = &scenarios[td->scenarios[i / td->n_seeds]];
    double share_s = 3600.0 * sc->hours / (double)td->n_seeds;
    phases[i] = (lhd_wbv_phase){.duration_s = share_s, .measured_s = o[i].duration_s};
    for (int a = 0; a < 3; a++) {
      phases[i].aw_m_s2[a] = o[i].aw_m_s2[a];
      phases[i].vdv_m_s175[a] = o[i].vdv_m_s175[a];
      if (isfinite(o[i].mtvv_m_s2[a]))
        m->mtvv_m_s2 = fmax(m->mtvv_m_s2, lhd_wbv_health_k[a] * o[i].mtvv_m_s2[a]);
    }
    if (o[i].dose_s > 0)
      tasks[n_tasks++] = (lhd_iso2631_5_task){o[i].dz_m_s2, o[i].dose_s, share_s};
    double per_s = share_s / o[i].duration_s; /* a count over the run, scaled to the share */
    m->impacts_per_day += per_s * (double)o[i].impacts;
    for (size_t e = 0; e < td->simulation.n_end_stops; e++) {
      double day = per_s * (double)o[i].stop_impacts[e];
      m->stop_impacts_per_day[e] += day;
      const lhd_simulate_end_stop *stop = &td->simulation.end_stops[e];
      for (size_t j = 0; j < p->n_constraints; j++) {
        const lhd_constraint *c = &p->constraints[j];
        if (c->kind == LHD_CONSTRAINT_END_STOP_IMPACTS && stop->axis == c->direction &&
            !strcmp(study->vehicle.connections[stop->connection].param, c->target))
          m->constraint_per_day[j] += day;
      }
    }
  }
  lhd_wbv_exposure exposure;
  int status = lhd_wbv_exposure_compute(phases, n, lhd_wbv_health_k, &exposure);
  if (status) return status;
  m->a8_m_s2 = exposure.a8_m_s2;
  m->vdv8_m_s175 = exposure.vdv_m_s175;
  if (n_tasks && (status = lhd_iso2631_5_daily_dose(tasks, n_tasks, &m->dzd_m_s2))) return status;
  m->sd_mpa = o[0].mz_mpa_per_m_s2 * m->dzd_m_s2;
  m->runs = n;
  return LHD_OK;
}

/* Fold operator j's day into the design's: each metric the worst over the operators. */
static void worst_of(const lhd_shock_metrics *e, size_t j, lhd_shock_metrics *out) {
  if (j == 0) {
    *out = *e;
    return;
  }
  out->a8_m_s2 = fmax(out->a8_m_s2, e->a8_m_s2);
  out->vdv8_m_s175 = fmax(out->vdv8_m_s175, e->vdv8_m_s175);
  out->mtvv_m_s2 = fmax(out->mtvv_m_s2, e->mtvv_m_s2);
  out->dzd_m_s2 = fmax(out->dzd_m_s2, e->dzd_m_s2);
  out->sd_mpa = fmax(out->sd_mpa, e->sd_mpa);
  out->impacts_per_day = fmax(out->impacts_per_day, e->impacts_per_day);
  for (size_t k = 0; k < LHD_SHOCK_STOPS_MAX; k++)
    out->stop_impacts_per_day[k] = fmax(out->stop_impacts_per_day[k], e->stop_impacts_per_day[k]);
  for (size_t k = 0; k < LHD_OPT_MAX_CONSTRAINTS; k++)
    out->constraint_per_day[k] = fmax(out->constraint_per_day[k], e->constraint_per_day[k]);
  out->runs += e->runs;
}

/* The runs of lhd_shock_evaluate: run i is design i / per_design, operator (i % per_design) /
 * per_op, scenario and seed i % per_op. */
typedef struct {
  const lhd_study *study;
  const lhd_time_domain *td;
  const lhd_design_problem *p;
  const double *const *x;
  lhd_scenario **scenarios;  /* [design] its scenarios, NULL: the ensemble's own */
  const int *scenario_status; /* [design] nonzero: its runs are skipped */
  size_t per_design, per_op;
  const volatile sig_atomic_t *stop;
} run_job;

static int run_task(void *user, size_t i, double *values, lhd_diag *why) {
  const run_job *job = user;
  const lhd_design_problem *p = job->p;
  const lhd_operator_population *pop = &p->ensemble->operators;
  const lhd_time_domain *td = job->td;
  size_t d = i / job->per_design, j = (i % job->per_design) / job->per_op, r = i % job->per_op;
  const lhd_scenario *sc = job->scenarios[d] ? job->scenarios[d] : p->ensemble->scenarios;
  double kg = pop->n ? pop->operators[j].mass_kg : 0.0;
  run_outcome o;
  simulate_one(job->study, td, p, job->x[d], kg, sc, td->scenarios[r / td->n_seeds],
               td->seeds[r % td->n_seeds], job->stop, &o);
  outcome_to_record(&o, values);
  if (o.status) *why = o.reason;
  return o.status;
}

/* Every run's outcome into o[n_runs] (through lhd_parallel_map: shared among the ranks of an
 * MPI job, over `threads` OpenMP threads in each); a run the stop flag left out fails with
 * LHD_EINTERRUPTED. Errors: LHD_ENOMEM, LHD_EIO (MPI). */
static int map_runs(const run_job *job, size_t n_runs, int threads, run_outcome *o) {
  size_t alloc = n_runs ? n_runs : 1;
  unsigned char *skip = calloc(alloc, 1);
  int *status = malloc(alloc * sizeof *status);
  double *values = calloc(alloc * OUTCOME_VALUES, sizeof *values);
  char **reason = calloc(alloc, sizeof *reason);
  /* out of memory on one rank is agreed, so that none is left alone in the map */
  int result = lhd_parallel_any(!skip || !status || !values || !reason) ? LHD_ENOMEM : LHD_OK;
  for (size_t i = 0; !result && i < n_runs; i++) {
    skip[i] = job->scenario_status[i / job->per_design] != 0;
    status[i] = LHD_EINTERRUPTED;
  }
  lhd_parallel_map_spec spec = {.n = n_runs, .n_values = OUTCOME_VALUES, .skip = skip,
                                .threads = threads, .task = run_task, .user = (void *)job,
                                .stop = job->stop};
  if (!result) result = lhd_parallel_map(&spec, status, values, reason);
  if (result == LHD_EINTERRUPTED) result = LHD_OK; /* its runs are marked */
  for (size_t i = 0; !result && i < n_runs; i++)
    if (!skip[i]) outcome_of_record(values + i * OUTCOME_VALUES, status[i], reason[i], &o[i]);
  for (size_t i = 0; reason && i < n_runs; i++) free(reason[i]);
  free(skip);
  free(status);
  free(values);
  free(reason);
  return result;
}

static void free_scenarios(lhd_scenario **scenarios, size_t n) {
  for (size_t d = 0; d < n; d++) free(scenarios[d]);
  free(scenarios);
}

int lhd_shock_evaluate(const lhd_study *study, const lhd_time_domain *td,
                       const lhd_design_problem *p, const double *const *x, size_t n,
                       const lhd_run_control *control, lhd_shock_metrics *out) {
  if (!study || !td || !td->present || !p || !x || !out || !td->n_scenarios || !td->n_seeds)
    return LHD_EINVAL;
  const lhd_operator_population *pop = &p->ensemble->operators;
  size_t n_ops = pop->n ? pop->n : 1, per_op = td->n_scenarios * td->n_seeds;
  size_t per_design = n_ops * per_op, n_runs = n * per_design;
  run_outcome *o = calloc(n_runs ? n_runs : 1, sizeof *o);
  lhd_scenario **scenarios = calloc(n ? n : 1, sizeof *scenarios);
  int *scenario_status = calloc(n ? n : 1, sizeof *scenario_status);
  if (lhd_parallel_any(!o || !scenarios || !scenario_status)) { /* agreed: see map_runs */
    free(o);
    free(scenarios);
    free(scenario_status);
    return LHD_ENOMEM;
  }
  /* each design's scenarios with its study-level parameters (NULL: the ensemble's own) */
  int out_of_memory = 0;
  for (size_t d = 0; d < n; d++) {
    scenario_status[d] = lhd_design_apply_ensemble(p, x[d], &scenarios[d]);
    out_of_memory |= scenario_status[d] == LHD_ENOMEM;
  }
  /* the runs skipped must be the same on every rank */
  if (lhd_parallel_any(out_of_memory)) {
    free_scenarios(scenarios, n);
    free(scenario_status);
    free(o);
    return LHD_ENOMEM;
  }
  run_job job = {study, td, p, x, scenarios, scenario_status, per_design, per_op,
                 control ? control->stop : NULL};
  int mapped = map_runs(&job, n_runs, control ? control->threads : 0, o);
  if (mapped) {
    free_scenarios(scenarios, n);
    free(scenario_status);
    free(o);
    return mapped;
  }
  for (size_t d = 0; d < n; d++) {
    lhd_shock_metrics *m = &out[d];
    memset(m, 0, sizeof *m);
    if ((m->status = scenario_status[d])) {
      lhd_diag_set(&m->reason, "cannot apply the design's study-level parameters: %s",
                   lhd_strerror(m->status));
      continue;
    }
    const lhd_scenario *sc = scenarios[d] ? scenarios[d] : p->ensemble->scenarios;
    for (size_t j = 0; j < n_ops && !m->status; j++) {
      const run_outcome *oj = &o[d * per_design + j * per_op];
      for (size_t r = 0; r < per_op && !m->status; r++) {
        if (!(m->status = oj[r].status)) continue;
        char who[LHD_NAME_MAX + 48] = "";
        if (pop->n) snprintf(who, sizeof who, "operator of %g kg, ", pop->operators[j].mass_kg);
        /* the runner's reason names the scenario */
        lhd_diag_set(&m->reason, "%sseed %llu: %s", who,
                     (unsigned long long)td->seeds[r % td->n_seeds],
                     lhd_diag_text(&oj[r].reason, oj[r].status));
      }
      lhd_shock_metrics e;
      if (!m->status && (m->status = aggregate_operator(study, td, p, sc, oj, &e)))
        lhd_diag_set(&m->reason, "cannot aggregate the runs: %s", lhd_strerror(m->status));
      if (!m->status) worst_of(&e, j, m);
    }
    if (m->status) { /* a failed design carries its reason only */
      lhd_diag reason = m->reason;
      int status = m->status;
      memset(m, 0, sizeof *m);
      m->status = status;
      m->reason = reason;
    }
    m->runs = per_design; /* simulated, whether they succeeded or not */
  }
  free_scenarios(scenarios, n);
  free(scenario_status);
  free(o);
  return LHD_OK;
}

int lhd_shock_objective(const lhd_metric *m, const lhd_shock_metrics *s, double *value) {
  if (!m || !s || !value) return LHD_EINVAL;
  switch (m->kind) {
  case LHD_METRIC_A8: *value = s->a8_m_s2; return LHD_OK;
  case LHD_METRIC_VDV8: *value = s->vdv8_m_s175; return LHD_OK;
  default: return LHD_EINVAL;
  }
}

int lhd_shock_judges(const lhd_constraint *c) {
  return c && (c->kind == LHD_CONSTRAINT_END_STOP_IMPACTS || c->kind == LHD_CONSTRAINT_VDV8 ||
               !lhd_constraint_estimated(c));
}

int lhd_shock_constraint_value(const lhd_design_problem *p, size_t j, const lhd_shock_metrics *s,
                               double *value) {
  if (!p || !s || !value || j >= p->n_constraints) return LHD_EINVAL;
  switch (p->constraints[j].kind) {
  case LHD_CONSTRAINT_END_STOP_IMPACTS: *value = s->constraint_per_day[j]; return LHD_OK;
  case LHD_CONSTRAINT_VDV8: *value = s->vdv8_m_s175; return LHD_OK;
  case LHD_CONSTRAINT_MTVV: *value = s->mtvv_m_s2; return LHD_OK;
  case LHD_CONSTRAINT_DZD: *value = s->dzd_m_s2; return LHD_OK;
  case LHD_CONSTRAINT_SD: *value = s->sd_mpa; return LHD_OK;
  default: return LHD_EINVAL;
  }
}

double lhd_shock_violation(const lhd_design_problem *p, const lhd_shock_metrics *s) {
  double worst = -INFINITY, value;
  for (size_t j = 0; j < p->n_constraints; j++) {
    const lhd_constraint *c = &p->constraints[j];
    if (lhd_shock_constraint_value(p, j, s, &value)) continue;
    if (c->kind == LHD_CONSTRAINT_END_STOP_IMPACTS)
      worst = fmax(worst, (value - c->impacts_per_day) / fmax(c->impacts_per_day, 1.0));
    else
      worst = fmax(worst, (value - c->limit) / c->limit);
  }
  return worst;
}

void lhd_time_domain_free(lhd_time_domain *td) {
  if (!td) return;
  lhd_simulation_file_free(&td->simulation);
  memset(td, 0, sizeof *td);
}
