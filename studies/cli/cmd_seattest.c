/* lhdopt seattest - the laboratory view of the study's retrofit catalogue: each seat alone on a
 * rigid platform (ISO 10326-1) with the test masses, driven by the ISO 7096 input classes or a
 * measured platform PSD, and the damping test. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_output_dir.h"
#include "lhd_seattest_run.h"
#include "lhd_table.h"

static const char usage_text[] =
    "usage: lhdopt seattest STUDY.yaml [--platform-psd CSV] [--out DIR] [--report]\n\n"
    "Test every seat of the study's retrofit catalogue (and the machine's current seat) as a\n"
    "seat laboratory would (ISO 7096, ISO 10326-1): the seat's vertical suspension alone on a\n"
    "rigid platform, with each test mass of retrofit.test_masses_kg (default 55 and 98 kg),\n"
    "driven by the ISO 7096 input classes of retrofit.input_classes (default EM1-EM9), then\n"
    "the damping test with an inert 75 kg. An air seat re-levels to each mass. DIR/seattest.csv\n"
    "has the SEAT value (Wk-weighted seat over platform r.m.s.), the resonance, the peak\n"
    "transmissibility and the verdict against the class's limit; docs/seat-test.md says which\n"
    "limits are from a source and which are reconstructed.\n\n"
    "  --platform-psd CSV  drive the platform with a measured PSD instead (columns\n"
    "                      freq_hz,psd_m2_per_s4_per_hz; no class limits then)\n"
    "  --out DIR           output directory (default out/<study name>-seattest)\n"
    "  --report            also write DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n";

static const char *input_name(const lhd_seattest_row *r) {
  if (r->damping_test) return "damping_test";
  return r->em ? r->em->name : "platform_psd";
}

static int write_csv(FILE *out, const void *ctx) {
  const lhd_seattest_run_result *run = ctx;
  static const lhd_table_column_spec columns[] = {
      {"candidate", NULL}, {"mass", "kg"}, {"input", NULL}, {"seat_z", NULL},
      {"resonance", "hz"}, {"peak_transmissibility", NULL}, {"kz", "N_per_m"},
      {"cz", "N_s_per_m"}, {"natural", "hz"}, {"platform_aw", "m_per_s2"},
      {"seat_aw", "m_per_s2"}, {"limit", NULL}, {"limit_source", NULL}, {"passes", NULL},
      {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t i = 0; i < run->n_rows; i++) {
    const lhd_seattest_row *r = &run->rows[i];
    lhd_table_row(&t);
    lhd_table_text(&t, r->candidate);
    lhd_table_number(&t, r->mass_kg);
    lhd_table_text(&t, input_name(r));
    lhd_table_number(&t, r->test.seat);
    lhd_table_number(&t, r->test.resonance_hz);
    lhd_table_number(&t, r->test.peak_transmissibility);
    lhd_table_number(&t, r->kz_N_per_m);
    lhd_table_number(&t, r->cz_N_s_per_m);
    lhd_table_number(&t, r->test.natural_hz);
    lhd_table_number(&t, r->test.platform_aw_m_per_s2);
    lhd_table_number(&t, r->test.seat_aw_m_per_s2);
    lhd_table_number(&t, r->limit);
    lhd_table_text(&t, isnan(r->limit) ? NULL : r->limit_found ? "found" : "reconstructed");
    lhd_table_bool(&t, r->passes);
  }
  int status = lhd_table_write_csv(&t, out);
  lhd_table_free(&t);
  return status;
}

/* stdout: one line per candidate and mass with its SEAT per input, then its damping test. */
static void print_report(const lhd_study *st, const lhd_seattest_run_result *run,
                         const char *out_dir) {
  printf("study %s: laboratory seat test (SEAT = Wk-weighted seat / platform r.m.s.; "
         "* = above the class's limit)\n\n", st->name);
  int width = 12;
  for (size_t i = 0; i < run->n_rows; i++)
    if ((int)strlen(run->rows[i].candidate) > width) width = (int)strlen(run->rows[i].candidate);
  size_t i = 0;
  while (i < run->n_rows) {
    const char *cand = run->rows[i].candidate;
    double mass = run->rows[i].mass_kg;
    if (run->rows[i].damping_test) {
      const lhd_seattest_row *r = &run->rows[i];
      printf("%-*s damping test, %g kg: resonance %.2f Hz, peak transmissibility %.2f%s\n", width,
             cand, r->mass_kg, r->test.resonance_hz, r->test.peak_transmissibility,
             r->passes ? "" : " *");
      i++;
      continue;
    }
    printf("%-*s %5.0f kg  f_n %.2f Hz ", width, cand, mass, run->rows[i].test.natural_hz);
    for (; i < run->n_rows && !run->rows[i].damping_test && run->rows[i].mass_kg == mass &&
           !strcmp(run->rows[i].candidate, cand);
         i++)
      printf(" %s %.2f%s", input_name(&run->rows[i]), run->rows[i].test.seat,
             run->rows[i].passes ? " " : "*");
    printf("\n");
  }
  printf("\nlimits: EM6 SEAT < 0.7 from a source; the other classes' limits and the damping "
         "limit are reconstructed (docs/seat-test.md)\nfiles in %s/\n", out_dir);
}

