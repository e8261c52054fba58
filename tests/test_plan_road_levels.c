/* A road.class_offset sweep in a plan (studies/lhd_plan_run.h) evaluated as road levels: the
 * designs of a plan that differ only in the offset take one road-level evaluation
 * (lhd_design_evaluate_road_levels), against a separate lhd_design_evaluate of every design:
 *  - one-at-a-time sweeps on the default study (its operator population, every constraint kind
 *    it has, tyre lift-off, end-stop impacts and VDV added) and on the quarter car: every value
 *    of every design within 1e-12 relative of the separate evaluation, statuses alike;
 *  - the solves counted: the offset sweep costs what one design costs;
 *  - 1 and 2 threads bit for bit; a journal holding part of a sweep (all but one member, or
 *    some) resumes to the bits of an uninterrupted run;
 *  - a sweep that cannot be evaluated (a sprung mass of 0) fails in every member with the
 *    separate evaluation's reason, also from the journal;
 *  - lhd_design_evaluate_road_levels refuses designs that differ elsewhere or a problem
 *    without the offset. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_doe_run.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_plan_run.h"
#include "lhd_response.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

/* A design's values computed directly, in the plan layout (the metrics, then the constraints),
 * and its status. */
static int direct_values(const lhd_design_problem *problem, const double *x, double *v,
                         lhd_diag *diag) {
  lhd_design_problem p = *problem;
  p.threads = 1;
  lhd_design_eval e;
  lhd_ensemble_result r;
  int status = lhd_design_evaluate(&p, x, &e, &r, diag);
  if (status) return status;
  for (size_t k = 0; k < LHD_PLAN_METRICS; k++) {
    lhd_metric m = {.kind = (enum lhd_metric_kind)k};
    assert_int_equal(lhd_metric_value(p.vehicle, &r, &m, &v[k]), LHD_OK);
  }
  memcpy(v + LHD_PLAN_METRICS, e.g, p.n_constraints * sizeof *e.g);
  lhd_ensemble_result_free(&r);
  return LHD_OK;
}

/* Index of the problem's road.class_offset variable. */
static size_t offset_var(const lhd_design_problem *p) {
  for (size_t i = 0; i < p->n_vars; i++)
    if (!strcmp(p->vars[i].param, LHD_ROAD_CLASS_OFFSET)) return i;
  fail();
  return 0;
}

/* The OAT plan of `points` per variable evaluated: every value against the direct evaluation
 * (<= 1e-12 relative), the solves of the offset's sweep against one design's. Returns the
 * largest relative difference seen. */
