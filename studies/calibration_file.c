#include "lhd_calibration_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_variable_impl.h"
#include "lhd_accel_csv.h"
#include "lhd_wbv.h"
#include "lhd_weighting.h"
#include "yaml_reader_impl.h"

#define CHUNK 4096

/* An axis mapping {x: A, y: B, z: C} (any subset) into out[3]; given[] marks the keys present. */
static int parse_axes_numbers(lhd_yaml_reader *r, const lhd_yaml_cursor *c, int positive,
                              double out[3], int given[3]) {
  static const char *const keys[] = {"x", "y", "z", NULL};
  int status = lhd_yaml_expect_mapping(r, c, keys);
  for (int j = 0; j < 3 && !status; j++) {
    lhd_yaml_cursor v;
    status = lhd_yaml_child(r, c, keys[j], false, &v);
    given[j] = !status && v.node;
    if (given[j])
      status = positive ? lhd_yaml_positive(r, &v, &out[j]) : lhd_yaml_nonnegative(r, &v, &out[j]);
  }
  return status;
}

/* Read the log, check that it supports every band and keep its band powers. */
static int read_log(lhd_yaml_reader *r, const lhd_yaml_cursor *at, lhd_calibration_target *t) {
  double min_rate = lhd_weighting_min_rate(LHD_WEIGHTING_WK);
  lhd_accel_csv_options ropt = {0.0, min_rate};
  lhd_accel_csv *reader = NULL;
  lhd_diag csv = {0};
  double *x[3] = {NULL, NULL, NULL};
  size_t cap = 0, n = 0;
  int status = lhd_accel_csv_open(t->log_path, &ropt, &reader, &csv);
  while (!status) {
    if (n + CHUNK > cap) {
      cap = cap ? 2 * cap : 65536;
      for (int j = 0; j < 3 && !status; j++) {
        double *p = realloc(x[j], cap * sizeof *p);
        if (!p) status = LHD_ENOMEM;
        else x[j] = p;
      }
      if (status) break;
    }
    size_t got = 0;
    status = lhd_accel_csv_read(reader, x[0] + n, x[1] + n, x[2] + n, CHUNK, &got, &csv);
    if (status || got == 0) break;
    n += got;
  }
  if (status == LHD_ENOMEM) {
    lhd_accel_csv_close(reader);
    for (int j = 0; j < 3; j++) free(x[j]);
    r->failed = true;
    lhd_diag_set(r->diag, "out of memory reading %s", t->log_path);
    return LHD_ENOMEM;
  }
  if (status) { /* the log's own problem at its own line and column */
    if (status == LHD_EIO || !csv.line)
      status = lhd_yaml_error(r, at, "cannot use log '%s': %s", t->log_path, csv.text);
    else {
      r->failed = true;
      if (r->diag) *r->diag = csv;
      status = LHD_EPARSE;
    }
  }
  if (!status) {
    t->rate_hz = lhd_accel_csv_rate(reader);
    t->samples = n;
    t->duration_s = (double)n / t->rate_hz;
    t->effective_s = lhd_octave_effective_duration(n, t->rate_hz);
  }
  for (size_t b = 0; b < t->n_bands && !status; b++) {
    lhd_diag why = {0};
    if (n < 2 || lhd_octave_band_supported(&t->bands[b], t->rate_hz, n, &why))
      status = lhd_yaml_error(r, at, "log '%s' (%zu samples at %.6g Hz) cannot support the "
                              "bands asked for: %s", t->log_path, n, t->rate_hz,
                              n < 2 ? "it has fewer than 2 samples" : why.text);
  }
  for (int j = 0; j < 3 && !status; j++) {
    int s = lhd_octave_bands_signal(x[j], n, t->rate_hz, t->bands, t->n_bands, 0, t->power[j],
                                    NULL, NULL);
    if (s) status = lhd_yaml_error(r, at, "log '%s': %s", t->log_path, lhd_strerror(s));
  }
  /* an axis is compared when every one of its bands holds power */
  for (int j = 0; j < 3 && !status; j++)
    for (size_t b = 0; b < t->n_bands && t->axis_used[j]; b++)
      if (!(t->power[j][b] > 0)) t->axis_used[j] = 0;
  lhd_accel_csv_close(reader);
  for (int j = 0; j < 3; j++) free(x[j]);
  return status;
}

/* The directory part of path ("." when none) into dir[size]. */
static void directory_of(const char *path, char *dir, size_t size) {
  const char *slash = strrchr(path, '/');
  if (!slash) snprintf(dir, size, ".");
  else snprintf(dir, size, "%.*s", (int)(slash - path), path);
}

