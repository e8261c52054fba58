/* The study-level design problem (optim/lhd_design_problem.h) on the textbook quarter car,
 * whose responses on a white-velocity road have closed forms (Gobbi & Mastinu 2001): suspension
 * travel mean square W (ms + mu) / (2 c), W = 2 pi^2 Gd(n0) n0^2 v; static suspension
 * deflection ms g / ks (the suspension carries the sprung mass); body-bounce frequency from the
 * roots of ms mu l^2 - [ms (ks + kt) + mu ks] l + ks kt = 0. Also the named-parameter design
 * variables, their log scaling and the metric table. The body-bounce damping ratio comes from
 * the characteristic quartic det(l^2 M + l C + K) = 0, solved by Newton's method. */
#include <complex.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_response.h"
#include "lhd_road.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

static const double MS = 250, MU = 35, KS = 16000, CS = 1000, KT = 160000;
static const double SPEED = 10.0;

typedef struct {
  lhd_vehicle veh;
  lhd_scenario sc;
  lhd_ensemble ens;
  lhd_design_problem p;
} qc_problem;

static void qc_setup(qc_problem *q) {
  char path[1024];
  lhd_diag msg;
  memset(q, 0, sizeof *q);
  int status = lhd_vehicle_file_load(bundled_vehicle("quarter-car.yaml", path, sizeof path),
                                     &q->veh, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  snprintf(q->sc.name, sizeof q->sc.name, "c10");
  assert_int_equal(lhd_road_iso8608('C', &q->sc.road), LHD_OK);
  q->sc.road.n_min_cycles_per_m = 1e-5; /* white road velocity at the body mode */
  q->sc.speed_m_s = SPEED;
  q->sc.hours = 8.0;
  for (size_t f = 0; f < LHD_OPERATING_FORCES_MAX; f++) q->sc.force_scale[f] = 1.0;
  q->ens.scenarios = &q->sc;
  q->ens.n_scenarios = 1;
  q->p.vehicle = &q->veh;
  q->p.ensemble = &q->ens;
  q->p.method = LHD_RESPONSE_COVARIANCE;
  q->p.threads = 1;
}

static double W_road(const qc_problem *q, double class_offset) {
  return 2 * LHD_PI * LHD_PI * q->sc.road.gd_n0_m3 * pow(4.0, class_offset) * LHD_ROAD_N0 *
         LHD_ROAD_N0 * SPEED;
}

/* Body-bounce frequency (lower root) of the 2-DOF quarter car with sprung mass ms, Hz. */
static double bounce_hz_of(double ks, double ms) {
  double a = ms * MU, b = -(ms * (ks + KT) + MU * ks), c = ks * KT;
  double l1 = (-b - sqrt(b * b - 4 * a * c)) / (2 * a);
  return sqrt(l1) / (2 * LHD_PI);
}

static double bounce_hz(double ks) { return bounce_hz_of(ks, MS); }

static void add_var(lhd_design_problem *p, const char *param, double lo, double hi,
                    enum lhd_scale scale) {
  lhd_design_variable *v = &p->vars[p->n_vars++];
  snprintf(v->param, sizeof v->param, "%s", param);
  v->lower = lo;
  v->upper = hi;
  v->scale = scale;
}

static void test_apply_and_scaling(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  add_var(&q.p, "suspension.kz", 5e3, 5e4, LHD_SCALE_LOG);
  add_var(&q.p, "suspension.cz", 200, 5000, LHD_SCALE_LINEAR);
  add_var(&q.p, "sprung.mass", 100, 400, LHD_SCALE_LOG);
  double base;
  assert_int_equal(lhd_design_baseline(&q.p, 0, &base), LHD_OK);
  assert_true(base == KS);
  assert_int_equal(lhd_design_baseline(&q.p, 1, &base), LHD_OK);
  assert_true(base == CS);
  assert_int_equal(lhd_design_baseline(&q.p, 2, &base), LHD_OK);
  assert_true(base == MS);
  assert_int_equal(lhd_design_baseline(&q.p, 3, &base), LHD_EINVAL);

  double x[3] = {23000, 1750, 310}, got;
  lhd_vehicle v;
  assert_int_equal(lhd_design_apply(&q.p, x, &v), LHD_OK);
  assert_int_equal(lhd_vehicle_param_get(&v, "suspension.kz", &got), LHD_OK);
  assert_true(got == 23000);
  assert_int_equal(lhd_vehicle_param_get(&v, "suspension.cz", &got), LHD_OK);
  assert_true(got == 1750);
  assert_int_equal(lhd_vehicle_param_get(&v, "sprung.mass", &got), LHD_OK);
  assert_true(got == 310);
  assert_int_equal(lhd_vehicle_param_get(&v, "tyre.kz", &got), LHD_OK);
  assert_true(got == KT);
  lhd_vehicle_free(&v);
  /* the baseline machine is not modified; x = NULL is the machine as built */
  assert_int_equal(lhd_vehicle_param_get(&q.veh, "suspension.kz", &got), LHD_OK);
  assert_true(got == KS);
  assert_int_equal(lhd_design_apply(&q.p, NULL, &v), LHD_OK);
  assert_int_equal(lhd_vehicle_param_get(&v, "suspension.cz", &got), LHD_OK);
  assert_true(got == CS);
  lhd_vehicle_free(&v);

  /* log variables: u = log10 x, x = 10^u */
  double u[3];
  const double xs[3] = {1.0e4, 1234.5, 1.0e2};
  lhd_design_to_scaled(&q.p, xs, u);
  assert_true(u[0] == 4.0);
  assert_true(u[1] == 1234.5);
  assert_true(u[2] == 2.0);
  const double us[3] = {3.0, 777.25, -1.0};
  double xb[3], ub[3];
  lhd_design_from_scaled(&q.p, us, xb);
  assert_true(xb[0] == 1000.0);
  assert_true(xb[1] == 777.25);
  assert_close(xb[2], 0.1, 1e-15);
  lhd_design_to_scaled(&q.p, xb, ub);
  assert_true(ub[0] == 3.0);
  assert_true(ub[1] == 777.25);
  assert_close_abs(ub[2], -1.0, 1e-15);
  double x2[3] = {23000, 1750, 310}, u2[3], x3[3];
  lhd_design_to_scaled(&q.p, x2, u2);
  assert_close(u2[0], 4.0 + log10(2.3), 1e-15);
  assert_close(u2[2], 2.0 + log10(3.1), 1e-15);
  lhd_design_from_scaled(&q.p, u2, x3);
  for (size_t i = 0; i < 3; i++) assert_close(x3[i], x2[i], 4e-15);

  /* columns and units */
  lhd_design_problem_name_columns(&q.p);
  assert_string_equal(q.p.vars[0].column, "suspension_kz_N_per_m");
  assert_string_equal(q.p.vars[1].column, "suspension_cz_N_s_per_m");
  assert_string_equal(q.p.vars[2].column, "sprung_mass_kg");
  assert_string_equal(lhd_param_unit("seat.krx"), "N_m_per_rad");
  assert_string_equal(lhd_param_unit("seat.cry"), "N_m_s_per_rad");
  assert_string_equal(lhd_param_unit(LHD_ROAD_CLASS_OFFSET), "classes");

  /* an unknown parameter is refused and nothing is returned */
  add_var(&q.p, "nosuch.kz", 1, 2, LHD_SCALE_LINEAR);
  double x4[4] = {23000, 1750, 310, 1.5};
  assert_int_equal(lhd_design_apply(&q.p, x4, &v), LHD_ENOTFOUND);
  assert_int_equal(lhd_design_baseline(&q.p, 3, &base), LHD_ENOTFOUND);
  lhd_vehicle_free(&q.veh);
}

/* Bounds: 1e-3 of the scaled range (log10 for a log variable) counts as on the bound. */
static void test_at_bound(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  add_var(&q.p, "suspension.kz", 1e3, 1e5, LHD_SCALE_LOG);  /* scaled range 2 decades */
  add_var(&q.p, "suspension.cz", 100, 300, LHD_SCALE_LINEAR);
  assert_int_equal(lhd_design_at_bound(&q.p, 0, 1e3), -1);
  assert_int_equal(lhd_design_at_bound(&q.p, 0, 1e3 * pow(10, 1.9e-3)), -1);
  assert_int_equal(lhd_design_at_bound(&q.p, 0, 1e3 * pow(10, 2.1e-3)), 0);
  assert_int_equal(lhd_design_at_bound(&q.p, 0, 1e5 / pow(10, 1.9e-3)), 1);
  assert_int_equal(lhd_design_at_bound(&q.p, 1, 299.9), 1);
  assert_int_equal(lhd_design_at_bound(&q.p, 1, 299.5), 0);
  assert_int_equal(lhd_design_at_bound(&q.p, 2, 1.0), 0);
  /* the quarter car moves only vertically: its A(8) is A(8)z */
  lhd_design_eval ev;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL), LHD_OK);
  assert_int_equal(ev.a8_axis, 2);
  assert_true(ev.a8_axis_m_s2[2] == ev.f[0]);
  assert_true(ev.a8_axis_m_s2[0] == 0 && ev.a8_axis_m_s2[1] == 0);
  lhd_vehicle_free(&q.veh);
}

