/* The optimize runner (studies/lhd_optimize_run.h) on the textbook quarter car, one scenario
 * on a white-velocity road, the suspension damper the one variable: objectives A(8) and 3
 * sigma suspension travel, constraint 3 sigma travel <= L. The travel's mean square has the
 * closed form W (ms + mu) / (2 c), W = 2 pi^2 Gd(n0) n0^2 v (Gobbi & Mastinu 2001), so the
 * limit is met from c_L = 9 W (ms + mu) / (2 L^2) up; A(8) rises with c above c_L (checked
 * here by a scan), so c_L is the constrained optimum. Every number the runner returns is also
 * compared with a direct evaluation of its design. */
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_optimize_run.h"
#include "lhd_road.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

static const double MS = 250, MU = 35, C_BASE = 1000; /* quarter-car.yaml */
static const double C_LIMIT = 800;  /* the damping at which the travel limit is met */
static const double TOL = 1e-6;     /* the optimizer's default feasibility tolerance */

/* W of the white-velocity road: class C (Gd(n0) = 256e-6 m^3) at 36 km/h. */
static double W_road(void) {
  return 2 * LHD_PI * LHD_PI * 256e-6 * LHD_ROAD_N0 * LHD_ROAD_N0 * 10.0;
}

/* 3 sigma travel limit met exactly at damping c. */
static double travel_limit(double c) { return 3 * sqrt(W_road() * (MS + MU) / (2 * c)); }

typedef struct {
  lhd_study study;
  lhd_optimization opt;
} loaded;

/* The quarter-car study with `extra_scenario` (a YAML flow mapping, or NULL) and the optimizer
 * line `optimizer`. */
