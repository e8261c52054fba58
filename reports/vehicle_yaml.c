#include "lhd_vehicle_yaml.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"

typedef struct {
  FILE *out;
  const lhd_vehicle *v;
  bool *used;                   /* [n_provenance] the source has been written */
} writer;

/* The source recorded for key path `key`, marked as written; NULL if none. */
static const char *take_source(writer *w, const char *key) {
  for (size_t i = 0; i < w->v->n_provenance; i++)
    if (!w->used[i] && !strcmp(w->v->provenance[i].key, key)) {
      w->used[i] = true;
      return w->v->provenance[i].source;
    }
  return NULL;
}

/* The inside of a YAML double-quoted scalar; its escapes are JSON's, which YAML accepts. */
static void put_escaped(FILE *out, const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\') fprintf(out, "\\%c", *p);
    else if (*p == '\n') fputs("\\n", out);
    else if (*p == '\t') fputs("\\t", out);
    else if (*p < 0x20 || *p == 0x7f) fprintf(out, "\\u%04x", *p);
    else fputc(*p, out);
  }
}

static void put_string(FILE *out, const char *s) {
  fputc('"', out);
  put_escaped(out, s);
  fputc('"', out);
}

/* The shortest of 15, 16, 17 significant digits that reads back as x exactly. */
static void put_number(FILE *out, double x) {
  char text[32];
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(text, sizeof text, "%.*g", digits, x);
    if (strtod(text, NULL) == x) break;
  }
  fputs(text, out);
}

static void put_vector(FILE *out, const double x[3]) {
  fputc('[', out);
  for (int i = 0; i < 3; i++) {
    if (i) fputs(", ", out);
    put_number(out, x[i]);
  }
  fputc(']', out);
}

/* One "key: number" or "key: [x, y, z]" line with its source, if any. */
static void put_value(writer *w, int indent, const char *key, const char *item_path,
                      const double *x, int n) {
  char path[512];
  snprintf(path, sizeof path, "%s.%s", item_path, key);
  const char *source = take_source(w, path);
  fprintf(w->out, "%*s%s: %s", indent, "", key, source ? "{value: " : "");
  if (n == 3) put_vector(w->out, x);
  else put_number(w->out, x[0]);
  if (source) {
    fputs(", source: ", w->out);
    put_string(w->out, source);
    fputc('}', w->out);
  }
  fputc('\n', w->out);
}

static void put_item_source(writer *w, int indent, const char *item_path) {
  const char *source = take_source(w, item_path);
  if (!source) return;
  fprintf(w->out, "%*ssource: ", indent, "");
  put_string(w->out, source);
  fputc('\n', w->out);
}

static void put_dof_list(FILE *out, unsigned mask) {
  fputc('[', out);
  int first = 1;
  for (int d = 0; d < LHD_DOF_COUNT; d++)
    if (mask & (1u << d)) {
      fprintf(out, "%s%s", first ? "" : ", ", lhd_dof_name(d));
      first = 0;
    }
  fputc(']', out);
}

/* The inertia tensor as {xx, yy, zz, xy, xz, yz}, each entry with its source. */
static void put_inertia(writer *w, int indent, const char *item_path, const double J[3][3]) {
  static const char *const keys[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  static const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  char path[512];
  snprintf(path, sizeof path, "%s.inertia", item_path);
  const char *whole = take_source(w, path);
  fprintf(w->out, "%*sinertia:\n", indent, "");
  if (whole) {
    fprintf(w->out, "%*svalue:\n", indent + 2, "");
    indent += 2;
  }
  for (int k = 0; k < 6; k++) put_value(w, indent + 2, keys[k], path, &J[ij[k][0]][ij[k][1]], 1);
  if (whole) {
    fprintf(w->out, "%*ssource: ", indent, "");
    put_string(w->out, whole);
    fputc('\n', w->out);
  }
}

static const char *end_name(const lhd_vehicle *v, int body) {
  if (body == LHD_GROUND) return "ground";
  if (body == LHD_ROAD) return "road";
  return v->bodies[body].name;
}

static int body_ok(const lhd_vehicle *v, int body, int allow_ends) {
  if (allow_ends && (body == LHD_GROUND || body == LHD_ROAD)) return 1;
  return body >= 0 && (size_t)body < v->n_bodies;
}

static void put_bodies(writer *w) {
  const lhd_vehicle *v = w->v;
  fputs("bodies:\n", w->out);
  for (size_t i = 0; i < v->n_bodies; i++) {
    const lhd_body *b = &v->bodies[i];
    char path[64];
    snprintf(path, sizeof path, "bodies[%zu]", i);
    fprintf(w->out, "  - name: %s\n", b->name);
    put_value(w, 4, "mass", path, &b->mass_kg, 1);
    put_value(w, 4, "cg", path, b->cg_m, 3);
    fputs("    dofs: ", w->out);
    put_dof_list(w->out, b->dof_mask);
    fputc('\n', w->out);
    bool any = false;
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) any |= b->inertia_kg_m2[r][c] != 0.0;
    if (any) put_inertia(w, 4, path, b->inertia_kg_m2);
    put_item_source(w, 4, path);
  }
}

