/* lhdopt response - forced response of a vehicle over a study's scenario ensemble: ISO 2631-1
 * weighted seat r.m.s., constraint outputs, daily exposure A(8) and verdicts. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_json.h"
#include "lhd_output_dir.h"
#include "lhd_response_run.h"
#include "lhd_study_file.h"
#include "lhd_table.h"

static const char usage_text[] =
    "usage: lhdopt response STUDY.yaml [--out DIR] [--format table|json]\n"
    "                       [--method covariance|frequency] [--threads N]\n"
    "                       [--set NAME=VALUE ...] [--report]\n\n"
    "Stationary random response over the study's ensemble of scenarios (load case, ISO 8608\n"
    "road, speed, hours): ISO 2631-1 weighted seat r.m.s. per axis (x, y Wd; z Wk), the\n"
    "r.m.s. of every connection deflection and dynamic tyre load, and the daily exposure\n"
    "A(8) with the EU 2002/44/EC and ISO 2631-1 Annex B verdicts. When the vehicle's seat has\n"
    "a base point (seat.base), also the seat's SEAT value on the machine per axis (ISO 10326-1:\n"
    "weighted r.m.s. at the seat pad over that at its base).\n\n"
    "  --out DIR      write DIR/scenarios.csv, DIR/psd.csv and DIR/summary.json (and\n"
    "                 DIR/transmissibility.csv when the vehicle's seat has a base point)\n"
    "  --format F     what goes to stdout: table (default) or json (the summary)\n"
    "  --method M     covariance (exact, default) or frequency (frequency-domain check)\n"
    "  --threads N    OpenMP threads across scenarios (results do not depend on N)\n"
    "  --set N=V      set the vehicle's named parameter N to V first (seat.kz=6000; repeatable)\n"
    "  --bodies       also the acceleration at every body's CG and the seat pad (the seed's\n"
    "                 Table 6.2 layout: where vibration is amplified or isolated): weighted\n"
    "                 r.m.s. (x, y Wd; z Wk) and unweighted 0.4-100 Hz r.m.s., to stdout and\n"
    "                 DIR/bodies.csv\n"
    "  --report       also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n\n"
    "STUDY may name a bundled study (default.yaml). Scenarios that fail are reported on\n"
    "stderr and in the table's status column; the exposure is then not computed, nothing is\n"
    "written to DIR and the exit status is 1. DIR is replaced as a whole on success.\n";

/* What the writers take. */
typedef struct {
  const lhd_study *study;
  const lhd_response_run_result *run;
  const char *method;
} results;

