/* lhd_state_space.h - the first-order form of an assembled model at a given speed, shared by the
 * modes, the frequency path and the covariance path.
 *
 * State z = [p; v; s]: p (n_pos) the position coordinates the springs feel (q = pos_basis p plus
 * a motion no spring feels), v = q' (n), s (n_series) the series springs' deflections:
 *   p' = pos_basis^T v
 *   M v' = -K pos_basis p - C v - sum_m d_m^T k_m s_m + Bk u + Bc u' + Bf f
 *   s_m' = d_m v + [contact] u'_m - k_m / c_m(v) s_m,   c_m(v) = c_m + c_speed_m / v
 * so z' = A z + B_road u + B_rate u' + B_force f. Without series branches and with K positive
 * definite this is the classic [q; q'] form. A machine on rolling tyres has no static fore-aft,
 * lateral or yaw stiffness: those positions drop out (n_pos < n) and the slip branches give
 * relaxation poles instead of spring modes, without a zero eigenvalue.
 */
#ifndef LHD_STATE_SPACE_H
#define LHD_STATE_SPACE_H

#include <stddef.h>

#include "lhd_model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  size_t n;          /* model DOFs */
  size_t n_pos;      /* position coordinates, states [0, n_pos) */
  size_t n_series;   /* series deflections, states [n_pos + n, n_state) */
  size_t n_state;    /* n_pos + n + n_series; velocities are states [n_pos, n_pos + n) */
  size_t n_contacts, n_forces;
  double *A;         /* [n_state x n_state], column-major, 1/s and 1/s^2 */
  double *B_road;    /* [n_state x n_contacts] per m of road displacement */
  double *B_rate;    /* [n_state x n_contacts] per m/s of road velocity */
  double *B_force;   /* [n_state x n_forces] per N of operating force */
} lhd_state_space;

/* Build the state space of `model` at speed_m_s (> 0; it sets the rolling tyres' slip dampers).
 * Errors: LHD_EINVAL, LHD_ENOMEM, LHD_ELAPACK (mass matrix factorization). */
int lhd_state_space_build(const lhd_model *model, double speed_m_s, lhd_state_space *out);

/* Row over the states of the displacement r q (r: a row over the n DOFs, stride `stride`, of a
 * quantity springs feel - a connection deflection along a direction with stiffness): out[i] for
 * the position states, zero elsewhere. out: [n_state]. */
void lhd_state_space_position_row(const lhd_model *model, const lhd_state_space *ss,
                                  const double *r, size_t stride, double *out);

/* Free the arrays and zero ss; NULL is a no-op. */
void lhd_state_space_free(lhd_state_space *ss);

#ifdef __cplusplus
}
#endif

#endif
