/* The scenario ensemble (core/lhd_ensemble.h): the daily A(8) / VDV aggregation against the
 * hand aggregation of ISO 2631-1 / EU 2002/44/EC over scenarios evaluated one by one, a failing
 * load case isolated in status[], thread-count independence, per-scenario operating-force
 * scaling (superposition of independent inputs) and the covariance -> frequency hand-over on a
 * critically damped (defective) model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_modes.h"
#include "lhd_response.h"
#include "lhd_road.h"
#include "lhd_vehicle_file.h"
#include "lhd_wbv.h"
#include "test_helpers.h"

static void load(const char *path, lhd_vehicle *veh) {
  lhd_diag msg;
  int status = lhd_vehicle_file_load(path, veh, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
}

/* A beam in bounce and pitch on two contacts with the seat high above the CG, so the seat sees
 * fore-aft (x) as well as vertical (z) acceleration; a second load case for the failure test. */
static const char beam_yaml[] =
    "name: beam\n"
    "bodies:\n"
    "  - {name: beam, mass: 1000, cg: [0, 0, 1], inertia: [300, 900, 300], dofs: [z, ry]}\n"
    "connections:\n"
    "  - {name: front, a: beam, b: road, point: [1.2, 0, 0], kz: 4e4, cz: 2e3}\n"
    "  - {name: rear, a: beam, b: road, point: [-1.5, 0, 0], kz: 5e4, cz: 2.5e3}\n"
    "seat: {body: beam, point: [0.5, 0, 2]}\n"
    "load_cases:\n"
    "  - name: empty\n"
    "  - name: broken\n"
    "    payload: {body: beam, mass: 10, cg: [0, 0, 1], inertia: [1, 1, 1]}\n";

static lhd_scenario scenario(size_t load_case, char road_class, double speed, double hours) {
  lhd_scenario s;
  memset(&s, 0, sizeof s);
  snprintf(s.name, sizeof s.name, "%c_%g", road_class, speed);
  s.load_case = load_case;
  assert_int_equal(lhd_road_iso8608(road_class, &s.road), LHD_OK);
  s.speed_m_s = speed;
  s.hours = hours;
  for (size_t f = 0; f < LHD_OPERATING_FORCES_MAX; f++) s.force_scale[f] = 1.0;
  return s;
}

/* Health-weighted seat r.m.s. of one scenario, evaluated alone through lhd_response. */
static void evaluate_alone(const lhd_vehicle *veh, const lhd_scenario *sc,
                           enum lhd_response_method method, double aw[3]) {
  lhd_model model;
  assert_int_equal(lhd_model_assemble(veh, sc->load_case, &model, NULL), LHD_OK);
  lhd_output *outs;
  size_t n_out;
  assert_int_equal(lhd_response_outputs(veh, &model, &outs, &n_out), LHD_OK);
  double rms[32];
  assert_true(n_out <= 32);
  lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                           .force_scale = sc->force_scale};
  lhd_response_result res = {.output_rms = rms};
  assert_int_equal(lhd_response_evaluate(veh, &model, outs, n_out, &in, method, &res), LHD_OK);
  memcpy(aw, res.aw_m_s2, sizeof res.aw_m_s2);
  free(outs);
  lhd_model_free(&model);
}

/* A(8)_j = k_j sqrt(sum_i a_ij^2 T_i / 8 h), k = 1.4, 1.4, 1 (EU highest axis); daily VDV with
 * the Gaussian estimate VDV_i = a (3 T_i)^(1/4): k_j (3 sum_i a_ij^4 T_i)^(1/4). */
