/* lhd_modes.h - undamped and damped modes of an assembled model.
 *
 * Undamped: K_locked phi = lambda M phi (LAPACK dsygvd), omega = sqrt(lambda), shapes
 * mass-normalized (phi^T M phi = 1), K_locked = K + sum_m d_m^T k_m d_m: the series branches with
 * their dampers locked (a rolling tyre as its carcass spring, the high-speed limit).
 * Damped: eigenvalues s of the state matrix at a speed (lhd_state_space.h; LAPACK dgeev). Each
 * complex pair s = -zeta wn +- i wd is matched to the undamped mode whose shape its velocity part
 * resembles most (modal assurance criterion): damped frequency wd / 2 pi, damping ratio
 * zeta = -Re s / |s|. A mode left without a pair is overdamped: damped frequency 0 and, from the
 * real roots matched to it, zeta = -(s1 + s2) / (2 sqrt(s1 s2)) (two roots), the estimate with
 * s1 s2 = omega^2 (one root), or 1 (none: the motion only relaxes). Every real root is also
 * listed as a relaxation pole with its time constant -1/s (a machine on rolling tyres has such
 * poles where a spring model has fore-aft and lateral modes).
 */
#ifndef LHD_MODES_H
#define LHD_MODES_H

#include <stddef.h>

#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_response.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  size_t n;                  /* number of modes = model DOFs */
  double *freq_hz;           /* [n] undamped natural frequencies, ascending, Hz */
  double *shape;             /* [n x n] column j: mass-normalized shape of mode j (independent
                                DOFs, m and rad per sqrt(kg)) */
  double *damped_freq_hz;    /* [n] damped frequency of mode j, Hz (0 when overdamped) */
  double *damping_ratio;     /* [n] modal damping ratio of mode j, 1 */
  size_t n_bodies;
  double *kinetic_share;     /* [n x n_bodies] fraction of mode j's kinetic energy in body i:
                                kinetic_share[j * n_bodies + i]; each row sums to 1 */
  size_t n_connections;
  double *strain_share;      /* [n x n_connections] fraction of mode j's strain energy stored in
                                connection i: strain_share[j * n_connections + i] */
  int *dominant_body;        /* [n] body with the largest kinetic share */
  int *overdamped;           /* [n] 1 when mode j has no oscillating pair */
  double *series_share;      /* [n] fraction of mode j's (locked) strain energy in the series
                                springs: near 1 for a rolling tyre's fore-aft or lateral mode */
  double speed_m_s;          /* speed the damped modes are computed at, m/s */
  size_t n_relax;            /* real poles */
  double *relax_time_s;      /* [n_relax] time constants -1/s, ascending, s */
  int *relax_body;           /* [n_relax] body with the largest kinetic share of the pole's
                                motion, -1 when none moves (a series spring relaxing alone) */
  int *relax_connection;     /* [n_relax] connection whose series spring stores most energy in
                                it, -1 when it has none */
  size_t n_poles;            /* state eigenvalues with Im >= 0 */
  double *pole_re, *pole_im; /* [n_poles] 1/s, rad/s */
} lhd_modes;

/* Speed at which lhd_modes_compute evaluates speed-dependent elements (rolling tyres' slip
 * dampers): 10 km/h, a typical LHD tramming speed underground. */
#define LHD_MODES_DEFAULT_SPEED_M_S (10.0 / 3.6)

/* Compute the modes of `model`. *out is zeroed first; on failure diag (if not NULL) gets a
 * one-line reason. Errors: LHD_ENOMEM, LHD_ESINGULAR (zero frequency: rigid-body motion),
 * LHD_EUNSTABLE (negative stiffness eigenvalue or a growing damped mode), LHD_ELAPACK. */
int lhd_modes_compute(const lhd_model *model, lhd_modes *out, lhd_diag *diag);

/* The same at speed_m_s (> 0). Errors as above and LHD_EINVAL. */
int lhd_modes_compute_at(const lhd_model *model, double speed_m_s, lhd_modes *out, lhd_diag *diag);

/* The undamped modes alone (frequencies, shapes, energy shares, dominant bodies): what a check
 * of natural frequencies needs, without the state matrix's eigenvalue problem. The damped fields
 * are NaN (damped_freq_hz, damping_ratio), 0 (overdamped) and empty (poles, relaxation poles)
 * until lhd_modes_add_damped. Errors as lhd_modes_compute, without the damped ones. */
int lhd_modes_compute_undamped(const lhd_model *model, lhd_modes *out, lhd_diag *diag);

/* Complete undamped modes of `model` (lhd_modes_compute_undamped) with the damped ones at
 * speed_m_s (> 0); a no-op when they are there at that speed (LHD_EINVAL at another). The
 * result is identical to lhd_modes_compute_at's. On failure *modes is freed (zeroed).
 * Errors: those of lhd_modes_compute_at, LHD_EINVAL. */
int lhd_modes_add_damped(const lhd_model *model, double speed_m_s, lhd_modes *modes,
                         lhd_diag *diag);
/* lhd_modes_add_damped from the model's decomposition at that speed when `basis` (NULL: none)
 * holds it (lhd_response_basis_compute: the same dgeev, so the same modes) instead of a dgeev
 * of its own. */
int lhd_modes_add_damped_from(const lhd_model *model, double speed_m_s,
                              const lhd_response_basis *basis, lhd_modes *modes,
                              lhd_diag *diag);

/* Free the arrays of `modes` and zero it; NULL is a no-op. */
void lhd_modes_free(lhd_modes *modes);

#ifdef __cplusplus
}
#endif

#endif
