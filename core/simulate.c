#include "lhd_simulate.h"

#include <complex.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <lapacke.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_operating_force.h"
#include "lhd_weighting.h"

/* Element modes. A stop side is FREE_OUT (no penetration), FREE_IN (penetrating but the
 * Kelvin-Voigt force would pull: released) or CONTACT. */
enum { FREE_OUT = 0, FREE_IN = 1, CONTACT = 2 };

#define NO_CHANNEL SIZE_MAX
#define FEED_BLOCK 1024

/* One scalar relative coordinate delta = d . q (+ u[contact]) of a connection direction, with
 * g = M^-1 d^T: a force f on body a adds -g f to q''. */
typedef struct {
  double *d, *g;  /* [n] each */
  int contact;    /* road contact whose displacement enters delta (vertical direction), or -1 */
  double k, c;    /* linear stiffness and damping of this direction (tyre channels) */
  double fs;      /* static force (tyre channels), N */
} channel;

typedef struct {
  size_t first, count; /* its channels */
  size_t z;            /* the vertical channel, NO_CHANNEL if the contact has no kz/cz */
  int vertical;        /* it has a vertical channel or a vertical series branch */
  int lifted;
} tyre;

typedef struct {
  size_t ch;
  double travel[2];    /* compression, extension free travel */
  double ks, cs;
  int mode[2];         /* per side: 0 compression (sigma +1), 1 extension (sigma -1) */
  size_t impacts;
} stop;

typedef struct {
  size_t ch;
  double fc, vs;
} friction;

/* A series branch: its state s (the spring's deflection) follows s' = d . q' (+ u'[contact]) -
 * relax s and its force k s on body a adds -g k s to q''. */
typedef struct {
  double *d, *g;  /* [n] each: the deflection row and M^-1 d^T */
  int contact;    /* road contact whose displacement enters the deflection, or -1 */
  size_t tyre;    /* road contact whose lift-off releases the branch, NO_CHANNEL if none */
  double k;       /* spring, N/m or N m/rad */
  double relax;   /* k / (c + c_speed / v), 1/s */
} branch;

/* One synthesized operating force: one period of F and dF/dt tabulated at t = j h. */
typedef struct {
  double *grid;   /* [2 points]: F, dF/dt per point */
  size_t points;  /* a power of two */
  double h;       /* spacing, s */
  size_t lines;
  double ms;      /* mean square over one period, N^2 */
  double target;  /* the force's rms_N times the config's scale, N */
  double scale;   /* the config's multiplier of the vehicle's r.m.s. */
} opforce;

/* An applied pulse with its q'' per unit peak (M^-1 times the generalized force) and, for the
 * frame's acceleration, what it adds to the seat-pad output per unit peak. */
typedef struct {
  lhd_simulate_pulse p;
  double *g;             /* [n] */
  double seat_add[3];    /* seat-pad x, y, z per unit peak (0 for a force) */
} pulse;

struct lhd_simulate {
  size_t n, N;              /* DOFs, states 2n + ns */
  size_t np;                /* road contacts */
  double gravity;
  lhd_simulate_config cfg;  /* copy (arrays below replace its pointers) */
  lhd_simulate_bucket bucket;
  int has_bucket;
  double *AK, *AC;          /* [n x n] M^-1 K, M^-1 C */
  double *ABk, *ABc;        /* [n x np] */
  double *seat;             /* [3 x n] */
  double *bvec;             /* [n] q'' per newton of downward bucket force */
  channel *ch;
  size_t n_ch, ch_cap;   /* used, allocated (each with its own d/g block) */
  tyre *tyres;              /* [np] */
  stop *stops;
  size_t n_stops;
  friction *fric;
  size_t n_fric;
  branch *br;               /* [ns] series branches, states 2n .. */
  size_t ns;
  opforce *op;              /* [nf] operating forces (synthesized only when forces_on) */
  size_t nf;
  int forces_on;
  double force_period;      /* T, s */
  double force_f_max;       /* Hz */
  double *ABf;              /* [n x nf] M^-1 Bf */
  pulse *pulses;            /* [n_pulses] */
  size_t n_pulses;
  double *extra_bp;         /* [n_extra_bp] the config's breakpoints */
  size_t n_extra_bp;
  size_t n_roots;
  /* scratch */
  double *u, *ud;           /* [np] */
  double *acc;              /* [n] */
  double *force;            /* [nf] operating forces at the current time */
  double *travel, *stop_force, *tyre_load; /* output rows */
  double *jbase;            /* [N x N] constant part of the Jacobian */
  int road_status;          /* nonzero: the road callback asked to stop */
  char cvode_msg[160];
  SUNContext ctx;
};

/* ---------------------------------------------------------------- bucket */

int lhd_simulate_bucket_pulse(const lhd_simulate_bucket *b, double g, double *impulse,
                              double *peak) {
  if (!b || !(b->mass_kg > 0.0) || !(b->drop_height_m > 0.0) || !(b->contact_time_s > 0.0) ||
      !(g > 0.0))
    return LHD_EINVAL;
  double J = b->mass_kg * sqrt(2.0 * g * b->drop_height_m);
  if (impulse) *impulse = J;
  if (peak) *peak = LHD_PI * J / (2.0 * b->contact_time_s);
  return LHD_OK;
}

double lhd_simulate_bucket_force(const lhd_simulate_bucket *b, double g, double t) {
  double peak;
  if (!b || b->passes == 0 || lhd_simulate_bucket_pulse(b, g, NULL, &peak)) return 0.0;
  double tc = b->contact_time_s, f = 0.0;
  for (size_t i = 0; i < b->passes; i++) {
    double ti = b->first_s + (double)i * b->interval_s;
    if (t < ti) break;
    double x = (t - ti) / tc;
    if (x <= 1.0) f += peak * sin(LHD_PI * x);
    if (b->add_weight) f += b->mass_kg * g * fmin(x, 1.0);
  }
  return f;
}

double lhd_simulate_pulse_shape(const lhd_simulate_pulse *p, double t) {
  if (!p) return 0.0;
  double x = t - p->start_s, d = p->duration_s, r = p->rise_s;
  if (!(x > 0.0) || !(x < d)) return 0.0;
  if (r > 0.0 && x < r) return x / r;
  if (r > 0.0 && x > d - r) return (d - x) / r;
  return 1.0;
}

/* ---------------------------------------------------------------- model evaluation */