static void test_a8_hand_aggregation(void **state) {
  (void)state;
  write_text_file("beam.yaml", beam_yaml);
  lhd_vehicle veh;
  load("beam.yaml", &veh);
  lhd_scenario sc[2] = {scenario(0, 'C', 10.0, 3.0), scenario(0, 'D', 4.0, 2.5)};
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 2};
  lhd_ensemble_result r;
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, &r), LHD_OK);
  assert_int_equal(r.exposure_valid, 1);
  assert_int_equal(r.status[0], LHD_OK);
  assert_int_equal(r.status[1], LHD_OK);
  const double k[3] = {1.4, 1.4, 1.0};
  double a[2][3];
  for (size_t i = 0; i < 2; i++) {
    evaluate_alone(&veh, &sc[i], LHD_RESPONSE_COVARIANCE, a[i]);
    for (size_t j = 0; j < 3; j++) assert_close(r.aw_m_s2[i][j], a[i][j], 1e-12);
    double av = sqrt(pow(1.4 * a[i][0], 2) + pow(1.4 * a[i][1], 2) + pow(a[i][2], 2));
    assert_close(r.av_m_s2[i], av, 1e-12);
  }
  /* the model really moves the seat fore-aft (otherwise the 1.4 factor is not exercised) */
  assert_true(a[0][0] > 0.05 * a[0][2]);
  double best = 0.0, vec2 = 0.0, best_vdv = 0.0;
  size_t best_axis = 0;
  for (size_t j = 0; j < 3; j++) {
    double sum2 = 0.0, sum4 = 0.0;
    for (size_t i = 0; i < 2; i++) {
      double T = sc[i].hours * 3600.0;
      sum2 += a[i][j] * a[i][j] * T;
      sum4 += pow(a[i][j], 4) * 3.0 * T;
    }
    double a8 = k[j] * sqrt(sum2 / (8 * 3600.0));
    double vdv = k[j] * pow(sum4, 0.25);
    if (a[0][j] == 0.0 && a[1][j] == 0.0) {
      assert_true(r.exposure.a8_axis_m_s2[j] == 0.0);
    } else {
      assert_close(r.exposure.a8_axis_m_s2[j], a8, 1e-10);
      assert_close(r.exposure.vdv_axis_m_s175[j], vdv, 1e-10);
    }
    if (a8 > best) best = a8, best_axis = j;
    best_vdv = fmax(best_vdv, vdv);
    vec2 += a8 * a8;
  }
  assert_close(r.exposure.exposure_s, 5.5 * 3600.0, 1e-14);
  assert_close(r.exposure.a8_m_s2, best, 1e-10);
  assert_int_equal(r.exposure.a8_axis, best_axis);
  assert_close(r.exposure.a8_vector_m_s2, sqrt(vec2), 1e-10);
  assert_close(r.exposure.vdv_m_s175, best_vdv, 1e-10);
  lhd_ensemble_result_free(&r);
  lhd_ensemble_result_free(NULL);
  lhd_vehicle_free(&veh);
}

/* A load case whose mass matrix is not positive definite (payload inertia made negative in
 * memory) fails in its scenario only. */
static void test_failing_load_case_isolated(void **state) {
  (void)state;
  write_text_file("beam.yaml", beam_yaml);
  lhd_vehicle veh;
  load("beam.yaml", &veh);
  assert_int_equal(veh.n_load_cases, 2);
  veh.load_cases[1].payload_inertia_kg_m2[1][1] = -1.0e5; /* pitch inertia 900 - 1e5 < 0 */
  lhd_model probe;
  int lc_status = lhd_model_assemble(&veh, 1, &probe, NULL);
  assert_true(lc_status < 0);
  lhd_scenario sc[3] = {scenario(0, 'C', 10.0, 3.0), scenario(1, 'C', 10.0, 2.0),
                        scenario(0, 'B', 6.0, 1.0)};
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 3};
  lhd_ensemble_result r;
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 2, &r), LHD_OK);
  assert_int_equal(r.n_scenarios, 3);
  assert_int_equal(r.status[0], LHD_OK);
  assert_int_equal(r.status[1], lc_status);
  assert_int_equal(r.status[2], LHD_OK);
  assert_int_equal(r.exposure_valid, 0);
  for (size_t i = 0; i < 3; i += 2) {
    double a[3];
    evaluate_alone(&veh, &sc[i], LHD_RESPONSE_COVARIANCE, a);
    for (size_t j = 0; j < 3; j++) assert_close(r.aw_m_s2[i][j], a[j], 1e-12);
  }
  lhd_ensemble_result_free(&r);
  /* bad arguments: a load case out of range, no scenarios */
  sc[1].load_case = 7;
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, &r), LHD_EINVAL);
  ens.n_scenarios = 0;
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, &r), LHD_EINVAL);
  assert_int_equal(lhd_ensemble_evaluate(NULL, &ens, LHD_RESPONSE_COVARIANCE, 1, &r), LHD_EINVAL);
  lhd_vehicle_free(&veh);
}

