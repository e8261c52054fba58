/* Road along a cycle's path: scaled profile plus obstacles. See lhd_road_events.h. */
#include "lhd_road_events.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"


struct lhd_path_road {
  const lhd_profile *profile;
  size_t n_contacts;
  double offset_m[LHD_MODEL_ROAD_CONTACTS_MAX];
  int side[LHD_MODEL_ROAD_CONTACTS_MAX];     /* +1 left, -1 right, 0 centre */
  double weight_a[LHD_MODEL_ROAD_CONTACTS_MAX]; /* antisymmetric part's weight (lhd_profile.h) */
  lhd_road_segment *seg;
  size_t n_seg;
  lhd_road_obstacle *obs;
  size_t n_obs;
};

void lhd_road_obstacle_eval(const lhd_road_obstacle *o, double x, double *z, double *slope) {
  double xi = x - o->x_m, L = o->length_m, h = o->height_m, zz = 0.0, dz = 0.0;
  if (xi >= 0.0 && xi <= L) {
    if (o->shape == LHD_OBSTACLE_HALF_SINE) {
      zz = h * sin(LHD_PI * xi / L);
      dz = h * LHD_PI / L * cos(LHD_PI * xi / L);
    } else if (xi <= 0.5 * L) {
      zz = 2.0 * h * xi / L;
      dz = 2.0 * h / L;
    } else {
      zz = 2.0 * h * (L - xi) / L;
      dz = -2.0 * h / L;
    }
  }
  if (z) *z = zz;
  if (slope) *slope = dz;
}