int lhd_cmd_seattest(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  const char *study_path = NULL, *out_dir = NULL, *psd_path = NULL;
  for (int i = 1; i < argc; i++) {
    int missing = 0;
    const char *value;
    if (cli_is_help(argv[i])) {
      fputs(usage_text, stdout);
      return LHD_EXIT_OK;
    } else if ((value = cli_option(argc, argv, &i, "--out", &missing))) {
      out_dir = value;
    } else if ((value = cli_option(argc, argv, &i, "--platform-psd", &missing))) {
      psd_path = value;
    } else if (cli_other_argument("seattest", argv[i], missing, usage_text, &study_path)) {
      return LHD_EXIT_USAGE;
    }
  }
  if (!study_path) {
    fputs(usage_text, stderr);
    return LHD_EXIT_USAGE;
  }
  lhd_diag message;
  char resolved[4096], default_out[LHD_NAME_MAX + 16];
  const char *file = cli_resolve_input(study_path, resolved, sizeof resolved);
  lhd_study st;
  lhd_retrofit_study rs;
  if (lhd_study_file_load(file, &st, &message)) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  int exit_code = LHD_EXIT_FAILURE, status;
  double *freq = NULL, *psd = NULL;
  lhd_seattest_run_result run = {0};
  if (lhd_retrofit_file_load(file, &st, &rs, &message)) {
    cli_error("%s", message.text);
    goto done;
  }
  lhd_platform_input platform = {0};
  if (psd_path) {
    if (lhd_platform_psd_file_load(psd_path, &freq, &psd, &platform.n, &message)) {
      cli_error("%s", message.text);
      goto done;
    }
    platform.freq_hz = freq;
    platform.psd_m2_per_s4_hz = psd;
  }
  if ((status = lhd_seattest_run(&st, &rs, psd_path ? &platform : NULL, &run, &message))) {
    cli_error("seattest: %s", lhd_diag_text(&message, status));
    goto done;
  }
  if (!out_dir) {
    snprintf(default_out, sizeof default_out, "out/%s-seattest", st.name);
    out_dir = default_out;
  }
  lhd_output_dir *od;
  if ((status = lhd_output_dir_begin(out_dir, &od))) {
    cli_error("seattest: cannot create directory %s: %s", out_dir,
              lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  if (cli_stage_file(od, "seattest", "seattest.csv", write_csv, &run)) {
    lhd_output_dir_abort(od);
    goto done;
  }
  if ((status = lhd_output_dir_commit(od))) {
    cli_error("seattest: cannot replace %s: %s", out_dir, lhd_atomic_file_strerror(status, errno));
    goto done;
  }
  print_report(&st, &run, out_dir);
  exit_code = report ? cli_report_after("seattest", out_dir) : LHD_EXIT_OK;
done:
  free(freq);
  free(psd);
  lhd_seattest_run_result_free(&run);
  lhd_study_free(&st);
  return exit_code;
}
