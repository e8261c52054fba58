/* The distributed map (studies/lhd_parallel.h) and the journal-backed plan evaluation on top of
 * it (lhd_plan_run.h). ctest runs this program twice: alone (one rank) and under `mpirun -n 2`
 * when lhdopt was built with MPI; every rank checks the same things.
 *  - tasks whose values are known functions of their index (k, sqrt k): every rank receives
 *    every record at its index, whatever rank computed it; under two ranks both took a share;
 *  - a failing task (every fifth) carries its status and its own reason text on every rank;
 *  - skipped tasks never run and keep their records; done() runs on rank 0 once per task
 *    that ran, in index order under MPI;
 *  - a stop flag set before the call runs nothing and returns LHD_EINTERRUPTED;
 *  - the quarter-car plan: values of a run without a journal (the reference, one thread)
 *    equal those of a run that takes half the designs from a journal written by rank 0, bit
 *    for bit, and the journal ends holding each design once.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_doe_run.h"
#include "lhd_error.h"
#include "lhd_journal.h"
#include "lhd_optimization_file.h"
#include "lhd_parallel.h"
#include "lhd_plan_run.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

#define N_TASKS 37
#define N_VALUES 3

typedef struct {
  const unsigned char *skip;
  size_t done_calls, last_done;
  int done_in_order;
} map_user;

static int index_task(void *user, size_t k, double *v, lhd_diag *why) {
  const map_user *u = user;
  if (u->skip && u->skip[k]) {
    lhd_diag_set(why, "skipped task %zu ran", k);
    return LHD_EINVAL;
  }
  v[0] = (double)k;
  v[1] = sqrt((double)k);
  v[2] = (double)lhd_parallel_rank(); /* who ran it: the distribution itself is under test */
  if (k % 5 == 3) {
    lhd_diag_set(why, "task %zu fails on purpose", k);
    return LHD_ENUMERIC;
  }
  return LHD_OK;
}

static void count_done(void *user, size_t k, int status, const double *v) {
  map_user *u = user;
  (void)status;
  assert_true(v[0] == (double)k);
  if (u->done_calls && k <= u->last_done) u->done_in_order = 0;
  u->last_done = k;
  u->done_calls++;
}

static void test_map_index_order_and_failures(void **state) {
  (void)state;
  int status[N_TASKS];
  double values[N_TASKS * N_VALUES];
  char *reason[N_TASKS] = {0};
  unsigned char skip[N_TASKS] = {0};
  for (size_t k = 0; k < N_TASKS; k++) {
    skip[k] = k % 7 == 6;
    status[k] = -1;
    for (size_t q = 0; q < N_VALUES; q++) values[k * N_VALUES + q] = -1.0;
  }
  map_user u = {.skip = skip, .done_in_order = 1};
  lhd_parallel_map_spec spec = {.n = N_TASKS, .n_values = N_VALUES, .skip = skip,
                                .threads = 2, .task = index_task, .done = count_done,
                                .user = &u};
  assert_int_equal(lhd_parallel_map(&spec, status, values, reason), LHD_OK);
  size_t ran = 0, by_rank[2] = {0, 0};
  for (size_t k = 0; k < N_TASKS; k++) {
    const double *v = values + k * N_VALUES;
    if (skip[k]) { /* untouched */
      assert_int_equal(status[k], -1);
      assert_true(v[0] == -1.0 && v[1] == -1.0 && v[2] == -1.0);
      assert_null(reason[k]);
      continue;
    }
    ran++;
    assert_true(v[0] == (double)k);
    assert_true(v[1] == sqrt((double)k));
    assert_true(v[2] >= 0 && v[2] < lhd_parallel_size() && v[2] < 2);
    by_rank[(size_t)v[2]]++;
    if (k % 5 == 3) {
      char want[64];
      snprintf(want, sizeof want, "task %zu fails on purpose", k);
      assert_int_equal(status[k], LHD_ENUMERIC);
      assert_non_null(reason[k]);
      assert_string_equal(reason[k], want);
    } else {
      assert_int_equal(status[k], LHD_OK);
      assert_null(reason[k]);
    }
    free(reason[k]);
  }
  assert_int_equal(ran, N_TASKS - N_TASKS / 7);
  if (lhd_parallel_size() > 1) assert_true(by_rank[0] > 0 && by_rank[1] > 0);
  if (lhd_parallel_rank() == 0) {
    assert_int_equal(u.done_calls, ran);
    if (lhd_parallel_size() > 1) assert_true(u.done_in_order);
  } else {
    assert_int_equal(u.done_calls, 0);
  }
}

