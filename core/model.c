#include "lhd_model.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"

void lhd_model_free(lhd_model *model) {
  if (!model) return;
  free(model->dof_body);
  free(model->dof_kind);
  free(model->T);
  free(model->full_body);
  free(model->full_kind);
  free(model->M);
  free(model->K);
  free(model->C);
  free(model->bodies);
  free(model->conn_map);
  free(model->conn_k);
  free(model->conn_c);
  free(model->contact_connection);
  free(model->Bk);
  free(model->Bc);
  free(model->gravity_force);
  free(model->static_q);
  free(model->static_force);
  free(model->seat_map);
  free(model->series);
  free(model->series_map);
  free(model->pos_basis);
  free(model->Bf);
  memset(model, 0, sizeof *model);
}

/* Merge the load case's payload into its body: combined mass, CG and inertia about the new CG
 * (parallel-axis theorem). */
static void merge_payload(lhd_body *body, const lhd_load_case *lc) {
  double m1 = body->mass_kg, m2 = lc->payload_mass_kg, m = m1 + m2;
  double cg[3], d1[3], d2[3];
  for (int i = 0; i < 3; i++) {
    cg[i] = (m1 * body->cg_m[i] + m2 * lc->payload_cg_m[i]) / m;
    d1[i] = body->cg_m[i] - cg[i];
    d2[i] = lc->payload_cg_m[i] - cg[i];
  }
  double dd1 = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2];
  double dd2 = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double delta = i == j ? 1.0 : 0.0;
      body->inertia_kg_m2[i][j] += lc->payload_inertia_kg_m2[i][j] +
                                   m1 * (dd1 * delta - d1[i] * d1[j]) +
                                   m2 * (dd2 * delta - d2[i] * d2[j]);
    }
  memcpy(body->cg_m, cg, sizeof cg);
  body->mass_kg = m;
}

/* Index of each body's first full DOF; the full DOFs of body i are its active DOFs in
 * x y z rx ry rz order. */
static size_t full_dof_offsets(const lhd_body *bodies, size_t n_bodies, size_t *offset) {
  size_t n = 0;
  for (size_t i = 0; i < n_bodies; i++) {
    offset[i] = n;
    for (int d = 0; d < LHD_DOF_COUNT; d++)
      if (bodies[i].dof_mask & (1u << d)) n++;
  }
  return n;
}

/* Add sign * (6 x n_full motion rows of point p on body) to rows (column-major, ld 6):
 * translations G(p) = [I | -skew(p - cg)], rotations [0 | I], restricted to active DOFs. */
static void add_point_rows(const lhd_body *body, size_t offset, const double p[3], double sign,
                           double *rows) {
  double s[3] = {p[0] - body->cg_m[0], p[1] - body->cg_m[1], p[2] - body->cg_m[2]};
  /* -skew(s): u = theta x s, i.e. [0 s2 -s1; -s2 0 s0; s1 -s0 0] times theta */
  double g[3][3] = {{0.0, s[2], -s[1]}, {-s[2], 0.0, s[0]}, {s[1], -s[0], 0.0}};
  size_t col = offset;
  for (int d = 0; d < LHD_DOF_COUNT; d++) {
    if (!(body->dof_mask & (1u << d))) continue;
    double *c = rows + 6 * col;
    if (d < 3) {
      c[d] += sign;
    } else {
      for (int r = 0; r < 3; r++) c[r] += sign * g[r][d - 3];
      c[d] += sign;
    }
    col++;
  }
}

/* Full-DOF relative displacement rows of connection conn: delta = u_b(p_b) - u_a(p_a). */
static void connection_rows(const lhd_body *bodies, const size_t *offset,
                            const lhd_connection *conn, double *rows) {
  add_point_rows(&bodies[conn->body_a], offset[conn->body_a], conn->point_a_m, -1.0, rows);
  if (conn->body_b >= 0)
    add_point_rows(&bodies[conn->body_b], offset[conn->body_b], conn->point_b_m, 1.0, rows);
}

/* Eliminate the rigid-connection constraints A q_full = 0 by Gauss-Jordan elimination with
 * ordered pivoting. A column is preferred as pivot (a dependent DOF) when it belongs to the later
 * body of a rigid connection in one of the connection's rigid directions, so the earlier body's
 * DOFs stay independent and keep their names (a trunnion leaves the axle's roll free). Returns
 * the independent count; T (n_full x n_free, col-major) expresses all DOFs in the free ones. */
