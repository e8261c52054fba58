/* The optimization, doe, sensitivity and retrofit sections of a study file
 * (studies/optimization_file.c): their defaults, the values they read, and each kind of error
 * with its file:line:col and key. The location expected is found in the text the test wrote:
 * the line given by hand, the column where the offending token stands on it - a bad scalar
 * where it stands, a bad mapping or sequence at its key, a missing key at the mapping that
 * lacks it (a flow mapping at its first key, a section at the top of the file), an unknown key
 * at itself.
 * A seat given by its transmissibility curve is fitted (exact 1-DOF data give back their rates)
 * and a bad curve is reported at its own file:line:col.
 * Duplicate variables in design and doe.variables and the bounds of doe.seed / points / levels
 * and optimizer.seed / starts are in test_study_file.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "column_csv_impl.h"
#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_seat_fit.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

enum section { OPTIMIZATION, DOE, SENSITIVITY, RETROFIT };

/* One parsed section. */
typedef union {
  lhd_optimization optimization;
  lhd_doe doe;
  lhd_sensitivity_study sensitivity;
  lhd_retrofit_study retrofit;
} parsed;

/* Lines 1-5 of every study; the section text follows from line 6. */
#define HEADER_LINES 5

/* Write the study (the bundled R1700G-class vehicle, one scenario, then `extra`), load it and
 * parse one section into *out (may be NULL). Returns the section loader's status. */
static int load(enum section which, const char *extra, lhd_diag *msg, parsed *out) {
  char text[16384], vpath[1024];
  snprintf(text, sizeof text,
           "name: s\n"
           "vehicle: %s\n"
           "ensemble:\n"
           "  scenarios:\n"
           "    - {name: a, load_case: empty, road: C, speed_kmh: 10, hours: 2}\n"
           "%s",
           bundled_vehicle("r1700g.yaml", vpath, sizeof vpath), extra);
  write_text_file("study.yaml", text);
  lhd_study st;
  int status = lhd_study_file_load("study.yaml", &st, msg);
  if (status) fail_msg("the study itself does not load: %s", msg->text);
  parsed p;
  switch (which) {
  case OPTIMIZATION:
    status = lhd_optimization_file_load("study.yaml", &st, &p.optimization, msg);
    break;
  case DOE: status = lhd_doe_file_load("study.yaml", &st, &p.doe, msg); break;
  case SENSITIVITY:
    status = lhd_sensitivity_file_load("study.yaml", &st, &p.sensitivity, msg);
    break;
  default: status = lhd_retrofit_file_load("study.yaml", &st, &p.retrofit, msg); break;
  }
  /* the problems refer to the study's vehicle and ensemble: only values are compared after
   * the study is freed */
  lhd_study_free(&st);
  if (out) *out = p;
  return status;
}

/* Parse and expect success. */
static parsed load_ok(enum section which, const char *extra) {
  lhd_diag msg = {0};
  parsed p;
  int status = load(which, extra, &msg, &p);
  if (status) fail_msg("status %d: %s", status, msg.text);
  return p;
}

/* Expect LHD_EPARSE with "study.yaml:L:C: error: TEXT", L the file line of line `line` of extra
 * (1-based) and C the column of the first `token` on it. */
static void expect_error(enum section which, const char *extra, int line, const char *token,
                         const char *text) {
  const char *p = extra;
  for (int l = 1; l < line && p; l++) {
    p = strchr(p, '\n');
    if (p) p++;
  }
  assert_non_null(p);
  const char *eol = strchr(p, '\n'), *at = strstr(p, token);
  if (!at || (eol && at > eol)) fail_msg("no '%s' on line %d of the test input", token, line);
  char expect[2048];
  snprintf(expect, sizeof expect, "study.yaml:%d:%d: error: %s", HEADER_LINES + line,
           (int)(at - p) + 1, text);
  lhd_diag msg = {0};
  int status = load(which, extra, &msg, NULL);
  if (status != LHD_EPARSE || strcmp(msg.text, expect)) {
    print_error("status %d, message\n  '%s'\nexpected\n  '%s'\n", status, msg.text, expect);
    fail();
  }
  assert_int_equal(msg.line, HEADER_LINES + line);
  assert_int_equal(msg.column, (size_t)(at - p) + 1);
}

static const char design1[] = "design: [{param: seat.kz, lower: 4000, upper: 80000}]\n";

/* ---- optimization */

static void test_optimization_defaults(void **state) {
  (void)state;
  parsed p = load_ok(OPTIMIZATION,
                     "design:\n"
                     "  - {param: seat.kz, lower: 4000, upper: 80000}\n"
                     "  - {param: road.class_offset, lower: -1, upper: 1}\n"
                     "objectives: [a8, a8_vector]\n");
  const lhd_optimization *o = &p.optimization;
  assert_int_equal(o->problem.n_vars, 2);
  assert_string_equal(o->problem.vars[0].param, "seat.kz");
  assert_int_equal(o->problem.vars[0].scale, LHD_SCALE_LOG); /* stiffness: log by default */
  assert_close(o->problem.vars[0].lower, 4000, 0);
  assert_close(o->problem.vars[0].upper, 80000, 0);
  assert_string_equal(o->problem.vars[0].column, "seat_kz_N_per_m");
  assert_int_equal(o->problem.vars[1].scale, LHD_SCALE_LINEAR); /* the road offset: linear */
  assert_close(o->problem.vars[1].lower, -1, 0);
  assert_int_equal(o->problem.objectives[0].kind, LHD_METRIC_A8);
  assert_int_equal(o->problem.objectives[1].kind, LHD_METRIC_A8_VECTOR);
  assert_int_equal(o->problem.objectives[1].direction, LHD_DOF_Z);
  assert_close(o->problem.objectives[1].sigma, 3, 0);
  assert_int_equal(o->problem.n_constraints, 0);
  assert_int_equal(o->problem.method, LHD_RESPONSE_COVARIANCE);
  /* the optimizer's documented defaults (lhd_optimizer.h), 15 Pareto points */
  assert_int_equal(o->settings.algorithm, LHD_OPT_SLSQP);
  assert_int_equal(o->settings.starts, 3);
  assert_int_equal(o->settings.seed, 1);
  assert_int_equal(o->settings.max_evaluations, 300);
  assert_int_equal(o->pareto_points, 15);
}

