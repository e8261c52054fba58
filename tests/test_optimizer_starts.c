/* Concurrent multi-starts of the NLopt driver: each start evaluates with its own context
 * (lhd_opt_problem.open_start) and its records join the history in start order, so the
 * history and the result must be bit-identical to the starts run one after another with the
 * plain context, for any thread count. The problem has several local minima, so that the
 * starts end in different basins and the choice among them matters:
 *   f0 = sum_i (u_i^2 / 20 - cos u_i), local minima near u_i = 2 k pi, the global one
 *        f0 = -2 at u = 0 (every term >= -1, equal at u_i = 0);
 *   f1 = (u_0 - 2)^2 + u_1^2;  g = u_0 + u_1 - 3 <= 0.
 * The serial run is the oracle of the concurrent ones; the global minimum, the oracle of the
 * serial one. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>
#include <pthread.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "lhd_error.h"
#include "lhd_optimizer.h"
#include "test_helpers.h"

#define N 2

typedef struct {
  size_t run;
  double u[N], f[2], g;
} row;

/* A history (the plain context) or one start's part of it (a start's context). */
typedef struct history {
  struct history *whole; /* the history a start's part joins; NULL for the history itself */
  size_t run;
  row *rows;
  size_t n, cap;
  int threads; /* the budget open_start was given */
  pthread_t worker; /* a start's part: the thread that evaluated it */
  size_t elsewhere; /* the history: starts evaluated on another thread than the caller's */
} history;

/* Evaluations that take a while (0.2 ms), so that every thread of the team gets a start. */
static int slow;

static void append(history *h, const row *r) {
  if (h->n == h->cap) {
    h->cap = h->cap ? 2 * h->cap : 64;
    h->rows = realloc(h->rows, h->cap * sizeof *h->rows);
    assert_non_null(h->rows);
  }
  h->rows[h->n++] = *r;
}

static int multimodal(void *ctx, const double *u, double f[2], double *g) {
  history *h = ctx;
  if (slow) nanosleep(&(struct timespec){.tv_nsec = 200000}, NULL);
  if (h->whole) h->worker = pthread_self();
  f[0] = 0.0;
  for (int i = 0; i < N; i++) f[0] += u[i] * u[i] / 20.0 - cos(u[i]);
  f[1] = (u[0] - 2.0) * (u[0] - 2.0) + u[1] * u[1];
  g[0] = u[0] + u[1] - 3.0;
  row r = {.run = h->run, .u = {u[0], u[1]}, .f = {f[0], f[1]}, .g = g[0]};
  append(h, &r);
  return LHD_OK;
}

static int multimodal_gradient(void *ctx, const double *u, double f[2], double *g, double *df,
                               double *dg) {
  for (int i = 0; i < N; i++) {
    df[i] = u[i] / 10.0 + sin(u[i]);
    dg[i] = 1.0;
  }
  df[N] = 2.0 * (u[0] - 2.0);
  df[N + 1] = 2.0 * u[1];
  return multimodal(ctx, u, f, g);
}

/* The serial history has no run per row from the evaluation: the record function gives it. */
static void record_run(void *user, size_t run, const double *u, const double f[2],
                       const double *g, int status) {
  (void)u, (void)f, (void)g, (void)status;
  history *h = user;
  if (!h->whole) h->rows[h->n - 1].run = run;
}

static size_t recorded;
static void count_records(void *user, size_t run, const double *u, const double f[2],
                          const double *g, int status) {
  (void)user, (void)run, (void)u, (void)f, (void)g, (void)status;
  recorded++; /* the driver serializes the calls */
}

static size_t opened, closed; /* start contexts, in this process */

static void *open_part(void *ctx, size_t run, int threads) {
  history *part = calloc(1, sizeof *part);
  if (!part) return NULL;
  opened++;
  part->whole = ctx;
  part->run = run;
  part->threads = threads;
  history *whole = ctx;
  whole->threads = threads; /* the last budget given, all the same within a call */
  return part;
}

static void close_part(void *ctx, void *start_ctx) {
  history *whole = ctx, *part = start_ctx;
  if (part->n && !pthread_equal(part->worker, pthread_self())) whole->elsewhere++;
  for (size_t i = 0; i < part->n; i++) append(whole, &part->rows[i]);
  free(part->rows);
  free(part);
  closed++;
}

