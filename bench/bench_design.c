/* bench_design - CPU time of one design evaluation of the default study's design problem (every
 * operator of its population, the ensemble on the covariance path, every constraint), of one
 * ensemble evaluation of the baseline vehicle, and of one design evaluation with its gradient
 * (lhd_design_gradient), on one thread.
 * CPU time (not wall time), so that the figures hold on a machine shared with other work.
 *
 *   build/bench/bench_design [SECONDS] [STUDY]   time each case for about SECONDS CPU (default 2);
 *                                                a negative SECONDS runs each case -SECONDS
 *                                                times (for instruction counts, callgrind)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_threads.h"
#include "lhd_design_problem.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_study_file.h"

/* Another run of a case: until `seconds` of CPU time, or `-seconds` runs. */
static int more(double seconds, double t0, double t, size_t count) {
  return seconds < 0 ? (double)count < -seconds : t - t0 < seconds;
}

static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  cli_threads_single_blas(argv); /* as the lhdopt CLI runs */
  double seconds = argc > 1 ? atof(argv[1]) : 2.0;
  const char *path = argc > 2 ? argv[2] : LHD_SOURCE_DIR "/studies/default.yaml";
  lhd_diag msg;
  lhd_study st;
  lhd_optimization opt;
  if (lhd_study_file_load(path, &st, &msg) || lhd_optimization_file_load(path, &st, &opt, &msg)) {
    fprintf(stderr, "%s\n", msg.text);
    return 1;
  }
  lhd_design_problem p = opt.problem;
  p.threads = 1;
  size_t count = 0;
  double t0 = cpu_s(), t = t0;
  while (more(seconds, t0, t, count)) {
    lhd_ensemble_result r;
    if (lhd_ensemble_evaluate(&st.vehicle, &st.ensemble, LHD_RESPONSE_COVARIANCE, 1, &r)) return 1;
    lhd_ensemble_result_free(&r);
    count++;
    t = cpu_s();
  }
  double ens = (t - t0) / (double)count;
  printf("ensemble (%zu scenarios, covariance): %.3f ms CPU\n", st.ensemble.n_scenarios, 1e3 * ens);
  count = 0;
  t0 = t = cpu_s();
  while (more(seconds, t0, t, count)) {
    lhd_design_eval e;
    if (lhd_design_evaluate(&p, NULL, &e, NULL, &msg)) {
      fprintf(stderr, "%s\n", msg.text);
      return 1;
    }
    count++;
    t = cpu_s();
  }
  double des = (t - t0) / (double)count;
  printf("design evaluation (%zu operators, %zu constraints): %.3f ms CPU = %.2f ensembles\n",
         st.ensemble.operators.n, p.n_constraints, 1e3 * des, des / ens);
  double x[LHD_OPT_MAX_VARIABLES], df[2 * LHD_OPT_MAX_VARIABLES];
  double dg[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < p.n_vars; i++)
    if (lhd_design_baseline(&p, i, &x[i])) return 1;
  count = 0;
  t0 = t = cpu_s();
  while (more(seconds, t0, t, count)) {
    lhd_design_eval e;
    if (lhd_design_gradient(&p, x, 1e-5, &e, df, dg, &msg)) {
      fprintf(stderr, "%s\n", msg.text);
      return 1;
    }
    count++;
    t = cpu_s();
  }
  double grad = (t - t0) / (double)count;
  printf("design evaluation with its gradient (%zu variables): %.3f ms CPU = %.2f design "
         "evaluations = %.2f ensembles (central differences: %zu design evaluations)\n",
         p.n_vars, 1e3 * grad, grad / des, grad / ens, 2 * p.n_vars + 1);
  lhd_study_free(&st);
  return 0;
}
