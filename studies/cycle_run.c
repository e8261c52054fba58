/* cycle_run.c - a whole working cycle in the time domain (lhd_cycle_run.h). */
#include "lhd_cycle_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_model.h"
#include "lhd_road_events.h"

bool lhd_cycle_run_has_bucket(const lhd_cycle *cy) {
  for (size_t i = 0; cy && i < cy->n_phases; i++)
    if (cy->phases[i].has_bucket) return true;
  return false;
}

void lhd_cycle_run_result_free(lhd_cycle_run_result *res) {
  if (!res) return;
  free(res->phases);
  memset(res, 0, sizeof *res);
}

/* The state shared by the callbacks of one phase. */
typedef struct {
  const lhd_path_road *road;
  double x0_m, speed_m_s;      /* the phase's path start and speed */
  double t0_s;                 /* the phase's start on the cycle clock */
  size_t delivered;            /* samples of the cycle handed to the sink so far */
  double rate_hz;              /* output rate: sample k of the cycle is at k / rate */
  size_t phase;
  lhd_wbv_axis *axes[LHD_WBV_AXES];
  lhd_iso2631_5_z *dose;
  int feed_status;
  lhd_cycle_sample_fn sink;
  void *sink_user;
  const lhd_run_control *control;
  double cycle_s;              /* total duration, for the progress */
} cycle_state;

static int road_input(double t, double *u, double *ud, void *user) {
  cycle_state *cs = user;
  lhd_path_road_eval(cs->road, cs->x0_m + cs->speed_m_s * t, cs->speed_m_s, u, ud);
  return 0;
}

static int on_sample(const lhd_simulate_sample *s, void *user) {
  cycle_state *cs = user;
  if (cs->control && cs->control->stop && *cs->control->stop) return 1;
  for (int a = 0; a < LHD_WBV_AXES && !cs->feed_status; a++)
    cs->feed_status = lhd_wbv_axis_feed(cs->axes[a], &s->acc_m_s2[a], 1);
  if (!cs->feed_status) cs->feed_status = lhd_iso2631_5_z_feed(cs->dose, &s->acc_m_s2[2], 1);
  if (cs->feed_status) return 1;
  if (!cs->sink) return 0;
  lhd_simulate_sample g = *s;
  g.t_s = (double)cs->delivered++ / cs->rate_hz; /* exact, unlike phase start + phase time */
  return cs->sink(cs->phase, &g, cs->sink_user);
}

static void on_progress(double t, double duration, void *user) {
  (void)duration;
  cycle_state *cs = user;
  if (!cs->control || !cs->control->progress) return;
  char message[96];
  double now = cs->t0_s + t;
  snprintf(message, sizeof message, "phase %zu: %.1f / %.1f s (%3.0f %%)", cs->phase + 1, now,
           cs->cycle_s, 100.0 * now / cs->cycle_s);
  cs->control->progress(cs->control->progress_user, message);
}

/* Samples of a phase: its duration rounded to whole output intervals (at least one). */
static size_t phase_samples(double duration_s, double rate) {
  double k = round(duration_s * rate);
  return k < 1.0 ? 1 : (size_t)k;
}

/* Static vertical loads of the model's contacts and their sum. */
static double static_loads(const lhd_model *m, double *fz) {
  double sum = 0.0;
  for (size_t p = 0; p < m->n_contacts; p++) {
    fz[p] = m->static_force[(size_t)m->contact_connection[p] * 6 + LHD_DOF_Z];
    sum += fz[p];
  }
  return sum;
}

/* Horizontal forces at the road contacts summing to total_N along +x, shared by static load. */
static void contact_pulses(const lhd_vehicle *veh, const lhd_model *m, double total_N,
                           const lhd_cycle_pulse *in, lhd_simulate_pulse *out, size_t *n) {
  double fz[LHD_MODEL_ROAD_CONTACTS_MAX], sum = static_loads(m, fz);
  for (size_t p = 0; p < m->n_contacts && sum > 0.0; p++) {
    const lhd_connection *c = &veh->connections[m->contact_connection[p]];
    lhd_simulate_pulse *pl = &out[(*n)++];
    memset(pl, 0, sizeof *pl);
    pl->body = c->body_a;
    memcpy(pl->point_m, c->point_b_m, sizeof pl->point_m);
    pl->direction[0] = 1.0;
    pl->peak = total_N * fz[p] / sum;
    pl->start_s = in->start_s;
    pl->duration_s = in->duration_s;
    pl->rise_s = in->rise_s;
  }
}

