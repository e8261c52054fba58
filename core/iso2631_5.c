/* ISO 2631-5:2018 spinal dose and Annex C risk. See lhd_iso2631_5.h for the sources. */
#include "lhd_iso2631_5.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"

#define TWO_PI 6.283185307179586476925286766559
#define SQRT2 1.4142135623730950488016887242097
#define EXPONENT 6.0

const lhd_iso2631_5_pair lhd_iso2631_5_zero = {34.0, 0.35};
const lhd_iso2631_5_pair lhd_iso2631_5_poles[LHD_ISO2631_5_POLES] = {
    {31.0, 0.21}, {230.0, 0.88}, {260.0, 0.80}, {320.0, 0.40}, {380.0, 0.75}, {420.0, 0.65}};

/* Annex C constants per sex (lhd_iso2631_5.h). */
typedef struct {
  double mz, s_age, alpha, beta, r10, r50, r90;
} sex_constants;
static const sex_constants annex_c[2] = {
    [LHD_ISO2631_5_MALE] = {0.029, 0.052, 1.613, 2.799, 0.72, 1.42, 2.17},
    [LHD_ISO2631_5_FEMALE] = {0.025, 0.039, 0.959, 3.709, 0.52, 0.87, 1.20},
};
#define SU_INTERCEPT_MPA 6.75

int lhd_iso2631_5_transfer(double f_hz, double *re, double *im) {
  if (!re || !im || !isfinite(f_hz)) return LHD_EINVAL;
  double w = TWO_PI * f_hz;
  /* factor 1 + 2 zeta j w/wk - (w/wk)^2 */
  double nr = 1.0 - pow(w / lhd_iso2631_5_zero.omega_rad_s, 2.0);
  double ni = 2.0 * lhd_iso2631_5_zero.zeta * w / lhd_iso2631_5_zero.omega_rad_s;
  double dr = 1.0, di = 0.0;
  for (int k = 0; k < LHD_ISO2631_5_POLES; k++) {
    double x = w / lhd_iso2631_5_poles[k].omega_rad_s;
    double fr = 1.0 - x * x, fi = 2.0 * lhd_iso2631_5_poles[k].zeta * x;
    double r = dr * fr - di * fi;
    di = dr * fi + di * fr;
    dr = r;
  }
  double d2 = dr * dr + di * di;
  *re = (nr * dr + ni * di) / d2;
  *im = (ni * dr - nr * di) / d2;
  return LHD_OK;
}

/* ---- digital filter ------------------------------------------------------------------------ */

/* Sections: the conditioning high-pass (optional), the zero with the first pole pair, then the
 * other five pole pairs. */
#define MAX_SECTIONS (LHD_ISO2631_5_POLES + 1)

typedef struct {
  double b0, b1, b2, a1, a2; /* y = b0 x + s1; s1 = b1 x - a1 y + s2; s2 = b2 x - a2 y */
  double gain0;              /* gain at 0 Hz */
} zsection;

struct lhd_iso2631_5_z {
  double rate_hz;
  size_t count;
  zsection sec[MAX_SECTIONS];
  double s1[MAX_SECTIONS], s2[MAX_SECTIONS];
  bool primed;
  double *pre;    /* conditioning: the first samples, held until their mean primes the filter */
  size_t pre_n, pre_cap;
  size_t samples;
  size_t peaks;
  double max_peak, sum6;
  bool in_run;    /* the response is positive: a peak is open */
  double run_max; /* its maximum so far */
};

/* Bilinear transform of (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0) with s = K (1 - 1/z) /
 * (1 + 1/z). */
static zsection bilinear(const double n[3], const double d[3], double K) {
  double K2 = K * K;
  double b0 = n[2] * K2 + n[1] * K + n[0], b1 = 2.0 * (n[0] - n[2] * K2),
         b2 = n[2] * K2 - n[1] * K + n[0];
  double a0 = d[2] * K2 + d[1] * K + d[0], a1 = 2.0 * (d[0] - d[2] * K2),
         a2 = d[2] * K2 - d[1] * K + d[0];
  zsection s = {b0 / a0, b1 / a0, b2 / a0, a1 / a0, a2 / a0, 0.0};
  s.gain0 = (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2);
  return s;
}

/* The pre-warp constant that maps the analog angular frequency w onto itself. */
static double prewarp(double w, double rate_hz) { return w / tan(w / (2.0 * rate_hz)); }

