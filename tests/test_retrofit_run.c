/* The retrofit runner (studies/lhd_retrofit_run.h) on the textbook quarter car, its
 * suspension standing in for a seat suspension, one scenario on a white-velocity road. Each
 * catalogue option is checked against the ensemble evaluated directly on the machine with that
 * suspension fitted. The travel's mean square has the closed form W (ms + mu) / (2 c),
 * W = 2 pi^2 Gd(n0) n0^2 v, whatever the spring (Gobbi & Mastinu 2001), so the limit
 * 3 sigma <= fraction x stroke holds from c_L = 9 W (ms + mu) / (2 limit^2) up; A(8) falls
 * with a softer spring and, above c_L, rises with c (checked here), so the continuous optimum
 * is the lower spring bound with c_L. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_retrofit_run.h"
#include "lhd_road.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

static const double MS = 250, MU = 35, STROKE = 0.16; /* quarter-car.yaml */
static const double FRACTION = 0.15, SIGMA = 3, HOURS = 8;
static const double KZ_LOWER = 5000, KZ_UPPER = 40000, CZ_LOWER = 200, CZ_UPPER = 4000;

/* The damping from which 3 sigma travel stays within FRACTION x STROKE: class C road
 * (Gd(n0) = 256e-6 m^3) at 36 km/h. */
static double c_limit(void) {
  double W = 2 * LHD_PI * LHD_PI * 256e-6 * LHD_ROAD_N0 * LHD_ROAD_N0 * 10.0;
  double limit = FRACTION * STROKE;
  return SIGMA * SIGMA * W * (MS + MU) / (2 * limit * limit);
}

typedef struct {
  lhd_study study;
  lhd_retrofit_study rs;
} loaded;

static const char STUDY[] =
    "name: qc-retrofit\n"
    "vehicle: %s\n"
    "ensemble:\n"
    "  road_model: {n_min: 1.0e-5}\n"
    "  scenarios:\n"
    "    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: %g}\n"
    "retrofit:\n"
    "  seat: suspension\n"
    "  sigma: %g\n"
    "  fraction_of_stroke: %g\n"
    "  catalogue:\n"
    "    - {name: soft, kz: 8000, cz: 600}\n"
    "    - {name: soft damped, kz: 6000, cz: 1200}\n"
    "    - {name: soft long, kz: 6000, cz: 400, stroke: 0.3}\n"
    "    - {name: stiff, kz: 30000, cz: 1500}\n"
    "    - {name: firm, kz: 9000, cz: 1300}\n"
    "    - {name: very soft, kz: 3000, cz: 1500}\n"
    "  continuous: {kz: [%g, %g], cz: [%g, %g]}\n"
    "optimizer: {algorithm: slsqp, starts: 3, seed: 2, max_evaluations: 200}\n";

