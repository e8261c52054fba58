/* response_run.c - the response runner (lhd_response_run.h). */
#include "lhd_response_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_body_response.h"
#include "lhd_model.h"

static int stopped(const lhd_run_control *c) { return c->stop && *c->stop; }

static void progress(const lhd_run_control *c, const char *what, size_t s, size_t n) {
  if (!c->progress) return;
  char message[96];
  snprintf(message, sizeof message, "%s of scenario %zu of %zu", what, s + 1, n);
  c->progress(c->progress_user, message);
}

static lhd_response_input scenario_input(const lhd_scenario *sc) {
  return (lhd_response_input){.speed_m_s = sc->speed_m_s, .road = &sc->road,
                              .force_scale = sc->force_scale};
}

/* The seat PSDs of every scenario that succeeded. Fails only when stopped. */
static int psd_tables(const lhd_study *st, const lhd_run_control *c, lhd_response_run_result *r) {
  const lhd_ensemble_result *e = &r->ensemble;
  const size_t row = LHD_RESPONSE_RUN_PSD_POINTS * LHD_RESPONSE_RUN_PSD_COLUMNS;
  for (size_t s = 0; s < e->n_scenarios; s++) {
    double *psd = r->psd + s * row;
    int status = e->status[s];
    if (!status) {
      if (stopped(c)) return LHD_EINTERRUPTED;
      progress(c, "seat PSD", s, e->n_scenarios);
      const lhd_scenario *sc = &st->ensemble.scenarios[s];
      lhd_model model;
      status = lhd_model_assemble(&st->vehicle, sc->load_case, &model, NULL);
      lhd_response_input in = scenario_input(sc);
      if (!status)
        status = lhd_response_psd(&st->vehicle, &model, &in, r->psd_freq_hz,
                                  LHD_RESPONSE_RUN_PSD_POINTS, psd);
      lhd_model_free(&model);
    }
    if (status)
      for (size_t k = 0; k < row; k++) psd[k] = NAN;
    r->psd_status[s] = status;
  }
  return LHD_OK;
}

/* Every body's CG and the seat pad of every scenario that succeeded. Fails only when stopped. */
static int body_table(const lhd_study *st, const lhd_run_control *c, lhd_response_run_result *r) {
  const lhd_vehicle *v = &st->vehicle;
  const lhd_ensemble_result *e = &r->ensemble;
  size_t np = r->n_points;
  for (size_t s = 0; s < e->n_scenarios; s++) {
    int status = e->status[s];
    if (!status) {
      if (stopped(c)) return LHD_EINTERRUPTED;
      progress(c, "body responses", s, e->n_scenarios);
      const lhd_scenario *sc = &st->ensemble.scenarios[s];
      lhd_model m;
      status = lhd_model_assemble(v, sc->load_case, &m, NULL);
      lhd_response_input in = scenario_input(sc);
      for (size_t b = 0; b < np && !status; b++) {
        lhd_response_run_point *p = &r->points[s * np + b];
        int body = b < v->n_bodies ? (int)b : v->seat_body;
        memcpy(p->point_m, b < v->n_bodies ? m.bodies[b].cg_m : v->seat_point_m,
               sizeof p->point_m);
        status = lhd_body_response_point(v, &m, body, p->point_m, &in, LHD_RESPONSE_COVARIANCE,
                                         p->aw_m_s2);
        if (!status)
          status = lhd_body_response_band(v, &m, body, p->point_m, &in,
                                          LHD_RESPONSE_RUN_BAND_LO_HZ,
                                          LHD_RESPONSE_RUN_BAND_HI_HZ,
                                          LHD_RESPONSE_RUN_BAND_PER_DECADE, p->band_rms_m_s2,
                                          NULL);
      }
      lhd_model_free(&m);
    }
    if (status) memset(&r->points[s * np], 0, np * sizeof *r->points);
    r->point_status[s] = status;
  }
  return LHD_OK;
}

void lhd_response_run_result_free(lhd_response_run_result *result) {
  if (!result) return;
  lhd_ensemble_result_free(&result->ensemble);
  free(result->psd);
  free(result->psd_status);
  free(result->points);
  free(result->point_status);
  lhd_seat_transmission_ensemble_free(&result->transmission);
  memset(result, 0, sizeof *result);
}

int lhd_response_run(const lhd_study *study, const lhd_response_run_options *options,
                     lhd_response_run_result *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!study || !out) {
    lhd_diag_set(diag, "%s", lhd_strerror(LHD_EINVAL));
    return LHD_EINVAL;
  }
  lhd_response_run_options opt = {.method = LHD_RESPONSE_COVARIANCE};
  if (options) opt = *options;
  const lhd_run_control *c = &opt.control;
  int status = lhd_ensemble_evaluate(&study->vehicle, &study->ensemble, opt.method,
                                     c->threads, &out->ensemble);
  size_t ns = out->ensemble.n_scenarios ? out->ensemble.n_scenarios : 1; /* for the allocations */
  for (size_t k = 0; k < LHD_RESPONSE_RUN_PSD_POINTS; k++)
    out->psd_freq_hz[k] = 0.1 * pow(10.0, (double)k / 50.0);
  if (!status && opt.psd) {
    out->psd = malloc(ns * LHD_RESPONSE_RUN_PSD_POINTS * LHD_RESPONSE_RUN_PSD_COLUMNS *
                      sizeof *out->psd);
    out->psd_status = calloc(ns, sizeof *out->psd_status);
    status = out->psd && out->psd_status ? psd_tables(study, c, out) : LHD_ENOMEM;
  }
  if (!status && opt.bodies) {
    out->n_points = study->vehicle.n_bodies + 1;
    out->points = calloc(ns * out->n_points, sizeof *out->points);
    out->point_status = calloc(ns, sizeof *out->point_status);
    status = out->points && out->point_status ? body_table(study, c, out) : LHD_ENOMEM;
  }
  lhd_diag why = {0};
  if (!status && study->vehicle.seat_base_body >= 0) {
    status = stopped(c) ? LHD_EINTERRUPTED : LHD_OK;
    if (!status && c->progress) c->progress(c->progress_user, "seat transmission");
    if (!status)
      status = lhd_seat_transmission_ensemble_evaluate(
          &study->vehicle, &study->ensemble, opt.method, opt.psd ? out->psd_freq_hz : NULL,
          opt.psd ? LHD_RESPONSE_RUN_PSD_POINTS : 0, c->threads, &out->transmission, &why);
    out->has_transmission = !status;
  }
  if (status) {
    lhd_diag_set(diag, "%s", why.text[0] ? why.text : lhd_strerror(status));
    lhd_response_run_result_free(out);
  }
  return status;
}