static lhd_opt_problem problem(history *h, int concurrent, int analytic) {
  lhd_opt_problem p = {.n = N, .n_constraints = 1, .eval = multimodal, .ctx = h,
                       .gradient = analytic ? multimodal_gradient : NULL,
                       .open_start = concurrent ? open_part : NULL,
                       .close_start = concurrent ? close_part : NULL,
                       .lower = {-6, -6}, .upper = {6, 6}, .start = {5.5, -5.0}};
  return p;
}

static void assert_same_history(const history *a, const history *b) {
  assert_int_equal(a->n, b->n);
  for (size_t i = 0; i < a->n; i++) assert_memory_equal(&a->rows[i], &b->rows[i], sizeof(row));
}

/* The point without its evaluation count's padding: every field compared bit for bit. */
static void assert_same_point(const lhd_opt_point *a, const lhd_opt_point *b) {
  assert_memory_equal(a->u, b->u, sizeof a->u);
  assert_memory_equal(a->f, b->f, sizeof a->f);
  assert_memory_equal(a->g, b->g, sizeof a->g);
  assert_int_equal(a->status, b->status);
  assert_int_equal(a->feasible, b->feasible);
  assert_memory_equal(&a->violation, &b->violation, sizeof a->violation);
  assert_int_equal(a->nlopt_code, b->nlopt_code);
  assert_int_equal(a->evaluations, b->evaluations);
  assert_int_equal(a->interrupted, b->interrupted);
}

/* The oracle: six starts one after another with the plain context, the rows into *serial;
 * returns its settings. */
static lhd_opt_settings serial_run(enum lhd_opt_algorithm algorithm, int analytic,
                                   history *serial, lhd_opt_point *ref) {
  lhd_opt_settings s;
  lhd_opt_settings_default(&s);
  s.algorithm = algorithm;
  s.starts = 6;
  s.seed = 7;
  s.threads = 1;
  s.record = record_run;
  s.record_user = serial;
  lhd_opt_problem p = problem(serial, 0, analytic);
  assert_int_equal(lhd_opt_minimize(&p, &s, 0, NAN, 4, ref), LHD_OK);
  return s;
}

/* The problem's start alone (the settings s with one start), the rows into *alone. */
static void first_start_run(const lhd_opt_settings *s, int analytic, history *alone,
                            lhd_opt_point *first) {
  lhd_opt_settings one = *s;
  one.starts = 1;
  one.record_user = alone;
  lhd_opt_problem p = problem(alone, 0, analytic);
  assert_int_equal(lhd_opt_minimize(&p, &one, 0, NAN, 4, first), LHD_OK);
}

static void minimize_case(enum lhd_opt_algorithm algorithm, int analytic) {
  history serial = {0}, alone = {0};
  lhd_opt_point ref, first;
  lhd_opt_settings s = serial_run(algorithm, analytic, &serial, &ref);
  /* the global minimum is found by one of the starts; the problem's start alone, in another
     basin, does not find it */
  assert_true(ref.feasible);
  assert_close_abs(ref.f[0], -2.0, 1e-6);
  first_start_run(&s, analytic, &alone, &first);
  assert_true(first.f[0] > -2.0 + 0.1);
  free(alone.rows);
  assert_int_equal(ref.evaluations, serial.n);
  for (size_t i = 0; i < serial.n; i++) assert_int_equal(serial.rows[i].run, 4);
  for (int threads = 1; threads <= 3; threads++) {
    history whole = {0};
    lhd_opt_settings c = s;
    c.threads = threads;
    c.record = count_records;
    recorded = 0;
    lhd_opt_problem q = problem(&whole, 1, analytic);
    lhd_opt_point best;
    assert_int_equal(lhd_opt_minimize(&q, &c, 0, NAN, 4, &best), LHD_OK);
    assert_same_point(&best, &ref);
    assert_same_history(&whole, &serial);
    assert_int_equal(recorded, serial.n);
    /* concurrent starts evaluate single-threaded: never more threads than asked for; and with
       slow evaluations the other threads of the team get starts */
    assert_int_equal(whole.threads, threads > 1 ? 1 : threads);
    if (slow) assert_true(threads > 1 ? whole.elsewhere > 0 : whole.elsewhere == 0);
    free(whole.rows);
  }
  free(serial.rows);
}

