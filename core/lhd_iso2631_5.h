/* lhd_iso2631_5.h - ISO 2631-5:2018 (vibration containing multiple shocks): the spinal
 * acceleration dose of clause 5 and the Annex C assessment of the lumbar injury risk, for the
 * vertical (z) axis, computed in a streaming fashion (constant memory, any record length).
 *
 * Chain: seat z acceleration a_z(t) (m/s^2) -> conditioning high-pass (removes gravity and
 * offsets) -> seat-to-spine transfer function H (clause 5, formula 1) -> spinal response A_z(t)
 * -> its positive peaks A_i (the maximum between two zero crossings, positive runs only) ->
 * acceleration dose Dz = 1.07 (sum A_i^6)^(1/6) (formula 3) -> daily dose
 * Dzd = Dz (t_d / t_m)^(1/6) (formula 4; several tasks: Dzd = (sum Dz_j^6 t_dj / t_mj)^(1/6),
 * formula 5) -> daily compressive stress Sd = m_z Dzd (C.1) -> R (C.3, C.4) -> probability of
 * injury P = 1 - exp(-(R / alpha)^beta) (C.5).
 *
 * Where the numbers come from. The standard's text was not at hand; every value below was read
 * from a published re-implementation of the 2018 edition that cites its formulas and tables
 * (the phonometry package, module vibration/human/multiple_shock), and checked against the
 * Annex C worked example it quotes (five response peaks of 40 m/s^2 a day, a male exposed from
 * age 20 for 20 years at 120 days a year: Dzd 55.97 m/s^2, R 1.22, P 0.37), which these values
 * reproduce (tests/test_iso2631_5.c):
 *  - H(s) = (1 + 2 z0 s/w0 + (s/w0)^2) / prod_k (1 + 2 zk s/wk + (s/wk)^2), unity at 0 Hz, the
 *    zero (w0, z0) = (34 rad/s, 0.35) and the six pole pairs (wk, zk) of lhd_iso2631_5_poles
 *    (formula 1);
 *  - the dose factor 1.07 and the exponent 6 (formula 3);
 *  - m_z 0.029 MPa per m/s^2 (male, 82 kg) and 0.025 (female) (C.2); static stress
 *    S_stat = m_z 9.81 m/s^2; ultimate strength Su(age) = 6.75 - S_age age MPa with S_age 0.052
 *    (male) and 0.039 (female) MPa/year (C.4); Weibull alpha, beta 1.613, 2.799 (male) and
 *    0.959, 3.709 (female) (Table C.1); R for 10, 50, 90 % risk 0.72, 1.42, 2.17 (male) and
 *    0.52, 0.87, 1.20 (female) (Table C.2).
 * Reconstructed here (not read from the standard): the index of the sum in C.3 runs over the
 * exposure years i = 0 .. n-1 at age b + i (this, not i = 1 .. n, reproduces the worked
 * example's R = 1.22); the digital implementation (the 2018 edition's Annex D gives one whose
 * coefficients were not available): each second-order factor of H becomes one biquad by the
 * bilinear transform pre-warped at the factor's pole frequency, so every pole frequency, the
 * zero's section and the unity gain at 0 Hz are exact; the magnitude error up to 20 Hz stays
 * below 0.4 % at 500 Hz sampling (1.1 % up to 40 Hz), 1.3 % at 250 Hz and 3 % at 160 Hz (the
 * test sweeps it: sample faster than 250 Hz for an accurate dose); the
 * conditioning is a second-order Butterworth high-pass at LHD_ISO2631_5_HIGHPASS_HZ whose state
 * starts at the steady state of the mean of the first LHD_ISO2631_5_PRIME_S seconds, so a
 * constant offset (gravity on a z accelerometer) gives no start-up transient; without the
 * conditioning the filter starts at rest (a signal free of offsets, such as a simulated one).
 * Not provided: the 2004 edition's x and y (horizontal) method (withdrawn with that edition;
 * no source of its model at hand), and the 2018 edition's Annex A/E finite-element model.
 */
#ifndef LHD_ISO2631_5_H
#define LHD_ISO2631_5_H

#include <stdbool.h>
#include <stddef.h>

