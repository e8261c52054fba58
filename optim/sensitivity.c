#include "lhd_sensitivity.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"
#include "lhd_sampling.h"

size_t lhd_sobol_plan_size(size_t n_base, size_t d) { return n_base * (d + 2); }

int lhd_sobol_plan(size_t n_base, size_t d, double *points) {
  if (!n_base || !d || 2 * d > LHD_SOBOL_MAX_DIM || !points) return LHD_EINVAL;
  double *ab = malloc(n_base * 2 * d * sizeof *ab);
  if (!ab) return LHD_ENOMEM;
  /* skip the first point (the origin) so that A and B have no shared corner */
  int status = lhd_sampling_sobol(n_base, 2 * d, 1, ab);
  if (status) {
    free(ab);
    return status;
  }
  for (size_t k = 0; k < n_base; k++)
    for (size_t j = 0; j < d; j++) {
      double a = ab[k * 2 * d + j], b = ab[k * 2 * d + d + j];
      points[k * d + j] = a;
      points[(n_base + k) * d + j] = b;
      for (size_t i = 0; i < d; i++) points[((2 + i) * n_base + k) * d + j] = j == i ? b : a;
    }
  free(ab);
  return LHD_OK;
}

/* Indices from the rows listed in idx (a bootstrap resample or the identity). */
static int sobol_estimate(size_t n, size_t d, const double *f, const size_t *idx, double *s1,
                          double *st) {
  const double *fa = f, *fb = f + n;
  double mean = 0.0, var = 0.0;
  for (size_t k = 0; k < n; k++) mean += fa[idx[k]] + fb[idx[k]];
  mean /= (double)(2 * n);
  for (size_t k = 0; k < n; k++)
    var += pow(fa[idx[k]] - mean, 2) + pow(fb[idx[k]] - mean, 2);
  var /= (double)(2 * n - 1);
  if (!(var > 0.0)) return LHD_EINVAL;
  for (size_t i = 0; i < d; i++) {
    const double *fab = f + (2 + i) * n;
    double a = 0.0, b = 0.0;
    for (size_t k = 0; k < n; k++) {
      size_t r = idx[k];
      a += fb[r] * (fab[r] - fa[r]);
      b += pow(fa[r] - fab[r], 2);
    }
    s1[i] = a / (double)n / var;
    st[i] = b / (2.0 * (double)n) / var;
  }
  return LHD_OK;
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int lhd_sobol_analyze(size_t n, size_t d, const double *f, size_t resamples, double confidence,
                      uint64_t seed, lhd_sobol_index *out) {
  if (!n || !d || !f || !out || !(confidence > 0 && confidence < 1)) return LHD_EINVAL;
  size_t *idx = malloc(n * sizeof *idx);
  double *s1 = malloc(d * sizeof *s1), *st = malloc(d * sizeof *st);
  double *b1 = malloc((resamples ? resamples : 1) * d * sizeof *b1);
  double *bt = malloc((resamples ? resamples : 1) * d * sizeof *bt);
  int status = LHD_ENOMEM;
  if (!idx || !s1 || !st || !b1 || !bt) goto done;
  for (size_t k = 0; k < n; k++) idx[k] = k;
  status = sobol_estimate(n, d, f, idx, s1, st);
  if (status) goto done;
  uint64_t state = seed;
  for (size_t b = 0; b < resamples; b++) {
    for (size_t k = 0; k < n; k++) idx[k] = (size_t)(lhd_sampling_uniform(&state) * (double)n);
    double t1[LHD_SOBOL_MAX_DIM], tt[LHD_SOBOL_MAX_DIM];
    if (d > LHD_SOBOL_MAX_DIM || sobol_estimate(n, d, f, idx, t1, tt)) {
      status = LHD_EINVAL;
      goto done;
    }
    for (size_t i = 0; i < d; i++) {
      b1[i * resamples + b] = t1[i];
      bt[i * resamples + b] = tt[i];
    }
  }
  for (size_t i = 0; i < d; i++) {
    out[i].s1 = s1[i];
    out[i].st = st[i];
    out[i].s1_lo = out[i].s1_hi = s1[i];
    out[i].st_lo = out[i].st_hi = st[i];
    if (!resamples) continue;
    qsort(b1 + i * resamples, resamples, sizeof *b1, by_value);
    qsort(bt + i * resamples, resamples, sizeof *bt, by_value);
    size_t lo = (size_t)floor(0.5 * (1 - confidence) * (double)(resamples - 1));
    size_t hi = (size_t)ceil((1 - 0.5 * (1 - confidence)) * (double)(resamples - 1));
    out[i].s1_lo = b1[i * resamples + lo];
    out[i].s1_hi = b1[i * resamples + hi];
    out[i].st_lo = bt[i * resamples + lo];
    out[i].st_hi = bt[i * resamples + hi];
  }
  status = LHD_OK;
done:
  free(idx);
  free(s1);
  free(st);
  free(b1);
  free(bt);
  return status;
}

int lhd_morris_plan(size_t r, size_t d, size_t levels, uint64_t seed, double *points) {
  if (!r || !d || levels < 2 || levels % 2 || !points) return LHD_EINVAL;
  double delta = (double)levels / (2.0 * (double)(levels - 1));
  uint64_t state = seed;
  size_t *order = malloc(d * sizeof *order);
  double *x = malloc(d * sizeof *x);
  if (!order || !x) {
    free(order);
    free(x);
    return LHD_ENOMEM;
  }
  for (size_t t = 0; t < r; t++) {
    /* base point on the grid levels that leave room for a step of delta, random signs */
    for (size_t j = 0; j < d; j++) {
      size_t k = (size_t)(lhd_sampling_uniform(&state) * (double)(levels / 2));
      x[j] = (double)k / (double)(levels - 1);
      if (lhd_sampling_uniform(&state) < 0.5) x[j] += delta; /* start high, step down */
      order[j] = j;
    }
    for (size_t j = d; j-- > 1;) {
      size_t s = (size_t)(lhd_sampling_uniform(&state) * (double)(j + 1));
      size_t tmp = order[j];
      order[j] = order[s];
      order[s] = tmp;
    }
    double *row = points + t * (d + 1) * d;
    memcpy(row, x, d * sizeof *x);
    for (size_t s = 0; s < d; s++) {
      size_t j = order[s];
      x[j] += x[j] + delta <= 1.0 + 1e-12 ? delta : -delta;
      memcpy(row + (s + 1) * d, x, d * sizeof *x);
    }
  }
  free(order);
  free(x);
  return LHD_OK;
}

int lhd_morris_analyze(size_t r, size_t d, const double *points, const double *f,
                       lhd_morris_effect *out) {
  if (!r || !d || !points || !f || !out) return LHD_EINVAL;
  for (size_t j = 0; j < d; j++) out[j] = (lhd_morris_effect){0.0, 0.0, 0.0};
  double *ee = malloc(r * d * sizeof *ee);
  if (!ee) return LHD_ENOMEM;
  for (size_t t = 0; t < r; t++) {
    const double *row = points + t * (d + 1) * d;
    for (size_t s = 0; s < d; s++) {
      const double *a = row + s * d, *b = row + (s + 1) * d;
      size_t j = 0;
      while (j < d && a[j] == b[j]) j++;
      if (j == d) {
        free(ee);
        return LHD_EINVAL;
      }
      ee[j * r + t] = (f[t * (d + 1) + s + 1] - f[t * (d + 1) + s]) / (b[j] - a[j]);
    }
  }
  for (size_t j = 0; j < d; j++) {
    double mu = 0.0, mus = 0.0, var = 0.0;
    for (size_t t = 0; t < r; t++) {
      mu += ee[j * r + t];
      mus += fabs(ee[j * r + t]);
    }
    mu /= (double)r;
    mus /= (double)r;
    for (size_t t = 0; t < r; t++) var += pow(ee[j * r + t] - mu, 2);
    out[j].mu = mu;
    out[j].mu_star = mus;
    out[j].sigma = r > 1 ? sqrt(var / (double)(r - 1)) : 0.0;
  }
  free(ee);
  return LHD_OK;
}
