/* lhdopt simulate on a working cycle (cmd_simulate_cycle.h). */
#define _POSIX_C_SOURCE 200809L
#include "cmd_simulate_cycle.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_timeseries.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_csv.h"
#include "lhd_cycle_file.h"
#include "lhd_cycle_run.h"
#include "lhd_error.h"
#include "lhd_json.h"
#include "lhd_model.h"
#include "lhd_output_dir.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"
#include "lhd_wbv.h"
#include "lhd_wbv_json.h"

static const char *const axis_names[LHD_WBV_AXES] = {"x", "y", "z"};

typedef struct {
  lhd_study study;
  lhd_simulation_spec spec;
  lhd_cycle_set cycles;
  const lhd_cycle *cycle;
  lhd_cycle_run_result res;
  lhd_model model;             /* the first phase's, for the column names */
  FILE *csv;
  cli_progress progress;
} cycle_run;

int cli_study_has_cycle(const char *path, const char *name, char *names, size_t size) {
  lhd_study study;
  lhd_cycle_set set;
  lhd_diag why = {0};
  int found = 0;
  if (names && size) names[0] = '\0';
  if (!lhd_study_file_load(path, &study, &why)) {
    if (!lhd_cycle_file_load(path, &study, &set, &why)) {
      found = lhd_cycle_find(&set, name) != NULL;
      for (size_t c = 0, used = 0; names && c < set.n_cycles && used < size; c++) {
        int n = snprintf(names + used, size - used, " %s", set.cycles[c].name);
        used += n > 0 ? (size_t)n : 0;
      }
      lhd_cycle_set_free(&set);
    } else {
      cli_error("%s", why.text);
      found = -1;
    }
    lhd_study_free(&study);
  }
  return found;
}

static int on_sample(size_t phase, const lhd_simulate_sample *smp, void *user) {
  cycle_run *r = user;
  if (!r->csv) return 0;
  cli_timeseries_row(r->csv, smp, r->spec.n_end_stops, r->model.n_contacts, r->res.has_bucket);
  fprintf(r->csv, ",%zu\n", phase + 1);
  return ferror(r->csv) ? 1 : 0;
}

static void on_progress(void *user, const char *message) {
  cycle_run *r = user;
  cli_progress_update(&r->progress, "simulate: %s", message);
}

static void csv_header(const cycle_run *r, FILE *out) {
  cli_timeseries_header(out, &r->study.vehicle, r->spec.end_stops, r->spec.n_end_stops,
                        &r->model, r->res.has_bucket);
  fputs(",phase\n", out);
}

static void phases_row(FILE *out, const char *name, size_t index, const char *load_case,
                       const lhd_cycle_part *p) {
  lhd_csv_text(out, name, 1);
  fprintf(out, ",%zu", index);
  lhd_csv_text(out, load_case, 0);
  lhd_csv_number(out, p->start_s, 0);
  lhd_csv_number(out, p->duration_s, 0);
  lhd_csv_number(out, p->speed_m_s, 0);
  lhd_csv_number(out, p->distance_m, 0);
  fprintf(out, ",%zu", p->obstacles);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_csv_number(out, p->axis[a].weighted_rms_m_s2, 0);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_csv_number(out, p->axis[a].vdv_m_s175, 0);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_csv_number(out, p->axis[a].mtvv_m_s2, 0);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_csv_number(out, p->axis[a].peak_m_s2, 0);
  for (int a = 0; a < LHD_WBV_AXES; a++) lhd_csv_number(out, p->axis[a].crest_factor, 0);
  fprintf(out, ",%zu", p->end_stop_impacts);
  lhd_csv_number(out, p->dz_m_s2, 0);
  fprintf(out, ",%zu", p->peaks);
  lhd_csv_number(out, p->sum_peak6, 0);
  lhd_csv_number(out, p->min_tyre_load_N, 0);
  fprintf(out, ",%zu", p->lift_offs);
  lhd_csv_number(out, p->max_stop_force_N, 0);
  fputc('\n', out);
}

