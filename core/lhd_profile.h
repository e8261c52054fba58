/* lhd_profile.h - seeded synthesis of an ISO 8608 road profile as seen by a vehicle's road
 * contacts, for time-domain simulation (docs/simulation.md).
 *
 * The profile follows exactly the road model of lhd_road.h, so that a time-domain run can be
 * compared with the frequency-domain and covariance paths of lhd_response.h:
 *  - two independent components along the path, the symmetric part S with one-sided spatial PSD
 *    G(n) (1 + gamma(n)) / 2 and the antisymmetric part A with G(n) (1 - gamma(n)) / 2, where
 *    G(n) = v lhd_road_psd(road, v, n v) and gamma(n) = lhd_road_coherence(road, v, n v);
 *    for a vehicle without left/right contacts S is the single profile with PSD G and A = 0;
 *  - the left track is S + A, the right track S - A, the centre track S;
 *  - the leading contact (largest x) is at path distance s = v t; a contact a distance d behind
 *    it reads its track at s - d, i.e. sees it delayed by d / v (exactly, no Pade).
 *
 * Synthesis: each component is a sum of sinusoids on the wavenumber grid n_k = k / P (P the
 * spatial period, at least the distance the contacts cover, rounded up to a power-of-two
 * number of grid points), k = 1 .. n_max P, with seeded uniform random phases and amplitudes
 * sqrt(2 G(n_k) / P) (LHD_PROFILE_FIXED: the variance in every band is exactly its target) or
 * complex Gaussian coefficients of the same mean power (LHD_PROFILE_GAUSSIAN: a sample of the
 * Gaussian process). The sum is evaluated by one FFT onto a grid of spacing
 * dx = 1 / (points_per_wavelength n_max) together with its exact slope, and read between grid
 * points by cubic Hermite interpolation (relative amplitude error below 1e-3 at the shortest
 * wavelength with the default 8 points). Wavelengths shorter than 1 / n_max are absent: with
 * the default n_max = f_max / v, f_max = 100 Hz (the upper band limit of the ISO 2631-1
 * weightings), the excitation covers everything the weighted seat response sees.
 *
 * Deterministic: the same road, speed, contacts, time span, band and seed give bit-identical
 * profiles on every platform with IEEE doubles.
 */
#ifndef LHD_PROFILE_H
#define LHD_PROFILE_H

#include <stddef.h>
#include <stdint.h>

#include "lhd_model.h"
#include "lhd_road.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_PROFILE_F_MAX_DEFAULT 100.0 /* Hz, highest temporal frequency synthesised */
#define LHD_PROFILE_PPW_DEFAULT 8.0     /* grid points per shortest wavelength */
#define LHD_PROFILE_MAX_POINTS (1u << 24) /* grid size limit (about 5.8 h at 100 Hz) */

enum lhd_profile_amplitudes {
  LHD_PROFILE_FIXED = 0, /* deterministic amplitudes, random phases (variance exact per band) */
  LHD_PROFILE_GAUSSIAN   /* Gaussian coefficients: a sample of the Gaussian road process */
};

typedef struct {
  double speed_m_s;            /* > 0 */
  double t_begin_s;            /* first time the profile is read at (may be negative), s */
  double t_end_s;              /* last time, s (> t_begin_s) */
  double f_max_hz;             /* highest temporal frequency n_max v, Hz; 0 = 100 Hz */
  double points_per_wavelength;/* grid points per 1 / n_max (>= 4); 0 = 8 */
  uint64_t seed;               /* phases (and Gaussian amplitudes) */
  enum lhd_profile_amplitudes amplitudes;
} lhd_profile_config;

typedef struct lhd_profile lhd_profile;

/* Synthesize the profile of `road` for the road contacts of `model` (positions and tracks from
 * `vehicle`, the vehicle the model was assembled from). On success *out owns a new profile
 * (free with lhd_profile_destroy). Memory: 32 bytes per grid point (transiently 56).
 * Errors: LHD_EINVAL (NULL, speed or times not finite/positive, f_max or points out of range,
 * model without road contacts), LHD_ERANGE (more than LHD_PROFILE_MAX_POINTS grid points:
 * shorten the run or lower f_max), LHD_ENOMEM. *out untouched on error. */
int lhd_profile_create(const lhd_road *road, const lhd_vehicle *vehicle, const lhd_model *model,
                       const lhd_profile_config *config, lhd_profile **out);

/* Free; NULL is a no-op. */
void lhd_profile_destroy(lhd_profile *profile);

/* Road displacement u_m[p] (m, up positive) and its time derivative udot_m_s[p] (m/s) at every
 * road contact p (model order, model->n_contacts entries) at time t_s. Times outside
 * [t_begin, t_end] wrap around the profile's period (still a valid road, just repeated).
 * udot_m_s may be NULL. Never fails for a valid profile. */
void lhd_profile_eval(const lhd_profile *profile, double t_s, double *u_m, double *udot_m_s);

/* The two components S and A (m) and their slopes dS/ds, dA/ds (1) at path distance s_m of the
 * leading contact (s = v t). Any pointer may be NULL. */
void lhd_profile_components(const lhd_profile *profile, double s_m, double *S, double *A,
                            double *dS, double *dA);

typedef struct {
  size_t n_contacts;       /* contacts served */
  size_t points;           /* grid points (power of two) */
  double dx_m;             /* grid spacing, m */
  double period_m;         /* spatial period, m */
  double n_min_cycles_per_m; /* lowest wavenumber present, 1 / period */
  double n_max_cycles_per_m; /* highest wavenumber present */
  double f_max_hz;         /* n_max v, Hz */
  double max_delay_s;      /* largest contact delay behind the leading contact, s */
  int two_tracks;          /* 1 when the vehicle has left/right contacts (A present) */
} lhd_profile_info;

/* Describe a profile. Errors: LHD_EINVAL (NULL). */
int lhd_profile_get_info(const lhd_profile *profile, lhd_profile_info *out);

#ifdef __cplusplus
}
#endif

#endif
