#include "lhd_calibrate_run.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_model.h"
#include "lhd_parallel.h"
#include "lhd_response.h"

/* Forward-difference step, a fraction of the scaled range. */
#define FD_STEP 1e-6
/* Levenberg-Marquardt damping: start, growth, give-up. */
#define LM_LAMBDA0 1e-3
#define LM_LAMBDA_MAX 1e10
/* Convergence: relative chi-square decrease of an accepted step, or its length in [0, 1]. */
#define LM_RTOL 1e-10
#define LM_STEP_TOL 1e-9
/* An eigenvalue of J^T J below this fraction of the largest has no finite variance. */
#define EIG_FLOOR 1e-12

/* ---- the model's prediction ---------------------------------------------------------------- */

int lhd_calibrate_scenario(const lhd_calibration *c, const double *x, size_t s,
                           lhd_scenario *out) {
  const lhd_design_problem *p = &c->problem;
  lhd_scenario *applied;
  int status = lhd_design_apply_ensemble(p, x, &applied);
  if (status) return status;
  *out = applied ? applied[s] : p->ensemble->scenarios[s];
  free(applied);
  return out->speed_m_s > 0 ? LHD_OK : LHD_EINVAL;
}

int lhd_calibrate_predict(const lhd_calibration *c, const double *x, size_t t,
                          double band_rms[3][LHD_OCTAVE_BANDS_MAX], double aw_m_s2[3],
                          lhd_diag *diag) {
  if (!c || t >= c->n_targets) return LHD_EINVAL;
  const lhd_calibration_target *tg = &c->targets[t];
  const char *sname = c->problem.ensemble->scenarios[tg->scenario].name;
  lhd_vehicle v;
  lhd_scenario sc;
  int status = lhd_design_apply(&c->problem, x, &v);
  if (status) {
    lhd_diag_set(diag, "target %zu (scenario %s): cannot apply the parameters: %s", t, sname,
                 lhd_strerror(status));
    return status;
  }
  if (tg->point_body >= 0) {
    v.seat_body = tg->point_body;
    memcpy(v.seat_point_m, tg->point_m, sizeof v.seat_point_m);
  }
  status = lhd_calibrate_scenario(c, x, tg->scenario, &sc);
  lhd_model m;
  memset(&m, 0, sizeof m);
  lhd_diag why = {0};
  if (!status) status = lhd_model_assemble(&v, sc.load_case, &m, &why);
  lhd_response_input in = {.speed_m_s = sc.speed_m_s, .road = &sc.road,
                           .force_scale = sc.force_scale};
  double *f = NULL, *psd = NULL;
  if (!status && tg->kind == LHD_CALIBRATION_LOG && band_rms) {
    size_t n = tg->n_bands * LHD_CALIBRATE_PER_BAND + 1;
    f = malloc(n * sizeof *f);
    psd = malloc(6 * n * sizeof *psd);
    if (!f || !psd) status = LHD_ENOMEM;
    if (!status) status = lhd_octave_bands_grid(tg->bands, tg->n_bands, LHD_CALIBRATE_PER_BAND, f);
    if (!status) status = lhd_response_psd(&v, &m, &in, f, n, psd);
    for (int j = 0; j < 3 && !status; j++) {
      status = lhd_octave_bands_integrate(f, psd + j, n, 6, tg->bands, tg->n_bands, band_rms[j]);
      for (size_t b = 0; b < tg->n_bands && !status; b++) {
        band_rms[j][b] = sqrt(band_rms[j][b]);
        if (!isfinite(band_rms[j][b])) status = LHD_ENUMERIC;
      }
    }
  }
  if (!status && tg->kind == LHD_CALIBRATION_AW && aw_m_s2) {
    lhd_response_result res;
    memset(&res, 0, sizeof res);
    status = lhd_response_evaluate(&v, &m, NULL, 0, &in, LHD_RESPONSE_COVARIANCE, &res);
    if (!status) memcpy(aw_m_s2, res.aw_m_s2, sizeof res.aw_m_s2);
  }
  if (status)
    lhd_diag_set(diag, "target %zu (scenario %s): %s", t, sname,
                 why.text[0] ? why.text : lhd_strerror(status));
  free(f);
  free(psd);
  lhd_model_free(&m);
  lhd_vehicle_free(&v);
  return status;
}

