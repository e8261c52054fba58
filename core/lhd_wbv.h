/* lhd_wbv.h - whole-body vibration metrics (ISO 2631-1:1997) and daily exposure
 * (EU directive 2002/44/EC), computed in a streaming fashion.
 *
 * Per axis (lhd_wbv_axis): unweighted and frequency-weighted r.m.s., peak and crest factor of the
 * weighted signal, VDV, MTVV and the ratios of ISO 2631-1 6.3.3 that tell when the basic
 * (r.m.s.) method is not enough. Memory is constant (one 1-s ring buffer and a small scratch
 * block), so signals of any length stream through.
 *
 * MTVV (ISO 2631-1 6.3.1): the maximum of the running r.m.s. with LINEAR integration over the
 * last tau seconds (tau = 1 s), a_w(t0) = sqrt(1/tau int_{t0-tau}^{t0} a_w^2 dt), evaluated at
 * every sample once the first full window is in; a rectangular ring buffer of round(tau * rate)
 * squared samples (the running sum is re-summed at every wrap, so no drift accumulates).
 *
 * Axes are indexed 0 = x (fore-aft), 1 = y (lateral), 2 = z (vertical). Units SI throughout:
 * acceleration m/s^2, VDV m/s^1.75, time s.
 */
#ifndef LHD_WBV_H
#define LHD_WBV_H

#include <stdbool.h>
#include <stddef.h>

#include "lhd_weighting.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_WBV_AXES 3

/* The ISO 2631-1 seated-health evaluation of the seat pan, axis by axis (x, y, z): frequency
 * weightings Wd, Wd, Wk (enum lhd_weighting values; Table 1) and multiplying factors k 1.4, 1.4,
 * 1.0 (7.2.3) - the one place lhdopt takes them from. */
extern const int lhd_wbv_health_weighting[LHD_WBV_AXES];
extern const double lhd_wbv_health_k[LHD_WBV_AXES];

/* Multiplying factor k of seated comfort (8.2.3, seat pan), every axis. */
#define LHD_WBV_K_COMFORT 1.0

/* Reference duration of A(8): 8 h in s. */
#define LHD_WBV_T8_S 28800.0

/* ISO 2631-1 6.3.3 thresholds above which the basic method alone is not sufficient, and the
 * crest-factor bound of 6.2.1 up to which it is normally sufficient. */
#define LHD_WBV_MTVV_RATIO_LIMIT 1.5
#define LHD_WBV_VDV_RATIO_LIMIT 1.75
#define LHD_WBV_CREST_FACTOR_LIMIT 9.0

/* EU 2002/44/EC Article 3 values, whole-body vibration. */
#define LHD_WBV_EU_A8_ACTION 0.5    /* m/s^2 */
#define LHD_WBV_EU_A8_LIMIT 1.15    /* m/s^2 */
#define LHD_WBV_EU_VDV_ACTION 9.1   /* m/s^1.75 */
#define LHD_WBV_EU_VDV_LIMIT 21.0   /* m/s^1.75 */

/* ISO 2631-1:1997 Annex B health guidance caution zone, default bounds at 8 h. Source of the
 * A(8) default: Figure B.1, zone of equation (B.1) (a_w T^1/2 = const) read at 8 h as
 * 0.45-0.90 m/s^2, the reading most commonly quoted; other published readings are 0.43-0.87 and
 * 0.47-0.93 m/s^2 (published copies differ), hence parameters. VDV zone: equation (B.2),
 * 8.5-17 m/s^1.75. */
#define LHD_WBV_CAUTION_A8_LOWER 0.45
#define LHD_WBV_CAUTION_A8_UPPER 0.90
#define LHD_WBV_CAUTION_VDV_LOWER 8.5
#define LHD_WBV_CAUTION_VDV_UPPER 17.0

/* ---- per-axis streaming metrics ------------------------------------------------------------ */

typedef struct {
  enum lhd_weighting weighting; /* frequency weighting applied to the input */
  bool apply_weighting;         /* false: the input is already weighted (e.g. a model output);
                                   the weighted metrics are then those of the input itself */
  double rate_hz;               /* sample rate, Hz (>= lhd_weighting_min_rate when weighting) */
  double mtvv_window_s;         /* running-r.m.s. integration time tau, s; 0 means 1 s */
} lhd_wbv_axis_config;

