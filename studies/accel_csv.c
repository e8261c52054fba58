/* Streaming accelerometer CSV reader. See lhd_accel_csv.h. */
#include "lhd_accel_csv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "column_csv_impl.h"
#include "lhd_error.h"
#include "yaml_reader_impl.h"

enum { COL_T, COL_AX, COL_AY, COL_AZ, N_COLS };
static const char *const col_names[N_COLS] = {"t", "ax", "ay", "az"};

/* Standard gravity, m/s^2 per g (ISO 80000-3). */
#define G_M_S2 9.80665

/* Unit suffixes a header name may carry; "_s" only on t, the others only on ax, ay, az. */
typedef struct {
  const char *suffix;
  enum lhd_accel_unit unit; /* LHD_ACCEL_UNIT_AUTO for the time suffix */
} unit_suffix;
static const unit_suffix suffixes[] = {{"", LHD_ACCEL_UNIT_AUTO},
                                       {"_m_per_s2", LHD_ACCEL_UNIT_M_S2},
                                       {"_m_s2", LHD_ACCEL_UNIT_M_S2},
                                       {"_g", LHD_ACCEL_UNIT_G},
                                       {"_s", LHD_ACCEL_UNIT_AUTO}};

static const char *unit_name(enum lhd_accel_unit u) { return u == LHD_ACCEL_UNIT_G ? "g" : "m/s2"; }

/* Case-insensitive comparison of the header cell b[0..len) with name + suffix. */
static bool header_is(const char *b, size_t len, const char *name, const char *suffix) {
  size_t nl = strlen(name), sl = strlen(suffix);
  if (len != nl + sl) return false;
  for (size_t i = 0; i < len; i++)
    if (tolower((unsigned char)b[i]) != (i < nl ? name[i] : suffix[i - nl])) return false;
  return true;
}

/* One parsed data row. */
typedef struct {
  double v[N_COLS];       /* t (if used), ax, ay, az (m/s^2) */
  size_t line;            /* its line number */
  size_t col[N_COLS];     /* 1-based character column of each cell */
  bool missing;           /* a needed cell is empty (gap modes only) */
} row;

/* Bytes read from the file at a time (the reader's own buffer; the FILE is unbuffered). */
#define IN_BLOCK 65536

struct lhd_accel_csv {
  FILE *file;
  char *path;
  char *in;            /* input block, IN_BLOCK bytes */
  size_t in_pos, in_len; /* unread bytes are in[in_pos..in_len) */
  char *buf;           /* current line, NUL-terminated, without its line ending */
  size_t len;          /* its length in bytes */
  size_t cap;          /* capacity of buf */
  size_t line;         /* number of the last line read */
  char sep;            /* cell separator */
  size_t n_fields;     /* cells per row (header) */
  long index[N_COLS];  /* field index of each column, -1 if absent */
  double scale[N_COLS]; /* factor to m/s^2 (s for t) of each column */
  enum lhd_accel_unit unit;  /* of the bare columns */
  enum lhd_accel_gaps gaps;
  bool use_t;          /* time from the t column */
  double rate_hz;
  double t0, dt;       /* first time, nominal step */
  double t_prev;       /* time of the last complete row */
  row pending[2];      /* rows read ahead by open */
  size_t n_pending, next_pending;
  bool have_prev;      /* prev holds the last complete row */
  row prev;
  row held;            /* a complete row after a gap, delivered after the fill or the break */
  bool have_held;
  size_t fill_total, fill_done; /* interpolation of fill_total - 1 samples before held */
  size_t missing_run;  /* empty-cell rows since prev, without a t column */
  size_t missing_line; /* line of the first of them */
  bool break_next;     /* split: the next sample starts a new segment */
  size_t segment;      /* segment of the samples last delivered */
  size_t gaps_seen, missing_samples, first_gap_line;
  size_t rows;         /* samples delivered */
  int failed;          /* sticky error status */
  lhd_diag failed_diag;
};

