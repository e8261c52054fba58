#include "lhd_response.h"

#include <cblas.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_modes.h"
#include "lhd_operating_force.h"
#include "lhd_state_space.h"
#include "lhd_wbv.h"
#include "lhd_weighting.h"
#include "response_transfer_impl.h"

/* C11's CMPLX: glibc's <complex.h> defines it for gcc >= 4.7 only, not for clang (which
 * reports gcc 4.2), though clang has the builtin it expands to */
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

static const int *axis_weightings(const lhd_response_input *in) {
  return in->weightings ? in->weightings : lhd_wbv_health_weighting;
}

/* Solves of a scenario (covariance or frequency path) since the process started. */
static atomic_ullong solves;

unsigned long long lhd_response_solves(void) { return atomic_load(&solves); }

int lhd_response_outputs(const lhd_vehicle *vehicle, const lhd_model *model,
                         lhd_output **outputs, size_t *count) {
  size_t n = 0, cap = 3 * model->n_connections + 1;
  lhd_output *out = calloc(cap, sizeof *out);
  if (!out) return LHD_ENOMEM;
  for (size_t i = 0; i < vehicle->n_connections; i++) {
    const lhd_connection *conn = &vehicle->connections[i];
    if (conn->body_b == LHD_ROAD) {
      lhd_output *o = &out[n++];
      snprintf(o->name, sizeof o->name, "%s_load", conn->name);
      snprintf(o->column, sizeof o->column, "%s_rms_N", o->name);
      o->kind = LHD_OUTPUT_TYRE_LOAD;
      o->connection = (int)i;
      o->direction = LHD_DOF_Z;
      o->static_value = model->static_force[i * 6 + LHD_DOF_Z];
      continue;
    }
    for (int d = 0; d < 3; d++) {
      double k = model->conn_k[i * 6 + (size_t)d];
      if (k <= 0.0) continue;
      lhd_output *o = &out[n++];
      snprintf(o->name, sizeof o->name, "%s_d%s", conn->name, lhd_dof_name(d));
      snprintf(o->column, sizeof o->column, "%s_rms_m", o->name);
      o->kind = LHD_OUTPUT_DEFLECTION;
      o->connection = (int)i;
      o->direction = d;
      o->static_value = model->static_force[i * 6 + (size_t)d] / k;
      /* the stroke is the travel of the stiffest-compliant (vertical for a seat) direction */
      o->limit = d == LHD_DOF_Z ? conn->stroke_m : 0.0;
    }
  }
  *outputs = out;
  *count = n;
  return LHD_OK;
}

static int contacts_build(const lhd_vehicle *veh, const lhd_model *model, double speed_m_s,
                          contact_set *cs) {
  if (model->n_contacts > LHD_MODEL_ROAD_CONTACTS_MAX) return LHD_EINVAL;
  memset(cs, 0, sizeof *cs);
  cs->n = model->n_contacts;
  double lead = -INFINITY;
  for (size_t p = 0; p < cs->n; p++) {
    const lhd_connection *conn = &veh->connections[model->contact_connection[p]];
    lead = fmax(lead, conn->point_b_m[0]);
    if (conn->track != LHD_TRACK_CENTER) cs->two_tracks = 1;
  }
  for (size_t p = 0; p < cs->n; p++) {
    const lhd_connection *conn = &veh->connections[model->contact_connection[p]];
    cs->w[p][0] = 1.0;
    cs->w[p][1] = !cs->two_tracks ? 0.0
                  : conn->track == LHD_TRACK_LEFT ? 1.0
                  : conn->track == LHD_TRACK_RIGHT ? -1.0 : 0.0;
    cs->delay_s[p] = (lead - conn->point_b_m[0]) / speed_m_s;
    size_t g = 0;
    while (g < cs->n_groups && fabs(cs->group_delay_s[g] - cs->delay_s[p]) > 1e-12) g++;
    if (g == cs->n_groups) cs->group_delay_s[cs->n_groups++] = cs->delay_s[p];
    cs->group_of[p] = g;
  }
  return LHD_OK;
}

/* PSDs of the two profile components at f. */
static void component_psd(const lhd_road *road, const contact_set *cs, double v, double f,
                          double psd[2]) {
  double G = lhd_road_psd(road, v, f);
  if (!cs->two_tracks) {
    psd[0] = G;
    psd[1] = 0.0;
    return;
  }
  double gamma = lhd_road_coherence(road, v, f);
  psd[0] = 0.5 * G * (1.0 + gamma);
  psd[1] = 0.5 * G * (1.0 - gamma);
}

/* PSDs of every input at f: the road components, then each operating force (N^2/Hz). */
static void input_psd(const lhd_vehicle *veh, const lhd_response_input *in, const contact_set *cs,
                      size_t n_road, double f, double *psd) {
  double road[2];
  component_psd(in->road, cs, in->speed_m_s, f, road);
  for (size_t k = 0; k < n_road; k++) psd[k] = road[k];
  for (size_t i = 0; i < veh->n_operating_forces; i++) {
    double scale = in->force_scale ? in->force_scale[i] : 1.0;
    psd[n_road + i] = scale * scale * lhd_operating_force_psd(&veh->operating_forces[i], f);
  }
}

/* ---------------------------------------------------------------- frequency domain */

/* An axis weighting as its analog sections (whose product is exactly W(s), lhd_weighting.h), for
 * |W(f)|^2 = prod |N_s(i w)|^2 / |D_s(i w)|^2 without re-deriving them at every frequency
 * (no sections: unweighted). */
typedef struct {
  size_t n;
  lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
} axis_weighting;

static int axis_weighting_init(int w, axis_weighting *aw) {
  aw->n = 0;
  if (w == LHD_RESPONSE_UNWEIGHTED) return LHD_OK;
  return lhd_weighting_analog_sections((enum lhd_weighting)w, aw->sec, &aw->n);
}

static double axis_weighting_power(const axis_weighting *aw, double f) {
  double om = 2.0 * LHD_PI * f, om2 = om * om, num = 1.0, den = 1.0;
  for (size_t s = 0; s < aw->n; s++) {
    const lhd_sbiquad *q = &aw->sec[s];
    double nr = q->b[2] - q->b[0] * om2, ni = q->b[1] * om;
    double dr = q->a[2] - q->a[0] * om2, di = q->a[1] * om;
    num *= nr * nr + ni * ni;
    den *= dr * dr + di * di;
  }
  return num / den;
}

#define FREQ_LO_HZ 0.001
/* The tyre deflection on a w = 2 road falls only as 1/f^2: 4 kHz leaves < 0.02 % of its r.m.s.,
 * which the quadrature adds as the power-law tail beyond the grid. */
#define FREQ_HI_HZ 4000.0
/* Above this the wheelbase-delay ripple no longer reaches the outputs (seat and tyres respond to
 * each axle separately there), so the grid returns to pure log spacing. */
#define FREQ_DELAY_RESOLVED_HZ 50.0

/* Frequency grid, 1 mHz to 4 kHz: log spacing (200 per decade), refined to a fifth of the
 * half-power bandwidth within 10 bandwidths of every mode, and to 1/(16 tau) below 50 Hz where a
 * wheelbase delay tau makes the integrand ripple. All steps divide by `refine`. Returns the count;
 * *grid is allocated. */
static int build_grid(const lhd_vehicle *veh, const lhd_model *model,
                      const response_transfer *te, double speed_m_s, double max_delay_s,
                      double refine, double **grid, size_t *count) {
  /* the damped poles: the modal transfer's own (the same eigenvalues), else the modes' */
  lhd_modes modes;
  memset(&modes, 0, sizeof modes);
  const double *pole_re = te->sigma, *pole_im = te->wd;
  size_t n_poles = te->n_blocks;
  if (!te->modal) {
    int status = lhd_modes_compute_at(model, speed_m_s, &modes, NULL);
    if (status) return status;
    pole_re = modes.pole_re;
    pole_im = modes.pole_im;
    n_poles = modes.n_poles;
  } else { /* the stability test lhd_modes_compute would make */
    double scale = 0.0;
    for (size_t j = 0; j < n_poles; j++) scale = fmax(scale, hypot(pole_re[j], pole_im[j]));
    for (size_t j = 0; j < n_poles; j++)
      if (pole_re[j] > 1e-9 * scale) return LHD_EUNSTABLE;
  }
  double r = log(10.0) / 200.0 / refine;
  size_t cap = 4096, n = 0;
  double *g = malloc(cap * sizeof *g);
  if (!g) {
    lhd_modes_free(&modes);
    return LHD_ENOMEM;
  }
  double f = FREQ_LO_HZ;
  while (1) {
    if (n == cap) {
      double *grown = realloc(g, 2 * cap * sizeof *g);
      if (!grown) {
        free(g);
        lhd_modes_free(&modes);
        return LHD_ENOMEM;
      }
      g = grown;
      cap *= 2;
    }
    g[n++] = f;
    if (f >= FREQ_HI_HZ) break;
    double df = r * f;
    if (max_delay_s > 0.0 && f < FREQ_DELAY_RESOLVED_HZ)
      df = fmin(df, 1.0 / (16.0 * max_delay_s * refine));
    for (size_t j = 0; j < n_poles; j++) {
      if (pole_im[j] == 0.0) continue;
      double mag = hypot(pole_re[j], pole_im[j]);
      double fj = mag / (2.0 * LHD_PI), bw = fmax(-pole_re[j] / mag, 1e-4) * fj;
      if (fabs(f - fj) < 10.0 * bw) df = fmin(df, bw / (5.0 * refine));
    }
    for (size_t j = 0; j < model->n_forces; j++) { /* the operating forces' band-passes */
      const lhd_operating_force *of = &veh->operating_forces[j];
      double bw = of->damping_ratio * of->centre_hz;
      if (fabs(f - of->centre_hz) < 10.0 * bw) df = fmin(df, bw / (5.0 * refine));
    }
    f = fmin(f + df, FREQ_HI_HZ);
  }
  lhd_modes_free(&modes);
  *grid = g;
  *count = n;
  return LHD_OK;
}

/* The integral over [x0, x2] of the parabola through (x0, y0), (x1, y1), (x2, y2), h0 = x1 - x0,
 * h1 = x2 - x1: Simpson's rule on an uneven grid. */
static double simpson_pair(double h0, double h1, double y0, double y1, double y2) {
  double s = h0 + h1;
  return s / 6.0 * ((2.0 - h1 / h0) * y0 + s * s / (h0 * h1) * y1 + (2.0 - h0 / h1) * y2);
}

/* The integral of the same parabola over the last interval [x1, x2] alone. */
static double simpson_last(double h0, double h1, double y0, double y1, double y2) {
  return h1 / 6.0 *
         ((2.0 * h1 + 3.0 * h0) / (h0 + h1) * y2 + (h1 + 3.0 * h0) / h0 * y1 -
          h1 * h1 / (h0 * (h0 + h1)) * y0);
}

/* Where the grid's step changes by more than this factor between two intervals (the edge of a
 * refined band) the parabola through them is not trusted: the trapezoidal rule there. */
#define SIMPSON_STEP_RATIO_MAX 4.0

/* The quadrature of the frequency path: the integrand G(f) df = G(f) f d(ln f) in x = ln f,
 * where the log-spaced grid is uniform, by Simpson's rule on pairs of intervals (fourth order:
 * the delay's cos(2 pi f tau) ripple at 16 points per period is integrated to about 1e-4 of its
 * amplitude, against 1e-2 by the trapezoidal rule), the trapezoidal rule across a sudden change
 * of step. Points arrive one at a time: add(q, k, x_k, y_k) for k = 0, 1, ...; finish(q). */
typedef struct {
  size_t ny, k;
  double x[3];
  double *y[3];             /* [ny] the last three points' integrands (y[2] the newest) */
  double *sum;              /* [ny] */
  int pending;              /* intervals since the last pair was integrated (0 or 1) */
} ln_quadrature;

