/* lhd_response_run.h - the response runner: the stationary random response of a study's vehicle
 * over its ensemble of scenarios, with everything `lhdopt response` reports
 * (docs/study-format.md).
 *
 * The run evaluates the ensemble (lhd_ensemble_evaluate: per scenario the ISO 2631-1 weighted
 * seat r.m.s. x, y Wd, z Wk, the r.m.s. of every constraint output, and the daily exposure),
 * then, when asked:
 *  - the seat acceleration PSDs of every scenario that succeeded, unweighted and weighted, on a
 *    fixed log grid of 0.1-100 Hz with 50 points per decade (lhd_response_psd, the frequency
 *    path, whatever the method);
 *  - the acceleration of every body's CG (the scenario's payload merged in, as the model
 *    assembles it) and of the seat pad (lhd_body_response.h): weighted r.m.s. by the covariance
 *    path, unweighted r.m.s. in the 0.4-100 Hz band from the PSD (50 points per decade).
 * When the vehicle's seat has a base point (seat.base) the run also gives the seat's
 * transmission on the machine (lhd_seat_transmission.h, by the ensemble's method): per scenario
 * the weighted r.m.s. at the seat pad and at the base, their ratio SEAT per axis and the day's
 * SEAT, and with the PSD tables the PSDs at both points and |T(f)| on the same grid.
 * A scenario that fails is recorded and the others go on. It prints nothing and writes no
 * files; the results do not depend on the thread count.
 */
#ifndef LHD_RESPONSE_RUN_H
#define LHD_RESPONSE_RUN_H

#include <stddef.h>

#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_response.h"
#include "lhd_run.h"
#include "lhd_seat_transmission.h"
#include "lhd_study_file.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_RESPONSE_RUN_PSD_POINTS 151     /* 0.1-100 Hz, 50 points per decade */
#define LHD_RESPONSE_RUN_PSD_COLUMNS 6      /* ax ay az unweighted, then weighted (Wd Wd Wk) */
#define LHD_RESPONSE_RUN_BAND_LO_HZ 0.4     /* band of the bodies' unweighted r.m.s., Hz */
#define LHD_RESPONSE_RUN_BAND_HI_HZ 100.0
#define LHD_RESPONSE_RUN_BAND_PER_DECADE 50 /* its integration grid */

typedef struct {
  lhd_run_control control;          /* threads across scenarios; progress ("seat PSD of
                                       scenario 2 of 5", "seat transmission"); stop flag,
                                       read between scenarios after the ensemble evaluation */
  enum lhd_response_method method;  /* of the ensemble evaluation */
  int psd;                          /* non-zero: the seat PSD tables */
  int bodies;                       /* non-zero: the body-response table */
} lhd_response_run_options;

/* One point of the body-response table. */
typedef struct {
  double point_m[3];        /* where: the body's CG or the seat point, vehicle frame, m */
  double aw_m_s2[3];        /* weighted r.m.s. acceleration x, y (Wd), z (Wk), m/s^2 */
  double band_rms_m_s2[3];  /* unweighted r.m.s. x, y, z in the 0.4-100 Hz band, m/s^2 */
} lhd_response_run_point;

typedef struct {
  lhd_ensemble_result ensemble;  /* per scenario: status and reason, weighted seat r.m.s.
                                    m/s^2, output r.m.s. m or N; the daily exposure */
  /* seat PSDs (options.psd; else psd is NULL) */
  double psd_freq_hz[LHD_RESPONSE_RUN_PSD_POINTS]; /* the grid, Hz */
  double *psd;              /* [n_scenarios][PSD_POINTS][PSD_COLUMNS] one-sided PSD,
                               (m/s^2)^2/Hz; NaN where psd_status is not LHD_OK */
  int *psd_status;          /* [n_scenarios] LHD_OK, the scenario's own status when it
                               failed, or why its PSD failed */
  /* body responses (options.bodies; else points is NULL) */
  size_t n_points;          /* points per scenario: the vehicle's bodies in order, then the
                               seat pad */
  lhd_response_run_point *points; /* [n_scenarios][n_points]; zero where point_status is not
                                     LHD_OK */
  int *point_status;        /* [n_scenarios] LHD_OK, the scenario's own status when it failed,
                               or why a point failed */
  /* seat transmission (the vehicle's seat has a base point; else has_transmission is 0 and
     transmission zero) */
  int has_transmission;
  lhd_seat_transmission_ensemble transmission; /* per scenario and the day: weighted r.m.s.
                               m/s^2, SEAT; with options.psd the PSDs (m/s^2)^2/Hz and |T| on
                               psd_freq_hz, else no grid */
} lhd_response_run_result;

/* Run the response of `study`. options may be NULL (covariance, default threads, no tables).
 * On failure *out holds nothing and diag says why.
 * Errors: LHD_EINVAL (NULL study or out, bad ensemble), LHD_ENOMEM, LHD_EINTERRUPTED (the stop
 * flag was set before the tables were complete: "interrupted"). A failed scenario is not an
 * error of the run (ensemble.status[s], ensemble.reason[s]). */
int lhd_response_run(const lhd_study *study, const lhd_response_run_options *options,
                     lhd_response_run_result *out, lhd_diag *diag);

/* Free a result and zero it; NULL is a no-op. */
void lhd_response_run_result_free(lhd_response_run_result *result);

#ifdef __cplusplus
}
#endif

#endif
