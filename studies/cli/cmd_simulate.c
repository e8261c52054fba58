/* lhdopt simulate - time-domain run (SUNDIALS CVODE) of one scenario of a study: synthesized
 * ISO 8608 road and operating forces, bucket loading impacts, seat end-stops, tyre lift-off;
 * ISO 2631-1 metrics of the 500 Hz seat-pad output (docs/simulation.md). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cli_timeseries.h"
#include "cli_util.h"
#include "cmd_simulate_cycle.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_csv.h"
#include "lhd_error.h"
#include "lhd_iso2631_5.h"
#include "lhd_json.h"
#include "lhd_model.h"
#include "lhd_output_dir.h"
#include "lhd_profile.h"
#include "lhd_run.h"
#include "lhd_simulate.h"
#include "lhd_simulate_run.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"
#include "lhd_wbv.h"
#include "lhd_wbv_json.h"

static const char usage_text[] =
    "usage: lhdopt simulate STUDY.yaml --scenario NAME [--duration S] [--seed N] [--out DIR]\n"
    "                       [--set NAME=VALUE ...] [--report]\n"
    "                       [--sex male|female] [--start-age Y] [--years N] [--days-per-year D]\n"
    "       lhdopt simulate STUDY.yaml --cycle NAME [--seed N] [--out DIR] [--set ...]\n"
    "                       [--sex ...] [--start-age ...] [--years ...] [--days-per-year ...]\n\n"
    "Time-domain simulation (SUNDIALS CVODE, BDF) of one scenario of the study: the vehicle in\n"
    "the scenario's load case driving over a synthesized ISO 8608 road (seeded; same track\n"
    "coherence and wheelbase delay as `lhdopt response`) at the scenario's speed (it sets the\n"
    "rolling tyres' slip dampers), with the vehicle's operating forces (synthesized from their\n"
    "spectra, same seed), bucket loading impacts, seat end-stops, tyre lift-off and optional\n"
    "seat friction as the study's `simulation:` section sets them (defaults without it:\n"
    "docs/simulation.md). The seat-pad acceleration is sampled at 500 Hz and evaluated like a\n"
    "measured log (ISO 2631-1: x, y Wd, z Wk; r.m.s., peak, crest factor, VDV, MTVV), with\n"
    "end-stop impacts and the minimum tyre load; and by ISO 2631-5:2018 (multiple shocks): the\n"
    "spinal acceleration dose Dz of the seat z acceleration, its daily dose Dzd over the\n"
    "scenario's hours, the daily compressive stress Sd, R and the probability of lumbar injury\n"
    "(Annex C) for the person below.\n\n"
    "  --scenario NAME  the scenario to run (required), or a cycle of the study's cycles:\n"
    "  --cycle NAME     a working cycle (its phases back to back; DIR gets also phases.csv)\n"
    "  --duration S     simulated time, s (default: simulation.duration, else 60)\n"
    "  --set N=V        set the vehicle's named parameter N to V first (seat.kz=6000; repeatable)\n"
    "  --seed N         road and operating-force seed, 0 <= N <= 2^53 (default:\n"
    "                   simulation.seed, else 1)\n"
    "  --out DIR        write DIR/timeseries.csv (t_s, seat ax/ay/az_m_per_s2, end-stop travel\n"
    "                   and force, tyre loads) and DIR/metrics.json; DIR is replaced as a\n"
    "                   whole on success and left as it was on a failure\n"
    "  --report         also write DIR/report.html and DIR/figures/ (as lhdopt report DIR;\n"
    "                   needs --out)\n"
    "  --sex S, --start-age Y, --years N, --days-per-year D\n"
    "                   ISO 2631-5 Annex C person: sex, age at the start of the exposure,\n"
    "                   years of exposure, exposure days a year (default male, 20, 40, 240)\n\n"
    "STUDY may name a bundled study (default.yaml). Accelerations exclude gravity. Progress\n"
    "goes to stderr (live on a terminal, a line every 10 s otherwise). Exit 0 ok, 1 failure\n"
    "(bad input, integrator failure: its time and reason are reported, no files are left), 2\n"
    "usage error.\n";

static const char *const axis_names[LHD_WBV_AXES] = {"x", "y", "z"};


typedef struct {
  const char *study_path, *scenario, *out_dir;
  int cycle;           /* --cycle: the name is a cycle's */
  double duration_s;   /* 0: from the file */
  int seed_given;
  uint64_t seed;
  cli_settings settings; /* --set NAME=VALUE */
  lhd_iso2631_5_person person; /* ISO 2631-5 Annex C inputs */
  char cycle_names[LHD_DIAG_TEXT_MAX]; /* the study's cycles, each after a space */
} options;

