/* A small numeric CSV table with named columns (column_csv_impl.h). */
#include "column_csv_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A count in words when small ("two cells", "five rows"), else digits. */
static const char *count_text(size_t n, char *buf, size_t size) {
  static const char *const words[] = {"zero", "one", "two",   "three", "four", "five",
                                      "six",  "seven", "eight", "nine",  "ten"};
  if (n < sizeof words / sizeof *words) return words[n];
  snprintf(buf, size, "%zu", n);
  return buf;
}

/* The cell [b, e) without surrounding spaces and tabs (and a trailing CR). */
static void trim(const char **b, const char **e) {
  while (*b < *e && (**b == ' ' || **b == '\t')) (*b)++;
  while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '\t' || (*e)[-1] == '\r')) (*e)--;
}

/* One number filling the whole cell [b, e). */
static int parse_cell(const char *b, const char *e, double *x) {
  char cell[128];
  trim(&b, &e);
  size_t len = (size_t)(e - b);
  if (!len || len >= sizeof cell) return -1;
  memcpy(cell, b, len);
  cell[len] = '\0';
  char *end;
  errno = 0;
  *x = strtod(cell, &end);
  return *end || errno == ERANGE || !isfinite(*x) ? -1 : 0;
}

static int located(lhd_diag *diag, const char *path, size_t line, size_t col, const char *what) {
  lhd_diag_set_at(diag, path, line, col, "%s", what);
  return LHD_EPARSE;
}

/* Read line `lineno` into buf[LHD_COLUMN_CSV_LINE_MAX + 1] without its "\n": 1 a line, 0 end of
 * file, LHD_EPARSE at a NUL byte or past the longest line - as soon as it is read, so a path
 * such as /dev/zero fails at once instead of filling memory. */
static int read_line(FILE *in, const char *path, size_t lineno, char *buf, size_t *len,
                     lhd_diag *diag) {
  int ch;
  *len = 0;
  while ((ch = getc(in)) != EOF && ch != '\n') {
    if (!ch) return located(diag, path, lineno, *len + 1, "NUL byte");
    if (*len == LHD_COLUMN_CSV_LINE_MAX) return located(diag, path, lineno, *len + 1,
                                                        "line too long");
    buf[(*len)++] = (char)ch;
  }
  buf[*len] = '\0';
  return ch != EOF || *len > 0;
}

/* Match the header line to the columns: order[c] = the column of the table's cell c. */
static int parse_header(const char *path, const char *line, const lhd_column_csv_column *cols,
                        size_t n, size_t *order, lhd_diag *diag) {
  char expected[512] = "the header must be ";
  for (size_t j = 0; j < n; j++)
    snprintf(expected + strlen(expected), sizeof expected - strlen(expected), "%s%s",
             j ? "," : "", cols[j].name);
  if (n > 1)
    snprintf(expected + strlen(expected), sizeof expected - strlen(expected), " (in any order)");
  int seen[LHD_COLUMN_CSV_MAX] = {0};
  size_t cell = 0;
  for (const char *p = line;; cell++) {
    const char *e = strchr(p, ',');
    if (!e) e = p + strlen(p);
    const char *b = p, *end = e;
    trim(&b, &end);
    size_t j = 0;
    while (j < n && !(strlen(cols[j].name) == (size_t)(end - b) &&
                      !strncmp(cols[j].name, b, (size_t)(end - b))))
      j++;
    if (j == n || seen[j]) { /* so at most n cells reach order[] */
      lhd_diag_set_at(diag, path, 1, (size_t)(p - line) + 1, "%s: %s '%.*s'", expected,
                      j < n && seen[j] ? "repeated column" : "unknown column",
                      (int)(end - b > 40 ? 40 : end - b), b);
      return LHD_EPARSE;
    }
    seen[j] = 1;
    order[cell] = j;
    if (!*e) break;
    p = e + 1;
  }
  for (size_t j = 0; j < n; j++)
    if (!seen[j]) {
      lhd_diag_set_at(diag, path, 1, 1, "%s: no column '%s'", expected, cols[j].name);
      return LHD_EPARSE;
    }
  return LHD_OK;
}