static void load(loaded *l, const char *extra_scenario, const char *optimizer) {
  char text[4096], vehicle[1024];
  snprintf(text, sizeof text,
           "name: qc-optimize\n"
           "vehicle: %s\n"
           "ensemble:\n"
           "  road_model: {n_min: 1.0e-5}\n"
           "  scenarios:\n"
           "    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: 8}\n"
           "%s%s%s"
           "design:\n"
           "  - {param: suspension.cz, lower: 100, upper: 10000}\n"
           "objectives:\n"
           "  - a8\n"
           "  - {metric: travel, connection: suspension, sigma: 3}\n"
           "constraints:\n"
           "  - {name: travel, type: travel, connection: suspension, sigma: 3, limit: %.17g}\n"
           "%s\n",
           bundled_vehicle("quarter-car.yaml", vehicle, sizeof vehicle),
           extra_scenario ? "    - " : "", extra_scenario ? extra_scenario : "",
           extra_scenario ? "\n" : "", travel_limit(C_LIMIT), optimizer);
  assert_non_null(write_text_file("study.yaml", text));
  lhd_diag diag;
  int status = lhd_study_file_load("study.yaml", &l->study, &diag);
  if (!status) status = lhd_optimization_file_load("study.yaml", &l->study, &l->opt, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
}

static const char *const OPTIMIZER =
    "optimizer: {algorithm: slsqp, starts: 2, seed: 7, max_evaluations: 100, pareto_points: 5}";

static void run(const loaded *l, const lhd_optimize_run_options *options,
                lhd_optimize_run_result *out) {
  lhd_diag diag;
  int status = lhd_optimize_run(&l->study, &l->opt, options, out, &diag);
  if (status) print_error("%s\n", lhd_diag_text(&diag, status));
  assert_int_equal(status, LHD_OK);
}

static int feasible(const lhd_design_eval *e, size_t n_constraints) {
  if (e->status) return 0;
  for (size_t j = 0; j < n_constraints; j++)
    if (e->g[j] > TOL * e->g_scale[j]) return 0;
  return 1;
}

/* A design's evaluation in the result against a direct one of the same x. */
static void assert_same_eval(const lhd_design_problem *p, const double *x,
                             const lhd_design_eval *got) {
  lhd_design_eval e;
  assert_int_equal(lhd_design_evaluate(p, x, &e, NULL, NULL), got->status);
  if (got->status) return;
  for (int k = 0; k < 2; k++) assert_close(got->f[k], e.f[k], 1e-13);
  for (size_t j = 0; j < p->n_constraints; j++) assert_close_abs(got->g[j], e.g[j], 1e-15);
}

static void test_constrained_optimum(void **state) {
  (void)state;
  loaded l;
  load(&l, NULL, OPTIMIZER);
  const lhd_design_problem *p = &l.opt.problem;
  /* premise: A(8) rises with c from c_L to the upper bound, so c_L is the optimum */
  double prev = -1;
  for (int i = 0; i <= 20; i++) {
    double c = C_LIMIT * pow(10000 / C_LIMIT, i / 20.0);
    lhd_design_eval e;
    assert_int_equal(lhd_design_evaluate(p, &c, &e, NULL, NULL), LHD_OK);
    assert_true(e.f[0] > prev);
    prev = e.f[0];
  }
  lhd_optimize_run_result r;
  lhd_optimize_run_options options = {.control = {.threads = 1}};
  run(&l, &options, &r);
  assert_false(r.interrupted);
  assert_int_equal(r.seed, 7);

  /* baseline: the machine as built, evaluated as a direct evaluation does */
  assert_true(r.baseline.x[0] == C_BASE);
  assert_same_eval(p, NULL, &r.baseline.eval);
  assert_true(r.baseline.feasible); /* 3 sigma travel at c = 1000 is below the limit */
  lhd_design_eval be;
  lhd_ensemble_result bs;
  assert_int_equal(lhd_design_evaluate(p, NULL, &be, &bs, NULL), LHD_OK);
  assert_int_equal(r.baseline_scenarios.n_scenarios, 1);
  for (int a = 0; a < 3; a++)
    assert_close_abs(r.baseline_scenarios.aw_m_s2[0][a], bs.aw_m_s2[0][a], 1e-15);
  lhd_ensemble_result_free(&bs);

  /* the best design: on the closed-form optimum, feasible, better than the baseline, and its
   * numbers those of a direct evaluation */
  assert_true(r.n_front >= 2);
  assert_true(r.best < r.n_front);
  const lhd_optimize_design *best = &r.front[r.best].design;
  print_message("best c = %.9g N s/m (closed form %.9g), A(8) %.6g -> %.6g, %zu evaluations\n",
                best->x[0], C_LIMIT, r.baseline.eval.f[0], best->eval.f[0], r.n_history);
  assert_close(best->x[0], C_LIMIT, 1e-4);
  assert_same_eval(p, best->x, &best->eval);
  assert_true(feasible(&best->eval, p->n_constraints));
  assert_true(best->feasible);
  assert_true(best->eval.f[0] < r.baseline.eval.f[0]);
  lhd_ensemble_result es;
  lhd_design_eval ee;
  assert_int_equal(lhd_design_evaluate(p, best->x, &ee, &es, NULL), LHD_OK);
  assert_int_equal(r.best_scenarios.n_scenarios, 1);
  for (int a = 0; a < 3; a++)
    assert_close_abs(r.best_scenarios.aw_m_s2[0][a], es.aw_m_s2[0][a], 1e-15);
  assert_int_equal(r.best_scenarios.n_outputs, es.n_outputs);
  for (size_t o = 0; o < es.n_outputs; o++)
    assert_close_abs(r.best_scenarios.output_rms[o], es.output_rms[o], 1e-15);
  lhd_ensemble_result_free(&es);

  /* the front: feasible, non-dominated pairwise, by increasing travel, the best its lowest
   * A(8); each point's numbers those of a direct evaluation */
  size_t spent = 0;
  for (size_t i = 0; i < r.n_front; i++) {
    const lhd_optimize_design *d = &r.front[i].design;
    assert_same_eval(p, d->x, &d->eval);
    assert_true(d->feasible && feasible(&d->eval, p->n_constraints));
    assert_true(d->x[0] >= 100 * (1 - 1e-12) && d->x[0] <= 10000 * (1 + 1e-12));
    assert_true(d->eval.f[0] >= best->eval.f[0]);
    if (i + 1 < r.n_front) assert_true(d->eval.f[1] < r.front[i + 1].design.eval.f[1]);
    for (size_t j = 0; j < r.n_front; j++) {
      const lhd_design_eval *o = &r.front[j].design.eval;
      if (i != j) assert_false(o->f[0] <= d->eval.f[0] && o->f[1] <= d->eval.f[1]);
    }
    spent += r.front[i].point.evaluations;
  }
  /* min travel: the largest damping */
  assert_close(r.front[0].design.x[0], 10000, 1e-6);

  /* history: every evaluation, the first the baseline (the first start), in run order */
  assert_true(r.n_history >= spent);
  assert_close(r.history[0].x[0], C_BASE, 1e-14);
  for (size_t i = 0; i < r.n_history; i++) {
    assert_int_equal(r.history[i].eval.status, LHD_OK);
    assert_null(r.history[i].reason);
    if (i) assert_true(r.history[i].run >= r.history[i - 1].run);
  }
  for (size_t i = 0; i < r.n_history; i += r.n_history / 7 + 1)
    assert_same_eval(p, r.history[i].x, &r.history[i].eval);
  lhd_optimize_run_result_free(&r);
  assert_null(r.history);
  lhd_optimize_run_result_free(&r); /* freeing twice, and NULL, are safe */
  lhd_optimize_run_result_free(NULL);
  lhd_study_free(&l.study);
}

/* Two scenarios, so two threads share them out: the same history and front either way. */
static void test_threads_identical(void **state) {
  (void)state;
  loaded l;
  load(&l, "{name: d20, load_case: empty, road: D, speed_kmh: 20, hours: 2}", OPTIMIZER);
  lhd_optimize_run_result r1, r2;
  lhd_optimize_run_options options = {.control = {.threads = 1}};
  run(&l, &options, &r1);
  options.control.threads = 2;
  run(&l, &options, &r2);
  assert_int_equal(r1.n_history, r2.n_history);
  for (size_t i = 0; i < r1.n_history; i++) {
    assert_int_equal(r1.history[i].run, r2.history[i].run);
    assert_memory_equal(r1.history[i].x, r2.history[i].x, sizeof r1.history[i].x);
    assert_memory_equal(&r1.history[i].eval, &r2.history[i].eval, sizeof r1.history[i].eval);
  }
  assert_int_equal(r1.n_front, r2.n_front);
  assert_int_equal(r1.best, r2.best);
  for (size_t i = 0; i < r1.n_front; i++)
    assert_memory_equal(&r1.front[i].design, &r2.front[i].design, sizeof r1.front[i].design);
  lhd_optimize_run_result_free(&r1);
  lhd_optimize_run_result_free(&r2);
  lhd_study_free(&l.study);
}

typedef struct {
  size_t calls;
  size_t stop_after;              /* set the stop flag at this call (0: never) */
  volatile sig_atomic_t *stop;
  char first[256];
} progress_log;

static void on_progress(void *user, const char *message) {
  progress_log *log = user;
  if (!log->calls) snprintf(log->first, sizeof log->first, "%s", message);
  if (++log->calls == log->stop_after) *log->stop = 1;
}

/* Progress once per evaluation; a stop flag set before the run, or during it (as Ctrl-C does),
 * ends it early with what it has; the seed option replaces the study's. */
static void test_progress_stop_and_seed(void **state) {
  (void)state;
  loaded l;
  load(&l, NULL, OPTIMIZER);
  volatile sig_atomic_t stop = 0;
  progress_log log = {.stop = &stop};
  lhd_optimize_run_options options = {
      .control = {.threads = 1, .progress = on_progress, .progress_user = &log, .stop = &stop}};
  lhd_optimize_run_result full, r;
  run(&l, &options, &full);
  assert_false(full.interrupted);
  assert_int_equal(log.calls, full.n_history);
  /* "run 1 of 7" - pareto_points + 2 runs at most */
  assert_memory_equal(log.first, "run 1 of 7, 1 evaluations, ", 27);
  assert_non_null(strstr(log.first, ", best feasible a8_m_per_s2 "));

  stop = 1;
  run(&l, &options, &r);
  assert_true(r.interrupted);
  assert_true(r.n_history < full.n_history / 4);
  lhd_optimize_run_result_free(&r);

  stop = 0;
  log = (progress_log){.stop = &stop, .stop_after = 20};
  run(&l, &options, &r);
  assert_true(r.interrupted);
  assert_true(r.n_history >= 20 && r.n_history < full.n_history);
  for (size_t i = 0; i < 20; i++)
    assert_memory_equal(r.history[i].x, full.history[i].x, sizeof r.history[i].x);
  lhd_optimize_run_result_free(&r);

  /* another seed: other random start points (the second start), the same baseline start */
  stop = 0;
  log = (progress_log){.stop = &stop};
  options.override_seed = 1;
  options.seed = 11;
  run(&l, &options, &r);
  assert_int_equal(r.seed, 11);
  assert_true(r.history[0].x[0] == full.history[0].x[0]);
  int differs = r.n_history != full.n_history;
  for (size_t i = 0; !differs && i < r.n_history; i++)
    differs = r.history[i].x[0] != full.history[i].x[0];
  assert_true(differs);
  lhd_optimize_run_result_free(&r);
  lhd_optimize_run_result_free(&full);
  lhd_study_free(&l.study);
}

/* A scenario that cannot be evaluated (the covariance path takes waviness 2 only): the run
 * fails and says which scenario; nothing is returned. */
static void test_baseline_failure_names_scenario(void **state) {
  (void)state;
  loaded l;
  load(&l, "{name: wavy, load_case: empty, road: {class: C, waviness: 2.5}, speed_kmh: 20, "
           "hours: 1}",
       OPTIMIZER);
  lhd_design_eval e;
  lhd_diag direct;
  int expect = lhd_design_evaluate(&l.opt.problem, NULL, &e, NULL, &direct);
  assert_true(expect < 0);
  lhd_optimize_run_result r;
  lhd_diag diag;
  assert_int_equal(lhd_optimize_run(&l.study, &l.opt, NULL, &r, &diag), expect);
  print_message("%s\n", diag.text);
  assert_non_null(strstr(diag.text, "the baseline design cannot be evaluated: "));
  assert_non_null(strstr(diag.text, "scenario wavy: "));
  assert_non_null(strstr(diag.text, direct.text));
  assert_null(r.history);
  assert_int_equal(r.n_history, 0);
  assert_int_equal(r.baseline_scenarios.n_scenarios, 0);
  lhd_study_free(&l.study);
}

/* Designs that cannot be evaluated during the search: the travel falls with a softer
 * suspension spring, so its minimization (the front's other end) goes down to kz = 0 (linear
 * scale), where nothing holds the sprung mass up.
 * They are in the history with their status and the reason a direct evaluation gives, naming
 * the scenario; the search goes on around them. */
static void test_failed_designs_in_history(void **state) {
  (void)state;
  loaded l;
  /* finite differences: their probes step onto kz = 0, the singular designs this test needs */
  load(&l, NULL,
       "optimizer: {algorithm: slsqp, starts: 4, seed: 3, max_evaluations: 40, pareto_points: 2,"
       " gradient: finite_difference}");
  lhd_design_variable *v = &l.opt.problem.vars[0];
  snprintf(v->param, sizeof v->param, "suspension.kz");
  v->scale = LHD_SCALE_LINEAR;
  v->lower = 0;
  v->upper = 30000;
  lhd_design_problem_name_columns(&l.opt.problem);
  lhd_optimize_run_result r;
  lhd_optimize_run_options options = {.control = {.threads = 1}};
  run(&l, &options, &r);
  size_t failed = 0;
  const char *example = "-";
  for (size_t i = 0; i < r.n_history; i++) {
    const lhd_optimize_history_row *row = &r.history[i];
    lhd_design_eval e;
    lhd_diag direct;
    int status = lhd_design_evaluate(&l.opt.problem, row->x, &e, NULL, &direct);
    assert_int_equal(row->eval.status, status);
    if (!status) {
      assert_null(row->reason);
      continue;
    }
    if (!failed++) example = row->reason;
    assert_true(row->x[0] < 1.0); /* no spring: the sprung mass is not restrained */
    assert_non_null(row->reason);
    assert_string_equal(row->reason, direct.text);
    assert_memory_equal(row->reason, "scenario c36: ", 14);
  }
  print_message("%zu of %zu evaluations failed, e.g. %s\n", failed, r.n_history, example);
  assert_true(failed > 0);
  /* the best design is a stable one, better than the baseline */
  assert_true(r.best < r.n_front);
  assert_true(r.front[r.best].design.x[0] > 0);
  assert_true(r.front[r.best].design.eval.f[0] <= r.baseline.eval.f[0]);
  lhd_optimize_run_result_free(&r);
  lhd_study_free(&l.study);
}

static void test_bad_arguments(void **state) {
  (void)state;
  loaded l, other;
  load(&l, NULL, OPTIMIZER);
  load(&other, NULL, OPTIMIZER);
  lhd_optimize_run_result r;
  memset(&r, 0xff, sizeof r);
  assert_int_equal(lhd_optimize_run(NULL, &l.opt, NULL, &r, NULL), LHD_EINVAL);
  assert_null(r.history); /* zeroed on entry */
  assert_int_equal(lhd_optimize_run(&l.study, NULL, NULL, &r, NULL), LHD_EINVAL);
  assert_int_equal(lhd_optimize_run(&l.study, &l.opt, NULL, NULL, NULL), LHD_EINVAL);
  lhd_diag diag;
  assert_int_equal(lhd_optimize_run(&l.study, &other.opt, NULL, &r, &diag), LHD_EINVAL);
  assert_true(diag.text[0] != '\0');
  lhd_study_free(&l.study);
  lhd_study_free(&other.study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_constrained_optimum),
      cmocka_unit_test(test_threads_identical),
      cmocka_unit_test(test_progress_stop_and_seed),
      cmocka_unit_test(test_baseline_failure_names_scenario),
      cmocka_unit_test(test_failed_designs_in_history),
      cmocka_unit_test(test_bad_arguments),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