static void test_optimization_values(void **state) {
  (void)state;
  parsed p = load_ok(OPTIMIZATION,
                     "design:\n"
                     "  - {param: seat.cz, lower: 100, upper: 8000, scale: linear}\n"
                     "objectives:\n"
                     "  - {metric: travel, connection: seat, direction: x, sigma: 2}\n"
                     "  - tyre_load_ratio\n"
                     "constraints:\n"
                     "  - {name: t, type: travel, connection: seat, fraction_of_stroke: 0.4}\n"
                     "  - {name: m, type: travel, connection: cab_mount, limit: 0.01, sigma: 2}\n"
                     "  - {name: lift, type: tyre_lift_off, sigma: 2.5}\n"
                     "  - {name: sag, type: static_deflection, connection: seat, limit: 0.08, "
                     "load_case: loaded}\n"
                     "  - {name: band, type: frequency_band, body: cab, direction: x, "
                     "lower_hz: 4, upper_hz: 8}\n"
                     "optimizer: {algorithm: cobyla, starts: 2, seed: 5, max_evaluations: 50, "
                     "pareto_points: 4, method: frequency}\n");
  const lhd_optimization *o = &p.optimization;
  const lhd_design_problem *pr = &o->problem;
  assert_int_equal(pr->vars[0].scale, LHD_SCALE_LINEAR);
  assert_int_equal(pr->objectives[0].kind, LHD_METRIC_TRAVEL);
  assert_string_equal(pr->objectives[0].connection, "seat");
  assert_int_equal(pr->objectives[0].direction, LHD_DOF_X);
  assert_close(pr->objectives[0].sigma, 2, 0);
  assert_int_equal(pr->objectives[1].kind, LHD_METRIC_TYRE_LOAD_RATIO);
  assert_int_equal(pr->n_constraints, 5);
  const lhd_constraint *c = pr->constraints;
  assert_int_equal(c[0].kind, LHD_CONSTRAINT_TRAVEL);
  assert_string_equal(c[0].target, "seat");
  assert_close(c[0].fraction_of_stroke, 0.4, 0);
  assert_close(c[0].limit, 0, 0);
  assert_close(c[0].sigma, 3, 0); /* default */
  assert_int_equal(c[0].direction, LHD_DOF_Z);
  assert_close(c[1].limit, 0.01, 0);
  assert_close(c[1].sigma, 2, 0);
  assert_int_equal(c[2].kind, LHD_CONSTRAINT_TYRE_LIFT_OFF);
  assert_close(c[2].sigma, 2.5, 0);
  assert_int_equal(c[3].kind, LHD_CONSTRAINT_STATIC_DEFLECTION);
  assert_int_equal(c[3].load_case, 1); /* empty, loaded, loaded_tramming */
  assert_int_equal(c[4].kind, LHD_CONSTRAINT_FREQUENCY_BAND);
  assert_string_equal(c[4].target, "cab");
  assert_int_equal(c[4].direction, LHD_DOF_X);
  assert_close(c[4].lower_hz, 4, 0);
  assert_close(c[4].upper_hz, 8, 0);
  assert_int_equal(o->settings.algorithm, LHD_OPT_COBYLA);
  assert_int_equal(o->settings.starts, 2);
  assert_int_equal(o->settings.seed, 5);
  assert_int_equal(o->settings.max_evaluations, 50);
  assert_int_equal(o->pareto_points, 4);
  assert_int_equal(pr->method, LHD_RESPONSE_FREQUENCY);
  /* a static deflection without load_case checks every load case used */
  p = load_ok(OPTIMIZATION, "design: [{param: seat.kz, lower: 4000, upper: 80000}]\n"
                            "objectives: [a8, vdv8]\n"
                            "constraints: [{name: sag, type: static_deflection, "
                            "connection: seat, limit: 0.08}]\n");
  assert_int_equal(p.optimization.problem.constraints[0].load_case, -1);
  assert_int_equal(p.optimization.problem.objectives[1].kind, LHD_METRIC_VDV8);
}

static void test_design_errors(void **state) {
  (void)state;
  static const char obj[] = "objectives: [a8, a8_vector]\n";
  char t[4096];
#define DESIGN(item) (snprintf(t, sizeof t, "design:\n  - " item "\n%s", obj), t)
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kq, lower: 1, upper: 2}"), 2, "seat.kq",
               "vehicle r1700g has no parameter 'seat.kq' (key design[0].param)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: 5000, upper: 4000}"), 2, "4000}",
               "upper bound 4000 is not above the lower bound 5000 (key design[0].upper)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: 5000, upper: 5000}"), 2, "5000}",
               "upper bound 5000 is not above the lower bound 5000 (key design[0].upper)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: 1, upper: 2, scale: cubic}"), 2,
               "cubic", "scale must be log or linear, found 'cubic' (key design[0].scale)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: 0, upper: 2}"), 2, "0,",
               "a log-scaled variable needs a positive lower bound (key design[0].lower)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: -5, upper: 2, scale: linear}"), 2,
               "-5", "must not be negative, found -5 (key design[0].lower)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: 1, upper: 0}"), 2, "0}",
               "must be positive, found 0 (key design[0].upper)");
  expect_error(OPTIMIZATION, DESIGN("{param: road.class_offset, lower: -1, upper: 1, scale: log}"),
               2, "-1", "the road class offset takes scale: linear (key design[0].lower)");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: 1, upper: 2, step: 3}"), 2, "step",
               "unknown key 'step' (expected one of: param, lower, upper, scale, source) "
               "(key design[0])");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, upper: 2}"), 2, "param",
               "missing key 'lower' (key design[0])");
  expect_error(OPTIMIZATION, DESIGN("{param: seat.kz, lower: soft, upper: 2}"), 2, "soft",
               "expected a number, found 'soft' (key design[0].lower)");
#undef DESIGN
  expect_error(OPTIMIZATION, "design: []\nobjectives: [a8, a8_vector]\n", 1, "design",
               "give 1 to 32 variables (key design)");
  /* 33 variables */
  static const char *const fields[] = {"kx", "ky", "kz", "krx", "kry", "krz",
                                       "cx", "cy", "cz", "crx", "cry", "crz"};
  size_t len = (size_t)snprintf(t, sizeof t, "design:\n");
  for (int i = 0; i < 33; i++)
    len += (size_t)snprintf(t + len, sizeof t - len,
                            "  - {param: %s.%s, lower: 1, upper: 2, scale: linear}\n",
                            i < 12 ? "seat" : i < 24 ? "cab_mount" : "tyre", fields[i % 12]);
  snprintf(t + len, sizeof t - len, "%s", obj);
  expect_error(OPTIMIZATION, t, 1, "design", "give 1 to 32 variables (key design)");
}

/* The missing design section is reported at the top of the file, without a key. */
static void test_missing_sections(void **state) {
  (void)state;
  lhd_diag msg;
  assert_int_equal(load(OPTIMIZATION, "objectives: [a8, a8_vector]\n", &msg, NULL), LHD_EPARSE);
  assert_string_equal(msg.text, "study.yaml:1:1: error: missing key 'design'");
  assert_int_equal(load(OPTIMIZATION, design1, &msg, NULL), LHD_EPARSE);
  assert_string_equal(msg.text, "study.yaml:1:1: error: missing key 'objectives'");
  assert_int_equal(load(DOE, design1, &msg, NULL), LHD_EPARSE);
  assert_string_equal(msg.text, "study.yaml:1:1: error: missing key 'doe'");
  assert_int_equal(load(SENSITIVITY, design1, &msg, NULL), LHD_EPARSE);
  assert_string_equal(msg.text, "study.yaml:1:1: error: missing key 'sensitivity'");
  assert_int_equal(load(RETROFIT, design1, &msg, NULL), LHD_EPARSE);
  assert_string_equal(msg.text, "study.yaml:1:1: error: missing key 'retrofit'");
}