static double total_mass(const lhd_model *m) {
  double sum = 0.0;
  for (size_t b = 0; b < m->n_bodies; b++) sum += m->bodies[b].mass_kg;
  return sum;
}

/* Where a bucket entry force acts: the phase's bucket point if given, else that of the
 * payload the bucket impacts default to (lhd_simulation_file_bucket). */
static int bucket_point(const lhd_vehicle *veh, const lhd_cycle_phase *p, int *body,
                        double point[3], lhd_diag *diag) {
  lhd_simulation_spec sp = p->bucket_spec;
  sp.has_bucket = true;
  if (!p->has_bucket) { /* a point still counts if given; the impacts' mass does not matter */
    sp.bucket_mass_given = true;
    sp.bucket.mass_kg = 1.0;
    sp.bucket.passes = 1;
  }
  lhd_simulate_bucket b;
  int rc = lhd_simulation_file_bucket(&sp, veh, p->load_case, &b, diag);
  if (rc) return rc;
  *body = b.body;
  memcpy(point, b.point_m, 3 * sizeof *point);
  return LHD_OK;
}

static int part_combine(const lhd_cycle_part *parts, size_t n, lhd_cycle_part *out) {
  memset(out, 0, sizeof *out);
  out->min_tyre_load_N = NAN;
  for (size_t i = 0; i < n; i++) {
    const lhd_cycle_part *p = &parts[i];
    out->duration_s += p->duration_s;
    out->samples += p->samples;
    out->distance_m += p->distance_m;
    out->end_stop_impacts += p->end_stop_impacts;
    out->max_stop_force_N = fmax(out->max_stop_force_N, p->max_stop_force_N);
    out->max_travel_m = fmax(out->max_travel_m, p->max_travel_m);
    if (!(p->min_tyre_load_N >= out->min_tyre_load_N)) out->min_tyre_load_N = p->min_tyre_load_N;
    out->lift_offs += p->lift_offs;
    out->obstacles += p->obstacles;
    out->peaks += p->peaks;
    out->sum_peak6 += p->sum_peak6;
    out->steps += p->steps;
    out->rhs_evals += p->rhs_evals;
  }
  out->speed_m_s = out->distance_m / out->duration_s;
  out->dz_m_s2 = LHD_ISO2631_5_DOSE_FACTOR * pow(out->sum_peak6, 1.0 / 6.0);
  lhd_wbv_axis_metrics *m = malloc(n * sizeof *m);
  if (!m) return LHD_ENOMEM;
  int rc = LHD_OK;
  for (int a = 0; a < LHD_WBV_AXES && !rc; a++) {
    for (size_t i = 0; i < n; i++) m[i] = parts[i].axis[a];
    rc = lhd_wbv_axis_metrics_combine(m, n, &out->axis[a]);
  }
  free(m);
  return rc;
}

