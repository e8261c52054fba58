/* Forced response against closed forms (Gobbi & Mastinu 2001 quarter car, 1-DOF seat on white
 * base acceleration), the wheelbase-delay comb filter, and the two independent evaluation paths
 * against each other on the bundled models. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_response.h"
#include "lhd_road.h"
#include "lhd_vehicle_file.h"
#include "lhd_weighting.h"
#include "test_helpers.h"

static const int unweighted[3] = {LHD_RESPONSE_UNWEIGHTED, LHD_RESPONSE_UNWEIGHTED,
                                  LHD_RESPONSE_UNWEIGHTED};

static void load(const char *path, lhd_vehicle *veh) {
  lhd_diag msg;
  int status = lhd_vehicle_file_load(path, veh, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
}

/* Quarter car on a w = 2 road: road velocity white with intensity W = 2 pi^2 Gd(n0) n0^2 v;
 * body acceleration mean square W [c^2 kt + k^2 (ms + mu)] / (2 c ms^2), suspension travel
 * W (ms + mu) / (2 c). The cut-off n_min is set far below the body mode so that the road is
 * white-velocity to within 1e-4. */
static void test_quarter_car_closed_form(void **state) {
  (void)state;
  char path[1024];
  lhd_vehicle veh;
  lhd_model model;
  load(bundled_vehicle("quarter-car.yaml", path, sizeof path), &veh);
  assert_int_equal(lhd_model_assemble(&veh, 0, &model, NULL), LHD_OK);
  lhd_output *outs;
  size_t n_out;
  assert_int_equal(lhd_response_outputs(&veh, &model, &outs, &n_out), LHD_OK);
  size_t travel = output_index(outs, n_out, "suspension_dz");
  double ms = 250, mu = 35, k = 16000, c = 1000, kt = 160000;
  static const char classes[] = {'B', 'C', 'E'};
  static const double speeds_kmh[] = {5, 20, 60};
  for (size_t ci = 0; ci < 3; ci++)
    for (size_t si = 0; si < 3; si++) {
      lhd_road road;
      assert_int_equal(lhd_road_iso8608(classes[ci], &road), LHD_OK);
      road.n_min_cycles_per_m = 1e-5;
      double v = speeds_kmh[si] / 3.6;
      double W = 2 * LHD_PI * LHD_PI * road.gd_n0_m3 * LHD_ROAD_N0 * LHD_ROAD_N0 * v;
      double acc_ms = W * (c * c * kt + k * k * (ms + mu)) / (2 * c * ms * ms);
      double travel_ms = W * (ms + mu) / (2 * c);
      for (int method = 0; method < 2; method++) {
        double rms[16];
        lhd_response_input in = {.speed_m_s = v, .road = &road, .weightings = unweighted};
        lhd_response_result res = {.output_rms = rms};
        assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in,
                                               (enum lhd_response_method)method, &res),
                         LHD_OK);
        /* covariance is exact; the frequency grid is good to well under 0.1 % */
        double tol = method == LHD_RESPONSE_COVARIANCE ? 2e-4 : 1e-3;
        assert_close(res.aw_m_s2[2] * res.aw_m_s2[2], acc_ms, tol);
        assert_close(rms[travel] * rms[travel], travel_ms, tol);
        assert_true(res.aw_m_s2[0] == 0.0 && res.aw_m_s2[1] == 0.0);
      }
    }
  free(outs);
  lhd_model_free(&model);
  lhd_vehicle_free(&veh);
}

/* 1-DOF seat on white base acceleration (a w = 4 road: acceleration one-sided PSD
 * (2 pi)^4 Gd n0^4 v^3, intensity W = 8 pi^4 Gd n0^4 v^3): absolute acceleration mean square
 * W (c^2 + k m) / (2 c m), relative displacement W m^2 / (2 c k). */
