/* Reading a run's CSV and JSON files back for its report; see lhd_report_data.h. */
#include "lhd_report_data.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libfyaml.h>

/* Largest file read back: a report is built from tables, not from gigabyte logs. */
#define READ_MAX (512u << 20)

/* Read a whole file into a NUL-terminated buffer. */
static int read_text(const char *path, char **text, size_t *length, lhd_diag *diag) {
  *text = NULL;
  *length = 0;
  FILE *f = fopen(path, "rb");
  if (!f) {
    int err = errno;
    lhd_diag_set(diag, "%s: error: cannot read: %s", path, strerror(err));
    errno = err;
    return LHD_EIO;
  }
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap + 1);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (n < cap) break;
    if (cap >= READ_MAX) {
      free(buf);
      fclose(f);
      lhd_diag_set(diag, "%s: error: cannot read: larger than %u MiB", path, READ_MAX >> 20);
      return LHD_EIO;
    }
    char *grown = realloc(buf, 2 * cap + 1);
    if (!grown) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = grown;
    cap *= 2;
  }
  int failed = buf && ferror(f);
  int err = errno;
  fclose(f);
  if (!buf) return LHD_ENOMEM;
  if (failed) {
    free(buf);
    lhd_diag_set(diag, "%s: error: cannot read: %s", path, strerror(err));
    errno = err;
    return LHD_EIO;
  }
  buf[n] = '\0';
  *text = buf;
  *length = n;
  return LHD_OK;
}

/* ---- CSV ------------------------------------------------------------------------------------ */

typedef struct {
  char **items;
  size_t n, cap;
} strings;

static int push(strings *s, char *item) {
  if (!item) return LHD_ENOMEM;
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 64;
    char **grown = realloc(s->items, cap * sizeof *grown);
    if (!grown) {
      free(item);
      return LHD_ENOMEM;
    }
    s->items = grown;
    s->cap = cap;
  }
  s->items[s->n++] = item;
  return LHD_OK;
}

static void strings_free(strings *s) {
  for (size_t i = 0; i < s->n; i++) free(s->items[i]);
  free(s->items);
  memset(s, 0, sizeof *s);
}

void lhd_csv_table_free(lhd_csv_table *table) {
  if (!table) return;
  for (size_t i = 0; i < table->n_columns; i++) free(table->names[i]);
  for (size_t i = 0; i < table->n_columns * table->n_rows; i++) free(table->cells[i]);
  free(table->names);
  free(table->cells);
  memset(table, 0, sizeof *table);
}

