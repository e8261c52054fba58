#include "lhd_ensemble.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lhd_error.h"

void lhd_ensemble_free(lhd_ensemble *ensemble) {
  if (!ensemble) return;
  free(ensemble->scenarios);
  memset(ensemble, 0, sizeof *ensemble);
}

void lhd_ensemble_result_free(lhd_ensemble_result *result) {
  if (!result) return;
  free(result->outputs);
  free(result->status);
  free(result->method_used);
  free(result->reason);
  free(result->aw_m_s2);
  free(result->av_m_s2);
  free(result->output_rms);
  free(result->output_static);
  free(result->d_aw_m_s2);
  free(result->d_output_rms);
  free(result->d_output_static);
  memset(result, 0, sizeof *result);
}

int lhd_scenario_vehicle(const lhd_vehicle *vehicle, const lhd_scenario *sc, lhd_vehicle *out,
                         lhd_diag *why) {
  if (out) memset(out, 0, sizeof *out);
  if (!vehicle || !sc || !out) return LHD_EINVAL;
  int status = lhd_vehicle_copy(vehicle, out);
  for (size_t i = 0; i < sc->n_overrides && !status; i++) {
    const lhd_param_value *o = &sc->overrides[i];
    int released = lhd_vehicle_param_release(out, o->param);
    status = released < 0 ? released : LHD_OK;
    if (!status) status = lhd_vehicle_param_set(out, o->param, o->value);
    if (status) lhd_diag_set(why, "cannot set %s = %g: %s", o->param, o->value,
                             lhd_strerror(status));
  }
  if (status) lhd_vehicle_free(out);
  return status;
}

/* The model of slot m's vehicle `v` (the scenario's overrides applied when `sc` is not NULL)
 * for load case l, with its outputs. */
static int slot_model(const lhd_vehicle *v, const lhd_scenario *sc, size_t l, lhd_vehicle *own,
                      lhd_model *model, lhd_output **outs, size_t *n_outs, lhd_diag *why) {
  int status = sc ? lhd_scenario_vehicle(v, sc, own, why) : LHD_OK;
  if (sc && !status) v = own;
  if (!status) status = lhd_model_assemble(v, l, model, why);
  if (!status) status = lhd_response_outputs(v, model, outs, n_outs);
  return status;
}

/* 1 when scenario s's basis is an earlier scenario's. */
static int scenario_shares(lhd_response_basis *const *basis, size_t s) {
  for (size_t e = 0; e < s; e++)
    if (basis[e] == basis[s]) return 1;
  return 0;
}

/* The daily exposure of r when every scenario succeeded (exposure_valid). */
static int ensemble_exposure(const lhd_ensemble *ensemble, lhd_ensemble_result *r) {
  size_t ns = r->n_scenarios;
  r->exposure_valid = 1;
  for (size_t s = 0; s < ns; s++) r->exposure_valid &= r->status[s] == LHD_OK;
  if (!r->exposure_valid) return LHD_OK;
  lhd_wbv_phase *phases = calloc(ns, sizeof *phases);
  if (!phases) return LHD_ENOMEM;
  for (size_t s = 0; s < ns; s++) {
    double T = ensemble->scenarios[s].hours * 3600.0;
    phases[s].duration_s = T;
    phases[s].measured_s = T;
    for (size_t a = 0; a < 3; a++) {
      phases[s].aw_m_s2[a] = r->aw_m_s2[s][a];
      phases[s].vdv_m_s175[a] = r->aw_m_s2[s][a] * pow(3.0 * T, 0.25);
    }
  }
  int status = lhd_wbv_exposure_compute(phases, ns, NULL, &r->exposure);
  free(phases);
  return status;
}

/* Road level `scale` of the template r (the scenarios' statuses, outputs and static values)
 * from the variance parts, [s * stride + y] the road's and [s * stride + stride / 2 + y] the
 * forces' (y over the three seat axes, then the outputs), into *out. */
