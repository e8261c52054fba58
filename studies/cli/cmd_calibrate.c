/* lhdopt calibrate - named parameters fitted to measured seat (or floor) logs and numbers by
 * weighted least squares; writes the fit, its uncertainty and a calibrated study and vehicle
 * that the other commands run as they are. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_calibrate_run.h"
#include "lhd_calibration_file.h"
#include "lhd_error.h"
#include "lhd_json.h"
#include "lhd_output_dir.h"
#include "lhd_parallel.h"
#include "lhd_table.h"
#include "lhd_vehicle_yaml.h"

static const char usage_text[] =
    "usage: lhdopt calibrate STUDY.yaml [--out DIR] [--threads N] [--report]\n\n"
    "Fit the named parameters of the study's `calibration` section to its targets (measured\n"
    "accelerometer logs compared band by band in one-third octaves, 0.5-80 Hz, and numeric\n"
    "weighted r.m.s. with standard deviations) by weighted least squares: Levenberg-Marquardt,\n"
    "multi-start (docs/calibration.md). Writes DIR/calibration.json (values, standard errors,\n"
    "correlations, residuals, chi-square per degree of freedom, warnings), fit.csv (measured\n"
    "and predicted bands side by side), history.csv (every point of the search),\n"
    "calibrated-vehicle.yaml and calibrated-study.yaml (run as they are).\n\n"
    "  --out DIR    output directory (default out/<study name>-calibration), replaced whole\n"
    "  --threads N  OpenMP threads across the Jacobian's columns (results do not depend on N)\n"
    "  --report     also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n";

typedef struct {
  const char *study_path;
  const lhd_study *study;
  const lhd_calibration *cal;
  const lhd_calibrate_run_result *run;
} results;

static const char *const axis_names[3] = {"x", "y", "z"};

static int write_fit_csv(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_calibrate_run_result *r = res->run;
  static const lhd_table_column_spec cols[] = {
      {"target", NULL},   {"scenario", NULL},         {"kind", NULL},
      {"axis", NULL},     {"band", "hz"},             {"measured", "m_per_s2"},
      {"predicted", "m_per_s2"}, {"sigma", NULL},     {"residual", NULL},
      {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, cols);
  for (size_t k = 0; k < r->n_residuals; k++) {
    const lhd_calibrate_residual *q = &r->residuals[k];
    const lhd_calibration_target *tg = &res->cal->targets[q->target];
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)q->target);
    lhd_table_text(&t, res->study->ensemble.scenarios[tg->scenario].name);
    lhd_table_text(&t, tg->kind == LHD_CALIBRATION_LOG ? "band" : "aw");
    lhd_table_text(&t, axis_names[q->axis]);
    lhd_table_number(&t, q->band_hz);
    lhd_table_number(&t, q->measured);
    lhd_table_number(&t, q->predicted);
    lhd_table_number(&t, q->sigma);
    lhd_table_number(&t, q->residual);
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

static int write_history_csv(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_calibrate_run_result *r = res->run;
  const lhd_design_problem *p = &res->cal->problem;
  static const char *const kinds[3] = {"trial", "jacobian", "step"};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "evaluation", NULL);
  lhd_table_column(&t, "start", NULL);
  lhd_table_column(&t, "iteration", NULL);
  lhd_table_column(&t, "kind", NULL);
  for (size_t i = 0; i < p->n_vars; i++) lhd_table_column(&t, p->vars[i].column, NULL);
  lhd_table_column(&t, "chi2", NULL);
  for (size_t k = 0; k < r->n_history; k++) {
    const lhd_calibrate_point *q = &r->history[k];
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)k + 1);
    lhd_table_integer(&t, (long long)q->start);
    lhd_table_integer(&t, (long long)q->iteration);
    lhd_table_text(&t, kinds[q->kind]);
    for (size_t i = 0; i < p->n_vars; i++) lhd_table_number(&t, q->x[i]);
    lhd_table_number(&t, q->chi2);
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

static int write_json(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_calibrate_run_result *r = res->run;
  const lhd_design_problem *p = &res->cal->problem;
  lhd_json j;
  lhd_json_init(&j, out);
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "study", res->study->name);
  lhd_json_key(&j, "parameters");
  lhd_json_object_begin(&j);
  for (size_t i = 0; i < r->n_params; i++) {
    const lhd_calibrate_param *q = &r->params[i];
    lhd_json_key(&j, p->vars[i].param);
    lhd_json_object_begin(&j);
    lhd_json_member_number(&j, "value", q->value);
    lhd_json_member_number(&j, "std_error", q->std_error);
    lhd_json_member_number(&j, "lower", q->lower);
    lhd_json_member_number(&j, "upper", q->upper);
    lhd_json_member_bool(&j, "at_bound", q->at_bound != 0);
    lhd_json_member_string(&j, "scale", p->vars[i].scale == LHD_SCALE_LOG ? "log" : "linear");
    lhd_json_member_number(&j, "sensitivity", q->sensitivity);
    lhd_json_member_bool(&j, "identifiable", q->identifiable != 0);
    lhd_json_object_end(&j);
  }
  lhd_json_object_end(&j);
  lhd_json_key(&j, "correlation");
  lhd_json_array_begin(&j);
  for (size_t i = 0; i < r->n_params; i++) {
    lhd_json_array_begin(&j);
    for (size_t k = 0; k < r->n_params; k++)
      lhd_json_number(&j, r->correlation[i * r->n_params + k]);
    lhd_json_array_end(&j);
  }
  lhd_json_array_end(&j);
  lhd_json_member_number(&j, "chi2", r->chi2);
  lhd_json_member_integer(&j, "residuals", (long long)r->n_residuals);
  lhd_json_member_integer(&j, "dof", (long long)r->dof);
  lhd_json_member_number(&j, "chi2_per_dof", r->chi2_per_dof);
  lhd_json_member_integer(&j, "best_start", (long long)r->best_start);
  lhd_json_member_integer(&j, "evaluations", (long long)r->n_history);
  lhd_json_key(&j, "targets");
  lhd_json_array_begin(&j);
  for (size_t t = 0; t < res->cal->n_targets; t++) {
    const lhd_calibration_target *tg = &res->cal->targets[t];
    double chi2 = 0.0;
    size_t n = 0;
    for (size_t k = 0; k < r->n_residuals; k++)
      if (r->residuals[k].target == t) {
        chi2 += r->residuals[k].residual * r->residuals[k].residual;
        n++;
      }
    lhd_json_object_begin(&j);
    lhd_json_member_string(&j, "scenario", res->study->ensemble.scenarios[tg->scenario].name);
    lhd_json_member_string(&j, "kind", tg->kind == LHD_CALIBRATION_LOG ? "log" : "aw");
    if (tg->kind == LHD_CALIBRATION_LOG) {
      lhd_json_member_string(&j, "log", tg->log_path);
      lhd_json_member_number(&j, "duration_s", tg->duration_s);
      lhd_json_member_number(&j, "rate_hz", tg->rate_hz);
      lhd_json_member_number(&j, "effective_duration_s", tg->effective_s);
    }
    if (tg->point_body >= 0) {
      lhd_json_key(&j, "point");
      lhd_json_object_begin(&j);
      lhd_json_member_string(&j, "body", res->study->vehicle.bodies[tg->point_body].name);
      lhd_json_key(&j, "point_m");
      lhd_json_array_begin(&j);
      for (int a = 0; a < 3; a++) lhd_json_number(&j, tg->point_m[a]);
      lhd_json_array_end(&j);
      lhd_json_object_end(&j);
    }
    lhd_json_member_integer(&j, "residuals", (long long)n);
    lhd_json_member_number(&j, "chi2", chi2);
    lhd_json_member_number(&j, "rms_residual", n ? sqrt(chi2 / (double)n) : NAN);
    if (tg->kind == LHD_CALIBRATION_AW) {
      lhd_json_key(&j, "axes");
      lhd_json_object_begin(&j);
      for (size_t k = 0; k < r->n_residuals; k++) {
        const lhd_calibrate_residual *q = &r->residuals[k];
        if (q->target != t) continue;
        lhd_json_key(&j, axis_names[q->axis]);
        lhd_json_object_begin(&j);
        lhd_json_member_number(&j, "measured", q->measured);
        lhd_json_member_number(&j, "sd", q->sigma);
        lhd_json_member_number(&j, "predicted", q->predicted);
        lhd_json_member_number(&j, "residual", q->residual);
        lhd_json_object_end(&j);
      }
      lhd_json_object_end(&j);
    }
    lhd_json_object_end(&j);
  }
  lhd_json_array_end(&j);
  lhd_json_key(&j, "warnings");
  lhd_json_array_begin(&j);
  for (size_t k = 0; k < r->n_warnings; k++) lhd_json_string(&j, r->warnings[k]);
  lhd_json_array_end(&j);
  lhd_json_key(&j, "units");
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "parameters", "SI, the unit of each parameter");
  lhd_json_member_string(&j, "acceleration", "m/s^2");
  lhd_json_object_end(&j);
  lhd_json_object_end(&j);
  return lhd_json_finish(&j);
}

static int write_vehicle(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->cal->problem;
  double x[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < p->n_vars; i++) x[i] = res->run->params[i].value;
  lhd_vehicle v;
  int status = lhd_design_apply(p, x, &v);
  if (status) return status;
  char source[LHD_NAME_MAX + 64], note[2048];
  snprintf(source, sizeof source, "calibrate: fitted in study %s", res->study->name);
  for (size_t i = 0; i < p->n_vars && !status; i++)
    if (!lhd_design_param_is_ensemble(p->vars[i].param))
      status = lhd_vehicle_param_set_source(&v, p->vars[i].param, source);
  int used = snprintf(note, sizeof note, "lhdopt calibrate, study %s:", res->study->name);
  for (size_t i = 0; i < p->n_vars && used > 0 && (size_t)used < sizeof note; i++)
    used += snprintf(note + used, sizeof note - (size_t)used, "%s %s = %.6g +- %.3g",
                     i ? "," : "", p->vars[i].param, x[i], res->run->params[i].std_error);
  if (!status) status = lhd_vehicle_yaml_write(out, &v, note);
  lhd_vehicle_free(&v);
  return status;
}

/* Read a whole file into a NUL-terminated buffer (NULL on failure). */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 65536, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - 1 - n, f);
    if (n < cap - 1) break;
    char *b = realloc(buf, cap * 2);
    if (!b) {
      free(buf);
      buf = NULL;
    }
    buf = b;
    cap *= 2;
  }
  if (buf && ferror(f)) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  if (buf) buf[n] = '\0';
  return buf;
}