static void test_objective_errors(void **state) {
  (void)state;
  char t[1024];
#define OBJ(list) (snprintf(t, sizeof t, "%sobjectives: " list "\n", design1), t)
  expect_error(OPTIMIZATION, OBJ("[]"), 2, "objectives",
               "give one objective, or two: the primary and the Pareto axis (key objectives)");
  expect_error(OPTIMIZATION, OBJ("[a8, a8_x, a8_y]"), 2, "objectives",
               "give one objective, or two: the primary and the Pareto axis (key objectives)");
  /* an unknown metric name lists the known ones */
  expect_error(OPTIMIZATION, OBJ("[a8, a9]"), 2, "a9",
               "unknown objective 'a9' (a8, a8_vector, a8_x, a8_y, a8_z, vdv8, worst_av, "
               "travel, tyre_load_ratio) (key objectives[1])");
  expect_error(OPTIMIZATION, OBJ("[{metric: A8}, a8_vector]"), 2, "A8",
               "unknown objective 'A8' (a8, a8_vector, a8_x, a8_y, a8_z, vdv8, worst_av, "
               "travel, tyre_load_ratio) (key objectives[0].metric)");
  expect_error(OPTIMIZATION, OBJ("[travel, a8]"), 2, "travel",
               "objective travel needs a connection (key objectives[0])");
  expect_error(OPTIMIZATION, OBJ("[{metric: travel}, a8]"), 2, "metric",
               "missing key 'connection' (key objectives[0])");
  expect_error(OPTIMIZATION, OBJ("[{metric: travel, connection: bogus}, a8]"), 2, "bogus",
               "vehicle r1700g has no connection (or parameter group) 'bogus' "
               "(key objectives[0].connection)");
  expect_error(OPTIMIZATION, OBJ("[{metric: travel, connection: seat, direction: w}, a8]"), 2,
               "w}", "direction must be x, y or z, found 'w' (key objectives[0].direction)");
  expect_error(OPTIMIZATION, OBJ("[a8, {metric: tyre_load_ratio, sigma: 0}]"), 2, "0}",
               "must be positive, found 0 (key objectives[1].sigma)");
  expect_error(OPTIMIZATION, OBJ("[a8, {metric: a8_x, weight: 2}]"), 2, "weight",
               "unknown key 'weight' (expected one of: metric, connection, direction, sigma) "
               "(key objectives[1])");
#undef OBJ
}

/* mtvv, dzd and sd: read with their limit, judged only in the time domain (no estimate, the
 * polish on by default), an input error without a time_domain section or in a doe. */
static void test_time_domain_constraints(void **state) {
  (void)state;
  char t[4096];
  static const char head[] = "design: [{param: seat.kz, lower: 4000, upper: 80000}]\n"
                             "objectives: [a8]\n"
                             "constraints:\n";
  snprintf(t, sizeof t,
           "%s"
           "  - {name: shock, type: mtvv, limit: 1.2}\n"
           "  - {name: dose, type: dzd, limit: 8.5, source: \"assumption\"}\n"
           "  - {name: spine, type: sd, limit: 0.5}\n"
           "time_domain: {duration: 5}\n",
           head);
  parsed p = load_ok(OPTIMIZATION, t);
  const lhd_design_problem *d = &p.optimization.problem;
  assert_int_equal(d->n_constraints, 3);
  const enum lhd_constraint_kind kinds[3] = {LHD_CONSTRAINT_MTVV, LHD_CONSTRAINT_DZD,
                                             LHD_CONSTRAINT_SD};
  const double limits[3] = {1.2, 8.5, 0.5};
  const char *const columns[3] = {"shock_m_per_s2", "dose_m_per_s2", "spine_mpa"};
  for (int j = 0; j < 3; j++) {
    assert_int_equal(d->constraints[j].kind, kinds[j]);
    assert_true(d->constraints[j].limit == limits[j]);
    assert_string_equal(d->constraints[j].column, columns[j]);
    assert_false(lhd_constraint_estimated(&d->constraints[j]));
  }
  assert_int_equal(p.optimization.time_domain.polish_max_evaluations, 30);
  lhd_optimization_free(&p.optimization);
  /* without the section: at the type of the first one */
  snprintf(t, sizeof t, "%s  - {name: stroke, type: travel, connection: seat, limit: 0.05}\n"
           "  - {name: dose, type: dzd, limit: 8.5}\n", head);
  expect_error(OPTIMIZATION, t, 5, "dzd",
               "a dzd constraint has no frequency-domain estimate: give the study a time_domain "
               "section, which judges it (key constraints[1].type)");
  snprintf(t, sizeof t, "%s  - {name: dose, type: sd, limit: 0}\ntime_domain: {}\n", head);
  expect_error(OPTIMIZATION, t, 4, "0}", "must be positive, found 0 (key constraints[0].limit)");
  snprintf(t, sizeof t, "%s  - {name: dose, type: mtvv}\ntime_domain: {}\n", head);
  expect_error(OPTIMIZATION, t, 4, "name", "missing key 'limit' (key constraints[0])");
  snprintf(t, sizeof t, "%s  - {name: dose, type: mtvv, limit: 1, connection: seat}\n"
           "time_domain: {}\n", head);
  expect_error(OPTIMIZATION, t, 4, "connection",
               "unknown key 'connection' (expected one of: name, type, limit, source) (key "
               "constraints[0])");
  snprintf(t, sizeof t, "doe:\n  variables: [{param: seat.kz, lower: 1000, upper: 2000}]\n"
           "constraints: [{name: dose, type: mtvv, limit: 1}]\n");
  expect_error(DOE, t, 3, "mtvv",
               "a mtvv constraint has no frequency-domain estimate: a design of experiments "
               "cannot evaluate it (key constraints[0].type)");
}

static void test_constraint_errors(void **state) {
  (void)state;
  char t[4096];
#define CON(item)                                                                          \
  (snprintf(t, sizeof t, "%sobjectives: [a8, a8_vector]\nconstraints:\n  - " item "\n",    \
            design1),                                                                      \
   t)
  expect_error(OPTIMIZATION, CON("{name: c, type: comfort}"), 4, "comfort",
               "unknown constraint type 'comfort' (travel, tyre_lift_off, static_deflection, "
               "frequency_band, damping_ratio, end_stop_impacts, vdv8, mtvv, dzd, sd) (key "
               "constraints[0].type)");
  expect_error(OPTIMIZATION, CON("{type: travel, limit: 1}"), 4, "type",
               "missing key 'name' (key constraints[0])");
  /* a key of another type is refused, not ignored */
  expect_error(OPTIMIZATION, CON("{name: c, type: tyre_lift_off, limit: 0.1}"), 4, "limit",
               "unknown key 'limit' (expected one of: name, type, sigma, source) "
               "(key constraints[0])");
  expect_error(OPTIMIZATION, CON("{name: c, type: frequency_band, body: cab, lower_hz: 1, "
                                 "upper_hz: 2, connection: seat}"),
               4, "connection",
               "unknown key 'connection' (expected one of: name, type, body, direction, "
               "lower_hz, upper_hz, source) (key constraints[0])");
  expect_error(OPTIMIZATION, CON("{name: c, type: travel, connection: seat}"), 4, "name",
               "a travel constraint needs 'limit' (m) or 'fraction_of_stroke' "
               "(key constraints[0])");
  expect_error(OPTIMIZATION,
               CON("{name: c, type: travel, connection: seat, limit: 0.05, "
                   "fraction_of_stroke: 0.5}"),
               4, "name", "give 'limit' or 'fraction_of_stroke', not both (key constraints[0])");
  expect_error(OPTIMIZATION, CON("{name: c, type: travel, connection: cab_mount, "
                                 "fraction_of_stroke: 0.5}"),
               4, "name",
               "connection cab_mount_fl has no stroke in the vehicle file: give 'limit' "
               "(key constraints[0])");
  expect_error(OPTIMIZATION, CON("{name: c, type: travel, connection: cab, limit: 0.1}"), 4,
               "cab,", "vehicle r1700g has no connection (or parameter group) 'cab' "
               "(key constraints[0].connection)");
  expect_error(OPTIMIZATION, CON("{name: c, type: travel, connection: seat, limit: -1}"), 4,
               "-1", "must not be negative, found -1 (key constraints[0].limit)");
  expect_error(OPTIMIZATION, CON("{name: c, type: static_deflection, connection: seat}"), 4,
               "name",
               "missing key 'limit' (key constraints[0])");
  expect_error(OPTIMIZATION, CON("{name: c, type: static_deflection, connection: seat, "
                                 "limit: 0.1, load_case: heavy}"),
               4, "heavy", "vehicle r1700g has no load case 'heavy' "
               "(key constraints[0].load_case)");
  expect_error(OPTIMIZATION, CON("{name: c, type: frequency_band, body: boom, lower_hz: 1, "
                                 "upper_hz: 2}"),
               4, "boom", "vehicle r1700g has no body 'boom' (key constraints[0].body)");
  expect_error(OPTIMIZATION, CON("{name: c, type: frequency_band, body: seat, lower_hz: 8, "
                                 "upper_hz: 4}"),
               4, "4}", "upper_hz must be above lower_hz (key constraints[0].upper_hz)");
  expect_error(OPTIMIZATION, CON("{name: c, type: frequency_band, body: seat, direction: up, "
                                 "lower_hz: 1, upper_hz: 2}"),
               4, "up,",
               "direction must be x, y or z, found 'up' (key constraints[0].direction)");
#undef CON
  /* 33 constraints */
  size_t len = (size_t)snprintf(t, sizeof t, "%sobjectives: [a8, a8_vector]\nconstraints:\n",
                                design1);
  for (int i = 0; i < 33; i++)
    len += (size_t)snprintf(t + len, sizeof t - len, "  - {name: c%d, type: tyre_lift_off}\n", i);
  expect_error(OPTIMIZATION, t, 3, "constraints", "at most 32 constraints (key constraints)");
}