/* ---- residuals ----------------------------------------------------------------------------- */

/* The residual rows (everything but predicted and residual) in the targets' order. */
static size_t residual_rows(const lhd_calibration *c, lhd_calibrate_residual *rows) {
  size_t n = 0;
  for (size_t t = 0; t < c->n_targets; t++) {
    const lhd_calibration_target *tg = &c->targets[t];
    for (int j = 0; j < 3; j++) {
      if (!tg->axis_used[j]) continue;
      if (tg->kind == LHD_CALIBRATION_AW) {
        if (rows)
          rows[n] = (lhd_calibrate_residual){t, j, NAN, tg->aw_m_s2[j], NAN, tg->sd_m_s2[j], NAN};
        n++;
        continue;
      }
      for (size_t b = 0; b < tg->n_bands; b++, n++) {
        if (!rows) continue;
        double width = tg->bands[b].upper_hz - tg->bands[b].lower_hz;
        rows[n] = (lhd_calibrate_residual){t, j, tg->bands[b].center_hz, sqrt(tg->power[j][b]),
                                           NAN, 0.5 / sqrt(width * tg->effective_s), NAN};
      }
    }
  }
  return n;
}

typedef struct {
  const lhd_calibration *cal;
  const lhd_calibrate_residual *rows;
  size_t n_rows, n_params;
} problem;

/* Weighted residuals r[n_rows] (and the predictions, when pred is not NULL) at physical x. */
static int residuals(const problem *p, const double *x, double *r, double *pred, lhd_diag *diag) {
  double band_rms[3][LHD_OCTAVE_BANDS_MAX];
  size_t k = 0;
  for (size_t t = 0; t < p->cal->n_targets; t++) {
    const lhd_calibration_target *tg = &p->cal->targets[t];
    double aw[3];
    int status = lhd_calibrate_predict(p->cal, x, t, band_rms, aw, diag);
    if (status) return status;
    for (int j = 0; j < 3; j++) {
      if (!tg->axis_used[j]) continue;
      size_t nb = tg->kind == LHD_CALIBRATION_AW ? 1 : tg->n_bands;
      for (size_t b = 0; b < nb; b++, k++) {
        const lhd_calibrate_residual *row = &p->rows[k];
        double model = tg->kind == LHD_CALIBRATION_AW ? aw[j] : band_rms[j][b];
        if (pred) pred[k] = model;
        r[k] = tg->kind == LHD_CALIBRATION_AW ? (model - row->measured) / row->sigma
                                              : (log(model) - log(row->measured)) / row->sigma;
        if (!isfinite(r[k])) {
          lhd_diag_set(diag, "target %zu: the model predicts no %c vibration%s", t, "xyz"[j],
                       tg->kind == LHD_CALIBRATION_AW ? "" : " in a band");
          return LHD_ENUMERIC;
        }
      }
    }
  }
  return LHD_OK;
}

/* ---- the search ---------------------------------------------------------------------------- */

/* Scaled [0, 1] <-> physical. */
static double lo_of(const lhd_design_variable *v) {
  return v->scale == LHD_SCALE_LOG ? log10(v->lower) : v->lower;
}
static double hi_of(const lhd_design_variable *v) {
  return v->scale == LHD_SCALE_LOG ? log10(v->upper) : v->upper;
}
static void to_physical(const lhd_design_problem *dp, const double *t, double *x) {
  for (size_t i = 0; i < dp->n_vars; i++) {
    const lhd_design_variable *v = &dp->vars[i];
    double u = lo_of(v) + t[i] * (hi_of(v) - lo_of(v));
    x[i] = v->scale == LHD_SCALE_LOG ? pow(10.0, u) : u;
  }
}

/* d x / d t of variable i at x (for the standard errors). */
static double dx_dt(const lhd_design_variable *v, double x) {
  double range = hi_of(v) - lo_of(v);
  return v->scale == LHD_SCALE_LOG ? x * log(10.0) * range : range;
}

typedef struct {
  lhd_calibrate_point *pts;
  double *xs;
  size_t n, cap, n_params;
} history;

