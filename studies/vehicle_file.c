#include "lhd_vehicle_file.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "yaml_reader_impl.h"

static int parse_dof_name(const char *text) {
  for (int d = 0; d < LHD_DOF_COUNT; d++)
    if (!strcmp(text, lhd_dof_name(d))) return d;
  return -1;
}

/* A list of DOF names, e.g. [z, ry]; all six for `true` when allow_all. */
static int parse_dof_list(lhd_yaml_reader *r, const lhd_yaml_cursor *c, bool allow_all,
                          unsigned *mask) {
  if (allow_all && lhd_yaml_is_scalar(c)) {
    bool all;
    int status = lhd_yaml_bool(r, c, &all);
    if (!status) *mask = all ? LHD_DOF_ALL : 0u;
    return status;
  }
  size_t n;
  int status = lhd_yaml_expect_sequence(r, c, &n);
  unsigned m = 0;
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    char name[8];
    status = lhd_yaml_item(r, c, i, &item);
    if (!status) status = lhd_yaml_string(r, &item, name, sizeof name);
    if (status) break;
    int d = parse_dof_name(name);
    if (d < 0)
      return lhd_yaml_error(r, &item, "unknown DOF '%s' (expected x, y, z, rx, ry or rz)", name);
    if (m & (1u << d)) return lhd_yaml_error(r, &item, "DOF '%s' listed twice", name);
    m |= 1u << d;
  }
  if (!status) *mask = m;
  return status;
}

/* Inertia tensor: [Ixx, Iyy, Izz], a 3x3 nested sequence, or {xx, yy, zz, xy, xz, yz}. */
static int parse_inertia(lhd_yaml_reader *r, const lhd_yaml_cursor *c_in, double J[3][3]) {
  double t[3][3] = {{0}};
  lhd_yaml_cursor unwrapped, *c = &unwrapped;
  int status = lhd_yaml_unwrap(r, c_in, &unwrapped);
  if (status) return status;
  if (lhd_yaml_is_mapping(c)) {
    static const char *const keys[] = {"xx", "yy", "zz", "xy", "xz", "yz", NULL};
    static const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    status = lhd_yaml_expect_mapping(r, c, keys);
    for (int k = 0; k < 6 && !status; k++) {
      lhd_yaml_cursor v;
      status = lhd_yaml_child(r, c, keys[k], k < 3, &v);
      if (!status && v.node) status = lhd_yaml_number(r, &v, &t[ij[k][0]][ij[k][1]]);
      t[ij[k][1]][ij[k][0]] = t[ij[k][0]][ij[k][1]];
    }
  } else {
    size_t n;
    status = lhd_yaml_expect_sequence(r, c, &n);
    if (status) return status;
    if (n != 3) return lhd_yaml_error(r, c, "inertia: expected [Ixx, Iyy, Izz] or a 3x3 matrix");
    lhd_yaml_cursor first;
    status = lhd_yaml_item(r, c, 0, &first);
    bool matrix = !status && lhd_yaml_is_sequence(&first);
    for (size_t i = 0; i < 3 && !status; i++) {
      lhd_yaml_cursor row;
      status = lhd_yaml_item(r, c, i, &row);
      if (status) break;
      if (matrix) status = lhd_yaml_vector3(r, &row, t[i]);
      else status = lhd_yaml_number(r, &row, &t[i][i]);
    }
    if (!status && matrix)
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < i; j++)
          if (fabs(t[i][j] - t[j][i]) > 1e-9 * (fabs(t[i][i]) + fabs(t[j][j])))
            return lhd_yaml_error(r, c, "inertia matrix is not symmetric");
  }
  if (status) return status;
  /* Sylvester's criterion: leading principal minors positive. */
  double m1 = t[0][0], m2 = t[0][0] * t[1][1] - t[0][1] * t[1][0];
  double m3 = t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) -
              t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
              t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
  if (!(m1 > 0.0 && m2 > 0.0 && m3 > 0.0))
    return lhd_yaml_error(r, c, "inertia tensor is not positive definite");
  memcpy(J, t, sizeof t);
  return LHD_OK;
}