typedef struct {
  size_t samples;             /* samples fed */
  double duration_s;          /* samples / rate, s */
  double mean_m_s2;           /* mean of the unweighted input (e.g. gravity on z) */
  double rms_m_s2;            /* unweighted r.m.s. (including the mean) */
  double weighted_rms_m_s2;   /* a_w, ISO 2631-1 eq. (1) */
  double peak_m_s2;           /* max |a_w(t)| */
  double crest_factor;        /* peak / a_w (NaN when a_w = 0) */
  double vdv_m_s175;          /* (int a_w^4 dt)^(1/4), eq. (3) */
  double mtvv_m_s2;           /* max running r.m.s. (NaN if shorter than one window) */
  double mtvv_ratio;          /* MTVV / a_w, eq. (4) */
  double vdv_ratio;           /* VDV / (a_w T^(1/4)), eq. (5) */
  bool crest_factor_exceeded; /* crest factor > 9 */
  bool mtvv_ratio_exceeded;   /* MTVV ratio > 1.5 */
  bool vdv_ratio_exceeded;    /* VDV ratio > 1.75 */
  bool basic_method_adequate; /* none of the three above */
} lhd_wbv_axis_metrics;

typedef struct lhd_wbv_axis lhd_wbv_axis;

/* Create a streaming evaluator for one axis. On success *out owns it (free with
 * lhd_wbv_axis_destroy). Errors: LHD_EINVAL (NULL, rate not finite/positive, negative or
 * non-finite window, window shorter than one sample), LHD_ERANGE (rate outside the weighting
 * filter's range, see lhd_weighting_filter_create), LHD_ENOMEM. */
int lhd_wbv_axis_create(const lhd_wbv_axis_config *config, lhd_wbv_axis **out);

/* Free; NULL is a no-op. */
void lhd_wbv_axis_destroy(lhd_wbv_axis *axis);

/* Feed n samples of acceleration (m/s^2), any block length. Errors: LHD_EINVAL (NULL with
 * n > 0, a non-finite sample: the block is then rejected as a whole and nothing is changed). */
int lhd_wbv_axis_feed(lhd_wbv_axis *axis, const double *accel_m_s2, size_t n);

/* Metrics of everything fed so far (the axis can keep streaming afterwards).
 * Errors: LHD_EINVAL (NULL, no samples yet). */
int lhd_wbv_axis_metrics_get(const lhd_wbv_axis *axis, lhd_wbv_axis_metrics *out);

/* Start the metrics afresh (samples, sums, peak, MTVV maximum) while the weighting filter and
 * the MTVV running window go on: the metrics read next are those of the samples fed from now
 * on, as parts of one continuous record (a working cycle's phases: the filter is not restarted
 * at a phase boundary, and an MTVV window that straddles the boundary counts for the later
 * part). NULL is a no-op. */
void lhd_wbv_axis_restart_metrics(lhd_wbv_axis *axis);

/* The metrics of one axis over several pieces of one record (a log split at its gaps), each
 * evaluated on its own: durations and samples add, means and r.m.s. values are time-weighted
 * (sqrt(sum a_i^2 T_i / sum T_i)), VDV = (sum VDV_i^4)^(1/4), peak and MTVV are the largest
 * (MTVV NaN when no piece lasted a window), then the crest factor, ratios and verdicts of the
 * whole. Errors: LHD_EINVAL (NULL, n = 0, a piece without samples). */
int lhd_wbv_axis_metrics_combine(const lhd_wbv_axis_metrics *parts, size_t n,
                                 lhd_wbv_axis_metrics *out);

/* ---- combining axes and exposure phases ---------------------------------------------------- */

/* Vector sum sqrt(sum (k_j a_j)^2) (ISO 2631-1 eq. (10)) of three per-axis values. NaN if any
 * input is NaN or a pointer is NULL. */
double lhd_wbv_vector_sum(const double a[LHD_WBV_AXES], const double k[LHD_WBV_AXES]);

/* One exposure phase of the working day. */
typedef struct {
  double duration_s;                      /* daily duration T_i of the phase, s (> 0) */
  double aw_m_s2[LHD_WBV_AXES];           /* weighted r.m.s. per axis during the phase (no k) */
  double vdv_m_s175[LHD_WBV_AXES];        /* VDV per axis measured over measured_s (no k);
                                             NaN if unknown */
  double measured_s;                      /* duration of the VDV measurement, s (> 0 when a VDV
                                             is given); VDV_i = VDV_meas (T_i / T_meas)^(1/4) */
} lhd_wbv_phase;

typedef struct {
  double k[LHD_WBV_AXES];                 /* multiplying factors used */
  double exposure_s;                      /* total daily exposure sum T_i, s */
  double a8_axis_m_s2[LHD_WBV_AXES];      /* k_j sqrt(sum a_ij^2 T_i / 8 h) */
  double vdv_axis_m_s175[LHD_WBV_AXES];   /* k_j (sum VDV_ij^4)^(1/4), daily VDV; NaN if a phase
                                             has no VDV for the axis */
  double a8_m_s2;                         /* highest axis A(8) (EU 2002/44/EC) */
  size_t a8_axis;                         /* its index */
  double vdv_m_s175;                      /* highest axis daily VDV ("VDV(8)") */
  size_t vdv_axis;                        /* its index (meaningless when vdv_m_s175 is NaN) */
  double a8_vector_m_s2;                  /* A(8) of the vector sum, sqrt(sum_j A8_j^2) */
} lhd_wbv_exposure;