static double dot(const double *a, const double *b, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

/* The warm-up fade-in (raised cosine from t = -W to 0) and its rate: 1 and 0 from t = 0 on. */
static void fade_in(double W, double t, double *w, double *wd) {
  *w = 1.0;
  *wd = 0.0;
  if (W > 0.0 && t < 0.0) {
    double x = fmax(0.0, (t + W) / W);
    *w = 0.5 * (1.0 - cos(LHD_PI * x));
    *wd = x > 0.0 ? 0.5 * LHD_PI / W * sin(LHD_PI * x) : 0.0;
  }
}

/* Road input with the warm-up fade-in. Returns 0 or the callback's nonzero value. */
static int road_inputs(lhd_simulate *s, double t) {
  if (!s->cfg.road || s->np == 0) {
    for (size_t p = 0; p < s->np; p++) s->u[p] = s->ud[p] = 0.0;
    return 0;
  }
  int rc = s->cfg.road(t, s->u, s->ud, s->cfg.road_user);
  if (rc) return rc;
  if (t < 0.0) {
    double w, wd;
    fade_in(s->cfg.warmup_s, t, &w, &wd);
    for (size_t p = 0; p < s->np; p++) {
      s->ud[p] = w * s->ud[p] + wd * s->u[p];
      s->u[p] *= w;
    }
  }
  return 0;
}

/* Operating forces at time t into s->force (periodic tables, faded in like the road). */
static void force_inputs(lhd_simulate *s, double t) {
  if (!s->forces_on) return;
  double w, wd, T = s->force_period;
  fade_in(s->cfg.warmup_s, t, &w, &wd);
  double tt = fmod(t + s->cfg.force_offset_s, T);
  if (tt < 0.0) tt += T;
  for (size_t i = 0; i < s->nf; i++) {
    const opforce *o = &s->op[i];
    double x = tt / o->h, fl = floor(x), tau = x - fl;
    size_t j0 = (size_t)fl % o->points, j1 = j0 + 1 == o->points ? 0 : j0 + 1;
    const double *g0 = o->grid + 2 * j0, *g1 = o->grid + 2 * j1;
    double t2 = tau * tau, t3 = t2 * tau;
    double f = (2 * t3 - 3 * t2 + 1) * g0[0] + (t3 - 2 * t2 + tau) * o->h * g0[1] +
               (-2 * t3 + 3 * t2) * g1[0] + (t3 - t2) * o->h * g1[1];
    s->force[i] = w * f;
  }
}

static double ch_delta(const lhd_simulate *s, const channel *c, const double *q) {
  return dot(c->d, q, s->n) + (c->contact >= 0 ? s->u[c->contact] : 0.0);
}

static double ch_rate(const lhd_simulate *s, const channel *c, const double *v) {
  return dot(c->d, v, s->n) + (c->contact >= 0 ? s->ud[c->contact] : 0.0);
}

/* A series branch released by its tyre's lift-off carries no force. */
static int released(const lhd_simulate *s, const branch *b) {
  return b->tyre != NO_CHANNEL && s->tyres[b->tyre].lifted;
}

/* Vertical tyre force of contact p (static + linear + its vertical series springs) at the state
 * y = [q, q', s]: the unilateral contact's argument. */
static double tyre_force(const lhd_simulate *s, size_t p, const double *y) {
  const tyre *ty = &s->tyres[p];
  if (!ty->vertical) return INFINITY;
  const double *q = y, *v = y + s->n, *sv = y + 2 * s->n;
  double f = 0.0;
  if (ty->z != NO_CHANNEL) {
    const channel *c = &s->ch[ty->z];
    f = c->fs + c->k * ch_delta(s, c, q) + c->c * ch_rate(s, c, v);
  }
  for (size_t m = 0; m < s->ns; m++)
    if (s->br[m].contact == (int)p) f += s->br[m].k * sv[m];
  return f;
}

/* Penetration and force magnitude of one stop side. */
static void stop_side(const lhd_simulate *s, const stop *st, int side, double delta,
                      double rate, double *pen, double *fmag) {
  double sigma = side ? -1.0 : 1.0;
  *pen = sigma * delta - st->travel[side];
  *fmag = st->ks * *pen + st->cs * sigma * rate;
  (void)s;
}

/* q'' at (t, y = [q, q', s]) with the frozen modes; road inputs must be current. Also fills the
 * operating forces, stop forces and tyre loads of the output row. */
static void accel(lhd_simulate *s, double t, const double *y, double *a) {
  size_t n = s->n;
  const double *q = y, *v = y + n, *sv = y + 2 * n;
  for (size_t i = 0; i < n; i++) a[i] = 0.0;
  for (size_t j = 0; j < n; j++) {
    const double *kj = s->AK + n * j, *cj = s->AC + n * j;
    double qj = q[j], vj = v[j];
    for (size_t i = 0; i < n; i++) a[i] -= kj[i] * qj + cj[i] * vj;
  }
  for (size_t p = 0; p < s->np; p++) {
    const double *bk = s->ABk + n * p, *bc = s->ABc + n * p;
    double up = s->u[p], vp = s->ud[p];
    for (size_t i = 0; i < n; i++) a[i] += bk[i] * up + bc[i] * vp;
  }
  if (s->has_bucket) {
    double f = lhd_simulate_bucket_force(&s->bucket, s->gravity, t);
    if (f != 0.0)
      for (size_t i = 0; i < n; i++) a[i] += s->bvec[i] * f;
  }
  for (size_t e = 0; e < s->n_pulses; e++) {
    const pulse *pl = &s->pulses[e];
    double f = pl->p.peak * lhd_simulate_pulse_shape(&pl->p, t);
    if (f != 0.0)
      for (size_t i = 0; i < n; i++) a[i] += pl->g[i] * f;
  }
  force_inputs(s, t);
  for (size_t k = 0; s->forces_on && k < s->nf; k++) {
    const double *b = s->ABf + n * k;
    double f = s->force[k];
    for (size_t i = 0; i < n; i++) a[i] += b[i] * f;
  }
  for (size_t m = 0; m < s->ns; m++) {
    const branch *b = &s->br[m];
    if (released(s, b)) continue;
    double f = b->k * sv[m];
    for (size_t i = 0; i < n; i++) a[i] -= b->g[i] * f;
  }
  for (size_t p = 0; p < s->np; p++) {
    const tyre *ty = &s->tyres[p];
    double fz = tyre_force(s, p, y);
    s->tyre_load[p] = ty->lifted || !ty->vertical ? 0.0 : fz;
    if (!ty->lifted) continue;
    /* lifted: remove the whole linear contact force, static part included */
    for (size_t k = 0; k < ty->count; k++) {
      const channel *c = &s->ch[ty->first + k];
      double f = c->fs + c->k * ch_delta(s, c, q) + c->c * ch_rate(s, c, v);
      for (size_t i = 0; i < n; i++) a[i] += c->g[i] * f;
    }
  }
  for (size_t e = 0; e < s->n_stops; e++) {
    const stop *st = &s->stops[e];
    const channel *c = &s->ch[st->ch];
    double delta = ch_delta(s, c, q), rate = ch_rate(s, c, v), f = 0.0;
    s->travel[e] = delta;
    for (int side = 0; side < 2; side++) {
      if (st->mode[side] != CONTACT) continue;
      double pen, fmag;
      stop_side(s, st, side, delta, rate, &pen, &fmag);
      f += (side ? -1.0 : 1.0) * fmag;
    }
    s->stop_force[e] = f;
    if (f != 0.0)
      for (size_t i = 0; i < n; i++) a[i] -= c->g[i] * f;
  }
  for (size_t e = 0; e < s->n_fric; e++) {
    const friction *fr = &s->fric[e];
    const channel *c = &s->ch[fr->ch];
    double f = fr->fc * tanh(ch_rate(s, c, v) / fr->vs);
    for (size_t i = 0; i < n; i++) a[i] -= c->g[i] * f;
  }
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  lhd_simulate *s = user;
  const double *q = N_VGetArrayPointer(y), *v = q + s->n;
  double *dq = N_VGetArrayPointer(ydot), *dv = dq + s->n;
  int rc = road_inputs(s, t);
  if (rc) {
    s->road_status = rc;
    return -1;
  }
  accel(s, t, q, dv);
  for (size_t i = 0; i < s->n; i++) {
    dq[i] = v[i];
    if (!isfinite(dv[i])) return 1; /* recoverable: CVODE retries with a smaller step */
  }
  /* series deflections follow their equation even while released (see the header) */
  const double *sv = q + 2 * s->n;
  double *ds = dq + 2 * s->n;
  for (size_t m = 0; m < s->ns; m++) {
    const branch *b = &s->br[m];
    ds[m] = dot(b->d, v, s->n) + (b->contact >= 0 ? s->ud[b->contact] : 0.0) - b->relax * sv[m];
  }
  return 0;
}

/* J = [0 I 0; Jq Jv Js; 0 D -R], base -M^-1 K, -M^-1 C, plus the active element terms (rank
 * one each); Js = -M^-1 d_m^T k_m for the branches that carry force, D the branch rows, R the
 * relaxation rates. */
static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
                    N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy;
  (void)t1;
  (void)t2;
  (void)t3;
  lhd_simulate *s = user;
  size_t n = s->n, N = s->N;
  double *A = SUNDenseMatrix_Data(J);
  memcpy(A, s->jbase, N * N * sizeof *A);
  const double *q = N_VGetArrayPointer(y), *v = q + n;
  if (road_inputs(s, t)) return -1;
  for (size_t m = 0; m < s->ns; m++) {
    const branch *b = &s->br[m];
    if (released(s, b)) continue;
    double *col = A + N * (2 * n + m) + n;
    for (size_t i = 0; i < n; i++) col[i] = -b->k * b->g[i];
  }
  /* rank-one update: rows n.. of column j (q_j) += gq d_j; of column n + j (v_j) += gv d_j */
#define RANK1(G, D, KQ, KV)                                          \
  for (size_t j = 0; j < n; j++) {                                   \
    double dj = (D)[j];                                              \
    if (dj == 0.0) continue;                                         \
    double *colq = A + N * j + n, *colv = A + N * (n + j) + n;       \
    for (size_t i = 0; i < n; i++) {                                 \
      colq[i] += (KQ) * (G)[i] * dj;                                 \
      colv[i] += (KV) * (G)[i] * dj;                                 \
    }                                                                \
  }
  for (size_t p = 0; p < s->np; p++) {
    const tyre *ty = &s->tyres[p];
    if (!ty->lifted) continue;
    for (size_t k = 0; k < ty->count; k++) {
      const channel *c = &s->ch[ty->first + k];
      RANK1(c->g, c->d, c->k, c->c)
    }
  }
  for (size_t e = 0; e < s->n_stops; e++) {
    const stop *st = &s->stops[e];
    const channel *c = &s->ch[st->ch];
    int active = (st->mode[0] == CONTACT) + (st->mode[1] == CONTACT);
    if (!active) continue;
    double kq = -(double)active * st->ks, kv = -(double)active * st->cs;
    RANK1(c->g, c->d, kq, kv)
  }
  for (size_t e = 0; e < s->n_fric; e++) {
    const friction *fr = &s->fric[e];
    const channel *c = &s->ch[fr->ch];
    double x = ch_rate(s, c, v) / fr->vs, sech = 1.0 / cosh(x);
    double kv = -fr->fc / fr->vs * sech * sech;
    RANK1(c->g, c->d, 0.0, kv)
  }
#undef RANK1
  return 0;
}