static void ln_quadrature_add(ln_quadrature *q, double x, const double *y) {
  double *oldest = q->y[0];
  q->y[0] = q->y[1];
  q->y[1] = q->y[2];
  q->y[2] = oldest;
  q->x[0] = q->x[1];
  q->x[1] = q->x[2];
  q->x[2] = x;
  memcpy(q->y[2], y, q->ny * sizeof *y);
  if (q->k++ == 0) return;
  if (!q->pending) {
    q->pending = 1;
    return;
  }
  double h0 = q->x[1] - q->x[0], h1 = q->x[2] - q->x[1];
  int even = h1 <= SIMPSON_STEP_RATIO_MAX * h0 && h0 <= SIMPSON_STEP_RATIO_MAX * h1;
  for (size_t i = 0; i < q->ny; i++)
    q->sum[i] += even ? simpson_pair(h0, h1, q->y[0][i], q->y[1][i], q->y[2][i])
                      : 0.5 * (h0 * (q->y[0][i] + q->y[1][i]) + h1 * (q->y[1][i] + q->y[2][i]));
  q->pending = 0;
}

/* The last interval when the intervals were odd in number, and the tail beyond the grid: where
 * the integrand falls as a power of f there, y ~ f^-a (a tyre load's deflection: G f ~ 1/f),
 * its rest integrates to y_end / a. */
static void ln_quadrature_finish(ln_quadrature *q) {
  if (q->k >= 2)
    for (size_t i = 0; i < q->ny; i++) {
      double a = log(q->y[1][i] / q->y[2][i]) / (q->x[2] - q->x[1]);
      if (q->y[2][i] > 0.0 && q->y[1][i] > 0.0 && a > 0.5 && isfinite(a))
        q->sum[i] += q->y[2][i] / a;
    }
  if (!q->pending) return;
  double h1 = q->x[2] - q->x[1];
  double h0 = q->k >= 3 ? q->x[1] - q->x[0] : 0.0;
  int even = q->k >= 3 && h1 <= SIMPSON_STEP_RATIO_MAX * h0 && h0 <= SIMPSON_STEP_RATIO_MAX * h1;
  for (size_t i = 0; i < q->ny; i++)
    q->sum[i] += even ? simpson_last(h0, h1, q->y[0][i], q->y[1][i], q->y[2][i])
                      : 0.5 * h1 * (q->y[1][i] + q->y[2][i]);
  q->pending = 0;
}

static int evaluate_frequency(const lhd_vehicle *veh, const lhd_model *model,
                              const lhd_output *outs, size_t n_out,
                              const lhd_response_input *in, lhd_response_result *res) {
  atomic_fetch_add(&solves, 1);
  contact_set cs;
  int status = contacts_build(veh, model, in->speed_m_s, &cs);
  if (status) return status;
  const int *wts = axis_weightings(in);
  axis_weighting aw[3];
  for (size_t a = 0; a < 3 && !status; a++) status = axis_weighting_init(wts[a], &aw[a]);
  if (status) return status;
  double max_delay = 0.0;
  for (size_t p = 0; p < cs.n; p++) max_delay = fmax(max_delay, cs.delay_s[p]);
  double *grid = NULL;
  size_t ng = 0;
  size_t ny = 3 + n_out;
  response_transfer te;
  status = lhd_response_transfer_init(&te, model, in->speed_m_s, &cs, outs, n_out);
  if (!status)
    status = build_grid(veh, model, &te, in->speed_m_s, max_delay,
                        in->grid_refine > 0 ? in->grid_refine : 1.0, &grid, &ng);
  double *pw = malloc(ny * te.n_comp * RESPONSE_TRANSFER_BLOCK * sizeof *pw);
  double *cur = calloc(ny, sizeof *cur), *sum = calloc(ny, sizeof *sum);
  double *last = calloc(3 * ny, sizeof *last);
  ln_quadrature lq = {ny, 0, {0, 0, 0}, {last, last + ny, last + 2 * ny}, sum, 0};
  if (!status && (!pw || !cur || !sum || !last)) status = LHD_ENOMEM;
  size_t nk = te.n_comp;
  double *psd = malloc(nk * sizeof *psd);
  if (!status && !psd) status = LHD_ENOMEM;
  for (size_t k0 = 0, m = 0; k0 < ng && !status; k0 += m) {
    status = lhd_response_transfer_block(&te, grid + k0, ng - k0, pw, &m);
    for (size_t f = 0; f < m && !status; f++) {
      double fr = grid[k0 + f];
      input_psd(veh, in, &cs, te.n_road, fr, psd);
      for (size_t y = 0; y < ny; y++) {
        double c = 0.0;
        for (size_t k = 0; k < nk; k++) c += psd[k] * pw[(y * nk + k) * m + f];
        /* G(f) df = G(f) f d(ln f) */
        cur[y] = (y < 3 ? axis_weighting_power(&aw[y], fr) * c : c) * fr;
      }
      ln_quadrature_add(&lq, log(fr), cur);
    }
  }
  if (!status) ln_quadrature_finish(&lq);
  if (!status) {
    for (size_t q = 0; q < ny; q++)
      if (!isfinite(sum[q])) status = LHD_ENUMERIC;
  }
  if (!status) {
    for (size_t a = 0; a < 3; a++) res->aw_m_s2[a] = sqrt(sum[a]);
    if (res->output_rms)
      for (size_t o = 0; o < n_out; o++) res->output_rms[o] = sqrt(sum[3 + o]);
    res->grid_points = ng;
  }
  lhd_response_transfer_free(&te);
  free(psd);
  free(pw);
  free(cur);
  free(last);
  free(sum);
  free(grid);
  return status;
}

int lhd_response_psd(const lhd_vehicle *vehicle, const lhd_model *model,
                     const lhd_response_input *input, const double *freq_hz, size_t n_freq,
                     double *psd) {
  if (!model->has_seat || !(input->speed_m_s > 0.0)) return LHD_EINVAL;
  contact_set cs;
  int status = contacts_build(vehicle, model, input->speed_m_s, &cs);
  if (status) return status;
  const int *wts = axis_weightings(input);
  axis_weighting aw[3];
  for (size_t a = 0; a < 3 && !status; a++) status = axis_weighting_init(wts[a], &aw[a]);
  if (status) return status;
  response_transfer te;
  status = lhd_response_transfer_init(&te, model, input->speed_m_s, &cs, NULL, 0);
  size_t nk = te.n_comp;
  double *pw = malloc(3 * nk * RESPONSE_TRANSFER_BLOCK * sizeof *pw);
  double *comp = malloc(nk * sizeof *comp);
  if (!status && (!pw || !comp)) status = LHD_ENOMEM;
  for (size_t k0 = 0, m = 0; k0 < n_freq && !status; k0 += m) {
    status = lhd_response_transfer_block(&te, freq_hz + k0, n_freq - k0, pw, &m);
    for (size_t f = 0; f < m && !status; f++) {
      double fr = freq_hz[k0 + f];
      input_psd(vehicle, input, &cs, te.n_road, fr, comp);
      for (size_t a = 0; a < 3; a++) {
        double s = 0.0;
        for (size_t k = 0; k < nk; k++) s += comp[k] * pw[(a * nk + k) * m + f];
        psd[6 * (k0 + f) + a] = s;
        psd[6 * (k0 + f) + 3 + a] = axis_weighting_power(&aw[a], fr) * s;
      }
    }
  }
  lhd_response_transfer_free(&te);
  free(pw);
  free(comp);
  return status;
}

/* ---------------------------------------------------------------- covariance */

/* A signal in the state space: a row over the states plus coefficients of the white noises
 * (2 per delay group) that feed it directly. */
typedef struct {
  double *row;   /* [N] */
  double *noise; /* [2 * n_groups] */
} signal;

typedef struct {
  size_t N, n_noise;
  double *A;     /* [N x N] */
  double *B;     /* [N x n_noise] */
} state_space;

/* Append the weighting filter of `w` driven by `input`; the output row is written to out_row
 * (its noise part must vanish: the weightings are strictly proper). The filter's rows over the
 * states before it are drive[z] * input->row: drive[z] (caller-zeroed, [N]) is the gain with which
 * the input enters state z. */
static int append_weighting(state_space *ss, size_t *next, int w, const signal *input,
                            double *out_row, double *drive) {
  lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
  size_t ns = 0;
  int status = w == LHD_RESPONSE_UNWEIGHTED
                   ? LHD_OK
                   : lhd_weighting_analog_sections((enum lhd_weighting)w, sec, &ns);
  if (status) return status;
  size_t N = ss->N, nn = ss->n_noise;
  double *row = calloc(N, sizeof *row), *noise = calloc(nn ? nn : 1, sizeof *noise);
  if (!row || !noise) {
    free(row);
    free(noise);
    return LHD_ENOMEM;
  }
  memcpy(row, input->row, N * sizeof *row);
  memcpy(noise, input->noise, nn * sizeof *noise);
  double gain_in = 1.0; /* of the input in `row` */
  for (size_t s = 0; s < ns; s++) {
    double a0 = sec[s].a[0], a1 = sec[s].a[1], a2 = sec[s].a[2];
    double b0 = sec[s].b[0], b1 = sec[s].b[1], b2 = sec[s].b[2];
    size_t order = a0 != 0.0 ? 2 : a1 != 0.0 ? 1 : 0;
    if (order == 2) {
      double al1 = a1 / a0, al0 = a2 / a0, d = b0 / a0;
      double be1 = b1 / a0 - d * al1, be0 = b2 / a0 - d * al0;
      size_t z1 = (*next)++, z2 = (*next)++;
      /* z1' = z2; z2' = -al0 z1 - al1 z2 + u; y = be0 z1 + be1 z2 + d u */
      ss->A[z1 + N * z2] = 1.0;
      ss->A[z2 + N * z1] = -al0;
      ss->A[z2 + N * z2] = -al1;
      for (size_t j = 0; j < N; j++) ss->A[z2 + N * j] += row[j];
      for (size_t k = 0; k < nn; k++) ss->B[z2 + N * k] += noise[k];
      drive[z2] = gain_in;
      for (size_t j = 0; j < N; j++) row[j] *= d;
      for (size_t k = 0; k < nn; k++) noise[k] *= d;
      gain_in *= d;
      row[z1] += be0;
      row[z2] += be1;
    } else if (order == 1) {
      double al0 = a2 / a1, d = b1 / a1, be0 = b2 / a1 - d * al0;
      if (b0 != 0.0) {
        free(row);
        free(noise);
        return LHD_EINVAL; /* improper section */
      }
      size_t z = (*next)++;
      ss->A[z + N * z] = -al0;
      for (size_t j = 0; j < N; j++) ss->A[z + N * j] += row[j];
      for (size_t k = 0; k < nn; k++) ss->B[z + N * k] += noise[k];
      drive[z] = gain_in;
      for (size_t j = 0; j < N; j++) row[j] *= d;
      for (size_t k = 0; k < nn; k++) noise[k] *= d;
      gain_in *= d;
      row[z] += be0;
    } else {
      double gain = b2 / a2;
      for (size_t j = 0; j < N; j++) row[j] *= gain;
      for (size_t k = 0; k < nn; k++) noise[k] *= gain;
      gain_in *= gain;
    }
  }
  for (size_t k = 0; k < nn; k++)
    if (noise[k] != 0.0) status = LHD_EINVAL;
  memcpy(out_row, row, N * sizeof *row);
  free(row);
  free(noise);
  return status;
}

static size_t weighting_states(int w) {
  lhd_sbiquad sec[LHD_WEIGHTING_MAX_SECTIONS];
  size_t ns = 0, n = 0;
  if (w == LHD_RESPONSE_UNWEIGHTED || lhd_weighting_analog_sections((enum lhd_weighting)w, sec, &ns))
    return 0;
  for (size_t s = 0; s < ns; s++) n += sec[s].a[0] != 0.0 ? 2 : sec[s].a[1] != 0.0 ? 1 : 0;
  return n;
}

