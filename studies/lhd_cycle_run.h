/* lhd_cycle_run.h - a whole load-haul-dump cycle in the time domain (docs/simulation.md,
 * "Cycles"): the phases of a cycle (lhd_cycle_file.h) run one after another as separate
 * simulator runs (lhd_simulate.h) on their own load case's model, each continuing the state
 * where the last one stopped, over ONE road along the path.
 *
 *  - Road: one spatial profile for the whole cycle, synthesized at the slowest moving phase's
 *    speed so that its wavenumber band reaches f_max there (faster phases see higher
 *    frequencies too), read at path distance x = x0_phase + v t; each phase's roughness is a
 *    factor sqrt(Gd / Gd_first) on it, ramped in over 2 m; obstacles are added per contact on
 *    their track at the contact's own path position, their edges are integration breakpoints
 *    and the maximum step is at most a passage time / 8 (lhd_road_events.h).
 *  - Continuity: the displacements about static equilibrium, the velocities and the series
 *    deflections carry over. At a load-case change the payload change is taken as
 *    quasi-static at the boundary: the displacement about the old static equilibrium becomes
 *    the displacement about the new one (the machine does not "fall" onto its new static
 *    deflection; loading happens over seconds, far slower than the tyre modes). The warm-up
 *    (road fade-in) precedes the first phase only.
 *  - Braking / traction (deceleration d, negative = traction): the machine decelerates, so the
 *    motion is described in a frame decelerating with it; every body carries its d'Alembert
 *    force, the road contacts the braking force -M d in proportion to their static loads, and
 *    the seat-pad output includes the frame's acceleration -d (absolute, as an accelerometer
 *    reads). The phase's speed stays the nominal one for the road and the slip dampers.
 *  - Bucket entry (force F): a rearward force F at the bucket point and a forward traction F at
 *    the contacts in proportion to their static loads: the machine stalls in the pile (no net
 *    force, a pitch moment).
 *  - Metrics: one ISO 2631-1 weighting filter per axis runs through the whole cycle; each
 *    phase's metrics are read at its end boundary and restarted (lhd_wbv_axis_restart_metrics),
 *    the cycle's are their combination (lhd_wbv_axis_metrics_combine). One ISO 2631-5 z filter
 *    runs through the cycle; a phase's dose is from the sixth-power peak sum between its
 *    boundaries.
 *  - Daily values: A(8) from the cycle's aw over `hours`, VDV(8) = VDV_cycle (t_d / T)^(1/4),
 *    Dzd = Dz_cycle (t_d / T)^(1/6), end-stop impacts per day = impacts t_d / T, Annex C risk.
 *  - Operating forces: one record over the whole cycle (period = the cycle's duration, the
 *    road's seed), read on the cycle's clock, so it runs on continuously across the phases;
 *    each phase scales it by its multipliers.
 */
#ifndef LHD_CYCLE_RUN_H
#define LHD_CYCLE_RUN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lhd_cycle_file.h"
#include "lhd_error.h"
#include "lhd_iso2631_5.h"
#include "lhd_profile.h"
#include "lhd_run.h"
#include "lhd_simulate.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"
#include "lhd_wbv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One output sample of a cycle: the simulator's sample with t_s on the cycle's clock. */
typedef int (*lhd_cycle_sample_fn)(size_t phase, const lhd_simulate_sample *sample, void *user);

typedef struct {
  int override_seed;           /* non-zero: seed instead of simulation.seed */
  uint64_t seed;
  const char *study_path;      /* for the bucket section's message; may be NULL */
  lhd_iso2631_5_person person; /* years = 0: LHD_ISO2631_5_PERSON_DEFAULT */
} lhd_cycle_run_options;

/* Metrics of one phase, or of the whole cycle. */
typedef struct {
  double start_s;              /* cycle time of the first sample, s */
  double duration_s;           /* samples / rate, s */
  size_t samples;
  double speed_m_s;            /* phase speed (cycle: path length / duration), m/s */
  double distance_m;           /* path covered, m */
  lhd_wbv_axis_metrics axis[LHD_WBV_AXES]; /* seat x, y (Wd), z (Wk) */
  size_t end_stop_impacts;
  double max_stop_force_N, max_travel_m;
  double min_tyre_load_N;      /* NaN without contacts */
  size_t lift_offs;
  size_t obstacles;            /* obstacles placed in the phase */
  size_t peaks;                /* ISO 2631-5 response peaks closed in the phase */
  double sum_peak6;            /* their sum A_i^6, (m/s^2)^6 */
  double dz_m_s2;              /* 1.07 sum_peak6^(1/6), m/s^2 */
  long steps, rhs_evals;       /* integrator statistics */
} lhd_cycle_part;

typedef struct {
  size_t n_phases;
  lhd_cycle_part *phases;      /* [n_phases], owned */
  lhd_cycle_part cycle;        /* combined */
  double vector_sum_m_s2;      /* of the cycle, seated-health k */
  lhd_wbv_exposure exposure;   /* A(8) and VDV(8) over the cycle's hours */
  lhd_iso2631_5_risk iso2631_5; /* Dzd over the hours, Sd, R, P */
  double impacts_per_day;      /* end-stop impacts per day */
  double cycles_per_day;       /* hours 3600 / T */
  double reference_speed_m_s;  /* the road profile's synthesis speed (0: no moving phase) */
  lhd_profile_info road;       /* the profile (has_road) */
  bool has_road;
  bool has_bucket;             /* some phase has bucket impacts (a bucket_force_N column) */
  double rate_hz;
  uint64_t seed;
} lhd_cycle_run_result;

/* Run cycle `cycle` of `study` with its simulation section `spec`, handing every sample to
 * sink (may be NULL; non-zero stops the run). control may be NULL (progress ~2 per simulated
 * second, the stop flag). result->has_bucket and the column layout (end-stops from spec,
 * contacts of the vehicle) are known before the first sample from lhd_cycle_run_has_bucket.
 * Errors: as lhd_simulate_run_execute ("cycle C, phase P: WHY (LHD_NAME)"), LHD_EINVAL for a
 * load case whose model has other DOFs than the first phase's. */
int lhd_cycle_run(const lhd_study *study, const lhd_simulation_spec *spec,
                  const lhd_cycle *cycle, const lhd_cycle_run_options *options,
                  const lhd_run_control *control, lhd_cycle_sample_fn sink, void *sink_user,
                  lhd_cycle_run_result *result, lhd_diag *diag);

/* Whether some phase has bucket impacts. */
bool lhd_cycle_run_has_bucket(const lhd_cycle *cycle);

void lhd_cycle_run_result_free(lhd_cycle_run_result *result);

#ifdef __cplusplus
}
#endif

#endif
