/* The covariance path's exported linear system (lhd_response_system_build), the one the SciPy
 * benchmark solves: its stationary covariance computed here by a second method - the Lyapunov
 * equations as one Kronecker-product linear system (I (x) A + A (x) I) vec X = -vec Q, and the
 * wheelbase delay's e^{A d} by scaling and squaring of the Taylor series - gives
 * lhd_response_evaluate's r.m.s. values (weighted seat axes and every output) on a beam on two
 * contacts (two delay groups) with an operating force; and the same solve in complex arithmetic
 * at A + i h dA, B + i h dB, C + i h dC (the complex step: Im var / h is the derivative along
 * (dA, dB, dC) to rounding, no truncation error at h = 1e-20) gives lhd_response_tangent's
 * derivatives, whose direction is the central difference of the two perturbed systems. */
#include <complex.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>
#include <lapacke.h>

#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_response.h"
#include "lhd_road.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

static const char beam_yaml[] =
    "name: beam\n"
    "bodies:\n"
    "  - {name: beam, mass: 1000, cg: [0, 0, 1], inertia: [300, 900, 300], dofs: [z, ry]}\n"
    "connections:\n"
    "  - {name: front, a: beam, b: road, point: [1.2, 0, 0], kz: 4e4, cz: 2e3}\n"
    "  - {name: rear, a: beam, b: road, point: [-1.5, 0, 0], kz: 5e4, cz: 2.5e3}\n"
    "seat: {body: beam, point: [0.5, 0, 2]}\n"
    "operating_forces:\n"
    "  - {name: push, body: beam, point: [0, 0, 0.2], direction: x, rms: 300, centre_hz: 1.5,"
    " damping_ratio: 0.5}\n"
    "load_cases:\n"
    "  - name: empty\n";

/* C = A B, all n x n column-major. */
static void zmatmul(size_t n, const double complex *A, const double complex *B,
                    double complex *C) {
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double complex s = 0.0;
      for (size_t k = 0; k < n; k++) s += A[i + n * k] * B[k + n * j];
      C[i + n * j] = s;
    }
}

/* E = e^{A d}: Taylor series of A d / 2^s (norm below 1/2), squared s times. */
static void zexpm(size_t n, const double complex *A, double d, double complex *E) {
  double norm = 0.0;
  for (size_t i = 0; i < n * n; i++) norm = fmax(norm, cabs(A[i] * d));
  norm *= (double)n;
  int s = 0;
  while (norm > 0.5) norm /= 2.0, s++;
  double scale = d / pow(2.0, s);
  double complex *term = malloc(3 * n * n * sizeof *term), *next = term + n * n, *Ad = next + n * n;
  assert_non_null(term);
  for (size_t i = 0; i < n * n; i++) {
    Ad[i] = A[i] * scale;
    term[i] = E[i] = i % (n + 1) == 0 ? 1.0 : 0.0;
  }
  for (int k = 1; k <= 24; k++) {
    zmatmul(n, term, Ad, next);
    for (size_t i = 0; i < n * n; i++) E[i] += (term[i] = next[i] / k);
  }
  for (int q = 0; q < s; q++) {
    zmatmul(n, E, E, next);
    memcpy(E, next, n * n * sizeof *E);
  }
  free(term);
}

/* The variances C X C^T of the system (A, B, C) of `sys`'s shape and delays, all complex: the
 * Lyapunov equations as one Kronecker-product system with Q = sum_g B_g B_g^T + B_F B_F^T +
 * sum_{tau_h > tau_g} (E B_g B_h^T + its transpose), E = e^{A (tau_h - tau_g)} (transposes, not
 * conjugates: analytic in the matrices' entries, for the complex step). */