static void test_seat_white_base_acceleration(void **state) {
  (void)state;
  lhd_vehicle veh;
  lhd_model model;
  assert_non_null(write_text_file("seat1.yaml",
                                  "name: seat\nbodies:\n  - {name: seat, mass: 90, cg: [0, 0, 1], dofs: [z]}\n"
                                  "connections:\n  - {name: spring, a: seat, b: road, point: [0, 0, 0], kz: 12000, cz: 700}\n"
                                  "seat: {body: seat, point: [0, 0, 1]}\n"));
  load("seat1.yaml", &veh);
  assert_int_equal(lhd_model_assemble(&veh, 0, &model, NULL), LHD_OK);
  lhd_output *outs;
  size_t n_out;
  assert_int_equal(lhd_response_outputs(&veh, &model, &outs, &n_out), LHD_OK);
  /* the only connection is a road contact: its load is k * relative displacement */
  assert_int_equal(n_out, 1);
  double m = 90, k = 12000, c = 700;
  lhd_road road = {.label = "w4", .gd_n0_m3 = 1e-4, .waviness = 4, .n_min_cycles_per_m = 1e-4,
                   .coherence = LHD_COHERENCE_IDENTICAL};
  double v = 3.0, n0 = LHD_ROAD_N0;
  double W = 8 * pow(LHD_PI, 4) * road.gd_n0_m3 * pow(n0, 4) * pow(v, 3);
  double rms[1];
  lhd_response_input in = {.speed_m_s = v, .road = &road, .weightings = unweighted};
  lhd_response_result res = {.output_rms = rms};
  assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in, LHD_RESPONSE_FREQUENCY, &res),
                   LHD_OK);
  assert_close(pow(res.aw_m_s2[2], 2), W * (c * c + k * m) / (2 * c * m), 1e-3);
  assert_close(pow(rms[0] / k, 2), W * m * m / (2 * c * k), 1e-3);
  /* the covariance path realises w = 2 roads only, and says so */
  assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in, LHD_RESPONSE_COVARIANCE, &res),
                   LHD_EINVAL);
  free(outs);
  lhd_model_free(&model);
  lhd_vehicle_free(&veh);
}

/* A critically damped 1-DOF (a defective state matrix: the double eigenvalue -wn has one
 * eigenvector) on a white-velocity road: the relative travel has mean square W m / (2 c)
 * (the quarter-car travel formula with no unsprung mass) for any c. Both paths must keep to it
 * through their fallbacks for ill-conditioned eigenbases; the remaining 0.08 % is the 4 kHz
 * truncation of the tyre deflection's 1/f^2 tail. */
static void test_critically_damped(void **state) {
  (void)state;
  double m = 100, k = 1.0e5, c = 2.0 * sqrt(k * m);
  char text[512];
  snprintf(text, sizeof text,
           "name: critical\nbodies:\n  - {name: seat, mass: %g, cg: [0, 0, 1], dofs: [z]}\n"
           "connections:\n  - {name: spring, a: seat, b: road, point: [0, 0, 0], kz: %g, cz: %.17g}\n"
           "seat: {body: seat, point: [0, 0, 1]}\n",
           m, k, c);
  write_text_file("critical.yaml", text);
  lhd_vehicle veh;
  lhd_model model;
  load("critical.yaml", &veh);
  assert_int_equal(lhd_model_assemble(&veh, 0, &model, NULL), LHD_OK);
  lhd_output *outs;
  size_t n_out;
  assert_int_equal(lhd_response_outputs(&veh, &model, &outs, &n_out), LHD_OK);
  lhd_road road;
  assert_int_equal(lhd_road_iso8608('C', &road), LHD_OK);
  road.n_min_cycles_per_m = 1e-5;
  double v = 5.0, W = 2 * LHD_PI * LHD_PI * road.gd_n0_m3 * LHD_ROAD_N0 * LHD_ROAD_N0 * v;
  double expect = k * sqrt(W * m / (2 * c));
  for (int method = 0; method < 2; method++) {
    double rms[1];
    lhd_response_input in = {.speed_m_s = v, .road = &road};
    lhd_response_result res = {.output_rms = rms};
    assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in,
                                           (enum lhd_response_method)method, &res),
                     LHD_OK);
    /* the covariance path hands the defective model to the frequency path */
    assert_true(res.grid_points > 0);
    print_message("critical damping, %s: load r.m.s. %.6f N, closed form %.6f N\n",
                  method == LHD_RESPONSE_COVARIANCE ? "covariance" : "frequency", rms[0], expect);
    assert_close(rms[0], expect, 2e-3);
  }
  free(outs);
  lhd_model_free(&model);
  lhd_vehicle_free(&veh);
}

/* A symmetric beam on two contacts a wheelbase L apart: the CG bounce sees (u_f + u_r)/2, so
 * its PSD is that of the same beam with both contacts at one x times cos^2(pi f L / v): zeros at
 * f = (2k + 1) v / (2 L). */