static int usage(const char *fmt, const char *arg) {
  fputs("lhdopt: simulate: ", stderr);
  fprintf(stderr, fmt, arg);
  fputs("\nsee 'lhdopt simulate --help'\n", stderr);
  return LHD_EXIT_USAGE;
}

/* Returns -1 to go on, or an exit status. */
static int parse_args(int argc, char **argv, options *o) {
  memset(o, 0, sizeof *o);
  o->person = (lhd_iso2631_5_person)LHD_ISO2631_5_PERSON_DEFAULT;
  static const char *const person_options[] = {"--sex", "--start-age", "--years",
                                               "--days-per-year"};
  for (int i = 1; i < argc; i++) {
    int missing = 0, person = -1;
    const char *value;
    for (int k = 0; k < 4 && person < 0 && !missing; k++)
      if ((value = cli_option(argc, argv, &i, person_options[k], &missing))) person = k;
    if (missing) return usage("option %s needs a value", argv[i]);
    if (person >= 0) {
      lhd_diag why;
      if (lhd_iso2631_5_person_option(&o->person, person_options[person] + 2, value, &why))
        return usage("%s", why.text);
    } else if (cli_is_help(argv[i])) {
      fputs(usage_text, stdout);
      return LHD_EXIT_OK;
    } else if ((value = cli_option(argc, argv, &i, "--scenario", &missing))) {
      o->scenario = value;
    } else if ((value = cli_option(argc, argv, &i, "--cycle", &missing))) {
      o->scenario = value;
      o->cycle = 1;
    } else if ((value = cli_option(argc, argv, &i, "--out", &missing))) {
      o->out_dir = value;
    } else if ((value = cli_option(argc, argv, &i, "--duration", &missing))) {
      if (cli_parse_double(value, &o->duration_s) || !(o->duration_s > 0.0) ||
          o->duration_s > 86400.0)
        return usage("--duration wants a time in s, 0 < S <= 86400, not '%s'", value);
    } else if ((value = cli_option(argc, argv, &i, "--set", &missing))) {
      if (cli_settings_add(&o->settings, "simulate", value)) return LHD_EXIT_USAGE;
    } else if ((value = cli_option(argc, argv, &i, "--seed", &missing))) {
      char *end;
      errno = 0;
      unsigned long long s = strtoull(value, &end, 10);
      if (end == value || *end || errno || value[0] == '-' || s > 9007199254740992ull)
        return usage("--seed wants a whole number 0 <= N <= 2^53, not '%s'", value);
      o->seed = (uint64_t)s;
      o->seed_given = 1;
    } else if (cli_other_argument("simulate", argv[i], missing, usage_text, &o->study_path)) {
      return LHD_EXIT_USAGE;
    }
  }
  if (!o->study_path) return usage("%s", "missing STUDY.yaml");
  if (!o->scenario) return usage("%s", "missing --scenario NAME");
  return -1;
}

/* ---- the run */

typedef struct {
  lhd_study study;
  lhd_simulation_spec spec;
  lhd_simulate_run_setup setup;
  lhd_simulate_run_result res;
  FILE *csv;           /* timeseries stream or NULL */
  cli_progress progress;
} run;

static int on_sample(const lhd_simulate_sample *smp, void *user) {
  run *r = user;
  if (!r->csv) return 0;
  cli_timeseries_row(r->csv, smp, r->setup.config.n_end_stops, r->setup.model.n_contacts,
                     r->setup.has_bucket);
  fputc('\n', r->csv);
  return ferror(r->csv) ? 1 : 0;
}

static void on_progress(void *user, const char *message) {
  run *r = user;
  cli_progress_update(&r->progress, "simulate: %s", message);
}

static void csv_header(const run *r, FILE *out) {
  const lhd_simulate_run_setup *su = &r->setup;
  cli_timeseries_header(out, &r->study.vehicle, su->config.end_stops, su->config.n_end_stops,
                        &su->model, su->has_bucket);
  fputc('\n', out);
}