/* ---- scenarios.csv */
static int write_scenarios_csv(FILE *out, const void *ctx) {
  const lhd_study *st = ((const results *)ctx)->study;
  const lhd_ensemble_result *r = &((const results *)ctx)->run->ensemble;
  static const lhd_table_column_spec head[] = {
      {"scenario", NULL}, {"load_case", NULL}, {"road", NULL}, {"speed", "kmh"},
      {"hours", NULL}, {"awx", "m_per_s2"}, {"awy", "m_per_s2"}, {"awz", "m_per_s2"},
      {"av", "m_per_s2"}, {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, head);
  for (size_t o = 0; o < r->n_outputs; o++) lhd_table_column(&t, r->outputs[o].column, NULL);
  lhd_table_column(&t, "status", NULL);
  const lhd_response_run_result *run = ((const results *)ctx)->run;
  const lhd_seat_transmission_ensemble *tr = run->has_transmission ? &run->transmission : NULL;
  static const lhd_table_column_spec transmission_head[] = {
      {"seat_x", NULL}, {"seat_y", NULL}, {"seat_z", NULL}, {"base_awx", "m_per_s2"},
      {"base_awy", "m_per_s2"}, {"base_awz", "m_per_s2"}, {NULL, NULL}};
  if (tr) lhd_table_columns(&t, transmission_head);
  for (size_t s = 0; s < r->n_scenarios; s++) {
    const lhd_scenario *sc = &st->ensemble.scenarios[s];
    int ok = r->status[s] == LHD_OK;
    lhd_table_row(&t);
    lhd_table_text(&t, sc->name);
    lhd_table_text(&t, st->vehicle.load_cases[sc->load_case].name);
    lhd_table_text(&t, st->road_labels[s]);
    lhd_table_number(&t, sc->speed_m_s * 3.6);
    lhd_table_number(&t, sc->hours);
    for (size_t a = 0; a < 3; a++) lhd_table_number(&t, ok ? r->aw_m_s2[s][a] : NAN);
    lhd_table_number(&t, ok ? r->av_m_s2[s] : NAN);
    for (size_t o = 0; o < r->n_outputs; o++)
      lhd_table_number(&t, ok ? r->output_rms[s * r->n_outputs + o] : NAN);
    lhd_table_text(&t, ok ? "ok" : lhd_strerror_name(r->status[s]));
    if (tr) {
      const lhd_seat_transmission *x = &tr->scenarios[s];
      int tr_ok = tr->status[s] == LHD_OK;
      for (size_t a = 0; a < 3; a++) lhd_table_number(&t, tr_ok ? x->seat[a] : NAN);
      for (size_t a = 0; a < 3; a++) lhd_table_number(&t, tr_ok ? x->aw_base_m_s2[a] : NAN);
    }
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* ---- psd.csv: seat acceleration PSDs of the runner's grid */
static int write_psd_csv(FILE *out, const void *ctx) {
  const lhd_study *st = ((const results *)ctx)->study;
  const lhd_response_run_result *r = ((const results *)ctx)->run;
  static const lhd_table_column_spec columns[] = {
      {"scenario", NULL}, {"freq", "hz"}, {"ax_psd", "m2_per_s4_per_hz"},
      {"ay_psd", "m2_per_s4_per_hz"}, {"az_psd", "m2_per_s4_per_hz"},
      {"awx_psd", "m2_per_s4_per_hz"}, {"awy_psd", "m2_per_s4_per_hz"},
      {"awz_psd", "m2_per_s4_per_hz"}, {NULL, NULL}};
  const size_t row = LHD_RESPONSE_RUN_PSD_POINTS * LHD_RESPONSE_RUN_PSD_COLUMNS;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t s = 0; s < r->ensemble.n_scenarios; s++) {
    if (r->psd_status[s]) continue;
    const double *psd = r->psd + s * row;
    for (size_t k = 0; k < LHD_RESPONSE_RUN_PSD_POINTS; k++) {
      lhd_table_row(&t);
      lhd_table_text(&t, st->ensemble.scenarios[s].name);
      lhd_table_number(&t, r->psd_freq_hz[k]);
      for (size_t j = 0; j < LHD_RESPONSE_RUN_PSD_COLUMNS; j++)
        lhd_table_number(&t, psd[LHD_RESPONSE_RUN_PSD_COLUMNS * k + j]);
    }
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* ---- transmissibility.csv: |T(f)| seat pad / seat base and both PSDs, per scenario and for
 * the day (rows "ensemble") */
static void transmissibility_rows(lhd_table *t, const char *name,
                                  const lhd_seat_transmission *x, const double *freq_hz) {
  for (size_t k = 0; k < x->n_freq; k++) {
    lhd_table_row(t);
    lhd_table_text(t, name);
    lhd_table_number(t, freq_hz[k]);
    for (size_t a = 0; a < 3; a++) lhd_table_number(t, x->transmissibility[3 * k + a]);
    for (size_t a = 0; a < 3; a++) lhd_table_number(t, x->psd_seat[3 * k + a]);
    for (size_t a = 0; a < 3; a++) lhd_table_number(t, x->psd_base[3 * k + a]);
  }
}

static int write_transmissibility_csv(FILE *out, const void *ctx) {
  const lhd_study *st = ((const results *)ctx)->study;
  const lhd_seat_transmission_ensemble *tr = &((const results *)ctx)->run->transmission;
  static const lhd_table_column_spec columns[] = {
      {"scenario", NULL}, {"freq", "hz"}, {"transmissibility_x", NULL},
      {"transmissibility_y", NULL}, {"transmissibility_z", NULL},
      {"seat_ax_psd", "m2_per_s4_per_hz"}, {"seat_ay_psd", "m2_per_s4_per_hz"},
      {"seat_az_psd", "m2_per_s4_per_hz"}, {"base_ax_psd", "m2_per_s4_per_hz"},
      {"base_ay_psd", "m2_per_s4_per_hz"}, {"base_az_psd", "m2_per_s4_per_hz"}, {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t s = 0; s < tr->n_scenarios; s++)
    if (tr->status[s] == LHD_OK)
      transmissibility_rows(&t, st->ensemble.scenarios[s].name, &tr->scenarios[s], tr->freq_hz);
  if (tr->valid) transmissibility_rows(&t, "ensemble", &tr->day, tr->freq_hz);
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* ---- summary.json */
static const double not_computed[3] = {NAN, NAN, NAN}; /* written as null */

static void json_axes(lhd_json *json, const char *key, const double v[3]) {
  static const char *const axes[3] = {"x", "y", "z"};
  lhd_json_key(json, key);
  lhd_json_object_begin(json);
  for (size_t a = 0; a < 3; a++) lhd_json_member_number(json, axes[a], v[a]);
  lhd_json_object_end(json);
}

static void json_transmission(lhd_json *json, const lhd_study *st,
                              const lhd_seat_transmission_ensemble *tr) {
  const lhd_vehicle *v = &st->vehicle;
  lhd_json_key(json, "seat_transmission");
  lhd_json_object_begin(json);
  lhd_json_key(json, "base");
  lhd_json_object_begin(json);
  lhd_json_member_string(json, "body", v->bodies[v->seat_base_body].name);
  lhd_json_key(json, "point_m");
  lhd_json_array_begin(json);
  for (size_t a = 0; a < 3; a++) lhd_json_number(json, v->seat_base_point_m[a]);
  lhd_json_array_end(json);
  lhd_json_object_end(json);
  json_axes(json, "seat_value", tr->valid ? tr->day.seat : not_computed);
  json_axes(json, "seat_aw_m_per_s2", tr->valid ? tr->day.aw_seat_m_s2 : not_computed);
  json_axes(json, "base_aw_m_per_s2", tr->valid ? tr->day.aw_base_m_s2 : not_computed);
  lhd_json_object_end(json);
}

static void json_verdicts(lhd_json *json, const lhd_ensemble_result *r) {
  lhd_wbv_eu_verdict eu;
  lhd_wbv_caution_verdict caution;
  if (!r->exposure_valid || lhd_wbv_eu_assess(&r->exposure, NULL, &eu) ||
      lhd_wbv_caution_assess(&r->exposure, NULL, &caution)) {
    lhd_json_key(json, "eu_2002_44_ec");
    lhd_json_null(json);
    lhd_json_key(json, "iso2631_caution_zone");
    lhd_json_null(json);
    return;
  }
  lhd_json_key(json, "eu_2002_44_ec");
  lhd_json_object_begin(json);
  lhd_json_key(json, "action_value_m_per_s2");
  lhd_json_number(json, eu.values.a8_action_m_s2);
  lhd_json_key(json, "limit_value_m_per_s2");
  lhd_json_number(json, eu.values.a8_limit_m_s2);
  lhd_json_key(json, "action_exceeded");
  lhd_json_bool(json, eu.a8_action_exceeded);
  lhd_json_key(json, "limit_exceeded");
  lhd_json_bool(json, eu.a8_limit_exceeded);
  lhd_json_key(json, "hours_to_action");
  lhd_json_number(json, eu.hours_to_a8_action);
  lhd_json_key(json, "hours_to_limit");
  lhd_json_number(json, eu.hours_to_a8_limit);
  lhd_json_key(json, "vdv_action_exceeded");
  lhd_json_bool(json, eu.vdv_action_exceeded);
  lhd_json_key(json, "vdv_limit_exceeded");
  lhd_json_bool(json, eu.vdv_limit_exceeded);
  lhd_json_object_end(json);
  lhd_json_key(json, "iso2631_caution_zone");
  lhd_json_object_begin(json);
  lhd_json_key(json, "a8_zone");
  lhd_json_string(json, lhd_wbv_zone_name(caution.a8_zone));
  lhd_json_key(json, "lower_m_per_s2");
  lhd_json_number(json, caution.bounds.a8_lower_m_s2);
  lhd_json_key(json, "upper_m_per_s2");
  lhd_json_number(json, caution.bounds.a8_upper_m_s2);
  lhd_json_key(json, "vdv_zone");
  lhd_json_string(json, lhd_wbv_zone_name(caution.vdv_zone));
  lhd_json_object_end(json);
}

static int write_summary_json(FILE *out, const lhd_study *st, const lhd_response_run_result *run,
                              const char *method) {
  static const char *const axes[3] = {"x", "y", "z"};
  const lhd_ensemble_result *r = &run->ensemble;
  const lhd_seat_transmission_ensemble *tr = run->has_transmission ? &run->transmission : NULL;
  lhd_json json;
  lhd_json_init(&json, out);
  lhd_json_object_begin(&json);
  lhd_json_key(&json, "study");
  lhd_json_string(&json, st->name);
  lhd_json_key(&json, "vehicle");
  lhd_json_string(&json, st->vehicle.name);
  lhd_json_key(&json, "method");
  lhd_json_string(&json, method);
  lhd_json_key(&json, "exposure_hours");
  lhd_json_number(&json, r->exposure_valid ? r->exposure.exposure_s / 3600.0 : NAN);
  lhd_json_key(&json, "a8_m_per_s2");
  lhd_json_number(&json, r->exposure_valid ? r->exposure.a8_m_s2 : NAN);
  lhd_json_key(&json, "a8_axis");
  if (r->exposure_valid) lhd_json_string(&json, axes[r->exposure.a8_axis]);
  else lhd_json_null(&json);
  lhd_json_key(&json, "a8_axes_m_per_s2");
  lhd_json_object_begin(&json);
  for (size_t a = 0; a < 3; a++) {
    lhd_json_key(&json, axes[a]);
    lhd_json_number(&json, r->exposure_valid ? r->exposure.a8_axis_m_s2[a] : NAN);
  }
  lhd_json_object_end(&json);
  lhd_json_key(&json, "a8_vector_m_per_s2");
  lhd_json_number(&json, r->exposure_valid ? r->exposure.a8_vector_m_s2 : NAN);
  lhd_json_key(&json, "vdv8_gaussian_m_per_s1_75");
  lhd_json_number(&json, r->exposure_valid ? r->exposure.vdv_m_s175 : NAN);
  json_verdicts(&json, r);
  lhd_json_key(&json, "scenarios");
  lhd_json_array_begin(&json);
  for (size_t s = 0; s < r->n_scenarios; s++) {
    const lhd_scenario *sc = &st->ensemble.scenarios[s];
    int ok = r->status[s] == LHD_OK;
    lhd_json_object_begin(&json);
    lhd_json_key(&json, "scenario");
    lhd_json_string(&json, sc->name);
    lhd_json_key(&json, "load_case");
    lhd_json_string(&json, st->vehicle.load_cases[sc->load_case].name);
    lhd_json_key(&json, "road");
    lhd_json_string(&json, st->road_labels[s]);
    lhd_json_key(&json, "gd_n0_m3");
    lhd_json_number(&json, sc->road.gd_n0_m3);
    lhd_json_key(&json, "speed_kmh");
    lhd_json_number(&json, sc->speed_m_s * 3.6);
    lhd_json_key(&json, "hours");
    lhd_json_number(&json, sc->hours);
    lhd_json_key(&json, "status");
    lhd_json_string(&json, ok ? "ok" : lhd_strerror_name(r->status[s]));
    if (!ok) {
      lhd_json_key(&json, "reason");
      lhd_json_string(&json, r->reason[s].text);
    }
    lhd_json_key(&json, "method");
    lhd_json_string(&json, r->method_used[s] == LHD_RESPONSE_FREQUENCY ? "frequency"
                                                                        : "covariance");
    lhd_json_key(&json, "awx_m_per_s2");
    lhd_json_number(&json, ok ? r->aw_m_s2[s][0] : NAN);
    lhd_json_key(&json, "awy_m_per_s2");
    lhd_json_number(&json, ok ? r->aw_m_s2[s][1] : NAN);
    lhd_json_key(&json, "awz_m_per_s2");
    lhd_json_number(&json, ok ? r->aw_m_s2[s][2] : NAN);
    lhd_json_key(&json, "av_m_per_s2");
    lhd_json_number(&json, ok ? r->av_m_s2[s] : NAN);
    lhd_json_key(&json, "outputs");
    lhd_json_object_begin(&json);
    for (size_t o = 0; o < r->n_outputs; o++) {
      lhd_json_key(&json, r->outputs[o].column);
      lhd_json_number(&json, ok ? r->output_rms[s * r->n_outputs + o] : NAN);
    }
    lhd_json_object_end(&json);
    if (tr) {
      int tr_ok = tr->status[s] == LHD_OK;
      json_axes(&json, "seat_value", tr_ok ? tr->scenarios[s].seat : not_computed);
      json_axes(&json, "base_aw_m_per_s2", tr_ok ? tr->scenarios[s].aw_base_m_s2 : not_computed);
    }
    lhd_json_object_end(&json);
  }
  lhd_json_array_end(&json);
  if (tr) json_transmission(&json, st, tr);
  lhd_json_object_end(&json);
  return lhd_json_finish(&json);
}

/* The day's SEAT per axis in one line; "-" for an axis whose base does not move. */
static void print_transmission(const lhd_study *st, const lhd_seat_transmission_ensemble *tr) {
  const lhd_vehicle *v = &st->vehicle;
  const double *p = v->seat_base_point_m;
  printf("SEAT on the machine (seat pad over the base at [%g, %g, %g] on %s, ISO 10326-1, the "
         "day):",
         p[0], p[1], p[2], v->bodies[v->seat_base_body].name);
  for (size_t a = 0; a < 3; a++) {
    if (tr->day.seat_defined[a]) printf(" %c %.3f", "xyz"[a], tr->day.seat[a]);
    else printf(" %c - (no base motion)", "xyz"[a]);
  }
  printf("\n");
}

static void print_table(const lhd_study *st, const lhd_response_run_result *run) {
  const lhd_ensemble_result *r = &run->ensemble;
  printf("study %s, vehicle %s: %zu scenarios\n\n", st->name, st->vehicle.name, r->n_scenarios);
  printf("%-20s %-16s %-6s %7s %6s %9s %9s %9s %9s  %s\n", "scenario", "load_case", "road",
         "km/h", "hours", "awx", "awy", "awz", "av", "status");
  for (size_t s = 0; s < r->n_scenarios; s++) {
    const lhd_scenario *sc = &st->ensemble.scenarios[s];
    printf("%-20s %-16s %-6s %7.1f %6.2f", sc->name, st->vehicle.load_cases[sc->load_case].name,
           st->road_labels[s], sc->speed_m_s * 3.6, sc->hours);
    if (r->status[s] == LHD_OK)
      printf(" %9.4f %9.4f %9.4f %9.4f  ok\n", r->aw_m_s2[s][0], r->aw_m_s2[s][1],
             r->aw_m_s2[s][2], r->av_m_s2[s]);
    else
      printf(" %9s %9s %9s %9s  %s\n", "-", "-", "-", "-", r->reason[s].text);
  }
  printf("(weighted r.m.s. in m/s^2: x, y Wd, z Wk; av with k = 1.4, 1.4, 1)\n\n");
  if (!r->exposure_valid) {
    printf("daily exposure not computed: a scenario failed\n");
    return;
  }
  static const char *const axes = "xyz";
  lhd_wbv_eu_verdict eu;
  lhd_wbv_caution_verdict caution;
  printf("daily exposure over %.2f h: A(8) = %.3f m/s^2 (axis %c; x %.3f, y %.3f, z %.3f), "
         "vector %.3f m/s^2\n",
         r->exposure.exposure_s / 3600.0, r->exposure.a8_m_s2, axes[r->exposure.a8_axis],
         r->exposure.a8_axis_m_s2[0], r->exposure.a8_axis_m_s2[1], r->exposure.a8_axis_m_s2[2],
         r->exposure.a8_vector_m_s2);
  if (!lhd_wbv_eu_assess(&r->exposure, NULL, &eu))
    printf("EU 2002/44/EC: action value %.2f m/s^2 %s (reached after %.1f h), limit value %.2f "
           "m/s^2 %s (after %.1f h)\n",
           eu.values.a8_action_m_s2, eu.a8_action_exceeded ? "EXCEEDED" : "not exceeded",
           eu.hours_to_a8_action, eu.values.a8_limit_m_s2,
           eu.a8_limit_exceeded ? "EXCEEDED" : "not exceeded", eu.hours_to_a8_limit);
  if (!lhd_wbv_caution_assess(&r->exposure, NULL, &caution))
    printf("ISO 2631-1 Annex B health guidance caution zone (%.2f-%.2f m/s^2): %s\n",
           caution.bounds.a8_lower_m_s2, caution.bounds.a8_upper_m_s2,
           lhd_wbv_zone_name(caution.a8_zone));
  if (run->has_transmission && run->transmission.valid) print_transmission(st, &run->transmission);
}

/* ---- bodies.csv: every body at its CG, then the seat pad */
static int write_bodies_csv(FILE *out, const void *ctx) {
  const lhd_study *st = ((const results *)ctx)->study;
  const lhd_response_run_result *r = ((const results *)ctx)->run;
  static const lhd_table_column_spec columns[] = {
      {"scenario", NULL}, {"point", NULL}, {"x", "m"}, {"y", "m"}, {"z", "m"},
      {"awx", "m_per_s2"}, {"awy", "m_per_s2"}, {"awz", "m_per_s2"},
      {"ax_rms_0p4_100hz", "m_per_s2"}, {"ay_rms_0p4_100hz", "m_per_s2"},
      {"az_rms_0p4_100hz", "m_per_s2"}, {"status", NULL}, {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t s = 0; s < r->ensemble.n_scenarios; s++)
    for (size_t b = 0; b < r->n_points; b++) {
      const lhd_response_run_point *p = &r->points[s * r->n_points + b];
      int ok = r->point_status[s] == LHD_OK;
      lhd_table_row(&t);
      lhd_table_text(&t, st->ensemble.scenarios[s].name);
      lhd_table_text(&t, b < st->vehicle.n_bodies ? st->vehicle.bodies[b].name : "seat_pad");
      for (int a = 0; a < 3; a++) lhd_table_number(&t, ok ? p->point_m[a] : NAN);
      for (int a = 0; a < 3; a++) lhd_table_number(&t, ok ? p->aw_m_s2[a] : NAN);
      for (int a = 0; a < 3; a++) lhd_table_number(&t, ok ? p->band_rms_m_s2[a] : NAN);
      lhd_table_text(&t, ok ? "ok" : lhd_strerror_name(r->point_status[s]));
    }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

static void print_bodies(const lhd_study *st, const lhd_response_run_result *r) {
  for (size_t s = 0; s < r->ensemble.n_scenarios; s++) {
    printf("\n%s: acceleration at each body's CG and the seat pad, m/s^2\n",
           st->ensemble.scenarios[s].name);
    if (r->point_status[s]) {
      printf("  %s\n", lhd_strerror(r->point_status[s]));
      continue;
    }
    printf("  %-16s %9s %9s %9s   %9s %9s %9s\n", "point", "awx", "awy", "awz", "ax 0.4-100",
           "ay", "az");
    for (size_t b = 0; b < r->n_points; b++) {
      const lhd_response_run_point *p = &r->points[s * r->n_points + b];
      printf("  %-16s %9.4f %9.4f %9.4f   %9.4f %9.4f %9.4f\n",
             b < st->vehicle.n_bodies ? st->vehicle.bodies[b].name : "seat_pad", p->aw_m_s2[0],
             p->aw_m_s2[1], p->aw_m_s2[2], p->band_rms_m_s2[0], p->band_rms_m_s2[1],
             p->band_rms_m_s2[2]);
    }
  }
}

static int write_summary(FILE *out, const void *ctx) {
  const results *res = ctx;
  return write_summary_json(out, res->study, res->run, res->method);
}

static int write_outputs(const char *out_dir, const lhd_study *st,
                         const lhd_response_run_result *r, const char *method) {
  lhd_output_dir *od;
  int status = lhd_output_dir_begin(out_dir, &od);
  if (status) {
    cli_error("response: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    return status;
  }
  results res = {st, r, method};
  if ((status = cli_stage_file(od, "response", "scenarios.csv", write_scenarios_csv, &res)) ||
      (status = cli_stage_file(od, "response", "psd.csv", write_psd_csv, &res)) ||
      (status = cli_stage_file(od, "response", "summary.json", write_summary, &res)) ||
      (r->points &&
       (status = cli_stage_file(od, "response", "bodies.csv", write_bodies_csv, &res))) ||
      (r->has_transmission &&
       (status = cli_stage_file(od, "response", "transmissibility.csv",
                                write_transmissibility_csv, &res)))) {
    lhd_output_dir_abort(od);
    return status;
  }
  if ((status = lhd_output_dir_commit(od)))
    cli_error("response: cannot replace %s: %s", out_dir, lhd_atomic_file_strerror(status, errno));
  return status;
}

int lhd_cmd_response(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  cli_settings settings = {0};
  const char *study_path = NULL, *out_dir = NULL, *method_name = "covariance";
  int json = 0, bodies = 0;
  long threads = 0;
  for (int i = 1; i < argc; i++) {
    int missing = 0;
    const char *value;
    if (cli_is_help(argv[i])) {
      fputs(usage_text, stdout);
      return LHD_EXIT_OK;
    } else if ((value = cli_option(argc, argv, &i, "--out", &missing))) {
      out_dir = value;
    } else if ((value = cli_option(argc, argv, &i, "--format", &missing))) {
      if (!strcmp(value, "json")) json = 1;
      else if (strcmp(value, "table")) {
        cli_error("response: unknown format '%s' (table or json)", value);
        return LHD_EXIT_USAGE;
      }
    } else if ((value = cli_option(argc, argv, &i, "--method", &missing))) {
      if (strcmp(value, "covariance") && strcmp(value, "frequency")) {
        cli_error("response: unknown method '%s' (covariance or frequency)", value);
        return LHD_EXIT_USAGE;
      }
      method_name = value;
    } else if (!strcmp(argv[i], "--bodies")) {
      bodies = 1;
    } else if ((value = cli_option(argc, argv, &i, "--set", &missing))) {
      if (cli_settings_add(&settings, "response", value)) return LHD_EXIT_USAGE;
    } else if ((value = cli_option(argc, argv, &i, "--threads", &missing))) {
      if (cli_parse_long(value, 1, 1024, &threads)) {
        cli_error("response: --threads needs a positive integer, found '%s'", value);
        return LHD_EXIT_USAGE;
      }
    } else if (cli_other_argument("response", argv[i], missing, usage_text, &study_path)) {
      return LHD_EXIT_USAGE;
    }
  }
  if (!study_path || (report && !out_dir)) {
    if (report && study_path) cli_error("response: --report needs --out DIR");
    else fputs(usage_text, stderr);
    return LHD_EXIT_USAGE;
  }
  lhd_diag message;
  char resolved[4096];
  lhd_study st;
  const char *path = cli_resolve_input(study_path, resolved, sizeof resolved);
  if (lhd_study_file_load(path, &st, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (cli_settings_apply(&settings, "response", &st.vehicle)) {
    lhd_study_free(&st);
    return LHD_EXIT_FAILURE;
  }
  lhd_response_run_options ro = {
      .control = {.threads = (int)threads},
      .method = strcmp(method_name, "frequency") ? LHD_RESPONSE_COVARIANCE
                                                 : LHD_RESPONSE_FREQUENCY,
      .psd = out_dir != NULL,
      .bodies = bodies};
  lhd_response_run_result res;
  if (lhd_response_run(&st, &ro, &res, &message)) {
    cli_error("response: %s", message.text);
    lhd_study_free(&st);
    return LHD_EXIT_FAILURE;
  }
  const lhd_ensemble_result *r = &res.ensemble;
  int scenario_failed = !r->exposure_valid, status = LHD_OK;
  for (size_t s = 0; s < r->n_scenarios; s++)
    if (r->status[s]) {
      scenario_failed = 1;
      cli_error("response: scenario %s: %s", st.ensemble.scenarios[s].name, r->reason[s].text);
    } else if (res.has_transmission && res.transmission.status[s]) {
      scenario_failed = 1;
      cli_error("response: scenario %s: seat transmission: %s", st.ensemble.scenarios[s].name,
                res.transmission.reason[s].text);
    }
  /* a failed run writes nothing: the folder only when every scenario was evaluated */
  if (out_dir) {
    if (scenario_failed) {
      cli_error("response: nothing written to %s: a scenario failed", out_dir);
    } else {
      for (size_t s = 0; s < r->n_scenarios && !status; s++)
        if ((status = res.psd_status[s]))
          cli_error("response: scenario %s: seat PSD: %s", st.ensemble.scenarios[s].name,
                    lhd_strerror(status));
      if (!status) status = write_outputs(out_dir, &st, &res, method_name);
    }
  }
  if (!status) {
    if (json) status = write_summary_json(stdout, &st, &res, method_name);
    else {
      print_table(&st, &res);
      if (bodies) print_bodies(&st, &res);
    }
  }
  int failed = status || scenario_failed;
  lhd_response_run_result_free(&res);
  lhd_study_free(&st);
  if (failed) return LHD_EXIT_FAILURE;
  return report ? cli_report_after("response", out_dir) : LHD_EXIT_OK;
}
