/* ISO 2631-1 / ISO 8041 frequency weightings: analog sections, response, digital filters.
 * See lhd_weighting.h for the definitions and the digital design. */
#include "lhd_weighting.h"

#include <ctype.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"

#define TWO_PI 6.283185307179586476925286766559
#define SQRT2 1.4142135623730950488016887242097

/* Minimum and maximum rate as multiples of f2 (see the header). */
#define MIN_RATE_PER_F2 2.5
#define MAX_RATE_PER_F2 1e4
/* Magnitude fit band of each digital section: [f2 * FIT_LO_PER_F2, f2], FIT_POINTS log-spaced. */
#define FIT_LO_PER_F2 1e-3
#define FIT_POINTS 200

/* docs/architecture.md (ISO 8041:2005 Table 3.1; ISO 2631-1:1997 Annex A; Wb: BS 6841 and
 * ISO 2631-4:2001 Table A.1). */
static const lhd_weighting_params weighting_params[LHD_WEIGHTING_COUNT] = {
    [LHD_WEIGHTING_WK] = {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0},
    [LHD_WEIGHTING_WD] = {0.4, 100.0, 2.0, 2.0, 0.63, INFINITY, 1.0, INFINITY, 1.0, 1.0},
    [LHD_WEIGHTING_WF] = {0.08, 0.63, INFINITY, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0},
    [LHD_WEIGHTING_WC] = {0.4, 100.0, 8.0, 8.0, 0.63, INFINITY, 1.0, INFINITY, 1.0, 1.0},
    [LHD_WEIGHTING_WE] = {0.4, 100.0, 1.0, 1.0, 0.63, INFINITY, 1.0, INFINITY, 1.0, 1.0},
    [LHD_WEIGHTING_WJ] = {0.4, 100.0, INFINITY, INFINITY, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0},
    [LHD_WEIGHTING_WB] = {0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024},
};

static const char *const weighting_names[LHD_WEIGHTING_COUNT] = {
    [LHD_WEIGHTING_WK] = "Wk", [LHD_WEIGHTING_WD] = "Wd", [LHD_WEIGHTING_WF] = "Wf",
    [LHD_WEIGHTING_WC] = "Wc", [LHD_WEIGHTING_WE] = "We", [LHD_WEIGHTING_WJ] = "Wj",
    [LHD_WEIGHTING_WB] = "Wb",
};

struct lhd_weighting_filter {
  enum lhd_weighting weighting;
  double rate_hz;
  size_t count;                                  /* number of sections */
  lhd_zbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];   /* coefficients */
  double s1[LHD_WEIGHTING_MAX_SECTIONS];         /* transposed direct form II state */
  double s2[LHD_WEIGHTING_MAX_SECTIONS];
  bool primed;                                   /* state set from the first sample */
};

static bool valid_weighting(enum lhd_weighting w) {
  return (int)w >= 0 && (int)w < (int)LHD_WEIGHTING_COUNT;
}

const char *lhd_weighting_name(enum lhd_weighting w) {
  return valid_weighting(w) ? weighting_names[w] : "?";
}

int lhd_weighting_parse(const char *name, enum lhd_weighting *out) {
  if (!name || !out) return LHD_EINVAL;
  const char *p = name;
  if ((p[0] == 'W' || p[0] == 'w') && p[1] != '\0') p++;
  if (p[0] == '\0' || p[1] != '\0') return LHD_EINVAL;
  for (int i = 0; i < (int)LHD_WEIGHTING_COUNT; i++) {
    if (tolower((unsigned char)p[0]) == weighting_names[i][1]) {
      *out = (enum lhd_weighting)i;
      return LHD_OK;
    }
  }
  return LHD_EINVAL;
}

int lhd_weighting_get_params(enum lhd_weighting w, lhd_weighting_params *out) {
  if (!valid_weighting(w) || !out) return LHD_EINVAL;
  *out = weighting_params[w];
  return LHD_OK;
}

