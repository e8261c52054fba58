/* lhd_optimizer.h - NLopt driver for design problems with two objectives and inequality
 * constraints g(x) <= 0: single-objective minimization with multi-start, and the Pareto front by
 * an epsilon-constraint sweep with a non-dominated filter (docs/optimization.md).
 *
 * The driver works in the problem's scaled variables u (e.g. log10 of a stiffness) within
 * [lower, upper]. Gradients for the gradient-based algorithms are the problem's own (its
 * gradient function, when it has one and the settings ask for it) or central finite
 * differences of the evaluation. NLopt's success codes are not trusted: every returned point is
 * evaluated again and judged feasible only if all g <= feasibility_tol. COBYLA may step outside
 * the bounds: points are clamped before evaluation.
 */
#ifndef LHD_OPTIMIZER_H
#define LHD_OPTIMIZER_H

#include <signal.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_OPT_MAX_VARIABLES 32
#define LHD_OPT_MAX_CONSTRAINTS 32
#define LHD_OPT_MAX_COMPONENTS 32 /* smooth parts of one objective (lhd_opt_problem) */

/* Evaluate the design u (scaled, [n]): objectives f[2] and constraints g[n_constraints]
 * (normalized: g <= 0 feasible, of order 1 at a violation of the limit). Returns 0 or a
 * negative LHD_E* status for a design that cannot be evaluated (recorded, treated as bad). */
typedef int (*lhd_opt_eval_fn)(void *ctx, const double *u, double f[2], double *g);

/* Evaluate the design u like lhd_opt_eval_fn and the gradients of f and g with respect to u:
 * df[k * n + i] = d f_k / d u_i, dg[j * n + i] = d g_j / d u_i (same normalization as f, g).
 * Returns 0 or a negative LHD_E* status. */
typedef int (*lhd_opt_gradient_fn)(void *ctx, const double *u, double f[2], double *g,
                                   double *df, double *dg);

/* Evaluate the design u like lhd_opt_eval_fn and the smooth parts of each objective whose
 * maximum it is: c[r], the n_components[0] parts of f[0] then the n_components[1] of f[1]
 * (same normalization as f). With df, dg and dc not NULL also the gradients as
 * lhd_opt_gradient_fn gives them and dc[r * n + i] = d c_r / d u_i; all three NULL: values
 * only. Returns 0 or a negative LHD_E* status. */
typedef int (*lhd_opt_components_fn)(void *ctx, const double *u, double f[2], double *g,
                                     double *c, double *df, double *dg, double *dc);

/* Called after every evaluation. run: the sub-optimization's index. In order while the starts
 * run one after another; with concurrent starts (lhd_opt_problem.open_start) one start's
 * evaluations are in order but the starts' interleave, and the calls are serialized under a
 * lock, from the starts' threads. */
typedef void (*lhd_opt_record_fn)(void *user, size_t run, const double *u, const double f[2],
                                  const double *g, int status);

/* Task k of a lhd_opt_map_fn: fill values[n_values]; 0 or a negative LHD_E* status. */
typedef int (*lhd_opt_task_fn)(void *job, size_t k, double *values);

/* Run the n tasks task(job, k, values + k * n_values), k < n, wherever the implementation
 * likes (in other processes of an MPI job), `threads` of them at a time in one process (0 =
 * the OpenMP default), and hand this process every task's status[k] and values, in task
 * order; a task a stop left out keeps the status it had. Every process of the job makes the
 * same calls; returns 0, LHD_EINTERRUPTED (stopped) or another error, the same in every
 * process. */
typedef int (*lhd_opt_map_fn)(void *user, size_t n, size_t n_values, int threads,
                              lhd_opt_task_fn task, void *job, int *status, double *values);

