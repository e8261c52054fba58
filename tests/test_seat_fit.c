/* The 1-DOF fit of a measured seat transmissibility curve (core/lhd_seat_fit.h):
 *  - an exact 1-DOF curve gives back its spring and damper to 1e-8;
 *  - with 2 % multiplicative noise the fit moves by what the linearised least-squares problem
 *    predicts for the noise drawn, within 5 standard deviations of that estimator (both from a
 *    finite-difference Jacobian of this file's own |T| formula);
 *  - a 2-DOF curve (suspension and cushion) gives the error that the fitted seat and this file's
 *    2-DOF formula give by hand: clearly below the curve at its peak, which a 1-DOF seat cannot
 *    follow, and the reported r.m.s. and maximum over the points;
 *  - each bad input is refused with its message. */
#include <complex.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_seat_fit.h"
#include "test_helpers.h"

/* 61 points at 1/12 octave, 0.5 to 16 Hz: a vendor's usual band and resolution. */
#define N_POINTS 61
static double freq_at(int i) { return 0.5 * pow(2.0, i / 12.0); }

/* ln|T| of a 1-DOF seat in the frequency ratio r = f / f_n: T = (1 + 2i zeta r) / (1 - r^2 + 2i
 * zeta r) - written apart from the module's (k, c) form. */
static double ln_t1(double f, double fn, double zeta) {
  double r = f / fn;
  double complex t = (1 + 2 * I * zeta * r) / (1 - r * r + 2 * I * zeta * r);
  return log(cabs(t));
}

/* |T| of the seat pad of a 2-DOF seat on its platform: the suspension (k1, c1) carries the frame
 * m1, on which the cushion (k2, c2) carries the test mass m2. With z = k + c s:
 *   T = z1 z2 / ((m1 s^2 + z1 + z2)(m2 s^2 + z2) - z2^2). */
typedef struct {
  double m1, m2, k1, c1, k2, c2;
} two_dof;

static double t2(const two_dof *s, double f) {
  double complex p = 2 * I * LHD_PI * f, z1 = s->k1 + s->c1 * p, z2 = s->k2 + s->c2 * p;
  return cabs(z1 * z2 / ((s->m1 * p * p + z1 + z2) * (s->m2 * p * p + z2) - z2 * z2));
}

static lhd_seat_fit_input input_of(const double *f, const double *t, size_t n, double mass) {
  return (lhd_seat_fit_input){.freq_hz = f, .transmissibility = t, .n = n, .mass_kg = mass};
}

static void test_exact_curve(void **state) {
  (void)state;
  static const struct {
    double mass, fn, zeta;
  } seats[] = {{98, 1.2, 0.3}, {55, 2.1, 0.12}, {121, 0.9, 0.6}};
  for (size_t s = 0; s < sizeof seats / sizeof *seats; s++) {
    double f[N_POINTS], t[N_POINTS];
    for (int i = 0; i < N_POINTS; i++) {
      f[i] = freq_at(i);
      t[i] = exp(ln_t1(f[i], seats[s].fn, seats[s].zeta));
    }
    double w = 2 * LHD_PI * seats[s].fn, m = seats[s].mass;
    double k = m * w * w, c = 2 * seats[s].zeta * m * w;
    lhd_seat_fit_input in = input_of(f, t, N_POINTS, m);
    lhd_seat_fit_result r;
    lhd_diag d;
    int status = lhd_seat_fit(&in, &r, &d);
    if (status) fail_msg("%s", lhd_diag_text(&d, status));
    print_message("fn %.2f Hz zeta %.2f: k %.10g (%.10g), c %.10g (%.10g), %zu iterations\n",
                  seats[s].fn, seats[s].zeta, r.k_N_per_m, k, r.c_N_s_per_m, c, r.iterations);
    assert_close(r.k_N_per_m, k, 1e-8);
    assert_close(r.c_N_s_per_m, c, 1e-8);
    assert_close(r.natural_frequency_hz, seats[s].fn, 1e-8);
    assert_close(r.damping_ratio, seats[s].zeta, 1e-8);
    /* the resonance of base excitation, f_n sqrt(sqrt(1 + 8 zeta^2) - 1) / (2 zeta) */
    double z = seats[s].zeta;
    assert_close(r.resonance_hz, seats[s].fn * sqrt(sqrt(1 + 8 * z * z) - 1) / (2 * z), 1e-8);
    assert_true(r.rms_error < 1e-8 && r.max_error < 1e-8 && r.rms_error <= r.max_error);
    assert_int_equal(r.points, N_POINTS);
  }
}

/* A standard normal deviate from a seeded xorshift64* generator (Box-Muller). */
static double normal(uint64_t *state) {
  double u[2];
  for (int j = 0; j < 2; j++) {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    u[j] = ((double)((*state * 2685821657736338717ULL) >> 11) + 0.5) / 9007199254740992.0;
  }
  return sqrt(-2 * log(u[0])) * cos(2 * LHD_PI * u[1]);
}

