/* cli_threads.h - thread set-up of the lhdopt programs (the CLI and the benchmarks). It
 * re-executes the process, which a library must not do: programs call it, the library never.
 *
 * lhdopt parallelizes with OpenMP across scenarios and designs and makes many small LAPACK
 * calls from those threads. Debian's default OpenBLAS (the pthread build) starts its own thread
 * pool when the library loads; those threads compete with lhdopt's even after
 * openblas_set_num_threads(1), and a two-thread run measured 2.4x slower than with the pool
 * never started (bench_response, r1700g: 104 vs 370 ensembles/s). The pool size is read from
 * OPENBLAS_NUM_THREADS only at load time, hence the re-execution below.
 */
#ifndef LHD_CLI_THREADS_H
#define LHD_CLI_THREADS_H

/* Call first thing in main(). When OPENBLAS_NUM_THREADS or OMP_WAIT_POLICY is not set, set it
 * (1 thread; PASSIVE: idle OpenMP threads sleep instead of spinning) and re-execute the program
 * (/proc/self/exe) with the same arguments; if that fails, or the user set both, just limit
 * OpenBLAS to one thread and return. It also lets glibc keep up to
 * 32 MB of freed heap, so that the work arrays of repeated evaluations are not returned to the
 * system and faulted back in on every call. */
void cli_threads_single_blas(char **argv);

#endif
