/* lhdopt retrofit - the best seat spring/damper for a machine already in service: the
 * continuous optimum within bounds and/or the best entry of a catalogue of seat suspensions,
 * subject to the seat-travel constraint, with A(8) and VDV(8) before and after. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_csv.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_output_dir.h"
#include "lhd_retrofit_run.h"
#include "lhd_seat_fit.h"
#include "lhd_table.h"
#include "lhd_vehicle_yaml.h"

static const char usage_text[] =
    "usage: lhdopt retrofit STUDY.yaml [--out DIR] [--threads N] [--report]\n\n"
    "Recommend a seat suspension for the study's machine: every catalogue seat of the study's\n"
    "`retrofit` section and, with `continuous` bounds, the optimal spring and damper, each\n"
    "judged over the ensemble with the seat-travel constraint (sigma x r.m.s. within a\n"
    "fraction of the stroke). DIR/retrofit.csv has A(8), VDV(8), the EU 2002/44/EC verdicts\n"
    "and the hours to the action and limit values before and after, over the study's operator\n"
    "population (DIR/retrofit-operators.csv: each operator alone), DIR/best-vehicle.yaml the\n"
    "vehicle file with the recommended seat fitted; the recommendation goes to stdout.\n\n"
    "  --out DIR    output directory (default out/<study name>-retrofit)\n"
    "  --threads N  OpenMP threads across scenarios (results do not depend on N)\n"
    "  --report     also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n";

/* A change of A(8) smaller than this fraction is not a reason to buy a seat: the seat data
 * (spring and damper rates, typically +-10 % from one unit to the next) and the seated mass move
 * A(8) by a few per cent on their own. */
#define RESOLVABLE_A8_CHANGE 0.05

static const char *const axis_names[3] = {"x", "y", "z"};

/* retrofit.csv, one row per option. travel_m is sigma x the r.m.s. seat travel (the
 * constraint's quantity), sigma its column. Columns added over time go at the end. */
typedef struct {
  const lhd_study *study;
  const lhd_retrofit_study *retrofit;
  const lhd_retrofit_run_result *run;
} results;

