/* lhdopt doe - design of experiments over a study's design variables (or doe.variables):
 * Latin hypercube, Sobol or full factorial points, each evaluated over the ensemble, resumable
 * through an evaluation journal. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_doe_run.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_output_dir.h"
#include "lhd_parallel.h"
#include "lhd_plan_run.h"
#include "lhd_table.h"

static const char usage_text[] =
    "usage: lhdopt doe STUDY.yaml [--out DIR] [--threads N] [--report]\n\n"
    "Evaluate the study's `doe` plan (lhs, sobol or factorial over doe.variables, or the\n"
    "design section's variables) over its ensemble: DIR/doe.csv with the inputs, the exposure\n"
    "metrics (A(8) per axis and overall, VDV(8), worst scenario), every constraint value and\n"
    "margin, feasibility and the failure reason of a point that could not be evaluated.\n\n"
    "  --out DIR    output directory (default out/<study name>-doe), replaced as a whole when\n"
    "               the run succeeds; DIR/journal.txt records every evaluation as it\n"
    "               finishes and is kept: run the same command again after a kill and it\n"
    "               resumes, skipping finished points, with identical results\n"
    "  --threads N  OpenMP threads across points (results do not depend on N)\n"
    "  --report     also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n";

typedef struct {
  const lhd_doe *doe;
  const lhd_doe_run_result *run;
} results;

static int write_doe_csv(FILE *out, const void *ctx) {
  static const char *const axis_names[3] = {"x", "y", "z"};
  const lhd_doe *d = ((const results *)ctx)->doe;
  const lhd_doe_run_result *r = ((const results *)ctx)->run;
  const lhd_design_problem *p = &d->problem;
  const lhd_plan_result *e = &r->eval;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "point", NULL);
  for (size_t i = 0; i < p->n_vars; i++) lhd_table_column(&t, p->vars[i].column, NULL);
  for (size_t k = 0; k < LHD_PLAN_METRICS; k++)
    lhd_table_column(&t, lhd_metric_info_of((enum lhd_metric_kind)k)->column, NULL);
  for (size_t j = 0; j < p->n_constraints; j++) {
    char margin[LHD_COLUMN_MAX + 16];
    snprintf(margin, sizeof margin, "%s_margin", p->constraints[j].name);
    lhd_table_column(&t, p->constraints[j].column, NULL);
    lhd_table_column(&t, margin, lhd_constraint_unit(&p->constraints[j]));
  }
  lhd_table_column(&t, "feasible", NULL);
  lhd_table_column(&t, "status", NULL);
  lhd_table_column(&t, "a8_axis", NULL);
  for (size_t k = 0; k < r->n; k++) {
    const double *v = e->values + k * e->n_values;
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)k + 1);
    for (size_t i = 0; i < p->n_vars; i++) lhd_table_number(&t, r->x[k * p->n_vars + i]);
    for (size_t q = 0; q < LHD_PLAN_METRICS; q++) lhd_table_number(&t, v[q]); /* NAN: failed */
    for (size_t j = 0; j < p->n_constraints; j++) {
      lhd_table_number(&t, v[LHD_PLAN_METRICS + j]);
      lhd_table_number(&t, -v[LHD_PLAN_METRICS + j]);
    }
    lhd_table_integer(&t, r->feasible[k]);
    lhd_table_text(&t, e->status[k] ? e->reason[k] : "ok");
    /* the axis whose A(8) is the EU A(8) (the highest) */
    const char *axis = "";
    for (int a = 0; a < 3 && !e->status[k]; a++)
      if (v[LHD_METRIC_A8_X + a] == v[LHD_METRIC_A8]) axis = axis_names[a];
    lhd_table_text(&t, axis);
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

static void show_progress(void *user, const char *message) {
  cli_progress_update(user, "doe: %s", message);
}

int lhd_cmd_doe(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  cli_study_args args;
  int parsed = cli_parse_study_args("doe", argc, argv, usage_text, 0, &args);
  if (parsed >= 0) return parsed;
  const char *study_path = args.study_path, *out_dir = args.out_dir;
  long threads = args.threads;
  lhd_diag message;
  char resolved[4096], default_out[LHD_NAME_MAX + 16], path[4200];
  const char *file = cli_resolve_input(study_path, resolved, sizeof resolved);
  lhd_study st;
  lhd_doe d;
  if (lhd_study_file_load(file, &st, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (lhd_doe_file_load(file, &st, &d, &message)) {
    cli_error("%s", message.text);
    lhd_study_free(&st);
    return LHD_EXIT_FAILURE;
  }
  if (!out_dir) {
    snprintf(default_out, sizeof default_out, "out/%s-doe", st.name);
    out_dir = default_out;
  }
  int exit_code = LHD_EXIT_FAILURE, st_code;
  uint64_t study_hash;
  lhd_doe_run_result r = {0};
  if (lhd_plan_study_hash(file, st.vehicle_path, &study_hash, &message)) {
    cli_error("doe: %s", message.text);
    goto done;
  }
  /* a plan that cannot be made (too many points) is an input error: before DIR is touched */
  double *plan = NULL;
  size_t n_plan = 0;
  st_code = lhd_doe_plan(&d, &plan, &n_plan, &message);
  free(plan);
  if (st_code) {
    cli_error("doe: %s", lhd_diag_text(&message, st_code));
    goto done;
  }
  /* doe.csv is staged and replaces the folder on success; the journal is live in DIR itself
     (it must survive a kill) and is carried over into the new folder (lhd_output_dir.h) */
  lhd_output_dir *od = NULL;
  int root = lhd_parallel_rank() == 0; /* of an MPI job: writes the files (docs/mpi.md) */
  if (root &&
      ((st_code = lhd_output_dir_begin(out_dir, &od)) || (st_code = lhd_make_directory(out_dir)) ||
       (st_code = lhd_output_dir_keep(od, "journal.txt")))) {
    cli_error("doe: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(st_code, errno));
    lhd_output_dir_abort(od);
  }
  if (lhd_parallel_agree(root ? st_code : LHD_OK)) goto done;
  cli_join_path(path, sizeof path, out_dir, "journal.txt");
  cli_progress progress;
  lhd_run_control control = {.threads = (int)threads, .progress = show_progress,
                             .progress_user = &progress};
  cli_progress_start(&progress);
  st_code = lhd_doe_run(&d, path, study_hash, &control, &r, &message);
  cli_progress_end(&progress);
  if (st_code) {
    cli_error("doe: %s", lhd_diag_text(&message, st_code));
    lhd_output_dir_abort(od);
    goto done;
  }
  if (!root) {
    exit_code = LHD_EXIT_OK;
    goto done;
  }
  results res = {&d, &r};
  if (cli_stage_file(od, "doe", "doe.csv", write_doe_csv, &res)) {
    lhd_output_dir_abort(od);
    goto done;
  }
  if ((st_code = lhd_output_dir_commit(od))) {
    cli_error("doe: cannot replace %s: %s", out_dir, lhd_atomic_file_strerror(st_code, errno));
    goto done;
  }
  cli_join_path(path, sizeof path, out_dir, "doe.csv");
  printf("study %s: %zu points (%zu from the journal, %zu evaluated in %.1f s), %zu feasible, "
         "%zu failed; %s\n",
         st.name, r.n, r.eval.resumed, r.n - r.eval.resumed, r.eval.seconds, r.n_feasible,
         r.n_failed, path);
  exit_code = report ? cli_report_after("doe", out_dir) : LHD_EXIT_OK;
done:
  lhd_doe_run_result_free(&r);
  lhd_study_free(&st);
  return exit_code;
}