/* Root functions: per tyre (lift-off on) its vertical force; per stop side the penetration
 * (unless in contact) and the force magnitude (unless free and outside). */
static int roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user) {
  lhd_simulate *s = user;
  const double *q = N_VGetArrayPointer(y), *v = q + s->n;
  if (road_inputs(s, t)) return -1;
  size_t r = 0;
  if (s->cfg.tyre_lift_off)
    for (size_t p = 0; p < s->np; p++) {
      double f = tyre_force(s, p, q);
      g[r++] = isfinite(f) ? f : 1.0;
    }
  for (size_t e = 0; e < s->n_stops; e++) {
    const stop *st = &s->stops[e];
    const channel *c = &s->ch[st->ch];
    double delta = ch_delta(s, c, q), rate = ch_rate(s, c, v);
    for (int side = 0; side < 2; side++) {
      double pen, fmag;
      stop_side(s, st, side, delta, rate, &pen, &fmag);
      g[r++] = st->mode[side] == CONTACT ? 1.0 : pen;
      g[r++] = st->mode[side] == FREE_OUT ? 1.0 : fmag;
    }
  }
  return 0;
}

static void error_handler(int code, const char *module, const char *function, char *msg,
                          void *user) {
  (void)code;
  (void)module;
  lhd_simulate *s = user;
  snprintf(s->cvode_msg, sizeof s->cvode_msg, "%s: %s", function, msg);
}

/* ---------------------------------------------------------------- operating forces */

/* PCG32 (O'Neill 2014, XSH-RR): a 64-bit LCG with a permuted 32-bit output; `inc` (odd)
 * selects the stream, so every force draws its own sequence from one seed. */
typedef struct {
  uint64_t state, inc;
} pcg32;

static uint32_t pcg32_next(pcg32 *r) {
  uint64_t old = r->state;
  r->state = old * 6364136223846793005ull + r->inc;
  uint32_t xs = (uint32_t)(((old >> 18) ^ old) >> 27), rot = (uint32_t)(old >> 59);
  return (xs >> rot) | (xs << ((32u - rot) & 31u));
}

static void pcg32_seed(pcg32 *r, uint64_t seed, uint64_t stream) {
  r->state = 0;
  r->inc = (stream << 1) | 1u;
  pcg32_next(r);
  r->state += seed;
  pcg32_next(r);
}

/* Uniform in (0, 1) from 53 random bits, never 0 or 1. */
static double pcg32_uniform(pcg32 *r) {
  uint64_t hi = pcg32_next(r) >> 5, lo = pcg32_next(r) >> 6;
  return ((double)((hi << 26) | lo) + 0.5) / 9007199254740992.0;
}

/* z_j = sum_k Z_k exp(+2 pi i j k / N) (an inverse DFT without 1/N) for N a power of two, by the
 * Stockham autosort scheme: each pass halves the transform length and doubles the stride,
 * ping-ponging between x and y, so no bit reversal is needed. w[m] = exp(2 pi i m / N),
 * m < N / 2. Returns the buffer that holds the result. */
static double complex *dft_plus(double complex *x, double complex *y, size_t N,
                                const double complex *w) {
  for (size_t len = N, stride = 1; len > 1; len /= 2, stride *= 2) {
    size_t half = len / 2;
    for (size_t p = 0; p < half; p++) {
      double complex wp = w[p * stride];
      for (size_t q = 0; q < stride; q++) {
        double complex a = x[q + stride * p], b = x[q + stride * (p + half)];
        y[q + stride * 2 * p] = a + b;
        y[q + stride * (2 * p + 1)] = (a - b) * wp;
      }
    }
    double complex *t = x;
    x = y;
    y = t;
  }
  return x;
}

/* Tabulate operating force `index` (lines f_k = k / T, k = 1 .. lines, uniform phases) with its
 * slope: c_k = sqrt(G(f_k) / (2 T)) e^{i phi_k} so that F = 2 Re sum c_k e^{i w_k t} has the
 * line variance G(f_k) / T; F' = 2 Re sum i w_k c_k e^{...}. Packing Z_k = c_k + i (i w_k c_k)
 * and Z_{N-k} = conj(c_k) + i conj(i w_k c_k), one transform gives Re z = F and Im z = F'.
 * x, y: [N] scratch; w: [N / 2] twiddles. */
static void force_synthesize(const lhd_operating_force *f, double T, size_t lines, uint64_t seed,
                             size_t index, opforce *o, double complex *x, double complex *y,
                             const double complex *w) {
  size_t N = o->points;
  pcg32 rng;
  pcg32_seed(&rng, seed ^ 0x6C68646F70742D66ull, (uint64_t)index + 1u); /* "lhdopt-f" */
  for (size_t j = 0; j < N; j++) x[j] = 0.0;
  o->ms = 0.0;
  o->lines = lines;
  for (size_t k = 1; k <= lines; k++) {
    double fk = (double)k / T, G = lhd_operating_force_psd(f, fk);
    double phi = 2.0 * LHD_PI * pcg32_uniform(&rng), wk = 2.0 * LHD_PI * fk;
    double complex c = sqrt(G / (2.0 * T)) * cexp(I * phi);
    x[k] = c * (1.0 - wk);
    x[N - k] = conj(c) * (1.0 + wk);
    o->ms += G / T;
  }
  const double complex *z = dft_plus(x, y, N, w);
  for (size_t j = 0; j < N; j++) {
    o->grid[2 * j] = creal(z[j]);
    o->grid[2 * j + 1] = cimag(z[j]);
  }
}

/* Synthesize every operating force for a run whose output spans T = samples / rate. */
static int forces_create(lhd_simulate *s, const lhd_vehicle *veh, double T, lhd_diag *diag) {
  size_t lines = (size_t)floor(s->force_f_max * T * (1.0 + 1e-12));
  double want = fmax(16.0, 8.0 * (double)lines);
  if (!(want <= (double)LHD_SIMULATE_FORCE_MAX_POINTS)) {
    lhd_diag_set(diag, "operating forces: %zu lines need more than %u table points "
                "(shorten the run or lower the force band)", lines, LHD_SIMULATE_FORCE_MAX_POINTS);
    return LHD_ERANGE;
  }
  size_t N = 16;
  while ((double)N < want) N <<= 1;
  s->force_period = T;
  double complex *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
  double complex *w = malloc(N / 2 * sizeof *w);
  int status = x && y && w ? LHD_OK : LHD_ENOMEM;
  for (size_t m = 0; !status && m < N / 2; m++)
    w[m] = cexp(I * (2.0 * LHD_PI * (double)m / (double)N));
  for (size_t i = 0; !status && i < s->nf; i++) {
    opforce *o = &s->op[i];
    o->points = N;
    o->h = T / (double)N;
    o->grid = malloc(2 * N * sizeof *o->grid);
    if (!o->grid) {
      status = LHD_ENOMEM;
      break;
    }
    force_synthesize(&veh->operating_forces[i], T, lines, s->cfg.force_seed, i, o, x, y, w);
    for (size_t j = 0; j < 2 * N; j++) o->grid[j] *= o->scale;
    o->ms *= o->scale * o->scale;
  }
  free(x);
  free(y);
  free(w);
  return status;
}

int lhd_simulate_get_force_info(const lhd_simulate *s, size_t force,
                                lhd_simulate_force_info *out) {
  if (!s || !out || force >= s->nf) return LHD_EINVAL;
  memset(out, 0, sizeof *out);
  out->target_rms_N = s->op[force].target;
  if (!s->forces_on) return LHD_OK;
  const opforce *o = &s->op[force];
  out->lines = o->lines;
  out->period_s = s->force_period;
  out->f_min_hz = o->lines ? 1.0 / s->force_period : 0.0;
  out->f_max_hz = (double)o->lines / s->force_period;
  out->points = o->points;
  out->rms_N = sqrt(o->ms);
  return LHD_OK;
}

