/* The optimize runner (lhd_optimize_run.h). */
#define _POSIX_C_SOURCE 200809L
#include "lhd_optimize_run.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lhd_parallel.h"

typedef struct {
  const lhd_design_problem *problem; /* the study's problem with the run's thread count */
  const lhd_opt_settings *settings;
  size_t runs;                       /* sub-optimizations lhd_opt_pareto runs at most */
  double f_base[2];                  /* objective values at the baseline, their units */
  lhd_optimize_history_row *rows;    /* the history: the starts' parts appended in order */
  size_t n_rows, cap;
  int out_of_memory;
  const lhd_run_control *control;
  double started_s;
  size_t recorded;                   /* evaluations so far, for the progress */
  double best_feasible;              /* lowest primary objective of a feasible evaluation */
  size_t searched[LHD_OPT_MAX_CONSTRAINTS]; /* the problem's constraints the search sees (those
                                        with a frequency-domain estimate), in order */
  size_t n_searched;
  size_t rows_max;                   /* history rows one start's record holds */
  volatile sig_atomic_t agreed_stop; /* under MPI, the optimizer's stop flag: rank 0's, agreed
                                        after every map so that every rank takes one path */
} run_context;

/* The evaluations of one start (lhd_opt_problem.open_start): only this start's thread touches
 * it, so that starts can run concurrently; its rows join the history when the start's
 * sub-optimization has finished (close_start). */
typedef struct {
  run_context *rc;
  lhd_design_problem problem; /* the run's problem with the start's thread count */
  size_t run;                 /* the sub-optimization, the rows' run */
  lhd_optimize_history_row *rows;
  size_t n_rows, cap;
  int out_of_memory;
} start_part;

static void *open_start(void *ctx, size_t run, int threads) {
  run_context *rc = ctx;
  start_part *part = calloc(1, sizeof *part);
  if (!part) return NULL;
  part->rc = rc;
  part->problem = *rc->problem;
  part->problem.threads = threads;
  part->run = run;
  return part;
}

static void close_start(void *ctx, void *start_ctx) {
  run_context *rc = ctx;
  start_part *part = start_ctx;
  size_t need = rc->n_rows + part->n_rows;
  if (need > rc->cap) {
    size_t cap = rc->cap ? rc->cap : 256;
    while (cap < need) cap *= 2;
    lhd_optimize_history_row *grown = realloc(rc->rows, cap * sizeof *grown);
    if (grown) {
      rc->rows = grown;
      rc->cap = cap;
    }
  }
  if (need <= rc->cap) {
    if (part->n_rows) /* a start stopped before its first evaluation has no rows (NULL) */
      memcpy(rc->rows + rc->n_rows, part->rows, part->n_rows * sizeof *part->rows);
    rc->n_rows = need;
  } else {
    for (size_t i = 0; i < part->n_rows; i++) free(part->rows[i].reason);
    rc->out_of_memory = 1;
  }
  if (part->out_of_memory) rc->out_of_memory = 1;
  free(part->rows);
  free(part);
}

/* ---- the starts shared between the ranks of an MPI job (docs/mpi.md) */

/* A start's record: its row count and out-of-memory flag, then rc->rows_max rows of the
 * variables, the evaluation's bytes and the reason text (the same binary reads them). */
#define VALUES_OF(bytes) (((bytes) + sizeof(double) - 1) / sizeof(double)) /* rounded up */
#define EVAL_VALUES VALUES_OF(sizeof(lhd_design_eval))
#define REASON_VALUES VALUES_OF(LHD_DIAG_TEXT_MAX)

static size_t row_values(const run_context *rc) {
  return rc->problem->n_vars + EVAL_VALUES + REASON_VALUES;
}

/* The largest start record the ranks exchange: each rank holds every start's record and a
 * batch's copies, so larger ones (finite differences with a large max_evaluations: a row is
 * about 2 kB) run every start on every rank instead, with the same results. */
#define START_RECORD_MAX_BYTES ((size_t)64 << 20)

