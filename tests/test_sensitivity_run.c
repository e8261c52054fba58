/* The sensitivity runner (studies/lhd_sensitivity_run.h) on studies of the bundled quarter car:
 *  - OAT: the sweeps span each variable's bounds with the others at the baseline, and each
 *    output equals a direct lhd_design_evaluate of its design; the road class offset's sweep
 *    follows A(8) ~ 2^offset (Gd x 4 per class, a_w ~ sqrt(Gd));
 *  - Sobol and Morris on a problem whose A(8) depends on the road class offset only (the
 *    suspension's kx acts on a direction the 1-D quarter car does not have): S1 and ST of the
 *    offset are 1 and those of kx 0, within the bootstrap intervals; kx's elementary effects
 *    are 0 and the offset's lie between the closed-form effects of the grid's two steps;
 *  - a constraint as the output; 1 vs 2 threads and a resumed run give identical results;
 *  - an unknown output name (or a metric with no ensemble-wide value) is LHD_EINVAL. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_plan_run.h"
#include "lhd_sensitivity_run.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

typedef struct {
  lhd_study st;
  lhd_sensitivity_study s;
} sens_study;

/* A quarter-car study (road C, 36 km/h, 8 h) with the given sensitivity section. */
static void load_sensitivity(const char *section, sens_study *out) {
  char vpath[1024], text[8192];
  snprintf(text, sizeof text,
           "name: qc-sensitivity\nvehicle: %s\nensemble:\n  scenarios:\n"
           "    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: 8}\n"
           "constraints:\n"
           "  - {name: travel, type: travel, connection: suspension, direction: z, sigma: 3,\n"
           "     fraction_of_stroke: 0.5}\n%s",
           bundled_vehicle("quarter-car.yaml", vpath, sizeof vpath), section);
  write_text_file("study.yaml", text);
  lhd_diag diag;
  int status = lhd_study_file_load("study.yaml", &out->st, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
  status = lhd_sensitivity_file_load("study.yaml", &out->st, &out->s, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
}

/* The output at design x by a direct evaluation: a8 (objective 0 of the problem) or the value
 * of constraint `constraint` (>= 0). */
static double direct_output(const lhd_design_problem *problem, const double *x, int constraint) {
  lhd_design_problem p = *problem;
  p.threads = 1;
  lhd_design_eval e;
  assert_int_equal(lhd_design_evaluate(&p, x, &e, NULL, NULL), LHD_OK);
  return constraint >= 0 ? e.g[constraint] : e.f[0];
}

static const char oat_section[] =
    "sensitivity:\n"
    "  output: a8\n"
    "  methods: [oat]\n"
    "  oat_points: 5\n"
    "  variables:\n"
    "    - {param: suspension.kz, lower: 1000, upper: 100000}\n"
    "    - {param: suspension.cz, lower: 300, upper: 3000}\n"
    "    - {param: road.class_offset, lower: -1, upper: 1, scale: linear}\n";

static void check_oat(const sens_study *q, int constraint) {
  const lhd_design_problem *p = &q->s.problem;
  lhd_sensitivity_run_result r;
  lhd_diag diag;
  int status = lhd_sensitivity_run(&q->s, NULL, 0, NULL, &r, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(r.oat_points, 5);
  assert_int_equal(r.evaluated, 15);
  const double base[3] = {16000, 1000, 0}; /* the quarter car's suspension, the study's road */
  for (size_t i = 0; i < 3; i++) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; j < 5; j++) {
      const double *x = r.oat_x + (i * 5 + j) * 3;
      for (size_t m = 0; m < 3; m++)
        if (m != i) assert_close_abs(x[m], base[m], 1e-11 * fmax(base[m], 1));
      double f = r.oat_f[i * 5 + j];
      /* the road sweep is one road-level evaluation: equal to rounding, the others bit for bit */
      if (i == 2) assert_close(f, direct_output(p, x, constraint), 1e-12);
      else assert_true(f == direct_output(p, x, constraint));
      lo = fmin(lo, f);
      hi = fmax(hi, f);
    }
    /* the sweep runs from the lower to the upper bound, evenly on the scaled axis */
    assert_close(r.oat_x[(i * 5) * 3 + i], p->vars[i].lower, 1e-15);
    assert_close(r.oat_x[(i * 5 + 4) * 3 + i], p->vars[i].upper, 1e-15);
    assert_true(r.vars[i].oat_min == lo && r.vars[i].oat_max == hi);
  }
  assert_close(r.oat_x[(0 * 5 + 2) * 3], 1e4, 1e-15);      /* log middle of kz */
  assert_close(r.oat_x[(1 * 5 + 2) * 3 + 1], sqrt(9e5), 1e-15); /* ... and of cz */
  if (constraint < 0) {
    /* the road sweep: offsets -1, -0.5, 0, 0.5, 1 scale A(8) by 2^offset */
    const double *f = r.oat_f + 2 * 5;
    for (size_t j = 0; j < 5; j++) assert_close(f[j] / f[2], pow(2.0, -1 + 0.5 * (double)j), 1e-9);
  }
  lhd_sensitivity_run_result_free(&r);
  lhd_sensitivity_run_result_free(&r);
  lhd_sensitivity_run_result_free(NULL);
}

static void test_oat_direct(void **state) {
  (void)state;
  sens_study q;
  load_sensitivity(oat_section, &q);
  check_oat(&q, -1);
  /* a constraint as the output */
  snprintf(q.s.output, sizeof q.s.output, "travel");
  check_oat(&q, 0);
  lhd_study_free(&q.st);
}

static void test_unknown_output(void **state) {
  (void)state;
  sens_study q;
  load_sensitivity(oat_section, &q);
  lhd_sensitivity_run_result r;
  lhd_diag diag;
  snprintf(q.s.output, sizeof q.s.output, "comfort");
  assert_int_equal(lhd_sensitivity_run(&q.s, NULL, 0, NULL, &r, &diag), LHD_EINVAL);
  assert_non_null(strstr(diag.text, "output 'comfort' is neither a metric"));
  assert_null(r.vars);
  /* a metric of the table without an ensemble-wide value */
  snprintf(q.s.output, sizeof q.s.output, "tyre_load_ratio");
  assert_int_equal(lhd_sensitivity_run(&q.s, NULL, 0, NULL, &r, &diag), LHD_EINVAL);
  assert_non_null(strstr(diag.text, "'tyre_load_ratio'"));
  /* every ensemble-wide metric by its table row, the constraints after them */
  size_t index;
  for (size_t k = 0; k < LHD_PLAN_METRICS; k++) {
    const lhd_metric_info *m = lhd_metric_info_of((enum lhd_metric_kind)k);
    assert_non_null(m->column);
    assert_int_equal(lhd_plan_value_index(&q.s.problem, m->name, &index, &diag), LHD_OK);
    assert_int_equal(index, k);
  }
  assert_int_equal(lhd_plan_value_index(&q.s.problem, "travel", &index, &diag), LHD_OK);
  assert_int_equal(index, LHD_PLAN_METRICS);
  lhd_study_free(&q.st);
}

static const char road_only_section[] =
    "sensitivity:\n"
    "  output: a8\n"
    "  methods: [morris, sobol]\n"
    "  morris: {trajectories: 8, levels: 4, seed: 5}\n"
    "  sobol: {samples: 128, bootstrap: 300, seed: 2}\n"
    "  variables:\n"
    "    - {param: road.class_offset, lower: -1, upper: 1, scale: linear}\n"
    "    - {param: suspension.kx, lower: 1000, upper: 100000}\n";

static void test_sobol_morris_road_only(void **state) {
  (void)state;
  sens_study q;
  load_sensitivity(road_only_section, &q);
  lhd_sensitivity_run_result r, r2;
  lhd_diag diag;
  lhd_run_control one = {.threads = 1}, two = {.threads = 2};
  remove("journal.txt");
  int status = lhd_sensitivity_run(&q.s, "journal.txt", 11, &two, &r, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(r.evaluated, 8 * 3 + 128 * 4);
  assert_null(r.oat_x);
  const lhd_sobol_index *road = &r.vars[0].sobol, *kx = &r.vars[1].sobol;
  print_message("road S1 %.4f [%.4f, %.4f] ST %.4f; kx S1 %.4f [%.4f, %.4f] ST %.4f\n", road->s1,
                road->s1_lo, road->s1_hi, road->st, kx->s1, kx->s1_lo, kx->s1_hi, kx->st);
  assert_true(road->s1_lo <= 1.0 && 1.0 <= road->s1_hi);
  assert_true(road->st_lo <= 1.0 && 1.0 <= road->st_hi);
  assert_close_abs(road->s1, 1.0, 0.05);
  assert_close_abs(road->st, 1.0, 0.05);
  assert_true(kx->s1_lo <= 0.0 && 0.0 <= kx->s1_hi);
  assert_close_abs(kx->s1, 0.0, 0.05);
  assert_close_abs(kx->st, 0.0, 1e-12);
  /* Morris on 4 levels, step 2/3 of the unit range: an effect of the offset is
     (f(t + 2/3) - f(t)) / (2/3) at t = 0 or 1/3, f(t) = a 2^(2 t - 1), a = A(8) at offset 0 */
  const double zero[2] = {0.0, 1000.0};
  double a = direct_output(&q.s.problem, zero, -1);
  double e0 = a * (pow(2.0, 1.0 / 3) - 0.5) * 1.5, e1 = a * (2.0 - pow(2.0, -1.0 / 3)) * 1.5;
  const lhd_morris_effect *m = &r.vars[0].morris;
  assert_true(m->mu_star >= e0 * (1 - 1e-9) && m->mu_star <= e1 * (1 + 1e-9));
  assert_close(m->mu, m->mu_star, 1e-12); /* A(8) rises with the offset */
  assert_close_abs(r.vars[1].morris.mu_star, 0.0, 1e-12 * a);
  /* one thread, and resumed from the journal: the same numbers */
  assert_int_equal(lhd_sensitivity_run(&q.s, NULL, 0, &one, &r2, &diag), LHD_OK);
  assert_memory_equal(r2.vars, r.vars, 2 * sizeof *r.vars);
  lhd_sensitivity_run_result_free(&r2);
  assert_int_equal(lhd_sensitivity_run(&q.s, "journal.txt", 11, &one, &r2, &diag), LHD_OK);
  assert_int_equal(r2.evaluated, 0);
  assert_memory_equal(r2.vars, r.vars, 2 * sizeof *r.vars);
  lhd_sensitivity_run_result_free(&r2);
  lhd_sensitivity_run_result_free(&r);
  lhd_study_free(&q.st);
}

/* A design that cannot be evaluated fails the analysis and says which and why. */
static void test_failed_design(void **state) {
  (void)state;
  sens_study q;
  load_sensitivity("sensitivity:\n"
                   "  methods: [oat]\n"
                   "  oat_points: 3\n"
                   "  variables:\n"
                   "    - {param: sprung.mass, lower: 0, upper: 300, scale: linear}\n",
                   &q);
  lhd_sensitivity_run_result r;
  lhd_diag diag;
  assert_int_equal(lhd_sensitivity_run(&q.s, NULL, 0, NULL, &r, &diag), LHD_EINVAL);
  assert_non_null(strstr(diag.text, "one-at-a-time design 1 (sprung.mass = 0) could not be "
                                    "evaluated: cannot apply the design"));
  lhd_study_free(&q.st);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_oat_direct),
      cmocka_unit_test(test_unknown_output),
      cmocka_unit_test(test_sobol_morris_road_only),
      cmocka_unit_test(test_failed_design),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