/* splitmix64 over a seed and stream: a deterministic uniform in (0, 1). */
static double uniform01(uint64_t *state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

int lhd_road_spacing_place(enum lhd_road_spacing dist, double mean, double length, double clear,
                           uint64_t seed, uint64_t stream, double **out, size_t *n) {
  if (!out || !n || !(mean > 0.0) || !isfinite(mean) || !(length >= 0.0) || !isfinite(length) ||
      !(clear >= 0.0) || !isfinite(clear))
    return LHD_EINVAL;
  *out = NULL;
  *n = 0;
  uint64_t state = seed ^ 0x6C68646F70742D65ull ^ (stream * 0xD1B54A32D192ED03ull); /* "-e" */
  size_t cap = 0, count = 0;
  double *x = NULL, pos = 0.0;
  for (;;) {
    double gap = dist == LHD_SPACING_FIXED     ? mean
                 : dist == LHD_SPACING_UNIFORM ? 2.0 * mean * uniform01(&state)
                                               : -mean * log(uniform01(&state));
    pos += gap;
    if (!(pos < length - clear)) break;
    if (count == LHD_ROAD_EVENTS_MAX) {
      free(x);
      return LHD_ERANGE;
    }
    if (count == cap) {
      cap = cap ? 2 * cap : 16;
      double *nx = realloc(x, cap * sizeof *nx);
      if (!nx) {
        free(x);
        return LHD_ENOMEM;
      }
      x = nx;
    }
    x[count++] = pos;
  }
  *out = x;
  *n = count;
  return LHD_OK;
}

void lhd_path_road_destroy(lhd_path_road *r) {
  if (!r) return;
  free(r->seg);
  free(r->obs);
  free(r);
}

int lhd_path_road_create(const lhd_profile *profile, const lhd_vehicle *veh, const lhd_model *m,
                         const lhd_road_segment *seg, size_t n_seg, const lhd_road_obstacle *obs,
                         size_t n_obs, lhd_path_road **out) {
  if (!veh || !m || !seg || !n_seg || (n_obs && !obs) || !out || m->n_contacts == 0 ||
      m->n_contacts > LHD_MODEL_ROAD_CONTACTS_MAX)
    return LHD_EINVAL;
  for (size_t i = 0; i < n_obs; i++)
    if (!(obs[i].length_m > 0.0) || !isfinite(obs[i].length_m + obs[i].height_m + obs[i].x_m))
      return LHD_EINVAL;
  for (size_t i = 0; i < n_seg; i++)
    if (!(seg[i].scale >= 0.0) || !isfinite(seg[i].scale + seg[i].x_begin_m) ||
        (i && !(seg[i].x_begin_m >= seg[i - 1].x_begin_m)))
      return LHD_EINVAL;
  lhd_path_road *r = calloc(1, sizeof *r);
  if (!r) return LHD_ENOMEM;
  r->seg = malloc(n_seg * sizeof *r->seg);
  r->obs = malloc((n_obs ? n_obs : 1) * sizeof *r->obs);
  if (!r->seg || !r->obs) {
    lhd_path_road_destroy(r);
    return LHD_ENOMEM;
  }
  memcpy(r->seg, seg, n_seg * sizeof *seg);
  if (n_obs) memcpy(r->obs, obs, n_obs * sizeof *obs);
  r->n_seg = n_seg;
  r->n_obs = n_obs;
  r->profile = profile;
  r->n_contacts = m->n_contacts;
  /* the leading contact, tracks and offsets exactly as lhd_profile.h defines them */
  double lead = -INFINITY;
  int two_tracks = 0;
  for (size_t c = 0; c < r->n_contacts; c++) {
    const lhd_connection *conn = &veh->connections[m->contact_connection[c]];
    lead = fmax(lead, conn->point_b_m[0]);
    if (conn->track != LHD_TRACK_CENTER) two_tracks = 1;
  }
  for (size_t c = 0; c < r->n_contacts; c++) {
    const lhd_connection *conn = &veh->connections[m->contact_connection[c]];
    r->offset_m[c] = lead - conn->point_b_m[0];
    r->side[c] = conn->track == LHD_TRACK_LEFT ? 1 : conn->track == LHD_TRACK_RIGHT ? -1 : 0;
    r->weight_a[c] = two_tracks ? (double)r->side[c] : 0.0;
  }
  *out = r;
  return LHD_OK;
}

double lhd_path_road_offset(const lhd_path_road *r, size_t p) {
  return r && p < r->n_contacts ? r->offset_m[p] : 0.0;
}

/* Roughness factor c(x) and dc/dx: the first segment's, then each later one ramping in. */
static void scale_at(const lhd_path_road *r, double x, double *c, double *dc) {
  double v = r->seg[0].scale, d = 0.0;
  for (size_t i = 1; i < r->n_seg; i++) {
    double xi = x - r->seg[i].x_begin_m;
    if (xi <= 0.0) break;
    double prev = v, next = r->seg[i].scale;
    if (xi < LHD_ROAD_SCALE_TRANSITION_M) {
      v = prev + (next - prev) * xi / LHD_ROAD_SCALE_TRANSITION_M;
      d = (next - prev) / LHD_ROAD_SCALE_TRANSITION_M;
    } else {
      v = next;
      d = 0.0;
    }
  }
  *c = v;
  *dc = d;
}

static int obstacle_hits(const lhd_road_obstacle *o, int side) {
  return o->track == LHD_OBSTACLE_BOTH || (o->track == LHD_OBSTACLE_LEFT && side > 0) ||
         (o->track == LHD_OBSTACLE_RIGHT && side < 0);
}

void lhd_path_road_eval(const lhd_path_road *r, double x_lead, double v, double *u,
                        double *ud) {
  for (size_t p = 0; p < r->n_contacts; p++) {
    double x = x_lead - r->offset_m[p], z = 0.0, dz = 0.0;
    if (r->profile) {
      double S, A, dS, dA, c, dc;
      lhd_profile_components(r->profile, x, &S, &A, &dS, &dA);
      scale_at(r, x, &c, &dc);
      double w = r->weight_a[p], P = S + w * A;
      z = c * P;
      dz = dc * P + c * (dS + w * dA);
    }
    for (size_t i = 0; i < r->n_obs; i++) {
      if (!obstacle_hits(&r->obs[i], r->side[p])) continue;
      double zi, si;
      lhd_road_obstacle_eval(&r->obs[i], x, &zi, &si);
      z += zi;
      dz += si;
    }
    u[p] = z;
    if (ud) ud[p] = v * dz;
  }
}

static int compare_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int lhd_path_road_kinks(const lhd_path_road *r, double from, double to, double **out,
                        size_t *n) {
  if (!r || !out || !n || !(to >= from)) return LHD_EINVAL;
  *out = NULL;
  *n = 0;
  size_t cap = r->n_contacts * (3 * r->n_obs + 2 * r->n_seg), count = 0;
  if (!cap) return LHD_OK;
  double *k = malloc(cap * sizeof *k);
  if (!k) return LHD_ENOMEM;
  for (size_t p = 0; p < r->n_contacts; p++) {
    double off = r->offset_m[p];
    for (size_t i = 0; i < r->n_obs; i++) {
      const lhd_road_obstacle *o = &r->obs[i];
      if (!obstacle_hits(o, r->side[p])) continue;
      double e[3] = {o->x_m, o->x_m + o->length_m, o->x_m + 0.5 * o->length_m};
      for (int j = 0; j < (o->shape == LHD_OBSTACLE_RAMP ? 3 : 2); j++) {
        double x = e[j] + off;
        if (x >= from && x <= to) k[count++] = x;
      }
    }
    for (size_t i = 1; r->profile && i < r->n_seg; i++) {
      double e[2] = {r->seg[i].x_begin_m, r->seg[i].x_begin_m + LHD_ROAD_SCALE_TRANSITION_M};
      for (int j = 0; j < 2; j++) {
        double x = e[j] + off;
        if (x >= from && x <= to) k[count++] = x;
      }
    }
  }
  if (!count) {
    free(k);
    return LHD_OK;
  }
  qsort(k, count, sizeof *k, compare_double);
  *out = k;
  *n = count;
  return LHD_OK;
}
