/* lhd_cycle_file.h - the `cycles:` section of a study file (docs/simulation.md, "Cycles"): a
 * load-haul-dump working cycle as a sequence of phases (loading at the muck pile, loaded haul,
 * dump, empty return, shuttle reversals, braking), each with its load case, speed, road,
 * operating-force multipliers, discrete road obstacles, braking or traction pulses, bucket
 * entry forces and bucket loading impacts, that `lhdopt simulate` runs back to back.
 */
#ifndef LHD_CYCLE_FILE_H
#define LHD_CYCLE_FILE_H

#include <stdbool.h>
#include <stddef.h>

#include "lhd_error.h"
#include "lhd_road.h"
#include "lhd_road_events.h"
#include "lhd_simulate.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_CYCLE_SPEED_MAX_KMH 60.0 /* as scenarios: above this a speed is a typing error */

/* Obstacles of one kind in a phase. */
typedef struct {
  enum lhd_road_obstacle_shape shape;
  double height_m;             /* m, non-zero (negative: pothole) */
  double length_m;             /* m, > 0 */
  enum lhd_road_obstacle_track track;
  bool spaced;                 /* positions from a spacing distribution (else explicit `at`) */
  enum lhd_road_spacing spacing; /* with spaced */
  double mean_m;               /* mean spacing, m (with spaced) */
  double *at_m;                /* [n_at] explicit leading-edge positions from the phase's start,
                                  m, owned (without spaced) */
  size_t n_at;
} lhd_cycle_events;

/* A trapezoidal pulse: rise over rise_s, hold, fall over rise_s, ending at start + duration. */
typedef struct {
  double value;                /* braking: deceleration m/s^2 (negative: traction);
                                  bucket entry: rearward force at the bucket, N */
  double start_s;              /* from the phase's start, s */
  double duration_s;           /* > 0 */
  double rise_s;               /* 0 <= rise <= duration / 2 */
} lhd_cycle_pulse;

typedef struct {
  char name[LHD_NAME_MAX];
  double duration_s;           /* > 0 */
  size_t load_case;            /* index into the vehicle's load cases */
  double speed_m_s;            /* >= 0; 0 = standing */
  bool has_road;               /* the phase gives its own road */
  lhd_road road;               /* with has_road */
  char road_label[32];
  double force_scale[LHD_OPERATING_FORCES_MAX]; /* operating-force multipliers (1 unless set) */
  lhd_cycle_events *events;    /* [n_events], owned */
  size_t n_events;
  lhd_cycle_pulse *braking;    /* [n_braking], owned */
  size_t n_braking;
  lhd_cycle_pulse *bucket_entry; /* [n_bucket_entry], owned */
  size_t n_bucket_entry;
  bool has_bucket;             /* bucket loading impacts in this phase */
  lhd_simulation_spec bucket_spec; /* their keys as simulation.bucket reads them (only the
                                      bucket fields are used) */
} lhd_cycle_phase;

typedef struct {
  char name[LHD_NAME_MAX];
  double hours;                /* daily time spent cycling, h (0 < h <= 24) */
  bool has_road;
  lhd_road road;               /* the cycle's road (phases without a road of their own) */
  char road_label[32];
  lhd_cycle_phase *phases;     /* [n_phases], owned */
  size_t n_phases;
} lhd_cycle;

typedef struct {
  lhd_cycle *cycles;           /* [n_cycles], owned */
  size_t n_cycles;
} lhd_cycle_set;

/* Read the `cycles:` section of study file `path` (absent: no cycles) for the loaded `study`
 * (load cases, operating forces and scenario names resolved against it). Cycle names are
 * unique and differ from every scenario name; every moving phase needs a road (its own or the
 * cycle's). *out is zeroed first; on failure diag gets "FILE:LINE:COL: error: WHAT (key PATH)".
 * Errors: LHD_EIO, LHD_EPARSE, LHD_ENOMEM. */
int lhd_cycle_file_load(const char *path, const lhd_study *study, lhd_cycle_set *out,
                        lhd_diag *diag);

void lhd_cycle_set_free(lhd_cycle_set *set);

/* The cycle called name, or NULL. */
const lhd_cycle *lhd_cycle_find(const lhd_cycle_set *set, const char *name);

#ifdef __cplusplus
}
#endif

#endif