/* ---- eigenbasis of the state matrix, block by block
 *
 * Taken in the order road, vehicle, weighting filters, the state matrix is block lower
 * triangular: the road shaping filters are driven by the noise only, the vehicle by the road, each
 * axis' weighting filter by the vehicle and the road (and its own earlier sections). Its
 * eigenvalues are those of the diagonal blocks, and an eigenvector y of a diagonal block b
 * (A_bb y = l y) extends to one of A: y in b, zero in every block b does not drive, and
 * x_c = (l I - A_cc)^-1 sum_d A_cd x_d, in order, in each block c it drives. One dgeev of the
 * 2n x 2n vehicle block and small ones of the road filter and the weighting filters thus replace
 * a dgeev of the whole matrix, and the inverse of the basis follows block by block too. The road
 * groups (one filter, copied) do not drive each other, nor do the three weighting filters: their
 * coinciding eigenvalues (x and y both Wd) never meet in a solve. A near-defective A (an
 * eigenvalue of a driven block close to a driving one, or a critically damped mode) makes the
 * basis ill-conditioned: beyond BLOCK_COND_MAX the whole-matrix dgeev is used instead. */
typedef struct {
  size_t off, n;           /* the block's states [off, off + n) */
  double complex *lam;     /* [n] eigenvalues */
  double complex *W;       /* [n x n] eigenvectors (columns) */
  double complex *Winv;    /* [n x n] W^-1 */
  double *dgeev;           /* NULL, or (kept on request) dgeev's own output: wr [n], wi [n],
                              vr [n x n] */
} eig_block;

static void eig_block_free(eig_block *b) {
  free(b->lam);
  free(b->W);
  free(b->Winv);
  free(b->dgeev);
}

/* Eigen-decomposition of the diagonal block [off, off + n) of the N x N matrix A; with `keep`
 * also dgeev's own output in b->dgeev. Errors: LHD_ENOMEM, LHD_ELAPACK, LHD_EUNSTABLE (an
 * eigenvalue with Re >= 0), LHD_ENUMERIC (defective block). */
static int eig_block_compute(const double *A, size_t N, size_t off, size_t n, int keep,
                             eig_block *b) {
  memset(b, 0, sizeof *b);
  b->off = off;
  b->n = n;
  if (!n) return LHD_OK;
  double *a = malloc(n * n * sizeof *a), *vr = malloc(n * n * sizeof *vr);
  double *wr = malloc(n * sizeof *wr), *wi = malloc(n * sizeof *wi);
  lapack_int *ipiv = malloc(n * sizeof *ipiv);
  b->lam = malloc(n * sizeof *b->lam);
  b->W = malloc(n * n * sizeof *b->W);
  b->Winv = malloc(n * n * sizeof *b->Winv);
  int status = LHD_OK;
  if (!a || !vr || !wr || !wi || !ipiv || !b->lam || !b->W || !b->Winv) {
    status = LHD_ENOMEM;
    goto done;
  }
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) a[i + n * j] = A[off + i + N * (off + j)];
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)n, a, (lapack_int)n, wr, wi, NULL, 1,
                    vr, (lapack_int)n) != 0) {
    status = LHD_ELAPACK;
    goto done;
  }
  for (size_t k = 0; k < n; k++) {
    b->lam[k] = wr[k] + I * wi[k];
    if (wr[k] >= 0.0) {
      status = LHD_EUNSTABLE;
      goto done;
    }
    if (wi[k] != 0.0 && k + 1 < n) {
      for (size_t i = 0; i < n; i++) {
        b->W[i + n * k] = vr[i + n * k] + I * vr[i + n * (k + 1)];
        b->W[i + n * (k + 1)] = vr[i + n * k] - I * vr[i + n * (k + 1)];
      }
      b->lam[k + 1] = wr[k + 1] + I * wi[k + 1];
      k++;
    } else {
      for (size_t i = 0; i < n; i++) b->W[i + n * k] = vr[i + n * k];
    }
  }
  memcpy(b->Winv, b->W, n * n * sizeof *b->Winv);
  if (LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, b->Winv, (lapack_int)n,
                          ipiv) != 0)
    status = LHD_ENUMERIC;
  else if (LAPACKE_zgetri(LAPACK_COL_MAJOR, (lapack_int)n, b->Winv, (lapack_int)n, ipiv) != 0)
    status = LHD_ELAPACK;
  if (!status && keep) {
    if (!(b->dgeev = malloc(n * (n + 2) * sizeof *b->dgeev))) status = LHD_ENOMEM;
    else {
      memcpy(b->dgeev, wr, n * sizeof *wr);
      memcpy(b->dgeev + n, wi, n * sizeof *wi);
      memcpy(b->dgeev + 2 * n, vr, n * n * sizeof *vr);
    }
  }
done:
  free(a);
  free(vr);
  free(wr);
  free(wi);
  free(ipiv);
  return status;
}

/* The most states of a weighting filter: two per section. */
#define FILTER_STATES_MAX (2 * LHD_WEIGHTING_MAX_SECTIONS)

/* An input block: states [off, off + n) driven by the noise only, driving the vehicle; its
 * eigen-decomposition e (shared by the road groups, which are copies of one filter). */
typedef struct {
  size_t off, n;
  const eig_block *e;
} input_block;

/* Road groups (at most one per contact) plus operating-force filters. */
#define INPUT_BLOCKS_MAX (LHD_MODEL_ROAD_CONTACTS_MAX + LHD_OPERATING_FORCES_MAX)

/* The diagonal blocks of the state matrix: vehicle (states [0, off_in)), the input blocks (G
 * road groups, each a copy of road, then one two-state filter per operating force) in
 * [off_in, off_in + n_in_states), and the three weighting filters after them. */
typedef struct {
  eig_block veh, road, force[LHD_OPERATING_FORCES_MAX], fil[3];
  int veh_shared;          /* veh is a view of an lhd_response_basis: not freed here */
  size_t n_forces, n_in, off_in, n_in_states;
  input_block in[INPUT_BLOCKS_MAX];
} block_basis;

/* fil[] are views of the shared filter decompositions (filter_block): not freed here */
static void block_basis_free(block_basis *bb) {
  if (!bb->veh_shared) eig_block_free(&bb->veh);
  eig_block_free(&bb->road);
  for (size_t f = 0; f < bb->n_forces; f++) eig_block_free(&bb->force[f]);
}

/* A weighting filter's block of the state matrix depends on the weighting alone (its sections'
 * coefficients; the signal it filters enters below the block), so its eigen-decomposition is
 * computed once per process, from the first state matrix that has it, and shared read-only by
 * every later evaluation - the same numbers from the same dgeev, so the results are unchanged. */
static eig_block filter_cache[LHD_WEIGHTING_COUNT];
static int filter_cached[LHD_WEIGHTING_COUNT];

/* *out: a view of weighting w's decomposition placed at states [off, off + n) (n 0: none). */
static int filter_block(const double *A, size_t N, size_t off, size_t n, int w, eig_block *out) {
  memset(out, 0, sizeof *out);
  out->off = off;
  if (!n) return LHD_OK;
  if (w < 0 || w >= LHD_WEIGHTING_COUNT) return LHD_EINVAL;
  int status = LHD_OK;
#pragma omp critical(lhd_response_filter_cache)
  if (!filter_cached[w]) {
    status = eig_block_compute(A, N, off, n, 0, &filter_cache[w]);
    if (status) eig_block_free(&filter_cache[w]);
    else filter_cached[w] = 1;
  }
  if (status) return status;
  if (filter_cache[w].n != n) return LHD_EINVAL;
  *out = filter_cache[w];
  out->off = off;
  return LHD_OK;
}

struct lhd_response_basis {
  eig_block veh;           /* the vehicle block's decomposition, states [0, n_state) */
};

int lhd_response_basis_compute(const lhd_model *model, double speed_m_s,
                               lhd_response_basis **out) {
  if (out) *out = NULL;
  if (!model || !out) return LHD_EINVAL;
  lhd_state_space vs;
  int status = lhd_state_space_build(model, speed_m_s, &vs);
  if (status) return status;
  lhd_response_basis *b = calloc(1, sizeof *b);
  status = b ? eig_block_compute(vs.A, vs.n_state, 0, vs.n_state, 1, &b->veh) : LHD_ENOMEM;
  lhd_state_space_free(&vs);
  if (status) lhd_response_basis_free(b);
  else *out = b;
  return status;
}

void lhd_response_basis_free(lhd_response_basis *b) {
  if (!b) return;
  eig_block_free(&b->veh);
  free(b);
}

const double *lhd_response_basis_dgeev(const lhd_response_basis *b, size_t n) {
  return b && b->veh.n == n ? b->veh.dgeev : NULL;
}

int lhd_model_speed_dependent(const lhd_model *model) {
  for (size_t m = 0; model && m < model->n_series; m++)
    if (model->series[m].c_speed != 0.0) return 1;
  return 0;
}

/* The diagonal blocks' decompositions; the vehicle's from `shared` when it is given (of this
 * vehicle block: the same numbers as computing it here). */
static int block_basis_compute(const double *A, size_t N, size_t off_road, size_t nr, size_t G,
                               size_t nF, const size_t nf[3], const int wts[3],
                               const lhd_response_basis *shared, block_basis *bb) {
  memset(bb, 0, sizeof *bb);
  bb->n_forces = nF;
  bb->off_in = off_road;
  int status = LHD_OK;
  if (shared && shared->veh.n == off_road) {
    bb->veh = shared->veh;
    bb->veh_shared = 1;
  } else {
    status = eig_block_compute(A, N, 0, off_road, 0, &bb->veh);
  }
  if (!status) status = eig_block_compute(A, N, off_road, G ? nr : 0, 0, &bb->road);
  size_t off = off_road;
  for (size_t g = 0; g < G; g++, off += nr) bb->in[bb->n_in++] = (input_block){off, nr, &bb->road};
  for (size_t f = 0; f < nF && !status; f++, off += 2) {
    status = eig_block_compute(A, N, off, 2, 0, &bb->force[f]);
    bb->in[bb->n_in++] = (input_block){off, 2, &bb->force[f]};
  }
  bb->n_in_states = off - off_road;
  for (size_t a = 0; a < 3 && !status; a++) {
    status = filter_block(A, N, off, nf[a], wts[a], &bb->fil[a]);
    off += nf[a];
  }
  return status;
}

/* Eigenvalues lam and eigenvectors V (N x N, zeroed by the caller; not normalized) of the state
 * matrix A from its diagonal blocks. Column c of V belongs to the eigenvalue of state c's block.
 * A weighting filter is driven by one signal, its axis' seat acceleration acc[a + 3 s] over the
 * vehicle and input states s: its rows there are the rank one drive[F] acc_a^T (see
 * append_weighting), so a driving eigenvector v (eigenvalue l) extends into it as
 * (acc_a^T v) (l I - A_FF)^-1 drive[F]. Errors: LHD_ENOMEM, LHD_ENUMERIC (a driven block's
 * eigenvalue equals a driving one). */