static int history_add(history *h, size_t start, size_t iteration, int kind, const double *x,
                       double chi2) {
  if (h->n == h->cap) {
    size_t cap = h->cap ? 2 * h->cap : 256;
    lhd_calibrate_point *p = realloc(h->pts, cap * sizeof *p);
    if (!p) return LHD_ENOMEM;
    h->pts = p;
    double *xs = realloc(h->xs, cap * h->n_params * sizeof *xs);
    if (!xs) return LHD_ENOMEM;
    h->xs = xs;
    h->cap = cap;
  }
  memcpy(h->xs + h->n * h->n_params, x, h->n_params * sizeof *x);
  h->pts[h->n++] = (lhd_calibrate_point){start, iteration, kind, NULL, chi2};
  return LHD_OK;
}

static double sumsq(const double *r, size_t n) {
  double s = 0.0;
  for (size_t k = 0; k < n; k++) s += r[k] * r[k];
  return s;
}

/* Jacobian column i as a task of lhd_parallel_map: the residuals at the perturbed point i. */
typedef struct {
  const problem *p;
  const double *xs; /* [n_params x n_params] the perturbed points */
} column_tasks;

static int column_task(void *user, size_t i, double *r, lhd_diag *why) {
  const column_tasks *c = user;
  (void)why; /* a failed column stops the start; its reason is not reported */
  return residuals(c->p, c->xs + i * c->p->n_params, r, NULL, NULL);
}

/* Forward-difference Jacobian J[n_rows x n_params] (column-major) at t with residuals r0;
 * the columns in parallel (threads, and the ranks of an MPI job). Each point goes to the
 * history h (when not NULL). */
static int jacobian(const problem *p, const double *t, const double *r0, double *J, int threads,
                    history *h, size_t start, size_t iteration) {
  size_t np = p->n_params, nr = p->n_rows;
  int status = LHD_OK;
  double *xs = malloc(np * np * sizeof *xs), *step = malloc(np * sizeof *step);
  int *st = calloc(np, sizeof *st);
  if (lhd_parallel_any(!xs || !step || !st)) status = LHD_ENOMEM;
  for (size_t i = 0; i < np && !status; i++) {
    double tt[LHD_OPT_MAX_VARIABLES];
    memcpy(tt, t, np * sizeof *tt);
    step[i] = tt[i] + FD_STEP <= 1.0 ? FD_STEP : -FD_STEP;
    tt[i] += step[i];
    to_physical(&p->cal->problem, tt, xs + i * np);
  }
  column_tasks c = {p, xs};
  lhd_parallel_map_spec spec = {.n = np, .n_values = nr, .threads = threads,
                                .task = column_task, .user = &c};
  if (!status) status = lhd_parallel_map(&spec, st, J, NULL);
  for (size_t i = 0; i < np && !status; i++) {
    double chi = st[i] ? NAN : sumsq(J + i * nr, nr);
    for (size_t k = 0; k < nr; k++) J[i * nr + k] = (J[i * nr + k] - r0[k]) / step[i];
    if (h) status = history_add(h, start, iteration, 1, xs + i * np, chi);
    if (!status && st[i]) status = st[i];
  }
  free(xs);
  free(step);
  free(st);
  return status;
}

/* Solve (A + lambda diag(A)) d = -g for the step d (A n x n column-major, untouched). */
static int lm_step(const double *A, const double *g, size_t n, double lambda, double *d) {
  double M[LHD_OPT_MAX_VARIABLES * LHD_OPT_MAX_VARIABLES];
  memcpy(M, A, n * n * sizeof *M);
  for (size_t i = 0; i < n; i++) {
    double dii = A[i * n + i] > 0 ? A[i * n + i] : 1.0;
    M[i * n + i] += lambda * dii;
    d[i] = -g[i];
  }
  lapack_int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (lapack_int)n, 1, M, (lapack_int)n, d,
                                  (lapack_int)n);
  return info == 0 ? LHD_OK : LHD_ELAPACK;
}

/* J^T J and J^T r. */
static void normal_equations(const double *J, const double *r, size_t nr, size_t np, double *A,
                             double *g) {
  for (size_t i = 0; i < np; i++) {
    g[i] = 0.0;
    for (size_t k = 0; k < nr; k++) g[i] += J[i * nr + k] * r[k];
    for (size_t j = 0; j < np; j++) {
      double s = 0.0;
      for (size_t k = 0; k < nr; k++) s += J[i * nr + k] * J[j * nr + k];
      A[j * np + i] = s;
    }
  }
}