static void test_metric_table(void **state) {
  (void)state;
  static const struct {
    enum lhd_metric_kind kind;
    const char *name, *unit;
  } expect[LHD_METRIC_COUNT] = {
      {LHD_METRIC_A8, "a8", "m_per_s2"},
      {LHD_METRIC_A8_VECTOR, "a8_vector", "m_per_s2"},
      {LHD_METRIC_A8_X, "a8_x", "m_per_s2"},
      {LHD_METRIC_A8_Y, "a8_y", "m_per_s2"},
      {LHD_METRIC_A8_Z, "a8_z", "m_per_s2"},
      {LHD_METRIC_VDV8, "vdv8", "m_per_s1_75"},
      {LHD_METRIC_WORST_AV, "worst_av", "m_per_s2"},
      {LHD_METRIC_TRAVEL, "travel", "m"},
      {LHD_METRIC_TYRE_LOAD_RATIO, "tyre_load_ratio", "1"},
  };
  for (size_t i = 0; i < LHD_METRIC_COUNT; i++) {
    const lhd_metric_info *row = lhd_metric_info_of(expect[i].kind);
    assert_non_null(row);
    assert_int_equal(row->kind, expect[i].kind);
    assert_string_equal(row->name, expect[i].name);
    assert_string_equal(row->unit, expect[i].unit);
    assert_ptr_equal(lhd_metric_lookup(expect[i].name), row);
    lhd_metric m = {.kind = expect[i].kind};
    assert_string_equal(lhd_metric_unit(&m), expect[i].unit);
    if (expect[i].kind == LHD_METRIC_TRAVEL || expect[i].kind == LHD_METRIC_TYRE_LOAD_RATIO) {
      assert_null(row->column);
    } else {
      assert_non_null(row->column);
      size_t lc = strlen(row->column), lu = strlen(row->unit);
      assert_true(lc > lu + 1);
      assert_string_equal(row->column + lc - lu, row->unit);
      assert_int_equal(row->column[lc - lu - 1], '_');
      assert_memory_equal(row->column, row->name, strlen(row->name));
    }
  }
  assert_null(lhd_metric_lookup("A8"));
  assert_null(lhd_metric_lookup(""));
  assert_null(lhd_metric_lookup("a8 "));
  assert_null(lhd_metric_lookup("travel_m"));
  lhd_constraint c = {.kind = LHD_CONSTRAINT_TRAVEL};
  assert_string_equal(lhd_constraint_unit(&c), "m");
  c.kind = LHD_CONSTRAINT_TYRE_LIFT_OFF;
  assert_string_equal(lhd_constraint_unit(&c), "N");
  c.kind = LHD_CONSTRAINT_STATIC_DEFLECTION;
  assert_string_equal(lhd_constraint_unit(&c), "m");
  c.kind = LHD_CONSTRAINT_FREQUENCY_BAND;
  assert_string_equal(lhd_constraint_unit(&c), "Hz");
}