static void test_optimizer_errors(void **state) {
  (void)state;
  char t[1024];
#define OPT(map) (snprintf(t, sizeof t, "%sobjectives: [a8, a8_vector]\noptimizer: " map "\n", \
                           design1),                                                         \
                  t)
  expect_error(OPTIMIZATION, OPT("{algorithm: bfgs}"), 3, "bfgs",
               "unknown algorithm 'bfgs' (slsqp, mma, cobyla, isres) (key optimizer.algorithm)");
  expect_error(OPTIMIZATION, OPT("{method: exact}"), 3, "exact",
               "method must be covariance or frequency (key optimizer.method)");
  /* counts are range-checked as doubles before the cast to size_t */
  expect_error(OPTIMIZATION, OPT("{max_evaluations: 1e30}"), 3, "1e30",
               "max_evaluations must be an integer >= 1 (key optimizer.max_evaluations)");
  expect_error(OPTIMIZATION, OPT("{max_evaluations: 0}"), 3, "0}",
               "max_evaluations must be an integer >= 1 (key optimizer.max_evaluations)");
  expect_error(OPTIMIZATION, OPT("{pareto_points: 1}"), 3, "1}",
               "pareto_points must be an integer >= 2 (key optimizer.pareto_points)");
  expect_error(OPTIMIZATION, OPT("{pareto_points: 2.5}"), 3, "2.5",
               "pareto_points must be an integer >= 2 (key optimizer.pareto_points)");
  expect_error(OPTIMIZATION, OPT("{seed: -1}"), 3, "-1",
               "seed must be an integer >= 0 (key optimizer.seed)");
  expect_error(OPTIMIZATION, OPT("{tolerance: 1e-6}"), 3, "tolerance",
               "unknown key 'tolerance' (expected one of: algorithm, starts, seed, "
               "max_evaluations, pareto_points, method, gradient, source) (key optimizer)");
#undef OPT
}

/* ---- doe */

static void test_doe(void **state) {
  (void)state;
  parsed p = load_ok(DOE, "doe:\n"
                          "  variables:\n"
                          "    - {param: seat.kz, lower: 4000, upper: 80000}\n"
                          "    - {param: seat.mass, lower: 90, upper: 150, scale: linear}\n");
  const lhd_doe *d = &p.doe;
  assert_int_equal(d->method, LHD_DOE_LHS);
  assert_int_equal(d->points, 32);
  assert_int_equal(d->seed, 1);
  assert_int_equal(d->problem.n_vars, 2);
  assert_int_equal(d->levels[0], 3);
  assert_int_equal(d->levels[1], 3);
  assert_int_equal(d->problem.objectives[0].kind, LHD_METRIC_A8);
  assert_int_equal(d->problem.objectives[1].kind, LHD_METRIC_A8_VECTOR);
  assert_string_equal(d->problem.vars[1].column, "seat_mass_kg");
  /* the design section stands in for doe.variables; levels apply to every variable */
  p = load_ok(DOE, "design:\n"
                   "  - {param: seat.kz, lower: 4000, upper: 80000}\n"
                   "  - {param: seat.cz, lower: 100, upper: 8000}\n"
                   "  - {param: cab_mount.kz, lower: 1e5, upper: 2e6}\n"
                   "constraints: [{name: lift, type: tyre_lift_off}]\n"
                   "doe: {method: factorial, levels: 5}\n");
  assert_int_equal(p.doe.method, LHD_DOE_FACTORIAL);
  assert_int_equal(p.doe.problem.n_vars, 3);
  for (int i = 0; i < 3; i++) assert_int_equal(p.doe.levels[i], 5);
  assert_int_equal(p.doe.problem.n_constraints, 1);
  p = load_ok(DOE, "doe:\n  method: sobol\n  points: 64\n  seed: 0\n"
                   "  variables: [{param: seat.kz, lower: 4000, upper: 80000}]\n");
  assert_int_equal(p.doe.method, LHD_DOE_SOBOL);
  assert_int_equal(p.doe.points, 64);
  assert_int_equal(p.doe.seed, 0);

  static const char vars[] = "  variables: [{param: seat.kz, lower: 4000, upper: 80000}]\n";
  char t[4096];
  snprintf(t, sizeof t, "doe:\n  method: random\n%s", vars);
  expect_error(DOE, t, 2, "random", "method must be lhs, sobol or factorial (key doe.method)");
  expect_error(DOE, "doe:\n  points: 10\n", 1, "doe",
               "give doe.variables (or a design section) (key doe)");
  snprintf(t, sizeof t, "doe:\n  samples: 10\n%s", vars);
  expect_error(DOE, t, 2, "samples",
               "unknown key 'samples' (expected one of: method, points, levels, seed, variables, "
               "source) (key doe)");
  snprintf(t, sizeof t, "doe:\n  points: 0\n%s", vars);
  expect_error(DOE, t, 2, "0", "points must be an integer from 1 to 1e7 (key doe.points)");
  snprintf(t, sizeof t, "doe:\n  levels: 1001\n%s", vars);
  expect_error(DOE, t, 2, "1001", "levels must be an integer from 1 to 1000 (key doe.levels)");
  snprintf(t, sizeof t, "doe:\n  seed: 9007199254740993\n%s", vars); /* 2^53 + 1 */
  assert_int_equal(load(DOE, t, &(lhd_diag){0}, &p), LHD_OK); /* reads as 2^53 */
  snprintf(t, sizeof t, "doe:\n  seed: 9007199254740994\n%s", vars); /* 2^53 + 2 */
  expect_error(DOE, t, 2, "9007", "seed must be an integer from 0 to 2^53 (key doe.seed)");
  snprintf(t, sizeof t, "doe:\n  variables: [{param: seat.kz, lower: 1, upper: 2}]\n"
                        "constraints: [{name: c, type: wobble}]\n");
  expect_error(DOE, t, 3, "wobble",
               "unknown constraint type 'wobble' (travel, tyre_lift_off, static_deflection, "
               "frequency_band, damping_ratio, end_stop_impacts, vdv8, mtvv, dzd, sd) (key "
               "constraints[0].type)");
  /* a Sobol design of 17 variables */
  static const char *const fields[] = {"kx", "ky", "kz", "krx", "kry", "krz",
                                       "cx", "cy", "cz", "crx", "cry", "crz"};
  size_t len = (size_t)snprintf(t, sizeof t, "doe:\n  method: sobol\n  variables:\n");
  for (int i = 0; i < 17; i++)
    len += (size_t)snprintf(t + len, sizeof t - len,
                            "    - {param: %s.%s, lower: 1, upper: 2, scale: linear}\n",
                            i < 12 ? "seat" : "cab_mount", fields[i % 12]);
  expect_error(DOE, t, 1, "doe", "a Sobol design takes at most 16 variables (key doe)");
  /* the same 17 in a Latin hypercube: fine */
  memcpy(strstr(t, "sobol"), "lhs  ", 5);
  p = load_ok(DOE, t);
  assert_int_equal(p.doe.problem.n_vars, 17);
}