typedef struct {
  double t[LHD_OPT_MAX_VARIABLES];
  double chi2;
} end_point;

/* One Levenberg-Marquardt run from t0. */
static int lm_run(const problem *p, const double *t0, size_t start, const lhd_run_control *ctl,
                  history *h, end_point *end, lhd_diag *diag) {
  size_t np = p->n_params, nr = p->n_rows;
  int threads = ctl ? ctl->threads : 0, status = LHD_OK;
  double *r = malloc(nr * sizeof *r), *rt = malloc(nr * sizeof *rt);
  double *J = malloc(nr * np * sizeof *J);
  double x[LHD_OPT_MAX_VARIABLES], t[LHD_OPT_MAX_VARIABLES], tt[LHD_OPT_MAX_VARIABLES];
  double A[LHD_OPT_MAX_VARIABLES * LHD_OPT_MAX_VARIABLES], g[LHD_OPT_MAX_VARIABLES];
  double d[LHD_OPT_MAX_VARIABLES];
  if (!r || !rt || !J) status = LHD_ENOMEM;
  memcpy(t, t0, np * sizeof *t);
  to_physical(&p->cal->problem, t, x);
  if (!status) status = residuals(p, x, r, NULL, diag);
  double chi2 = status ? NAN : sumsq(r, nr);
  if (status != LHD_ENOMEM) {
    int added = history_add(h, start, 0, 2, x, chi2);
    if (added) status = added;
  }
  double lambda = LM_LAMBDA0;
  for (size_t it = 1; !status && it <= p->cal->max_iterations; it++) {
    /* rank 0's flag: every rank of an MPI job stops at the same iteration */
    if (lhd_parallel_agree(ctl && ctl->stop && *ctl->stop)) {
      status = LHD_EINTERRUPTED;
      break;
    }
    if (ctl && ctl->progress) {
      char msg[128];
      snprintf(msg, sizeof msg, "start %zu of %zu, iteration %zu, chi-square %.6g", start + 1,
               p->cal->starts, it, chi2);
      ctl->progress(ctl->progress_user, msg);
    }
    status = jacobian(p, t, r, J, threads, h, start, it);
    if (status == LHD_ENOMEM) break;
    if (status) { /* a Jacobian point failed: stop this start where it is */
      status = LHD_OK;
      break;
    }
    normal_equations(J, r, nr, np, A, g);
    int accepted = 0;
    double step_len = 0.0, chi_new = chi2;
    while (!accepted && lambda <= LM_LAMBDA_MAX && !status) {
      if (lm_step(A, g, np, lambda, d)) {
        lambda *= 10.0;
        continue;
      }
      step_len = 0.0;
      for (size_t i = 0; i < np; i++) {
        tt[i] = fmin(1.0, fmax(0.0, t[i] + d[i]));
        step_len = fmax(step_len, fabs(tt[i] - t[i]));
      }
      to_physical(&p->cal->problem, tt, x);
      int s = residuals(p, x, rt, NULL, NULL);
      chi_new = s ? NAN : sumsq(rt, nr);
      status = history_add(h, start, it, 0, x, chi_new);
      if (!s && chi_new < chi2) {
        accepted = 1;
        lambda = fmax(lambda / 10.0, 1e-12);
      } else {
        lambda *= 10.0;
      }
      if (step_len < LM_STEP_TOL) break;
    }
    if (!accepted) break;
    double decrease = (chi2 - chi_new) / fmax(chi2, 1e-300);
    memcpy(t, tt, np * sizeof *t);
    memcpy(r, rt, nr * sizeof *r);
    chi2 = chi_new;
    if (!status) status = history_add(h, start, it, 2, x, chi2);
    if (decrease < LM_RTOL || step_len < LM_STEP_TOL) break;
  }
  memcpy(end->t, t, np * sizeof *t);
  end->chi2 = chi2;
  free(r);
  free(rt);
  free(J);
  return status;
}

/* splitmix64: the random starts. */
static double uniform(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) / 9007199254740992.0;
}