static int parse_target(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *study_path,
                        const lhd_study *st, lhd_calibration_target *t) {
  static const char *const keys[] = {"scenario", "log", "point", "bands", "axes", "aw", "sd",
                                     "source", NULL};
  lhd_yaml_cursor v, log, aw, sd;
  char name[LHD_NAME_MAX];
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "scenario", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, name, sizeof name);
  size_t s = 0;
  while (!status && s < st->ensemble.n_scenarios && strcmp(st->ensemble.scenarios[s].name, name))
    s++;
  if (!status && s == st->ensemble.n_scenarios)
    status = lhd_yaml_error(r, &v, "the study has no scenario '%s'", name);
  t->scenario = s;
  t->point_body = -1;
  if (!status) status = lhd_yaml_child(r, c, "log", false, &log);
  if (!status) status = lhd_yaml_child(r, c, "aw", false, &aw);
  if (!status) status = lhd_yaml_child(r, c, "sd", false, &sd);
  if (!status && !!log.node == !!aw.node)
    status = lhd_yaml_error(r, c, "a target gives either a log or aw (with sd)");
  if (!status && aw.node && !sd.node)
    status = lhd_yaml_error(r, &aw, "aw needs its standard deviations sd");
  if (!status && log.node && sd.node)
    status = lhd_yaml_error(r, &sd, "sd goes with aw; a log's uncertainty follows from its "
                            "duration");
  if (!status) status = lhd_yaml_child(r, c, "point", false, &v);
  if (!status && v.node) {
    static const char *const pkeys[] = {"body", "point", NULL};
    lhd_yaml_cursor b, p;
    status = lhd_yaml_expect_mapping(r, &v, pkeys);
    if (!status) status = lhd_yaml_child(r, &v, "body", true, &b);
    if (!status) status = lhd_yaml_string(r, &b, name, sizeof name);
    if (!status && (t->point_body = lhd_vehicle_body_index(&st->vehicle, name)) < 0)
      status = lhd_yaml_error(r, &b, "vehicle %s has no body '%s'", st->vehicle.name, name);
    if (!status) status = lhd_yaml_child(r, &v, "point", true, &p);
    if (!status) status = lhd_yaml_vector3(r, &p, t->point_m);
  }
  if (!status && aw.node) {
    int given[3], sd_given[3];
    t->kind = LHD_CALIBRATION_AW;
    status = parse_axes_numbers(r, &aw, 0, t->aw_m_s2, given);
    if (!status) status = parse_axes_numbers(r, &sd, 1, t->sd_m_s2, sd_given);
    for (int j = 0; j < 3 && !status; j++) {
      if (given[j] != sd_given[j])
        status = lhd_yaml_error(r, given[j] ? &sd : &aw,
                                "aw and sd must give the same axes (axis %c)", "xyz"[j]);
      t->axis_used[j] = given[j];
    }
    if (!status && !given[0] && !given[1] && !given[2])
      status = lhd_yaml_error(r, &aw, "give at least one axis x, y or z");
    return status;
  }
  if (status) return status;
  t->kind = LHD_CALIBRATION_LOG;
  double limits[2] = {0.5, 80.0};
  status = lhd_yaml_child(r, c, "bands", false, &v);
  if (!status && v.node) {
    size_t n = 0;
    status = lhd_yaml_expect_sequence(r, &v, &n);
    if (!status && n != 2) status = lhd_yaml_error(r, &v, "bands is [LOWEST, HIGHEST] in Hz");
    for (size_t k = 0; k < 2 && !status; k++) {
      lhd_yaml_cursor item;
      status = lhd_yaml_item(r, &v, k, &item);
      if (!status) status = lhd_yaml_positive(r, &item, &limits[k]);
    }
    if (!status && !(limits[0] <= limits[1]))
      status = lhd_yaml_error(r, &v, "bands: the lowest band %g Hz is above the highest %g Hz",
                              limits[0], limits[1]);
  }
  if (!status && lhd_octave_bands_between(limits[0], limits[1], t->bands, LHD_OCTAVE_BANDS_MAX,
                                          &t->n_bands))
    status = lhd_yaml_error(r, &v, "bands: more than %d bands", LHD_OCTAVE_BANDS_MAX);
  for (int j = 0; j < 3; j++) t->axis_used[j] = 1;
  if (!status) status = lhd_yaml_child(r, c, "axes", false, &v);
  if (!status && v.node) {
    size_t n = 0;
    status = lhd_yaml_expect_sequence(r, &v, &n);
    for (int j = 0; j < 3; j++) t->axis_used[j] = 0;
    for (size_t k = 0; k < n && !status; k++) {
      lhd_yaml_cursor item;
      char axis[4];
      status = lhd_yaml_item(r, &v, k, &item);
      if (!status) status = lhd_yaml_string(r, &item, axis, sizeof axis);
      if (!status && strcmp(axis, "x") && strcmp(axis, "y") && strcmp(axis, "z"))
        status = lhd_yaml_error(r, &item, "an axis is x, y or z, found '%s'", axis);
      if (!status) t->axis_used[axis[0] - 'x'] = 1;
    }
  }
  char rel[4096], dir[4096];
  if (!status) status = lhd_yaml_string(r, &log, rel, sizeof rel);
  if (!status) {
    directory_of(study_path, dir, sizeof dir);
    int len = rel[0] == '/' ? snprintf(t->log_path, sizeof t->log_path, "%s", rel)
                            : snprintf(t->log_path, sizeof t->log_path, "%s/%s", dir, rel);
    if (len < 0 || (size_t)len >= sizeof t->log_path)
      status = lhd_yaml_error(r, &log, "log path too long");
  }
  if (!status) status = read_log(r, &log, t);
  if (!status && !t->axis_used[0] && !t->axis_used[1] && !t->axis_used[2])
    status = lhd_yaml_error(r, &log, "log '%s' has no axis with power in every band",
                            t->log_path);
  return status;
}