/* Objectives travel (3 sigma) and a8_z, constraints travel (given limit and a fraction of the
 * stroke), static deflection and frequency band, at the baseline and at a design. */
static void fill_quarter_car_problem(qc_problem *q) {
  lhd_design_problem *p = &q->p;
  p->objectives[0] = (lhd_metric){.kind = LHD_METRIC_TRAVEL, .direction = LHD_DOF_Z, .sigma = 3};
  snprintf(p->objectives[0].connection, LHD_NAME_MAX, "suspension");
  p->objectives[1] = (lhd_metric){.kind = LHD_METRIC_A8_Z};
  lhd_constraint *c = p->constraints;
  c[0] = (lhd_constraint){.kind = LHD_CONSTRAINT_TRAVEL, .direction = LHD_DOF_Z, .sigma = 3,
                          .limit = 0.05};
  snprintf(c[0].name, LHD_NAME_MAX, "travel");
  snprintf(c[0].target, LHD_NAME_MAX, "suspension");
  c[1] = (lhd_constraint){.kind = LHD_CONSTRAINT_TRAVEL, .direction = LHD_DOF_Z, .sigma = 2,
                          .fraction_of_stroke = 0.5};
  snprintf(c[1].name, LHD_NAME_MAX, "travel_stroke");
  snprintf(c[1].target, LHD_NAME_MAX, "suspension");
  c[2] = (lhd_constraint){.kind = LHD_CONSTRAINT_STATIC_DEFLECTION, .direction = LHD_DOF_Z,
                          .limit = 0.1, .load_case = -1};
  snprintf(c[2].name, LHD_NAME_MAX, "sag");
  snprintf(c[2].target, LHD_NAME_MAX, "suspension");
  c[3] = (lhd_constraint){.kind = LHD_CONSTRAINT_FREQUENCY_BAND, .direction = LHD_DOF_Z,
                          .lower_hz = 1.0, .upper_hz = 1.5};
  snprintf(c[3].name, LHD_NAME_MAX, "bounce");
  snprintf(c[3].target, LHD_NAME_MAX, "sprung");
  p->n_constraints = 4;
}

