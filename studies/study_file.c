#define _POSIX_C_SOURCE 200809L
#include "lhd_study_file.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "lhd_error.h"
#include "lhd_vehicle_file.h"
#include "study_parsers_impl.h"
#include "yaml_reader_impl.h"

/* Scenario speeds are refused above this (km/h). */
#define LHD_STUDY_SPEED_MAX_KMH 200.0
/* The study name is an output folder (out/NAME): at most this many characters. */
#define LHD_STUDY_NAME_MAX 63

void lhd_study_free(lhd_study *study) {
  if (!study) return;
  free(study->vehicle_path);
  lhd_vehicle_free(&study->vehicle);
  lhd_ensemble_free(&study->ensemble);
  free(study->road_labels);
  memset(study, 0, sizeof *study);
}

/* The road-model keys shared by a road and the ensemble's road_model: n_min, coherence,
 * coherence_cutoff (each optional, leaving *road's value when absent). */
int lhd_study_parse_road_model(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_road *road) {
  lhd_yaml_cursor coh, cut, nmin;
  int status = lhd_yaml_child(r, c, "n_min", false, &nmin);
  if (!status && nmin.node) {
    double n_min;
    status = lhd_yaml_number(r, &nmin, &n_min);
    /* the covariance path integrates the road spectrum from n_min: 0 has no finite variance */
    if (!status && !(n_min > 0.0))
      status = lhd_yaml_error(r, &nmin, "n_min (the lowest road wavenumber, cycles/m) must be "
                                    "positive, found %g", n_min);
    if (!status) road->n_min_cycles_per_m = n_min;
  }
  if (!status) status = lhd_yaml_child(r, c, "coherence", false, &coh);
  if (!status && coh.node) {
    char name[16];
    status = lhd_yaml_string(r, &coh, name, sizeof name);
    if (!status) {
      if (!strcmp(name, "identical")) road->coherence = LHD_COHERENCE_IDENTICAL;
      else if (!strcmp(name, "independent")) road->coherence = LHD_COHERENCE_INDEPENDENT;
      else if (!strcmp(name, "rational")) road->coherence = LHD_COHERENCE_RATIONAL;
      else status = lhd_yaml_error(r, &coh, "coherence must be identical, independent or rational");
    }
  }
  if (!status) status = lhd_yaml_child(r, c, "coherence_cutoff", false, &cut);
  if (!status && cut.node) status = lhd_yaml_positive(r, &cut, &road->n_c_cycles_per_m);
  return status;
}

/* An ISO 8608 class with the road-model defaults. */
static int set_road_class(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *name,
                          const lhd_road *defaults, lhd_road *road, char label[32]) {
  if (strlen(name) != 1 || lhd_road_iso8608(name[0], road))
    return lhd_yaml_error(r, c, "unknown ISO 8608 road class '%s' (A-H)", name);
  road->n_min_cycles_per_m = defaults->n_min_cycles_per_m;
  road->coherence = defaults->coherence;
  road->n_c_cycles_per_m = defaults->n_c_cycles_per_m;
  snprintf(label, 32, "%s", name);
  return LHD_OK;
}

/* Road: a class letter A-H, or {class | gd_n0, waviness, n_min, coherence, coherence_cutoff}. */
int lhd_study_parse_road(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_road *defaults,
                         lhd_road *road, char label[32]) {
  char name[8];
  if (lhd_yaml_is_scalar(c)) {
    int status = lhd_yaml_string(r, c, name, sizeof name);
    return status ? status : set_road_class(r, c, name, defaults, road, label);
  }
  static const char *const keys[] = {"class", "gd_n0", "waviness", "n_min", "coherence",
                                     "coherence_cutoff", "source", NULL};
  int status = lhd_yaml_expect_mapping(r, c, keys);
  lhd_yaml_cursor cls, gd;
  if (!status) status = lhd_yaml_child(r, c, "class", false, &cls);
  if (!status) status = lhd_yaml_child(r, c, "gd_n0", false, &gd);
  if (status) return status;
  if (!!cls.node == !!gd.node)
    return lhd_yaml_error(r, c, "give exactly one of 'class' and 'gd_n0'");
  if (cls.node) {
    status = lhd_yaml_string(r, &cls, name, sizeof name);
    if (!status) status = set_road_class(r, &cls, name, defaults, road, label);
  } else {
    *road = *defaults;
    status = lhd_yaml_positive(r, &gd, &road->gd_n0_m3);
    snprintf(road->label, sizeof road->label, "custom");
    snprintf(label, 32, "custom");
  }
  if (!status) status = lhd_yaml_opt_number(r, c, "waviness", &road->waviness);
  if (!status && !(road->waviness > 0.0 && road->waviness <= 6.0)) {
    lhd_yaml_cursor w;
    lhd_yaml_child(r, c, "waviness", true, &w);
    status = lhd_yaml_error(r, &w, "waviness must be in (0, 6], found %g", road->waviness);
  }
  if (!status) status = lhd_study_parse_road_model(r, c, road);
  return status;
}