int lhd_csv_table_parse(const char *text, size_t length, const char *name, lhd_csv_table *out,
                        lhd_diag *diag) {
  if (!out) return LHD_EINVAL;
  memset(out, 0, sizeof *out);
  if (!text || !name) return LHD_EINVAL;
  strings cells = {0};
  size_t columns = 0, fields_in_row = 0, line = 1, row_line = 1;
  size_t pos = 0;
  int status = LHD_OK;
  char *field = malloc(length + 1);
  if (!field) return LHD_ENOMEM;
  while (pos < length && !status) {
    /* one row */
    row_line = line;
    fields_in_row = 0;
    if (text[pos] == '\n' || (text[pos] == '\r' && pos + 1 < length && text[pos + 1] == '\n')) {
      pos += text[pos] == '\r' ? 2 : 1; /* an empty line */
      line++;
      continue;
    }
    for (;;) {
      size_t n = 0, column_at = pos;
      if (pos < length && text[pos] == '"') {
        pos++;
        for (;;) {
          if (pos >= length) {
            lhd_diag_set_at(diag, name, row_line, 1, "unterminated quoted field");
            status = LHD_EPARSE;
            break;
          }
          if (text[pos] == '"') {
            if (pos + 1 < length && text[pos + 1] == '"') {
              field[n++] = '"';
              pos += 2;
              continue;
            }
            pos++;
            break;
          }
          if (text[pos] == '\n') line++;
          field[n++] = text[pos++];
        }
        if (status) break;
        if (pos < length && text[pos] != ',' && text[pos] != '\n' && text[pos] != '\r') {
          lhd_diag_set_at(diag, name, line, pos - column_at + 1, "text after a quoted field");
          status = LHD_EPARSE;
          break;
        }
      } else {
        while (pos < length && text[pos] != ',' && text[pos] != '\n' &&
               !(text[pos] == '\r' && (pos + 1 >= length || text[pos + 1] == '\n')))
          field[n++] = text[pos++];
      }
      field[n] = '\0';
      char *copy = malloc(n + 1);
      if (copy) memcpy(copy, field, n + 1);
      if ((status = push(&cells, copy))) break;
      fields_in_row++;
      if (pos < length && text[pos] == ',') {
        pos++;
        continue;
      }
      if (pos < length && text[pos] == '\r') pos++;
      if (pos < length && text[pos] == '\n') pos++;
      line++;
      break;
    }
    if (status) break;
    if (!columns) {
      columns = fields_in_row;
    } else if (fields_in_row != columns) {
      lhd_diag_set_at(diag, name, row_line, 1, "%zu fields, the header has %zu", fields_in_row,
                      columns);
      status = LHD_EPARSE;
    }
  }
  free(field);
  if (!status && !columns) {
    lhd_diag_set_at(diag, name, 1, 1, "no header row");
    status = LHD_EPARSE;
  }
  if (status) {
    strings_free(&cells);
    return status;
  }
  out->n_columns = columns;
  out->n_rows = cells.n / columns - 1;
  out->names = malloc(columns * sizeof *out->names);
  out->cells = malloc((cells.n - columns + 1) * sizeof *out->cells);
  if (!out->names || !out->cells) {
    free(out->names);
    free(out->cells);
    memset(out, 0, sizeof *out);
    strings_free(&cells);
    return LHD_ENOMEM;
  }
  memcpy(out->names, cells.items, columns * sizeof *out->names);
  memcpy(out->cells, cells.items + columns, (cells.n - columns) * sizeof *out->cells);
  free(cells.items);
  return LHD_OK;
}

int lhd_csv_table_read(const char *path, lhd_csv_table *out, lhd_diag *diag) {
  if (!out) return LHD_EINVAL;
  memset(out, 0, sizeof *out);
  if (!path) return LHD_EINVAL;
  char *text;
  size_t length;
  int status = read_text(path, &text, &length, diag);
  if (status) return status;
  status = lhd_csv_table_parse(text, length, path, out, diag);
  free(text);
  return status;
}

int lhd_csv_table_column(const lhd_csv_table *table, const char *name) {
  if (!table || !name) return -1;
  for (size_t i = 0; i < table->n_columns; i++)
    if (!strcmp(table->names[i], name)) return (int)i;
  return -1;
}

const char *lhd_csv_table_cell(const lhd_csv_table *table, size_t row, int column) {
  if (!table || column < 0 || (size_t)column >= table->n_columns || row >= table->n_rows)
    return "";
  return table->cells[row * table->n_columns + (size_t)column];
}

/* A whole cell as a finite number, else NaN. */
static double number_of(const char *text) {
  if (!text || !*text) return NAN;
  char *end;
  double v = strtod(text, &end);
  return *end == '\0' && isfinite(v) ? v : NAN;
}

double lhd_csv_table_number(const lhd_csv_table *table, size_t row, int column) {
  return number_of(lhd_csv_table_cell(table, row, column));
}

double *lhd_csv_table_numbers(const lhd_csv_table *table, int column) {
  if (!table || !table->n_rows) return NULL;
  double *v = malloc(table->n_rows * sizeof *v);
  if (!v) return NULL;
  for (size_t r = 0; r < table->n_rows; r++) v[r] = lhd_csv_table_number(table, r, column);
  return v;
}

/* ---- JSON ----------------------------------------------------------------------------------- */