/* ---- sensitivity */

static void test_sensitivity(void **state) {
  (void)state;
  parsed p = load_ok(SENSITIVITY,
                     "sensitivity:\n"
                     "  variables: [{param: seat.kz, lower: 4000, upper: 80000}]\n");
  const lhd_sensitivity_study *s = &p.sensitivity;
  assert_string_equal(s->output, "a8");
  assert_true(s->run_oat && s->run_morris && s->run_sobol); /* all methods by default */
  assert_int_equal(s->oat_points, 7);
  assert_int_equal(s->morris_trajectories, 20);
  assert_int_equal(s->morris_levels, 4);
  assert_int_equal(s->morris_seed, 1);
  assert_int_equal(s->sobol_samples, 128);
  assert_int_equal(s->sobol_bootstrap, 200);
  assert_int_equal(s->sobol_seed, 1);
  assert_int_equal(s->problem.n_vars, 1);

  p = load_ok(SENSITIVITY, "design: [{param: seat.cz, lower: 100, upper: 8000}]\n"
                           "sensitivity:\n"
                           "  output: vdv8\n"
                           "  methods: [morris]\n"
                           "  oat_points: 2\n"
                           "  morris: {trajectories: 3, levels: 6, seed: 9}\n"
                           "  sobol: {samples: 4, bootstrap: 0, seed: 0}\n");
  s = &p.sensitivity;
  assert_string_equal(s->output, "vdv8");
  assert_true(!s->run_oat && s->run_morris && !s->run_sobol);
  assert_string_equal(s->problem.vars[0].param, "seat.cz"); /* from the design section */
  assert_int_equal(s->oat_points, 2);
  assert_int_equal(s->morris_trajectories, 3);
  assert_int_equal(s->morris_levels, 6);
  assert_int_equal(s->morris_seed, 9);
  assert_int_equal(s->sobol_samples, 4);
  assert_int_equal(s->sobol_bootstrap, 0);
  assert_int_equal(s->sobol_seed, 0);
  /* a constraint's name is an output too */
  p = load_ok(SENSITIVITY, "constraints: [{name: lift, type: tyre_lift_off}]\n"
                           "sensitivity:\n"
                           "  output: lift\n"
                           "  variables: [{param: seat.kz, lower: 4000, upper: 80000}]\n");
  assert_string_equal(p.sensitivity.output, "lift");
}

static void test_sensitivity_errors(void **state) {
  (void)state;
  static const char vars[] = "  variables: [{param: seat.kz, lower: 4000, upper: 80000}]\n";
  char t[4096];
#define SENS(line) (snprintf(t, sizeof t, "sensitivity:\n  " line "\n%s", vars), t)
  expect_error(SENSITIVITY, SENS("output: comfort"), 2, "comfort",
               "output 'comfort' is neither a metric (a8, a8_vector, a8_x, a8_y, a8_z, vdv8, "
               "worst_av) nor a constraint name (key sensitivity.output)");
  /* travel and tyre_load_ratio are objectives with parameters, not outputs */
  expect_error(SENSITIVITY, SENS("output: travel"), 2, "travel",
               "output 'travel' is neither a metric (a8, a8_vector, a8_x, a8_y, a8_z, vdv8, "
               "worst_av) nor a constraint name (key sensitivity.output)");
  expect_error(SENSITIVITY, SENS("methods: [oat, fast]"), 2, "fast",
               "unknown method 'fast' (oat, morris, sobol) (key sensitivity.methods[1])");
  expect_error(SENSITIVITY, SENS("oat_points: 1"), 2, "1",
               "oat_points must be an integer from 2 to 1e7 (key sensitivity.oat_points)");
  expect_error(SENSITIVITY, SENS("morris: {trajectories: 1e30}"), 2, "1e30",
               "trajectories must be an integer from 2 to 1e7 "
               "(key sensitivity.morris.trajectories)");
  expect_error(SENSITIVITY, SENS("morris: {levels: 5}"), 2, "morris",
               "morris levels must be even (key sensitivity.morris)");
  expect_error(SENSITIVITY, SENS("morris: {seed: -1}"), 2, "-1",
               "seed must be an integer from 0 to 1e7 (key sensitivity.morris.seed)");
  expect_error(SENSITIVITY, SENS("morris: {steps: 3}"), 2, "steps",
               "unknown key 'steps' (expected one of: trajectories, levels, seed) "
               "(key sensitivity.morris)");
  expect_error(SENSITIVITY, SENS("sobol: {samples: 2.5}"), 2, "2.5",
               "samples must be an integer from 4 to 1e7 (key sensitivity.sobol.samples)");
  expect_error(SENSITIVITY, SENS("sobol: {seed: 1e30}"), 2, "1e30",
               "seed must be an integer from 0 to 1e7 (key sensitivity.sobol.seed)");
  expect_error(SENSITIVITY, SENS("sobol: {bootstrap: -2}"), 2, "-2",
               "bootstrap must be an integer from 0 to 1e7 (key sensitivity.sobol.bootstrap)");
  expect_error(SENSITIVITY, SENS("target: a8"), 2, "target",
               "unknown key 'target' (expected one of: output, methods, oat_points, morris, "
               "sobol, variables, source) (key sensitivity)");
#undef SENS
  expect_error(SENSITIVITY, "sensitivity:\n  output: a8\n", 1, "sensitivity",
               "give sensitivity.variables (or a design section) (key sensitivity)");
  expect_error(SENSITIVITY,
               "sensitivity:\n  variables:\n"
               "    - {param: seat.kz, lower: 4000, upper: 80000}\n"
               "    - {param: seat.kz, lower: 5000, upper: 9000}\n",
               4, "seat.kz",
               "design variable 'seat.kz' given twice (also item 0) "
               "(key sensitivity.variables[1].param)");
  /* Sobol indices: at most 8 variables (2 d columns of a 16-dimensional sequence) */
  static const char *const fields[] = {"kx", "ky", "kz", "cx", "cy", "cz", "krx", "cry", "crz"};
  size_t len = (size_t)snprintf(t, sizeof t, "sensitivity:\n  variables:\n");
  for (int i = 0; i < 9; i++)
    len += (size_t)snprintf(t + len, sizeof t - len,
                            "    - {param: seat.%s, lower: 1, upper: 2, scale: linear}\n",
                            fields[i]);
  expect_error(SENSITIVITY, t, 1, "sensitivity",
               "Sobol indices take at most 8 variables (key sensitivity)");
  snprintf(t + len, sizeof t - len, "  methods: [oat, morris]\n");
  parsed p = load_ok(SENSITIVITY, t);
  assert_int_equal(p.sensitivity.problem.n_vars, 9);
}