/* A scenario's `operating_forces: {NAME: multiplier, ...}`: each named operating force of the
 * vehicle has its r.m.s. scaled in this scenario (e.g. 0 to switch bucket forces off while
 * hauling); unnamed forces keep 1. */
int lhd_study_parse_force_scales(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                                 const lhd_vehicle *veh, double *scale) {
  for (size_t i = 0; i < LHD_OPERATING_FORCES_MAX; i++) scale[i] = 1.0;
  lhd_yaml_cursor map;
  int status = lhd_yaml_child(r, c, "operating_forces", false, &map);
  if (status || !map.node) return status;
  for (size_t i = 0; i < veh->n_operating_forces && !status; i++) {
    lhd_yaml_cursor v;
    status = lhd_yaml_child(r, &map, veh->operating_forces[i].name, false, &v);
    if (!status && v.node) status = lhd_yaml_nonnegative(r, &v, &scale[i]);
  }
  if (status) return status;
  /* every key must name one of the vehicle's forces */
  const char *names[LHD_OPERATING_FORCES_MAX + 1];
  for (size_t i = 0; i < veh->n_operating_forces; i++) names[i] = veh->operating_forces[i].name;
  names[veh->n_operating_forces] = NULL;
  return lhd_yaml_expect_mapping(r, &map, names);
}

static int parse_scenario(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_vehicle *veh,
                          const lhd_road *defaults, lhd_scenario *sc, char label[32]) {
  static const char *const keys[] = {"name", "load_case", "road", "speed_kmh", "hours",
                                     "operating_forces", "seat_isolators", "source", NULL};
  lhd_yaml_cursor v;
  char lc[LHD_NAME_MAX];
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, sc->name, sizeof sc->name);
  if (!status) status = lhd_yaml_child(r, c, "load_case", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, lc, sizeof lc);
  if (!status) {
    int idx = lhd_vehicle_load_case_index(veh, lc);
    if (idx < 0) status = lhd_yaml_error(r, &v, "vehicle %s has no load case '%s'", veh->name, lc);
    else sc->load_case = (size_t)idx;
  }
  if (!status) status = lhd_yaml_child(r, c, "road", true, &v);
  if (!status) status = lhd_study_parse_road(r, &v, defaults, &sc->road, label);
  double kmh = 0.0;
  if (!status) status = lhd_yaml_child(r, c, "speed_kmh", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &kmh);
  if (!status && kmh > LHD_STUDY_SPEED_MAX_KMH)
    status = lhd_yaml_error(r, &v, "speed_kmh %g is above %g km/h: no loader or truck on a rough "
                               "road goes that fast (is it in m/s, or mistyped?)",
                        kmh, LHD_STUDY_SPEED_MAX_KMH);
  sc->speed_m_s = kmh / 3.6;
  if (!status) status = lhd_yaml_child(r, c, "hours", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &sc->hours);
  if (!status && sc->hours > 24.0) status = lhd_yaml_error(r, &v, "more than 24 hours a day");
  if (!status) status = lhd_study_parse_force_scales(r, c, veh, sc->force_scale);
  if (!status) status = lhd_yaml_child(r, c, "seat_isolators", false, &v);
  if (!status && v.node) {
    char state[16];
    status = lhd_yaml_string(r, &v, state, sizeof state);
    if (!status && !strcmp(state, "locked")) sc->isolators_locked = 1;
    else if (!status && strcmp(state, "free"))
      status = lhd_yaml_error(r, &v, "seat_isolators must be locked or free");
  }
  return status;
}

/* The study name becomes a directory name: letters, digits, '.', '_' and '-', not starting
 * with '.' (no "..", no hidden folder, no path separator). */