/* The top-level key a line starts (block style: a name at column 1 followed by ':'), or 0. */
static int top_key(const char *line, const char *key) {
  size_t n = strlen(key);
  return !strncmp(line, key, n) && line[n] == ':';
}

static const char *coherence_name(enum lhd_coherence c) {
  return c == LHD_COHERENCE_IDENTICAL ? "identical"
         : c == LHD_COHERENCE_INDEPENDENT ? "independent" : "rational";
}

/* The ensemble with the fitted study-level parameters applied, written out in full. */
static int write_ensemble(FILE *out, const results *res, const double *x) {
  const lhd_study *st = res->study;
  fputs("ensemble:\n  scenarios:\n", out);
  for (size_t s = 0; s < st->ensemble.n_scenarios; s++) {
    lhd_scenario sc;
    int status = lhd_calibrate_scenario(res->cal, x, s, &sc);
    if (status) return status;
    fprintf(out,
            "    - {name: %s, load_case: %s, road: {gd_n0: %.17g, waviness: %.17g, n_min: %.17g, "
            "coherence: %s, coherence_cutoff: %.17g}, speed_kmh: %.17g, hours: %.17g",
            sc.name, st->vehicle.load_cases[sc.load_case].name, sc.road.gd_n0_m3,
            sc.road.waviness, sc.road.n_min_cycles_per_m, coherence_name(sc.road.coherence),
            sc.road.n_c_cycles_per_m, sc.speed_m_s * 3.6, sc.hours);
    if (st->vehicle.n_operating_forces) {
      fputs(", operating_forces: {", out);
      for (size_t f = 0; f < st->vehicle.n_operating_forces; f++)
        fprintf(out, "%s%s: %.17g", f ? ", " : "", st->vehicle.operating_forces[f].name,
                sc.force_scale[f]);
      fputs("}", out);
    }
    fputs("}\n", out);
  }
  return ferror(out) ? LHD_EIO : LHD_OK;
}

