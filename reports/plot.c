/* Figures through PLplot's cairo drivers (pngcairo, svgcairo); see lhd_plot.h. */
#include "lhd_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <plplot.h>

#include "lhd_error.h"

enum kind { KIND_LINE, KIND_POINTS, KIND_HLINE, KIND_VLINE, KIND_BARS };

typedef struct {
  enum kind kind;
  char *label;        /* PLplot-quoted, NULL: no legend entry */
  double *x, *y;      /* [n]; bars: y only; reference lines: x[0] or y[0] */
  double *lo, *hi;    /* bars' intervals or NULL */
  size_t n;
  int dashed, joined;
  enum lhd_plot_marker marker;
  int colour;         /* cmap0 index */
} series;

struct lhd_plot {
  char *title, *x_label, *y_label;
  int log_x, log_y;
  char **categories; /* [n_categories], quoted; a bar chart when n_categories > 0 */
  size_t n_categories;
  series *series;
  size_t n_series, cap_series;
  int next_colour;
  int bar_groups;
};

/* cmap0: 0 background, 1 axes and text, 2 grid, then the series palette (colour-blind safe,
 * after Okabe and Ito, with black and grey at the end). */
static const unsigned char palette[][3] = {
    {255, 255, 255}, {0, 0, 0},      {215, 215, 215}, {0, 114, 178},  {213, 94, 0},
    {0, 158, 115},   {204, 121, 167}, {230, 159, 0},  {86, 180, 233}, {120, 80, 20},
    {90, 90, 90},    {0, 0, 0}};
#define PALETTE_FIRST 3
#define PALETTE_COUNT ((int)(sizeof palette / sizeof palette[0]))

/* Text size over PLplot's default: large enough to read when a phone shrinks the figure to
 * its width. */
#define TEXT_SCALE 1.3

/* Above this many points a line is drawn as its min/max envelope per column: the same picture,
 * a smaller SVG. */
#define ENVELOPE_POINTS 4000
#define ENVELOPE_COLUMNS 1500

/* Copy text with PLplot's escape character '#' doubled. */
static char *quote(const char *text) {
  size_t n = 0;
  for (const char *s = text; *s; s++) n += *s == '#' ? 2 : 1;
  char *q = malloc(n + 1);
  if (!q) return NULL;
  char *d = q;
  for (const char *s = text; *s; s++) {
    *d++ = *s;
    if (*s == '#') *d++ = '#';
  }
  *d = '\0';
  return q;
}

int lhd_plot_create(const char *title, const char *x_label, const char *y_label, lhd_plot **out) {
  if (!out) return LHD_EINVAL;
  *out = NULL;
  if (!title || !x_label || !y_label) return LHD_EINVAL;
  lhd_plot *p = calloc(1, sizeof *p);
  if (!p) return LHD_ENOMEM;
  p->title = quote(title);
  p->x_label = quote(x_label);
  p->y_label = quote(y_label);
  p->next_colour = PALETTE_FIRST;
  if (!p->title || !p->x_label || !p->y_label) {
    lhd_plot_free(p);
    return LHD_ENOMEM;
  }
  *out = p;
  return LHD_OK;
}

void lhd_plot_free(lhd_plot *plot) {
  if (!plot) return;
  for (size_t i = 0; i < plot->n_series; i++) {
    series *s = &plot->series[i];
    free(s->label);
    free(s->x);
    free(s->y);
    free(s->lo);
    free(s->hi);
  }
  free(plot->series);
  for (size_t i = 0; i < plot->n_categories; i++) free(plot->categories[i]);
  free(plot->categories);
  free(plot->title);
  free(plot->x_label);
  free(plot->y_label);
  free(plot);
}

void lhd_plot_log_axes(lhd_plot *plot, int log_x, int log_y) {
  if (!plot) return;
  plot->log_x = log_x != 0;
  plot->log_y = log_y != 0;
}

