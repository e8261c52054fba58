/* lhd_accel_csv.h - streaming reader of tri-axial accelerometer logs in CSV.
 *
 * Format: optional blank lines and '#' comment lines, then a header row naming the columns,
 * then one row per sample. Required columns `ax`, `ay`, `az` and, unless a sample rate is
 * given, `t` (s); in any order, names case-insensitive, surrounding spaces and double quotes
 * ignored, other columns ignored (but every row must have as many cells as the header). A name
 * may carry its unit: `t_s`; `ax_m_per_s2` or `ax_m_s2` (m/s^2), `ax_g` (standard gravity,
 * 9.80665 m/s^2); a bare name is in the unit of the options (m/s^2 by default), and a name whose
 * unit contradicts a unit given in the options is an error. Values are delivered in m/s^2. The
 * separator is told from the header line (lhd_column_csv_separator: ';', else a tab, else ',').
 * Numbers are read in the C locale ('.' decimal) by strtod, of any length; cells must be finite
 * numbers.
 * Lines end in "\n" or "\r\n" (the last line may lack it) and are at most
 * LHD_ACCEL_CSV_LINE_MAX bytes; a NUL byte anywhere is an error (a binary or damaged file).
 *
 * Time checks (with a `t` column): t strictly increasing, and every step within
 * LHD_ACCEL_CSV_STEP_TOLERANCE (1 %) of the first step t1 - t0, which defines the sample rate
 * (the first two data rows must be complete), or of a whole multiple of it; jitter beyond 1 %
 * is an error; use a given rate to read a log whose time stamps are too coarsely rounded.
 *
 * Missing samples: a row with an empty cell in a needed column, or a time step of k > 1 steps
 * (k - 1 samples missing). By default each is an error. With LHD_ACCEL_GAPS_INTERPOLATE the
 * missing samples are filled in linearly between the complete rows on either side (with a `t`
 * column the time says how many are missing; without it each empty-cell row is one); with
 * LHD_ACCEL_GAPS_SPLIT the log is cut there into segments (lhd_accel_csv_segment) and nothing
 * is filled in. Missing samples before the first or after the last complete row are dropped.
 * Either way lhd_accel_csv_gap_info counts the gaps and the missing samples.
 *
 * Errors carry "path:line:col: error: message" with 1-based line and column and the column name.
 */
#ifndef LHD_ACCEL_CSV_H
#define LHD_ACCEL_CSV_H

#include <stddef.h>

#include "lhd_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Allowed relative deviation of a time step from the first step. */
#define LHD_ACCEL_CSV_STEP_TOLERANCE 0.01

/* Most samples one gap may lack to be filled in by interpolation (20 s at 500 Hz); a longer
 * gap is an error in that mode. */
#define LHD_ACCEL_CSV_FILL_MAX 10000

/* Longest accepted line, bytes (without its line ending); a longer one is an error, so a file
 * without line breaks cannot exhaust memory. */
#define LHD_ACCEL_CSV_LINE_MAX (1024u * 1024u)

enum lhd_accel_unit {
  LHD_ACCEL_UNIT_AUTO = 0, /* bare column names are m/s^2; a unit in a name is used */
  LHD_ACCEL_UNIT_M_S2,     /* bare names are m/s^2; a name in g is an error */
  LHD_ACCEL_UNIT_G         /* bare names are in g; a name in m/s^2 is an error */
};

enum lhd_accel_gaps {
  LHD_ACCEL_GAPS_ERROR = 0,   /* a missing sample is an error */
  LHD_ACCEL_GAPS_INTERPOLATE, /* filled in linearly */
  LHD_ACCEL_GAPS_SPLIT        /* the log is cut into segments there */
};

typedef struct {
  double rate_hz;     /* > 0: samples are uniform at this rate and any `t` column is ignored;
                         0: the rate comes from the `t` column, which is then required */
  double min_rate_hz; /* refuse a lower sample rate with LHD_ERANGE (0: no check) */
} lhd_accel_csv_options;

/* How to read units and missing samples (lhd_accel_csv_open_with); zeros are the defaults. */
typedef struct {
  enum lhd_accel_unit unit;  /* unit of bare column names */
  enum lhd_accel_gaps gaps;  /* what a missing sample does */
} lhd_accel_csv_reading;

