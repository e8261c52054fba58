/* lhdopt sensitivity - one-at-a-time sweeps, Morris elementary effects and Sobol indices of a
 * study output (e.g. A(8)) with respect to its variables, resumable through the journal. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdio.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_output_dir.h"
#include "lhd_parallel.h"
#include "lhd_plan_run.h"
#include "lhd_sensitivity_run.h"
#include "lhd_table.h"

static const char usage_text[] =
    "usage: lhdopt sensitivity STUDY.yaml [--out DIR] [--threads N] [--report]\n\n"
    "Sensitivity of the study's `sensitivity.output` (a8 by default) to its variables:\n"
    "one-at-a-time sweeps across each range with the others at the baseline (DIR/oat.csv),\n"
    "Morris elementary effects (mu*, sigma) and Sobol first-order and total indices\n"
    "(Saltelli 2010 / Jansen 1999 estimators, bootstrap 95 % intervals); DIR/sensitivity.csv\n"
    "and a ranked summary on stdout.\n\n"
    "  --out DIR    output directory (default out/<study name>-sensitivity), replaced as a\n"
    "               whole when the run succeeds; DIR/journal.txt is kept and makes a killed\n"
    "               run resume without repeating a design\n"
    "  --threads N  OpenMP threads across designs (results do not depend on N)\n"
    "  --report     also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n";

typedef struct {
  const lhd_sensitivity_study *study;
  const lhd_sensitivity_run_result *run;
} results;

static int write_sensitivity_csv(FILE *out, const void *ctx) {
  const lhd_sensitivity_study *s = ((const results *)ctx)->study;
  const lhd_sensitivity_var *v = ((const results *)ctx)->run->vars;
  static const char *const morris[3] = {"morris_mu", "morris_mu_star", "morris_sigma"};
  static const char *const sobol[6] = {"sobol_s1", "sobol_s1_lo", "sobol_s1_hi",
                                       "sobol_st", "sobol_st_lo", "sobol_st_hi"};
  static const char *const oat[3] = {"oat_min", "oat_max", "oat_range"};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "variable", NULL);
  for (int c = 0; s->run_oat && c < 3; c++) lhd_table_column(&t, oat[c], s->output);
  for (int c = 0; s->run_morris && c < 3; c++) lhd_table_column(&t, morris[c], NULL);
  for (int c = 0; s->run_sobol && c < 6; c++) lhd_table_column(&t, sobol[c], NULL);
  for (size_t i = 0; i < s->problem.n_vars; i++) {
    lhd_table_row(&t);
    lhd_table_text(&t, s->problem.vars[i].param);
    if (s->run_oat) {
      lhd_table_number(&t, v[i].oat_min);
      lhd_table_number(&t, v[i].oat_max);
      lhd_table_number(&t, v[i].oat_max - v[i].oat_min);
    }
    if (s->run_morris) {
      lhd_table_number(&t, v[i].morris.mu);
      lhd_table_number(&t, v[i].morris.mu_star);
      lhd_table_number(&t, v[i].morris.sigma);
    }
    if (s->run_sobol) {
      const lhd_sobol_index *x = &v[i].sobol;
      double cells[6] = {x->s1, x->s1_lo, x->s1_hi, x->st, x->st_lo, x->st_hi};
      for (int c = 0; c < 6; c++) lhd_table_number(&t, cells[c]);
    }
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* oat.csv: per variable a row of its swept values and a row of the output. */
static int write_oat_csv(FILE *out, const void *ctx) {
  const lhd_sensitivity_study *s = ((const results *)ctx)->study;
  const lhd_sensitivity_run_result *r = ((const results *)ctx)->run;
  size_t nv = s->problem.n_vars, k = r->oat_points;
  const double *x = r->oat_x, *f = r->oat_f;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "variable", NULL);
  lhd_table_column(&t, "quantity", NULL);
  for (size_t j = 0; j < k; j++) {
    char name[32];
    snprintf(name, sizeof name, "value_%zu", j + 1);
    lhd_table_column(&t, name, NULL);
  }
  for (size_t i = 0; i < nv; i++) {
    lhd_table_row(&t);
    lhd_table_text(&t, s->problem.vars[i].param);
    lhd_table_text(&t, s->problem.vars[i].column);
    for (size_t j = 0; j < k; j++) lhd_table_number(&t, x[(i * k + j) * nv + i]);
    lhd_table_row(&t);
    lhd_table_text(&t, s->problem.vars[i].param);
    lhd_table_text(&t, s->output);
    for (size_t j = 0; j < k; j++) lhd_table_number(&t, f[i * k + j]);
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

static int ranking_key(const lhd_sensitivity_study *s) {
  return s->run_sobol ? 2 : s->run_morris ? 1 : 0;
}

static double rank_value(int key, const lhd_sensitivity_var *v) {
  return key == 2 ? v->sobol.st : key == 1 ? v->morris.mu_star : v->oat_max - v->oat_min;
}

static void show_progress(void *user, const char *message) {
  cli_progress_update(user, "sensitivity: %s", message);
}

int lhd_cmd_sensitivity(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  cli_study_args args;
  int parsed = cli_parse_study_args("sensitivity", argc, argv, usage_text, 0, &args);
  if (parsed >= 0) return parsed;
  const char *study_path = args.study_path, *out_dir = args.out_dir;
  long threads = args.threads;
  lhd_diag message;
  char resolved[4096], default_out[LHD_NAME_MAX + 16], journal[4200];
  const char *file = cli_resolve_input(study_path, resolved, sizeof resolved);
  lhd_study st;
  lhd_sensitivity_study s;
  if (lhd_study_file_load(file, &st, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (lhd_sensitivity_file_load(file, &st, &s, &message)) {
    cli_error("%s", message.text);
    lhd_study_free(&st);
    return LHD_EXIT_FAILURE;
  }
  if (!out_dir) {
    snprintf(default_out, sizeof default_out, "out/%s-sensitivity", st.name);
    out_dir = default_out;
  }
  const lhd_design_problem *p = &s.problem;
  size_t nv = p->n_vars;
  int exit_code = LHD_EXIT_FAILURE, status = LHD_OK;
  uint64_t hash;
  lhd_output_dir *od = NULL;
  lhd_sensitivity_run_result res = {0};
  if (lhd_plan_study_hash(file, st.vehicle_path, &hash, &message)) {
    cli_error("sensitivity: %s", message.text);
    goto done;
  }
  /* the CSV files are staged and replace the folder on success; the journal is live in DIR
     itself (it must survive a kill) and is carried over into the new folder (lhd_output_dir.h) */
  int root = lhd_parallel_rank() == 0; /* of an MPI job: writes the files (docs/mpi.md) */
  if (root &&
      ((status = lhd_output_dir_begin(out_dir, &od)) || (status = lhd_make_directory(out_dir)) ||
       (status = lhd_output_dir_keep(od, "journal.txt"))))
    cli_error("sensitivity: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
  if (lhd_parallel_agree(root ? status : LHD_OK)) goto done;
  cli_join_path(journal, sizeof journal, out_dir, "journal.txt");
  cli_progress progress;
  lhd_run_control control = {.threads = (int)threads, .progress = show_progress,
                             .progress_user = &progress};
  cli_progress_start(&progress);
  status = lhd_sensitivity_run(&s, journal, hash, &control, &res, &message);
  cli_progress_end(&progress);
  if (status) {
    cli_error("sensitivity: %s", lhd_diag_text(&message, status));
    goto done;
  }
  if (!root) {
    exit_code = LHD_EXIT_OK;
    goto done;
  }
  const lhd_sensitivity_var *vr = res.vars;
  results out = {&s, &res};
  if (cli_stage_file(od, "sensitivity", "sensitivity.csv", write_sensitivity_csv, &out) ||
      (s.run_oat && cli_stage_file(od, "sensitivity", "oat.csv", write_oat_csv, &out)))
    goto done;
  status = lhd_output_dir_commit(od);
  od = NULL;
  if (status) {
    cli_error("sensitivity: cannot replace %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  /* ranked summary */
  int key = ranking_key(&s);
  size_t order[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < nv; i++) order[i] = i;
  for (size_t i = 1; i < nv; i++)
    for (size_t j = i;
         j > 0 && rank_value(key, &vr[order[j]]) > rank_value(key, &vr[order[j - 1]]); j--) {
      size_t t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
  printf("study %s: sensitivity of %s (%zu designs evaluated, the rest from the journal)\n\n",
         st.name, s.output, res.evaluated);
  printf("%-4s %-20s", "rank", "variable");
  if (s.run_oat) printf(" %12s", "OAT range");
  if (s.run_morris) printf(" %10s %10s", "mu*", "sigma");
  if (s.run_sobol) printf(" %22s %22s", "S1 [95 % CI]", "ST [95 % CI]");
  printf("\n");
  for (size_t r = 0; r < nv; r++) {
    const lhd_sensitivity_var *v = &vr[order[r]];
    printf("%-4zu %-20s", r + 1, p->vars[order[r]].param);
    if (s.run_oat) printf(" %12.4g", v->oat_max - v->oat_min);
    if (s.run_morris) printf(" %10.4g %10.4g", v->morris.mu_star, v->morris.sigma);
    if (s.run_sobol)
      printf("  %6.3f [%6.3f,%6.3f]  %6.3f [%6.3f,%6.3f]", v->sobol.s1, v->sobol.s1_lo,
             v->sobol.s1_hi, v->sobol.st, v->sobol.st_lo, v->sobol.st_hi);
    printf("\n");
  }
  printf("\n(ranked by %s; files in %s/)\n",
         key == 2 ? "the total Sobol index" : key == 1 ? "Morris mu*" : "the OAT range", out_dir);
  exit_code = report ? cli_report_after("sensitivity", out_dir) : LHD_EXIT_OK;
done:
  lhd_output_dir_abort(od);
  lhd_sensitivity_run_result_free(&res);
  lhd_study_free(&st);
  return exit_code;
}