static int write_metrics(FILE *out, const void *ctx) {
  const run *r = ctx;
  const lhd_vehicle *veh = &r->study.vehicle;
  const lhd_simulate_run_setup *su = &r->setup;
  const lhd_simulate_result *res = &r->res.sim;
  lhd_json j;
  lhd_json_init(&j, out);
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "study", r->study.name);
  lhd_json_member_string(&j, "vehicle", veh->name);
  lhd_json_member_string(&j, "scenario", su->scenario->name);
  lhd_json_member_string(&j, "load_case", veh->load_cases[su->scenario->load_case].name);
  lhd_json_member_string(&j, "road", su->scenario->road.label);
  lhd_json_member_number(&j, "gd_n0_m3", su->scenario->road.gd_n0_m3);
  lhd_json_member_number(&j, "speed_kmh", su->scenario->speed_m_s * 3.6);
  lhd_json_member_number(&j, "exposure_hours", su->scenario->hours);
  lhd_json_member_number(&j, "duration_s", res->duration_s);
  lhd_json_member_number(&j, "rate_hz", res->rate_hz);
  lhd_json_member_integer(&j, "samples", (long long)res->samples);
  lhd_json_member_integer(&j, "seed", (long long)su->seed);
  lhd_json_member_number(&j, "warmup_s", su->config.warmup_s);
  cli_timeseries_json_units(&j);
  lhd_wbv_json_axes(&j, res->axis, lhd_wbv_health_weighting, lhd_wbv_health_k,
                    r->res.exposure.a8_axis_m_s2, r->res.exposure.vdv_axis_m_s175);
  lhd_json_member_number(&j, "vector_sum", r->res.vector_sum_m_s2);
  lhd_json_member_number(&j, "a8", r->res.exposure.a8_m_s2);
  lhd_json_member_string(&j, "a8_axis", axis_names[r->res.exposure.a8_axis]);
  lhd_json_member_number(&j, "vdv8", r->res.exposure.vdv_m_s175);
  lhd_json_member_string(&j, "vdv8_axis", axis_names[r->res.exposure.vdv_axis]);
  lhd_json_member_integer(&j, "end_stop_impacts", (long long)res->end_stop_impacts);
  lhd_json_member_number(&j, "min_tyre_load_N", res->min_tyre_load_N);
  lhd_wbv_json_iso2631_5(&j, &r->res.dose_z, &r->res.iso2631_5);
  lhd_json_key(&j, "end_stops");
  lhd_json_array_begin(&j);
  for (size_t e = 0; e < su->config.n_end_stops; e++) {
    const lhd_simulate_end_stop *st = &su->config.end_stops[e];
    lhd_json_object_begin(&j);
    lhd_json_member_string(&j, "connection", veh->connections[st->connection].name);
    lhd_json_member_string(&j, "axis", lhd_dof_name(st->axis));
    lhd_json_member_number(&j, "compression_m", st->compression_m);
    lhd_json_member_number(&j, "extension_m", st->extension_m);
    lhd_json_member_number(&j, "stiffness_N_per_m", st->stiffness_N_per_m);
    lhd_json_member_number(&j, "damping_N_s_per_m", st->damping_N_s_per_m);
    lhd_json_member_integer(&j, "impacts", (long long)r->res.stop_impacts[e]);
    lhd_json_object_end(&j);
  }
  lhd_json_array_end(&j);
  lhd_json_member_number(&j, "max_stop_force_N", res->max_stop_force_N);
  lhd_json_member_number(&j, "max_end_stop_travel_m", res->max_travel_m);
  lhd_json_key(&j, "tyres");
  lhd_json_object_begin(&j);
  lhd_json_key(&j, "lift_off_modelled");
  lhd_json_bool(&j, su->config.tyre_lift_off);
  lhd_json_member_number(&j, "min_load_N", res->min_tyre_load_N);
  lhd_json_key(&j, "min_load_contact");
  if (res->min_tyre_contact >= 0)
    lhd_json_string(&j, veh->connections[su->model.contact_connection[res->min_tyre_contact]].name);
  else lhd_json_null(&j);
  lhd_json_member_number(&j, "min_load_time_s", res->min_tyre_load_time_s);
  lhd_json_member_integer(&j, "lift_offs", (long long)res->lift_offs);
  lhd_json_key(&j, "static_load_N");
  lhd_json_object_begin(&j);
  for (size_t p = 0; p < su->model.n_contacts; p++) {
    int c = su->model.contact_connection[p];
    lhd_json_member_number(&j, veh->connections[c].name,
                           su->model.static_force[(size_t)c * 6 + LHD_DOF_Z]);
  }
  lhd_json_object_end(&j);
  lhd_json_object_end(&j);
  lhd_json_key(&j, "bucket");
  if (su->has_bucket) {
    lhd_json_object_begin(&j);
    lhd_json_member_string(&j, "body", veh->bodies[su->bucket.body].name);
    lhd_json_key(&j, "point_m");
    lhd_json_array_begin(&j);
    for (int a = 0; a < 3; a++) lhd_json_number(&j, su->bucket.point_m[a]);
    lhd_json_array_end(&j);
    lhd_json_member_integer(&j, "passes", (long long)su->bucket.passes);
    lhd_json_member_number(&j, "mass_per_pass_kg", su->bucket.mass_kg);
    lhd_json_member_number(&j, "drop_height_m", su->bucket.drop_height_m);
    lhd_json_member_number(&j, "contact_time_s", su->bucket.contact_time_s);
    lhd_json_member_number(&j, "first_s", su->bucket.first_s);
    lhd_json_member_number(&j, "interval_s", su->bucket.interval_s);
    lhd_json_key(&j, "add_weight");
    lhd_json_bool(&j, su->bucket.add_weight);
    lhd_json_member_number(&j, "impulse_N_s", su->bucket_impulse_N_s);
    lhd_json_member_number(&j, "peak_force_N", su->bucket_peak_N);
    lhd_json_object_end(&j);
  } else {
    lhd_json_null(&j);
  }
  lhd_json_key(&j, "road_profile");
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "amplitudes",
                         r->spec.road_amplitudes == LHD_PROFILE_GAUSSIAN ? "gaussian" : "fixed");
  lhd_json_member_number(&j, "n_min_cycles_per_m", su->road.n_min_cycles_per_m);
  lhd_json_member_number(&j, "n_max_cycles_per_m", su->road.n_max_cycles_per_m);
  lhd_json_member_number(&j, "f_max_hz", su->road.f_max_hz);
  lhd_json_member_integer(&j, "points", (long long)su->road.points);
  lhd_json_member_number(&j, "dx_m", su->road.dx_m);
  lhd_json_object_end(&j);
  lhd_json_key(&j, "integrator");
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "method",
                         "CVODE BDF, Newton, dense direct linear solver, analytic Jacobian");
  lhd_json_member_number(&j, "rtol", su->config.rtol);
  lhd_json_member_number(&j, "atol", su->config.atol);
  lhd_json_member_number(&j, "max_step_s", su->config.max_step_s);
  lhd_json_member_integer(&j, "steps", res->steps);
  lhd_json_member_integer(&j, "rhs_evals", res->rhs_evals);
  lhd_json_member_integer(&j, "jac_evals", res->jac_evals);
  lhd_json_member_integer(&j, "events", res->events);
  lhd_json_object_end(&j);
  lhd_json_object_end(&j);
  return lhd_json_finish(&j);
}