/* Results do not depend on the thread count: bitwise identical with 1 and 2 threads. */
static void test_thread_count_independent(void **state) {
  (void)state;
  write_text_file("beam.yaml", beam_yaml);
  lhd_vehicle veh;
  load("beam.yaml", &veh);
  lhd_scenario sc[5] = {scenario(0, 'C', 10.0, 3.0), scenario(0, 'D', 4.0, 1.0),
                        scenario(0, 'B', 15.0, 0.5), scenario(0, 'E', 2.0, 2.0),
                        scenario(0, 'C', 7.0, 1.5)};
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 5};
  for (int method = 0; method < 2; method++) {
    lhd_ensemble_result r1, r2;
    assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, (enum lhd_response_method)method, 1, &r1),
                     LHD_OK);
    assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, (enum lhd_response_method)method, 2, &r2),
                     LHD_OK);
    assert_int_equal(r1.n_outputs, r2.n_outputs);
    assert_true(r1.n_outputs >= 2);
    assert_memory_equal(r1.status, r2.status, 5 * sizeof *r1.status);
    assert_memory_equal(r1.method_used, r2.method_used, 5 * sizeof *r1.method_used);
    assert_memory_equal(r1.aw_m_s2, r2.aw_m_s2, 5 * sizeof *r1.aw_m_s2);
    assert_memory_equal(r1.av_m_s2, r2.av_m_s2, 5 * sizeof *r1.av_m_s2);
    assert_memory_equal(r1.output_rms, r2.output_rms, 5 * r1.n_outputs * sizeof(double));
    assert_memory_equal(r1.output_static, r2.output_static, 5 * r1.n_outputs * sizeof(double));
    assert_true(r1.exposure.a8_m_s2 == r2.exposure.a8_m_s2);
    assert_true(r1.exposure.vdv_m_s175 == r2.exposure.vdv_m_s175);
    assert_true(r1.exposure.a8_vector_m_s2 == r2.exposure.a8_vector_m_s2);
    lhd_ensemble_result_free(&r1);
    lhd_ensemble_result_free(&r2);
  }
  lhd_vehicle_free(&veh);
}

static const char qc_base[] =
    "name: qc\n"
    "bodies:\n"
    "  - {name: sprung, mass: 250, cg: [0, 0, 0.6], dofs: [z]}\n"
    "  - {name: unsprung, mass: 35, cg: [0, 0, 0.3], dofs: [z]}\n"
    "connections:\n"
    "  - {name: suspension, a: sprung, b: unsprung, point: [0, 0, 0.45], axis: z, k: 16000, c: "
    "1000}\n"
    "  - {name: tyre, a: unsprung, b: road, point: [0, 0, 0], axis: z, k: 160000}\n"
    "seat: {body: sprung, point: [0, 0, 0.6]}\n";

/* Operating force scaled per scenario: the force is independent of the road, so mean squares
 * superpose: scale 0 is the vehicle without the force, scale s adds s^2 times the force's part. */