static int level_result(const lhd_ensemble *ensemble, const lhd_ensemble_result *r,
                        const double *parts, size_t stride, double scale,
                        lhd_ensemble_result *out) {
  memset(out, 0, sizeof *out);
  size_t ns = r->n_scenarios, no = r->n_outputs;
  out->n_scenarios = ns;
  out->n_outputs = no;
  out->outputs = malloc((no ? no : 1) * sizeof *out->outputs);
  out->status = malloc(ns * sizeof *out->status);
  out->reason = malloc(ns * sizeof *out->reason);
  out->method_used = malloc(ns * sizeof *out->method_used);
  out->aw_m_s2 = calloc(ns, sizeof *out->aw_m_s2);
  out->av_m_s2 = calloc(ns, sizeof *out->av_m_s2);
  out->output_rms = calloc(ns * (no ? no : 1), sizeof *out->output_rms);
  out->output_static = malloc(ns * (no ? no : 1) * sizeof *out->output_static);
  if (!out->outputs || !out->status || !out->reason || !out->method_used || !out->aw_m_s2 ||
      !out->av_m_s2 || !out->output_rms || !out->output_static) {
    lhd_ensemble_result_free(out);
    return LHD_ENOMEM;
  }
  memcpy(out->outputs, r->outputs, no * sizeof *out->outputs);
  memcpy(out->status, r->status, ns * sizeof *out->status);
  memcpy(out->reason, r->reason, ns * sizeof *out->reason);
  memcpy(out->method_used, r->method_used, ns * sizeof *out->method_used);
  memcpy(out->output_static, r->output_static, ns * no * sizeof *out->output_static);
  for (size_t s = 0; s < ns; s++) {
    if (r->status[s]) continue;
    const double *road = parts + s * stride, *force = road + stride / 2;
    for (size_t a = 0; a < 3; a++)
      out->aw_m_s2[s][a] = sqrt(fmax(scale * road[a] + force[a], 0.0));
    for (size_t o = 0; o < no; o++)
      out->output_rms[s * no + o] = sqrt(fmax(scale * road[3 + o] + force[3 + o], 0.0));
    out->av_m_s2[s] = lhd_wbv_vector_sum(out->aw_m_s2[s], lhd_wbv_health_k);
  }
  int status = ensemble_exposure(ensemble, out);
  if (status) lhd_ensemble_result_free(out);
  return status;
}

void lhd_ensemble_models_free(lhd_ensemble_models *models) {
  if (!models) return;
  for (size_t l = 0; models->assembled && l < models->n_load_cases; l++)
    if (models->assembled[l]) lhd_model_free(&models->models[l]);
  size_t nt = 2 * models->n_load_cases * models->n_params;
  for (size_t t = 0; models->perturbed_assembled && t < nt; t++)
    if (models->perturbed_assembled[t]) lhd_model_free(&models->perturbed[t]);
  free(models->models);
  free(models->assembled);
  free(models->perturbed);
  free(models->perturbed_assembled);
  for (size_t l = 0; models->bases && l < models->n_load_cases; l++)
    lhd_response_basis_free(models->bases[l]);
  free(models->bases);
  memset(models, 0, sizeof *models);
}

/* Move the load-case slots' models that were assembled (ok) into *keep: models [nl], the
 * perturbed ones tmodels [2 nl np] in keep's layout (the slots' own). */
static int models_hand_over(lhd_model *models, const int *model_status, lhd_model *tmodels,
                            const unsigned char *tmodel_ok, size_t nl, size_t np,
                            lhd_ensemble_models *keep) {
  keep->n_params = np;
  keep->models = calloc(nl, sizeof *keep->models);
  keep->assembled = calloc(nl, 1);
  keep->perturbed = calloc(2 * nl * np + 1, sizeof *keep->perturbed);
  keep->perturbed_assembled = calloc(2 * nl * np + 1, 1);
  if (!keep->models || !keep->assembled || !keep->perturbed || !keep->perturbed_assembled)
    return LHD_ENOMEM;
  for (size_t l = 0; l < nl; l++) {
    if (model_status[l]) continue;
    keep->models[l] = models[l];
    keep->assembled[l] = 1;
    memset(&models[l], 0, sizeof models[l]);
  }
  for (size_t t = 0; t < 2 * nl * np; t++) {
    if (!tmodel_ok[t]) continue;
    keep->perturbed[t] = tmodels[t];
    keep->perturbed_assembled[t] = 1;
    memset(&tmodels[t], 0, sizeof tmodels[t]);
  }
  return LHD_OK;
}

/* The scenario of load-case slot l (no overrides) whose state matrix is load case l's at speed
 * v (any of them when the model does not depend on the speed), or ns. */
static size_t scenario_at_speed(const lhd_ensemble *ensemble, const size_t *slot,
                                const lhd_model *model, size_t l, double v) {
  size_t ns = ensemble->n_scenarios;
  for (size_t s = 0; s < ns; s++)
    if (slot[s] == l &&
        (ensemble->scenarios[s].speed_m_s == v || !lhd_model_speed_dependent(model)))
      return s;
  return ns;
}

