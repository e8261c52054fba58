/* Whole-body vibration metrics, daily exposure and verdicts. See lhd_wbv.h. */
#include "lhd_wbv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"

/* Samples weighted per internal step; bounds the scratch memory. */
#define BLOCK 1024

struct lhd_wbv_axis {
  lhd_weighting_filter *filter; /* NULL when the input is already weighted */
  double rate_hz;
  size_t n;            /* samples fed */
  double sum_x;        /* sum of unweighted samples */
  double sum_x2;       /* sum of unweighted squares */
  double sum_w2;       /* sum of weighted squares */
  double sum_w4;       /* sum of weighted fourth powers */
  double peak;         /* max |weighted| */
  double *ring;        /* last `window` weighted squares */
  size_t window;       /* MTVV window, samples */
  size_t pos;          /* next ring slot */
  double run;          /* sum of ring */
  double max_ms;       /* max running mean square over full windows */
  size_t total;        /* samples fed since creation (the running window's fill) */
  double block[BLOCK]; /* scratch for the weighted signal */
};

int lhd_wbv_axis_create(const lhd_wbv_axis_config *config, lhd_wbv_axis **out) {
  if (!config || !out || !isfinite(config->rate_hz) || !(config->rate_hz > 0.0) ||
      !isfinite(config->mtvv_window_s) || config->mtvv_window_s < 0.0)
    return LHD_EINVAL;
  double tau = config->mtvv_window_s > 0.0 ? config->mtvv_window_s : 1.0;
  double window = round(tau * config->rate_hz);
  if (window < 1.0 || window > 1e9) return LHD_EINVAL;
  lhd_wbv_axis *a = calloc(1, sizeof *a);
  if (!a) return LHD_ENOMEM;
  if (config->apply_weighting) {
    int rc = lhd_weighting_filter_create(config->weighting, config->rate_hz, &a->filter);
    if (rc != LHD_OK) {
      free(a);
      return rc;
    }
  }
  a->window = (size_t)window;
  a->ring = calloc(a->window, sizeof *a->ring);
  if (!a->ring) {
    lhd_wbv_axis_destroy(a);
    return LHD_ENOMEM;
  }
  a->rate_hz = config->rate_hz;
  *out = a;
  return LHD_OK;
}

void lhd_wbv_axis_destroy(lhd_wbv_axis *axis) {
  if (!axis) return;
  lhd_weighting_filter_destroy(axis->filter);
  free(axis->ring);
  free(axis);
}

/* Accumulate one block: x unweighted, w weighted, m samples. */
static void accumulate(lhd_wbv_axis *a, const double *x, const double *w, size_t m) {
  /* running totals in locals, added in sample order: the result does not depend on blocking */
  double sx = a->sum_x, sx2 = a->sum_x2, sw2 = a->sum_w2, sw4 = a->sum_w4, peak = a->peak;
  for (size_t i = 0; i < m; i++) {
    double w2 = w[i] * w[i];
    sx += x[i];
    sx2 += x[i] * x[i];
    sw2 += w2;
    sw4 += w2 * w2;
    if (fabs(w[i]) > peak) peak = fabs(w[i]);
    /* running window */
    a->run += w2 - a->ring[a->pos];
    a->ring[a->pos] = w2;
    if (++a->pos == a->window) {
      a->pos = 0;
      double s = 0.0; /* exact re-sum once per window: no drift over hours */
      for (size_t j = 0; j < a->window; j++) s += a->ring[j];
      a->run = s;
    }
    if (a->total + i + 1 >= a->window) {
      double ms = a->run > 0.0 ? a->run / (double)a->window : 0.0;
      if (ms > a->max_ms) a->max_ms = ms;
    }
  }
  a->sum_x = sx;
  a->sum_x2 = sx2;
  a->sum_w2 = sw2;
  a->sum_w4 = sw4;
  a->peak = peak;
  a->n += m;
  a->total += m;
}

void lhd_wbv_axis_restart_metrics(lhd_wbv_axis *axis) {
  if (!axis) return;
  axis->n = 0;
  axis->sum_x = axis->sum_x2 = axis->sum_w2 = axis->sum_w4 = 0.0;
  axis->peak = 0.0;
  axis->max_ms = 0.0;
}