static int warn(lhd_calibrate_run_result *o, const char *text) {
  char(*w)[256] = realloc(o->warnings, (o->n_warnings + 1) * sizeof *w);
  if (!w) return LHD_ENOMEM;
  o->warnings = w;
  snprintf(w[o->n_warnings++], sizeof *w, "%s", text);
  return LHD_OK;
}

/* Standard errors, correlations and the identifiability warnings at the optimum t. */
static int uncertainty(const problem *p, const double *t, const double *J,
                       lhd_calibrate_run_result *o) {
  size_t np = p->n_params, nr = p->n_rows;
  const lhd_design_problem *dp = &p->cal->problem;
  double A[LHD_OPT_MAX_VARIABLES * LHD_OPT_MAX_VARIABLES], g[LHD_OPT_MAX_VARIABLES];
  double ev[LHD_OPT_MAX_VARIABLES], C[LHD_OPT_MAX_VARIABLES * LHD_OPT_MAX_VARIABLES];
  double *r = calloc(nr, sizeof *r), x[LHD_OPT_MAX_VARIABLES];
  if (!r) return LHD_ENOMEM;
  normal_equations(J, r, nr, np, A, g);
  free(r);
  for (size_t i = 0; i < np; i++) o->params[i].sensitivity = sqrt(A[i * np + i]);
  if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)np, A, (lapack_int)np, ev))
    return LHD_ELAPACK;
  double top = ev[np - 1];
  /* C = V diag(1/ev) V^T; an undetermined direction makes every variance it touches infinite */
  for (size_t i = 0; i < np; i++)
    for (size_t j = 0; j < np; j++) {
      double s = 0.0;
      for (size_t k = 0; k < np; k++) {
        double vi = A[k * np + i], vj = A[k * np + j];
        if (ev[k] > EIG_FLOOR * top && top > 0) s += vi * vj / ev[k];
        else if (fabs(vi) > 1e-6 && fabs(vj) > 1e-6) s = INFINITY;
      }
      C[j * np + i] = s;
    }
  to_physical(dp, t, x);
  char text[256];
  for (size_t i = 0; i < np; i++) {
    lhd_calibrate_param *q = &o->params[i];
    double var = C[i * np + i];
    q->value = x[i];
    q->lower = dp->vars[i].lower;
    q->upper = dp->vars[i].upper;
    q->at_bound = lhd_design_at_bound(dp, i, x[i]);
    q->std_error = isfinite(var) ? sqrt(var) * fabs(dx_dt(&dp->vars[i], x[i])) : INFINITY;
    q->identifiable = isfinite(var) && sqrt(var) <= 0.5;
    if (!q->identifiable) {
      snprintf(text, sizeof text,
               "%s is not identifiable: the targets barely see it (sensitivity %.3g per search "
               "range; standard error %s half its range)",
               dp->vars[i].param, q->sensitivity, isfinite(var) ? "above" : "infinite, above");
      if (warn(o, text)) return LHD_ENOMEM;
    }
    for (size_t j = 0; j < np; j++) {
      double cij = C[j * np + i], d = sqrt(C[i * np + i] * C[j * np + j]);
      o->correlation[i * np + j] = i == j ? (isfinite(var) ? 1.0 : NAN)
                                  : isfinite(cij) && isfinite(d) && d > 0 ? cij / d : NAN;
    }
  }
  for (size_t i = 0; i < np; i++)
    for (size_t j = i + 1; j < np; j++)
      if (fabs(o->correlation[i * np + j]) > LHD_CALIBRATE_CORRELATION_LIMIT) {
        snprintf(text, sizeof text,
                 "%s and %s are not separately identifiable: correlation %.3f (the targets "
                 "determine a combination of them)",
                 dp->vars[i].param, dp->vars[j].param, o->correlation[i * np + j]);
        o->params[i].identifiable = o->params[j].identifiable = 0;
        if (warn(o, text)) return LHD_ENOMEM;
      }
  for (size_t i = 0; i < np; i++)
    if (o->params[i].at_bound) {
      snprintf(text, sizeof text, "%s ended on its %s bound %g: widen the bound or question the "
               "model", dp->vars[i].param, o->params[i].at_bound < 0 ? "lower" : "upper",
               o->params[i].at_bound < 0 ? o->params[i].lower : o->params[i].upper);
      if (warn(o, text)) return LHD_ENOMEM;
    }
  return LHD_OK;
}