/* ---- retrofit */

static void test_retrofit(void **state) {
  (void)state;
  parsed p = load_ok(RETROFIT, "retrofit:\n"
                               "  catalogue:\n"
                               "    - {name: \"air, 1 Hz\", kz: 5000, cz: 600}\n");
  const lhd_retrofit_study *r = &p.retrofit;
  assert_string_equal(r->seat, "seat");
  assert_close(r->sigma, 3, 0);
  assert_close(r->fraction_of_stroke, 0.5, 0);
  assert_int_equal(r->n_catalogue, 1);
  assert_string_equal(r->catalogue[0].name, "air, 1 Hz");
  assert_close(r->catalogue[0].kz_N_per_m, 5000, 0);
  assert_close(r->catalogue[0].cz_N_s_per_m, 600, 0);
  assert_close(r->catalogue[0].kx_N_per_m, 0, 0); /* 0: keep the vehicle's */
  assert_close(r->catalogue[0].stroke_m, 0, 0);
  assert_false(r->continuous);
  assert_false(r->fore_aft);
  /* no optimizer section: the optimizer's defaults with 3 starts, covariance */
  assert_int_equal(r->settings.algorithm, LHD_OPT_SLSQP);
  assert_int_equal(r->settings.starts, 3);
  assert_int_equal(r->settings.seed, 1);
  assert_int_equal(r->settings.max_evaluations, 300);
  assert_int_equal(r->method, LHD_RESPONSE_COVARIANCE);

  p = load_ok(RETROFIT, "optimizer: {algorithm: mma, starts: 5, seed: 2, method: frequency}\n"
                        "retrofit:\n"
                        "  seat: seat\n"
                        "  sigma: 2\n"
                        "  fraction_of_stroke: 0.75\n"
                        "  catalogue:\n"
                        "    - {name: a, kz: 6879, cz: 547, kx: 190000, cx: 6000, stroke: 0.12}\n"
                        "  continuous: {kz: [3000, 60000], cz: [100, 5000], kx: [2e4, 2e5], "
                        "cx: [200, 8000]}\n");
  r = &p.retrofit;
  assert_int_equal(r->settings.algorithm, LHD_OPT_MMA);
  assert_int_equal(r->settings.starts, 5);
  assert_int_equal(r->settings.seed, 2);
  assert_int_equal(r->method, LHD_RESPONSE_FREQUENCY);
  assert_close(r->sigma, 2, 0);
  assert_close(r->fraction_of_stroke, 0.75, 0);
  assert_close(r->catalogue[0].kx_N_per_m, 190000, 0);
  assert_close(r->catalogue[0].cx_N_s_per_m, 6000, 0);
  assert_close(r->catalogue[0].stroke_m, 0.12, 0);
  assert_true(r->continuous && r->fore_aft);
  assert_close(r->kz_bounds[0], 3000, 0);
  assert_close(r->kz_bounds[1], 60000, 0);
  assert_close(r->cz_bounds[1], 5000, 0);
  assert_close(r->kx_bounds[0], 2e4, 0);
  assert_close(r->cx_bounds[1], 8000, 0);
  /* continuous alone, vertical only */
  p = load_ok(RETROFIT, "retrofit: {continuous: {kz: [3000, 60000], cz: [100, 5000]}}\n");
  assert_true(p.retrofit.continuous);
  assert_false(p.retrofit.fore_aft);
  assert_int_equal(p.retrofit.n_catalogue, 0);
}

static void test_retrofit_errors(void **state) {
  (void)state;
  static const char cat[] = "  catalogue: [{name: a, kz: 5000, cz: 600}]\n";
  char t[8192];
#define RETRO(line) (snprintf(t, sizeof t, "retrofit:\n  " line "\n%s", cat), t)
  expect_error(RETROFIT, RETRO("seat: bogus"), 2, "bogus",
               "vehicle r1700g has no seat suspension 'bogus' (key retrofit.seat)");
  expect_error(RETROFIT, RETRO("sigma: 0"), 2, "0",
               "must be positive, found 0 (key retrofit.sigma)");
  expect_error(RETROFIT, RETRO("budget: 100"), 2, "budget",
               "unknown key 'budget' (expected one of: seat, catalogue, continuous, sigma, "
               "fraction_of_stroke, test_masses_kg, input_classes, source) (key retrofit)");
  expect_error(RETROFIT, RETRO("test_masses_kg: [55, 0]"), 2, "0]",
               "must be positive, found 0 (key retrofit.test_masses_kg[1])");
  expect_error(RETROFIT, RETRO("input_classes: [EM3, EM10]"), 2, "EM10",
               "unknown input class 'EM10' (EM1 to EM9) (key retrofit.input_classes[1])");
  expect_error(RETROFIT, RETRO("input_classes: []"), 2, "input_classes",
               "give at least one input class "
               "(key retrofit.input_classes)");
  expect_error(RETROFIT, RETRO("continuous: {kz: [3000, 60000]}"), 2, "continuous",
               "missing key 'cz' (key retrofit.continuous)");
  expect_error(RETROFIT, RETRO("continuous: {kz: [1, 2, 3], cz: [1, 2]}"), 2, "kz",
               "kz: give [lower, upper] (key retrofit.continuous.kz)");
  expect_error(RETROFIT, RETRO("continuous: {kz: [1, 2], cz: [5, 5]}"), 2, "cz",
               "cz: lower must be below upper (key retrofit.continuous.cz)");
  expect_error(RETROFIT, RETRO("continuous: {kz: [0, 2], cz: [1, 2]}"), 2, "0,",
               "must be positive, found 0 (key retrofit.continuous.kz[0])");
  expect_error(RETROFIT, RETRO("continuous: {kz: [1, 2], cz: [1, 2], kx: [1, 2]}"), 2,
               "continuous", "missing key 'cx' (key retrofit.continuous)");
  expect_error(RETROFIT, RETRO("continuous: {kz: [1, 2], cz: [1, 2], ky: [1, 2]}"), 2, "ky",
               "unknown key 'ky' (expected one of: kz, cz, kx, cx) (key retrofit.continuous)");
#undef RETRO
#define SEAT(item) (snprintf(t, sizeof t, "retrofit:\n  catalogue:\n    - " item "\n"), t)
  expect_error(RETROFIT, SEAT("{name: a, kz: 5000}"), 3, "name",
               "missing key 'cz' (key retrofit.catalogue[0])");
  expect_error(RETROFIT, SEAT("{name: a, kz: 0, cz: 600}"), 3, "0,",
               "must be positive, found 0 (key retrofit.catalogue[0].kz)");
  expect_error(RETROFIT, SEAT("{name: a, kz: 5000, cz: 600, stroke: -0.1}"), 3, "-0.1",
               "must not be negative, found -0.1 (key retrofit.catalogue[0].stroke)");
  expect_error(RETROFIT, SEAT("{name: a, kz: 5000, cz: 600, price: 900}"), 3, "price",
               "unknown key 'price' (expected one of: name, type, kz, cz, natural_frequency_hz, "
               "damping_ratio, mass_kg, transmissibility, kx, cx, ky, cy, stroke, lockable, "
               "source) (key retrofit.catalogue[0])");
  /* vendor data (the rest of its errors: test_study_file.c) */
  expect_error(RETROFIT,
               SEAT("{name: a, natural_frequency_hz: 1.2, damping_ratio: 0.3, cz: 500, "
                    "mass_kg: 121}"),
               3, "500",
               "cz goes with kz, not natural_frequency_hz (key retrofit.catalogue[0].cz)");
  expect_error(RETROFIT,
               SEAT("{name: a, natural_frequency_hz: 1.2, damping_ratio: 0.3, mass_kg: 0}"), 3,
               "0}", "mass_kg must be positive (key retrofit.catalogue[0].mass_kg)");
#undef SEAT
  expect_error(RETROFIT, "retrofit: {sigma: 3}\n", 1, "retrofit",
               "give a catalogue of seats, continuous bounds, or both (key retrofit)");
  /* 33 catalogue seats */
  size_t len = (size_t)snprintf(t, sizeof t, "retrofit:\n  catalogue:\n");
  for (int i = 0; i < 33; i++)
    len += (size_t)snprintf(t + len, sizeof t - len, "    - {name: s%d, kz: 5000, cz: 600}\n", i);
  expect_error(RETROFIT, t, 2, "catalogue", "at most 32 catalogue seats (key retrofit.catalogue)");
  /* the optimizer section is checked as for optimize */
  snprintf(t, sizeof t, "optimizer: {starts: 0}\nretrofit:\n%s", cat);
  expect_error(RETROFIT, t, 1, "0}", "starts must be an integer >= 1 (key optimizer.starts)");
  snprintf(t, sizeof t, "optimizer: {algorithm: newton}\nretrofit:\n%s", cat);
  expect_error(RETROFIT, t, 1, "newton",
               "unknown algorithm 'newton' (slsqp, mma, cobyla, isres) (key optimizer.algorithm)");
}