/* Factor 1 + 2 zeta s/w + (s/w)^2 as coefficients {c0, c1, c2}. */
static void factor(const lhd_iso2631_5_pair *p, double c[3]) {
  c[0] = 1.0;
  c[1] = 2.0 * p->zeta / p->omega_rad_s;
  c[2] = 1.0 / (p->omega_rad_s * p->omega_rad_s);
}

int lhd_iso2631_5_z_create(double rate_hz, bool condition, lhd_iso2631_5_z **out) {
  if (!out || !isfinite(rate_hz)) return LHD_EINVAL;
  if (!(rate_hz >= LHD_ISO2631_5_MIN_RATE_HZ)) return LHD_ERANGE;
  lhd_iso2631_5_z *z = calloc(1, sizeof *z);
  if (!z) return LHD_ENOMEM;
  z->rate_hz = rate_hz;
  z->primed = !condition; /* no conditioning: the signal is taken to start from rest */
  if (condition) {
    double n_pre = ceil(LHD_ISO2631_5_PRIME_S * rate_hz);
    z->pre_cap = n_pre < 1.0 ? 1 : n_pre > 1e6 ? 1000000 : (size_t)n_pre;
    if (!(z->pre = malloc(z->pre_cap * sizeof *z->pre))) {
      free(z);
      return LHD_ENOMEM;
    }
    double wc = TWO_PI * LHD_ISO2631_5_HIGHPASS_HZ;
    const double n[3] = {0.0, 0.0, 1.0}, d[3] = {wc * wc, SQRT2 * wc, 1.0};
    z->sec[z->count++] = bilinear(n, d, prewarp(wc, rate_hz));
  }
  double n[3], d[3];
  const double one[3] = {1.0, 0.0, 0.0};
  factor(&lhd_iso2631_5_zero, n);
  for (int k = 0; k < LHD_ISO2631_5_POLES; k++) {
    factor(&lhd_iso2631_5_poles[k], d);
    z->sec[z->count++] = bilinear(k == 0 ? n : one, d,
                                  prewarp(lhd_iso2631_5_poles[k].omega_rad_s, rate_hz));
  }
  *out = z;
  return LHD_OK;
}

void lhd_iso2631_5_z_destroy(lhd_iso2631_5_z *z) {
  if (!z) return;
  free(z->pre);
  free(z);
}

int lhd_iso2631_5_z_response(const lhd_iso2631_5_z *z, double f_hz, double *re, double *im) {
  if (!z || !re || !im || !isfinite(f_hz)) return LHD_EINVAL;
  /* each section (b0 + b1 q + b2 q^2) / (1 + a1 q + a2 q^2) at q = exp(-j theta) */
  double th = TWO_PI * f_hz / z->rate_hz, c1 = cos(th), s1 = -sin(th), c2 = cos(2 * th),
         s2 = -sin(2 * th);
  double hr = 1.0, hi = 0.0;
  for (size_t k = 0; k < z->count; k++) {
    const zsection *s = &z->sec[k];
    double nr = s->b0 + s->b1 * c1 + s->b2 * c2, ni = s->b1 * s1 + s->b2 * s2;
    double dr = 1.0 + s->a1 * c1 + s->a2 * c2, di = s->a1 * s1 + s->a2 * s2;
    double d2 = dr * dr + di * di;
    double qr = (nr * dr + ni * di) / d2, qi = (ni * dr - nr * di) / d2;
    double r = hr * qr - hi * qi;
    hi = hr * qi + hi * qr;
    hr = r;
  }
  *re = hr;
  *im = hi;
  return LHD_OK;
}

/* Steady state of every section for a constant input x. */
static void prime(lhd_iso2631_5_z *z, double x) {
  for (size_t k = 0; k < z->count; k++) {
    const zsection *s = &z->sec[k];
    double y = s->gain0 * x;
    z->s2[k] = s->b2 * x - s->a2 * y;
    z->s1[k] = s->b1 * x - s->a1 * y + z->s2[k];
    x = y;
  }
  z->primed = true;
}

static void close_run(lhd_iso2631_5_z *z) {
  if (!z->in_run) return;
  z->peaks++;
  z->sum6 += pow(z->run_max, EXPONENT);
  if (z->run_max > z->max_peak) z->max_peak = z->run_max;
  z->in_run = false;
}