/* Daily exposure from n phases: A(8) = k sqrt(sum a_i^2 T_i / 8 h) and daily VDV =
 * k (sum VDV_i^4)^(1/4) per axis, each phase's VDV scaled to its duration. k: factors per axis
 * (NULL: seated health 1.4, 1.4, 1.0). Errors: LHD_EINVAL (NULL, n = 0, a duration not > 0, an
 * a_w negative or not finite, a VDV negative or infinite, a VDV with measured_s not > 0). */
int lhd_wbv_exposure_compute(const lhd_wbv_phase *phases, size_t n, const double *k,
                             lhd_wbv_exposure *out);

/* ---- verdicts ------------------------------------------------------------------------------ */

typedef struct {
  double a8_action_m_s2, a8_limit_m_s2;        /* daily exposure action / limit value A(8) */
  double vdv_action_m_s175, vdv_limit_m_s175;  /* the same as VDV */
} lhd_wbv_eu_values;

typedef struct {
  lhd_wbv_eu_values values;                   /* the values judged against */
  bool a8_action_exceeded, a8_limit_exceeded; /* A(8) > value */
  bool vdv_action_exceeded, vdv_limit_exceeded; /* daily VDV > value (false when VDV is NaN) */
  /* Daily exposure time, h, at the day's average intensity, after which the value is reached:
   * T = T_day (value / A8)^2 (= 8 h (value / (k a_w))^2 for one phase) and
   * T = T_day (value / VDV)^4; +inf without vibration, NaN for an unknown VDV. */
  double hours_to_a8_action, hours_to_a8_limit;
  double hours_to_vdv_action, hours_to_vdv_limit;
} lhd_wbv_eu_verdict;

/* EU 2002/44/EC verdict on the highest axis. values: NULL for the directive's values.
 * Errors: LHD_EINVAL (NULL exposure/out, values not finite and > 0). */
int lhd_wbv_eu_assess(const lhd_wbv_exposure *exposure, const lhd_wbv_eu_values *values,
                      lhd_wbv_eu_verdict *out);

enum lhd_wbv_zone {
  LHD_WBV_ZONE_BELOW = 0, /* below the caution zone: health effects not clearly documented */
  LHD_WBV_ZONE_WITHIN,    /* within (bounds inclusive): caution, potential health risk */
  LHD_WBV_ZONE_ABOVE,     /* above: health risks likely */
  LHD_WBV_ZONE_UNKNOWN    /* value not available (NaN) */
};

/* "below", "within", "above", "unknown". */
const char *lhd_wbv_zone_name(enum lhd_wbv_zone zone);

typedef struct {
  double a8_lower_m_s2, a8_upper_m_s2;       /* zone bounds at 8 h (equation B.1) */
  double vdv_lower_m_s175, vdv_upper_m_s175; /* zone bounds (equation B.2) */
} lhd_wbv_caution_bounds;

typedef struct {
  lhd_wbv_caution_bounds bounds; /* the bounds judged against */
  enum lhd_wbv_zone a8_zone;     /* highest-axis A(8) against the A(8) bounds */
  enum lhd_wbv_zone vdv_zone;    /* highest-axis daily VDV against the VDV bounds */
} lhd_wbv_caution_verdict;

/* ISO 2631-1 Annex B health guidance caution zone verdict. bounds: NULL for the defaults above.
 * Errors: LHD_EINVAL (NULL exposure/out, bounds not finite, not 0 < lower < upper). */
int lhd_wbv_caution_assess(const lhd_wbv_exposure *exposure, const lhd_wbv_caution_bounds *bounds,
                           lhd_wbv_caution_verdict *out);

/* ISO 2631-1 Annex C.2.3 comfort reactions (public transport) for an overall (comfort vector
 * sum) weighted r.m.s. value, m/s^2. The published ranges overlap, so a value can fall into two
 * classes: < 0.315 not uncomfortable; 0.315-0.63 a little uncomfortable; 0.5-1 fairly
 * uncomfortable; 0.8-1.6 uncomfortable; 1.25-2.5 very uncomfortable; > 2 extremely
 * uncomfortable (ranges inclusive). Writes up to max_labels static strings (mildest first) and
 * returns how many classes apply (0 for a negative or NaN value). labels may be NULL if
 * max_labels is 0. */
size_t lhd_wbv_comfort_classes(double av_m_s2, const char **labels, size_t max_labels);

#ifdef __cplusplus
}
#endif

#endif