typedef struct {
  size_t n;                                 /* design variables, <= LHD_OPT_MAX_VARIABLES */
  double lower[LHD_OPT_MAX_VARIABLES];      /* scaled bounds */
  double upper[LHD_OPT_MAX_VARIABLES];
  double start[LHD_OPT_MAX_VARIABLES];      /* first start point (the baseline), scaled */
  size_t n_constraints;                     /* <= LHD_OPT_MAX_CONSTRAINTS */
  lhd_opt_eval_fn eval;
  lhd_opt_gradient_fn gradient;             /* may be NULL: finite differences of eval */
  /* May be NULL. With analytic gradients a gradient-based algorithm minimizes an objective
   * with at least two parts in epigraph form: min t over (u, t) s.t. every part <= t (and g
   * <= 0), and bounds the other objective by bounding each of its parts. The same optimum as
   * min max, but smooth where parts tie, which a gradient method needs to converge there. */
  lhd_opt_components_fn components;
  size_t n_components[2];                   /* parts of f[0] and f[1], each
                                               <= LHD_OPT_MAX_COMPONENTS; 0 or 1: not split */
  void *ctx;
  /* Both NULL: every evaluation uses ctx, and the starts of lhd_opt_minimize run one after
   * another. Otherwise every evaluation of one start (and of one lhd_opt_gradient) uses its
   * own context open_start(ctx, run, threads), which eval, gradient and components may use
   * concurrently with other such contexts (no shared mutable state); threads: the OpenMP
   * threads an evaluation with it may use (0 = the default; 1 while starts run concurrently,
   * so that the threads are never oversubscribed). NULL: out of memory. After all starts of
   * the call have finished, close_start(ctx, start_ctx) is called for each opened context in
   * start order, also after a failure: it appends what the start recorded (so the order of
   * the evaluations does not depend on the thread count) and frees it. */
  void *(*open_start)(void *ctx, size_t run, int threads);
  void (*close_start)(void *ctx, void *start_ctx);
  /* May be NULL (it needs open_start). Otherwise the starts of lhd_opt_minimize (all but
   * ISRES's) are the tasks of map(map_user, ...), each start opened where its task runs and
   * its whole result, the context included, carried back in a record: save_start(ctx,
   * start_ctx, values) writes the context into start_values doubles and frees it (0, or
   * LHD_ERANGE when it does not fit: the start then runs again in every process);
   * load_start(ctx, run, values) makes of them a context that close_start takes like
   * open_start's (NULL: out of memory). Both NULL (records too large to carry), and always
   * for ISRES: every process runs every start itself, then calls map with no task. The
   * settings' stop must read the same in every process outside map's tasks (map may refresh
   * it), so that all take the same path. */
  lhd_opt_map_fn map;
  void *map_user;
  size_t start_values;
  int (*save_start)(void *ctx, void *start_ctx, double *values);
  void *(*load_start)(void *ctx, size_t run, const double *values);
  /* May be NULL (this process alone). Otherwise agree(map_user, failed) returns 1 in every
   * process of the map when `failed` in any: a failure one process may meet alone (out of
   * memory) is agreed before each map and after the starts, so that every process returns
   * the same status (LHD_ENOMEM where it did not fail itself) and none is left in a map. */
  int (*agree)(void *user, int failed);
} lhd_opt_problem;

/* Where the gradient-based algorithms' gradients come from: the problem's gradient function
 * (finite differences when it has none), or central finite differences of its evaluation. */
enum lhd_opt_gradient { LHD_OPT_GRADIENT_ANALYTIC, LHD_OPT_GRADIENT_FINITE_DIFFERENCE };

enum lhd_opt_algorithm { LHD_OPT_SLSQP, LHD_OPT_MMA, LHD_OPT_COBYLA, LHD_OPT_ISRES };

typedef struct {
  enum lhd_opt_algorithm algorithm;
  size_t starts;            /* start points: the problem's start, then seeded random points */
  unsigned long seed;       /* start points and NLopt's own RNG (ISRES) */
  size_t max_evaluations;   /* per start (a gradient evaluation counts 2n + 1, the cost of its
                               finite differences, however it is computed: both ways take the
                               same number of NLopt steps) */
  enum lhd_opt_gradient gradient; /* default analytic (see lhd_opt_settings_default) */
  double xtol_rel;          /* NLopt relative x tolerance in scaled variables */
  double ftol_rel;
  double fd_step;           /* central-difference step in scaled variables */
  double feasibility_tol;   /* max normalized g accepted as feasible */
  const volatile sig_atomic_t *stop; /* when set non-zero, stop as soon as possible; may be NULL */
  lhd_opt_record_fn record; /* may be NULL */
  void *record_user;
  int threads;              /* OpenMP threads for concurrent starts, 0 = the OpenMP default;
                               the starts run one after another with 1, without the problem's
                               open_start, and for ISRES (NLopt's random numbers run on across
                               the starts); results do not depend on it */
} lhd_opt_settings;

