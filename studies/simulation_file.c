#include "lhd_simulation_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"
#include "study_parsers_impl.h"
#include "yaml_reader_impl.h"

void lhd_simulation_file_free(lhd_simulation_spec *spec) {
  if (!spec) return;
  free(spec->end_stops);
  free(spec->friction);
  memset(spec, 0, sizeof *spec);
}

static int connection_index(const lhd_vehicle *veh, const char *name) {
  for (size_t i = 0; i < veh->n_connections; i++)
    if (!strcmp(veh->connections[i].name, name)) return (int)i;
  return -1;
}

/* The default end-stop of connection i along z: travel +- stroke / 2 about the static position,
 * stiffness 20 k_z, damping c_z sqrt(20) (the suspension's own damping ratio at the stop). */
static void default_stop(const lhd_vehicle *veh, int i, int axis, lhd_simulate_end_stop *st) {
  const lhd_connection *c = &veh->connections[i];
  st->connection = i;
  st->axis = axis;
  st->compression_m = st->extension_m = 0.5 * c->stroke_m;
  st->stiffness_N_per_m = LHD_SIMULATION_STOP_STIFFNESS_FACTOR * c->k[axis];
  st->damping_N_s_per_m = c->c[axis] * sqrt(LHD_SIMULATION_STOP_STIFFNESS_FACTOR);
}

static int parse_axis(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, int *axis) {
  lhd_yaml_cursor v;
  int status = lhd_yaml_child(r, c, key, false, &v);
  if (status || !v.node) return status;
  char name[8];
  status = lhd_yaml_string(r, &v, name, sizeof name);
  if (status) return status;
  if (!strcmp(name, "x")) *axis = 0;
  else if (!strcmp(name, "y")) *axis = 1;
  else if (!strcmp(name, "z")) *axis = 2;
  else return lhd_yaml_error(r, &v, "axis must be x, y or z, found '%s'", name);
  return LHD_OK;
}

/* A required connection name; returns its index through *index. */
static int parse_connection(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                            int *index) {
  lhd_yaml_cursor v;
  char name[LHD_NAME_MAX];
  int status = lhd_yaml_child(r, c, "connection", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, name, sizeof name);
  if (status) return status;
  *index = connection_index(veh, name);
  if (*index < 0)
    return lhd_yaml_error(r, &v, "vehicle %s has no connection '%s'", veh->name, name);
  return LHD_OK;
}

static int parse_end_stop(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                          lhd_simulate_end_stop *st) {
  static const char *const keys[] = {"connection", "axis", "stiffness", "damping", "compression",
                                     "extension", "source", NULL};
  int status = lhd_yaml_expect_mapping(r, c, keys), idx = -1, axis = LHD_DOF_Z;
  if (!status) status = parse_connection(r, c, veh, &idx);
  if (!status) status = parse_axis(r, c, "axis", &axis);
  if (status) return status;
  const lhd_connection *conn = &veh->connections[idx];
  if (conn->rigid_mask & (1u << axis)) {
    lhd_yaml_cursor v;
    lhd_yaml_child(r, c, "connection", true, &v);
    return lhd_yaml_error(r, &v, "connection '%s' is rigid along %s", conn->name,
                          lhd_dof_name(axis));
  }
  default_stop(veh, idx, axis, st);
  lhd_yaml_cursor v;
  status = lhd_yaml_child(r, c, "stiffness", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &st->stiffness_N_per_m);
  if (!status && !v.node && !(st->stiffness_N_per_m > 0.0))
    status = lhd_yaml_error(r, c, "connection '%s' has no stiffness along %s: give 'stiffness'",
                        conn->name, lhd_dof_name(axis));
  if (!status) status = lhd_yaml_opt_nonnegative(r, c, "damping", &st->damping_N_s_per_m);
  bool given[2] = {false, false};
  static const char *const travel_keys[2] = {"compression", "extension"};
  for (int side = 0; side < 2 && !status; side++) {
    status = lhd_yaml_child(r, c, travel_keys[side], false, &v);
    if (!status && v.node) {
      given[side] = true;
      status = lhd_yaml_positive(r, &v, side ? &st->extension_m : &st->compression_m);
    }
  }
  if (!status && (!given[0] || !given[1]) && !(conn->stroke_m > 0.0))
    status = lhd_yaml_error(r, c,
                        "connection '%s' has no stroke in the vehicle file: give 'compression' "
                        "and 'extension' (free travel, m)",
                        conn->name);
  return status;
}