static void kronecker_variances(const lhd_response_system *sys, const double complex *A,
                                const double complex *B, const double complex *C,
                                double complex *var) {
  size_t N = sys->n_states, nn = sys->n_noises, ny = sys->n_rows, G = sys->n_groups, NN = N * N;
  double complex *Q = calloc(NN, sizeof *Q), *E = malloc(NN * sizeof *E);
  double complex *K = calloc(NN * NN, sizeof *K), *x = malloc(NN * sizeof *x);
  lapack_int *piv = malloc(NN * sizeof *piv);
  assert_true(Q && E && K && x && piv);
  for (size_t k = 0; k < nn; k++)
    for (size_t j = 0; j < N; j++)
      for (size_t i = 0; i < N; i++) Q[i + N * j] += B[i + N * k] * B[j + N * k];
  for (size_t g = 0; g < G; g++)
    for (size_t h = 0; h < G; h++) {
      double d = sys->group_delay_s[h] - sys->group_delay_s[g];
      if (!(d > 0.0)) continue;
      zexpm(N, A, d, E);
      for (size_t k = 0; k < 2; k++)
        for (size_t j = 0; j < N; j++)
          for (size_t i = 0; i < N; i++) {
            double complex eb = 0.0;
            for (size_t l = 0; l < N; l++) eb += E[i + N * l] * B[l + N * (2 * g + k)];
            double complex c = eb * B[j + N * (2 * h + k)];
            Q[i + N * j] += c;
            Q[j + N * i] += c;
          }
    }
  for (size_t j = 0; j < N; j++)
    for (size_t i = 0; i < N; i++) {
      size_t row = i + N * j;
      for (size_t k = 0; k < N; k++) {
        K[row + NN * (k + N * j)] += A[i + N * k];
        K[row + NN * (i + N * k)] += A[j + N * k];
      }
      x[row] = -Q[row];
    }
  assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)NN, 1, K, (lapack_int)NN, piv, x,
                                 (lapack_int)NN),
                   0);
  for (size_t y = 0; y < ny; y++) {
    var[y] = 0.0;
    for (size_t j = 0; j < N; j++)
      for (size_t i = 0; i < N; i++) var[y] += C[y + ny * i] * x[i + N * j] * C[y + ny * j];
  }
  free(Q);
  free(E);
  free(K);
  free(x);
  free(piv);
}

/* The beam's model (load case 0), its outputs, the input at 3 m/s on a class C road and the
 * exported system. */
static void beam_system(const lhd_vehicle *veh, lhd_model *m, lhd_output **outs, size_t *no,
                        lhd_road *road, lhd_response_input *in, lhd_response_system *sys) {
  assert_int_equal(lhd_model_assemble(veh, 0, m, NULL), LHD_OK);
  assert_int_equal(lhd_response_outputs(veh, m, outs, no), LHD_OK);
  assert_int_equal(lhd_road_iso8608('C', road), LHD_OK);
  *in = (lhd_response_input){.speed_m_s = 3.0, .road = road};
  assert_int_equal(lhd_response_system_build(veh, m, *outs, *no, in, sys), LHD_OK);
}

static void test_covariance_by_kronecker(void **state) {
  (void)state;
  write_text_file("beam.yaml", beam_yaml);
  lhd_vehicle veh;
  lhd_diag msg;
  assert_int_equal(lhd_vehicle_file_load("beam.yaml", &veh, &msg), LHD_OK);
  lhd_model m;
  lhd_output *outs;
  size_t no;
  lhd_road road;
  lhd_response_input in;
  lhd_response_system sys;
  beam_system(&veh, &m, &outs, &no, &road, &in, &sys);
  size_t N = sys.n_states, nn = sys.n_noises, ny = sys.n_rows, G = sys.n_groups;
  assert_int_equal(ny, 3 + no);
  assert_int_equal(G, 2);                 /* the two axles, 2.7 m apart */
  assert_int_equal(nn, 2 * G + 1);        /* two road components per group, one force */
  assert_close(sys.group_delay_s[1] - sys.group_delay_s[0], 2.7 / 3.0, 1e-12);
  /* Q = sum_g B_g B_g^T + B_F B_F^T + sum_{tau_h > tau_g} (E B_g B_h^T + its transpose), then
   * (I (x) A + A (x) I) vec X = -vec Q: in complex arithmetic with zero imaginary parts */
  double complex *A = malloc(N * N * sizeof *A), *B = malloc(N * nn * sizeof *B);
  double complex *C = malloc(ny * N * sizeof *C), *cvar = malloc(ny * sizeof *cvar);
  assert_true(A && B && C && cvar);
  for (size_t i = 0; i < N * N; i++) A[i] = sys.A[i];
  for (size_t i = 0; i < N * nn; i++) B[i] = sys.B[i];
  for (size_t i = 0; i < ny * N; i++) C[i] = sys.C[i];
  kronecker_variances(&sys, A, B, C, cvar);
  double *rms = malloc(no * sizeof *rms);
  assert_non_null(rms);
  lhd_response_result r = {.output_rms = rms};
  assert_int_equal(lhd_response_evaluate(&veh, &m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &r),
                   LHD_OK);
  assert_int_equal(r.grid_points, 0);
  for (size_t y = 0; y < ny; y++) {
    double var = creal(cvar[y]);
    double ours = y < 3 ? r.aw_m_s2[y] : rms[y - 3];
    if (y == 1) { /* no lateral motion of the beam */
      assert_true(fabs(var) <= 1e-20 && ours <= 1e-10);
      continue;
    }
    assert_true(ours > 0.0);
    assert_close(sqrt(var), ours, 1e-9);
  }
  free(rms);
  free(A);
  free(B);
  free(C);
  free(cvar);
  lhd_response_system_free(&sys);
  lhd_response_system_free(&sys); /* freed and zeroed: again is a no-op */
  free(outs);
  lhd_model_free(&m);
  lhd_vehicle_free(&veh);
}

