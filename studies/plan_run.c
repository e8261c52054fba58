#define _POSIX_C_SOURCE 200809L
#include "lhd_plan_run.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lhd_journal.h"
#include "lhd_parallel.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int lhd_plan_study_hash(const char *study_path, const char *vehicle_path, uint64_t *out,
                        lhd_diag *diag) {
  uint64_t h = LHD_HASH_INIT;
  if (lhd_hash_file(h, study_path, &h)) {
    lhd_diag_set(diag, "cannot read %s", study_path);
    return LHD_EIO;
  }
  if (lhd_hash_file(h, vehicle_path, &h)) {
    lhd_diag_set(diag, "cannot read %s", vehicle_path);
    return LHD_EIO;
  }
  *out = h;
  return LHD_OK;
}

int lhd_plan_value_index(const lhd_design_problem *p, const char *name, size_t *index,
                         lhd_diag *diag) {
  const lhd_metric_info *m = lhd_metric_lookup(name);
  if (m && m->column && (size_t)m->kind < LHD_PLAN_METRICS) {
    *index = (size_t)m->kind;
    return LHD_OK;
  }
  for (size_t j = 0; j < p->n_constraints; j++)
    if (!strcmp(p->constraints[j].name, name)) {
      *index = LHD_PLAN_METRICS + j;
      return LHD_OK;
    }
  char list[256];
  size_t len = 0;
  list[0] = '\0';
  for (size_t k = 0; k < LHD_PLAN_METRICS; k++) {
    int w = snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "",
                     lhd_metric_info_of((enum lhd_metric_kind)k)->name);
    if (w < 0 || (size_t)w >= sizeof list - len) break;
    len += (size_t)w;
  }
  lhd_diag_set(diag, "output '%s' is neither a metric (%s) nor a constraint name", name, list);
  return LHD_EINVAL;
}

/* Lower and upper bounds of the variables on their scaled axes. */
static void scaled_bounds(const lhd_design_problem *p, double *lo, double *hi) {
  double bl[LHD_OPT_MAX_VARIABLES], bh[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < p->n_vars; i++) {
    bl[i] = p->vars[i].lower;
    bh[i] = p->vars[i].upper;
  }
  lhd_design_to_scaled(p, bl, lo);
  lhd_design_to_scaled(p, bh, hi);
}

void lhd_plan_from_unit(const lhd_design_problem *p, const double *unit, size_t n, double *x) {
  double lo[LHD_OPT_MAX_VARIABLES], hi[LHD_OPT_MAX_VARIABLES];
  scaled_bounds(p, lo, hi);
  for (size_t k = 0; k < n; k++) {
    double u[LHD_OPT_MAX_VARIABLES];
    for (size_t i = 0; i < p->n_vars; i++)
      u[i] = lo[i] + unit[k * p->n_vars + i] * (hi[i] - lo[i]);
    lhd_design_from_scaled(p, u, x + k * p->n_vars);
  }
}

int lhd_plan_oat(const lhd_design_problem *p, size_t points, double *x, lhd_diag *diag) {
  size_t nv = p->n_vars;
  if (points < 2) {
    lhd_diag_set(diag, "a one-at-a-time sweep needs at least 2 points, found %zu", points);
    return LHD_EINVAL;
  }
  double base[LHD_OPT_MAX_VARIABLES] = {0}, ubase[LHD_OPT_MAX_VARIABLES],
      lo[LHD_OPT_MAX_VARIABLES], hi[LHD_OPT_MAX_VARIABLES];
  for (size_t i = 0; i < nv; i++) {
    const lhd_design_variable *v = &p->vars[i];
    int status = lhd_design_baseline(p, i, &base[i]);
    if (status) {
      lhd_diag_set(diag, "variable %s has no baseline value: %s", v->param, lhd_strerror(status));
      return status;
    }
    /* a baseline of 0 (an absent, rigid retrofit suspension) has no place on a log scale */
    if (v->scale == LHD_SCALE_LOG && !(base[i] > 0)) base[i] = sqrt(v->lower * v->upper);
    base[i] = fmin(fmax(base[i], v->lower), v->upper);
  }
  lhd_design_to_scaled(p, base, ubase);
  scaled_bounds(p, lo, hi);
  for (size_t i = 0; i < nv; i++)
    for (size_t j = 0; j < points; j++) {
      double u[LHD_OPT_MAX_VARIABLES];
      memcpy(u, ubase, nv * sizeof *u);
      u[i] = lo[i] + (hi[i] - lo[i]) * (double)j / (double)(points - 1);
      lhd_design_from_scaled(p, u, x + (i * points + j) * nv);
    }
  return LHD_OK;
}