/* ---------------------------------------------------------------- create / destroy */

void lhd_simulate_destroy(lhd_simulate *s) {
  if (!s) return;
  free(s->AK);
  free(s->AC);
  free(s->ABk);
  free(s->ABc);
  free(s->seat);
  free(s->bvec);
  if (s->ch)
    for (size_t i = 0; i < s->ch_cap; i++) free(s->ch[i].d);
  free(s->ch);
  free(s->tyres);
  free(s->stops);
  free(s->fric);
  if (s->br)
    for (size_t m = 0; m < s->ns; m++) free(s->br[m].d);
  free(s->br);
  if (s->op)
    for (size_t i = 0; i < s->nf; i++) free(s->op[i].grid);
  free(s->op);
  free(s->ABf);
  if (s->pulses)
    for (size_t e = 0; e < s->n_pulses; e++) free(s->pulses[e].g);
  free(s->pulses);
  free(s->extra_bp);
  free(s->force);
  free(s->u);
  free(s->ud);
  free(s->acc);
  free(s->travel);
  free(s->stop_force);
  free(s->tyre_load);
  free(s->jbase);
  if (s->ctx) SUNContext_Free(&s->ctx);
  free(s);
}

/* A channel for connection i, direction d; returns its index. */
static size_t add_channel(lhd_simulate *s, const lhd_model *m, size_t i, int d, int contact) {
  channel *c = &s->ch[s->n_ch];
  const double *D = m->conn_map + i * 6 * s->n;
  for (size_t j = 0; j < s->n; j++) c->d[j] = D[(size_t)d + 6 * j];
  c->contact = contact;
  c->k = m->conn_k[i * 6 + (size_t)d];
  c->c = m->conn_c[i * 6 + (size_t)d];
  c->fs = m->static_force[i * 6 + (size_t)d];
  return s->n_ch++;
}

static int contact_of(const lhd_model *m, size_t conn) {
  for (size_t p = 0; p < m->n_contacts; p++)
    if ((size_t)m->contact_connection[p] == conn) return (int)p;
  return -1;
}

/* Check one element's connection and axis. */
static int check_element(const lhd_vehicle *veh, int conn, int axis, const char *what,
                         lhd_diag *diag) {
  if (conn < 0 || (size_t)conn >= veh->n_connections) {
    lhd_diag_set(diag, "%s: connection index %d out of range", what, conn);
    return LHD_EINVAL;
  }
  if (axis < LHD_DOF_X || axis > LHD_DOF_Z) {
    lhd_diag_set(diag, "%s on %s: axis must be x, y or z", what,
                veh->connections[conn].name);
    return LHD_EINVAL;
  }
  if (veh->connections[conn].rigid_mask & (1u << axis)) {
    lhd_diag_set(diag, "%s on %s: direction %s is rigid", what, veh->connections[conn].name,
            lhd_dof_name(axis));
    return LHD_EINVAL;
  }
  return LHD_OK;
}

static int validate(const lhd_vehicle *veh, const lhd_model *m, const lhd_simulate_config *c,
                    lhd_diag *diag) {
  if (!m->has_seat || !m->seat_map) {
    lhd_diag_set(diag, "the vehicle names no seat point");
    return LHD_EINVAL;
  }
  if (!(c->duration_s > 0.0) || !isfinite(c->duration_s) || !(c->rate_hz >= 0.0) ||
      !isfinite(c->rate_hz) || !(c->warmup_s >= 0.0) || !isfinite(c->warmup_s) ||
      !(c->max_step_s >= 0.0) || !(c->rtol >= 0.0) || !(c->atol >= 0.0) || c->max_steps < 0) {
    lhd_diag_set(diag, "bad duration, rate, warm-up, step or tolerance");
    return LHD_EINVAL;
  }
  double rate = c->rate_hz > 0.0 ? c->rate_hz : LHD_SIMULATE_RATE_DEFAULT;
  if (floor(c->duration_s * rate + 1e-9) < 1.0) {
    lhd_diag_set(diag, "duration %g s is shorter than one sample at %g Hz", c->duration_s,
            rate);
    return LHD_EINVAL;
  }
  if ((c->n_end_stops && !c->end_stops) || (c->n_friction && !c->friction)) return LHD_EINVAL;
  for (size_t e = 0; e < c->n_end_stops; e++) {
    const lhd_simulate_end_stop *st = &c->end_stops[e];
    int rc = check_element(veh, st->connection, st->axis, "end-stop", diag);
    if (rc) return rc;
    if (!(st->compression_m > 0.0) || !(st->extension_m > 0.0) ||
        !(st->stiffness_N_per_m > 0.0) || !(st->damping_N_s_per_m >= 0.0) ||
        !isfinite(st->compression_m + st->extension_m + st->stiffness_N_per_m +
                  st->damping_N_s_per_m)) {
      lhd_diag_set(diag, "end-stop on %s: travel and stiffness must be > 0, damping >= 0",
              veh->connections[st->connection].name);
      return LHD_EINVAL;
    }
  }
  for (size_t e = 0; e < c->n_friction; e++) {
    const lhd_simulate_friction *fr = &c->friction[e];
    int rc = check_element(veh, fr->connection, fr->axis, "friction", diag);
    if (rc) return rc;
    if (!(fr->force_N >= 0.0) || !(fr->velocity_m_s > 0.0) ||
        !isfinite(fr->force_N + fr->velocity_m_s)) {
      lhd_diag_set(diag, "friction on %s: force must be >= 0 and velocity > 0",
              veh->connections[fr->connection].name);
      return LHD_EINVAL;
    }
  }
  if (!(c->force_period_s >= 0.0) || !isfinite(c->force_period_s) ||
      !isfinite(c->force_offset_s)) {
    lhd_diag_set(diag, "operating forces: bad period or time offset");
    return LHD_EINVAL;
  }
  if (!(c->speed_m_s >= 0.0) || !isfinite(c->speed_m_s)) {
    lhd_diag_set(diag, "speed %g m/s: must be finite and >= 0", c->speed_m_s);
    return LHD_EINVAL;
  }
  for (size_t k = 0; k < m->n_series; k++) {
    const lhd_model_series *br = &m->series[k];
    const char *name = br->connection >= 0 && (size_t)br->connection < veh->n_connections
                           ? veh->connections[br->connection].name
                           : "?";
    if (br->c_speed > 0.0 && !(c->speed_m_s > 0.0) && !c->standing) {
      lhd_diag_set(diag, "series branch %s %s: its slip damper c_speed / v needs the "
                  "speed (config speed_m_s > 0)", name, lhd_dof_name(br->direction));
      return LHD_EINVAL;
    }
    bool locked = br->c_speed > 0.0 && c->speed_m_s == 0.0; /* standing: c_speed / v rigid */
    double cm = br->c + (br->c_speed > 0.0 && !locked ? br->c_speed / c->speed_m_s : 0.0);
    if (!(br->k > 0.0) || !(cm > 0.0 || locked) || !isfinite(br->k + cm) || br->c < 0.0 ||
        br->c_speed < 0.0) {
      lhd_diag_set(diag, "series branch %s %s: needs k > 0 and a damper c + c_speed / v "
                  "> 0 (k %g, c %g, c_speed %g)", name, lhd_dof_name(br->direction), br->k,
                  br->c, br->c_speed);
      return LHD_EINVAL;
    }
  }
  if (c->operating_forces) {
    double fmax = c->force_f_max_hz > 0.0 ? c->force_f_max_hz : LHD_SIMULATE_FORCE_F_MAX_DEFAULT;
    if (!(c->force_f_max_hz >= 0.0) || !isfinite(c->force_f_max_hz) || !(fmax < 0.5 * rate)) {
      lhd_diag_set(diag, "operating forces: the band's top %g Hz must be below half the "
                  "output rate (%g Hz)", fmax, 0.5 * rate);
      return LHD_EINVAL;
    }
    if (m->n_forces != veh->n_operating_forces || (m->n_forces && !m->Bf)) {
      lhd_diag_set(diag, "operating forces: the model has %zu, the vehicle %zu",
                  m->n_forces, veh->n_operating_forces);
      return LHD_EINVAL;
    }
    for (size_t k = 0; k < veh->n_operating_forces; k++) {
      const lhd_operating_force *f = &veh->operating_forces[k];
      if (!(f->rms_N >= 0.0) || !(f->centre_hz > 0.0) || !(f->damping_ratio > 0.0) ||
          !isfinite(f->rms_N + f->centre_hz + f->damping_ratio)) {
        lhd_diag_set(diag, "operating force %s: needs rms >= 0, centre frequency and "
                    "damping ratio > 0", f->name);
        return LHD_EINVAL;
      }
      if (c->force_scale && !(c->force_scale[k] >= 0.0 && isfinite(c->force_scale[k]))) {
        lhd_diag_set(diag, "operating force %s: its scale must be finite and >= 0 "
                    "(found %g)", f->name, c->force_scale[k]);
        return LHD_EINVAL;
      }
    }
  }
  if ((c->n_pulses && !c->pulses) || (c->n_breakpoints && !c->breakpoints_s)) return LHD_EINVAL;
  for (size_t e = 0; e < c->n_pulses; e++) {
    const lhd_simulate_pulse *p = &c->pulses[e];
    double dn = sqrt(p->direction[0] * p->direction[0] + p->direction[1] * p->direction[1] +
                     p->direction[2] * p->direction[2]);
    if ((p->body != LHD_SIMULATE_FRAME && (p->body < 0 || (size_t)p->body >= veh->n_bodies)) ||
        !(dn > 0.0) || !isfinite(dn) || !isfinite(p->peak) || !isfinite(p->start_s) ||
        !(p->duration_s > 0.0) || !isfinite(p->duration_s) || !(p->rise_s >= 0.0) ||
        !(p->rise_s <= 0.5 * p->duration_s) ||
        !isfinite(p->point_m[0] + p->point_m[1] + p->point_m[2])) {
      lhd_diag_set(diag, "pulse %zu: needs a body in range (or the frame), a non-zero "
                   "direction, a finite peak and start, duration > 0 and 0 <= rise <= "
                   "duration / 2", e);
      return LHD_EINVAL;
    }
  }
  for (size_t e = 0; e < c->n_breakpoints; e++)
    if (!isfinite(c->breakpoints_s[e])) {
      lhd_diag_set(diag, "breakpoint %zu is not finite", e);
      return LHD_EINVAL;
    }
  const lhd_simulate_bucket *b = c->bucket;
  if (b && b->passes > 0) {
    if (b->body < 0 || (size_t)b->body >= veh->n_bodies) {
      lhd_diag_set(diag, "bucket: body index %d out of range", b->body);
      return LHD_EINVAL;
    }
    if (lhd_simulate_bucket_pulse(b, veh->gravity_m_per_s2, NULL, NULL) ||
        !isfinite(b->mass_kg + b->drop_height_m + b->contact_time_s) || !(b->first_s >= 0.0) ||
        !isfinite(b->first_s) || !isfinite(b->interval_s) ||
        !isfinite(b->point_m[0] + b->point_m[1] + b->point_m[2]) ||
        (b->passes > 1 && !(b->interval_s > b->contact_time_s))) {
      lhd_diag_set(diag,
              "bucket: mass, drop height and contact time must be > 0, first pass >= 0 s and "
              "the interval longer than the contact time");
      return LHD_EINVAL;
    }
  }
  return LHD_OK;
}

