#include "lhd_modes.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_state_space.h"

void lhd_modes_free(lhd_modes *modes) {
  if (!modes) return;
  free(modes->freq_hz);
  free(modes->shape);
  free(modes->damped_freq_hz);
  free(modes->damping_ratio);
  free(modes->kinetic_share);
  free(modes->strain_share);
  free(modes->dominant_body);
  free(modes->overdamped);
  free(modes->series_share);
  free(modes->relax_time_s);
  free(modes->relax_body);
  free(modes->relax_connection);
  free(modes->pole_re);
  free(modes->pole_im);
  memset(modes, 0, sizeof *modes);
}

/* Kinetic energy per body (from the full DOFs, so merged bodies keep their own share) and strain
 * energy per connection of one shape, each normalized to fractions of the total; *series_share
 * (if not NULL) the fraction of the strain energy in the series springs. */
static void energy_shares(const lhd_model *model, const double *phi, double *q_full,
                          double *kinetic, double *strain, double *series_share) {
  size_t n = model->n, nf = model->n_full;
  for (size_t a = 0; a < nf; a++) {
    double sum = 0.0;
    for (size_t j = 0; j < n; j++) sum += model->T[a + nf * j] * phi[j];
    q_full[a] = sum;
  }
  for (size_t i = 0; i < model->n_bodies; i++) kinetic[i] = 0.0;
  for (size_t a = 0; a < nf; a++) {
    const lhd_body *body = &model->bodies[model->full_body[a]];
    int da = model->full_kind[a];
    for (size_t b = 0; b < nf; b++) {
      if (model->full_body[b] != model->full_body[a]) continue;
      int db = model->full_kind[b];
      double mab = 0.0;
      if (da < 3 && db == da) mab = body->mass_kg;
      else if (da >= 3 && db >= 3) mab = body->inertia_kg_m2[da - 3][db - 3];
      kinetic[model->full_body[a]] += q_full[a] * mab * q_full[b];
    }
  }
  double total = 0.0;
  for (size_t i = 0; i < model->n_bodies; i++) total += kinetic[i];
  for (size_t i = 0; i < model->n_bodies; i++) kinetic[i] = total > 0.0 ? kinetic[i] / total : 0.0;

  total = 0.0;
  double series_total = 0.0;
  for (size_t c = 0; c < model->n_connections; c++) {
    const double *D = model->conn_map + c * 6 * n;
    double e = 0.0;
    for (size_t d = 0; d < 6; d++) {
      double delta = 0.0;
      for (size_t j = 0; j < n; j++) delta += D[d + 6 * j] * phi[j];
      e += model->conn_k[c * 6 + d] * delta * delta;
    }
    for (size_t m = 0; m < model->n_series; m++) { /* locked series springs */
      if ((size_t)model->series[m].connection != c) continue;
      double delta = 0.0;
      for (size_t j = 0; j < n; j++) delta += model->series_map[m * n + j] * phi[j];
      e += model->series[m].k * delta * delta;
      series_total += model->series[m].k * delta * delta;
    }
    strain[c] = e;
    total += e;
  }
  for (size_t c = 0; c < model->n_connections; c++)
    strain[c] = total > 0.0 ? strain[c] / total : 0.0;
  if (series_share) *series_share = total > 0.0 ? series_total / total : 0.0;
}

/* Modal assurance criterion of the complex vector v against every real mass-normalized shape
 * phi_j (columns of shape): score[j] = |phi_j^T M v|^2 / (v^H M v), through Mv = M v once, so
 * all n scores cost O(n^2). Mv: [n] scratch. */
static void mac_all(const double *M, const double *shape, size_t n, const double complex *v,
                    double complex *Mv, double *score) {
  double den = 0.0;
  for (size_t a = 0; a < n; a++) {
    double complex sum = 0.0;
    for (size_t b = 0; b < n; b++) sum += M[a + n * b] * v[b];
    Mv[a] = sum;
    den += creal(conj(v[a]) * sum);
  }
  for (size_t j = 0; j < n; j++) {
    double complex num = 0.0;
    for (size_t a = 0; a < n; a++) num += shape[a + n * j] * Mv[a];
    score[j] = den > 0.0 ? creal(num * conj(num)) / den : 0.0;
  }
}