int lhd_calibrate_run(const lhd_study *study, const lhd_calibration *cal,
                      const lhd_run_control *control, lhd_calibrate_run_result *out,
                      lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  lhd_diag_clear(diag);
  if (!study || !cal || !out || !cal->problem.n_vars) return LHD_EINVAL;
  problem p = {cal, NULL, residual_rows(cal, NULL), cal->problem.n_vars};
  size_t np = p.n_params, nr = p.n_rows;
  if (!nr) return LHD_EINVAL;
  lhd_calibrate_run_result o;
  memset(&o, 0, sizeof o);
  o.n_params = np;
  o.n_residuals = nr;
  o.params = calloc(np, sizeof *o.params);
  o.correlation = calloc(np * np, sizeof *o.correlation);
  o.residuals = calloc(nr, sizeof *o.residuals);
  double *J = malloc(nr * np * sizeof *J), *r = malloc(nr * sizeof *r);
  double *pred = malloc(nr * sizeof *pred);
  history h = {NULL, NULL, 0, 0, np};
  int status = o.params && o.correlation && o.residuals && J && r && pred ? LHD_OK : LHD_ENOMEM;
  if (!status) {
    residual_rows(cal, o.residuals);
    p.rows = o.residuals;
  }
  end_point best = {{0}, INFINITY};
  uint64_t rng = (uint64_t)cal->seed;
  for (size_t s = 0; s < cal->starts && !status; s++) {
    double t0[LHD_OPT_MAX_VARIABLES];
    for (size_t i = 0; i < np; i++) {
      const lhd_design_variable *v = &cal->problem.vars[i];
      double base = 0.0;
      lhd_design_baseline(&cal->problem, i, &base);
      double u = v->scale == LHD_SCALE_LOG ? log10(fmax(base, 1e-300)) : base;
      double t_base = fmin(1.0, fmax(0.0, (u - lo_of(v)) / (hi_of(v) - lo_of(v))));
      t0[i] = s == 0 ? t_base : uniform(&rng);
    }
    end_point e;
    lhd_diag why = {0};
    status = lm_run(&p, t0, s, control, &h, &e, &why);
    if (status && status != LHD_ENOMEM && status != LHD_EINTERRUPTED) {
      if (s == 0) { /* the baseline itself cannot be evaluated: an input problem */
        lhd_diag_set(diag, "%s", lhd_diag_text(&why, status));
        break;
      }
      status = LHD_OK; /* a random start in a region the model cannot take: skip it */
      continue;
    }
    if (!status && e.chi2 < best.chi2) {
      best = e;
      o.best_start = s;
    }
  }
  double x[LHD_OPT_MAX_VARIABLES];
  if (!status && !isfinite(best.chi2)) status = LHD_EOPTIMIZER;
  if (!status) {
    to_physical(&cal->problem, best.t, x);
    status = residuals(&p, x, r, pred, diag);
  }
  if (!status) status = jacobian(&p, best.t, r, J, control ? control->threads : 0, NULL,
                                 o.best_start, 0);
  if (!status) status = uncertainty(&p, best.t, J, &o);
  if (!status) {
    for (size_t k = 0; k < nr; k++) {
      o.residuals[k].predicted = pred[k];
      o.residuals[k].residual = r[k];
    }
    o.chi2 = sumsq(r, nr);
    o.dof = nr > np ? nr - np : 0;
    o.chi2_per_dof = o.dof ? o.chi2 / (double)o.dof : NAN;
    o.n_history = h.n;
    o.history = h.pts;
    o.history_x = h.xs;
    for (size_t k = 0; k < h.n; k++) o.history[k].x = o.history_x + k * np;
    h.pts = NULL;
    h.xs = NULL;
  }
  free(J);
  free(r);
  free(pred);
  free(h.pts);
  free(h.xs);
  if (status) {
    lhd_calibrate_run_result_free(&o);
    return status;
  }
  *out = o;
  return LHD_OK;
}

void lhd_calibrate_run_result_free(lhd_calibrate_run_result *r) {
  if (!r) return;
  free(r->params);
  free(r->correlation);
  free(r->residuals);
  free(r->history);
  free(r->history_x);
  free(r->warnings);
  memset(r, 0, sizeof *r);
}