/* calibrated-study.yaml: the study file as written, with the vehicle swapped for
 * calibrated-vehicle.yaml, the calibration section dropped (it has done its work, and its log
 * paths are relative to the original) and, when study-level parameters were fitted, the
 * ensemble written out with them applied. Top-level keys must be in block style. */
static int write_study(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_design_problem *p = &res->cal->problem;
  double x[LHD_OPT_MAX_VARIABLES];
  int ensemble_params = 0;
  for (size_t i = 0; i < p->n_vars; i++) {
    x[i] = res->run->params[i].value;
    ensemble_params |= lhd_design_param_is_ensemble(p->vars[i].param);
  }
  char *text = slurp(res->study_path);
  if (!text) return LHD_EIO;
  fprintf(out, "# lhdopt calibrate: study %s with the calibrated parameters:\n",
          res->study->name);
  for (size_t i = 0; i < p->n_vars; i++)
    fprintf(out, "#   %s = %.6g +- %.3g\n", p->vars[i].param, x[i],
            res->run->params[i].std_error);
  int skip = 0, status = LHD_OK;
  for (char *line = text; *line && !status;) {
    char *end = strchr(line, '\n');
    size_t len = end ? (size_t)(end - line) + 1 : strlen(line);
    int top = line[0] != ' ' && line[0] != '\t' && line[0] != '#' && line[0] != '-' &&
              line[0] != '\n' && line[0] != '\r';
    if (top) skip = 0;
    if (top && top_key(line, "vehicle")) {
      fputs("vehicle: calibrated-vehicle.yaml\n", out);
      skip = 1;
    } else if (top && top_key(line, "calibration")) {
      skip = 1;
    } else if (top && ensemble_params && top_key(line, "ensemble")) {
      status = write_ensemble(out, res, x);
      skip = 1;
    }
    if (!skip) fwrite(line, 1, len, out);
    line += len;
  }
  free(text);
  if (!status && ferror(out)) status = LHD_EIO;
  return status;
}

