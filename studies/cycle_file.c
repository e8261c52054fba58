/* cycle_file.c - the `cycles:` section of a study file (lhd_cycle_file.h). */
#include "lhd_cycle_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study_parsers_impl.h"
#include "yaml_reader_impl.h"

#define EXPLICIT_POSITIONS_MAX 100000

static void phase_free(lhd_cycle_phase *p) {
  for (size_t e = 0; p->events && e < p->n_events; e++) free(p->events[e].at_m);
  free(p->events);
  free(p->braking);
  free(p->bucket_entry);
}

void lhd_cycle_set_free(lhd_cycle_set *set) {
  if (!set) return;
  for (size_t c = 0; set->cycles && c < set->n_cycles; c++) {
    for (size_t i = 0; set->cycles[c].phases && i < set->cycles[c].n_phases; i++)
      phase_free(&set->cycles[c].phases[i]);
    free(set->cycles[c].phases);
  }
  free(set->cycles);
  memset(set, 0, sizeof *set);
}

const lhd_cycle *lhd_cycle_find(const lhd_cycle_set *set, const char *name) {
  for (size_t c = 0; set && name && c < set->n_cycles; c++)
    if (!strcmp(set->cycles[c].name, name)) return &set->cycles[c];
  return NULL;
}

/* The road-model defaults of the study (ensemble.road_model), as scenarios get them. */
static int road_defaults(lhd_yaml_reader *r, const lhd_yaml_cursor *root, lhd_road *defaults) {
  lhd_yaml_cursor ens, model;
  lhd_road_iso8608('A', defaults);
  int status = lhd_yaml_child(r, root, "ensemble", false, &ens);
  if (!status && ens.node) status = lhd_yaml_child(r, &ens, "road_model", false, &model);
  if (!status && ens.node && model.node) status = lhd_study_parse_road_model(r, &model, defaults);
  return status;
}

/* A trapezoid pulse {KEY: value, start, duration, rise}, its value within [lowest, highest]
 * (`what` names the bound in the message). */
static int parse_pulse(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                       double lowest, double highest, const char *what, double phase_s,
                       lhd_cycle_pulse *out) {
  const char *keys[] = {key, "start", "duration", "rise", "source", NULL};
  lhd_yaml_cursor v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, key, true, &v);
  if (!status) status = lhd_yaml_number(r, &v, &out->value);
  if (!status && !(out->value >= lowest && out->value <= highest))
    status = lhd_yaml_error(r, &v, "%s %g is outside %g .. %g (%s)", key, out->value, lowest,
                            highest, what);
  out->start_s = 0.0;
  out->rise_s = 0.0;
  if (!status) status = lhd_yaml_opt_nonnegative(r, c, "start", &out->start_s);
  if (!status && !(out->start_s < phase_s))
    status = lhd_yaml_error(r, c, "the pulse starts at %g s, not within the phase (%g s)",
                            out->start_s, phase_s);
  out->duration_s = phase_s - out->start_s; /* default: to the phase's end */
  if (!status) status = lhd_yaml_child(r, c, "duration", false, &v);
  if (!status && v.node) status = lhd_yaml_positive(r, &v, &out->duration_s);
  if (!status) status = lhd_yaml_opt_nonnegative(r, c, "rise", &out->rise_s);
  if (!status && !(out->rise_s <= 0.5 * out->duration_s))
    status = lhd_yaml_error(r, c, "rise %g s is longer than half the duration %g s", out->rise_s,
                            out->duration_s);
  if (!status && out->start_s + out->duration_s > phase_s * (1.0 + 1e-12))
    status = lhd_yaml_error(r, c, "the pulse ends at %g s, after the phase (%g s)",
                            out->start_s + out->duration_s, phase_s);
  return status;
}

static int parse_pulses(lhd_yaml_reader *r, const lhd_yaml_cursor *phase, const char *list_key,
                        const char *value_key, double lowest, double highest, const char *what,
                        double phase_s, lhd_cycle_pulse **out, size_t *n) {
  lhd_yaml_cursor list;
  int status = lhd_yaml_child(r, phase, list_key, false, &list);
  if (status || !list.node) return status;
  /* one pulse may be written without the list */
  size_t count = 1;
  bool single = lhd_yaml_is_mapping(&list);
  if (!single) status = lhd_yaml_expect_sequence(r, &list, &count);
  if (status) return status;
  *out = calloc(count ? count : 1, sizeof **out);
  if (!*out) return LHD_ENOMEM;
  *n = count;
  for (size_t i = 0; i < count && !status; i++) {
    lhd_yaml_cursor item = list;
    if (!single) status = lhd_yaml_item(r, &list, i, &item);
    if (!status)
      status = parse_pulse(r, &item, value_key, lowest, highest, what, phase_s, &(*out)[i]);
  }
  return status;
}

