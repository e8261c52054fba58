#define _POSIX_C_SOURCE 200809L
#include "lhd_parallel.h"

#include <limits.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#ifdef LHD_HAVE_MPI
#include <mpi.h>
#endif

/* Tasks per OpenMP thread of the widest rank in one batch under MPI. The ranks wait for the
 * slowest at the end of each batch, a wait of about one task whatever the batch's length, so
 * longer batches waste a smaller share; with doe designs of 5 ms a batch is 80 ms of work per
 * thread, and a killed job loses under a second of work. (Not tuned by measurement: the shared
 * machine's load scattered the times more than the batch size changed them.) */
#define TASKS_PER_THREAD 16

static int g_rank = 0, g_size = 1;
#ifdef LHD_HAVE_MPI
static int g_active = 0; /* between MPI_Init_thread and MPI_Finalize */
#endif

int lhd_parallel_rank(void) { return g_rank; }
int lhd_parallel_size(void) { return g_size; }

static char *copy_text(const char *text) {
  size_t len = strlen(text) + 1;
  char *copy = malloc(len);
  if (copy) memcpy(copy, text, len);
  return copy;
}

/* One rank: the tasks across the OpenMP team, done() as each finishes. */
static int map_local(const lhd_parallel_map_spec *s, int *status, double *values,
                     char **reason) {
  int out_of_memory = 0, stopped = 0;
  int team = s->threads > 0 ? s->threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (size_t k = 0; k < s->n; k++) {
    if (s->skip && s->skip[k]) continue;
    if (s->stop && *s->stop) {
#pragma omp atomic write
      stopped = 1;
      continue;
    }
    lhd_diag why = {0};
    double *v = values + k * s->n_values;
    status[k] = s->task(s->user, k, v, &why);
    if (reason && status[k] && !(reason[k] = copy_text(lhd_diag_text(&why, status[k])))) {
#pragma omp atomic write
      out_of_memory = 1;
    }
    if (s->done) {
#pragma omp critical(lhd_parallel_done)
      s->done(s->user, k, status[k], v);
    }
  }
  return out_of_memory ? LHD_ENOMEM : stopped ? LHD_EINTERRUPTED : LHD_OK;
}

/* The variables an MPI launcher sets in the processes it starts (Open MPI, MPICH/Hydra and
 * Slurm's PMI, PMIx). A plain run has none and never touches MPI. */
static int launched_by_mpi(void) {
  static const char *const names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (getenv(names[i])) return 1;
  return 0;
}

#ifdef LHD_HAVE_MPI

/* Wait for a request without occupying a core: Open MPI's blocking calls poll at full speed,
 * which on a machine with as many ranks as cores takes the core a rank's own threads need. */
