/* The report of an output folder: recognise the command by its files, read them back, draw
 * the figures and write the page (cli_report.h, docs/report.md). */
#define _POSIX_C_SOURCE 200809L
#include "cli_report.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_util.h"
#include "lhd_atomic_file.h"
#include "lhd_output_dir.h"
#include "lhd_plot.h"
#include "lhd_report_data.h"
#include "lhd_report_page.h"
#include "lhd_vehicle.h"
#include "lhd_vehicle_file.h"
#include "lhd_wbv.h"
#include "lhd_weighting.h"

/* Figure size, pixels: small enough that the text stays legible when a phone shrinks the
 * figure to its width. */
#define FIG_W 800
#define FIG_H 520
#define PATH_MAX_LEN 4096

typedef struct {
  const char *dir;
  FILE *page;
  lhd_output_dir *figures; /* staging of DIR/figures */
  lhd_diag *diag;
  int status;              /* first failure */
} report;

static const char *const axis_names[3] = {"x", "y", "z"};

static int has_file(const char *dir, const char *name) {
  char path[PATH_MAX_LEN];
  struct stat st;
  cli_join_path(path, sizeof path, dir, name);
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* Read DIR/name when present (required: an error when absent). A table left zeroed when
 * absent and optional. */
static int load_csv(report *r, const char *name, int required, lhd_csv_table *t) {
  memset(t, 0, sizeof *t);
  if (r->status) return r->status;
  if (!required && !has_file(r->dir, name)) return 0;
  char path[PATH_MAX_LEN];
  cli_join_path(path, sizeof path, r->dir, name);
  r->status = lhd_csv_table_read(path, t, r->diag);
  return r->status;
}

static int load_json(report *r, const char *name, int required, lhd_json_doc **doc) {
  *doc = NULL;
  if (r->status) return r->status;
  if (!required && !has_file(r->dir, name)) return 0;
  char path[PATH_MAX_LEN];
  cli_join_path(path, sizeof path, r->dir, name);
  r->status = lhd_json_doc_read(path, doc, r->diag);
  return r->status;
}

static void fail(report *r, int status, const char *what) {
  if (r->status) return;
  r->status = status;
  lhd_diag_set(r->diag, "%s", what);
}

/* Draw the figure into the staged figures folder, embed its PNG in the page, free it. A
 * figure with nothing to draw (no finite value) is said so on the page instead. */
static void figure(report *r, lhd_plot *plot, const char *name, const char *caption) {
  if (!plot) {
    if (!r->status) fail(r, LHD_ENOMEM, "out of memory");
    return;
  }
  if (r->status) {
    lhd_plot_free(plot);
    return;
  }
  char png[PATH_MAX_LEN], svg[PATH_MAX_LEN], file[128];
  snprintf(file, sizeof file, "%s.png", name);
  int status = lhd_output_dir_path(r->figures, file, png, sizeof png);
  snprintf(file, sizeof file, "%s.svg", name);
  if (!status) status = lhd_output_dir_path(r->figures, file, svg, sizeof svg);
  if (!status) status = lhd_plot_write(plot, png, svg, FIG_W, FIG_H);
  lhd_plot_free(plot);
  if (status == LHD_EINVAL) {
    lhd_page_paragraph(r->page, "%s: nothing to draw (no finite values in the files).", caption);
    return;
  }
  if (status) {
    lhd_diag_set(r->diag, "cannot write figure %s: %s", name,
                 lhd_atomic_file_strerror(status, errno));
    r->status = status;
    return;
  }
  FILE *f = fopen(png, "rb");
  unsigned char *bytes = NULL;
  long size = -1;
  if (f && !fseek(f, 0, SEEK_END) && (size = ftell(f)) > 0 && !fseek(f, 0, SEEK_SET) &&
      (bytes = malloc((size_t)size)) && fread(bytes, 1, (size_t)size, f) == (size_t)size) {
    char files[300];
    snprintf(files, sizeof files, "figures/%s.png, figures/%s.svg", name, name);
    lhd_page_figure(r->page, bytes, (size_t)size, caption, caption, files);
  } else {
    lhd_diag_set(r->diag, "cannot read back figure %s", png);
    r->status = LHD_EIO;
  }
  free(bytes);
  if (f) fclose(f);
}

/* A column name "quantity_unit" as an axis label "quantity, unit" (reports/lhd_table.h names
 * the unit suffixes); the name unchanged when it has no known unit. */
static const char *pretty(const char *column, char *buf, size_t size) {
  static const char *const units[][2] = {
      {"_m_per_s1_75", "m/s^1.75"}, {"_m_per_s2", "m/s²"}, {"_N_s_per_m", "N s/m"},
      {"_N_per_m", "N/m"},         {"_kg", "kg"},        {"_hz", "Hz"},
      {"_Hz", "Hz"},                {"_classes", "classes"}, {"_percent", "%"},
      {"_m", "m"},                  {"_N", "N"},          {"_s", "s"},
      {"_h", "h"},                  {"_1", "1"}};
  size_t len = strlen(column);
  for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
    size_t n = strlen(units[i][0]);
    if (len > n && !strcmp(column + len - n, units[i][0])) {
      snprintf(buf, size, "%.*s, %s", (int)(len - n), column, units[i][1]);
      return buf;
    }
  }
  snprintf(buf, size, "%s", column);
  return buf;
}

static lhd_plot *new_plot(const char *title, const char *x, const char *y) {
  lhd_plot *p = NULL;
  lhd_plot_create(title, x, y, &p);
  return p;
}

/* A row label cell and a value cell traced to its JSON file and path. */
static void json_row(report *r, const lhd_json_doc *doc, const char *file, const char *label,
                     const char *path, const char *unit) {
  const char *text = lhd_json_doc_text(doc, path);
  if (!text) return;
  char src[512];
  snprintf(src, sizeof src, "%s:%s", file, path);
  lhd_page_row_begin(r->page);
  lhd_page_text_cell(r->page, label);
  lhd_page_cell(r->page, text, src);
  lhd_page_text_cell(r->page, unit);
  lhd_page_row_end(r->page);
}

static const char *const quantity_header[] = {"quantity", "value", "unit"};

/* The scalars at the top level of a JSON file, as the run recorded them. */
static void json_scalars(report *r, const lhd_json_doc *doc, const char *file,
                         const char *caption) {
  static const char *const header[] = {"key", "value"};
  lhd_page_table_begin(r->page, caption, header, 2);
  size_t n = lhd_json_doc_count(doc, "/");
  for (size_t i = 0; i < n; i++) {
    const char *key = lhd_json_doc_key(doc, "/", i);
    char path[256], src[300];
    if (!key) continue;
    snprintf(path, sizeof path, "/%s", key);
    snprintf(src, sizeof src, "%s:%s", file, path);
    const char *text = lhd_json_doc_text(doc, path);
    if (!text) continue;
    lhd_page_row_begin(r->page);
    lhd_page_text_cell(r->page, key);
    lhd_page_cell(r->page, text, src);
    lhd_page_row_end(r->page);
  }
  lhd_page_table_end(r->page);
}

/* A whole CSV table on the page (every column, every row up to max_rows). */
static void csv_table(report *r, const lhd_csv_table *t, const char *file, size_t max_rows) {
  char caption[256];
  if (t->n_rows > max_rows)
    snprintf(caption, sizeof caption, "%s (first %zu of %zu rows)", file, max_rows, t->n_rows);
  else
    snprintf(caption, sizeof caption, "%s", file);
  lhd_page_table_begin(r->page, caption, (const char *const *)t->names, t->n_columns);
  for (size_t row = 0; row < t->n_rows && row < max_rows; row++) {
    lhd_page_row_begin(r->page);
    for (size_t c = 0; c < t->n_columns; c++) {
      char src[320];
      snprintf(src, sizeof src, "%s:%zu:%s", file, row + 1, t->names[c]);
      lhd_page_cell(r->page, lhd_csv_table_cell(t, row, (int)c), src);
    }
    lhd_page_row_end(r->page);
  }
  lhd_page_table_end(r->page);
}

/* Distinct values of a text column in order of first appearance (pointers into the table). */
static size_t distinct(const lhd_csv_table *t, int column, const char **out, size_t max) {
  size_t n = 0;
  for (size_t row = 0; row < t->n_rows; row++) {
    const char *v = lhd_csv_table_cell(t, row, column);
    size_t i = 0;
    while (i < n && strcmp(out[i], v)) i++;
    if (i == n && n < max) out[n++] = v;
  }
  return n;
}

/* Values of column `value` over the rows whose column `key` equals `match` (NULL: all rows),
 * into x/y (y from column value, x from column x_column). Returns the count. */
static size_t select_rows(const lhd_csv_table *t, int key, const char *match, int x_column,
                          int value, double *x, double *y) {
  size_t n = 0;
  for (size_t row = 0; row < t->n_rows; row++) {
    if (match && strcmp(lhd_csv_table_cell(t, row, key), match)) continue;
    if (x) x[n] = lhd_csv_table_number(t, row, x_column);
    y[n++] = lhd_csv_table_number(t, row, value);
  }
  return n;
}

#define MAX_GROUPS 64

/* ---- inputs and assumptions ------------------------------------------------------------------ */

static const char *connection_field(int dof, int damping) {
  static const char *const k[] = {"kx", "ky", "kz", "krx", "kry", "krz"};
  static const char *const c[] = {"cx", "cy", "cz", "crx", "cry", "crz"};
  return damping ? c[dof] : k[dof];
}

static const char *source_of(const lhd_vehicle *v, const char *key) {
  for (size_t i = 0; i < v->n_provenance; i++)
    if (!strcmp(v->provenance[i].key, key)) return v->provenance[i].source;
  return NULL;
}

/* The source of a connection's field; when the file gives it only once for connections sharing
 * a parameter prefix (four cab mounts, four tyres), that one's, named. buf holds the text. */
