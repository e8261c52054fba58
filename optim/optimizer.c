#include "lhd_optimizer.h"

#include <math.h>
#include <nlopt.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"

void lhd_opt_settings_default(lhd_opt_settings *s) {
  memset(s, 0, sizeof *s);
  s->algorithm = LHD_OPT_SLSQP;
  s->starts = 3;
  s->seed = 1;
  s->max_evaluations = 300;
  s->gradient = LHD_OPT_GRADIENT_ANALYTIC;
  s->xtol_rel = 1e-7;
  s->ftol_rel = 1e-10;
  s->fd_step = 1e-5;
  s->feasibility_tol = 1e-6;
}

static const char *const algorithm_names[] = {"slsqp", "mma", "cobyla", "isres"};

int lhd_opt_algorithm_parse(const char *name, enum lhd_opt_algorithm *out) {
  for (int i = 0; i < 4; i++)
    if (!strcmp(name, algorithm_names[i])) {
      *out = (enum lhd_opt_algorithm)i;
      return 0;
    }
  return -1;
}

const char *lhd_opt_algorithm_name(enum lhd_opt_algorithm a) {
  return (unsigned)a < 4 ? algorithm_names[a] : "?";
}

static const char *const gradient_names[] = {"analytic", "finite_difference"};

int lhd_opt_gradient_parse(const char *name, enum lhd_opt_gradient *out) {
  for (int i = 0; i < 2; i++)
    if (!strcmp(name, gradient_names[i])) {
      *out = (enum lhd_opt_gradient)i;
      return 0;
    }
  return -1;
}

const char *lhd_opt_gradient_name(enum lhd_opt_gradient g) {
  return (unsigned)g < 2 ? gradient_names[g] : "?";
}

const char *lhd_opt_code_name(int code) { return nlopt_result_to_string((nlopt_result)code); }

/* State of one NLopt run (one start): the last evaluated point is cached because NLopt asks
 * for the objective and the constraints of the same x in separate calls. */
typedef struct {
  const lhd_opt_problem *p;
  const lhd_opt_settings *s;
  void *ctx;               /* the evaluations' context: p->ctx or the start's own */
  int objective;           /* index of the minimized objective */
  double eps;              /* bound on the other objective, or NaN */
  size_t run;
  size_t evaluations;
  nlopt_opt opt;
  int gradients;           /* the algorithm needs gradients */
  int split;               /* evaluations give the objectives' parts (p->components) */
  int epigraph;            /* minimize t subject to each part of f[objective] <= t */
  int split_eps;           /* the bound on the other objective bounds each of its parts */
  /* cache of the last point and its central-difference gradients */
  int have;
  double u[LHD_OPT_MAX_VARIABLES], f[2], g[LHD_OPT_MAX_CONSTRAINTS];
  double c[2 * LHD_OPT_MAX_COMPONENTS];  /* the parts, f[0]'s then f[1]'s */
  int status;
  int have_grad;
  double df[2][LHD_OPT_MAX_VARIABLES];
  double dg[LHD_OPT_MAX_CONSTRAINTS][LHD_OPT_MAX_VARIABLES];
  double dc[2 * LHD_OPT_MAX_COMPONENTS][LHD_OPT_MAX_VARIABLES];
} run_state;

/* A design that cannot be evaluated gets these (finite, so NLopt can back off). */
#define BAD_OBJECTIVE 1e10
#define BAD_CONSTRAINT 1e3

static int stopped(const run_state *rs) { return rs->s->stop && *rs->s->stop; }

/* The evaluation reported to the settings' record function; serialized, since concurrent
 * starts evaluate at the same time. */
static void record(const run_state *rs, const double *u, const double f[2], const double *g,
                   int status) {
  if (!rs->s->record) return;
#pragma omp critical(lhd_opt_record)
  rs->s->record(rs->s->record_user, rs->run, u, f, g, status);
}

static size_t n_parts(const lhd_opt_problem *p) {
  return p->n_components[0] + p->n_components[1];
}

/* The design u (clamped) evaluated: f, g and, in split mode, the objectives' parts c (may be
 * NULL then). */