static void test_force_scale(void **state) {
  (void)state;
  char text[2048];
  snprintf(text, sizeof text,
           "%soperating_forces:\n"
           "  - {name: push, body: sprung, point: [0, 0, 0.6], direction: z, rms: 400,"
           " centre_hz: 2.0, damping_ratio: 0.5}\n",
           qc_base);
  write_text_file("qc_force.yaml", text);
  write_text_file("qc_plain.yaml", qc_base);
  lhd_vehicle with, without;
  load("qc_force.yaml", &with);
  load("qc_plain.yaml", &without);
  for (int method = 0; method < 2; method++) {
    lhd_scenario sc[3] = {scenario(0, 'C', 8.0, 2.0), scenario(0, 'C', 8.0, 2.0),
                          scenario(0, 'C', 8.0, 2.0)};
    sc[0].force_scale[0] = 0.0;
    sc[1].force_scale[0] = 1.0;
    sc[2].force_scale[0] = 2.0;
    lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 3};
    lhd_ensemble_result r, r0;
    assert_int_equal(lhd_ensemble_evaluate(&with, &ens, (enum lhd_response_method)method, 1, &r),
                     LHD_OK);
    lhd_ensemble ens0 = {.scenarios = sc, .n_scenarios = 1};
    assert_int_equal(
        lhd_ensemble_evaluate(&without, &ens0, (enum lhd_response_method)method, 1, &r0), LHD_OK);
    assert_int_equal(r.exposure_valid, 1);
    size_t no = r.n_outputs;
    assert_int_equal(no, r0.n_outputs);
    /* scale 0 = no force at all */
    assert_close(r.aw_m_s2[0][2], r0.aw_m_s2[0][2], 1e-9);
    for (size_t o = 0; o < no; o++) assert_close(r.output_rms[o], r0.output_rms[o], 1e-9);
    /* the force contributes visibly at scale 1 */
    double road2 = pow(r.aw_m_s2[0][2], 2), part = pow(r.aw_m_s2[1][2], 2) - road2;
    assert_true(part > 0.1 * road2);
    assert_close(pow(r.aw_m_s2[2][2], 2) - road2, 4.0 * part, 1e-8);
    for (size_t o = 0; o < no; o++) {
      double base = pow(r.output_rms[o], 2);
      double p1 = pow(r.output_rms[no + o], 2) - base, p2 = pow(r.output_rms[2 * no + o], 2) - base;
      assert_true(p1 > 0.0);
      assert_close(p2, 4.0 * p1, 1e-8);
    }
    lhd_ensemble_result_free(&r);
    lhd_ensemble_result_free(&r0);
  }
  lhd_vehicle_free(&with);
  lhd_vehicle_free(&without);
}

/* A critically damped 1-DOF (defective state matrix) asked of the covariance path is handed to
 * the frequency path and reported so; a well-damped quarter car stays on the covariance path.
 * The result still meets the closed form: tyre load r.m.s. k sqrt(W m / (2 c)). */
static void test_method_used_fallback(void **state) {
  (void)state;
  double m = 100, k = 1.0e5, c = 2.0 * sqrt(k * m);
  char text[512];
  snprintf(
      text, sizeof text,
      "name: critical\nbodies:\n  - {name: seat, mass: %g, cg: [0, 0, 1], dofs: [z]}\n"
      "connections:\n  - {name: spring, a: seat, b: road, point: [0, 0, 0], kz: %g, cz: %.17g}\n"
      "seat: {body: seat, point: [0, 0, 1]}\n",
      m, k, c);
  write_text_file("critical.yaml", text);
  write_text_file("qc_plain.yaml", qc_base);
  lhd_vehicle crit, qc;
  load("critical.yaml", &crit);
  load("qc_plain.yaml", &qc);
  lhd_scenario sc[2] = {scenario(0, 'C', 5.0, 4.0), scenario(0, 'D', 5.0, 4.0)};
  sc[0].road.n_min_cycles_per_m = 1e-5;
  sc[1].road.n_min_cycles_per_m = 1e-5;
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 2};
  lhd_ensemble_result r;
  assert_int_equal(lhd_ensemble_evaluate(&crit, &ens, LHD_RESPONSE_COVARIANCE, 2, &r), LHD_OK);
  assert_int_equal(r.n_outputs, 1);
  for (size_t s = 0; s < 2; s++) {
    assert_int_equal(r.status[s], LHD_OK);
    assert_int_equal(r.method_used[s], LHD_RESPONSE_FREQUENCY);
    double W = 2 * LHD_PI * LHD_PI * sc[s].road.gd_n0_m3 * LHD_ROAD_N0 * LHD_ROAD_N0 * 5.0;
    assert_close(r.output_rms[s], k * sqrt(W * m / (2 * c)), 2e-3);
    /* the static load of the contact carries the body: m g */
    assert_close(r.output_static[s], m * crit.gravity_m_per_s2, 1e-12);
  }
  lhd_ensemble_result_free(&r);
  assert_int_equal(lhd_ensemble_evaluate(&qc, &ens, LHD_RESPONSE_COVARIANCE, 2, &r), LHD_OK);
  for (size_t s = 0; s < 2; s++) assert_int_equal(r.method_used[s], LHD_RESPONSE_COVARIANCE);
  lhd_ensemble_result_free(&r);
  assert_int_equal(lhd_ensemble_evaluate(&qc, &ens, LHD_RESPONSE_FREQUENCY, 2, &r), LHD_OK);
  for (size_t s = 0; s < 2; s++) assert_int_equal(r.method_used[s], LHD_RESPONSE_FREQUENCY);
  lhd_ensemble_result_free(&r);
  lhd_vehicle_free(&crit);
  lhd_vehicle_free(&qc);
}