static int parse_events(lhd_yaml_reader *r, const lhd_yaml_cursor *phase, lhd_cycle_phase *p) {
  static const char *const keys[] = {"shape", "height", "length", "track", "at", "spacing",
                                     "source", NULL};
  static const char *const spacing_keys[] = {"distribution", "mean", NULL};
  lhd_yaml_cursor list;
  int status = lhd_yaml_child(r, phase, "events", false, &list);
  if (status || !list.node) return status;
  size_t count = 0;
  if ((status = lhd_yaml_expect_sequence(r, &list, &count))) return status;
  p->events = calloc(count ? count : 1, sizeof *p->events);
  if (!p->events) return LHD_ENOMEM;
  p->n_events = count;
  for (size_t i = 0; i < count && !status; i++) {
    lhd_cycle_events *e = &p->events[i];
    lhd_yaml_cursor item, v, at, sp;
    char text[32];
    status = lhd_yaml_item(r, &list, i, &item);
    if (!status) status = lhd_yaml_expect_mapping(r, &item, keys);
    if (!status) status = lhd_yaml_child(r, &item, "shape", true, &v);
    if (!status) status = lhd_yaml_string(r, &v, text, sizeof text);
    if (!status) {
      if (!strcmp(text, "half_sine")) e->shape = LHD_OBSTACLE_HALF_SINE;
      else if (!strcmp(text, "ramp")) e->shape = LHD_OBSTACLE_RAMP;
      else status = lhd_yaml_error(r, &v, "shape must be half_sine or ramp, not '%s'", text);
    }
    if (!status) status = lhd_yaml_child(r, &item, "height", true, &v);
    if (!status) status = lhd_yaml_number(r, &v, &e->height_m);
    if (!status && (e->height_m == 0.0 || fabs(e->height_m) > 2.0))
      status = lhd_yaml_error(r, &v, "height must be non-zero and within +-2 m, found %g",
                              e->height_m);
    if (!status) status = lhd_yaml_child(r, &item, "length", true, &v);
    if (!status) status = lhd_yaml_positive(r, &v, &e->length_m);
    e->track = LHD_OBSTACLE_BOTH;
    if (!status) status = lhd_yaml_child(r, &item, "track", false, &v);
    if (!status && v.node) {
      status = lhd_yaml_string(r, &v, text, sizeof text);
      if (!status && !strcmp(text, "left")) e->track = LHD_OBSTACLE_LEFT;
      else if (!status && !strcmp(text, "right")) e->track = LHD_OBSTACLE_RIGHT;
      else if (!status && strcmp(text, "both"))
        status = lhd_yaml_error(r, &v, "track must be both, left or right, not '%s'", text);
    }
    if (!status) status = lhd_yaml_child(r, &item, "at", false, &at);
    if (!status) status = lhd_yaml_child(r, &item, "spacing", false, &sp);
    if (!status && !!at.node == !!sp.node)
      status = lhd_yaml_error(r, &item, "give exactly one of 'at' (positions, m) and 'spacing'");
    if (!status && at.node) {
      size_t n = 0;
      status = lhd_yaml_expect_sequence(r, &at, &n);
      if (!status && n > EXPLICIT_POSITIONS_MAX)
        status = lhd_yaml_error(r, &at, "more than %d positions", EXPLICIT_POSITIONS_MAX);
      if (!status && !(e->at_m = calloc(n ? n : 1, sizeof *e->at_m))) status = LHD_ENOMEM;
      e->n_at = n;
      const double path_m = p->speed_m_s * p->duration_s;
      for (size_t k = 0; k < n && !status; k++) {
        status = lhd_yaml_item(r, &at, k, &v);
        if (!status) status = lhd_yaml_nonnegative(r, &v, &e->at_m[k]);
        if (!status && e->at_m[k] + e->length_m > path_m)
          status = lhd_yaml_error(r, &v, "the obstacle at %g m ends after the phase's %g m of "
                                  "path (speed x duration)", e->at_m[k], path_m);
      }
    }
    if (!status && sp.node) {
      e->spaced = true;
      status = lhd_yaml_expect_mapping(r, &sp, spacing_keys);
      if (!status) status = lhd_yaml_child(r, &sp, "distribution", true, &v);
      if (!status) status = lhd_yaml_string(r, &v, text, sizeof text);
      if (!status) {
        if (!strcmp(text, "fixed")) e->spacing = LHD_SPACING_FIXED;
        else if (!strcmp(text, "uniform")) e->spacing = LHD_SPACING_UNIFORM;
        else if (!strcmp(text, "exponential")) e->spacing = LHD_SPACING_EXPONENTIAL;
        else
          status = lhd_yaml_error(r, &v, "distribution must be fixed, uniform or exponential, "
                                  "not '%s'", text);
      }
      if (!status) status = lhd_yaml_child(r, &sp, "mean", true, &v);
      if (!status) status = lhd_yaml_positive(r, &v, &e->mean_m);
      if (!status && e->mean_m < e->length_m)
        status = lhd_yaml_error(r, &v, "mean spacing %g m is shorter than the obstacle (%g m)",
                                e->mean_m, e->length_m);
      if (!status && p->speed_m_s * p->duration_s / e->mean_m > 0.5 * LHD_ROAD_EVENTS_MAX)
        status = lhd_yaml_error(r, &v, "mean spacing %g m places about %.3g obstacles on the "
                                "phase's path, more than %u", e->mean_m,
                                p->speed_m_s * p->duration_s / e->mean_m,
                                LHD_ROAD_EVENTS_MAX / 2);
    }
  }
  if (!status && count && p->speed_m_s == 0.0)
    status = lhd_yaml_error(r, &list, "a standing phase (speed_kmh 0) passes no road events");
  return status;
}

