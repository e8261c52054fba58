/* lhd_calibration_file.h - the `calibration` section of a study file (docs/calibration.md):
 * which named parameters to fit, within which bounds, and the measurements to fit them to.
 *
 * A target is one scenario of the study and either
 *  - a measured tri-axial accelerometer log (`log`, read here: its one-third-octave band
 *    powers per axis, lhd_octave_bands.h), at the seat pad or at a point of a body (`point`),
 *  - or numbers: weighted r.m.s. per axis (`aw`, m/s^2) with their standard deviations (`sd`).
 * The logs are read while the file is parsed, so a log that cannot support a band is reported
 * at the target's `log` key like any other input error.
 */
#ifndef LHD_CALIBRATION_FILE_H
#define LHD_CALIBRATION_FILE_H

#include <stddef.h>

#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_octave_bands.h"
#include "lhd_study_file.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_CALIBRATION_MAX_TARGETS 16

enum lhd_calibration_target_kind { LHD_CALIBRATION_LOG, LHD_CALIBRATION_AW };

typedef struct {
  enum lhd_calibration_target_kind kind;
  size_t scenario;             /* index into the study's scenarios */
  int point_body;              /* body of the measuring point, -1 = the seat pad */
  double point_m[3];           /* the point, vehicle frame, m (point_body >= 0) */
  int axis_used[3];            /* x, y, z compared (log: the axes asked for whose measured band
                                  powers are all positive; aw: the axes given) */
  /* log targets */
  char log_path[4096];         /* the log, resolved relative to the study file */
  double rate_hz;              /* its sample rate, Hz */
  size_t samples;
  double duration_s;           /* samples / rate, s */
  double effective_s;          /* T_e of the Hann periodogram, s (lhd_octave_effective_duration) */
  lhd_octave_band bands[LHD_OCTAVE_BANDS_MAX];
  size_t n_bands;
  double power[3][LHD_OCTAVE_BANDS_MAX]; /* measured band mean squares per axis, (m/s^2)^2 */
  /* aw targets */
  double aw_m_s2[3];           /* weighted r.m.s. x, y, z (Wd, Wd, Wk), m/s^2 */
  double sd_m_s2[3];           /* their standard deviations, m/s^2 (> 0) */
} lhd_calibration_target;

typedef struct {
  lhd_design_problem problem;  /* the parameters as design variables (vehicle and study-level
                                  ones), on the study's vehicle and ensemble */
  lhd_calibration_target targets[LHD_CALIBRATION_MAX_TARGETS];
  size_t n_targets;
  size_t starts;               /* multi-start: the baseline, then random points (default 3) */
  unsigned long seed;          /* of the random starts (default 1) */
  size_t max_iterations;       /* Levenberg-Marquardt iterations per start (default 50) */
} lhd_calibration;

/* Parse the `calibration` section of the study file `path` (already loaded as `study`) and read
 * its logs. *out is zeroed first. Errors: LHD_EIO, LHD_EPARSE (diag "FILE:LINE:COL: error: ...
 * (key PATH)", for a log's own problems the log's location or the study's `log` key),
 * LHD_ENOMEM. */
int lhd_calibration_file_load(const char *path, const lhd_study *study, lhd_calibration *out,
                              lhd_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