/* A scenario with parameter overrides is the vehicle with those values, evaluated alone, bit for
 * bit; the other scenarios keep the vehicle's own; a rigid direction is released; an unknown
 * parameter fails that scenario only, with the reason. */
static void test_scenario_overrides(void **state) {
  (void)state;
  write_text_file("beam.yaml", beam_yaml);
  lhd_vehicle veh, stiff;
  load("beam.yaml", &veh);
  load("beam.yaml", &stiff);
  assert_int_equal(lhd_vehicle_param_set(&stiff, "front.kz", 9e4), LHD_OK);
  assert_int_equal(lhd_vehicle_param_set(&stiff, "rear.cz", 4e3), LHD_OK);
  lhd_scenario sc[3] = {scenario(0, 'C', 8.0, 2.0), scenario(0, 'C', 8.0, 3.0),
                        scenario(0, 'D', 5.0, 1.0)};
  sc[1].overrides[0] = (lhd_param_value){"front.kz", 9e4};
  sc[1].overrides[1] = (lhd_param_value){"rear.cz", 4e3};
  sc[1].n_overrides = 2;
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 3};
  lhd_ensemble_result r;
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 2, &r), LHD_OK);
  assert_true(r.exposure_valid);
  double aw[3][3];
  evaluate_alone(&veh, &sc[0], LHD_RESPONSE_COVARIANCE, aw[0]);
  evaluate_alone(&stiff, &sc[1], LHD_RESPONSE_COVARIANCE, aw[1]);
  evaluate_alone(&veh, &sc[2], LHD_RESPONSE_COVARIANCE, aw[2]);
  for (int s = 0; s < 3; s++)
    for (int a = 0; a < 3; a++) assert_true(r.aw_m_s2[s][a] == aw[s][a]);
  assert_true(r.aw_m_s2[1][2] != r.aw_m_s2[0][2]);
  lhd_ensemble_result_free(&r);
  sc[1].overrides[1] = (lhd_param_value){"rear.cq", 1.0};
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, &r), LHD_OK);
  assert_int_equal(r.status[0], LHD_OK);
  assert_int_equal(r.status[1], LHD_ENOTFOUND);
  assert_non_null(strstr(r.reason[1].text, "cannot set rear.cq"));
  assert_false(r.exposure_valid);
  lhd_ensemble_result_free(&r);
  lhd_vehicle_free(&veh);
  lhd_vehicle_free(&stiff);
}

/* The models and decompositions lhd_ensemble_evaluate_models hands over (the design problem's
 * constraints read them instead of their own) equal fresh ones to the bit: the rolling-tyre
 * R1700G, load case 0 at the modes' default speed and at another, load case 1 at another. */