static int parse_friction(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                          lhd_simulate_friction *fr) {
  static const char *const keys[] = {"connection", "axis", "force", "velocity", "source", NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys), idx = -1, axis = LHD_DOF_Z;
  if (!status) status = parse_connection(r, c, veh, &idx);
  if (!status) status = parse_axis(r, c, "axis", &axis);
  fr->connection = idx;
  fr->axis = axis;
  fr->velocity_m_s = 0.01;
  if (!status) status = lhd_yaml_child(r, c, "force", true, &v);
  if (!status) status = lhd_yaml_nonnegative(r, &v, &fr->force_N);
  if (!status) status = lhd_yaml_child(r, c, "velocity", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &fr->velocity_m_s);
  if (!status && (veh->connections[idx].rigid_mask & (1u << axis))) {
    lhd_yaml_child(r, c, "connection", true, &v);
    status = lhd_yaml_error(r, &v, "connection '%s' is rigid along %s", veh->connections[idx].name,
                        lhd_dof_name(axis));
  }
  return status;
}

int lhd_simulation_parse_bucket(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                                const lhd_vehicle *veh, lhd_simulation_spec *sp) {
  static const char *const keys[] = {"body", "point", "mass_per_pass", "drop_height",
                                     "contact_time", "passes", "first", "interval",
                                     "add_weight", "source", NULL};
  lhd_simulate_bucket *b = &sp->bucket;
  lhd_yaml_cursor v, body, point;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  b->body = -1;
  b->drop_height_m = LHD_SIMULATION_DROP_HEIGHT_DEFAULT;
  b->contact_time_s = LHD_SIMULATION_CONTACT_TIME_DEFAULT;
  b->passes = LHD_SIMULATION_PASSES_DEFAULT;
  b->first_s = LHD_SIMULATION_FIRST_PASS_DEFAULT;
  b->interval_s = LHD_SIMULATION_INTERVAL_DEFAULT;
  if (!status) status = lhd_yaml_child(r, c, "body", false, &body);
  if (!status) status = lhd_yaml_child(r, c, "point", false, &point);
  if (!status && !!body.node != !!point.node)
    status =
        lhd_yaml_error(r, body.node ? &body : &point, "give both 'body' and 'point' or neither");
  if (!status && body.node) {
    char name[LHD_NAME_MAX];
    status = lhd_yaml_string(r, &body, name, sizeof name);
    if (!status && (b->body = lhd_vehicle_body_index(veh, name)) < 0)
      status = lhd_yaml_error(r, &body, "vehicle %s has no body '%s'", veh->name, name);
    if (!status) status = lhd_yaml_vector3(r, &point, b->point_m);
    sp->bucket_point_given = true;
  }
  if (!status) status = lhd_yaml_child(r, c, "mass_per_pass", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_positive(r, &v, &b->mass_kg);
    sp->bucket_mass_given = true;
  }
  if (!status) status = lhd_yaml_child(r, c, "drop_height", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &b->drop_height_m);
  if (!status) status = lhd_yaml_child(r, c, "contact_time", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &b->contact_time_s);
  if (!status) status = lhd_yaml_child(r, c, "passes", false, &v);
  if (!status && v.node) {
    double p;
    status = lhd_yaml_nonnegative(r, &v, &p);
    if (!status && (p != floor(p) || p > 10000))
      status = lhd_yaml_error(r, &v, "passes must be a whole number 0-10000, found %g", p);
    if (!status) b->passes = (size_t)p;
  }
  if (!status) status = lhd_yaml_opt_nonnegative(r, c, "first", &b->first_s);
  if (!status) status = lhd_yaml_child(r, c, "interval", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &b->interval_s);
  if (!status && b->passes > 1 && !(b->interval_s > b->contact_time_s))
    status = lhd_yaml_error(r, v.node ? &v : c, "interval %g s must exceed the contact time %g s",
                        b->interval_s, b->contact_time_s);
  if (!status) status = lhd_yaml_child(r, c, "add_weight", false, &v);
  if (!status && v.node) status = lhd_yaml_bool(r, &v, &b->add_weight);
  sp->has_bucket = true;
  return status;
}

static int parse_road(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_simulation_spec *sp) {
  static const char *const keys[] = {"f_max", "points_per_wavelength", "amplitudes", "source",
                                     NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "f_max", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_positive(r, &v, &sp->road_f_max_hz);
    if (!status && sp->road_f_max_hz > 1e4)
      status = lhd_yaml_error(r, &v, "f_max above 10 kHz (%g Hz)", sp->road_f_max_hz);
  }
  if (!status) status = lhd_yaml_child(r, c, "points_per_wavelength", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_positive(r, &v, &sp->road_points_per_wavelength);
    if (!status && !(sp->road_points_per_wavelength >= 4.0 && sp->road_points_per_wavelength <= 64))
      status = lhd_yaml_error(r, &v, "points_per_wavelength must be 4-64, found %g",
                          sp->road_points_per_wavelength);
  }
  if (!status) status = lhd_yaml_child(r, c, "amplitudes", false, &v);
  if (!status && v.node) {
    char name[16];
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "fixed")) sp->road_amplitudes = LHD_PROFILE_FIXED;
      else if (!strcmp(name, "gaussian")) sp->road_amplitudes = LHD_PROFILE_GAUSSIAN;
      else status = lhd_yaml_error(r, &v, "amplitudes must be fixed or gaussian, found '%s'", name);
    }
  }
  return status;
}

