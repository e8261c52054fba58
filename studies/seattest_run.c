/* The laboratory seat test runner (lhd_seattest_run.h). */
#include "lhd_seattest_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "column_csv_impl.h"

/* A candidate: its vertical suspension and how its spring follows the mass. */
typedef struct {
  const char *name;
  enum lhd_seat_type type;
  double kz_N_per_m, cz_N_s_per_m, rated_mass_kg;
} candidate;

/* The spring with test mass m: an air spring re-levels, k = k_rated m / m_rated. */
static double spring_with(const candidate *c, double mass_kg) {
  if (c->type == LHD_SEAT_AIR && c->rated_mass_kg > 0)
    return c->kz_N_per_m * mass_kg / c->rated_mass_kg;
  return c->kz_N_per_m;
}

static int test_row(const candidate *c, double mass_kg, const lhd_em_class *em,
                    const lhd_platform_input *platform, int damping, lhd_seattest_row *row,
                    lhd_diag *diag) {
  memset(row, 0, sizeof *row);
  snprintf(row->candidate, sizeof row->candidate, "%s", c->name);
  row->mass_kg = mass_kg;
  row->em = em;
  row->damping_test = damping;
  row->kz_N_per_m = spring_with(c, mass_kg);
  row->cz_N_s_per_m = c->cz_N_s_per_m;
  lhd_seat_1dof seat = {mass_kg, row->kz_N_per_m, row->cz_N_s_per_m};
  /* the damping test reads |T| only: any input will do for the call */
  lhd_platform_input in = em ? (lhd_platform_input){.em = em} : *platform;
  int status = lhd_seat_test_evaluate(&seat, &in, LHD_WEIGHTING_WK, &row->test);
  if (status) {
    lhd_diag_set(diag, "seat %s with %g kg: needs a positive spring and damper (kz %g N/m, cz %g "
                 "N s/m)", c->name, mass_kg, row->kz_N_per_m, row->cz_N_s_per_m);
    return status;
  }
  if (damping) {
    row->test.seat = NAN;
    row->test.platform_aw_m_per_s2 = row->test.seat_aw_m_per_s2 = NAN;
  }
  row->limit = NAN;
  if (em) {
    row->limit = damping ? em->damping_limit : em->seat_limit;
    row->limit_found = damping ? 0 : em->limit_found;
  }
  double value = damping ? row->test.peak_transmissibility : row->test.seat;
  row->passes = isnan(row->limit) || value < row->limit;
  return LHD_OK;
}

int lhd_seattest_run(const lhd_study *study, const lhd_retrofit_study *rs,
                     const lhd_platform_input *platform, lhd_seattest_run_result *out,
                     lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (out) memset(out, 0, sizeof *out);
  if (!study || !rs || !out || (platform && platform->em)) return LHD_EINVAL;
  size_t n_cand = 1 + rs->n_catalogue, n_inputs = 0;
  for (size_t k = 0; k < LHD_EM_CLASS_COUNT; k++) n_inputs += (rs->input_classes >> k) & 1u;
  if (platform) n_inputs = 1;
  size_t per = rs->n_test_masses * n_inputs + 1;
  candidate *cand = calloc(n_cand, sizeof *cand);
  out->rows = calloc(n_cand * per, sizeof *out->rows);
  if (!cand || !out->rows) {
    free(cand);
    lhd_seattest_run_result_free(out);
    return LHD_ENOMEM;
  }
  char name[2 * LHD_NAME_MAX];
  cand[0] = (candidate){.name = "current seat", .type = LHD_SEAT_MECHANICAL};
  snprintf(name, sizeof name, "%s.kz", rs->seat);
  lhd_vehicle_param_get(&study->vehicle, name, &cand[0].kz_N_per_m);
  snprintf(name, sizeof name, "%s.cz", rs->seat);
  lhd_vehicle_param_get(&study->vehicle, name, &cand[0].cz_N_s_per_m);
  for (size_t i = 0; i < rs->n_catalogue; i++) {
    const lhd_retrofit_seat *s = &rs->catalogue[i];
    cand[i + 1] = (candidate){s->name, s->type, s->kz_N_per_m, s->cz_N_s_per_m, s->rated_mass_kg};
  }
  /* the damping test's limit: that of the first class tested (the same for every class) */
  const lhd_em_class *damping_class = NULL;
  for (size_t k = 0; !platform && !damping_class && k < LHD_EM_CLASS_COUNT; k++)
    if ((rs->input_classes >> k) & 1u) damping_class = lhd_em_class_at(k);
  int status = LHD_OK;
  for (size_t c = 0; c < n_cand && !status; c++) {
    for (size_t m = 0; m < rs->n_test_masses && !status; m++)
      for (size_t k = 0; k < LHD_EM_CLASS_COUNT && !status; k++) {
        if (platform ? k > 0 : !((rs->input_classes >> k) & 1u)) continue;
        status = test_row(&cand[c], rs->test_masses_kg[m], platform ? NULL : lhd_em_class_at(k),
                          platform, 0, &out->rows[out->n_rows], diag);
        out->n_rows += !status;
      }
    if (!status) {
      lhd_platform_input any = {.em = lhd_em_class_at(0)};
      status = test_row(&cand[c], LHD_SEATTEST_DAMPING_MASS_KG, damping_class,
                        platform ? platform : &any, 1, &out->rows[out->n_rows], diag);
      out->n_rows += !status;
    }
  }
  free(cand);
  if (status) lhd_seattest_run_result_free(out);
  return status;
}

void lhd_seattest_run_result_free(lhd_seattest_run_result *result) {
  if (!result) return;
  free(result->rows);
  memset(result, 0, sizeof *result);
}

/* ---- the platform PSD file */

int lhd_platform_psd_file_load(const char *path, double **freq_out, double **psd_out,
                               size_t *n_out, lhd_diag *diag) {
  static const lhd_column_csv_column columns[2] = {
      {"freq_hz", LHD_COLUMN_POSITIVE, "freq_hz must be positive", 1},
      {"psd_m2_per_s4_per_hz", LHD_COLUMN_NONNEGATIVE, "the PSD must be >= 0", 0},
  };
  lhd_diag_clear(diag);
  if (!freq_out || !psd_out) return LHD_EINVAL;
  double *values[2];
  int status = lhd_column_csv_load(path, columns, 2, 2, values, n_out, diag);
  *freq_out = status ? NULL : values[0];
  *psd_out = status ? NULL : values[1];
  return status;
}