/* Append n bytes to the current line, growing buf (never beyond LHD_ACCEL_CSV_LINE_MAX). */
static int append(lhd_accel_csv *r, const char *b, size_t n, lhd_diag *diag) {
  if (n > LHD_ACCEL_CSV_LINE_MAX - r->len) {
    lhd_diag_set_at(diag, r->path, r->line + 1, LHD_ACCEL_CSV_LINE_MAX + 1,
                    "line longer than %lu bytes (not an accelerometer log?)",
                    (unsigned long)LHD_ACCEL_CSV_LINE_MAX);
    return LHD_EPARSE;
  }
  if (r->cap - r->len <= n) { /* room for the bytes and the terminating NUL */
    size_t cap = r->cap ? r->cap : 256;
    while (cap - r->len <= n) cap *= 2;
    char *grown = realloc(r->buf, cap);
    if (!grown) {
      lhd_diag_set_at(diag, r->path, r->line + 1, 1, "out of memory reading a %zu-byte line",
                      r->len + n);
      return LHD_ENOMEM;
    }
    r->buf = grown;
    r->cap = cap;
  }
  memcpy(r->buf + r->len, b, n);
  r->len += n;
  return LHD_OK;
}

/* Read the next line into r->buf (NUL-terminated, without its "\n" or "\r\n"; the last line
 * needs no line ending). A NUL byte anywhere is an error, found as soon as it is read (so
 * /dev/zero fails at once). Returns 1 on a line, 0 at end of file, or LHD_EIO, LHD_EPARSE,
 * LHD_ENOMEM with diag set. */
static int read_line(lhd_accel_csv *r, lhd_diag *diag) {
  r->len = 0;
  bool any = false; /* bytes of this line seen (an empty last line is no line) */
  for (;;) {
    if (r->in_pos == r->in_len) {
      r->in_pos = 0;
      r->in_len = fread(r->in, 1, IN_BLOCK, r->file);
      if (r->in_len == 0) {
        if (ferror(r->file)) {
          if (r->line > 0)
            lhd_diag_set_at(diag, r->path, 0, 0, "read failed after line %zu: %s", r->line,
                            strerror(errno));
          else
            lhd_diag_set_at(diag, r->path, 0, 0, "read failed: %s", strerror(errno));
          return LHD_EIO;
        }
        if (!any) return 0;
        break;
      }
    }
    const char *b = r->in + r->in_pos;
    size_t avail = r->in_len - r->in_pos;
    const char *nl = memchr(b, '\n', avail);
    size_t n = nl ? (size_t)(nl - b) : avail;
    const char *nul = memchr(b, '\0', n);
    if (nul) {
      lhd_diag_set_at(diag, r->path, r->line + 1, r->len + (size_t)(nul - b) + 1,
                      "NUL byte (a binary file, or a log cut off by a crash?)");
      return LHD_EPARSE;
    }
    int rc = append(r, b, n, diag);
    if (rc) return rc;
    any = true;
    r->in_pos += nl ? n + 1 : n;
    if (nl) break;
  }
  r->line++;
  while (r->len > 0 && r->buf[r->len - 1] == '\r') r->len--;
  r->buf[r->len] = '\0';
  return 1;
}

static bool blank_or_comment(const char *s) {
  while (*s == ' ' || *s == '\t') s++;
  return *s == '\0' || *s == '#';
}

/* Trim spaces and tabs of [*b, *e). */
static void trim(const char **b, const char **e) {
  while (*b < *e && (**b == ' ' || **b == '\t')) (*b)++;
  while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '\t')) (*e)--;
}