static void check_quarter_car(const qc_problem *q, const double *x, double ks, double cs,
                              double class_offset) {
  lhd_design_eval ev;
  lhd_ensemble_result r;
  assert_int_equal(lhd_design_evaluate(&q->p, x, &ev, &r, NULL), LHD_OK);
  assert_int_equal(ev.status, LHD_OK);
  double g0 = q->veh.gravity_m_per_s2;
  double rms = sqrt(W_road(q, class_offset) * (MS + MU) / (2 * cs));
  print_message("c = %g: 3 sigma travel %.6e m, closed form %.6e m\n", cs, ev.f[0], 3 * rms);
  assert_close(ev.f[0], 3 * rms, 1e-3);
  assert_close_abs(ev.g[0], 3 * rms - 0.05, 1e-3 * 3 * rms);
  assert_true(ev.g_scale[0] == 0.05);
  assert_close_abs(ev.g[1], 2 * rms - 0.5 * 0.16, 1e-3 * 2 * rms);
  assert_close(ev.g_scale[1], 0.08, 1e-15);
  assert_close_abs(ev.g[2], MS * g0 / ks - 0.1, 1e-12);
  assert_true(ev.g_scale[2] == 0.1);
  double f = bounce_hz(ks);
  assert_true(f > 1.0 && f < 1.5); /* inside the band: the constraint is violated */
  assert_close_abs(ev.g[3], fmin(f - 1.0, 1.5 - f), 1e-10);
  assert_close(ev.g_scale[3], 0.5, 1e-15);
  /* a8_z over one 8 h scenario is the scenario's Wk-weighted r.m.s. */
  lhd_vehicle v;
  assert_int_equal(lhd_design_apply(&q->p, x, &v), LHD_OK);
  lhd_model model;
  assert_int_equal(lhd_model_assemble(&v, 0, &model, NULL), LHD_OK);
  lhd_output *outs;
  size_t n_out;
  assert_int_equal(lhd_response_outputs(&v, &model, &outs, &n_out), LHD_OK);
  lhd_road road = q->sc.road;
  road.gd_n0_m3 *= pow(4.0, class_offset);
  lhd_response_input in = {.speed_m_s = SPEED, .road = &road};
  lhd_response_result res = {0};
  assert_int_equal(
      lhd_response_evaluate(&v, &model, outs, n_out, &in, LHD_RESPONSE_COVARIANCE, &res), LHD_OK);
  assert_close(ev.f[1], res.aw_m_s2[2], 1e-12);
  assert_close(r.exposure.a8_axis_m_s2[2], res.aw_m_s2[2], 1e-12);
  free(outs);
  lhd_model_free(&model);
  lhd_vehicle_free(&v);
  lhd_ensemble_result_free(&r);
}

static void test_evaluate_quarter_car(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  fill_quarter_car_problem(&q);
  check_quarter_car(&q, NULL, KS, CS, 0.0);
  /* a design: stiffer, more damped suspension */
  add_var(&q.p, "suspension.kz", 5e3, 5e4, LHD_SCALE_LOG);
  add_var(&q.p, "suspension.cz", 200, 5000, LHD_SCALE_LOG);
  const double x[2] = {21000, 1600};
  check_quarter_car(&q, x, 21000, 1600, 0.0);
  /* the road pseudo-parameter: one class rougher = Gd x 4, travel x 2 */
  add_var(&q.p, LHD_ROAD_CLASS_OFFSET, -2, 2, LHD_SCALE_LINEAR);
  const double xr[3] = {21000, 1600, 1.0};
  check_quarter_car(&q, xr, 21000, 1600, 1.0);
  double base;
  assert_int_equal(lhd_design_baseline(&q.p, 2, &base), LHD_OK);
  assert_true(base == 0.0);
  lhd_vehicle_free(&q.veh);
}