static int wait_quietly(MPI_Request *request) {
  long pause_ns = 20000;
  for (;;) {
    int done = 0;
    if (MPI_Test(request, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS) return LHD_EIO;
    if (done) return LHD_OK;
    struct timespec t = {0, pause_ns};
    nanosleep(&t, NULL);
    if (pause_ns < 1000000) pause_ns *= 2;
  }
}

static int broadcast(void *data, size_t bytes) {
  unsigned char *p = data;
  while (bytes) { /* MPI counts are int */
    int chunk = bytes > (1u << 30) ? 1 << 30 : (int)bytes;
    MPI_Request rq;
    if (MPI_Ibcast(p, chunk, MPI_BYTE, 0, MPI_COMM_WORLD, &rq) != MPI_SUCCESS ||
        wait_quietly(&rq))
      return LHD_EIO;
    p += chunk;
    bytes -= (size_t)chunk;
  }
  return LHD_OK;
}

/* A task's record on the wire: values, status, reason text (as long as an lhd_diag's, so a
 * reason reads the same whichever rank found it). */
#define REASON_BYTES LHD_DIAG_TEXT_MAX

typedef struct {
  size_t n_values, bytes;
} record_layout;

static record_layout layout_of(size_t n_values) {
  return (record_layout){n_values, n_values * sizeof(double) + sizeof(int64_t) + REASON_BYTES};
}

static void pack(const record_layout *l, unsigned char *rec, int status, const double *values,
                 const char *reason) {
  int64_t s = status;
  memcpy(rec, values, l->n_values * sizeof *values);
  memcpy(rec + l->n_values * sizeof *values, &s, sizeof s);
  char *text = (char *)rec + l->n_values * sizeof *values + sizeof s;
  size_t len = strlen(reason);
  if (len >= REASON_BYTES) len = REASON_BYTES - 1;
  memcpy(text, reason, len);
  text[len] = '\0';
}

/* A batch is counted in records (MPI counts are int; a batch's bytes may not be): the type of
 * one record. */
static int record_type(const record_layout *l, MPI_Datatype *type) {
  if (MPI_Type_contiguous((int)l->bytes, MPI_BYTE, type) != MPI_SUCCESS) return LHD_EIO;
  if (MPI_Type_commit(type) == MPI_SUCCESS) return LHD_OK;
  MPI_Type_free(type);
  return LHD_EIO;
}

static int map_mpi(const lhd_parallel_map_spec *s, int *status, double *values, char **reason) {
  record_layout lay = layout_of(s->n_values);
  if (lay.bytes > INT_MAX) return LHD_ERANGE; /* the same on every rank: n_values is */
  int team = s->threads > 0 ? s->threads : omp_get_max_threads(), widest = team;
  MPI_Request rq;
  MPI_Datatype rec_type;
  if (MPI_Iallreduce(&team, &widest, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &rq) != MPI_SUCCESS ||
      wait_quietly(&rq) || record_type(&lay, &rec_type))
    return LHD_EIO;
  size_t size = (size_t)g_size, rank = (size_t)g_rank, n_todo = 0;
  for (size_t k = 0; k < s->n; k++) n_todo += !s->skip || !s->skip[k];
  /* no longer a batch than the tasks need: records can be large (optimize's starts carry
     their history) and every rank receives the whole batch */
  size_t per_rank = (size_t)widest * TASKS_PER_THREAD, fair = (n_todo + size - 1) / size;
  if (fair < per_rank) per_rank = fair ? fair : 1;
  size_t batch = per_rank * size, queued = 0;
  size_t *todo = malloc((s->n ? s->n : 1) * sizeof *todo);
  unsigned char *mine = calloc(per_rank, lay.bytes), *all = calloc(batch, lay.bytes);
  /* every rank takes the same batches: a failure on one rank only is noted and agreed at the
     end, never a reason to leave the loop alone */
  int out_of_memory = lhd_parallel_any(!todo || !mine || !all), stopped = 0, io_failed = 0;
  for (size_t k = 0; k < s->n && !out_of_memory; k++)
    if (!s->skip || !s->skip[k]) todo[queued++] = k;
  for (size_t first = 0; first < n_todo && !out_of_memory && !io_failed; first += batch) {
    if ((stopped = lhd_parallel_agree(s->stop && *s->stop))) break;
    /* this rank's share of the batch: positions first + rank + j * size */
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
    for (size_t j = 0; j < per_rank; j++) {
      size_t at = first + rank + j * size;
      if (at >= n_todo) continue;
      double *v = values + todo[at] * s->n_values;
      lhd_diag why = {0};
      int st = s->task(s->user, todo[at], v, &why);
      pack(&lay, mine + j * lay.bytes, st, v, st ? lhd_diag_text(&why, st) : "");
    }
    if (MPI_Iallgather(mine, (int)per_rank, rec_type, all, (int)per_rank, rec_type,
                       MPI_COMM_WORLD, &rq) != MPI_SUCCESS ||
        wait_quietly(&rq)) {
      io_failed = 1;
      break;
    }
    /* rank r's slot j is position first + r + j * size: delivered in index order */
    for (size_t at = first; at < first + batch && at < n_todo; at++) {
      size_t k = todo[at], r = (at - first) % size, j = (at - first) / size;
      const unsigned char *rec = all + (r * per_rank + j) * lay.bytes;
      const char *text = (const char *)rec + s->n_values * sizeof(double) + sizeof(int64_t);
      int64_t st;
      double *v = values + k * s->n_values;
      memcpy(v, rec, s->n_values * sizeof *v);
      memcpy(&st, rec + s->n_values * sizeof *v, sizeof st);
      status[k] = (int)st;
      if (reason && st && !(reason[k] = copy_text(text))) out_of_memory = 1;
      if (g_rank == 0 && s->done) s->done(s->user, k, status[k], v);
    }
    out_of_memory = lhd_parallel_any(out_of_memory);
  }
  MPI_Type_free(&rec_type);
  free(todo);
  free(mine);
  free(all);
  return io_failed ? LHD_EIO : out_of_memory ? LHD_ENOMEM : stopped ? LHD_EINTERRUPTED : LHD_OK;
}

#endif /* LHD_HAVE_MPI */

int lhd_parallel_init(int *argc, char ***argv, lhd_diag *diag) {
  lhd_diag_clear(diag);
#ifdef LHD_HAVE_MPI
  if (!launched_by_mpi()) return LHD_OK;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    lhd_diag_set(diag, "cannot join the MPI job (MPI_Init_thread failed)");
    return LHD_EIO;
  }
  if (provided < MPI_THREAD_FUNNELED) {
    lhd_diag_set(diag, "the MPI library does not allow threads (MPI_THREAD_FUNNELED)");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  g_active = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  MPI_Comm node;
  int local = 1;
  if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) ==
      MPI_SUCCESS) {
    MPI_Comm_size(node, &local);
    MPI_Comm_free(&node);
  }
  if (!getenv("OMP_NUM_THREADS")) {
    /* the node's processors shared among its ranks, but no more than this rank may use: a
       launcher that binds a rank to one core leaves it one thread */
    long online = sysconf(_SC_NPROCESSORS_ONLN);
    int share = online > 0 ? (int)(online / local) : 1, allowed = omp_get_num_procs();
    if (share > allowed) share = allowed;
    omp_set_num_threads(share > 0 ? share : 1);
  }