static int eliminate_constraints(double *A, size_t m, size_t n_full, const int *priority,
                                 double **T_out, size_t *n_free_out, int *is_free) {
  int *row_used = calloc(m ? m : 1, sizeof *row_used);
  int *pivot_row = malloc(n_full * sizeof *pivot_row);
  size_t *order = malloc(n_full * sizeof *order);
  if (!row_used || !pivot_row || !order) {
    free(row_used);
    free(pivot_row);
    free(order);
    return LHD_ENOMEM;
  }
  /* Columns by decreasing priority, later columns first among equals. */
  size_t k = 0;
  for (int p = 2; p >= 0; p--)
    for (size_t c = n_full; c-- > 0;)
      if (priority[c] == p) order[k++] = c;
  double scale = 0.0;
  for (size_t i = 0; i < m * n_full; i++) scale = fmax(scale, fabs(A[i]));
  double tol = 1e-12 * (scale > 0.0 ? scale : 1.0);
  for (size_t c = 0; c < n_full; c++) pivot_row[c] = -1;
  for (size_t kk = 0; kk < n_full; kk++) {
    size_t c = order[kk];
    size_t best = m;
    double best_abs = tol;
    for (size_t r = 0; r < m; r++)
      if (!row_used[r] && fabs(A[r + m * c]) > best_abs) {
        best_abs = fabs(A[r + m * c]);
        best = r;
      }
    if (best == m) continue;
    row_used[best] = 1;
    pivot_row[c] = (int)best;
    double inv = 1.0 / A[best + m * c];
    for (size_t j = 0; j < n_full; j++) A[best + m * j] *= inv;
    for (size_t r = 0; r < m; r++) {
      if (r == best || A[r + m * c] == 0.0) continue;
      double f = A[r + m * c];
      for (size_t j = 0; j < n_full; j++) A[r + m * j] -= f * A[best + m * j];
    }
  }
  size_t n_free = 0;
  for (size_t c = 0; c < n_full; c++) {
    is_free[c] = pivot_row[c] < 0;
    if (is_free[c]) n_free++;
  }
  double *T = calloc(n_full * (n_free ? n_free : 1), sizeof *T);
  if (!T) {
    free(row_used);
    free(pivot_row);
    free(order);
    return LHD_ENOMEM;
  }
  size_t f = 0;
  for (size_t c = 0; c < n_full; c++) {
    if (!is_free[c]) continue;
    T[c + n_full * f] = 1.0;
    /* each dependent DOF p: q_p = -sum_free A[row_p, free] q_free */
    for (size_t p = 0; p < n_full; p++)
      if (pivot_row[p] >= 0) T[p + n_full * f] = -A[(size_t)pivot_row[p] + m * c];
    f++;
  }
  free(row_used);
  free(pivot_row);
  free(order);
  *T_out = T;
  *n_free_out = n_free;
  return LHD_OK;
}

/* out (rows x n) = in (rows x n_full) * T (n_full x n), all column-major. T is mostly zeros
 * (each reduced coordinate moves a few full ones): the sums run over its nonzero entries only,
 * in the same order (the same bits as the full sums). */
static void reduce_rows(const double *in, size_t rows, size_t n_full, const double *T, size_t n,
                        double *out) {
  for (size_t j = 0; j < n; j++) {
    double *o = out + rows * j;
    for (size_t r = 0; r < rows; r++) o[r] = 0.0;
    for (size_t c = 0; c < n_full; c++) {
      double t = T[c + n_full * j];
      if (t == 0.0) continue;
      for (size_t r = 0; r < rows; r++) o[r] += in[r + rows * c] * t;
    }
  }
}

/* Dominant "body.dof" of the eigenvector of the stiffness Kmat (n x n) with the smallest
 * eigenvalue, for messages. */
static void describe_soft_direction(const lhd_model *model, const double *Kmat, lhd_diag *diag) {
  size_t n = model->n;
  double *K = malloc(n * n * sizeof *K), *w = malloc(n * sizeof *w);
  if (!K || !w || !diag) {
    free(K);
    free(w);
    return;
  }
  memcpy(K, Kmat, n * n * sizeof *K);
  if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)n, K, (lapack_int)n, w) == 0) {
    size_t big = 0;
    for (size_t i = 1; i < n; i++)
      if (fabs(K[i]) > fabs(K[big])) big = i;
    char label[2 * LHD_NAME_MAX];
    lhd_model_dof_label(model, big, label, sizeof label);
    lhd_diag_set(diag,
            "stiffness matrix is singular: nothing restrains motion along %s "
            "(smallest stiffness eigenvalue %.3g)",
            label, w[0]);
  }
  free(K);
  free(w);
}