static const char *connection_source(const lhd_vehicle *v, size_t i, const char *field,
                                     char *buf, size_t size) {
  char key[160];
  snprintf(key, sizeof key, "connections[%zu].%s", i, field);
  const char *source = source_of(v, key);
  if (source) return source;
  for (size_t j = 0; j < v->n_connections; j++) {
    if (j == i || strcmp(v->connections[j].param, v->connections[i].param)) continue;
    snprintf(key, sizeof key, "connections[%zu].%s", j, field);
    if ((source = source_of(v, key))) {
      snprintf(buf, size, "as %s: %s", v->connections[j].name, source);
      return buf;
    }
  }
  return NULL;
}

static void param_row(report *r, const char *name, double value, const char *unit,
                      const char *source) {
  char text[64];
  snprintf(text, sizeof text, "%.17g", value);
  lhd_page_row_begin(r->page);
  lhd_page_text_cell(r->page, name);
  lhd_page_cell(r->page, text, NULL);
  lhd_page_text_cell(r->page, unit);
  lhd_page_text_cell(r->page, source ? source : "(no source given in the file)");
  lhd_page_row_end(r->page);
}

/* Every model parameter of the vehicle file with its value and source, then the remaining
 * sourced entries (points, centres of gravity, inertias). */
static void vehicle_section(report *r, const char *file) {
  char path[PATH_MAX_LEN];
  cli_join_path(path, sizeof path, r->dir, file);
  lhd_vehicle v;
  lhd_diag d = {0};
  int status = lhd_vehicle_file_load(path, &v, &d);
  lhd_page_section(r->page, "vehicle", "Vehicle parameters");
  if (status) {
    lhd_page_paragraph(r->page, "%s could not be read: %s", file, lhd_diag_text(&d, status));
    return;
  }
  lhd_page_paragraph(r->page,
                     "%s (vehicle %s): every parameter's value and where it comes from "
                     "(its source in the file). %s",
                     file, v.name, v.description ? v.description : "");
  static const char *const header[] = {"parameter", "value", "unit", "source"};
  lhd_page_table_begin(r->page, "model parameters", header, 4);
  char key[160], name[160], text[LHD_DIAG_TEXT_MAX];
  for (size_t i = 0; i < v.n_bodies; i++) {
    snprintf(key, sizeof key, "bodies[%zu].mass", i);
    snprintf(name, sizeof name, "%s.mass", v.bodies[i].name);
    param_row(r, name, v.bodies[i].mass_kg, "kg", source_of(&v, key));
  }
  for (size_t i = 0; i < v.n_connections; i++) {
    const lhd_connection *c = &v.connections[i];
    for (int damping = 0; damping < 2; damping++)
      for (int dof = 0; dof < LHD_DOF_COUNT; dof++) {
        double value = damping ? c->c[dof] : c->k[dof];
        if ((c->rigid_mask >> dof) & 1u) continue;
        const char *source = connection_source(&v, i, connection_field(dof, damping), text,
                                               sizeof text);
        if (value == 0 && !source) continue; /* a direction with nothing in it */
        snprintf(name, sizeof name, "%s.%s", c->name, connection_field(dof, damping));
        param_row(r, name, value,
                  damping ? (dof < 3 ? "N s/m" : "N m s/rad") : (dof < 3 ? "N/m" : "N m/rad"),
                  source);
      }
    if (c->stroke_m > 0) {
      snprintf(name, sizeof name, "%s.stroke", c->name);
      param_row(r, name, c->stroke_m, "m", connection_source(&v, i, "stroke", text, sizeof text));
    }
    if (c->rolling.enabled) {
      static const char *const fields[] = {"kx", "ky", "c_kappa", "c_alpha"};
      static const char *const units[] = {"N/m", "N/m", "1", "1/rad"};
      double values[] = {c->rolling.carcass_k[0], c->rolling.carcass_k[1],
                         c->rolling.slip_per_load[0], c->rolling.slip_per_load[1]};
      for (int f = 0; f < 4; f++) {
        char field[32];
        snprintf(field, sizeof field, "rolling.%s", fields[f]);
        snprintf(name, sizeof name, "%s.%s", c->name, field);
        param_row(r, name, values[f], units[f],
                  connection_source(&v, i, field, text, sizeof text));
      }
    }
  }
  for (size_t i = 0; i < v.n_load_cases; i++) {
    if (v.load_cases[i].payload_body < 0) continue;
    snprintf(key, sizeof key, "load_cases[%zu].payload.mass", i);
    snprintf(name, sizeof name, "%s.payload_mass", v.load_cases[i].name);
    param_row(r, name, v.load_cases[i].payload_mass_kg, "kg", source_of(&v, key));
  }
  for (size_t i = 0; i < v.n_operating_forces; i++) {
    snprintf(key, sizeof key, "operating_forces[%zu].rms", i);
    snprintf(name, sizeof name, "%s.rms_force", v.operating_forces[i].name);
    param_row(r, name, v.operating_forces[i].rms_N, "N", source_of(&v, key));
  }
  lhd_page_table_end(r->page);
  static const char *const other_header[] = {"entry of the file", "source"};
  lhd_page_table_begin(r->page, "other sourced entries (geometry, inertia, the file itself)",
                       other_header, 2);
  for (size_t i = 0; i < v.n_provenance; i++) {
    const char *k = v.provenance[i].key;
    if (strstr(k, ".mass") || strstr(k, ".rms") || strstr(k, ".stroke") ||
        strstr(k, ".rolling.") ||
        (!strncmp(k, "connections[", 12) && strchr(k, '.') &&
         (strchr(k, '.')[1] == 'k' || strchr(k, '.')[1] == 'c')))
      continue;
    lhd_page_row_begin(r->page);
    lhd_page_text_cell(r->page, *k ? k : "(file)");
    lhd_page_text_cell(r->page, v.provenance[i].source);
    lhd_page_row_end(r->page);
  }
  lhd_page_table_end(r->page);
  lhd_vehicle_free(&v);
}

/* What the folder records about its inputs, and what it does not. */
static void inputs_section(report *r, const lhd_json_doc *doc, const char *file,
                           const char *command) {
  lhd_page_section(r->page, "inputs", "Inputs and assumptions");
  if (doc) {
    const char *study = lhd_json_doc_text(doc, "/study"),
               *vehicle = lhd_json_doc_text(doc, "/vehicle");
    lhd_page_paragraph(r->page,
                       "The run's %s records the study%s%s and the vehicle%s%s by name (not by "
                       "path); its top-level values as recorded:",
                       file, study ? " " : "", study ? study : " (not recorded)",
                       vehicle ? " " : "", vehicle ? vehicle : " (not recorded)");
    json_scalars(r, doc, file, file);
  } else {
    lhd_page_paragraph(r->page,
                       "The %s folder does not record which study or vehicle made it; the "
                       "files below are all it holds.",
                       command);
  }
  const char *version = doc ? lhd_json_doc_text(doc, "/version") : NULL;
  lhd_page_paragraph(r->page,
                     "Program version: this page was made by lhdopt %s; the run %s%s. Health "
                     "assessment after ISO 2631-1 (seated: x and y weighted Wd with k = 1.4, z "
                     "Wk with k = 1) and the EU directive 2002/44/EC (daily exposure action "
                     "value %.2f m/s², limit value %.2f m/s²).",
                     LHD_VERSION, version ? "was made by lhdopt " : "does not record its version",
                     version ? version : "", LHD_WBV_EU_A8_ACTION, LHD_WBV_EU_A8_LIMIT);
}

/* The folder's files, for the record. */
static void files_section(report *r) {
  lhd_page_section(r->page, "files", "Files of the folder");
  DIR *d = opendir(r->dir);
  if (!d) return;
  char *names[256];
  size_t n = 0;
  struct dirent *e;
  while ((e = readdir(d)) && n < 256) {
    if (e->d_name[0] == '.' || !has_file(r->dir, e->d_name) ||
        !strcmp(e->d_name, "report.html"))
      continue;
    names[n] = strdup(e->d_name);
    if (names[n]) n++;
  }
  closedir(d);
  for (size_t i = 1; i < n; i++)
    for (size_t j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
      char *t = names[j];
      names[j] = names[j - 1];
      names[j - 1] = t;
    }
  fputs("<ul>", r->page);
  for (size_t i = 0; i < n; i++) {
    fputs("<li>", r->page);
    lhd_page_escape(r->page, names[i]);
    fputs("</li>", r->page);
    free(names[i]);
  }
  fputs("</ul>\n", r->page);
}

/* ---- exposure bars (response, optimize, retrofit) --------------------------------------- */

static void eu_lines(lhd_plot *p) {
  char label[96];
  snprintf(label, sizeof label, "EU action value %.2f m/s²", LHD_WBV_EU_A8_ACTION);
  lhd_plot_hline(p, label, LHD_WBV_EU_A8_ACTION);
  snprintf(label, sizeof label, "EU limit value %.2f m/s²", LHD_WBV_EU_A8_LIMIT);
  lhd_plot_hline(p, label, LHD_WBV_EU_A8_LIMIT);
}

/* ---- optimize -------------------------------------------------------------------------------- */

/* The operator population of an optimize run (summary.json's `operators` of the baseline and
 * the best design): the primary objective per operator, baseline beside best. */
static void operators_figure(report *r, const lhd_json_doc *sum, const char *primary) {
  size_t n = lhd_json_doc_count(sum, "/best/operators");
  if (!n || !primary || n > 16) return;
  char names[16][32], path[256];
  const char *cats[16];
  double before[16], after[16];
  for (size_t j = 0; j < n; j++) {
    snprintf(path, sizeof path, "/best/operators/%zu/mass_kg", j);
    snprintf(names[j], sizeof names[j], "%g kg", lhd_json_doc_number(sum, path));
    cats[j] = names[j];
    snprintf(path, sizeof path, "/baseline/operators/%zu/objectives/%s", j, primary);
    before[j] = lhd_json_doc_number(sum, path);
    snprintf(path, sizeof path, "/best/operators/%zu/objectives/%s", j, primary);
    after[j] = lhd_json_doc_number(sum, path);
  }
  char yl[256];
  if (!strcmp(primary, "a8_m_per_s2")) snprintf(yl, sizeof yl, "A(8), m/s²");
  else pretty(primary, yl, sizeof yl);
  lhd_plot *p = new_plot("Per operator, baseline and best design", "operator's body mass", yl);
  if (p && !lhd_plot_categories(p, cats, n)) {
    lhd_plot_bars(p, "baseline", before, NULL, NULL, n);
    lhd_plot_bars(p, "best design", after, NULL, NULL, n);
    if (strstr(primary, "a8")) eu_lines(p);
  }
  figure(r, p, "operators",
         "The primary objective for each operator of the study's population (the seated mass "
         "changes with the operator; the objective is the worst or the weighted mean over them: "
         "summary.json, operators).");
}