/* Dominant body (kinetic share of the velocity part v, or -1 when nothing moves) and series
 * connection (largest k s^2, or -1 when the series springs hold under 1 % of the pole's energy)
 * of a real pole's eigenvector. */
static void relax_owner(const lhd_model *model, const lhd_state_space *ss, const double *vec,
                        double *phi, double *q_full, double *kinetic, double *strain, int *body,
                        int *connection) {
  size_t n = model->n, nb = model->n_bodies, np = ss->n_pos;
  double vnorm = 0.0, total = 0.0, e_kin = 0.0, e_pot = 0.0;
  for (size_t a = 0; a < n; a++) {
    phi[a] = vec[np + a];
    vnorm += phi[a] * phi[a];
  }
  for (size_t i = 0; i < ss->n_state; i++) total += vec[i] * vec[i];
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++) e_kin += phi[a] * model->M[a + n * b] * phi[b];
  /* q = P p: strain energy of the springs, with q_full as scratch for q */
  for (size_t a = 0; a < n; a++) {
    double sum = 0.0;
    for (size_t i = 0; i < np; i++) sum += model->pos_basis[a + n * i] * vec[i];
    q_full[a] = sum;
  }
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++) e_pot += q_full[a] * model->K[a + n * b] * q_full[b];
  *body = -1;
  if (vnorm > 1e-12 * total) {
    energy_shares(model, phi, q_full, kinetic, strain, NULL);
    int best = 0;
    for (size_t i = 1; i < nb; i++)
      if (kinetic[i] > kinetic[best]) best = (int)i;
    *body = best;
  }
  *connection = -1;
  double best_e = 0.0, series_e = 0.0;
  for (size_t m = 0; m < model->n_series; m++) {
    double sm = vec[np + n + m], e = model->series[m].k * sm * sm;
    series_e += e;
    if (e > best_e) {
      best_e = e;
      *connection = model->series[m].connection;
    }
  }
  if (series_e < 0.01 * (e_kin + e_pot + series_e)) *connection = -1;
}

/* Damped modes and relaxation poles from the state matrix at `speed`, matched to the undamped
 * modes. */