/* The series branches: each connection's Maxwell branches and, for a rolling tyre, its x and y
 * slip branches (their dampers are set by rolling_tyre_slip once the static loads are known).
 * Rows are the connection's deflection rows. */
static int series_assemble(const lhd_vehicle *veh, lhd_model *model, lhd_diag *diag) {
  size_t n = model->n, count = 0;
  for (size_t i = 0; i < veh->n_connections; i++)
    count += veh->connections[i].n_maxwell + (veh->connections[i].rolling.enabled ? 2 : 0);
  model->n_series = count;
  model->series = calloc(count ? count : 1, sizeof *model->series);
  model->series_map = calloc((count ? count : 1) * n, sizeof *model->series_map);
  if (!model->series || !model->series_map) return LHD_ENOMEM;
  size_t m = 0, contact = 0;
  for (size_t i = 0; i < veh->n_connections; i++) {
    const lhd_connection *conn = &veh->connections[i];
    int is_contact = conn->body_b == LHD_ROAD;
    for (size_t b = 0; b < conn->n_maxwell + (conn->rolling.enabled ? 2u : 0u); b++, m++) {
      lhd_model_series *br = &model->series[m];
      br->connection = (int)i;
      br->contact = -1;
      if (b < conn->n_maxwell) {
        br->direction = conn->maxwell[b].direction;
        br->k = conn->maxwell[b].k;
        br->c = conn->maxwell[b].c;
        if (is_contact && br->direction == LHD_DOF_Z) br->contact = (int)contact;
      } else {
        size_t axis = b - conn->n_maxwell; /* 0: x, 1: y */
        br->direction = (int)axis;
        br->k = conn->rolling.carcass_k[axis];
      }
      if (conn->rigid_mask & (1u << br->direction) || !(br->k > 0.0)) {
        lhd_diag_set(diag, "connection %s: series branch along %s needs k > 0 and a "
                    "direction that is not rigid", conn->name, lhd_dof_name(br->direction));
        return LHD_EINVAL;
      }
      const double *D = model->conn_map + i * 6 * n;
      for (size_t j = 0; j < n; j++) model->series_map[m * n + j] = D[(size_t)br->direction + 6 * j];
    }
    if (is_contact) contact++;
  }
  return LHD_OK;
}

/* Rolling tyres' slip dampers C / v with C = coefficient * static load (N, compressive > 0). */
static int rolling_tyre_slip(const lhd_vehicle *veh, lhd_model *model, lhd_diag *diag) {
  for (size_t m = 0; m < model->n_series; m++) {
    lhd_model_series *br = &model->series[m];
    const lhd_connection *conn = &veh->connections[br->connection];
    if (!conn->rolling.enabled || br->direction > LHD_DOF_Y || br->c > 0.0) continue;
    double fz = model->static_force[(size_t)br->connection * 6 + LHD_DOF_Z];
    if (!(fz > 0.0)) {
      lhd_diag_set(diag, "rolling tyre %s carries no static load (%.6g N) in load case "
                  "%s: its slip stiffness would be zero", conn->name, fz,
                  veh->load_cases[model->load_case].name);
      return LHD_EINVAL;
    }
    br->c_speed = conn->rolling.slip_per_load[br->direction] * fz;
  }
  return LHD_OK;
}

/* Generalized force per N of each operating force: the point's motion rows along its axis. */
static int operating_forces_assemble(const lhd_vehicle *veh, lhd_model *model) {
  size_t n = model->n, nf = veh->n_operating_forces;
  model->n_forces = nf;
  model->Bf = calloc(n * (nf ? nf : 1), sizeof *model->Bf);
  double *rows = malloc(3 * n * sizeof *rows);
  int status = model->Bf && rows ? LHD_OK : LHD_ENOMEM;
  for (size_t i = 0; i < nf && !status; i++) {
    const lhd_operating_force *f = &veh->operating_forces[i];
    status = lhd_model_point_map(model, f->body, f->point_m, rows);
    for (size_t j = 0; j < n && !status; j++)
      model->Bf[j + n * i] = rows[(size_t)f->direction + 3 * j];
  }
  free(rows);
  return status;
}