static int parse_header(lhd_accel_csv *r, lhd_diag *diag) {
  const char *s = r->buf;
  if ((unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
    s += 3; /* UTF-8 byte-order mark */
  r->sep = lhd_column_csv_separator(s);
  size_t field = 0;
  for (int c = 0; c < N_COLS; c++) r->index[c] = -1;
  for (const char *p = s;; field++) {
    const char *e = strchr(p, r->sep);
    if (!e) e = p + strlen(p);
    const char *b = p, *end = e;
    trim(&b, &end);
    if (end - b >= 2 && *b == '"' && end[-1] == '"') {
      b++;
      end--;
    }
    size_t len = (size_t)(end - b);
    for (int c = 0; c < N_COLS; c++) {
      size_t k = 0, n_suffixes = sizeof suffixes / sizeof *suffixes;
      /* "_s" names t only; the acceleration suffixes name ax, ay, az only */
      while (k < n_suffixes &&
             !((k == 0 || (c == COL_T) == (k == n_suffixes - 1)) &&
               header_is(b, len, col_names[c], suffixes[k].suffix)))
        k++;
      if (k == n_suffixes) continue;
      size_t col = (size_t)(b - r->buf) + 1;
      if (r->index[c] >= 0) {
        lhd_diag_set_at(diag, r->path, r->line, col, "duplicate column '%s'", col_names[c]);
        return LHD_EPARSE;
      }
      enum lhd_accel_unit u = suffixes[k].unit;
      if (c != COL_T && u != LHD_ACCEL_UNIT_AUTO && r->unit != LHD_ACCEL_UNIT_AUTO &&
          u != r->unit) {
        lhd_diag_set_at(diag, r->path, r->line, col,
                        "column '%.*s' is in %s but --unit says %s", (int)len, b, unit_name(u),
                        unit_name(r->unit));
        return LHD_EPARSE;
      }
      if (u == LHD_ACCEL_UNIT_AUTO) u = r->unit;
      r->scale[c] = c != COL_T && u == LHD_ACCEL_UNIT_G ? G_M_S2 : 1.0;
      r->index[c] = (long)field;
    }
    if (*e == '\0') break;
    p = e + 1;
  }
  r->n_fields = field + 1;
  for (int c = COL_AX; c < N_COLS; c++) {
    if (r->index[c] < 0) {
      lhd_diag_set_at(diag, r->path, r->line, 1,
                      "missing column '%s' (the header needs ax, ay, az and t, or a given rate)",
                      col_names[c]);
      return LHD_EPARSE;
    }
  }
  if (r->use_t && r->index[COL_T] < 0) {
    lhd_diag_set_at(diag, r->path, r->line, 1,
                    "missing column 't' (time in s); without it give the sample rate (--rate)");
    return LHD_EPARSE;
  }
  if (!r->use_t) r->index[COL_T] = -1;
  return LHD_OK;
}

/* Parse r->buf as a data row. An empty cell is an error, or (gap modes) marks the row missing. */
static int parse_row(lhd_accel_csv *r, row *out, lhd_diag *diag) {
  size_t field = 0;
  const char *p = r->buf, *lim = r->buf + r->len;
  out->line = r->line;
  out->missing = false;
  for (;; field++) {
    const char *e = memchr(p, r->sep, (size_t)(lim - p));
    if (!e) e = lim;
    if (field < r->n_fields) {
      for (int c = 0; c < N_COLS; c++) {
        if (r->index[c] != (long)field) continue;
        const char *b = p, *end = e;
        trim(&b, &end);
        size_t col = (size_t)(b - r->buf) + 1;
        out->col[c] = col;
        if (b == end) {
          if (r->gaps != LHD_ACCEL_GAPS_ERROR) {
            out->missing = true;
            continue;
          }
          lhd_diag_set_at(diag, r->path, r->line, col,
                          "column '%s': empty cell (a missing sample? see --gaps)", col_names[c]);
          return LHD_EPARSE;
        }
        /* strtod straight on the line: it stops at the separator (or the trimmed blanks, or
           the NUL) that ends the cell, so a number of any length is read without a copy */
        char *stop;
        double v = strtod(b, &stop);
        if (stop != end) {
          lhd_diag_set_at(diag, r->path, r->line, col, "column '%s': not a number: '%.*s%s'",
                          col_names[c], (int)(end - b > 40 ? 40 : end - b), b,
                          end - b > 40 ? "..." : "");
          return LHD_EPARSE;
        }
        if (!isfinite(v) || !isfinite(v * r->scale[c])) {
          lhd_diag_set_at(diag, r->path, r->line, col, "column '%s': not a finite number: '%.*s%s'",
                          col_names[c], (int)(end - b > 40 ? 40 : end - b), b,
                          end - b > 40 ? "..." : "");
          return LHD_EPARSE;
        }
        out->v[c] = v * r->scale[c];
      }
    }
    if (e == lim) break;
    p = e + 1;
  }
  if (field + 1 != r->n_fields) {
    lhd_diag_set_at(diag, r->path, r->line, r->len + 1, "row has %zu cells, the header has %zu",
                    field + 1, r->n_fields);
    return LHD_EPARSE;
  }
  return LHD_OK;
}

/* Next data row (skipping blank and comment lines): 1 row, 0 EOF, < 0 error. */
static int next_row(lhd_accel_csv *r, row *out, lhd_diag *diag) {
  for (;;) {
    int rc = read_line(r, diag);
    if (rc < 0) return rc;
    if (rc == 0) return 0;
    if (blank_or_comment(r->buf)) continue;
    rc = parse_row(r, out, diag);
    return rc < 0 ? rc : 1;
  }
}

/* A data row for open, which fixes the step from the first two: they must be complete. */
static int next_complete_row(lhd_accel_csv *r, row *out, lhd_diag *diag) {
  int rc = next_row(r, out, diag);
  if (rc == 1 && out->missing) {
    lhd_diag_set_at(diag, r->path, out->line, 1,
                    "an empty cell in the first two data rows, which fix the time step");
    return LHD_EPARSE;
  }
  return rc;
}

/* Samples from the previous complete row to w (1 without a gap), from the t column. */
static int time_steps(lhd_accel_csv *r, const row *w, size_t *steps, lhd_diag *diag) {
  double t = w->v[COL_T], step = t - r->t_prev;
  if (!(step > 0.0)) {
    lhd_diag_set_at(diag, r->path, w->line, w->col[COL_T],
                    "column 't': time not increasing: %.9g s after %.9g s", t, r->t_prev);
    return LHD_EPARSE;
  }
  double k = round(step / r->dt);
  bool whole = k >= 1.0 && fabs(step - k * r->dt) <= LHD_ACCEL_CSV_STEP_TOLERANCE * r->dt;
  if (!whole || (k > 1.0 && r->gaps == LHD_ACCEL_GAPS_ERROR)) {
    lhd_diag_set_at(
        diag, r->path, w->line, w->col[COL_T],
        "column 't': uneven time step %.9g s (t = %.9g s) where the first step is %.9g s "
        "(tolerance %g %%; %s)",
        step, t, r->dt, 100.0 * LHD_ACCEL_CSV_STEP_TOLERANCE,
        whole ? "missing samples: see --gaps" : "not a whole number of steps");
    return LHD_EPARSE;
  }
  if (k > 1e9 || (r->gaps == LHD_ACCEL_GAPS_INTERPOLATE && k > LHD_ACCEL_CSV_FILL_MAX + 1.0)) {
    lhd_diag_set_at(diag, r->path, w->line, w->col[COL_T],
                    "column 't': a gap of %.9g s (%.0f samples) is too long to fill in (at most "
                    "%d; --gaps split cuts the log there instead)",
                    step, k - 1.0, LHD_ACCEL_CSV_FILL_MAX);
    return LHD_EPARSE;
  }
  *steps = (size_t)k;
  return LHD_OK;
}

static int fail(lhd_accel_csv *r, int rc, lhd_diag *diag) {
  r->failed = rc;
  if (diag) r->failed_diag = *diag;
  else
    lhd_diag_set_at(&r->failed_diag, r->path, 0, 0, "%s", lhd_strerror(rc));
  return rc;
}

int lhd_accel_csv_open(const char *path, const lhd_accel_csv_options *options,
                       lhd_accel_csv **out, lhd_diag *diag) {
  return lhd_accel_csv_open_with(path, options, NULL, out, diag);
}

int lhd_accel_csv_open_with(const char *path, const lhd_accel_csv_options *options,
                            const lhd_accel_csv_reading *reading, lhd_accel_csv **out,
                            lhd_diag *diag) {
  static const lhd_accel_csv_reading defaults = {LHD_ACCEL_UNIT_AUTO, LHD_ACCEL_GAPS_ERROR};
  if (!reading) reading = &defaults;
  if (!path || !options || !out || !isfinite(options->rate_hz) || options->rate_hz < 0.0 ||
      !isfinite(options->min_rate_hz) || options->min_rate_hz < 0.0 ||
      (unsigned)reading->unit > LHD_ACCEL_UNIT_G ||
      (unsigned)reading->gaps > LHD_ACCEL_GAPS_SPLIT) {
    lhd_diag_set_at(diag, path ? path : "(null)", 0, 0, "invalid reader options");
    return LHD_EINVAL;
  }
  if (options->rate_hz > 0.0 && options->rate_hz < options->min_rate_hz) {
    lhd_diag_set_at(diag, path, 0, 0, "sample rate %g Hz is below the minimum %g Hz",
                    options->rate_hz, options->min_rate_hz);
    return LHD_ERANGE;
  }
  lhd_accel_csv *r = calloc(1, sizeof *r);
  if (!r || !(r->path = malloc(strlen(path) + 1))) {
    free(r);
    lhd_diag_set_at(diag, path, 0, 0, "out of memory");
    return LHD_ENOMEM;
  }
  strcpy(r->path, path);
  r->use_t = !(options->rate_hz > 0.0);
  r->rate_hz = options->rate_hz;
  r->unit = reading->unit;
  r->gaps = reading->gaps;
  int rc;
  r->file = fopen(path, "r");
  if (!r->file) {
    lhd_diag_set_at(diag, path, 0, 0, "cannot open: %s", strerror(errno));
    rc = LHD_EIO;
    goto error;
  }
  if (!(r->in = malloc(IN_BLOCK))) {
    lhd_diag_set_at(diag, path, 0, 0, "out of memory");
    rc = LHD_ENOMEM;
    goto error;
  }
  setvbuf(r->file, NULL, _IONBF, 0); /* read() straight into r->in */
  /* header */
  for (;;) {
    rc = read_line(r, diag);
    if (rc < 0) goto error;
    if (rc == 0) {
      lhd_diag_set_at(diag, path, r->line + 1, 1, "no header row (%s)",
                      r->line == 0 ? "empty file" : "only blank or comment lines");
      rc = LHD_EPARSE;
      goto error;
    }
    if (!blank_or_comment(r->buf)) break;
  }
  if ((rc = parse_header(r, diag)) != LHD_OK) goto error;
  if (r->use_t) {
    for (size_t i = 0; i < 2; i++) {
      rc = next_complete_row(r, &r->pending[i], diag);
      if (rc < 0) goto error;
      if (rc == 0) {
        lhd_diag_set_at(diag, path, r->line + 1, 1,
                        "%s: need at least two rows to know the sample rate from column 't'",
                        i == 0 ? "no data rows" : "only one data row");
        rc = LHD_EPARSE;
        goto error;
      }
    }
    r->n_pending = 2;
    const row *w0 = &r->pending[0], *w1 = &r->pending[1];
    r->t0 = r->t_prev = w0->v[COL_T];
    r->dt = w1->v[COL_T] - r->t0;
    if (!(r->dt > 0.0)) {
      lhd_diag_set_at(diag, path, w1->line, w1->col[COL_T],
                      "column 't': time not increasing: %.9g s after %.9g s", w1->v[COL_T], r->t0);
      rc = LHD_EPARSE;
      goto error;
    }
    r->rate_hz = 1.0 / r->dt;
    if (!isfinite(r->rate_hz)) { /* a step below 1 / DBL_MAX (5.6e-309 s) */
      lhd_diag_set_at(diag, path, w1->line, w1->col[COL_T],
                      "column 't': time step %.9g s is too small (no finite sample rate)", r->dt);
      rc = LHD_EPARSE;
      goto error;
    }
    if (options->min_rate_hz > 0.0 && r->rate_hz < options->min_rate_hz * (1.0 - 1e-9)) {
      lhd_diag_set_at(diag, path, w1->line, w1->col[COL_T],
                      "column 't': sample rate %.6g Hz (step %.9g s) is below the minimum %g Hz",
                      r->rate_hz, r->dt, options->min_rate_hz);
      rc = LHD_ERANGE;
      goto error;
    }
  }
  *out = r;
  return LHD_OK;
error:
  lhd_accel_csv_close(r);
  return rc;
}

double lhd_accel_csv_rate(const lhd_accel_csv *reader) { return reader ? reader->rate_hz : NAN; }

size_t lhd_accel_csv_rows(const lhd_accel_csv *reader) { return reader ? reader->rows : 0; }

size_t lhd_accel_csv_segment(const lhd_accel_csv *reader) { return reader ? reader->segment : 0; }

void lhd_accel_csv_gap_info(const lhd_accel_csv *reader, lhd_accel_csv_gaps_seen *out) {
  if (!out) return;
  memset(out, 0, sizeof *out);
  if (!reader) return;
  out->gaps = reader->gaps_seen;
  out->missing_samples = reader->missing_samples;
  out->segments = reader->segment + 1;
  out->first_gap_line = reader->first_gap_line;
}

/* A gap of `missing` samples before row w: count it and set up the fill or the break. */
static void gap_before(lhd_accel_csv *r, const row *w, size_t missing, size_t line) {
  r->gaps_seen++;
  r->missing_samples += missing;
  if (!r->first_gap_line) r->first_gap_line = line;
  r->held = *w;
  r->have_held = true;
  if (r->gaps == LHD_ACCEL_GAPS_INTERPOLATE) {
    r->fill_total = missing + 1;
    r->fill_done = 0;
  } else {
    r->break_next = true;
  }
}

/* The next sample into *w: 1 a sample, 0 end of file, or an error; split: 2 when the next
 * sample starts a new segment (nothing delivered). */
static int next_sample(lhd_accel_csv *r, row *w, lhd_diag *diag) {
  for (;;) {
    if (r->have_held && r->fill_total) {
      if (++r->fill_done < r->fill_total) { /* linear between prev and held */
        double u = (double)r->fill_done / (double)r->fill_total;
        for (int c = COL_AX; c < N_COLS; c++)
          w->v[c] = r->prev.v[c] + u * (r->held.v[c] - r->prev.v[c]);
        return 1;
      }
      r->fill_total = 0;
    }
    if (r->have_held) {
      if (r->break_next) {
        r->break_next = false;
        return 2;
      }
      r->have_held = false;
      *w = r->prev = r->held;
      r->have_prev = true;
      return 1;
    }
    row x;
    if (r->next_pending < r->n_pending) {
      x = r->pending[r->next_pending++];
    } else {
      int rc = next_row(r, &x, diag);
      if (rc <= 0) {
        if (rc == 0 && r->missing_run) { /* missing samples at the end: nothing to bridge to */
          r->gaps_seen++;
          r->missing_samples += r->missing_run;
          if (!r->first_gap_line) r->first_gap_line = r->missing_line;
          r->missing_run = 0;
        }
        return rc;
      }
    }
    if (x.missing) {
      if (!r->use_t && !r->missing_run++) r->missing_line = x.line;
      else if (r->use_t && !r->missing_line) r->missing_line = x.line;
      continue;
    }
    size_t steps = 1 + r->missing_run;
    if (r->use_t && r->have_prev) {
      int rc = time_steps(r, &x, &steps, diag);
      if (rc) return rc;
    }
    size_t line = r->missing_line ? r->missing_line : x.line;
    r->missing_run = 0;
    r->missing_line = 0;
    if (r->use_t) r->t_prev = x.v[COL_T];
    if (!r->have_prev) { /* missing samples before the first complete row are dropped */
      if (steps > 1 || line != x.line) {
        r->gaps_seen++;
        r->missing_samples += steps - 1;
        if (!r->first_gap_line) r->first_gap_line = line;
      }
      *w = r->prev = x;
      r->have_prev = true;
      return 1;
    }
    if (steps > 1) {
      gap_before(r, &x, steps - 1, line);
      continue;
    }
    *w = r->prev = x;
    return 1;
  }
}

int lhd_accel_csv_read(lhd_accel_csv *reader, double *ax, double *ay, double *az, size_t max,
                       size_t *count, lhd_diag *diag) {
  if (!reader || !count || max == 0 || !ax || !ay || !az) return LHD_EINVAL;
  *count = 0;
  lhd_diag local;
  if (!diag) diag = &local; /* the reader keeps the message of a failure */
  if (reader->failed) {
    *diag = reader->failed_diag;
    return reader->failed;
  }
  size_t n = 0;
  while (n < max) {
    row w;
    int rc = next_sample(reader, &w, diag);
    if (rc == 2) {
      if (n > 0) { /* deliver this segment's samples first; the break is taken next call */
        reader->break_next = true;
        break;
      }
      reader->segment++;
      continue;
    }
    if (rc < 0) {
      *count = n;
      return fail(reader, rc, diag);
    }
    if (rc == 0) {
      if (reader->rows + n == 0) { /* header only (possible with a given rate) */
        lhd_diag_set_at(diag, reader->path, reader->line + 1, 1, "no data rows");
        return fail(reader, LHD_EPARSE, diag);
      }
      break;
    }
    ax[n] = w.v[COL_AX];
    ay[n] = w.v[COL_AY];
    az[n] = w.v[COL_AZ];
    n++;
  }
  reader->rows += n;
  *count = n;
  return LHD_OK;
}

void lhd_accel_csv_close(lhd_accel_csv *reader) {
  if (!reader) return;
  if (reader->file) fclose(reader->file);
  free(reader->in);
  free(reader->buf);
  free(reader->path);
  free(reader);
}

int lhd_accel_tasks_load(const char *path, lhd_accel_task **tasks, size_t *n, lhd_diag *diag) {
  if (tasks) *tasks = NULL;
  if (n) *n = 0;
  if (!path || !tasks || !n) return LHD_EINVAL;
  static const char *const top_keys[] = {"tasks", NULL}, *const task_keys[] = {"log", "hours",
                                                                              NULL};
  lhd_yaml_reader r;
  lhd_yaml_cursor root, list;
  int status = lhd_yaml_reader_open(&r, path, diag, &root);
  if (status) {
    lhd_yaml_reader_close(&r);
    return status;
  }
  size_t count = 0;
  status = lhd_yaml_expect_mapping(&r, &root, top_keys);
  if (!status) status = lhd_yaml_child(&r, &root, "tasks", true, &list);
  if (!status) status = lhd_yaml_expect_sequence(&r, &list, &count);
  if (!status && count == 0) status = lhd_yaml_error(&r, &list, "give at least one task");
  lhd_accel_task *t = status ? NULL : calloc(count, sizeof *t);
  if (!status && !t) {
    lhd_diag_set(diag, "out of memory reading %s", path);
    status = LHD_ENOMEM;
  }
  const char *slash = strrchr(path, '/');
  int dir_len = slash ? (int)(slash - path) : 1;
  const char *dir = slash ? path : ".";
  for (size_t i = 0; !status && i < count; i++) {
    lhd_yaml_cursor item, log, hours;
    char rel[LHD_ACCEL_TASK_PATH_MAX];
    status = lhd_yaml_item(&r, &list, i, &item);
    if (!status) status = lhd_yaml_expect_mapping(&r, &item, task_keys);
    if (!status) status = lhd_yaml_child(&r, &item, "log", true, &log);
    if (!status) status = lhd_yaml_string(&r, &log, rel, sizeof rel);
    if (!status) {
      int len = rel[0] == '/' ? snprintf(t[i].log, sizeof t[i].log, "%s", rel)
                              : snprintf(t[i].log, sizeof t[i].log, "%.*s/%s", dir_len, dir, rel);
      if (len < 0 || (size_t)len >= sizeof t[i].log)
        status = lhd_yaml_error(&r, &log, "log path too long");
    }
    if (!status) status = lhd_yaml_child(&r, &item, "hours", false, &hours);
    if (!status && hours.node) {
      status = lhd_yaml_positive(&r, &hours, &t[i].hours);
      if (!status && t[i].hours > 24.0)
        status = lhd_yaml_error(&r, &hours, "hours must be at most 24, found %g", t[i].hours);
    }
    t[i].line = (size_t)item.line;
    t[i].col = (size_t)item.col;
  }
  lhd_yaml_reader_close(&r);
  if (status) {
    free(t);
    return status;
  }
  *tasks = t;
  *n = count;
  return LHD_OK;
}
