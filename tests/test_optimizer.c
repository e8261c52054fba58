/* The NLopt driver on the quarter car, whose r.m.s. responses have closed forms on a
 * white-velocity road (Gobbi & Mastinu 2001): body acceleration mean square
 * W [c^2 kt + k^2 (ms + mu)] / (2 c ms^2), minimal at c* = k sqrt((ms + mu) / kt); suspension
 * travel mean square W (ms + mu) / (2 c), decreasing in c. The model is evaluated by lhdopt's
 * covariance path; the closed forms are the oracle. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_optimizer.h"
#include "lhd_response.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

static const double MS = 250, MU = 35, K = 16000, KT = 160000;

typedef struct {
  lhd_vehicle veh;
  lhd_road road;
  double speed;
  double travel_limit; /* m r.m.s.; 0 = unconstrained */
  size_t evaluations;
} quarter_car;

static double W_of(const quarter_car *qc) {
  return 2 * LHD_PI * LHD_PI * qc->road.gd_n0_m3 * LHD_ROAD_N0 * LHD_ROAD_N0 * qc->speed;
}

/* u = log10(c): f0 = body acceleration r.m.s., f1 = suspension travel r.m.s. */
static int qc_eval(void *ctx, const double *u, double f[2], double *g) {
  quarter_car *qc = ctx;
  static const int unweighted[3] = {LHD_RESPONSE_UNWEIGHTED, LHD_RESPONSE_UNWEIGHTED,
                                    LHD_RESPONSE_UNWEIGHTED};
  int status = lhd_vehicle_param_set(&qc->veh, "suspension.cz", pow(10.0, u[0]));
  lhd_model model;
  if (!status) status = lhd_model_assemble(&qc->veh, 0, &model, NULL);
  if (status) return status;
  lhd_output *outs;
  size_t n_out;
  double rms[4];
  status = lhd_response_outputs(&qc->veh, &model, &outs, &n_out);
  lhd_response_input in = {.speed_m_s = qc->speed, .road = &qc->road, .weightings = unweighted};
  lhd_response_result res = {.output_rms = rms};
  if (!status)
    status = lhd_response_evaluate(&qc->veh, &model, outs, n_out, &in, LHD_RESPONSE_COVARIANCE, &res);
  free(outs);
  lhd_model_free(&model);
  if (status) return status;
  f[0] = res.aw_m_s2[2];
  f[1] = rms[0]; /* suspension_dz comes first: it is the first connection */
  if (qc->travel_limit > 0) g[0] = f[1] / qc->travel_limit - 1.0;
  qc->evaluations++;
  return LHD_OK;
}

static void qc_setup(quarter_car *qc, lhd_opt_problem *p, double travel_limit) {
  char path[1024];
  lhd_diag msg;
  memset(qc, 0, sizeof *qc);
  assert_int_equal(lhd_vehicle_file_load(bundled_vehicle("quarter-car.yaml", path, sizeof path),
                                         &qc->veh, &msg),
                   LHD_OK);
  assert_int_equal(lhd_road_iso8608('C', &qc->road), LHD_OK);
  qc->road.n_min_cycles_per_m = 1e-5; /* white road velocity to within 1e-8 at the body mode */
  qc->speed = 10.0;
  qc->travel_limit = travel_limit;
  memset(p, 0, sizeof *p);
  p->n = 1;
  p->lower[0] = 2.0; /* c from 100 to 10000 N s/m */
  p->upper[0] = 4.0;
  p->start[0] = 3.5;
  p->n_constraints = travel_limit > 0 ? 1 : 0;
  p->eval = qc_eval;
  p->ctx = qc;
}

static double c_optimal(void) { return K * sqrt((MS + MU) / KT); }