/* A list section (end_stops, friction): items parsed by fn into a new array. */
typedef int (*item_fn)(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                       void *item);

static int stop_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                     void *item) {
  return parse_end_stop(r, c, veh, item);
}
static int friction_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                         void *item) {
  return parse_friction(r, c, veh, item);
}

static int parse_list(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                      size_t item_size, item_fn fn, void **items, size_t *count) {
  size_t n = 0;
  int status = lhd_yaml_expect_sequence(r, c, &n);
  if (status) return status;
  char *arr = calloc(n ? n : 1, item_size);
  if (!arr) return LHD_ENOMEM;
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(r, c, i, &item);
    if (!status) status = fn(r, &item, veh, arr + i * item_size);
  }
  if (status) {
    free(arr);
    return status;
  }
  *items = arr;
  *count = n;
  return LHD_OK;
}

int lhd_simulation_file_load(const char *path, const lhd_vehicle *veh, lhd_simulation_spec *out,
                             lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  static const char *const keys[] = {"duration", "rate", "warmup", "seed", "road",
                                     "tyre_lift_off", "end_stops", "friction", "bucket",
                                     "max_step", "rtol", "atol", "source", NULL};
  if (!path || !veh || !out) return LHD_EINVAL;
  lhd_simulation_spec sp;
  memset(&sp, 0, sizeof sp);
  sp.duration_s = LHD_SIMULATION_DURATION_DEFAULT;
  sp.rate_hz = LHD_SIMULATE_RATE_DEFAULT;
  sp.warmup_s = LHD_SIMULATION_WARMUP_DEFAULT;
  sp.seed = LHD_SIMULATION_SEED_DEFAULT;
  sp.road_f_max_hz = LHD_PROFILE_F_MAX_DEFAULT;
  sp.road_points_per_wavelength = LHD_PROFILE_PPW_DEFAULT;
  sp.road_amplitudes = LHD_PROFILE_FIXED;
  sp.tyre_lift_off = true;
  sp.bucket.body = -1;
  lhd_yaml_reader r;
  lhd_yaml_cursor root, sim, v;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_child(&r, &root, "simulation", false, &sim);
  bool stops_given = false;
  if (!status && sim.node) {
    sp.present = true;
    status = lhd_yaml_expect_mapping(&r, &sim, keys);
    if (!status) status = lhd_yaml_child(&r, &sim, "duration", false, &v);
    if (!status && v.node) status = lhd_yaml_positive(&r, &v, &sp.duration_s);
    if (!status && sp.duration_s > 86400.0)
      status = lhd_yaml_error(&r, &v, "duration above 24 h (%g s)", sp.duration_s);
    if (!status) status = lhd_yaml_child(&r, &sim, "rate", false, &v);
    if (!status && v.node) {
      status = lhd_yaml_positive(&r, &v, &sp.rate_hz);
      if (!status && !(sp.rate_hz >= 250.0 && sp.rate_hz <= 1e5))
        status = lhd_yaml_error(&r, &v, "rate must be 250 Hz-100 kHz (ISO 2631 weighting filters), "
                                    "found %g", sp.rate_hz);
    }
    if (!status) status = lhd_yaml_opt_nonnegative(&r, &sim, "warmup", &sp.warmup_s);
    if (!status) status = lhd_yaml_child(&r, &sim, "seed", false, &v);
    if (!status && v.node) {
      double seed;
      status = lhd_yaml_nonnegative(&r, &v, &seed);
      if (!status && (seed != floor(seed) || seed > 9007199254740992.0))
        status = lhd_yaml_error(&r, &v, "seed must be a whole number 0-2^53, found %g", seed);
      if (!status) sp.seed = (uint64_t)seed;
    }
    if (!status) status = lhd_yaml_child(&r, &sim, "road", false, &v);
    if (!status && v.node) status = parse_road(&r, &v, &sp);
    if (!status) status = lhd_yaml_child(&r, &sim, "tyre_lift_off", false, &v);
    if (!status && v.node) status = lhd_yaml_bool(&r, &v, &sp.tyre_lift_off);
    if (!status) status = lhd_yaml_opt_nonnegative(&r, &sim, "max_step", &sp.max_step_s);
    if (!status) status = lhd_yaml_child(&r, &sim, "rtol", false, &v);
    if (!status && v.node) {
      status = lhd_yaml_positive(&r, &v, &sp.rtol);
      if (!status && !(sp.rtol >= 1e-12 && sp.rtol <= 1e-2))
        status = lhd_yaml_error(&r, &v, "rtol must be 1e-12-1e-2, found %g", sp.rtol);
    }
    if (!status) status = lhd_yaml_child(&r, &sim, "atol", false, &v);
    if (!status && v.node) status = lhd_yaml_positive(&r, &v, &sp.atol);
    if (!status) status = lhd_yaml_child(&r, &sim, "end_stops", false, &v);
    if (!status && v.node) {
      void *items = NULL;
      stops_given = true;
      status = parse_list(&r, &v, veh, sizeof(lhd_simulate_end_stop), stop_item, &items,
                          &sp.n_end_stops);
      if (!status) sp.end_stops = items;
      for (size_t i = 0; !status && i < sp.n_end_stops; i++)
        for (size_t j = 0; j < i; j++)
          if (sp.end_stops[i].connection == sp.end_stops[j].connection &&
              sp.end_stops[i].axis == sp.end_stops[j].axis) {
            lhd_yaml_cursor item;
            lhd_yaml_item(&r, &v, i, &item);
            status = lhd_yaml_error(&r, &item, "a second end-stop on %s along %s",
                                veh->connections[sp.end_stops[i].connection].name,
                                lhd_dof_name(sp.end_stops[i].axis));
            break;
          }
    }
    if (!status) status = lhd_yaml_child(&r, &sim, "friction", false, &v);
    if (!status && v.node) {
      void *items = NULL;
      status = parse_list(&r, &v, veh, sizeof(lhd_simulate_friction), friction_item, &items,
                          &sp.n_friction);
      if (!status) sp.friction = items;
    }
    if (!status) status = lhd_yaml_child(&r, &sim, "bucket", false, &v);
    if (!status && v.node) status = lhd_simulation_parse_bucket(&r, &v, veh, &sp);
  }
  if (!status && !stops_given) {
    /* default: every non-road connection with a stroke gets stops along z */
    size_t n = 0;
    for (size_t i = 0; i < veh->n_connections; i++)
      if (veh->connections[i].stroke_m > 0.0 && veh->connections[i].body_b != LHD_ROAD &&
          veh->connections[i].k[LHD_DOF_Z] > 0.0 &&
          !(veh->connections[i].rigid_mask & (1u << LHD_DOF_Z)))
        n++;
    sp.end_stops = calloc(n ? n : 1, sizeof *sp.end_stops);
    if (!sp.end_stops) status = LHD_ENOMEM;
    for (size_t i = 0; i < veh->n_connections && !status; i++)
      if (veh->connections[i].stroke_m > 0.0 && veh->connections[i].body_b != LHD_ROAD &&
          veh->connections[i].k[LHD_DOF_Z] > 0.0 &&
          !(veh->connections[i].rigid_mask & (1u << LHD_DOF_Z)))
        default_stop(veh, (int)i, LHD_DOF_Z, &sp.end_stops[sp.n_end_stops++]);
  }
  if (status == LHD_ENOMEM)
    lhd_diag_set(diag, "%s: error: out of memory", path);
  if (status) lhd_simulation_file_free(&sp);
  else *out = sp;
  lhd_yaml_reader_close(&r);
  return status;
}

