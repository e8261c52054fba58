#define _POSIX_C_SOURCE 200809L
#include "cli_threads.h"

#include <malloc.h>
#include <stdlib.h>
#include <unistd.h>

/* from OpenBLAS (not in every cblas.h: Debian's alternatives may select another one) */
void openblas_set_num_threads(int num_threads);

/* Freed memory glibc may keep before it returns heap to the system, and the smallest block it
 * maps on its own (32 MB: glibc's largest mmap threshold on 64-bit systems). */
#define KEEP_HEAP_BYTES (32 << 20)

void cli_threads_single_blas(char **argv) {
  /* Both are read when the libraries load, hence set before the re-execution. libgomp's idle
   * threads spin for a while before they sleep (OMP_WAIT_POLICY active by default); on a
   * loaded two-core machine they steal the core the working thread needs, and two threads ran
   * 1.7-3.4x slower than one. Passive threads sleep at once; the user's setting is kept. */
  int exec = 0;
  if (!getenv("OMP_WAIT_POLICY") && setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0) exec = 1;
  if (!getenv("OPENBLAS_NUM_THREADS") && setenv("OPENBLAS_NUM_THREADS", "1", 1) == 0) exec = 1;
  if (exec) execv("/proc/self/exe", argv); /* returns only on failure */
  openblas_set_num_threads(1);
  /* An evaluation allocates and frees a few hundred kB of work arrays; with glibc's default
   * 128 kB thresholds every call trimmed the heap and faulted the pages back in (180 page
   * faults and 40 % of the time of an ensemble of the rolling-tyre R1700G). */
  mallopt(M_TRIM_THRESHOLD, KEEP_HEAP_BYTES);
  mallopt(M_MMAP_THRESHOLD, KEEP_HEAP_BYTES);
}