static int parse_phase(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_study *study,
                       const lhd_road *defaults, lhd_cycle_phase *p) {
  static const char *const keys[] = {"name",    "duration",         "load_case", "speed_kmh",
                                     "road",    "operating_forces", "events",    "braking",
                                     "bucket_entry", "bucket",      "source",    NULL};
  const lhd_vehicle *veh = &study->vehicle;
  lhd_yaml_cursor v;
  char lc[LHD_NAME_MAX];
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, p->name, sizeof p->name);
  if (!status) status = lhd_yaml_child(r, c, "duration", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &p->duration_s);
  if (!status && p->duration_s > 86400.0)
    status = lhd_yaml_error(r, &v, "a phase longer than a day (%g s)", p->duration_s);
  if (!status) status = lhd_yaml_child(r, c, "load_case", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, lc, sizeof lc);
  if (!status) {
    int idx = lhd_vehicle_load_case_index(veh, lc);
    if (idx < 0) status = lhd_yaml_error(r, &v, "vehicle %s has no load case '%s'", veh->name, lc);
    else p->load_case = (size_t)idx;
  }
  double kmh = 0.0;
  if (!status) status = lhd_yaml_child(r, c, "speed_kmh", true, &v);
  if (!status) status = lhd_yaml_nonnegative(r, &v, &kmh);
  if (!status && kmh > LHD_CYCLE_SPEED_MAX_KMH)
    status = lhd_yaml_error(r, &v, "speed_kmh %g is above %g km/h (is it in m/s, or mistyped?)",
                            kmh, LHD_CYCLE_SPEED_MAX_KMH);
  p->speed_m_s = kmh / 3.6;
  if (!status) status = lhd_yaml_child(r, c, "road", false, &v);
  if (!status && v.node) {
    p->has_road = true;
    status = lhd_study_parse_road(r, &v, defaults, &p->road, p->road_label);
  }
  if (!status) status = lhd_study_parse_force_scales(r, c, veh, p->force_scale);
  if (!status) status = parse_events(r, c, p);
  /* plausibility: no tyre grips a rock floor with more than its load (friction coefficient
   * below 1), so neither a deceleration nor a pile's resistance beyond 1 g of the heaviest load
   * case is a machine's */
  double heaviest_kg = 0.0;
  for (size_t l = 0; l < veh->n_load_cases; l++)
    heaviest_kg = fmax(heaviest_kg, veh->load_cases[l].payload_mass_kg);
  for (size_t b = 0; b < veh->n_bodies; b++) heaviest_kg += veh->bodies[b].mass_kg;
  const double g = veh->gravity_m_per_s2;
  if (!status)
    status = parse_pulses(r, c, "braking", "deceleration", -g, g, "m/s^2, at most 1 g either way",
                          p->duration_s, &p->braking, &p->n_braking);
  if (!status)
    status = parse_pulses(r, c, "bucket_entry", "force", 0.0, heaviest_kg * g,
                          "N, rearward on the bucket and at most the loaded machine's weight",
                          p->duration_s, &p->bucket_entry, &p->n_bucket_entry);
  if (!status) status = lhd_yaml_child(r, c, "bucket", false, &v);
  if (!status && v.node) {
    p->bucket_spec.bucket.body = -1;
    status = lhd_simulation_parse_bucket(r, &v, veh, &p->bucket_spec);
    p->has_bucket = p->bucket_spec.bucket.passes > 0;
    const lhd_simulate_bucket *b = &p->bucket_spec.bucket;
    if (!status && p->has_bucket &&
        b->first_s + (double)(b->passes - 1) * b->interval_s + b->contact_time_s > p->duration_s)
      status = lhd_yaml_error(r, &v, "the last bucket pass ends after the phase (%g s)",
                              p->duration_s);
  }
  return status;
}