/* An evaluated design's values (layout in the header) from its evaluation e and ensemble r
 * (freed here), NAN on failure with diag set. */
static int design_values(const lhd_design_problem *p, int status, const lhd_design_eval *e,
                         lhd_ensemble_result *r, double *values, size_t n_values,
                         lhd_diag *diag) {
  if (status) {
    for (size_t q = 0; q < n_values; q++) values[q] = NAN;
    return status;
  }
  /* the ensemble-wide metrics: a valid exposure gives each of them */
  for (size_t k = 0; k < LHD_PLAN_METRICS && !status; k++) {
    lhd_metric m = {.kind = (enum lhd_metric_kind)k};
    status = lhd_metric_value(p->vehicle, r, &m, &values[k]);
  }
  memcpy(values + LHD_PLAN_METRICS, e->g, p->n_constraints * sizeof *e->g);
  lhd_ensemble_result_free(r);
  if (status) {
    lhd_diag_set(diag, "a metric of the design is not finite");
    for (size_t q = 0; q < n_values; q++) values[q] = NAN;
  }
  return status;
}

/* One design: its values (layout in the header), NAN on failure with diag set. */
static int evaluate_design(const lhd_design_problem *p, const double *x, double *values,
                           size_t n_values, lhd_diag *diag) {
  lhd_design_eval e;
  lhd_ensemble_result r;
  int status = lhd_design_evaluate(p, x, &e, &r, diag);
  return design_values(p, status, &e, &r, values, n_values, diag);
}

void lhd_plan_result_free(lhd_plan_result *r) {
  if (!r) return;
  for (size_t k = 0; r->reason && k < r->n; k++) free(r->reason[k]);
  free(r->reason);
  free(r->status);
  free(r->values);
  memset(r, 0, sizeof *r);
}

/* What happens to design k: taken from the journal, evaluated, or taken from the journal and
 * evaluated again only for its failure reason (the journal holds status and values, no text). */
enum { FROM_JOURNAL, EVALUATE, REASON_ONLY };

static int open_journal(const char *path, uint64_t study_hash, lhd_journal **out,
                        lhd_diag *diag) {
  *out = NULL;
  if (!path) return LHD_OK;
  int status = lhd_journal_open(path, study_hash, out);
  if (status == LHD_EINVAL)
    lhd_diag_set(diag, "%s belongs to other study inputs; remove it or use another directory",
                 path);
  else if (status)
    lhd_diag_set(diag, "cannot open the journal %s: %s", path, lhd_strerror(status));
  return status;
}

/* The plan's evaluation as tasks of lhd_parallel_map. */
typedef struct {
  const lhd_design_problem *p;
  const double *plan;
  const unsigned char *todo;
  const int *journaled; /* [n] a REASON_ONLY design's status from the journal */
  const uint64_t *hashes;
  lhd_journal *journal; /* rank 0's; NULL elsewhere and without a journal */
  const lhd_run_control *control;
  size_t n, n_values, resumed, remaining, finished;
  double t0;
  int io_failed;
} plan_tasks;

static int evaluate_task(void *user, size_t k, double *values, lhd_diag *why) {
  const plan_tasks *c = user;
  int status = evaluate_design(c->p, c->plan + k * c->p->n_vars, values, c->n_values, why);
  if (c->todo[k] != REASON_ONLY) return status;
  /* the journal's status stands; the evaluation only says why */
  for (size_t q = 0; q < c->n_values; q++) values[q] = NAN;
  if (status != c->journaled[k]) lhd_diag_set(why, "%s", lhd_strerror(c->journaled[k]));
  return c->journaled[k];
}

/* Rank 0: journal a finished design and report progress. */
static void design_done(void *user, size_t k, int status, const double *values) {
  plan_tasks *c = user;
  if (c->todo[k] != EVALUATE) return;
  if (c->journal && lhd_journal_append(c->journal, c->hashes[k], status, values,
                                       status ? 0 : c->n_values))
    c->io_failed = 1;
  c->finished++;
  /* the caller's progress function runs on the caller's thread only */
  lhd_run_progress_fn progress = c->control ? c->control->progress : NULL;
  if (progress && omp_get_thread_num() == 0) {
    char message[160];
    double t = now_s() - c->t0, rate = (double)c->finished / (t > 0 ? t : 1e-9);
    snprintf(message, sizeof message, "%zu/%zu designs, %.1f designs/s, ETA %.0f s",
             c->resumed + c->finished, c->n, rate, (double)(c->remaining - c->finished) / rate);
    progress(c->control->progress_user, message);
  }
}