static double check_oat(const lhd_design_problem *p, size_t points) {
  size_t nv = p->n_vars, n = nv * points, nval = LHD_PLAN_METRICS + p->n_constraints;
  double *plan = malloc(n * nv * sizeof *plan), *v = malloc(nval * sizeof *v);
  assert_non_null(plan);
  assert_non_null(v);
  lhd_diag diag;
  assert_int_equal(lhd_plan_oat(p, points, plan, &diag), LHD_OK);
  lhd_plan_result r;
  int status = lhd_plan_evaluate(p, plan, n, NULL, 0, NULL, &r, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
  double worst = 0.0;
  for (size_t k = 0; k < n; k++) {
    assert_int_equal(direct_values(p, plan + k * nv, v, NULL), LHD_OK);
    assert_int_equal(r.status[k], LHD_OK);
    for (size_t q = 0; q < nval; q++) {
      double a = r.values[k * nval + q], b = v[q], m = fmax(fabs(a), fabs(b));
      double d = m > 0 ? fabs(a - b) / m : 0.0;
      if (!(d <= 1e-12)) print_error("design %zu value %zu: %.17g vs %.17g\n", k, q, a, b);
      assert_true(d <= 1e-12);
      worst = fmax(worst, d);
    }
  }
  /* the offset's sweep alone: one design's solves, however many levels */
  size_t ro = offset_var(p);
  const double *sweep = plan + ro * points * nv;
  unsigned long long s0 = lhd_response_solves();
  assert_int_equal(direct_values(p, sweep, v, NULL), LHD_OK);
  unsigned long long one = lhd_response_solves() - s0;
  lhd_plan_result_free(&r);
  s0 = lhd_response_solves();
  assert_int_equal(lhd_plan_evaluate(p, sweep, points, NULL, 0, NULL, &r, &diag), LHD_OK);
  assert_true(one > 0);
  assert_int_equal(lhd_response_solves() - s0, one);
  lhd_plan_result_free(&r);
  free(plan);
  free(v);
  return worst;
}

static void test_default_study(void **state) {
  (void)state;
  lhd_study st;
  lhd_optimization opt;
  lhd_diag msg;
  const char *path = LHD_SOURCE_DIR "/studies/default.yaml";
  int status = lhd_study_file_load(path, &st, &msg);
  if (!status) status = lhd_optimization_file_load(path, &st, &opt, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  lhd_design_problem p = opt.problem;
  assert_true(p.ensemble->operators.n > 1);
  /* a short seat sweep beside the roughness, and the roughness-dependent constraints */
  p.n_vars = 2;
  p.vars[1] = (lhd_design_variable){.param = LHD_ROAD_CLASS_OFFSET, .lower = -1.0, .upper = 1.5,
                                    .scale = LHD_SCALE_LINEAR};
  p.constraints[p.n_constraints++] =
      (lhd_constraint){.name = "lift", .kind = LHD_CONSTRAINT_TYRE_LIFT_OFF, .sigma = 3.0,
                       .direction = LHD_DOF_Z, .load_case = -1};
  p.constraints[p.n_constraints++] =
      (lhd_constraint){.name = "stops", .kind = LHD_CONSTRAINT_END_STOP_IMPACTS,
                       .target = "seat", .direction = LHD_DOF_Z, .impacts_per_day = 10.0,
                       .sigma = 3.0, .load_case = -1};
  p.constraints[p.n_constraints++] = (lhd_constraint){
      .name = "vdv", .kind = LHD_CONSTRAINT_VDV8, .limit = 9.1, .direction = LHD_DOF_Z,
      .load_case = -1};
  lhd_design_problem_name_columns(&p);
  double worst = check_oat(&p, 5);
  print_message("default study: largest relative difference %.3g\n", worst);
  lhd_optimization_free(&opt);
  lhd_study_free(&st);
}

typedef struct {
  lhd_study st;
  lhd_doe d;
} doe_study;

/* A quarter-car study (road C, 36 km/h, 8 h) with the given doe and constraints sections. */
static void load_quarter_car(const char *doe_and_more, doe_study *out) {
  char vpath[1024], text[8192];
  snprintf(text, sizeof text,
           "name: qc-levels\nvehicle: %s\nensemble:\n  scenarios:\n"
           "    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: 8}\n%s",
           bundled_vehicle("quarter-car.yaml", vpath, sizeof vpath), doe_and_more);
  write_text_file("study.yaml", text);
  lhd_diag diag;
  int status = lhd_study_file_load("study.yaml", &out->st, &diag);
  if (!status) status = lhd_doe_file_load("study.yaml", &out->st, &out->d, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
}

static const char qc_section[] =
    "doe:\n"
    "  method: factorial\n"
    "  levels: 3\n"
    "  variables:\n"
    "    - {param: suspension.kz, lower: 8000, upper: 40000}\n"
    "    - {param: road.class_offset, lower: -1, upper: 2, scale: linear}\n"
    "    - {param: suspension.cz, lower: 300, upper: 3000}\n"
    "constraints:\n"
    "  - {name: travel, type: travel, connection: suspension, direction: z, sigma: 3,\n"
    "     fraction_of_stroke: 0.5}\n"
    "  - {name: sag, type: static_deflection, connection: suspension, limit: 0.15}\n"
    "  - {name: lift, type: tyre_lift_off, sigma: 3}\n"
    "  - {name: stops, type: end_stop_impacts, connection: suspension, limit: 5}\n";

static void test_quarter_car(void **state) {
  (void)state;
  doe_study q;
  load_quarter_car(qc_section, &q);
  double worst = check_oat(&q.d.problem, 7);
  print_message("quarter car: largest relative difference %.3g\n", worst);
  lhd_study_free(&q.st);
}

/* 1 and 2 threads, and journals holding part of the offset's sweep, give the same bits. */
static void test_threads_and_resume(void **state) {
  (void)state;
  doe_study q;
  load_quarter_car(qc_section, &q);
  const lhd_design_problem *p = &q.d.problem;
  size_t nv = p->n_vars, points = 7, n = nv * points, ro = offset_var(p);
  double plan[3 * 7 * 3];
  lhd_diag diag;
  assert_int_equal(lhd_plan_oat(p, points, plan, &diag), LHD_OK);
  lhd_run_control one = {.threads = 1}, two = {.threads = 2};
  lhd_plan_result a, b, c;
  assert_int_equal(lhd_plan_evaluate(p, plan, n, NULL, 0, &one, &a, &diag), LHD_OK);
  assert_int_equal(lhd_plan_evaluate(p, plan, n, NULL, 0, &two, &b, &diag), LHD_OK);
  assert_memory_equal(a.values, b.values, n * a.n_values * sizeof *a.values);
  lhd_plan_result_free(&b);
  /* the journal holds all of the sweep but its last member, then every other member */
  const double *sweep = plan + ro * points * nv;
  for (int pass = 0; pass < 2; pass++) {
    double part[7 * 3];
    size_t held = 0;
    for (size_t j = 0; j < points; j++)
      if (pass == 0 ? j + 1 < points : j % 2 == 0)
        memcpy(part + held++ * nv, sweep + j * nv, nv * sizeof *part);
    remove("levels.journal");
    assert_int_equal(lhd_plan_evaluate(p, part, held, "levels.journal", 11, &one, &b, &diag),
                     LHD_OK);
    lhd_plan_result_free(&b);
    assert_int_equal(lhd_plan_evaluate(p, plan, n, "levels.journal", 11, &two, &c, &diag),
                     LHD_OK);
    assert_int_equal(c.resumed, held);
    assert_memory_equal(a.values, c.values, n * a.n_values * sizeof *a.values);
    lhd_plan_result_free(&c);
  }
  remove("levels.journal");
  lhd_plan_result_free(&a);
  lhd_study_free(&q.st);
}

/* A sweep on a machine that cannot be assembled: every member fails with the separate
 * evaluation's status and reason, also when taken from the journal. */
static void test_failed_sweep(void **state) {
  (void)state;
  doe_study q;
  load_quarter_car("doe:\n"
                   "  method: factorial\n"
                   "  levels: 3\n"
                   "  variables:\n"
                   "    - {param: sprung.mass, lower: 0, upper: 300, scale: linear}\n"
                   "    - {param: road.class_offset, lower: -1, upper: 1, scale: linear}\n",
                   &q);
  lhd_doe_run_result r, again;
  lhd_diag diag, direct;
  remove("failed.journal");
  assert_int_equal(lhd_doe_run(&q.d, "failed.journal", 5, NULL, &r, &diag), LHD_OK);
  assert_int_equal(r.n_failed, 3);
  double v[LHD_PLAN_METRICS + LHD_OPT_MAX_CONSTRAINTS];
  for (size_t k = 0; k < r.n; k++) {
    int status = direct_values(&q.d.problem, r.x + 2 * k, v, &direct);
    assert_int_equal(r.eval.status[k], status);
    assert_int_equal(status != LHD_OK, r.x[2 * k] == 0.0);
    if (!status) continue;
    assert_string_equal(r.eval.reason[k], direct.text);
    assert_true(isnan(r.eval.values[k * r.eval.n_values]));
  }
  assert_int_equal(lhd_doe_run(&q.d, "failed.journal", 5, NULL, &again, &diag), LHD_OK);
  assert_int_equal(again.eval.resumed, 9);
  for (size_t k = 0; k < r.n; k++) {
    assert_int_equal(again.eval.status[k], r.eval.status[k]);
    if (r.eval.status[k]) assert_string_equal(again.eval.reason[k], r.eval.reason[k]);
  }
  remove("failed.journal");
  lhd_doe_run_result_free(&r);
  lhd_doe_run_result_free(&again);
  lhd_study_free(&q.st);
}

static void test_bad_levels(void **state) {
  (void)state;
  doe_study q;
  load_quarter_car(qc_section, &q);
  const lhd_design_problem *p = &q.d.problem;
  double x[2 * 3] = {16000, 0.0, 1000, 16000, 1.0, 1000};
  lhd_design_eval e[2];
  assert_int_equal(lhd_design_evaluate_road_levels(p, x, 2, e, NULL, NULL), LHD_OK);
  assert_int_equal(e[0].status, LHD_OK);
  /* one class rougher: Gd x 4, every r.m.s. x 2 (no operating forces on the quarter car) */
  assert_close(e[1].f[0], 2.0 * e[0].f[0], 1e-12);
  x[3] = 17000;
  assert_int_equal(lhd_design_evaluate_road_levels(p, x, 2, e, NULL, NULL), LHD_EINVAL);
  assert_int_equal(lhd_design_evaluate_road_levels(p, x, 0, e, NULL, NULL), LHD_EINVAL);
  lhd_design_problem no_offset = *p;
  no_offset.n_vars = 1;
  assert_int_equal(lhd_design_evaluate_road_levels(&no_offset, x, 1, e, NULL, NULL), LHD_EINVAL);
  lhd_study_free(&q.st);
}

int main(void) {
  if (enter_scratch_dir()) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_study),      cmocka_unit_test(test_quarter_car),
      cmocka_unit_test(test_threads_and_resume), cmocka_unit_test(test_failed_sweep),
      cmocka_unit_test(test_bad_levels),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