struct lhd_json_doc {
  struct fy_document *doc;
  char *text; /* the document keeps pointers into the text it was built from */
};

int lhd_json_doc_read(const char *path, lhd_json_doc **out, lhd_diag *diag) {
  if (!out) return LHD_EINVAL;
  *out = NULL;
  if (!path) return LHD_EINVAL;
  char *text;
  size_t length;
  int status = read_text(path, &text, &length, diag);
  if (status) return status;
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.output_fn = NULL;
  struct fy_diag *fyd = fy_diag_create(&dcfg);
  lhd_json_doc *d = calloc(1, sizeof *d);
  if (!fyd || !d) {
    if (fyd) fy_diag_destroy(fyd);
    free(d);
    free(text);
    return LHD_ENOMEM;
  }
  fy_diag_set_collect_errors(fyd, true);
  struct fy_parse_cfg cfg = {.flags = FYPCF_QUIET, .diag = fyd};
  d->doc = fy_document_build_from_string(&cfg, text, length);
  if (!d->doc || !fy_document_root(d->doc)) {
    void *iter = NULL;
    struct fy_diag_error *err = fy_diag_errors_iterate(fyd, &iter);
    lhd_diag_set_at(diag, path, err && err->line > 0 ? (size_t)err->line : 1,
                    err && err->column > 0 ? (size_t)err->column : 1, "%s",
                    err && err->msg ? err->msg : "empty or malformed document");
    status = LHD_EPARSE;
  }
  fy_diag_destroy(fyd);
  if (status) {
    if (d->doc) fy_document_destroy(d->doc);
    free(d);
    free(text);
    return status;
  }
  d->text = text;
  *out = d;
  return LHD_OK;
}

void lhd_json_doc_free(lhd_json_doc *doc) {
  if (!doc) return;
  fy_document_destroy(doc->doc);
  free(doc->text);
  free(doc);
}

static struct fy_node *node_at(const lhd_json_doc *doc, const char *path) {
  if (!doc || !path) return NULL;
  struct fy_node *root = fy_document_root(doc->doc);
  if (!*path || !strcmp(path, "/")) return root;
  return fy_node_by_path(root, path, (size_t)-1, FYNWF_DONT_FOLLOW);
}

int lhd_json_doc_has(const lhd_json_doc *doc, const char *path) {
  return node_at(doc, path) != NULL;
}

const char *lhd_json_doc_text(const lhd_json_doc *doc, const char *path) {
  struct fy_node *n = node_at(doc, path);
  if (!n || !fy_node_is_scalar(n)) return NULL;
  const char *text = fy_node_get_scalar0(n);
  /* a plain null (JSON null, YAML ~ or nothing) is no value */
  if (!text || (fy_node_get_style(n) == FYNS_PLAIN &&
                (!*text || !strcmp(text, "null") || !strcmp(text, "~"))))
    return NULL;
  return text;
}

double lhd_json_doc_number(const lhd_json_doc *doc, const char *path) {
  return number_of(lhd_json_doc_text(doc, path));
}

size_t lhd_json_doc_count(const lhd_json_doc *doc, const char *path) {
  struct fy_node *n = node_at(doc, path);
  if (!n) return 0;
  if (fy_node_is_sequence(n)) return (size_t)fy_node_sequence_item_count(n);
  if (fy_node_is_mapping(n)) return (size_t)fy_node_mapping_item_count(n);
  return 0;
}

const char *lhd_json_doc_key(const lhd_json_doc *doc, const char *path, size_t i) {
  struct fy_node *n = node_at(doc, path);
  if (!n || !fy_node_is_mapping(n) || i >= (size_t)fy_node_mapping_item_count(n)) return NULL;
  struct fy_node_pair *pair = fy_node_mapping_get_by_index(n, (int)i);
  struct fy_node *key = pair ? fy_node_pair_key(pair) : NULL;
  return key && fy_node_is_scalar(key) ? fy_node_get_scalar0(key) : NULL;
}