/* The most designs one road-level evaluation takes: a longer roughness sweep is split into
 * groups of this many, one task each, so that its tasks still spread over threads and ranks. */
#define ROAD_GROUP_MAX 16

/* A design of the plan and how it sorts: by its values other than the road.class_offset one
 * (variable ro), bytes compared, then by index - so the grouping is a function of the plan. */
typedef struct {
  const double *plan;
  size_t n_vars, ro, k;
} group_key;

/* Designs a and b ordered by their values but the offset, bytes compared. */
static int group_values_compare(const group_key *a, const group_key *b) {
  const double *u = a->plan + a->k * a->n_vars, *w = a->plan + b->k * a->n_vars;
  for (size_t i = 0; i < a->n_vars; i++) {
    int c = i == a->ro ? 0 : memcmp(&u[i], &w[i], sizeof *u);
    if (c) return c;
  }
  return 0;
}

static int group_key_compare(const void *a, const void *b) {
  const group_key *x = a, *y = b;
  int c = group_values_compare(x, y);
  return c ? c : (x->k > y->k) - (x->k < y->k);
}

/* The plan's tasks: its road-level groups - designs identical but for the road.class_offset
 * variable, 2 to ROAD_GROUP_MAX each, evaluated together - and every other design on its own,
 * unit u being member[start[u] .. start[u + 1]) (ascending design index); *width the largest
 * unit's size. Without a single road.class_offset variable every design is its own unit. The
 * whole plan is grouped, whatever the journal holds, so that a design is evaluated the same
 * way in a resumed run. Errors: LHD_ENOMEM. */
static int plan_units(const lhd_design_problem *p, const double *plan, size_t n, size_t *member,
                      size_t *start, size_t *n_units, size_t *width) {
  size_t ro = p->n_vars, nu = 0, nm = 0;
  for (size_t i = 0; i < p->n_vars; i++)
    if (!strcmp(p->vars[i].param, LHD_ROAD_CLASS_OFFSET)) ro = ro == p->n_vars ? i : SIZE_MAX;
  group_key *keys = malloc((n ? n : 1) * sizeof *keys);
  if (!keys) return LHD_ENOMEM;
  for (size_t k = 0; k < n; k++) keys[k] = (group_key){plan, p->n_vars, ro, k};
  if (ro < p->n_vars) qsort(keys, n, sizeof *keys, group_key_compare);
  start[0] = 0;
  *width = 1;
  for (size_t a = 0, b; a < n; a = b) {
    for (b = a + 1; ro < p->n_vars && b < n && !group_values_compare(&keys[a], &keys[b]); b++) {
    }
    /* a run of designs equal but for the offset, in near-equal chunks of 2 .. ROAD_GROUP_MAX */
    size_t len = b - a, chunks = (len + ROAD_GROUP_MAX - 1) / ROAD_GROUP_MAX;
    for (size_t c = 0; c < chunks; c++) {
      for (size_t q = a + c * len / chunks; q < a + (c + 1) * len / chunks; q++)
        member[nm++] = keys[q].k;
      start[++nu] = nm;
      if (start[nu] - start[nu - 1] > *width) *width = start[nu] - start[nu - 1];
    }
  }
  free(keys);
  *n_units = nu;
  return LHD_OK;
}

/* The plan's units (plan_units) as tasks of lhd_parallel_map: unit u's record holds `width`
 * statuses, then `width` rows of values, slot j for its j-th member (members the journal holds
 * left out). A design on its own is evaluate_task's, its reason the task's; a road-level
 * group's members are evaluated together and their reasons left to their own evaluation. */
typedef struct {
  plan_tasks *c;
  const size_t *member, *start;
  size_t width;
} unit_tasks;