/* lhd_ensemble_evaluate, with n_params > 0 lhd_ensemble_evaluate_tangent, with n_levels > 0
 * lhd_ensemble_evaluate_road_levels (into levels[], result NULL); with keep, the load cases'
 * models and their decompositions at basis_speed handed over (lhd_ensemble_evaluate_models). */
static int ensemble_run(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                        enum lhd_response_method method, int threads,
                        const lhd_ensemble_param *params, size_t np,
                        lhd_output_filter needed, void *user, const double *road_scale,
                        size_t n_levels, lhd_ensemble_result *levels,
                        lhd_ensemble_result *result, lhd_ensemble_models *keep,
                        double basis_speed) {
  if (keep) memset(keep, 0, sizeof *keep);
  if (result) memset(result, 0, sizeof *result);
  if (levels) memset(levels, 0, n_levels * sizeof *levels);
  if (!vehicle || !ensemble || (!result && !n_levels) || !ensemble->n_scenarios)
    return LHD_EINVAL;
  for (size_t p = 0; p < np; p++)
    if (!params[p].lo || !params[p].hi || !(params[p].span != 0.0)) return LHD_EINVAL;
  size_t ns = ensemble->n_scenarios, nl = vehicle->n_load_cases;
  for (size_t s = 0; s < ns; s++)
    if (ensemble->scenarios[s].load_case >= nl) return LHD_EINVAL;
  lhd_ensemble_result r;
  memset(&r, 0, sizeof r);
  /* model slots: one per load case for the scenarios without overrides, then one per scenario
     with overrides (its own vehicle copy) */
  size_t nm = nl;
  for (size_t s = 0; s < ns; s++) nm += ensemble->scenarios[s].n_overrides > 0;
  lhd_model *models = calloc(nm, sizeof *models);
  int *model_status = malloc(nm * sizeof *model_status);
  lhd_output **outs = calloc(nm, sizeof *outs);
  size_t *n_outs = calloc(nm, sizeof *n_outs);
  size_t *slot = malloc(ns * sizeof *slot);
  lhd_vehicle *own = calloc(nm, sizeof *own);  /* [slot] the overridden vehicles (nl.. nm) */
  r.n_scenarios = ns;
  r.status = malloc(ns * sizeof *r.status);
  r.method_used = malloc(ns * sizeof *r.method_used);
  r.reason = calloc(ns, sizeof *r.reason);
  lhd_diag *model_why = calloc(nm, sizeof *model_why);
  r.aw_m_s2 = calloc(ns, sizeof *r.aw_m_s2);
  r.av_m_s2 = calloc(ns, sizeof *r.av_m_s2);
  /* the perturbed models: [2 * (m * np + p) + 0 / 1] for theta - h / theta + h */
  size_t nt = 2 * nm * np;
  lhd_model *tmodels = calloc(nt ? nt : 1, sizeof *tmodels);
  lhd_vehicle *town = calloc(nt ? nt : 1, sizeof *town);
  lhd_output **touts = calloc(nt ? nt : 1, sizeof *touts);
  size_t *tn_outs = calloc(nt ? nt : 1, sizeof *tn_outs);
  lhd_response_param *rparams = calloc(ns * np + 1, sizeof *rparams);
  int *tangent_status = calloc(nm, sizeof *tangent_status); /* [slot] its perturbed models' */
  unsigned char *tmodel_ok = calloc(nt ? nt : 1, 1);          /* [t] assembled */
  int status = LHD_ENOMEM;
  if (!models || !model_status || !outs || !n_outs || !slot || !own || !r.status ||
      !r.method_used || !r.reason || !model_why || !r.aw_m_s2 || !r.av_m_s2 || !tmodels ||
      !town || !touts || !tn_outs || !rparams || !tangent_status || !tmodel_ok)
    goto done;
  for (size_t m = 0, extra = nl; m < ns; m++)
    slot[m] = ensemble->scenarios[m].n_overrides ? extra++ : ensemble->scenarios[m].load_case;
  for (size_t m = 0; m < nm; m++) model_status[m] = LHD_EINVAL;
  /* one model per slot that is used */
  for (size_t m = 0; m < nm; m++) {
    const lhd_vehicle *v = vehicle;
    size_t l = m, used = 0;
    for (size_t s = 0; s < ns; s++)
      if (slot[s] == m) {
        used = 1;
        l = ensemble->scenarios[s].load_case;
        if (m >= nl && (model_status[m] = lhd_scenario_vehicle(vehicle, &ensemble->scenarios[s],
                                                               &own[m], &model_why[m])))
          used = 0;
        if (m >= nl) v = &own[m];
        break;
      }
    if (!used) continue;
    model_status[m] = lhd_model_assemble(v, l, &models[m], &model_why[m]);
    if (!model_status[m])
      model_status[m] = lhd_response_outputs(v, &models[m], &outs[m], &n_outs[m]);
    const lhd_scenario *sc = NULL;
    for (size_t s2 = 0; m >= nl && s2 < ns && !sc; s2++)
      if (slot[s2] == m) sc = &ensemble->scenarios[s2];
    /* a perturbed model that fails costs the slot its derivatives, not its value */
    for (size_t t = 2 * m * np; t < 2 * (m + 1) * np && !model_status[m]; t++) {
      const lhd_ensemble_param *pa = &params[(t / 2) % np];
      int ts = slot_model(t % 2 ? pa->hi : pa->lo, sc, l, &town[t], &tmodels[t], &touts[t],
                          &tn_outs[t], NULL);
      tmodel_ok[t] = !ts;
      if (!ts && tn_outs[t] != n_outs[m]) ts = LHD_EINVAL;
      if (ts && !tangent_status[m]) tangent_status[m] = ts;
    }
    if (!model_status[m] && !r.outputs) {
      r.n_outputs = n_outs[m];
      r.outputs = malloc((r.n_outputs ? r.n_outputs : 1) * sizeof *r.outputs);
      if (!r.outputs) goto done;
      memcpy(r.outputs, outs[m], r.n_outputs * sizeof *r.outputs);
    }
  }
  size_t no = r.n_outputs;
  r.output_rms = calloc(ns * (no ? no : 1), sizeof *r.output_rms);
  r.output_static = calloc(ns * (no ? no : 1), sizeof *r.output_static);
  if (!r.output_rms || !r.output_static) goto done;
  size_t ny = 3 + no;
  double *d_rms = NULL, *parts = NULL;
  unsigned char *need = NULL;
  /* road levels: each scenario's variance parts, the road's in the first half of its stride,
   * the forces' in the second, for its model's outputs (zeros beyond them, as in the result) */
  size_t stride = 0;
  for (size_t m = 0; n_levels && m < nm; m++)
    if (2 * (3 + n_outs[m]) > stride) stride = 2 * (3 + n_outs[m]);
  if (n_levels && !(parts = calloc(ns * stride, sizeof *parts))) goto done;
  if (np) {
    r.n_params = np;
    r.tangent_valid = 1;
    r.d_aw_m_s2 = calloc(np * ns * 3, sizeof *r.d_aw_m_s2);
    r.d_output_rms = calloc(np * ns * (no ? no : 1), sizeof *r.d_output_rms);
    r.d_output_static = calloc(np * ns * (no ? no : 1), sizeof *r.d_output_static);
    d_rms = calloc(ns * np * ny, sizeof *d_rms);
    need = malloc(ny);
    if (!r.d_aw_m_s2 || !r.d_output_rms || !r.d_output_static || !d_rms || !need) {
      free(d_rms);
      free(need);
      free(parts);
      goto done;
    }
    for (size_t y = 0; y < ny; y++)
      need[y] = y < 3 || !needed || needed(&r.outputs[y - 3], user);
  }
  int tangent_ok = 1;

  /* scenarios with the same model at the same speed (any speed for a model that does not depend
     on it) share one decomposition of the vehicle's state matrix */
  lhd_response_basis **basis = calloc(ns, sizeof *basis);
  if (!basis) {
    free(d_rms);
    free(need);
    free(parts);
    goto done;
  }
  for (size_t s = 0; method == LHD_RESPONSE_COVARIANCE && s < ns; s++) {
    size_t m = slot[s];
    if (model_status[m] || basis[s]) continue;
    int by_speed = lhd_model_speed_dependent(&models[m]);
    for (size_t s2 = s + 1; s2 < ns; s2++) {
      if (slot[s2] != m || (by_speed && ensemble->scenarios[s2].speed_m_s !=
                                            ensemble->scenarios[s].speed_m_s))
        continue;
      if (!basis[s] &&
          lhd_response_basis_compute(&models[m], ensemble->scenarios[s].speed_m_s, &basis[s]))
        break; /* each scenario then finds its own failure */
      basis[s2] = basis[s];
    }
  }
  /* the decompositions the caller keeps: computed here (once, as a shared one) so that the
     scenario uses it and it outlives the run */
  size_t *kept = keep ? malloc(nl * sizeof *kept) : NULL;
  if (keep) {
    keep->n_load_cases = nl;
    keep->bases = calloc(nl, sizeof *keep->bases);
    if (!kept || !keep->bases) {
      free(kept);
      free(basis);
      free(d_rms);
      free(need);
      free(parts);
      goto done;
    }
  }
  for (size_t l = 0; kept && l < nl; l++) {
    kept[l] = ns;
    if (method != LHD_RESPONSE_COVARIANCE || !(basis_speed > 0.0) || model_status[l]) continue;
    size_t s = scenario_at_speed(ensemble, slot, &models[l], l, basis_speed);
    if (s < ns && !basis[s] &&
        lhd_response_basis_compute(&models[l], ensemble->scenarios[s].speed_m_s, &basis[s]))
      continue; /* the scenario finds its own failure */
    kept[l] = s;
  }
  int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (size_t s = 0; s < ns; s++) {
    const lhd_scenario *sc = &ensemble->scenarios[s];
    size_t m = slot[s];
    const lhd_vehicle *v = m >= nl ? &own[m] : vehicle;
    r.method_used[s] = (int)method;
    if (model_status[m]) {
      r.status[s] = model_status[m];
      lhd_diag_set(&r.reason[s], "%s %s: %s", m >= nl ? "scenario vehicle" : "load case",
                   m >= nl ? sc->name : vehicle->load_cases[m].name,
                   lhd_diag_text(&model_why[m], model_status[m]));
      continue;
    }
    lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                             .force_scale = sc->force_scale, .basis = basis[s]};
    lhd_response_result res = {.output_rms = r.output_rms + s * no};
    int tangent = np > 0 && n_outs[m] == no && !tangent_status[m];
    if (tangent) {
      lhd_response_param *rp = rparams + s * np;
      for (size_t p = 0; p < np; p++) {
        size_t t = 2 * (m * np + p);
        const lhd_ensemble_param *pa = &params[p];
        rp[p] = (lhd_response_param){m >= nl ? &town[t] : pa->lo, m >= nl ? &town[t + 1] : pa->hi,
                                     &tmodels[t], &tmodels[t + 1], pa->span};
      }
      r.status[s] = lhd_response_tangent(v, &models[m], outs[m], n_outs[m], &in, rp, np, need,
                                         &res, d_rms + s * np * ny);
      if (r.status[s]) tangent = 0;
    }
    if (parts) {
      double *road = parts + s * stride, *force = road + stride / 2;
      r.status[s] = lhd_response_variance_parts(v, &models[m], outs[m], n_outs[m], &in, method,
                                                road, force, &res.grid_points);
    } else if (!tangent) {
      if (np) {
#pragma omp atomic write
        tangent_ok = 0;
      }
      r.status[s] = lhd_response_evaluate(v, &models[m], outs[m], n_outs[m], &in, method, &res);
    }
    if (res.grid_points > 0) r.method_used[s] = LHD_RESPONSE_FREQUENCY;
    if (r.status[s]) lhd_diag_set(&r.reason[s], "%s", lhd_strerror(r.status[s]));
    for (size_t o = 0; o < no && o < n_outs[m]; o++)
      r.output_static[s * no + o] = outs[m][o].static_value;
    if (!r.status[s]) {
      memcpy(r.aw_m_s2[s], res.aw_m_s2, sizeof res.aw_m_s2);
      r.av_m_s2[s] = lhd_wbv_vector_sum(res.aw_m_s2, lhd_wbv_health_k);
    }
  }

  for (size_t l = 0; kept && l < nl; l++) { /* handed over: no scenario's to free */
    if (kept[l] == ns) continue;
    lhd_response_basis *b = keep->bases[l] = basis[kept[l]];
    for (size_t s = 0; s < ns; s++)
      if (basis[s] == b) basis[s] = NULL;
  }
  free(kept);
  for (size_t s = 0; s < ns; s++) /* each shared basis once, from the scenario that made it */
    if (basis[s] && !scenario_shares(basis, s)) lhd_response_basis_free(basis[s]);
  free(basis);
  for (size_t p = 0; p < np; p++)
    for (size_t s = 0; s < ns; s++) {
      const double *d = d_rms + (s * np + p) * ny;
      size_t m = slot[s];
      for (size_t a = 0; a < 3; a++) r.d_aw_m_s2[(p * ns + s) * 3 + a] = d[a];
      for (size_t o = 0; o < no && !model_status[m] && !tangent_status[m]; o++) {
        size_t t = 2 * (m * np + p);
        r.d_output_rms[(p * ns + s) * no + o] = d[3 + o];
        r.d_output_static[(p * ns + s) * no + o] =
            (touts[t + 1][o].static_value - touts[t][o].static_value) / params[p].span;
      }
    }
  if (np) r.tangent_valid = tangent_ok;
  free(d_rms);
  free(need);
  if (parts) {
    /* the levels from the template r, which is then freed */
    status = LHD_OK;
    for (size_t k = 0; k < n_levels && !status; k++)
      status = level_result(ensemble, &r, parts, stride, road_scale[k], &levels[k]);
    free(parts);
    for (size_t k = 0; status && k < n_levels; k++) lhd_ensemble_result_free(&levels[k]);
    lhd_ensemble_result_free(&r);
    goto done;
  }
  status = ensemble_exposure(ensemble, &r);
  if (status) goto done;
  status = keep ? models_hand_over(models, model_status, tmodels, tmodel_ok, nl, np, keep)
                : LHD_OK;
