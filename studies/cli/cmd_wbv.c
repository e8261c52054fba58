/* lhdopt wbv - ISO 2631-1 / EU 2002/44/EC and ISO 2631-5 evaluation of measured tri-axial
 * seat-pan accelerometer logs (seated operator, health), one log or the day's tasks, streamed:
 * memory does not grow with the logs (except with --bands, whose periodogram needs the whole
 * record). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_accel_csv.h"
#include "lhd_error.h"
#include "lhd_atomic_file.h"
#include "lhd_iso2631_5.h"
#include "lhd_json.h"
#include "lhd_octave_bands.h"
#include "lhd_output_dir.h"
#include "lhd_table.h"
#include "lhd_wbv.h"
#include "lhd_wbv_json.h"
#include "lhd_weighting.h"

static const char usage_text[] =
    "usage: lhdopt wbv ACCEL.csv[:HOURS] ... [--hours H] [--tasks TASKS.yaml]\n"
    "                  [--format table|json] [--rate HZ] [--unit m/s2|g]\n"
    "                  [--gaps interpolate|split] [--caution-lower A] [--caution-upper A]\n"
    "                  [--sex male|female] [--start-age Y] [--years N] [--days-per-year D]\n"
    "                  [--bands] [--band-limits LO,HI] [--out DIR] [--report]\n\n"
    "ISO 2631-1:1997 evaluation of tri-axial seat-pan accelerometer logs, seated, health:\n"
    "x and y weighted with Wd (k = 1.4), z with Wk (k = 1). Per log: r.m.s., weighted r.m.s.,\n"
    "peak, crest factor, VDV, MTVV (maximum 1 s linear running r.m.s.) and the ratios that tell\n"
    "whether the basic method suffices (CF <= 9, MTVV/aw <= 1.5, VDV/(aw T^1/4) <= 1.75).\n"
    "Each log is one task of the day with its daily hours (FILE:HOURS, a task file, or --hours\n"
    "for the logs without): the partial A(8) and VDV(8) of every task and the day's A(8) =\n"
    "sqrt(sum A8_i^2) and VDV(8) = (sum VDV_i^4)^1/4 of the highest axis, the EU 2002/44/EC\n"
    "verdict (action 0.5 / limit 1.15 m/s^2, VDV 9.1 / 21 m/s^1.75) with the exposure hours to\n"
    "reach each value, the ISO 2631-1 Annex B caution zone and, per log, the Annex C comfort\n"
    "class of the comfort vector sum (k = 1, 1, 1). ISO 2631-5:2018 (multiple shocks, z): the\n"
    "spinal dose Dz of every log, the daily dose Dzd, the daily compressive stress Sd, R and\n"
    "the probability of lumbar injury (Annex C) for the person given.\n\n"
    "ACCEL.csv has a header naming t (s) and ax, ay, az in any order (other columns are\n"
    "ignored), separated by ',', ';' or tabs; a name may carry its unit (az_m_per_s2, az_g);\n"
    "t must increase in even steps (within 1 %). The rate must be at least 250 Hz.\n\n"
    "  ACCEL.csv:HOURS    a log and the daily hours of its task (0 < HOURS <= 24)\n"
    "  --hours H          daily hours of every log given without them; a log without hours\n"
    "                     is an error (they no longer default to the log's length)\n"
    "  --tasks FILE       task file (YAML: tasks: [{log: A.csv, hours: 2.5}, ...]; logs\n"
    "                     relative to its folder), beside or instead of logs on the line\n"
    "  --format F         table (default) or json\n"
    "  --rate HZ          sample rate; a t column is then not needed (and ignored)\n"
    "  --unit U           unit of the columns named without one: m/s2 (default) or g\n"
    "  --gaps G           a missing sample (an empty cell, a time step of several steps) is\n"
    "                     an error unless G is interpolate (filled in linearly) or split (the\n"
    "                     log is cut there and its pieces evaluated as one record); the count\n"
    "                     of gaps and missing samples is reported\n"
    "  --caution-lower A  caution zone lower bound at 8 h, m/s^2 (default 0.45)\n"
    "  --caution-upper A  caution zone upper bound at 8 h, m/s^2 (default 0.90)\n"
    "  --sex S, --start-age Y, --years N, --days-per-year D\n"
    "                     ISO 2631-5 Annex C person: sex, age at the start of the exposure,\n"
    "                     years of exposure, exposure days a year (default male, 20, 40, 240)\n"
    "  --bands            one-third-octave band r.m.s. per axis, unweighted and weighted\n"
    "                     (IEC 61260 base-10 bands, Hann periodogram of the whole log; one log\n"
    "                     only): printed (or under \"bands\" in json) and written to\n"
    "                     DIR/bands.csv; a band the log is too short or too slowly sampled for\n"
    "                     is an error\n"
    "  --band-limits LO,HI  nominal range of the bands, Hz (default 0.5,80)\n"
    "  --out DIR          folder of bands.csv (default out/<log name>-bands), replaced whole\n"
    "  --report           with --bands: also write DIR/report.html and DIR/figures/ (as\n"
    "                     lhdopt report DIR)\n";

enum format { FORMAT_TABLE, FORMAT_JSON };

#define CHUNK 4096
/* Most tasks of a day. */
#define MAX_TASKS 64

typedef struct {
  const char *path;    /* the log (points into argv or into the task file's list) */
  double hours;        /* daily hours, 0: not given */
} task_arg;

typedef struct {
  task_arg tasks[MAX_TASKS];
  size_t n_tasks;
  const char *tasks_file;  /* --tasks */
  lhd_accel_task *file_tasks; /* its entries, owned */
  double hours;        /* --hours, 0: not given */
  double rate_hz;      /* 0: from t */
  lhd_accel_csv_reading reading; /* --unit, --gaps */
  enum format format;
  lhd_wbv_caution_bounds caution;
  lhd_iso2631_5_person person;
  int bands;           /* --bands given */
  double band_lo_hz, band_hi_hz;
  const char *out_dir; /* NULL: the default */
} options;