/* lhd_response_tangent's derivatives of the beam's r.m.s. values with respect to the front
 * spring's kz against the complex step of the Kronecker solve along the same direction (the
 * tangent's low-rank factors, conjugate-pair real forms and divided differences against a
 * method that has none of them). */
static void test_tangent_by_complex_step(void **state) {
  (void)state;
  write_text_file("beam.yaml", beam_yaml);
  lhd_vehicle veh, lo, hi;
  assert_int_equal(lhd_vehicle_file_load("beam.yaml", &veh, NULL), LHD_OK);
  double kz = 4e4, h = 1e-4 * kz;
  assert_int_equal(lhd_vehicle_copy(&veh, &lo), LHD_OK);
  assert_int_equal(lhd_vehicle_copy(&veh, &hi), LHD_OK);
  assert_int_equal(lhd_vehicle_param_set(&lo, "front.kz", kz - h), LHD_OK);
  assert_int_equal(lhd_vehicle_param_set(&hi, "front.kz", kz + h), LHD_OK);
  lhd_model m, mlo, mhi;
  lhd_output *outs;
  size_t no;
  lhd_road road;
  lhd_response_input in;
  lhd_response_system sys, slo, shi;
  beam_system(&veh, &m, &outs, &no, &road, &in, &sys);
  assert_int_equal(lhd_model_assemble(&lo, 0, &mlo, NULL), LHD_OK);
  assert_int_equal(lhd_model_assemble(&hi, 0, &mhi, NULL), LHD_OK);
  assert_int_equal(lhd_response_system_build(&lo, &mlo, outs, no, &in, &slo), LHD_OK);
  assert_int_equal(lhd_response_system_build(&hi, &mhi, outs, no, &in, &shi), LHD_OK);
  size_t N = sys.n_states, nn = sys.n_noises, ny = sys.n_rows;
  /* the complex step along the central difference of the perturbed systems */
  const double step = 1e-20, span = 2.0 * h;
  double complex *A = malloc(N * N * sizeof *A), *B = malloc(N * nn * sizeof *B);
  double complex *C = malloc(ny * N * sizeof *C), *var = malloc(ny * sizeof *var);
  double *rms = malloc(no * sizeof *rms), *d_rms = malloc(ny * sizeof *d_rms);
  assert_true(A && B && C && var && rms && d_rms);
  for (size_t i = 0; i < N * N; i++) A[i] = sys.A[i] + I * step * (shi.A[i] - slo.A[i]) / span;
  for (size_t i = 0; i < N * nn; i++) B[i] = sys.B[i] + I * step * (shi.B[i] - slo.B[i]) / span;
  for (size_t i = 0; i < ny * N; i++) C[i] = sys.C[i] + I * step * (shi.C[i] - slo.C[i]) / span;
  kronecker_variances(&sys, A, B, C, var);
  lhd_response_param pa = {&lo, &hi, &mlo, &mhi, span};
  lhd_response_result r = {.output_rms = rms};
  assert_int_equal(lhd_response_tangent(&veh, &m, outs, no, &in, &pa, 1, NULL, &r, d_rms),
                   LHD_OK);
  size_t checked = 0;
  for (size_t y = 0; y < ny; y++) {
    double ours = y < 3 ? r.aw_m_s2[y] : rms[y - 3];
    if (y == 1) continue; /* no lateral motion of the beam */
    assert_close(sqrt(creal(var[y])), ours, 1e-9);
    double d = cimag(var[y]) / step / (2.0 * sqrt(creal(var[y]))); /* d rms = d var / 2 rms */
    assert_true(fabs(d) > 1e-12 * ours / kz); /* the spring moves every response */
    /* the two methods' values agree to 4e-11 here, their derivatives to 2.2e-10 */
    assert_close(d_rms[y], d, 1e-9);
    checked++;
  }
  assert_true(checked == ny - 1);
  free(A);
  free(B);
  free(C);
  free(var);
  free(rms);
  free(d_rms);
  lhd_response_system_free(&sys);
  lhd_response_system_free(&slo);
  lhd_response_system_free(&shi);
  free(outs);
  lhd_model_free(&m);
  lhd_model_free(&mlo);
  lhd_model_free(&mhi);
  lhd_vehicle_free(&veh);
  lhd_vehicle_free(&lo);
  lhd_vehicle_free(&hi);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_covariance_by_kronecker),
      cmocka_unit_test(test_tangent_by_complex_step),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