static int evaluate_raw(run_state *rs, const double *u_in, double f[2], double *g, double *c) {
  double u[LHD_OPT_MAX_VARIABLES], parts[2 * LHD_OPT_MAX_COMPONENTS];
  const lhd_opt_problem *p = rs->p;
  for (size_t i = 0; i < p->n; i++) u[i] = fmin(fmax(u_in[i], p->lower[i]), p->upper[i]);
  if (!c) c = parts;
  int status = rs->split ? p->components(rs->ctx, u, f, g, c, NULL, NULL, NULL)
                         : p->eval(rs->ctx, u, f, g);
  if (status) {
    f[0] = f[1] = BAD_OBJECTIVE;
    for (size_t j = 0; j < p->n_constraints; j++) g[j] = BAD_CONSTRAINT;
    for (size_t r = 0; rs->split && r < n_parts(p); r++) c[r] = BAD_OBJECTIVE;
  }
  rs->evaluations++;
  record(rs, u, f, g, status);
  return status;
}

/* The problem's own gradients are used */
static int analytic_of(const lhd_opt_problem *p, const lhd_opt_settings *s) {
  return p->gradient && s->gradient == LHD_OPT_GRADIENT_ANALYTIC;
}

static int analytic(const run_state *rs) { return analytic_of(rs->p, rs->s); }

