/* lhd_body_response.h - random-road acceleration of any point of any body, not only the seat
 * pad: where along the machine vibration is amplified or isolated (the seed's Table 6.2 layout:
 * wheels, frame, cab, seat), in x, y and z.
 *
 * The point's x/y/z motion rows come from lhd_model_point_map; the evaluation is exactly that of
 * lhd_response_evaluate / lhd_response_psd with those rows in place of the seat rows, so every
 * path (covariance, frequency) and every weighting choice of lhd_response_input applies.
 *
 * Two kinds of r.m.s. per axis:
 *  - weighted (input->weightings, default ISO 2631-1 seated health Wd, Wd, Wk): what the seat
 *    number means when the point is the seat pad;
 *  - unweighted in a frequency band [f_lo, f_hi]: the PSD integrated by the trapezoidal rule on a
 *    log grid. On an ISO 8608 road (w = 2) the unweighted r.m.s. of a point that tyre damping
 *    reaches directly (wheels, frame) grows without bound with the band's upper edge (the road
 *    velocity is white), so the band must be stated with the number.
 */
#ifndef LHD_BODY_RESPONSE_H
#define LHD_BODY_RESPONSE_H

#include <stddef.h>

#include "lhd_model.h"
#include "lhd_response.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Weighted r.m.s. acceleration (m/s^2) along vehicle x, y, z of point p_m (vehicle frame, m)
 * rigidly attached to model body `body` (any body, including one whose DOFs the rigid
 * connections eliminated). input->weightings as for lhd_response_evaluate.
 * Errors: LHD_EINVAL (bad body or input), LHD_ENOMEM, and those of lhd_response_evaluate. */
int lhd_body_response_point(const lhd_vehicle *vehicle, const lhd_model *model, int body,
                            const double p_m[3], const lhd_response_input *input,
                            enum lhd_response_method method, double aw_m_s2[3]);

/* Band r.m.s. of the same point from its acceleration PSD (frequency path): unweighted and
 * weighted (input->weightings), integrated over [f_lo_hz, f_hi_hz] on a log grid with
 * `per_decade` points per decade (>= 10; 2000 resolves modes down to a damping ratio of about
 * 0.005). Either output may be NULL.
 * Errors: LHD_EINVAL (band not 0 < f_lo < f_hi, per_decade < 10, bad body), LHD_ENOMEM, and those
 * of lhd_response_psd. */
int lhd_body_response_band(const lhd_vehicle *vehicle, const lhd_model *model, int body,
                           const double p_m[3], const lhd_response_input *input, double f_lo_hz,
                           double f_hi_hz, size_t per_decade, double unweighted_rms_m_s2[3],
                           double weighted_rms_m_s2[3]);

#ifdef __cplusplus
}
#endif

#endif