static void put_connection(writer *w, size_t i) {
  static const char *const k_keys[LHD_DOF_COUNT] = {"kx", "ky", "kz", "krx", "kry", "krz"};
  static const char *const c_keys[LHD_DOF_COUNT] = {"cx", "cy", "cz", "crx", "cry", "crz"};
  const lhd_vehicle *v = w->v;
  const lhd_connection *c = &v->connections[i];
  char path[64], sub[96];
  snprintf(path, sizeof path, "connections[%zu]", i);
  fprintf(w->out, "  - name: %s\n", c->name);
  if (strcmp(c->param, c->name)) fprintf(w->out, "    param: %s\n", c->param);
  fprintf(w->out, "    a: %s\n    b: %s\n", end_name(v, c->body_a), end_name(v, c->body_b));
  if (!memcmp(c->point_a_m, c->point_b_m, sizeof c->point_a_m)) {
    put_value(w, 4, "point", path, c->point_a_m, 3);
  } else {
    put_value(w, 4, "point_a", path, c->point_a_m, 3);
    put_value(w, 4, "point_b", path, c->point_b_m, 3);
  }
  for (int d = 0; d < LHD_DOF_COUNT; d++)
    if (c->k[d] != 0.0) put_value(w, 4, k_keys[d], path, &c->k[d], 1);
  for (int d = 0; d < LHD_DOF_COUNT; d++)
    if (c->c[d] != 0.0) put_value(w, 4, c_keys[d], path, &c->c[d], 1);
  if (c->rigid_mask == LHD_DOF_ALL) {
    fputs("    rigid: true\n", w->out);
  } else if (c->rigid_mask) {
    fputs("    rigid: ", w->out);
    put_dof_list(w->out, c->rigid_mask);
    fputc('\n', w->out);
  }
  if (c->n_maxwell) fputs("    maxwell:\n", w->out);
  for (size_t m = 0; m < c->n_maxwell; m++) {
    snprintf(sub, sizeof sub, "%s.maxwell[%zu]", path, m);
    fprintf(w->out, "      - direction: %s\n", lhd_dof_name(c->maxwell[m].direction));
    put_value(w, 8, "k", sub, &c->maxwell[m].k, 1);
    put_value(w, 8, "c", sub, &c->maxwell[m].c, 1);
    put_item_source(w, 8, sub);
  }
  if (c->rolling.enabled) {
    snprintf(sub, sizeof sub, "%s.rolling", path);
    fputs("    rolling:\n", w->out);
    put_value(w, 6, "kx", sub, &c->rolling.carcass_k[0], 1);
    put_value(w, 6, "ky", sub, &c->rolling.carcass_k[1], 1);
    put_value(w, 6, "c_kappa", sub, &c->rolling.slip_per_load[0], 1);
    put_value(w, 6, "c_alpha", sub, &c->rolling.slip_per_load[1], 1);
    put_item_source(w, 6, sub);
  }
  if (c->body_b == LHD_ROAD) {
    static const char *const tracks[3] = {"center", "left", "right"};
    fprintf(w->out, "    track: %s\n", tracks[c->track]);
  }
  if (c->stroke_m > 0) put_value(w, 4, "stroke", path, &c->stroke_m, 1);
  put_item_source(w, 4, path);
}

static void put_load_cases(writer *w) {
  const lhd_vehicle *v = w->v;
  fputs("load_cases:\n", w->out);
  for (size_t i = 0; i < v->n_load_cases; i++) {
    const lhd_load_case *lc = &v->load_cases[i];
    char path[64], sub[96];
    snprintf(path, sizeof path, "load_cases[%zu]", i);
    fprintf(w->out, "  - name: %s\n", lc->name);
    if (lc->payload_body >= 0) {
      snprintf(sub, sizeof sub, "%s.payload", path);
      fprintf(w->out, "    payload:\n      body: %s\n", v->bodies[lc->payload_body].name);
      put_value(w, 6, "mass", sub, &lc->payload_mass_kg, 1);
      put_value(w, 6, "cg", sub, lc->payload_cg_m, 3);
      put_inertia(w, 6, sub, lc->payload_inertia_kg_m2);
      put_item_source(w, 6, sub);
    }
    put_item_source(w, 4, path);
  }
}