static int write_phases(FILE *out, const void *ctx) {
  const cycle_run *r = ctx;
  const lhd_vehicle *veh = &r->study.vehicle;
  fputs("phase,index,load_case,start_s,duration_s,speed_m_per_s,distance_m,obstacles", out);
  static const char *const groups[] = {"aw_%s_m_per_s2", "vdv_%s_m_per_s1_75",
                                       "mtvv_%s_m_per_s2", "peak_%s_m_per_s2",
                                       "crest_factor_%s"};
  for (size_t g = 0; g < 5; g++)
    for (int a = 0; a < LHD_WBV_AXES; a++) {
      fputc(',', out);
      fprintf(out, groups[g], axis_names[a]);
    }
  fputs(",end_stop_impacts,dz_m_per_s2,peaks,sum_peak6_m6_per_s12,min_tyre_load_N,lift_offs,"
        "max_stop_force_N\n", out);
  for (size_t i = 0; i < r->res.n_phases; i++) {
    const lhd_cycle_phase *p = &r->cycle->phases[i];
    phases_row(out, p->name, i + 1, veh->load_cases[p->load_case].name, &r->res.phases[i]);
  }
  phases_row(out, "cycle", 0, "all", &r->res.cycle);
  return ferror(out) ? LHD_EIO : LHD_OK;
}

static void json_part(lhd_json *j, const lhd_cycle_part *p) {
  lhd_json_member_number(j, "start_s", p->start_s);
  lhd_json_member_number(j, "duration_s", p->duration_s);
  lhd_json_member_integer(j, "samples", (long long)p->samples);
  lhd_json_member_number(j, "speed_m_per_s", p->speed_m_s);
  lhd_json_member_number(j, "distance_m", p->distance_m);
  lhd_json_member_integer(j, "obstacles", (long long)p->obstacles);
  lhd_wbv_json_axes(j, p->axis, lhd_wbv_health_weighting, lhd_wbv_health_k, NULL, NULL);
  lhd_json_member_integer(j, "end_stop_impacts", (long long)p->end_stop_impacts);
  lhd_json_member_number(j, "max_stop_force_N", p->max_stop_force_N);
  lhd_json_member_number(j, "max_end_stop_travel_m", p->max_travel_m);
  lhd_json_member_number(j, "min_tyre_load_N", p->min_tyre_load_N);
  lhd_json_member_integer(j, "lift_offs", (long long)p->lift_offs);
  lhd_json_member_number(j, "dz_m_per_s2", p->dz_m_s2);
  lhd_json_member_integer(j, "peaks", (long long)p->peaks);
  lhd_json_member_number(j, "sum_peak6_m6_per_s12", p->sum_peak6);
  lhd_json_member_integer(j, "steps", p->steps);
  lhd_json_member_integer(j, "rhs_evals", p->rhs_evals);
}

static int write_metrics(FILE *out, const void *ctx) {
  const cycle_run *r = ctx;
  const lhd_vehicle *veh = &r->study.vehicle;
  const lhd_cycle_run_result *res = &r->res;
  lhd_json j;
  lhd_json_init(&j, out);
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "study", r->study.name);
  lhd_json_member_string(&j, "vehicle", veh->name);
  lhd_json_member_number(&j, "exposure_hours", r->cycle->hours);
  lhd_json_member_number(&j, "duration_s", res->cycle.duration_s);
  lhd_json_member_number(&j, "rate_hz", res->rate_hz);
  lhd_json_member_integer(&j, "samples", (long long)res->cycle.samples);
  lhd_json_member_integer(&j, "seed", (long long)res->seed);
  lhd_json_member_number(&j, "warmup_s", r->spec.warmup_s);
  cli_timeseries_json_units(&j);
  lhd_json_key(&j, "phases");
  lhd_json_array_begin(&j);
  for (size_t i = 0; i < res->n_phases; i++) {
    const lhd_cycle_phase *p = &r->cycle->phases[i];
    lhd_json_object_begin(&j);
    lhd_json_member_string(&j, "name", p->name);
    lhd_json_member_string(&j, "load_case", veh->load_cases[p->load_case].name);
    lhd_json_member_string(&j, "road", p->has_road           ? p->road_label
                                       : r->cycle->has_road ? r->cycle->road_label
                                                            : "none");
    json_part(&j, &res->phases[i]);
    lhd_json_object_end(&j);
  }
  lhd_json_array_end(&j);
  lhd_json_key(&j, "cycle");
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "name", r->cycle->name);
  json_part(&j, &res->cycle);
  lhd_json_object_end(&j);
  lhd_json_key(&j, "daily");
  lhd_json_object_begin(&j);
  lhd_json_member_number(&j, "hours", r->cycle->hours);
  lhd_json_member_number(&j, "cycles_per_day", res->cycles_per_day);
  lhd_wbv_json_axes(&j, res->cycle.axis, lhd_wbv_health_weighting, lhd_wbv_health_k,
                    res->exposure.a8_axis_m_s2, res->exposure.vdv_axis_m_s175);
  lhd_json_member_number(&j, "vector_sum", res->vector_sum_m_s2);
  lhd_json_member_number(&j, "a8", res->exposure.a8_m_s2);
  lhd_json_member_string(&j, "a8_axis", axis_names[res->exposure.a8_axis]);
  lhd_json_member_number(&j, "vdv8", res->exposure.vdv_m_s175);
  lhd_json_member_string(&j, "vdv8_axis", axis_names[res->exposure.vdv_axis]);
  lhd_json_member_number(&j, "end_stop_impacts_per_day", res->impacts_per_day);
  lhd_iso2631_5_dose dose = {res->cycle.samples, res->cycle.duration_s, res->cycle.peaks,
                             NAN, res->cycle.sum_peak6, res->cycle.dz_m_s2};
  lhd_wbv_json_iso2631_5(&j, &dose, &res->iso2631_5);
  lhd_json_object_end(&j);
  lhd_json_key(&j, "road_profile");
  if (res->has_road) {
    lhd_json_object_begin(&j);
    lhd_json_member_number(&j, "reference_speed_m_per_s", res->reference_speed_m_s);
    lhd_json_member_number(&j, "n_min_cycles_per_m", res->road.n_min_cycles_per_m);
    lhd_json_member_number(&j, "n_max_cycles_per_m", res->road.n_max_cycles_per_m);
    lhd_json_member_integer(&j, "points", (long long)res->road.points);
    lhd_json_member_number(&j, "dx_m", res->road.dx_m);
    lhd_json_object_end(&j);
  } else {
    lhd_json_null(&j);
  }
  lhd_json_object_end(&j);
  return lhd_json_finish(&j);
}