static int parse_study_name(lhd_yaml_reader *r, const lhd_yaml_cursor *c, char *name, size_t size) {
  char text[256];
  int status = lhd_yaml_string(r, c, text, sizeof text);
  if (status) return status;
  size_t len = strlen(text);
  if (len > LHD_STUDY_NAME_MAX || len >= size)
    return lhd_yaml_error(r, c, "study name '%s' is longer than %d characters (it names the output "
                            "folder)", text, LHD_STUDY_NAME_MAX);
  if (text[0] == '.')
    return lhd_yaml_error(r, c, "study name '%s' starts with '.' (it names the output folder)",
                          text);
  for (size_t i = 0; i < len; i++) {
    char ch = text[i];
    bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '.' || ch == '_' || ch == '-';
    if (!ok)
      return lhd_yaml_error(r, c, "study name '%s' may hold only letters, digits, '.', '_' and '-' "
                              "(it names the output folder)", text);
  }
  memcpy(name, text, len + 1);
  return LHD_OK;
}

/* The directory part of path ("." when none), newly allocated. */
static char *directory_of(const char *path) {
  const char *slash = strrchr(path, '/');
  if (!slash) return strdup(".");
  size_t len = (size_t)(slash - path);
  char *dir = malloc(len + 1 > 2 ? len + 1 : 2);
  if (!dir) return NULL;
  if (len == 0) strcpy(dir, "/");
  else {
    memcpy(dir, path, len);
    dir[len] = '\0';
  }
  return dir;
}

/* `operators: [{mass_kg, weight}]` and `operator_objective: worst | weighted`. Without
 * `operators`, a vehicle whose seat says which operator mass it includes gets the default
 * population (lhd_operator.h); one that does not is evaluated as written. */
static int parse_operators(lhd_yaml_reader *r, const lhd_yaml_cursor *root,
                           const lhd_vehicle *veh, lhd_operator_population *pop) {
  static const char *const keys[] = {"mass_kg", "weight", "source", NULL};
  lhd_yaml_cursor list, item, v;
  size_t n = 0;
  pop->n = 0;
  pop->objective = LHD_OPERATORS_WORST;
  int status = lhd_yaml_child(r, root, "operators", false, &list);
  if (!status && !list.node && veh->seat_operator_mass_kg > 0) {
    for (size_t i = 0; i < LHD_OPERATOR_DEFAULT_COUNT; i++)
      pop->operators[i] = (lhd_operator){lhd_operator_default_masses_kg[i], 1.0};
    pop->n = LHD_OPERATOR_DEFAULT_COUNT;
  }
  if (!status && list.node) {
    status = lhd_yaml_expect_sequence(r, &list, &n);
    if (!status && (n == 0 || n > LHD_OPERATORS_MAX))
      status = lhd_yaml_error(r, &list, "operators: give 1 to %d operators, found %zu",
                              LHD_OPERATORS_MAX, n);
    if (!status && !(veh->seat_operator_mass_kg > 0))
      status = lhd_yaml_error(r, &list, "operators: vehicle %s does not say which operator mass "
                              "its seat body includes (seat: operator_mass_kg)", veh->name);
  }
  for (size_t i = 0; i < n && !status; i++) {
    lhd_operator *o = &pop->operators[i];
    o->weight = 1.0;
    status = lhd_yaml_item(r, &list, i, &item);
    if (!status) status = lhd_yaml_expect_mapping(r, &item, keys);
    if (!status) status = lhd_yaml_child(r, &item, "mass_kg", true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, &o->mass_kg);
    if (!status && !(o->mass_kg + veh->bodies[veh->seat_body].mass_kg -
                     veh->seat_operator_mass_kg > 0))
      status = lhd_yaml_error(r, &v, "an operator of %g kg leaves seat body '%s' without mass",
                              o->mass_kg, veh->bodies[veh->seat_body].name);
    if (!status) status = lhd_yaml_child(r, &item, "weight", false, &v);
    if (!status && v.node) status = lhd_yaml_positive(r, &v, &o->weight);
    pop->n = i + 1;
  }
  if (!status) status = lhd_yaml_child(r, root, "operator_objective", false, &v);
  if (!status && v.node) {
    char name[16];
    status = lhd_yaml_string(r, &v, name, sizeof name);
    if (!status && !strcmp(name, "weighted")) pop->objective = LHD_OPERATORS_WEIGHTED;
    else if (!status && strcmp(name, "worst"))
      status = lhd_yaml_error(r, &v, "operator_objective must be worst or weighted");
  }
  return status;
}