static const char *const axis_names[LHD_WBV_AXES] = {"x", "y", "z"};

static int usage_error(const char *fmt, const char *arg) {
  fputs("lhdopt: wbv: ", stderr);
  fprintf(stderr, fmt, arg);
  fputs("\nsee 'lhdopt wbv --help'\n", stderr);
  return LHD_EXIT_USAGE;
}

/* Parse a finite number > 0 (and <= max). */
static int parse_positive(const char *s, double max, double *out) {
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v) || !(v > 0.0) || v > max) return -1;
  *out = v;
  return 0;
}

/* A log argument: FILE or FILE:HOURS (the part after the last ':' when it is a number). */
static int add_task(options *o, const char *a, double hours, char **owned) {
  if (o->n_tasks == MAX_TASKS) return usage_error("more than %s logs", "64");
  const char *colon = strrchr(a, ':');
  task_arg *t = &o->tasks[o->n_tasks++];
  t->path = a;
  t->hours = hours;
  if (!owned || !colon || colon == a) return -1;
  char *end;
  double h = strtod(colon + 1, &end);
  if (end == colon + 1 || *end) return -1; /* a colon in the name, no hours */
  if (!isfinite(h) || !(h > 0.0) || h > 24.0)
    return usage_error("'%s': the hours after ':' want 0 < HOURS <= 24", a);
  size_t len = (size_t)(colon - a);
  char *p = malloc(len + 1);
  if (!p) return usage_error("%s", "out of memory");
  memcpy(p, a, len);
  p[len] = '\0';
  *owned = p;
  t->path = p;
  t->hours = h;
  return -1;
}

/* Returns -1 to continue, or an exit status. owned[] collects the allocated log names. */
static int parse_args(int argc, char **argv, options *o, char **owned) {
  memset(o, 0, sizeof *o);
  o->format = FORMAT_TABLE;
  o->band_lo_hz = 0.5;
  o->band_hi_hz = 80.0;
  o->caution = (lhd_wbv_caution_bounds){LHD_WBV_CAUTION_A8_LOWER, LHD_WBV_CAUTION_A8_UPPER,
                                        LHD_WBV_CAUTION_VDV_LOWER, LHD_WBV_CAUTION_VDV_UPPER};
  o->person = (lhd_iso2631_5_person)LHD_ISO2631_5_PERSON_DEFAULT;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      fputs(usage_text, stdout);
      return LHD_EXIT_OK;
    }
    if (!strcmp(a, "--bands")) {
      o->bands = 1;
      continue;
    }
    if (strncmp(a, "--", 2) != 0 || a[2] == '\0') {
      int st = add_task(o, a, 0.0, &owned[o->n_tasks]);
      if (st >= 0) return st;
      continue;
    }
    /* --name value or --name=value */
    static const char *const names[] = {
        "--hours",       "--format", "--rate",  "--caution-lower", "--caution-upper",
        "--band-limits", "--out",    "--tasks", "--unit",          "--gaps",
        "--sex",         "--start-age", "--years", "--days-per-year"};
    const char *value = NULL;
    int which = -1;
    for (int k = 0; k < (int)(sizeof names / sizeof names[0]); k++) {
      size_t len = strlen(names[k]);
      if (!strncmp(a, names[k], len) && (a[len] == '\0' || a[len] == '=')) {
        which = k;
        value = a[len] == '=' ? a + len + 1 : NULL;
      }
    }
    if (which < 0) return usage_error("unknown option '%s'", a);
    if (!value) {
      if (i + 1 >= argc) return usage_error("option '%s' needs a value", a);
      value = argv[++i];
    }
    switch (which) {
    case 0:
      if (parse_positive(value, 24.0, &o->hours))
        return usage_error("--hours wants a duration in hours, 0 < H <= 24, not '%s'", value);
      break;
    case 1:
      if (!strcmp(value, "table")) o->format = FORMAT_TABLE;
      else if (!strcmp(value, "json")) o->format = FORMAT_JSON;
      else return usage_error("--format wants table or json, not '%s'", value);
      break;
    case 2:
      if (parse_positive(value, 1e7, &o->rate_hz))
        return usage_error("--rate wants a sample rate in Hz > 0, not '%s'", value);
      break;
    case 3:
      if (parse_positive(value, 100.0, &o->caution.a8_lower_m_s2))
        return usage_error("--caution-lower wants an acceleration in m/s^2 > 0, not '%s'", value);
      break;
    case 4:
      if (parse_positive(value, 100.0, &o->caution.a8_upper_m_s2))
        return usage_error("--caution-upper wants an acceleration in m/s^2 > 0, not '%s'", value);
      break;
    case 5: {
      char lo[64], *comma = strchr(value, ',');
      size_t len = comma ? (size_t)(comma - value) : 0;
      if (!comma || len >= sizeof lo)
        return usage_error("--band-limits wants LO,HI in Hz, not '%s'", value);
      memcpy(lo, value, len);
      lo[len] = '\0';
      if (parse_positive(lo, 1e6, &o->band_lo_hz) ||
          parse_positive(comma + 1, 1e6, &o->band_hi_hz) || !(o->band_lo_hz <= o->band_hi_hz))
        return usage_error("--band-limits wants LO,HI in Hz, 0 < LO <= HI, not '%s'", value);
      break;
    }
    case 6:
      o->out_dir = value;
      break;
    case 7:
      if (o->tasks_file) return usage_error("%s", "--tasks given twice");
      o->tasks_file = value;
      break;
    case 8:
      if (!strcmp(value, "m/s2") || !strcmp(value, "m/s^2")) o->reading.unit = LHD_ACCEL_UNIT_M_S2;
      else if (!strcmp(value, "g")) o->reading.unit = LHD_ACCEL_UNIT_G;
      else return usage_error("--unit wants m/s2 or g, not '%s'", value);
      break;
    case 9:
      if (!strcmp(value, "interpolate")) o->reading.gaps = LHD_ACCEL_GAPS_INTERPOLATE;
      else if (!strcmp(value, "split")) o->reading.gaps = LHD_ACCEL_GAPS_SPLIT;
      else return usage_error("--gaps wants interpolate or split, not '%s'", value);
      break;
    default: {
      lhd_diag why;
      if (lhd_iso2631_5_person_option(&o->person, names[which] + 2, value, &why))
        return usage_error("%s", why.text);
      break;
    }
    }
  }
  if (!o->n_tasks && !o->tasks_file)
    return usage_error("%s", "missing input file ACCEL.csv (or --tasks FILE)");
  if (!(o->caution.a8_lower_m_s2 < o->caution.a8_upper_m_s2))
    return usage_error("%s", "--caution-lower must be below --caution-upper");
  if (!o->bands && o->out_dir) return usage_error("%s", "--out goes with --bands");
  return -1;
}