static void test_wheelbase_notches(void **state) {
  (void)state;
  const char *fmt =
      "name: beam\nbodies:\n  - {name: beam, mass: 1000, cg: [%g, 0, 1], inertia: [1, 900, 1], dofs: [z, ry]}\n"
      "connections:\n"
      "  - {name: front, a: beam, b: road, point: [%g, 0, 0], kz: 4e4, cz: 2e3}\n"
      "  - {name: rear, a: beam, b: road, point: [%g, 0, 0], kz: 4e4, cz: 2e3}\n"
      "seat: {body: beam, point: [%g, 0, 1]}\n";
  char text[1024];
  double L = 3.0, v = 5.0, tau = L / v;
  lhd_vehicle delayed, together;
  lhd_model md, mt;
  snprintf(text, sizeof text, fmt, -L / 2, 0.0, -L, -L / 2);
  write_text_file("beam_delay.yaml", text);
  load("beam_delay.yaml", &delayed);
  /* same beam: pitch springs at +-L/2 but both contacts read the road at one x... realised as
   * the beam with contacts at the same x and the pitch stiffness restored by rotational springs
   * is not needed: the CG bounce of a symmetric beam does not depend on pitch at all. */
  snprintf(text, sizeof text,
           "name: beam0\nbodies:\n  - {name: beam, mass: 1000, cg: [0, 0, 1], dofs: [z]}\n"
           "connections:\n  - {name: both, a: beam, b: road, point: [0, 0, 0], kz: 8e4, cz: 4e3}\n"
           "seat: {body: beam, point: [0, 0, 1]}\n");
  write_text_file("beam_together.yaml", text);
  load("beam_together.yaml", &together);
  assert_int_equal(lhd_model_assemble(&delayed, 0, &md, NULL), LHD_OK);
  assert_int_equal(lhd_model_assemble(&together, 0, &mt, NULL), LHD_OK);
  lhd_road road;
  assert_int_equal(lhd_road_iso8608('C', &road), LHD_OK);
  lhd_response_input in = {.speed_m_s = v, .road = &road};
  double freqs[6] = {0.3, 0.5 / tau, 0.77, 1.0 / tau, 1.5 / tau, 2.2};
  double pd[36], pt[36];
  assert_int_equal(lhd_response_psd(&delayed, &md, &in, freqs, 6, pd), LHD_OK);
  assert_int_equal(lhd_response_psd(&together, &mt, &in, freqs, 6, pt), LHD_OK);
  for (size_t k = 0; k < 6; k++) {
    double expect = pow(cos(LHD_PI * freqs[k] * tau), 2);
    assert_close_abs(pd[6 * k + 2] / pt[6 * k + 2], expect, 1e-9);
  }
  assert_true(pd[6 * 1 + 2] < 1e-20 * pt[6 * 1 + 2] + 1e-30);
  lhd_model_free(&md);
  lhd_model_free(&mt);
  lhd_vehicle_free(&delayed);
  lhd_vehicle_free(&together);
}

/* Both paths agree to 0.5 % (they share no code beyond the model and the weighting). */
static void check_paths_agree(const char *file, const char *load_case, char road_class,
                              double speed_kmh, enum lhd_coherence coherence) {
  char path[1024];
  lhd_vehicle veh;
  lhd_model model;
  load(bundled_vehicle(file, path, sizeof path), &veh);
  int lc = lhd_vehicle_load_case_index(&veh, load_case);
  assert_true(lc >= 0);
  assert_int_equal(lhd_model_assemble(&veh, (size_t)lc, &model, NULL), LHD_OK);
  lhd_output *outs;
  size_t n_out;
  assert_int_equal(lhd_response_outputs(&veh, &model, &outs, &n_out), LHD_OK);
  lhd_road road;
  assert_int_equal(lhd_road_iso8608(road_class, &road), LHD_OK);
  road.coherence = coherence;
  double cov[64], frq[64], fine[64];
  lhd_response_input in = {.speed_m_s = speed_kmh / 3.6, .road = &road};
  lhd_response_result rc = {.output_rms = cov}, rf = {.output_rms = frq}, rr = {.output_rms = fine};
  assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in, LHD_RESPONSE_COVARIANCE, &rc), LHD_OK);
  assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in, LHD_RESPONSE_FREQUENCY, &rf), LHD_OK);
  in.grid_refine = 2.0;
  assert_int_equal(lhd_response_evaluate(&veh, &model, outs, n_out, &in, LHD_RESPONSE_FREQUENCY, &rr), LHD_OK);
  double worst = 0.0, worst_grid = 0.0;
  for (size_t a = 0; a < 3; a++) {
    if (rc.aw_m_s2[a] < 1e-6 * rc.aw_m_s2[2]) { /* an axis the model cannot move */
      assert_true(rf.aw_m_s2[a] < 1e-6 * rf.aw_m_s2[2]);
      continue;
    }
    worst = fmax(worst, fabs(rf.aw_m_s2[a] / rc.aw_m_s2[a] - 1));
    worst_grid = fmax(worst_grid, fabs(rr.aw_m_s2[a] / rf.aw_m_s2[a] - 1));
  }
  for (size_t o = 0; o < n_out; o++) {
    worst = fmax(worst, fabs(frq[o] / cov[o] - 1));
    worst_grid = fmax(worst_grid, fabs(fine[o] / frq[o] - 1));
  }
  print_message("%s %s class %c %g km/h: aw = %.5f %.5f %.5f m/s^2; worst path difference %.2e,"
                " grid refinement %.2e (%zu points)\n",
                file, load_case, road_class, speed_kmh, rc.aw_m_s2[0], rc.aw_m_s2[1], rc.aw_m_s2[2],
                worst, worst_grid, rf.grid_points);
  assert_true(worst < 5e-3);
  assert_true(worst_grid < 1e-3);
  free(outs);
  lhd_model_free(&model);
  lhd_vehicle_free(&veh);
}

