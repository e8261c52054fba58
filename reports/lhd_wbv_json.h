/* lhd_wbv_json.h - the per-axis ISO 2631-1 metrics as a JSON object, in the `axes` layout of
 * `lhdopt wbv --format json`:
 *   "axes": {"x": {"weighting": "Wd", "k": 1.4, "mean": ..., "rms": ..., "weighted_rms": ...,
 *                  "peak": ..., "crest_factor": ..., "vdv": ..., "mtvv": ..., "mtvv_ratio": ...,
 *                  "vdv_ratio": ..., "basic_method_adequate": true, "a8": ..., "vdv8": ...},
 *            "y": {...}, "z": {...}}
 * Units: m/s^2, VDV m/s^1.75 (non-finite values are written as null).
 * The ISO 2631-5 object (`iso2631_5`) of wbv and simulate.
 * Also the one-third-octave band table of `lhdopt wbv --bands` (bands.csv and the `bands` key).
 */
#ifndef LHD_WBV_JSON_H
#define LHD_WBV_JSON_H

#include "lhd_iso2631_5.h"
#include "lhd_json.h"
#include "lhd_octave_bands.h"
#include "lhd_table.h"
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

/* Write the key "iso2631_5" and its object: edition, axis "z", dz_m_per_s2 (of the measured
 * record, dose), peaks, max_peak_m_per_s2, measured_s, dzd_m_per_s2, sd_mpa, r, p_injury (risk),
 * the person (sex, start_age_years, years, days_per_year), r_10/r_50/r_90 (Table C.2) and
 * "horizontal": why x and y have no value. With several logs, dose is that of all their peaks.
 */
void lhd_wbv_json_iso2631_5(lhd_json *json, const lhd_iso2631_5_dose *dose,
                            const lhd_iso2631_5_risk *risk);

/* The band table: columns axis, band_hz (exact mid-band frequency), rms_m_per_s2,
 * weighted_rms_m_per_s2; one row per axis (x, y, z) and band. power and weighted_power hold the
 * band mean squares, (m/s^2)^2, axis-major: [axis * n_bands + band]. The caller frees the table
 * (lhd_table_free) and checks lhd_table_status. */
void lhd_wbv_bands_table(lhd_table *table, const lhd_octave_band *bands, size_t n_bands,
                         const double *power, const double *weighted_power);

#ifdef __cplusplus
}
#endif

#endif