/* The task file's entries join the logs of the command line; then every log needs hours.
 * Prints its own errors; returns -1 to go on or an exit status. */
static int complete_tasks(options *o) {
  if (o->tasks_file) {
    lhd_diag diag;
    size_t n = 0;
    if (lhd_accel_tasks_load(o->tasks_file, &o->file_tasks, &n, &diag)) {
      fprintf(stderr, "lhdopt: %s\n", diag.text);
      return LHD_EXIT_FAILURE;
    }
    for (size_t i = 0; i < n; i++) {
      if (o->n_tasks == MAX_TASKS) return usage_error("more than %s logs", "64");
      o->tasks[o->n_tasks++] = (task_arg){o->file_tasks[i].log, o->file_tasks[i].hours};
    }
  }
  double total = 0.0;
  for (size_t i = 0; i < o->n_tasks; i++) {
    task_arg *t = &o->tasks[i];
    if (!(t->hours > 0.0)) t->hours = o->hours;
    if (!(t->hours > 0.0)) {
      fprintf(stderr,
              "lhdopt: wbv: %s: no daily exposure: give %s:HOURS, hours in the task file, or "
              "--hours H (the exposure is no longer taken to be the log's length)\n"
              "see 'lhdopt wbv --help'\n",
              t->path, t->path);
      return LHD_EXIT_USAGE;
    }
    total += t->hours;
  }
  if (total > 24.0 + 1e-9) {
    fprintf(stderr, "lhdopt: wbv: the tasks' hours add up to %g h, more than a day\n", total);
    return LHD_EXIT_USAGE;
  }
  if (o->bands && o->n_tasks > 1) return usage_error("%s", "--bands takes one log");
  return -1;
}

/* The evaluation of one log (one task of the day). */
typedef struct {
  const char *path;
  double hours;                 /* daily exposure of the task, h */
  size_t samples;
  double rate_hz, measured_s;
  lhd_accel_csv_gaps_seen gaps;
  lhd_wbv_axis_metrics axis[LHD_WBV_AXES];
  lhd_wbv_exposure partial;     /* A(8) and VDV(8) of this task alone */
  lhd_iso2631_5_dose dose;      /* its ISO 2631-5 z dose */
  double dzd_partial_m_s2;      /* Dzd of this task alone */
  double vector_health, vector_comfort;
  const char *comfort[6];
  size_t n_comfort;
} task_eval;

typedef struct {
  task_eval task[MAX_TASKS];
  size_t n_tasks;
  double exposure_h;            /* sum of the tasks' hours */
  lhd_wbv_exposure exposure;    /* the day */
  lhd_wbv_eu_verdict eu;
  lhd_wbv_caution_verdict caution;
  lhd_iso2631_5_dose dose_all;  /* all logs' peaks together */
  lhd_iso2631_5_risk iso;       /* the day's Dzd and Annex C */
  double *signal[LHD_WBV_AXES]; /* with --bands: the whole log per axis, m/s^2, owned */
  size_t kept, signal_cap;
  lhd_octave_band bands[LHD_OCTAVE_BANDS_MAX];
  size_t n_bands;
  double power[LHD_WBV_AXES * LHD_OCTAVE_BANDS_MAX];          /* band mean squares, (m/s^2)^2 */
  double weighted_power[LHD_WBV_AXES * LHD_OCTAVE_BANDS_MAX];
} evaluation;

/* Append n samples of each axis (buf: x, y, z blocks of CHUNK) to the kept record (--bands).
 * Returns 0 or LHD_ENOMEM. */
static int keep_samples(evaluation *ev, const double *buf, size_t n) {
  if (ev->kept + n > ev->signal_cap) {
    size_t cap = ev->signal_cap ? 2 * ev->signal_cap : 65536;
    while (cap < ev->kept + n) cap *= 2;
    for (int j = 0; j < LHD_WBV_AXES; j++) {
      double *p = realloc(ev->signal[j], cap * sizeof *p);
      if (!p) return LHD_ENOMEM;
      ev->signal[j] = p;
    }
    ev->signal_cap = cap;
  }
  for (int j = 0; j < LHD_WBV_AXES; j++)
    memcpy(ev->signal[j] + ev->kept, buf + (size_t)j * CHUNK, n * sizeof *buf);
  ev->kept += n;
  return LHD_OK;
}

/* The band powers of the kept record. Prints its own errors; returns an exit status. */
static int evaluate_bands(const options *o, evaluation *ev) {
  int rc = lhd_octave_bands_between(o->band_lo_hz, o->band_hi_hz, ev->bands,
                                    LHD_OCTAVE_BANDS_MAX, &ev->n_bands);
  if (rc) {
    fprintf(stderr, "lhdopt: wbv: --band-limits %g,%g: more than %d bands\n", o->band_lo_hz,
            o->band_hi_hz, LHD_OCTAVE_BANDS_MAX);
    return LHD_EXIT_USAGE;
  }
  lhd_diag diag = {0};
  for (int j = 0; j < LHD_WBV_AXES; j++) {
    rc = lhd_octave_bands_signal(ev->signal[j], ev->kept, ev->task[0].rate_hz, ev->bands,
                                 ev->n_bands, lhd_wbv_health_weighting[j],
                                 ev->power + (size_t)j * ev->n_bands,
                                 ev->weighted_power + (size_t)j * ev->n_bands, &diag);
    if (rc) {
      fprintf(stderr, "lhdopt: %s: error: --bands: %s\n", ev->task[0].path,
              lhd_diag_text(&diag, rc));
      return LHD_EXIT_FAILURE;
    }
  }
  return LHD_EXIT_OK;
}

