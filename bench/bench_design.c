/* bench_design - CPU time of one design evaluation of the default study's design problem (every
 * operator of its population, the ensemble on the covariance path, every constraint), of one
 * ensemble evaluation of the baseline vehicle, and of one design evaluation with its gradient
 * (lhd_design_gradient), on one thread.
 * CPU time (not wall time), so that the figures hold on a machine shared with other work.
 *
 *   build/bench/bench_design [SECONDS] [STUDY]   time each case for about SECONDS CPU (default 2);
 *                                                a negative SECONDS runs each case -SECONDS
 *                                                times (for instruction counts, callgrind)
 *   build/bench/bench_design --median N LABEL=STUDY
 *                                                for bench/run: the median of N blocks (each at
 *                                                least 3 runs and 0.2 s CPU) of each case and of
 *                                                a design evaluation on the frequency path, one
 *                                                line "design LABEL ENSEMBLE_MS DESIGN_MS
 *                                                GRADIENT_MS FREQUENCY_DESIGN_MS VARIABLES
 *                                                CONSTRAINTS"
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_timing.h"
#include "cli_threads.h"
#include "lhd_design_problem.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_study_file.h"

/* Another run of a case: until `seconds` of CPU time, or `-seconds` runs; a block of the
 * median mode (seconds 0): at least 3 runs and 0.2 s. */
static int more(double seconds, double t0, double t, size_t count) {
  if (seconds == 0.0) return count < 3 || t - t0 < 0.2;
  return seconds < 0 ? (double)count < -seconds : t - t0 < seconds;
}

/* CPU seconds per run of the cases: an ensemble, a design evaluation, one with its gradient and
 * (with `frequency`) a design evaluation on the frequency path. */
static int time_cases(const lhd_study *st, const lhd_design_problem *p, double seconds,
                      int frequency, double t_case[4]) {
  lhd_diag msg;
  size_t count = 0;
  double t0 = bench_cpu_s(), t = t0;
  while (more(seconds, t0, t, count)) {
    lhd_ensemble_result r;
    if (lhd_ensemble_evaluate(&st->vehicle, &st->ensemble, LHD_RESPONSE_COVARIANCE, 1, &r))
      return 1;
    lhd_ensemble_result_free(&r);
    count++;
    t = bench_cpu_s();
  }
  t_case[0] = (t - t0) / (double)count;
  count = 0;
  t0 = t = bench_cpu_s();
  while (more(seconds, t0, t, count)) {
    lhd_design_eval e;
    if (lhd_design_evaluate(p, NULL, &e, NULL, &msg)) {
      fprintf(stderr, "%s\n", msg.text);
      return 1;
    }
    count++;
    t = bench_cpu_s();
  }
  t_case[1] = (t - t0) / (double)count;
  double x[LHD_OPT_MAX_VARIABLES], df[2 * LHD_OPT_MAX_VARIABLES];
  double dg[LHD_OPT_MAX_CONSTRAINTS * LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < p->n_vars; i++)
    if (lhd_design_baseline(p, i, &x[i])) return 1;
  count = 0;
  t0 = t = bench_cpu_s();
  while (more(seconds, t0, t, count)) {
    lhd_design_eval e;
    if (lhd_design_gradient(p, x, 1e-5, &e, df, dg, &msg)) {
      fprintf(stderr, "%s\n", msg.text);
      return 1;
    }
    count++;
    t = bench_cpu_s();
  }
  t_case[2] = (t - t0) / (double)count;
  if (!frequency) return 0;
  lhd_design_problem pf = *p;
  pf.method = LHD_RESPONSE_FREQUENCY;
  count = 0;
  t0 = t = bench_cpu_s();
  while (more(seconds, t0, t, count)) {
    lhd_design_eval e;
    if (lhd_design_evaluate(&pf, NULL, &e, NULL, &msg)) {
      fprintf(stderr, "%s\n", msg.text);
      return 1;
    }
    count++;
    t = bench_cpu_s();
  }
  t_case[3] = (t - t0) / (double)count;
  return 0;
}

/* Time the cases and print them: one "design" line of medians of `blocks` blocks (blocks > 0,
 * for bench/run), else the readable report over `seconds`. Returns 0, or 1 when a case fails. */
static int run_cases(const lhd_study *st, const lhd_design_problem *p, const char *label,
                     double seconds, long blocks) {
  double t_case[4];
  if (blocks) {
    double b[4][BENCH_BLOCKS_MAX];
    for (long k = 0; k < blocks; k++) {
      if (time_cases(st, p, 0.0, 1, t_case)) return 1;
      for (size_t c = 0; c < 4; c++) b[c][k] = t_case[c];
    }
    printf("design %.*s %.6f %.6f %.6f %.6f %zu %zu\n", (int)(strchr(label, '=') - label), label,
           1e3 * bench_median(b[0], (size_t)blocks), 1e3 * bench_median(b[1], (size_t)blocks),
           1e3 * bench_median(b[2], (size_t)blocks), 1e3 * bench_median(b[3], (size_t)blocks),
           p->n_vars, p->n_constraints);
    return 0;
  }
  if (time_cases(st, p, seconds, 0, t_case)) return 1;
  double ens = t_case[0], des = t_case[1], grad = t_case[2];
  printf("ensemble (%zu scenarios, covariance): %.3f ms CPU\n", st->ensemble.n_scenarios,
         1e3 * ens);
  printf("design evaluation (%zu operators, %zu constraints): %.3f ms CPU = %.2f ensembles\n",
         st->ensemble.operators.n, p->n_constraints, 1e3 * des, des / ens);
  printf(
      "design evaluation with its gradient (%zu variables): %.3f ms CPU = %.2f design "
      "evaluations = %.2f ensembles (central differences: %zu design evaluations)\n",
      p->n_vars, 1e3 * grad, grad / des, grad / ens, 2 * p->n_vars + 1);
  return 0;
}

int main(int argc, char **argv) {
  cli_threads_single_blas(argv); /* as the lhdopt CLI runs */
  long blocks = 0;
  const char *label = NULL;
  double seconds = 2.0;
  const char *path = LHD_SOURCE_DIR "/studies/default.yaml";
  if (argc == 4 && !strcmp(argv[1], "--median")) {
    blocks = atol(argv[2]);
    const char *eq = strchr(argv[3], '=');
    if (blocks < 1 || blocks > BENCH_BLOCKS_MAX || !eq) {
      fprintf(stderr, "usage: bench_design --median 1..%d LABEL=STUDY\n", BENCH_BLOCKS_MAX);
      return 1;
    }
    label = argv[3];
    path = eq + 1;
  } else {
    if (argc > 1) seconds = atof(argv[1]);
    if (argc > 2) path = argv[2];
  }
  lhd_diag msg;
  lhd_study st;
  lhd_optimization opt;
  if (lhd_study_file_load(path, &st, &msg) || lhd_optimization_file_load(path, &st, &opt, &msg)) {
    fprintf(stderr, "%s\n", msg.text);
    return 1;
  }
  lhd_design_problem p = opt.problem;
  p.threads = 1;
  int status = run_cases(&st, &p, label, seconds, blocks);
  lhd_optimization_free(&opt);
  lhd_study_free(&st);
  return status;
}
