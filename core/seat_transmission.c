#include "lhd_seat_transmission.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* The vehicle as seen from the seat's base: the same data with the base point as its seat
 * point, so that its model's output rows are the base point's in the operator's axes. A shallow
 * view: it shares every array with `vehicle` and must not be freed. */
static int base_view(const lhd_vehicle *vehicle, lhd_vehicle *view, lhd_diag *diag) {
  if (vehicle->seat_body < 0) {
    lhd_diag_set(diag, "vehicle %s has no seat", vehicle->name);
    return LHD_EINVAL;
  }
  if (vehicle->seat_base_body < 0 || (size_t)vehicle->seat_base_body >= vehicle->n_bodies) {
    lhd_diag_set(diag, "the seat of vehicle %s has no base (seat.base: the body and point of the "
                 "cab floor under the seat)", vehicle->name);
    return LHD_EINVAL;
  }
  *view = *vehicle;
  view->seat_body = vehicle->seat_base_body;
  memcpy(view->seat_point_m, vehicle->seat_base_point_m, sizeof view->seat_point_m);
  return LHD_OK;
}

static int grid_ok(const double *freq_hz, size_t n_freq) {
  if (n_freq && !freq_hz) return 0;
  for (size_t k = 0; k < n_freq; k++)
    if (!(freq_hz[k] > 0.0) || !isfinite(freq_hz[k])) return 0;
  return 1;
}

/* SEAT per axis and |T| per frequency from the r.m.s. values and PSDs already in t. */
static void ratios(lhd_seat_transmission *t) {
  double top = 0.0;
  for (int a = 0; a < 3; a++) top = fmax(top, t->aw_base_m_s2[a]);
  for (int a = 0; a < 3; a++) {
    t->seat_defined[a] = top > 0.0 && t->aw_base_m_s2[a] > LHD_SEAT_TRANSMISSION_ZERO * top;
    t->seat[a] = t->seat_defined[a] ? t->aw_seat_m_s2[a] / t->aw_base_m_s2[a] : NAN;
  }
  double psd_top = 0.0;
  for (size_t k = 0; k < 3 * t->n_freq; k++) psd_top = fmax(psd_top, t->psd_base[k]);
  for (size_t k = 0; k < t->n_freq; k++)
    for (size_t a = 0; a < 3; a++) {
      double g_seat = t->psd_seat[3 * k + a], g_base = t->psd_base[3 * k + a];
      int ok = t->seat_defined[a] && g_base > LHD_SEAT_TRANSMISSION_ZERO * psd_top;
      t->transmissibility[3 * k + a] = ok ? sqrt(g_seat / g_base) : NAN;
    }
}

static int alloc_psds(lhd_seat_transmission *t, size_t n_freq) {
  t->n_freq = n_freq;
  if (!n_freq) return LHD_OK;
  t->psd_seat = malloc(3 * n_freq * sizeof *t->psd_seat);
  t->psd_base = malloc(3 * n_freq * sizeof *t->psd_base);
  t->transmissibility = malloc(3 * n_freq * sizeof *t->transmissibility);
  return t->psd_seat && t->psd_base && t->transmissibility ? LHD_OK : LHD_ENOMEM;
}

/* The unweighted PSD columns (x, y, z) of one point into psd[n_freq][3]; work holds 6 n_freq. */
static int point_psd(const lhd_vehicle *v, const lhd_model *m, const lhd_response_input *in,
                     const double *freq_hz, size_t n_freq, double *work, double *psd) {
  int status = lhd_response_psd(v, m, in, freq_hz, n_freq, work);
  for (size_t k = 0; k < n_freq && !status; k++)
    for (size_t a = 0; a < 3; a++) psd[3 * k + a] = work[6 * k + a];
  return status;
}

/* Both points of one scenario: the seat on (v, seat_m), the base on (base_v, base_m). *out is
 * zero on entry; on failure it holds what was allocated (the caller frees it). */