static int write_csv(FILE *out, const void *ctx) {
  const lhd_retrofit_run_result *run = ((const results *)ctx)->run;
  double sigma = ((const results *)ctx)->retrofit->sigma;
  static const lhd_table_column_spec columns[] = {
      {"option", NULL}, {"seat_kz", "N_per_m"}, {"seat_cz", "N_s_per_m"}, {"seat_kx", "N_per_m"},
      {"seat_cx", "N_s_per_m"}, {"stroke", "m"}, {"a8", "m_per_s2"}, {"a8_change", "percent"},
      {"a8_vector", "m_per_s2"}, {"vdv8", "m_per_s1_75"}, {"sigma", NULL}, {"travel", "m"},
      {"travel_limit", "m"}, {"feasible", NULL}, {"eu_action_exceeded", NULL},
      {"eu_limit_exceeded", NULL}, {"hours_to_action", "h"}, {"hours_to_limit", "h"},
      {"status", NULL}, {"seat_ky", "N_per_m"}, {"seat_cy", "N_s_per_m"}, {"a8_x", "m_per_s2"},
      {"a8_y", "m_per_s2"}, {"a8_z", "m_per_s2"}, {"a8_axis", NULL}, {"reason", NULL},
      {"seat_type", NULL}, {"governing_operator", "kg"}, {"seat_x", NULL}, {"seat_y", NULL},
      {"seat_z", NULL}, {"fit_rms_error", "percent"}, {"fit_max_error", "percent"},
      {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t i = 0; i < run->n_options; i++) {
    const lhd_retrofit_option *o = &run->options[i];
    int ok = o->status == LHD_OK;
    double na = NAN;
    lhd_table_row(&t);
    lhd_table_text(&t, o->name);
    lhd_table_number(&t, o->kz_N_per_m);
    lhd_table_number(&t, o->cz_N_s_per_m);
    lhd_table_number(&t, o->kx_N_per_m);
    lhd_table_number(&t, o->cx_N_s_per_m);
    lhd_table_number(&t, o->stroke_m);
    lhd_table_number(&t, ok ? o->outcome.a8_m_s2 : na);
    lhd_table_number(&t, ok ? o->outcome.a8_change_percent : na);
    lhd_table_number(&t, ok ? o->outcome.a8_vector_m_s2 : na);
    lhd_table_number(&t, ok ? o->outcome.vdv8_m_s175 : na);
    lhd_table_number(&t, sigma);
    lhd_table_number(&t, ok ? o->outcome.travel_m : na);
    lhd_table_number(&t, ok ? o->travel_limit_m : na);
    lhd_table_bool(&t, ok && o->outcome.feasible);
    lhd_table_bool(&t, ok && o->outcome.eu.a8_action_exceeded);
    lhd_table_bool(&t, ok && o->outcome.eu.a8_limit_exceeded);
    lhd_table_number(&t, ok ? o->outcome.eu.hours_to_a8_action : na);
    lhd_table_number(&t, ok ? o->outcome.eu.hours_to_a8_limit : na);
    lhd_table_text(&t, ok ? "ok" : lhd_strerror(o->status));
    lhd_table_number(&t, o->ky_N_per_m);
    lhd_table_number(&t, o->cy_N_s_per_m);
    for (int a = 0; a < 3; a++) lhd_table_number(&t, ok ? o->outcome.a8_axis_m_s2[a] : na);
    lhd_table_text(&t, ok ? axis_names[o->outcome.a8_axis] : NULL);
    lhd_table_text(&t, ok ? "" : o->reason);
    lhd_table_text(&t, o->air ? "air" : "mechanical");
    lhd_table_number(&t, ok && o->n_operators ? o->operators[o->governing_operator].mass_kg : na);
    for (int a = 0; a < 3; a++) lhd_table_number(&t, ok ? o->seat_value[a] : na);
    lhd_table_number(&t, o->fit_rms_error > 0 ? 100.0 * o->fit_rms_error : na);
    lhd_table_number(&t, o->fit_rms_error > 0 ? 100.0 * o->fit_max_error : na);
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* retrofit-operators.csv: each option with each operator of the population alone. */
static int write_operators_csv(FILE *out, const void *ctx) {
  const lhd_retrofit_run_result *run = ((const results *)ctx)->run;
  static const lhd_table_column_spec columns[] = {
      {"option", NULL}, {"operator_mass", "kg"}, {"weight", NULL}, {"seat_kz", "N_per_m"},
      {"natural_frequency", "hz"}, {"damping_ratio", NULL}, {"a8", "m_per_s2"},
      {"a8_change", "percent"}, {"a8_x", "m_per_s2"}, {"a8_y", "m_per_s2"}, {"a8_z", "m_per_s2"},
      {"a8_axis", NULL}, {"vdv8", "m_per_s1_75"}, {"travel", "m"}, {"feasible", NULL},
      {"eu_action_exceeded", NULL}, {"eu_limit_exceeded", NULL}, {"hours_to_action", "h"},
      {"hours_to_limit", "h"}, {"seat_x", NULL}, {"seat_y", NULL}, {"seat_z", NULL},
      {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t i = 0; i < run->n_options; i++) {
    const lhd_retrofit_option *o = &run->options[i];
    for (size_t j = 0; j < o->n_operators && !o->status; j++) {
      const lhd_retrofit_operator *op = &o->operators[j];
      const lhd_retrofit_outcome *u = &op->outcome;
      lhd_table_row(&t);
      lhd_table_text(&t, o->name);
      lhd_table_number(&t, op->mass_kg);
      lhd_table_number(&t, op->weight);
      lhd_table_number(&t, op->kz_N_per_m);
      lhd_table_number(&t, op->natural_frequency_hz);
      lhd_table_number(&t, op->damping_ratio);
      lhd_table_number(&t, u->a8_m_s2);
      lhd_table_number(&t, u->a8_change_percent);
      for (int a = 0; a < 3; a++) lhd_table_number(&t, u->a8_axis_m_s2[a]);
      lhd_table_text(&t, axis_names[u->a8_axis]);
      lhd_table_number(&t, u->vdv8_m_s175);
      lhd_table_number(&t, u->travel_m);
      lhd_table_bool(&t, u->feasible);
      lhd_table_bool(&t, u->eu.a8_action_exceeded);
      lhd_table_bool(&t, u->eu.a8_limit_exceeded);
      lhd_table_number(&t, u->eu.hours_to_a8_action);
      lhd_table_number(&t, u->eu.hours_to_a8_limit);
      for (int a = 0; a < 3; a++) lhd_table_number(&t, op->seat_value[a]);
    }
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* The current seat and option o for each operator: the seat's tuning under that operator and
 * what it does on each axis, with the hours to the EU action and limit values. */
static void print_operators(const lhd_retrofit_option *base, const lhd_retrofit_option *o) {
  printf("\nper operator (f_n, zeta: the seat's vertical natural frequency and damping ratio "
         "under that operator):\n");
  printf("%-9s %-11s %6s %5s %7s %7s %7s %7s %4s %9s %9s\n", "operator", "seat", "f_n_Hz",
         "zeta", "A8x", "A8y", "A8z", "A(8)", "axis", "action_h", "limit_h");
  for (size_t j = 0; j < o->n_operators; j++)
    for (int k = 0; k < 2; k++) {
      const lhd_retrofit_operator *op = k ? &o->operators[j] : &base->operators[j];
      const lhd_retrofit_outcome *u = &op->outcome;
      char who[16];
      snprintf(who, sizeof who, "%.0f kg", op->mass_kg);
      printf("%-9s %-11s %6.2f %5.2f %7.3f %7.3f %7.3f %7.3f %4s %9.1f %9.1f\n", k ? "" : who,
             k ? "recommended" : "current", op->natural_frequency_hz, op->damping_ratio,
             u->a8_axis_m_s2[0], u->a8_axis_m_s2[1], u->a8_axis_m_s2[2], u->a8_m_s2,
             axis_names[u->a8_axis], u->eu.hours_to_a8_action, u->eu.hours_to_a8_limit);
    }
}

/* "kz 6879 N/m, cz 547 N s/m" for the rates of o that differ from the current seat's. */
static void print_changed_rates(const lhd_retrofit_option *o, const lhd_retrofit_option *base) {
  static const char *const names[7] = {"kz", "cz", "kx", "cx", "ky", "cy", "stroke"};
  static const char *const units[7] = {"N/m", "N s/m", "N/m", "N s/m", "N/m", "N s/m", "m"};
  const double mine[7] = {o->kz_N_per_m, o->cz_N_s_per_m, o->kx_N_per_m, o->cx_N_s_per_m,
                          o->ky_N_per_m, o->cy_N_s_per_m, o->stroke_m};
  const double theirs[7] = {base->kz_N_per_m, base->cz_N_s_per_m, base->kx_N_per_m,
                            base->cx_N_s_per_m, base->ky_N_per_m, base->cy_N_s_per_m,
                            base->stroke_m};
  const char *sep = "";
  for (int k = 0; k < 7; k++) {
    if (mine[k] == theirs[k]) continue;
    printf("%s%s %.*f %s", sep, names[k], k == 6 ? 3 : 0, mine[k], units[k]);
    sep = ", ";
  }
  if (!*sep) printf("the current seat's rates");
}

/* The recommendation on stdout: every option with its per-axis A(8), then before and after. */
static void print_report(const lhd_study *st, const lhd_retrofit_study *rs,
                         const lhd_retrofit_run_result *run, const char *out_dir) {
  const lhd_retrofit_option *base = &run->options[0];
  int width = 6;
  for (size_t i = 0; i < run->n_options; i++) {
    int len = (int)strlen(run->options[i].name);
    if (len > width) width = len;
  }
  printf("study %s, vehicle %s: seat retrofit (travel %g sigma within %g of the stroke)\n",
         st->name, st->vehicle.name, rs->sigma, rs->fraction_of_stroke);
  const lhd_operator_population *pop = &st->ensemble.operators;
  if (pop->n) {
    printf("operators");
    for (size_t j = 0; j < pop->n; j++)
      printf("%s %.0f kg", j ? "," : "", pop->operators[j].mass_kg);
    printf(": A(8) and VDV(8) are the %s, travel the worst operator's, the hours those of the "
           "most exposed\n",
           pop->objective == LHD_OPERATORS_WORST ? "worst operator's" : "weighted means");
  }
  printf("\n");
  printf("%-*s %9s %8s %9s %8s %8s %8s %7s %7s %7s %7s %4s %8s %9s %8s\n", width, "option",
         "kz_N/m", "cz_Ns/m", "kx_N/m", "cx_Ns/m", "stroke_m", "A(8)", "change", "A8x", "A8y",
         "A8z", "axis", "VDV(8)", "travel_m", "feasible");
  for (size_t i = 0; i < run->n_options; i++) {
    const lhd_retrofit_option *o = &run->options[i];
    if (o->status) {
      printf("%-*s %9.0f %8.0f %9.0f %8.0f %8.3f  %s\n", width, o->name, o->kz_N_per_m,
             o->cz_N_s_per_m, o->kx_N_per_m, o->cx_N_s_per_m, o->stroke_m, o->reason);
      continue;
    }
    printf(
        "%-*s %9.0f %8.0f %9.0f %8.0f %8.3f %8.3f %6.1f%% %7.3f %7.3f %7.3f %4s %8.2f %9.4f "
        "%8s\n",
        width, o->name, o->kz_N_per_m, o->cz_N_s_per_m, o->kx_N_per_m, o->cx_N_s_per_m, o->stroke_m,
        o->outcome.a8_m_s2, o->outcome.a8_change_percent, o->outcome.a8_axis_m_s2[0],
        o->outcome.a8_axis_m_s2[1], o->outcome.a8_axis_m_s2[2], axis_names[o->outcome.a8_axis],
        o->outcome.vdv8_m_s175, o->outcome.travel_m, o->outcome.feasible ? "yes" : "no");
  }
  printf("(A8x, A8y, A8z: 1.4 A(8)x, 1.4 A(8)y, A(8)z; the highest, on `axis`, is the EU A(8))\n");
  for (size_t i = 0; i < run->n_options; i++) {
    const lhd_retrofit_option *o = &run->options[i];
    if (o->fit_rms_error > 0)
      printf("(%s: rates fitted to its transmissibility curve, r.m.s. error %.1f %%, largest "
             "%.1f %%%s)\n",
             o->name, 100.0 * o->fit_rms_error, 100.0 * o->fit_max_error,
             o->fit_rms_error > LHD_SEAT_FIT_RMS_LARGE
                 ? ": a poor fit, the one-mass seat does not describe this curve"
                 : "");
  }
  printf(
      "\nbefore: A(8) %.3f m/s^2 (set by %s), EU action value %.2f reached after %.1f h, "
      "limit %.2f after %.1f h\n",
      base->outcome.a8_m_s2, axis_names[base->outcome.a8_axis],
      base->outcome.eu.values.a8_action_m_s2, base->outcome.eu.hours_to_a8_action,
      base->outcome.eu.values.a8_limit_m_s2, base->outcome.eu.hours_to_a8_limit);
  if (run->recommended < run->n_options) {
    const lhd_retrofit_option *o = &run->options[run->recommended];
    printf("recommended: %s (", o->name);
    print_changed_rates(o, base);
    printf(")\n");
    printf(
        "after:  A(8) %.3f m/s^2 (%+.1f %%, set by %s), VDV(8) %.2f m/s^1.75, action value "
        "reached after %.1f h, limit after %.1f h\n",
        o->outcome.a8_m_s2, o->outcome.a8_change_percent, axis_names[o->outcome.a8_axis],
        o->outcome.vdv8_m_s175, o->outcome.eu.hours_to_a8_action, o->outcome.eu.hours_to_a8_limit);
    printf("per axis: ");
    for (int a = 0; a < 3; a++)
      printf("%s%s %.3f -> %.3f m/s^2 (%+.1f %%)", a ? ", " : "", axis_names[a],
             base->outcome.a8_axis_m_s2[a], o->outcome.a8_axis_m_s2[a],
             100.0 * (o->outcome.a8_axis_m_s2[a] / base->outcome.a8_axis_m_s2[a] - 1.0));
    printf("\n");
    if (isfinite(o->seat_value[2]))
      printf("SEAT on the machine (seat pad over the cab floor, the day): x %.2f -> %.2f, "
             "y %.2f -> %.2f, z %.2f -> %.2f (below 1: the seat isolates)\n",
             base->seat_value[0], o->seat_value[0], base->seat_value[1], o->seat_value[1],
             base->seat_value[2], o->seat_value[2]);
    if (o->n_operators) print_operators(base, o);
    if (run->best_overall != run->recommended) {
      const lhd_retrofit_option *b = &run->options[run->best_overall];
      if (b->outcome.a8_m_s2 < (1.0 - RESOLVABLE_A8_CHANGE) * o->outcome.a8_m_s2)
        printf(
            "(%s would give A(8) %.3f m/s^2, %+.1f %% against the recommended seat: no "
            "catalogue seat has it - a specification to ask a seat vendor for)\n",
            b->name, b->outcome.a8_m_s2, 100.0 * (b->outcome.a8_m_s2 / o->outcome.a8_m_s2 - 1.0));
    }
    if (o->outcome.a8_m_s2 >= base->outcome.a8_m_s2)
      printf("(no option lowers A(8) below the current seat's)\n");
    else if (o->outcome.a8_m_s2 > (1.0 - RESOLVABLE_A8_CHANGE) * base->outcome.a8_m_s2)
      printf("(a gain below %.0f %% of A(8) is within what the seat data and the seated mass "
             "change on their own: not a reason to change the seat)\n",
             100.0 * RESOLVABLE_A8_CHANGE);
  } else {
    printf("no option meets the travel constraint\n");
  }
  printf("files in %s/\n", out_dir);
}

/* best-vehicle.yaml: the machine with the recommended seat fitted, as a vehicle file. */
static int write_recommended_vehicle(FILE *out, const void *ctx) {
  const results *res = ctx;
  const lhd_retrofit_option *o = &res->run->options[res->run->recommended];
  char note[512];
  lhd_vehicle v;
  int status = lhd_retrofit_fit(res->study, res->retrofit, o, &v);
  snprintf(note, sizeof note, "lhdopt retrofit, study %s: seat '%s' fitted to %s",
           res->study->name, o->name, res->retrofit->seat);
  if (!status) status = lhd_vehicle_yaml_write(out, &v, note);
  lhd_vehicle_free(&v);
  return status;
}

int lhd_cmd_retrofit(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  cli_study_args args;
  int parsed = cli_parse_study_args("retrofit", argc, argv, usage_text, 0, &args);
  if (parsed >= 0) return parsed;
  const char *study_path = args.study_path, *out_dir = args.out_dir;
  lhd_diag message;
  char resolved[4096], default_out[LHD_NAME_MAX + 16];
  const char *file = cli_resolve_input(study_path, resolved, sizeof resolved);
  lhd_study st;
  lhd_retrofit_study rs;
  if (lhd_study_file_load(file, &st, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (lhd_retrofit_file_load(file, &st, &rs, &message)) {
    cli_error("%s", message.text);
    lhd_study_free(&st);
    return LHD_EXIT_FAILURE;
  }
  if (!out_dir) {
    snprintf(default_out, sizeof default_out, "out/%s-retrofit", st.name);
    out_dir = default_out;
  }
  int exit_code = LHD_EXIT_FAILURE;
  lhd_run_control control = {.threads = (int)args.threads};
  lhd_retrofit_run_result run;
  int status = lhd_retrofit_run(&st, &rs, &control, &run, &message);
  if (status) {
    cli_error("retrofit: %s", lhd_diag_text(&message, status));
    goto done;
  }
  /* retrofit.csv and best-vehicle.yaml replace the folder together (lhd_output_dir.h) */
  lhd_output_dir *od;
  status = lhd_output_dir_begin(out_dir, &od);
  if (status) {
    cli_error("retrofit: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  results res = {&st, &rs, &run};
  if (cli_stage_file(od, "retrofit", "retrofit.csv", write_csv, &res) ||
      (st.ensemble.operators.n &&
       cli_stage_file(od, "retrofit", "retrofit-operators.csv", write_operators_csv, &res)) ||
      (run.recommended < run.n_options &&
       cli_stage_file(od, "retrofit", "best-vehicle.yaml", write_recommended_vehicle, &res))) {
    lhd_output_dir_abort(od);
    goto done;
  }
  if ((status = lhd_output_dir_commit(od))) {
    cli_error("retrofit: cannot replace %s: %s", out_dir, lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  print_report(&st, &rs, &run, out_dir);
  exit_code = report ? cli_report_after("retrofit", out_dir) : LHD_EXIT_OK;
done:
  lhd_retrofit_run_result_free(&run);
  lhd_study_free(&st);
  return exit_code;
}