/* Build the analog sections of w (valid) into sec; returns the count. */
static size_t build_sections(enum lhd_weighting w, lhd_sbiquad *sec) {
  const lhd_weighting_params *p = &weighting_params[w];
  size_t n = 0;
  double w1 = TWO_PI * p->f1_hz, w2 = TWO_PI * p->f2_hz;
  /* Hh = s^2 / (s^2 + sqrt2 w1 s + w1^2) */
  sec[n++] = (lhd_sbiquad){{1.0, 0.0, 0.0}, {1.0, SQRT2 * w1, w1 * w1}};
  /* K Hl = K w2^2 / (s^2 + sqrt2 w2 s + w2^2) */
  sec[n++] = (lhd_sbiquad){{0.0, 0.0, p->gain * w2 * w2}, {1.0, SQRT2 * w2, w2 * w2}};
  if (isfinite(p->f4_hz)) {
    /* Ht = (w4^2/w3) (s + w3) / (s^2 + w4/Q4 s + w4^2), or w4^2 / (...) when f3 = inf */
    double w4 = TWO_PI * p->f4_hz;
    lhd_sbiquad t = {{0.0, 0.0, w4 * w4}, {1.0, w4 / p->q4, w4 * w4}};
    if (isfinite(p->f3_hz)) t.b[1] = w4 * w4 / (TWO_PI * p->f3_hz);
    sec[n++] = t;
  }
  if (isfinite(p->f5_hz)) {
    /* Hs = (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2) */
    double w5 = TWO_PI * p->f5_hz, w6 = TWO_PI * p->f6_hz;
    sec[n++] = (lhd_sbiquad){{1.0, w5 / p->q5, w5 * w5}, {1.0, w6 / p->q6, w6 * w6}};
  }
  return n;
}

int lhd_weighting_analog_sections(enum lhd_weighting w, lhd_sbiquad *sections, size_t *count) {
  if (!valid_weighting(w) || !sections || !count) return LHD_EINVAL;
  *count = build_sections(w, sections);
  return LHD_OK;
}

/* Complex multiply (ar + j ai) *= (br + j bi). */
static void cmul(double *ar, double *ai, double br, double bi) {
  double r = *ar * br - *ai * bi;
  *ai = *ar * bi + *ai * br;
  *ar = r;
}

int lhd_weighting_response(enum lhd_weighting w, double f_hz, double *re, double *im) {
  if (!valid_weighting(w) || !isfinite(f_hz) || !re || !im) return LHD_EINVAL;
  lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
  size_t n = build_sections(w, sec);
  double om = TWO_PI * f_hz, om2 = om * om;
  double nr = 1.0, ni = 0.0, dr = 1.0, di = 0.0;
  for (size_t k = 0; k < n; k++) {
    cmul(&nr, &ni, sec[k].b[2] - sec[k].b[0] * om2, sec[k].b[1] * om);
    cmul(&dr, &di, sec[k].a[2] - sec[k].a[0] * om2, sec[k].a[1] * om);
  }
  /* H = N / D; D != 0 on the imaginary axis (Hurwitz denominators). */
  double d2 = dr * dr + di * di;
  *re = (nr * dr + ni * di) / d2;
  *im = (ni * dr - nr * di) / d2;
  return LHD_OK;
}

double lhd_weighting_magnitude(enum lhd_weighting w, double f_hz) {
  double re, im;
  if (lhd_weighting_response(w, f_hz, &re, &im) != LHD_OK) return NAN;
  return hypot(re, im);
}

double lhd_weighting_min_rate(enum lhd_weighting w) {
  return valid_weighting(w) ? MIN_RATE_PER_F2 * weighting_params[w].f2_hz : NAN;
}

double lhd_weighting_max_rate(enum lhd_weighting w) {
  return valid_weighting(w) ? MAX_RATE_PER_F2 * weighting_params[w].f2_hz : NAN;
}