static int pair_evaluate(const lhd_vehicle *v, const lhd_model *seat_m, const lhd_vehicle *base_v,
                         const lhd_model *base_m, const lhd_response_input *in,
                         enum lhd_response_method method, const double *freq_hz, size_t n_freq,
                         lhd_seat_transmission *out, lhd_diag *diag) {
  lhd_response_result res = {.output_rms = NULL};
  int status = lhd_response_evaluate(v, seat_m, NULL, 0, in, method, &res);
  if (status) {
    lhd_diag_set(diag, "seat pad: %s", lhd_strerror(status));
    return status;
  }
  memcpy(out->aw_seat_m_s2, res.aw_m_s2, sizeof res.aw_m_s2);
  status = lhd_response_evaluate(base_v, base_m, NULL, 0, in, method, &res);
  if (status) {
    lhd_diag_set(diag, "seat base: %s", lhd_strerror(status));
    return status;
  }
  memcpy(out->aw_base_m_s2, res.aw_m_s2, sizeof res.aw_m_s2);
  status = alloc_psds(out, n_freq);
  double *work = n_freq ? malloc(6 * n_freq * sizeof *work) : NULL;
  if (!status && n_freq && !work) status = LHD_ENOMEM;
  if (status) lhd_diag_set(diag, "%s", lhd_strerror(status));
  if (!status && n_freq) {
    status = point_psd(v, seat_m, in, freq_hz, n_freq, work, out->psd_seat);
    if (status) lhd_diag_set(diag, "seat pad PSD: %s", lhd_strerror(status));
  }
  if (!status && n_freq) {
    status = point_psd(base_v, base_m, in, freq_hz, n_freq, work, out->psd_base);
    if (status) lhd_diag_set(diag, "seat base PSD: %s", lhd_strerror(status));
  }
  free(work);
  if (!status) ratios(out);
  return status;
}

void lhd_seat_transmission_free(lhd_seat_transmission *result) {
  if (!result) return;
  free(result->psd_seat);
  free(result->psd_base);
  free(result->transmissibility);
  memset(result, 0, sizeof *result);
}

int lhd_seat_transmission_evaluate(const lhd_vehicle *vehicle, const lhd_model *model,
                                   const lhd_response_input *input,
                                   enum lhd_response_method method, const double *freq_hz,
                                   size_t n_freq, lhd_seat_transmission *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!vehicle || !model || !input || !out || !grid_ok(freq_hz, n_freq)) {
    lhd_diag_set(diag, "%s", lhd_strerror(LHD_EINVAL));
    return LHD_EINVAL;
  }
  lhd_vehicle base_v;
  int status = base_view(vehicle, &base_v, diag);
  if (status) return status;
  lhd_model base_m;
  lhd_diag why;
  status = lhd_model_assemble(&base_v, model->load_case, &base_m, &why);
  if (status) lhd_diag_set(diag, "seat base: %s", lhd_diag_text(&why, status));
  else
    status = pair_evaluate(vehicle, model, &base_v, &base_m, input, method, freq_hz, n_freq, out,
                           diag);
  lhd_model_free(&base_m);
  if (status) lhd_seat_transmission_free(out);
  return status;
}

void lhd_seat_transmission_ensemble_free(lhd_seat_transmission_ensemble *result) {
  if (!result) return;
  for (size_t s = 0; result->scenarios && s < result->n_scenarios; s++)
    lhd_seat_transmission_free(&result->scenarios[s]);
  free(result->scenarios);
  free(result->freq_hz);
  free(result->status);
  free(result->reason);
  lhd_seat_transmission_free(&result->day);
  memset(result, 0, sizeof *result);
}

/* The day: r.m.s. values and PSDs as exposure-time-weighted mean squares, then their ratios. */
static int combine_day(const lhd_ensemble *ensemble, lhd_seat_transmission_ensemble *r) {
  lhd_seat_transmission *day = &r->day;
  int status = alloc_psds(day, r->n_freq);
  if (status) return status;
  double hours = 0.0, ms_seat[3] = {0}, ms_base[3] = {0};
  for (size_t k = 0; k < 3 * r->n_freq; k++) day->psd_seat[k] = day->psd_base[k] = 0.0;
  for (size_t s = 0; s < r->n_scenarios; s++) {
    const lhd_seat_transmission *t = &r->scenarios[s];
    double h = ensemble->scenarios[s].hours;
    hours += h;
    for (int a = 0; a < 3; a++) {
      ms_seat[a] += h * t->aw_seat_m_s2[a] * t->aw_seat_m_s2[a];
      ms_base[a] += h * t->aw_base_m_s2[a] * t->aw_base_m_s2[a];
    }
    for (size_t k = 0; k < 3 * r->n_freq; k++) {
      day->psd_seat[k] += h * t->psd_seat[k];
      day->psd_base[k] += h * t->psd_base[k];
    }
  }
  for (int a = 0; a < 3; a++) {
    day->aw_seat_m_s2[a] = sqrt(ms_seat[a] / hours);
    day->aw_base_m_s2[a] = sqrt(ms_base[a] / hours);
  }
  for (size_t k = 0; k < 3 * r->n_freq; k++) {
    day->psd_seat[k] /= hours;
    day->psd_base[k] /= hours;
  }
  ratios(day);
  return LHD_OK;
}