static void test_concurrent_starts_slsqp(void **state) {
  (void)state;
  minimize_case(LHD_OPT_SLSQP, 0);
  minimize_case(LHD_OPT_SLSQP, 1);
}

/* The same with evaluations slow enough that the starts surely overlap. */
static void test_concurrent_starts_overlap(void **state) {
  (void)state;
  slow = 1;
  minimize_case(LHD_OPT_SLSQP, 1);
  slow = 0;
}

static void test_concurrent_starts_mma_cobyla(void **state) {
  (void)state;
  minimize_case(LHD_OPT_MMA, 1);
  minimize_case(LHD_OPT_COBYLA, 0);
}

/* The Pareto sweep: its end points use every start (concurrently), its sweep points one each,
 * warm-started from their neighbour; the front and the history are those of the serial run
 * (serial_pareto: 4 starts, 6 points, the rows into *serial). */
static lhd_opt_settings serial_pareto(history *serial, lhd_opt_point **ref, size_t *n_ref) {
  lhd_opt_settings s;
  lhd_opt_settings_default(&s);
  s.starts = 4;
  s.threads = 1;
  s.record = record_run;
  s.record_user = serial;
  lhd_opt_problem p = problem(serial, 0, 1);
  assert_int_equal(lhd_opt_pareto(&p, &s, 6, ref, n_ref), LHD_OK);
  return s;
}

static void test_concurrent_starts_pareto(void **state) {
  (void)state;
  history serial = {0};
  lhd_opt_point *ref = NULL;
  size_t n_ref = 0;
  lhd_opt_settings s = serial_pareto(&serial, &ref, &n_ref);
  assert_true(n_ref >= 2);
  for (int threads = 1; threads <= 3; threads++) {
    history whole = {0};
    lhd_opt_settings c = s;
    c.threads = threads;
    c.record = count_records;
    lhd_opt_problem q = problem(&whole, 1, 1);
    lhd_opt_point *pts = NULL;
    size_t n = 0;
    assert_int_equal(lhd_opt_pareto(&q, &c, 6, &pts, &n), LHD_OK);
    assert_int_equal(n, n_ref);
    for (size_t i = 0; i < n; i++) assert_same_point(&pts[i], &ref[i]);
    assert_same_history(&whole, &serial);
    free(pts);
    free(whole.rows);
  }
  free(ref);
  free(serial.rows);
}

/* The stop flag, raised by an evaluation in the middle of the concurrent starts: every start
 * stops at its next evaluation, the result is marked interrupted, and the history holds every
 * evaluation made (as many as were recorded), in start order. */
static volatile sig_atomic_t stop_flag;
static atomic_size_t evaluations_before_stop;

static int stopping(void *ctx, const double *u, double f[2], double *g) {
  if (atomic_fetch_add(&evaluations_before_stop, 1) + 1 == 20) stop_flag = 1;
  return multimodal(ctx, u, f, g);
}

static void test_concurrent_starts_stop(void **state) {
  (void)state;
  for (int threads = 1; threads <= 3; threads++) {
    history whole = {0};
    lhd_opt_problem q = problem(&whole, 1, 0);
    q.eval = stopping;
    lhd_opt_settings c;
    lhd_opt_settings_default(&c);
    c.starts = 6;
    c.threads = threads;
    c.stop = &stop_flag;
    c.record = count_records;
    stop_flag = 0;
    evaluations_before_stop = 0;
    slow = 1;
    recorded = 0;
    lhd_opt_point best;
    assert_int_equal(lhd_opt_minimize(&q, &c, 0, NAN, 2, &best), LHD_OK);
    slow = 0;
    assert_true(best.interrupted);
    assert_int_equal(whole.n, recorded);
    assert_int_equal(whole.n, evaluations_before_stop);
    assert_int_equal(best.evaluations, whole.n);
    /* after the stop, each start in flight ends its gradient (2n = 4 evaluations), evaluates
       the point NLopt asks for next with its gradient (5) and judges its result (1) */
    assert_true(whole.n <= 20 + 10 * (size_t)threads);
    for (size_t i = 0; i < whole.n; i++) assert_int_equal(whole.rows[i].run, 2);
    free(whole.rows);
  }
}

/* ---- the starts as the tasks of a map (lhd_opt_problem.map), as under MPI: each task runs in
 * a child process of its own and only its record comes back, through a pipe, so that what the
 * record does not carry is lost; the result and the history must be the serial run's. */