/* Body-bounce damping ratio of the quarter car from the characteristic quartic
 *   ms mu l^4 + cs (ms + mu) l^3 + (ms (ks + kt) + mu ks) l^2 + cs kt l + ks kt = 0
 * by Newton's method from the undamped bounce root: zeta = -Re l / |l|. */
static double bounce_zeta(double ks, double cs) {
  const double a[5] = {MS * MU, cs * (MS + MU), MS * (ks + KT) + MU * ks, cs * KT, ks * KT};
  double complex l = I * 2 * LHD_PI * bounce_hz(ks);
  for (int it = 0; it < 100; it++) {
    double complex p = a[0], dp = 0;
    for (int k = 1; k < 5; k++) {
      dp = dp * l + p;
      p = p * l + a[k];
    }
    l -= p / dp;
  }
  return -creal(l) / cabs(l);
}

/* The damping ratio of a connection's own mode: the suspension's is the body bounce. */
static void test_damping_ratio_constraint(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  lhd_constraint *c = &q.p.constraints[0];
  snprintf(c->name, LHD_NAME_MAX, "suspension_damping");
  c->kind = LHD_CONSTRAINT_DAMPING_RATIO;
  snprintf(c->target, LHD_NAME_MAX, "suspension");
  c->direction = LHD_DOF_Z;
  c->lower = 0.1;
  c->upper = 0.9;
  q.p.n_constraints = 1;
  lhd_design_problem_name_columns(&q.p);
  assert_string_equal(c->column, "suspension_damping_1");
  add_var(&q.p, "suspension.cz", 200, 5000, LHD_SCALE_LOG);
  const double cs[3] = {400, 1000, 3000};
  for (int k = 0; k < 3; k++) {
    lhd_design_eval ev;
    assert_int_equal(lhd_design_evaluate(&q.p, &cs[k], &ev, NULL, NULL), LHD_OK);
    double zeta = bounce_zeta(KS, cs[k]);
    print_message("cs %g N s/m: bounce damping ratio %.6f (quartic), g %.6f\n", cs[k], zeta,
                  ev.g[0]);
    assert_close_abs(ev.g[0], fmax(0.1 - zeta, zeta - 0.9), 1e-9);
    assert_close(ev.g_scale[0], 0.8, 1e-15);
  }
  /* one bound: its value is the scale */
  c->lower = -INFINITY;
  c->upper = 0.2;
  lhd_design_eval ev;
  assert_int_equal(lhd_design_evaluate(&q.p, &cs[1], &ev, NULL, NULL), LHD_OK);
  assert_close_abs(ev.g[0], bounce_zeta(KS, cs[1]) - 0.2, 1e-9);
  assert_true(ev.g_scale[0] == 0.2);
  /* a direction without stiffness has no mode of its own */
  c->direction = LHD_DOF_X;
  lhd_diag why;
  assert_int_equal(lhd_design_evaluate(&q.p, &cs[1], &ev, NULL, &why), LHD_EINVAL);
  assert_non_null(strstr(why.text, "constraint suspension_damping_1: no mode strains suspension"));
  lhd_vehicle_free(&q.veh);
}

/* Static deflection per load case: a payload on the sprung mass adds to what the suspension
 * carries, (ms + mp) g / ks; load_case selects one case, -1 takes the worst of those used. */
