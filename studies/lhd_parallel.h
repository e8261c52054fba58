/* lhd_parallel.h - independent evaluations shared between the processes of an MPI job
 * (docs/mpi.md), and the same code path without MPI.
 *
 * A run started by an MPI launcher (mpirun, srun: detected by the variables they set) has
 * several processes, the ranks; every rank reads the same inputs and takes the same path
 * through a command, and the loops of independent evaluations go through lhd_parallel_map,
 * which gives each rank a share and hands every rank all the results in index order. Rank 0
 * alone writes files, journals and prints. Anything else (a plain run, a build without MPI, a
 * program that never calls lhd_parallel_init) is one rank of one, and lhd_parallel_map is an
 * OpenMP loop over the tasks.
 *
 * Results do not depend on the number of ranks or threads: a task's record is what its task
 * function computed, whichever rank ran it, and records are delivered by index. That holds bit
 * for bit when the ranks run the same binary on the same kind of processor (the maths
 * libraries pick their kernels by processor). Every rank must make the same calls with the
 * same arguments in the same order (they are collective); MPI itself is called from the
 * thread that called lhd_parallel_init only (MPI_THREAD_FUNNELED).
 */
#ifndef LHD_PARALLEL_H
#define LHD_PARALLEL_H

#include <signal.h>
#include <stddef.h>

#include "lhd_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Join the MPI job when the process was started by an MPI launcher and the library was built
 * with MPI; otherwise do nothing. Under MPI, when OMP_NUM_THREADS is not set, the OpenMP
 * default becomes the node's processors shared among the node's ranks (at least 1, at most
 * the processors this rank may run on), so that `mpirun -n 2` on two cores does not
 * oversubscribe them. Call once, from main, before any other call of this header.
 * Errors: LHD_EIO (MPI could not be initialized; diag says why), LHD_EINVAL (started as one
 * of several processes of an MPI job by a library built without MPI). */
int lhd_parallel_init(int *argc, char ***argv, lhd_diag *diag);

/* Leave the MPI job (no-op without one) and return rank 0's `status` on every rank: the exit
 * status of the whole job. */
int lhd_parallel_finalize(int status);

/* This process's rank (0 without MPI) and the number of ranks (1 without MPI). */
int lhd_parallel_rank(void);
int lhd_parallel_size(void);

/* Rank 0's `value` on every rank (collective; identity without MPI). */
int lhd_parallel_agree(int value);

/* 1 on every rank when `flag` is nonzero on any rank, else 0 (collective; without MPI, flag
 * != 0): for failures one rank alone may meet, such as running out of memory. */
int lhd_parallel_any(int flag);

/* Rank 0's `bytes` bytes at data copied into data on every rank (collective; no-op without
 * MPI). Errors: LHD_EIO (the MPI call failed). */
int lhd_parallel_broadcast(void *data, size_t bytes);

/* Task `index`: fill values[n_values]; 0, or a status with its reason in *why. Called from
 * any OpenMP thread of any rank, concurrently. */
typedef int (*lhd_parallel_task_fn)(void *user, size_t index, double *values, lhd_diag *why);

/* Task `index` finished with `status` and values (rank 0 only; calls are serialized). Without
 * MPI it is called as each task finishes, from the thread that ran it; with MPI, from the
 * calling thread after each batch, in index order. */
typedef void (*lhd_parallel_done_fn)(void *user, size_t index, int status, const double *values);

typedef struct {
  size_t n;                   /* tasks */
  size_t n_values;            /* doubles per task's record */
  const unsigned char *skip;  /* [n] nonzero: task not run (its outputs untouched); the same on
                                 every rank (broadcast it); NULL runs all */
  int threads;                /* OpenMP threads of this rank, 0 = the OpenMP default */
  lhd_parallel_task_fn task;
  lhd_parallel_done_fn done;  /* may be NULL */
  void *user;                 /* passed to task and done */
  const volatile sig_atomic_t *stop; /* rank 0's stop flag (may be NULL): once set, no further
                                        task (without MPI) or batch (with MPI) starts */
} lhd_parallel_map_spec;

/* Run the tasks not skipped and give every rank their records: status[k], values[k *
 * n_values ...] and, when reason is not NULL, reason[k] (a copy of the task's reason text for
 * a failed task, to be freed; NULL for a task that succeeded); the records of skipped tasks
 * and of tasks a stop left out are untouched. Under MPI the tasks go to the ranks in batches
 * (16 tasks per thread of the widest rank, fewer when the tasks are fewer), interleaved by
 * index, each batch gathered by every rank before the next starts, so a killed job loses at
 * most a batch. Errors: LHD_EINVAL (NULL spec, task or outputs), LHD_EINTERRUPTED (stopped),
 * LHD_ENOMEM, LHD_ERANGE (under MPI, a record over INT_MAX bytes), LHD_EIO (an MPI call
 * failed); the same on every rank. A failing task is not an error of the call. */
int lhd_parallel_map(const lhd_parallel_map_spec *spec, int *status, double *values,
                     char **reason);

#ifdef __cplusplus
}
#endif

#endif