/* ---- digital design ---------------------------------------------------------------------- */

/* Matched-z denominator of a monic analog denominator a (Hurwitz) at sample period T: poles
 * exp(p T), kept as the pole pair (radius, angle) or two real radii so that |A(e^jw)|^2 can be
 * evaluated without cancellation (poles crowd z = 1 at high rates). */
typedef struct {
  double a1, a2;        /* 1 + a1 z^-1 + a2 z^-2 */
  bool complex_pair;    /* r e^{+-j theta} or two real poles r, r2 */
  double r, r2, theta;  /* radii and angle */
  double one_minus_r, one_minus_r2;
} matched_poles;

static void matched_denominator(const double a[3], double T, matched_poles *m) {
  double disc = a[1] * a[1] - 4.0 * a[2];
  if (disc < 0.0) {
    double sigma = -0.5 * a[1], wd = 0.5 * sqrt(-disc);
    m->complex_pair = true;
    m->r = m->r2 = exp(sigma * T);
    m->one_minus_r = m->one_minus_r2 = -expm1(sigma * T);
    m->theta = wd * T;
    m->a1 = -2.0 * m->r * cos(m->theta);
    m->a2 = m->r * m->r;
  } else {
    double sq = sqrt(disc), p1 = 0.5 * (-a[1] + sq), p2 = 0.5 * (-a[1] - sq);
    m->complex_pair = false;
    m->r = exp(p1 * T);
    m->r2 = exp(p2 * T);
    m->one_minus_r = -expm1(p1 * T);
    m->one_minus_r2 = -expm1(p2 * T);
    m->theta = 0.0;
    m->a1 = -(m->r + m->r2);
    m->a2 = m->r * m->r2;
  }
}

/* |A(e^jw)|^2 = |1 - p1 e^-jw|^2 |1 - p2 e^-jw|^2, each |1 - r e^{j phi}|^2 written as
 * (1 - r)^2 + 4 r sin^2(phi / 2). */
static double denominator_mag2(const matched_poles *m, double wT) {
  double s1 = sin(0.5 * (m->theta - wT)), s2 = sin(0.5 * (m->theta + wT));
  double f1 = m->one_minus_r * m->one_minus_r + 4.0 * m->r * s1 * s1;
  double f2 = m->one_minus_r2 * m->one_minus_r2 + 4.0 * m->r2 * s2 * s2;
  return f1 * f2;
}

/* |analog section|^2 at angular frequency om (rad/s). */
static double section_mag2(const lhd_sbiquad *s, double om) {
  double om2 = om * om;
  double nr = s->b[2] - s->b[0] * om2, ni = s->b[1] * om;
  double dr = s->a[2] - s->a[0] * om2, di = s->a[1] * om;
  return (nr * nr + ni * ni) / (dr * dr + di * di);
}

/* Matched section: poles by the matched z transform; numerator from its squared magnitude
 *   |B(e^jw)|^2 = B0 (1 - p) + u p + v p^2,   p = sin^2(w/2),
 * with B0 = |H(0)|^2 |A(1)|^2 (DC gain exact) and (u, v) by relative least squares against
 * |H(j om)|^2 |A(e^jw)|^2 over [f_lo, f_hi]. In Vicanek's parametrisation ("Matched second order
 * digital filters", 2016) B0 = (b0+b1+b2)^2, B1 = (b0-b1+b2)^2 = u + v, B2 = -4 b0 b2 = -v/4,
 * which gives a real factor b0 + b1 z^-1 + b2 z^-2 in closed form. The high pass (double zero at
 * s = 0) keeps B0 = u = 0, i.e. b = g (1, -2, 1) with g^2 = v/16.
 * Returns false when no real factor exists (never for the built-in weightings). */