static int parse_source_note(lhd_yaml_reader *r, const lhd_yaml_cursor *c) {
  lhd_yaml_cursor src;
  int status = lhd_yaml_child(r, c, "source", false, &src);
  if (status || !src.node) return status;
  char *text = NULL;
  status = lhd_yaml_string_dup(r, &src, &text);
  if (!status) status = lhd_yaml_add_provenance(r, c->path, text);
  free(text);
  return status;
}

static int parse_body(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_body *body) {
  static const char *const keys[] = {"name", "mass", "cg", "inertia", "dofs", "source", NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, body->name, sizeof body->name);
  if (!status) status = lhd_yaml_child(r, c, "mass", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &body->mass_kg);
  if (!status) status = lhd_yaml_child(r, c, "cg", true, &v);
  if (!status) status = lhd_yaml_vector3(r, &v, body->cg_m);
  if (!status) status = lhd_yaml_child(r, c, "dofs", true, &v);
  if (!status) status = parse_dof_list(r, &v, false, &body->dof_mask);
  if (!status && !body->dof_mask) status = lhd_yaml_error(r, &v, "a body needs at least one DOF");
  bool rotates = body->dof_mask & ((1u << LHD_DOF_RX) | (1u << LHD_DOF_RY) | (1u << LHD_DOF_RZ));
  if (!status) status = lhd_yaml_child(r, c, "inertia", rotates, &v);
  if (!status && v.node) status = parse_inertia(r, &v, body->inertia_kg_m2);
  if (!status) status = parse_source_note(r, c);
  return status;
}

/* The end of a connection: a body name, "ground" or "road". */
static int parse_end(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *v,
                     int *index) {
  char name[LHD_NAME_MAX];
  int status = lhd_yaml_string(r, c, name, sizeof name);
  if (status) return status;
  if (!strcmp(name, "ground")) *index = LHD_GROUND;
  else if (!strcmp(name, "road")) *index = LHD_ROAD;
  else if ((*index = lhd_vehicle_body_index(v, name)) < 0)
    return lhd_yaml_error(r, c, "connection to unknown body '%s'", name);
  return LHD_OK;
}

/* One series spring-damper of a connection: {direction, k, c, source}; the direction defaults
 * to the connection's scalar `axis` (axis_dof, -1 when there is none). */
static int parse_maxwell(lhd_yaml_reader *r, const lhd_yaml_cursor *c, int axis_dof,
                         const lhd_connection *conn, lhd_maxwell *branch) {
  static const char *const keys[] = {"direction", "k", "c", "source", NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "direction", false, &v);
  if (status) return status;
  int d = axis_dof;
  lhd_yaml_cursor at = *c; /* where direction problems are reported */
  if (v.node) {
    char name[8];
    at = v;
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (status) return status;
    if ((d = parse_dof_name(name)) < 0)
      return lhd_yaml_error(r, &v, "unknown direction '%s' (expected x, y, z, rx, ry or rz)", name);
  } else if (d < 0) {
    return lhd_yaml_error(r, c, "missing key 'direction' (the connection has no 'axis' to default "
                            "to)");
  }
  for (size_t b = 0; b < conn->n_maxwell; b++)
    if (conn->maxwell[b].direction == d)
      return lhd_yaml_error(r, &at, "a second maxwell branch in direction %s (at most one per "
                                "direction)", lhd_dof_name(d));
  if (conn->rigid_mask & (1u << d))
    return lhd_yaml_error(r, &at, "direction %s is rigid and cannot have a maxwell branch",
                      lhd_dof_name(d));
  branch->direction = d;
  status = lhd_yaml_child(r, c, "k", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &branch->k);
  if (!status) status = lhd_yaml_child(r, c, "c", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &branch->c);
  if (!status) status = parse_source_note(r, c);
  return status;
}

