/* cmd_simulate_cycle.h - `lhdopt simulate STUDY --scenario CYCLE` (or --cycle CYCLE): a whole
 * working cycle of the study's `cycles:` section (docs/simulation.md, "Cycles"). */
#ifndef LHD_CMD_SIMULATE_CYCLE_H
#define LHD_CMD_SIMULATE_CYCLE_H

#include <stdint.h>

#include "cli_util.h"
#include "lhd_iso2631_5.h"

typedef struct {
  const char *study_path;      /* as given (bundled names resolved here) */
  const char *cycle;           /* the cycle's name */
  const char *out_dir;         /* NULL: summary only */
  int seed_given;
  uint64_t seed;
  const cli_settings *settings; /* --set NAME=VALUE */
  lhd_iso2631_5_person person;
} cycle_cli_options;

/* Whether study file `path` (resolved) has a cycle called `name`: 1 yes, 0 no (also when the
 * study itself does not load: the scenario path reports that), -1 when its cycles section is
 * bad (the message is printed). `names` (may be NULL) gets the study's cycle names, each after
 * a space ("" for none), cut to `size`, for a message naming what the study has. */
int cli_study_has_cycle(const char *path, const char *name, char *names, size_t size);

/* Run the cycle and write DIR/timeseries.csv, phases.csv and metrics.json atomically; print the
 * summary. Returns the exit status; prints its own errors. */
int cli_simulate_cycle(const cycle_cli_options *options);

#endif