/* The per-axis evaluators of one piece of a log. */
typedef struct {
  lhd_wbv_axis *axis[LHD_WBV_AXES];
} piece;

static void piece_free(piece *p) {
  for (int j = 0; j < LHD_WBV_AXES; j++) lhd_wbv_axis_destroy(p->axis[j]);
  memset(p, 0, sizeof *p);
}

static int piece_start(piece *p, double rate_hz) {
  for (int j = 0; j < LHD_WBV_AXES; j++) {
    lhd_wbv_axis_config cfg = {(enum lhd_weighting)lhd_wbv_health_weighting[j], true, rate_hz,
                               1.0};
    int rc = lhd_wbv_axis_create(&cfg, &p->axis[j]);
    if (rc) return rc;
  }
  return LHD_OK;
}

/* Close a piece: its metrics join parts (grown as needed). Returns 0 or LHD_ENOMEM. */
static int piece_end(piece *p, lhd_wbv_axis_metrics **parts, size_t *n_parts, size_t *cap) {
  if (*n_parts == *cap) {
    size_t c = *cap ? 2 * *cap : 4;
    lhd_wbv_axis_metrics *g = realloc(*parts, c * LHD_WBV_AXES * sizeof *g);
    if (!g) return LHD_ENOMEM;
    *parts = g;
    *cap = c;
  }
  for (int j = 0; j < LHD_WBV_AXES; j++)
    lhd_wbv_axis_metrics_get(p->axis[j], &(*parts)[*n_parts * LHD_WBV_AXES + (size_t)j]);
  (*n_parts)++;
  piece_free(p);
  return LHD_OK;
}

/* Stream one log through the three axes and the ISO 2631-5 dose. Prints its own errors;
 * returns an exit status. */
static int evaluate_log(const options *o, evaluation *ev, task_eval *te) {
  double min_rate = 0.0;
  for (int j = 0; j < LHD_WBV_AXES; j++)
    if (lhd_weighting_min_rate((enum lhd_weighting)lhd_wbv_health_weighting[j]) > min_rate)
      min_rate = lhd_weighting_min_rate((enum lhd_weighting)lhd_wbv_health_weighting[j]);
  lhd_accel_csv_options ropt = {o->rate_hz, min_rate};
  lhd_diag diag;
  lhd_accel_csv *reader = NULL;
  piece pc = {{NULL, NULL, NULL}};
  lhd_wbv_axis_metrics *parts = NULL; /* [n_parts][axis] of the finished pieces */
  size_t n_parts = 0, parts_cap = 0, segment = 0;
  lhd_iso2631_5_z *dose = NULL;
  double *buf = NULL;
  int status = LHD_EXIT_FAILURE, rc;
  const char *path = te->path;
  if ((rc = lhd_accel_csv_open_with(path, &ropt, &o->reading, &reader, &diag)) != LHD_OK) {
    fprintf(stderr, "lhdopt: %s\n", diag.text);
    goto done;
  }
  te->rate_hz = lhd_accel_csv_rate(reader);
  if ((rc = piece_start(&pc, te->rate_hz)) != LHD_OK ||
      (rc = lhd_iso2631_5_z_create(te->rate_hz, true, &dose)) != LHD_OK) {
    fprintf(stderr, "lhdopt: wbv: %s: cannot evaluate at %g Hz: %s\n", path, te->rate_hz,
            lhd_strerror(rc));
    goto done;
  }
  buf = malloc(3 * CHUNK * sizeof *buf);
  if (!buf) {
    fputs("lhdopt: wbv: out of memory\n", stderr);
    goto done;
  }
  /* a day-long log takes a while: progress (live on a terminal after 1 s, else every 10 s) */
  cli_progress progress;
  cli_progress_start(&progress);
  progress.tty_delay_s = 1.0;
  for (;;) {
    size_t n;
    rc = lhd_accel_csv_read(reader, buf, buf + CHUNK, buf + 2 * CHUNK, CHUNK, &n, &diag);
    if (rc != LHD_OK) {
      cli_progress_end(&progress);
      fprintf(stderr, "lhdopt: %s\n", diag.text);
      goto done;
    }
    if (n == 0) break;
    if (lhd_accel_csv_segment(reader) != segment) { /* --gaps split: a new piece */
      segment = lhd_accel_csv_segment(reader);
      if ((rc = piece_end(&pc, &parts, &n_parts, &parts_cap)) ||
          (rc = piece_start(&pc, te->rate_hz))) {
        cli_progress_end(&progress);
        fprintf(stderr, "lhdopt: wbv: %s: %s\n", path, lhd_strerror(rc));
        goto done;
      }
      lhd_iso2631_5_z_restart(dose);
    }
    if (o->bands && keep_samples(ev, buf, n)) {
      cli_progress_end(&progress);
      fputs("lhdopt: wbv: out of memory (--bands keeps the whole log)\n", stderr);
      goto done;
    }
    for (int j = 0; j < LHD_WBV_AXES; j++) {
      if ((rc = lhd_wbv_axis_feed(pc.axis[j], buf + (size_t)j * CHUNK, n)) != LHD_OK) {
        cli_progress_end(&progress);
        fprintf(stderr, "lhdopt: wbv: %s: %s\n", path, lhd_strerror(rc));
        goto done;
      }
    }
    lhd_iso2631_5_z_feed(dose, buf + 2 * CHUNK, n); /* finite: the axes took the block */
    size_t rows = lhd_accel_csv_rows(reader);
    cli_progress_update(&progress, "wbv: %s: %zu samples read (%.0f s of signal), %.0f s", path,
                        rows, (double)rows / te->rate_hz, cli_progress_elapsed(&progress));
  }
  cli_progress_end(&progress);
  te->samples = lhd_accel_csv_rows(reader);
  te->measured_s = (double)te->samples / te->rate_hz;
  lhd_accel_csv_gap_info(reader, &te->gaps);
  if (te->samples == 0) {
    fprintf(stderr, "lhdopt: %s: error: no data rows\n", path);
    goto done;
  }
  if (te->measured_s < 1.0) {
    fprintf(stderr,
            "lhdopt: %s: error: log too short: %zu samples = %.4g s; MTVV needs at least 1 s\n",
            path, te->samples, te->measured_s);
    goto done;
  }
  if ((rc = piece_end(&pc, &parts, &n_parts, &parts_cap)) != LHD_OK) {
    fputs("lhdopt: wbv: out of memory\n", stderr);
    goto done;
  }
  for (int j = 0; j < LHD_WBV_AXES; j++) {
    if (n_parts == 1) {
      te->axis[j] = parts[j];
      continue;
    }
    lhd_wbv_axis_metrics axis_parts[64], *ap = axis_parts;
    if (n_parts > 64 && !(ap = malloc(n_parts * sizeof *ap))) {
      fputs("lhdopt: wbv: out of memory\n", stderr);
      goto done;
    }
    for (size_t k = 0; k < n_parts; k++) ap[k] = parts[k * LHD_WBV_AXES + (size_t)j];
    lhd_wbv_axis_metrics_combine(ap, n_parts, &te->axis[j]);
    if (ap != axis_parts) free(ap);
  }
  lhd_iso2631_5_z_dose(dose, &te->dose);
  status = LHD_EXIT_OK;
done:
  free(buf);
  free(parts);
  piece_free(&pc);
  lhd_iso2631_5_z_destroy(dose);
  lhd_accel_csv_close(reader);
  return status;
}