/* Stiffness eigenvalues below this fraction of the largest count as zero: far below the softest
 * real element of the bundled models (5e-6 of the largest) and far above rounding (1e-17; a
 * Cholesky factorization alone would accept such a matrix). */
#define STIFFNESS_RANK_TOL 1e-10

/* Static deflection K q = F_g. K may be singular when series branches alone restrain some
 * motions (a machine on rolling tyres: fore-aft, lateral, yaw): those motions are then dropped
 * from the positions (pos_basis spans range K), provided the branches' springs restrain them
 * and gravity does not act along them. */
static int static_equilibrium(lhd_model *model, lhd_diag *diag) {
  size_t n = model->n;
  double *V = malloc(n * n * sizeof *V), *w = malloc(n * sizeof *w);
  double *locked = malloc(n * n * sizeof *locked), *wl = malloc(n * sizeof *wl);
  int status = V && w && locked && wl ? LHD_OK : LHD_ENOMEM;
  if (status) goto done;
  memcpy(V, model->K, n * n * sizeof *V);
  if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)n, V, (lapack_int)n, w) != 0) {
    status = LHD_ELAPACK;
    goto done;
  }
  double tol = STIFFNESS_RANK_TOL * fabs(w[n - 1]), fnorm = 0.0;
  size_t rank = 0;
  for (size_t i = 0; i < n; i++) {
    rank += w[i] > tol;
    fnorm += model->gravity_force[i] * model->gravity_force[i];
  }
  fnorm = sqrt(fnorm);
  if (rank == n) {
    model->n_pos = n;
    model->pos_basis = calloc(n * n, sizeof *model->pos_basis);
    if (!model->pos_basis) {
      status = LHD_ENOMEM;
      goto done;
    }
    for (size_t i = 0; i < n; i++) model->pos_basis[i + n * i] = 1.0;
    memcpy(locked, model->K, n * n * sizeof *locked);
    memcpy(model->static_q, model->gravity_force, n * sizeof *model->static_q);
    if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (lapack_int)n, 1, locked, (lapack_int)n,
                      model->static_q, (lapack_int)n) != 0)
      status = LHD_ELAPACK;
    goto done;
  }
  /* the locked model (series dampers rigid) must restrain every motion */
  memcpy(locked, model->K, n * n * sizeof *locked);
  for (size_t m = 0; m < model->n_series; m++) {
    const double *d = model->series_map + m * n;
    for (size_t a = 0; a < n; a++)
      for (size_t b = 0; b < n; b++) locked[a + n * b] += d[a] * model->series[m].k * d[b];
  }
  double *scratch = malloc(n * n * sizeof *scratch);
  if (!scratch) {
    status = LHD_ENOMEM;
    goto done;
  }
  memcpy(scratch, locked, n * n * sizeof *scratch); /* dsyev destroys it; locked is for why */
  int eig_ok = LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', (lapack_int)n, scratch, (lapack_int)n,
                             wl) == 0;
  free(scratch);
  if (!eig_ok) {
    status = LHD_ELAPACK;
    goto done;
  }
  if (!(wl[0] > STIFFNESS_RANK_TOL * fabs(wl[n - 1]))) {
    describe_soft_direction(model, locked, diag);
    status = LHD_ESINGULAR;
    goto done;
  }
  model->n_pos = rank;
  model->pos_basis = malloc(n * (rank ? rank : 1) * sizeof *model->pos_basis);
  if (!model->pos_basis) {
    status = LHD_ENOMEM;
    goto done;
  }
  memset(model->static_q, 0, n * sizeof *model->static_q);
  for (size_t i = 0, col = 0; i < n; i++) {
    const double *v = V + n * i;
    double proj = 0.0;
    for (size_t j = 0; j < n; j++) proj += v[j] * model->gravity_force[j];
    if (w[i] > tol) {
      memcpy(model->pos_basis + n * col++, v, n * sizeof *v);
      for (size_t j = 0; j < n; j++) model->static_q[j] += v[j] * proj / w[i];
    } else if (fabs(proj) > 1e-9 * fnorm) {
      size_t big = 0;
      for (size_t j = 1; j < n; j++)
        if (fabs(v[j]) > fabs(v[big])) big = j;
      char label[2 * LHD_NAME_MAX];
      lhd_model_dof_label(model, big, label, sizeof label);
      lhd_diag_set(diag, "gravity acts along %s, which only series (relaxing) elements "
                  "restrain: no static equilibrium", label);
      status = LHD_ESINGULAR;
      goto done;
    }
  }
