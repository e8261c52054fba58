#include "lhd_profile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "fft_impl.h"
#include "lhd_error.h"


struct lhd_profile {
  size_t n_contacts;
  double speed_m_s;
  double s0_m;            /* path distance of grid point 0 */
  double dx_m;
  size_t points;          /* N, a power of two */
  double *grid;           /* [4 N]: S, dS/ds, A, dA/ds per point */
  double offset_m[LHD_MODEL_ROAD_CONTACTS_MAX]; /* distance of contact p behind the leading contact */
  double weight_a[LHD_MODEL_ROAD_CONTACTS_MAX]; /* +1 left, -1 right, 0 centre (or single track) */
  double n_max;
  double max_offset_m;
  int two_tracks;
};

/* ---- deterministic random numbers: splitmix64 */
static uint64_t splitmix64(uint64_t *state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* Uniform in (0, 1): 53 random bits, never 0. */
static double uniform01(uint64_t *state) {
  return ((double)(splitmix64(state) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/* Standard normal (Box-Muller; one of the pair is used, for simplicity and determinism). */
static double normal01(uint64_t *state) {
  double u1 = uniform01(state), u2 = uniform01(state);
  return sqrt(-2.0 * log(u1)) * cos(2.0 * LHD_PI * u2);
}

void lhd_profile_destroy(lhd_profile *profile) {
  if (!profile) return;
  free(profile->grid);
  free(profile);
}

int lhd_profile_create(const lhd_road *road, const lhd_vehicle *vehicle, const lhd_model *model,
                       const lhd_profile_config *config, lhd_profile **out) {
  if (!road || !vehicle || !model || !config || !out) return LHD_EINVAL;
  double v = config->speed_m_s;
  double f_max = config->f_max_hz > 0.0 ? config->f_max_hz : LHD_PROFILE_F_MAX_DEFAULT;
  double ppw = config->points_per_wavelength > 0.0 ? config->points_per_wavelength
                                                   : LHD_PROFILE_PPW_DEFAULT;
  if (!(v > 0.0) || !isfinite(v) || !isfinite(config->t_begin_s) ||
      !isfinite(config->t_end_s) || !(config->t_end_s > config->t_begin_s) || !isfinite(f_max) ||
      !(ppw >= 4.0) || !isfinite(ppw) || config->f_max_hz < 0.0 ||
      config->points_per_wavelength < 0.0 || model->n_contacts == 0 ||
      model->n_contacts > LHD_MODEL_ROAD_CONTACTS_MAX || !(road->gd_n0_m3 >= 0.0) || !(road->waviness > 0.0))
    return LHD_EINVAL;
  lhd_profile *p = calloc(1, sizeof *p);
  if (!p) return LHD_ENOMEM;
  p->n_contacts = model->n_contacts;
  p->speed_m_s = v;
  /* contacts: same leading contact, tracks and delays as the frequency/covariance paths */
  double lead = -INFINITY;
  for (size_t c = 0; c < p->n_contacts; c++) {
    const lhd_connection *conn = &vehicle->connections[model->contact_connection[c]];
    lead = fmax(lead, conn->point_b_m[0]);
    if (conn->track != LHD_TRACK_CENTER) p->two_tracks = 1;
  }
  for (size_t c = 0; c < p->n_contacts; c++) {
    const lhd_connection *conn = &vehicle->connections[model->contact_connection[c]];
    p->offset_m[c] = lead - conn->point_b_m[0];
    p->max_offset_m = fmax(p->max_offset_m, p->offset_m[c]);
    p->weight_a[c] = !p->two_tracks                     ? 0.0
                     : conn->track == LHD_TRACK_LEFT  ? 1.0
                     : conn->track == LHD_TRACK_RIGHT ? -1.0
                                                      : 0.0;
  }
  p->n_max = f_max / v;
  p->dx_m = 1.0 / (ppw * p->n_max);
  double need = v * (config->t_end_s - config->t_begin_s) + p->max_offset_m + 4.0 * p->dx_m;
  double want = ceil(need / p->dx_m);
  if (!(want <= (double)LHD_PROFILE_MAX_POINTS)) {
    free(p);
    return LHD_ERANGE;
  }
  size_t N = 16;
  while ((double)N < want) N <<= 1;
  p->points = N;
  p->s0_m = v * config->t_begin_s - p->max_offset_m - 2.0 * p->dx_m;
  double period = (double)N * p->dx_m, dn = 1.0 / period;
  size_t K = (size_t)floor(p->n_max * period * (1.0 + 1e-12));
  if (K > N / 2 - 1) K = N / 2 - 1;

  int status = LHD_ENOMEM;
  double *re = malloc(N * sizeof *re), *im = malloc(N * sizeof *im);
  double *tc = malloc(N / 2 * sizeof *tc), *ts = malloc(N / 2 * sizeof *ts);
  double *coef = malloc(4 * (K + 1) * sizeof *coef); /* per k: cS re, im, cA re, im */
  p->grid = malloc(4 * N * sizeof *p->grid);
  if (!re || !im || !tc || !ts || !coef || !p->grid) goto done;
  lhd_fft_twiddles(N, tc, ts);
  /* Coefficients c_k of exp(+2 pi i n_k s) for S and A: signal = 2 Re sum c_k e^{...}, so
   * E|c_k|^2 = G dn / 2 gives the band variance G dn. Fixed: |c_k| = sqrt(G dn / 2). Draws in a
   * fixed order: phase S, phase A (fixed) or re/im S, re/im A (Gaussian). */
  uint64_t rng = config->seed ^ 0x6C68646F70742D72ull; /* "lhdopt-r" */
  for (size_t k = 1; k <= K; k++) {
    double n = (double)k * dn, f = n * v;
    double G = v * lhd_road_psd(road, v, f); /* spatial one-sided PSD, m^2 / (cycles/m) */
    double gs = G, ga = 0.0;
    if (p->two_tracks) {
      double gamma = lhd_road_coherence(road, v, f);
      gs = 0.5 * G * (1.0 + gamma);
      ga = 0.5 * G * (1.0 - gamma);
    }
    double *c = coef + 4 * k;
    if (config->amplitudes == LHD_PROFILE_GAUSSIAN) {
      double ss = sqrt(gs * dn / 4.0), sa = sqrt(ga * dn / 4.0);
      c[0] = ss * normal01(&rng);
      c[1] = ss * normal01(&rng);
      c[2] = sa * normal01(&rng);
      c[3] = sa * normal01(&rng);
    } else {
      double as = sqrt(gs * dn / 2.0), aa = sqrt(ga * dn / 2.0);
      double ps = 2.0 * LHD_PI * uniform01(&rng), pa = 2.0 * LHD_PI * uniform01(&rng);
      c[0] = as * cos(ps);
      c[1] = as * sin(ps);
      c[2] = aa * cos(pa);
      c[3] = aa * sin(pa);
    }
  }
  /* Two passes: values, then slopes (multiply by i 2 pi n with the signed wavenumber).
   * Z_k = cS_k + i cA_k, Z_{N-k} = conj(cS_k) + i conj(cA_k): Re z = S, Im z = A. */
  for (int pass = 0; pass < 2; pass++) {
    memset(re, 0, N * sizeof *re);
    memset(im, 0, N * sizeof *im);
    for (size_t k = 1; k <= K; k++) {
      const double *c = coef + 4 * k;
      double zr = c[0] - c[3], zi = c[1] + c[2];  /* cS + i cA */
      double wr = c[0] + c[3], wi = -c[1] + c[2]; /* conj(cS) + i conj(cA) */
      if (pass == 1) {
        double w = 2.0 * LHD_PI * (double)k * dn; /* i w Z and -i w W */
        double t = zr;
        zr = -w * zi;
        zi = w * t;
        t = wr;
        wr = w * wi;
        wi = -w * t;
      }
      re[k] = zr;
      im[k] = zi;
      re[N - k] = wr;
      im[N - k] = wi;
    }
    lhd_fft_inverse(re, im, N, tc, ts);
    for (size_t j = 0; j < N; j++) {
      p->grid[4 * j + (pass ? 1 : 0)] = re[j];
      p->grid[4 * j + (pass ? 3 : 2)] = im[j];
    }
  }
  status = LHD_OK;
done:
  free(re);
  free(im);
  free(tc);
  free(ts);
  free(coef);
  if (status) lhd_profile_destroy(p);
  else *out = p;
  return status;
}

void lhd_profile_components(const lhd_profile *p, double s_m, double *S, double *A, double *dS,
                            double *dA) {
  double x = (s_m - p->s0_m) / p->dx_m;
  double fl = floor(x), tau = x - fl;
  double N = (double)p->points;
  double jm = fmod(fl, N);
  if (jm < 0.0) jm += N;
  size_t j0 = (size_t)jm, j1 = j0 + 1 == p->points ? 0 : j0 + 1;
  const double *g0 = p->grid + 4 * j0, *g1 = p->grid + 4 * j1;
  double h = p->dx_m, t2 = tau * tau, t3 = t2 * tau;
  double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + tau, h01 = -2 * t3 + 3 * t2,
         h11 = t3 - t2;
  double d00 = 6 * t2 - 6 * tau, d10 = 3 * t2 - 4 * tau + 1, d01 = -d00, d11 = 3 * t2 - 2 * tau;
  if (S) *S = h00 * g0[0] + h10 * h * g0[1] + h01 * g1[0] + h11 * h * g1[1];
  if (dS) *dS = (d00 * g0[0] + d01 * g1[0]) / h + d10 * g0[1] + d11 * g1[1];
  if (A) *A = h00 * g0[2] + h10 * h * g0[3] + h01 * g1[2] + h11 * h * g1[3];
  if (dA) *dA = (d00 * g0[2] + d01 * g1[2]) / h + d10 * g0[3] + d11 * g1[3];
}

void lhd_profile_eval(const lhd_profile *p, double t_s, double *u_m, double *udot_m_s) {
  double s = p->speed_m_s * t_s;
  for (size_t c = 0; c < p->n_contacts; c++) {
    double S, A, dS, dA;
    lhd_profile_components(p, s - p->offset_m[c], &S, &A, &dS, &dA);
    double w = p->weight_a[c];
    u_m[c] = S + w * A;
    if (udot_m_s) udot_m_s[c] = p->speed_m_s * (dS + w * dA);
  }
}

int lhd_profile_get_info(const lhd_profile *p, lhd_profile_info *out) {
  if (!p || !out) return LHD_EINVAL;
  memset(out, 0, sizeof *out);
  out->n_contacts = p->n_contacts;
  out->points = p->points;
  out->dx_m = p->dx_m;
  out->period_m = (double)p->points * p->dx_m;
  out->n_min_cycles_per_m = 1.0 / out->period_m;
  out->n_max_cycles_per_m = floor(p->n_max * out->period_m * (1.0 + 1e-12)) / out->period_m;
  out->f_max_hz = out->n_max_cycles_per_m * p->speed_m_s;
  out->max_delay_s = p->max_offset_m / p->speed_m_s;
  out->two_tracks = p->two_tracks;
  return LHD_OK;
}
