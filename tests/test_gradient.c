/* Analytic design gradients (lhd_design_gradient, lhd_response_tangent) against central
 * differences of the evaluation itself (Richardson-extrapolated), on the textbook quarter car
 * (one contact: no wheelbase delay, a mass among the variables) and on the default vehicle with
 * the default study's design problem (two axles: the delay's exponential is differentiated; the
 * operator population; every variable, objective and constraint of the study); SLSQP's optimum
 * with them equals the one with finite differences; the objectives' parts (each operator's
 * per-axis A(8), its travel) and their gradients likewise. Also: the shared
 * weighting-filter decompositions give the same bits as the first, uncached one; the response
 * tangent's values are lhd_response_evaluate's; the gradient is the same on 1 and 2 threads. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_optimization_file.h"
#include "lhd_optimizer.h"
#include "lhd_response.h"
#include "lhd_road.h"
#include "lhd_study_file.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

/* The first response evaluation of the process computes the weighting filters' eigen-
 * decompositions, every later one shares them: both must give the same bits. This test runs
 * first. */
static void test_filter_cache_bit_identical(void **state) {
  (void)state;
  char path[1024];
  lhd_diag msg;
  lhd_vehicle v;
  assert_int_equal(lhd_vehicle_file_load(bundled_vehicle("r1700g.yaml", path, sizeof path), &v,
                                         &msg), LHD_OK);
  lhd_model m;
  assert_int_equal(lhd_model_assemble(&v, 0, &m, NULL), LHD_OK);
  lhd_road road;
  assert_int_equal(lhd_road_iso8608('C', &road), LHD_OK);
  lhd_response_input in = {.speed_m_s = 3.0, .road = &road};
  lhd_output *outs;
  size_t no;
  assert_int_equal(lhd_response_outputs(&v, &m, &outs, &no), LHD_OK);
  double *rms = calloc(2 * no, sizeof *rms);
  lhd_response_result first = {.output_rms = rms}, again = {.output_rms = rms + no};
  assert_int_equal(lhd_response_evaluate(&v, &m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &first),
                   LHD_OK);
  assert_int_equal(lhd_response_evaluate(&v, &m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &again),
                   LHD_OK);
  assert_memory_equal(first.aw_m_s2, again.aw_m_s2, sizeof first.aw_m_s2);
  assert_memory_equal(rms, rms + no, no * sizeof *rms);
  /* the tangent's values are the evaluation's, bit for bit */
  lhd_response_result tan = {.output_rms = rms + no};
  lhd_response_param none;
  memset(&none, 0, sizeof none);
  assert_int_equal(lhd_response_tangent(&v, &m, outs, no, &in, &none, 0, NULL, &tan, NULL),
                   LHD_OK);
  assert_memory_equal(first.aw_m_s2, tan.aw_m_s2, sizeof first.aw_m_s2);
  assert_memory_equal(rms, rms + no, no * sizeof *rms);
  free(rms);
  free(outs);
  lhd_model_free(&m);
  lhd_vehicle_free(&v);
}

/* Central difference of f and g in scaled variable i, extrapolated (Richardson, steps h, h/2)
 * to O(h^4). */
static void fd_reference(const lhd_design_problem *p, const double *u, size_t i, double h,
                         double *df, double *dg) {
  size_t n = p->n_vars, m = p->n_constraints;
  double est[2][2 + LHD_OPT_MAX_CONSTRAINTS];
  for (int r = 0; r < 2; r++) {
    double step = r ? h / 2 : h, us[LHD_OPT_MAX_VARIABLES], x[LHD_OPT_MAX_VARIABLES];
    lhd_design_eval ep, em;
    memcpy(us, u, n * sizeof *us);
    us[i] = u[i] + step;
    lhd_design_from_scaled(p, us, x);
    assert_int_equal(lhd_design_evaluate(p, x, &ep, NULL, NULL), LHD_OK);
    us[i] = u[i] - step;
    lhd_design_from_scaled(p, us, x);
    assert_int_equal(lhd_design_evaluate(p, x, &em, NULL, NULL), LHD_OK);
    for (int k = 0; k < 2; k++) est[r][k] = (ep.f[k] - em.f[k]) / (2 * step);
    for (size_t j = 0; j < m; j++) est[r][2 + j] = (ep.g[j] - em.g[j]) / (2 * step);
  }
  for (int k = 0; k < 2; k++) df[k] = (4 * est[1][k] - est[0][k]) / 3;
  for (size_t j = 0; j < m; j++) dg[j] = (4 * est[1][2 + j] - est[0][2 + j]) / 3;
}