static void optimize_report(report *r) {
  lhd_json_doc *sum;
  lhd_csv_table front, best;
  load_json(r, "summary.json", 1, &sum);
  load_csv(r, "pareto.csv", 1, &front);
  load_csv(r, "best.csv", 0, &best);
  if (r->status) goto done;
  inputs_section(r, sum, "summary.json", "optimize");
  lhd_page_section(r->page, "result", "Result: baseline and best design");
  const char *primary = lhd_json_doc_text(sum, "/objectives/0");
  const char *second = lhd_json_doc_text(sum, "/objectives/1");
  static const char *const header[] = {"quantity", "baseline", "best"};
  lhd_page_table_begin(r->page, "summary.json: baseline and best design", header, 3);
  static const char *const groups[] = {"variables", "objectives", "constraints",
                                       "a8_axis_m_per_s2"};
  for (size_t g = 0; g < 4; g++) {
    char path[256];
    snprintf(path, sizeof path, "/best/%s", groups[g]);
    size_t n = lhd_json_doc_count(sum, path);
    for (size_t i = 0; i < n; i++) {
      const char *key = lhd_json_doc_key(sum, path, i);
      if (!key) continue;
      char label[256], pb[256], pbest[256], sb[320], sbest[320];
      snprintf(label, sizeof label, g == 3 ? "A(8) axis %s (k included), m/s²" : "%s", key);
      snprintf(pb, sizeof pb, "/baseline/%s/%s", groups[g], key);
      snprintf(pbest, sizeof pbest, "/best/%s/%s", groups[g], key);
      snprintf(sb, sizeof sb, "summary.json:%s", pb);
      snprintf(sbest, sizeof sbest, "summary.json:%s", pbest);
      lhd_page_row_begin(r->page);
      lhd_page_text_cell(r->page, label);
      lhd_page_cell(r->page, lhd_json_doc_text(sum, pb), sb);
      lhd_page_cell(r->page, lhd_json_doc_text(sum, pbest), sbest);
      lhd_page_row_end(r->page);
    }
  }
  lhd_page_table_end(r->page);
  size_t n_bound = lhd_json_doc_count(sum, "/best/at_bound");
  for (size_t i = 0; i < n_bound; i++) {
    const char *key = lhd_json_doc_key(sum, "/best/at_bound", i);
    char path[256];
    snprintf(path, sizeof path, "/best/at_bound/%s", key ? key : "");
    lhd_page_paragraph(r->page,
                       "%s of the best design is on its %s bound: the bound, not the physics, "
                       "stops the search there.",
                       key ? key : "?", lhd_json_doc_text(sum, path));
  }
  /* per-axis A(8) before and after */
  {
    double before[3], after[3];
    for (int a = 0; a < 3; a++) {
      char path[128];
      snprintf(path, sizeof path, "/baseline/a8_axis_m_per_s2/%s", axis_names[a]);
      before[a] = lhd_json_doc_number(sum, path);
      snprintf(path, sizeof path, "/best/a8_axis_m_per_s2/%s", axis_names[a]);
      after[a] = lhd_json_doc_number(sum, path);
    }
    static const char *const cats[] = {"x (1.4 A(8)x)", "y (1.4 A(8)y)", "z (A(8)z)"};
    lhd_plot *p = new_plot("Daily exposure per axis, baseline and best design",
                           "seat axis", "A(8), m/s²");
    if (p && !lhd_plot_categories(p, cats, 3)) {
      lhd_plot_bars(p, "baseline", before, NULL, NULL, 3);
      lhd_plot_bars(p, "best design", after, NULL, NULL, 3);
      eu_lines(p);
    }
    figure(r, p, "a8-axes",
           "Daily exposure A(8) per seat axis (ISO 2631-1 factors k included), baseline and "
           "best design, with the EU action and limit values (summary.json).");
  }
  operators_figure(r, sum, primary);
  lhd_page_section(r->page, "front", "Pareto front");
  int c1 = primary ? lhd_csv_table_column(&front, primary) : -1;
  int c2 = second ? lhd_csv_table_column(&front, second) : -1;
  if (c1 >= 0 && c2 >= 0 && front.n_rows) {
    double *x = lhd_csv_table_numbers(&front, c2), *y = lhd_csv_table_numbers(&front, c1);
    char title[256], xl[256], yl[256];
    snprintf(title, sizeof title, "Pareto front");
    pretty(second, xl, sizeof xl);
    pretty(primary, yl, sizeof yl);
    lhd_plot *p = new_plot(title, xl, yl);
    if (p && x && y) {
      lhd_plot_points(p, "non-dominated designs (pareto.csv)", x, y, front.n_rows,
                      LHD_PLOT_DOT, 1);
      char path[256];
      snprintf(path, sizeof path, "/baseline/objectives/%s", second);
      double bx = lhd_json_doc_number(sum, path);
      snprintf(path, sizeof path, "/baseline/objectives/%s", primary);
      double by = lhd_json_doc_number(sum, path);
      lhd_plot_points(p, "baseline", &bx, &by, 1, LHD_PLOT_SQUARE, 0);
      snprintf(path, sizeof path, "/best/objectives/%s", second);
      double qx = lhd_json_doc_number(sum, path);
      snprintf(path, sizeof path, "/best/objectives/%s", primary);
      double qy = lhd_json_doc_number(sum, path);
      lhd_plot_points(p, "best design", &qx, &qy, 1, LHD_PLOT_DIAMOND, 0);
      /* designs with a variable at the value the best design has on its bound */
      double *ox = malloc(front.n_rows * sizeof *ox), *oy = malloc(front.n_rows * sizeof *oy);
      size_t m = 0;
      for (size_t row = 0; ox && oy && row < front.n_rows; row++) {
        int on = 0;
        for (size_t i = 0; i < n_bound; i++) {
          const char *key = lhd_json_doc_key(sum, "/best/at_bound", i);
          snprintf(path, sizeof path, "/best/variables/%s", key ? key : "");
          double bound = lhd_json_doc_number(sum, path);
          double v = lhd_csv_table_number(&front, row, lhd_csv_table_column(&front, key));
          if (isfinite(bound) && fabs(v - bound) <= 1e-6 * fabs(bound)) on = 1;
        }
        if (on) {
          ox[m] = x[row];
          oy[m++] = y[row];
        }
      }
      if (m) lhd_plot_points(p, "a variable on a bound (as in the best design)", ox, oy, m,
                             LHD_PLOT_CROSS, 0);
      free(ox);
      free(oy);
    }
    free(x);
    free(y);
    figure(r, p, "pareto",
           "The Pareto front (pareto.csv) with the baseline and the best design (summary.json); "
           "crosses: designs with a variable at the bound where the best design's variable "
           "sits.");
    /* the design variables along the front */
    double *xs = lhd_csv_table_numbers(&front, c2);
    lhd_plot *pv = new_plot("Design variables along the front", xl, "variable value (unit in "
                                                                    "the legend)");
    size_t nv = lhd_json_doc_count(sum, "/best/variables");
    if (pv && xs) {
      lhd_plot_log_axes(pv, 0, 1);
      for (size_t i = 0; i < nv; i++) {
        const char *key = lhd_json_doc_key(sum, "/best/variables", i);
        double *v = lhd_csv_table_numbers(&front, lhd_csv_table_column(&front, key));
        if (v) lhd_plot_points(pv, key, xs, v, front.n_rows, LHD_PLOT_DOT, 1);
        free(v);
      }
    }
    free(xs);
    figure(r, pv, "front-variables",
           "Each design variable of the front's designs against the second objective "
           "(pareto.csv); log scale.");
  } else if (front.n_rows) {
    lhd_page_paragraph(r->page, "One objective: the optimum alone, no front.");
  }
  csv_table(r, &front, "pareto.csv", 60);
  if (best.n_rows) {
    lhd_page_section(r->page, "scenarios", "Per scenario, baseline and best");
    int cs = lhd_csv_table_column(&best, "scenario"), cd = lhd_csv_table_column(&best, "design");
    const char *scen[MAX_GROUPS];
    size_t ns = distinct(&best, cs, scen, MAX_GROUPS);
    static const char *const cols[] = {"awx_m_per_s2", "awy_m_per_s2", "awz_m_per_s2"};
    const char *names[2 * MAX_GROUPS];
    char labels[2 * MAX_GROUPS][96];
    double v[3][2 * MAX_GROUPS];
    size_t nc = 0;
    for (size_t s = 0; s < ns && nc + 2 <= 2 * MAX_GROUPS; s++)
      for (int which = 0; which < 2; which++) {
        const char *design = which ? "best" : "baseline";
        for (int a = 0; a < 3; a++) v[a][nc] = NAN;
        for (size_t row = 0; row < best.n_rows; row++)
          if (!strcmp(lhd_csv_table_cell(&best, row, cs), scen[s]) &&
              !strcmp(lhd_csv_table_cell(&best, row, cd), design))
            for (int a = 0; a < 3; a++)
              v[a][nc] = lhd_csv_table_number(&best, row, lhd_csv_table_column(&best, cols[a]));
        snprintf(labels[nc], sizeof labels[nc], "%s, %s", scen[s], design);
        names[nc] = labels[nc];
        nc++;
      }
    lhd_plot *p = new_plot("Weighted seat r.m.s. per scenario, baseline and best",
                           "scenario, design", "weighted r.m.s. a_w, m/s²");
    if (p && nc && !lhd_plot_categories(p, names, nc))
      for (int a = 0; a < 3; a++) {
        char label[32];
        snprintf(label, sizeof label, "a_w%s", axis_names[a]);
        lhd_plot_bars(p, label, v[a], NULL, NULL, nc);
      }
    figure(r, p, "scenarios",
           "Frequency-weighted seat r.m.s. per axis (without the factors k) in each scenario, "
           "baseline and best design (best.csv).");
  }
done:
  lhd_json_doc_free(sum);
  lhd_csv_table_free(&front);
  lhd_csv_table_free(&best);
  if (!r->status && has_file(r->dir, "best-vehicle.yaml")) vehicle_section(r, "best-vehicle.yaml");
}

