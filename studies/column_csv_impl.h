/* column_csv_impl.h - reader of a small numeric table in CSV whose header names a fixed set of
 * columns: the platform PSD of lhdopt seattest, a seat's transmissibility curve. Internal to
 * studies/: not installed.
 *
 * Format: line 1 is the header, exactly the given column names in any order (surrounding
 * spaces ignored; a missing, unknown or repeated name is an error); then one row per line with
 * as many cells, each a finite number (C locale, strtod); empty lines are skipped, "\r\n" line
 * ends accepted; no comments. A column may require positive or non-negative values and may have
 * to ascend strictly down the file. Lines are at most LHD_COLUMN_CSV_LINE_MAX bytes; a NUL byte
 * is an error.
 *
 * Errors carry "path:line:col: error: message" (1-based line and character column).
 */
#ifndef LHD_COLUMN_CSV_IMPL_H
#define LHD_COLUMN_CSV_IMPL_H

#include <stddef.h>

#include "lhd_error.h"

/* Most columns of a table. */
#define LHD_COLUMN_CSV_MAX 8
/* Longest line, bytes (the tables are short lines of numbers). */
#define LHD_COLUMN_CSV_LINE_MAX 4096

enum lhd_column_bound { LHD_COLUMN_ANY, LHD_COLUMN_POSITIVE, LHD_COLUMN_NONNEGATIVE };

typedef struct {
  const char *name;              /* header name, e.g. "freq_hz" */
  enum lhd_column_bound bound;   /* what every value must be */
  const char *bound_message;     /* the error when one is not, e.g. "freq_hz must be positive" */
  int ascending;                 /* 1: strictly ascending down the file */
} lhd_column_csv_column;

/* The cell separator of a CSV file, told from its header line: ';' if the line has one (a
 * spreadsheet's export where ',' is the decimal mark), else a tab if it has one and no ',', else
 * ','. The readers of this module take ','; the accelerometer-log reader takes all three. */
char lhd_column_csv_separator(const char *header_line);

/* Read the table `path` with the n_columns (1 .. LHD_COLUMN_CSV_MAX) columns `columns`, at least
 * min_rows rows (>= 1). On success values[j] owns the [*n_rows] values of columns[j] (free each
 * with free); on failure every values[j] is NULL and *n_rows 0. Errors: LHD_EINVAL (NULL or bad
 * arguments), LHD_EIO (cannot read: diag "path: error: cannot read: REASON"), LHD_EPARSE (diag
 * "path:line:col: error: ..."), LHD_ENOMEM. */
int lhd_column_csv_load(const char *path, const lhd_column_csv_column *columns, size_t n_columns,
                        size_t min_rows, double **values, size_t *n_rows, lhd_diag *diag);

#endif
