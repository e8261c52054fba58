#include "lhd_wbv_json.h"

#include <math.h>

void lhd_wbv_json_axes(lhd_json *j, const lhd_wbv_axis_metrics *m,
                       const int *weighting, const double *k, const double *a8,
                       const double *vdv8) {
  static const char *const names[LHD_WBV_AXES] = {"x", "y", "z"};
  lhd_json_key(j, "axes");
  lhd_json_object_begin(j);
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    lhd_json_key(j, names[a]);
    lhd_json_object_begin(j);
    lhd_json_member_string(j, "weighting", lhd_weighting_name((enum lhd_weighting)weighting[a]));
    lhd_json_member_number(j, "k", k[a]);
    lhd_json_member_number(j, "mean", m[a].mean_m_s2);
    lhd_json_member_number(j, "rms", m[a].rms_m_s2);
    lhd_json_member_number(j, "weighted_rms", m[a].weighted_rms_m_s2);
    lhd_json_member_number(j, "peak", m[a].peak_m_s2);
    lhd_json_member_number(j, "crest_factor", m[a].crest_factor);
    lhd_json_member_number(j, "vdv", m[a].vdv_m_s175);
    lhd_json_member_number(j, "mtvv", m[a].mtvv_m_s2);
    lhd_json_member_number(j, "mtvv_ratio", m[a].mtvv_ratio);
    lhd_json_member_number(j, "vdv_ratio", m[a].vdv_ratio);
    lhd_json_member_bool(j, "basic_method_adequate", m[a].basic_method_adequate);
    lhd_json_member_number(j, "a8", a8 ? a8[a] : NAN);
    lhd_json_member_number(j, "vdv8", vdv8 ? vdv8[a] : NAN);
    lhd_json_object_end(j);
  }
  lhd_json_object_end(j);
}

void lhd_wbv_json_iso2631_5(lhd_json *j, const lhd_iso2631_5_dose *d,
                            const lhd_iso2631_5_risk *r) {
  lhd_json_key(j, "iso2631_5");
  lhd_json_object_begin(j);
  lhd_json_member_string(j, "edition", "ISO 2631-5:2018");
  lhd_json_member_string(j, "axis", "z");
  lhd_json_member_number(j, "dz_m_per_s2", d->dz_m_s2);
  lhd_json_member_integer(j, "peaks", (long long)d->peaks);
  lhd_json_member_number(j, "max_peak_m_per_s2", d->max_peak_m_s2);
  lhd_json_member_number(j, "measured_s", d->duration_s);
  lhd_json_member_number(j, "dzd_m_per_s2", r->dzd_m_s2);
  lhd_json_member_number(j, "sd_mpa", r->sd_mpa);
  lhd_json_member_number(j, "r", r->r);
  lhd_json_member_number(j, "p_injury", r->p_injury);
  lhd_json_member_string(j, "sex", lhd_iso2631_5_sex_name(r->person.sex));
  lhd_json_member_number(j, "start_age_years", r->person.start_age_years);
  lhd_json_member_integer(j, "years", (long long)r->person.years);
  lhd_json_member_number(j, "days_per_year", r->person.days_per_year);
  lhd_json_member_number(j, "r_10", r->r_10);
  lhd_json_member_number(j, "r_50", r->r_50);
  lhd_json_member_number(j, "r_90", r->r_90);
  lhd_json_member_string(j, "horizontal",
                         "not provided: the 2018 edition assesses z only; the withdrawn 2004 "
                         "edition's x/y method is not implemented");
  lhd_json_object_end(j);
}

void lhd_wbv_bands_table(lhd_table *t, const lhd_octave_band *bands, size_t n_bands,
                         const double *power, const double *weighted_power) {
  static const char *const names[LHD_WBV_AXES] = {"x", "y", "z"};
  static const lhd_table_column_spec cols[] = {{"axis", NULL},
                                               {"band", "hz"},
                                               {"rms", "m_per_s2"},
                                               {"weighted_rms", "m_per_s2"},
                                               {NULL, NULL}};
  lhd_table_init(t);
  lhd_table_columns(t, cols);
  for (size_t a = 0; a < LHD_WBV_AXES; a++)
    for (size_t b = 0; b < n_bands; b++) {
      lhd_table_row(t);
      lhd_table_text(t, names[a]);
      lhd_table_number(t, bands[b].center_hz);
      lhd_table_number(t, sqrt(power[a * n_bands + b]));
      lhd_table_number(t, sqrt(weighted_power[a * n_bands + b]));
    }
}