int lhd_simulation_file_bucket(const lhd_simulation_spec *sp, const lhd_vehicle *veh,
                               size_t load_case, lhd_simulate_bucket *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!sp || !veh || !out || load_case >= veh->n_load_cases) return LHD_EINVAL;
  if (!sp->has_bucket) {
    lhd_diag_set(diag, "no bucket section");
    return LHD_EINVAL;
  }
  lhd_simulate_bucket b = sp->bucket;
  const lhd_load_case *lc = &veh->load_cases[load_case];
  if (!(lc->payload_body >= 0 && lc->payload_mass_kg > 0.0)) {
    lc = NULL;
    for (size_t i = 0; i < veh->n_load_cases && !lc; i++)
      if (veh->load_cases[i].payload_body >= 0 && veh->load_cases[i].payload_mass_kg > 0.0)
        lc = &veh->load_cases[i];
  }
  if ((!sp->bucket_point_given || !sp->bucket_mass_given) && !lc) {
    lhd_diag_set(diag,
               "simulation.bucket: vehicle %s has no load case with a payload: give body, "
               "point and mass_per_pass",
               veh->name);
    return LHD_EINVAL;
  }
  if (!sp->bucket_point_given) {
    b.body = lc->payload_body;
    memcpy(b.point_m, lc->payload_cg_m, sizeof b.point_m);
  }
  if (!sp->bucket_mass_given)
    b.mass_kg = lc->payload_mass_kg / (double)(b.passes ? b.passes : 1);
  *out = b;
  return LHD_OK;
}
