/* cli_util.h - small helpers shared by the lhdopt commands. */
#ifndef LHD_CLI_UTIL_H
#define LHD_CLI_UTIL_H

#include <stddef.h>
#include <stdio.h>

#include "lhd_atomic_file.h"
#include "lhd_output_dir.h"
#include "lhd_vehicle.h"

/* Print "lhdopt: MESSAGE\n" to stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* True when argv[i] is --help or -h. */
int cli_is_help(const char *arg);

/* The value of option `name` at argv[*i] ("--name VALUE" or "--name=VALUE"); advances *i past
 * the value. Returns NULL when argv[*i] is not that option; sets *missing when the value is
 * absent. */
const char *cli_option(int argc, char **argv, int *i, const char *name, int *missing);

/* The fallback branch of every command's option loop: argv[i] is not a known option. Reports a
 * missing option value, an unknown option (with the usage text) or a second positional
 * argument; otherwise stores the positional argument in *positional. Returns 0, or the usage
 * exit status 2 after printing the error. */
int cli_other_argument(const char *command, const char *arg, int missing, const char *usage,
                       const char **positional);

/* The arguments every study command takes: STUDY.yaml [--out DIR] [--threads N] and, when
 * allow_seed is set, [--seed S]. */
typedef struct {
  const char *study_path;
  const char *out_dir;  /* NULL when not given */
  long threads;         /* 0 when not given */
  long seed;            /* -1 when not given */
} cli_study_args;

/* Parse them. Returns -1 to go on, or the exit status to return (0 after --help, 2 on a
 * usage error, reported). */
int cli_parse_study_args(const char *command, int argc, char **argv, const char *usage,
                         int allow_seed, cli_study_args *out);

/* Resolve an input file: `path` itself when it exists, otherwise a bundled file of that name
 * (installed data directory, then the source tree's studies/ and studies/vehicles/). Writes the
 * chosen path into buf and returns buf, or returns `path` unchanged when nothing matches (so the
 * caller's error names what the user typed). */
const char *cli_resolve_input(const char *path, char *buf, size_t size);

/* Parse a positive integer / finite double option value; 0 ok, -1 invalid. */
int cli_parse_long(const char *text, long min, long max, long *out);
int cli_parse_double(const char *text, double *out);

/* Write a dense column-major rows x cols matrix as CSV (no header) to `path`, atomically.
 * Returns 0 or a negative LHD_E* code. */
int cli_write_matrix_csv(const char *path, const double *a, size_t rows, size_t cols);

/* Write file NAME of the staged output folder od with write(out, ctx) (atomically; the folder
 * is committed later). Reports its own error: "lhdopt: COMMAND: cannot write DIR/NAME: ...".
 * Returns 0 or the status. */
typedef int (*cli_writer_fn)(FILE *out, const void *ctx);
int cli_stage_file(lhd_output_dir *od, const char *command, const char *name, cli_writer_fn write,
                   const void *ctx);

/* Open file NAME of the staged output folder od for writing while a run goes on (a time
 * series); commit or abort it with lhd_atomic_file_commit / _abort before the folder. Reports
 * its own error as cli_stage_file. Returns 0 or the status. */
int cli_stage_stream(lhd_output_dir *od, const char *command, const char *name,
                     lhd_atomic_file **out);

/* Named parameters set on the command line: --set NAME=VALUE, repeatable, applied to the
 * loaded vehicle (lhd_vehicle_param_set: "seat.kz=6000", "cab_mount.cz=1500"; a stiffness or
 * damping on a rigid direction releases it, as a design variable does). So one design of a
 * Pareto front can be checked in modes, response or simulate without editing the file. */
#define CLI_SETTINGS_MAX 32
typedef struct {
  const char *arg[CLI_SETTINGS_MAX]; /* "NAME=VALUE", as given */
  size_t n;
} cli_settings;

/* Record one --set argument. Returns 0, or the usage exit status 2 after reporting it. */
int cli_settings_add(cli_settings *settings, const char *command, const char *arg);

/* Apply every setting to vehicle; each changed value's source says it came from --set.
 * Returns 0, or 1 after reporting "COMMAND: --set NAME=VALUE: why". */
int cli_settings_apply(const cli_settings *settings, const char *command, lhd_vehicle *vehicle);

/* Join directory and file name into buf; returns buf. */
char *cli_join_path(char *buf, size_t size, const char *dir, const char *name);

/* Progress of a long run, on stderr.
 * - stderr is a terminal: a live line "\rlhdopt: MESSAGE" redrawn in place on every update
 *   (after tty_delay_s, 0 by default), ended by cli_progress_end with a newline.
 * - otherwise (a log file, a pipe): a plain line "lhdopt: MESSAGE\n" at most every interval_s,
 *   the first one interval_s after the start, so a short run logs nothing and a long one is
 *   never silent. interval_s is CLI_PROGRESS_INTERVAL_S, or the environment variable
 *   LHDOPT_PROGRESS_INTERVAL (seconds >= 0; 0 prints every update, for tests).
 * Usage: cli_progress p; cli_progress_start(&p); ... cli_progress_update(&p, "simulate: %.1f s",
 * t); ... cli_progress_end(&p). Updates are cheap when nothing is printed (one clock read,
 * the message is not formatted), so a caller may update often. Not thread-safe: serialize
 * the updates (e.g. inside an omp critical section). */
#define CLI_PROGRESS_INTERVAL_S 10.0

typedef struct {
  int tty;            /* stderr is a terminal: live line */
  double interval_s;  /* least time between plain lines, s */
  double tty_delay_s; /* no live line before this time after the start, s */
  double started_s;   /* monotonic clock at the start, s */
  double last_s;      /* when the last plain line was printed (or the start), s */
  int drawn;          /* a live line is on screen */
} cli_progress;

void cli_progress_start(cli_progress *p);

/* Seconds since cli_progress_start. */
double cli_progress_elapsed(const cli_progress *p);

/* Show MESSAGE (printf format, no newline, no "lhdopt: ") if it is due. */
void cli_progress_update(cli_progress *p, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* End the live line (newline) if one was drawn; no-op otherwise. Call before other stderr
 * output, and at the end of the run. */
void cli_progress_end(cli_progress *p);

#endif
