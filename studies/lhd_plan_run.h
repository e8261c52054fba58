/* lhd_plan_run.h - a plan of designs evaluated over a study's ensemble: the part the doe and
 * sensitivity runners share.
 *
 * A plan is a list of designs, each the physical values of the problem's variables. They are
 * evaluated in parallel, each once: a design already in the evaluation journal (lhd_journal.h,
 * keyed by the study-input hash and the design's bytes) is taken from it, the others are
 * appended as they finish, so a killed run resumes where it stopped. Results land by design
 * index, so they depend neither on the number of threads or MPI ranks nor on the order in which
 * designs finish, and a resumed run gives bit for bit what an uninterrupted one gives. In an MPI
 * job (lhd_parallel.h) the ranks share the designs; rank 0 alone opens and appends to the
 * journal and tells the others what it holds, and every rank receives every result.
 * Designs identical but for a road.class_offset variable are evaluated together, as one task
 * (lhd_design_evaluate_road_levels: one solve per scenario and operator for the group), their
 * values equal to separate evaluations to rounding; which designs go together depends on the
 * plan alone, and a design's values not on its group, so the above holds for them too.
 *
 * Also the two ways those plans are made from the problem's ranges: points of the unit cube of
 * the scaled ranges (lhd_sampling.h, lhd_sensitivity.h) mapped to physical values, and
 * one-at-a-time sweeps.
 */
#ifndef LHD_PLAN_RUN_H
#define LHD_PLAN_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_run.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Values per design: first the ensemble-wide metrics, value j being metric kind j for
 * j < LHD_PLAN_METRICS (the rows of the metric table that have a column: a8, a8_vector, a8_x,
 * a8_y, a8_z, vdv8, worst_av; units of the table), then the problem's constraint values g in
 * their units (lhd_constraint_unit). The journal stores them in this layout. */
#define LHD_PLAN_METRICS 7

typedef struct {
  size_t n;         /* designs */
  size_t n_values;  /* values per design: LHD_PLAN_METRICS + the problem's constraints */
  int *status;      /* [n] 0, or why design k could not be evaluated */
  double *values;   /* [n x n_values] row-major, layout above; NAN in a failed design's row */
  char **reason;    /* [n] what failed in design k (the scenario, objective or constraint and
                       why; lhd_design_evaluate's diag), NULL for a design that was evaluated */
  size_t resumed;   /* designs taken from the journal */
  double seconds;   /* wall time spent evaluating, s */
} lhd_plan_result;

/* Hash of the study inputs: the contents of the study file and of its vehicle file. The
 * journal is keyed by it, so a changed input refuses an old journal. Errors: LHD_EIO (diag
 * names the file that cannot be read). */
int lhd_plan_study_hash(const char *study_path, const char *vehicle_path, uint64_t *out,
                        lhd_diag *diag);

/* Index into a design's values of the output called `name`: an ensemble-wide metric
 * (lhd_metric_lookup) or one of the problem's constraints. Errors: LHD_EINVAL (neither; diag
 * names it and the metrics that qualify). */
int lhd_plan_value_index(const lhd_design_problem *problem, const char *name, size_t *index,
                         lhd_diag *diag);

/* Points unit[n x n_vars] of the unit cube -> physical designs x[n x n_vars]: coordinate i
 * runs linearly across variable i's scaled range (log10 of the value for a log variable), so
 * 0 is the lower bound and 1 the upper one. x may be unit (converted in place). */
void lhd_plan_from_unit(const lhd_design_problem *problem, const double *unit, size_t n,
                        double *x);

/* One-at-a-time sweeps: for each variable i, `points` designs with variable i at evenly spaced
 * values of its scaled range from the lower to the upper bound and the others at the baseline
 * (the vehicle's value brought into the bounds; a log variable whose baseline is 0, an absent
 * retrofit suspension, at its range's geometric middle). x: [n_vars x points x n_vars], design
 * j of variable i's sweep in row i * points + j. Errors: LHD_EINVAL (points < 2),
 * LHD_ENOTFOUND (a variable without a baseline); diag says which. */
int lhd_plan_oat(const lhd_design_problem *problem, size_t points, double *x, lhd_diag *diag);

/* Evaluate the designs plan[n x n_vars] (physical values) over the problem's ensemble with
 * control->threads threads across designs (each design's scenarios on one thread), and across
 * the ranks of an MPI job (collective: every rank calls it with the same arguments). With a
 * journal_path, the journal there (created if absent) for inputs study_hash supplies the
 * designs it holds and receives the others as they finish; NULL evaluates every design and
 * journals nothing. A failed design is journaled with its status; when it is taken from the
 * journal it is evaluated again for its reason (its status and values stay the journal's).
 * control (may be NULL): progress messages "i/n designs, r designs/s, ETA t s"; once *stop is
 * set no further design starts and the call returns LHD_EINTERRUPTED (the journal keeps what
 * was finished). A design that cannot be evaluated is not an error of the call: it is
 * reported in out->status and out->reason. Errors: LHD_EINVAL (bad arguments; a journal of
 * other study inputs), LHD_EIO (the journal cannot be opened or written), LHD_ENOMEM,
 * LHD_EINTERRUPTED; diag says which. */
int lhd_plan_evaluate(const lhd_design_problem *problem, const double *plan, size_t n,
                      const char *journal_path, uint64_t study_hash,
                      const lhd_run_control *control, lhd_plan_result *out, lhd_diag *diag);

/* Free the result's arrays and zero it; NULL is a no-op. */
void lhd_plan_result_free(lhd_plan_result *result);

#ifdef __cplusplus
}
#endif

#endif
