/* lhd_plot.h - figures of a run's report: line, scatter and grouped-bar charts with a title,
 * axis labels (give the unit in the label: "frequency, Hz"), optional log axes, horizontal and
 * vertical reference lines and a legend, written as PNG and SVG. PLplot (cairo driver) draws
 * them; nothing of PLplot shows through this header.
 *
 * A figure collects its series first and is drawn at lhd_plot_write, so the axis ranges cover
 * every series and reference line. Non-finite values are skipped (a line is broken there; on a
 * log axis so are values <= 0). Series are coloured in the order added from one palette, so a
 * label keeps its colour across figures built the same way. Labels are plain UTF-8 text
 * ("m/s²" is fine); PLplot's escape character is quoted here.
 *
 * Not thread-safe (PLplot keeps global state): draw figures from one thread.
 */
#ifndef LHD_PLOT_H
#define LHD_PLOT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct lhd_plot lhd_plot;

enum lhd_plot_marker {
  LHD_PLOT_DOT,     /* filled circle */
  LHD_PLOT_SQUARE,  /* filled square */
  LHD_PLOT_DIAMOND, /* filled diamond */
  LHD_PLOT_CROSS,   /* x */
  LHD_PLOT_TRIANGLE /* filled triangle */
};

/* A new empty figure. Errors: LHD_EINVAL (NULL text), LHD_ENOMEM. */
int lhd_plot_create(const char *title, const char *x_label, const char *y_label, lhd_plot **out);

/* Free; NULL is a no-op. */
void lhd_plot_free(lhd_plot *plot);

/* Logarithmic x and/or y axis (decades labelled). */
void lhd_plot_log_axes(lhd_plot *plot, int log_x, int log_y);

/* The next series takes the colour of the one added last (a weighted curve beside its
 * unweighted one); no-op on an empty figure. */
void lhd_plot_reuse_colour(lhd_plot *plot);

/* A line through n points (x increasing or not); dashed when `dashed`. label may be NULL (no
 * legend entry). Errors: LHD_EINVAL, LHD_ENOMEM. */
int lhd_plot_line(lhd_plot *plot, const char *label, const double *x, const double *y, size_t n,
                  int dashed);

/* n markers; with a line joining them when `joined`. Errors: LHD_EINVAL, LHD_ENOMEM. */
int lhd_plot_points(lhd_plot *plot, const char *label, const double *x, const double *y, size_t n,
                    enum lhd_plot_marker marker, int joined);

/* A horizontal (y = value) or vertical (x = value) dashed reference line across the plot,
 * labelled at its end. Errors: LHD_EINVAL (non-finite), LHD_ENOMEM. */
int lhd_plot_hline(lhd_plot *plot, const char *label, double y);
int lhd_plot_vline(lhd_plot *plot, const char *label, double x);

/* Turn the figure into a bar chart over n named categories on the x axis (call once, before
 * lhd_plot_bars). Errors: LHD_EINVAL, LHD_ENOMEM. */
int lhd_plot_categories(lhd_plot *plot, const char *const *names, size_t n);

/* One group member per category: value[i] is the bar of category i; lo and hi (both NULL or
 * both given) draw an interval over each bar. Groups of several lhd_plot_bars calls stand side
 * by side. n must equal the number of categories. Errors: LHD_EINVAL, LHD_ENOMEM. */
int lhd_plot_bars(lhd_plot *plot, const char *label, const double *value, const double *lo,
                  const double *hi, size_t n);

/* Draw the figure to png_path and svg_path (either may be NULL), width x height pixels for
 * the PNG. Errors: LHD_EINVAL (NULL plot, both paths NULL, nothing drawable: no finite point),
 * LHD_EIO (the file cannot be written). */
int lhd_plot_write(const lhd_plot *plot, const char *png_path, const char *svg_path, int width,
                   int height);

#ifdef __cplusplus
}
#endif

#endif