/* The exposure phase of a task. */
static lhd_wbv_phase task_phase(const task_eval *te) {
  lhd_wbv_phase ph;
  ph.duration_s = te->hours * 3600.0;
  ph.measured_s = te->measured_s;
  for (int j = 0; j < LHD_WBV_AXES; j++) {
    ph.aw_m_s2[j] = te->axis[j].weighted_rms_m_s2;
    ph.vdv_m_s175[j] = te->axis[j].vdv_m_s175;
  }
  return ph;
}

/* Every log, then the day. Prints its own errors; returns an exit status. */
static int evaluate(const options *o, evaluation *ev) {
  static const double k_comfort[LHD_WBV_AXES] = {LHD_WBV_K_COMFORT, LHD_WBV_K_COMFORT,
                                                 LHD_WBV_K_COMFORT};
  lhd_wbv_phase phases[MAX_TASKS];
  lhd_iso2631_5_task doses[MAX_TASKS];
  ev->n_tasks = o->n_tasks;
  int rc;
  for (size_t i = 0; i < o->n_tasks; i++) {
    task_eval *te = &ev->task[i];
    te->path = o->tasks[i].path;
    te->hours = o->tasks[i].hours;
    int st = evaluate_log(o, ev, te);
    if (st != LHD_EXIT_OK) return st;
    phases[i] = task_phase(te);
    doses[i] = (lhd_iso2631_5_task){te->dose.dz_m_s2, te->dose.duration_s, te->hours * 3600.0};
    double aw[LHD_WBV_AXES];
    for (int j = 0; j < LHD_WBV_AXES; j++) aw[j] = te->axis[j].weighted_rms_m_s2;
    te->vector_health = lhd_wbv_vector_sum(aw, lhd_wbv_health_k);
    te->vector_comfort = lhd_wbv_vector_sum(aw, k_comfort);
    te->n_comfort = lhd_wbv_comfort_classes(te->vector_comfort, te->comfort, 6);
    if ((rc = lhd_wbv_exposure_compute(&phases[i], 1, lhd_wbv_health_k, &te->partial)) ||
        (rc = lhd_iso2631_5_daily_dose(&doses[i], 1, &te->dzd_partial_m_s2))) {
      fprintf(stderr, "lhdopt: wbv: %s: %s\n", te->path, lhd_strerror(rc));
      return LHD_EXIT_FAILURE;
    }
    ev->exposure_h += te->hours;
    ev->dose_all.samples += te->dose.samples;
    ev->dose_all.duration_s += te->dose.duration_s;
    ev->dose_all.peaks += te->dose.peaks;
    ev->dose_all.sum_peak6 += te->dose.sum_peak6;
    if (te->dose.max_peak_m_s2 > ev->dose_all.max_peak_m_s2)
      ev->dose_all.max_peak_m_s2 = te->dose.max_peak_m_s2;
  }
  ev->dose_all.dz_m_s2 = LHD_ISO2631_5_DOSE_FACTOR * pow(ev->dose_all.sum_peak6, 1.0 / 6.0);
  double dzd;
  if ((rc = lhd_wbv_exposure_compute(phases, o->n_tasks, lhd_wbv_health_k, &ev->exposure)) ||
      (rc = lhd_wbv_eu_assess(&ev->exposure, NULL, &ev->eu)) ||
      (rc = lhd_wbv_caution_assess(&ev->exposure, &o->caution, &ev->caution)) ||
      (rc = lhd_iso2631_5_daily_dose(doses, o->n_tasks, &dzd))) {
    fprintf(stderr, "lhdopt: wbv: %s\n", lhd_strerror(rc));
    return LHD_EXIT_FAILURE;
  }
  if ((rc = lhd_iso2631_5_assess(dzd, &o->person, &ev->iso))) {
    fprintf(stderr,
            "lhdopt: wbv: ISO 2631-5 Annex C: %s%s\n", lhd_strerror(rc),
            rc == LHD_ERANGE ? " (--start-age plus --years reach ages beyond the strength model)"
                             : "");
    return LHD_EXIT_USAGE;
  }
  return LHD_EXIT_OK;
}

/* bands.csv into the --out folder (staged: replaced whole, nothing written on failure); the
 * same rows go to the JSON output. Prints its own errors; returns an exit status. */