static void show_progress(void *user, const char *message) {
  cli_progress_update(user, "calibrate: %s", message);
}

int lhd_cmd_calibrate(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  cli_study_args args;
  int parsed = cli_parse_study_args("calibrate", argc, argv, usage_text, 0, &args);
  if (parsed >= 0) return parsed;
  lhd_diag message;
  char resolved[4096], default_out[LHD_NAME_MAX + 16];
  const char *file = cli_resolve_input(args.study_path, resolved, sizeof resolved);
  const char *out_dir = args.out_dir;
  lhd_study st;
  if (lhd_study_file_load(file, &st, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  lhd_calibration *cal = malloc(sizeof *cal);
  int exit_code = LHD_EXIT_FAILURE, status;
  lhd_output_dir *od = NULL;
  lhd_calibrate_run_result run = {0};
  if (!cal) {
    cli_error("calibrate: out of memory");
    goto done;
  }
  if (lhd_calibration_file_load(file, &st, cal, &message)) {
    cli_error("%s", message.text);
    goto done;
  }
  if (!out_dir) {
    snprintf(default_out, sizeof default_out, "out/%s-calibration", st.name);
    out_dir = default_out;
  }
  cli_progress progress;
  lhd_run_control control = {.threads = (int)args.threads, .progress = show_progress,
                             .progress_user = &progress};
  cli_progress_start(&progress);
  status = lhd_calibrate_run(&st, cal, &control, &run, &message);
  cli_progress_end(&progress);
  if (status) {
    cli_error("calibrate: %s", lhd_diag_text(&message, status));
    goto done;
  }
  if (lhd_parallel_rank() != 0) { /* rank 0 of an MPI job writes the files (docs/mpi.md) */
    exit_code = LHD_EXIT_OK;
    goto done;
  }
  results res = {file, &st, cal, &run};
  if ((status = lhd_output_dir_begin(out_dir, &od))) {
    cli_error("calibrate: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  if (cli_stage_file(od, "calibrate", "calibration.json", write_json, &res) ||
      cli_stage_file(od, "calibrate", "fit.csv", write_fit_csv, &res) ||
      cli_stage_file(od, "calibrate", "history.csv", write_history_csv, &res) ||
      cli_stage_file(od, "calibrate", "calibrated-vehicle.yaml", write_vehicle, &res) ||
      cli_stage_file(od, "calibrate", "calibrated-study.yaml", write_study, &res))
    goto done;
  status = lhd_output_dir_commit(od);
  od = NULL;
  if (status) {
    cli_error("calibrate: cannot replace %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  const lhd_design_problem *p = &cal->problem;
  printf("study %s: %zu parameters fitted to %zu targets (%zu residuals), %zu evaluations\n\n",
         st.name, p->n_vars, cal->n_targets, run.n_residuals, run.n_history);
  printf("%-28s %14s %12s %14s %14s %s\n", "parameter", "value", "std error", "lower", "upper",
         "");
  for (size_t i = 0; i < p->n_vars; i++) {
    const lhd_calibrate_param *q = &run.params[i];
    char se[32];
    if (isfinite(q->std_error)) snprintf(se, sizeof se, "%.4g", q->std_error);
    else snprintf(se, sizeof se, "undetermined");
    printf("%-28s %14.6g %12s %14.6g %14.6g %s%s\n", p->vars[i].param, q->value, se, q->lower,
           q->upper, q->at_bound ? "at bound " : "", q->identifiable ? "" : "NOT identifiable");
  }
  printf("\nchi-square %.4g on %zu degrees of freedom: %.4g per degree of freedom\n", run.chi2,
         run.dof, run.chi2_per_dof);
  for (size_t k = 0; k < run.n_warnings; k++) printf("warning: %s\n", run.warnings[k]);
  printf("(files in %s/)\n", out_dir);
  exit_code = report ? cli_report_after("calibrate", out_dir) : LHD_EXIT_OK;
done:
  lhd_output_dir_abort(od);
  lhd_calibrate_run_result_free(&run);
  free(cal);
  lhd_study_free(&st);
  return exit_code;
}