/* evaluate_raw with the problem's gradients into rs->df, rs->dg */
static int evaluate_gradient(run_state *rs, const double *u_in, double f[2], double *g) {
  double u[LHD_OPT_MAX_VARIABLES], df[2 * LHD_OPT_MAX_VARIABLES];
  double dg[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  double dc[2 * LHD_OPT_MAX_COMPONENTS * LHD_OPT_MAX_VARIABLES];
  const lhd_opt_problem *p = rs->p;
  size_t n = p->n, nc = rs->split ? n_parts(p) : 0;
  for (size_t i = 0; i < n; i++) u[i] = fmin(fmax(u_in[i], p->lower[i]), p->upper[i]);
  int status = rs->split ? p->components(rs->ctx, u, f, g, rs->c, df, dg, dc)
                         : p->gradient(rs->ctx, u, f, g, df, dg);
  if (status) {
    f[0] = f[1] = BAD_OBJECTIVE;
    for (size_t j = 0; j < p->n_constraints; j++) g[j] = BAD_CONSTRAINT;
    for (size_t r = 0; r < nc; r++) rs->c[r] = BAD_OBJECTIVE;
    memset(df, 0, sizeof df);
    memset(dg, 0, sizeof dg);
    memset(dc, 0, sizeof dc);
  }
  for (int k = 0; k < 2; k++) memcpy(rs->df[k], df + (size_t)k * n, n * sizeof *df);
  for (size_t j = 0; j < p->n_constraints; j++) memcpy(rs->dg[j], dg + j * n, n * sizeof *dg);
  for (size_t r = 0; r < nc; r++) memcpy(rs->dc[r], dc + r * n, n * sizeof *dc);
  rs->evaluations++;
  record(rs, u, f, g, status);
  return status;
}

/* The point u evaluated (with its gradients when `grad` and they come from the problem). */
static void ensure_point_for(run_state *rs, const double *u, int grad) {
  size_t n = rs->p->n;
  int same = rs->have && !memcmp(rs->u, u, n * sizeof *u);
  if (same && (rs->have_grad || !grad || !analytic(rs))) return;
  memcpy(rs->u, u, n * sizeof *u);
  rs->have = 1;
  rs->have_grad = grad && analytic(rs);
  rs->status = rs->have_grad ? evaluate_gradient(rs, u, rs->f, rs->g)
                             : evaluate_raw(rs, u, rs->f, rs->g, rs->c);
}

static void ensure_point(run_state *rs, const double *u) { ensure_point_for(rs, u, 0); }

/* Central differences of f and g at the cached point; a step that leaves the box is
 * replaced by a one-sided difference (or the problem's gradients at the point). */
static void ensure_gradient(run_state *rs) {
  if (rs->have_grad) return;
  if (analytic(rs)) {
    double u[LHD_OPT_MAX_VARIABLES];
    memcpy(u, rs->u, rs->p->n * sizeof *u);
    rs->have = 0;
    ensure_point_for(rs, u, 1);
    return;
  }
  const lhd_opt_problem *p = rs->p;
  size_t n = p->n, m = p->n_constraints;
  double up[LHD_OPT_MAX_VARIABLES], fp[2], fm[2], gp[LHD_OPT_MAX_CONSTRAINTS],
      gm[LHD_OPT_MAX_CONSTRAINTS];
  for (size_t i = 0; i < n; i++) {
    double h = rs->s->fd_step * fmax(1.0, fabs(rs->u[i]));
    double hi = fmin(h, p->upper[i] - rs->u[i]), lo = fmin(h, rs->u[i] - p->lower[i]);
    memcpy(up, rs->u, n * sizeof *up);
    up[i] = rs->u[i] + hi;
    evaluate_raw(rs, up, fp, gp, NULL);
    up[i] = rs->u[i] - lo;
    evaluate_raw(rs, up, fm, gm, NULL);
    double span = hi + lo;
    for (int k = 0; k < 2; k++) rs->df[k][i] = span > 0 ? (fp[k] - fm[k]) / span : 0.0;
    for (size_t j = 0; j < m; j++) rs->dg[j][i] = span > 0 ? (gp[j] - gm[j]) / span : 0.0;
  }
  rs->have_grad = 1;
}

static double nlopt_objective(unsigned n, const double *u, double *grad, void *data) {
  run_state *rs = data;
  if (stopped(rs)) nlopt_force_stop(rs->opt);
  ensure_point_for(rs, u, grad != NULL);
  if (grad) {
    ensure_gradient(rs);
    memcpy(grad, rs->df[rs->objective], n * sizeof *grad);
  }
  return rs->f[rs->objective];
}

/* The epigraph form's objective: t, the last variable (its parts are constraints). */
static double nlopt_epigraph(unsigned n, const double *x, double *grad, void *data) {
  run_state *rs = data;
  if (stopped(rs)) nlopt_force_stop(rs->opt);
  if (grad) {
    memset(grad, 0, n * sizeof *grad);
    grad[n - 1] = 1.0;
  }
  return x[n - 1];
}

/* All constraints at once: g; in epigraph form each part of the minimized objective - t; then
 * the epsilon bound on the other objective (on each of its parts in split mode). x is u, with
 * t after it in epigraph form (nn = p->n + 1). */
static void nlopt_constraints(unsigned m, double *result, unsigned nn, const double *x,
                              double *grad, void *data) {
  run_state *rs = data;
  ensure_point_for(rs, x, grad != NULL);
  if (grad) ensure_gradient(rs);
  const lhd_opt_problem *p = rs->p;
  size_t mc = p->n_constraints, n = p->n, row = 0;
  int k = rs->objective, other = 1 - k;
  if (grad) memset(grad, 0, (size_t)m * nn * sizeof *grad);
  for (size_t j = 0; j < mc; j++, row++) {
    result[row] = rs->g[j];
    if (grad) memcpy(grad + row * nn, rs->dg[j], n * sizeof *grad);
  }
  size_t first[2] = {0, p->n_components[0]};
  for (size_t r = 0; rs->epigraph && r < p->n_components[k]; r++, row++) {
    result[row] = rs->c[first[k] + r] - x[n];
    if (grad) {
      memcpy(grad + row * nn, rs->dc[first[k] + r], n * sizeof *grad);
      grad[row * nn + n] = -1.0;
    }
  }
  if (!isfinite(rs->eps)) return;
  /* the bound is scaled by |eps| so that it is of order 1 like the other constraints */
  double scale = fabs(rs->eps) > 0 ? fabs(rs->eps) : 1.0;
  size_t bounds = rs->split_eps ? p->n_components[other] : 1;
  for (size_t r = 0; r < bounds; r++, row++) {
    const double *d = rs->split_eps ? rs->dc[first[other] + r] : rs->df[other];
    double value = rs->split_eps ? rs->c[first[other] + r] : rs->f[other];
    result[row] = (value - rs->eps) / scale;
    for (size_t i = 0; grad && i < n; i++) grad[row * nn + i] = d[i] / scale;
  }
}

static nlopt_algorithm nlopt_of(enum lhd_opt_algorithm a) {
  switch (a) {
  case LHD_OPT_MMA: return NLOPT_LD_MMA;
  case LHD_OPT_COBYLA: return NLOPT_LN_COBYLA;
  case LHD_OPT_ISRES: return NLOPT_GN_ISRES;
  default: return NLOPT_LD_SLSQP;
  }
}

/* splitmix64: start points that depend only on the seed. */
static double uniform01(uint64_t *state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static double max_violation(const double *g, size_t m) {
  double v = 0.0;
  for (size_t j = 0; j < m; j++) v = fmax(v, g[j]);
  return v;
}

/* Is candidate a better result than incumbent for objective k? Feasible beats infeasible;
 * among feasible, lower objective; among infeasible, lower violation. */
static int better(const lhd_opt_point *cand, const lhd_opt_point *inc, int k) {
  if (cand->feasible != inc->feasible) return cand->feasible;
  if (cand->feasible) return cand->f[k] < inc->f[k];
  return cand->violation < inc->violation;
}

/* One start of lhd_opt_minimize: its NLopt run and the point it returned. */
typedef struct {
  run_state rs;
  double u[LHD_OPT_MAX_VARIABLES + 1]; /* the start point, then NLopt's result */
  lhd_opt_point cand;                  /* the result evaluated again (when ran) */
  int ran;                             /* not skipped because of the stop flag */
  int status;                          /* LHD_OK, or LHD_EOPTIMIZER: NLopt could not be set up */
} start_state;

/* NLopt's evaluation budget of one start: a gradient evaluation costs 2n + 1 evaluations
 * (lhd_opt_settings.max_evaluations), so the gradient-based algorithms' count is budgeted
 * accordingly. */
static size_t nlopt_budget(size_t n, const lhd_opt_settings *s, int gradients) {
  return gradients ? s->max_evaluations / (2 * n + 1) + 1 : s->max_evaluations;
}

static int uses_gradients(const lhd_opt_settings *s) {
  return s->algorithm == LHD_OPT_SLSQP || s->algorithm == LHD_OPT_MMA;
}

/* NLopt stops at its budget, and each of its evaluations is at most one of the problem's
 * (ensure_point_for caches the point; a gradient asked for at a point evaluated without one is
 * a further NLopt evaluation), or with finite differences the point and its 2n neighbours
 * (ensure_gradient); run_start adds the epigraph form's first point and the final
 * re-evaluation. */
size_t lhd_opt_start_evaluations_max(const lhd_opt_problem *p, const lhd_opt_settings *s) {
  int gradients = uses_gradients(s);
  int differences = gradients && !analytic_of(p, s);
  return nlopt_budget(p->n, s, gradients) * (differences ? 2 * p->n + 1 : 1) + 2;
}

/* The NLopt run of one start (st->u its start point) with m constraints in nn variables
 * (u, and t in epigraph form), and its result judged: st->cand. */
static void run_start(start_state *st, size_t m, size_t nn, const double *tol) {
  run_state *rs = &st->rs;
  const lhd_opt_problem *p = rs->p;
  const lhd_opt_settings *s = rs->s;
  size_t n = p->n;
  int objective = rs->objective;
  double eps = rs->eps, *u = st->u;
  if (stopped(rs)) return;
  st->ran = 1;
  rs->opt = nlopt_create(nlopt_of(s->algorithm), (unsigned)nn);
  if (!rs->opt) {
    st->status = LHD_EOPTIMIZER;
    return;
  }
  double lower[LHD_OPT_MAX_VARIABLES + 1], upper[LHD_OPT_MAX_VARIABLES + 1];
  memcpy(lower, p->lower, n * sizeof *lower);
  memcpy(upper, p->upper, n * sizeof *upper);
  if (rs->epigraph) { /* t starts on the objective at the start point: its parts' largest */
    ensure_point_for(rs, u, 1);
    u[n] = rs->f[objective];
    lower[n] = -HUGE_VAL;
    upper[n] = HUGE_VAL;
  }
  nlopt_set_lower_bounds(rs->opt, lower);
  nlopt_set_upper_bounds(rs->opt, upper);
  nlopt_set_min_objective(rs->opt, rs->epigraph ? nlopt_epigraph : nlopt_objective, rs);
  if (m && nlopt_add_inequality_mconstraint(rs->opt, (unsigned)m, nlopt_constraints, rs, tol) < 0)
    st->status = LHD_EOPTIMIZER;
  nlopt_set_xtol_rel(rs->opt, s->xtol_rel);
  nlopt_set_ftol_rel(rs->opt, s->ftol_rel);
  nlopt_set_maxeval(rs->opt, (int)nlopt_budget(n, s, rs->gradients));
  if (s->algorithm == LHD_OPT_ISRES) nlopt_set_population(rs->opt, (unsigned)(20 * (n + 1)));
  double fmin_val = 0.0;
  nlopt_result code = st->status ? NLOPT_FAILURE : nlopt_optimize(rs->opt, u, &fmin_val);
  nlopt_destroy(rs->opt);
  rs->opt = NULL;
  if (st->status) return;
  /* Judge the returned point ourselves: evaluate it again (clamped), check feasibility. */
  lhd_opt_point *cand = &st->cand;
  for (size_t i = 0; i < n; i++) cand->u[i] = fmin(fmax(u[i], p->lower[i]), p->upper[i]);
  cand->status = evaluate_raw(rs, cand->u, cand->f, cand->g, NULL);
  double viol = max_violation(cand->g, p->n_constraints);
  if (isfinite(eps))
    viol = fmax(viol, (cand->f[1 - objective] - eps) / (fabs(eps) > 0 ? fabs(eps) : 1.0));
  cand->violation = viol;
  cand->feasible = cand->status == LHD_OK && viol <= s->feasibility_tol;
  cand->nlopt_code = (int)code;
  cand->interrupted = stopped(rs);
}

/* How many starts run at once: the settings' threads, when the problem gives each start its
 * own context and the algorithm draws no random numbers from NLopt (whose sequence runs on
 * from one start to the next). */
static int start_team(const lhd_opt_problem *p, const lhd_opt_settings *s) {
  if (!p->open_start || s->algorithm == LHD_OPT_ISRES || s->starts < 2) return 1;
  int threads = s->threads > 0 ? s->threads : omp_get_max_threads();
  return threads < (int)s->starts ? threads : (int)s->starts;
}

/* The starts of one lhd_opt_minimize and what they share. */
typedef struct {
  const lhd_opt_problem *p;
  start_state *st;
  size_t n_starts, m, nn, run;
  const double *tol;
  int start_threads; /* the threads of a start's context (open_start) */
} starts_job;

static int start_task(void *data, size_t k, double *values);

/* 1 in every process when `failed` in any (lhd_opt_problem.agree), so that a failure one
 * process meets alone (out of memory) takes all past the next map together. */
static int any_failed(const lhd_opt_problem *p, int failed) {
  return p->agree ? p->agree(p->map_user, failed) : failed != 0;
}

/* `status`, or LHD_ENOMEM where it is 0 and another process failed. */
static int agreed_status(const lhd_opt_problem *p, int status) {
  return any_failed(p, status != 0) && !status ? LHD_ENOMEM : status;
}

/* The starts here: each its own context (or the problem's), concurrently over `team` threads
 * when the contexts allow it. With a map that does not carry them (no save_start), every
 * process runs every start. */
static int run_starts_here(starts_job *job, int team) {
  const lhd_opt_problem *p = job->p;
  int status = LHD_OK;
  for (size_t k = 0; k < job->n_starts && !status; k++) {
    run_state *rs = &job->st[k].rs;
    rs->ctx = p->open_start ? p->open_start(p->ctx, job->run, job->start_threads) : p->ctx;
    if (!rs->ctx) status = LHD_ENOMEM;
  }
  if (!status) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(team) if (team > 1)
    for (size_t k = 0; k < job->n_starts; k++)
      run_start(&job->st[k], job->m, job->nn, job->tol);
  }
  if (p->map) { /* a map of no task, so that the stop reads the same again everywhere */
    int none, mapped = p->map(p->map_user, 0, 0, team, start_task, job, &none, NULL);
    if (!status && mapped != LHD_EINTERRUPTED) status = mapped;
  }
  return status; /* agreed by lhd_opt_minimize */
}

/* What a start's record carries besides its context (lhd_opt_problem.save_start). */
typedef struct {
  int status, ran;
  size_t evaluations;
  lhd_opt_point cand;
} start_outcome;

#define OUTCOME_VALUES ((sizeof(start_outcome) + sizeof(double) - 1) / sizeof(double))
#define START_NOT_RUN 1 /* a task's status until it ran (LHD_E* are negative) */

/* Task k of the map: start k run on a copy of its state (st[k] stays the start point, in case
 * it has to run again), its outcome and its context saved into the record. */
static int start_task(void *data, size_t k, double *values) {
  starts_job *job = data;
  const lhd_opt_problem *p = job->p;
  start_state *w = malloc(sizeof *w);
  if (!w) return LHD_ENOMEM;
  *w = job->st[k];
  w->rs.ctx = p->open_start(p->ctx, job->run, job->start_threads);
  if (!w->rs.ctx) {
    free(w);
    return LHD_ENOMEM;
  }
  run_start(w, job->m, job->nn, job->tol);
  start_outcome o;
  memset(&o, 0, sizeof o); /* the outcome's own padding zeroed; o.cand copies cand's as is */
  o.status = w->status;
  o.ran = w->ran;
  o.evaluations = w->rs.evaluations;
  o.cand = w->cand;
  memcpy(values, &o, sizeof o);
  int status = p->save_start(p->ctx, w->rs.ctx, values + OUTCOME_VALUES);
  free(w);
  return status;
}

/* The starts as the tasks of the problem's map; every process then holds every start's
 * outcome and context, as if it had run them all. A start whose context did not fit its
 * record runs again here; one a stop left out did not run and has an empty context. A context
 * this process cannot make (out of memory) fails here alone: lhd_opt_minimize agrees it. */
static int run_starts_mapped(starts_job *job, int team) {
  const lhd_opt_problem *p = job->p;
  size_t n = job->n_starts, n_values = OUTCOME_VALUES + p->start_values;
  int *task_status = malloc(n * sizeof *task_status);
  double *values = calloc(n * n_values, sizeof *values);
  if (any_failed(p, !task_status || !values)) {
    free(task_status);
    free(values);
    return LHD_ENOMEM;
  }
  for (size_t k = 0; k < n; k++) task_status[k] = START_NOT_RUN;
  int status = p->map(p->map_user, n, n_values, team, start_task, job, task_status, values);
  if (status == LHD_EINTERRUPTED) status = LHD_OK; /* the starts not run are left out */
  for (size_t k = 0; !status && k < n; k++) {
    start_state *st = &job->st[k];
    const double *v = values + k * n_values;
    if (task_status[k] == LHD_OK) {
      start_outcome o;
      memcpy(&o, v, sizeof o);
      st->status = o.status;
      st->ran = o.ran;
      st->rs.evaluations = o.evaluations;
      st->cand = o.cand;
      st->rs.ctx = p->load_start(p->ctx, job->run, v + OUTCOME_VALUES);
    } else if (task_status[k] == START_NOT_RUN || task_status[k] == LHD_ERANGE) {
      st->rs.ctx = p->open_start(p->ctx, job->run, job->start_threads);
      if (st->rs.ctx && task_status[k] == LHD_ERANGE) run_start(st, job->m, job->nn, job->tol);
    } else {
      status = task_status[k];
    }
    if (!status && !st->rs.ctx) status = LHD_ENOMEM;
  }
  free(task_status);
  free(values);
  return status;
}

int lhd_opt_minimize(const lhd_opt_problem *p, const lhd_opt_settings *s, int objective,
                     double eps, size_t run, lhd_opt_point *best) {
  if (!p || !s || !best || p->n == 0 || p->n > LHD_OPT_MAX_VARIABLES ||
      p->n_constraints > LHD_OPT_MAX_CONSTRAINTS || (objective != 0 && objective != 1) ||
      s->starts == 0 || !p->open_start != !p->close_start ||
      (p->map && (!p->open_start || !p->save_start != !p->load_start)))
    return LHD_EINVAL;
  if (p->n_components[0] > LHD_OPT_MAX_COMPONENTS || p->n_components[1] > LHD_OPT_MAX_COMPONENTS)
    return LHD_EINVAL;
  size_t n_starts = s->starts;
  start_state *st = calloc(n_starts, sizeof *st);
  if (any_failed(p, !st)) {
    free(st);
    return LHD_ENOMEM;
  }
  int team = start_team(p, s), status = LHD_OK;
  int gradients = uses_gradients(s);
  /* Only with the problem's own gradients: those are one-sided where two parts of a maximum
   * tie, and a gradient method cannot converge on the kink there; central differences
   * straddle it and average the parts' slopes, which lets it converge, so that mode keeps
   * the plain form (and its results). */
  int split = gradients && analytic_of(p, s) && p->components && n_parts(p) > 0;
  int epigraph = split && p->n_components[objective] > 1;
  int split_eps = split && isfinite(eps) && p->n_components[1 - objective] > 1;
  size_t n = p->n, nn = n + (epigraph ? 1 : 0);
  size_t m = p->n_constraints + (epigraph ? p->n_components[objective] : 0) +
             (isfinite(eps) ? (split_eps ? p->n_components[1 - objective] : 1) : 0);
  /* the start points in start order, so that they do not depend on the thread count */
  uint64_t rng = (uint64_t)s->seed * 0x2545F4914F6CDD1Dull + run;
  nlopt_srand(s->seed + run);
  for (size_t k = 0; k < n_starts; k++) {
    run_state *rs = &st[k].rs;
    rs->p = p;
    rs->s = s;
    rs->objective = objective;
    rs->eps = eps;
    rs->run = run;
    rs->gradients = gradients;
    rs->split = split;
    rs->epigraph = epigraph;
    rs->split_eps = split_eps;
    for (size_t i = 0; i < n; i++)
      st[k].u[i] = k == 0 ? fmin(fmax(p->start[i], p->lower[i]), p->upper[i])
                          : p->lower[i] + uniform01(&rng) * (p->upper[i] - p->lower[i]);
  }
  double tol[LHD_OPT_MAX_CONSTRAINTS + 2 * LHD_OPT_MAX_COMPONENTS + 1];
  for (size_t j = 0; j < m; j++) tol[j] = 1e-9;
  starts_job job = {.p = p, .st = st, .n_starts = n_starts, .m = m, .nn = nn,
                    .run = run, .tol = tol, .start_threads = team > 1 ? 1 : s->threads};
  /* NLopt's random numbers (ISRES) run on from one start to the next: those stay here */
  status = p->map && p->save_start && s->algorithm != LHD_OPT_ISRES
               ? run_starts_mapped(&job, team)
               : run_starts_here(&job, team);
  /* the best result; starts in start order, so that ties go to the earlier start as when they
   * run one after another */
  lhd_opt_point incumbent;
  memset(&incumbent, 0, sizeof incumbent);
  int have_incumbent = 0;
  size_t evaluations = 0;
  for (size_t k = 0; !status && k < n_starts; k++) {
    status = st[k].status;
    evaluations += st[k].rs.evaluations;
    if (!status && st[k].ran && (!have_incumbent || better(&st[k].cand, &incumbent, objective))) {
      incumbent = st[k].cand;
      have_incumbent = 1;
    }
  }
  if (!status && !have_incumbent) {
    /* stopped before the first start: report the start point itself */
    memcpy(incumbent.u, p->start, n * sizeof *p->start);
    incumbent.status = evaluate_raw(&st[0].rs, incumbent.u, incumbent.f, incumbent.g, NULL);
    evaluations++;
    incumbent.feasible = 0;
    incumbent.nlopt_code = NLOPT_FORCED_STOP;
    incumbent.interrupted = 1;
  }
  status = agreed_status(p, status);
  /* a context not opened (out of memory) is NULL */
  for (size_t k = 0; p->close_start && k < n_starts; k++)
    if (st[k].rs.ctx) p->close_start(p->ctx, st[k].rs.ctx);
  if (!status) {
    incumbent.evaluations = evaluations;
    *best = incumbent;
  }
  free(st);
  return status;
}

int lhd_opt_gradient(const lhd_opt_problem *p, const lhd_opt_settings *s, const double *u,
                     double *df, double *dg) {
  if (!p || !s || !u || !df || p->n == 0 || p->n > LHD_OPT_MAX_VARIABLES ||
      p->n_constraints > LHD_OPT_MAX_CONSTRAINTS)
    return LHD_EINVAL;
  run_state *rs = calloc(1, sizeof *rs);
  if (!rs) return LHD_ENOMEM;
  rs->p = p;
  rs->s = s;
  rs->ctx = p->open_start ? p->open_start(p->ctx, 0, s->threads) : p->ctx;
  if (!rs->ctx) {
    free(rs);
    return LHD_ENOMEM;
  }
  ensure_point(rs, u);
  ensure_gradient(rs);
  if (p->close_start) p->close_start(p->ctx, rs->ctx);
  size_t n = p->n;
  for (int k = 0; k < 2; k++) memcpy(df + (size_t)k * n, rs->df[k], n * sizeof *df);
  if (dg)
    for (size_t j = 0; j < p->n_constraints; j++) memcpy(dg + j * n, rs->dg[j], n * sizeof *dg);
  int status = rs->status;
  free(rs);
  return status;
}

static int by_f1(const void *a, const void *b) {
  const lhd_opt_point *x = a, *y = b;
  if (x->f[1] != y->f[1]) return x->f[1] < y->f[1] ? -1 : 1;
  return (x->f[0] > y->f[0]) - (x->f[0] < y->f[0]);
}

size_t lhd_opt_nondominated(lhd_opt_point *pts, size_t n) {
  qsort(pts, n, sizeof *pts, by_f1);
  /* sorted by f1 (then f0): a point is non-dominated iff its f0 is below every earlier f0 */
  size_t kept = 0;
  double best_f0 = INFINITY;
  for (size_t i = 0; i < n; i++) {
    if (pts[i].f[0] < best_f0) {
      best_f0 = pts[i].f[0];
      pts[kept++] = pts[i];
    }
  }
  return kept;
}

int lhd_opt_pareto(const lhd_opt_problem *p, const lhd_opt_settings *s, size_t n_points,
                   lhd_opt_point **points, size_t *count) {
  if (!p || !s || !points || !count || n_points < 2) return LHD_EINVAL;
  lhd_opt_point *pts = calloc(n_points + 1, sizeof *pts); /* + the polished optimum */
  if (any_failed(p, !pts)) {
    free(pts);
    return LHD_ENOMEM;
  }
  size_t np = 0, run = 0;
  lhd_opt_point a, b;
  /* end points: min f0; min f1, then min f0 at that f1 (a lexicographic optimum, so it is
   * not dominated by another point with the same f1) */
  int status = lhd_opt_minimize(p, s, 0, NAN, run++, &a);
  if (!status) status = lhd_opt_minimize(p, s, 1, NAN, run++, &b);
  if (!status && b.feasible) {
    lhd_opt_point lex;
    status = lhd_opt_minimize(p, s, 0, b.f[1] * (1.0 + 1e-9) + 1e-300, run++, &lex);
    if (!status && lex.feasible && lex.f[0] <= b.f[0]) {
      lex.evaluations += b.evaluations;
      b = lex;
    }
  }
  if (!status) {
    if (a.feasible) pts[np++] = a;
    if (b.feasible) pts[np++] = b;
  }
  /* the sweep, from the f0 optimum towards the f1 optimum; each problem starts from its
   * predecessor's solution, so the problem's start point is moved along */
  lhd_opt_problem q = *p;
  lhd_opt_settings warm = *s;
  warm.starts = 1; /* each sweep point starts from its neighbour's solution */
  if (!status && a.feasible && b.feasible && b.f[1] < a.f[1]) {
    memcpy(q.start, a.u, p->n * sizeof *q.start);
    for (size_t k = 1; k + 1 < n_points && !status; k++) {
      if (s->stop && *s->stop) break;
      double t = (double)k / (double)(n_points - 1);
      double eps = a.f[1] + t * (b.f[1] - a.f[1]);
      lhd_opt_point r;
      status = lhd_opt_minimize(&q, &warm, 0, eps, run++, &r);
      if (!status && r.feasible) {
        pts[np++] = r;
        memcpy(q.start, r.u, p->n * sizeof *q.start);
      }
    }
  }
  /* The sweep may have reached a better basin than the first minimization of f0 (the
   * problems are often multimodal): polish the best f0 found there without the f1 bound. */
  size_t best = np;
  for (size_t i = 0; !status && i < np; i++)
    if (best == np || pts[i].f[0] < pts[best].f[0]) best = i;
  if (!status && best < np && (!a.feasible || pts[best].f[0] < a.f[0]) &&
      !(s->stop && *s->stop)) {
    lhd_opt_point r;
    memcpy(q.start, pts[best].u, p->n * sizeof *q.start);
    status = lhd_opt_minimize(&q, &warm, 0, NAN, run++, &r);
    if (!status && r.feasible && np < n_points + 1) pts[np++] = r;
  }
  if (status) {
    free(pts);
    return status;
  }
  *count = lhd_opt_nondominated(pts, np);
  *points = pts;
  return LHD_OK;
}