/* ---- response -------------------------------------------------------------------------------- */

/* One log-log figure per axis of curves per scenario from a frequency table. */
static void spectra(report *r, const lhd_csv_table *t, const char *file, const char *name,
                    const char *title, const char *ylabel, const char *const cols[3],
                    const char *const weighted_cols[3], const lhd_json_doc *modes) {
  int cs = lhd_csv_table_column(t, "scenario"), cf = lhd_csv_table_column(t, "freq_hz");
  const char *scen[MAX_GROUPS];
  size_t ns = cs >= 0 ? distinct(t, cs, scen, MAX_GROUPS) : 1;
  double *x = malloc((t->n_rows + 1) * sizeof *x), *y = malloc((t->n_rows + 1) * sizeof *y);
  for (int a = 0; a < 3 && x && y; a++) {
    char full[256], fig[96], caption[512];
    snprintf(full, sizeof full, "%s, seat %s", title, axis_names[a]);
    lhd_plot *p = new_plot(full, "frequency, Hz", ylabel);
    if (!p) break;
    lhd_plot_log_axes(p, 1, 1);
    for (size_t s = 0; s < ns; s++) {
      const char *match = cs >= 0 ? scen[s] : NULL;
      char label[160];
      int c = lhd_csv_table_column(t, cols[a]);
      size_t n = select_rows(t, cs, match, cf, c, x, y);
      snprintf(label, sizeof label, "%s", match ? match : axis_names[a]);
      if (c >= 0) lhd_plot_line(p, label, x, y, n, 0);
      if (weighted_cols) {
        c = lhd_csv_table_column(t, weighted_cols[a]);
        n = select_rows(t, cs, match, cf, c, x, y);
        lhd_plot_reuse_colour(p);
        if (c >= 0) lhd_plot_line(p, NULL, x, y, n, 1);
      }
    }
    size_t nm = lhd_json_doc_count(modes, "/modes");
    for (size_t m = 0; m < nm && m < 12; m++) {
      char path[64], label[64];
      snprintf(path, sizeof path, "/modes/%zu/freq_hz", m);
      double f = lhd_json_doc_number(modes, path);
      snprintf(label, sizeof label, "mode %zu, %.2f Hz", m + 1, f);
      if (isfinite(f) && f > 0) lhd_plot_vline(p, label, f);
    }
    snprintf(fig, sizeof fig, "%s-%s", name, axis_names[a]);
    snprintf(caption, sizeof caption, "%s at the seat, %s axis, per scenario (%s)%s.", title,
             axis_names[a], file,
             weighted_cols ? "; solid: unweighted, dashed: ISO 2631-1 weighted (same colour)" : "");
    figure(r, p, fig, caption);
  }
  free(x);
  free(y);
}

static void response_report(report *r) {
  lhd_json_doc *sum, *modes;
  lhd_csv_table scen, psd, tr, bodies;
  load_json(r, "summary.json", 1, &sum);
  load_csv(r, "scenarios.csv", 0, &scen);
  load_csv(r, "psd.csv", 0, &psd);
  load_csv(r, "transmissibility.csv", 0, &tr);
  load_csv(r, "bodies.csv", 0, &bodies);
  load_json(r, "modes.json", 0, &modes);
  if (r->status) goto done;
  inputs_section(r, sum, "summary.json", "response");
  lhd_page_section(r->page, "exposure", "Daily exposure");
  lhd_page_table_begin(r->page, "summary.json: the shift's exposure", quantity_header, 3);
  json_row(r, sum, "summary.json", "A(8), the highest axis", "/a8_m_per_s2", "m/s²");
  json_row(r, sum, "summary.json", "axis that sets A(8)", "/a8_axis", "");
  for (int a = 0; a < 3; a++) {
    char path[64], label[64];
    snprintf(path, sizeof path, "/a8_axes_m_per_s2/%s", axis_names[a]);
    snprintf(label, sizeof label, "A(8) %s (k included)", axis_names[a]);
    json_row(r, sum, "summary.json", label, path, "m/s²");
  }
  json_row(r, sum, "summary.json", "A(8) of the vector sum", "/a8_vector_m_per_s2", "m/s²");
  json_row(r, sum, "summary.json", "VDV(8), Gaussian estimate", "/vdv8_gaussian_m_per_s1_75",
           "m/s^1.75");
  json_row(r, sum, "summary.json", "EU action value exceeded",
           "/eu_2002_44_ec/action_exceeded", "");
  json_row(r, sum, "summary.json", "EU limit value exceeded", "/eu_2002_44_ec/limit_exceeded",
           "");
  json_row(r, sum, "summary.json", "hours to the EU action value",
           "/eu_2002_44_ec/hours_to_action", "h");
  json_row(r, sum, "summary.json", "hours to the EU limit value",
           "/eu_2002_44_ec/hours_to_limit", "h");
  json_row(r, sum, "summary.json", "ISO 2631-1 caution zone (A(8))",
           "/iso2631_caution_zone/a8_zone", "");
  json_row(r, sum, "summary.json", "ISO 2631-1 caution zone (VDV)",
           "/iso2631_caution_zone/vdv_zone", "");
  lhd_page_table_end(r->page);
  /* exposure per axis and scenario: k a_w (an 8-hour day at that scenario), and the day */
  size_t ns = lhd_json_doc_count(sum, "/scenarios");
  if (ns && ns < MAX_GROUPS) {
    const char *names[MAX_GROUPS + 1];
    double v[3][MAX_GROUPS + 1];
    static const char *const cols[] = {"awx_m_per_s2", "awy_m_per_s2", "awz_m_per_s2"};
    for (size_t s = 0; s < ns; s++) {
      char path[128];
      snprintf(path, sizeof path, "/scenarios/%zu/scenario", s);
      names[s] = lhd_json_doc_text(sum, path);
      if (!names[s]) names[s] = "?";
      for (int a = 0; a < 3; a++) {
        snprintf(path, sizeof path, "/scenarios/%zu/%s", s, cols[a]);
        v[a][s] = lhd_wbv_health_k[a] * lhd_json_doc_number(sum, path);
      }
    }
    names[ns] = "the shift's A(8)";
    for (int a = 0; a < 3; a++) {
      char path[64];
      snprintf(path, sizeof path, "/a8_axes_m_per_s2/%s", axis_names[a]);
      v[a][ns] = lhd_json_doc_number(sum, path);
    }
    lhd_plot *p = new_plot("Seat exposure per axis and scenario", "scenario",
                           "k·a_w, A(8), m/s²");
    if (p && !lhd_plot_categories(p, names, ns + 1))
      for (int a = 0; a < 3; a++) {
        char label[48];
        snprintf(label, sizeof label, "%s axis (k = %.1f)", axis_names[a], lhd_wbv_health_k[a]);
        lhd_plot_bars(p, label, v[a], NULL, NULL, ns + 1);
      }
    if (p) eu_lines(p);
    figure(r, p, "exposure",
           "Per scenario: the weighted seat r.m.s. times the ISO 2631-1 factor k of its axis "
           "(the A(8) of a whole day at that scenario); last group: the shift's A(8) per axis "
           "(summary.json), against the EU action and limit values.");
  }
  if (scen.n_rows) csv_table(r, &scen, "scenarios.csv", 100);
  if (psd.n_rows) {
    lhd_page_section(r->page, "psd", "Seat acceleration spectra");
    if (!modes)
      lhd_page_paragraph(r->page, "No modes.json in the folder: the modes are not marked.");
    static const char *const u[] = {"ax_psd_m2_per_s4_per_hz", "ay_psd_m2_per_s4_per_hz",
                                    "az_psd_m2_per_s4_per_hz"};
    static const char *const w[] = {"awx_psd_m2_per_s4_per_hz", "awy_psd_m2_per_s4_per_hz",
                                    "awz_psd_m2_per_s4_per_hz"};
    spectra(r, &psd, "psd.csv", "psd", "Acceleration PSD", "PSD, (m/s²)²/Hz", u, w, modes);
  }
  if (tr.n_rows) {
    lhd_page_section(r->page, "transmissibility", "Transmissibility");
    static const char *const t3[] = {"transmissibility_x", "transmissibility_y",
                                     "transmissibility_z"};
    spectra(r, &tr, "transmissibility.csv", "transmissibility", "Transmissibility",
            "transmissibility, 1", t3, NULL, modes);
  }
  if (bodies.n_rows) {
    lhd_page_section(r->page, "bodies", "Bodies");
    csv_table(r, &bodies, "bodies.csv", 200);
  }
done:
  lhd_json_doc_free(sum);
  lhd_json_doc_free(modes);
  lhd_csv_table_free(&scen);
  lhd_csv_table_free(&psd);
  lhd_csv_table_free(&tr);
  lhd_csv_table_free(&bodies);
}

/* ---- simulate -------------------------------------------------------------------------------- */

/* Running r.m.s. over the last window (linear, as for MTVV) and the running VDV of the
 * weighted signal, at every sample. */
static int weighted_running(const double *a, size_t n, double rate, enum lhd_weighting w,
                            double *rms, double *vdv) {
  lhd_weighting_filter *f;
  int status = lhd_weighting_filter_create(w, rate, &f);
  if (status) return status;
  double *aw = malloc(n * sizeof *aw);
  if (!aw) {
    lhd_weighting_filter_destroy(f);
    return LHD_ENOMEM;
  }
  status = lhd_weighting_filter_process(f, a, aw, n);
  lhd_weighting_filter_destroy(f);
  if (!status) {
    size_t window = (size_t)(rate + 0.5);
    double sum2 = 0, sum4 = 0;
    for (size_t i = 0; i < n; i++) {
      sum2 += aw[i] * aw[i];
      if (i >= window) sum2 -= aw[i - window] * aw[i - window];
      sum4 += aw[i] * aw[i] * aw[i] * aw[i];
      rms[i] = i + 1 >= window ? sqrt(fmax(sum2, 0) / (double)window) : NAN;
      vdv[i] = pow(sum4 / rate, 0.25);
    }
  }
  free(aw);
  return status;
}