#else
  (void)argc;
  (void)argv;
  /* copies that cannot share the work would each write the same files */
  const char *size = getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = getenv("PMI_SIZE");
  if (launched_by_mpi() && size && atoi(size) > 1) {
    lhd_diag_set(diag, "this lhdopt was built without MPI: run it without the MPI launcher, or "
                       "rebuild it with MPI (Debian libopenmpi-dev)");
    return LHD_EINVAL;
  }
#endif
  return LHD_OK;
}

int lhd_parallel_finalize(int status) {
#ifdef LHD_HAVE_MPI
  if (!g_active) return status;
  status = lhd_parallel_agree(status);
  MPI_Finalize();
  g_active = 0;
#endif
  return status;
}

int lhd_parallel_agree(int value) {
#ifdef LHD_HAVE_MPI
  if (g_active && g_size > 1 && broadcast(&value, sizeof value)) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
  return value;
}

int lhd_parallel_any(int flag) {
  flag = flag != 0;
#ifdef LHD_HAVE_MPI
  if (g_active && g_size > 1) {
    int any = flag;
    MPI_Request rq;
    if (MPI_Iallreduce(&flag, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &rq) != MPI_SUCCESS ||
        wait_quietly(&rq))
      MPI_Abort(MPI_COMM_WORLD, 1);
    return any;
  }
#endif
  return flag;
}

int lhd_parallel_broadcast(void *data, size_t bytes) {
#ifdef LHD_HAVE_MPI
  if (g_active && g_size > 1) return broadcast(data, bytes);
#else
  (void)data;
  (void)bytes;
#endif
  return LHD_OK;
}

int lhd_parallel_map(const lhd_parallel_map_spec *spec, int *status, double *values,
                     char **reason) {
  if (!spec || !spec->task || (spec->n && (!status || (spec->n_values && !values))))
    return LHD_EINVAL;
#ifdef LHD_HAVE_MPI
  if (g_active && g_size > 1) return map_mpi(spec, status, values, reason);
#endif
  return map_local(spec, status, values, reason);
}