#include "lhd_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Formula 3: Dz = LHD_ISO2631_5_DOSE_FACTOR (sum A_i^6)^(1/6). */
#define LHD_ISO2631_5_DOSE_FACTOR 1.07
/* Second-order pole pairs of H (formula 1). */
#define LHD_ISO2631_5_POLES 6
/* Lowest accepted sample rate, Hz: the highest pole (420 rad/s = 66.8 Hz) stays below 0.84 of
 * the Nyquist frequency. */
#define LHD_ISO2631_5_MIN_RATE_HZ 160.0
/* Conditioning high-pass corner, Hz (removes gravity and drift; far below H's band). */
#define LHD_ISO2631_5_HIGHPASS_HZ 0.01
/* The conditioning filter starts from the steady state of the mean of the first this many
 * seconds (or of the whole record if shorter), held back until then. */
#define LHD_ISO2631_5_PRIME_S 10.0
/* Static acceleration of C.1's static stress, m/s^2. */
#define LHD_ISO2631_5_GRAVITY 9.81

/* A second-order factor 1 + 2 zeta s/omega + (s/omega)^2. */
typedef struct {
  double omega_rad_s; /* natural angular frequency, rad/s */
  double zeta;        /* damping ratio */
} lhd_iso2631_5_pair;

/* The zero pair and the pole pairs of H (formula 1). */
extern const lhd_iso2631_5_pair lhd_iso2631_5_zero;
extern const lhd_iso2631_5_pair lhd_iso2631_5_poles[LHD_ISO2631_5_POLES];

/* The analog seat-to-spine transfer function H(j 2 pi f), dimensionless, into *re, *im.
 * Errors: LHD_EINVAL (NULL, f not finite). */
int lhd_iso2631_5_transfer(double f_hz, double *re, double *im);

/* ---- acceleration dose (clause 5) ---------------------------------------------------------- */

typedef struct {
  size_t samples;          /* samples fed */
  double duration_s;       /* samples / rate = t_m, s */
  size_t peaks;            /* positive response peaks counted */
  double max_peak_m_s2;    /* largest A_i, m/s^2 (0 without a peak) */
  double sum_peak6;        /* sum A_i^6, (m/s^2)^6 */
  double dz_m_s2;          /* Dz = 1.07 (sum A_i^6)^(1/6), m/s^2 (0 without a peak) */
} lhd_iso2631_5_dose;

typedef struct lhd_iso2631_5_z lhd_iso2631_5_z;

/* Create a streaming evaluator of the z dose at rate_hz. condition: apply the conditioning
 * high-pass (for measured logs that include gravity; a signal already free of offsets, such as
 * a simulated seat acceleration, may skip it). On success *out owns it (free with
 * lhd_iso2631_5_z_destroy). Errors: LHD_EINVAL (NULL, rate not finite), LHD_ERANGE (rate below
 * LHD_ISO2631_5_MIN_RATE_HZ), LHD_ENOMEM. */
int lhd_iso2631_5_z_create(double rate_hz, bool condition, lhd_iso2631_5_z **out);

/* Free; NULL is a no-op. */
void lhd_iso2631_5_z_destroy(lhd_iso2631_5_z *z);

/* Complex response of the evaluator's digital filter (conditioning included when it was asked
 * for) at f_hz, |f| < rate / 2, into *re, *im. Errors: LHD_EINVAL (NULL, f not finite). */
int lhd_iso2631_5_z_response(const lhd_iso2631_5_z *z, double f_hz, double *re, double *im);

/* Feed n samples of seat z acceleration, m/s^2, any block length (the result does not depend
 * on the blocks). Errors: LHD_EINVAL (NULL with n > 0, a non-finite sample: the block is then
 * rejected whole and nothing changes). */
int lhd_iso2631_5_z_feed(lhd_iso2631_5_z *z, const double *accel_m_s2, size_t n);

/* A break in the record (a gap between two pieces of one log): the open positive run ends as a
 * peak and the filters start afresh (conditioned: primed from the next piece's first seconds;
 * otherwise at rest); the peaks so far are kept. NULL is a no-op. */
void lhd_iso2631_5_z_restart(lhd_iso2631_5_z *z);

/* The dose of everything fed so far (an open positive run counts as a peak; the evaluator can
 * keep streaming). Errors: LHD_EINVAL (NULL). */
int lhd_iso2631_5_z_dose(const lhd_iso2631_5_z *z, lhd_iso2631_5_dose *out);

/* Dz of a whole record at once (a simulated time history, say): create, feed, dose, destroy.
 * Errors: those of create and feed. */