static void simulate_report(report *r) {
  lhd_json_doc *m;
  lhd_csv_table ts;
  load_json(r, "metrics.json", 1, &m);
  load_csv(r, "timeseries.csv", 1, &ts);
  if (r->status) goto done;
  inputs_section(r, m, "metrics.json", "simulate");
  lhd_page_section(r->page, "metrics", "Seat vibration metrics");
  static const char *const header[] = {"metric", "x", "y", "z", "unit"};
  static const char *const keys[] = {"weighting", "k", "rms", "weighted_rms", "peak",
                                     "crest_factor", "vdv", "mtvv", "mtvv_ratio", "vdv_ratio",
                                     "a8", "vdv8"};
  static const char *const units[] = {"", "1", "m/s²", "m/s²", "m/s²", "1", "m/s^1.75", "m/s²",
                                      "1", "1", "m/s²", "m/s^1.75"};
  lhd_page_table_begin(r->page, "metrics.json: per axis", header, 5);
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
    lhd_page_row_begin(r->page);
    lhd_page_text_cell(r->page, keys[k]);
    for (int a = 0; a < 3; a++) {
      char path[96], src[128];
      snprintf(path, sizeof path, "/axes/%s/%s", axis_names[a], keys[k]);
      snprintf(src, sizeof src, "metrics.json:%s", path);
      lhd_page_cell(r->page, lhd_json_doc_text(m, path), src);
    }
    lhd_page_text_cell(r->page, units[k]);
    lhd_page_row_end(r->page);
  }
  lhd_page_table_end(r->page);
  lhd_page_table_begin(r->page, "metrics.json: overall", quantity_header, 3);
  json_row(r, m, "metrics.json", "vector sum", "/vector_sum", "m/s²");
  json_row(r, m, "metrics.json", "A(8)", "/a8", "m/s²");
  json_row(r, m, "metrics.json", "A(8) axis", "/a8_axis", "");
  json_row(r, m, "metrics.json", "VDV(8)", "/vdv8", "m/s^1.75");
  json_row(r, m, "metrics.json", "end-stop impacts", "/end_stop_impacts", "");
  json_row(r, m, "metrics.json", "largest end-stop travel", "/max_end_stop_travel_m", "m");
  json_row(r, m, "metrics.json", "least tyre load", "/min_tyre_load_N", "N");
  lhd_page_table_end(r->page);
  int ct = lhd_csv_table_column(&ts, "t_s");
  double *t = lhd_csv_table_numbers(&ts, ct);
  double rate = lhd_json_doc_number(m, "/rate_hz");
  static const char *const acc[] = {"ax_m_per_s2", "ay_m_per_s2", "az_m_per_s2"};
  lhd_page_section(r->page, "time", "Time histories");
  if (t) {
    lhd_plot *p = new_plot("Seat acceleration (unweighted)", "time, s", "acceleration, m/s²");
    for (int a = 0; p && a < 3; a++) {
      double *v = lhd_csv_table_numbers(&ts, lhd_csv_table_column(&ts, acc[a]));
      char label[16];
      snprintf(label, sizeof label, "a%s", axis_names[a]);
      if (v) lhd_plot_line(p, label, t, v, ts.n_rows, 0);
      free(v);
    }
    figure(r, p, "acceleration", "Seat acceleration per axis, unweighted (timeseries.csv).");
    lhd_plot *pr = new_plot("Running r.m.s. of the weighted seat acceleration (1 s)", "time, s",
                            "running r.m.s. a_w, m/s²");
    lhd_plot *pv = new_plot("Running VDV of the weighted seat acceleration", "time, s",
                            "VDV so far, m/s^1.75");
    double *rms = malloc(ts.n_rows * sizeof *rms), *vdv = malloc(ts.n_rows * sizeof *vdv);
    for (int a = 0; pr && pv && rms && vdv && a < 3 && isfinite(rate); a++) {
      double *v = lhd_csv_table_numbers(&ts, lhd_csv_table_column(&ts, acc[a]));
      char path[64], label[64];
      snprintf(path, sizeof path, "/axes/%s/weighting", axis_names[a]);
      enum lhd_weighting w;
      const char *wname = lhd_json_doc_text(m, path);
      if (v && wname && !lhd_weighting_parse(wname, &w) &&
          !weighted_running(v, ts.n_rows, rate, w, rms, vdv)) {
        snprintf(label, sizeof label, "%s (%s)", axis_names[a], wname);
        lhd_plot_line(pr, label, t, rms, ts.n_rows, 0);
        lhd_plot_line(pv, label, t, vdv, ts.n_rows, 0);
      }
      free(v);
    }
    free(rms);
    free(vdv);
    figure(r, pr,
           "running-rms",
           "Running r.m.s. (1 s, linear) of the seat acceleration weighted with each axis's "
           "ISO 2631-1 filter, computed here from timeseries.csv; its maximum is the MTVV of "
           "the table above.");
    figure(r, pv, "running-vdv",
           "Running VDV of the weighted seat acceleration, computed here from timeseries.csv; "
           "its end value is the VDV of the table above.");
    int cz = lhd_csv_table_column(&ts, "seat_dz_m");
    if (cz >= 0) {
      double *v = lhd_csv_table_numbers(&ts, cz);
      lhd_plot *p2 = new_plot("Seat suspension travel", "time, s", "deflection, m");
      if (p2 && v) {
        lhd_plot_line(p2, "seat deflection z", t, v, ts.n_rows, 0);
        double c = lhd_json_doc_number(m, "/end_stops/0/compression_m");
        double e = lhd_json_doc_number(m, "/end_stops/0/extension_m");
        if (isfinite(c)) lhd_plot_hline(p2, "end stop (compression)", -c);
        if (isfinite(e)) lhd_plot_hline(p2, "end stop (extension)", e);
      }
      free(v);
      figure(r, p2, "seat-travel",
             "Seat suspension deflection (timeseries.csv) and its end stops (metrics.json).");
    }
    lhd_plot *p3 = new_plot("Dynamic tyre loads", "time, s", "tyre load, N");
    for (size_t c = 0; p3 && c < ts.n_columns; c++) {
      const char *name = ts.names[c];
      size_t len = strlen(name);
      if (len > 7 && !strncmp(name, "tyre_", 5) && !strcmp(name + len - 7, "_load_N")) {
        double *v = lhd_csv_table_numbers(&ts, (int)c);
        if (v) lhd_plot_line(p3, name, t, v, ts.n_rows, 0);
        free(v);
      }
    }
    figure(r, p3, "tyre-loads", "Tyre contact loads (timeseries.csv).");
  }
  free(t);
  {
    double cf[3];
    for (int a = 0; a < 3; a++) {
      char path[64];
      snprintf(path, sizeof path, "/axes/%s/crest_factor", axis_names[a]);
      cf[a] = lhd_json_doc_number(m, path);
    }
    lhd_plot *p = new_plot("Crest factor per axis", "seat axis", "crest factor, 1");
    if (p && !lhd_plot_categories(p, axis_names, 3)) {
      lhd_plot_bars(p, "crest factor (metrics.json)", cf, NULL, NULL, 3);
      lhd_plot_hline(p, "ISO 2631-1 basic method up to 9", 9.0);
    }
    figure(r, p, "crest-factor",
           "Crest factor of the weighted seat acceleration per axis (metrics.json); above 9 "
           "the basic r.m.s. method understates the exposure (ISO 2631-1 6.2.1).");
  }
done:
  lhd_json_doc_free(m);
  lhd_csv_table_free(&ts);
}

/* ---- wbv ------------------------------------------------------------------------------------- */

static void bands_figures(report *r, const lhd_csv_table *b, const char *file) {
  int ca = lhd_csv_table_column(b, "axis"), cb = lhd_csv_table_column(b, "band_hz");
  lhd_plot *p = new_plot("One-third-octave band r.m.s. at the seat", "band centre, Hz",
                         "band r.m.s., m/s²");
  double *x = malloc((b->n_rows + 1) * sizeof *x), *y = malloc((b->n_rows + 1) * sizeof *y);
  if (p && x && y) {
    lhd_plot_log_axes(p, 1, 1);
    for (int a = 0; a < 3; a++) {
      char label[64];
      size_t n = select_rows(b, ca, axis_names[a], cb,
                             lhd_csv_table_column(b, "rms_m_per_s2"), x, y);
      snprintf(label, sizeof label, "%s unweighted", axis_names[a]);
      if (n) lhd_plot_points(p, label, x, y, n, LHD_PLOT_DOT, 1);
      n = select_rows(b, ca, axis_names[a], cb,
                      lhd_csv_table_column(b, "weighted_rms_m_per_s2"), x, y);
      snprintf(label, sizeof label, "%s weighted", axis_names[a]);
      lhd_plot_reuse_colour(p);
      if (n) lhd_plot_points(p, label, x, y, n, LHD_PLOT_SQUARE, 1);
    }
  }
  free(x);
  free(y);
  char caption[256];
  snprintf(caption, sizeof caption,
           "Band spectrum of the seat acceleration per axis, unweighted and weighted (%s).",
           file);
  figure(r, p, "bands", caption);
}

static void wbv_report(report *r) {
  lhd_csv_table b;
  lhd_json_doc *m;
  load_csv(r, "bands.csv", 1, &b);
  load_json(r, "summary.json", 0, &m);
  if (!r->status) {
    inputs_section(r, m, "summary.json", "wbv");
    lhd_page_section(r->page, "bands", "Band spectrum");
    bands_figures(r, &b, "bands.csv");
    csv_table(r, &b, "bands.csv", 200);
  }
  lhd_csv_table_free(&b);
  lhd_json_doc_free(m);
}

/* ---- doe ------------------------------------------------------------------------------------- */

