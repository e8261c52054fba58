/* bench_timing.h - clocks and the median of the benchmark programs (header-only, static). */
#ifndef LHD_BENCH_TIMING_H
#define LHD_BENCH_TIMING_H

#include <stddef.h>
#include <stdlib.h>
#include <time.h>

/* Most timed blocks a median is taken over. */
#define BENCH_BLOCKS_MAX 99

/* Wall-clock time, s. */
static inline double bench_wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the process (all threads), s: what the one-thread figures are taken in, so that
 * they hold on a machine shared with other work. */
static inline double bench_cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_compare_doubles(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The median of v[0 .. n) (n >= 1; v is sorted in place). */
static inline double bench_median(double *v, size_t n) {
  qsort(v, n, sizeof *v, bench_compare_doubles);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