/* Every derivative of the problem at x against the reference: to `tol` relative to the
 * derivative's size, or to 1e-3 x the quantity (its value or scale) per unit u if larger (a
 * derivative that vanishes: the tyre stiffness does not move a static suspension deflection). */
static void check_gradient(const lhd_design_problem *p, const double *x, double h, double tol) {
  size_t n = p->n_vars, m = p->n_constraints;
  lhd_design_eval e, e0;
  double df[2 * LHD_OPT_MAX_VARIABLES], dg[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  lhd_diag why;
  int status = lhd_design_gradient(p, x, 1e-5, &e, df, dg, &why);
  if (status) print_error("%s\n", why.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(lhd_design_evaluate(p, x, &e0, NULL, NULL), LHD_OK);
  assert_memory_equal(e.f, e0.f, sizeof e.f); /* the values are the evaluation's */
  assert_memory_equal(e.g, e0.g, m * sizeof *e.g);
  double u[LHD_OPT_MAX_VARIABLES];
  lhd_design_to_scaled(p, x, u);
  for (size_t i = 0; i < n; i++) {
    double rf[2], rg[LHD_OPT_MAX_CONSTRAINTS];
    fd_reference(p, u, i, h, rf, rg);
    for (size_t k = 0; k < 2; k++) {
      if (!close_rel(df[k * n + i], rf[k], tol, 1e-3 * fabs(e.f[k])))
        print_error("%s: d %s: %.10g vs %.10g\n", p->vars[i].param, p->objectives[k].column,
                    df[k * n + i], rf[k]);
      assert_true(close_rel(df[k * n + i], rf[k], tol, 1e-3 * fabs(e.f[k])));
    }
    for (size_t j = 0; j < m; j++) {
      double scale = 1e-3 * fmax(fabs(e.g[j]), e.g_scale[j]);
      if (!close_rel(dg[j * n + i], rg[j], tol, scale))
        print_error("%s: d %s: %.10g vs %.10g\n", p->vars[i].param, p->constraints[j].column,
                    dg[j * n + i], rg[j]);
      assert_true(close_rel(dg[j * n + i], rg[j], tol, scale));
    }
  }
}

/* The objectives' parts (lhd_design_components): their largest is the objective, bit for bit,
 * and their gradients (lhd_design_gradient_components) match Richardson-extrapolated central
 * differences of the parts as check_gradient's do. Returns the number of parts of f[0]. */
static size_t check_components(const lhd_design_problem *p, const double *x, double h,
                               double tol) {
  size_t n = p->n_vars, nc[2];
  static double df[2 * LHD_OPT_MAX_VARIABLES], dg[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  static double dc[2 * LHD_DESIGN_COMPONENTS_MAX * LHD_OPT_MAX_VARIABLES];
  double c[2 * LHD_DESIGN_COMPONENTS_MAX];
  lhd_design_eval e;
  assert_int_equal(lhd_design_gradient_components(p, x, 1e-5, &e, df, dg, dc, NULL), LHD_OK);
  nc[0] = lhd_design_components(p, &e, 0, c);
  nc[1] = lhd_design_components(p, &e, 1, c + nc[0]);
  for (size_t k = 0, r = 0; k < 2; k++) {
    if (!nc[k]) continue;
    double largest = -INFINITY;
    for (size_t end = r + nc[k]; r < end; r++) largest = fmax(largest, c[r]);
    assert_true(largest == e.f[k]);
  }
  double u[LHD_OPT_MAX_VARIABLES];
  lhd_design_to_scaled(p, x, u);
  for (size_t i = 0; i < n; i++) {
    double est[2][2 * LHD_DESIGN_COMPONENTS_MAX];
    for (int s = 0; s < 2; s++) {
      double step = s ? h / 2 : h, us[LHD_OPT_MAX_VARIABLES], xs[LHD_OPT_MAX_VARIABLES];
      double cp[2 * LHD_DESIGN_COMPONENTS_MAX], cm[2 * LHD_DESIGN_COMPONENTS_MAX];
      lhd_design_eval ep, em;
      memcpy(us, u, n * sizeof *us);
      us[i] = u[i] + step;
      lhd_design_from_scaled(p, us, xs);
      assert_int_equal(lhd_design_evaluate(p, xs, &ep, NULL, NULL), LHD_OK);
      us[i] = u[i] - step;
      lhd_design_from_scaled(p, us, xs);
      assert_int_equal(lhd_design_evaluate(p, xs, &em, NULL, NULL), LHD_OK);
      lhd_design_components(p, &ep, 0, cp);
      lhd_design_components(p, &ep, 1, cp + nc[0]);
      lhd_design_components(p, &em, 0, cm);
      lhd_design_components(p, &em, 1, cm + nc[0]);
      for (size_t r = 0; r < nc[0] + nc[1]; r++) est[s][r] = (cp[r] - cm[r]) / (2 * step);
    }
    for (size_t r = 0; r < nc[0] + nc[1]; r++) {
      double ref = (4 * est[1][r] - est[0][r]) / 3;
      double floor_ = 1e-3 * fabs(e.f[r < nc[0] ? 0 : 1]);
      if (!close_rel(dc[r * n + i], ref, tol, floor_))
        print_error("%s: d part %zu: %.10g vs %.10g\n", p->vars[i].param, r, dc[r * n + i], ref);
      assert_true(close_rel(dc[r * n + i], ref, tol, floor_));
    }
  }
  return nc[0];
}

typedef struct {
  lhd_vehicle veh;
  lhd_scenario sc;
  lhd_ensemble ens;
  lhd_design_problem p;
} qc_problem;

static void add_var(lhd_design_problem *p, const char *param, double lo, double hi,
                    enum lhd_scale scale) {
  lhd_design_variable *v = &p->vars[p->n_vars++];
  snprintf(v->param, sizeof v->param, "%s", param);
  v->lower = lo;
  v->upper = hi;
  v->scale = scale;
}

static lhd_constraint *add_constraint(lhd_design_problem *p, enum lhd_constraint_kind kind,
                                      const char *target) {
  lhd_constraint *c = &p->constraints[p->n_constraints++];
  memset(c, 0, sizeof *c);
  snprintf(c->name, sizeof c->name, "c%zu", p->n_constraints);
  c->kind = kind;
  snprintf(c->target, sizeof c->target, "%s", target);
  c->direction = LHD_DOF_Z;
  c->sigma = 3;
  c->load_case = -1;
  return c;
}

/* The quarter-car problem: its suspension, tyre and sprung mass as variables, A(8) and the
 * suspension travel as objectives, one constraint of every kind. */
static void qc_build(qc_problem *q) {
  char path[1024];
  lhd_diag msg;
  memset(q, 0, sizeof *q);
  assert_int_equal(lhd_vehicle_file_load(bundled_vehicle("quarter-car.yaml", path, sizeof path),
                                         &q->veh, &msg), LHD_OK);
  snprintf(q->sc.name, sizeof q->sc.name, "c10");
  assert_int_equal(lhd_road_iso8608('C', &q->sc.road), LHD_OK);
  q->sc.speed_m_s = 10.0;
  q->sc.hours = 8.0;
  for (size_t f = 0; f < LHD_OPERATING_FORCES_MAX; f++) q->sc.force_scale[f] = 1.0;
  q->ens.scenarios = &q->sc;
  q->ens.n_scenarios = 1;
  lhd_design_problem *p = &q->p;
  lhd_design_problem_init(p, &q->veh, &q->ens);
  p->threads = 1;
  add_var(p, "suspension.kz", 5000, 60000, LHD_SCALE_LOG);
  add_var(p, "suspension.cz", 200, 6000, LHD_SCALE_LOG);
  add_var(p, "tyre.kz", 50000, 500000, LHD_SCALE_LOG);
  add_var(p, "sprung.mass", 150, 400, LHD_SCALE_LINEAR);
  p->objectives[1].kind = LHD_METRIC_TRAVEL;
  snprintf(p->objectives[1].connection, sizeof p->objectives[1].connection, "suspension");
  p->objectives[1].direction = LHD_DOF_Z;
  p->objectives[1].sigma = 3;
  add_constraint(p, LHD_CONSTRAINT_TRAVEL, "suspension")->fraction_of_stroke = 0.5;
  add_constraint(p, LHD_CONSTRAINT_TYRE_LIFT_OFF, "tyre");
  add_constraint(p, LHD_CONSTRAINT_STATIC_DEFLECTION, "suspension")->limit = 0.2;
  lhd_constraint *band = add_constraint(p, LHD_CONSTRAINT_FREQUENCY_BAND, "sprung");
  band->lower_hz = 4;
  band->upper_hz = 8;
  lhd_constraint *zeta = add_constraint(p, LHD_CONSTRAINT_DAMPING_RATIO, "suspension");
  zeta->lower = 0.15;
  zeta->upper = 0.5;
  lhd_design_problem_name_columns(p);
}

static void test_quarter_car(void **state) {
  (void)state;
  static qc_problem q;
  qc_build(&q);
  lhd_design_problem *p = &q.p;
  double x[4] = {16000, 1000, 160000, 250};
  check_gradient(p, x, 1e-3, 1e-6);
  assert_int_equal(check_components(p, x, 1e-3, 1e-6), 3); /* the three axes, no population */
  /* the other objectives' chains: vector A(8), VDV, worst vector sum, tyre load ratio */
  enum lhd_metric_kind kinds[] = {LHD_METRIC_A8_VECTOR, LHD_METRIC_VDV8, LHD_METRIC_WORST_AV,
                                  LHD_METRIC_TYRE_LOAD_RATIO};
  for (size_t k = 0; k < 4; k++) {
    p->objectives[k % 2].kind = kinds[k];
    p->objectives[k % 2].sigma = 3;
    if (k % 2) check_gradient(p, x, 1e-3, 1e-6);
  }
  lhd_vehicle_free(&q.veh);
}

static void test_default_vehicle(void **state) {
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
  p.threads = 1;
  assert_true(p.ensemble->operators.n > 1); /* the population's max is differentiated too */
  /* an interior design, away from the baseline's bounds and ties */
  double x[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < p.n_vars; i++) {
    assert_int_equal(lhd_design_baseline(&p, i, &x[i]), LHD_OK);
    x[i] = fmin(fmax(x[i], 1.2 * p.vars[i].lower), 0.8 * p.vars[i].upper);
  }
  check_gradient(&p, x, 1e-3, 1e-6);
  /* each operator's three axes */
  assert_int_equal(check_components(&p, x, 1e-3, 1e-6), 3 * p.ensemble->operators.n);
  /* the same bits on two threads */
  size_t n = p.n_vars, m = p.n_constraints;
  double df1[2 * LHD_OPT_MAX_VARIABLES], dg1[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  double df2[2 * LHD_OPT_MAX_VARIABLES], dg2[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  lhd_design_eval e1, e2;
  assert_int_equal(lhd_design_gradient(&p, x, 1e-5, &e1, df1, dg1, NULL), LHD_OK);
  p.threads = 2;
  assert_int_equal(lhd_design_gradient(&p, x, 1e-5, &e2, df2, dg2, NULL), LHD_OK);
  assert_memory_equal(df1, df2, 2 * n * sizeof *df1);
  assert_memory_equal(dg1, dg2, m * n * sizeof *dg1);
  lhd_optimization_free(&opt);
  lhd_study_free(&st);
}

/* The optimizer's view of a design problem: f / f_base, g / g_scale (as the optimize runner). */
typedef struct {
  const lhd_design_problem *p;
  double f_base[2];
} opt_view;

static int view_gradient(void *ctx, const double *u, double f[2], double *g, double *df,
                         double *dg) {
  const opt_view *v = ctx;
  size_t n = v->p->n_vars, m = v->p->n_constraints;
  double x[LHD_OPT_MAX_VARIABLES];
  lhd_design_from_scaled(v->p, u, x);
  lhd_design_eval e;
  int status = df ? lhd_design_gradient(v->p, x, 1e-5, &e, df, dg, NULL)
                  : lhd_design_evaluate(v->p, x, &e, NULL, NULL);
  if (status) return status;
  for (size_t k = 0; k < 2; k++) {
    f[k] = e.f[k] / v->f_base[k];
    for (size_t i = 0; df && i < n; i++) df[k * n + i] /= v->f_base[k];
  }
  for (size_t j = 0; j < m; j++) {
    g[j] = e.g[j] / e.g_scale[j];
    for (size_t i = 0; df && i < n; i++) dg[j * n + i] /= e.g_scale[j];
  }
  return LHD_OK;
}

static int view_eval(void *ctx, const double *u, double f[2], double *g) {
  return view_gradient(ctx, u, f, g, NULL, NULL);
}

/* SLSQP on the quarter car (minimum A(8) under the travel, lift-off, sag, band and damping
 * constraints) with the analytic gradients and with finite differences: the same optimum. */
static void test_optimizer_analytic_vs_fd(void **state) {
  (void)state;
  static qc_problem q;
  qc_build(&q);
  lhd_design_problem *p = &q.p;
  p->n_vars = 2; /* suspension kz, cz */
  p->constraints[0].fraction_of_stroke = 0.1; /* an active travel limit */
  double x0[2] = {16000, 1000}, lo[2], hi[2];
  opt_view view = {p, {0, 0}};
  lhd_design_eval e0;
  assert_int_equal(lhd_design_evaluate(p, x0, &e0, NULL, NULL), LHD_OK);
  view.f_base[0] = e0.f[0];
  view.f_base[1] = e0.f[1];
  lhd_opt_problem op = {.n = 2, .n_constraints = p->n_constraints, .eval = view_eval,
                        .gradient = view_gradient, .ctx = &view};
  for (size_t i = 0; i < 2; i++) {
    lo[i] = p->vars[i].lower;
    hi[i] = p->vars[i].upper;
  }
  lhd_design_to_scaled(p, lo, op.lower);
  lhd_design_to_scaled(p, hi, op.upper);
  lhd_design_to_scaled(p, x0, op.start);
  lhd_opt_settings s;
  lhd_opt_settings_default(&s);
  s.starts = 1;
  s.max_evaluations = 2000;
  lhd_opt_point a, f;
  s.gradient = LHD_OPT_GRADIENT_ANALYTIC;
  assert_int_equal(lhd_opt_minimize(&op, &s, 0, NAN, 0, &a), LHD_OK);
  s.gradient = LHD_OPT_GRADIENT_FINITE_DIFFERENCE;
  assert_int_equal(lhd_opt_minimize(&op, &s, 0, NAN, 0, &f), LHD_OK);
  print_message("analytic: u %.8f %.8f f %.10f (%zu evaluations); finite differences: u %.8f "
                "%.8f f %.10f (%zu)\n", a.u[0], a.u[1], a.f[0], a.evaluations, f.u[0], f.u[1],
                f.f[0], f.evaluations);
  assert_true(a.feasible && f.feasible);
  assert_true(a.g[0] > -1e-6); /* the travel limit is active */
  assert_close(a.f[0], f.f[0], 1e-7);
  for (size_t i = 0; i < 2; i++) assert_close_abs(a.u[i], f.u[i], 1e-4);
  assert_true(a.evaluations < f.evaluations);
  lhd_vehicle_free(&q.veh);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_filter_cache_bit_identical),
      cmocka_unit_test(test_quarter_car),
      cmocka_unit_test(test_default_vehicle),
      cmocka_unit_test(test_optimizer_analytic_vs_fd),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