static void doe_report(report *r) {
  lhd_csv_table t;
  if (load_csv(r, "doe.csv", 1, &t)) return;
  inputs_section(r, NULL, NULL, "doe");
  int cy = lhd_csv_table_column(&t, "a8_m_per_s2");
  if (cy < 0) cy = (int)t.n_columns - 1;
  const char *response = t.names[cy];
  lhd_page_section(r->page, "effects", "Main effects and scatter");
  lhd_page_paragraph(r->page,
                     "Response: %s over the %zu points of doe.csv; the variables are the columns "
                     "between point and the response. The fits and bins are computed here from "
                     "doe.csv.",
                     response, t.n_rows);
  double *y = lhd_csv_table_numbers(&t, cy);
  char ylabel[160];
  lhd_plot *main = new_plot("Main effects",
                            "position in the variable's sampled range (0 low, 1 high), 1",
                            pretty(response, ylabel, sizeof ylabel));
  for (int c = 1; y && c < cy && main; c++) {
    double *x = lhd_csv_table_numbers(&t, c);
    if (!x) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < t.n_rows; i++)
      if (isfinite(x[i]) && isfinite(y[i])) {
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
      }
    /* mean response in four equal bins of the variable's range */
    double bx[4], by[4], sum[4] = {0}, count[4] = {0};
    for (size_t i = 0; hi > lo && i < t.n_rows; i++) {
      if (!isfinite(x[i]) || !isfinite(y[i])) continue;
      int b = (int)((x[i] - lo) / (hi - lo) * 4);
      if (b > 3) b = 3;
      sum[b] += y[i];
      count[b]++;
    }
    for (int b = 0; b < 4; b++) {
      bx[b] = (b + 0.5) / 4;
      by[b] = count[b] > 0 ? sum[b] / count[b] : NAN;
    }
    if (hi > lo) lhd_plot_points(main, t.names[c], bx, by, 4, LHD_PLOT_DOT, 1);
    /* scatter and least-squares line */
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, n = 0;
    for (size_t i = 0; i < t.n_rows; i++)
      if (isfinite(x[i]) && isfinite(y[i])) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
        syy += y[i] * y[i];
        n++;
      }
    char title[256], label[96], name[96], caption[512], xl[160], yl[160];
    snprintf(title, sizeof title, "%s against %s", response, t.names[c]);
    lhd_plot *p = new_plot(title, pretty(t.names[c], xl, sizeof xl),
                           pretty(response, yl, sizeof yl));
    if (p) lhd_plot_points(p, "DOE points", x, y, t.n_rows, LHD_PLOT_DOT, 0);
    double vx = n * sxx - sx * sx, vy = n * syy - sy * sy;
    if (p && n > 2 && vx > 0 && vy > 0) {
      double slope = (n * sxy - sx * sy) / vx, icpt = (sy - slope * sx) / n;
      double rr = (n * sxy - sx * sy) / sqrt(vx * vy);
      double fx[2] = {lo, hi}, fy[2] = {icpt + slope * lo, icpt + slope * hi};
      snprintf(label, sizeof label, "linear fit, R² = %.3f", rr * rr);
      lhd_plot_line(p, label, fx, fy, 2, 0);
    }
    snprintf(name, sizeof name, "doe-%s", t.names[c]);
    snprintf(caption, sizeof caption,
             "%s against %s at every DOE point (doe.csv), with the least-squares line and "
             "its R².",
             response, t.names[c]);
    figure(r, p, name, caption);
    free(x);
  }
  free(y);
  figure(r, main, "doe-main-effects",
         "Main effects: the mean response in each quarter of every variable's sampled range "
         "(doe.csv).");
  lhd_page_section(r->page, "points", "Points");
  csv_table(r, &t, "doe.csv", 200);
  lhd_csv_table_free(&t);
}

/* ---- sensitivity ----------------------------------------------------------------------------- */

static void sensitivity_report(report *r) {
  lhd_csv_table s, oat;
  load_csv(r, "sensitivity.csv", 1, &s);
  load_csv(r, "oat.csv", 0, &oat);
  if (r->status) goto done;
  inputs_section(r, NULL, NULL, "sensitivity");
  int cv = lhd_csv_table_column(&s, "variable");
  const char *names[MAX_GROUPS];
  size_t n = s.n_rows < MAX_GROUPS ? s.n_rows : MAX_GROUPS;
  for (size_t i = 0; i < n; i++) names[i] = lhd_csv_table_cell(&s, i, cv);
  lhd_page_section(r->page, "sobol", "Sobol indices");
  if (lhd_csv_table_column(&s, "sobol_s1") >= 0 && n) {
    double *s1 = lhd_csv_table_numbers(&s, lhd_csv_table_column(&s, "sobol_s1")),
           *s1l = lhd_csv_table_numbers(&s, lhd_csv_table_column(&s, "sobol_s1_lo")),
           *s1h = lhd_csv_table_numbers(&s, lhd_csv_table_column(&s, "sobol_s1_hi")),
           *st = lhd_csv_table_numbers(&s, lhd_csv_table_column(&s, "sobol_st")),
           *stl = lhd_csv_table_numbers(&s, lhd_csv_table_column(&s, "sobol_st_lo")),
           *sth = lhd_csv_table_numbers(&s, lhd_csv_table_column(&s, "sobol_st_hi"));
    lhd_plot *p = new_plot("Sobol indices", "variable", "index, 1");
    if (p && s1 && st && s1l && s1h && stl && sth && !lhd_plot_categories(p, names, n)) {
      lhd_plot_bars(p, "first order S1", s1, s1l, s1h, n);
      lhd_plot_bars(p, "total ST", st, stl, sth, n);
    }
    figure(r, p, "sobol",
           "First-order and total Sobol indices per variable with their bootstrap intervals "
           "(sensitivity.csv).");
    free(s1), free(s1l), free(s1h), free(st), free(stl), free(sth);
  }
  lhd_page_section(r->page, "morris", "Morris effects");
  int cm = lhd_csv_table_column(&s, "morris_mu_star"),
      cs = lhd_csv_table_column(&s, "morris_sigma");
  if (cm >= 0 && cs >= 0) {
    lhd_plot *p = new_plot("Morris elementary effects",
                           "mu*, mean |elementary effect| (unit of the output)",
                           "sigma, spread (unit of the output)");
    static const enum lhd_plot_marker marks[] = {LHD_PLOT_DOT, LHD_PLOT_SQUARE, LHD_PLOT_DIAMOND,
                                                 LHD_PLOT_TRIANGLE, LHD_PLOT_CROSS};
    for (size_t i = 0; p && i < n; i++) {
      double x = lhd_csv_table_number(&s, i, cm), y = lhd_csv_table_number(&s, i, cs);
      lhd_plot_points(p, names[i], &x, &y, 1, marks[i % 5], 0);
    }
    figure(r, p, "morris",
           "Morris mu* against sigma per variable (sensitivity.csv): far right matters, high "
           "sigma means interaction or a nonlinear effect.");
  }
  if (oat.n_rows) {
    lhd_page_section(r->page, "oat", "One-at-a-time sweeps");
    lhd_plot *p = new_plot("One-at-a-time sweeps", "value relative to the sweep's middle value",
                           "A(8), m/s²");
    int cvar = lhd_csv_table_column(&oat, "variable"), cq = lhd_csv_table_column(&oat, "quantity");
    for (size_t row = 0; p && row + 1 < oat.n_rows; row++) {
      /* a variable's rows: its values, then the response at them */
      if (strcmp(lhd_csv_table_cell(&oat, row, cvar), lhd_csv_table_cell(&oat, row + 1, cvar)) ||
          !strcmp(lhd_csv_table_cell(&oat, row, cq), "a8"))
        continue;
      size_t k = 0;
      double x[64], y[64];
      for (size_t c = 2; c < oat.n_columns && k < 64; c++, k++) {
        x[k] = lhd_csv_table_number(&oat, row, (int)c);
        y[k] = lhd_csv_table_number(&oat, row + 1, (int)c);
      }
      double mid = x[k / 2];
      for (size_t i = 0; i < k; i++) x[i] /= mid;
      char label[160];
      snprintf(label, sizeof label, "%s (middle %.4g)", lhd_csv_table_cell(&oat, row, cvar), mid);
      lhd_plot_points(p, label, x, y, k, LHD_PLOT_DOT, 1);
    }
    figure(r, p, "oat",
           "A(8) as each variable alone sweeps its range, the others at their middle values "
           "(oat.csv).");
  }
  csv_table(r, &s, "sensitivity.csv", 100);
  if (oat.n_rows) csv_table(r, &oat, "oat.csv", 100);
done:
  lhd_csv_table_free(&s);
  lhd_csv_table_free(&oat);
}

/* ---- retrofit -------------------------------------------------------------------------------- */

/* Most seat options a retrofit figure labels by name; more are numbered. */
#define RETROFIT_NAMED_OPTIONS 6