/* Connection key `maxwell`: a list of series spring-dampers in distinct directions. */
static int parse_maxwell_list(lhd_yaml_reader *r, const lhd_yaml_cursor *list, int axis_dof,
                              lhd_connection *conn) {
  size_t n;
  int status = lhd_yaml_expect_sequence(r, list, &n);
  if (status) return status;
  if (n == 0) return lhd_yaml_error(r, list, "'maxwell' is empty");
  if (n > LHD_MAXWELL_MAX)
    return lhd_yaml_error(r, list, "%zu maxwell branches, at most %d (one per direction)", n,
                      LHD_MAXWELL_MAX);
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    lhd_maxwell branch;
    status = lhd_yaml_item(r, list, i, &item);
    if (!status) status = parse_maxwell(r, &item, axis_dof, conn, &branch);
    if (!status) conn->maxwell[conn->n_maxwell++] = branch;
  }
  return status;
}

/* Connection key `rolling` (road contacts): {kx, ky, c_kappa, c_alpha, source}, the carcass
 * springs and the slip stiffnesses per unit static load that replace the x and y springs. */
static int parse_rolling(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_connection *conn) {
  static const char *const keys[] = {"kx", "ky", "c_kappa", "c_alpha", "source", NULL};
  if (conn->body_b != LHD_ROAD)
    return lhd_yaml_error(r, c, "'rolling' applies to road contacts only (b: road)");
  lhd_rolling_tyre t = {.enabled = 1};
  double *dst[4] = {&t.carcass_k[0], &t.carcass_k[1], &t.slip_per_load[0], &t.slip_per_load[1]};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  for (int i = 0; i < 4 && !status; i++) {
    status = lhd_yaml_child(r, c, keys[i], true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, dst[i]);
  }
  for (int d = LHD_DOF_X; d <= LHD_DOF_Y && !status; d++) {
    if (conn->k[d] != 0.0 || conn->c[d] != 0.0)
      status = lhd_yaml_error(r, c, "a rolling tyre replaces the %s spring-damper: remove k%s and "
                                "c%s", lhd_dof_name(d), lhd_dof_name(d), lhd_dof_name(d));
    for (size_t b = 0; b < conn->n_maxwell && !status; b++)
      if (conn->maxwell[b].direction == d)
        status = lhd_yaml_error(r, c, "a rolling tyre replaces the %s spring-damper: remove the "
                                  "maxwell branch in %s", lhd_dof_name(d), lhd_dof_name(d));
  }
  if (!status) status = parse_source_note(r, c);
  if (!status) conn->rolling = t;
  return status;
}

