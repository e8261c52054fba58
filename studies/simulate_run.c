/* simulate_run.c - the simulate runner (lhd_simulate_run.h). */
#include "lhd_simulate_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct lhd_simulate_run_state {
  lhd_profile *profile;
  lhd_simulate *sim;
  /* the current run's callbacks (lhd_simulate_run_execute) */
  lhd_simulate_sample_fn sink;
  void *sink_user;
  const lhd_run_control *control;
  lhd_iso2631_5_z *dose_z; /* the current run's ISO 2631-5 evaluator */
  int dose_status;         /* its first feed error */
};

int lhd_simulate_run_find_scenario(const lhd_study *study, const char *name, size_t *index,
                                   lhd_diag *diag) {
  if (!study || !name || !index) return LHD_EINVAL;
  const lhd_ensemble *ens = &study->ensemble;
  for (size_t s = 0; s < ens->n_scenarios; s++)
    if (!strcmp(ens->scenarios[s].name, name)) {
      *index = s;
      return LHD_OK;
    }
  if (diag) {
    char list[LHD_DIAG_TEXT_MAX] = "";
    size_t used = 0;
    for (size_t s = 0; s < ens->n_scenarios && used < sizeof list; s++) {
      int n = snprintf(list + used, sizeof list - used, " %s", ens->scenarios[s].name);
      used += n > 0 ? (size_t)n : 0;
    }
    lhd_diag_set(diag, "study %s has no scenario '%s'; it has:%s", study->name, name, list);
  }
  return LHD_ENOTFOUND;
}

static int road_input(double t, double *u, double *ud, void *user) {
  lhd_profile_eval(user, t, u, ud);
  return 0;
}

static int on_sample(const lhd_simulate_sample *sample, void *user) {
  struct lhd_simulate_run_state *s = user;
  if (s->control && s->control->stop && *s->control->stop) return 1;
  if (s->dose_z && !s->dose_status)
    s->dose_status = lhd_iso2631_5_z_feed(s->dose_z, &sample->acc_m_s2[2], 1);
  return s->sink ? s->sink(sample, s->sink_user) : 0;
}

static void on_progress(double t, double duration, void *user) {
  struct lhd_simulate_run_state *s = user;
  if (!s->control || !s->control->progress) return;
  char message[96];
  snprintf(message, sizeof message, "%.1f / %.1f s (%3.0f %%)", t, duration,
           100.0 * t / duration);
  s->control->progress(s->control->progress_user, message);
}

void lhd_simulate_run_setup_free(lhd_simulate_run_setup *setup) {
  if (!setup) return;
  if (setup->state) {
    lhd_simulate_destroy(setup->state->sim);
    lhd_profile_destroy(setup->state->profile);
    free(setup->state);
  }
  lhd_model_free(&setup->model);
  memset(setup, 0, sizeof *setup);
}