static int save_start(void *ctx, void *start_ctx, double *values) {
  const run_context *rc = ctx;
  start_part *part = start_ctx;
  size_t n = rc->problem->n_vars, stride = row_values(rc);
  int status = part->n_rows <= rc->rows_max ? LHD_OK : LHD_ERANGE;
  values[0] = (double)part->n_rows;
  values[1] = part->out_of_memory;
  for (size_t i = 0; i < part->n_rows; i++) {
    const lhd_optimize_history_row *row = &part->rows[i];
    double *v = values + 2 + i * stride;
    if (!status) {
      memcpy(v, row->x, n * sizeof *v);
      memcpy(v + n, &row->eval, sizeof row->eval);
      if (row->reason) snprintf((char *)(v + n + EVAL_VALUES), LHD_DIAG_TEXT_MAX, "%s",
                                row->reason);
    }
    free(row->reason);
  }
  free(part->rows);
  free(part);
  return status;
}

static void *load_start(void *ctx, size_t run, const double *values) {
  run_context *rc = ctx;
  start_part *part = open_start(ctx, run, 0);
  size_t n = rc->problem->n_vars, stride = row_values(rc), n_rows = (size_t)values[0];
  if (!part || !(part->rows = calloc(n_rows ? n_rows : 1, sizeof *part->rows))) {
    free(part);
    return NULL;
  }
  part->n_rows = part->cap = n_rows;
  part->out_of_memory = values[1] != 0;
  for (size_t i = 0; i < n_rows; i++) {
    lhd_optimize_history_row *row = &part->rows[i];
    const double *v = values + 2 + i * stride;
    row->run = run;
    memcpy(row->x, v, n * sizeof *v);
    memcpy(&row->eval, v + n, sizeof row->eval);
    const char *text = (const char *)(v + n + EVAL_VALUES);
    if (!text[0]) continue; /* save_start wrote none: the row had no reason */
    if ((row->reason = malloc(strlen(text) + 1))) strcpy(row->reason, text);
    else part->out_of_memory = 1;
  }
  return part;
}

/* Rank 0's stop flag on every rank (collective under MPI; the flag itself without). */
static int stop_requested(const lhd_run_control *control) {
  int stop = control->stop && *control->stop;
  return lhd_parallel_size() > 1 ? lhd_parallel_agree(stop) : stop;
}

/* A map of the optimizer's tasks (lhd_opt_map_fn) through lhd_parallel_map. */
typedef struct {
  lhd_opt_task_fn task;
  void *job;
} opt_tasks;

static int run_opt_task(void *user, size_t k, double *values, lhd_diag *why) {
  (void)why;
  const opt_tasks *t = user;
  return t->task(t->job, k, values);
}

static int parallel_map(void *user, size_t n, size_t n_values, int threads, lhd_opt_task_fn task,
                        void *job, int *status, double *values) {
  run_context *rc = user;
  opt_tasks t = {task, job};
  lhd_parallel_map_spec spec = {.n = n, .n_values = n_values, .threads = threads,
                                .task = run_opt_task, .user = &t, .stop = rc->control->stop};
  int result = lhd_parallel_map(&spec, status, values, NULL);
  rc->agreed_stop = stop_requested(rc->control);
  return result;
}

/* lhd_opt_problem.agree: a failure one rank meets alone (out of memory) agreed by all. */
static int any_rank_failed(void *user, int failed) {
  (void)user;
  return lhd_parallel_any(failed);
}

/* `status`, or LHD_ENOMEM where it is 0 and another rank failed (out of memory: a failure one
 * rank may meet alone), so that every rank takes the same path past the next collective. */