/* The generalized force of every pulse per unit peak into its g (M^-1 applied later): a force's
 * R^T u through the point map; the frame's d'Alembert load -sum_b m_b R_b^T u at the bodies'
 * centres of gravity (bodies without DOFs in the model carry none). */
static int pulses_generalize(lhd_simulate *s, const lhd_model *m, lhd_diag *diag) {
  size_t n = s->n;
  if (!s->n_pulses) return LHD_OK;
  double *r = malloc(3 * n * sizeof *r);
  if (!r) return LHD_ENOMEM;
  int status = LHD_OK;
  for (size_t e = 0; e < s->n_pulses && !status; e++) {
    pulse *pl = &s->pulses[e];
    const double *d = pl->p.direction;
    double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), u[3] = {d[0] / dn, d[1] / dn,
                                                                        d[2] / dn};
    if (pl->p.body != LHD_SIMULATE_FRAME) {
      if (lhd_model_point_map(m, pl->p.body, pl->p.point_m, r)) {
        lhd_diag_set(diag, "pulse %zu: body %d has no active DOFs in the model", e, pl->p.body);
        status = LHD_EINVAL;
        break;
      }
      for (size_t j = 0; j < n; j++)
        pl->g[j] = r[3 * j] * u[0] + r[1 + 3 * j] * u[1] + r[2 + 3 * j] * u[2];
      continue;
    }
    for (size_t b = 0; b < m->n_bodies; b++) {
      if (lhd_model_point_map(m, (int)b, m->bodies[b].cg_m, r)) continue;
      double mb = m->bodies[b].mass_kg;
      for (size_t j = 0; j < n; j++)
        pl->g[j] -= mb * (r[3 * j] * u[0] + r[1 + 3 * j] * u[1] + r[2 + 3 * j] * u[2]);
    }
  }
  free(r);
  return status;
}