static int parse_connection(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                            lhd_connection *conn) {
  static const char *const keys[] = {
      "name", "param", "a", "b", "point", "point_a", "point_b", "kx", "ky", "kz", "krx",
      "kry", "krz", "cx", "cy", "cz", "crx", "cry", "crz", "axis", "k", "c", "rigid",
      "maxwell", "rolling", "track", "stroke", "source", NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, conn->name, sizeof conn->name);
  memcpy(conn->param, conn->name, sizeof conn->param);
  if (!status) status = lhd_yaml_opt_string(r, c, "param", conn->param, sizeof conn->param);
  if (!status) status = lhd_yaml_child(r, c, "a", true, &v);
  if (!status) status = parse_end(r, &v, veh, &conn->body_a);
  if (!status && conn->body_a < 0)
    status = lhd_yaml_error(r, &v, "end 'a' must be a body; put ground or road at end 'b'");
  if (!status) status = lhd_yaml_child(r, c, "b", true, &v);
  if (!status) status = parse_end(r, &v, veh, &conn->body_b);
  if (!status && conn->body_b == conn->body_a)
    status = lhd_yaml_error(r, &v, "a connection must join two different bodies");
  if (status) return status;

  lhd_yaml_cursor point, pa, pb;
  status = lhd_yaml_child(r, c, "point", false, &point);
  if (!status) status = lhd_yaml_child(r, c, "point_a", false, &pa);
  if (!status) status = lhd_yaml_child(r, c, "point_b", false, &pb);
  if (status) return status;
  if (point.node && (pa.node || pb.node))
    return lhd_yaml_error(r, c, "give either 'point' or 'point_a' and 'point_b', not both");
  if (point.node) {
    status = lhd_yaml_vector3(r, &point, conn->point_a_m);
    memcpy(conn->point_b_m, conn->point_a_m, sizeof conn->point_b_m);
  } else if (pa.node && pb.node) {
    status = lhd_yaml_vector3(r, &pa, conn->point_a_m);
    if (!status) status = lhd_yaml_vector3(r, &pb, conn->point_b_m);
  } else {
    return lhd_yaml_error(r, c, "missing key 'point' (or both 'point_a' and 'point_b')");
  }

  bool given[LHD_DOF_COUNT] = {false}; /* k<dof> or c<dof> written, even as 0 */
  for (int d = 0; d < LHD_DOF_COUNT && !status; d++) {
    char key[8];
    lhd_yaml_cursor kc;
    for (int kind = 0; kind < 2 && !status; kind++) {
      snprintf(key, sizeof key, "%c%s", kind ? 'c' : 'k', lhd_dof_name(d));
      status = lhd_yaml_child(r, c, key, false, &kc);
      if (!status && kc.node) {
        given[d] = true;
        status = lhd_yaml_nonnegative(r, &kc, kind ? &conn->c[d] : &conn->k[d]);
      }
    }
  }
  /* Scalar form: axis + k + c along one translational axis. */
  lhd_yaml_cursor axis;
  int axis_dof = -1;
  if (!status) status = lhd_yaml_child(r, c, "axis", false, &axis);
  lhd_yaml_cursor ks, cs;
  if (!status) status = lhd_yaml_child(r, c, "k", false, &ks);
  if (!status) status = lhd_yaml_child(r, c, "c", false, &cs);
  if (!status && (ks.node || cs.node) && !axis.node)
    status = lhd_yaml_error(r, ks.node ? &ks : &cs, "'k' and 'c' need an 'axis' (x, y or z)");
  if (!status && axis.node) {
    char name[8];
    status = lhd_yaml_string(r, &axis, name, sizeof name);
    int d = status ? -1 : parse_dof_name(name);
    if (!status && (d < 0 || d > LHD_DOF_Z))
      status = lhd_yaml_error(r, &axis, "axis must be x, y or z, found '%s'", name);
    if (!status && given[d])
      status = lhd_yaml_error(r, &axis, "axis %s: stiffness or damping given twice", name);
    if (!status && ks.node) status = lhd_yaml_nonnegative(r, &ks, &conn->k[d]);
    if (!status && cs.node) status = lhd_yaml_nonnegative(r, &cs, &conn->c[d]);
    if (!status) axis_dof = d;
  }
  lhd_yaml_cursor rigid;
  if (!status) status = lhd_yaml_child(r, c, "rigid", false, &rigid);
  if (!status && rigid.node) status = parse_dof_list(r, &rigid, true, &conn->rigid_mask);
  if (!status && conn->rigid_mask && conn->body_b == LHD_ROAD)
    status = lhd_yaml_error(r, &rigid, "a road contact cannot be rigid (the road is an input)");
  for (int d = 0; d < LHD_DOF_COUNT && !status; d++)
    if ((conn->rigid_mask & (1u << d)) && (conn->k[d] != 0.0 || conn->c[d] != 0.0))
      status = lhd_yaml_error(r, &rigid, "direction %s is both rigid and a spring-damper",
                          lhd_dof_name(d));
  lhd_yaml_cursor list;
  if (!status) status = lhd_yaml_child(r, c, "maxwell", false, &list);
  if (!status && list.node) status = parse_maxwell_list(r, &list, axis_dof, conn);
  lhd_yaml_cursor rolling;
  if (!status) status = lhd_yaml_child(r, c, "rolling", false, &rolling);
  if (!status && rolling.node) status = parse_rolling(r, &rolling, conn);
  if (status) return status;
  if (!conn->rigid_mask && !conn->n_maxwell && !conn->rolling.enabled) {
    bool any = false;
    for (int d = 0; d < LHD_DOF_COUNT; d++) any |= conn->k[d] > 0.0 || conn->c[d] > 0.0;
    if (!any)
      return lhd_yaml_error(r, c, "connection has no stiffness, damping, series branch or rigid "
                              "direction");
  }

  lhd_yaml_cursor track;
  status = lhd_yaml_child(r, c, "track", false, &track);
  if (!status && track.node) {
    char name[16];
    status = lhd_yaml_string(r, &track, name, sizeof name);
    if (!status && conn->body_b != LHD_ROAD)
      status = lhd_yaml_error(r, &track, "'track' applies to road contacts only");
    if (!status) {
      if (!strcmp(name, "left")) conn->track = LHD_TRACK_LEFT;
      else if (!strcmp(name, "right")) conn->track = LHD_TRACK_RIGHT;
      else if (!strcmp(name, "center")) conn->track = LHD_TRACK_CENTER;
      else status = lhd_yaml_error(r, &track, "track must be left, right or center");
    }
  } else if (!status) {
    /* Default: the side of the vehicle centre line the contact is on (y left positive). */
    double y = conn->point_b_m[1];
    conn->track = y > 1e-6 ? LHD_TRACK_LEFT : y < -1e-6 ? LHD_TRACK_RIGHT : LHD_TRACK_CENTER;
  }
  if (!status) status = lhd_yaml_opt_nonnegative(r, c, "stroke", &conn->stroke_m);
  if (!status) status = parse_source_note(r, c);
  return status;
}

