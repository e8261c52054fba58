/* lhd_seat_transmission.h - how well the seat isolates on the machine itself (ISO 10326-1):
 * the seat pad against the seat's base point (the cab floor under the suspension,
 * lhd_vehicle.seat_base_body / seat_base_point_m), per axis in the operator's axes.
 *
 * Per scenario:
 *  - the weighted r.m.s. at the seat pad and at the base point, with the same weighting
 *    (lhd_response_input.weightings, default ISO 2631-1 seated health Wd, Wd, Wk) and the same
 *    yaw (the operator's x and y) at both points;
 *  - SEAT = aw_seat / aw_base per axis (below 1: the seat isolates; above 1: it amplifies);
 *  - on a caller's frequency grid, the unweighted one-sided acceleration PSDs at both points
 *    and the transmissibility |T(f)| = sqrt(G_seat / G_base).
 * The base point is evaluated by exactly the machinery of the seat output: a vehicle that
 * differs only in its seat point (the base point on the base body) is assembled for the same
 * load case, so its output rows carry the seat's yaw, and lhd_response_evaluate (covariance or
 * frequency path) and lhd_response_psd give both points alike. (lhd_body_response works in the
 * vehicle's axes, not the operator's, so it would differ on a seat with a yaw.)
 *
 * Over an ensemble (a working day): the energy-equivalent r.m.s. at each point,
 *   aw_day = sqrt(sum_i T_i aw_i^2 / sum_i T_i),   T_i the scenario's hours,
 * so SEAT_day = sqrt(sum_i T_i aw_seat,i^2) / sqrt(sum_i T_i aw_base,i^2), and likewise the
 * exposure-time-weighted PSDs and their ratio, the day's transmissibility.
 *
 * An axis whose base r.m.s. is zero (or below LHD_SEAT_TRANSMISSION_ZERO times the largest axis:
 * round-off, e.g. the lateral axis of a planar model) has no SEAT: seat_defined[a] is 0 and the
 * value NaN (the table writers leave such a cell empty); likewise |T| at a frequency where the
 * base PSD is zero.
 */
#ifndef LHD_SEAT_TRANSMISSION_H
#define LHD_SEAT_TRANSMISSION_H

#include <stddef.h>

#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_response.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A base r.m.s. (or PSD) at or below this fraction of the largest axis's counts as zero. */
#define LHD_SEAT_TRANSMISSION_ZERO 1e-12

typedef struct {
  double aw_seat_m_s2[3];   /* weighted r.m.s. at the seat pad, operator's x, y, z, m/s^2 */
  double aw_base_m_s2[3];   /* the same at the base point, m/s^2 */
  double seat[3];           /* SEAT value per axis aw_seat / aw_base, 1; NaN where
                               seat_defined is 0 */
  int seat_defined[3];      /* 1, or 0 when the base r.m.s. of that axis is zero */
  size_t n_freq;            /* points of the frequency grid (0: no PSDs) */
  double *psd_seat;         /* [n_freq][3] unweighted one-sided acceleration PSD at the seat pad,
                               x y z, (m/s^2)^2/Hz; NULL when n_freq is 0 */
  double *psd_base;         /* [n_freq][3] the same at the base point, (m/s^2)^2/Hz */
  double *transmissibility; /* [n_freq][3] |T| = sqrt(psd_seat / psd_base), 1; NaN where the
                               base PSD is zero or the axis has no SEAT */
} lhd_seat_transmission;

/* One scenario. `model` is the vehicle's model assembled for the scenario's load case
 * (model->load_case); input and method as for lhd_response_evaluate; freq_hz [n_freq] (Hz, > 0,
 * any order; may be NULL when n_freq is 0) is where the PSDs and |T| are computed (by the
 * frequency path whatever `method`). *out is zeroed first.
 * Errors: LHD_EINVAL (NULL argument, the vehicle has no seat or its seat no `base`: diag says
 * so), LHD_ENOMEM, and those of lhd_model_assemble, lhd_response_evaluate and lhd_response_psd
 * (diag names the point that failed). */
int lhd_seat_transmission_evaluate(const lhd_vehicle *vehicle, const lhd_model *model,
                                   const lhd_response_input *input,
                                   enum lhd_response_method method, const double *freq_hz,
                                   size_t n_freq, lhd_seat_transmission *out, lhd_diag *diag);

/* Free a result's arrays and zero it; NULL is a no-op. */
void lhd_seat_transmission_free(lhd_seat_transmission *result);

typedef struct {
  size_t n_scenarios;
  size_t n_freq;                    /* points of the frequency grid (0: no PSDs) */
  double *freq_hz;                  /* [n_freq] the grid, Hz (a copy) */
  int *status;                      /* [n_scenarios] LHD_OK or the scenario's error */
  lhd_diag *reason;                 /* [n_scenarios] why a scenario failed; "" if ok */
  lhd_seat_transmission *scenarios; /* [n_scenarios] per scenario (zero where status fails) */
  int valid;                        /* 1 when every scenario succeeded: `day` is filled */
  lhd_seat_transmission day;        /* the exposure-time-weighted combination: energy-equivalent
                                       r.m.s., SEAT, mean PSDs and their transmissibility */
} lhd_seat_transmission_ensemble;

/* Every scenario of `ensemble` with the ISO 2631-1 seated-health weightings (the weighting of
 * lhd_ensemble_evaluate) on the vehicle as given (with its own operator, as
 * lhd_ensemble_evaluate: not the ensemble's operator population), models assembled once per
 * load case (a scenario with overrides on its own vehicle, lhd_scenario_vehicle), scenarios in
 * parallel (threads:
 * OpenMP team size, 0 = the OpenMP default; the results are bit-identical for any count), then
 * the day's combination. A scenario that fails is recorded (status, reason) and the others go
 * on; `day` then stays zero (valid 0). This is what a seat design study calls per candidate
 * seat: put the candidate in the vehicle, call this, read day.seat. *out is zeroed first.
 * Errors: LHD_EINVAL (NULL or empty ensemble, a bad load case index, a bad grid, no seat or no
 * seat `base`: diag says so), LHD_ENOMEM. */
int lhd_seat_transmission_ensemble_evaluate(const lhd_vehicle *vehicle,
                                            const lhd_ensemble *ensemble,
                                            enum lhd_response_method method,
                                            const double *freq_hz, size_t n_freq, int threads,
                                            lhd_seat_transmission_ensemble *out, lhd_diag *diag);

/* Free a result's arrays and zero it; NULL is a no-op. */
void lhd_seat_transmission_ensemble_free(lhd_seat_transmission_ensemble *result);

#ifdef __cplusplus
}
#endif

#endif
