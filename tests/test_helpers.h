/* test_helpers.h - small helpers shared by the unit tests (header-only, static). */
#ifndef LHD_TEST_HELPERS_H
#define LHD_TEST_HELPERS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Relative closeness |a - b| <= tol * max(|b|, floor). */
static inline int close_rel(double a, double b, double tol, double floor_) {
  double scale = fabs(b) > floor_ ? fabs(b) : floor_;
  return fabs(a - b) <= tol * scale;
}

#define assert_close(a, b, tol)                                                            \
  do {                                                                                     \
    double a_ = (a), b_ = (b);                                                             \
    if (!close_rel(a_, b_, (tol), 1e-300)) {                                               \
      print_error("%s = %.17g, expected %.17g (rel tol %g)\n", #a, a_, b_, (double)(tol)); \
      fail();                                                                              \
    }                                                                                      \
  } while (0)

#define assert_close_abs(a, b, tol)                                                          \
  do {                                                                                       \
    double a_ = (a), b_ = (b);                                                               \
    if (!(fabs(a_ - b_) <= (tol))) {                                                         \
      print_error("%s = %.17g, expected %.17g (abs tol %g)\n", #a, a_, b_, (double)(tol));   \
      fail();                                                                                \
    }                                                                                        \
  } while (0)

/* Path of a bundled vehicle file in the source tree. */
static inline const char *bundled_vehicle(const char *name, char *buf, size_t size) {
  snprintf(buf, size, "%s/studies/vehicles/%s", LHD_SOURCE_DIR, name);
  return buf;
}

/* Make the test's scratch directory (build/tests/scratch_<test>) the working directory, so the
 * files a test writes never land in the source tree. Returns 0 on success. */
static inline int enter_scratch_dir(void) {
  mkdir(LHD_TEST_SCRATCH, 0777);
  return chdir(LHD_TEST_SCRATCH);
}

/* Write text to path; returns path. */
static inline const char *write_text_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) return NULL;
  fputs(text, f);
  fclose(f);
  return path;
}

#ifdef LHD_RESPONSE_H
/* Index of the constraint output called `name` (lhd_response_outputs); fails the test if none. */
static inline size_t output_index(const lhd_output *outs, size_t n, const char *name) {
  for (size_t i = 0; i < n; i++)
    if (!strcmp(outs[i].name, name)) return i;
  fail_msg("no output %s", name);
  return 0;
}
#endif

#endif
