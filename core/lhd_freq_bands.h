/* lhd_freq_bands.h - which human-response frequency bands a frequency falls into, for reports and
 * for `lhdopt modes` (per natural frequency).
 *
 * Bands (closed intervals, Hz), in this order:
 *   ISO 2631-1:1997 motion-sickness range 0.1-0.5 (Wf, Annex D);
 *   ISO 2631-1:1997 range of highest sensitivity to vertical vibration (spine) 4-8 (Wk peak);
 *   the symptom bands of G. Rasmussen (1982), "Human body vibration exposure and its
 *   measurement", B&K Technical Review 1, as tabulated in the seed's Table 7.9: breathing 4-8,
 *   general discomfort 4-9, muscle contractions 4-9, abdominal pains 4-10, chest pains 5-7,
 *   lower jaw 6-8, urge to urinate 10-18, lump in throat 12-16, head symptoms 13-20,
 *   speech 13-20, muscle tone 13-20.
 */
#ifndef LHD_FREQ_BANDS_H
#define LHD_FREQ_BANDS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double lo_hz;       /* lower edge, Hz (inclusive) */
  double hi_hz;       /* upper edge, Hz (inclusive) */
  const char *source; /* "ISO 2631-1" or "Rasmussen 1982" */
  const char *label;  /* e.g. "ISO 2631-1 motion sickness (0.1-0.5 Hz)" */
} lhd_freq_band;

/* Classify freq_hz: writes the labels (static strings, table order) of the bands containing it to
 * labels[0 .. max_labels-1] and returns how many bands contain it (which may exceed max_labels;
 * only max_labels are written). labels may be NULL when max_labels is 0. A NaN, infinite or
 * negative frequency belongs to no band (returns 0). */
size_t lhd_freq_bands_classify(double freq_hz, const char **labels, size_t max_labels);

/* The band table (static storage) and its length in *count (count may be NULL). */
const lhd_freq_band *lhd_freq_bands_table(size_t *count);

#ifdef __cplusplus
}
#endif

#endif