done:
  for (size_t m = 0; models && m < nm; m++) {
    if (outs) free(outs[m]);
    lhd_model_free(&models[m]);
    if (own) lhd_vehicle_free(&own[m]);
  }
  for (size_t t = 0; tmodels && touts && town && t < nt; t++) {
    free(touts[t]);
    lhd_model_free(&tmodels[t]);
    lhd_vehicle_free(&town[t]);
  }
  free(tmodels);
  free(town);
  free(touts);
  free(tn_outs);
  free(rparams);
  free(tangent_status);
  free(tmodel_ok);
  free(models);
  free(own);
  free(slot);
  free(model_status);
  free(model_why);
  free(outs);
  free(n_outs);
  if (status || !result) lhd_ensemble_result_free(&r);
  else *result = r;
  return status;
}

int lhd_ensemble_evaluate(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                          enum lhd_response_method method, int threads,
                          lhd_ensemble_result *result) {
  return ensemble_run(vehicle, ensemble, method, threads, NULL, 0, NULL, NULL, NULL, 0, NULL,
                      result, NULL, 0.0);
}

int lhd_ensemble_evaluate_tangent(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                                  int threads, const lhd_ensemble_param *params,
                                  size_t n_params, lhd_output_filter needed, void *user,
                                  lhd_ensemble_result *result) {
  return lhd_ensemble_evaluate_models(vehicle, ensemble, LHD_RESPONSE_COVARIANCE, threads, params,
                                      n_params, needed, user, 0.0, result, NULL);
}