/* ---- retrofit: seats given by a measured transmissibility curve, lockable isolators */

/* A 1-DOF seat's |T| at f: T = (1 + 2i zeta r) / (1 - r^2 + 2i zeta r), r = f / fn. */
static double t_1dof(double f, double fn, double zeta) {
  double r = f / fn, a = 1 - r * r, b = 2 * zeta * r;
  return sqrt((1 + b * b) / (a * a + b * b));
}

/* Write the 1-DOF curve of (fn, zeta) at 1/12 octave from 0.5 Hz, n points, to path, with the
 * columns the other way round from the bundled files (any order is allowed). */
static void write_curve(const char *path, double fn, double zeta, int n) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "transmissibility,freq_hz\n");
  for (int i = 0; i < n; i++) {
    double fr = 0.5 * pow(2.0, i / 12.0);
    fprintf(f, "%.17g,%.17g\n", t_1dof(fr, fn, zeta), fr);
  }
  fclose(f);
}

static void test_retrofit_curve(void **state) {
  (void)state;
  /* the study in a folder of its own, the curve beside it: the path is the study file's */
  mkdir("sub", 0777);
  mkdir("sub/seats", 0777);
  write_curve("sub/seats/c.csv", 1.2, 0.3, 61);
  char text[4096], vpath[1024];
  snprintf(text, sizeof text,
           "name: s\nvehicle: %s\nensemble:\n  scenarios:\n"
           "    - {name: a, load_case: empty, road: C, speed_kmh: 10, hours: 2}\n"
           "retrofit:\n  catalogue:\n"
           "    - {name: v, type: air, transmissibility: seats/c.csv, mass_kg: 98, stroke: 0.12}\n"
           "    - {name: l, kz: 5000, cz: 600, kx: 190000, cx: 6000, lockable: true}\n"
           "    - {name: u, kz: 5000, cz: 600, ky: 190000, cy: 6000, lockable: false}\n",
           bundled_vehicle("r1700g.yaml", vpath, sizeof vpath));
  write_text_file("sub/study.yaml", text);
  lhd_study st;
  lhd_diag msg = {0};
  int status = lhd_study_file_load("sub/study.yaml", &st, &msg);
  if (status) fail_msg("%s", msg.text);
  lhd_retrofit_study *r = calloc(1, sizeof *r);
  assert_non_null(r);
  status = lhd_retrofit_file_load("sub/study.yaml", &st, r, &msg);
  if (status) fail_msg("%s", msg.text);
  /* fitted to the exact curve of 1.2 Hz, zeta 0.3 with 98 kg: kz = m w^2, cz = 2 zeta m w */
  const lhd_retrofit_seat *v = &r->catalogue[0];
  double w = 2 * LHD_PI * 1.2;
  assert_int_equal(v->type, LHD_SEAT_AIR);
  assert_close(v->kz_N_per_m, 98 * w * w, 1e-8);
  assert_close(v->cz_N_s_per_m, 2 * 0.3 * 98 * w, 1e-8);
  assert_close(v->natural_frequency_hz, 1.2, 1e-8);
  assert_close(v->damping_ratio, 0.3, 1e-8);
  assert_true(v->rated_mass_kg == 98 && v->stroke_m == 0.12);
  assert_string_equal(v->transmissibility_path, "seats/c.csv"); /* as written */
  assert_int_equal(v->fit_points, 61);
  assert_true(v->fit_rms_error < 1e-8 && v->fit_max_error < 1e-8);
  assert_false(v->lockable);
  assert_true(r->catalogue[1].lockable && !r->catalogue[2].lockable);
  assert_string_equal(r->catalogue[1].transmissibility_path, ""); /* no curve */
  assert_true(r->catalogue[1].fit_points == 0 && r->catalogue[1].fit_rms_error == 0);
  lhd_study_free(&st);

  /* the bundled mechanical seat: a 2-DOF curve whose fit misses by more than 10 % r.m.s. - kept,
     with its error, not refused; the values are those of the fit of the file's numbers */
  char csv[1024];
  snprintf(csv, sizeof csv, "%s/studies/seats/mechanical-seat.csv", LHD_SOURCE_DIR);
  snprintf(text, sizeof text,
           "retrofit:\n  catalogue:\n    - {name: m, transmissibility: %s, mass_kg: 98}\n", csv);
  status = load(RETROFIT, text, &msg, (parsed *)r);
  if (status) fail_msg("%s", msg.text);
  FILE *f = fopen(csv, "r");
  assert_non_null(f);
  double fr[128], t[128];
  size_t n = 0;
  char line[256];
  assert_non_null(fgets(line, sizeof line, f));
  assert_string_equal(line, "freq_hz,transmissibility\n");
  while (n < 128 && fscanf(f, "%lf,%lf", &fr[n], &t[n]) == 2) n++;
  fclose(f);
  lhd_seat_fit_input in = {fr, t, n, 98, 0};
  lhd_seat_fit_result fit;
  assert_int_equal(lhd_seat_fit(&in, &fit, NULL), LHD_OK);
  v = &r->catalogue[0];
  assert_int_equal(v->type, LHD_SEAT_MECHANICAL);
  assert_true(v->kz_N_per_m == fit.k_N_per_m && v->cz_N_s_per_m == fit.c_N_s_per_m);
  assert_true(v->fit_rms_error == fit.rms_error && v->fit_max_error == fit.max_error);
  assert_int_equal(v->fit_points, n);
  assert_true(v->fit_rms_error > LHD_SEAT_FIT_RMS_LARGE);
  free(r);
}

/* Expect the retrofit section `extra` (a catalogue naming curve.csv, written with `csv`) to fail
 * with "curve.csv:LINE:COL: error: TEXT...". */