static void put_operating_forces(writer *w) {
  const lhd_vehicle *v = w->v;
  if (!v->n_operating_forces) return;
  fputs("operating_forces:\n", w->out);
  for (size_t i = 0; i < v->n_operating_forces; i++) {
    const lhd_operating_force *f = &v->operating_forces[i];
    char path[64];
    snprintf(path, sizeof path, "operating_forces[%zu]", i);
    fprintf(w->out, "  - name: %s\n    body: %s\n", f->name, v->bodies[f->body].name);
    put_value(w, 4, "point", path, f->point_m, 3);
    fprintf(w->out, "    direction: %s\n", lhd_dof_name(f->direction));
    put_value(w, 4, "rms", path, &f->rms_N, 1);
    put_value(w, 4, "centre_hz", path, &f->centre_hz, 1);
    put_value(w, 4, "damping_ratio", path, &f->damping_ratio, 1);
    put_item_source(w, 4, path);
  }
}

/* The file's source, written last: the note, the file's own source, then every source whose key
 * the file no longer has, with that key. */
static void put_file_source(writer *w, const char *note) {
  const lhd_vehicle *v = w->v;
  const char *own = take_source(w, "");
  size_t left = 0;
  for (size_t i = 0; i < v->n_provenance; i++) left += !w->used[i];
  if (!note && !own && !left) return;
  fputs("source: \"", w->out);
  const char *sep = "";
  if (note) {
    put_escaped(w->out, note);
    sep = "; ";
  }
  if (own) {
    fputs(sep, w->out);
    put_escaped(w->out, own);
    sep = "; ";
  }
  for (size_t i = 0; i < v->n_provenance; i++) {
    if (w->used[i]) continue;
    fprintf(w->out, "%s%s: ", sep, v->provenance[i].key);
    put_escaped(w->out, v->provenance[i].source);
    sep = "; ";
  }
  fputs("\"\n", w->out);
}

static int check(const lhd_vehicle *v) {
  for (size_t i = 0; i < v->n_connections; i++)
    if (!body_ok(v, v->connections[i].body_a, 0) || !body_ok(v, v->connections[i].body_b, 1))
      return LHD_EINVAL;
  for (size_t i = 0; i < v->n_load_cases; i++)
    if (v->load_cases[i].payload_body >= 0 && !body_ok(v, v->load_cases[i].payload_body, 0))
      return LHD_EINVAL;
  for (size_t i = 0; i < v->n_operating_forces; i++)
    if (!body_ok(v, v->operating_forces[i].body, 0)) return LHD_EINVAL;
  if (v->seat_body >= 0 && !body_ok(v, v->seat_body, 0)) return LHD_EINVAL;
  if (v->seat_body >= 0 && v->seat_base_body >= 0 && !body_ok(v, v->seat_base_body, 0))
    return LHD_EINVAL;
  return LHD_OK;
}

int lhd_vehicle_yaml_write(FILE *out, const lhd_vehicle *v, const char *note) {
  if (!out || !v || check(v)) return LHD_EINVAL;
  writer w = {.out = out, .v = v, .used = calloc(v->n_provenance + 1, sizeof *w.used)};
  if (!w.used) return LHD_ENOMEM;
  fprintf(out, "# vehicle file written by lhdopt (docs/vehicle-format.md)\nname: %s\n", v->name);
  if (v->description) {
    fputs("description: ", out);
    put_string(out, v->description);
    fputc('\n', out);
  }
  fputs("gravity: ", out);
  put_number(out, v->gravity_m_per_s2);
  fputc('\n', out);
  put_bodies(&w);
  fputs("connections:\n", out);
  for (size_t i = 0; i < v->n_connections; i++) put_connection(&w, i);
  put_load_cases(&w);
  if (v->seat_body >= 0) {
    fprintf(out, "seat:\n  body: %s\n", v->bodies[v->seat_body].name);
    put_value(&w, 2, "point", "seat", v->seat_point_m, 3);
    put_value(&w, 2, "yaw_deg", "seat", &v->seat_yaw_deg, 1);
    if (v->seat_base_body >= 0) {
      fprintf(out, "  base:\n    body: %s\n", v->bodies[v->seat_base_body].name);
      put_value(&w, 4, "point", "seat.base", v->seat_base_point_m, 3);
      put_item_source(&w, 4, "seat.base");
    }
    if (v->seat_operator_mass_kg > 0.0)
      put_value(&w, 2, "operator_mass_kg", "seat", &v->seat_operator_mass_kg, 1);
    put_item_source(&w, 2, "seat");
  }
  put_operating_forces(&w);
  put_file_source(&w, note);
  free(w.used);
  return ferror(out) ? LHD_EIO : LHD_OK;
}