/* basis: NULL, or the state matrix's decomposition (lhd_response_basis_dgeev). */
static int damped_modes(const lhd_model *model, double speed, const lhd_response_basis *basis,
                        lhd_modes *modes, lhd_diag *diag) {
  size_t n = model->n, nb = model->n_bodies, nc = model->n_connections;
  lhd_state_space ss;
  int status = lhd_state_space_build(model, speed, &ss);
  if (status) {
    lhd_diag_set(diag, "could not build the state space (%s)", lhd_strerror(status));
    return status;
  }
  size_t N = ss.n_state, ov = ss.n_pos;
  status = LHD_ENOMEM;
  double *wr = malloc(N * sizeof *wr), *wi = malloc(N * sizeof *wi);
  double *vr = malloc(N * N * sizeof *vr), *vec = malloc(N * sizeof *vec);
  double complex *v = malloc(n * sizeof *v), *Mv = malloc(n * sizeof *Mv);
  double *score = malloc(n * N * sizeof *score);
  int *assigned = calloc(N, sizeof *assigned), *reals = calloc(n, sizeof *reals);
  int *complex_of = malloc(n * sizeof *complex_of), *real_of = malloc(2 * n * sizeof *real_of);
  double *phi = malloc(n * sizeof *phi), *q_full = malloc(model->n_full * sizeof *q_full);
  double *kin = malloc(nb * sizeof *kin), *str = malloc((nc ? nc : 1) * sizeof *str);
  modes->pole_re = malloc(N * sizeof *modes->pole_re);
  modes->pole_im = malloc(N * sizeof *modes->pole_im);
  modes->relax_time_s = malloc(N * sizeof *modes->relax_time_s);
  modes->relax_body = malloc(N * sizeof *modes->relax_body);
  modes->relax_connection = malloc(N * sizeof *modes->relax_connection);
  if (!wr || !wi || !vr || !vec || !v || !Mv || !score || !assigned || !reals || !complex_of ||
      !real_of || !phi || !q_full || !kin || !str || !modes->pole_re || !modes->pole_im ||
      !modes->relax_time_s || !modes->relax_body || !modes->relax_connection)
    goto done;
  status = LHD_ELAPACK;
  const double *dgeev_out = lhd_response_basis_dgeev(basis, N);
  if (dgeev_out) {
    memcpy(wr, dgeev_out, N * sizeof *wr);
    memcpy(wi, dgeev_out + N, N * sizeof *wi);
    memcpy(vr, dgeev_out + 2 * N, N * N * sizeof *vr);
  } else if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)N, ss.A, (lapack_int)N, wr, wi,
                           NULL, 1, vr, (lapack_int)N) != 0) {
    goto done;
  }
  double scale = 0.0;
  for (size_t k = 0; k < N; k++) scale = fmax(scale, hypot(wr[k], wi[k]));
  for (size_t k = 0; k < N; k++)
    if (wr[k] > 1e-9 * scale) {
      lhd_diag_set(diag, "unstable: damped eigenvalue %.6g%+.6gi has a positive real part",
                  wr[k], wi[k]);
      status = LHD_EUNSTABLE;
      goto done;
    }
  /* MAC of the velocity part of every root k with wi >= 0 vs mode j */
  for (size_t k = 0; k < N; k++) {
    int is_complex = wi[k] != 0.0;
    if (is_complex && wi[k] < 0.0) {
      for (size_t j = 0; j < n; j++) score[j + n * k] = -1.0;
      continue;
    }
    for (size_t a = 0; a < n; a++) /* dgeev stores a complex pair k, k+1 as columns (re, im) */
      v[a] = is_complex ? vr[ov + a + N * k] + I * vr[ov + a + N * (k + 1)] : vr[ov + a + N * k];
    mac_all(model->M, modes->shape, n, v, Mv, score + n * k);
  }
  for (size_t j = 0; j < n; j++) complex_of[j] = -1;
  /* Greedy by decreasing MAC: first each mode's oscillating pair, then the real roots of the
   * modes left without one (at most two each). */
  for (int pass = 0; pass < 2; pass++)
    for (;;) {
      double best = -0.5;
      size_t bj = 0, bk = 0;
      for (size_t k = 0; k < N; k++) {
        if (assigned[k] || (wi[k] != 0.0) != (pass == 0)) continue;
        for (size_t j = 0; j < n; j++) {
          if (complex_of[j] >= 0 || reals[j] >= 2) continue;
          if (score[j + n * k] > best) {
            best = score[j + n * k];
            bj = j;
            bk = k;
          }
        }
      }
      if (best < -0.25) break;
      assigned[bk] = 1;
      if (pass == 0) complex_of[bj] = (int)bk;
      else real_of[2 * bj + (size_t)reals[bj]++] = (int)bk;
    }
  for (size_t j = 0; j < n; j++) {
    double omega = 2.0 * LHD_PI * modes->freq_hz[j];
    modes->overdamped[j] = complex_of[j] < 0;
    modes->damped_freq_hz[j] = 0.0;
    if (complex_of[j] >= 0) {
      size_t k = (size_t)complex_of[j];
      modes->damped_freq_hz[j] = wi[k] / (2.0 * LHD_PI);
      modes->damping_ratio[j] = -wr[k] / hypot(wr[k], wi[k]);
    } else if (reals[j] == 2) {
      double s1 = wr[real_of[2 * j]], s2 = wr[real_of[2 * j + 1]];
      modes->damping_ratio[j] = -(s1 + s2) / (2.0 * sqrt(s1 * s2));
    } else if (reals[j] == 1) {
      double s = wr[real_of[2 * j]];
      modes->damping_ratio[j] = -(s + omega * omega / s) / (2.0 * omega);
    } else {
      modes->damping_ratio[j] = 1.0;
    }
  }
  /* every pole, and the real ones as relaxation poles by time constant */
  modes->n_poles = modes->n_relax = 0;
  for (size_t k = 0; k < N; k++) {
    if (wi[k] < 0.0) continue;
    modes->pole_re[modes->n_poles] = wr[k];
    modes->pole_im[modes->n_poles++] = wi[k];
    if (wi[k] != 0.0) continue;
    size_t r = modes->n_relax++;
    for (size_t i = 0; i < N; i++) vec[i] = vr[i + N * k];
    double tau = -1.0 / wr[k];
    int body, conn;
    relax_owner(model, &ss, vec, phi, q_full, kin, str, &body, &conn);
    while (r > 0 && modes->relax_time_s[r - 1] > tau) { /* insertion: ascending */
      modes->relax_time_s[r] = modes->relax_time_s[r - 1];
      modes->relax_body[r] = modes->relax_body[r - 1];
      modes->relax_connection[r] = modes->relax_connection[r - 1];
      r--;
    }
    modes->relax_time_s[r] = tau;
    modes->relax_body[r] = body;
    modes->relax_connection[r] = conn;
  }
  status = LHD_OK;