static void expect_curve_error(const char *csv, size_t line, size_t col, const char *text) {
  write_text_file("curve.csv", csv);
  lhd_diag msg = {0};
  int status = load(RETROFIT,
                    "retrofit:\n  catalogue:\n"
                    "    - {name: v, transmissibility: curve.csv, mass_kg: 98}\n",
                    &msg, NULL);
  char expect[512];
  snprintf(expect, sizeof expect, "curve.csv:%zu:%zu: error: %s", line, col, text);
  if (status != LHD_EPARSE || strncmp(msg.text, expect, strlen(expect)))
    fail_msg("status %d '%s', expected '%s'", status, msg.text, expect);
  assert_true(msg.line == line && msg.column == col);
}

static void test_retrofit_curve_errors(void **state) {
  (void)state;
  static const char head[] = "freq_hz,transmissibility\n";
  char csv[2048];
  /* a curve with a peak: 1.2 Hz, zeta 0.3 at 0.5, 0.8, 1.2, 2, 4, 8 Hz */
  static const double fr[6] = {0.5, 0.8, 1.2, 2, 4, 8};
  size_t len = (size_t)snprintf(csv, sizeof csv, "%s", head);
  for (int i = 0; i < 6; i++)
    len += (size_t)snprintf(csv + len, sizeof csv - len, "%g,%.6f\n", fr[i],
                            t_1dof(fr[i], 1.2, 0.3));
  write_text_file("curve.csv", csv);
  load_ok(RETROFIT, "retrofit:\n  catalogue:\n"
                    "    - {name: v, transmissibility: curve.csv, mass_kg: 98}\n");
  expect_curve_error("freq_hz,transmissibility,phase_deg\n1,1\n", 1, 26,
                     "the header must be freq_hz,transmissibility (in any order): unknown column "
                     "'phase_deg'");
  expect_curve_error("freq_hz\n1\n", 1, 1,
                     "the header must be freq_hz,transmissibility (in any order): no column "
                     "'transmissibility'");
  expect_curve_error("freq_hz,freq_hz\n", 1, 9,
                     "the header must be freq_hz,transmissibility (in any order): repeated column");
  expect_curve_error("freq_hz,transmissibility\n0.5,1.1\n0.8,x\n", 3, 5, "not a finite number");
  expect_curve_error("freq_hz,transmissibility\n0.5,1.1\n0.8,1.2,0\n", 3, 1,
                     "expected two cells");
  expect_curve_error("freq_hz,transmissibility\n0.5,1.1\n0.5,1.2\n", 3, 1,
                     "freq_hz must be strictly ascending");
  expect_curve_error("transmissibility,freq_hz\n1.1,0.5\n0,0.8\n", 3, 1,
                     "transmissibility must be positive");
  expect_curve_error("freq_hz,transmissibility\n-1,1.1\n", 2, 1, "freq_hz must be positive");
  expect_curve_error("freq_hz,transmissibility\n0.5,1.1\n1,1.5\n2,0.6\n4,0.2\n", 5, 1,
                     "give at least five rows");
  /* a line longer than the reader takes, refused where it passes the limit */
  char *longline = malloc(LHD_COLUMN_CSV_LINE_MAX + 64);
  assert_non_null(longline);
  int at = snprintf(longline, 64, "%s0.5,", head);
  memset(longline + at, '1', LHD_COLUMN_CSV_LINE_MAX);
  longline[at + LHD_COLUMN_CSV_LINE_MAX] = '\0';
  expect_curve_error(longline, 2, LHD_COLUMN_CSV_LINE_MAX + 1, "line too long");
  free(longline);
  /* errors of the section itself, located in the study file */
#define SEAT(item) (snprintf(csv, sizeof csv, "retrofit:\n  catalogue:\n    - " item "\n"), csv)
  expect_error(RETROFIT, SEAT("{name: v, transmissibility: nowhere.csv, mass_kg: 98}"), 3,
               "nowhere", "cannot read the transmissibility curve 'nowhere.csv' "
               "(key retrofit.catalogue[0].transmissibility)");
  expect_error(RETROFIT, SEAT("{name: v, transmissibility: curve.csv}"), 3, "name",
               "missing key 'mass_kg' (key retrofit.catalogue[0])");
  expect_error(RETROFIT, SEAT("{name: v, transmissibility: curve.csv, mass_kg: 0}"), 3, "0}",
               "must be positive, found 0 (key retrofit.catalogue[0].mass_kg)");
  expect_error(RETROFIT, SEAT("{name: v, transmissibility: '', mass_kg: 98}"), 3, "',",
               "expected a non-empty string (key retrofit.catalogue[0].transmissibility)");
  expect_error(RETROFIT, SEAT("{name: v, transmissibility: curve.csv, mass_kg: 98, kz: 5000}"), 3,
               "5000", "kz does not go with transmissibility: the vertical spring and damper "
               "are fitted to the curve (key retrofit.catalogue[0].kz)");
  expect_error(RETROFIT,
               SEAT("{name: v, transmissibility: curve.csv, mass_kg: 98, damping_ratio: 0.3}"), 3,
               "0.3", "damping_ratio does not go with transmissibility: the vertical spring and "
               "damper are fitted to the curve (key retrofit.catalogue[0].damping_ratio)");
  /* a curve that only isolates (2-8 Hz of the 1.2 Hz seat): the fit is not identifiable */
  len = (size_t)snprintf(csv, sizeof csv, "%s", head);
  for (int i = 3; i < 6; i++)
    for (int k = 0; k < 2; k++) {
      double x = fr[i] * (1 + 0.4 * k);
      len += (size_t)snprintf(csv + len, sizeof csv - len, "%g,%.6f\n", x, t_1dof(x, 1.2, 0.3));
    }
  write_text_file("curve.csv", csv);
  char expect[512];
  double highest = atof(strchr(csv + strlen(head), ',') + 1); /* the first row's, at 2 Hz */
  snprintf(expect, sizeof expect, "curve.csv: |T| never exceeds 1 (at most %g, at 2 Hz): the "
           "curve shows no resonance, so the spring and damper cannot be identified from it "
           "(key retrofit.catalogue[0].transmissibility)", highest);
  expect_error(RETROFIT, SEAT("{name: v, transmissibility: curve.csv, mass_kg: 98}"), 3,
               "curve.csv", expect);
  /* lockable isolators */
  expect_error(RETROFIT, SEAT("{name: a, kz: 5000, cz: 600, lockable: true}"), 3, "true",
               "lockable needs kx or ky: only a fore-aft or lateral isolator can be locked "
               "(key retrofit.catalogue[0].lockable)");
  expect_error(RETROFIT, SEAT("{name: a, kz: 5000, cz: 600, kx: 0, lockable: false}"), 3,
               "false", "lockable needs kx or ky: only a fore-aft or lateral isolator can be "
               "locked (key retrofit.catalogue[0].lockable)");
  expect_error(RETROFIT, SEAT("{name: a, kz: 5000, cz: 600, kx: 1e5, lockable: 1}"), 3, "1}",
               "expected true or false (key retrofit.catalogue[0].lockable)");
#undef SEAT
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_optimization_defaults), cmocka_unit_test(test_optimization_values),
      cmocka_unit_test(test_design_errors),         cmocka_unit_test(test_missing_sections),
      cmocka_unit_test(test_objective_errors),      cmocka_unit_test(test_constraint_errors),
      cmocka_unit_test(test_optimizer_errors),      cmocka_unit_test(test_doe),
      cmocka_unit_test(test_time_domain_constraints),
      cmocka_unit_test(test_sensitivity),           cmocka_unit_test(test_sensitivity_errors),
      cmocka_unit_test(test_retrofit),              cmocka_unit_test(test_retrofit_errors),
      cmocka_unit_test(test_retrofit_curve),        cmocka_unit_test(test_retrofit_curve_errors),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