static void print_summary(const cycle_run *r) {
  const lhd_vehicle *veh = &r->study.vehicle;
  const lhd_cycle_run_result *res = &r->res;
  printf("study %s, vehicle %s, cycle %s: %zu phases, %.6g s, %.4g m at %g Hz, seed %llu\n\n",
         r->study.name, veh->name, r->cycle->name, res->n_phases, res->cycle.duration_s,
         res->cycle.distance_m, res->rate_hz, (unsigned long long)res->seed);
  printf("%-16s %-16s %7s %6s %8s %8s %8s %8s %8s %6s %7s %7s\n", "phase", "load case", "T",
         "km/h", "aw_x", "aw_y", "aw_z", "VDV_x", "VDV_z", "CF_z", "stops", "Dz");
  for (size_t i = 0; i <= res->n_phases; i++) {
    const lhd_cycle_part *p = i < res->n_phases ? &res->phases[i] : &res->cycle;
    const char *name = i < res->n_phases ? r->cycle->phases[i].name : "cycle";
    const char *lc = i < res->n_phases ? veh->load_cases[r->cycle->phases[i].load_case].name : "";
    printf("%-16.16s %-16.16s %7.2f %6.1f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %7zu %7.3f\n", name,
           lc, p->duration_s, p->speed_m_s * 3.6, p->axis[0].weighted_rms_m_s2,
           p->axis[1].weighted_rms_m_s2, p->axis[2].weighted_rms_m_s2, p->axis[0].vdv_m_s175,
           p->axis[2].vdv_m_s175, p->axis[2].crest_factor, p->end_stop_impacts, p->dz_m_s2);
  }
  printf("(m/s^2, gravity excluded, no k; VDV m/s^1.75; stops: end-stop impacts; Dz m/s^2)\n\n");
  printf("a day of %.3g h of this cycle (%.1f cycles): A(8) %.3f m/s^2 (axis %s), VDV(8) %.3f "
         "m/s^1.75 (axis %s), %.4g end-stop impacts\n",
         r->cycle->hours, res->cycles_per_day, res->exposure.a8_m_s2,
         axis_names[res->exposure.a8_axis], res->exposure.vdv_m_s175,
         axis_names[res->exposure.vdv_axis], res->impacts_per_day);
  const lhd_iso2631_5_risk *iso = &res->iso2631_5;
  printf("ISO 2631-5 (z): Dz %.4g m/s^2 over the cycle (%zu peaks), Dzd %.4g m/s^2, Sd %.3g "
         "MPa;\n  %s from %g for %u years at %g days: R %.3g, P(injury) %.3g\n",
         res->cycle.dz_m_s2, res->cycle.peaks, iso->dzd_m_s2, iso->sd_mpa,
         lhd_iso2631_5_sex_name(iso->person.sex), iso->person.start_age_years, iso->person.years,
         iso->person.days_per_year, iso->r, iso->p_injury);
  printf("integrator: %ld steps, %ld right-hand sides\n", res->cycle.steps, res->cycle.rhs_evals);
}

