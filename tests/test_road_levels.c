/* Road roughness as an exact linear scale (lhd_ensemble_evaluate_road_levels,
 * lhd_response_variance_parts): a sweep of road levels from one solve per scenario against
 * independent full evaluations of the ensemble with every Gd(n0) scaled (as
 * lhd_design_apply_ensemble applies road.class_offset), on the default study's machine and
 * ensemble (operating forces beside the road) on both paths; the solves counted; a closed form
 * for a one-DOF on a white-velocity road; 1 and 2 threads bit for bit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_response.h"
#include "lhd_road.h"
#include "lhd_study_file.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

#define N_LEVELS 5
/* road.class_offset values of the sweep: whole and fractional classes both ways */
static const double offsets[N_LEVELS] = {-1.0, -0.35, 0.0, 0.5, 1.0};

/* Relative difference of a and b against the larger (0 when both are 0). */
static double rel_diff(double a, double b) {
  double m = fmax(fabs(a), fabs(b));
  return m > 0.0 ? fabs(a - b) / m : 0.0;
}

/* The sweep against one full evaluation per level; returns the largest relative difference of
 * any r.m.s. value or exposure. Counts the solves of each: the sweep's must be one per scenario
 * and path (two on the frequency path for a machine with operating forces: the road's and the
 * forces'), the full evaluations' one per scenario and level. */
static double sweep_against_full(const lhd_vehicle *veh, const lhd_ensemble *ens,
                                 enum lhd_response_method method, unsigned long long per_scenario) {
  size_t ns = ens->n_scenarios;
  double scale[N_LEVELS];
  for (size_t k = 0; k < N_LEVELS; k++) scale[k] = pow(4.0, offsets[k]);
  lhd_ensemble_result lv[N_LEVELS];
  unsigned long long before = lhd_response_solves();
  assert_int_equal(lhd_ensemble_evaluate_road_levels(veh, ens, method, 2, scale, N_LEVELS, lv),
                   LHD_OK);
  unsigned long long sweep_solves = lhd_response_solves() - before;
  assert_true(sweep_solves == per_scenario * ns);
  /* one thread: the same bits */
  lhd_ensemble_result one[N_LEVELS];
  assert_int_equal(lhd_ensemble_evaluate_road_levels(veh, ens, method, 1, scale, N_LEVELS, one),
                   LHD_OK);
  for (size_t k = 0; k < N_LEVELS; k++) {
    assert_memory_equal(one[k].aw_m_s2, lv[k].aw_m_s2, ns * sizeof *one[k].aw_m_s2);
    assert_memory_equal(one[k].output_rms, lv[k].output_rms,
                        ns * one[k].n_outputs * sizeof(double));
    assert_true(one[k].exposure.a8_m_s2 == lv[k].exposure.a8_m_s2);
    lhd_ensemble_result_free(&one[k]);
  }
  lhd_scenario *sc = malloc(ns * sizeof *sc);
  assert_non_null(sc);
  double worst = 0.0;
  before = lhd_response_solves();
  for (size_t k = 0; k < N_LEVELS; k++) {
    memcpy(sc, ens->scenarios, ns * sizeof *sc);
    for (size_t s = 0; s < ns; s++) sc[s].road.gd_n0_m3 *= pow(4.0, offsets[k]);
    lhd_ensemble scaled = *ens;
    scaled.scenarios = sc;
    lhd_ensemble_result full;
    assert_int_equal(lhd_ensemble_evaluate(veh, &scaled, method, 2, &full), LHD_OK);
    const lhd_ensemble_result *r = &lv[k];
    assert_int_equal(r->n_scenarios, ns);
    assert_int_equal(r->n_outputs, full.n_outputs);
    assert_int_equal(r->exposure_valid, full.exposure_valid);
    assert_true(full.exposure_valid);
    size_t no = full.n_outputs;
    assert_memory_equal(r->status, full.status, ns * sizeof *r->status);
    assert_memory_equal(r->method_used, full.method_used, ns * sizeof *r->method_used);
    assert_memory_equal(r->output_static, full.output_static, ns * no * sizeof(double));
    for (size_t o = 0; o < no; o++) assert_string_equal(r->outputs[o].name, full.outputs[o].name);
    for (size_t s = 0; s < ns; s++) {
      for (size_t a = 0; a < 3; a++)
        worst = fmax(worst, rel_diff(r->aw_m_s2[s][a], full.aw_m_s2[s][a]));
      worst = fmax(worst, rel_diff(r->av_m_s2[s], full.av_m_s2[s]));
      for (size_t o = 0; o < no; o++)
        worst = fmax(worst, rel_diff(r->output_rms[s * no + o], full.output_rms[s * no + o]));
    }
    worst = fmax(worst, rel_diff(r->exposure.a8_m_s2, full.exposure.a8_m_s2));
    worst = fmax(worst, rel_diff(r->exposure.a8_vector_m_s2, full.exposure.a8_vector_m_s2));
    worst = fmax(worst, rel_diff(r->exposure.vdv_m_s175, full.exposure.vdv_m_s175));
    /* the levels differ: the road is what the machine feels most */
    if (k) assert_true(r->exposure.a8_m_s2 > lv[k - 1].exposure.a8_m_s2);
    lhd_ensemble_result_free(&full);
  }
  assert_true(lhd_response_solves() - before == N_LEVELS * ns);
  for (size_t k = 0; k < N_LEVELS; k++) lhd_ensemble_result_free(&lv[k]);
  free(sc);
  return worst;
}