static int parse_load_case(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                           lhd_load_case *lc) {
  static const char *const keys[] = {"name", "payload", "source", NULL};
  static const char *const payload_keys[] = {"body", "mass", "cg", "inertia", "source", NULL};
  lhd_yaml_cursor v, p;
  lc->payload_body = -1;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, lc->name, sizeof lc->name);
  if (!status) status = lhd_yaml_child(r, c, "payload", false, &p);
  if (!status) status = parse_source_note(r, c);
  if (status || !p.node) return status;
  char body[LHD_NAME_MAX];
  status = lhd_yaml_expect_mapping(r, &p, payload_keys);
  if (!status) status = lhd_yaml_child(r, &p, "body", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, body, sizeof body);
  if (!status && (lc->payload_body = lhd_vehicle_body_index(veh, body)) < 0)
    status = lhd_yaml_error(r, &v, "payload on unknown body '%s'", body);
  if (!status) status = lhd_yaml_child(r, &p, "mass", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &lc->payload_mass_kg);
  if (!status) status = lhd_yaml_child(r, &p, "cg", true, &v);
  if (!status) status = lhd_yaml_vector3(r, &v, lc->payload_cg_m);
  if (!status) status = lhd_yaml_child(r, &p, "inertia", false, &v);
  if (!status && v.node) status = parse_inertia(r, &v, lc->payload_inertia_kg_m2);
  if (!status) status = parse_source_note(r, &p);
  return status;
}

/* The seat's base point, {body, point, source}: where ISO 10326-1 measures the input to the
 * seat (the cab floor under its suspension). */
static int parse_seat_base(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_vehicle *veh) {
  static const char *const keys[] = {"body", "point", "source", NULL};
  lhd_yaml_cursor v;
  char body[LHD_NAME_MAX];
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "body", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, body, sizeof body);
  if (!status && (veh->seat_base_body = lhd_vehicle_body_index(veh, body)) < 0)
    status = lhd_yaml_error(r, &v, "seat base on unknown body '%s'", body);
  if (!status) status = lhd_yaml_child(r, c, "point", true, &v);
  if (!status) status = lhd_yaml_vector3(r, &v, veh->seat_base_point_m);
  if (!status) status = parse_source_note(r, c);
  return status;
}