static void test_optimal_damping(void **state) {
  (void)state;
  static const enum lhd_opt_algorithm algs[] = {LHD_OPT_SLSQP, LHD_OPT_MMA, LHD_OPT_COBYLA};
  for (size_t a = 0; a < 3; a++) {
    quarter_car qc;
    lhd_opt_problem p;
    lhd_opt_settings s;
    qc_setup(&qc, &p, 0.0);
    lhd_opt_settings_default(&s);
    s.algorithm = algs[a];
    s.starts = 2;
    s.max_evaluations = 400;
    lhd_opt_point best;
    assert_int_equal(lhd_opt_minimize(&p, &s, 0, NAN, 0, &best), LHD_OK);
    double c = pow(10.0, best.u[0]);
    print_message("%s: c = %.6f N s/m (closed form %.6f), %zu evaluations, %s\n",
                  lhd_opt_algorithm_name(algs[a]), c, c_optimal(), best.evaluations,
                  lhd_opt_code_name(best.nlopt_code));
    assert_true(best.feasible);
    assert_close(c, c_optimal(), 1e-4);
    double W = W_of(&qc), copt = c_optimal();
    double f_exact = sqrt(W * (copt * copt * KT + K * K * (MS + MU)) / (2 * copt * MS * MS));
    assert_close(best.f[0], f_exact, 1e-8);
    lhd_vehicle_free(&qc.veh);
  }
}

/* The global, stochastic ISRES: seeded, so two runs give the same point; close to c*. */
static void test_isres_seeded(void **state) {
  (void)state;
  lhd_opt_point best[2];
  for (int run = 0; run < 2; run++) {
    quarter_car qc;
    lhd_opt_problem p;
    lhd_opt_settings s;
    qc_setup(&qc, &p, 0.0);
    lhd_opt_settings_default(&s);
    s.algorithm = LHD_OPT_ISRES;
    s.starts = 1;
    s.seed = 42;
    s.max_evaluations = 1500;
    assert_int_equal(lhd_opt_minimize(&p, &s, 0, NAN, 0, &best[run]), LHD_OK);
    lhd_vehicle_free(&qc.veh);
  }
  assert_true(best[0].u[0] == best[1].u[0] && best[0].f[0] == best[1].f[0]);
  assert_true(best[0].feasible);
  /* a stochastic search stops near, not at, the optimum: 1 % in c is 5e-5 in r.m.s. */
  assert_close(pow(10.0, best[0].u[0]), c_optimal(), 1e-2);
}

/* With r.m.s. travel limited below its value at c*, the limit is active: c = c_t with
 * W (ms + mu) / (2 c_t) = limit^2, and KKT holds: grad f + mu grad g = 0 with mu >= 0. */
static void test_active_travel_limit_kkt(void **state) {
  (void)state;
  quarter_car qc;
  lhd_opt_problem p;
  lhd_opt_settings s;
  qc_setup(&qc, &p, 1.0);
  double W = W_of(&qc), c_t = 2.0 * c_optimal();
  qc.travel_limit = sqrt(W * (MS + MU) / (2 * c_t));
  lhd_opt_settings_default(&s);
  lhd_opt_point best;
  assert_int_equal(lhd_opt_minimize(&p, &s, 0, NAN, 0, &best), LHD_OK);
  double c = pow(10.0, best.u[0]);
  assert_true(best.feasible);
  assert_close(c, c_t, 1e-4);
  assert_close_abs(best.g[0], 0.0, 1e-6);
  /* KKT from the closed forms: df/dc > 0 at c_t > c*, dg/dc < 0, so mu = -f'/g' > 0 */
  double num = c * c * KT + K * K * (MS + MU);
  double f = sqrt(W * num / (2 * c * MS * MS));
  double dfdc = W * (2 * c * KT * c - num) / (2 * c * c * MS * MS) / (2 * f);
  double travel = sqrt(W * (MS + MU) / (2 * c));
  double dgdc = -0.5 * travel / c / qc.travel_limit;
  double mu = -dfdc / dgdc;
  assert_true(mu > 0.0);
  /* the stationarity residual of the Lagrangian, in the optimizer's variable log10 c */
  double df[2], dg[1];
  assert_int_equal(lhd_opt_gradient(&p, &s, best.u, df, dg), LHD_OK);
  assert_close_abs(df[0] + mu * dg[0], 0.0, 1e-4 * fabs(df[0]));
  lhd_vehicle_free(&qc.veh);
}

