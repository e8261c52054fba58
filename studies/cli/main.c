/* lhdopt - command-line driver. A table of {name, fn, help} drives dispatch and usage. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "cli_threads.h"
#include "lhd_parallel.h"

typedef struct {
  const char *name;
  int (*fn)(int argc, char **argv);
  const char *help;
  int shares_work; /* runs on every rank of an MPI job and shares its evaluations (docs/mpi.md);
                      the other commands run on rank 0 alone */
} command;

static const command commands[] = {
    {"modes", lhd_cmd_modes, "natural and damped modes of a vehicle; export M, K, C", 0},
    {"response", lhd_cmd_response, "weighted seat vibration and A(8) over a study's ensemble", 0},
    {"simulate", lhd_cmd_simulate,
     "time-domain run (CVODE): rough road, bucket impacts, end-stops", 0},
    {"optimize", lhd_cmd_optimize, "NLopt search of seat, cab-mount and suspension parameters", 1},
    {"doe", lhd_cmd_doe, "design of experiments over the design variables, resumable", 1},
    {"sensitivity", lhd_cmd_sensitivity,
     "OAT sweeps, Morris effects and Sobol indices, resumable", 1},
    {"retrofit", lhd_cmd_retrofit, "best seat spring/damper (or catalogue seat) for a machine", 0},
    {"seattest", lhd_cmd_seattest,
     "laboratory seat test: SEAT on ISO 7096 inputs, damping test", 0},
    {"wbv", lhd_cmd_wbv, "ISO 2631-1 evaluation of a measured seat accelerometer log", 0},
    {"calibrate", lhd_cmd_calibrate, "fit named parameters to measured logs and numbers", 1},
    {"report", lhd_cmd_report, "an output folder as one HTML page with figures (PNG, SVG)", 0},
};

static void usage(FILE *out) {
  fputs("usage: lhdopt COMMAND [ARGS...]\n"
        "       lhdopt COMMAND --help\n"
        "       lhdopt --version\n\n"
        "Seat, cab-mount and axle-suspension vibration design for LHD loaders.\n\n"
        "commands:\n",
        out);
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    fprintf(out, "  %-12s %s\n", commands[i].name, commands[i].help);
}

/* Every path out of main goes through here: flush stdout and check it, so output lost to a
 * full disk, a closed pipe or /dev/full is an error (exit 1) and not a silent success. A
 * command's own failure status is kept; the message is printed either way, since a command
 * whose only problem was writing stdout (the JSON writers) fails without one. */
static int finish(int status) {
  errno = 0;
  int flush_failed = fflush(stdout) != 0;
  int err = errno;
  if (flush_failed || ferror(stdout)) {
    /* the error flag may stem from an earlier write whose errno is gone */
    fprintf(stderr, "lhdopt: cannot write standard output: %s\n",
            strerror(flush_failed && err ? err : EIO));
    return status != LHD_EXIT_OK ? status : LHD_EXIT_FAILURE;
  }
  return status;
}

static int run(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return LHD_EXIT_USAGE;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(stdout);
    return LHD_EXIT_OK;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("lhdopt %s\n", LHD_VERSION);
    return LHD_EXIT_OK;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
    if (strcmp(argv[1], commands[i].name)) continue;
    if (!commands[i].shares_work && lhd_parallel_rank() != 0) return LHD_EXIT_OK;
    return commands[i].fn(argc - 1, argv + 1);
  }
  fprintf(stderr, "lhdopt: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return LHD_EXIT_USAGE;
}

int main(int argc, char **argv) {
  cli_threads_single_blas(argv); /* one BLAS thread: lhdopt's own threads do the work */
  lhd_diag why;
  if (lhd_parallel_init(&argc, &argv, &why)) {
    fprintf(stderr, "lhdopt: %s\n", why.text);
    return LHD_EXIT_FAILURE;
  }
  /* rank 0 alone speaks for an MPI job; the others read the same inputs and fail the same
     way, so their messages would only repeat rank 0's */
  if (lhd_parallel_rank() != 0 && (!freopen("/dev/null", "w", stdout) ||
                                   !freopen("/dev/null", "w", stderr)))
    return lhd_parallel_finalize(LHD_EXIT_FAILURE);
  return lhd_parallel_finalize(finish(run(argc, argv)));
}