static int unit_task(void *user, size_t u, double *record, lhd_diag *why) {
  const unit_tasks *ut = user;
  const plan_tasks *c = ut->c;
  size_t nv = c->p->n_vars, nval = c->n_values, m = ut->start[u + 1] - ut->start[u], cnt = 0;
  size_t w = ut->width;
  const size_t *mem = ut->member + ut->start[u];
  for (size_t j = 0; j < w; j++) record[j] = 0.0;
  for (size_t q = 0; q < w * nval; q++) record[w + q] = NAN;
  if (m == 1) {
    int status = evaluate_task(ut->c, mem[0], record + w, why);
    record[0] = (double)status;
    return status;
  }
  double x[ROAD_GROUP_MAX * LHD_OPT_MAX_VARIABLES];
  size_t slot[ROAD_GROUP_MAX];
  for (size_t j = 0; j < m; j++)
    if (c->todo[mem[j]] == EVALUATE) {
      memcpy(x + cnt * nv, c->plan + mem[j] * nv, nv * sizeof *x);
      slot[cnt++] = j;
    }
  lhd_design_eval *e = malloc(cnt * sizeof *e);
  lhd_ensemble_result *r = malloc(cnt * sizeof *r);
  lhd_diag *d = malloc(cnt * sizeof *d);
  int status = e && r && d ? lhd_design_evaluate_road_levels(c->p, x, cnt, e, r, d) : LHD_ENOMEM;
  for (size_t q = 0; q < cnt; q++) {
    double *values = record + w + slot[q] * nval;
    int st = status ? status : design_values(c->p, e[q].status, &e[q], &r[q], values, nval, &d[q]);
    record[slot[q]] = (double)st;
  }
  free(e);
  free(r);
  free(d);
  return LHD_OK;
}

/* Rank 0: journal the finished members of unit u and report progress. */
static void unit_done(void *user, size_t u, int status, const double *record) {
  const unit_tasks *ut = user;
  (void)status; /* each member's is in the record */
  for (size_t j = 0; j < ut->start[u + 1] - ut->start[u]; j++)
    design_done(ut->c, ut->member[ut->start[u] + j], (int)record[j],
                record + ut->width + j * ut->c->n_values);
}

