/* lhd_simulate_run.h - the simulate runner: the time-domain run (SUNDIALS CVODE) of one
 * scenario of a study, set up the way `lhdopt simulate` runs it (docs/simulation.md).
 *
 * The set-up (lhd_simulate_run_prepare) assembles the model of the scenario's load case,
 * synthesizes the ISO 8608 road profile for the scenario's road and speed over the warm-up and
 * the run (seeded, band and amplitudes from the simulation section), resolves the bucket
 * loading impacts (when the section has a bucket with passes), takes the maximum step from the
 * profile's highest frequency (1 / f_max: one step per shortest wavelength) unless the section
 * sets one, and configures end-stops, friction, tyre lift-off, tolerances and the operating
 * forces (their phases from the same seed, scaled by the scenario). The run
 * (lhd_simulate_run_execute) integrates it, hands every 500 Hz (or simulation.rate) output
 * sample to the caller's sink as it is computed - nothing is stored, so the memory does not
 * grow with the duration - and evaluates the seat-pad acceleration like a measured log
 * (ISO 2631-1 seated health: x, y Wd, z Wk; r.m.s., peak, crest factor, VDV, MTVV), with the
 * daily exposure A(8) and VDV(8) the scenario's hours would give if they were all like the run,
 * and the ISO 2631-5:2018 spinal dose of the seat z acceleration (Dz of the run, its daily dose
 * over the scenario's hours and the Annex C risk for the options' person; lhd_iso2631_5.h).
 *
 * Two steps, so that a caller can write what depends on the set-up (a CSV header naming the
 * end-stops and tyres) before the samples arrive. The results do not depend on the thread count
 * (the run is serial) and are bit-identical for the same inputs and seed.
 */