done:
  free(V);
  free(w);
  free(locked);
  free(wl);
  return status;
}

int lhd_model_assemble(const lhd_vehicle *vehicle, size_t load_case, lhd_model *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!vehicle || !out || !vehicle->n_bodies || load_case >= vehicle->n_load_cases) {
    lhd_diag_set(diag, "invalid vehicle or load case");
    return LHD_EINVAL;
  }
  lhd_model model;
  memset(&model, 0, sizeof model);
  int status = LHD_ENOMEM;
  size_t nb = vehicle->n_bodies, nc = vehicle->n_connections;
  size_t *offset = malloc(nb * sizeof *offset);
  double *A = NULL, *rows_full = NULL, *M_full = NULL, *Mtmp = NULL;
  int *priority = NULL, *is_free = NULL;
  model.n_bodies = nb;
  model.bodies = malloc(nb * sizeof *model.bodies);
  if (!offset || !model.bodies) goto fail;
  memcpy(model.bodies, vehicle->bodies, nb * sizeof *model.bodies);
  const lhd_load_case *lc = &vehicle->load_cases[load_case];
  if (lc->payload_body >= 0 && lc->payload_mass_kg > 0.0)
    merge_payload(&model.bodies[lc->payload_body], lc);
  model.load_case = load_case;
  size_t nf = full_dof_offsets(model.bodies, nb, offset);
  model.n_full = nf;
  if (!nf) {
    lhd_diag_set(diag, "no body has an active DOF");
    status = LHD_EINVAL;
    goto fail;
  }
  model.full_body = malloc(nf * sizeof *model.full_body);
  model.full_kind = malloc(nf * sizeof *model.full_kind);
  priority = calloc(nf, sizeof *priority);
  is_free = malloc(nf * sizeof *is_free);
  rows_full = malloc(6 * nf * sizeof *rows_full);
  if (!model.full_body || !model.full_kind || !priority || !is_free || !rows_full) goto fail;
  for (size_t i = 0, c = 0; i < nb; i++)
    for (int d = 0; d < LHD_DOF_COUNT; d++)
      if (model.bodies[i].dof_mask & (1u << d)) {
        model.full_body[c] = (int)i;
        model.full_kind[c++] = d;
      }

  /* Constraint rows of the rigid directions. */
  size_t m = 0;
  for (size_t i = 0; i < nc; i++)
    for (int d = 0; d < LHD_DOF_COUNT; d++)
      if (vehicle->connections[i].rigid_mask & (1u << d)) m++;
  A = calloc(m * nf + 1, sizeof *A);
  if (!A) goto fail;
  for (size_t i = 0, r = 0; i < nc; i++) {
    const lhd_connection *conn = &vehicle->connections[i];
    if (!conn->rigid_mask) continue;
    memset(rows_full, 0, 6 * nf * sizeof *rows_full);
    connection_rows(model.bodies, offset, conn, rows_full);
    int later = conn->body_b > conn->body_a ? conn->body_b : conn->body_a;
    for (int d = 0; d < LHD_DOF_COUNT; d++) {
      if (!(conn->rigid_mask & (1u << d))) continue;
      for (size_t c = 0; c < nf; c++) A[r + m * c] = rows_full[(size_t)d + 6 * c];
      for (size_t c = 0; c < nf; c++)
        if (model.full_body[c] == later && model.full_kind[c] == d) priority[c] = 2;
        else if (model.full_body[c] == later && priority[c] == 0) priority[c] = 1;
      r++;
    }
  }
  status = eliminate_constraints(A, m, nf, priority, &model.T, &model.n, is_free);
  if (status) goto fail;
  status = LHD_ENOMEM;
  size_t n = model.n;
  if (!n) {
    lhd_diag_set(diag, "rigid connections leave no independent DOF");
    status = LHD_EINVAL;
    goto fail;
  }
  model.dof_body = malloc(n * sizeof *model.dof_body);
  model.dof_kind = malloc(n * sizeof *model.dof_kind);
  model.M = calloc(n * n, sizeof *model.M);
  model.K = calloc(n * n, sizeof *model.K);
  model.C = calloc(n * n, sizeof *model.C);
  model.n_connections = nc;
  model.conn_map = calloc(6 * n * (nc ? nc : 1), sizeof *model.conn_map);
  model.gravity_force = calloc(n, sizeof *model.gravity_force);
  model.static_q = calloc(n, sizeof *model.static_q);
  model.static_force = calloc(6 * (nc ? nc : 1), sizeof *model.static_force);
  model.conn_k = calloc(6 * (nc ? nc : 1), sizeof *model.conn_k);
  model.conn_c = calloc(6 * (nc ? nc : 1), sizeof *model.conn_c);
  M_full = calloc(nf * nf, sizeof *M_full);
  Mtmp = calloc(nf * n, sizeof *Mtmp);
  if (!model.dof_body || !model.dof_kind || !model.M || !model.K || !model.C ||
      !model.conn_map || !model.gravity_force || !model.static_q || !model.static_force ||
      !model.conn_k || !model.conn_c || !M_full || !Mtmp)
    goto fail;
  for (size_t c = 0, j = 0; c < nf; c++)
    if (is_free[c]) {
      model.dof_body[j] = model.full_body[c];
      model.dof_kind[j++] = model.full_kind[c];
    }

  /* Mass: blockdiag(m I3, J) per body about its CG, then M = T^T M_full T. */
  double g = vehicle->gravity_m_per_s2;
  double *F_full = calloc(nf, sizeof *F_full);
  if (!F_full) goto fail;
  for (size_t a = 0; a < nf; a++) {
    const lhd_body *body = &model.bodies[model.full_body[a]];
    int da = model.full_kind[a];
    if (da == LHD_DOF_Z) F_full[a] = -body->mass_kg * g;
    for (size_t b = 0; b < nf; b++) {
      if (model.full_body[b] != model.full_body[a]) continue;
      int db = model.full_kind[b];
      double v = 0.0;
      if (da < 3 && db == da) v = body->mass_kg;
      if (da >= 3 && db >= 3) v = body->inertia_kg_m2[da - 3][db - 3];
      M_full[a + nf * b] = v;
    }
  }
  reduce_rows(M_full, nf, nf, model.T, n, Mtmp);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double sum = 0.0;
      for (size_t c = 0; c < nf; c++) sum += model.T[c + nf * i] * Mtmp[c + nf * j];
      model.M[i + n * j] = sum;
    }
  for (size_t i = 0; i < n; i++) {
    double sum = 0.0;
    for (size_t c = 0; c < nf; c++) sum += model.T[c + nf * i] * F_full[c];
    model.gravity_force[i] = sum;
  }
  free(F_full);

  /* Connections: D = rows_full T; K += D^T k D, C += D^T c D; road contacts give Bk, Bc. */
  model.n_contacts = 0;
  for (size_t i = 0; i < nc; i++)
    if (vehicle->connections[i].body_b == LHD_ROAD) model.n_contacts++;
  size_t np = model.n_contacts;
  if (np > LHD_MODEL_ROAD_CONTACTS_MAX) {
    lhd_diag_set(diag, "%zu road contacts: at most %d", np, LHD_MODEL_ROAD_CONTACTS_MAX);
    status = LHD_EINVAL;
    goto fail;
  }
  model.contact_connection = malloc((np ? np : 1) * sizeof *model.contact_connection);
  model.Bk = calloc(n * (np ? np : 1), sizeof *model.Bk);
  model.Bc = calloc(n * (np ? np : 1), sizeof *model.Bc);
  if (!model.contact_connection || !model.Bk || !model.Bc) goto fail;
  for (size_t i = 0, contact = 0; i < nc; i++) {
    const lhd_connection *conn = &vehicle->connections[i];
    double *D = model.conn_map + i * 6 * n;
    memset(rows_full, 0, 6 * nf * sizeof *rows_full);
    connection_rows(model.bodies, offset, conn, rows_full);
    reduce_rows(rows_full, 6, nf, model.T, n, D);
    for (int d = 0; d < LHD_DOF_COUNT; d++) {
      if (conn->rigid_mask & (1u << d)) continue;
      double k = conn->k[d], c = conn->c[d];
      model.conn_k[i * 6 + (size_t)d] = k;
      model.conn_c[i * 6 + (size_t)d] = c;
      for (size_t a = 0; a < n; a++) {
        double Da = D[(size_t)d + 6 * a];
        if (Da == 0.0) continue;
        for (size_t b = 0; b < n; b++) {
          model.K[a + n * b] += Da * k * D[(size_t)d + 6 * b];
          model.C[a + n * b] += Da * c * D[(size_t)d + 6 * b];
        }
      }
    }
    if (conn->body_b == LHD_ROAD) {
      /* delta_z = D_z q + u: generalized force -D_z^T k_z u */
      for (size_t a = 0; a < n; a++) {
        model.Bk[a + n * contact] = -D[2 + 6 * a] * conn->k[LHD_DOF_Z];
        model.Bc[a + n * contact] = -D[2 + 6 * a] * conn->c[LHD_DOF_Z];
      }
      model.contact_connection[contact++] = (int)i;
    }
  }

  /* Checks and static equilibrium. */
  double *chol = Mtmp; /* n*n <= nf*n scratch */
  memcpy(chol, model.M, n * n * sizeof *chol);
  if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', (lapack_int)n, chol, (lapack_int)n) != 0) {
    lhd_diag_set(diag, "mass matrix is not positive definite (a DOF without inertia?)");
    status = LHD_ENOTPD;
    goto fail;
  }
  status = series_assemble(vehicle, &model, diag);
  if (status) goto fail;
  status = static_equilibrium(&model, diag);
  if (status) goto fail;
  for (size_t i = 0; i < nc; i++) {
    const double *D = model.conn_map + i * 6 * n;
    for (int d = 0; d < LHD_DOF_COUNT; d++) {
      double delta = 0.0;
      for (size_t j = 0; j < n; j++) delta += D[(size_t)d + 6 * j] * model.static_q[j];
      model.static_force[i * 6 + (size_t)d] = model.conn_k[i * 6 + (size_t)d] * delta;
    }
  }
  status = rolling_tyre_slip(vehicle, &model, diag);
  if (status) goto fail;
  status = operating_forces_assemble(vehicle, &model);
  if (status) goto fail;
  /* Rigid directions carry load too: their static force follows from the equilibrium of the
   * bodies they hold, which the reduced model does not resolve; report the spring forces only. */

  model.has_seat = vehicle->seat_body >= 0;
  if (model.has_seat) {
    model.seat_map = malloc(3 * n * sizeof *model.seat_map);
    status = LHD_ENOMEM;
    if (!model.seat_map) goto fail;
    lhd_model_point_map(&model, vehicle->seat_body, vehicle->seat_point_m, model.seat_map);
    /* the operator's ISO x and y: the vehicle's rotated by the seat's yaw */
    double yaw = vehicle->seat_yaw_deg * LHD_PI / 180.0, cy = cos(yaw), sy = sin(yaw);
    for (size_t j = 0; j < n && yaw != 0.0; j++) {
      double *r = model.seat_map + 3 * j, x = r[0], y = r[1];
      r[0] = cy * x + sy * y;
      r[1] = -sy * x + cy * y;
    }
  }
  status = LHD_OK;

