/* fuzz_study.c - libFuzzer harness of the study file loaders: lhd_study_file_load and, when the
 * study loads, every section loader of the same file (optimization with its time domain,
 * doe, sensitivity, retrofit: studies/lhd_optimization_file.h; simulation:
 * studies/lhd_simulation_file.h, with the bucket of each load case; cycles:
 * studies/lhd_cycle_file.h). The input is written next to a link `vehicles` to the bundled
 * vehicles, so the bundled studies (the seeds, ./setup.sh fuzz) reach their sections. Any bytes must give a
 * result or a located error, without a crash, a leak, undefined behaviour or a hang. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "lhd_cycle_file.h"
#include "lhd_optimization_file.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  fuzz_dir(1);
  return 0;
}

/* The sections of a loaded study; their structs own no memory (fixed arrays) except the
 * simulation spec. Each is zeroed first, as a caller may rely on. */
static void load_sections(const char *path, const lhd_study *study) {
  lhd_diag diag = {0};
  lhd_optimization *opt = calloc(1, sizeof *opt);
  lhd_doe *doe = calloc(1, sizeof *doe);
  lhd_sensitivity_study *sens = calloc(1, sizeof *sens);
  lhd_retrofit_study *retro = calloc(1, sizeof *retro);
  if (!opt || !doe || !sens || !retro) abort();
  int status = lhd_optimization_file_load(path, study, opt, &diag);
  fuzz_check_diag("lhd_optimization_file_load", path, status, diag.text);
  lhd_diag_clear(&diag);
  status = lhd_doe_file_load(path, study, doe, &diag);
  fuzz_check_diag("lhd_doe_file_load", path, status, diag.text);
  lhd_diag_clear(&diag);
  status = lhd_sensitivity_file_load(path, study, sens, &diag);
  fuzz_check_diag("lhd_sensitivity_file_load", path, status, diag.text);
  lhd_diag_clear(&diag);
  status = lhd_retrofit_file_load(path, study, retro, &diag);
  fuzz_check_diag("lhd_retrofit_file_load", path, status, diag.text);
  lhd_optimization_free(opt); /* its time_domain section owns a simulation spec */
  free(opt);
  free(doe);
  free(sens);
  free(retro);

  lhd_simulation_spec spec;
  memset(&spec, 0, sizeof spec);
  lhd_diag_clear(&diag);
  status = lhd_simulation_file_load(path, &study->vehicle, &spec, &diag);
  fuzz_check_diag("lhd_simulation_file_load", path, status, diag.text);
  if (status == LHD_OK && spec.has_bucket) {
    for (size_t lc = 0; lc < study->vehicle.n_load_cases; lc++) {
      lhd_simulate_bucket bucket;
      lhd_diag_clear(&diag);
      status = lhd_simulation_file_bucket(&spec, &study->vehicle, lc, &bucket, &diag);
      if (status && !diag.text[0])
        fuzz_fail("lhd_simulation_file_bucket", path, status, "failed without a message");
    }
  }
  lhd_simulation_file_free(&spec);

  lhd_cycle_set cycles;
  lhd_diag_clear(&diag);
  status = lhd_cycle_file_load(path, study, &cycles, &diag);
  fuzz_check_diag("lhd_cycle_file_load", path, status, diag.text);
  lhd_cycle_set_free(&cycles);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_write_input("study.yaml", data, size);
  lhd_study study;
  memset(&study, 0, sizeof study);
  lhd_diag diag = {0};
  int status = lhd_study_file_load(path, &study, &diag);
  fuzz_check_diag("lhd_study_file_load", path, status, diag.text);
  if (status == LHD_OK) load_sections(path, &study);
  lhd_study_free(&study); /* safe after a failure too (the out argument was zeroed) */
  return 0;
}