static void load_default(lhd_study *st) {
  lhd_diag msg;
  int status = lhd_study_file_load(LHD_SOURCE_DIR "/studies/default.yaml", st, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  assert_true(st->vehicle.n_operating_forces > 0);
}

/* The default study on the covariance path: one solve per scenario for five levels, equal to
 * the full evaluations to rounding (the split solve sums in another order). */
static void test_default_covariance(void **state) {
  (void)state;
  lhd_study st;
  load_default(&st);
  double worst = sweep_against_full(&st.vehicle, &st.ensemble, LHD_RESPONSE_COVARIANCE, 1);
  print_message("covariance path: largest relative difference %.2e\n", worst);
  assert_true(worst <= 1e-12);
  lhd_study_free(&st);
}

/* The frequency path: the road and the forces evaluated apart on the same grid (two solves per
 * scenario for any number of levels). */
static void test_default_frequency(void **state) {
  (void)state;
  lhd_study st;
  load_default(&st);
  lhd_ensemble two = st.ensemble; /* two scenarios are enough for the frequency path's cost */
  two.n_scenarios = 2;
  double worst = sweep_against_full(&st.vehicle, &two, LHD_RESPONSE_FREQUENCY, 2);
  print_message("frequency path: largest relative difference %.2e\n", worst);
  assert_true(worst <= 1e-12);
  lhd_study_free(&st);
}

/* The parts of one scenario add up to lhd_response_evaluate's variances, and the forces' part
 * is that of the machine on a smooth road (Gd(n0) 0), the road's that without forces. */
static void test_parts_superpose(void **state) {
  (void)state;
  lhd_study st;
  load_default(&st);
  const lhd_scenario *sc = &st.ensemble.scenarios[0];
  lhd_model m;
  assert_int_equal(lhd_model_assemble(&st.vehicle, sc->load_case, &m, NULL), LHD_OK);
  lhd_output *outs;
  size_t no;
  assert_int_equal(lhd_response_outputs(&st.vehicle, &m, &outs, &no), LHD_OK);
  double *road = malloc(2 * (3 + no) * sizeof *road), *force = road + 3 + no;
  double *rms = malloc(no * sizeof *rms);
  lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                           .force_scale = sc->force_scale};
  assert_int_equal(lhd_response_variance_parts(&st.vehicle, &m, outs, no, &in,
                                               LHD_RESPONSE_COVARIANCE, road, force, NULL),
                   LHD_OK);
  lhd_response_result r = {.output_rms = rms};
  assert_int_equal(
      lhd_response_evaluate(&st.vehicle, &m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &r), LHD_OK);
  for (size_t y = 0; y < 3 + no; y++) {
    double full = y < 3 ? r.aw_m_s2[y] : rms[y - 3];
    assert_close(sqrt(road[y] + force[y]), full, 1e-13);
  }
  /* fore-aft: both inputs count (the traction force acts fore-aft) */
  assert_true(force[0] > 0.05 * road[0] && road[0] > 0.05 * force[0]);
  lhd_road smooth = sc->road;
  smooth.gd_n0_m3 = 0.0;
  in.road = &smooth;
  assert_int_equal(
      lhd_response_evaluate(&st.vehicle, &m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &r), LHD_OK);
  for (size_t a = 0; a < 3; a++) assert_close(r.aw_m_s2[a], sqrt(force[a]), 1e-12);
  double zero[LHD_OPERATING_FORCES_MAX] = {0};
  in.road = &sc->road;
  in.force_scale = zero;
  assert_int_equal(
      lhd_response_evaluate(&st.vehicle, &m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &r), LHD_OK);
  for (size_t a = 0; a < 3; a++) assert_close(r.aw_m_s2[a], sqrt(road[a]), 1e-12);
  free(road);
  free(rms);
  free(outs);
  lhd_model_free(&m);
  lhd_study_free(&st);
}