static int assemble_eigenbasis(const double *A, size_t N, const block_basis *bb,
                               const double *acc, const double *drive, double complex *V,
                               double complex *lam) {
  const eig_block *veh = &bb->veh;
  size_t nv = veh->n, oR = bb->off_in, nR = bb->n_in_states, off_fil = oR + nR;
  const double complex one = 1.0, zero = 0.0;
  size_t nt = nv * nR > FILTER_STATES_MAX * off_fil ? nv * nR : FILTER_STATES_MAX * off_fil;
  double complex *R = malloc((nt + 1) * sizeof *R), *T = malloc((nt + 1) * sizeof *T);
  if (!R || !T) {
    free(R);
    free(T);
    return LHD_ENOMEM;
  }
  for (size_t m = 0; m < nv; m++) {
    lam[m] = veh->lam[m];
    memcpy(V + N * m, veh->W + nv * m, nv * sizeof *V);
  }
  /* input eigenvectors, and the vehicle's response to them, (l I - A_vv)^-1 A_vi y, all at once
   * through the vehicle's eigenbasis */
  for (size_t b = 0; b < bb->n_in; b++) {
    const input_block *ib = &bb->in[b];
    size_t o = ib->off, nb = ib->n;
    for (size_t m = 0; m < nb; m++) {
      size_t c = o - oR + m;
      lam[o + m] = ib->e->lam[m];
      memcpy(V + N * (o + m) + o, ib->e->W + nb * m, nb * sizeof *V);
      for (size_t i = 0; i < nv; i++) {
        double complex sum = 0.0;
        for (size_t j = 0; j < nb; j++) sum += A[i + N * (o + j)] * ib->e->W[j + nb * m];
        R[i + nv * c] = sum;
      }
    }
  }
  if (nR && nv) {
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nv, (int)nR, (int)nv, &one,
                veh->Winv, (int)nv, R, (int)nv, &zero, T, (int)nv);
    for (size_t c = 0; c < nR; c++)
      for (size_t i = 0; i < nv; i++) T[i + nv * c] /= lam[oR + c] - veh->lam[i];
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nv, (int)nR, (int)nv, &one,
                veh->W, (int)nv, T, (int)nv, &zero, V + N * oR, (int)N);
  }
  /* the weighting filters: their own eigenvectors, and their response to the others,
   * W_F [(acc_a^T v_c) (W_F^-1 drive)_i / (l_c - mu_i)] for all driving columns c at once */
  for (size_t a = 0; a < 3; a++) {
    const eig_block *F = &bb->fil[a];
    size_t nf = F->n;
    if (!nf) continue;
    double complex g[FILTER_STATES_MAX];
    for (size_t i = 0; i < nf; i++) {
      double complex sum = 0.0;
      for (size_t j = 0; j < nf; j++) sum += F->Winv[i + nf * j] * drive[F->off + j];
      g[i] = sum;
    }
    for (size_t c = 0; c < off_fil; c++) {
      const double complex *v = V + N * c;
      double complex u = 0.0;
      for (size_t st = 0; st < off_fil; st++) u += acc[a + 3 * st] * v[st];
      for (size_t i = 0; i < nf; i++) T[i + nf * c] = u * g[i] / (lam[c] - F->lam[i]);
    }
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nf, (int)off_fil, (int)nf, &one,
                F->W, (int)nf, T, (int)nf, &zero, V + F->off, (int)N);
    for (size_t m = 0; m < nf; m++) {
      lam[F->off + m] = F->lam[m];
      memcpy(V + N * (F->off + m) + F->off, F->W + nf * m, nf * sizeof *V);
    }
  }
  free(R);
  free(T);
  for (size_t i = 0; i < N * N; i++)
    if (!isfinite(creal(V[i])) || !isfinite(cimag(V[i]))) return LHD_ENUMERIC;
  return LHD_OK;
}

/* U = V^-1 for V from assemble_eigenbasis, block by block. With the blocks in the order inputs,
 * vehicle, filters, V = [Wr 0 0; Xvr Wv 0; Xfr Xfv Wf] (Wr, Wf block diagonal over the input
 * blocks and the filters), so
 *   U = [Wr^-1  0  0; Uvr  Wv^-1  0; -Wf^-1 (Xfr Wr^-1 + Xfv Uvr)  -Wf^-1 Xfv Wv^-1  Wf^-1],
 *   Uvr = -Wv^-1 Xvr Wr^-1.
 * U: N x N, zeroed by the caller. Errors: LHD_ENOMEM. */
static int invert_eigenbasis(size_t N, const block_basis *bb, const double complex *V,
                             double complex *U) {
  const eig_block *veh = &bb->veh;
  size_t nv = veh->n, oR = bb->off_in, nR = bb->n_in_states, oF = oR + nR, nF = N - oF;
  const double complex one = 1.0, zero = 0.0, minus = -1.0;
  double complex *T = malloc((nv * nR + 1) * sizeof *T), *S = malloc((nF * nv + 1) * sizeof *S);
  double complex *Q = malloc((nF * nR + 1) * sizeof *Q);
  if (!T || !S || !Q) {
    free(T);
    free(S);
    free(Q);
    return LHD_ENOMEM;
  }
  /* diagonal blocks */
  for (size_t j = 0; j < nv; j++) memcpy(U + N * j, veh->Winv + nv * j, nv * sizeof *U);
  for (size_t b = 0; b < bb->n_in; b++) {
    const input_block *ib = &bb->in[b];
    for (size_t j = 0; j < ib->n; j++)
      memcpy(U + ib->off + N * (ib->off + j), ib->e->Winv + ib->n * j, ib->n * sizeof *U);
  }
  for (size_t a = 0; a < 3; a++) {
    const eig_block *F = &bb->fil[a];
    for (size_t j = 0; j < F->n; j++)
      memcpy(U + F->off + N * (F->off + j), F->Winv + F->n * j, F->n * sizeof *U);
  }
  /* Uvr = -Wv^-1 (Xvr Wr^-1); T = Xvr Wr^-1, input block by input block */
  if (nv && nR) {
    for (size_t b = 0; b < bb->n_in; b++) {
      const input_block *ib = &bb->in[b];
      cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nv, (int)ib->n, (int)ib->n,
                  &one, V + N * ib->off, (int)N, ib->e->Winv, (int)ib->n, &zero,
                  T + nv * (ib->off - oR), (int)nv);
    }
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nv, (int)nR, (int)nv, &minus,
                veh->Winv, (int)nv, T, (int)nv, &zero, U + N * oR, (int)N);
  }
  if (nF) {
    /* S = Xfv Wv^-1; Q = Xfr Wr^-1 + Xfv Uvr */
    if (nv)
      cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nF, (int)nv, (int)nv, &one,
                  V + oF, (int)N, veh->Winv, (int)nv, &zero, S, (int)nF);
    if (nR) {
      for (size_t b = 0; b < bb->n_in; b++) {
        const input_block *ib = &bb->in[b];
        cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nF, (int)ib->n, (int)ib->n,
                    &one, V + oF + N * ib->off, (int)N, ib->e->Winv, (int)ib->n, &zero,
                    Q + nF * (ib->off - oR), (int)nF);
      }
      if (nv)
        cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)nF, (int)nR, (int)nv, &one,
                    V + oF, (int)N, U + N * oR, (int)N, &one, Q, (int)nF);
    }
    /* -Wf^-1 S and -Wf^-1 Q, filter by filter */
    for (size_t a = 0; a < 3; a++) {
      const eig_block *F = &bb->fil[a];
      if (!F->n) continue;
      size_t r = F->off - oF;
      if (nv)
        cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)F->n, (int)nv, (int)F->n,
                    &minus, F->Winv, (int)F->n, S + r, (int)nF, &zero, U + F->off, (int)N);
      if (nR)
        cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)F->n, (int)nR, (int)F->n,
                    &minus, F->Winv, (int)F->n, Q + r, (int)nF, &zero, U + F->off + N * oR,
                    (int)N);
    }
  }
  free(T);
  free(S);
  free(Q);
  return LHD_OK;
}

static double cmag(double complex z) { return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z)); }

/* 1-norm condition number of the eigenbasis V (inverse U) scaled to unit columns, as dgeev's:
 * ||V D||_1 ||D^-1 U||_1, D = diag(1 / |v_j|). colnorm: [N] scratch. */
static double basis_condition(size_t N, const double complex *V, const double complex *U,
                              double *colnorm) {
  double norm_v = 0.0, norm_u = 0.0;
  for (size_t j = 0; j < N; j++) {
    double s1 = 0.0, s2 = 0.0;
    for (size_t i = 0; i < N; i++) {
      double m = cmag(V[i + N * j]);
      s1 += m;
      s2 += m * m;
    }
    colnorm[j] = sqrt(s2);
    norm_v = fmax(norm_v, s1 / colnorm[j]);
  }
  for (size_t j = 0; j < N; j++) {
    double s = 0.0;
    for (size_t i = 0; i < N; i++) s += colnorm[i] * cmag(U[i + N * j]);
    norm_u = fmax(norm_u, s);
  }
  return norm_v * norm_u;
}

/* Above this condition number of the block-assembled eigenbasis (near-defective A, e.g. a
 * critically damped seat) its propagated parts and block inverse amplify rounding more than one
 * dgeev of the whole matrix; below it (bundled models: 1e4) they are as accurate or better. */
#define BLOCK_COND_MAX 1e6
/* Largest condition number of the eigenbasis the covariance path accepts (error ~ cond^2 eps:
 * 2e-4 at 1e6; the bundled models are at 1e4). An exactly critically damped mode exceeds it. */
#define COV_COND_MAX 1e6

/* The covariance path's linear system: vehicle, inputs and weighting filters as one state space
 * z' = A z + B w driven by unit white noises w, and the output rows y = Cy z (three weighted
 * seat accelerations, then the constraint outputs). */
typedef struct {
  contact_set cs;
  lhd_road_filter rf;
  size_t N, nn, ny, ns, nr, G, nF, off_road, off_force, off_fil;
  size_t nf[3];
  const int *wts;
  state_space ss;   /* A [N x N], B [N x nn] */
  double *Cy;       /* [ny x N] */
  double *acc_rows; /* [3 x N] the seat accelerations driving the weighting filters */
  double *drive;    /* [N] the gain of a filter's input in each of its states */
} cov_system;

static void cov_system_free(cov_system *sy) {
  free(sy->ss.A);
  free(sy->ss.B);
  free(sy->Cy);
  free(sy->acc_rows);
  free(sy->drive);
  memset(sy, 0, sizeof *sy);
}