static double *copy_values(const double *v, size_t n) {
  double *c = malloc((n ? n : 1) * sizeof *c);
  if (c && n) memcpy(c, v, n * sizeof *c);
  return c;
}

/* Append a series with copies of the arrays given (NULL arrays stay NULL). */
static int add(lhd_plot *p, enum kind kind, const char *label, const double *x, const double *y,
               const double *lo, const double *hi, size_t n, series **out) {
  if (p->n_series == p->cap_series) {
    size_t cap = p->cap_series ? 2 * p->cap_series : 8;
    series *grown = realloc(p->series, cap * sizeof *grown);
    if (!grown) return LHD_ENOMEM;
    p->series = grown;
    p->cap_series = cap;
  }
  series s = {.kind = kind, .n = n};
  int failed = 0;
  if (label && !(s.label = quote(label))) failed = 1;
  if (x && !(s.x = copy_values(x, n))) failed = 1;
  if (y && !(s.y = copy_values(y, n))) failed = 1;
  if (lo && !(s.lo = copy_values(lo, n))) failed = 1;
  if (hi && !(s.hi = copy_values(hi, n))) failed = 1;
  if (failed) {
    free(s.label);
    free(s.x);
    free(s.y);
    free(s.lo);
    free(s.hi);
    return LHD_ENOMEM;
  }
  s.colour = p->next_colour;
  p->next_colour = p->next_colour + 1 < PALETTE_COUNT ? p->next_colour + 1 : PALETTE_FIRST;
  p->series[p->n_series] = s;
  *out = &p->series[p->n_series++];
  return LHD_OK;
}

void lhd_plot_reuse_colour(lhd_plot *plot) {
  if (!plot || !plot->n_series) return;
  plot->next_colour = plot->series[plot->n_series - 1].colour;
}

int lhd_plot_line(lhd_plot *plot, const char *label, const double *x, const double *y, size_t n,
                  int dashed) {
  if (!plot || !x || !y || plot->n_categories) return LHD_EINVAL;
  series *s;
  int status = add(plot, KIND_LINE, label, x, y, NULL, NULL, n, &s);
  if (!status) s->dashed = dashed != 0;
  return status;
}

int lhd_plot_points(lhd_plot *plot, const char *label, const double *x, const double *y, size_t n,
                    enum lhd_plot_marker marker, int joined) {
  if (!plot || !x || !y || plot->n_categories) return LHD_EINVAL;
  series *s;
  int status = add(plot, KIND_POINTS, label, x, y, NULL, NULL, n, &s);
  if (!status) {
    s->marker = marker;
    s->joined = joined != 0;
  }
  return status;
}

static int reference(lhd_plot *plot, enum kind kind, const char *label, double v) {
  if (!plot || !isfinite(v)) return LHD_EINVAL;
  series *s;
  int status = add(plot, kind, label, &v, &v, NULL, NULL, 1, &s);
  if (!status) s->dashed = 1;
  return status;
}

int lhd_plot_hline(lhd_plot *plot, const char *label, double y) {
  return reference(plot, KIND_HLINE, label, y);
}

int lhd_plot_vline(lhd_plot *plot, const char *label, double x) {
  if (plot && plot->n_categories) return LHD_EINVAL;
  return reference(plot, KIND_VLINE, label, x);
}

int lhd_plot_categories(lhd_plot *plot, const char *const *names, size_t n) {
  if (!plot || !names || !n || plot->n_categories || plot->n_series) return LHD_EINVAL;
  plot->categories = calloc(n, sizeof *plot->categories);
  if (!plot->categories) return LHD_ENOMEM;
  plot->n_categories = n;
  for (size_t i = 0; i < n; i++)
    if (!names[i] || !(plot->categories[i] = quote(names[i]))) return names[i] ? LHD_ENOMEM
                                                                               : LHD_EINVAL;
  return LHD_OK;
}