/* Solve the 2x2 system A x = b (A row-major). */
static void solve2(const double A[4], const double b[2], double x[2]) {
  double det = A[0] * A[3] - A[1] * A[2];
  x[0] = (A[3] * b[0] - A[1] * b[1]) / det;
  x[1] = (A[0] * b[1] - A[2] * b[0]) / det;
}

static void test_noisy_curve(void **state) {
  (void)state;
  const double m = 98, fn = 1.2, zeta = 0.3, sigma = 0.02;
  double f[N_POINTS], t[N_POINTS], eps[N_POINTS], J[N_POINTS][2], wt[N_POINTS];
  uint64_t seed = 20261215;
  double noise2 = 0;
  for (int i = 0; i < N_POINTS; i++) {
    f[i] = freq_at(i);
    double e = normal(&seed);
    t[i] = exp(ln_t1(f[i], fn, zeta)) * (1 + sigma * e);
    eps[i] = log(1 + sigma * e);                   /* the noise on ln|T| */
    noise2 += pow(1 / (1 + sigma * e) - 1, 2);     /* |T_true / T_i - 1|^2 */
    /* d ln|T| / d(ln fn, ln zeta) by central differences */
    const double h = 1e-6;
    J[i][0] = (ln_t1(f[i], fn * exp(h), zeta) - ln_t1(f[i], fn * exp(-h), zeta)) / (2 * h);
    J[i][1] = (ln_t1(f[i], fn, zeta * exp(h)) - ln_t1(f[i], fn, zeta * exp(-h))) / (2 * h);
    /* the documented weights: on a uniform log grid, 1 inside and 1/2 at the ends, scaled to a
       mean of 1 */
    wt[i] = (i == 0 || i == N_POINTS - 1 ? 0.5 : 1.0) * N_POINTS / (N_POINTS - 1.0);
  }
  /* linearised weighted least squares: dtheta = (J'WJ)^-1 J'W eps, covariance
     s^2 (J'WJ)^-1 J'W^2J (J'WJ)^-1 with s^2 = Var(ln(1 + sigma e)) ~ sigma^2 */
  double A[4] = {0}, B[4] = {0}, g[2] = {0};
  for (int i = 0; i < N_POINTS; i++)
    for (int a = 0; a < 2; a++) {
      g[a] += wt[i] * J[i][a] * eps[i];
      for (int b = 0; b < 2; b++) {
        A[2 * a + b] += wt[i] * J[i][a] * J[i][b];
        B[2 * a + b] += wt[i] * wt[i] * J[i][a] * J[i][b];
      }
    }
  double predicted[2], inv[4], e0[2] = {1, 0}, e1[2] = {0, 1}, col[2];
  solve2(A, g, predicted);
  solve2(A, e0, col);
  inv[0] = col[0], inv[2] = col[1];
  solve2(A, e1, col);
  inv[1] = col[0], inv[3] = col[1];
  double sd[2];
  for (int a = 0; a < 2; a++) {
    double v = 0;
    for (int p = 0; p < 2; p++)
      for (int q = 0; q < 2; q++) v += inv[2 * a + p] * B[2 * p + q] * inv[2 * q + a];
    sd[a] = sigma * sqrt(v);
  }
  lhd_seat_fit_input in = input_of(f, t, N_POINTS, m);
  lhd_seat_fit_result r;
  lhd_diag d;
  int status = lhd_seat_fit(&in, &r, &d);
  if (status) fail_msg("%s", lhd_diag_text(&d, status));
  double moved[2] = {log(r.natural_frequency_hz / fn), log(r.damping_ratio / zeta)};
  print_message("ln fn moved %.3e (linear prediction %.3e, sd %.3e), ln zeta %.3e (%.3e, %.3e)\n",
                moved[0], predicted[0], sd[0], moved[1], predicted[1], sd[1]);
  for (int a = 0; a < 2; a++) {
    /* the estimator is within 5 sd of the truth (a 1 in 1.7 million chance to fail by noise) */
    assert_true(fabs(moved[a]) < 5 * sd[a]);
    /* and it is the linearised solution for this noise up to the second-order remainder,
       ~ |dtheta|^2 ~ sd^2, a few % of sd here */
    assert_true(fabs(moved[a] - predicted[a]) < 0.1 * sd[a]);
  }
  /* the reported error is the noise less what two parameters absorb: ||residual||^2 =
     ||noise||^2 - a chi-square of 2 degrees of freedom times sigma^2, below 20 sigma^2 but for 1
     in 20000; i.e. the rms within 20 / (2 n) = 16 % of rms^2, 8 % of the rms */
  double rms_noise = sqrt(noise2 / N_POINTS);
  print_message("rms error %.5f, rms of the noise %.5f\n", r.rms_error, rms_noise);
  assert_true(fabs(r.rms_error / rms_noise - 1) < 0.1);
}