static void cycle_run_free(cycle_run *r) {
  lhd_cycle_run_result_free(&r->res);
  lhd_model_free(&r->model);
  lhd_cycle_set_free(&r->cycles);
  lhd_simulation_file_free(&r->spec);
  lhd_study_free(&r->study);
}

int cli_simulate_cycle(const cycle_cli_options *o) {
  cycle_run r;
  memset(&r, 0, sizeof r);
  lhd_diag message = {0};
  char resolved[4096];
  const char *path = cli_resolve_input(o->study_path, resolved, sizeof resolved);
  int rc;
  if (lhd_study_file_load(path, &r.study, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (cli_settings_apply(o->settings, "simulate", &r.study.vehicle) ||
      (rc = lhd_simulation_file_load(path, &r.study.vehicle, &r.spec, &message)) ||
      (rc = lhd_cycle_file_load(path, &r.study, &r.cycles, &message))) {
    if (message.text[0]) cli_error("%s", message.text);
    cycle_run_free(&r);
    return LHD_EXIT_FAILURE;
  }
  if (!(r.cycle = lhd_cycle_find(&r.cycles, o->cycle))) {
    cli_error("simulate: study %s has no cycle '%s'", r.study.name, o->cycle);
    cycle_run_free(&r);
    return LHD_EXIT_FAILURE;
  }
  if ((rc = lhd_model_assemble(&r.study.vehicle, r.cycle->phases[0].load_case, &r.model,
                               &message))) {
    cli_error("simulate: %s", message.text);
    cycle_run_free(&r);
    return LHD_EXIT_FAILURE;
  }
  r.res.has_bucket = lhd_cycle_run_has_bucket(r.cycle);
  lhd_output_dir *od = NULL;
  lhd_atomic_file *ts = NULL;
  char ts_path[4096] = "";
  if (o->out_dir) {
    if ((rc = lhd_output_dir_begin(o->out_dir, &od)) != LHD_OK) {
      cli_error("simulate: cannot create directory %s: %s", o->out_dir,
                lhd_atomic_file_strerror(rc, errno));
      cycle_run_free(&r);
      return LHD_EXIT_FAILURE;
    }
    cli_join_path(ts_path, sizeof ts_path, o->out_dir, "timeseries.csv");
    if (cli_stage_stream(od, "simulate", "timeseries.csv", &ts)) {
      lhd_output_dir_abort(od);
      cycle_run_free(&r);
      return LHD_EXIT_FAILURE;
    }
    r.csv = lhd_atomic_file_stream(ts);
    csv_header(&r, r.csv);
  }
  lhd_run_control control = {.progress = on_progress, .progress_user = &r};
  lhd_cycle_run_options ro = {.override_seed = o->seed_given, .seed = o->seed,
                              .study_path = path, .person = o->person};
  lhd_diag why = {0};
  cli_progress_start(&r.progress);
  rc = lhd_cycle_run(&r.study, &r.spec, r.cycle, &ro, &control, on_sample, &r, &r.res, &why);
  cli_progress_end(&r.progress);
  if (rc) {
    if (rc == LHD_EINTERRUPTED && r.csv && ferror(r.csv)) {
      rc = lhd_atomic_file_finish(ts, LHD_EIO);
      cli_error("simulate: cannot write %s: %s", ts_path, lhd_atomic_file_strerror(rc, errno));
    } else {
      cli_error(rc == LHD_EPARSE ? "%s" : "simulate: %s", why.text);
      lhd_atomic_file_abort(ts);
    }
    lhd_output_dir_abort(od);
    cycle_run_free(&r);
    return LHD_EXIT_FAILURE;
  }
  if (o->out_dir) {
    r.csv = NULL;
    if ((rc = lhd_atomic_file_commit(ts)))
      cli_error("simulate: cannot write %s: %s", ts_path, lhd_atomic_file_strerror(rc, errno));
    if (!rc) rc = cli_stage_file(od, "simulate", "phases.csv", write_phases, &r);
    if (!rc) rc = cli_stage_file(od, "simulate", "metrics.json", write_metrics, &r);
    if (rc) {
      lhd_output_dir_abort(od);
      cycle_run_free(&r);
      return LHD_EXIT_FAILURE;
    }
    if ((rc = lhd_output_dir_commit(od)) != LHD_OK) {
      cli_error("simulate: cannot replace %s: %s", o->out_dir, lhd_atomic_file_strerror(rc, errno));
      cycle_run_free(&r);
      return LHD_EXIT_FAILURE;
    }
  }
  print_summary(&r);
  cycle_run_free(&r);
  if (fflush(stdout) != 0) {
    cli_error("simulate: writing the output failed");
    return LHD_EXIT_FAILURE;
  }
  return LHD_EXIT_OK;
}