static int cov_system_build(const lhd_vehicle *veh, const lhd_model *model,
                            const lhd_output *outs, size_t n_out, const lhd_response_input *in,
                            cov_system *sy) {
  memset(sy, 0, sizeof *sy);
  contact_set *cs = &sy->cs;
  int status = contacts_build(veh, model, in->speed_m_s, cs);
  if (status) return status;
  lhd_road_filter *rf = &sy->rf;
  status = lhd_road_filter_build(in->road, in->speed_m_s, cs->two_tracks, rf);
  if (status) return status;
  lhd_state_space vs;
  status = lhd_state_space_build(model, in->speed_m_s, &vs);
  if (status) return status;
  size_t n = model->n, nr = rf->n, G = cs->n_groups, nc = cs->n, nF = model->n_forces;
  size_t ns = vs.n_state, ov = vs.n_pos;
  size_t *nf = sy->nf, nfil = 0;
  const int *wts = sy->wts = axis_weightings(in);
  for (size_t a = 0; a < 3; a++) nfil += nf[a] = weighting_states(wts[a]);
  /* states: the model's, the road groups' filters, two per operating force's filter, the
   * weighting filters */
  size_t N = ns + G * nr + 2 * nF + nfil, nn = 2 * G + nF, ny = 3 + n_out;
  size_t off_road = ns, off_force = ns + G * nr, off_fil = off_force + 2 * nF;
  sy->N = N, sy->nn = nn, sy->ny = ny, sy->ns = ns, sy->nr = nr, sy->G = G, sy->nF = nF;
  sy->off_road = off_road, sy->off_force = off_force, sy->off_fil = off_fil;

  state_space ss = {N, nn, calloc(N * N, sizeof(double)), calloc(N * nn, sizeof(double))};
  sy->ss = ss;
  double *U = calloc(nc * N, sizeof *U), *Ud = calloc(nc * N, sizeof *Ud);
  double *Udn = calloc(nc * nn, sizeof *Udn);
  double *Cy = sy->Cy = calloc(ny * N, sizeof *Cy), *prow = malloc(N * sizeof *prow);
  signal acc = {calloc(N, sizeof(double)), calloc(nn, sizeof(double))};
  double *acc_rows = sy->acc_rows = malloc(3 * N * sizeof *acc_rows);
  double *drive = sy->drive = calloc(N, sizeof *drive);
  if (!ss.A || !ss.B || !U || !Ud || !Udn || !Cy || !prow || !acc.row || !acc.noise ||
      !acc_rows || !drive) {
    status = LHD_ENOMEM;
    goto done;
  }
  /* the model's state space */
  for (size_t j = 0; j < ns; j++)
    for (size_t i = 0; i < ns; i++) ss.A[i + N * j] = vs.A[i + ns * j];
  /* operating forces: F = c x of a filter driven by its own unit white noise */
  for (size_t f = 0; f < nF; f++) {
    double Af[4], Bf[2], cf[2];
    size_t o = off_force + 2 * f;
    lhd_operating_force_filter(&veh->operating_forces[f], Af, Bf, cf);
    double scale = in->force_scale ? in->force_scale[f] : 1.0;
    for (size_t j = 0; j < 2; j++) {
      for (size_t i = 0; i < 2; i++) ss.A[o + i + N * (o + j)] = Af[i + 2 * j];
      ss.B[o + j + N * (2 * G + f)] = scale * Bf[j];
      for (size_t i = 0; i < ns; i++) ss.A[i + N * (o + j)] += vs.B_force[i + ns * f] * cf[j];
    }
  }
  /* road shaping filters, one copy per delay group; contact displacement/velocity rows */
  for (size_t g = 0; g < G; g++) {
    size_t o = off_road + g * nr;
    for (size_t j = 0; j < nr; j++) {
      for (size_t i = 0; i < nr; i++) ss.A[o + i + N * (o + j)] = rf->A[i + nr * j];
    }
    for (size_t k = 0; k < 2; k++)
      for (size_t i = 0; i < nr; i++) ss.B[o + i + N * (2 * g + k)] = rf->B[i + nr * k];
  }
  for (size_t p = 0; p < nc; p++) {
    size_t g = cs->group_of[p], o = off_road + g * nr;
    for (size_t i = 0; i < nr; i++) {
      double c = cs->w[p][0] * rf->cS[i] + cs->w[p][1] * rf->cA[i];
      if (c == 0.0) continue;
      U[p + nc * (o + i)] += c;
      /* d/dt of c^T x = c^T (A x + B w) */
      for (size_t j = 0; j < nr; j++) Ud[p + nc * (o + j)] += c * rf->A[i + nr * j];
      for (size_t k = 0; k < 2; k++) Udn[p + nc * (2 * g + k)] += c * rf->B[i + nr * k];
    }
  }
  /* the road drives the model through B_road u + B_rate u' */
  for (size_t p = 0; p < nc; p++)
    for (size_t i = 0; i < ns; i++) {
      double br = vs.B_road[i + ns * p], bv = vs.B_rate[i + ns * p];
      if (br == 0.0 && bv == 0.0) continue;
      for (size_t st = off_road; st < off_force; st++)
        ss.A[i + N * st] += br * U[p + nc * st] + bv * Ud[p + nc * st];
      for (size_t k = 0; k < 2 * G; k++) ss.B[i + N * k] += bv * Udn[p + nc * k];
    }
  /* seat acceleration per axis (the velocity states' rows) -> weighting filter -> weighted
   * output rows */
  size_t next = off_fil;
  for (size_t a = 0; a < 3; a++) {
    for (size_t st = 0; st < N; st++) {
      double sum = 0.0;
      for (size_t j = 0; j < n; j++) sum += model->seat_map[a + 3 * j] * ss.A[ov + j + N * st];
      acc.row[st] = sum;
    }
    for (size_t k = 0; k < nn; k++) {
      double sum = 0.0;
      for (size_t j = 0; j < n; j++) sum += model->seat_map[a + 3 * j] * ss.B[ov + j + N * k];
      acc.noise[k] = sum;
    }
    for (size_t st = 0; st < N; st++) acc_rows[a + 3 * st] = acc.row[st];
    status = append_weighting(&ss, &next, wts[a], &acc, prow, drive);
    for (size_t st = 0; st < N; st++) Cy[a + ny * st] = prow[st];
    if (status) goto done;
  }
  /* constraint output rows: deflections over the position states; a tyre load k_z (D_z q + u)
   * plus the force of a series branch between the tyre and the road */
  for (size_t o = 0; o < n_out; o++) {
    const double *D = model->conn_map + (size_t)outs[o].connection * 6 * n;
    size_t d = (size_t)outs[o].direction, y = 3 + o;
    double scale = 1.0;
    if (outs[o].kind == LHD_OUTPUT_TYRE_LOAD) {
      size_t p = 0;
      while (model->contact_connection[p] != outs[o].connection) p++;
      scale = model->conn_k[(size_t)outs[o].connection * 6 + d];
      for (size_t st = 0; st < N; st++) Cy[y + ny * st] += scale * U[p + nc * st];
      for (size_t m = 0; m < model->n_series; m++)
        if (model->series[m].contact == (int)p) Cy[y + ny * (ov + n + m)] += model->series[m].k;
    }
    lhd_state_space_position_row(model, &vs, D + d, 6, prow);
    for (size_t st = 0; st < ns; st++) Cy[y + ny * st] += scale * prow[st];
  }

done:
  lhd_state_space_free(&vs);
  free(U);
  free(Ud);
  free(Udn);
  free(prow);
  free(acc.row);
  free(acc.noise);
  if (status) cov_system_free(sy);
  return status;
}

/* The derivatives of a scenario's variances, in the eigenbasis of its state matrix (A V = V L,
 * Ui = V^-1). In that fixed basis a perturbation dA of A is L + E, E = Ui dA V, the noise
 * inputs b = Ui B move by Ui dB and the output rows c = Cy V by dCy V. Every part of the
 * covariance P~ = sum_g X_gg + sum_{delayed pairs} (D X_gh + (D X_gh)^H) then moves as
 *   dX = K o (E X + X E^H + db_g b_h^H + b_g db_h^H)   (the same Lyapunov kernel K),
 *   dD = Phi o E, Phi_ij = (e^{l_i d} - e^{l_j d}) / (l_i - l_j)   (divided differences of the
 *        exponential; d e^{l d} / dl where l_i = l_j),
 * and the variance c P~ c^H by c dP~ c^H + 2 Re(dc P~ c^H). E of a parameter has a small rank
 * (a spring or damper of one connection: one per connection and direction), so with
 * E = sum_r alpha_r beta_r^T each term is a bilinear form u^T K v or u^T Phi v: O(N^2) per
 * rank, output and term instead of products of N x N matrices. */

/* a b as C computes it for finite a and b (the same bits), without Annex G's recovery of
 * infinite parts when the result is NaN (a branch and a call to libgcc per product): the hot
 * loops of the covariance path multiply finite numbers only, and this one vectorizes. */
static inline double complex cmul(double complex a, double complex b) {
  return CMPLX(creal(a) * creal(b) - cimag(a) * cimag(b),
               creal(a) * cimag(b) + cimag(a) * creal(b));
}

/* The Lyapunov kernel -1 / (li + conj lj) in the eigenbasis, the division written out (the
 * denominator's real part is below 0: the library's complex division, with its scaling for
 * extreme magnitudes, is not needed and was a tenth of the tangent's set-up). */
static double complex lyapunov_kernel(double complex li, double complex lj) {
  double dr = creal(li) + creal(lj), di = cimag(li) - cimag(lj);
  return -(dr - I * di) / (dr * dr + di * di);
}

/* A residual entry below this fraction of the first pivot is rounding of the difference dA of
 * two perturbed systems, not a rank of it. */
#define LOW_RANK_DROP 1e-10

/* Rank factors of a real N x N matrix dA: dA = sum_r a_r b_r^T (r < *rank), a and b [N x N]
 * column r, by Gaussian elimination with complete pivoting on its nonzero rows and columns
 * (a cross approximation: exact after rank(dA) steps, O(rows x cols) work per rank, against a
 * full SVD of the block); it stops when the largest residual entry falls below LOW_RANK_DROP of
 * the first pivot. Errors: LHD_ENOMEM. */
static int low_rank(const double *dA, size_t N, double *a, double *b, size_t *rank) {
  *rank = 0;
  size_t *rows = malloc(2 * N * sizeof *rows), *cols = rows + N, nr = 0, nc = 0;
  if (!rows) return LHD_ENOMEM;
  for (size_t i = 0; i < N; i++) {
    int row = 0, col = 0;
    for (size_t j = 0; j < N; j++) {
      row |= dA[i + N * j] != 0.0;
      col |= dA[j + N * i] != 0.0;
    }
    if (row) rows[nr++] = i;
    if (col) cols[nc++] = i;
  }
  double *m = malloc((nr * nc + nr + nc + 1) * sizeof *m);
  if (!m) {
    free(rows);
    return LHD_ENOMEM;
  }
  double *u = m + nr * nc, *w = u + nr; /* the pivot's column and its row over the pivot */
  for (size_t j = 0; j < nc; j++)
    for (size_t i = 0; i < nr; i++) m[i + nr * j] = dA[rows[i] + N * cols[j]];
  size_t k = nr < nc ? nr : nc;
  double first = 0.0;
  for (size_t r = 0; r < k; r++) {
    size_t pi = 0, pj = 0;
    double big = 0.0;
    for (size_t j = 0; j < nc; j++)
      for (size_t i = 0; i < nr; i++)
        if (fabs(m[i + nr * j]) > big) big = fabs(m[i + nr * j]), pi = i, pj = j;
    if (r == 0) first = big;
    if (!(big > LOW_RANK_DROP * first)) break;
    double pivot = m[pi + nr * pj];
    for (size_t i = 0; i < nr; i++) u[i] = m[i + nr * pj];
    for (size_t j = 0; j < nc; j++) w[j] = m[pi + nr * j] / pivot;
    for (size_t j = 0; j < nc; j++)
      for (size_t i = 0; i < nr; i++) m[i + nr * j] -= u[i] * w[j];
    memset(a + N * r, 0, N * sizeof *a);
    memset(b + N * r, 0, N * sizeof *b);
    for (size_t i = 0; i < nr; i++) a[rows[i] + N * r] = u[i];
    for (size_t j = 0; j < nc; j++) b[cols[j] + N * r] = w[j];
    (*rank)++;
  }
  free(m);
  free(rows);
  return LHD_OK;
}

/* The divided difference (e^{a d} - e^{b d}) / (a - b) from ea = e^{a d}, eb = e^{b d}; near
 * a = b, where it cancels (|x| < 1e-4), ea d (e^x - 1) / x with x = (b - a) d by its series.
 * The division is written out: a - b is then at least 1e-4 / d, no scaling is needed. */
static double complex exp_divided_difference(double complex a, double complex b, double d,
                                             double complex ea, double complex eb) {
  double complex x = (b - a) * d;
  double x2 = creal(x) * creal(x) + cimag(x) * cimag(x);
  if (x2 < 1e-8) return ea * d * (1.0 + x / 2.0 + x * x / 6.0);
  double complex h = a - b;
  return (ea - eb) * conj(h) / (creal(h) * creal(h) + cimag(h) * cimag(h));
}

/* sum_i u_i w_i */
static double complex zdot(size_t N, const double complex *u, const double complex *w) {
  double complex s = 0.0;
  for (size_t i = 0; i < N; i++) s += cmul(u[i], w[i]);
  return s;
}

/* The eigenbasis' conjugate pairs, as the blocks' dgeev gives them: kind[k] 1 for the first of a
 * pair (Im > 0, its conjugate at k + 1), 2 for the second, 0 for a real eigenvalue. Returns 0
 * when the eigenvalues do not come so. */
static int conjugate_pairs(size_t N, const double complex *lam, unsigned char *kind) {
  for (size_t k = 0; k < N; k++) {
    kind[k] = 0;
    if (cimag(lam[k]) == 0.0) continue;
    if (!(cimag(lam[k]) > 0.0) || k + 1 >= N || lam[k + 1] != conj(lam[k])) return 0;
    kind[k] = 1;
    kind[++k] = 2;
  }
  return 1;
}

/* The real coordinates uh of m conjugate-symmetric vectors u (columns of N; u at a pair's second
 * index the conjugate of u at its first): u = Q uh, Q = [1 i; 1 -i] on a pair, 1 on a real
 * eigenvalue (a pair's two entries averaged against rounding). */
static void real_coordinates(size_t N, const unsigned char *kind, const double complex *u,
                             size_t m, double *uh) {
  for (size_t c = 0; c < m; c++) {
    const double complex *x = u + N * c;
    double *y = uh + N * c;
    for (size_t k = 0; k < N; k++) {
      if (!kind[k]) {
        y[k] = creal(x[k]);
        continue;
      }
      y[k] = 0.5 * (creal(x[k]) + creal(x[k + 1]));
      y[k + 1] = 0.5 * (cimag(x[k]) - cimag(x[k + 1]));
      k++;
    }
  }
}

/* The real N x N matrix Mh = Q^T M Q of a pair-symmetric M (M at two indices' partners the
 * conjugate of M at them, as the kernel K and the divided differences Phi of a real matrix'
 * eigenvalues): u^T M v = uh^T Mh vh for conjugate-symmetric u and v, a real product of a
 * quarter of the complex one's work. T: [N x N] work. */