int lhd_simulate_create(const lhd_vehicle *veh, const lhd_model *m,
                        const lhd_simulate_config *cfg, lhd_simulate **out, lhd_diag *diag) {
  if (!veh || !m || !cfg || !out) return LHD_EINVAL;
  int status = validate(veh, m, cfg, diag);
  if (status) return status;
  double rate = cfg->rate_hz > 0.0 ? cfg->rate_hz : LHD_SIMULATE_RATE_DEFAULT;
  for (int w = LHD_WEIGHTING_WK; w <= LHD_WEIGHTING_WD; w++)
    if (rate < lhd_weighting_min_rate((enum lhd_weighting)w) ||
        rate > lhd_weighting_max_rate((enum lhd_weighting)w)) {
      lhd_diag_set(diag, "output rate %g Hz outside the weighting filters' range %g-%g Hz",
              rate, lhd_weighting_min_rate((enum lhd_weighting)w),
              lhd_weighting_max_rate((enum lhd_weighting)w));
      return LHD_ERANGE;
    }
  lhd_simulate *s = calloc(1, sizeof *s);
  if (!s) return LHD_ENOMEM;
  size_t n = m->n, np = m->n_contacts, ns = m->n_series, nf = m->n_forces;
  s->n = n;
  s->N = 2 * n + ns;
  s->np = np;
  s->ns = ns;
  s->nf = nf;
  s->forces_on = cfg->operating_forces && nf > 0;
  s->force_f_max = cfg->force_f_max_hz > 0.0 ? cfg->force_f_max_hz
                                             : LHD_SIMULATE_FORCE_F_MAX_DEFAULT;
  s->gravity = veh->gravity_m_per_s2;
  s->cfg = *cfg;
  s->cfg.rate_hz = rate;
  if (!(s->cfg.rtol > 0.0)) s->cfg.rtol = LHD_SIMULATE_RTOL_DEFAULT;
  if (!(s->cfg.atol > 0.0)) s->cfg.atol = LHD_SIMULATE_ATOL_DEFAULT;
  if (s->cfg.max_steps <= 0) s->cfg.max_steps = LHD_SIMULATE_MAX_STEPS_DEFAULT;
  s->cfg.end_stops = NULL;
  s->cfg.friction = NULL;
  s->cfg.bucket = NULL;
  s->cfg.pulses = NULL;
  s->cfg.breakpoints_s = NULL;
  if (cfg->bucket && cfg->bucket->passes > 0) {
    s->bucket = *cfg->bucket;
    s->has_bucket = 1;
  }
  size_t nch_max = 6 * np + cfg->n_end_stops + cfg->n_friction;
  status = LHD_ENOMEM;
  s->AK = malloc(n * n * sizeof *s->AK);
  s->AC = malloc(n * n * sizeof *s->AC);
  s->ABk = malloc(n * (np ? np : 1) * sizeof *s->ABk);
  s->ABc = malloc(n * (np ? np : 1) * sizeof *s->ABc);
  s->seat = malloc(3 * n * sizeof *s->seat);
  s->bvec = calloc(n, sizeof *s->bvec);
  s->ch = calloc(nch_max ? nch_max : 1, sizeof *s->ch);
  s->tyres = calloc(np ? np : 1, sizeof *s->tyres);
  s->stops = calloc(cfg->n_end_stops ? cfg->n_end_stops : 1, sizeof *s->stops);
  s->fric = calloc(cfg->n_friction ? cfg->n_friction : 1, sizeof *s->fric);
  s->u = calloc(np ? np : 1, sizeof *s->u);
  s->ud = calloc(np ? np : 1, sizeof *s->ud);
  s->acc = calloc(n, sizeof *s->acc);
  s->travel = calloc(cfg->n_end_stops ? cfg->n_end_stops : 1, sizeof *s->travel);
  s->stop_force = calloc(cfg->n_end_stops ? cfg->n_end_stops : 1, sizeof *s->stop_force);
  s->tyre_load = calloc(np ? np : 1, sizeof *s->tyre_load);
  s->jbase = calloc(s->N * s->N, sizeof *s->jbase);
  s->br = calloc(ns ? ns : 1, sizeof *s->br);
  s->op = calloc(nf ? nf : 1, sizeof *s->op);
  s->ABf = calloc(n * (nf ? nf : 1), sizeof *s->ABf);
  s->force = calloc(nf ? nf : 1, sizeof *s->force);
  s->pulses = calloc(cfg->n_pulses ? cfg->n_pulses : 1, sizeof *s->pulses);
  s->extra_bp = malloc((cfg->n_breakpoints ? cfg->n_breakpoints : 1) * sizeof *s->extra_bp);
  double *chol = malloc(n * n * sizeof *chol);
  if (!s->pulses || !s->extra_bp) goto fail;
  s->n_pulses = cfg->n_pulses;
  for (size_t e = 0; e < s->n_pulses; e++) {
    s->pulses[e].p = cfg->pulses[e];
    if (!(s->pulses[e].g = calloc(n, sizeof(double)))) goto fail;
  }
  s->n_extra_bp = cfg->n_breakpoints;
  if (s->n_extra_bp) memcpy(s->extra_bp, cfg->breakpoints_s, s->n_extra_bp * sizeof *s->extra_bp);
  if (!s->AK || !s->AC || !s->ABk || !s->ABc || !s->seat || !s->bvec || !s->ch || !s->tyres ||
      !s->stops || !s->fric || !s->u || !s->ud || !s->acc || !s->travel || !s->stop_force ||
      !s->tyre_load || !s->jbase || !s->br || !s->op || !s->ABf || !s->force || !chol)
    goto fail;
  /* series branches: rows, the road contact whose lift-off releases them, relaxation rates */
  for (size_t k = 0; k < ns; k++) {
    const lhd_model_series *in = &m->series[k];
    branch *b = &s->br[k];
    b->d = malloc(2 * n * sizeof(double));
    if (!b->d) goto fail;
    b->g = b->d + n;
    memcpy(b->d, m->series_map + k * n, n * sizeof(double));
    memcpy(b->g, b->d, n * sizeof(double));
    b->contact = in->contact;
    int p = contact_of(m, (size_t)in->connection);
    b->tyre = p >= 0 ? (size_t)p : NO_CHANNEL;
    b->k = in->k;
    /* standing (speed 0): the slip damper c_speed / v is rigid, the branch does not relax */
    b->relax = in->c_speed > 0.0 && cfg->speed_m_s == 0.0
                   ? 0.0
                   : in->k / (in->c + (in->c_speed > 0.0 ? in->c_speed / cfg->speed_m_s : 0.0));
  }
  for (size_t k = 0; k < nf; k++) {
    s->op[k].scale = cfg->force_scale ? cfg->force_scale[k] : 1.0;
    s->op[k].target = veh->operating_forces[k].rms_N * s->op[k].scale;
  }
  if (nf) memcpy(s->ABf, m->Bf, n * nf * sizeof *s->ABf);
  s->ch_cap = nch_max;
  for (size_t i = 0; i < nch_max; i++) {
    s->ch[i].d = malloc(2 * n * sizeof(double));
    if (!s->ch[i].d) goto fail;
    s->ch[i].g = s->ch[i].d + n;
  }
  /* channels: tyres (every direction with stiffness or damping), stops, friction */
  for (size_t p = 0; p < np; p++) {
    size_t i = (size_t)m->contact_connection[p];
    tyre *ty = &s->tyres[p];
    ty->first = s->n_ch;
    ty->z = NO_CHANNEL;
    for (int d = 0; d < LHD_DOF_COUNT; d++) {
      if (m->conn_k[i * 6 + (size_t)d] <= 0.0 && m->conn_c[i * 6 + (size_t)d] <= 0.0) continue;
      size_t c = add_channel(s, m, i, d, d == LHD_DOF_Z ? (int)p : -1);
      if (d == LHD_DOF_Z) ty->z = c;
    }
    ty->count = s->n_ch - ty->first;
    ty->vertical = ty->z != NO_CHANNEL;
    for (size_t k = 0; k < ns; k++)
      if (s->br[k].contact == (int)p) ty->vertical = 1;
  }
  for (size_t e = 0; e < cfg->n_end_stops; e++) {
    const lhd_simulate_end_stop *in = &cfg->end_stops[e];
    int p = contact_of(m, (size_t)in->connection);
    stop *st = &s->stops[s->n_stops++];
    st->ch = add_channel(s, m, (size_t)in->connection, in->axis,
                         in->axis == LHD_DOF_Z ? p : -1);
    st->travel[0] = in->compression_m;
    st->travel[1] = in->extension_m;
    st->ks = in->stiffness_N_per_m;
    st->cs = in->damping_N_s_per_m;
  }
  for (size_t e = 0; e < cfg->n_friction; e++) {
    const lhd_simulate_friction *in = &cfg->friction[e];
    int p = contact_of(m, (size_t)in->connection);
    friction *fr = &s->fric[s->n_fric++];
    fr->ch = add_channel(s, m, (size_t)in->connection, in->axis, in->axis == LHD_DOF_Z ? p : -1);
    fr->fc = in->force_N;
    fr->vs = in->velocity_m_s;
  }
  s->n_stops = cfg->n_end_stops;
  s->n_roots = (cfg->tyre_lift_off ? np : 0) + 4 * s->n_stops;
  /* M^-1 applied to K, C, Bk, Bc, every channel row and the bucket force */
  memcpy(chol, m->M, n * n * sizeof *chol);
  memcpy(s->AK, m->K, n * n * sizeof *s->AK);
  memcpy(s->AC, m->C, n * n * sizeof *s->AC);
  memcpy(s->ABk, m->Bk, n * np * sizeof *s->ABk);
  memcpy(s->ABc, m->Bc, n * np * sizeof *s->ABc);
  memcpy(s->seat, m->seat_map, 3 * n * sizeof *s->seat);
  for (size_t i = 0; i < s->n_ch; i++) memcpy(s->ch[i].g, s->ch[i].d, n * sizeof(double));
  if (s->has_bucket) {
    double *r = malloc(3 * n * sizeof *r);
    if (!r) goto fail;
    if (lhd_model_point_map(m, s->bucket.body, s->bucket.point_m, r)) {
      free(r);
      lhd_diag_set(diag, "bucket: body %d has no active DOFs in the model", s->bucket.body);
      status = LHD_EINVAL;
      goto fail;
    }
    for (size_t j = 0; j < n; j++) s->bvec[j] = -r[2 + 3 * j];
    free(r);
  }
  if ((status = pulses_generalize(s, m, diag)) != LHD_OK) goto fail;
  lapack_int ln = (lapack_int)n;
  status = LHD_ELAPACK;
  if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', ln, chol, ln) ||
      LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, ln, chol, ln, s->AK, ln) ||
      LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, ln, chol, ln, s->AC, ln) ||
      (np && LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, (lapack_int)np, chol, ln, s->ABk, ln)) ||
      (np && LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, (lapack_int)np, chol, ln, s->ABc, ln)) ||
      LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, 1, chol, ln, s->bvec, ln) ||
      (nf && LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, (lapack_int)nf, chol, ln, s->ABf, ln))) {
    lhd_diag_set(diag, "mass matrix factorisation failed");
    goto fail;
  }
  for (size_t i = 0; i < s->n_ch; i++)
    if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, 1, chol, ln, s->ch[i].g, ln)) goto fail;
  for (size_t k = 0; k < ns; k++)
    if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, 1, chol, ln, s->br[k].g, ln)) goto fail;
  for (size_t e = 0; e < s->n_pulses; e++) {
    pulse *pl = &s->pulses[e];
    if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', ln, 1, chol, ln, pl->g, ln)) goto fail;
    if (pl->p.body == LHD_SIMULATE_FRAME)
      for (int a = 0; a < 3; a++) {
        double sum = 0.0;
        for (size_t j = 0; j < n; j++) sum += s->seat[(size_t)a + 3 * j] * pl->g[j];
        pl->seat_add[a] = -sum; /* g is -e (the d'Alembert load): the frame adds +seat e */
      }
  }
  /* constant Jacobian part: the branches' force columns depend on lift-off (jacobian()) */
  size_t N = s->N;
  for (size_t j = 0; j < n; j++) {
    s->jbase[j + N * (n + j)] = 1.0;
    for (size_t i = 0; i < n; i++) {
      s->jbase[n + i + N * j] = -s->AK[i + n * j];
      s->jbase[n + i + N * (n + j)] = -s->AC[i + n * j];
    }
  }
  for (size_t k = 0; k < ns; k++) {
    size_t row = 2 * n + k;
    for (size_t j = 0; j < n; j++) s->jbase[row + N * (n + j)] = s->br[k].d[j];
    s->jbase[row + N * row] = -s->br[k].relax;
  }
  if (s->forces_on) {
    size_t samples = (size_t)floor(cfg->duration_s * rate + 1e-9);
    double T = cfg->force_period_s > 0.0 ? cfg->force_period_s : (double)samples / rate;
    if ((status = forces_create(s, veh, T, diag)) != LHD_OK)
      goto fail;
  }
  status = LHD_ENOMEM;
  if (SUNContext_Create(NULL, &s->ctx)) goto fail;
  free(chol);
  *out = s;
  return LHD_OK;