typedef struct {
  size_t gaps;             /* runs of missing samples met so far */
  size_t missing_samples;  /* samples they lacked (filled in, or not there with split) */
  size_t segments;         /* pieces delivered so far (1 + the splits) */
  size_t first_gap_line;   /* line of the first gap (0: none) */
} lhd_accel_csv_gaps_seen;

typedef struct lhd_accel_csv lhd_accel_csv;

/* Open path, read the header and (with a `t` column) the first two rows to fix the rate.
 * On success *out owns the reader (close with lhd_accel_csv_close). diag may be NULL; on error
 * it receives the message. Errors: LHD_EINVAL (NULL path/options/out, negative or non-finite
 * rates, unit or gaps out of range), LHD_EIO (cannot open or read), LHD_EPARSE (no header,
 * missing or duplicate column, a unit contradicting the options, bad cell, fewer than two rows
 * with `t`, bad time, NUL byte, line too long), LHD_ERANGE (rate
 * below min_rate_hz), LHD_ENOMEM. */
int lhd_accel_csv_open(const char *path, const lhd_accel_csv_options *options,
                       lhd_accel_csv **out, lhd_diag *diag);

/* lhd_accel_csv_open with units and gaps read as `reading` says (NULL: the defaults, m/s^2 for
 * bare names and a missing sample an error - what lhd_accel_csv_open does). */
int lhd_accel_csv_open_with(const char *path, const lhd_accel_csv_options *options,
                            const lhd_accel_csv_reading *reading, lhd_accel_csv **out,
                            lhd_diag *diag);

/* Sample rate, Hz (given, or 1 / (t1 - t0)). */
double lhd_accel_csv_rate(const lhd_accel_csv *reader);

/* Read up to max (> 0) samples into ax, ay, az (m/s^2, arrays of max). *count receives the
 * number read; 0 means end of file. Errors: LHD_EINVAL (NULL, max = 0), LHD_EIO, LHD_EPARSE
 * (bad row or time, NUL byte, line too long, no data rows at all - possible with a given
 * rate), LHD_ENOMEM; after an error the reader is spent (further reads fail the same way). Rows
 * read before the bad one in the same call are still counted in *count. */
int lhd_accel_csv_read(lhd_accel_csv *reader, double *ax, double *ay, double *az, size_t max,
                       size_t *count, lhd_diag *diag);

/* Samples delivered so far (interpolated ones included). */
size_t lhd_accel_csv_rows(const lhd_accel_csv *reader);

/* Segment (0-based) of the samples the last read delivered: with LHD_ACCEL_GAPS_SPLIT a read
 * never delivers samples of two segments, and a caller that sees this number change starts a
 * new piece before using them. Always 0 in the other modes. */
size_t lhd_accel_csv_segment(const lhd_accel_csv *reader);

/* Gaps met so far into *out (zeros for a NULL reader). */
void lhd_accel_csv_gap_info(const lhd_accel_csv *reader, lhd_accel_csv_gaps_seen *out);

/* Close and free; NULL is a no-op. */
void lhd_accel_csv_close(lhd_accel_csv *reader);

/* ---- the day's tasks ---------------------------------------------------------------------- */

/* Longest log path of a task file entry, bytes with the NUL. */
#define LHD_ACCEL_TASK_PATH_MAX 4096

/* One task of a working day: a log measured during it and the task's daily duration. */
typedef struct {
  char log[LHD_ACCEL_TASK_PATH_MAX]; /* accelerometer CSV, relative paths resolved against the
                                        task file's folder */
  double hours;                      /* daily exposure, h (0 < hours <= 24); 0 when not given */
  size_t line, col;                  /* where the entry is in the task file */
} lhd_accel_task;

/* Read a task file, YAML:
 *   tasks:
 *     - {log: loading.csv, hours: 2.5}
 *     - {log: haul.csv, hours: 4}
 * (at least one task; `hours` may be left out, then the caller's default applies; other keys
 * are errors). On success *tasks owns the [*n] tasks (free with free). Errors (diag
 * "FILE:LINE:COL: error: ... (key K)"): LHD_EINVAL (NULL), LHD_EIO, LHD_EPARSE, LHD_ENOMEM. */
int lhd_accel_tasks_load(const char *path, lhd_accel_task **tasks, size_t *n, lhd_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