int lhd_study_file_load(const char *path, lhd_study *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  static const char *const keys[] = {"name", "description", "vehicle", "ensemble", "source",
                                     "design", "constraints", "objectives", "optimizer", "doe",
                                     "sensitivity", "retrofit", "simulation", "operators",
                                     "operator_objective", "calibration", "cycles",
                                     "time_domain", NULL};
  static const char *const ensemble_keys[] = {"scenarios", "road_model", NULL};
  static const char *const model_keys[] = {"n_min", "coherence", "coherence_cutoff", NULL};
  lhd_yaml_reader r;
  lhd_yaml_cursor root, v, ens, list;
  lhd_study st;
  memset(&st, 0, sizeof st);
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = lhd_yaml_expect_mapping(&r, &root, keys);
  if (!status) status = lhd_yaml_child(&r, &root, "name", true, &v);
  if (!status) status = parse_study_name(&r, &v, st.name, sizeof st.name);
  if (!status) status = lhd_yaml_child(&r, &root, "vehicle", true, &v);
  char *rel = NULL;
  if (!status) status = lhd_yaml_string_dup(&r, &v, &rel);
  if (!status && !rel[0])
    status = lhd_yaml_error(&r, &v, "vehicle: empty path (name the vehicle file)");
  if (!status) {
    char *dir = directory_of(path);
    size_t len = (dir ? strlen(dir) : 0) + strlen(rel) + 2;
    st.vehicle_path = dir ? malloc(len) : NULL;
    if (!st.vehicle_path) status = LHD_ENOMEM;
    else if (rel[0] == '/') snprintf(st.vehicle_path, len, "%s", rel);
    else snprintf(st.vehicle_path, len, "%s/%s", dir, rel);
    free(dir);
  }
  struct stat sb;
  if (!status && !stat(st.vehicle_path, &sb) && S_ISDIR(sb.st_mode))
    status = lhd_yaml_error(&r, &v, "vehicle file '%s' is a directory", st.vehicle_path);
  if (!status) {
    lhd_diag vmsg;
    int vs = lhd_vehicle_file_load(st.vehicle_path, &st.vehicle, &vmsg);
    if (vs == LHD_EIO)
      status = lhd_yaml_error(&r, &v, "cannot read vehicle file '%s'", st.vehicle_path);
    else if (vs) {
      if (diag) *diag = vmsg;
      status = vs;
    }
  }
  free(rel);
  lhd_road defaults; /* road-model defaults; its roughness is unused */
  lhd_road_iso8608('A', &defaults);
  if (!status) status = lhd_yaml_child(&r, &root, "ensemble", true, &ens);
  if (!status) status = lhd_yaml_expect_mapping(&r, &ens, ensemble_keys);
  if (!status) status = lhd_yaml_child(&r, &ens, "road_model", false, &v);
  if (!status && v.node) {
    status = lhd_yaml_expect_mapping(&r, &v, model_keys);
    if (!status) status = lhd_study_parse_road_model(&r, &v, &defaults);
  }
  size_t n = 0;
  if (!status) status = lhd_yaml_child(&r, &ens, "scenarios", true, &list);
  if (!status) status = lhd_yaml_expect_sequence(&r, &list, &n);
  if (!status && n == 0) status = lhd_yaml_error(&r, &list, "no scenarios");
  if (!status) {
    st.ensemble.scenarios = calloc(n, sizeof *st.ensemble.scenarios);
    st.road_labels = calloc(n, sizeof *st.road_labels);
    st.ensemble.n_scenarios = n;
    if (!st.ensemble.scenarios || !st.road_labels) status = LHD_ENOMEM;
  }
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(&r, &list, i, &item);
    if (!status)
      status = parse_scenario(&r, &item, &st.vehicle, &defaults, &st.ensemble.scenarios[i],
                              st.road_labels[i]);
    for (size_t j = 0; j < i && !status; j++)
      if (!strcmp(st.ensemble.scenarios[i].name, st.ensemble.scenarios[j].name)) {
        lhd_yaml_cursor name;
        lhd_yaml_child(&r, &item, "name", true, &name);
        status = lhd_yaml_error(&r, &name, "duplicate scenario name '%s'",
                            st.ensemble.scenarios[i].name);
      }
  }
  if (!status && st.vehicle.seat_body < 0)
    status =
        lhd_yaml_error(&r, &root, "vehicle %s names no seat point (key seat)", st.vehicle.name);
  if (!status) status = parse_operators(&r, &root, &st.vehicle, &st.ensemble.operators);
  if (status == LHD_ENOMEM)
    lhd_diag_set(diag, "%s: error: out of memory", path);
  if (status) lhd_study_free(&st);
  else *out = st;
  lhd_yaml_reader_close(&r);
  return status;
}