int lhd_plot_bars(lhd_plot *plot, const char *label, const double *value, const double *lo,
                  const double *hi, size_t n) {
  if (!plot || !value || !plot->n_categories || n != plot->n_categories || (!lo) != (!hi))
    return LHD_EINVAL;
  series *s;
  int status = add(plot, KIND_BARS, label, NULL, value, lo, hi, n, &s);
  if (!status) plot->bar_groups++;
  return status;
}

/* ---- drawing -------------------------------------------------------------------------------- */

/* A value on the axis's scale, or NaN when it cannot be shown. */
static double scaled(double v, int log_axis) {
  if (!isfinite(v)) return NAN;
  if (!log_axis) return v;
  return v > 0 ? log10(v) : NAN;
}

typedef struct {
  double lo, hi;
} range;

/* Most decades a log y axis spans (below that a PSD is of no interest). */
#define LOG_DECADES_MAX 7.0

static void widen(range *r, double v) {
  if (!isfinite(v)) return;
  if (v < r->lo) r->lo = v;
  if (v > r->hi) r->hi = v;
}

/* The axis ranges on the plotted scale; 0 when some finite point exists. */
static int data_ranges(const lhd_plot *p, range *rx, range *ry) {
  *rx = (range){INFINITY, -INFINITY};
  *ry = (range){INFINITY, -INFINITY};
  for (size_t i = 0; i < p->n_series; i++) {
    const series *s = &p->series[i];
    for (size_t k = 0; k < s->n; k++) {
      switch (s->kind) {
      case KIND_LINE:
      case KIND_POINTS: {
        double x = scaled(s->x[k], p->log_x), y = scaled(s->y[k], p->log_y);
        if (isfinite(x) && isfinite(y)) {
          widen(rx, x);
          widen(ry, y);
        }
        break;
      }
      case KIND_HLINE: widen(ry, scaled(s->y[0], p->log_y)); break;
      case KIND_VLINE: widen(rx, scaled(s->x[0], p->log_x)); break;
      case KIND_BARS:
        widen(ry, scaled(s->y[k], p->log_y));
        if (s->lo) {
          widen(ry, scaled(s->lo[k], p->log_y));
          widen(ry, scaled(s->hi[k], p->log_y));
        }
        break;
      }
    }
  }
  if (p->n_categories) {
    *rx = (range){-0.5, (double)p->n_categories - 0.5};
    if (!p->log_y) widen(ry, 0.0); /* bars stand on zero */
  }
  if (!(rx->lo <= rx->hi) || !(ry->lo <= ry->hi)) return -1;
  /* a spectrum's interesting part: the top LOG_DECADES_MAX decades */
  if (p->log_y && ry->hi - ry->lo > LOG_DECADES_MAX) ry->lo = ry->hi - LOG_DECADES_MAX;
  range *axes[2] = {rx, ry};
  for (int a = 0; a < 2; a++) {
    range *r = axes[a];
    if (a == 0 && p->n_categories) continue;
    double span = r->hi - r->lo;
    if (span <= 0) span = r->lo != 0 ? fabs(r->lo) * 0.1 : 1.0;
    int on_log = a == 0 ? p->log_x : p->log_y;
    /* a little air around the data; none below a bar chart's zero line */
    double pad = on_log ? 0.03 * span : 0.05 * span;
    if (!(a == 1 && p->n_categories && !p->log_y && r->lo == 0)) r->lo -= pad;
    r->hi += a == 1 ? 2 * pad : pad;
  }
  return 0;
}

/* A line's points on the plotted scale, split at missing values. Long lines become their
 * min/max envelope per column. */