/* Roads of one cycle share one spatial profile: they may differ in roughness only. */
static bool same_shape(const lhd_road *a, const lhd_road *b) {
  return a->waviness == b->waviness && a->n_min_cycles_per_m == b->n_min_cycles_per_m &&
         a->coherence == b->coherence && a->n_c_cycles_per_m == b->n_c_cycles_per_m;
}

static int parse_cycle(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_study *study,
                       const lhd_road *defaults, lhd_cycle *cy) {
  static const char *const keys[] = {"name", "hours", "road", "phases", "source", NULL};
  lhd_yaml_cursor v, list;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "name", true, &v);
  if (!status) status = lhd_yaml_string(r, &v, cy->name, sizeof cy->name);
  for (size_t s = 0; !status && s < study->ensemble.n_scenarios; s++)
    if (!strcmp(study->ensemble.scenarios[s].name, cy->name))
      status = lhd_yaml_error(r, &v, "cycle name '%s' is also a scenario's", cy->name);
  if (!status) status = lhd_yaml_child(r, c, "hours", true, &v);
  if (!status) status = lhd_yaml_positive(r, &v, &cy->hours);
  if (!status && cy->hours > 24.0) status = lhd_yaml_error(r, &v, "more than 24 hours a day");
  if (!status) status = lhd_yaml_child(r, c, "road", false, &v);
  if (!status && v.node) {
    cy->has_road = true;
    status = lhd_study_parse_road(r, &v, defaults, &cy->road, cy->road_label);
  }
  size_t n = 0;
  if (!status) status = lhd_yaml_child(r, c, "phases", true, &list);
  if (!status) status = lhd_yaml_expect_sequence(r, &list, &n);
  if (!status && n == 0) status = lhd_yaml_error(r, &list, "no phases");
  if (!status && !(cy->phases = calloc(n, sizeof *cy->phases))) status = LHD_ENOMEM;
  if (!status) cy->n_phases = n;
  const lhd_road *first = cy->has_road ? &cy->road : NULL;
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item;
    lhd_cycle_phase *p = &cy->phases[i];
    status = lhd_yaml_item(r, &list, i, &item);
    if (!status) status = parse_phase(r, &item, study, defaults, p);
    for (size_t j = 0; j < i && !status; j++)
      if (!strcmp(p->name, cy->phases[j].name)) {
        lhd_yaml_child(r, &item, "name", true, &v);
        status = lhd_yaml_error(r, &v, "duplicate phase name '%s'", p->name);
      }
    if (!status && p->speed_m_s > 0.0 && !p->has_road && !cy->has_road)
      status = lhd_yaml_error(r, &item, "phase %s moves but neither it nor the cycle gives a "
                              "road", p->name);
    if (!status && p->has_road) {
      if (!first) first = &p->road;
      else if (!same_shape(first, &p->road)) {
        lhd_yaml_child(r, &item, "road", true, &v);
        status = lhd_yaml_error(r, &v, "the roads of a cycle share one profile and may differ "
                                "in roughness only (waviness, n_min and coherence as the "
                                "cycle's first road)");
      }
    }
  }
  return status;
}

int lhd_cycle_file_load(const char *path, const lhd_study *study, lhd_cycle_set *out,
                        lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!path || !study || !out) return LHD_EINVAL;
  lhd_yaml_reader r;
  lhd_yaml_cursor root, list;
  lhd_cycle_set set;
  memset(&set, 0, sizeof set);
  lhd_road defaults;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (!status) status = road_defaults(&r, &root, &defaults);
  if (!status) status = lhd_yaml_child(&r, &root, "cycles", false, &list);
  size_t n = 0;
  if (!status && list.node) status = lhd_yaml_expect_sequence(&r, &list, &n);
  if (!status && n && !(set.cycles = calloc(n, sizeof *set.cycles))) status = LHD_ENOMEM;
  if (!status) set.n_cycles = n;
  for (size_t i = 0; i < n && !status; i++) {
    lhd_yaml_cursor item, v;
    status = lhd_yaml_item(&r, &list, i, &item);
    if (!status) status = parse_cycle(&r, &item, study, &defaults, &set.cycles[i]);
    for (size_t j = 0; j < i && !status; j++)
      if (!strcmp(set.cycles[i].name, set.cycles[j].name)) {
        lhd_yaml_child(&r, &item, "name", true, &v);
        status = lhd_yaml_error(&r, &v, "duplicate cycle name '%s'", set.cycles[i].name);
      }
  }
  lhd_yaml_reader_close(&r);
  if (status) {
    if (status == LHD_ENOMEM) lhd_diag_set(diag, "%s: error: out of memory", path);
    lhd_cycle_set_free(&set);
    return status;
  }
  *out = set;
  return LHD_OK;
}