static bool matched_section(const lhd_sbiquad *s, double rate, double f_lo, double f_hi,
                            lhd_zbiquad *z) {
  double T = 1.0 / rate;
  matched_poles mp;
  matched_denominator(s->a, T, &mp);
  double a1 = mp.a1, a2 = mp.a2;
  bool highpass = s->b[2] == 0.0 && s->b[1] == 0.0;
  if (s->b[2] == 0.0 && !highpass) return false; /* single zero at DC: not used by any weighting */
  double dc_gain = s->b[2] / s->a[2];
  double B0 = highpass ? 0.0 : dc_gain * dc_gain * denominator_mag2(&mp, 0.0);
  double m00 = 0.0, m01 = 0.0, m11 = 0.0, r0 = 0.0, r1 = 0.0;
  for (int i = 0; i < FIT_POINTS; i++) {
    double f = f_lo * pow(f_hi / f_lo, (double)i / (FIT_POINTS - 1));
    double wT = TWO_PI * f * T, sh = sin(0.5 * wT), p = sh * sh, q = 1.0 - p;
    double target = section_mag2(s, TWO_PI * f) * denominator_mag2(&mp, wT);
    if (!(target > 0.0)) return false;
    double g0 = p / target, g1 = p * p / target, r = (target - B0 * q) / target;
    m00 += g0 * g0;
    m01 += g0 * g1;
    m11 += g1 * g1;
    r0 += g0 * r;
    r1 += g1 * r;
  }
  if (highpass) {
    double v = r1 / m11;
    if (!(v > 0.0)) return false;
    double g = 0.25 * sqrt(v);
    *z = (lhd_zbiquad){g, -2.0 * g, g, a1, a2};
    return true;
  }
  /* column-scaled 2x2 normal equations for (u, v) */
  double c0 = sqrt(m00), c1 = sqrt(m11), m = m01 / (c0 * c1), det = 1.0 - m * m;
  if (!(det > 1e-14)) return false;
  double u = (r0 / c0 - m * r1 / c1) / det / c0;
  double v = (r1 / c1 - m * r0 / c0) / det / c1;
  double B1 = u + v, B2 = -0.25 * v;
  /* |B(-1)|^2 of a low pass is ~0 and may come out as -1e-11 from rounding */
  if (B1 < 0.0 && B1 > -1e-6 * (B0 + fabs(u) + fabs(v))) B1 = 0.0;
  if (!(B1 >= 0.0)) return false;
  double sb0 = sqrt(B0), sb1 = sqrt(B1);
  for (int sign = 1; sign >= -1; sign -= 2) {
    double W = 0.5 * (sb0 + sign * sb1), q = W * W + B2;
    if (q < 0.0 && q > -1e-9 * W * W) q = 0.0;
    if (!(q >= 0.0)) continue;
    double b0 = 0.5 * (W + sqrt(q));
    if (!(fabs(b0) > 0.0)) continue;
    *z = (lhd_zbiquad){b0, 0.5 * (sb0 - sign * sb1), -B2 / (4.0 * b0), a1, a2};
    return true;
  }
  return false;
}

int lhd_weighting_filter_create(enum lhd_weighting w, double rate_hz, lhd_weighting_filter **out) {
  if (!valid_weighting(w) || !isfinite(rate_hz) || !(rate_hz > 0.0) || !out) return LHD_EINVAL;
  /* a hair of slack so that exactly 2.5 f2 (e.g. 250 Hz) is accepted despite rounding */
  if (rate_hz < lhd_weighting_min_rate(w) * (1.0 - 1e-12) || rate_hz > lhd_weighting_max_rate(w))
    return LHD_ERANGE;
  lhd_weighting_filter *f = calloc(1, sizeof *f);
  if (!f) return LHD_ENOMEM;
  f->weighting = w;
  f->rate_hz = rate_hz;
  lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
  f->count = build_sections(w, sec);
  double f2 = weighting_params[w].f2_hz;
  for (size_t k = 0; k < f->count; k++) {
    if (!matched_section(&sec[k], rate_hz, FIT_LO_PER_F2 * f2, f2, &f->sec[k])) {
      free(f); /* not reached for the built-in weightings within the rate range */
      return LHD_ENUMERIC;
    }
  }
  f->primed = false;
  *out = f;
  return LHD_OK;
}