int lhd_wbv_axis_feed(lhd_wbv_axis *axis, const double *accel_m_s2, size_t n) {
  if (!axis) return LHD_EINVAL;
  if (n == 0) return LHD_OK;
  if (!accel_m_s2) return LHD_EINVAL;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(accel_m_s2[i])) return LHD_EINVAL;
  for (size_t off = 0; off < n; off += BLOCK) {
    size_t m = n - off < BLOCK ? n - off : BLOCK;
    const double *x = accel_m_s2 + off;
    const double *w = x;
    if (axis->filter) {
      int rc = lhd_weighting_filter_process(axis->filter, x, axis->block, m);
      if (rc != LHD_OK) return rc; /* cannot happen: inputs checked above */
      w = axis->block;
    }
    accumulate(axis, x, w, m);
  }
  return LHD_OK;
}

/* Crest factor, the ratios of ISO 2631-1 6.3.3 and their verdicts from the other metrics. */
static void set_ratios(lhd_wbv_axis_metrics *m) {
  double aw = m->weighted_rms_m_s2;
  m->crest_factor = aw > 0.0 ? m->peak_m_s2 / aw : NAN;
  m->mtvv_ratio = aw > 0.0 ? m->mtvv_m_s2 / aw : NAN;
  m->vdv_ratio = aw > 0.0 ? m->vdv_m_s175 / (aw * pow(m->duration_s, 0.25)) : NAN;
  m->crest_factor_exceeded = m->crest_factor > LHD_WBV_CREST_FACTOR_LIMIT;
  m->mtvv_ratio_exceeded = m->mtvv_ratio > LHD_WBV_MTVV_RATIO_LIMIT;
  m->vdv_ratio_exceeded = m->vdv_ratio > LHD_WBV_VDV_RATIO_LIMIT;
  m->basic_method_adequate =
      !m->crest_factor_exceeded && !m->mtvv_ratio_exceeded && !m->vdv_ratio_exceeded;
}

int lhd_wbv_axis_metrics_get(const lhd_wbv_axis *axis, lhd_wbv_axis_metrics *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!axis || !out || axis->n == 0) return LHD_EINVAL;
  lhd_wbv_axis_metrics m;
  double n = (double)axis->n;
  m.samples = axis->n;
  m.duration_s = n / axis->rate_hz;
  m.mean_m_s2 = axis->sum_x / n;
  m.rms_m_s2 = sqrt(axis->sum_x2 / n);
  m.weighted_rms_m_s2 = sqrt(axis->sum_w2 / n);
  m.peak_m_s2 = axis->peak;
  m.vdv_m_s175 = pow(axis->sum_w4 / axis->rate_hz, 0.25);
  m.mtvv_m_s2 = axis->total >= axis->window ? sqrt(axis->max_ms) : NAN;
  set_ratios(&m);
  *out = m;
  return LHD_OK;
}

int lhd_wbv_axis_metrics_combine(const lhd_wbv_axis_metrics *parts, size_t n,
                                 lhd_wbv_axis_metrics *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!parts || !n || !out) return LHD_EINVAL;
  lhd_wbv_axis_metrics m;
  memset(&m, 0, sizeof m);
  double sx = 0.0, sx2 = 0.0, sw2 = 0.0, sw4 = 0.0;
  m.mtvv_m_s2 = NAN;
  for (size_t i = 0; i < n; i++) {
    const lhd_wbv_axis_metrics *p = &parts[i];
    if (!p->samples || !(p->duration_s > 0.0)) return LHD_EINVAL;
    m.samples += p->samples;
    m.duration_s += p->duration_s;
    sx += p->mean_m_s2 * p->duration_s;
    sx2 += p->rms_m_s2 * p->rms_m_s2 * p->duration_s;
    sw2 += p->weighted_rms_m_s2 * p->weighted_rms_m_s2 * p->duration_s;
    sw4 += pow(p->vdv_m_s175, 4.0);
    if (p->peak_m_s2 > m.peak_m_s2) m.peak_m_s2 = p->peak_m_s2;
    if (!isnan(p->mtvv_m_s2) && !(p->mtvv_m_s2 <= m.mtvv_m_s2)) m.mtvv_m_s2 = p->mtvv_m_s2;
  }
  m.mean_m_s2 = sx / m.duration_s;
  m.rms_m_s2 = sqrt(sx2 / m.duration_s);
  m.weighted_rms_m_s2 = sqrt(sw2 / m.duration_s);
  m.vdv_m_s175 = pow(sw4, 0.25);
  set_ratios(&m);
  *out = m;
  return LHD_OK;
}

/* ---- combining ----------------------------------------------------------------------------- */

double lhd_wbv_vector_sum(const double a[LHD_WBV_AXES], const double k[LHD_WBV_AXES]) {
  if (!a || !k) return NAN;
  double s = 0.0;
  for (int j = 0; j < LHD_WBV_AXES; j++) s += (k[j] * a[j]) * (k[j] * a[j]);
  return sqrt(s);
}