#ifndef LHD_SIMULATE_RUN_H
#define LHD_SIMULATE_RUN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lhd_error.h"
#include "lhd_iso2631_5.h"
#include "lhd_model.h"
#include "lhd_profile.h"
#include "lhd_run.h"
#include "lhd_simulate.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"
#include "lhd_wbv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The scenario called `name` of the study: its index into study->ensemble.scenarios in *index.
 * Errors: LHD_EINVAL (NULL), LHD_ENOTFOUND (no such scenario; diag: "study S has no scenario
 * 'X'; it has: A B C", truncated to LHD_DIAG_TEXT_MAX for very many scenarios). */
int lhd_simulate_run_find_scenario(const lhd_study *study, const char *name, size_t *index,
                                   lhd_diag *diag);

typedef struct {
  size_t scenario;         /* index into study->ensemble.scenarios */
  double duration_s;       /* simulated time after the warm-up, s; 0: the section's duration */
  int override_seed;       /* non-zero: use seed instead of the section's seed */
  uint64_t seed;           /* road and operating-force seed */
  const char *study_path;  /* the file study and spec were read from, named in the message
                              about an incomplete simulation.bucket; may be NULL */
  lhd_iso2631_5_person person; /* ISO 2631-5 Annex C inputs; years = 0 means
                                  LHD_ISO2631_5_PERSON_DEFAULT */
} lhd_simulate_run_options;

struct lhd_simulate_run_state; /* the simulator and the road profile (internal) */

/* A prepared run: what the writers need besides the results. */
typedef struct {
  const lhd_study *study;          /* the inputs (not owned; they must outlive the set-up) */
  const lhd_simulation_spec *spec;
  const lhd_scenario *scenario;    /* the scenario run, in study->ensemble */
  double duration_s;               /* simulated time after the warm-up, s */
  uint64_t seed;                   /* road and operating-force seed used */
  lhd_model model;                 /* the scenario's load case, assembled (contacts, static
                                      tyre loads N) */
  bool has_road;                   /* the model has road contacts: a synthesized road */
  lhd_profile_config road_config;  /* the road synthesis asked for (when has_road) */
  lhd_profile_info road;           /* the road synthesized (when has_road): band cycles/m and
                                      Hz, grid points and spacing m */
  bool has_bucket;                 /* bucket loading impacts are applied */
  lhd_simulate_bucket bucket;      /* them, the load case's payload defaults filled in */
  double bucket_impulse_N_s;       /* one pass's impulse m sqrt(2 g h), N s (has_bucket) */
  double bucket_peak_N;            /* its half-sine peak, N (has_bucket) */
  lhd_iso2631_5_person person;     /* the Annex C inputs used (defaults filled in) */
  lhd_simulate_config config;      /* what the simulator runs: duration s, rate Hz, warm-up s,
                                      maximum step s, end-stops (config.end_stops[e]), friction,
                                      tyre lift-off, speed m/s, force seed and scale, rtol and
                                      atol (the defaults filled in); its callbacks are the
                                      runner's */
  struct lhd_simulate_run_state *state;
} lhd_simulate_run_setup;

/* Set up the run of scenario options->scenario of `study` with its simulation section `spec`
 * (lhd_simulation_file_load of the same file). Synthesizes the road (memory 32 bytes per grid
 * point, lhd_profile.h) and the operating forces (lhd_simulate_create). options may not be
 * NULL. On success *out holds the run; free it with lhd_simulate_run_setup_free.
 * Errors (diag gets the message a user sees, without the command's name):
 *  - LHD_EINVAL (NULL, scenario out of range) and the assembly's errors: "VEHICLE, load case
 *    L: WHY (message of the status)";
 *  - LHD_EPARSE: the simulation.bucket section lacks a point or mass and no load case has a
 *    payload; diag is a complete file message "PATH: error: simulation.bucket: ...";
 *  - the road synthesis' errors: "cannot synthesize the road profile: MESSAGE" (LHD_ERANGE
 *    adds the advice to shorten the duration or lower simulation.road.f_max);
 *  - lhd_simulate_create's errors: "WHY (LHD_NAME)";
 *  - LHD_ENOMEM ("out of memory"). */
int lhd_simulate_run_prepare(const lhd_study *study, const lhd_simulation_spec *spec,
                             const lhd_simulate_run_options *options,
                             lhd_simulate_run_setup *out, lhd_diag *diag);

/* Free a set-up and zero it; NULL is a no-op. */
void lhd_simulate_run_setup_free(lhd_simulate_run_setup *setup);

typedef struct {
  lhd_simulate_result sim;     /* seat-pad metrics per axis (m/s^2, VDV m/s^1.75), samples,
                                  end-stop impacts, largest stop force N and travel m, smallest
                                  tyre load N (its contact and time s), lift-offs, integrator
                                  statistics; sim.stop_impacts points to stop_impacts */
  size_t *stop_impacts;        /* [config.n_end_stops] impacts of each end-stop, owned */
  double vector_sum_m_s2;      /* sqrt(sum (k_j aw_j)^2) of the run, seated-health k */
  lhd_wbv_exposure exposure;   /* A(8) m/s^2 and VDV(8) m/s^1.75 if the scenario's hours
                                  were all like this run */
  lhd_iso2631_5_dose dose_z;   /* ISO 2631-5 dose of the run's seat z acceleration (gravity
                                  excluded, so without the conditioning high-pass): Dz m/s^2,
                                  peaks, t_m s */
  lhd_iso2631_5_risk iso2631_5; /* its daily dose Dzd m/s^2 over the scenario's hours, Sd MPa,
                                   R and P (setup->person) */
} lhd_simulate_run_result;

/* Run a prepared set-up once. Every output sample goes to `sink` (may be NULL) while the run
 * goes on; a sink returning non-zero stops the run (LHD_EINTERRUPTED). control may be NULL:
 * its progress gets about two messages per simulated second ("12.5 / 60.0 s ( 21 %)"), its
 * stop flag is read at every sample; threads is not used.
 * Errors (diag: "scenario S: WHY (LHD_NAME)", WHY the simulator's reason - "CVODE failed at
 * t = ... s: CV_...", "stopped by the caller at t = ... s" for the sink or the stop flag):
 * LHD_EINVAL (NULL setup or out), LHD_EINTEGRATOR, LHD_ENUMERIC, LHD_EINTERRUPTED, LHD_ENOMEM;
 * the exposure's errors ("exposure: MESSAGE"); LHD_ERANGE from the ISO 2631-5 dose (an output
 * rate below LHD_ISO2631_5_MIN_RATE_HZ, "ISO 2631-5: ...") or Annex C (the career runs past the
 * model's ages). On failure out->sim still tells how far the
 * run got (samples delivered, fail time and CVODE flag) and out holds no allocation. */
int lhd_simulate_run_execute(lhd_simulate_run_setup *setup, const lhd_run_control *control,
                             lhd_simulate_sample_fn sink, void *sink_user,
                             lhd_simulate_run_result *out, lhd_diag *diag);

/* Free a result and zero it; NULL is a no-op. */
void lhd_simulate_run_result_free(lhd_simulate_run_result *result);

#ifdef __cplusplus
}
#endif

#endif