static void test_paths_agree_seed(void **state) {
  (void)state;
  check_paths_agree("seed-6dof.yaml", "empty", 'C', 10, LHD_COHERENCE_RATIONAL);
  check_paths_agree("seed-6dof.yaml", "loaded", 'D', 5, LHD_COHERENCE_RATIONAL);
}

static void test_paths_agree_default_vehicle(void **state) {
  (void)state;
  check_paths_agree("r1700g.yaml", "empty", 'C', 10, LHD_COHERENCE_RATIONAL);
  check_paths_agree("r1700g.yaml", "loaded", 'D', 15, LHD_COHERENCE_INDEPENDENT);
  check_paths_agree("r1700g.yaml", "loaded_tramming", 'C', 5, LHD_COHERENCE_IDENTICAL);
}

/* Scenarios that share a model and a speed share the decomposition of its state matrix
 * (lhd_response_basis, as the ensemble does it): every number is the one a scenario computing its
 * own gives, to the last bit - on the default vehicle (speed-dependent: rolling tyres) and the
 * quarter car (not: any speed shares). */
static void test_shared_basis_bit_identical(void **state) {
  (void)state;
  const char *names[2] = {"r1700g.yaml", "quarter-car.yaml"};
  for (size_t v = 0; v < 2; v++) {
    char path[1024];
    lhd_diag msg;
    lhd_vehicle veh;
    assert_int_equal(lhd_vehicle_file_load(bundled_vehicle(names[v], path, sizeof path), &veh,
                                           &msg), LHD_OK);
    lhd_model m;
    assert_int_equal(lhd_model_assemble(&veh, 0, &m, NULL), LHD_OK);
    assert_int_equal(lhd_model_speed_dependent(&m), v == 0);
    lhd_output *outs;
    size_t no;
    assert_int_equal(lhd_response_outputs(&veh, &m, &outs, &no), LHD_OK);
    lhd_response_basis *basis;
    assert_int_equal(lhd_response_basis_compute(&m, 4.0, &basis), LHD_OK);
    double *rms = calloc(2 * no + 2, sizeof *rms);
    const char classes[2] = {'B', 'D'};
    /* the basis at 4 m/s serves both roads; the quarter car's also another speed */
    for (size_t r = 0; r < 2; r++) {
      lhd_road road;
      assert_int_equal(lhd_road_iso8608(classes[r], &road), LHD_OK);
      double speed = v == 1 && r == 1 ? 9.0 : 4.0;
      lhd_response_input own = {.speed_m_s = speed, .road = &road};
      lhd_response_input shared = own;
      shared.basis = basis;
      lhd_response_result a = {.output_rms = rms}, b = {.output_rms = rms + no + 1};
      assert_int_equal(lhd_response_evaluate(&veh, &m, outs, no, &own, LHD_RESPONSE_COVARIANCE,
                                             &a), LHD_OK);
      assert_int_equal(lhd_response_evaluate(&veh, &m, outs, no, &shared,
                                             LHD_RESPONSE_COVARIANCE, &b), LHD_OK);
      assert_memory_equal(a.aw_m_s2, b.aw_m_s2, sizeof a.aw_m_s2);
      assert_memory_equal(rms, rms + no + 1, no * sizeof *rms);
    }
    free(rms);
    lhd_response_basis_free(basis);
    free(outs);
    lhd_model_free(&m);
    lhd_vehicle_free(&veh);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_quarter_car_closed_form),
      cmocka_unit_test(test_seat_white_base_acceleration),
      cmocka_unit_test(test_wheelbase_notches),
      cmocka_unit_test(test_critically_damped),
      cmocka_unit_test(test_paths_agree_seed),
      cmocka_unit_test(test_paths_agree_default_vehicle),
      cmocka_unit_test(test_shared_basis_bit_identical),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