static size_t record_rows;   /* rows a start's record holds */
static size_t stop_at;       /* the map leaves out the tasks from this one on */
static size_t loaded;        /* start contexts made from a record, in this process */
static size_t most_rows;     /* the most rows of a record loaded */

#define ROW_VALUES (sizeof(row) / sizeof(double))

static int save_part(void *ctx, void *start_ctx, double *values) {
  (void)ctx;
  history *part = start_ctx;
  int status = part->n <= record_rows ? LHD_OK : LHD_ERANGE;
  values[0] = (double)part->n;
  if (!status && part->n) memcpy(values + 1, part->rows, part->n * sizeof *part->rows);
  free(part->rows);
  free(part);
  return status;
}

static void *load_part(void *ctx, size_t run, const double *values) {
  history *part = open_part(ctx, run, 0);
  assert_non_null(part);
  part->n = part->cap = (size_t)values[0];
  part->rows = calloc(part->n + 1, sizeof *part->rows);
  assert_non_null(part->rows);
  memcpy(part->rows, values + 1, part->n * sizeof *part->rows);
  loaded++;
  if (part->n > most_rows) most_rows = part->n;
  return part;
}

static void transfer(int fd, void *data, size_t bytes, int out) {
  for (char *p = data; bytes;) {
    ssize_t done = out ? write(fd, p, bytes) : read(fd, p, bytes);
    if (done <= 0) {
      if (out) _exit(2);
      fail_msg("the child's record was cut short");
    }
    p += done;
    bytes -= (size_t)done;
  }
}

static int forked_map(void *user, size_t n, size_t n_values, int threads, lhd_opt_task_fn task,
                      void *job, int *status, double *values) {
  (void)user, (void)threads;
  for (size_t k = 0; k < n; k++) {
    if (k >= stop_at) return LHD_EINTERRUPTED;
    double *v = values + k * n_values;
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
      close(fd[0]);
      int st = task(job, k, v);
      transfer(fd[1], &st, sizeof st, 1);
      transfer(fd[1], v, n_values * sizeof *v, 1);
      _exit(0);
    }
    close(fd[1]);
    transfer(fd[0], &status[k], sizeof *status, 0);
    transfer(fd[0], v, n_values * sizeof *v, 0);
    close(fd[0]);
    int how;
    assert_int_equal(waitpid(child, &how, 0), child);
    assert_true(WIFEXITED(how) && WEXITSTATUS(how) == 0);
  }
  return LHD_OK;
}

static lhd_opt_problem mapped_problem(history *h, int analytic, size_t rows) {
  lhd_opt_problem p = problem(h, 1, analytic);
  p.map = forked_map;
  p.save_start = save_part;
  p.load_start = load_part;
  p.start_values = 1 + rows * ROW_VALUES;
  record_rows = rows;
  loaded = 0;
  return p;
}

/* Every start's record back from its process: the serial run's point and history; with
 * records too short for some starts' rows, those run again here, with the same results; a
 * map stopped after the first start gives the first start's result alone. */
static void map_case(enum lhd_opt_algorithm algorithm, int analytic) {
  history serial = {0};
  lhd_opt_point ref;
  lhd_opt_settings s = serial_run(algorithm, analytic, &serial, &ref);
  lhd_opt_settings c = s;
  c.record = count_records;
  size_t fits[2] = {serial.n, serial.n / s.starts}; /* every start's rows; the mean */
  for (int i = 0; i < 2; i++) {
    history whole = {0};
    stop_at = SIZE_MAX;
    lhd_opt_problem q = mapped_problem(&whole, analytic, fits[i]);
    lhd_opt_point best;
    assert_int_equal(lhd_opt_minimize(&q, &c, 0, NAN, 4, &best), LHD_OK);
    assert_same_point(&best, &ref);
    assert_same_history(&whole, &serial);
    if (i == 0) assert_int_equal(loaded, s.starts);
    else assert_true(loaded > 0 && loaded < s.starts); /* some starts ran again here */
    free(whole.rows);
  }
  history alone = {0}, whole = {0};
  lhd_opt_point first, best;
  first_start_run(&s, analytic, &alone, &first);
  stop_at = 1;
  lhd_opt_problem q = mapped_problem(&whole, analytic, serial.n);
  assert_int_equal(lhd_opt_minimize(&q, &c, 0, NAN, 4, &best), LHD_OK);
  assert_same_point(&best, &first);
  assert_same_history(&whole, &alone);
  free(alone.rows);
  free(whole.rows);
  free(serial.rows);
}