static void retrofit_report(report *r) {
  lhd_csv_table t;
  if (load_csv(r, "retrofit.csv", 1, &t)) return;
  inputs_section(r, NULL, NULL, "retrofit");
  lhd_page_section(r->page, "options", "Seat options");
  int co = lhd_csv_table_column(&t, "option");
  const char *names[MAX_GROUPS];
  size_t n = t.n_rows < MAX_GROUPS ? t.n_rows : MAX_GROUPS;
  for (size_t i = 0; i < n; i++) names[i] = lhd_csv_table_cell(&t, i, co);
  /* more options than fit under a figure by name: numbered, with the key above the figures */
  const char *labels[MAX_GROUPS];
  char numbers[MAX_GROUPS][8];
  int numbered = n > RETROFIT_NAMED_OPTIONS;
  for (size_t i = 0; i < n; i++) {
    snprintf(numbers[i], sizeof numbers[i], "%zu", i + 1);
    labels[i] = numbered ? numbers[i] : names[i];
  }
  if (numbered) {
    static const char *const key_header[] = {"number", "seat option"};
    lhd_page_table_begin(r->page, "the seat options as numbered in the figures (retrofit.csv)",
                         key_header, 2);
    for (size_t i = 0; i < n; i++) {
      lhd_page_row_begin(r->page);
      lhd_page_text_cell(r->page, numbers[i]);
      lhd_page_text_cell(r->page, names[i]);
      lhd_page_row_end(r->page);
    }
    lhd_page_table_end(r->page);
  }
  lhd_plot *p = new_plot("Daily exposure per axis for each seat option", "seat option",
                         "A(8), m/s²");
  if (p && n && !lhd_plot_categories(p, labels, n)) {
    for (int a = 0; a < 3; a++) {
      char col[32], label[48];
      snprintf(col, sizeof col, "a8_%s_m_per_s2", axis_names[a]);
      double *v = lhd_csv_table_numbers(&t, lhd_csv_table_column(&t, col));
      snprintf(label, sizeof label, "%s axis", axis_names[a]);
      if (v) lhd_plot_bars(p, label, v, NULL, NULL, n);
      free(v);
    }
    eu_lines(p);
  }
  figure(r, p, "retrofit-a8",
         "A(8) per seat axis (factors k included) for every option (retrofit.csv), against the "
         "EU action and limit values.");
  /* per operator mass, when the run wrote retrofit-operators.csv */
  lhd_csv_table ops;
  if (!load_csv(r, "retrofit-operators.csv", 0, &ops) && ops.n_rows && n) {
    int oo = lhd_csv_table_column(&ops, "option"),
        om = lhd_csv_table_column(&ops, "operator_mass_kg"),
        oa = lhd_csv_table_column(&ops, "a8_m_per_s2");
    const char *masses[MAX_GROUPS];
    size_t nm = distinct(&ops, om, masses, MAX_GROUPS);
    lhd_plot *pm = new_plot("A(8) per operator mass for each seat option", "seat option",
                            "A(8), m/s²");
    if (pm && !lhd_plot_categories(pm, labels, n)) {
      for (size_t m = 0; m < nm; m++) {
        double v[MAX_GROUPS];
        for (size_t i = 0; i < n; i++) {
          v[i] = NAN;
          for (size_t row = 0; row < ops.n_rows; row++)
            if (!strcmp(lhd_csv_table_cell(&ops, row, oo), names[i]) &&
                !strcmp(lhd_csv_table_cell(&ops, row, om), masses[m]))
              v[i] = lhd_csv_table_number(&ops, row, oa);
        }
        char label[64];
        snprintf(label, sizeof label, "operator %s kg", masses[m]);
        lhd_plot_bars(pm, label, v, NULL, NULL, n);
      }
      eu_lines(pm);
    }
    figure(r, pm, "retrofit-operators",
           "A(8) of every seat option for each operator mass (retrofit-operators.csv), against "
           "the EU action and limit values.");
  }
  static const char *const hours[] = {"hours_to_action_h", "hours_to_limit_h"};
  lhd_plot *ph = new_plot("Hours of exposure to reach the EU values", "seat option",
                          "exposure time, h");
  if (ph && n && !lhd_plot_categories(ph, labels, n)) {
    for (int h = 0; h < 2; h++) {
      double *v = lhd_csv_table_numbers(&t, lhd_csv_table_column(&t, hours[h]));
      if (v) lhd_plot_bars(ph, h ? "to the limit value" : "to the action value", v, NULL, NULL, n);
      free(v);
    }
    lhd_plot_hline(ph, "an 8 h shift", 8.0);
  }
  figure(r, ph, "retrofit-hours", "Daily hours at which each option reaches the EU action and "
                                  "limit values (retrofit.csv).");
  csv_table(r, &t, "retrofit.csv", 100);
  if (ops.n_rows) csv_table(r, &ops, "retrofit-operators.csv", 200);
  lhd_csv_table_free(&t);
  lhd_csv_table_free(&ops);
  if (!r->status && has_file(r->dir, "best-vehicle.yaml")) vehicle_section(r, "best-vehicle.yaml");
}

/* ---- seattest -------------------------------------------------------------------------------- */

static void seattest_report(report *r) {
  lhd_csv_table t;
  if (load_csv(r, "seattest.csv", 1, &t)) return;
  inputs_section(r, NULL, NULL, "seattest");
  lhd_page_section(r->page, "seat", "SEAT per input class and operator mass");
  int cc = lhd_csv_table_column(&t, "candidate"), cm = lhd_csv_table_column(&t, "mass_kg"),
      ci = lhd_csv_table_column(&t, "input"), cs = lhd_csv_table_column(&t, "seat_z"),
      cl = lhd_csv_table_column(&t, "limit");
  const char *cands[MAX_GROUPS], *masses[MAX_GROUPS], *inputs[MAX_GROUPS];
  size_t nc = distinct(&t, cc, cands, MAX_GROUPS), nm = distinct(&t, cm, masses, MAX_GROUPS);
  for (size_t m = 0; m < nm; m++) {
    /* the input classes tested at this mass (with a SEAT value: not the damping test) */
    size_t ni = 0;
    for (size_t row = 0; row < t.n_rows; row++) {
      if (strcmp(lhd_csv_table_cell(&t, row, cm), masses[m]) ||
          !isfinite(lhd_csv_table_number(&t, row, cs)))
        continue;
      const char *in = lhd_csv_table_cell(&t, row, ci);
      size_t i = 0;
      while (i < ni && strcmp(inputs[i], in)) i++;
      if (i == ni && ni < MAX_GROUPS) inputs[ni++] = in;
    }
    if (!ni) continue;
    char title[160], name[64], caption[256];
    snprintf(title, sizeof title, "SEAT value per input class, operator %s kg", masses[m]);
    lhd_plot *p = new_plot(title, "input class", "SEAT, 1");
    if (p && ni && !lhd_plot_categories(p, inputs, ni)) {
      double v[MAX_GROUPS], limit[MAX_GROUPS];
      for (size_t i = 0; i < ni; i++) limit[i] = NAN;
      for (size_t c = 0; c < nc; c++) {
        for (size_t i = 0; i < ni; i++) v[i] = NAN;
        for (size_t row = 0; row < t.n_rows; row++) {
          if (strcmp(lhd_csv_table_cell(&t, row, cm), masses[m]) ||
              strcmp(lhd_csv_table_cell(&t, row, cc), cands[c]))
            continue;
          for (size_t i = 0; i < ni; i++)
            if (!strcmp(lhd_csv_table_cell(&t, row, ci), inputs[i])) {
              v[i] = lhd_csv_table_number(&t, row, cs);
              limit[i] = lhd_csv_table_number(&t, row, cl);
            }
        }
        lhd_plot_bars(p, cands[c], v, NULL, NULL, ni);
      }
      lhd_plot_bars(p, "class limit", limit, NULL, NULL, ni);
    }
    snprintf(name, sizeof name, "seattest-%s-kg", masses[m]);
    snprintf(caption, sizeof caption,
             "SEAT value (seat over platform weighted r.m.s.) of every candidate on each input "
             "class at %s kg, beside the class limit (seattest.csv).",
             masses[m]);
    figure(r, p, name, caption);
  }
  /* the damping test: peak transmissibility of each candidate against its limit */
  {
    int cp = lhd_csv_table_column(&t, "peak_transmissibility");
    const char *names[MAX_GROUPS];
    double peak[MAX_GROUPS], limit = NAN;
    size_t n = 0;
    for (size_t row = 0; row < t.n_rows && n < MAX_GROUPS; row++) {
      if (strcmp(lhd_csv_table_cell(&t, row, ci), "damping_test")) continue;
      names[n] = lhd_csv_table_cell(&t, row, cc);
      peak[n++] = lhd_csv_table_number(&t, row, cp);
      limit = lhd_csv_table_number(&t, row, cl);
    }
    lhd_plot *p = n ? new_plot("Damping test: peak transmissibility", "candidate",
                               "peak transmissibility, 1")
                    : NULL;
    if (p && !lhd_plot_categories(p, names, n)) {
      lhd_plot_bars(p, "peak transmissibility", peak, NULL, NULL, n);
      if (isfinite(limit)) lhd_plot_hline(p, "limit", limit);
    }
    if (n)
      figure(r, p, "seattest-damping",
             "The damping test (sinusoidal input at the resonance): each candidate's peak "
             "transmissibility against the limit (seattest.csv).");
  }
  csv_table(r, &t, "seattest.csv", 200);
  lhd_csv_table_free(&t);
}

/* ---- modes ----------------------------------------------------------------------------------- */

static void modes_report(report *r) {
  lhd_json_doc *m;
  if (load_json(r, "modes.json", 0, &m)) return;
  if (!m) {
    inputs_section(r, NULL, NULL, "modes");
    lhd_page_paragraph(r->page,
                       "This folder holds the exported matrices only (no modes.json): run "
                       "`lhdopt modes VEHICLE --export DIR --report` to add the mode table.");
    return;
  }
  inputs_section(r, m, "modes.json", "modes");
  lhd_page_section(r->page, "modes", "Modes");
  size_t n = lhd_json_doc_count(m, "/modes");
  static const char *const header[] = {"mode", "frequency, Hz", "damped frequency, Hz",
                                       "damping ratio, 1", "dominant body",
                                       "series strain share, 1"};
  static const char *const keys[] = {"mode", "freq_hz", "damped_freq_hz", "damping_ratio",
                                     "dominant_body", "series_strain_share"};
  lhd_page_table_begin(r->page, "modes.json", header, 6);
  for (size_t i = 0; i < n; i++) {
    lhd_page_row_begin(r->page);
    for (int k = 0; k < 6; k++) {
      char path[96], src[128];
      snprintf(path, sizeof path, "/modes/%zu/%s", i, keys[k]);
      snprintf(src, sizeof src, "modes.json:%s", path);
      lhd_page_cell(r->page, lhd_json_doc_text(m, path), src);
    }
    lhd_page_row_end(r->page);
  }
  lhd_page_table_end(r->page);
  size_t nb = lhd_json_doc_count(m, "/modes/0/kinetic_energy_share");
  if (n && nb) {
    char labels[MAX_GROUPS][48];
    const char *names[MAX_GROUPS];
    size_t nn = n < MAX_GROUPS ? n : MAX_GROUPS;
    for (size_t i = 0; i < nn; i++) {
      char path[64];
      snprintf(path, sizeof path, "/modes/%zu/freq_hz", i);
      snprintf(labels[i], sizeof labels[i], "%zu, %.3g Hz", i + 1, lhd_json_doc_number(m, path));
      names[i] = labels[i];
    }
    lhd_plot *p = new_plot("Kinetic energy share of each body per mode",
                           "mode, natural frequency", "share of the kinetic energy, 1");
    if (p && !lhd_plot_categories(p, names, nn))
      for (size_t b = 0; b < nb; b++) {
        const char *body = lhd_json_doc_key(m, "/modes/0/kinetic_energy_share", b);
        double v[MAX_GROUPS];
        for (size_t i = 0; i < nn; i++) {
          char path[160];
          snprintf(path, sizeof path, "/modes/%zu/kinetic_energy_share/%s", i, body ? body : "");
          v[i] = lhd_json_doc_number(m, path);
        }
        lhd_plot_bars(p, body, v, NULL, NULL, nn);
      }
    figure(r, p, "mode-energy",
           "Share of each mode's kinetic energy carried by each body (modes.json); the mode "
           "table gives the frequencies.");
  }
  lhd_json_doc_free(m);
}