static void load(loaded *l) {
  char text[4096], vehicle[1024];
  snprintf(text, sizeof text, STUDY, bundled_vehicle("quarter-car.yaml", vehicle, sizeof vehicle),
           HOURS, SIGMA, FRACTION, KZ_LOWER, KZ_UPPER, CZ_LOWER, CZ_UPPER);
  assert_non_null(write_text_file("study.yaml", text));
  lhd_diag diag;
  int status = lhd_study_file_load("study.yaml", &l->study, &diag);
  if (!status) status = lhd_retrofit_file_load("study.yaml", &l->study, &l->rs, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
}

static void run(const loaded *l, int threads, lhd_retrofit_run_result *out) {
  lhd_diag diag;
  lhd_run_control control = {.threads = threads};
  int status = lhd_retrofit_run(&l->study, &l->rs, &control, out, &diag);
  if (status) print_error("%s\n", lhd_diag_text(&diag, status));
  assert_int_equal(status, LHD_OK);
}

/* What a suspension does on the machine, evaluated directly: A(8) and sigma x r.m.s. travel. */
typedef struct {
  double a8, travel, limit;
  int feasible;
} direct;

static direct evaluate_direct(const lhd_study *st, double kz, double cz, double stroke) {
  lhd_vehicle v;
  assert_int_equal(lhd_vehicle_copy(&st->vehicle, &v), LHD_OK);
  assert_int_equal(lhd_vehicle_param_set(&v, "suspension.kz", kz), LHD_OK);
  assert_int_equal(lhd_vehicle_param_set(&v, "suspension.cz", cz), LHD_OK);
  lhd_ensemble_result r;
  assert_int_equal(lhd_ensemble_evaluate(&v, &st->ensemble, LHD_RESPONSE_COVARIANCE, 1, &r),
                   LHD_OK);
  assert_int_equal(r.status[0], LHD_OK);
  size_t o = 0;
  while (o < r.n_outputs && strcmp(r.outputs[o].name, "suspension_dz")) o++;
  assert_true(o < r.n_outputs);
  direct d = {.a8 = r.exposure.a8_m_s2, .travel = SIGMA * r.output_rms[o],
              .limit = FRACTION * stroke};
  d.feasible = d.travel <= d.limit * (1 + 1e-6);
  lhd_ensemble_result_free(&r);
  lhd_vehicle_free(&v);
  return d;
}

/* Catalogue only: every option's numbers against the direct evaluation, the recommendation the
 * feasible one with the lowest A(8), the EU hours T (value / A(8))^2. */
static void test_catalogue(void **state) {
  (void)state;
  loaded l;
  load(&l);
  l.rs.continuous = 0;
  lhd_retrofit_run_result r;
  run(&l, 1, &r);
  assert_int_equal(r.n_options, 1 + l.rs.n_catalogue);
  assert_string_equal(r.options[0].name, "current seat");
  assert_true(r.options[0].kz_N_per_m == 16000 && r.options[0].cz_N_s_per_m == 1000);
  size_t expect = r.n_options;
  double lowest = INFINITY;
  for (size_t i = 0; i < r.n_options; i++) {
    const lhd_retrofit_option *o = &r.options[i];
    double stroke = i && l.rs.catalogue[i - 1].stroke_m > 0 ? l.rs.catalogue[i - 1].stroke_m
                                                              : STROKE;
    if (i) {
      assert_string_equal(o->name, l.rs.catalogue[i - 1].name);
      assert_true(o->kz_N_per_m == l.rs.catalogue[i - 1].kz_N_per_m);
      assert_true(o->cz_N_s_per_m == l.rs.catalogue[i - 1].cz_N_s_per_m);
    }
    direct d = evaluate_direct(&l.study, o->kz_N_per_m, o->cz_N_s_per_m, stroke);
    print_message("%-12s a8 %.6f travel %.6f / %.4f %s\n", o->name, d.a8, d.travel, d.limit,
                  d.feasible ? "feasible" : "-");
    assert_int_equal(o->status, LHD_OK);
    assert_string_equal(o->reason, "");
    assert_true(o->stroke_m == stroke);
    assert_close(o->outcome.a8_m_s2, d.a8, 1e-12);
    assert_close(o->outcome.travel_m, d.travel, 1e-9);
    assert_close(o->travel_limit_m, d.limit, 1e-15);
    assert_int_equal(o->outcome.feasible, d.feasible);
    assert_close(o->outcome.a8_change_percent, 100 * (d.a8 / r.options[0].outcome.a8_m_s2 - 1),
                 1e-9);
    assert_close(o->outcome.eu.hours_to_a8_action, HOURS * pow(0.5 / d.a8, 2), 1e-9);
    assert_close(o->outcome.eu.hours_to_a8_limit, HOURS * pow(1.15 / d.a8, 2), 1e-9);
    assert_int_equal(o->outcome.eu.a8_action_exceeded, d.a8 > 0.5);
    if (i && d.feasible && d.a8 < lowest) {
      lowest = d.a8;
      expect = i;
    }
  }
  assert_true(expect < r.n_options);
  assert_int_equal(r.recommended, expect);
  assert_false(r.interrupted);
  lhd_retrofit_run_result_free(&r);
  assert_null(r.options);
  lhd_retrofit_run_result_free(NULL);
  lhd_study_free(&l.study);
}

/* The catalogue reduced to a mechanical and an air seat with the same data (rated at rated_kg),
 * no continuous search. */
static void mechanical_and_air(loaded *l, double kz, double cz, double rated_kg) {
  l->rs.continuous = 0;
  l->rs.n_catalogue = 2;
  for (int k = 0; k < 2; k++) {
    lhd_retrofit_seat *seat = &l->rs.catalogue[k];
    *seat = (lhd_retrofit_seat){.type = k ? LHD_SEAT_AIR : LHD_SEAT_MECHANICAL,
                                .kz_N_per_m = kz, .cz_N_s_per_m = cz, .rated_mass_kg = rated_kg};
    snprintf(seat->name, sizeof seat->name, "%s", k ? "air" : "mechanical");
  }
}

/* An air seat re-levels to the suspended mass (the quarter car's sprung 250 kg): rated at
 * 125 kg with 1.2 Hz, its spring on this machine is 250 (2 pi 1.2)^2 - the same natural
 * frequency - while a mechanical one with the same data keeps 125 (2 pi 1.2)^2; both keep the
 * damper. Per-axis A(8): the quarter car moves only vertically, so A(8) is A(8)z. */
static void test_air_seat_relevels(void **state) {
  (void)state;
  loaded l;
  load(&l);
  double w = 2 * LHD_PI * 1.2;
  mechanical_and_air(&l, 125 * w * w, 900, 125);
  lhd_retrofit_run_result r;
  run(&l, 1, &r);
  assert_close(r.options[1].kz_N_per_m, 125 * w * w, 1e-15);
  assert_close(r.options[2].kz_N_per_m, MS * w * w, 1e-12);
  assert_true(r.options[2].cz_N_s_per_m == 900);
  direct d = evaluate_direct(&l.study, MS * w * w, 900, STROKE);
  assert_close(r.options[2].outcome.a8_m_s2, d.a8, 1e-12);
  for (size_t i = 0; i < r.n_options; i++) {
    assert_int_equal(r.options[i].outcome.a8_axis, 2);
    assert_true(r.options[i].outcome.a8_axis_m_s2[2] == r.options[i].outcome.a8_m_s2);
    assert_true(r.options[i].outcome.a8_axis_m_s2[0] == 0 &&
                r.options[i].outcome.a8_axis_m_s2[1] == 0);
  }
  lhd_retrofit_run_result_free(&r);
  lhd_study_free(&l.study);
}

/* With continuous bounds: the optimum is the closed-form one and beats or ties every feasible
 * catalogue seat within the bounds and on the same stroke; the same with two threads. */
static void test_continuous(void **state) {
  (void)state;
  loaded l;
  load(&l);
  double cl = c_limit();
  /* premise: A(8) falls with the spring, and rises with the damper above c_L */
  direct at = evaluate_direct(&l.study, KZ_LOWER, cl, STROKE);
  assert_true(evaluate_direct(&l.study, KZ_LOWER * 1.2, cl, STROKE).a8 > at.a8);
  for (int i = 1; i <= 10; i++)
    assert_true(evaluate_direct(&l.study, KZ_LOWER, cl * pow(CZ_UPPER / cl, i / 10.0), STROKE).a8 >
                at.a8);
  lhd_retrofit_run_result r, r2;
  run(&l, 1, &r);
  assert_int_equal(r.n_options, 2 + l.rs.n_catalogue);
  const lhd_retrofit_option *opt = &r.options[r.n_options - 1];
  print_message("%s: kz %.6g cz %.8g (closed form %.8g), a8 %.6f\n", opt->name, opt->kz_N_per_m,
                opt->cz_N_s_per_m, cl, opt->outcome.a8_m_s2);
  assert_memory_equal(opt->name, "optimal (", 9);
  assert_null(strstr(opt->name, "vertical kept")); /* the current seat is infeasible */
  assert_false(r.options[0].outcome.feasible);
  assert_int_equal(opt->status, LHD_OK);
  assert_true(opt->outcome.feasible);
  assert_close(opt->kz_N_per_m, KZ_LOWER, 1e-6);
  assert_close(opt->cz_N_s_per_m, cl, 1e-4);
  assert_close(opt->outcome.a8_m_s2, at.a8, 1e-5);
  for (size_t i = 1; i + 1 < r.n_options; i++) {
    const lhd_retrofit_option *o = &r.options[i];
    int inside = o->kz_N_per_m >= KZ_LOWER && o->kz_N_per_m <= KZ_UPPER &&
                 o->cz_N_s_per_m >= CZ_LOWER && o->cz_N_s_per_m <= CZ_UPPER;
    if (o->outcome.feasible && inside && o->stroke_m == STROKE)
      assert_true(opt->outcome.a8_m_s2 <= o->outcome.a8_m_s2 * (1 + 1e-9));
  }
  /* recommended: the lowest A(8) among the feasible catalogue seats (a seat one can buy);
     best_overall: the lowest of every feasible option (here a catalogue seat with a longer
     stroke than the continuous search may use) */
  size_t catalogue_end = 1 + l.rs.n_catalogue;
  for (size_t i = 1; i < r.n_options; i++) {
    if (!r.options[i].outcome.feasible) continue;
    assert_true(r.options[r.best_overall].outcome.a8_m_s2 <= r.options[i].outcome.a8_m_s2);
    if (i < catalogue_end)
      assert_true(r.options[r.recommended].outcome.a8_m_s2 <= r.options[i].outcome.a8_m_s2);
  }
  assert_true(r.recommended < catalogue_end && r.options[r.recommended].outcome.feasible);
  assert_true(r.options[r.best_overall].outcome.feasible);

  run(&l, 2, &r2);
  assert_int_equal(r2.n_options, r.n_options);
  assert_int_equal(r2.recommended, r.recommended);
  for (size_t i = 0; i < r.n_options; i++) {
    const lhd_retrofit_option *a = &r.options[i], *b = &r2.options[i];
    assert_string_equal(a->name, b->name);
    const double va[] = {a->kz_N_per_m,
                         a->cz_N_s_per_m,
                         a->stroke_m,
                         a->outcome.a8_m_s2,
                         a->outcome.a8_vector_m_s2,
                         a->outcome.vdv8_m_s175,
                         a->outcome.travel_m,
                         a->outcome.eu.hours_to_a8_action};
    const double vb[] = {b->kz_N_per_m,
                         b->cz_N_s_per_m,
                         b->stroke_m,
                         b->outcome.a8_m_s2,
                         b->outcome.a8_vector_m_s2,
                         b->outcome.vdv8_m_s175,
                         b->outcome.travel_m,
                         b->outcome.eu.hours_to_a8_action};
    assert_memory_equal(va, vb, sizeof va);
    assert_int_equal(a->outcome.feasible, b->outcome.feasible);
  }
  lhd_retrofit_run_result_free(&r2);

  /* the study's optimizer settings drive the search: one start of 4 evaluations ends on
   * NLopt's evaluation limit */
  l.rs.settings.starts = 1;
  l.rs.settings.max_evaluations = 4;
  run(&l, 1, &r2);
  assert_string_equal(r2.options[r2.n_options - 1].name, "optimal (MAXEVAL_REACHED)");
  lhd_retrofit_run_result_free(&r2);
  lhd_retrofit_run_result_free(&r);
  lhd_study_free(&l.study);
}

/* A current seat that is feasible and within 1 % of the optimum's A(8) keeps its vertical
 * spring and damper. */
static void test_vertical_kept(void **state) {
  (void)state;
  loaded l;
  load(&l);
  double kz = KZ_LOWER * 1.001, cz = c_limit() * 1.003;
  assert_int_equal(lhd_vehicle_param_set(&l.study.vehicle, "suspension.kz", kz), LHD_OK);
  assert_int_equal(lhd_vehicle_param_set(&l.study.vehicle, "suspension.cz", cz), LHD_OK);
  direct current = evaluate_direct(&l.study, kz, cz, STROKE);
  direct optimum = evaluate_direct(&l.study, KZ_LOWER, c_limit(), STROKE);
  assert_true(current.feasible);
  assert_true(current.a8 <= optimum.a8 * 1.005);
  lhd_retrofit_run_result r;
  run(&l, 1, &r);
  const lhd_retrofit_option *opt = &r.options[r.n_options - 1];
  assert_non_null(strstr(opt->name, ", vertical kept"));
  assert_true(opt->kz_N_per_m == kz && opt->cz_N_s_per_m == cz);
  assert_close(opt->outcome.a8_m_s2, current.a8, 1e-12);
  lhd_retrofit_run_result_free(&r);
  lhd_study_free(&l.study);
}

/* A current seat without a stroke cannot be judged: the run fails and says why. */
static void test_current_seat_without_stroke(void **state) {
  (void)state;
  loaded l;
  load(&l);
  for (size_t i = 0; i < l.study.vehicle.n_connections; i++)
    if (!strcmp(l.study.vehicle.connections[i].param, "suspension"))
      l.study.vehicle.connections[i].stroke_m = 0;
  lhd_retrofit_run_result r;
  lhd_diag diag;
  assert_int_equal(lhd_retrofit_run(&l.study, &l.rs, NULL, &r, &diag), LHD_EINVAL);
  print_message("%s\n", diag.text);
  assert_non_null(strstr(diag.text, "the current seat cannot be evaluated: "));
  assert_non_null(strstr(diag.text, "no stroke"));
  assert_null(r.options);
  assert_int_equal(r.n_options, 0);
  assert_int_equal(lhd_retrofit_run(NULL, &l.rs, NULL, &r, NULL), LHD_EINVAL);
  assert_int_equal(lhd_retrofit_run(&l.study, NULL, NULL, &r, NULL), LHD_EINVAL);
  assert_int_equal(lhd_retrofit_run(&l.study, &l.rs, NULL, NULL, NULL), LHD_EINVAL);
  lhd_study_free(&l.study);
}

/* The operator population on the quarter car, its sprung body carrying a 75 kg operator:
 * operators of 55 and 98 kg make the sprung mass MS - 20 and MS + 23. Each operator's travel
 * meets the closed form 3 sqrt(W (ms + mu) / (2 c)); the option's outcome is the worst
 * operator's; the mechanical seat keeps its rate (its natural frequency falls with the mass),
 * the air seat re-levels (its rate follows the mass, the natural frequency stays). */
static void test_operator_population(void **state) {
  (void)state;
  loaded l;
  load(&l);
  double w = 2 * LHD_PI * 1.2;
  mechanical_and_air(&l, MS * w * w, 2500, MS);
  l.study.vehicle.seat_operator_mass_kg = 75;
  lhd_operator_population *pop = &l.study.ensemble.operators;
  const double kg[2] = {55, 98};
  pop->n = 2;
  for (int j = 0; j < 2; j++) pop->operators[j] = (lhd_operator){kg[j], 1.0};
  lhd_retrofit_run_result r;
  run(&l, 1, &r);
  double W = 2 * LHD_PI * LHD_PI * 256e-6 * LHD_ROAD_N0 * LHD_ROAD_N0 * 10.0;
  for (size_t i = 1; i < 3; i++) {
    const lhd_retrofit_option *o = &r.options[i];
    assert_int_equal(o->status, LHD_OK);
    assert_int_equal(o->n_operators, 2);
    double worst = 0, travel = 0;
    for (int j = 0; j < 2; j++) {
      const lhd_retrofit_operator *op = &o->operators[j];
      double ms = MS + kg[j] - 75;
      assert_true(op->mass_kg == kg[j] && op->weight == 0.5);
      assert_close(op->outcome.travel_m, 3 * sqrt(W * (ms + MU) / (2 * 2500)), 1e-3);
      double k = o->air ? MS * w * w * ms / MS : MS * w * w;
      assert_close(op->kz_N_per_m, k, 1e-12);
      assert_close(op->natural_frequency_hz, sqrt(k / ms) / (2 * LHD_PI), 1e-12);
      assert_close(op->damping_ratio, 2500 / (2 * sqrt(k * ms)), 1e-12);
      if (o->air) assert_close(op->natural_frequency_hz, 1.2, 1e-12);
      worst = fmax(worst, op->outcome.a8_m_s2);
      travel = fmax(travel, op->outcome.travel_m);
    }
    assert_true(o->outcome.a8_m_s2 == worst);
    assert_true(o->outcome.travel_m == travel);
    assert_true(o->outcome.a8_m_s2 ==
                o->operators[o->governing_operator].outcome.a8_m_s2);
  }
  /* the mechanical seat's natural frequency falls with the operator's mass, the air seat's not */
  assert_true(r.options[1].operators[0].natural_frequency_hz >
              r.options[1].operators[1].natural_frequency_hz);
  lhd_retrofit_run_result_free(&r);
  lhd_study_free(&l.study);
}

/* A cab on a fore-aft spring, shaken fore-aft by an operating force, with a seat that has a
 * fore-aft compliance; a catalogue seat with a soft lockable fore-aft isolator. In the scenario
 * that locks the isolators the seat rides on the current seat's fore-aft rates, in the other on
 * the isolator: the option's A(8) is the daily aggregation of the two directly evaluated
 * scenarios, each on its own machine. A seat that cannot be locked keeps the isolator in both. */
static const char CAB_VEHICLE[] =
    "name: cab-seat\n"
    "bodies:\n"
    "  - {name: cab, mass: 800, cg: [0, 0, 1.5], dofs: [x, z]}\n"
    "  - {name: seat, mass: 100, cg: [0, 0, 2.0], dofs: [x, z]}\n"
    "connections:\n"
    "  - {name: tyre, a: cab, b: road, point: [0, 0, 0], kz: 3.0e5, cz: 3000}\n"
    "  - {name: drive, a: cab, b: ground, point: [0, 0, 1.5], kx: 2.0e5, cx: 2000}\n"
    "  - {name: seat, a: seat, b: cab, point: [0, 0, 1.8], kz: 12000, cz: 800, kx: 60000,\n"
    "     cx: 800, stroke: 0.1}\n"
    "operating_forces:\n"
    "  - {name: surge, body: cab, point: [0, 0, 1.5], direction: x, rms: 1500, centre_hz: 3,\n"
    "     damping_ratio: 0.5}\n"
    "seat: {body: seat, point: [0, 0, 2.0]}\n";

static const char CAB_STUDY[] =
    "name: lock\n"
    "vehicle: cab-seat.yaml\n"
    "ensemble:\n"
    "  scenarios:\n"
    "    - {name: haul, load_case: empty, road: C, speed_kmh: 10, hours: 3}\n"
    "    - {name: dig, load_case: empty, road: D, speed_kmh: 3, hours: 2, seat_isolators: locked}\n"
    "retrofit:\n"
    "  seat: seat\n"
    "  catalogue:\n"
    "    - {name: lockable, kz: 8000, cz: 700, kx: 5000, cx: 900, lockable: true}\n"
    "    - {name: fixed, kz: 8000, cz: 700, kx: 5000, cx: 900}\n";

static void test_lockable_isolators(void **state) {
  (void)state;
  write_text_file("cab-seat.yaml", CAB_VEHICLE);
  write_text_file("lock.yaml", CAB_STUDY);
  loaded l;
  lhd_diag diag;
  int status = lhd_study_file_load("lock.yaml", &l.study, &diag);
  if (!status) status = lhd_retrofit_file_load("lock.yaml", &l.study, &l.rs, &diag);
  if (status) print_error("%s\n", diag.text);
  assert_int_equal(status, LHD_OK);
  assert_true(l.study.ensemble.scenarios[1].isolators_locked);
  assert_true(l.rs.catalogue[0].lockable && !l.rs.catalogue[1].lockable);
  lhd_retrofit_run_result r;
  run(&l, 1, &r);
  /* direct: each scenario alone on the machine with the seat it rides on there */
  double a8_axis[2][3] = {{0}};
  for (int lockable = 0; lockable < 2; lockable++) {
    double sum[3] = {0};
    for (size_t s = 0; s < 2; s++) {
      lhd_vehicle v;
      assert_int_equal(lhd_vehicle_copy(&l.study.vehicle, &v), LHD_OK);
      int locked = lockable && s == 1;
      assert_int_equal(lhd_vehicle_param_set(&v, "seat.kz", 8000), LHD_OK);
      assert_int_equal(lhd_vehicle_param_set(&v, "seat.cz", 700), LHD_OK);
      assert_int_equal(lhd_vehicle_param_set(&v, "seat.kx", locked ? 60000 : 5000), LHD_OK);
      assert_int_equal(lhd_vehicle_param_set(&v, "seat.cx", locked ? 800 : 900), LHD_OK);
      lhd_ensemble one = {.scenarios = &l.study.ensemble.scenarios[s], .n_scenarios = 1};
      lhd_ensemble_result e;
      assert_int_equal(lhd_ensemble_evaluate(&v, &one, LHD_RESPONSE_COVARIANCE, 1, &e), LHD_OK);
      assert_int_equal(e.status[0], LHD_OK);
      for (int a = 0; a < 3; a++)
        sum[a] += e.aw_m_s2[0][a] * e.aw_m_s2[0][a] * l.study.ensemble.scenarios[s].hours;
      lhd_ensemble_result_free(&e);
      lhd_vehicle_free(&v);
    }
    const double k[3] = {1.4, 1.4, 1.0};
    for (int a = 0; a < 3; a++) a8_axis[lockable][a] = k[a] * sqrt(sum[a] / 8.0);
  }
  const lhd_retrofit_option *lock = &r.options[1], *fixed = &r.options[2];
  assert_int_equal(lock->status, LHD_OK);
  assert_int_equal(fixed->status, LHD_OK);
  for (int a = 0; a < 3; a++) {
    assert_close(lock->outcome.a8_axis_m_s2[a], a8_axis[1][a], 1e-10);
    assert_close(fixed->outcome.a8_axis_m_s2[a], a8_axis[0][a], 1e-10);
  }
  /* locking changes the fore-aft exposure (the check is not vacuous) */
  assert_true(fabs(a8_axis[1][0] / a8_axis[0][0] - 1) > 1e-3);
  lhd_retrofit_run_result_free(&r);
  lhd_study_free(&l.study);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_catalogue),
      cmocka_unit_test(test_air_seat_relevels),
      cmocka_unit_test(test_continuous),
      cmocka_unit_test(test_vertical_kept),
      cmocka_unit_test(test_current_seat_without_stroke),
      cmocka_unit_test(test_operator_population),
      cmocka_unit_test(test_lockable_isolators),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