done:
  if (status == LHD_ENOMEM) lhd_diag_set(diag, "out of memory");
  else if (status == LHD_ELAPACK && diag && !diag->text[0])
    lhd_diag_set(diag, "LAPACK failed computing the damped modes");
  lhd_state_space_free(&ss);
  free(wr);
  free(wi);
  free(vr);
  free(vec);
  free(v);
  free(Mv);
  free(score);
  free(assigned);
  free(reals);
  free(complex_of);
  free(real_of);
  free(phi);
  free(q_full);
  free(kin);
  free(str);
  return status;
}

int lhd_modes_compute(const lhd_model *model, lhd_modes *out, lhd_diag *diag) {
  return lhd_modes_compute_at(model, LHD_MODES_DEFAULT_SPEED_M_S, out, diag);
}

int lhd_modes_compute_at(const lhd_model *model, double speed_m_s, lhd_modes *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!model || !out || !model->n || !(speed_m_s > 0.0)) return LHD_EINVAL;
  int status = lhd_modes_compute_undamped(model, out, diag);
  if (!status) status = lhd_modes_add_damped(model, speed_m_s, out, diag);
  return status;
}

int lhd_modes_add_damped(const lhd_model *model, double speed_m_s, lhd_modes *modes,
                         lhd_diag *diag) {
  return lhd_modes_add_damped_from(model, speed_m_s, NULL, modes, diag);
}

int lhd_modes_add_damped_from(const lhd_model *model, double speed_m_s,
                              const lhd_response_basis *basis, lhd_modes *modes,
                              lhd_diag *diag) {
  if (!model || !modes || modes->n != model->n || !modes->shape || !(speed_m_s > 0.0))
    return LHD_EINVAL;
  if (modes->pole_re) return modes->speed_m_s == speed_m_s ? LHD_OK : LHD_EINVAL; /* there */
  modes->speed_m_s = speed_m_s;
  int status = damped_modes(model, speed_m_s, basis, modes, diag);
  if (status == LHD_ENOMEM) lhd_diag_set(diag, "out of memory");
  if (status) lhd_modes_free(modes);
  return status;
}