static void real_bilinear(size_t N, const unsigned char *kind, const double complex *M,
                          double complex *T, double *Mh) {
  for (size_t j = 0; j < N; j++) { /* T = M Q */
    const double complex *m0 = M + N * j, *m1 = m0 + N;
    if (!kind[j]) {
      memcpy(T + N * j, m0, N * sizeof *T);
      continue;
    }
    for (size_t i = 0; i < N; i++) {
      double complex d = m0[i] - m1[i];
      T[i + N * j] = m0[i] + m1[i];
      T[i + N * (j + 1)] = CMPLX(-cimag(d), creal(d)); /* i d */
    }
    j++;
  }
  for (size_t j = 0; j < N; j++) /* Mh = Re(Q^T T) */
    for (size_t i = 0; i < N; i++) {
      const double complex *t = T + i + N * j;
      Mh[i + N * j] = kind[i] == 0   ? creal(t[0])
                      : kind[i] == 1 ? creal(t[0]) + creal(t[1])
                                     : cimag(t[0]) - cimag(t[-1]);
    }
}

/* sum_i u_i w_i, real */
static double rdot(size_t N, const double *u, const double *w) {
  double s = 0.0;
  for (size_t i = 0; i < N; i++) s += u[i] * w[i];
  return s;
}

/* Express a perturbed system (built on `model`) in the position coordinates of the reference
 * model `ref`: where the stiffness matrix is singular (rolling tyres) the position states are
 * an eigenbasis of its range, which turns with every change of a stiffness, so the perturbed
 * system's states differ from the reference's by p_ref = R p, R = P_ref^T P (orthogonal: both
 * span the same range). A -> T A T^T, B -> T B, Cy -> Cy T^T with T = R on the positions.
 * Errors: LHD_EINVAL (another number of positions), LHD_ENOMEM. */
static int align_positions(cov_system *sy, const lhd_model *model, const lhd_model *ref) {
  size_t n = model->n, np = model->n_pos, N = sy->N, nn = sy->nn, ny = sy->ny;
  if (ref->n != n || ref->n_pos != np) return LHD_EINVAL;
  int same = 1;
  for (size_t i = 0; i < n * np && same; i++) same = model->pos_basis[i] == ref->pos_basis[i];
  if (same || !np) return LHD_OK;
  double *R = malloc((np * np + np * (N > ny ? N : ny)) * sizeof *R), *T = R + np * np;
  if (!R) return LHD_ENOMEM;
  cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)np, (int)np, (int)n, 1.0,
              ref->pos_basis, (int)n, model->pos_basis, (int)n, 0.0, R, (int)np);
  /* rows: A[0:np, :] = R A[0:np, :], B likewise; columns: A[:, 0:np] R^T, Cy[:, 0:np] R^T */
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)np, (int)N, (int)np, 1.0, R,
              (int)np, sy->ss.A, (int)N, 0.0, T, (int)np);
  for (size_t j = 0; j < N; j++)
    for (size_t i = 0; i < np; i++) sy->ss.A[i + N * j] = T[i + np * j];
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)np, (int)nn, (int)np, 1.0, R,
              (int)np, sy->ss.B, (int)N, 0.0, T, (int)np);
  for (size_t j = 0; j < nn; j++)
    for (size_t i = 0; i < np; i++) sy->ss.B[i + N * j] = T[i + np * j];
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, (int)N, (int)np, (int)np, 1.0, sy->ss.A,
              (int)N, R, (int)np, 0.0, T, (int)N);
  memcpy(sy->ss.A, T, N * np * sizeof *T);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, (int)ny, (int)np, (int)np, 1.0, sy->Cy,
              (int)ny, R, (int)np, 0.0, T, (int)ny);
  memcpy(sy->Cy, T, ny * np * sizeof *T);
  free(R);
  return LHD_OK;
}

/* What the tangent needs of a solved scenario. */
typedef struct {
  const cov_system *sy;
  const lhd_model *model;
  const double complex *lam, *V, *Ui, *Bt, *Ct; /* [N], [N x N] x 2, [N x nn], [ny x N] */
  const double *var;                            /* [ny] */
} cov_solution;

/* d rms / d theta of the outputs `need` marks (NULL: all; the others get 0) for each
 * parameter: d_rms[p * ny + y]. Errors: LHD_ENOMEM, LHD_EINVAL (a perturbed model of another
 * size) and those of building the perturbed systems. */
static int covariance_tangent(const cov_solution *so, const lhd_output *outs, size_t n_out,
                              const lhd_response_input *in, const lhd_response_param *params,
                              size_t n_params, const unsigned char *need, double *d_rms) {
  const cov_system *sy = so->sy;
  size_t N = sy->N, nn = sy->nn, ny = sy->ny, G = sy->G, NN = N * N;
  const double complex *lam = so->lam, *V = so->V, *Ui = so->Ui, *Bt = so->Bt, *Ct = so->Ct;
  const double complex one = 1.0, zero = 0.0;
  memset(d_rms, 0, n_params * ny * sizeof *d_rms);
  /* the delayed pairs of groups */
  size_t np = 0, pg[LHD_MODEL_ROAD_CONTACTS_MAX * LHD_MODEL_ROAD_CONTACTS_MAX];
  size_t ph[LHD_MODEL_ROAD_CONTACTS_MAX * LHD_MODEL_ROAD_CONTACTS_MAX];
  for (size_t g = 0; g < G; g++)
    for (size_t h = 0; h < G; h++)
      if (sy->cs.group_delay_s[h] - sy->cs.group_delay_s[g] > 0.0) {
        pg[np] = g;
        ph[np++] = h;
      }
  size_t *yl = malloc(ny * sizeof *yl), nyl = 0; /* the outputs asked for */
  for (size_t y = 0; yl && y < ny; y++)
    if (!need || need[y]) yl[nyl++] = y;
  /* workspace */
  size_t nv = nyl * (1 + 2 * np); /* vectors per rank through K */
  size_t total = NN * (2 + 2 * np) /* K, S, X and Phi per pair */ + N * np /* e per pair */ +
                 N * nyl * (1 + np) /* c, w per pair */ + 2 * N * nv /* K-form vectors */ +
                 2 * N * nyl * np /* Phi-form vectors */ + 5 * N;
  double complex *wsp = malloc(total * sizeof *wsp);
  double *psi = malloc(N * nyl * sizeof *psi), *dvar = malloc(nyl * sizeof *dvar);
  double *dA = malloc(NN * sizeof *dA), *ra = malloc(2 * NN * sizeof *ra), *rb = ra + NN;
  double *dB = malloc(N * nn * sizeof *dB), *dC = malloc(ny * N * sizeof *dC);
  /* the real forms: Kh, Phih per pair, the K- and Phi-form vectors' real coordinates, their
   * products; the conjugate pairs and a complex N x N work matrix */
  double *rsp = malloc((NN * (1 + np) + 3 * N * nv + 2 * N * nyl + 1) * sizeof *rsp);
  unsigned char *kind = malloc(N);
  double complex *Tw = malloc(NN * sizeof *Tw);
  int status = yl && wsp && psi && dvar && dA && ra && dB && dC && rsp && kind && Tw
                   ? LHD_OK
                   : LHD_ENOMEM;
  if (!status && !conjugate_pairs(N, lam, kind)) status = LHD_ENUMERIC;
  if (status) goto done;
  double *Kh = rsp, *Phih = Kh + NN, *Lh = Phih + NN * np, *Rh = Lh + N * nv, *KRh = Rh + N * nv;
  double *PLh = KRh + N * nv, *PRh = PLh + N * nyl;
  double complex *K = wsp, *S = K + NN, *X = S + NN, *Phi = X + NN * np, *E = Phi + NN * np;
  double complex *C = E + N * np, *W = C + N * nyl, *Lv = W + N * nyl * np, *Rv = Lv + N * nv;
  double complex *PL = Rv + N * nv, *PR = PL + N * nyl * np, *al = PR + N * nyl * np;
  double complex *be = al + N, *t1 = be + N, *t2 = t1 + N, *db = t2 + N;
  for (size_t j = 0; j < N; j++)
    for (size_t i = 0; i < N; i++) K[i + N * j] = lyapunov_kernel(lam[i], lam[j]);
  /* S = K o (b b^H) over every noise; X_pair = K o (b_g b_h^H) over the pair's two noises */
  cblas_zgemm(CblasColMajor, CblasNoTrans, CblasConjTrans, (int)N, (int)N, (int)nn, &one, Bt,
              (int)N, Bt, (int)N, &zero, S, (int)N);
  for (size_t i = 0; i < NN; i++) S[i] = cmul(S[i], K[i]);
  for (size_t q = 0; q < np; q++) {
    double complex *Xq = X + NN * q, *Pq = Phi + NN * q, *e = E + N * q;
    double delta = sy->cs.group_delay_s[ph[q]] - sy->cs.group_delay_s[pg[q]];
    cblas_zgemm(CblasColMajor, CblasNoTrans, CblasConjTrans, (int)N, (int)N, 2, &one,
                Bt + N * 2 * pg[q], (int)N, Bt + N * 2 * ph[q], (int)N, &zero, Xq, (int)N);
    for (size_t i = 0; i < NN; i++) Xq[i] = cmul(Xq[i], K[i]);
    for (size_t i = 0; i < N; i++) e[i] = cexp(lam[i] * delta);
    for (size_t j = 0; j < N; j++)
      for (size_t i = 0; i < N; i++)
        Pq[i + N * j] = exp_divided_difference(lam[i], lam[j], delta, e[i], e[j]);
    real_bilinear(N, kind, Pq, Tw, Phih + NN * q);
  }
  real_bilinear(N, kind, K, Tw, Kh);
  /* per output: its row c, w = X c^H per pair, psi = Re V P~ c^H */
  for (size_t l = 0; l < nyl; l++) {
    double complex *c = C + N * l;
    for (size_t j = 0; j < N; j++) c[j] = Ct[yl[l] + ny * j];
    for (size_t j = 0; j < N; j++) t1[j] = conj(c[j]);
    cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, S, (int)N, t1, 1, &zero, t2,
                1);
    for (size_t q = 0; q < np; q++) {
      const double complex *Xq = X + NN * q, *e = E + N * q;
      double complex *w = W + N * (l + nyl * q);
      cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, Xq, (int)N, t1, 1, &zero, w,
                  1);
      /* (D X + X^H D^H) c^H */
      for (size_t i = 0; i < N; i++) t2[i] += cmul(e[i], w[i]);
      for (size_t i = 0; i < N; i++) db[i] = cmul(conj(e[i]), t1[i]);
      cblas_zgemv(CblasColMajor, CblasConjTrans, (int)N, (int)N, &one, Xq, (int)N, db, 1, &one,
                  t2, 1);
    }
    cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, V, (int)N, t2, 1, &zero, t1,
                1);
    for (size_t i = 0; i < N; i++) psi[i + N * l] = creal(t1[i]);
  }
  for (size_t p = 0; p < n_params && !status; p++) {
    const lhd_response_param *pa = &params[p];
    cov_system lo, hi;
    status = cov_system_build(pa->vehicle_lo, pa->model_lo, outs, n_out, in, &lo);
    if (!status) {
      status = cov_system_build(pa->vehicle_hi, pa->model_hi, outs, n_out, in, &hi);
      if (status) cov_system_free(&lo);
    }
    if (status) break;
    if (lo.N != N || hi.N != N || lo.nn != nn || hi.nn != nn || !(pa->span != 0.0))
      status = LHD_EINVAL;
    if (!status) status = align_positions(&lo, pa->model_lo, so->model);
    if (!status) status = align_positions(&hi, pa->model_hi, so->model);
    for (size_t i = 0; !status && i < NN; i++) dA[i] = (hi.ss.A[i] - lo.ss.A[i]) / pa->span;
    for (size_t i = 0; !status && i < N * nn; i++) dB[i] = (hi.ss.B[i] - lo.ss.B[i]) / pa->span;
    for (size_t i = 0; !status && i < ny * N; i++) dC[i] = (hi.Cy[i] - lo.Cy[i]) / pa->span;
    cov_system_free(&lo);
    cov_system_free(&hi);
    size_t rank = 0;
    if (!status) status = low_rank(dA, N, ra, rb, &rank);
    if (status) break;
    for (size_t l = 0; l < nyl; l++) { /* 2 Re(dc P~ c^H), dc = dCy V */
      double s = 0.0;
      for (size_t j = 0; j < N; j++) s += dC[yl[l] + ny * j] * psi[j + N * l];
      dvar[l] = 2.0 * s;
    }
    for (size_t r = 0; r < rank; r++) {
      const double *a = ra + N * r, *b = rb + N * r;
      /* alpha = Ui a column by column, beta = V^T b, over the nonzero entries of a and b (the
       * rows and columns dA touches: the same sums in the same order) */
      for (size_t i = 0; i < N; i++) al[i] = be[i] = 0.0;
      for (size_t k = 0; k < N; k++)
        if (a[k] != 0.0)
          for (size_t i = 0; i < N; i++) al[i] += Ui[i + N * k] * a[k];
      for (size_t i = 0; i < N; i++)
        for (size_t k = 0; k < N; k++)
          if (b[k] != 0.0) be[i] += V[k + N * i] * b[k];
      /* K-form vectors: right ones in Rv, left ones in Lv; x = S^T beta (then per pair
       * x = X^T beta, xb = X conj(beta)) */
      cblas_zgemv(CblasColMajor, CblasTrans, (int)N, (int)N, &one, S, (int)N, be, 1, &zero, t1,
                  1);
      for (size_t l = 0; l < nyl; l++) {
        const double complex *c = C + N * l;
        for (size_t i = 0; i < N; i++) {
          Lv[i + N * l] = cmul(c[i], al[i]);
          Rv[i + N * l] = cmul(conj(c[i]), t1[i]);
        }
      }
      for (size_t q = 0; q < np; q++) {
        const double complex *Xq = X + NN * q, *e = E + N * q;
        cblas_zgemv(CblasColMajor, CblasTrans, (int)N, (int)N, &one, Xq, (int)N, be, 1, &zero,
                    t1, 1);
        for (size_t i = 0; i < N; i++) db[i] = conj(be[i]);
        cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, Xq, (int)N, db, 1, &zero,
                    t2, 1);
        for (size_t l = 0; l < nyl; l++) {
          const double complex *c = C + N * l, *w = W + N * (l + nyl * q);
          double complex *L3 = Lv + N * (nyl * (1 + 2 * q) + l), *R3 = Rv + (L3 - Lv);
          double complex *L4 = L3 + N * nyl, *R4 = R3 + N * nyl;
          double complex *L2 = PL + N * (l + nyl * q), *R2 = PR + N * (l + nyl * q);
          for (size_t i = 0; i < N; i++) {
            double complex ce = cmul(c[i], e[i]);
            L3[i] = cmul(ce, al[i]);
            R3[i] = cmul(conj(c[i]), t1[i]);
            L4[i] = cmul(ce, t2[i]);
            R4[i] = cmul(conj(al[i]), conj(c[i]));
            L2[i] = cmul(c[i], al[i]);
            R2[i] = cmul(be[i], w[i]);
          }
        }
      }
      /* the K forms Lv^T K Rv column by column, then the Phi forms pair by pair: real, for the
       * vectors are conjugate-symmetric and K, Phi pair-symmetric (real_bilinear) */
      real_coordinates(N, kind, Lv, nv, Lh);
      real_coordinates(N, kind, Rv, nv, Rh);
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)N, (int)nv, (int)N, 1.0, Kh,
                  (int)N, Rh, (int)N, 0.0, KRh, (int)N);
      for (size_t v = 0; v < nv; v++)
        dvar[v % nyl] += 2.0 * rdot(N, Lh + N * v, KRh + N * v);
      for (size_t q = 0; q < np; q++) {
        real_coordinates(N, kind, PL + N * nyl * q, nyl, PLh);
        real_coordinates(N, kind, PR + N * nyl * q, nyl, PRh);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)N, (int)nyl, (int)N, 1.0,
                    Phih + NN * q, (int)N, PRh, (int)N, 0.0, KRh, (int)N);
        for (size_t l = 0; l < nyl; l++)
          dvar[l] += 2.0 * rdot(N, PLh + N * l, KRh + N * l);
      }
    }
    /* the noises' inputs: b = Ui B moves by Ui dB */
    for (size_t k = 0; k < nn; k++) {
      int moves = 0;
      for (size_t i = 0; i < N; i++) moves |= dB[i + N * k] != 0.0;
      if (!moves) continue;
      for (size_t i = 0; i < N; i++) {
        double complex sum = 0.0;
        for (size_t j = 0; j < N; j++) sum += Ui[i + N * j] * dB[j + N * k];
        db[i] = sum;
      }
      const double complex *bk = Bt + N * k;
      for (size_t l = 0; l < nyl; l++) {
        const double complex *c = C + N * l;
        for (size_t i = 0; i < N; i++) t2[i] = conj(c[i]) * conj(bk[i]);
        cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, K, (int)N, t2, 1, &zero,
                    t1, 1);
        for (size_t i = 0; i < N; i++) t2[i] = c[i] * db[i];
        dvar[l] += 2.0 * creal(zdot(N, t2, t1));
        for (size_t q = 0; q < np; q++) {
          const double complex *e = E + N * q;
          size_t g = pg[q], h = ph[q];
          if (k / 2 == g && k < 2 * G) { /* D (K o (db b_h^H)) */
            const double complex *bh = Bt + N * (2 * h + k % 2);
            for (size_t i = 0; i < N; i++) t2[i] = conj(c[i]) * conj(bh[i]);
            cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, K, (int)N, t2, 1,
                        &zero, t1, 1);
            for (size_t i = 0; i < N; i++) t2[i] = c[i] * e[i] * db[i];
            dvar[l] += 2.0 * creal(zdot(N, t2, t1));
          }
          if (k / 2 == h && k < 2 * G) { /* D (K o (b_g db^H)) */
            const double complex *bg = Bt + N * (2 * g + k % 2);
            for (size_t i = 0; i < N; i++) t2[i] = conj(c[i]) * conj(db[i]);
            cblas_zgemv(CblasColMajor, CblasNoTrans, (int)N, (int)N, &one, K, (int)N, t2, 1,
                        &zero, t1, 1);
            for (size_t i = 0; i < N; i++) t2[i] = c[i] * e[i] * bg[i];
            dvar[l] += 2.0 * creal(zdot(N, t2, t1));
          }
        }
      }
    }
    for (size_t l = 0; l < nyl; l++) {
      double rms = sqrt(fmax(so->var[yl[l]], 0.0));
      d_rms[p * ny + yl[l]] = rms > 0.0 ? dvar[l] / (2.0 * rms) : 0.0;
    }
  }