static void test_static_deflection_load_cases(void **state) {
  (void)state;
  char path[1024];
  FILE *in = fopen(bundled_vehicle("quarter-car.yaml", path, sizeof path), "r");
  assert_non_null(in);
  static char text[8192];
  size_t n = fread(text, 1, sizeof text - 1, in);
  fclose(in);
  text[n] = 0;
  strcat(text, "load_cases:\n  - name: empty\n  - name: loaded\n"
               "    payload: {body: sprung, mass: 80, cg: [0, 0, 0.6], inertia: [1, 1, 1]}\n");
  write_text_file("qc_loaded.yaml", text);
  qc_problem q;
  qc_setup(&q);
  lhd_vehicle_free(&q.veh);
  lhd_diag msg;
  assert_int_equal(lhd_vehicle_file_load("qc_loaded.yaml", &q.veh, &msg), LHD_OK);
  assert_int_equal(q.veh.n_load_cases, 2);
  double g0 = q.veh.gravity_m_per_s2;
  q.p.objectives[0] = (lhd_metric){.kind = LHD_METRIC_A8};
  q.p.objectives[1] = (lhd_metric){.kind = LHD_METRIC_VDV8};
  lhd_constraint *c = q.p.constraints;
  for (int i = 0; i < 3; i++) {
    c[i] = (lhd_constraint){.kind = LHD_CONSTRAINT_STATIC_DEFLECTION, .direction = LHD_DOF_Z,
                            .limit = 0.12, .load_case = i - 1};
    snprintf(c[i].name, LHD_NAME_MAX, "sag%d", i);
    snprintf(c[i].target, LHD_NAME_MAX, "suspension");
  }
  q.p.n_constraints = 3;
  /* scenarios run the empty machine only: -1 looks at case 0; case 1 is asked explicitly */
  lhd_design_eval ev;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL), LHD_OK);
  assert_close_abs(ev.g[0], MS * g0 / KS - 0.12, 1e-12);
  assert_close_abs(ev.g[1], MS * g0 / KS - 0.12, 1e-12);
  assert_close_abs(ev.g[2], (MS + 80) * g0 / KS - 0.12, 1e-12);
  /* a scenario on the loaded case: -1 now takes the worse (loaded) one */
  q.sc.load_case = 1;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL), LHD_OK);
  assert_close_abs(ev.g[0], (MS + 80) * g0 / KS - 0.12, 1e-12);
  /* the payload as a design variable: the suspension carries (ms + mp) g; the payload's
     inertia scales with its mass */
  add_var(&q.p, "loaded.payload_mass", 10, 500, LHD_SCALE_LINEAR);
  double base;
  assert_int_equal(lhd_design_baseline(&q.p, 0, &base), LHD_OK);
  assert_true(base == 80);
  const double mp = 200;
  assert_int_equal(lhd_design_evaluate(&q.p, &mp, &ev, NULL, NULL), LHD_OK);
  assert_close_abs(ev.g[0], (MS + mp) * g0 / KS - 0.12, 1e-12);
  lhd_vehicle v;
  assert_int_equal(lhd_design_apply(&q.p, &mp, &v), LHD_OK);
  assert_close(v.load_cases[1].payload_inertia_kg_m2[1][1], 200.0 / 80.0, 1e-15);
  lhd_vehicle_free(&v);
  assert_int_equal(lhd_vehicle_param_get(&q.veh, "empty.payload_mass", &base), LHD_ENOTFOUND);
  lhd_vehicle_free(&q.veh);
}

/* Speed as a design variable: on a white-velocity road the travel mean square is proportional
 * to the speed (W = 2 pi^2 Gd n0^2 v), so doubling every speed (speed.scale 2) or setting the
 * scenario's speed to twice the study's gives sqrt(2) x the travel. */
static void test_speed_parameters(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  fill_quarter_car_problem(&q);
  lhd_design_eval e1, e2, e3;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &e1, NULL, NULL), LHD_OK);
  add_var(&q.p, LHD_SPEED_SCALE, 0.5, 3, LHD_SCALE_LINEAR);
  double base;
  assert_int_equal(lhd_design_baseline(&q.p, 0, &base), LHD_OK);
  assert_true(base == 1.0);
  const double two = 2.0;
  assert_int_equal(lhd_design_evaluate(&q.p, &two, &e2, NULL, NULL), LHD_OK);
  /* 1e-6: the road's low-wavenumber cut-off n_min moves with the speed (1e-5 cycles/m is
     1e-4 Hz at 10 m/s), a 1e-8 effect on the travel */
  assert_close(e2.f[0], sqrt(2.0) * e1.f[0], 1e-6);
  q.p.n_vars = 0;
  add_var(&q.p, "scenario.c10.speed_kmh", 5, 100, LHD_SCALE_LINEAR);
  assert_int_equal(lhd_design_baseline(&q.p, 0, &base), LHD_OK);
  assert_close(base, SPEED * 3.6, 1e-15);
  const double kmh = 2 * SPEED * 3.6;
  assert_int_equal(lhd_design_evaluate(&q.p, &kmh, &e3, NULL, NULL), LHD_OK);
  assert_close(e3.f[0], e2.f[0], 1e-12);
  print_message("3 sigma travel %.6e m at %g km/h, %.6e m at twice the speed (ratio %.9f)\n",
                e1.f[0], SPEED * 3.6, e3.f[0], e3.f[0] / e1.f[0]);
  /* a speed of zero is not a design, an unknown scenario not a parameter */
  const double zero = 0.0;
  assert_int_equal(lhd_design_evaluate(&q.p, &zero, &e3, NULL, NULL), LHD_EINVAL);
  assert_true(lhd_design_param_is_ensemble("scenario.nowhere.speed_kmh"));
  assert_int_equal(lhd_design_param_baseline(&q.veh, &q.ens, "scenario.nowhere.speed_kmh", &base),
                   LHD_ENOTFOUND);
  assert_false(lhd_design_param_is_ensemble("scenario..speed_kmh"));
  assert_string_equal(lhd_param_unit("scenario.c10.speed_kmh"), "km_per_h");
  assert_string_equal(lhd_param_unit("tyre.carcass_kx"), "N_per_m");
  assert_string_equal(lhd_param_unit("cab_mount.series_crx"), "N_m_s_per_rad");
  assert_string_equal(lhd_param_unit("traction.rms_force"), "N");
  lhd_vehicle_free(&q.veh);
}