/* Check and store the data row `line` (line number lineno) as row `row` of values. */
static int parse_row(const char *path, const char *line, size_t len, size_t lineno,
                     const lhd_column_csv_column *cols, size_t n, const size_t *order,
                     double **values, size_t row, lhd_diag *diag) {
  const char *start[LHD_COLUMN_CSV_MAX + 1];
  size_t cells = 0;
  for (const char *p = line;; p++) {
    if (cells <= n) start[cells] = p;
    cells++;
    p = strchr(p, ',');
    if (!p) break;
  }
  if (cells != n) {
    char buf[32];
    lhd_diag_set_at(diag, path, lineno, 1, "expected %s cells", count_text(n, buf, sizeof buf));
    return LHD_EPARSE;
  }
  double x[LHD_COLUMN_CSV_MAX];
  size_t col[LHD_COLUMN_CSV_MAX];
  for (size_t c = 0; c < n; c++) {
    const char *e = c + 1 < n ? start[c + 1] - 1 : line + len;
    col[order[c]] = (size_t)(start[c] - line) + 1;
    if (parse_cell(start[c], e, &x[order[c]]))
      return located(diag, path, lineno, col[order[c]], "not a finite number");
  }
  for (size_t j = 0; j < n; j++) {
    int ok = cols[j].bound == LHD_COLUMN_POSITIVE      ? x[j] > 0
             : cols[j].bound == LHD_COLUMN_NONNEGATIVE ? x[j] >= 0
                                                       : 1;
    if (!ok) return located(diag, path, lineno, col[j], cols[j].bound_message);
    if (cols[j].ascending && row && !(x[j] > values[j][row - 1])) {
      lhd_diag_set_at(diag, path, lineno, col[j], "%s must be strictly ascending", cols[j].name);
      return LHD_EPARSE;
    }
  }
  for (size_t j = 0; j < n; j++) values[j][row] = x[j];
  return LHD_OK;
}

char lhd_column_csv_separator(const char *line) {
  if (!line) return ',';
  if (strchr(line, ';')) return ';';
  if (strchr(line, '\t') && !strchr(line, ',')) return '\t';
  return ',';
}

int lhd_column_csv_load(const char *path, const lhd_column_csv_column *cols, size_t n,
                        size_t min_rows, double **values, size_t *n_rows, lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (!path || !cols || !values || !n_rows || n < 1 || n > LHD_COLUMN_CSV_MAX || min_rows < 1)
    return LHD_EINVAL;
  for (size_t j = 0; j < n; j++) values[j] = NULL;
  *n_rows = 0;
  FILE *in = fopen(path, "r");
  if (!in) {
    lhd_diag_set(diag, "%s: error: cannot read: %s", path, strerror(errno));
    return LHD_EIO;
  }
  char line[LHD_COLUMN_CSV_LINE_MAX + 1];
  size_t len, rows = 0, cap = 0, lineno = 0, order[LHD_COLUMN_CSV_MAX];
  int status = LHD_OK, got;
  while (!status && (got = read_line(in, path, lineno + 1, line, &len, diag)) != 0) {
    if (got < 0) {
      status = got;
      break;
    }
    lineno++;
    while (len && line[len - 1] == '\r') line[--len] = '\0';
    if (lineno == 1) {
      status = parse_header(path, line, cols, n, order, diag);
      continue;
    }
    if (!len) continue;
    if (rows == cap) {
      cap = cap ? 2 * cap : 64;
      for (size_t j = 0; j < n && !status; j++) {
        double *grown = realloc(values[j], cap * sizeof *grown);
        if (grown) values[j] = grown;
        else status = LHD_ENOMEM;
      }
      if (status) break;
    }
    status = parse_row(path, line, len, lineno, cols, n, order, values, rows, diag);
    rows += !status;
  }
  if (!status && ferror(in)) {
    lhd_diag_set(diag, "%s: error: cannot read: %s", path, strerror(errno));
    status = LHD_EIO;
  }
  fclose(in);
  char buf[32];
  if (!status && lineno == 0) status = located(diag, path, 1, 1, "empty file");
  if (!status && rows < min_rows) {
    lhd_diag_set_at(diag, path, lineno, 1, "give at least %s rows",
                    count_text(min_rows, buf, sizeof buf));
    status = LHD_EPARSE;
  }
  if (status) {
    for (size_t j = 0; j < n; j++) {
      free(values[j]);
      values[j] = NULL;
    }
    return status;
  }
  *n_rows = rows;
  return LHD_OK;
}