static int parse_seat(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_vehicle *veh) {
  static const char *const keys[] = {"body", "point", "yaw_deg", "base", "operator_mass_kg",
                                     "source", NULL};
  lhd_yaml_cursor v;
  char body[LHD_NAME_MAX];
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "body", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, body, sizeof body);
  if (!status && (veh->seat_body = lhd_vehicle_body_index(veh, body)) < 0)
    status = lhd_yaml_error(r, &v, "seat on unknown body '%s'", body);
  if (!status) status = lhd_yaml_child(r, c, "point", true, &v);
  if (!status) status = lhd_yaml_vector3(r, &v, veh->seat_point_m);
  if (!status) status = lhd_yaml_opt_number(r, c, "yaw_deg", &veh->seat_yaw_deg);
  if (!status) status = lhd_yaml_child(r, c, "base", false, &v);
  if (!status && v.node) status = parse_seat_base(r, &v, veh);
  if (!status) status = lhd_yaml_child(r, c, "operator_mass_kg", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &veh->seat_operator_mass_kg);
  if (!status) status = parse_source_note(r, c);
  return status;
}

/* An operating force: {name, body, point, direction (x|y|z), rms, centre_hz, damping_ratio,
 * source}. */
static int parse_operating_force(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                                 const lhd_vehicle *veh, lhd_operating_force *f) {
  static const char *const keys[] = {"name", "body", "point", "direction", "rms",
                                     "centre_hz", "damping_ratio", "source", NULL};
  lhd_yaml_cursor v;
  char text[LHD_NAME_MAX];
  f->damping_ratio = 0.5;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, f->name, sizeof f->name);
  if (!status) status = lhd_yaml_child(r, c, "body", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, text, sizeof text);
  if (!status && (f->body = lhd_vehicle_body_index(veh, text)) < 0) {
    if (!strcmp(text, "ground") || !strcmp(text, "road"))
      status = lhd_yaml_error(r, &v, "an operating force acts on a body, not on '%s'", text);
    else
      status = lhd_yaml_error(r, &v, "operating force on unknown body '%s'", text);
  }
  if (!status) status = lhd_yaml_child(r, c, "point", true, &v);
  if (!status) status = lhd_yaml_vector3(r, &v, f->point_m);
  if (!status) status = lhd_yaml_child(r, c, "direction", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, text, sizeof text);
  if (!status) {
    f->direction = parse_dof_name(text);
    if (f->direction < 0 || f->direction > LHD_DOF_Z)
      status = lhd_yaml_error(r, &v, "direction must be x, y or z, found '%s'", text);
  }
  if (!status) status = lhd_yaml_child(r, c, "rms", true, &v);
  if (!status) status = lhd_yaml_nonnegative(r, &v, &f->rms_N);
  if (!status) status = lhd_yaml_child(r, c, "centre_hz", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &f->centre_hz);
  if (!status) status = lhd_yaml_child(r, c, "damping_ratio", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &f->damping_ratio);
  if (!status) status = parse_source_note(r, c);
  return status;
}

/* Parse sequence `key` of the root into a newly allocated array of `size`-byte items. */
typedef int (*item_parser)(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_vehicle *veh,
                           void *item);

static int parse_body_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_vehicle *veh,
                           void *item) {
  (void)veh;
  return parse_body(r, c, item);
}
static int parse_connection_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_vehicle *veh,
                                 void *item) {
  return parse_connection(r, c, veh, item);
}
static int parse_load_case_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_vehicle *veh,
                                void *item) {
  return parse_load_case(r, c, veh, item);
}

static int parse_operating_force_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                                      lhd_vehicle *veh, void *item) {
  return parse_operating_force(r, c, veh, item);
}