static int write_bands(const options *o, const evaluation *ev, lhd_table *table,
                       char *dir_used, size_t dir_size) {
  char def[512], path[4200];
  const char *dir = o->out_dir;
  if (!dir) {
    const char *base = strrchr(ev->task[0].path, '/');
    base = base ? base + 1 : ev->task[0].path;
    size_t len = strlen(base);
    if (len > 4 && !strcmp(base + len - 4, ".csv")) len -= 4;
    if (len > 400) len = 400;
    snprintf(def, sizeof def, "out/%.*s-bands", (int)len, base);
    dir = def;
  }
  snprintf(dir_used, dir_size, "%s", dir);
  lhd_wbv_bands_table(table, ev->bands, ev->n_bands, ev->power, ev->weighted_power);
  lhd_output_dir *od = NULL;
  int rc = lhd_output_dir_begin(dir, &od);
  if (!rc) rc = lhd_output_dir_path(od, "bands.csv", path, sizeof path);
  if (!rc) rc = lhd_table_write_csv_file(table, path);
  if (!rc) {
    rc = lhd_output_dir_commit(od);
    od = NULL;
  }
  if (rc) {
    fprintf(stderr, "lhdopt: wbv: cannot write %s/bands.csv: %s\n", dir,
            lhd_atomic_file_strerror(rc, errno));
    lhd_output_dir_abort(od);
    return LHD_EXIT_FAILURE;
  }
  return LHD_EXIT_OK;
}

static const char *yes_no(bool b) { return b ? "yes" : "no"; }

static void print_gaps(const options *o, const task_eval *te) {
  if (o->reading.gaps == LHD_ACCEL_GAPS_ERROR) return;
  const lhd_accel_csv_gaps_seen *g = &te->gaps;
  if (!g->gaps) {
    printf("gaps: none\n");
    return;
  }
  printf("gaps: %zu (%zu missing samples, first at line %zu), %s\n", g->gaps, g->missing_samples,
         g->first_gap_line,
         o->reading.gaps == LHD_ACCEL_GAPS_SPLIT ? "split: evaluated as pieces of one record"
                                                 : "filled in by linear interpolation");
}

static void print_axes(const task_eval *te) {
  printf("%-4s %-4s %4s %10s %10s %10s %8s %10s %10s %7s %7s %s\n", "axis", "W", "k", "rms",
         "aw", "peak", "CF", "VDV", "MTVV", "MTVV/aw", "VDVrat", "basic method");
  for (int j = 0; j < LHD_WBV_AXES; j++) {
    const lhd_wbv_axis_metrics *m = &te->axis[j];
    printf("%-4s %-4s %4.1f %10.4f %10.4f %10.4f %8.3f %10.4f %10.4f %7.3f %7.3f %s\n",
           axis_names[j], lhd_weighting_name((enum lhd_weighting)lhd_wbv_health_weighting[j]),
           lhd_wbv_health_k[j], m->rms_m_s2, m->weighted_rms_m_s2, m->peak_m_s2, m->crest_factor,
           m->vdv_m_s175, m->mtvv_m_s2, m->mtvv_ratio, m->vdv_ratio,
           m->basic_method_adequate ? "adequate" : "NOT adequate");
  }
  printf("(m/s^2; VDV m/s^1.75)\n\n");
}

static void print_comfort(const task_eval *te) {
  printf("ISO 2631-1 Annex C comfort: ");
  for (size_t i = 0; i < te->n_comfort; i++) printf("%s%s", i ? " / " : "", te->comfort[i]);
  printf("\n");
}

static void print_table(const options *o, const evaluation *ev) {
  int single = ev->n_tasks == 1;
  for (size_t i = 0; i < ev->n_tasks; i++) {
    const task_eval *te = &ev->task[i];
    if (!single) printf("task %zu: ", i + 1);
    printf("%s: %zu samples at %.6g Hz = %.6g s; daily exposure %.4g h\n", te->path, te->samples,
           te->rate_hz, te->measured_s, te->hours);
    print_gaps(o, te);
    printf("\n");
    print_axes(te);
    printf("vector sum (health k 1.4, 1.4, 1)  %.4f m/s^2\n", te->vector_health);
    printf("vector sum (comfort k 1, 1, 1)     %.4f m/s^2\n", te->vector_comfort);
    if (!single) {
      printf("partial A(8) %.4f m/s^2 (axis %s), partial VDV(8) %.4f m/s^1.75 (axis %s); "
             "ISO 2631-5 Dz %.4g m/s^2, partial Dzd %.4g m/s^2\n",
             te->partial.a8_m_s2, axis_names[te->partial.a8_axis], te->partial.vdv_m_s175,
             axis_names[te->partial.vdv_axis], te->dose.dz_m_s2, te->dzd_partial_m_s2);
      print_comfort(te);
      printf("\n");
    }
  }
  const lhd_wbv_exposure *e = &ev->exposure;
  if (!single)
    printf("the day: %zu tasks, %.4g h (EU 2002/44/EC: A(8) = sqrt(sum A8_i^2), VDV(8) = "
           "(sum VDV_i^4)^1/4)\n",
           ev->n_tasks, ev->exposure_h);
  printf("A(8)   %.4f m/s^2     (axis %s; x %.4f, y %.4f, z %.4f)\n", e->a8_m_s2,
         axis_names[e->a8_axis], e->a8_axis_m_s2[0], e->a8_axis_m_s2[1], e->a8_axis_m_s2[2]);
  printf("VDV    %.4f m/s^1.75  (axis %s; x %.4f, y %.4f, z %.4f)\n\n", e->vdv_m_s175,
         axis_names[e->vdv_axis], e->vdv_axis_m_s175[0], e->vdv_axis_m_s175[1],
         e->vdv_axis_m_s175[2]);
  const lhd_wbv_eu_verdict *v = &ev->eu;
  printf("EU 2002/44/EC      value   exceeded   hours to reach\n");
  printf("  A(8) action  %9.3g   %-8s   %.4g\n", v->values.a8_action_m_s2,
         yes_no(v->a8_action_exceeded), v->hours_to_a8_action);
  printf("  A(8) limit   %9.3g   %-8s   %.4g\n", v->values.a8_limit_m_s2,
         yes_no(v->a8_limit_exceeded), v->hours_to_a8_limit);
  printf("  VDV action   %9.3g   %-8s   %.4g\n", v->values.vdv_action_m_s175,
         yes_no(v->vdv_action_exceeded), v->hours_to_vdv_action);
  printf("  VDV limit    %9.3g   %-8s   %.4g\n\n", v->values.vdv_limit_m_s175,
         yes_no(v->vdv_limit_exceeded), v->hours_to_vdv_limit);
  const lhd_wbv_caution_verdict *c = &ev->caution;
  printf("ISO 2631-1 Annex B caution zone: A(8) %s the zone %.3g-%.3g m/s^2, VDV %s the zone "
         "%.3g-%.3g m/s^1.75\n",
         lhd_wbv_zone_name(c->a8_zone), c->bounds.a8_lower_m_s2, c->bounds.a8_upper_m_s2,
         lhd_wbv_zone_name(c->vdv_zone), c->bounds.vdv_lower_m_s175, c->bounds.vdv_upper_m_s175);
  if (single) print_comfort(&ev->task[0]);
  const lhd_iso2631_5_risk *r = &ev->iso;
  printf("\nISO 2631-5:2018 (z; x and y not provided): Dz %.4g m/s^2 (%zu peaks, largest %.4g "
         "m/s^2), Dzd %.4g m/s^2\n",
         ev->dose_all.dz_m_s2, ev->dose_all.peaks, ev->dose_all.max_peak_m_s2, r->dzd_m_s2);
  printf("  Annex C, %s from %g for %u years at %g days a year: Sd %.4g MPa, R %.4g "
         "(10/50/90 %% risk at %.3g/%.3g/%.3g), P(injury) %.4g\n",
         lhd_iso2631_5_sex_name(r->person.sex), r->person.start_age_years, r->person.years,
         r->person.days_per_year, r->sd_mpa, r->r, r->r_10, r->r_50, r->r_90, r->p_injury);
  if (!ev->n_bands) return;
  printf("\none-third-octave bands (r.m.s. m/s^2; weighted x, y Wd, z Wk)\n");
  printf("%10s %10s %10s %10s %10s %10s %10s\n", "band Hz", "x", "x weighted", "y",
         "y weighted", "z", "z weighted");
  for (size_t b = 0; b < ev->n_bands; b++) {
    printf("%10.4g", ev->bands[b].center_hz);
    for (int j = 0; j < LHD_WBV_AXES; j++)
      printf(" %10.4g %10.4g", sqrt(ev->power[(size_t)j * ev->n_bands + b]),
             sqrt(ev->weighted_power[(size_t)j * ev->n_bands + b]));
    printf("\n");
  }
}