/* ---- calibrate ------------------------------------------------------------------------------- */

static void calibrate_report(report *r) {
  lhd_csv_table fit;
  lhd_json_doc *cal;
  load_csv(r, "fit.csv", 0, &fit);
  load_json(r, "calibration.json", 0, &cal);
  if (r->status) goto done;
  inputs_section(r, cal, "calibration.json", "calibrate");
  size_t np = lhd_json_doc_count(cal, "/parameters");
  if (np) {
    lhd_page_section(r->page, "estimates", "Estimated parameters");
    static const char *const header[] = {"parameter", "value", "standard error", "lower",
                                         "upper", "at a bound", "identifiable"};
    static const char *const keys[] = {"value", "std_error", "lower", "upper", "at_bound",
                                       "identifiable"};
    lhd_page_table_begin(r->page, "calibration.json: the fitted parameters (SI units)", header,
                         7);
    for (size_t i = 0; i < np; i++) {
      const char *name = lhd_json_doc_key(cal, "/parameters", i);
      lhd_page_row_begin(r->page);
      lhd_page_text_cell(r->page, name);
      for (int k = 0; k < 6; k++) {
        char path[256], src[300];
        snprintf(path, sizeof path, "/parameters/%s/%s", name ? name : "", keys[k]);
        snprintf(src, sizeof src, "calibration.json:%s", path);
        lhd_page_cell(r->page, lhd_json_doc_text(cal, path), src);
      }
      lhd_page_row_end(r->page);
    }
    lhd_page_table_end(r->page);
  }
  if (fit.n_rows) {
    lhd_page_section(r->page, "fit", "Measured and predicted spectra");
    int cs = lhd_csv_table_column(&fit, "scenario"), ck = lhd_csv_table_column(&fit, "kind"),
        ca = lhd_csv_table_column(&fit, "axis"), cb = lhd_csv_table_column(&fit, "band_hz"),
        cm = lhd_csv_table_column(&fit, "measured_m_per_s2"),
        cp = lhd_csv_table_column(&fit, "predicted_m_per_s2");
    const char *scen[MAX_GROUPS];
    size_t ns = distinct(&fit, cs, scen, MAX_GROUPS);
    double *x = malloc(fit.n_rows * sizeof *x), *ym = malloc(fit.n_rows * sizeof *ym),
           *yp = malloc(fit.n_rows * sizeof *yp);
    for (int a = 0; x && ym && yp && a < 3; a++) {
      char title[96], name[64], caption[256];
      snprintf(title, sizeof title, "Band r.m.s. at the seat, %s axis", axis_names[a]);
      lhd_plot *p = new_plot(title, "band centre, Hz", "band r.m.s., m/s²");
      lhd_plot_log_axes(p, 1, 1);
      for (size_t sc = 0; p && sc < ns; sc++) {
        size_t n = 0;
        for (size_t row = 0; row < fit.n_rows; row++) {
          if (strcmp(lhd_csv_table_cell(&fit, row, cs), scen[sc]) ||
              strcmp(lhd_csv_table_cell(&fit, row, ck), "band") ||
              strcmp(lhd_csv_table_cell(&fit, row, ca), axis_names[a]))
            continue;
          x[n] = lhd_csv_table_number(&fit, row, cb);
          ym[n] = lhd_csv_table_number(&fit, row, cm);
          yp[n++] = lhd_csv_table_number(&fit, row, cp);
        }
        if (!n) continue;
        char label[160];
        snprintf(label, sizeof label, "%s measured", scen[sc]);
        lhd_plot_points(p, label, x, ym, n, LHD_PLOT_DOT, 0);
        lhd_plot_reuse_colour(p);
        snprintf(label, sizeof label, "%s predicted", scen[sc]);
        lhd_plot_line(p, label, x, yp, n, 0);
      }
      snprintf(name, sizeof name, "fit-%s", axis_names[a]);
      snprintf(caption, sizeof caption,
               "Measured (dots) and predicted (line) one-third-octave band r.m.s. of the seat "
               "acceleration, %s axis, per target (fit.csv).",
               axis_names[a]);
      figure(r, p, name, caption);
    }
    free(x);
    free(ym);
    free(yp);
    csv_table(r, &fit, "fit.csv", 300);
  }
done:
  lhd_csv_table_free(&fit);
  lhd_json_doc_free(cal);
  if (!r->status && has_file(r->dir, "calibrated-vehicle.yaml"))
    vehicle_section(r, "calibrated-vehicle.yaml");
}

/* ---- the folder ------------------------------------------------------------------------------ */

typedef struct {
  const char *command;
  const char *files[3]; /* all must exist (NULL-terminated) */
  void (*write)(report *r);
} kind;

static const kind kinds[] = {
    {"optimize", {"pareto.csv", "summary.json", NULL}, optimize_report},
    {"retrofit", {"retrofit.csv", NULL}, retrofit_report},
    {"seattest", {"seattest.csv", NULL}, seattest_report},
    {"doe", {"doe.csv", NULL}, doe_report},
    {"sensitivity", {"sensitivity.csv", NULL}, sensitivity_report},
    {"simulate", {"timeseries.csv", "metrics.json", NULL}, simulate_report},
    {"response", {"summary.json", "scenarios.csv", NULL}, response_report},
    {"response", {"summary.json", "psd.csv", NULL}, response_report},
    {"calibrate", {"fit.csv", NULL}, calibrate_report},
    {"calibrate", {"calibration.json", NULL}, calibrate_report},
    {"wbv", {"bands.csv", NULL}, wbv_report},
    {"modes", {"modes.json", NULL}, modes_report},
    {"modes", {"dofs.csv", NULL}, modes_report},
};

int cli_report_write(const char *dir, lhd_diag *diag) {
  lhd_diag_clear(diag);
  if (!dir) return LHD_EINVAL;
  struct stat st;
  if (stat(dir, &st) || !S_ISDIR(st.st_mode)) {
    lhd_diag_set(diag, "%s: not a folder", dir);
    return LHD_ENOTFOUND;
  }
  const kind *k = NULL;
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0] && !k; i++) {
    int all = 1;
    for (int f = 0; f < 3 && kinds[i].files[f]; f++) all &= has_file(dir, kinds[i].files[f]);
    if (all) k = &kinds[i];
  }
  if (!k) {
    lhd_diag_set(diag,
                 "%s: no output folder of lhdopt (none of pareto.csv, retrofit.csv, "
                 "seattest.csv, doe.csv, sensitivity.csv, timeseries.csv, summary.json, "
                 "fit.csv, bands.csv, modes.json, dofs.csv)",
                 dir);
    return LHD_ENOTFOUND;
  }
  char path[PATH_MAX_LEN];
  report r = {.dir = dir, .diag = diag};
  lhd_atomic_file *page = NULL;
  cli_join_path(path, sizeof path, dir, "figures");
  int status = lhd_output_dir_begin(path, &r.figures);
  cli_join_path(path, sizeof path, dir, "report.html");
  if (!status) status = lhd_atomic_file_open(path, &page);
  if (status) {
    lhd_diag_set(diag, "cannot write in %s: %s", dir, lhd_atomic_file_strerror(status, errno));
    lhd_output_dir_abort(r.figures);
    return status;
  }
  r.page = lhd_atomic_file_stream(page);
  char title[256], subtitle[PATH_MAX_LEN + 64];
  snprintf(title, sizeof title, "lhdopt %s report", k->command);
  snprintf(subtitle, sizeof subtitle, "Output folder %s", dir);
  lhd_page_begin(r.page, title, subtitle);
  k->write(&r);
  if (!r.status) files_section(&r);
  char footer[128];
  snprintf(footer, sizeof footer,
           "Made by lhdopt %s (lhdopt report). Hover a number to see it as the file has it.",
           LHD_VERSION);
  lhd_page_end(r.page, footer);
  status = r.status;
  if (status) {
    lhd_atomic_file_abort(page);
    lhd_output_dir_abort(r.figures);
    return status;
  }
  /* the figures first: should the page then fail, the old page still shows its own figures
   * (they are embedded) */
  if (ferror(r.page)) {
    status = lhd_atomic_file_finish(page, LHD_EIO);
    lhd_output_dir_abort(r.figures);
  } else if ((status = lhd_output_dir_commit(r.figures))) {
    lhd_atomic_file_abort(page);
    cli_join_path(path, sizeof path, dir, "figures");
  } else {
    status = lhd_atomic_file_finish(page, LHD_OK);
  }
  if (status)
    lhd_diag_set(diag, "cannot write %s: %s", path, lhd_atomic_file_strerror(status, errno));
  return status;
}

int cli_report_after(const char *command, const char *dir) {
  lhd_diag diag = {0};
  int status = cli_report_write(dir, &diag);
  if (status) {
    cli_error("%s: report: %s", command, lhd_diag_text(&diag, status));
    return 1;
  }
  return 0;
}

int cli_report_take_flag(int *argc, char **argv) {
  int found = 0, kept = 0;
  for (int i = 0; i < *argc; i++) {
    if (i > 0 && !strcmp(argv[i], "--report")) found = 1;
    else argv[kept++] = argv[i];
  }
  for (int i = kept; i < *argc; i++) argv[i] = NULL;
  *argc = kept;
  return found;
}