const int lhd_wbv_health_weighting[LHD_WBV_AXES] = {LHD_WEIGHTING_WD, LHD_WEIGHTING_WD,
                                                   LHD_WEIGHTING_WK};
const double lhd_wbv_health_k[LHD_WBV_AXES] = {1.4, 1.4, 1.0};

int lhd_wbv_exposure_compute(const lhd_wbv_phase *phases, size_t n, const double *k,
                             lhd_wbv_exposure *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!phases || n == 0 || !out) return LHD_EINVAL;
  if (!k) k = lhd_wbv_health_k;
  for (int j = 0; j < LHD_WBV_AXES; j++)
    if (!isfinite(k[j]) || k[j] < 0.0) return LHD_EINVAL;
  double sum_t = 0.0, sum_a2t[LHD_WBV_AXES] = {0}, sum_v4[LHD_WBV_AXES] = {0};
  for (size_t i = 0; i < n; i++) {
    const lhd_wbv_phase *p = &phases[i];
    if (!isfinite(p->duration_s) || !(p->duration_s > 0.0)) return LHD_EINVAL;
    sum_t += p->duration_s;
    for (int j = 0; j < LHD_WBV_AXES; j++) {
      if (!isfinite(p->aw_m_s2[j]) || p->aw_m_s2[j] < 0.0) return LHD_EINVAL;
      sum_a2t[j] += p->aw_m_s2[j] * p->aw_m_s2[j] * p->duration_s;
      double v = p->vdv_m_s175[j];
      if (isnan(v)) {
        sum_v4[j] = NAN;
        continue;
      }
      if (isinf(v) || v < 0.0 || !isfinite(p->measured_s) || !(p->measured_s > 0.0))
        return LHD_EINVAL;
      double v4 = v * v * v * v * (p->duration_s / p->measured_s); /* (VDV (T/Tm)^1/4)^4 */
      sum_v4[j] += v4;
    }
  }
  lhd_wbv_exposure e;
  memset(&e, 0, sizeof e);
  e.exposure_s = sum_t;
  e.a8_m_s2 = -1.0;
  e.vdv_m_s175 = -1.0;
  double v2 = 0.0;
  bool vdv_known = true;
  for (int j = 0; j < LHD_WBV_AXES; j++) {
    e.k[j] = k[j];
    e.a8_axis_m_s2[j] = k[j] * sqrt(sum_a2t[j] / LHD_WBV_T8_S);
    e.vdv_axis_m_s175[j] = k[j] * pow(sum_v4[j], 0.25);
    v2 += e.a8_axis_m_s2[j] * e.a8_axis_m_s2[j];
    if (e.a8_axis_m_s2[j] > e.a8_m_s2) {
      e.a8_m_s2 = e.a8_axis_m_s2[j];
      e.a8_axis = (size_t)j;
    }
    if (isnan(e.vdv_axis_m_s175[j])) vdv_known = false;
    else if (e.vdv_axis_m_s175[j] > e.vdv_m_s175) {
      e.vdv_m_s175 = e.vdv_axis_m_s175[j];
      e.vdv_axis = (size_t)j;
    }
  }
  if (!vdv_known) e.vdv_m_s175 = NAN; /* the highest axis is unknown if any axis is */
  e.a8_vector_m_s2 = sqrt(v2);
  *out = e;
  return LHD_OK;
}

/* ---- verdicts ------------------------------------------------------------------------------ */

/* Exposure hours after which `value` is reached, growing as T^(1/p) (p = 2 for A(8), 4 for VDV). */
static double hours_to(double value, double current, double exposure_s, int p) {
  if (isnan(current)) return NAN;
  if (!(current > 0.0)) return INFINITY;
  double r = value / current;
  double rp = p == 2 ? r * r : r * r * r * r;
  return exposure_s / 3600.0 * rp;
}

static bool positive(double x) { return isfinite(x) && x > 0.0; }