int lhd_cycle_run(const lhd_study *study, const lhd_simulation_spec *spec, const lhd_cycle *cy,
                  const lhd_cycle_run_options *opt, const lhd_run_control *control,
                  lhd_cycle_sample_fn sink, void *sink_user, lhd_cycle_run_result *res,
                  lhd_diag *diag) {
  if (res) memset(res, 0, sizeof *res);
  if (!study || !spec || !cy || !opt || !res || !cy->n_phases) {
    lhd_diag_set(diag, "invalid arguments");
    return LHD_EINVAL;
  }
  const lhd_vehicle *veh = &study->vehicle;
  double rate = spec->rate_hz > 0.0 ? spec->rate_hz : LHD_SIMULATE_RATE_DEFAULT;
  uint64_t seed = opt->override_seed ? opt->seed : spec->seed;
  lhd_iso2631_5_person person = opt->person;
  if (person.years == 0) person = (lhd_iso2631_5_person)LHD_ISO2631_5_PERSON_DEFAULT;
  res->rate_hz = rate;
  res->seed = seed;
  res->has_bucket = lhd_cycle_run_has_bucket(cy);
  res->n_phases = cy->n_phases;
  res->phases = calloc(cy->n_phases, sizeof *res->phases);
  cycle_state cs;
  memset(&cs, 0, sizeof cs);
  cs.rate_hz = rate;
  lhd_model model0, model;
  memset(&model0, 0, sizeof model0);
  memset(&model, 0, sizeof model);
  lhd_profile *profile = NULL;
  lhd_path_road *road = NULL;
  lhd_road_obstacle *obs = NULL;
  lhd_road_segment *seg = calloc(cy->n_phases, sizeof *seg);
  double *state = NULL, *kinks = NULL;
  lhd_simulate *sim = NULL;
  lhd_simulate_pulse *pulses = NULL;
  size_t n_obs = 0, *phase_obs = calloc(cy->n_phases, sizeof *phase_obs);
  int rc = LHD_ENOMEM;
  if (!res->phases || !seg || !phase_obs) goto fail;
  lhd_diag why = {0};
  /* the first phase's model fixes the DOFs and the contacts */
  if ((rc = lhd_model_assemble(veh, cy->phases[0].load_case, &model0, &why))) {
    lhd_diag_set(diag, "%s, load case %s: %s (%s)", veh->name,
                 veh->load_cases[cy->phases[0].load_case].name, why.text, lhd_strerror(rc));
    goto fail;
  }
  /* path layout, reference speed, roughness factors, obstacles */
  double x = 0.0, t_total = 0.0, v_ref = INFINITY, v_first = 0.0, min_len = INFINITY;
  const lhd_road *ref = cy->has_road ? &cy->road : NULL;
  for (size_t i = 0; i < cy->n_phases; i++) {
    const lhd_cycle_phase *p = &cy->phases[i];
    if (!ref && p->has_road) ref = &p->road;
    if (p->speed_m_s > 0.0) v_ref = fmin(v_ref, p->speed_m_s);
    if (i == 0) v_first = p->speed_m_s;
    double T = (double)phase_samples(p->duration_s, rate) / rate;
    res->phases[i].start_s = t_total;
    res->phases[i].duration_s = T;
    res->phases[i].speed_m_s = p->speed_m_s;
    res->phases[i].distance_m = p->speed_m_s * T;
    seg[i].x_begin_m = x;
    x += p->speed_m_s * T;
    t_total += T;
    for (size_t e = 0; e < p->n_events; e++) {
      const lhd_cycle_events *ev = &p->events[e];
      double *at = NULL;
      size_t n = 0;
      if (ev->spaced) {
        rc = lhd_road_spacing_place(ev->spacing, ev->mean_m, res->phases[i].distance_m,
                                    ev->length_m, seed, (uint64_t)(1000 * i + e), &at, &n);
        if (rc) {
          lhd_diag_set(diag, "cycle %s, phase %s: cannot place the road events (%s)", cy->name,
                       p->name, lhd_strerror_name(rc));
          goto fail;
        }
      }
      size_t add = ev->spaced ? n : ev->n_at;
      lhd_road_obstacle *grown = realloc(obs, (n_obs + add + 1) * sizeof *obs);
      if (!grown) {
        free(at);
        rc = LHD_ENOMEM;
        goto fail;
      }
      obs = grown;
      for (size_t k = 0; k < add; k++) {
        lhd_road_obstacle *o = &obs[n_obs++];
        o->shape = ev->shape;
        o->height_m = ev->height_m;
        o->length_m = ev->length_m;
        o->track = ev->track;
        o->x_m = seg[i].x_begin_m + (ev->spaced ? at[k] : ev->at_m[k]);
      }
      phase_obs[i] += add;
      res->phases[i].obstacles += add;
      min_len = fmin(min_len, ev->length_m);
      free(at);
    }
  }
  for (size_t i = 0; i < cy->n_phases; i++) {
    const lhd_road *r = cy->phases[i].has_road ? &cy->phases[i].road : ref;
    seg[i].scale = r && ref ? sqrt(r->gd_n0_m3 / ref->gd_n0_m3) : 0.0;
  }
  res->reference_speed_m_s = isfinite(v_ref) ? v_ref : 0.0;
  if (model0.n_contacts > 0) {
    if (isfinite(v_ref) && ref) {
      double W = spec->warmup_s;
      lhd_profile_config pc = {.speed_m_s = v_ref,
                               .t_begin_s = -W * v_first / v_ref,
                               .t_end_s = x / v_ref,
                               .f_max_hz = spec->road_f_max_hz,
                               .points_per_wavelength = spec->road_points_per_wavelength,
                               .seed = seed,
                               .amplitudes = spec->road_amplitudes};
      if (!(pc.t_end_s > pc.t_begin_s)) pc.t_end_s = pc.t_begin_s + 1.0 / v_ref;
      if ((rc = lhd_profile_create(ref, veh, &model0, &pc, &profile))) {
        lhd_diag_set(diag, "cannot synthesize the road profile: %s%s", lhd_strerror(rc),
                     rc == LHD_ERANGE ? " (shorten the cycle or lower simulation.road.f_max)"
                                      : "");
        goto fail;
      }
      lhd_profile_get_info(profile, &res->road);
      res->has_road = true;
    }
    if ((rc = lhd_path_road_create(profile, veh, &model0, seg, cy->n_phases, obs, n_obs,
                                   &road))) {
      lhd_diag_set(diag, "cycle %s: bad road events (%s)", cy->name, lhd_strerror_name(rc));
      goto fail;
    }
  }
  size_t n = model0.n, N = 2 * n + model0.n_series;
  rc = LHD_ENOMEM;
  state = calloc(N, sizeof *state);
  size_t max_pulses = 1;
  for (size_t i = 0; i < cy->n_phases; i++) {
    size_t need = (cy->phases[i].n_braking + cy->phases[i].n_bucket_entry) *
                  (1 + model0.n_contacts);
    if (need > max_pulses) max_pulses = need;
  }
  pulses = calloc(max_pulses, sizeof *pulses);
  if (!state || !pulses) goto fail;
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    lhd_wbv_axis_config wc = {(enum lhd_weighting)lhd_wbv_health_weighting[a], true, rate, 1.0};
    if ((rc = lhd_wbv_axis_create(&wc, &cs.axes[a]))) goto fail;
  }
  if ((rc = lhd_iso2631_5_z_create(rate, false, &cs.dose))) {
    lhd_diag_set(diag, "ISO 2631-5: output rate %g Hz: %s (at least %g Hz)", rate,
                 lhd_strerror(rc), LHD_ISO2631_5_MIN_RATE_HZ);
    goto fail;
  }
  cs.road = road;
  cs.sink = sink;
  cs.sink_user = sink_user;
  cs.control = control;
  cs.cycle_s = t_total;
  double prev_sum6 = 0.0;
  size_t prev_peaks = 0;
  for (size_t i = 0; i < cy->n_phases; i++) {
    const lhd_cycle_phase *p = &cy->phases[i];
    lhd_cycle_part *part = &res->phases[i];
    lhd_model_free(&model);
    if ((rc = lhd_model_assemble(veh, p->load_case, &model, &why))) {
      lhd_diag_set(diag, "%s, load case %s: %s (%s)", veh->name,
                   veh->load_cases[p->load_case].name, why.text, lhd_strerror(rc));
      goto fail;
    }
    if (model.n != model0.n || model.n_series != model0.n_series ||
        model.n_contacts != model0.n_contacts) {
      rc = LHD_EINVAL;
      lhd_diag_set(diag, "cycle %s, phase %s: load case %s has other DOFs than the first phase's",
                   cy->name, p->name, veh->load_cases[p->load_case].name);
      goto fail;
    }
    /* pulses: braking (frame + contacts), bucket entry (bucket + contacts) */
    size_t np = 0;
    double mass = total_mass(&model);
    for (size_t k = 0; k < p->n_braking; k++) {
      const lhd_cycle_pulse *b = &p->braking[k];
      lhd_simulate_pulse *f = &pulses[np++];
      memset(f, 0, sizeof *f);
      f->body = LHD_SIMULATE_FRAME;
      f->direction[0] = 1.0;
      f->peak = -b->value;
      f->start_s = b->start_s;
      f->duration_s = b->duration_s;
      f->rise_s = b->rise_s;
      contact_pulses(veh, &model, -mass * b->value, b, pulses, &np);
    }
    for (size_t k = 0; k < p->n_bucket_entry; k++) {
      const lhd_cycle_pulse *b = &p->bucket_entry[k];
      lhd_simulate_pulse *f = &pulses[np++];
      memset(f, 0, sizeof *f);
      if ((rc = bucket_point(veh, p, &f->body, f->point_m, &why))) {
        lhd_diag_set(diag, "cycle %s, phase %s: bucket_entry: %s", cy->name, p->name, why.text);
        rc = LHD_EPARSE;
        goto fail;
      }
      f->direction[0] = -1.0;
      f->peak = b->value;
      f->start_s = b->start_s;
      f->duration_s = b->duration_s;
      f->rise_s = b->rise_s;
      contact_pulses(veh, &model, b->value, b, pulses, &np);
    }
    lhd_simulate_bucket bucket;
    if (p->has_bucket &&
        (rc = lhd_simulation_file_bucket(&p->bucket_spec, veh, p->load_case, &bucket, &why))) {
      lhd_diag_set(diag, "%s: error: cycle %s, phase %s: %s",
                   opt->study_path ? opt->study_path : "study", cy->name, p->name, why.text);
      rc = LHD_EPARSE;
      goto fail;
    }
    size_t K = phase_samples(p->duration_s, rate);
    double T = (double)K / rate, W = i == 0 ? spec->warmup_s : 0.0, v = p->speed_m_s;
    cs.x0_m = seg[i].x_begin_m;
    cs.speed_m_s = v;
    cs.t0_s = part->start_s;
    cs.phase = i;
    size_t n_kinks = 0;
    free(kinks);
    kinks = NULL;
    if (road && v > 0.0) {
      if ((rc = lhd_path_road_kinks(road, cs.x0_m - v * W, cs.x0_m + v * T, &kinks, &n_kinks)))
        goto fail;
      for (size_t k = 0; k < n_kinks; k++) kinks[k] = (kinks[k] - cs.x0_m) / v;
    }
    lhd_simulate_config c;
    memset(&c, 0, sizeof c);
    c.duration_s = T;
    c.rate_hz = rate;
    c.warmup_s = W;
    c.road = road ? road_input : NULL;
    c.road_user = &cs;
    double f_max = spec->road_f_max_hz > 0.0 ? spec->road_f_max_hz : LHD_PROFILE_F_MAX_DEFAULT;
    /* maximum step: the shortest wavelength's passage, an obstacle's passage / 8 */
    c.max_step_s = spec->max_step_s > 0.0                ? spec->max_step_s
                   : res->has_road && v > 0.0            ? 1.0 / (res->road.n_max_cycles_per_m * v)
                                                         : 1.0 / f_max;
    if (v > 0.0 && phase_obs[i] && isfinite(min_len))
      c.max_step_s = fmin(c.max_step_s, min_len / (8.0 * v));
    c.end_stops = spec->end_stops;
    c.n_end_stops = spec->n_end_stops;
    c.friction = spec->friction;
    c.n_friction = spec->n_friction;
    c.bucket = p->has_bucket ? &bucket : NULL;
    c.tyre_lift_off = spec->tyre_lift_off;
    c.speed_m_s = v;
    c.standing = v == 0.0;
    c.operating_forces = true;
    c.force_seed = seed;
    c.force_period_s = t_total; /* one record over the cycle, read on the cycle's clock */
    c.force_offset_s = part->start_s;
    c.force_scale = p->force_scale;
    c.rtol = spec->rtol;
    c.atol = spec->atol;
    c.q0 = i ? state : NULL;
    c.qdot0 = i ? state + n : NULL;
    c.s0 = i ? state + 2 * n : NULL;
    c.end_state = i + 1 < cy->n_phases ? state : NULL;
    c.pulses = pulses;
    c.n_pulses = np;
    c.breakpoints_s = kinks;
    c.n_breakpoints = n_kinks;
    c.on_sample = on_sample;
    c.sample_user = &cs;
    c.on_progress = on_progress;
    c.progress_user = &cs;
    lhd_simulate_destroy(sim);
    sim = NULL;
    if ((rc = lhd_simulate_create(veh, &model, &c, &sim, &why))) {
      lhd_diag_set(diag, "cycle %s, phase %s: %s (%s)", cy->name, p->name,
                   lhd_diag_text(&why, rc), lhd_strerror_name(rc));
      goto fail;
    }
    lhd_simulate_result sr;
    memset(&sr, 0, sizeof sr);
    rc = lhd_simulate_run(sim, &sr);
    if (!rc && cs.feed_status) rc = cs.feed_status;
    if (rc) {
      lhd_diag_set(diag, "cycle %s, phase %s: %s (%s)", cy->name, p->name,
                   cs.feed_status ? "a seat sample is not finite" : lhd_diag_text(&sr.diag, rc),
                   lhd_strerror_name(rc));
      goto fail;
    }
    part->samples = sr.samples;
    for (int a = 0; a < LHD_WBV_AXES; a++) {
      if ((rc = lhd_wbv_axis_metrics_get(cs.axes[a], &part->axis[a]))) goto fail;
      lhd_wbv_axis_restart_metrics(cs.axes[a]);
    }
    lhd_iso2631_5_dose dose;
    if ((rc = lhd_iso2631_5_z_dose(cs.dose, &dose))) goto fail;
    part->sum_peak6 = fmax(0.0, dose.sum_peak6 - prev_sum6);
    part->peaks = dose.peaks - prev_peaks;
    part->dz_m_s2 = LHD_ISO2631_5_DOSE_FACTOR * pow(part->sum_peak6, 1.0 / 6.0);
    prev_sum6 = dose.sum_peak6;
    prev_peaks = dose.peaks;
    part->end_stop_impacts = sr.end_stop_impacts;
    part->max_stop_force_N = sr.max_stop_force_N;
    part->max_travel_m = sr.max_travel_m;
    part->min_tyre_load_N = sr.min_tyre_load_N;
    part->lift_offs = sr.lift_offs;
    part->steps = sr.steps;
    part->rhs_evals = sr.rhs_evals;
  }
  if ((rc = part_combine(res->phases, cy->n_phases, &res->cycle))) goto fail;
  /* daily values */
  double td = cy->hours * 3600.0, Tc = res->cycle.duration_s;
  double aw[LHD_WBV_AXES];
  lhd_wbv_phase day;
  day.duration_s = td;
  day.measured_s = Tc;
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    aw[a] = day.aw_m_s2[a] = res->cycle.axis[a].weighted_rms_m_s2;
    day.vdv_m_s175[a] = res->cycle.axis[a].vdv_m_s175;
  }
  res->vector_sum_m_s2 = lhd_wbv_vector_sum(aw, lhd_wbv_health_k);
  if ((rc = lhd_wbv_exposure_compute(&day, 1, lhd_wbv_health_k, &res->exposure))) {
    lhd_diag_set(diag, "exposure: %s", lhd_strerror(rc));
    goto fail;
  }
  lhd_iso2631_5_task task = {res->cycle.dz_m_s2, Tc, td};
  double dzd = NAN;
  if ((rc = lhd_iso2631_5_daily_dose(&task, 1, &dzd)) ||
      (rc = lhd_iso2631_5_assess(dzd, &person, &res->iso2631_5))) {
    lhd_diag_set(diag, "ISO 2631-5: %s%s", lhd_strerror(rc),
                 rc == LHD_ERANGE ? " (the career reaches ages beyond Annex C's strength model)"
                                  : "");
    goto fail;
  }
  res->cycles_per_day = td / Tc;
  res->impacts_per_day = (double)res->cycle.end_stop_impacts * td / Tc;
  rc = LHD_OK;
fail:
  if (rc) {
    if (rc == LHD_ENOMEM) lhd_diag_set(diag, "out of memory");
    free(res->phases);
    res->phases = NULL;
  }
  lhd_simulate_destroy(sim);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_wbv_axis_destroy(cs.axes[a]);
  lhd_iso2631_5_z_destroy(cs.dose);
  lhd_path_road_destroy(road);
  lhd_profile_destroy(profile);
  lhd_model_free(&model);
  lhd_model_free(&model0);
  free(seg);
  free(obs);
  free(phase_obs);
  free(state);
  free(kinks);
  free(pulses);
  return rc;
}