static void test_evaluate_errors(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  fill_quarter_car_problem(&q);
  lhd_design_eval ev;
  assert_int_equal(lhd_design_evaluate(NULL, NULL, &ev, NULL, NULL), LHD_EINVAL);
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, NULL, NULL, NULL), LHD_EINVAL);
  /* travel metric of a connection that has no deflection output */
  snprintf(q.p.objectives[0].connection, LHD_NAME_MAX, "nosuch");
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL), LHD_EINVAL);
  assert_int_equal(ev.status, LHD_EINVAL);
  snprintf(q.p.objectives[0].connection, LHD_NAME_MAX, "suspension");
  /* frequency band of an unknown body */
  snprintf(q.p.constraints[3].target, LHD_NAME_MAX, "nobody");
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL), LHD_EINVAL);
  snprintf(q.p.constraints[3].target, LHD_NAME_MAX, "sprung");
  /* static deflection of an unknown connection */
  snprintf(q.p.constraints[2].target, LHD_NAME_MAX, "nosuch");
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL), LHD_EINVAL);
  snprintf(q.p.constraints[2].target, LHD_NAME_MAX, "suspension");
  /* an unknown design variable */
  add_var(&q.p, "nosuch.cz", 1, 2, LHD_SCALE_LINEAR);
  const double x[1] = {1.5};
  assert_int_equal(lhd_design_evaluate(&q.p, x, &ev, NULL, NULL), LHD_ENOTFOUND);
  assert_int_equal(ev.status, LHD_ENOTFOUND);
  q.p.n_vars = 0;
  /* a failing scenario (speed not positive) fails the design */
  q.sc.speed_m_s = -1.0;
  assert_true(lhd_design_evaluate(&q.p, NULL, &ev, NULL, NULL) < 0);
  assert_true(ev.status < 0);
  q.sc.speed_m_s = SPEED;
  /* a failing scenario of a design with study-level variables (evaluated on a copy of the
     scenarios) is named in the diag: a suspension without stiffness is singular */
  add_var(&q.p, LHD_ROAD_CLASS_OFFSET, -1, 1, LHD_SCALE_LINEAR);
  add_var(&q.p, "suspension.kz", 0, 5e4, LHD_SCALE_LINEAR);
  const double xs[2] = {0.5, 0.0};
  lhd_diag why;
  assert_int_equal(lhd_design_evaluate(&q.p, xs, &ev, NULL, &why), LHD_ESINGULAR);
  print_message("%s\n", why.text);
  assert_memory_equal(why.text, "scenario c10: load case empty: ", 31);
  lhd_vehicle_free(&q.veh);
}

/* The operator population on the quarter car, its sprung mass the "seat" body carrying a 75 kg
 * operator: with operators of 55, 75 and 98 kg the sprung mass is MS - 20, MS, MS + 23. The
 * closed forms per operator: 3 sigma travel sqrt(W (ms + mu) / (2 c)) x 3, sag ms g / ks, the
 * bounce frequency; worst = the largest over the operators, weighted = the weighted mean;
 * constraints always the worst. An air spring re-levels: ks ms / MS, the sag stays MS g / ks. */
