#define _POSIX_C_SOURCE 200809L
#include "cli_util.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "lhd_atomic_file.h"
#include "lhd_csv.h"
#include "lhd_error.h"

void cli_error(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("lhdopt: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

int cli_is_help(const char *arg) { return !strcmp(arg, "--help") || !strcmp(arg, "-h"); }

const char *cli_option(int argc, char **argv, int *i, const char *name, int *missing) {
  size_t len = strlen(name);
  const char *arg = argv[*i];
  *missing = 0;
  if (strncmp(arg, name, len)) return NULL;
  if (arg[len] == '=') return arg + len + 1;
  if (arg[len] != '\0') return NULL;
  if (*i + 1 >= argc) {
    *missing = 1;
    return NULL;
  }
  return argv[++*i];
}

int cli_other_argument(const char *command, const char *arg, int missing, const char *usage,
                       const char **positional) {
  if (missing) {
    cli_error("%s: option %s needs a value", command, arg);
  } else if (arg[0] == '-' && arg[1]) {
    cli_error("%s: unknown option '%s'", command, arg);
    fputs(usage, stderr);
  } else if (*positional) {
    cli_error("%s: more than one input file given", command);
  } else {
    *positional = arg;
    return 0;
  }
  return 2;
}

int cli_parse_study_args(const char *command, int argc, char **argv, const char *usage,
                         int allow_seed, cli_study_args *out) {
  cli_study_args a = {NULL, NULL, 0, -1};
  for (int i = 1; i < argc; i++) {
    int missing = 0;
    const char *value;
    if (cli_is_help(argv[i])) {
      fputs(usage, stdout);
      return 0;
    } else if ((value = cli_option(argc, argv, &i, "--out", &missing))) {
      a.out_dir = value;
    } else if ((value = cli_option(argc, argv, &i, "--threads", &missing))) {
      if (cli_parse_long(value, 1, 1024, &a.threads)) {
        cli_error("%s: --threads needs a positive integer, found '%s'", command, value);
        return 2;
      }
    } else if (allow_seed && (value = cli_option(argc, argv, &i, "--seed", &missing))) {
      if (cli_parse_long(value, 0, 2147483647L, &a.seed)) {
        cli_error("%s: --seed needs a non-negative integer, found '%s'", command, value);
        return 2;
      }
    } else if (cli_other_argument(command, argv[i], missing, usage, &a.study_path)) {
      return 2;
    }
  }
  if (!a.study_path) {
    fputs(usage, stderr);
    return 2;
  }
  *out = a;
  return -1;
}

char *cli_join_path(char *buf, size_t size, const char *dir, const char *name) {
  if (snprintf(buf, size, "%s/%s", dir, name) >= (int)size) buf[size - 1] = '\0';
  return buf;
}

const char *cli_resolve_input(const char *path, char *buf, size_t size) {
  if (access(path, R_OK) == 0 || strchr(path, '/')) return path;
  static const char *const dirs[] = {LHD_DATA_DIR, LHD_DATA_DIR "/vehicles",
                                     LHD_SOURCE_DIR "/studies", LHD_SOURCE_DIR "/studies/vehicles"};
  for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
    cli_join_path(buf, size, dirs[i], path);
    if (access(buf, R_OK) == 0) return buf;
  }
  return path;
}

int cli_parse_long(const char *text, long min, long max, long *out) {
  char *end;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (end == text || *end || errno || v < min || v > max) return -1;
  *out = v;
  return 0;
}

int cli_parse_double(const char *text, double *out) {
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end || errno || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

int cli_write_matrix_csv(const char *path, const double *a, size_t rows, size_t cols) {
  lhd_atomic_file *file;
  int status = lhd_atomic_file_open(path, &file);
  if (status) return status;
  FILE *out = lhd_atomic_file_stream(file);
  for (size_t i = 0; i < rows; i++) {
    for (size_t j = 0; j < cols; j++) lhd_csv_number(out, a[i + rows * j], j == 0);
    fputc('\n', out);
  }
  return lhd_atomic_file_commit(file);
}

static double monotonic_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_start(cli_progress *p) {
  p->tty = isatty(STDERR_FILENO);
  p->interval_s = CLI_PROGRESS_INTERVAL_S;
  const char *env = getenv("LHDOPT_PROGRESS_INTERVAL");
  double v;
  if (env && *env && !cli_parse_double(env, &v) && v >= 0.0) p->interval_s = v;
  p->tty_delay_s = 0.0;
  p->started_s = p->last_s = monotonic_s();
  p->drawn = 0;
}

double cli_progress_elapsed(const cli_progress *p) { return monotonic_s() - p->started_s; }

void cli_progress_update(cli_progress *p, const char *fmt, ...) {
  double now = monotonic_s();
  if (p->tty ? now - p->started_s < p->tty_delay_s : now - p->last_s < p->interval_s) return;
  va_list ap;
  va_start(ap, fmt);
  fputs(p->tty ? "\rlhdopt: " : "lhdopt: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputs(p->tty ? "   " : "\n", stderr); /* the spaces clear a longer previous line */
  va_end(ap);
  fflush(stderr);
  if (p->tty) p->drawn = 1;
  else p->last_s = now;
}

void cli_progress_end(cli_progress *p) {
  if (p->drawn) fputc('\n', stderr);
  p->drawn = 0;
}

int cli_stage_file(lhd_output_dir *od, const char *command, const char *name, cli_writer_fn write,
                   const void *ctx) {
  char path[4096];
  lhd_atomic_file *file;
  int status = lhd_output_dir_path(od, name, path, sizeof path);
  if (!status) status = lhd_atomic_file_open(path, &file);
  if (!status) status = lhd_atomic_file_finish(file, write(lhd_atomic_file_stream(file), ctx));
  if (status)
    cli_error("%s: cannot write %s/%s: %s", command, lhd_output_dir_target(od), name,
              lhd_atomic_file_strerror(status, errno));
  return status;
}

int cli_stage_stream(lhd_output_dir *od, const char *command, const char *name,
                     lhd_atomic_file **out) {
  char path[4096];
  int status = lhd_output_dir_path(od, name, path, sizeof path);
  if (!status) status = lhd_atomic_file_open(path, out);
  if (status)
    cli_error("%s: cannot write %s/%s: %s", command, lhd_output_dir_target(od), name,
              lhd_atomic_file_strerror(status, errno));
  return status;
}

int cli_settings_add(cli_settings *settings, const char *command, const char *arg) {
  const char *eq = strchr(arg, '=');
  double value;
  if (!eq || eq == arg || cli_parse_double(eq + 1, &value)) {
    cli_error("%s: --set wants NAME=VALUE with a finite number, not '%s'", command, arg);
    return 2;
  }
  if (settings->n == CLI_SETTINGS_MAX) {
    cli_error("%s: at most %d --set options", command, CLI_SETTINGS_MAX);
    return 2;
  }
  settings->arg[settings->n++] = arg;
  return 0;
}

int cli_settings_apply(const cli_settings *settings, const char *command, lhd_vehicle *vehicle) {
  for (size_t i = 0; i < settings->n; i++) {
    const char *arg = settings->arg[i], *eq = strchr(arg, '=');
    char name[2 * LHD_NAME_MAX];
    double value = 0.0;
    snprintf(name, sizeof name, "%.*s", (int)(eq - arg), arg);
    cli_parse_double(eq + 1, &value); /* checked by cli_settings_add */
    int status = lhd_vehicle_param_release(vehicle, name);
    if (status >= 0) status = lhd_vehicle_param_set(vehicle, name, value);
    if (!status) status = lhd_vehicle_param_set_source(vehicle, name, "--set on the command line");
    if (status) {
      cli_error("%s: --set %s: %s", command, arg,
                status == LHD_ENOTFOUND ? "the vehicle has no such parameter"
                : status == LHD_EINVAL  ? "value not allowed for this parameter"
                                        : lhd_strerror(status));
      return 1;
    }
  }
  return 0;
}