/* The driver's finite-difference gradient against the closed form's derivative. */
static void test_gradient_matches_closed_form(void **state) {
  (void)state;
  quarter_car qc;
  lhd_opt_problem p;
  lhd_opt_settings s;
  qc_setup(&qc, &p, 0.0);
  lhd_opt_settings_default(&s);
  double W = W_of(&qc);
  for (double u = 2.2; u < 4.0; u += 0.4) {
    double df[2], c = pow(10.0, u);
    assert_int_equal(lhd_opt_gradient(&p, &s, &u, df, NULL), LHD_OK);
    double num = c * c * KT + K * K * (MS + MU);
    double f = sqrt(W * num / (2 * c * MS * MS));
    double dfdc = W * (2 * c * KT * c - num) / (2 * c * c * MS * MS) / (2 * f);
    double travel = sqrt(W * (MS + MU) / (2 * c)), dtdc = -0.5 * travel / c;
    double dc_du = c * log(10.0);
    assert_close(df[0], dfdc * dc_du, 1e-6);
    assert_close(df[1], dtdc * dc_du, 1e-6);
  }
  lhd_vehicle_free(&qc.veh);
}

/* Acceleration against travel: the front is non-dominated and monotone, and its end points are
 * the single-objective optima (c* for acceleration, the upper bound of c for travel). */
static void test_pareto_front(void **state) {
  (void)state;
  quarter_car qc;
  lhd_opt_problem p;
  lhd_opt_settings s;
  qc_setup(&qc, &p, 0.0);
  lhd_opt_settings_default(&s);
  s.starts = 1;
  lhd_opt_point *front;
  size_t n = 0;
  assert_int_equal(lhd_opt_pareto(&p, &s, 7, &front, &n), LHD_OK);
  assert_true(n >= 6);
  for (size_t i = 0; i + 1 < n; i++) {
    assert_true(front[i].f[1] < front[i + 1].f[1]); /* travel increases ... */
    assert_true(front[i].f[0] > front[i + 1].f[0]); /* ... as acceleration decreases */
  }
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++)
      if (i != j) assert_false(front[j].f[0] <= front[i].f[0] && front[j].f[1] <= front[i].f[1]);
  assert_close(pow(10.0, front[0].u[0]), 1e4, 1e-6);          /* min travel: largest damping */
  assert_close(pow(10.0, front[n - 1].u[0]), c_optimal(), 1e-4); /* min acceleration */
  free(front);
  lhd_vehicle_free(&qc.veh);
}

/* Two objectives that are maxima of smooth parts, with optima where parts tie: f0 the largest
 * squared distance from u to the vertices P of a triangle, f1 = max(1 - u1 + u0, 1 - u1 - u0)
 * = 1 - u1 + |u0|, and one inactive constraint u0 <= 1.8. ctx counts the evaluations. */
static const double P[3][2] = {{1, 0}, {-0.5, 0.8}, {-0.5, -0.8}};

static int kinked_components(void *ctx, const double *u, double f[2], double *g, double *c,
                             double *df, double *dg, double *dc) {
  ++*(size_t *)ctx;
  double parts[5], dparts[5][2] = {{0, 0}, {0, 0}, {0, 0}, {1, -1}, {-1, -1}};
  for (int r = 0; r < 3; r++) {
    double d0 = u[0] - P[r][0], d1 = u[1] - P[r][1];
    parts[r] = d0 * d0 + d1 * d1;
    dparts[r][0] = 2 * d0;
    dparts[r][1] = 2 * d1;
  }
  parts[3] = 1 - u[1] + u[0];
  parts[4] = 1 - u[1] - u[0];
  memcpy(c, parts, sizeof parts);
  int first[2] = {0, 3}, count[2] = {3, 2};
  for (int k = 0; k < 2; k++) {
    int at = first[k]; /* the first of a tie: a one-sided derivative at the kink */
    for (int r = first[k] + 1; r < first[k] + count[k]; r++)
      if (parts[r] > parts[at]) at = r;
    f[k] = parts[at];
    for (int i = 0; df && i < 2; i++) df[k * 2 + i] = dparts[at][i];
  }
  g[0] = u[0] - 1.8;
  if (dg) {
    dg[0] = 1;
    dg[1] = 0;
  }
  for (int r = 0; dc && r < 5; r++) memcpy(dc + 2 * r, dparts[r], sizeof dparts[r]);
  return LHD_OK;
}

static int kinked_gradient(void *ctx, const double *u, double f[2], double *g, double *df,
                           double *dg) {
  double c[5], dc[10];
  return kinked_components(ctx, u, f, g, c, df, dg, df ? dc : NULL);
}

static int kinked_eval(void *ctx, const double *u, double f[2], double *g) {
  return kinked_gradient(ctx, u, f, g, NULL, NULL);
}