void lhd_weighting_filter_destroy(lhd_weighting_filter *filter) { free(filter); }

void lhd_weighting_filter_reset(lhd_weighting_filter *filter) {
  if (!filter) return;
  for (size_t k = 0; k < filter->count; k++) filter->s1[k] = filter->s2[k] = 0.0;
  filter->primed = false;
}

/* Steady state of every section for a constant input x (transposed direct form II). */
static void prime(lhd_weighting_filter *f, double x) {
  for (size_t k = 0; k < f->count; k++) {
    const lhd_zbiquad *c = &f->sec[k];
    double den = 1.0 + c->a1 + c->a2;
    double y = (c->b0 + c->b1 + c->b2) * x / den; /* exactly 0 after the high pass */
    f->s2[k] = c->b2 * x - c->a2 * y;
    f->s1[k] = c->b1 * x - c->a1 * y + f->s2[k];
    x = y;
  }
  f->primed = true;
}

int lhd_weighting_filter_process(lhd_weighting_filter *filter, const double *in, double *out,
                                 size_t n) {
  if (!filter) return LHD_EINVAL;
  if (n == 0) return LHD_OK;
  if (!in || !out) return LHD_EINVAL;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(in[i])) return LHD_EINVAL;
  if (in != out) memcpy(out, in, n * sizeof *out);
  if (!filter->primed) prime(filter, out[0]);
  for (size_t k = 0; k < filter->count; k++) {
    const double b0 = filter->sec[k].b0, b1 = filter->sec[k].b1, b2 = filter->sec[k].b2;
    const double a1 = filter->sec[k].a1, a2 = filter->sec[k].a2;
    double s1 = filter->s1[k], s2 = filter->s2[k];
    for (size_t i = 0; i < n; i++) {
      double x = out[i];
      double y = b0 * x + s1;
      s1 = b1 * x - a1 * y + s2;
      s2 = b2 * x - a2 * y;
      out[i] = y;
    }
    filter->s1[k] = s1;
    filter->s2[k] = s2;
  }
  return LHD_OK;
}

double lhd_weighting_filter_rate(const lhd_weighting_filter *filter) {
  return filter ? filter->rate_hz : NAN;
}

int lhd_weighting_filter_response(const lhd_weighting_filter *filter, double f_hz, double *re,
                                  double *im) {
  if (!filter || !isfinite(f_hz) || !re || !im) return LHD_EINVAL;
  double wT = TWO_PI * f_hz / filter->rate_hz;
  double c1 = cos(wT), s1 = -sin(wT), c2 = cos(2.0 * wT), s2 = -sin(2.0 * wT); /* z^-1, z^-2 */
  double nr = 1.0, ni = 0.0, dr = 1.0, di = 0.0;
  for (size_t k = 0; k < filter->count; k++) {
    const lhd_zbiquad *c = &filter->sec[k];
    cmul(&nr, &ni, c->b0 + c->b1 * c1 + c->b2 * c2, c->b1 * s1 + c->b2 * s2);
    cmul(&dr, &di, 1.0 + c->a1 * c1 + c->a2 * c2, c->a1 * s1 + c->a2 * s2);
  }
  double d2 = dr * dr + di * di;
  *re = (nr * dr + ni * di) / d2;
  *im = (ni * dr - nr * di) / d2;
  return LHD_OK;
}

int lhd_weighting_filter_sections(const lhd_weighting_filter *filter, lhd_zbiquad *sections,
                                  size_t *count) {
  if (!filter || !sections || !count) return LHD_EINVAL;
  memcpy(sections, filter->sec, filter->count * sizeof *sections);
  *count = filter->count;
  return LHD_OK;
}