int lhd_calibration_file_load(const char *path, const lhd_study *st, lhd_calibration *out,
                              lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!path || !st || !out) return LHD_EINVAL;
  static const char *const keys[] = {"parameters", "targets", "starts", "seed",
                                     "max_iterations", "source", NULL};
  lhd_calibration *c = calloc(1, sizeof *c);
  if (!c) return LHD_ENOMEM;
  lhd_design_problem_init(&c->problem, &st->vehicle, &st->ensemble);
  c->problem.n_objectives = 1;
  lhd_yaml_reader r;
  lhd_yaml_cursor root, sec, v;
  size_t n = 0;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_child(&r, &root, "calibration", true, &sec);
  if (!status) status = lhd_yaml_expect_mapping(&r, &sec, keys);
  if (!status) status = lhd_yaml_child(&r, &sec, "parameters", true, &v);
  if (!status) status = lhd_yaml_expect_sequence(&r, &v, &n);
  if (!status && (n == 0 || n > LHD_OPT_MAX_VARIABLES))
    status = lhd_yaml_error(&r, &v, "give 1 to %d parameters", LHD_OPT_MAX_VARIABLES);
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(&r, &v, i, &item);
    if (!status)
      status = lhd_yaml_design_variable(&r, &item, &st->vehicle, &st->ensemble,
                                        &c->problem.vars[i]);
    for (size_t j = 0; j < i && !status; j++)
      if (!strcmp(c->problem.vars[i].param, c->problem.vars[j].param))
        status = lhd_yaml_error(&r, &item, "parameter '%s' given twice", c->problem.vars[i].param);
  }
  c->problem.n_vars = n;
  if (!status) status = lhd_yaml_child(&r, &sec, "targets", true, &v);
  if (!status) status = lhd_yaml_expect_sequence(&r, &v, &n);
  if (!status && (n == 0 || n > LHD_CALIBRATION_MAX_TARGETS))
    status = lhd_yaml_error(&r, &v, "give 1 to %d targets", LHD_CALIBRATION_MAX_TARGETS);
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(&r, &v, i, &item);
    if (!status) status = parse_target(&r, &item, path, st, &c->targets[i]);
  }
  c->n_targets = n;
  double starts = 3, seed = 1, iterations = 50;
  if (!status) status = lhd_yaml_opt_integer(&r, &sec, "starts", 1, 1000, "1 to 1000", &starts);
  if (!status)
    status = lhd_yaml_opt_integer(&r, &sec, "seed", 0, 9007199254740992.0, "0 to 2^53", &seed);
  if (!status)
    status = lhd_yaml_opt_integer(&r, &sec, "max_iterations", 1, 10000, "1 to 10000", &iterations);
  lhd_yaml_reader_close(&r);
  c->starts = (size_t)starts;
  c->seed = (unsigned long)seed;
  c->max_iterations = (size_t)iterations;
  if (!status) {
    lhd_design_problem_name_columns(&c->problem);
    *out = *c;
  }
  free(c);
  return status;
}