fail:
  free(chol);
  lhd_simulate_destroy(s);
  if (status == LHD_ENOMEM) lhd_diag_set(diag, "out of memory");
  return status;
}

/* ---------------------------------------------------------------- run */

typedef struct {
  void *cvode;
  N_Vector y;
  SUNMatrix J;
  SUNLinearSolver LS;
  int *rootsfound;
  lhd_wbv_axis *axes[LHD_WBV_AXES];
  double *feed;             /* [3 x FEED_BLOCK] */
  size_t fed;
} run_state;

static void run_free(run_state *r) {
  if (r->cvode) CVodeFree(&r->cvode);
  if (r->LS) SUNLinSolFree(r->LS);
  if (r->J) SUNMatDestroy(r->J);
  if (r->y) N_VDestroy(r->y);
  free(r->rootsfound);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_wbv_axis_destroy(r->axes[a]);
  free(r->feed);
}

static int flush_feed(run_state *r) {
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    int rc = lhd_wbv_axis_feed(r->axes[a], r->feed + (size_t)a * FEED_BLOCK, r->fed);
    if (rc) return rc;
  }
  r->fed = 0;
  return LHD_OK;
}

/* Modes from the state at time t: signs after the event (from rootsfound where a root was
 * found, else the current values). Counts impacts and lift-offs at t >= 0. */
static void update_modes(lhd_simulate *s, double t, const double *y, const int *found,
                         lhd_simulate_result *res) {
  const double *q = y, *v = y + s->n;
  road_inputs(s, t);
  size_t r = 0;
  if (s->cfg.tyre_lift_off)
    for (size_t p = 0; p < s->np; p++, r++) {
      tyre *ty = &s->tyres[p];
      double f = tyre_force(s, p, y);
      int lifted = found && found[r] ? found[r] < 0 : f < 0.0;
      if (lifted && !ty->lifted && t >= 0.0 && found) res->lift_offs++;
      ty->lifted = lifted;
    }
  for (size_t e = 0; e < s->n_stops; e++) {
    stop *st = &s->stops[e];
    const channel *c = &s->ch[st->ch];
    double delta = ch_delta(s, c, q), rate = ch_rate(s, c, v);
    for (int side = 0; side < 2; side++, r += 2) {
      double pen, fmag;
      stop_side(s, st, side, delta, rate, &pen, &fmag);
      int sp = found && found[r] ? found[r] : (pen > 0.0) - (pen < 0.0);
      int sf = found && found[r + 1] ? found[r + 1] : (fmag > 0.0) - (fmag < 0.0);
      int mode = sp <= 0 ? FREE_OUT : sf > 0 ? CONTACT : FREE_IN;
      if (mode == CONTACT && st->mode[side] != CONTACT && t >= 0.0 && found) {
        st->impacts++;
        res->end_stop_impacts++;
      }
      st->mode[side] = mode;
    }
  }
}

static int compare_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Add the integrator counters since the last (re)initialisation to the result. */
static void add_stats(void *cvode, lhd_simulate_result *res) {
  long v;
  if (CVodeGetNumSteps(cvode, &v) == CV_SUCCESS) res->steps += v;
  if (CVodeGetNumRhsEvals(cvode, &v) == CV_SUCCESS) res->rhs_evals += v;
  if (CVodeGetNumJacEvals(cvode, &v) == CV_SUCCESS) res->jac_evals += v;
}

static int fail_cvode(lhd_simulate *s, lhd_simulate_result *res, int flag, double t) {
  if (s->road_status) {
    lhd_diag_set(&res->diag, "road input stopped the run at t = %.9g s", t);
    return LHD_EINTERRUPTED;
  }
  char *name = CVodeGetReturnFlagName(flag);
  res->fail_time_s = t;
  res->cvode_flag = flag;
  lhd_diag_set(&res->diag, "CVODE failed at t = %.9g s: %s%s%.120s",
           t, name ? name : "unknown flag", s->cvode_msg[0] ? ": " : "", s->cvode_msg);
  free(name);
  return LHD_EINTEGRATOR;
}

/* Deliver the sample at time t (state y). */
static int emit(lhd_simulate *s, run_state *r, double t, const double *y,
                lhd_simulate_result *res) {
  const double *q = y, *v = y + s->n;
  if (road_inputs(s, t)) {
    s->road_status = 1;
    return LHD_EINTERRUPTED;
  }
  accel(s, t, y, s->acc);
  lhd_simulate_sample smp;
  memset(&smp, 0, sizeof smp);
  smp.t_s = t;
  for (int a = 0; a < 3; a++) {
    double sum = 0.0;
    for (size_t j = 0; j < s->n; j++) sum += s->seat[(size_t)a + 3 * j] * s->acc[j];
    for (size_t e = 0; e < s->n_pulses; e++)
      if (s->pulses[e].p.body == LHD_SIMULATE_FRAME)
        sum += s->pulses[e].seat_add[a] * s->pulses[e].p.peak *
               lhd_simulate_pulse_shape(&s->pulses[e].p, t);
    smp.acc_m_s2[a] = sum;
    if (!isfinite(sum)) {
      lhd_diag_set(&res->diag, "non-finite seat acceleration at t = %.9g s",
               t);
      return LHD_ENUMERIC;
    }
    r->feed[(size_t)a * FEED_BLOCK + r->fed] = sum;
  }
  if (++r->fed == FEED_BLOCK) {
    int rc = flush_feed(r);
    if (rc) return rc;
  }
  smp.q = q;
  smp.qdot = v;
  smp.travel_m = s->travel;
  smp.stop_force_N = s->stop_force;
  smp.tyre_load_N = s->tyre_load;
  smp.series_deflection_m = y + 2 * s->n;
  smp.operating_force_N = s->force;
  smp.bucket_force_N = s->has_bucket ? lhd_simulate_bucket_force(&s->bucket, s->gravity, t) : 0.0;
  for (size_t e = 0; e < s->n_stops; e++) {
    res->max_stop_force_N = fmax(res->max_stop_force_N, fabs(s->stop_force[e]));
    res->max_travel_m = fmax(res->max_travel_m, fabs(s->travel[e]));
  }
  for (size_t p = 0; p < s->np; p++)
    if (!(s->tyre_load[p] >= res->min_tyre_load_N)) {
      res->min_tyre_load_N = s->tyre_load[p];
      res->min_tyre_contact = (int)p;
      res->min_tyre_load_time_s = t;
    }
  res->samples++;
  if (s->cfg.on_sample && s->cfg.on_sample(&smp, s->cfg.sample_user)) {
    lhd_diag_set(&res->diag, "stopped by the caller at t = %.9g s", t);
    return LHD_EINTERRUPTED;
  }
  return LHD_OK;
}