int lhd_simulate_run_prepare(const lhd_study *study, const lhd_simulation_spec *spec,
                             const lhd_simulate_run_options *options,
                             lhd_simulate_run_setup *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!study || !spec || !options || !out || options->scenario >= study->ensemble.n_scenarios ||
      !(options->duration_s >= 0.0)) {
    lhd_diag_set(diag, "invalid arguments");
    return LHD_EINVAL;
  }
  const lhd_vehicle *veh = &study->vehicle;
  const lhd_scenario *sc = &study->ensemble.scenarios[options->scenario];
  out->study = study;
  out->spec = spec;
  out->scenario = sc;
  out->duration_s = options->duration_s > 0.0 ? options->duration_s : spec->duration_s;
  out->person = options->person;
  if (out->person.years == 0) out->person = (lhd_iso2631_5_person)LHD_ISO2631_5_PERSON_DEFAULT;
  out->seed = options->override_seed ? options->seed : spec->seed;
  out->state = calloc(1, sizeof *out->state);
  if (!out->state) {
    lhd_diag_set(diag, "out of memory");
    return LHD_ENOMEM;
  }
  struct lhd_simulate_run_state *st = out->state;
  lhd_diag why = {0};
  int rc = lhd_model_assemble(veh, sc->load_case, &out->model, &why);
  if (rc) {
    lhd_diag_set(diag, "%s, load case %s: %s (%s)", veh->name,
                 veh->load_cases[sc->load_case].name, why.text, lhd_strerror(rc));
    goto fail;
  }
  if (spec->has_bucket && spec->bucket.passes > 0) {
    if ((rc = lhd_simulation_file_bucket(spec, veh, sc->load_case, &out->bucket, &why))) {
      lhd_diag_set(diag, "%s: error: %s", options->study_path ? options->study_path : "study",
                   why.text);
      rc = LHD_EPARSE;
      goto fail;
    }
    out->has_bucket = true;
    out->bucket_impulse_N_s = out->bucket_peak_N = NAN;
    lhd_simulate_bucket_pulse(&out->bucket, veh->gravity_m_per_s2, &out->bucket_impulse_N_s,
                              &out->bucket_peak_N);
  }
  if (out->model.n_contacts > 0) {
    out->road_config = (lhd_profile_config){.speed_m_s = sc->speed_m_s,
                                            .t_begin_s = -spec->warmup_s,
                                            .t_end_s = out->duration_s,
                                            .f_max_hz = spec->road_f_max_hz,
                                            .points_per_wavelength =
                                                spec->road_points_per_wavelength,
                                            .seed = out->seed,
                                            .amplitudes = spec->road_amplitudes};
    rc = lhd_profile_create(&sc->road, veh, &out->model, &out->road_config, &st->profile);
    if (rc) {
      lhd_diag_set(diag, "cannot synthesize the road profile: %s%s", lhd_strerror(rc),
                   rc == LHD_ERANGE ? " (shorten --duration or lower simulation.road.f_max)"
                                    : "");
      goto fail;
    }
    lhd_profile_get_info(st->profile, &out->road);
    out->has_road = true;
  }
  lhd_simulate_config *c = &out->config;
  c->duration_s = out->duration_s;
  c->rate_hz = spec->rate_hz;
  c->warmup_s = spec->warmup_s;
  c->road = st->profile ? road_input : NULL;
  c->road_user = st->profile;
  /* maximum step: the road's shortest wavelength / speed = 1 / f_max */
  c->max_step_s = spec->max_step_s > 0.0 ? spec->max_step_s
                  : st->profile          ? 1.0 / out->road.f_max_hz
                                         : 0.0;
  c->end_stops = spec->end_stops;
  c->n_end_stops = spec->n_end_stops;
  c->friction = spec->friction;
  c->n_friction = spec->n_friction;
  c->bucket = out->has_bucket ? &out->bucket : NULL;
  c->tyre_lift_off = spec->tyre_lift_off;
  c->speed_m_s = sc->speed_m_s;
  c->operating_forces = true;
  c->force_seed = out->seed;
  c->force_scale = sc->force_scale;
  c->rtol = spec->rtol > 0.0 ? spec->rtol : LHD_SIMULATE_RTOL_DEFAULT;
  c->atol = spec->atol > 0.0 ? spec->atol : LHD_SIMULATE_ATOL_DEFAULT;
  c->on_sample = on_sample;
  c->sample_user = st;
  c->on_progress = on_progress;
  c->progress_user = st;
  if ((rc = lhd_simulate_create(veh, &out->model, c, &st->sim, &why))) {
    lhd_diag_set(diag, "%s (%s)", lhd_diag_text(&why, rc), lhd_strerror_name(rc));
    goto fail;
  }
  return LHD_OK;
fail:
  lhd_simulate_run_setup_free(out);
  return rc;
}

void lhd_simulate_run_result_free(lhd_simulate_run_result *result) {
  if (!result) return;
  free(result->stop_impacts);
  memset(result, 0, sizeof *result);
}