/* Filter one sample and follow the positive runs of the response. */
static void step(lhd_iso2631_5_z *z, double x) {
  for (size_t k = 0; k < z->count; k++) {
    const zsection *s = &z->sec[k];
    double y = s->b0 * x + z->s1[k];
    z->s1[k] = s->b1 * x - s->a1 * y + z->s2[k];
    z->s2[k] = s->b2 * x - s->a2 * y;
    x = y;
  }
  if (x > 0.0) {
    if (!z->in_run || x > z->run_max) z->run_max = x;
    z->in_run = true;
  } else {
    close_run(z);
  }
}

/* Prime the filters with the mean of the held first samples and filter them. */
static void flush_pre(lhd_iso2631_5_z *z) {
  if (z->primed || !z->pre_n) return;
  double mean = 0.0;
  for (size_t i = 0; i < z->pre_n; i++) mean += z->pre[i];
  prime(z, mean / (double)z->pre_n);
  for (size_t i = 0; i < z->pre_n; i++) step(z, z->pre[i]);
  z->pre_n = 0;
}

int lhd_iso2631_5_z_feed(lhd_iso2631_5_z *z, const double *a, size_t n) {
  if (!z || (n > 0 && !a)) return LHD_EINVAL;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(a[i])) return LHD_EINVAL;
  for (size_t i = 0; i < n; i++) {
    if (!z->primed) {
      z->pre[z->pre_n++] = a[i];
      if (z->pre_n == z->pre_cap) flush_pre(z);
      continue;
    }
    step(z, a[i]);
  }
  z->samples += n;
  return LHD_OK;
}

void lhd_iso2631_5_z_restart(lhd_iso2631_5_z *z) {
  if (!z) return;
  flush_pre(z);
  close_run(z);
  if (z->pre) {
    z->primed = false;
  } else {
    memset(z->s1, 0, sizeof z->s1);
    memset(z->s2, 0, sizeof z->s2);
  }
}

int lhd_iso2631_5_z_dose(const lhd_iso2631_5_z *z, lhd_iso2631_5_dose *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!z || !out) return LHD_EINVAL;
  lhd_iso2631_5_z closed = *z; /* shares z->pre, which flush_pre only reads */
  flush_pre(&closed);
  close_run(&closed);
  out->samples = closed.samples;
  out->duration_s = (double)closed.samples / closed.rate_hz;
  out->peaks = closed.peaks;
  out->max_peak_m_s2 = closed.max_peak;
  out->sum_peak6 = closed.sum6;
  out->dz_m_s2 = LHD_ISO2631_5_DOSE_FACTOR * pow(closed.sum6, 1.0 / EXPONENT);
  return LHD_OK;
}

int lhd_iso2631_5_dose_of(const double *a, size_t n, double rate_hz, bool condition,
                          lhd_iso2631_5_dose *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!out) return LHD_EINVAL;
  lhd_iso2631_5_z *z = NULL;
  int rc = lhd_iso2631_5_z_create(rate_hz, condition, &z);
  if (!rc) rc = lhd_iso2631_5_z_feed(z, a, n);
  if (!rc) rc = lhd_iso2631_5_z_dose(z, out);
  lhd_iso2631_5_z_destroy(z);
  return rc;
}

double lhd_iso2631_5_dz_from_peaks(const double *peaks, size_t n) {
  if (n > 0 && !peaks) return NAN;
  double sum = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(peaks[i]) || peaks[i] < 0.0) return NAN;
    sum += pow(peaks[i], EXPONENT);
  }
  return LHD_ISO2631_5_DOSE_FACTOR * pow(sum, 1.0 / EXPONENT);
}

int lhd_iso2631_5_daily_dose(const lhd_iso2631_5_task *t, size_t n, double *dzd) {
  if (!t || !n || !dzd) return LHD_EINVAL;
  double sum = 0.0;
  for (size_t j = 0; j < n; j++) {
    if (!isfinite(t[j].dz_m_s2) || t[j].dz_m_s2 < 0.0 || !isfinite(t[j].measured_s) ||
        !(t[j].measured_s > 0.0) || !isfinite(t[j].daily_s) || !(t[j].daily_s > 0.0))
      return LHD_EINVAL;
    sum += pow(t[j].dz_m_s2, EXPONENT) * (t[j].daily_s / t[j].measured_s);
  }
  *dzd = pow(sum, 1.0 / EXPONENT);
  return LHD_OK;
}