int lhd_modes_compute_undamped(const lhd_model *model, lhd_modes *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!model || !out || !model->n) return LHD_EINVAL;
  lhd_diag_clear(diag);
  size_t n = model->n, nb = model->n_bodies, nc = model->n_connections;
  lhd_modes modes;
  memset(&modes, 0, sizeof modes);
  modes.n = n;
  modes.n_bodies = nb;
  modes.n_connections = nc;
  int status = LHD_ENOMEM;
  double *Mcopy = malloc(n * n * sizeof *Mcopy), *lambda = malloc(n * sizeof *lambda);
  double *q_full = malloc(model->n_full * sizeof *q_full);
  modes.freq_hz = malloc(n * sizeof *modes.freq_hz);
  modes.shape = malloc(n * n * sizeof *modes.shape);
  modes.damped_freq_hz = malloc(n * sizeof *modes.damped_freq_hz);
  modes.damping_ratio = malloc(n * sizeof *modes.damping_ratio);
  modes.kinetic_share = malloc(n * nb * sizeof *modes.kinetic_share);
  modes.strain_share = malloc(n * (nc ? nc : 1) * sizeof *modes.strain_share);
  modes.dominant_body = malloc(n * sizeof *modes.dominant_body);
  modes.overdamped = malloc(n * sizeof *modes.overdamped);
  modes.series_share = malloc(n * sizeof *modes.series_share);
  if (!Mcopy || !lambda || !q_full || !modes.freq_hz || !modes.shape || !modes.damped_freq_hz ||
      !modes.damping_ratio || !modes.kinetic_share || !modes.strain_share ||
      !modes.dominant_body || !modes.overdamped || !modes.series_share)
    goto fail;
  /* the locked stiffness: K plus the series springs */
  memcpy(modes.shape, model->K, n * n * sizeof *modes.shape);
  for (size_t m = 0; m < model->n_series; m++) {
    const double *d = model->series_map + m * n;
    for (size_t a = 0; a < n; a++)
      for (size_t b = 0; b < n; b++) modes.shape[a + n * b] += d[a] * model->series[m].k * d[b];
  }
  memcpy(Mcopy, model->M, n * n * sizeof *Mcopy);
  /* itype 1: K x = lambda M x; eigenvectors come back M-orthonormal. */
  lapack_int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', (lapack_int)n, modes.shape,
                                   (lapack_int)n, Mcopy, (lapack_int)n, lambda);
  if (info != 0) {
    lhd_diag_set(diag, "LAPACK dsygvd failed (info %d)", (int)info);
    status = LHD_ELAPACK;
    goto fail;
  }
  double top = fabs(lambda[n - 1]);
  for (size_t j = 0; j < n; j++) {
    if (lambda[j] <= 1e-12 * top) {
      size_t big = 0;
      for (size_t a = 1; a < n; a++)
        if (fabs(modes.shape[a + n * j]) > fabs(modes.shape[big + n * j])) big = a;
      char label[2 * LHD_NAME_MAX];
      lhd_model_dof_label(model, big, label, sizeof label);
      status = lambda[j] < -1e-12 * top ? LHD_EUNSTABLE : LHD_ESINGULAR;
      lhd_diag_set(diag, "mode %zu has %s stiffness (eigenvalue %.3g rad^2/s^2), mostly %s",
              j + 1, status == LHD_EUNSTABLE ? "negative" : "no", lambda[j], label);
      goto fail;
    }
    modes.freq_hz[j] = sqrt(lambda[j]) / (2.0 * LHD_PI);
    /* sign convention: the largest component of each shape is positive */
    size_t big = 0;
    for (size_t a = 1; a < n; a++)
      if (fabs(modes.shape[a + n * j]) > fabs(modes.shape[big + n * j])) big = a;
    if (modes.shape[big + n * j] < 0.0)
      for (size_t a = 0; a < n; a++) modes.shape[a + n * j] = -modes.shape[a + n * j];
    energy_shares(model, modes.shape + n * j, q_full, modes.kinetic_share + j * nb,
                  modes.strain_share + j * nc, &modes.series_share[j]);
    int dominant = 0;
    for (size_t i = 1; i < nb; i++)
      if (modes.kinetic_share[j * nb + i] > modes.kinetic_share[j * nb + (size_t)dominant])
        dominant = (int)i;
    modes.dominant_body[j] = dominant;
    /* the damped part: lhd_modes_add_damped */
    modes.damped_freq_hz[j] = NAN;
    modes.damping_ratio[j] = NAN;
    modes.overdamped[j] = 0;
  }
  free(Mcopy);
  free(lambda);
  free(q_full);
  *out = modes;
  return LHD_OK;
fail:
  if (status == LHD_ENOMEM) lhd_diag_set(diag, "out of memory");
  free(Mcopy);
  free(lambda);
  free(q_full);
  lhd_modes_free(&modes);
  return status;
}
