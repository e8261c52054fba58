/* fuzz_accel_csv.c - libFuzzer harness of the accelerometer CSV reader (lhd_accel_csv_open and
 * lhd_accel_csv_read to the end): each input is read twice, with the rate from its `t` column
 * in blocks of 1-61 samples (the size chosen by the input's length, so that rows straddle block
 * ends) and with a given rate of 500 Hz (at least 250 Hz) in blocks of 4096; then both again
 * with missing samples interpolated (in g) and split. Any bytes must give samples or a located
 * error, without a crash, a leak, undefined behaviour or a hang. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "fuzz_input.h"
#include "lhd_accel_csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define BLOCK_MAX 4096

static void read_all(const char *path, const lhd_accel_csv_options *options,
                     const lhd_accel_csv_reading *reading, size_t block) {
  static double ax[BLOCK_MAX], ay[BLOCK_MAX], az[BLOCK_MAX];
  lhd_accel_csv *reader = NULL;
  lhd_diag diag = {0};
  int status = lhd_accel_csv_open_with(path, options, reading, &reader, &diag);
  fuzz_check_diag("lhd_accel_csv_open", path, status, diag.text);
  if (status == LHD_OK) {
    /* the rate the caller designs its filters for: finite, positive, not below the minimum */
    double rate = lhd_accel_csv_rate(reader);
    if (!(rate > 0) || !isfinite(rate) || rate < options->min_rate_hz * (1 - 1e-9)) {
      char detail[96];
      snprintf(detail, sizeof detail, "sample rate %g Hz", rate);
      fuzz_fail("lhd_accel_csv_rate", path, status, detail);
    }
    size_t total = 0, count = 0;
    do {
      lhd_diag_clear(&diag);
      status = lhd_accel_csv_read(reader, ax, ay, az, block, &count, &diag);
      fuzz_check_diag("lhd_accel_csv_read", path, status, diag.text);
      if (count > block) fuzz_fail("lhd_accel_csv_read", path, status, "more samples than asked");
      for (size_t i = 0; i < count; i++)
        if (!isfinite(ax[i]) || !isfinite(ay[i]) || !isfinite(az[i]))
          fuzz_fail("lhd_accel_csv_read", path, status, "a sample that is not finite");
      total += count;
    } while (status == LHD_OK && count > 0);
    if (status == LHD_OK && total != lhd_accel_csv_rows(reader))
      fuzz_fail("lhd_accel_csv_rows", path, status, "row count differs from the samples read");
  }
  lhd_accel_csv_close(reader);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_write_input("accel.csv", data, size);
  const lhd_accel_csv_options from_t = {.rate_hz = 0, .min_rate_hz = 0};
  const lhd_accel_csv_options given = {.rate_hz = 500, .min_rate_hz = 250};
  const lhd_accel_csv_reading interpolate = {LHD_ACCEL_UNIT_G, LHD_ACCEL_GAPS_INTERPOLATE};
  const lhd_accel_csv_reading split = {LHD_ACCEL_UNIT_AUTO, LHD_ACCEL_GAPS_SPLIT};
  read_all(path, &from_t, NULL, 1 + size % 61);
  read_all(path, &given, NULL, BLOCK_MAX);
  read_all(path, &from_t, &interpolate, 1 + size % 61);
  read_all(path, &given, &split, BLOCK_MAX);
  return 0;
}