int lhd_ensemble_evaluate_models(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                                 enum lhd_response_method method, int threads,
                                 const lhd_ensemble_param *params, size_t n_params,
                                 lhd_output_filter needed, void *user, double basis_speed_m_s,
                                 lhd_ensemble_result *result, lhd_ensemble_models *models) {
  if (result) memset(result, 0, sizeof *result);
  if (models) memset(models, 0, sizeof *models);
  if ((n_params && !params) || (n_params && method != LHD_RESPONSE_COVARIANCE))
    return LHD_EINVAL;
  return ensemble_run(vehicle, ensemble, method, threads, params, n_params, needed, user, NULL, 0,
                      NULL, result, models, basis_speed_m_s);
}

int lhd_ensemble_evaluate_road_levels(const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                                      enum lhd_response_method method, int threads,
                                      const double *road_scale, size_t n_levels,
                                      lhd_ensemble_result *results) {
  if (results && n_levels) memset(results, 0, n_levels * sizeof *results);
  if (!road_scale || !n_levels || !results) return LHD_EINVAL;
  for (size_t k = 0; k < n_levels; k++)
    if (!(road_scale[k] >= 0.0) || !isfinite(road_scale[k])) return LHD_EINVAL;
  return ensemble_run(vehicle, ensemble, method, threads, NULL, 0, NULL, NULL, road_scale,
                      n_levels, results, NULL, NULL, 0.0);
}