static void json_input(lhd_json *j, const task_eval *te) {
  lhd_json_key(j, "input");
  lhd_json_object_begin(j);
  lhd_json_member_string(j, "file", te->path);
  lhd_json_key(j, "samples");
  lhd_json_integer(j, (long long)te->samples);
  lhd_json_member_number(j, "rate_hz", te->rate_hz);
  lhd_json_member_number(j, "duration_s", te->measured_s);
  lhd_json_key(j, "gaps");
  lhd_json_object_begin(j);
  lhd_json_member_integer(j, "gaps", (long long)te->gaps.gaps);
  lhd_json_member_integer(j, "missing_samples", (long long)te->gaps.missing_samples);
  lhd_json_member_integer(j, "segments", (long long)te->gaps.segments);
  lhd_json_member_integer(j, "first_gap_line", (long long)te->gaps.first_gap_line);
  lhd_json_object_end(j);
  lhd_json_object_end(j);
}

static void json_comfort(lhd_json *j, const task_eval *te) {
  lhd_json_key(j, "comfort");
  lhd_json_object_begin(j);
  lhd_json_member_number(j, "vector_sum", te->vector_comfort);
  lhd_json_key(j, "classes");
  lhd_json_array_begin(j);
  for (size_t i = 0; i < te->n_comfort; i++) lhd_json_string(j, te->comfort[i]);
  lhd_json_array_end(j);
  lhd_json_object_end(j);
}

/* One task's entry of "tasks": its input, metrics, partial exposure and dose. */
static void json_task(lhd_json *j, const task_eval *te) {
  lhd_json_object_begin(j);
  json_input(j, te);
  lhd_json_member_number(j, "exposure_hours", te->hours);
  lhd_wbv_json_axes(j, te->axis, lhd_wbv_health_weighting, lhd_wbv_health_k,
                    te->partial.a8_axis_m_s2, te->partial.vdv_axis_m_s175);
  lhd_json_member_number(j, "vector_sum", te->vector_health);
  lhd_json_member_number(j, "vector_sum_comfort", te->vector_comfort);
  lhd_json_member_number(j, "partial_a8", te->partial.a8_m_s2);
  lhd_json_member_string(j, "partial_a8_axis", axis_names[te->partial.a8_axis]);
  lhd_json_member_number(j, "partial_vdv8", te->partial.vdv_m_s175);
  lhd_json_member_string(j, "partial_vdv8_axis", axis_names[te->partial.vdv_axis]);
  lhd_json_key(j, "iso2631_5");
  lhd_json_object_begin(j);
  lhd_json_member_number(j, "dz_m_per_s2", te->dose.dz_m_s2);
  lhd_json_member_integer(j, "peaks", (long long)te->dose.peaks);
  lhd_json_member_number(j, "max_peak_m_per_s2", te->dose.max_peak_m_s2);
  lhd_json_member_number(j, "measured_s", te->dose.duration_s);
  lhd_json_member_number(j, "partial_dzd_m_per_s2", te->dzd_partial_m_s2);
  lhd_json_object_end(j);
  json_comfort(j, te);
  lhd_json_object_end(j);
}

