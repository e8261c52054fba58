/* lhd_shock_eval.h - the time-domain evaluation of designs for `lhdopt optimize`: each design
 * simulated (the simulate runner, lhd_simulate_run.h, with the study's `simulation:` section:
 * end-stops, tyre lift-off, operating forces) in the scenarios and with the seeds of the
 * study's `time_domain:` section, and the runs aggregated into the day's shock metrics
 * (docs/optimization.md#time-domain-verification-and-polish).
 *
 * Common random numbers: every design sees the same roads and operating-force phases (one per
 * seed), so two designs differ by what they do with the same input, not by the luck of the
 * draw; an integer impact count is then a deterministic, piecewise constant function of the
 * design.
 *
 * Each run is one (design, operator, scenario, seed); a design is evaluated on the vehicle with
 * the design applied (lhd_design_apply, the study-level parameters on the scenarios), each
 * operator of the population seated (lhd_operator_fit; the vehicle as written without one),
 * the scenario's overrides applied. The day of one operator takes every scenario run with its
 * hours, each seed an equal share of them:
 *  - A(8) and VDV(8): lhd_wbv_exposure_compute over the runs as phases (energy and fourth
 *    powers add), the highest axis with the seated-health factors;
 *  - MTVV: the largest running r.m.s. (1 s) of any run and axis, with the same factors;
 *  - Dzd: the ISO 2631-5 daily dose of the runs as tasks (sixth powers add,
 *    lhd_iso2631_5_daily_dose), Sd = m_z Dzd for the default person (lhd_iso2631_5_assess);
 *  - end-stop impacts per day: each run's count over its duration times its share of the
 *    hours, summed; per end-stop and per end_stop_impacts constraint (its connections and axis).
 * Over the operators each metric is the worst (largest). Runs are independent tasks of
 * lhd_parallel_map (lhd_parallel.h): spread over OpenMP threads, and over the ranks of an MPI
 * job; the aggregation is serial, in a fixed order, so results do not depend on the thread or
 * rank count.
 */
#ifndef LHD_SHOCK_EVAL_H
#define LHD_SHOCK_EVAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_run.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_SHOCK_SEEDS_MAX 16
#define LHD_SHOCK_SCENARIOS_MAX 32
#define LHD_SHOCK_STOPS_MAX 32
#define LHD_SHOCK_DURATION_DEFAULT 20.0 /* s per run */

/* Which designs of the frequency-domain front are simulated after the search. */
enum lhd_shock_verify { LHD_SHOCK_VERIFY_PARETO, LHD_SHOCK_VERIFY_BEST, LHD_SHOCK_VERIFY_NONE };

/* The `time_domain:` section of a study. */
typedef struct {
  bool present;                          /* the study has the section */
  size_t scenarios[LHD_SHOCK_SCENARIOS_MAX]; /* indices into the ensemble (default: all) */
  size_t n_scenarios;
  double duration_s;                     /* simulated time per run after the warm-up, s */
  uint64_t seeds[LHD_SHOCK_SEEDS_MAX];   /* road and force seeds (default: the simulation
                                            section's seed) */
  size_t n_seeds;
  enum lhd_shock_verify verify;          /* default pareto */
  size_t polish_max_evaluations;         /* designs the polish may simulate (0: no polish;
                                            default 30 with a constraint the time domain
                                            judges, lhd_shock_judges) */
  double polish_step;                    /* first step, fraction of each variable's scaled
                                            range (default 0.125) */
  double polish_min_step;                /* the polish stops below it (default 1/64) */
  lhd_simulation_spec simulation;        /* the study's simulation section (owned) */
} lhd_time_domain;

/* The time-domain metrics of one design: the day's values (the worst operator's). */
typedef struct {
  int status;                  /* LHD_OK, or the status of the first run that failed */
  lhd_diag reason;             /* when status is not 0: the run (operator, scenario, seed)
                                  and why it failed ("CVODE failed at t = ...") */
  double a8_m_s2;              /* EU A(8), highest axis, m/s^2 */
  double vdv8_m_s175;          /* daily VDV, highest axis, m/s^1.75 */
  double mtvv_m_s2;            /* largest MTVV (1 s running r.m.s.), m/s^2 */
  double dzd_m_s2;             /* ISO 2631-5 daily dose Dzd, m/s^2 */
  double sd_mpa;               /* daily compressive stress Sd, MPa */
  double impacts_per_day;      /* end-stop impacts (entries into contact of any stop), 1/day */
  double stop_impacts_per_day[LHD_SHOCK_STOPS_MAX]; /* per end-stop of the simulation section */
  double constraint_per_day[LHD_OPT_MAX_CONSTRAINTS]; /* per end_stop_impacts constraint of
                                  the problem: the impacts of its stops, 1/day (0 others) */
  size_t runs;                 /* runs simulated (also when one failed) */
} lhd_shock_metrics;

/* Simulate n designs x[d] (physical values of the problem's variables; x[d] NULL: the
 * baseline) and aggregate each into out[d]. A design whose runs fail has out[d].status set
 * and the others go on. control: threads (0 = the OpenMP default) and the stop flag (a
 * stopped run fails with LHD_EINTERRUPTED; under MPI, rank 0's); progress is not used.
 * Collective under MPI: every rank calls it with the same arguments and gets every result.
 * Errors: LHD_EINVAL (NULL arguments, no section), LHD_ENOMEM (on every rank when one runs
 * out of memory), LHD_EIO (MPI). */
int lhd_shock_evaluate(const lhd_study *study, const lhd_time_domain *td,
                       const lhd_design_problem *problem, const double *const *x, size_t n,
                       const lhd_run_control *control, lhd_shock_metrics *out);

/* The time-domain value of objective m: a8 and vdv8 have one (Errors: LHD_EINVAL for the
 * others). */
int lhd_shock_objective(const lhd_metric *m, const lhd_shock_metrics *s, double *value);

/* 1 for a constraint the time domain judges (end_stop_impacts: the impact count; vdv8: the
 * simulated VDV(8); mtvv, dzd, sd: the simulated MTVV, Dzd and Sd); the frequency-domain value
 * of the first two is only the search's estimate, the last three have none
 * (lhd_constraint_estimated). */
int lhd_shock_judges(const lhd_constraint *constraint);

/* The time-domain value of the problem's constraint j (lhd_shock_judges) in design s, in the
 * constraint's unit: the impacts a day of its end-stops, or the day's VDV(8), MTVV, Dzd or Sd.
 * Errors: LHD_EINVAL (NULL, j out of range, a constraint the time domain does not judge). */
int lhd_shock_constraint_value(const lhd_design_problem *problem, size_t j,
                               const lhd_shock_metrics *s, double *value);

/* The largest violation of the problem's time-domain constraints (lhd_shock_judges), each
 * normalized as in the search: (impacts - allowed) / max(allowed, 1), (value - limit) / limit
 * for the others (<= 0: all hold; -inf without such constraints). */
double lhd_shock_violation(const lhd_design_problem *problem, const lhd_shock_metrics *s);

/* Free the section's simulation spec and zero it; NULL is a no-op. */
void lhd_time_domain_free(lhd_time_domain *td);

#ifdef __cplusplus
}
#endif

#endif