static void print_summary(const run *r) {
  const lhd_vehicle *veh = &r->study.vehicle;
  const lhd_simulate_run_setup *su = &r->setup;
  const lhd_simulate_result *res = &r->res.sim;
  const lhd_scenario *sc = su->scenario;
  printf("study %s, vehicle %s, scenario %s (%s, road %s, %.1f km/h): %.6g s at %g Hz, "
         "seed %llu\n\n",
         r->study.name, veh->name, sc->name, veh->load_cases[sc->load_case].name, sc->road.label,
         sc->speed_m_s * 3.6, res->duration_s, res->rate_hz, (unsigned long long)su->seed);
  printf("%-4s %-4s %4s %10s %10s %10s %8s %10s %10s\n", "axis", "W", "k", "rms", "aw", "peak",
         "CF", "VDV", "MTVV");
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    const lhd_wbv_axis_metrics *m = &res->axis[a];
    printf("%-4s %-4s %4.1f %10.4f %10.4f %10.4f %8.3f %10.4f %10.4f\n", axis_names[a],
           lhd_weighting_name((enum lhd_weighting)lhd_wbv_health_weighting[a]),
           lhd_wbv_health_k[a], m->rms_m_s2, m->weighted_rms_m_s2, m->peak_m_s2, m->crest_factor,
           m->vdv_m_s175, m->mtvv_m_s2);
  }
  printf("(m/s^2, gravity excluded; VDV m/s^1.75)\n\n");
  printf("end-stop impacts: %zu", res->end_stop_impacts);
  for (size_t e = 0; e < su->config.n_end_stops; e++)
    printf("%s%s %s %zu", e ? ", " : " (",
           veh->connections[su->config.end_stops[e].connection].name,
           lhd_dof_name(su->config.end_stops[e].axis), r->res.stop_impacts[e]);
  printf("%s; max travel %.4g m, max stop force %.4g N\n", su->config.n_end_stops ? ")" : "",
         res->max_travel_m, res->max_stop_force_N);
  if (res->min_tyre_contact >= 0)
    printf("tyre loads: minimum %.6g N (%s at t = %.4g s); lift-offs %zu%s\n",
           res->min_tyre_load_N,
           veh->connections[su->model.contact_connection[res->min_tyre_contact]].name,
           res->min_tyre_load_time_s, res->lift_offs,
           su->config.tyre_lift_off ? "" : " (lift-off not modelled)");
  if (su->has_bucket) {
    printf("bucket: %zu passes of %.6g kg from %.3g m, half-sine %.3g s: impulse %.6g N s, "
           "peak %.6g N\n",
           su->bucket.passes, su->bucket.mass_kg, su->bucket.drop_height_m,
           su->bucket.contact_time_s, su->bucket_impulse_N_s, su->bucket_peak_N);
  }
  printf("if the whole %.3g h of the scenario were like this run: A(8) %.3f m/s^2 (axis %s), "
         "VDV(8) %.3f m/s^1.75\n",
         sc->hours, r->res.exposure.a8_m_s2, axis_names[r->res.exposure.a8_axis],
         r->res.exposure.vdv_m_s175);
  const lhd_iso2631_5_risk *iso = &r->res.iso2631_5;
  printf("ISO 2631-5 (z): Dz %.4g m/s^2 over the run (%zu peaks), Dzd %.4g m/s^2 over %.3g h, "
         "Sd %.3g MPa;\n  %s from %g for %u years at %g days: R %.3g, P(injury) %.3g\n",
         r->res.dose_z.dz_m_s2, r->res.dose_z.peaks, iso->dzd_m_s2, sc->hours, iso->sd_mpa,
         lhd_iso2631_5_sex_name(iso->person.sex), iso->person.start_age_years, iso->person.years,
         iso->person.days_per_year, iso->r, iso->p_injury);
  printf("integrator: %ld steps, %ld right-hand sides, %ld Jacobians, %ld switches\n",
         res->steps, res->rhs_evals, res->jac_evals, res->events);
}