static void test_handed_over_models(void **state) {
  (void)state;
  char path[512];
  lhd_vehicle veh;
  load(bundled_vehicle("r1700g.yaml", path, sizeof path), &veh);
  assert_true(veh.n_load_cases >= 2);
  double v0 = LHD_MODES_DEFAULT_SPEED_M_S;
  lhd_scenario sc[3] = {scenario(0, 'C', 4.0, 1.0), scenario(0, 'C', v0, 2.0),
                        scenario(1, 'C', 5.0, 1.0)};
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 3};
  lhd_ensemble_result r, ref;
  lhd_ensemble_models km;
  assert_int_equal(lhd_ensemble_evaluate_models(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, NULL, 0,
                                                NULL, NULL, v0, &r, &km),
                   LHD_OK);
  assert_int_equal(lhd_ensemble_evaluate(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, &ref), LHD_OK);
  assert_memory_equal(r.aw_m_s2, ref.aw_m_s2, 3 * sizeof *r.aw_m_s2);
  assert_memory_equal(r.output_rms, ref.output_rms, 3 * r.n_outputs * sizeof(double));
  assert_int_equal(km.n_load_cases, veh.n_load_cases);
  for (size_t l = 0; l < 2; l++) {
    lhd_model m;
    assert_int_equal(lhd_model_assemble(&veh, l, &m, NULL), LHD_OK);
    assert_true(km.assembled[l]);
    const lhd_model *h = &km.models[l];
    assert_int_equal(h->n, m.n);
    assert_memory_equal(h->M, m.M, m.n * m.n * sizeof *m.M);
    assert_memory_equal(h->K, m.K, m.n * m.n * sizeof *m.K);
    assert_memory_equal(h->C, m.C, m.n * m.n * sizeof *m.C);
    assert_memory_equal(h->static_force, m.static_force, 6 * m.n_connections * sizeof(double));
    /* load case 0 ran at v0: its decomposition there gives the damped modes of a dgeev of
       their own; load case 1 did not */
    assert_true(l == 0 ? km.bases[l] != NULL : km.bases[l] == NULL);
    if (l == 0) /* of this state matrix's order: the modes read it */
      assert_non_null(lhd_response_basis_dgeev(km.bases[l], m.n_pos + m.n + m.n_series));
    lhd_modes own, from;
    assert_int_equal(lhd_modes_compute_undamped(&m, &own, NULL), LHD_OK);
    assert_int_equal(lhd_modes_compute_undamped(&m, &from, NULL), LHD_OK);
    assert_int_equal(lhd_modes_add_damped(&m, v0, &own, NULL), LHD_OK);
    assert_int_equal(lhd_modes_add_damped_from(&m, v0, km.bases[l], &from, NULL), LHD_OK);
    assert_int_equal(own.n_poles, from.n_poles);
    assert_int_equal(own.n_relax, from.n_relax);
    assert_memory_equal(own.pole_re, from.pole_re, own.n_poles * sizeof *own.pole_re);
    assert_memory_equal(own.pole_im, from.pole_im, own.n_poles * sizeof *own.pole_im);
    assert_memory_equal(own.damping_ratio, from.damping_ratio, m.n * sizeof *own.damping_ratio);
    assert_memory_equal(own.damped_freq_hz, from.damped_freq_hz, m.n * sizeof(double));
    assert_memory_equal(own.relax_time_s, from.relax_time_s, own.n_relax * sizeof(double));
    lhd_modes_free(&own);
    lhd_modes_free(&from);
    lhd_model_free(&m);
  }
  lhd_ensemble_models_free(&km);
  lhd_ensemble_models_free(&km); /* freed and zeroed: again is a no-op */
  lhd_ensemble_result_free(&r);
  lhd_ensemble_result_free(&ref);
  lhd_vehicle_free(&veh);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_a8_hand_aggregation),
      cmocka_unit_test(test_failing_load_case_isolated),
      cmocka_unit_test(test_thread_count_independent),
      cmocka_unit_test(test_force_scale),
      cmocka_unit_test(test_method_used_fallback),
      cmocka_unit_test(test_scenario_overrides),
      cmocka_unit_test(test_handed_over_models),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
