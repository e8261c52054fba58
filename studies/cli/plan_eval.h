/* plan_eval.h - evaluate a plan of designs over a study's ensemble, in parallel, through the
 * evaluation journal (shared by lhdopt doe and lhdopt sensitivity). */
#ifndef LHD_CLI_PLAN_EVAL_H
#define LHD_CLI_PLAN_EVAL_H

#include <stddef.h>
#include <stdint.h>

#include "lhd_design_problem.h"

/* Values per design: the ensemble-wide metrics (kinds 0 .. PLAN_METRICS - 1 of
 * lhd_metric_info_of: a8 ... worst_av, columns from that table), then the problem's
 * constraint values. */
#define PLAN_METRICS 7

typedef struct {
  size_t n;            /* designs */
  size_t n_values;     /* PLAN_METRICS + constraints */
  int *status;         /* [n] */
  double *values;      /* [n x n_values] */
  size_t resumed;      /* taken from the journal */
  double seconds;      /* spent evaluating */
} plan_result;

/* Hash of the study inputs (the study and vehicle files' contents). Returns 0 or LHD_EIO. */
int plan_study_hash(const char *study_path, const char *vehicle_path, uint64_t *out);

/* Evaluate the physical designs plan[n x n_vars], skipping those in the journal at
 * journal_path (created if absent) and appending the others as they finish; progress on
 * stderr (cli_progress). Prints its own errors ("lhdopt: <command>: ..."). Returns 0
 * or a negative status. */
int plan_evaluate(const char *command, const lhd_design_problem *problem, const double *plan,
                  size_t n, const char *journal_path, uint64_t study_hash, int threads,
                  plan_result *out);

void plan_result_free(plan_result *result);

#endif