static void test_mapped_starts(void **state) {
  (void)state;
  map_case(LHD_OPT_SLSQP, 0);
  map_case(LHD_OPT_SLSQP, 1);
  map_case(LHD_OPT_COBYLA, 0);
}

/* The Pareto sweep with every sub-optimization through the map: the serial front and history. */
static void test_mapped_pareto(void **state) {
  (void)state;
  history serial = {0}, whole = {0};
  lhd_opt_point *ref = NULL, *pts = NULL;
  size_t n_ref = 0, n = 0;
  lhd_opt_settings c = serial_pareto(&serial, &ref, &n_ref);
  c.record = count_records;
  stop_at = SIZE_MAX;
  lhd_opt_problem q = mapped_problem(&whole, 1, serial.n);
  assert_int_equal(lhd_opt_pareto(&q, &c, 6, &pts, &n), LHD_OK);
  assert_int_equal(n, n_ref);
  for (size_t i = 0; i < n; i++) assert_same_point(&pts[i], &ref[i]);
  assert_same_history(&whole, &serial);
  free(pts);
  free(ref);
  free(whole.rows);
  free(serial.rows);
}

/* A record of lhd_opt_start_evaluations_max rows holds every start (none runs again here),
 * whether NLopt's budget ends the starts (a small max_evaluations) or convergence does (a
 * large one); returns the most rows a start had, *bound the record's rows. */
static size_t bounded_case(enum lhd_opt_algorithm algorithm, int analytic, size_t evaluations,
                           size_t *bound) {
  history whole = {0};
  lhd_opt_settings s;
  lhd_opt_settings_default(&s);
  s.algorithm = algorithm;
  s.gradient = analytic ? LHD_OPT_GRADIENT_ANALYTIC : LHD_OPT_GRADIENT_FINITE_DIFFERENCE;
  s.starts = 4;
  s.threads = 1;
  s.max_evaluations = evaluations;
  lhd_opt_problem q = problem(&whole, 1, 1);
  *bound = lhd_opt_start_evaluations_max(&q, &s);
  q = mapped_problem(&whole, 1, *bound);
  stop_at = SIZE_MAX;
  most_rows = 0;
  lhd_opt_point best;
  assert_int_equal(lhd_opt_minimize(&q, &s, 0, NAN, 0, &best), LHD_OK);
  assert_int_equal(loaded, s.starts);
  free(whole.rows);
  return most_rows;
}

static void test_start_record_bound(void **state) {
  (void)state;
  size_t bound;
  /* a budget that ends the starts: the bound is reached, less a few evaluations (NLopt's
     repeats of a point are not evaluated again) */
  size_t rows = bounded_case(LHD_OPT_SLSQP, 1, 20, &bound);
  assert_int_equal(bound, 20 / (2 * N + 1) + 1 + 2);
  assert_true(rows + 2 >= bound);
  rows = bounded_case(LHD_OPT_SLSQP, 0, 20, &bound);
  assert_int_equal(bound, (20 / (2 * N + 1) + 1) * (2 * N + 1) + 2);
  assert_true(rows + 2 * N + 2 >= bound);
  bounded_case(LHD_OPT_MMA, 1, 20, &bound);
  rows = bounded_case(LHD_OPT_COBYLA, 0, 20, &bound);
  assert_int_equal(bound, 20 + 2);
  assert_true(rows + 1 >= bound);
  /* analytic gradients with a large max_evaluations: a record of a fifth of it (2n + 1 = 5) */
  bounded_case(LHD_OPT_SLSQP, 1, 100000, &bound);
  assert_int_equal(bound, 100000 / (2 * N + 1) + 3);
}

/* A failure another process met alone (out of memory), as the problem's agree reports it: the
 * `peer_fails_at`-th agreement of the call says so. The call fails with LHD_ENOMEM, closes
 * every context it opened, and enters no map after the failed agreement. */
static size_t agreements, peer_fails_at, maps;

static int peer_agree(void *user, int failed) {
  (void)user;
  return ++agreements == peer_fails_at || failed;
}