static int agreed_status(int status) {
  return lhd_parallel_any(status != 0) && !status ? LHD_ENOMEM : status;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int lhd_optimize_feasible(const lhd_design_problem *p, const lhd_design_eval *e, double tol) {
  if (e->status) return 0;
  for (size_t j = 0; j < p->n_constraints; j++)
    if (lhd_constraint_estimated(&p->constraints[j]) && e->g[j] > tol * e->g_scale[j]) return 0;
  return 1;
}

/* The optimizer's view: objectives relative to the baseline, the constraints with an estimate
 * (rc->searched) normalized by their scale; every evaluation goes to the history in physical
 * units. With df (and dg), also the gradients with respect to u (lhd_design_gradient),
 * normalized the same way (g_scale taken as constant: it is, but for a tyre constraint's
 * static load under a mass variable). With c, also the objectives' parts
 * (lhd_design_components), relative to the baseline like their objective, and with dc their
 * gradients. */
static int evaluate_with(start_part *part, const double *u, double f[2], double *g,
                         double *df, double *dg, double *c, double *dc) {
  const run_context *rc = part->rc;
  const lhd_design_problem *p = &part->problem;
  if (part->n_rows == part->cap) {
    size_t cap = part->cap ? 2 * part->cap : 64;
    lhd_optimize_history_row *grown = realloc(part->rows, cap * sizeof *grown);
    if (!grown) {
      part->out_of_memory = 1;
      return LHD_ENOMEM;
    }
    part->rows = grown;
    part->cap = cap;
  }
  lhd_optimize_history_row *row = &part->rows[part->n_rows++];
  memset(row, 0, sizeof *row);
  row->run = part->run;
  lhd_design_from_scaled(p, u, row->x);
  lhd_diag why;
  double dg_all[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES]; /* every constraint's */
  int status = df ? lhd_design_gradient_components(p, row->x, rc->settings->fd_step,
                                                   &row->eval, df, dg_all, dc, &why)
                  : lhd_design_evaluate(p, row->x, &row->eval, NULL, &why);
  if (status) {
    const char *text = lhd_diag_text(&why, status);
    row->reason = malloc(strlen(text) + 1);
    if (row->reason) strcpy(row->reason, text);
    else part->out_of_memory = 1;
    return status;
  }
  for (int k = 0; k < 2; k++) f[k] = row->eval.f[k] / rc->f_base[k];
  size_t n = p->n_vars;
  for (size_t s = 0; s < rc->n_searched; s++) {
    size_t j = rc->searched[s];
    g[s] = row->eval.g[j] / row->eval.g_scale[j];
    for (size_t i = 0; df && i < n; i++) dg[s * n + i] = dg_all[j * n + i] / row->eval.g_scale[j];
  }
  for (size_t i = 0; df && i < n; i++)
    for (size_t k = 0; k < 2; k++) df[k * n + i] /= rc->f_base[k];
  for (size_t k = 0, r = 0; c && k < 2; k++) {
    size_t count = lhd_design_components(p, &row->eval, (int)k, c + r);
    for (size_t end = r + count; r < end; r++) {
      c[r] /= rc->f_base[k];
      for (size_t i = 0; dc && i < n; i++) dc[r * n + i] /= rc->f_base[k];
    }
  }
  return LHD_OK;
}

static int evaluate(void *ctx, const double *u, double f[2], double *g) {
  return evaluate_with(ctx, u, f, g, NULL, NULL, NULL, NULL);
}

static int evaluate_gradient(void *ctx, const double *u, double f[2], double *g, double *df,
                             double *dg) {
  return evaluate_with(ctx, u, f, g, df, dg, NULL, NULL);
}

static int evaluate_components(void *ctx, const double *u, double f[2], double *g, double *c,
                               double *df, double *dg, double *dc) {
  return evaluate_with(ctx, u, f, g, df, dg, c, dc);
}

/* Called under the optimizer's lock (lhd_opt_record_fn); the progress goes out from the
 * runner's own thread only, the master of concurrent starts. */
static void record(void *user, size_t run, const double *u, const double f[2], const double *g,
                   int status) {
  (void)u;
  run_context *rc = user;
  const lhd_design_problem *p = rc->problem;
  rc->recorded++;
  int feasible = !status;
  for (size_t s = 0; feasible && s < rc->n_searched; s++)
    feasible = g[s] <= rc->settings->feasibility_tol;
  /* any feasible point seen so far (a sweep point's f1 bound is not checked here) */
  if (feasible) rc->best_feasible = fmin(rc->best_feasible, f[0] * rc->f_base[0]);
  if (!rc->control->progress || omp_get_thread_num() != 0) return;
  char message[256];
  snprintf(message, sizeof message,
           "run %zu of %zu, %zu evaluations, %.1f s, best feasible %s %.5g", run + 1, rc->runs,
           rc->recorded, now_s() - rc->started_s, p->objectives[0].column, rc->best_feasible);
  rc->control->progress(rc->control->progress_user, message);
}

static void free_history(lhd_optimize_history_row *rows, size_t n) {
  for (size_t i = 0; i < n; i++) free(rows[i].reason);
  free(rows);
}

/* The front's designs in physical units, evaluated once more for their exact values; the best
 * one (lowest primary objective as the optimizer saw it) with its scenarios. */
static int evaluate_front(const lhd_design_problem *p, double tol, const lhd_opt_point *pts,
                          size_t n, lhd_optimize_run_result *out, lhd_diag *diag) {
  out->front = calloc(n + 1, sizeof *out->front);
  if (!out->front) return LHD_ENOMEM;
  out->n_front = n;
  out->best = n;
  for (size_t i = 0; i < n; i++)
    if (out->best == n || pts[i].f[0] < pts[out->best].f[0]) out->best = i;
  for (size_t i = 0; i < n; i++) {
    lhd_optimize_front_point *fp = &out->front[i];
    fp->point = pts[i];
    lhd_design_from_scaled(p, pts[i].u, fp->design.x);
    lhd_diag why;
    int status = lhd_design_evaluate(p, fp->design.x, &fp->design.eval,
                                     i == out->best ? &out->best_scenarios : NULL, &why);
    /* a front point that fails now is written as not evaluated; the best one must not */
    if (status && i == out->best) {
      lhd_diag_set(diag, "the best design cannot be evaluated again: %s",
                   lhd_diag_text(&why, status));
      return status;
    }
    fp->design.feasible = lhd_optimize_feasible(p, &fp->design.eval, tol);
  }
  return LHD_OK;
}

/* ---- the time domain: verification of the front and the polish */

/* The largest normalized violation of a frequency-domain evaluation's constraints, the
 * estimates of those the time domain judges left out (lhd_shock_judges); -inf without any. */
static double fd_violation(const lhd_design_problem *p, const lhd_design_eval *e) {
  double worst = -INFINITY;
  for (size_t j = 0; j < p->n_constraints; j++)
    if (!lhd_shock_judges(&p->constraints[j]))
      worst = fmax(worst, e->g[j] / e->g_scale[j]);
  return worst;
}

/* A polish candidate: its frequency- and time-domain evaluations and how it ranks. */
typedef struct {
  double u[LHD_OPT_MAX_VARIABLES];
  lhd_optimize_design design;
  lhd_shock_metrics td;
  double f;                      /* time-domain primary objective (inf when not evaluated) */
  double violation;              /* largest normalized violation, both domains */
} candidate;

int lhd_optimize_fd_feasible(const lhd_design_problem *p, const lhd_design_eval *e, double tol) {
  return !e->status && fd_violation(p, e) <= tol;
}

static void rank(const lhd_design_problem *p, candidate *c) {
  c->f = INFINITY;
  c->violation = INFINITY;
  if (c->design.eval.status || c->td.status) return;
  if (lhd_shock_objective(&p->objectives[0], &c->td, &c->f)) c->f = INFINITY;
  c->violation = fmax(fd_violation(p, &c->design.eval), lhd_shock_violation(p, &c->td));
}

/* a better than b: among feasible designs the lower objective, else the smaller violation. */
static int better(const candidate *a, const candidate *b, double tol) {
  int fa = a->violation <= tol, fb = b->violation <= tol;
  if (fa && fb) return a->f < b->f;
  if (fa != fb) return fa;
  return a->violation < b->violation;
}

/* Rank 0's trial designs on every rank (no-op on one): each rank filters the neighbours by its
 * own frequency-domain results, and on another kind of processor a last-bit difference could
 * change how many designs it simulates, and the ranks would part in lhd_shock_evaluate. */
static int share_trials(candidate *trial, size_t *m, const double **xs) {
  int status = lhd_parallel_broadcast(m, sizeof *m);
  if (!status) status = lhd_parallel_broadcast(trial, *m * sizeof *trial);
  for (size_t k = 0; k < *m; k++) xs[k] = trial[k].design.x;
  return status;
}

/* The compass search of lhd_optimize_run.h from the front's best design. */
static int polish(const lhd_study *study, const lhd_optimization *opt,
                  const lhd_design_problem *p, const lhd_opt_settings *settings,
                  const lhd_run_control *control, lhd_optimize_run_result *out) {
  const lhd_time_domain *td = &opt->time_domain;
  lhd_optimize_time_domain *r = &out->td;
  size_t n = p->n_vars;
  double lo_x[LHD_OPT_MAX_VARIABLES], hi_x[LHD_OPT_MAX_VARIABLES];
  double lo[LHD_OPT_MAX_VARIABLES], hi[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < n; i++) {
    lo_x[i] = p->vars[i].lower;
    hi_x[i] = p->vars[i].upper;
  }
  lhd_design_to_scaled(p, lo_x, lo);
  lhd_design_to_scaled(p, hi_x, hi);
  candidate *trial = calloc(2 * n + 1, sizeof *trial);
  const double **xs = calloc(2 * n, sizeof *xs);
  lhd_shock_metrics *tds = calloc(2 * n, sizeof *tds);
  if (lhd_parallel_any(!trial || !xs || !tds)) {
    free(trial);
    free(xs);
    free(tds);
    return LHD_ENOMEM;
  }
  candidate *cur = &trial[2 * n];
  const lhd_optimize_front_point *start = &out->front[out->best];
  memcpy(cur->u, start->point.u, sizeof cur->u);
  cur->design = start->design;
  int status = LHD_OK;
  if (out->td.verified[out->best]) {
    cur->td = out->td.front[out->best];
  } else {
    const double *x0 = cur->design.x;
    status = lhd_shock_evaluate(study, td, p, &x0, 1, control, &cur->td);
    r->designs++;
    r->runs += cur->td.runs;
  }
  rank(p, cur);
  /* and rank 0's start, whose ranking the search's every step compares against */
  if (!status) status = lhd_parallel_broadcast(cur, sizeof *cur);
  r->polished = 1;
  r->polish_start = cur->design;
  r->polish_start_td = cur->td;
  double step = td->polish_step, tol = settings->feasibility_tol;
  while (!status && step >= td->polish_min_step &&
         r->polish_evaluations < td->polish_max_evaluations && !stop_requested(control)) {
    size_t m = 0; /* the neighbours to simulate, in poll order */
    for (size_t k = 0; k < 2 * n; k++) {
      candidate *c = &trial[m];
      size_t i = k / 2;
      memcpy(c->u, cur->u, sizeof c->u);
      c->u[i] = fmin(hi[i], fmax(lo[i], cur->u[i] + (k % 2 ? -step : step) * (hi[i] - lo[i])));
      if (c->u[i] == cur->u[i]) continue; /* on the bound already */
      lhd_design_from_scaled(p, c->u, c->design.x);
      lhd_design_evaluate(p, c->design.x, &c->design.eval, NULL, NULL);
      c->design.feasible = lhd_optimize_feasible(p, &c->design.eval, tol);
      /* a neighbour the frequency domain already rules out cannot beat a feasible design */
      if (c->design.eval.status ||
          (cur->violation <= tol && !lhd_optimize_fd_feasible(p, &c->design.eval, tol)))
        continue;
      if (r->polish_evaluations + m >= td->polish_max_evaluations) break;
      xs[m++] = c->design.x;
    }
    if ((status = share_trials(trial, &m, xs))) break;
    if (m) status = lhd_shock_evaluate(study, td, p, xs, m, control, tds);
    size_t best = m;
    for (size_t k = 0; k < m && !status; k++) {
      trial[k].td = tds[k];
      rank(p, &trial[k]);
      r->runs += tds[k].runs;
      if (better(&trial[k], best < m ? &trial[best] : cur, tol)) best = k;
    }
    r->polish_evaluations += m;
    r->designs += m;
    if (best < m) {
      *cur = trial[best];
      r->polish_moves++;
    } else {
      step *= 0.5;
    }
  }
  r->polish_final_step = step;
  r->polish_result = cur->design;
  r->polish_result_td = cur->td;
  r->polish_feasible = cur->violation <= tol;
  free(trial);
  free(xs);
  free(tds);
  return status;
}

/* Simulate the baseline and the front's designs as `verify` says, then polish. */
static int time_domain(const lhd_study *study, const lhd_optimization *opt,
                       const lhd_design_problem *p, const lhd_opt_settings *settings,
                       const lhd_run_control *control, lhd_optimize_run_result *out) {
  const lhd_time_domain *td = &opt->time_domain;
  lhd_optimize_time_domain *r = &out->td;
  double started = now_s();
  r->present = 1;
  r->front = calloc(out->n_front + 1, sizeof *r->front);
  r->verified = calloc(out->n_front + 1, 1);
  const double **xs = calloc(out->n_front + 1, sizeof *xs);
  lhd_shock_metrics *m = calloc(out->n_front + 1, sizeof *m);
  int status = agreed_status(r->front && r->verified && xs && m ? LHD_OK : LHD_ENOMEM);
  size_t n = 0;
  if (!status) xs[n++] = NULL; /* the baseline */
  for (size_t i = 0; !status && i < out->n_front; i++)
    if (td->verify == LHD_SHOCK_VERIFY_PARETO ||
        (td->verify == LHD_SHOCK_VERIFY_BEST && i == out->best))
      xs[n++] = out->front[i].design.x;
  if (!status) status = lhd_shock_evaluate(study, td, p, xs, n, control, m);
  for (size_t i = 0, k = 1; !status && i < out->n_front; i++)
    if (k < n && xs[k] == out->front[i].design.x) {
      r->front[i] = m[k++];
      r->verified[i] = 1;
    }
  if (!status) {
    r->baseline = m[0];
    r->designs = n;
    for (size_t k = 0; k < n; k++) r->runs += m[k].runs;
  }
  free(xs);
  free(m);
  if (!status && td->polish_max_evaluations > 0 && out->best < out->n_front)
    status = polish(study, opt, p, settings, control, out);
  r->elapsed_s = now_s() - started;
  return status;
}

int lhd_optimize_run(const lhd_study *study, const lhd_optimization *opt,
                     const lhd_optimize_run_options *options, lhd_optimize_run_result *out,
                     lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (out) memset(out, 0, sizeof *out);
  if (!study || !opt || !out) return LHD_EINVAL;
  if (opt->problem.vehicle != &study->vehicle || opt->problem.ensemble != &study->ensemble) {
    lhd_diag_set(diag, "the optimization was not loaded for this study");
    return LHD_EINVAL;
  }
  static const lhd_optimize_run_options defaults = {{0, NULL, NULL, NULL}, 0, 0};
  if (!options) options = &defaults;
  lhd_design_problem problem = opt->problem;
  problem.threads = options->control.threads;
  lhd_opt_settings settings = opt->settings;
  if (options->override_seed) settings.seed = options->seed;
  out->seed = settings.seed;
  const lhd_design_problem *p = &problem;
  double tol = settings.feasibility_tol;

  run_context rc = {.problem = p, .settings = &settings,
                    .runs = p->n_objectives == 1 ? 1 : opt->pareto_points + 2,
                    .control = &options->control, .started_s = now_s(),
                    .best_feasible = INFINITY};
  for (size_t j = 0; j < p->n_constraints; j++)
    if (lhd_constraint_estimated(&p->constraints[j])) rc.searched[rc.n_searched++] = j;
  for (size_t i = 0; i < p->n_vars; i++) lhd_design_baseline(p, i, &out->baseline.x[i]);
  lhd_diag why;
  int status = lhd_design_evaluate(p, NULL, &out->baseline.eval, &out->baseline_scenarios, &why);
  if (status) {
    lhd_diag_set(diag, "the baseline design cannot be evaluated: %s", lhd_diag_text(&why, status));
    goto fail;
  }
  out->baseline.feasible = lhd_optimize_feasible(p, &out->baseline.eval, tol);
  for (int k = 0; k < 2; k++) {
    rc.f_base[k] = out->baseline.eval.f[k];
    if (!(rc.f_base[k] > 0)) {
      lhd_diag_set(diag, "objective %s is %g at the baseline: cannot scale it",
                   p->objectives[k].column, rc.f_base[k]);
      status = LHD_ERANGE;
      goto fail;
    }
  }

  lhd_opt_problem search = {.n = p->n_vars, .n_constraints = rc.n_searched,
                            .eval = evaluate, .gradient = evaluate_gradient,
                            .components = evaluate_components, .ctx = &rc,
                            .open_start = open_start, .close_start = close_start,
                            .agree = any_rank_failed};
  for (int k = 0; k < 2; k++) search.n_components[k] = lhd_design_components(p, NULL, k, NULL);
  double lower[LHD_OPT_MAX_VARIABLES], upper[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < p->n_vars; i++) {
    lower[i] = p->vars[i].lower;
    upper[i] = p->vars[i].upper;
  }
  lhd_design_to_scaled(p, lower, search.lower);
  lhd_design_to_scaled(p, upper, search.upper);
  lhd_design_to_scaled(p, out->baseline.x, search.start);
  settings.stop = options->control.stop;
  if (lhd_parallel_size() > 1) { /* the starts are the ranks' tasks */
    /* a start evaluates one history row per evaluation */
    rc.rows_max = lhd_opt_start_evaluations_max(&search, &settings);
    size_t values = 2 + rc.rows_max * row_values(&rc);
    search.map = parallel_map;
    search.map_user = &rc;
    if (values <= START_RECORD_MAX_BYTES / sizeof(double)) {
      search.start_values = values;
      search.save_start = save_start;
      search.load_start = load_start;
    }
    settings.stop = &rc.agreed_stop;
  }
  settings.record = record;
  settings.record_user = &rc;
  settings.threads = options->control.threads;
  lhd_opt_point *pts = NULL;
  size_t n_pts = 0;
  if (p->n_objectives == 1) { /* the optimum alone, with every start */
    lhd_opt_point best;
    status = lhd_opt_minimize(&search, &settings, 0, INFINITY, 0, &best);
    if (!status && best.feasible) {
      if ((pts = malloc(sizeof *pts))) pts[n_pts++] = best;
      else status = LHD_ENOMEM;
    }
  } else {
    status = lhd_opt_pareto(&search, &settings, opt->pareto_points, &pts, &n_pts);
  }
  out->history = rc.rows; /* the result owns the history from here on */
  out->n_history = rc.n_rows;
  if (!status && rc.out_of_memory) status = LHD_ENOMEM;
  status = agreed_status(status); /* a history or a front this rank alone could not hold */
  if (status) {
    free(pts);
    lhd_diag_set(diag, "%s", lhd_strerror(status));
    goto fail;
  }
  out->elapsed_s = now_s() - rc.started_s;
  out->interrupted = stop_requested(&options->control);
  status = agreed_status(evaluate_front(p, tol, pts, n_pts, out, diag));
  free(pts);
  if (status) goto fail;
  if (opt->time_domain.present && !out->interrupted &&
      (status = time_domain(study, opt, p, &settings, &options->control, out))) {
    lhd_diag_set(diag, "time domain: %s", lhd_strerror(status));
    goto fail;
  }
  /* a stop during the time domain leaves its designs marked LHD_EINTERRUPTED */
  out->interrupted = stop_requested(&options->control);
  return LHD_OK;
fail:
  lhd_optimize_run_result_free(out);
  return status;
}

void lhd_optimize_run_result_free(lhd_optimize_run_result *r) {
  if (!r) return;
  free_history(r->history, r->n_history);
  free(r->front);
  lhd_ensemble_result_free(&r->baseline_scenarios);
  lhd_ensemble_result_free(&r->best_scenarios);
  free(r->td.front);
  free(r->td.verified);
  memset(r, 0, sizeof *r);
}