static void test_operator_population(void **state) {
  (void)state;
  qc_problem q;
  qc_setup(&q);
  fill_quarter_car_problem(&q);
  q.veh.seat_operator_mass_kg = 75.0;
  const double kg[3] = {55, 75, 98}, w[3] = {1, 2, 1};
  lhd_operator_population *pop = &q.ens.operators;
  pop->n = 3;
  for (int j = 0; j < 3; j++) pop->operators[j] = (lhd_operator){kg[j], w[j]};
  double g0 = q.veh.gravity_m_per_s2;
  for (int air = 0; air < 2; air++)
    for (int weighted = 0; weighted < 2; weighted++) {
      pop->objective = weighted ? LHD_OPERATORS_WEIGHTED : LHD_OPERATORS_WORST;
      snprintf(q.p.air_suspension, sizeof q.p.air_suspension, "%s", air ? "suspension" : "");
      lhd_design_eval ev;
      lhd_ensemble_result r;
      assert_int_equal(lhd_design_evaluate(&q.p, NULL, &ev, &r, NULL), LHD_OK);
      assert_int_equal(ev.n_operators, 3);
      double travel[3], worst_travel = 0, mean_travel = 0, worst_sag = -INFINITY;
      double worst_band = -INFINITY;
      for (int j = 0; j < 3; j++) {
        double ms = MS + kg[j] - 75.0, ks = air ? KS * ms / MS : KS;
        travel[j] = 3 * sqrt(W_road(&q, 0) * (ms + MU) / (2 * CS));
        assert_close(ev.operator_f[j][0], travel[j], 1e-3);
        worst_travel = fmax(worst_travel, travel[j]);
        mean_travel += w[j] / 4 * travel[j];
        worst_sag = fmax(worst_sag, ms * g0 / ks - 0.1);
        double f = bounce_hz_of(ks, ms);
        worst_band = fmax(worst_band, fmin(f - 1.0, 1.5 - f));
      }
      /* the heaviest operator rides the most travel and governs */
      assert_int_equal(ev.governing_operator, 2);
      assert_close(ev.f[0], weighted ? mean_travel : worst_travel, 1e-3);
      assert_close_abs(ev.g[0], worst_travel - 0.05, 1e-3 * worst_travel);
      assert_close_abs(ev.g[2], worst_sag, 1e-12);
      if (air) assert_close_abs(ev.g[2], MS * g0 / KS - 0.1, 1e-12);
      assert_close_abs(ev.g[3], worst_band, 1e-10);
      /* the governing operator's ensemble comes back */
      assert_close(r.aw_m_s2[0][2], ev.operator_a8_axis_m_s2[2][2], 1e-12);
      lhd_ensemble_result_free(&r);
    }
  /* one operator of the vehicle file's own mass is the vehicle as written, bit for bit */
  lhd_design_eval one, none;
  pop->n = 1;
  pop->operators[0] = (lhd_operator){75.0, 1.0};
  q.p.air_suspension[0] = '\0';
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &one, NULL, NULL), LHD_OK);
  pop->n = 0;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &none, NULL, NULL), LHD_OK);
  assert_true(one.f[0] == none.f[0] && one.f[1] == none.f[1]);
  for (size_t c = 0; c < q.p.n_constraints; c++) assert_true(one.g[c] == none.g[c]);
  /* a seat body lighter than the operator it is said to include leaves a light operator's seat
     without mass: refused with the reason */
  pop->n = 1;
  pop->operators[0] = (lhd_operator){40.0, 1.0};
  q.veh.seat_operator_mass_kg = MS + 50.0;
  lhd_diag why;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &one, NULL, &why), LHD_EINVAL);
  assert_non_null(strstr(why.text, "without mass"));
  q.veh.seat_operator_mass_kg = 0.0;
  pop->operators[0].mass_kg = 75.0;
  assert_int_equal(lhd_design_evaluate(&q.p, NULL, &one, NULL, &why), LHD_EINVAL);
  assert_non_null(strstr(why.text, "operator_mass_kg"));
  lhd_vehicle_free(&q.veh);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_apply_and_scaling),
      cmocka_unit_test(test_at_bound),
      cmocka_unit_test(test_metric_table),
      cmocka_unit_test(test_evaluate_quarter_car),
      cmocka_unit_test(test_damping_ratio_constraint),
      cmocka_unit_test(test_static_deflection_load_cases),
      cmocka_unit_test(test_speed_parameters),
      cmocka_unit_test(test_evaluate_errors),
      cmocka_unit_test(test_operator_population),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