static void draw_line(const lhd_plot *p, const series *s, const range *rx) {
  size_t n = s->n;
  PLFLT *x = malloc((n ? n : 1) * sizeof *x), *y = malloc((n ? n : 1) * sizeof *y);
  if (!x || !y) {
    free(x);
    free(y);
    return;
  }
  size_t m = 0;
  if (n > ENVELOPE_POINTS && rx->hi > rx->lo) {
    /* x is a time axis here: bucket by x, keep each bucket's min and max in time order */
    double width = (rx->hi - rx->lo) / ENVELOPE_COLUMNS;
    size_t k = 0;
    while (k < n) {
      double xk = scaled(s->x[k], p->log_x);
      if (!isfinite(xk)) {
        k++;
        continue;
      }
      double column = floor((xk - rx->lo) / width);
      size_t first = k, imin = k, imax = k;
      double vmin = INFINITY, vmax = -INFINITY;
      for (; k < n; k++) {
        double xi = scaled(s->x[k], p->log_x), yi = scaled(s->y[k], p->log_y);
        if (!isfinite(xi) || floor((xi - rx->lo) / width) != column) break;
        if (yi < vmin) vmin = yi, imin = k;
        if (yi > vmax) vmax = yi, imax = k;
      }
      if (k == first) k++;
      if (!isfinite(vmin)) continue;
      size_t a = imin < imax ? imin : imax, b = imin < imax ? imax : imin;
      x[m] = scaled(s->x[a], p->log_x);
      y[m++] = scaled(s->y[a], p->log_y);
      if (b != a) {
        x[m] = scaled(s->x[b], p->log_x);
        y[m++] = scaled(s->y[b], p->log_y);
      }
    }
    if (m > 1) plline((PLINT)m, x, y);
  } else {
    for (size_t k = 0; k <= n; k++) {
      double xk = k < n ? scaled(s->x[k], p->log_x) : NAN;
      double yk = k < n ? scaled(s->y[k], p->log_y) : NAN;
      if (isfinite(xk) && isfinite(yk)) {
        x[m] = xk;
        y[m++] = yk;
        continue;
      }
      if (m > 1) plline((PLINT)m, x, y);
      m = 0;
    }
  }
  free(x);
  free(y);
}

static const char *marker_glyph(enum lhd_plot_marker marker) {
  switch (marker) {
  case LHD_PLOT_SQUARE: return "■";
  case LHD_PLOT_DIAMOND: return "◆";
  case LHD_PLOT_CROSS: return "×";
  case LHD_PLOT_TRIANGLE: return "▲";
  case LHD_PLOT_DOT: break;
  }
  return "●";
}

static void draw_points(const lhd_plot *p, const series *s) {
  /* a single marked design stands out; many points stay small enough to show a line */
  plschr(0.0, s->n == 1 ? 1.7 * TEXT_SCALE : 0.75 * TEXT_SCALE);
  for (size_t k = 0; k < s->n; k++) {
    PLFLT x = scaled(s->x[k], p->log_x), y = scaled(s->y[k], p->log_y);
    if (isfinite(x) && isfinite(y)) plstring(1, &x, &y, marker_glyph(s->marker));
  }
  plschr(0.0, TEXT_SCALE);
}

static void draw_bars(const lhd_plot *p, const series *s, int group, const range *ry) {
  double group_width = 0.8, width = group_width / p->bar_groups;
  double base = p->log_y ? ry->lo : 0.0;
  for (size_t k = 0; k < s->n; k++) {
    double v = scaled(s->y[k], p->log_y);
    double left = (double)k - group_width / 2 + group * width;
    if (isfinite(v)) {
      PLFLT bx[4] = {left + 0.06 * width, left + 0.94 * width, left + 0.94 * width,
                     left + 0.06 * width};
      PLFLT by[4] = {base, base, v, v};
      plcol0(s->colour);
      plfill(4, bx, by);
    }
    if (s->lo) {
      PLFLT cx = left + width / 2, lo = scaled(s->lo[k], p->log_y),
            hi = scaled(s->hi[k], p->log_y);
      if (isfinite(lo) && isfinite(hi)) {
        plcol0(1);
        plerry(1, &cx, &lo, &hi);
      }
    }
  }
}