static int print_json(const evaluation *ev, const lhd_table *bands) {
  lhd_json j;
  lhd_json_init(&j, stdout);
  lhd_json_object_begin(&j);
  const task_eval *one = ev->n_tasks == 1 ? &ev->task[0] : NULL;
  if (one) json_input(&j, one);
  lhd_json_member_number(&j, "exposure_hours", ev->exposure_h);
  lhd_json_key(&j, "units");
  lhd_json_object_begin(&j);
  lhd_json_member_string(&j, "acceleration", "m/s^2");
  lhd_json_member_string(&j, "vdv", "m/s^1.75");
  lhd_json_member_string(&j, "time", "s");
  lhd_json_object_end(&j);
  if (one) {
    lhd_wbv_json_axes(&j, one->axis, lhd_wbv_health_weighting, lhd_wbv_health_k,
                      ev->exposure.a8_axis_m_s2, ev->exposure.vdv_axis_m_s175);
    lhd_json_member_number(&j, "vector_sum", one->vector_health);
    lhd_json_member_number(&j, "vector_sum_comfort", one->vector_comfort);
  }
  lhd_json_member_number(&j, "a8", ev->exposure.a8_m_s2);
  lhd_json_member_string(&j, "a8_axis", axis_names[ev->exposure.a8_axis]);
  lhd_json_member_number(&j, "a8_vector", ev->exposure.a8_vector_m_s2);
  lhd_json_member_number(&j, "vdv8", ev->exposure.vdv_m_s175);
  lhd_json_member_string(&j, "vdv8_axis", axis_names[ev->exposure.vdv_axis]);
  const lhd_wbv_eu_verdict *v = &ev->eu;
  lhd_json_key(&j, "eu_2002_44_ec");
  lhd_json_object_begin(&j);
  lhd_json_member_number(&j, "a8_action_value", v->values.a8_action_m_s2);
  lhd_json_member_number(&j, "a8_limit_value", v->values.a8_limit_m_s2);
  lhd_json_member_number(&j, "vdv_action_value", v->values.vdv_action_m_s175);
  lhd_json_member_number(&j, "vdv_limit_value", v->values.vdv_limit_m_s175);
  lhd_json_member_bool(&j, "a8_action_exceeded", v->a8_action_exceeded);
  lhd_json_member_bool(&j, "a8_limit_exceeded", v->a8_limit_exceeded);
  lhd_json_member_bool(&j, "vdv_action_exceeded", v->vdv_action_exceeded);
  lhd_json_member_bool(&j, "vdv_limit_exceeded", v->vdv_limit_exceeded);
  lhd_json_member_number(&j, "hours_to_a8_action", v->hours_to_a8_action);
  lhd_json_member_number(&j, "hours_to_a8_limit", v->hours_to_a8_limit);
  lhd_json_member_number(&j, "hours_to_vdv_action", v->hours_to_vdv_action);
  lhd_json_member_number(&j, "hours_to_vdv_limit", v->hours_to_vdv_limit);
  lhd_json_object_end(&j);
  const lhd_wbv_caution_verdict *c = &ev->caution;
  lhd_json_key(&j, "iso_2631_1_caution_zone");
  lhd_json_object_begin(&j);
  lhd_json_member_number(&j, "a8_lower", c->bounds.a8_lower_m_s2);
  lhd_json_member_number(&j, "a8_upper", c->bounds.a8_upper_m_s2);
  lhd_json_member_string(&j, "a8_zone", lhd_wbv_zone_name(c->a8_zone));
  lhd_json_member_number(&j, "vdv_lower", c->bounds.vdv_lower_m_s175);
  lhd_json_member_number(&j, "vdv_upper", c->bounds.vdv_upper_m_s175);
  lhd_json_member_string(&j, "vdv_zone", lhd_wbv_zone_name(c->vdv_zone));
  lhd_json_object_end(&j);
  if (one) json_comfort(&j, one);
  if (bands) {
    lhd_json_key(&j, "bands");
    lhd_table_write_json(bands, &j);
  }
  lhd_wbv_json_iso2631_5(&j, &ev->dose_all, &ev->iso);
  lhd_json_key(&j, "tasks");
  lhd_json_array_begin(&j);
  for (size_t i = 0; i < ev->n_tasks; i++) json_task(&j, &ev->task[i]);
  lhd_json_array_end(&j);
  lhd_json_object_end(&j);
  return lhd_json_finish(&j);
}

int lhd_cmd_wbv(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  options o;
  char *owned[MAX_TASKS] = {NULL}, dir[512] = "";
  int st = parse_args(argc, argv, &o, owned);
  if (st < 0 && report && !o.bands) {
    fputs("lhdopt: wbv: --report needs --bands (the report is of the bands folder)\n", stderr);
    st = LHD_EXIT_USAGE;
  }
  if (st < 0) st = complete_tasks(&o);
  evaluation *ev = st < 0 ? calloc(1, sizeof *ev) : NULL;
  if (st < 0 && !ev) {
    fputs("lhdopt: wbv: out of memory\n", stderr);
    st = LHD_EXIT_FAILURE;
  }
  lhd_table bands;
  lhd_table_init(&bands);
  if (st < 0) {
    if ((st = evaluate(&o, ev)) == LHD_EXIT_OK && o.bands) st = evaluate_bands(&o, ev);
    if (st == LHD_EXIT_OK && o.bands) st = write_bands(&o, ev, &bands, dir, sizeof dir);
  }
  if (st == LHD_EXIT_OK && ev) {
    /* a failure to write stdout is reported by main ("cannot write standard output: ...") */
    if (o.format == FORMAT_JSON) {
      int rc = print_json(ev, o.bands ? &bands : NULL);
      if (rc == LHD_EINVAL)
        fputs("lhdopt: wbv: internal error: malformed JSON output\n", stderr);
      if (rc != LHD_OK) st = LHD_EXIT_FAILURE;
    } else {
      print_table(&o, ev);
    }
  }
  if (st == LHD_EXIT_OK && report) st = cli_report_after("wbv", dir);
  lhd_table_free(&bands);
  if (ev)
    for (int j = 0; j < LHD_WBV_AXES; j++) free(ev->signal[j]);
  free(ev);
  free(o.file_tasks);
  for (size_t i = 0; i < MAX_TASKS; i++) free(owned[i]);
  return st;
}
