#include "lhd_wbv_json.h"

#include <math.h>

static void kv(lhd_json *j, const char *key, double value) {
  lhd_json_key(j, key);
  lhd_json_number(j, value);
}

void lhd_wbv_json_axes(lhd_json *j, const lhd_wbv_axis_metrics *m,
                       const int *weighting, const double *k, const double *a8,
                       const double *vdv8) {
  static const char *const names[LHD_WBV_AXES] = {"x", "y", "z"};
  lhd_json_key(j, "axes");
  lhd_json_object_begin(j);
  for (int a = 0; a < LHD_WBV_AXES; a++) {
    lhd_json_key(j, names[a]);
    lhd_json_object_begin(j);
    lhd_json_key(j, "weighting");
    lhd_json_string(j, lhd_weighting_name((enum lhd_weighting)weighting[a]));
    kv(j, "k", k[a]);
    kv(j, "mean", m[a].mean_m_s2);
    kv(j, "rms", m[a].rms_m_s2);
    kv(j, "weighted_rms", m[a].weighted_rms_m_s2);
    kv(j, "peak", m[a].peak_m_s2);
    kv(j, "crest_factor", m[a].crest_factor);
    kv(j, "vdv", m[a].vdv_m_s175);
    kv(j, "mtvv", m[a].mtvv_m_s2);
    kv(j, "mtvv_ratio", m[a].mtvv_ratio);
    kv(j, "vdv_ratio", m[a].vdv_ratio);
    lhd_json_key(j, "basic_method_adequate");
    lhd_json_bool(j, m[a].basic_method_adequate);
    kv(j, "a8", a8 ? a8[a] : NAN);
    kv(j, "vdv8", vdv8 ? vdv8[a] : NAN);
    lhd_json_object_end(j);
  }
  lhd_json_object_end(j);
}