/* Lines of a category label, at most `width` characters each where the name allows: broken
 * after ", ", a space or '_', so that long names stack under their bars. */
static int label_lines(const char *name, size_t width, char lines[][96], int max_lines) {
  int count = 0;
  const char *s = name;
  while (*s && count < max_lines) {
    size_t len = strlen(s), cut = len;
    if (len > width && count + 1 < max_lines) {
      /* the last break point within width, else the first one after it */
      size_t best = 0;
      for (size_t i = 1; i < len; i++) {
        int brk = s[i - 1] == ' ' || s[i - 1] == '_' || s[i - 1] == ',';
        if (!brk) continue;
        if (i > width) break;
        best = i;
      }
      cut = best ? best : width; /* no break point within width: cut the word */
      while (cut < len && (s[cut] == '_' || s[cut] == ' ' || s[cut] == ',')) cut++;
    }
    if (cut > 95) cut = 95;
    memcpy(lines[count], s, cut);
    size_t end = cut;
    while (end > 0 && (lines[count][end - 1] == ' ' || lines[count][end - 1] == ',')) end--;
    lines[count][end] = '\0';
    count++;
    s += cut;
    while (*s == ' ') s++;
  }
  return count;
}

#define LABEL_LINES_MAX 5

/* Size of the category labels: smaller when many share the axis. */
static double label_scale(const lhd_plot *p) { return p->n_categories > 6 ? 0.65 : 0.85; }

/* Characters a category label may take per line: its share of the plot's width over the width
 * of a character (about 0.75 of its height) at the labels' size. Call while drawing. */
static size_t label_width(const lhd_plot *p) {
  PLFLT default_mm, char_mm, x0, x1, y0, y1;
  plgchr(&default_mm, &char_mm); /* char_mm depends on the current size: not used */
  plgspa(&x0, &x1, &y0, &y1);
  double share = (x1 - x0) * 0.84 / (double)(p->n_categories ? p->n_categories : 1);
  double w = share / (0.75 * default_mm * TEXT_SCALE * label_scale(p));
  return w < 4 ? 4 : (size_t)w;
}

static int category_rows(const lhd_plot *p) {
  int rows = 0;
  char lines[LABEL_LINES_MAX][96];
  for (size_t i = 0; i < p->n_categories; i++) {
    int r = label_lines(p->categories[i], label_width(p), lines, LABEL_LINES_MAX);
    if (r > rows) rows = r;
  }
  return rows;
}

static size_t legend_entries(const lhd_plot *p) {
  size_t n = 0;
  for (size_t i = 0; i < p->n_series; i++) n += p->series[i].label != NULL;
  return n;
}

/* Columns of the legend (fewer for long labels) and its rows. */
static int legend_layout(const lhd_plot *p, PLINT *columns) {
  size_t entries = legend_entries(p), longest = 0;
  for (size_t i = 0; i < p->n_series; i++)
    if (p->series[i].label && strlen(p->series[i].label) > longest)
      longest = strlen(p->series[i].label);
  *columns = longest > 34 ? 1 : longest > 16 || entries < 3 ? 2 : 3;
  if ((size_t)*columns > entries) *columns = (PLINT)(entries ? entries : 1);
  return entries ? (int)((entries + (size_t)*columns - 1) / (size_t)*columns) : 0;
}