static void run_free(run *r) {
  lhd_simulate_run_result_free(&r->res);
  lhd_simulate_run_setup_free(&r->setup);
  lhd_simulation_file_free(&r->spec);
  lhd_study_free(&r->study);
}

/* Load and set up the run; prints its own errors. */
static int prepare(const options *o, run *r) {
  lhd_diag message;
  char resolved[4096];
  const char *path = cli_resolve_input(o->study_path, resolved, sizeof resolved);
  if (lhd_study_file_load(path, &r->study, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (cli_settings_apply(&o->settings, "simulate", &r->study.vehicle)) return LHD_EXIT_FAILURE;
  lhd_simulate_run_options ro = {.duration_s = o->duration_s, .override_seed = o->seed_given,
                                 .seed = o->seed, .study_path = path, .person = o->person};
  if (lhd_simulate_run_find_scenario(&r->study, o->scenario, &ro.scenario, &message)) {
    cli_error("simulate: %s%s%s", message.text, o->cycle_names[0] ? "; and the cycles:" : "",
              o->cycle_names);
    return LHD_EXIT_FAILURE;
  }
  if (lhd_simulation_file_load(path, &r->study.vehicle, &r->spec, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  int rc = lhd_simulate_run_prepare(&r->study, &r->spec, &ro, &r->setup, &message);
  if (rc) {
    /* a file problem is a complete "PATH: error: ..." message */
    if (rc == LHD_EPARSE) cli_error("%s", message.text);
    else cli_error("simulate: %s", message.text);
    return LHD_EXIT_FAILURE;
  }
  return LHD_EXIT_OK;
}

int lhd_cmd_simulate(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  options o;
  int st = parse_args(argc, argv, &o);
  if (st >= 0) return st;
  if (report && !o.out_dir) {
    cli_error("simulate: --report needs --out DIR\nsee 'lhdopt simulate --help'");
    return LHD_EXIT_USAGE;
  }
  char resolved[4096];
  int is_cycle = cli_study_has_cycle(cli_resolve_input(o.study_path, resolved, sizeof resolved),
                                     o.scenario, o.cycle_names, sizeof o.cycle_names);
  if (is_cycle < 0) return LHD_EXIT_FAILURE;
  if (o.cycle || is_cycle) {
    if (report || o.duration_s > 0.0) {
      cli_error("simulate: %s does not apply to a cycle\nsee 'lhdopt simulate --help'",
                report ? "--report" : "--duration");
      return LHD_EXIT_USAGE;
    }
    cycle_cli_options co = {o.study_path, o.scenario, o.out_dir, o.seed_given, o.seed,
                            &o.settings, o.person};
    return cli_simulate_cycle(&co);
  }
  run r;
  memset(&r, 0, sizeof r);
  if ((st = prepare(&o, &r)) != LHD_EXIT_OK) {
    run_free(&r);
    return st;
  }
  /* both files are staged and replace the folder together (lhd_output_dir.h) */
  lhd_output_dir *od = NULL;
  lhd_atomic_file *ts = NULL;
  char ts_path[4096] = "";
  int rc;
  if (o.out_dir) {
    if ((rc = lhd_output_dir_begin(o.out_dir, &od)) != LHD_OK) {
      cli_error("simulate: cannot create directory %s: %s", o.out_dir,
                lhd_atomic_file_strerror(rc, errno));
      run_free(&r);
      return LHD_EXIT_FAILURE;
    }
    cli_join_path(ts_path, sizeof ts_path, o.out_dir, "timeseries.csv");
    if (cli_stage_stream(od, "simulate", "timeseries.csv", &ts)) {
      lhd_output_dir_abort(od);
      run_free(&r);
      return LHD_EXIT_FAILURE;
    }
    r.csv = lhd_atomic_file_stream(ts);
    csv_header(&r, r.csv);
  }
  lhd_run_control control = {.progress = on_progress, .progress_user = &r};
  lhd_diag why = {0};
  cli_progress_start(&r.progress);
  rc = lhd_simulate_run_execute(&r.setup, &control, on_sample, &r, &r.res, &why);
  cli_progress_end(&r.progress);
  if (rc) {
    if (rc == LHD_EINTERRUPTED && r.csv && ferror(r.csv)) {
      /* the commit of a stream in error fails and names the system cause */
      rc = lhd_atomic_file_finish(ts, LHD_EIO);
      cli_error("simulate: cannot write %s: %s", ts_path, lhd_atomic_file_strerror(rc, errno));
    } else {
      cli_error("simulate: %s", why.text);
      lhd_atomic_file_abort(ts);
    }
    lhd_output_dir_abort(od);
    run_free(&r);
    return LHD_EXIT_FAILURE;
  }
  if (o.out_dir) {
    r.csv = NULL;
    if ((rc = lhd_atomic_file_commit(ts)))
      cli_error("simulate: cannot write %s: %s", ts_path, lhd_atomic_file_strerror(rc, errno));
    if (!rc) rc = cli_stage_file(od, "simulate", "metrics.json", write_metrics, &r);
    if (rc) {
      lhd_output_dir_abort(od);
      run_free(&r);
      return LHD_EXIT_FAILURE;
    }
    if ((rc = lhd_output_dir_commit(od)) != LHD_OK) {
      cli_error("simulate: cannot replace %s: %s", o.out_dir, lhd_atomic_file_strerror(rc, errno));
      run_free(&r);
      return LHD_EXIT_FAILURE;
    }
  }
  print_summary(&r);
  run_free(&r);
  if (fflush(stdout) != 0) {
    cli_error("simulate: writing the output failed");
    return LHD_EXIT_FAILURE;
  }
  return report ? cli_report_after("simulate", o.out_dir) : LHD_EXIT_OK;
}