/* ---- Annex C ------------------------------------------------------------------------------- */

const char *lhd_iso2631_5_sex_name(enum lhd_iso2631_5_sex sex) {
  return sex == LHD_ISO2631_5_FEMALE ? "female" : sex == LHD_ISO2631_5_MALE ? "male" : "?";
}

int lhd_iso2631_5_sex_parse(const char *text, enum lhd_iso2631_5_sex *out) {
  if (!text || !out) return LHD_EINVAL;
  if (!strcmp(text, "male") || !strcmp(text, "m")) *out = LHD_ISO2631_5_MALE;
  else if (!strcmp(text, "female") || !strcmp(text, "f")) *out = LHD_ISO2631_5_FEMALE;
  else return LHD_EINVAL;
  return LHD_OK;
}

int lhd_iso2631_5_person_option(lhd_iso2631_5_person *p, const char *name, const char *value,
                                lhd_diag *diag) {
  static const char *const names[] = {"sex", "start-age", "years", "days-per-year"};
  static const char *const wants[] = {"male or female", "an age in years, 0 to 100",
                                      "a whole number of years, 1 to 80",
                                      "a number of days, 1 to 366"};
  static const double lo[] = {0, 0, 1, 1}, hi[] = {0, 100, 80, 366};
  if (!p || !name || !value) return LHD_EINVAL;
  int k = 0;
  while (k < 4 && strcmp(name, names[k])) k++;
  if (k == 4) return 1;
  char *end;
  double v = strtod(value, &end);
  int ok = k == 0 ? lhd_iso2631_5_sex_parse(value, &p->sex) == LHD_OK
                  : end != value && !*end && isfinite(v) && v >= lo[k] && v <= hi[k] &&
                        (k != 2 || v == floor(v));
  if (!ok) {
    lhd_diag_set(diag, "--%s wants %s, not '%s'", name, wants[k], value);
    return LHD_EINVAL;
  }
  if (k == 1) p->start_age_years = v;
  else if (k == 2) p->years = (unsigned)v;
  else if (k == 3) p->days_per_year = v;
  return 0;
}

double lhd_iso2631_5_probability(double r, enum lhd_iso2631_5_sex sex) {
  if (isnan(r) || (sex != LHD_ISO2631_5_MALE && sex != LHD_ISO2631_5_FEMALE)) return NAN;
  if (r <= 0.0) return 0.0;
  const sex_constants *c = &annex_c[sex];
  return -expm1(-pow(r / c->alpha, c->beta));
}

int lhd_iso2631_5_assess(double dzd, const lhd_iso2631_5_person *p, lhd_iso2631_5_risk *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!p || !out || !isfinite(dzd) || dzd < 0.0 ||
      (p->sex != LHD_ISO2631_5_MALE && p->sex != LHD_ISO2631_5_FEMALE) ||
      !isfinite(p->start_age_years) || p->start_age_years < 0.0 || p->years < 1 ||
      p->years > 200 || !isfinite(p->days_per_year) || !(p->days_per_year > 0.0) ||
      p->days_per_year > 366.0)
    return LHD_EINVAL;
  const sex_constants *c = &annex_c[p->sex];
  out->person = *p;
  out->dzd_m_s2 = dzd;
  out->mz_mpa_per_m_s2 = c->mz;
  out->s_stat_mpa = c->mz * LHD_ISO2631_5_GRAVITY;
  out->sd_mpa = c->mz * dzd;
  out->r_10 = c->r10;
  out->r_50 = c->r50;
  out->r_90 = c->r90;
  double num = out->sd_mpa * pow(p->days_per_year, 1.0 / EXPONENT), sum = 0.0;
  for (unsigned i = 0; i < p->years; i++) {
    double margin = SU_INTERCEPT_MPA - c->s_age * (p->start_age_years + i) - out->s_stat_mpa;
    if (!(margin > 0.0)) return LHD_ERANGE;
    sum += pow(num / margin, EXPONENT);
  }
  out->r = pow(sum, 1.0 / EXPONENT);
  out->p_injury = lhd_iso2631_5_probability(out->r, p->sex);
  return LHD_OK;
}