/* Defaults: SLSQP, 3 starts, seed 1, 300 evaluations, the problem's own (analytic) gradients
 * when it has them (finite differences otherwise), xtol 1e-7, ftol 1e-10, step 1e-5,
 * feasibility 1e-6. With the objectives' parts (lhd_opt_problem.components) the analytic mode
 * converges where the parts of a maximum tie, as on the default study's Pareto front
 * (docs/performance.md). */
void lhd_opt_settings_default(lhd_opt_settings *settings);

typedef struct {
  double u[LHD_OPT_MAX_VARIABLES];          /* scaled design */
  double f[2];                              /* objectives */
  double g[LHD_OPT_MAX_CONSTRAINTS];        /* normalized constraints */
  int status;                               /* evaluation status (0 ok) */
  int feasible;                             /* all g <= feasibility_tol and status ok */
  double violation;                         /* largest normalized violation, including an
                                               epsilon bound on the other objective */
  int nlopt_code;                           /* nlopt_result of the start that produced it */
  size_t evaluations;                       /* evaluations spent on this point (all starts) */
  int interrupted;                          /* the stop flag cut the search short */
} lhd_opt_point;

/* Minimize f[objective] (0 or 1) subject to g <= 0 and, when eps is finite, f[1 - objective]
 * <= eps. Keeps the best feasible point over all starts (or, when none is feasible, the one
 * with the smallest violation). run: index passed to record. Errors: LHD_EINVAL, LHD_ENOMEM,
 * LHD_EOPTIMIZER (NLopt could not be set up). */
int lhd_opt_minimize(const lhd_opt_problem *problem, const lhd_opt_settings *settings,
                     int objective, double eps, size_t run, lhd_opt_point *best);

/* The evaluations (calls of the problem's eval, gradient or components) one start of
 * lhd_opt_minimize makes at most: NLopt's budget (max_evaluations; for SLSQP and MMA
 * max_evaluations / (2n + 1) + 1), each of its evaluations one of the problem's, or 2n + 1 with
 * finite-difference gradients, plus 2 (the epigraph form's first point, the final
 * re-evaluation). About max_evaluations / (2n + 1) with analytic gradients, max_evaluations
 * + 2n + 3 with finite differences, max_evaluations + 2 without gradients. */
size_t lhd_opt_start_evaluations_max(const lhd_opt_problem *problem,
                                     const lhd_opt_settings *settings);

/* Pareto front: minimize f0, minimize f1 (then f0 at that f1), each with all starts, and
 * n_points - 2 epsilon-constraint problems min f0 s.t. f1 <= eps_k between them, each started
 * once from the previous point's solution; and when the sweep found a lower f0 than the first
 * minimization (another basin), that point polished without the bound; returns the non-dominated
 * feasible points sorted by increasing f1 in *points (allocated, free()). Infeasible results
 * are dropped from the front but stay in the history. Errors as lhd_opt_minimize. */
int lhd_opt_pareto(const lhd_opt_problem *problem, const lhd_opt_settings *settings,
                   size_t n_points, lhd_opt_point **points, size_t *count);

/* The gradients the gradient-based algorithms see: the problem's gradient function, or central
 * differences (one-sided at a bound) of f[0], f[1] and g at u with the settings' step.
 * df: [2][n] row-major, dg: [n_constraints][n] row-major (may be NULL). Returns the status of
 * the evaluation at u. */
int lhd_opt_gradient(const lhd_opt_problem *problem, const lhd_opt_settings *settings,
                     const double *u, double *df, double *dg);

/* Keep the non-dominated points of pts[0..n) (minimizing both f), sorted by f[1]; returns the
 * new count. Points with equal objectives are kept once. */
size_t lhd_opt_nondominated(lhd_opt_point *pts, size_t n);

/* "SUCCESS", "XTOL_REACHED", ... for an nlopt_result code. */
const char *lhd_opt_code_name(int nlopt_code);

/* Parse "analytic", "finite_difference". Returns 0, or -1 for an unknown name. */
int lhd_opt_gradient_parse(const char *name, enum lhd_opt_gradient *out);
const char *lhd_opt_gradient_name(enum lhd_opt_gradient gradient);

/* Parse "slsqp", "mma", "cobyla", "isres". Returns 0, or -1 for an unknown name. */
int lhd_opt_algorithm_parse(const char *name, enum lhd_opt_algorithm *out);
const char *lhd_opt_algorithm_name(enum lhd_opt_algorithm algorithm);

#ifdef __cplusplus
}
#endif

#endif
