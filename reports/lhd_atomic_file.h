/* lhd_atomic_file.h - write a file so that readers see either the old file or the complete new
 * one, never a half-written report: data goes to a temporary file in the same directory, which
 * is flushed, fsync'ed and renamed over the target on commit. (A folder of files written all or
 * nothing: lhd_output_dir.h.)
 *
 * System errors: a call that fails because a system call did (open, write, fflush, fsync,
 * close, rename, mkdir) returns LHD_EIO and leaves the cause in errno on return - ENOSPC on a
 * full disk, EFBIG over a file size limit, EACCES - so that the message can name it:
 * lhd_atomic_file_strerror(status, errno), read before any other call that may set errno.
 */
#ifndef LHD_ATOMIC_FILE_H
#define LHD_ATOMIC_FILE_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct lhd_atomic_file lhd_atomic_file;

/* Open a temporary file beside `path` for writing. On success *out owns a handle whose stream
 * is lhd_atomic_file_stream(*out). Errors: LHD_EINVAL, LHD_ENOMEM, LHD_EIO (errno is kept). */
int lhd_atomic_file_open(const char *path, lhd_atomic_file **out);

/* The stream to write to; owned by the handle. */
FILE *lhd_atomic_file_stream(lhd_atomic_file *file);

/* Flush, fsync and rename onto the target, then free the handle (also on failure).
 * Errors: LHD_EIO if any write since open failed or the flush, fsync, close or rename failed
 * (the target is untouched); errno then holds the cause of the first failure (for a write that
 * failed earlier, the errno of that write as the flush or a probing write repeats it). errno is
 * 0 after a success. */
int lhd_atomic_file_commit(lhd_atomic_file *file);

/* End a file whose writer returned `status`: commit when status is LHD_OK, or LHD_EIO from a
 * stream error (ferror), so that the commit reports the system cause in errno; otherwise abort
 * and return status unchanged. Returns the status of the whole write. */
int lhd_atomic_file_finish(lhd_atomic_file *file, int status);

/* Remove the temporary file and free the handle; the target is untouched. errno is preserved.
 * NULL is a no-op. */
void lhd_atomic_file_abort(lhd_atomic_file *file);

/* Message for a failed call of this module or of lhd_output_dir: the system error text of
 * saved_errno (strerror) when status is LHD_EIO and saved_errno is set, else
 * lhd_strerror(status). Never NULL; the text may be overwritten by a later call. */
const char *lhd_atomic_file_strerror(int status, int saved_errno);

/* Create directory `path` and any missing parents (like mkdir -p). Errors: LHD_EIO (errno kept;
 * ENOTDIR when a component exists and is not a directory), LHD_ENOMEM. */
int lhd_make_directory(const char *path);

#ifdef __cplusplus
}
#endif

#endif