/* A mass on a spring and damper to the road, white road velocity of intensity W (n_min -> 0):
 * the spring force's r.m.s. is k sqrt(W m / (2 c)) at every level, W proportional to Gd(n0);
 * 1 and 2 threads give the same bits. */
static void test_closed_form_and_threads(void **state) {
  (void)state;
  double m = 100, k = 1.0e5, c = 0.6 * sqrt(k * m);
  char text[512];
  snprintf(text, sizeof text,
           "name: one\nbodies:\n  - {name: seat, mass: %g, cg: [0, 0, 1], dofs: [z]}\n"
           "connections:\n  - {name: spring, a: seat, b: road, point: [0, 0, 0], kz: %g, "
           "cz: %.17g}\nseat: {body: seat, point: [0, 0, 1]}\n",
           m, k, c);
  write_text_file("one.yaml", text);
  lhd_vehicle veh;
  lhd_diag msg;
  assert_int_equal(lhd_vehicle_file_load("one.yaml", &veh, &msg), LHD_OK);
  lhd_scenario sc[2];
  memset(sc, 0, sizeof sc);
  for (size_t s = 0; s < 2; s++) {
    assert_int_equal(lhd_road_iso8608(s ? 'D' : 'C', &sc[s].road), LHD_OK);
    sc[s].road.n_min_cycles_per_m = 1e-5;
    sc[s].speed_m_s = 5.0 + 3.0 * (double)s;
    sc[s].hours = 4.0;
    snprintf(sc[s].name, sizeof sc[s].name, "s%zu", s);
  }
  lhd_ensemble ens = {.scenarios = sc, .n_scenarios = 2};
  double scale[N_LEVELS];
  for (size_t q = 0; q < N_LEVELS; q++) scale[q] = pow(4.0, offsets[q]);
  lhd_ensemble_result r1[N_LEVELS], r2[N_LEVELS];
  assert_int_equal(lhd_ensemble_evaluate_road_levels(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1,
                                                     scale, N_LEVELS, r1),
                   LHD_OK);
  assert_int_equal(lhd_ensemble_evaluate_road_levels(&veh, &ens, LHD_RESPONSE_COVARIANCE, 2,
                                                     scale, N_LEVELS, r2),
                   LHD_OK);
  for (size_t q = 0; q < N_LEVELS; q++) {
    assert_int_equal(r1[q].n_outputs, 1);
    for (size_t s = 0; s < 2; s++) {
      double W = 2 * LHD_PI * LHD_PI * sc[s].road.gd_n0_m3 * scale[q] * LHD_ROAD_N0 *
                 LHD_ROAD_N0 * sc[s].speed_m_s;
      assert_close(r1[q].output_rms[s], k * sqrt(W * m / (2 * c)), 1e-3);
    }
    assert_memory_equal(r1[q].aw_m_s2, r2[q].aw_m_s2, 2 * sizeof *r1[q].aw_m_s2);
    assert_memory_equal(r1[q].output_rms, r2[q].output_rms, 2 * sizeof(double));
    assert_true(r1[q].exposure.a8_m_s2 == r2[q].exposure.a8_m_s2);
    lhd_ensemble_result_free(&r1[q]);
    lhd_ensemble_result_free(&r2[q]);
  }
  /* bad levels */
  double bad[2] = {1.0, -0.5};
  assert_int_equal(lhd_ensemble_evaluate_road_levels(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, bad,
                                                     2, r1),
                   LHD_EINVAL);
  bad[1] = NAN;
  assert_int_equal(lhd_ensemble_evaluate_road_levels(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, bad,
                                                     2, r1),
                   LHD_EINVAL);
  assert_int_equal(lhd_ensemble_evaluate_road_levels(&veh, &ens, LHD_RESPONSE_COVARIANCE, 1, bad,
                                                     0, r1),
                   LHD_EINVAL);
  lhd_vehicle_free(&veh);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_covariance),
      cmocka_unit_test(test_default_frequency),
      cmocka_unit_test(test_parts_superpose),
      cmocka_unit_test(test_closed_form_and_threads),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