/* A scenario with overrides, on its own vehicle (lhd_scenario_vehicle). */
static int overridden_evaluate(const lhd_vehicle *vehicle, const lhd_scenario *sc,
                               const lhd_response_input *in, enum lhd_response_method method,
                               const double *freq_hz, size_t n_freq, lhd_seat_transmission *out,
                               lhd_diag *why) {
  lhd_vehicle own;
  lhd_model model;
  int status = lhd_scenario_vehicle(vehicle, sc, &own, why);
  if (status) return status;
  status = lhd_model_assemble(&own, sc->load_case, &model, why);
  if (!status) {
    status = lhd_seat_transmission_evaluate(&own, &model, in, method, freq_hz, n_freq, out, why);
    lhd_model_free(&model);
  }
  lhd_vehicle_free(&own);
  return status;
}

int lhd_seat_transmission_ensemble_evaluate(const lhd_vehicle *vehicle,
                                            const lhd_ensemble *ensemble,
                                            enum lhd_response_method method,
                                            const double *freq_hz, size_t n_freq, int threads,
                                            lhd_seat_transmission_ensemble *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  int bad = !vehicle || !ensemble || !out || !ensemble->n_scenarios || !grid_ok(freq_hz, n_freq);
  for (size_t s = 0; !bad && s < ensemble->n_scenarios; s++)
    bad = ensemble->scenarios[s].load_case >= vehicle->n_load_cases;
  if (bad) {
    lhd_diag_set(diag, "%s", lhd_strerror(LHD_EINVAL));
    return LHD_EINVAL;
  }
  lhd_vehicle base_v;
  int status = base_view(vehicle, &base_v, diag);
  if (status) return status;
  size_t ns = ensemble->n_scenarios, nl = vehicle->n_load_cases;
  lhd_seat_transmission_ensemble r = {.n_scenarios = ns, .n_freq = n_freq};
  lhd_model *models = calloc(2 * nl, sizeof *models); /* seat model, base model per load case */
  int *model_status = calloc(nl, sizeof *model_status);
  lhd_diag *model_why = calloc(nl, sizeof *model_why);
  r.freq_hz = malloc((n_freq ? n_freq : 1) * sizeof *r.freq_hz);
  r.status = calloc(ns, sizeof *r.status);
  r.reason = calloc(ns, sizeof *r.reason);
  r.scenarios = calloc(ns, sizeof *r.scenarios);
  status = LHD_ENOMEM;
  if (!models || !model_status || !model_why || !r.freq_hz || !r.status || !r.reason ||
      !r.scenarios)
    goto done;
  if (n_freq) memcpy(r.freq_hz, freq_hz, n_freq * sizeof *freq_hz);
  for (size_t l = 0; l < nl; l++) {
    int used = 0;
    for (size_t s = 0; s < ns; s++) used |= ensemble->scenarios[s].load_case == l;
    if (!used) continue;
    model_status[l] = lhd_model_assemble(vehicle, l, &models[2 * l], &model_why[l]);
    if (!model_status[l])
      model_status[l] = lhd_model_assemble(&base_v, l, &models[2 * l + 1], &model_why[l]);
  }

  int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (size_t s = 0; s < ns; s++) {
    const lhd_scenario *sc = &ensemble->scenarios[s];
    size_t l = sc->load_case;
    if (model_status[l]) {
      r.status[s] = model_status[l];
      lhd_diag_set(&r.reason[s], "load case %s: %s", vehicle->load_cases[l].name,
                   lhd_diag_text(&model_why[l], model_status[l]));
      continue;
    }
    lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                             .force_scale = sc->force_scale};
    if (sc->n_overrides) {
      r.status[s] = overridden_evaluate(vehicle, sc, &in, method, freq_hz, n_freq,
                                        &r.scenarios[s], &r.reason[s]);
    } else {
      r.status[s] = pair_evaluate(vehicle, &models[2 * l], &base_v, &models[2 * l + 1], &in,
                                  method, freq_hz, n_freq, &r.scenarios[s], &r.reason[s]);
    }
    if (r.status[s]) lhd_seat_transmission_free(&r.scenarios[s]);
  }

  r.valid = 1;
  for (size_t s = 0; s < ns; s++) r.valid &= r.status[s] == LHD_OK;
  status = r.valid ? combine_day(ensemble, &r) : LHD_OK;

done:
  for (size_t m = 0; models && m < 2 * nl; m++) lhd_model_free(&models[m]);
  free(models);
  free(model_status);
  free(model_why);
  if (status) {
    lhd_diag_set(diag, "%s", lhd_strerror(status));
    lhd_seat_transmission_ensemble_free(&r);
  } else {
    *out = r;
  }
  return status;
}