static void test_map_stop(void **state) {
  (void)state;
  volatile sig_atomic_t stop = 1;
  int status[N_TASKS];
  double values[N_TASKS * N_VALUES];
  for (size_t k = 0; k < N_TASKS; k++) status[k] = -1;
  map_user u = {.done_in_order = 1};
  lhd_parallel_map_spec spec = {.n = N_TASKS, .n_values = N_VALUES, .task = index_task,
                                .done = count_done, .user = &u, .stop = &stop};
  assert_int_equal(lhd_parallel_map(&spec, status, values, NULL), LHD_EINTERRUPTED);
  for (size_t k = 0; k < N_TASKS; k++) assert_int_equal(status[k], -1);
  assert_int_equal(u.done_calls, 0);
}

static void test_agree_and_broadcast(void **state) {
  (void)state;
  int mine = 100 + lhd_parallel_rank();
  assert_int_equal(lhd_parallel_agree(mine), 100);
  double data[3] = {1.5, 2.5, (double)lhd_parallel_rank()};
  assert_int_equal(lhd_parallel_broadcast(data, sizeof data), LHD_OK);
  assert_true(data[0] == 1.5 && data[1] == 2.5 && data[2] == 0.0);
}

/* The quarter car on one road, 12 LHS designs of its suspension. Rank 0 writes the study;
 * the agreement after it is the other ranks' wait for the file. */
static void test_plan_journal_skip(void **state) {
  (void)state;
  char vpath[1024], text[4096];
  snprintf(text, sizeof text,
           "name: qc-parallel\nvehicle: %s\nensemble:\n  scenarios:\n"
           "    - {name: c36, load_case: empty, road: C, speed_kmh: 36, hours: 8}\n"
           "doe:\n  method: lhs\n  points: 12\n  seed: 5\n  variables:\n"
           "    - {param: suspension.kz, lower: 8000, upper: 40000}\n"
           "    - {param: suspension.cz, lower: 300, upper: 3000}\n",
           bundled_vehicle("quarter-car.yaml", vpath, sizeof vpath));
  if (lhd_parallel_rank() == 0) {
    write_text_file("parallel-study.yaml", text);
    remove("parallel-journal.txt");
  }
  lhd_parallel_agree(0);
  lhd_study st;
  lhd_doe d;
  lhd_diag diag;
  assert_int_equal(lhd_study_file_load("parallel-study.yaml", &st, &diag), LHD_OK);
  assert_int_equal(lhd_doe_file_load("parallel-study.yaml", &st, &d, &diag), LHD_OK);
  double *x = NULL;
  size_t n = 0;
  assert_int_equal(lhd_doe_plan(&d, &x, &n, &diag), LHD_OK);
  assert_int_equal(n, 12);
  const uint64_t hash = 0x5eedull;
  lhd_run_control one = {.threads = 1};
  lhd_plan_result ref, half, all;
  assert_int_equal(lhd_plan_evaluate(&d.problem, x, n, NULL, 0, &one, &ref, &diag), LHD_OK);
  assert_int_equal(lhd_plan_evaluate(&d.problem, x, n / 2, "parallel-journal.txt", hash, NULL,
                                     &half, &diag),
                   LHD_OK);
  assert_int_equal(half.resumed, 0);
  assert_int_equal(lhd_plan_evaluate(&d.problem, x, n, "parallel-journal.txt", hash, NULL, &all,
                                     &diag),
                   LHD_OK);
  /* every rank learns what rank 0's journal held and holds every value */
  assert_int_equal(all.resumed, n / 2);
  assert_memory_equal(all.values, ref.values, n * ref.n_values * sizeof *ref.values);
  assert_memory_equal(all.status, ref.status, n * sizeof *ref.status);
  for (size_t k = 0; k < n; k++) assert_int_equal(ref.status[k], LHD_OK);
  lhd_parallel_agree(0); /* rank 0 has closed the journal */
  lhd_journal *j;
  assert_int_equal(lhd_journal_open("parallel-journal.txt", hash, &j), LHD_OK);
  assert_int_equal(lhd_journal_count(j), n);
  lhd_journal_close(j);
  lhd_parallel_agree(0); /* nobody reads it any more */
  lhd_plan_result_free(&ref);
  lhd_plan_result_free(&half);
  lhd_plan_result_free(&all);
  free(x);
  lhd_study_free(&st);
}

int main(int argc, char **argv) {
  if (lhd_parallel_init(&argc, &argv, NULL)) return 1;
  assert_int_equal(enter_scratch_dir(), 0);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_map_index_order_and_failures),
      cmocka_unit_test(test_map_stop),
      cmocka_unit_test(test_agree_and_broadcast),
      cmocka_unit_test(test_plan_journal_skip),
  };
  int failures = cmocka_run_group_tests(tests, NULL, NULL);
  /* a failure on any rank fails the job: mpirun reports the first nonzero exit */
  lhd_parallel_finalize(0);
  return failures != 0;
}