done:
  free(yl);
  free(wsp);
  free(rsp);
  free(kind);
  free(Tw);
  free(psi);
  free(dvar);
  free(dA);
  free(ra);
  free(dB);
  free(dC);
  return status;
}

/* Re(c~ P~ c~^H) of the ny output rows Ct for the part P~ = K o (L R^H) of the covariance that
 * the columns cols[0 .. nc) of L and R carry (K_ij = -1 / (l_i + conj l_j)), into var.
 * Work: L2, R2 [N x nc], P [N x N], Tm [ny x N]. */
static void part_variances(size_t N, size_t ny, const double complex *lam,
                           const double complex *L, const double complex *R, const size_t *cols,
                           size_t nc, const double complex *Ct, double complex *L2,
                           double complex *R2, double complex *P, double complex *Tm,
                           double *var) {
  for (size_t y = 0; y < ny; y++) var[y] = 0.0;
  if (!nc) return;
  for (size_t c = 0; c < nc; c++) {
    memcpy(L2 + N * c, L + N * cols[c], N * sizeof *L2);
    memcpy(R2 + N * c, R + N * cols[c], N * sizeof *R2);
  }
  const double complex one = 1.0, zero = 0.0;
  cblas_zgemm(CblasColMajor, CblasNoTrans, CblasConjTrans, (int)N, (int)N, (int)nc, &one, L2,
              (int)N, R2, (int)N, &zero, P, (int)N);
  for (size_t j = 0; j < N; j++)
    for (size_t i = j; i < N; i++)
      P[i + N * j] = cmul(P[i + N * j], lyapunov_kernel(lam[i], lam[j]));
  cblas_zhemm(CblasColMajor, CblasRight, CblasLower, (int)ny, (int)N, &one, P, (int)N, Ct,
              (int)ny, &zero, Tm, (int)ny);
  for (size_t y = 0; y < ny; y++) {
    double complex sum = 0.0;
    for (size_t j = 0; j < N; j++) sum += Tm[y + ny * j] * conj(Ct[y + ny * j]);
    var[y] = creal(sum);
  }
}

/* The covariance path; with `params` (n_params > 0) also d_rms, the derivatives of the outputs
 * `need` marks (covariance_tangent); with `parts` also the variances split by input,
 * parts[y] the road's and parts[ny + y] the operating forces' (lhd_response_variance_parts). */