static int counted_map(void *user, size_t n, size_t n_values, int threads, lhd_opt_task_fn task,
                       void *job, int *status, double *values) {
  maps++;
  return forked_map(user, n, n_values, threads, task, job, status, values);
}

static void test_peer_failure(void **state) {
  (void)state;
  /* the agreements of one call: its starts' memory, the map's, after the starts (also after
     a failure, which is then the call's status) */
  static const size_t maps_before[] = {0, 0, 1}, agreed[] = {1, 3, 3};
  for (size_t at = 1; at <= 3; at++) {
    history whole = {0};
    lhd_opt_settings s;
    lhd_opt_settings_default(&s);
    s.starts = 3;
    s.threads = 1;
    lhd_opt_problem q = mapped_problem(&whole, 1, 1000);
    q.map = counted_map;
    q.agree = peer_agree;
    stop_at = SIZE_MAX;
    agreements = maps = opened = closed = 0;
    peer_fails_at = at;
    lhd_opt_point best;
    assert_int_equal(lhd_opt_minimize(&q, &s, 0, NAN, 0, &best), LHD_ENOMEM);
    assert_int_equal(agreements, agreed[at - 1]);
    assert_int_equal(maps, maps_before[at - 1]);
    assert_int_equal(opened, closed);
    free(whole.rows);
  }
  /* the Pareto sweep: the first agreement is its front's memory */
  history whole = {0};
  lhd_opt_settings s;
  lhd_opt_settings_default(&s);
  lhd_opt_problem q = mapped_problem(&whole, 1, 1000);
  q.map = counted_map;
  q.agree = peer_agree;
  agreements = maps = 0;
  peer_fails_at = 1;
  lhd_opt_point *pts = NULL;
  size_t n = 0;
  assert_int_equal(lhd_opt_pareto(&q, &s, 4, &pts, &n), LHD_ENOMEM);
  assert_int_equal(maps, 0);
  assert_null(pts);
}

/* ISRES runs every start here (NLopt's random numbers run on across the starts), and so does a
 * map without save_start; the map then runs no task, so that the stop flag it agrees (here:
 * raises, as rank 0's Ctrl-C would) reaches the optimizer: the next minimization does not
 * run. */
static int stopping_map(void *user, size_t n, size_t n_values, int threads,
                        lhd_opt_task_fn task, void *job, int *status, double *values) {
  assert_int_equal(n, 0);
  stop_flag = 1;
  return counted_map(user, n, n_values, threads, task, job, status, values);
}

static void test_starts_here_agree_stop(void **state) {
  (void)state;
  for (int isres = 0; isres < 2; isres++) {
    history whole = {0};
    lhd_opt_settings s;
    lhd_opt_settings_default(&s);
    s.algorithm = isres ? LHD_OPT_ISRES : LHD_OPT_SLSQP;
    s.starts = 2;
    s.max_evaluations = 200;
    s.stop = &stop_flag;
    lhd_opt_problem q = mapped_problem(&whole, 1, 1000);
    if (!isres) q.save_start = NULL, q.load_start = NULL;
    q.map = stopping_map;
    maps = 0;
    stop_flag = 0;
    lhd_opt_point first, second;
    assert_int_equal(lhd_opt_minimize(&q, &s, 0, NAN, 0, &first), LHD_OK);
    assert_false(first.interrupted);
    assert_int_equal(maps, 1);
    assert_int_equal(loaded, 0);
    assert_int_equal(lhd_opt_minimize(&q, &s, 0, NAN, 1, &second), LHD_OK);
    assert_true(second.interrupted);
    assert_int_equal(second.evaluations, 1); /* the start point alone, no start ran */
    stop_flag = 0;
    free(whole.rows);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_concurrent_starts_slsqp),
      cmocka_unit_test(test_concurrent_starts_overlap),
      cmocka_unit_test(test_concurrent_starts_mma_cobyla),
      cmocka_unit_test(test_concurrent_starts_pareto),
      cmocka_unit_test(test_concurrent_starts_stop),
      cmocka_unit_test(test_mapped_starts),
      cmocka_unit_test(test_mapped_pareto),
      cmocka_unit_test(test_start_record_bound),
      cmocka_unit_test(test_peer_failure),
      cmocka_unit_test(test_starts_here_agree_stop),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
