/* lhd_optimize_run.h - the optimize runner: the NLopt search of a study's design problem for
 * the primary objective and the Pareto front against the second (docs/optimization.md).
 *
 * The run evaluates the baseline (the machine as built) and scales both objectives by their
 * baseline values, so the optimizer sees f / f_baseline and g / g_scale; it runs the Pareto
 * sweep (lhd_opt_pareto), recording every evaluation in physical units; it evaluates the
 * front's designs once more for their exact values, takes the front point with the lowest
 * primary objective as the best design, and evaluates the baseline and the best scenario by
 * scenario for the per-scenario comparison (best.csv). It prints nothing and writes no files.
 *
 * With a `time_domain` section (lhd_shock_eval.h) it then simulates the baseline and the
 * front's designs (all, the best or none, as `verify` says), and when `polish` has a budget it
 * polishes the best design in the time domain: a compass search on the scaled variables from
 * the best feasible front design, each poll simulating the 2n neighbours at +- step x the
 * variable's range (clamped to the bounds) with the same seeds, moving to the best neighbour
 * that is better - smaller time-domain primary objective among designs feasible in the time
 * domain (end_stop_impacts and vdv8 simulated) and in the frequency domain (the others), or a
 * smaller violation while none is feasible - and halving the step when none is, until the step
 * falls below min_step or the budget of simulated designs is spent. Deterministic: the
 * neighbours are polled in a fixed order and the first of equal ones wins.
 */
#ifndef LHD_OPTIMIZE_RUN_H
#define LHD_OPTIMIZE_RUN_H

#include <stddef.h>

#include "lhd_design_problem.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_optimizer.h"
#include "lhd_run.h"
#include "lhd_shock_eval.h"
#include "lhd_study_file.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  lhd_run_control control; /* threads across the starts of a minimization with several, else
                              across scenarios; progress ("run 2 of 7, 480
                              evaluations, 3.1 s, best feasible a8_m_per_s2 0.512"), stop flag:
                              a stopped run returns what it has found, with interrupted set */
  int override_seed;       /* non-zero: use seed instead of the study's optimizer.seed */
  unsigned long seed;
} lhd_optimize_run_options;

/* One design with its evaluation. */
typedef struct {
  double x[LHD_OPT_MAX_VARIABLES]; /* the variables' physical values, in their units */
  lhd_design_eval eval;            /* objectives and constraints in their units; eval.status 0
                                      or why the design could not be evaluated */
  int feasible;                    /* evaluated, and every constraint g <= feasibility_tol x its
                                      g_scale */
} lhd_optimize_design;

/* One evaluation of the search, in the order the optimizer asked for them when its starts run
 * one after another (concurrent starts' evaluations are put in that order). */
typedef struct {
  size_t run;            /* index of the sub-optimization of lhd_opt_pareto: 0 min f1, 1 min
                            f2, then the lexicographic end point, the sweep, the polishing */
  double x[LHD_OPT_MAX_VARIABLES]; /* physical values, in their units */
  lhd_design_eval eval;  /* eval.status 0, or why the design could not be evaluated */
  char *reason;          /* when eval.status is not 0: which scenario, objective or constraint
                            failed and why (owned); NULL otherwise */
} lhd_optimize_history_row;

/* One point of the Pareto front. */
typedef struct {
  lhd_opt_point point;        /* the optimizer's point: scaled design, scaled objectives and
                                 constraints, NLopt code, evaluations spent on it */
  lhd_optimize_design design; /* the same design in physical units, evaluated again */
} lhd_optimize_front_point;