fail:
  if (status == LHD_ENOMEM) lhd_diag_set(diag, "out of memory");
  free(offset);
  free(A);
  free(rows_full);
  free(M_full);
  free(Mtmp);
  free(priority);
  free(is_free);
  if (status) lhd_model_free(&model);
  else *out = model;
  return status;
}

int lhd_model_point_map(const lhd_model *model, int body, const double p_m[3], double *rows) {
  if (!model || body < 0 || (size_t)body >= model->n_bodies || !rows) return LHD_EINVAL;
  size_t nf = model->n_full, n = model->n;
  size_t offset = 0;
  while (offset < nf && model->full_body[offset] != body) offset++;
  double full[6 * LHD_DOF_COUNT] = {0};
  /* the body's own full columns only: at most 6 */
  add_point_rows(&model->bodies[body], 0, p_m, 1.0, full);
  for (size_t j = 0; j < n; j++)
    for (int r = 0; r < 3; r++) {
      double sum = 0.0;
      for (size_t c = 0; c < LHD_DOF_COUNT && offset + c < nf; c++)
        if (model->full_body[offset + c] == body)
          sum += full[(size_t)r + 6 * c] * model->T[offset + c + nf * j];
      rows[(size_t)r + 3 * j] = sum;
    }
  return LHD_OK;
}

void lhd_model_dof_label(const lhd_model *model, size_t j, char *buf, size_t size) {
  if (j >= model->n) {
    snprintf(buf, size, "?");
    return;
  }
  snprintf(buf, size, "%s.%s", model->bodies[model->dof_body[j]].name,
           lhd_dof_name(model->dof_kind[j]));
}