int lhd_wbv_eu_assess(const lhd_wbv_exposure *exposure, const lhd_wbv_eu_values *values,
                      lhd_wbv_eu_verdict *out) {
  if (out) memset(out, 0, sizeof *out);
  static const lhd_wbv_eu_values eu = {LHD_WBV_EU_A8_ACTION, LHD_WBV_EU_A8_LIMIT,
                                       LHD_WBV_EU_VDV_ACTION, LHD_WBV_EU_VDV_LIMIT};
  if (!exposure || !out) return LHD_EINVAL;
  if (!values) values = &eu;
  if (!positive(values->a8_action_m_s2) || !positive(values->a8_limit_m_s2) ||
      !positive(values->vdv_action_m_s175) || !positive(values->vdv_limit_m_s175))
    return LHD_EINVAL;
  lhd_wbv_eu_verdict v;
  v.values = *values;
  double a8 = exposure->a8_m_s2, vdv = exposure->vdv_m_s175, t = exposure->exposure_s;
  v.a8_action_exceeded = a8 > values->a8_action_m_s2;
  v.a8_limit_exceeded = a8 > values->a8_limit_m_s2;
  v.vdv_action_exceeded = vdv > values->vdv_action_m_s175;
  v.vdv_limit_exceeded = vdv > values->vdv_limit_m_s175;
  v.hours_to_a8_action = hours_to(values->a8_action_m_s2, a8, t, 2);
  v.hours_to_a8_limit = hours_to(values->a8_limit_m_s2, a8, t, 2);
  v.hours_to_vdv_action = hours_to(values->vdv_action_m_s175, vdv, t, 4);
  v.hours_to_vdv_limit = hours_to(values->vdv_limit_m_s175, vdv, t, 4);
  *out = v;
  return LHD_OK;
}

const char *lhd_wbv_zone_name(enum lhd_wbv_zone zone) {
  switch (zone) {
  case LHD_WBV_ZONE_BELOW: return "below";
  case LHD_WBV_ZONE_WITHIN: return "within";
  case LHD_WBV_ZONE_ABOVE: return "above";
  default: return "unknown";
  }
}

static enum lhd_wbv_zone zone_of(double x, double lower, double upper) {
  if (isnan(x)) return LHD_WBV_ZONE_UNKNOWN;
  if (x < lower) return LHD_WBV_ZONE_BELOW;
  if (x > upper) return LHD_WBV_ZONE_ABOVE;
  return LHD_WBV_ZONE_WITHIN;
}

int lhd_wbv_caution_assess(const lhd_wbv_exposure *exposure, const lhd_wbv_caution_bounds *bounds,
                           lhd_wbv_caution_verdict *out) {
  if (out) memset(out, 0, sizeof *out);
  static const lhd_wbv_caution_bounds iso = {LHD_WBV_CAUTION_A8_LOWER, LHD_WBV_CAUTION_A8_UPPER,
                                             LHD_WBV_CAUTION_VDV_LOWER, LHD_WBV_CAUTION_VDV_UPPER};
  if (!exposure || !out) return LHD_EINVAL;
  if (!bounds) bounds = &iso;
  if (!positive(bounds->a8_lower_m_s2) || !positive(bounds->a8_upper_m_s2) ||
      !(bounds->a8_lower_m_s2 < bounds->a8_upper_m_s2) || !positive(bounds->vdv_lower_m_s175) ||
      !positive(bounds->vdv_upper_m_s175) ||
      !(bounds->vdv_lower_m_s175 < bounds->vdv_upper_m_s175))
    return LHD_EINVAL;
  out->bounds = *bounds;
  out->a8_zone = zone_of(exposure->a8_m_s2, bounds->a8_lower_m_s2, bounds->a8_upper_m_s2);
  out->vdv_zone = zone_of(exposure->vdv_m_s175, bounds->vdv_lower_m_s175, bounds->vdv_upper_m_s175);
  return LHD_OK;
}

size_t lhd_wbv_comfort_classes(double av_m_s2, const char **labels, size_t max_labels) {
  static const struct {
    double lo, hi; /* inclusive; the first is strictly below 0.315, the last strictly above 2 */
    const char *label;
  } classes[] = {
      {-1.0, 0.315, "not uncomfortable"},   {0.315, 0.63, "a little uncomfortable"},
      {0.5, 1.0, "fairly uncomfortable"},   {0.8, 1.6, "uncomfortable"},
      {1.25, 2.5, "very uncomfortable"},    {2.0, INFINITY, "extremely uncomfortable"},
  };
  size_t n_classes = sizeof classes / sizeof classes[0], count = 0;
  if (!(av_m_s2 >= 0.0)) return 0;
  for (size_t i = 0; i < n_classes; i++) {
    bool in;
    if (i == 0) in = av_m_s2 < classes[i].hi;
    else if (i == n_classes - 1) in = av_m_s2 > classes[i].lo;
    else in = av_m_s2 >= classes[i].lo && av_m_s2 <= classes[i].hi;
    if (!in) continue;
    if (labels && count < max_labels) labels[count] = classes[i].label;
    count++;
  }
  return count;
}
