/* lhd_report_data.h - reading back the files a command wrote, for its report: CSV tables with a
 * header row and JSON documents. The readers keep the text of every cell as written, so a report
 * shows exactly the numbers of the run's files; a number is parsed only where a figure needs it.
 * Columns are found by name, so files with more columns than a report knows (a newer lhdopt,
 * added columns) read the same.
 *
 * Errors: LHD_EIO (cannot read the file: errno kept), LHD_EPARSE (malformed: diag gets
 * "PATH:LINE:COL: error: ..."), LHD_ENOMEM, LHD_EINVAL (NULL arguments).
 */
#ifndef LHD_REPORT_DATA_H
#define LHD_REPORT_DATA_H

#include <stddef.h>

#include "lhd_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- CSV ------------------------------------------------------------------------------------ */

typedef struct {
  size_t n_columns, n_rows;
  char **names; /* [n_columns], the header row */
  char **cells; /* [n_rows * n_columns], row-major; an empty cell is "" */
} lhd_csv_table;

/* Parse CSV text (RFC 4180: fields separated by commas, double-quoted fields may hold commas,
 * quotes written twice and line breaks; LF or CRLF line ends; a final line end optional). The
 * first row names the columns; every further row must have as many fields; empty lines are
 * skipped. `name` is the file name used in messages. */
int lhd_csv_table_parse(const char *text, size_t length, const char *name, lhd_csv_table *out,
                        lhd_diag *diag);

/* Read and parse the file at path. */
int lhd_csv_table_read(const char *path, lhd_csv_table *out, lhd_diag *diag);

/* Free and zero; NULL is a no-op. */
void lhd_csv_table_free(lhd_csv_table *table);

/* Index of the column with this name, or -1. */
int lhd_csv_table_column(const lhd_csv_table *table, const char *name);

/* Cell text of a row and column; "" when the column is -1 or out of range. */
const char *lhd_csv_table_cell(const lhd_csv_table *table, size_t row, int column);

/* Cell as a number: NaN when empty, not a number, or the column is -1. */
double lhd_csv_table_number(const lhd_csv_table *table, size_t row, int column);

/* A column as numbers (NaN as above) into a new array of n_rows values; NULL when out of
 * memory or the table has no rows. Free with free(). */
double *lhd_csv_table_numbers(const lhd_csv_table *table, int column);

/* ---- JSON ----------------------------------------------------------------------------------- */

typedef struct lhd_json_doc lhd_json_doc;

/* Read and parse the JSON (or YAML) file at path. On success *out owns the document. */
int lhd_json_doc_read(const char *path, lhd_json_doc **out, lhd_diag *diag);

/* Free; NULL is a no-op. */
void lhd_json_doc_free(lhd_json_doc *doc);

/* The node at a path of keys and sequence indices below the root, "/eu_2002_44_ec/hours_to_
 * action", "/scenarios/0/speed_kmh" ("" or "/" is the root). Each accessor returns a "missing"
 * value when the path does not exist or holds another kind of node. */

/* Scalar text as written ("0.8745166825617237", "true", "x"); NULL when missing, not a scalar
 * or null. Owned by the document. */
const char *lhd_json_doc_text(const lhd_json_doc *doc, const char *path);

/* Scalar as a number; NaN when missing, null or not a number. */
double lhd_json_doc_number(const lhd_json_doc *doc, const char *path);

/* Number of items of a sequence or pairs of a mapping; 0 when missing or a scalar. */
size_t lhd_json_doc_count(const lhd_json_doc *doc, const char *path);

/* Key of pair i of the mapping at path; NULL when missing. Owned by the document. */
const char *lhd_json_doc_key(const lhd_json_doc *doc, const char *path, size_t i);

/* True when the path exists (any node, null included). */
int lhd_json_doc_has(const lhd_json_doc *doc, const char *path);

#ifdef __cplusplus
}
#endif

#endif