static int parse_list(lhd_yaml_reader *r, const lhd_yaml_cursor *root, const char *key,
                      bool required, size_t size, item_parser parse, lhd_vehicle *veh, void **items,
                      size_t *count) {
  lhd_yaml_cursor list;
  size_t n = 0;
  int status = lhd_yaml_child(r, root, key, required, &list);
  if (status || !list.node) return status;
  status = lhd_yaml_expect_sequence(r, &list, &n);
  if (status) return status;
  if (n == 0) return lhd_yaml_error(r, &list, "'%s' is empty", key);
  char *array = calloc(n, size);
  if (!array) return LHD_ENOMEM;
  *items = array;
  *count = n;
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(r, &list, i, &item);
    if (!status) status = parse(r, &item, veh, array + i * size);
    /* names are the first field of every item type */
    for (size_t j = 0; j < i && !status; j++)
      if (!strcmp(array + i * size, array + j * size)) {
        lhd_yaml_cursor name;
        lhd_yaml_child(r, &item, "name", true, &name);
        status = lhd_yaml_error(r, &name, "duplicate name '%s' in %s", array + i * size, key);
      }
  }
  return status;
}

int lhd_vehicle_file_load(const char *path, lhd_vehicle *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  static const char *const keys[] = {"name", "description", "gravity", "bodies", "connections",
                                     "load_cases", "seat", "operating_forces", "source",
                                     NULL};
  lhd_yaml_reader r;
  lhd_yaml_cursor root, v;
  lhd_vehicle veh;
  memset(&veh, 0, sizeof veh);
  veh.gravity_m_per_s2 = LHD_STANDARD_GRAVITY_M_PER_S2;
  veh.seat_body = -1;
  veh.seat_base_body = -1;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_expect_mapping(&r, &root, keys);
  if (!status) status = lhd_yaml_child(&r, &root, "name", true, &v);
  if (!status) status = lhd_yaml_string(&r, &v, veh.name, sizeof veh.name);
  if (!status) status = lhd_yaml_child(&r, &root, "description", false, &v);
  if (!status && v.node) status = lhd_yaml_string_dup(&r, &v, &veh.description);
  if (!status) status = lhd_yaml_child(&r, &root, "gravity", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(&r, &v, &veh.gravity_m_per_s2);
  if (!status) status = parse_source_note(&r, &root);
  if (!status)
    status = parse_list(&r, &root, "bodies", true, sizeof(lhd_body), parse_body_item, &veh,
                        (void **)&veh.bodies, &veh.n_bodies);
  if (!status)
    status = parse_list(&r, &root, "connections", true, sizeof(lhd_connection),
                        parse_connection_item, &veh, (void **)&veh.connections,
                        &veh.n_connections);
  if (!status)
    status = parse_list(&r, &root, "load_cases", false, sizeof(lhd_load_case),
                        parse_load_case_item, &veh, (void **)&veh.load_cases,
                        &veh.n_load_cases);
  if (!status && !veh.n_load_cases) {
    veh.load_cases = calloc(1, sizeof *veh.load_cases);
    if (!veh.load_cases) status = LHD_ENOMEM;
    else {
      veh.n_load_cases = 1;
      snprintf(veh.load_cases[0].name, LHD_NAME_MAX, "empty");
      veh.load_cases[0].payload_body = -1;
    }
  }
  if (!status) status = lhd_yaml_child(&r, &root, "seat", false, &v);
  if (!status && v.node) status = parse_seat(&r, &v, &veh);
  if (!status)
    status = parse_list(&r, &root, "operating_forces", false, sizeof(lhd_operating_force),
                        parse_operating_force_item, &veh, (void **)&veh.operating_forces,
                        &veh.n_operating_forces);
  if (!status && veh.n_operating_forces > LHD_OPERATING_FORCES_MAX) {
    lhd_yaml_cursor list;
    lhd_yaml_child(&r, &root, "operating_forces", true, &list);
    status = lhd_yaml_error(&r, &list, "more than %d operating forces", LHD_OPERATING_FORCES_MAX);
  }
  if (status == LHD_ENOMEM)
    lhd_diag_set(diag, "%s: error: out of memory", path);
  if (!status) {
    veh.provenance = r.provenance;
    veh.n_provenance = r.n_provenance;
    r.provenance = NULL;
    r.n_provenance = r.provenance_cap = 0;
    *out = veh;
  } else {
    lhd_vehicle_free(&veh);
  }
  lhd_yaml_reader_close(&r);
  return status;
}