static void draw_legend(const lhd_plot *p, PLINT columns, double below) {
  size_t n = legend_entries(p);
  if (!n) return;
  PLINT *opt = calloc(n, sizeof *opt), *colours = calloc(n, sizeof *colours),
        *text_colours = calloc(n, sizeof *text_colours),
        *styles = calloc(n, sizeof *styles), *patterns = calloc(n, sizeof *patterns),
        *numbers = calloc(n, sizeof *numbers);
  PLFLT *widths = calloc(n, sizeof *widths), *scales = calloc(n, sizeof *scales),
        *box_scales = calloc(n, sizeof *box_scales), *box_widths = calloc(n, sizeof *box_widths);
  const char **texts = calloc(n, sizeof *texts), **symbols = calloc(n, sizeof *symbols);
  if (opt && colours && text_colours && styles && patterns && numbers && widths && scales &&
      box_scales && box_widths && texts && symbols) {
    size_t e = 0;
    for (size_t i = 0; i < p->n_series; i++) {
      const series *s = &p->series[i];
      if (!s->label) continue;
      texts[e] = s->label;
      colours[e] = s->colour;
      text_colours[e] = 1;
      styles[e] = s->dashed ? 2 : 1;
      widths[e] = 2.0;
      scales[e] = 1.0;
      box_scales[e] = 0.8;
      box_widths[e] = 1.0;
      numbers[e] = 1;
      symbols[e] = "";
      switch (s->kind) {
      case KIND_BARS: opt[e] = PL_LEGEND_COLOR_BOX; break;
      case KIND_POINTS:
        opt[e] = PL_LEGEND_SYMBOL | (s->joined ? PL_LEGEND_LINE : 0);
        symbols[e] = marker_glyph(s->marker);
        break;
      default: opt[e] = PL_LEGEND_LINE; break;
      }
      e++;
    }
    PLINT rows = (PLINT)((n + (size_t)columns - 1) / (size_t)columns);
    PLFLT w, h;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND, PL_POSITION_BOTTOM | PL_POSITION_OUTSIDE, 0.0, below,
             0.07, 0, 1, 1, rows, columns, (PLINT)n, opt, 0.8, 1.0, 1.5, 0.0, text_colours, texts,
             colours, patterns, box_scales, box_widths, colours, styles, widths, colours, scales,
             numbers, symbols);
  }
  free(opt);
  free(colours);
  free(text_colours);
  free(styles);
  free(patterns);
  free(numbers);
  free(widths);
  free(scales);
  free(box_scales);
  free(box_widths);
  free(texts);
  free(symbols);
}

