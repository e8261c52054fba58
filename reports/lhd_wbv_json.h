/* lhd_wbv_json.h - the per-axis ISO 2631-1 metrics as a JSON object, in the `axes` layout of
 * `lhdopt wbv --format json`:
 *   "axes": {"x": {"weighting": "Wd", "k": 1.4, "mean": ..., "rms": ..., "weighted_rms": ...,
 *                  "peak": ..., "crest_factor": ..., "vdv": ..., "mtvv": ..., "mtvv_ratio": ...,
 *                  "vdv_ratio": ..., "basic_method_adequate": true, "a8": ..., "vdv8": ...},
 *            "y": {...}, "z": {...}}
 * Units: m/s^2, VDV m/s^1.75 (non-finite values are written as null).
 */
#ifndef LHD_WBV_JSON_H
#define LHD_WBV_JSON_H

#include "lhd_json.h"
#include "lhd_wbv.h"
#include "lhd_weighting.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Write the key "axes" and its object into the open JSON object `json`. metrics, weighting
 * (enum lhd_weighting values, as lhd_wbv_health_weighting) and k have LHD_WBV_AXES entries
 * (x, y, z); a8 and vdv8 (daily exposure per axis, k applied) may be
 * NULL, then those keys are written as null. */
void lhd_wbv_json_axes(lhd_json *json, const lhd_wbv_axis_metrics *metrics,
                       const int *weighting, const double *k, const double *a8,
                       const double *vdv8);

#ifdef __cplusplus
}
#endif

#endif