static int evaluate_covariance(const lhd_vehicle *veh, const lhd_model *model,
                               const lhd_output *outs, size_t n_out,
                               const lhd_response_input *in, const lhd_response_param *params,
                               size_t n_params, const unsigned char *need,
                               lhd_response_result *res, double *d_rms, double *parts) {
  atomic_fetch_add(&solves, 1);
  cov_system sy;
  int status = cov_system_build(veh, model, outs, n_out, in, &sy);
  if (status) return status;
  size_t N = sy.N, nn = sy.nn, ny = sy.ny, G = sy.G, nF = sy.nF;
  const contact_set *cs = &sy.cs;
  double complex *V = calloc(N * N, sizeof *V), *lam = malloc(N * sizeof *lam);
  /* L, R of P~ = K o (L R^H): 2 columns per group and 4 per delayed pair of groups, plus one
   * per force */
  size_t ncol = 2 * G * G + nF;
  double complex *L = malloc(N * ncol * sizeof *L), *R = malloc(N * ncol * sizeof *R);
  double *colnorm = malloc(N * sizeof *colnorm);
  double complex *Bz = malloc(N * nn * sizeof *Bz);
  double complex *Bt = malloc(N * nn * sizeof *Bt), *Ct = malloc(ny * N * sizeof *Ct);
  double complex *X = calloc(N * N, sizeof *X); /* V^-1 */
  double complex *P = malloc(N * N * sizeof *P);
  double *absP = malloc(N * N * sizeof *absP);
  double complex *Tm = malloc(ny * N * sizeof *Tm), *expd = malloc(N * sizeof *expd);
  double *absC = malloc(ny * N * sizeof *absC);
  double *absT = malloc(ny * N * sizeof *absT);
  double *var = malloc(ny * sizeof *var), *mag = malloc(ny * sizeof *mag);
  if (!V || !lam || !L || !R || !colnorm || !Bz || !Bt || !Ct || !X || !P || !absP || !Tm ||
      !expd || !absC || !absT || !var || !mag) {
    status = LHD_ENOMEM;
    goto done;
  }
  /* eigenbasis of A and its inverse, block by block */
  block_basis bb;
  status = block_basis_compute(sy.ss.A, N, sy.off_road, sy.nr, G, nF, sy.nf, sy.wts, in->basis,
                               &bb);
  if (!status) status = assemble_eigenbasis(sy.ss.A, N, &bb, sy.acc_rows, sy.drive, V, lam);
  if (!status) status = invert_eigenbasis(N, &bb, V, X);
  block_basis_free(&bb);
  double cond = status ? 0.0 : basis_condition(N, V, X, colnorm);
  if (!status && !(cond <= BLOCK_COND_MAX)) {
    /* near-defective A: one dgeev of the whole matrix amplifies the rounding less */
    eig_block whole;
    status = eig_block_compute(sy.ss.A, N, 0, N, 0, &whole);
    if (!status) {
      memcpy(V, whole.W, N * N * sizeof *V);
      memcpy(X, whole.Winv, N * N * sizeof *X);
      memcpy(lam, whole.lam, N * sizeof *lam);
      cond = basis_condition(N, V, X, colnorm);
    }
    eig_block_free(&whole);
  }
  if (status) goto done;
  /* The variances lose about cond^2 x eps: refuse a basis that could not give 1e-4. */
  if (!(cond <= COV_COND_MAX)) {
    status = LHD_ENUMERIC;
    goto done;
  }
  /* C~ = Cy V, B~ = V^-1 B (Cy and B are real: through complex copies) */
  for (size_t i = 0; i < ny * N; i++) Tm[i] = sy.Cy[i];
  const double complex one = 1.0, zero = 0.0;
  cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)ny, (int)N, (int)N, &one, Tm,
              (int)ny, V, (int)N, &zero, Ct, (int)ny);
  for (size_t i = 0; i < N * nn; i++) Bz[i] = sy.ss.B[i];
  cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)N, (int)nn, (int)N, &one, X,
              (int)N, Bz, (int)N, &zero, Bt, (int)N);
  /* P~ = sum_g X_gg + sum_{tau_h > tau_g} (E X_gh + (E X_gh)^H), E = diag(e^{l_i (tau_h - tau_g)}),
   * X_gh = -[(B~_g B~_h^H)_ij / (l_i + conj l_j)]. With the kernel K_ij = -1 / (l_i + conj l_j)
   * factored out (conj K_ji = K_ij), P~ = K o (L R^H): L = [B~_g ... | E B~_g | B~_h ...],
   * R = [B~_g ... | B~_h | E B~_g ...] over the groups and the delayed pairs. */
  size_t nl = 0;
  for (size_t g = 0; g < G; g++)
    for (size_t k = 0; k < 2; k++, nl++) {
      memcpy(L + N * nl, Bt + N * (2 * g + k), N * sizeof *L);
      memcpy(R + N * nl, Bt + N * (2 * g + k), N * sizeof *R);
    }
  for (size_t f = 0; f < nF; f++, nl++) { /* the forces' noises, independent of the road */
    memcpy(L + N * nl, Bt + N * (2 * G + f), N * sizeof *L);
    memcpy(R + N * nl, Bt + N * (2 * G + f), N * sizeof *R);
  }
  for (size_t g = 0; g < G; g++)
    for (size_t h = 0; h < G; h++) {
      double delta = cs->group_delay_s[h] - cs->group_delay_s[g];
      if (!(delta > 0.0)) continue;
      for (size_t i = 0; i < N; i++) expd[i] = cexp(lam[i] * delta);
      for (size_t k = 0; k < 2; k++, nl += 2) {
        const double complex *bg = Bt + N * (2 * g + k), *bh = Bt + N * (2 * h + k);
        for (size_t i = 0; i < N; i++) {
          L[i + N * nl] = expd[i] * bg[i];
          R[i + N * nl] = bh[i];
          L[i + N * (nl + 1)] = bh[i];
          R[i + N * (nl + 1)] = expd[i] * bg[i];
        }
      }
    }
  cblas_zgemm(CblasColMajor, CblasNoTrans, CblasConjTrans, (int)N, (int)N, (int)nl, &one, L,
              (int)N, R, (int)N, &zero, P, (int)N);
  /* Hermitian: the lower triangle is all the products below read */
  for (size_t j = 0; j < N; j++)
    for (size_t i = j; i < N; i++) {
      P[i + N * j] = cmul(P[i + N * j], lyapunov_kernel(lam[i], lam[j]));
      absP[i + N * j] = cmag(P[i + N * j]);
    }
  /* variances Re(c~ P~ c~^H), and the same with magnitudes |c~| |P~| |c~|^T: the scale of the
   * rounding error against which a variance must not be negative */
  cblas_zhemm(CblasColMajor, CblasRight, CblasLower, (int)ny, (int)N, &one, P, (int)N, Ct,
              (int)ny, &zero, Tm, (int)ny);
  for (size_t i = 0; i < ny * N; i++) absC[i] = cmag(Ct[i]);
  cblas_dsymm(CblasColMajor, CblasRight, CblasLower, (int)ny, (int)N, 1.0, absP, (int)N, absC,
              (int)ny, 0.0, absT, (int)ny);
  for (size_t y = 0; y < ny; y++) {
    double complex s = 0.0;
    double m = 0.0;
    for (size_t j = 0; j < N; j++) {
      s += Tm[y + ny * j] * conj(Ct[y + ny * j]);
      m += absT[y + ny * j] * absC[y + ny * j];
    }
    var[y] = creal(s);
    mag[y] = m;
    if (!isfinite(var[y]) || var[y] < -1e-9 * mag[y]) status = LHD_ENUMERIC;
  }
  if (!status) {
    for (size_t a = 0; a < 3; a++) res->aw_m_s2[a] = sqrt(fmax(var[a], 0.0));
    if (res->output_rms)
      for (size_t o = 0; o < n_out; o++) res->output_rms[o] = sqrt(fmax(var[3 + o], 0.0));
    res->grid_points = 0;
  }
  if (!status && n_params) {
    cov_solution so = {&sy, model, lam, V, X, Bt, Ct, var};
    status = covariance_tangent(&so, outs, n_out, in, params, n_params, need, d_rms);
  }
  if (!status && parts) {
    /* the road's columns: its groups' (first) and the delayed pairs' (after the forces') */
    size_t *cols = malloc((nl ? nl : 1) * sizeof *cols), nroad = 0;
    double complex *L2 = malloc(N * (nl ? nl : 1) * sizeof *L2);
    double complex *R2 = malloc(N * (nl ? nl : 1) * sizeof *R2);
    if (cols && L2 && R2) {
      for (size_t c = 0; c < nl; c++)
        if (c < 2 * G || c >= 2 * G + nF) cols[nroad++] = c;
      part_variances(N, ny, lam, L, R, cols, nroad, Ct, L2, R2, P, Tm, parts);
      for (size_t f = 0; f < nF; f++) cols[f] = 2 * G + f;
      part_variances(N, ny, lam, L, R, cols, nF, Ct, L2, R2, P, Tm, parts + ny);
    } else {
      status = LHD_ENOMEM;
    }
    free(cols);
    free(L2);
    free(R2);
  }
done:
  cov_system_free(&sy);
  free(V);
  free(lam);
  free(L);
  free(R);
  free(colnorm);
  free(Bz);
  free(Bt);
  free(Ct);
  free(X);
  free(P);
  free(absP);
  free(Tm);
  free(expd);
  free(absC);
  free(absT);
  free(var);
  free(mag);
  return status;
}

int lhd_response_evaluate(const lhd_vehicle *vehicle, const lhd_model *model,
                          const lhd_output *outputs, size_t n_outputs,
                          const lhd_response_input *input, enum lhd_response_method method,
                          lhd_response_result *result) {
  if (!vehicle || !model || !input || !input->road || !result || !model->has_seat ||
      !(input->speed_m_s > 0.0) || (n_outputs && !outputs))
    return LHD_EINVAL;
  if (method == LHD_RESPONSE_FREQUENCY)
    return evaluate_frequency(vehicle, model, outputs, n_outputs, input, result);
  int status =
      evaluate_covariance(vehicle, model, outputs, n_outputs, input, NULL, 0, NULL, result, NULL,
                          NULL);
  /* a near-defective model (an exactly critically damped mode) has no well-conditioned
   * eigenbasis: the frequency path, which falls back to direct solves, still gives it */
  if (status == LHD_ENUMERIC)
    status = evaluate_frequency(vehicle, model, outputs, n_outputs, input, result);
  return status;
}

int lhd_response_tangent(const lhd_vehicle *vehicle, const lhd_model *model,
                         const lhd_output *outputs, size_t n_outputs,
                         const lhd_response_input *input, const lhd_response_param *params,
                         size_t n_params, const unsigned char *need,
                         lhd_response_result *result, double *d_rms) {
  if (!vehicle || !model || !input || !input->road || !result || !model->has_seat ||
      !(input->speed_m_s > 0.0) || (n_outputs && !outputs) || (n_params && (!params || !d_rms)))
    return LHD_EINVAL;
  return evaluate_covariance(vehicle, model, outputs, n_outputs, input, params, n_params, need,
                             result, d_rms, NULL);
}

/* The frequency path's parts: the road alone (every force scaled to 0), then the forces alone
 * (the road's Gd(n0) 0); the grid depends on the model and the speed, not on the inputs. */
static int frequency_parts(const lhd_vehicle *vehicle, const lhd_model *model,
                           const lhd_output *outputs, size_t n_outputs,
                           const lhd_response_input *input, double *var_road, double *var_force,
                           size_t *grid_points) {
  size_t ny = 3 + n_outputs;
  double *rms = malloc((n_outputs ? n_outputs : 1) * sizeof *rms);
  if (!rms) return LHD_ENOMEM;
  double zero_scale[LHD_OPERATING_FORCES_MAX] = {0};
  lhd_road flat = *input->road;
  flat.gd_n0_m3 = 0.0;
  lhd_response_input part = *input;
  int status = LHD_OK;
  for (int k = 0; k < 2 && !status; k++) {
    double *var = k ? var_force : var_road;
    for (size_t y = 0; y < ny; y++) var[y] = 0.0;
    if (k == 1 && !model->n_forces) break;
    if (k == 0) part.force_scale = zero_scale;
    else part.force_scale = input->force_scale, part.road = &flat;
    lhd_response_result r = {.output_rms = rms};
    status = evaluate_frequency(vehicle, model, outputs, n_outputs, &part, &r);
    for (size_t y = 0; y < ny && !status; y++) {
      double a = y < 3 ? r.aw_m_s2[y] : rms[y - 3];
      var[y] = a * a;
    }
    if (!status && grid_points) *grid_points = r.grid_points;
  }
  free(rms);
  return status;
}

int lhd_response_variance_parts(const lhd_vehicle *vehicle, const lhd_model *model,
                                const lhd_output *outputs, size_t n_outputs,
                                const lhd_response_input *input, enum lhd_response_method method,
                                double *var_road, double *var_force, size_t *grid_points) {
  if (!vehicle || !model || !input || !input->road || !model->has_seat || !var_road ||
      !var_force || !(input->speed_m_s > 0.0) || (n_outputs && !outputs))
    return LHD_EINVAL;
  if (grid_points) *grid_points = 0;
  if (method == LHD_RESPONSE_FREQUENCY)
    return frequency_parts(vehicle, model, outputs, n_outputs, input, var_road, var_force,
                           grid_points);
  size_t ny = 3 + n_outputs;
  double *parts = malloc(2 * ny * sizeof *parts);
  double *rms = malloc((n_outputs ? n_outputs : 1) * sizeof *rms);
  int status = parts && rms ? LHD_OK : LHD_ENOMEM;
  lhd_response_result r = {.output_rms = rms};
  if (!status)
    status = evaluate_covariance(vehicle, model, outputs, n_outputs, input, NULL, 0, NULL, &r,
                                 NULL, parts);
  if (!status) {
    memcpy(var_road, parts, ny * sizeof *parts);
    memcpy(var_force, parts + ny, ny * sizeof *parts);
  }
  free(parts);
  free(rms);
  /* as lhd_response_evaluate: an ill-conditioned eigenbasis goes to the frequency path */
  if (status == LHD_ENUMERIC)
    status = frequency_parts(vehicle, model, outputs, n_outputs, input, var_road, var_force,
                             grid_points);
  return status;
}

int lhd_response_system_build(const lhd_vehicle *vehicle, const lhd_model *model,
                              const lhd_output *outputs, size_t n_outputs,
                              const lhd_response_input *input, lhd_response_system *out) {
  if (out) memset(out, 0, sizeof *out);
  if (!vehicle || !model || !input || !input->road || !out || !model->has_seat ||
      !(input->speed_m_s > 0.0) || (n_outputs && !outputs))
    return LHD_EINVAL;
  cov_system sy;
  int status = cov_system_build(vehicle, model, outputs, n_outputs, input, &sy);
  if (status) return status;
  out->n_states = sy.N;
  out->n_noises = sy.nn;
  out->n_rows = sy.ny;
  out->n_groups = sy.G;
  for (size_t g = 0; g < sy.G; g++) out->group_delay_s[g] = sy.cs.group_delay_s[g];
  out->A = sy.ss.A, out->B = sy.ss.B, out->C = sy.Cy;
  sy.ss.A = sy.ss.B = sy.Cy = NULL; /* handed over */
  cov_system_free(&sy);
  return LHD_OK;
}

void lhd_response_system_free(lhd_response_system *sys) {
  if (!sys) return;
  free(sys->A);
  free(sys->B);
  free(sys->C);
  memset(sys, 0, sizeof *sys);
}
