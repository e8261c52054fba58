/* lhd_journal.h - an append-only evaluation journal, so that a killed study resumes without
 * losing or repeating a point.
 *
 * Text file: a header "lhdopt-journal 1 STUDYHASH" and one line per evaluation
 * "POINTHASH STATUS N V1 ... VN" (hashes in hex, values %.17g, so they read back bit for bit),
 * each flushed as it is written. A line cut short by a kill is ignored and overwritten. A
 * journal whose study hash differs from the caller's (the inputs changed) is refused.
 */
#ifndef LHD_JOURNAL_H
#define LHD_JOURNAL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct lhd_journal lhd_journal;

/* FNV-1a 64-bit hash of bytes, continuing from h (start with LHD_HASH_INIT). */
#define LHD_HASH_INIT 0xcbf29ce484222325ull
uint64_t lhd_hash_bytes(uint64_t h, const void *data, size_t size);
/* Hash of a file's contents continuing from h; Errors: LHD_EIO. */
int lhd_hash_file(uint64_t h, const char *path, uint64_t *out);

/* Open (or create) the journal at path for the study with hash study_hash, loading what it
 * holds. Errors: LHD_EIO, LHD_EINVAL (it belongs to other inputs), LHD_ENOMEM. */
int lhd_journal_open(const char *path, uint64_t study_hash, lhd_journal **out);

/* Close; NULL is a no-op. */
void lhd_journal_close(lhd_journal *journal);

/* Entries loaded or appended so far. */
size_t lhd_journal_count(const lhd_journal *journal);

/* Look a point up: 1 when found (status and up to max values copied), 0 otherwise. */
int lhd_journal_find(const lhd_journal *journal, uint64_t point_hash, int *status,
                     double *values, size_t max, size_t *n_values);

/* Append and flush one evaluation. Not thread-safe: serialize calls. Errors: LHD_EIO,
 * LHD_ENOMEM. */
int lhd_journal_append(lhd_journal *journal, uint64_t point_hash, int status,
                       const double *values, size_t n_values);

#ifdef __cplusplus
}
#endif

#endif