/* SLSQP with analytic gradients on the kinked problem, with the budget of a default-study
 * sweep point (26 gradient steps here): in epigraph form it converges onto the ties, to the
 * closed-form optima: min f0 at the triangle's circumcentre (0.11 / 3, 0), where the three
 * distances are equal, f0 = (1 - 0.11 / 3)^2; min f0 s.t. f1 <= 0.5 (u1 >= 0.5 + |u0|) at
 * (0, 0.5), the third vertex's distance 0.25 + 1.69; min f1 = -1 at (0, 2). Without the parts
 * (min max directly, one-sided derivatives) the first ends 1e-2 above its optimum. */
static void test_epigraph_on_tie(void **state) {
  (void)state;
  size_t evaluations = 0;
  lhd_opt_problem p = {.n = 2, .lower = {-2, -2}, .upper = {2, 2}, .start = {1.5, 1.5},
                       .n_constraints = 1, .eval = kinked_eval, .gradient = kinked_gradient,
                       .components = kinked_components, .n_components = {3, 2},
                       .ctx = &evaluations};
  lhd_opt_settings s;
  lhd_opt_settings_default(&s);
  s.gradient = LHD_OPT_GRADIENT_ANALYTIC;
  s.starts = 1;
  s.max_evaluations = 125;
  double x = 0.11 / 3;
  const struct {
    int objective;
    double eps, f, u0, u1;
  } cases[] = {{0, NAN, (1 - x) * (1 - x), x, 0.0}, {0, 0.5, 1.94, 0.0, 0.5},
               {1, NAN, -1.0, 0.0, 2.0}};
  for (size_t i = 0; i < 3; i++) {
    lhd_opt_point best;
    assert_int_equal(lhd_opt_minimize(&p, &s, cases[i].objective, cases[i].eps, 0, &best),
                     LHD_OK);
    print_message("case %zu: u %.9f %.9f, f %.12g, %s\n", i, best.u[0], best.u[1],
                  best.f[cases[i].objective], lhd_opt_code_name(best.nlopt_code));
    assert_true(best.feasible);
    assert_close_abs(best.f[cases[i].objective], cases[i].f, 1e-6);
    assert_close_abs(best.u[0], cases[i].u0, 1e-6);
    assert_close_abs(best.u[1], cases[i].u1, 1e-6);
  }
  /* finite differences keep the plain form: the problem's parts are not asked for */
  evaluations = 0;
  p.components = NULL;
  s.gradient = LHD_OPT_GRADIENT_FINITE_DIFFERENCE;
  lhd_opt_point plain;
  assert_int_equal(lhd_opt_minimize(&p, &s, 0, NAN, 0, &plain), LHD_OK);
  size_t without = evaluations;
  evaluations = 0;
  p.components = kinked_components;
  lhd_opt_point with;
  assert_int_equal(lhd_opt_minimize(&p, &s, 0, NAN, 0, &with), LHD_OK);
  assert_int_equal(evaluations, without);
  assert_memory_equal(with.u, plain.u, 2 * sizeof *plain.u);
}

/* Non-dominated filter on a hand-made set. */
static void test_nondominated_filter(void **state) {
  (void)state;
  lhd_opt_point pts[6];
  memset(pts, 0, sizeof pts);
  double f[6][2] = {{3, 1}, {2, 2}, {2.5, 2.5}, {1, 3}, {1, 3}, {4, 0.5}};
  for (int i = 0; i < 6; i++) memcpy(pts[i].f, f[i], sizeof f[i]);
  size_t n = lhd_opt_nondominated(pts, 6);
  assert_int_equal(n, 4); /* (2.5, 2.5) is dominated by (2, 2); the duplicate (1, 3) kept once */
  assert_true(pts[0].f[1] == 0.5 && pts[1].f[1] == 1 && pts[2].f[1] == 2 && pts[3].f[1] == 3);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_optimal_damping),
      cmocka_unit_test(test_isres_seeded),
      cmocka_unit_test(test_active_travel_limit_kkt),
      cmocka_unit_test(test_gradient_matches_closed_form),
      cmocka_unit_test(test_pareto_front),
      cmocka_unit_test(test_nondominated_filter),
      cmocka_unit_test(test_epigraph_on_tie),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