int lhd_iso2631_5_dose_of(const double *accel_m_s2, size_t n, double rate_hz, bool condition,
                          lhd_iso2631_5_dose *out);

/* Dz = 1.07 (sum peaks^6)^(1/6) of n given peaks, m/s^2 (0 for n = 0; NaN for a NULL array with
 * n > 0 or a negative or non-finite peak). */
double lhd_iso2631_5_dz_from_peaks(const double *peaks_m_s2, size_t n);

/* One task of the day for the daily dose. */
typedef struct {
  double dz_m_s2;     /* Dz measured over measured_s, m/s^2 (>= 0) */
  double measured_s;  /* t_m, s (> 0) */
  double daily_s;     /* t_d, daily duration of the task, s (> 0) */
} lhd_iso2631_5_task;

/* Daily dose Dzd = (sum Dz_j^6 t_dj / t_mj)^(1/6), m/s^2 (formula 5; formula 4 for n = 1).
 * Errors: LHD_EINVAL (NULL, n = 0, a Dz negative or not finite, a time not finite and > 0). */
int lhd_iso2631_5_daily_dose(const lhd_iso2631_5_task *tasks, size_t n, double *dzd_m_s2);

/* ---- Annex C: risk of lumbar injury -------------------------------------------------------- */

enum lhd_iso2631_5_sex { LHD_ISO2631_5_MALE = 0, LHD_ISO2631_5_FEMALE };

/* "male", "female". */
const char *lhd_iso2631_5_sex_name(enum lhd_iso2631_5_sex sex);

/* Parse "male" / "female" (also "m" / "f"). Errors: LHD_EINVAL. */
int lhd_iso2631_5_sex_parse(const char *text, enum lhd_iso2631_5_sex *out);

/* The exposed person and career (Annex C inputs). */
typedef struct {
  enum lhd_iso2631_5_sex sex;
  double start_age_years;  /* age b at the start of the exposure, years (>= 0) */
  unsigned years;          /* n, years of exposure (>= 1) */
  double days_per_year;    /* N, exposure days a year (> 0, <= 366) */
} lhd_iso2631_5_person;

/* Defaults of lhdopt wbv and simulate: a male starting at 20, 40 years, 240 days a year (a
 * working life of five-day weeks with holidays). */
#define LHD_ISO2631_5_PERSON_DEFAULT {LHD_ISO2631_5_MALE, 20.0, 40u, 240.0}

/* The command-line options of the person, shared by lhdopt wbv and simulate, without their
 * "--": "sex" (male|female), "start-age" (years, 0-100), "years" (whole number 1-80),
 * "days-per-year" (1-366). Sets the field of *person from value. Returns 1 if name is not one
 * of them (nothing changed), 0 when set, LHD_EINVAL for a bad value (diag: "--NAME wants ...,
 * not 'VALUE'"). */
int lhd_iso2631_5_person_option(lhd_iso2631_5_person *person, const char *name,
                                const char *value, lhd_diag *diag);

typedef struct {
  lhd_iso2631_5_person person;   /* the inputs judged */
  double dzd_m_s2;               /* daily dose judged, m/s^2 */
  double mz_mpa_per_m_s2;        /* m_z, MPa per m/s^2 (C.2) */
  double s_stat_mpa;             /* static stress m_z 9.81, MPa */
  double sd_mpa;                 /* daily compressive stress Sd = m_z Dzd, MPa (C.1) */
  double r;                      /* R (C.3), dimensionless */
  double p_injury;               /* P(R) (C.5), 0..1 */
  double r_10, r_50, r_90;       /* R for 10, 50, 90 % risk (Table C.2) */
} lhd_iso2631_5_risk;

/* Annex C for a daily dose: Sd, R over the years b .. b+n-1 and P. Errors: LHD_EINVAL (NULL,
 * dzd negative or not finite, person fields out of range), LHD_ERANGE (the ultimate strength
 * minus the static stress is no longer positive within the career: beyond the model). */
int lhd_iso2631_5_assess(double dzd_m_s2, const lhd_iso2631_5_person *person,
                         lhd_iso2631_5_risk *out);

/* P(R) = 1 - exp(-(R / alpha)^beta) for the sex (Table C.1), 0 for R <= 0, NaN for NaN. */
double lhd_iso2631_5_probability(double r, enum lhd_iso2631_5_sex sex);

#ifdef __cplusplus
}
#endif

#endif