/* Draw onto the current, initialised stream. */
static void draw(const lhd_plot *p, const range *rx, const range *ry) {
  size_t entries = legend_entries(p);
  PLINT columns;
  int legend_rows = legend_layout(p, &columns);
  /* bottom margin in character heights: tick labels (or category names), the x label, the
   * legend; one character height as a fraction of the page height */
  PLFLT default_mm, char_mm, x0, x1, y0, y1;
  pladv(0); /* the page's size is known from here on */
  int cat_rows = p->n_categories ? category_rows(p) : 0;
  plschr(0.0, TEXT_SCALE);
  plgchr(&default_mm, &char_mm);
  plgspa(&x0, &x1, &y0, &y1);
  double line = y1 > y0 ? char_mm / (y1 - y0) : 0.03;
  double bottom_lines =
      (p->n_categories ? (1.5 + 1.1 * (cat_rows - 1)) * label_scale(p) + 0.4 : 2.0) + 1.8 +
                        legend_rows * 1.75 +
                        (entries ? 0.8 : 0);
  double bottom = 0.04 + bottom_lines * line;
  if (bottom > 0.55) bottom = 0.55;
  plvpor(0.13, 0.97, bottom, 0.88);
  plwind(rx->lo, rx->hi, ry->lo, ry->hi);
  const char *yopt = p->log_y ? "bcnstvl" : "bcnstvf";
  const char *xopt = p->n_categories ? "bc" : p->log_x ? "bcnstl" : "bcnstf";
  plcol0(2);
  plwidth(1.0);
  pllsty(1);
  plbox(p->n_categories ? "" : p->log_x ? "gl" : "g", 0, 0, p->log_y ? "gl" : "g", 0, 0);
  plwidth(2.0);
  int group = 0;
  for (size_t i = 0; i < p->n_series; i++) {
    const series *s = &p->series[i];
    plcol0(s->colour);
    pllsty(s->dashed ? 2 : 1);
    switch (s->kind) {
    case KIND_LINE: draw_line(p, s, rx); break;
    case KIND_POINTS:
      if (s->joined) draw_line(p, s, rx);
      draw_points(p, s);
      break;
    case KIND_HLINE: {
      PLFLT y = scaled(s->y[0], p->log_y);
      if (isfinite(y)) pljoin(rx->lo, y, rx->hi, y);
      break;
    }
    case KIND_VLINE: {
      PLFLT x = scaled(s->x[0], p->log_x);
      if (isfinite(x)) pljoin(x, ry->lo, x, ry->hi);
      break;
    }
    case KIND_BARS: draw_bars(p, s, group++, ry); break;
    }
  }
  pllsty(1);
  plwidth(1.0);
  plcol0(1);
  plbox(xopt, 0, 0, yopt, 0, 0);
  double label_disp = 3.0;
  if (p->n_categories) {
    char lines[LABEL_LINES_MAX][96];
    double scale = label_scale(p);
    plschr(0.0, scale * TEXT_SCALE);
    for (size_t i = 0; i < p->n_categories; i++) {
      int r = label_lines(p->categories[i], label_width(p), lines, LABEL_LINES_MAX);
      PLFLT pos = ((double)i + 0.5) / (double)p->n_categories;
      for (int k = 0; k < r; k++) plmtex("b", 1.5 + 1.1 * k, pos, 0.5, lines[k]);
    }
    plschr(0.0, TEXT_SCALE);
    label_disp = (1.5 + 1.1 * (cat_rows - 1)) * scale + 1.6;
  }
  plmtex("b", label_disp, 0.5, 0.5, p->x_label);
  plmtex("l", 5.0, 0.5, 0.5, p->y_label);
  plschr(0.0, 1.1 * TEXT_SCALE);
  plmtex("t", 1.6, 0.5, 0.5, p->title);
  plschr(0.0, TEXT_SCALE);
  /* the legend's offset below the viewport, in normalized viewport units */
  double below = (label_disp + 1.6) * line / (0.88 - bottom);
  draw_legend(p, columns, below);
}

/* PLplot leaves the process when it cannot open its output file: make sure it can. */
static int writable(const char *path) {
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fclose(f);
  return 1;
}

static int render(const lhd_plot *p, const char *device, const char *path, int width,
                  int height, const range *rx, const range *ry) {
  if (!writable(path)) return LHD_EIO;
  PLINT stream;
  plmkstrm(&stream);
  plsdev(device);
  plsfnam(path);
  plspage(0.0, 0.0, width, height, 0, 0);
  PLINT r[PALETTE_COUNT], g[PALETTE_COUNT], b[PALETTE_COUNT];
  for (int i = 0; i < PALETTE_COUNT; i++) {
    r[i] = palette[i][0];
    g[i] = palette[i][1];
    b[i] = palette[i][2];
  }
  plscmap0(r, g, b, PALETTE_COUNT);
  plinit();
  plfont(1);
  draw(p, rx, ry);
  plend1();
  return LHD_OK;
}

int lhd_plot_write(const lhd_plot *plot, const char *png_path, const char *svg_path, int width,
                   int height) {
  if (!plot || (!png_path && !svg_path) || width < 100 || height < 100) return LHD_EINVAL;
  range rx, ry;
  if (data_ranges(plot, &rx, &ry)) return LHD_EINVAL;
  /* a long legend gets its own room below the plot rather than squeezing it */
  PLINT columns;
  int rows = legend_layout(plot, &columns);
  if (rows > 3) height += (rows - 3) * height / 14;
  int status = LHD_OK;
  if (png_path) status = render(plot, "pngcairo", png_path, width, height, &rx, &ry);
  if (!status && svg_path) status = render(plot, "svgcairo", svg_path, width, height, &rx, &ry);
  return status;
}
