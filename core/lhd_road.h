/* lhd_road.h - random road excitation (ISO 8608) seen by a vehicle's road contacts.
 *
 * Displacement PSD (one-sided, spatial): G(n) = Gd(n0) (n0^2 / (n^2 + n_min^2))^(w/2), n0 = 0.1
 * cycles/m. This is ISO 8608's Gd(n0) (n/n0)^-w above the low-wavenumber cut-off n_min (default
 * 0.01 cycles/m, the lower end of ISO 8608's fitted range), which keeps the road displacement
 * stationary. At speed v the temporal PSD is G(f) = G(n = f/v) / v.
 *
 * Left and right tracks: coherence gamma(n) = n_c^2 / (n^2 + n_c^2) (gamma = 1 for identical,
 * 0 for independent tracks), the ratio of the left/right cross-spectrum to the (equal)
 * auto-spectra, G_LR = gamma G - not the squared coherence |G_LR|^2 / (G_LL G_RR) of signal
 * analysis, which is gamma^2. With L = S + A and R = S - A, the symmetric part S has PSD
 * G (1 + gamma) / 2 and the antisymmetric part A has G (1 - gamma) / 2. For w = 2 (ISO 8608's
 * standard waviness) these are rational spectra, so the same road is realised exactly as white
 * noise through a shaping filter for the covariance path. A contact on the centre track sees S (or the single profile when the
 * vehicle has no left/right contacts). A contact behind the leading axle sees the profile
 * delayed by its distance / v.
 */
#ifndef LHD_ROAD_H
#define LHD_ROAD_H

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_ROAD_N0 0.1            /* ISO 8608 reference wavenumber, cycles/m */
#define LHD_ROAD_NMIN_DEFAULT 0.01 /* low-wavenumber cut-off, cycles/m */
#define LHD_ROAD_NC_DEFAULT 0.2    /* track coherence cut-off, cycles/m (assumption, see docs) */

enum lhd_coherence { LHD_COHERENCE_IDENTICAL, LHD_COHERENCE_INDEPENDENT, LHD_COHERENCE_RATIONAL };

typedef struct {
  char label[16];                 /* "C", or "custom" */
  double gd_n0_m3;                /* Gd(n0), m^3 (m^2 per cycle/m) */
  double waviness;                /* w, ISO 8608 default 2 */
  double n_min_cycles_per_m;      /* low-wavenumber cut-off */
  enum lhd_coherence coherence;   /* left/right track model */
  double n_c_cycles_per_m;        /* coherence cut-off for LHD_COHERENCE_RATIONAL */
} lhd_road;

/* ISO 8608 class A..H geometric-mean Gd(n0) (16e-6 m^3 for A, x4 per class), w = 2, default
 * cut-offs, rational coherence. Errors: LHD_EINVAL (not a class letter). */
int lhd_road_iso8608(char road_class, lhd_road *out);

/* One-sided temporal displacement PSD G(f) at frequency f_hz and speed v_m_s, m^2/Hz. */
double lhd_road_psd(const lhd_road *road, double speed_m_s, double f_hz);

/* Track coherence gamma at frequency f_hz and speed v_m_s (1 for identical tracks). */
double lhd_road_coherence(const lhd_road *road, double speed_m_s, double f_hz);

/* Shaping filter realising the two profile components for one delay group (for the covariance
 * path): x' = A x + B w with w two independent unit-intensity white noises (E[w w^T] = I delta),
 * S = cS x, A = cA x, and their time derivatives S' = cS A x + cS B w, A' likewise.
 * Waviness 2 only. */
#define LHD_ROAD_MAX_STATES 4
typedef struct {
  size_t n;                               /* states */
  double A[LHD_ROAD_MAX_STATES * LHD_ROAD_MAX_STATES]; /* [n x n] column-major */
  double B[LHD_ROAD_MAX_STATES * 2];      /* [n x 2] column-major */
  double cS[LHD_ROAD_MAX_STATES];         /* [n] symmetric component output */
  double cA[LHD_ROAD_MAX_STATES];         /* [n] antisymmetric component output */
} lhd_road_filter;

/* Build the shaping filter of `road` at speed v (two_tracks: the vehicle has left/right
 * contacts; otherwise S is the single profile). Errors: LHD_EINVAL (waviness other than 2, or
 * speed not positive). */
int lhd_road_filter_build(const lhd_road *road, double speed_m_s, bool two_tracks,
                          lhd_road_filter *out);

#ifdef __cplusplus
}
#endif

#endif