int lhd_simulate_run_execute(lhd_simulate_run_setup *setup, const lhd_run_control *control,
                             lhd_simulate_sample_fn sink, void *sink_user,
                             lhd_simulate_run_result *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!setup || !setup->state || !setup->state->sim || !out) {
    lhd_diag_set(diag, "invalid arguments");
    return LHD_EINVAL;
  }
  const lhd_scenario *sc = setup->scenario;
  size_t n_stops = setup->config.n_end_stops;
  out->stop_impacts = calloc(n_stops ? n_stops : 1, sizeof *out->stop_impacts);
  if (!out->stop_impacts) {
    lhd_diag_set(diag, "out of memory");
    return LHD_ENOMEM;
  }
  struct lhd_simulate_run_state *st = setup->state;
  double rate = setup->config.rate_hz > 0.0 ? setup->config.rate_hz : LHD_SIMULATE_RATE_DEFAULT;
  int rc = lhd_iso2631_5_z_create(rate, false, &st->dose_z);
  if (rc) {
    lhd_diag_set(diag, "ISO 2631-5: output rate %g Hz: %s (at least %g Hz)", rate,
                 lhd_strerror(rc), LHD_ISO2631_5_MIN_RATE_HZ);
    free(out->stop_impacts);
    out->stop_impacts = NULL;
    return rc;
  }
  st->dose_status = LHD_OK;
  st->sink = sink;
  st->sink_user = sink_user;
  st->control = control;
  out->sim.stop_impacts = out->stop_impacts;
  rc = lhd_simulate_run(st->sim, &out->sim);
  int dose_rc = st->dose_status ? st->dose_status : lhd_iso2631_5_z_dose(st->dose_z, &out->dose_z);
  lhd_iso2631_5_z_destroy(st->dose_z);
  st->dose_z = NULL;
  st->sink = NULL;
  st->sink_user = NULL;
  st->control = NULL;
  if (!rc && dose_rc) {
    rc = dose_rc;
    lhd_diag_set(diag, "scenario %s: ISO 2631-5: a seat z sample is not finite (%s)", sc->name,
                 lhd_strerror_name(rc));
    goto fail;
  }
  if (rc) {
    lhd_diag_set(diag, "scenario %s: %s (%s)", sc->name, lhd_diag_text(&out->sim.diag, rc),
                 lhd_strerror_name(rc));
    goto fail;
  }
  double aw[LHD_WBV_AXES];
  lhd_wbv_phase phase;
  phase.duration_s = sc->hours * 3600.0;
  phase.measured_s = out->sim.duration_s;
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    aw[a] = phase.aw_m_s2[a] = out->sim.axis[a].weighted_rms_m_s2;
    phase.vdv_m_s175[a] = out->sim.axis[a].vdv_m_s175;
  }
  out->vector_sum_m_s2 = lhd_wbv_vector_sum(aw, lhd_wbv_health_k);
  if ((rc = lhd_wbv_exposure_compute(&phase, 1, lhd_wbv_health_k, &out->exposure)) != LHD_OK) {
    lhd_diag_set(diag, "exposure: %s", lhd_strerror(rc));
    goto fail;
  }
  lhd_iso2631_5_task task = {out->dose_z.dz_m_s2, out->dose_z.duration_s, sc->hours * 3600.0};
  double dzd = NAN;
  if ((rc = lhd_iso2631_5_daily_dose(&task, 1, &dzd)) ||
      (rc = lhd_iso2631_5_assess(dzd, &setup->person, &out->iso2631_5))) {
    lhd_diag_set(diag, "ISO 2631-5: %s%s", lhd_strerror(rc),
                 rc == LHD_ERANGE ? " (the career reaches ages beyond Annex C's strength model)"
                                  : "");
    goto fail;
  }
  return LHD_OK;
fail:
  free(out->stop_impacts);
  out->stop_impacts = NULL;
  out->sim.stop_impacts = NULL;
  return rc;
}