/* The time-domain part of a run (only with a time_domain section). */
typedef struct {
  int present;                          /* the study has a time_domain section */
  lhd_shock_metrics baseline;           /* the machine as built */
  lhd_shock_metrics *front;             /* [n_front] the front's designs, where verified */
  unsigned char *verified;              /* [n_front] 1: front[i] was simulated */
  int polished;                         /* a polish ran (start and result below) */
  lhd_optimize_design polish_start;     /* the best feasible front design, frequency domain */
  lhd_optimize_design polish_result;    /* the polished design (= the start when no neighbour
                                           was better; feasible as the search judges it,
                                           lhd_optimize_feasible) */
  lhd_shock_metrics polish_start_td, polish_result_td;
  int polish_feasible;                  /* the polished design holds every constraint, those
                                           the time domain judges simulated (td_feasible) */
  size_t polish_evaluations;            /* designs the polish simulated */
  size_t polish_moves;                  /* accepted moves */
  double polish_final_step;             /* the step when it stopped, fraction of the range */
  size_t designs;                       /* designs simulated in all */
  size_t runs;                          /* runs (design x operator x scenario x seed) */
  double elapsed_s;                     /* wall-clock time of the time-domain work, s */
} lhd_optimize_time_domain;

typedef struct {
  unsigned long seed;                   /* the seed the run used */
  lhd_optimize_design baseline;         /* the machine as built */
  lhd_ensemble_result baseline_scenarios; /* its per-scenario results (weighted r.m.s. m/s^2,
                                             output r.m.s. m or N) */
  lhd_optimize_history_row *history;    /* [n_history] every evaluation of the search */
  size_t n_history;                     /* = the evaluation count */
  lhd_optimize_front_point *front;      /* [n_front] non-dominated feasible designs, by
                                           increasing secondary objective */
  size_t n_front;
  size_t best;                          /* index into front of the lowest primary objective, or
                                           n_front when the front is empty */
  lhd_ensemble_result best_scenarios;   /* the best design's per-scenario results; zeroed
                                           (n_scenarios 0) when there is no best design */
  double elapsed_s;                     /* wall-clock time of the baseline evaluation and the
                                           search, s */
  int interrupted;                      /* the stop flag cut the search short */
  lhd_optimize_time_domain td;          /* verification and polish (td.present 0 without a
                                           time_domain section) */
} lhd_optimize_run_result;

/* The feasibility the search judges (the `feasible` columns): every constraint with a
 * frequency-domain estimate (lhd_constraint_estimated; the Rice and Gaussian-VDV estimates
 * included) within tol of its scale; 0 for a failed evaluation. */
int lhd_optimize_feasible(const lhd_design_problem *p, const lhd_design_eval *e, double tol);

/* The frequency-domain part of td_feasible: the same without the estimates of the constraints
 * the time domain judges (lhd_shock_judges), which the simulation decides instead. */
int lhd_optimize_fd_feasible(const lhd_design_problem *p, const lhd_design_eval *e, double tol);

/* Run the optimization `opt` of `study` (opt loaded for this study: its problem refers to the
 * study's vehicle and ensemble). options may be NULL (default threads, no progress, no stop,
 * the study's seed). The result does not depend on the thread count. An interrupted run is a
 * success with out->interrupted set. In an MPI job of several ranks (lhd_parallel.h) it is
 * collective: every rank calls it with the same arguments and gets the same result, the
 * multi-starts and the time-domain runs shared among the ranks, the stop flag rank 0's
 * (docs/mpi.md).
 * Errors: LHD_EINVAL (NULL arguments, opt not of this study), LHD_ENOMEM, the baseline's
 * evaluation status (diag: "the baseline design cannot be evaluated: scenario S: ..."),
 * LHD_ERANGE (an objective is not positive at the baseline, so it cannot be scaled),
 * lhd_opt_pareto's errors, and the status of the best design's evaluation with its scenarios.
 * On failure *out holds nothing and diag says what failed. */
int lhd_optimize_run(const lhd_study *study, const lhd_optimization *opt,
                     const lhd_optimize_run_options *options, lhd_optimize_run_result *out,
                     lhd_diag *diag);

/* Free a result and zero it; NULL is a no-op. */
void lhd_optimize_run_result_free(lhd_optimize_run_result *result);

#ifdef __cplusplus
}
#endif

#endif