int lhd_simulate_run(lhd_simulate *s, lhd_simulate_result *res) {
  if (!s || !res) return LHD_EINVAL;
  size_t *keep = res->stop_impacts;
  memset(res, 0, sizeof *res);
  res->stop_impacts = keep;
  res->rate_hz = s->cfg.rate_hz;
  res->min_tyre_load_N = NAN;
  res->min_tyre_contact = -1;
  res->min_tyre_load_time_s = NAN;
  res->fail_time_s = NAN;
  s->road_status = 0;
  s->cvode_msg[0] = '\0';
  for (size_t p = 0; p < s->np; p++) s->tyres[p].lifted = 0;
  for (size_t e = 0; e < s->n_stops; e++) {
    s->stops[e].mode[0] = s->stops[e].mode[1] = FREE_OUT;
    s->stops[e].impacts = 0;
  }
  size_t n = s->n, N = s->N;
  double rate = s->cfg.rate_hz;
  size_t K = (size_t)floor(s->cfg.duration_s * rate + 1e-9);
  /* with an end state asked for, the run goes on one interval past the last sample */
  size_t targets = K + (s->cfg.end_state ? 1 : 0);
  double t_last = (double)(targets - 1) / rate, t0 = -s->cfg.warmup_s;
  /* breakpoints: bucket pulse starts and ends, the pulses' corners, the config's */
  size_t nbp = (s->has_bucket ? 2 * s->bucket.passes : 0) + 4 * s->n_pulses + s->n_extra_bp;
  size_t bp = 0;
  run_state r;
  memset(&r, 0, sizeof r);
  int status = LHD_ENOMEM;
  double *bpt = malloc((nbp ? nbp : 1) * sizeof *bpt);
  r.feed = malloc(3 * FEED_BLOCK * sizeof *r.feed);
  r.rootsfound = calloc(s->n_roots ? s->n_roots : 1, sizeof *r.rootsfound);
  if (!bpt || !r.feed || !r.rootsfound) goto done;
  size_t nb = 0;
  for (size_t i = 0; i < s->bucket.passes && s->has_bucket; i++) {
    bpt[nb] = s->bucket.first_s + (double)i * s->bucket.interval_s;
    bpt[nb + 1] = bpt[nb] + s->bucket.contact_time_s;
    nb += 2;
  }
  if (nb < nbp) { /* the bucket's are in order; the others are sorted in */
    for (size_t e = 0; e < s->n_pulses; e++) {
      const lhd_simulate_pulse *p = &s->pulses[e].p;
      bpt[nb++] = p->start_s;
      bpt[nb++] = p->start_s + p->rise_s;
      bpt[nb++] = p->start_s + p->duration_s - p->rise_s;
      bpt[nb++] = p->start_s + p->duration_s;
    }
    for (size_t e = 0; e < s->n_extra_bp; e++) bpt[nb++] = s->extra_bp[e];
    qsort(bpt, nbp, sizeof *bpt, compare_double);
  }
  while (bp < nbp && bpt[bp] <= t0) bp++;
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    lhd_wbv_axis_config wc = {(enum lhd_weighting)lhd_wbv_health_weighting[a], true, rate, 1.0};
    if ((status = lhd_wbv_axis_create(&wc, &r.axes[a])) != LHD_OK) goto done;
  }
  status = LHD_ENOMEM;
  r.y = N_VNew_Serial((sunindextype)N, s->ctx);
  r.J = SUNDenseMatrix((sunindextype)N, (sunindextype)N, s->ctx);
  if (!r.y || !r.J) goto done;
  r.LS = SUNLinSol_Dense(r.y, r.J, s->ctx);
  r.cvode = CVodeCreate(CV_BDF, s->ctx);
  if (!r.LS || !r.cvode) goto done;
  double *y = N_VGetArrayPointer(r.y);
  for (size_t i = 0; i < n; i++) {
    y[i] = s->cfg.q0 ? s->cfg.q0[i] : 0.0;
    y[n + i] = s->cfg.qdot0 ? s->cfg.qdot0[i] : 0.0;
  }
  for (size_t m = 0; m < s->ns; m++) /* relaxed (no static load) unless continuing */
    y[2 * n + m] = s->cfg.s0 ? s->cfg.s0[m] : 0.0;
  update_modes(s, t0, y, NULL, res);
  N_Vector atol = N_VClone(r.y);
  if (!atol) goto done;
  double *av = N_VGetArrayPointer(atol);
  for (size_t i = 0; i < n; i++) {
    av[i] = s->cfg.atol;
    av[n + i] = 10.0 * s->cfg.atol;
  }
  for (size_t m = 0; m < s->ns; m++) av[2 * n + m] = s->cfg.atol;
  int flag = CVodeInit(r.cvode, rhs, t0, r.y);
  if (!flag) flag = CVodeSetUserData(r.cvode, s);
  if (!flag) flag = CVodeSetErrHandlerFn(r.cvode, error_handler, s);
  if (!flag) flag = CVodeSVtolerances(r.cvode, s->cfg.rtol, atol);
  N_VDestroy(atol);
  if (!flag) flag = CVodeSetLinearSolver(r.cvode, r.LS, r.J);
  if (!flag) flag = CVodeSetJacFn(r.cvode, jacobian);
  if (!flag) flag = CVodeSetMaxNumSteps(r.cvode, s->cfg.max_steps);
  /* with operating forces the step resolves their shortest period */
  double hmax = s->cfg.max_step_s;
  if (s->forces_on) hmax = hmax > 0.0 ? fmin(hmax, 1.0 / s->force_f_max) : 1.0 / s->force_f_max;
  if (!flag && hmax > 0.0) flag = CVodeSetMaxStep(r.cvode, hmax);
  if (!flag && s->n_roots) flag = CVodeRootInit(r.cvode, (int)s->n_roots, roots);
  if (flag) {
    status = fail_cvode(s, res, flag, t0);
    goto done;
  }
  double t = t0, cur_stop = t_last;
  size_t k = 0, events_here = 0, progress_every = (size_t)fmax(1.0, rate / 2.0);
  int need_stop = 1;
  while (k < targets) {
    double tk = (double)k / rate;
    if (fabs(tk - t) <= 1e-12 * fmax(1.0, fabs(t))) {
      if (k == K) { /* the end state's time, not a sample */
        memcpy(s->cfg.end_state, y, N * sizeof *y);
        break;
      }
      if ((status = emit(s, &r, tk, y, res)) != LHD_OK) goto done;
      k++;
      events_here = 0;
      if (s->cfg.on_progress && k % progress_every == 0)
        s->cfg.on_progress(tk, s->cfg.duration_s, s->cfg.progress_user);
      continue;
    }
    if (need_stop) {
      /* a breakpoint a root has reached already (within rounding) is passed */
      while (bp < nbp && bpt[bp] <= t + 1e-12 * fmax(1.0, fabs(t))) bp++;
      cur_stop = bp < nbp ? fmin(bpt[bp], t_last) : t_last;
      if ((flag = CVodeSetStopTime(r.cvode, cur_stop)) != CV_SUCCESS) {
        status = fail_cvode(s, res, flag, t);
        goto done;
      }
      need_stop = 0;
    }
    sunrealtype tret = t;
    flag = CVode(r.cvode, tk, r.y, &tret, CV_NORMAL);
    if (flag < 0) {
      status = fail_cvode(s, res, flag, tret);
      goto done;
    }
    t = tret;
    int reinit = 0;
    if (flag == CV_ROOT_RETURN) {
      if ((flag = CVodeGetRootInfo(r.cvode, r.rootsfound)) != CV_SUCCESS) {
        status = fail_cvode(s, res, flag, t);
        goto done;
      }
      update_modes(s, t, y, r.rootsfound, res);
      res->events++;
      if (++events_here > LHD_SIMULATE_MAX_EVENTS) {
        snprintf(s->cvode_msg, sizeof s->cvode_msg,
                 "more than %d element switches within one output interval (chattering)",
                 LHD_SIMULATE_MAX_EVENTS);
        status = fail_cvode(s, res, CV_TOO_MUCH_WORK, t);
        goto done;
      }
      reinit = 1;
    } else if (t >= cur_stop - 1e-12 * fmax(1.0, fabs(cur_stop)) && t < t_last) {
      while (bp < nbp && bpt[bp] <= t + 1e-12 * fmax(1.0, fabs(t))) bp++;
      reinit = 1;
    }
    if (reinit) {
      add_stats(r.cvode, res);
      if ((flag = CVodeReInit(r.cvode, t, r.y)) != CV_SUCCESS) {
        status = fail_cvode(s, res, flag, t);
        goto done;
      }
      need_stop = 1;
    }
  }
  if (r.fed && (status = flush_feed(&r)) != LHD_OK) goto done;
  for (int a = 0; a < LHD_WBV_AXES; a++)
    if ((status = lhd_wbv_axis_metrics_get(r.axes[a], &res->axis[a])) != LHD_OK) goto done;
  res->duration_s = (double)res->samples / rate;
  if (res->stop_impacts)
    for (size_t e = 0; e < s->n_stops; e++) res->stop_impacts[e] = s->stops[e].impacts;
  add_stats(r.cvode, res);
  status = LHD_OK;
done:
  if (status && res->stop_impacts)
    for (size_t e = 0; e < s->n_stops; e++) res->stop_impacts[e] = s->stops[e].impacts;
  free(bpt);
  run_free(&r);
  return status;
}