static void test_two_dof_curve(void **state) {
  (void)state;
  /* the bundled air seat (studies/seats/README.md): a 12 kg frame on a 1.1 Hz, zeta 0.35
     suspension, the 98 kg test mass on a cushion whose mode against the frame is at 10 Hz, zeta
     0.3; 0.5 to 10 Hz */
  const two_dof s = {12, 98, 5250, 530, 42000, 400};
  const size_t n = 53;
  double f[N_POINTS], t[N_POINTS];
  for (size_t i = 0; i < n; i++) {
    f[i] = freq_at((int)i);
    t[i] = t2(&s, f[i]);
  }
  lhd_seat_fit_input in = input_of(f, t, n, s.m2);
  lhd_seat_fit_result r;
  lhd_diag d;
  int status = lhd_seat_fit(&in, &r, &d);
  if (status) fail_msg("%s", lhd_diag_text(&d, status));
  /* |T| of the fitted seat from its k, c and the test mass, by hand */
  double k = r.k_N_per_m, c = r.c_N_s_per_m, m = s.m2;
#define T_FIT(w) sqrt((k * k + (w) * (w) * c * c) / \
                      ((k - m * (w) * (w)) * (k - m * (w) * (w)) + (w) * (w) * c * c))
  /* at the curve's peak (1.0 Hz, point 12): the cushion, a spring between the test mass and the
     suspension's damper, lets the resonance rise higher than a 1-DOF seat whose tail also
     follows the isolation region can: the fitted seat lies clearly below the curve there */
  size_t p = 0;
  for (size_t i = 1; i < n; i++)
    if (t[i] > t[p]) p = i;
  assert_int_equal(p, 12);
  double wp = 2 * LHD_PI * f[p], at_peak = T_FIT(wp) / t[p] - 1;
  double worst = 0, sum = 0;
  for (size_t i = 0; i < n; i++) {
    double w = 2 * LHD_PI * f[i], e = fabs(T_FIT(w) / t[i] - 1);
    worst = fmax(worst, e);
    sum += e * e;
  }
#undef T_FIT
  print_message("2-DOF: fn %.4f Hz zeta %.4f; error at %.2f Hz %+.4f, rms %.4f (%.4f), max %.4f "
                "(%.4f)\n", r.natural_frequency_hz, r.damping_ratio, f[p], at_peak, r.rms_error,
                sqrt(sum / (double)n), r.max_error, worst);
  assert_true(at_peak < -0.05);
  assert_true(r.max_error >= fabs(at_peak));
  assert_close(r.max_error, worst, 1e-12);
  assert_close(r.rms_error, sqrt(sum / (double)n), 1e-12);
  /* the suspension's resonance is what the fit finds: within 5 % of the 1.1 Hz spring with the
     110 kg it carries */
  assert_close(r.natural_frequency_hz, 1.1, 0.05);
}

static void expect_refused(const lhd_seat_fit_input *in, int status, const char *text) {
  lhd_seat_fit_result r;
  lhd_diag d;
  int got = lhd_seat_fit(in, &r, &d);
  if (got != status || !strstr(d.text, text))
    fail_msg("status %d '%s', expected %d '%s'", got, d.text, status, text);
  assert_true(r.k_N_per_m == 0 && r.points == 0); /* zeroed */
}

static void test_bad_input(void **state) {
  (void)state;
  double f[N_POINTS], t[N_POINTS];
  for (int i = 0; i < N_POINTS; i++) {
    f[i] = freq_at(i);
    t[i] = exp(ln_t1(f[i], 1.2, 0.3));
  }
  lhd_seat_fit_input in = input_of(f, t, 4, 98);
  expect_refused(&in, LHD_EINVAL, "needs at least 5 points, found 4");
  in = input_of(f, t, N_POINTS, 0);
  expect_refused(&in, LHD_EINVAL, "the test mass must be a positive number of kg, found 0");
  double fb[N_POINTS], tb[N_POINTS];
  memcpy(fb, f, sizeof f);
  memcpy(tb, t, sizeof t);
  fb[0] = 0;
  in = input_of(fb, t, N_POINTS, 98);
  expect_refused(&in, LHD_EINVAL, "point 1: frequency 0 Hz is not positive");
  fb[0] = f[0];
  fb[7] = fb[6];
  expect_refused(&in, LHD_EINVAL, "point 8: frequency 0.707107 Hz does not increase");
  tb[3] = -0.2;
  in = input_of(f, tb, N_POINTS, 98);
  expect_refused(&in, LHD_EINVAL, "point 4: |T| = -0.2 at");
  /* above sqrt(2) f_n the seat only isolates: points 3-16 Hz of the 1.2 Hz seat */
  in = input_of(f + 31, t + 31, N_POINTS - 31, 98);
  expect_refused(&in, LHD_ERANGE, "the curve shows no resonance, so the spring and damper cannot "
                                  "be identified from it");
  /* up to 1 Hz the 1.2 Hz seat rises all the way: the peak is past the last point */
  in = input_of(f, t, 10, 98);
  expect_refused(&in, LHD_ERANGE, "the curve is highest at its last point");
  /* one iteration does not reach the optimum from the peak's estimate */
  in = input_of(f, t, N_POINTS, 98);
  in.max_iterations = 1;
  expect_refused(&in, LHD_EOPTIMIZER, "the fit did not converge in 1 iteration (at f_n");
  expect_refused(NULL, LHD_EINVAL, "no transmissibility curve given");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_curve),
      cmocka_unit_test(test_noisy_curve),
      cmocka_unit_test(test_two_dof_curve),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