int lhd_plan_evaluate(const lhd_design_problem *problem, const double *plan, size_t n,
                      const char *journal_path, uint64_t study_hash,
                      const lhd_run_control *control, lhd_plan_result *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  lhd_diag_clear(diag);
  if (!problem || !out || (n && !plan)) {
    lhd_diag_set(diag, "missing problem, plan or result");
    return LHD_EINVAL;
  }
  /* the threads go across designs */
  lhd_design_problem p = *problem;
  p.threads = 1;
  size_t nval = LHD_PLAN_METRICS + p.n_constraints, nv = p.n_vars, cap = n ? n : 1;
  /* rank 0 alone keeps the journal and tells the other ranks what it holds */
  lhd_journal *journal = NULL;
  int status = lhd_parallel_rank() == 0 ? open_journal(journal_path, study_hash, &journal, diag)
                                        : LHD_OK;
  if ((status = lhd_parallel_agree(status))) {
    if (!diag || !diag->text[0]) lhd_diag_set(diag, "the journal cannot be opened");
    return status;
  }
  lhd_plan_result r = {.n = n, .n_values = nval};
  r.status = calloc(cap, sizeof *r.status);
  r.values = calloc(cap * nval, sizeof *r.values);
  r.reason = calloc(cap, sizeof *r.reason);
  uint64_t *hashes = calloc(cap, sizeof *hashes);
  unsigned char *todo = calloc(cap, 1), *skip = calloc(cap, 1);
  int *journaled = calloc(cap, sizeof *journaled);
  if (lhd_parallel_any(!r.status || !r.values || !r.reason || !hashes || !todo || !skip ||
                       !journaled)) {
    status = LHD_ENOMEM;
    goto done;
  }
  for (size_t k = 0; k < n; k++) {
    hashes[k] = lhd_hash_bytes(study_hash, plan + k * nv, nv * sizeof *plan);
    size_t got = 0;
    if (journal &&
        lhd_journal_find(journal, hashes[k], &r.status[k], r.values + k * nval, nval, &got) &&
        (r.status[k] || got == nval)) {
      if (r.status[k]) {
        for (size_t q = 0; q < nval; q++) r.values[k * nval + q] = NAN;
        todo[k] = REASON_ONLY;
      }
      continue;
    }
    todo[k] = EVALUATE;
  }
  /* every rank holds every result, so that the estimators computed from them agree */
  if ((status = lhd_parallel_broadcast(todo, cap)) ||
      (status = lhd_parallel_broadcast(r.status, cap * sizeof *r.status)) ||
      (status = lhd_parallel_broadcast(r.values, cap * nval * sizeof *r.values)))
    goto done;
  memcpy(journaled, r.status, cap * sizeof *journaled);
  size_t remaining = 0;
  for (size_t k = 0; k < n; k++) {
    skip[k] = todo[k] == FROM_JOURNAL;
    remaining += todo[k] == EVALUATE;
  }
  r.resumed = n - remaining;
  plan_tasks c = {.p = &p, .plan = plan, .todo = todo, .journaled = journaled, .hashes = hashes,
                  .journal = journal, .control = control, .n = n, .n_values = nval,
                  .resumed = r.resumed, .remaining = remaining, .t0 = now_s()};
  /* results land by index and the journal is keyed by design, so the outputs do not depend
     on the rank or thread count or on the order in which designs finish */
  size_t n_units = 0, width = 1, *member = malloc(cap * sizeof *member),
         *start = malloc((cap + 1) * sizeof *start);
  unsigned char *uskip = calloc(cap, 1);
  int *ustatus = calloc(cap, sizeof *ustatus);
  char **ureason = calloc(cap, sizeof *ureason);
  double *records = NULL;
  if (lhd_parallel_any(!member || !start || !uskip || !ustatus || !ureason ||
                       plan_units(&p, plan, n, member, start, &n_units, &width) ||
                       !(records = malloc((n_units ? n_units : 1) * width * (1 + nval) *
                                          sizeof *records)))) {
    status = LHD_ENOMEM;
    goto units_done;
  }
  for (size_t u = 0; u < n_units; u++) {
    uskip[u] = 1; /* a group runs for the members to evaluate, a design for its reason too */
    for (size_t j = start[u]; j < start[u + 1]; j++)
      uskip[u] &= start[u + 1] - start[u] == 1 ? skip[member[j]] : todo[member[j]] != EVALUATE;
  }
  unit_tasks ut = {.c = &c, .member = member, .start = start, .width = width};
  lhd_parallel_map_spec spec = {.n = n_units, .n_values = width * (1 + nval), .skip = uskip,
                                .threads = control ? control->threads : 0, .task = unit_task,
                                .done = unit_done, .user = &ut,
                                .stop = control ? control->stop : NULL};
  status = lhd_parallel_map(&spec, ustatus, records, ureason);
  /* the records to the designs; a group's failed members evaluated again on their own for
     their reasons (their status and values stand), as a failed design from the journal is */
  size_t again = 0;
  for (size_t u = 0; u < n_units && !status; u++)
    for (size_t j = 0; j < start[u + 1] - start[u]; j++) {
      size_t k = member[start[u] + j];
      int single = start[u + 1] - start[u] == 1;
      const double *rec = records + u * width * (1 + nval);
      if (todo[k] == FROM_JOURNAL) continue;
      if (!single && todo[k] == REASON_ONLY) { /* the journal's failure, its reason below */
        again++;
        continue;
      }
      r.status[k] = (int)rec[j];
      memcpy(r.values + k * nval, rec + width + j * nval, nval * sizeof *r.values);
      if (single) {
        r.reason[k] = ureason[u];
        ureason[u] = NULL;
      } else if (r.status[k]) {
        todo[k] = REASON_ONLY;
        journaled[k] = r.status[k];
        again++;
        continue;
      }
      skip[k] = 1;
    }
  lhd_parallel_map_spec reasons = {.n = n, .n_values = nval, .skip = skip,
                                   .threads = control ? control->threads : 0,
                                   .task = evaluate_task, .user = &c};
  if (!status && again) status = lhd_parallel_map(&reasons, r.status, r.values, r.reason);
units_done:
  for (size_t u = 0; ureason && u < n_units; u++) free(ureason[u]);
  free(ureason);
  free(member);
  free(start);
  free(uskip);
  free(ustatus);
  free(records);
  if (status == LHD_ENOMEM) goto done;
  r.seconds = now_s() - c.t0;
  if (lhd_parallel_agree(c.io_failed)) {
    lhd_diag_set(diag, "cannot write the journal %s", journal_path);
    status = LHD_EIO;
  } else if (status == LHD_EINTERRUPTED) {
    lhd_diag_set(diag, "interrupted after %zu of %zu designs (the journal keeps them)",
                 r.resumed + c.finished, n);
  }
done:
  if (status == LHD_ENOMEM)
    lhd_diag_set(diag, "%s evaluating %zu designs", lhd_strerror(status), n);
  free(hashes);
  free(todo);
  free(skip);
  free(journaled);
  lhd_journal_close(journal);
  if (status) lhd_plan_result_free(&r);
  else *out = r;
  return status;
}
