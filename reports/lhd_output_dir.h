/* lhd_output_dir.h - an output folder written all or nothing.
 *
 * A run stages every file in a sibling directory DIR.tmp.<pid> (written there with
 * lhd_atomic_file at the paths lhd_output_dir_path gives) and, when it has all succeeded,
 * replaces DIR with it: DIR is renamed aside to DIR.old.<pid>, the staging directory is renamed
 * to DIR and the old folder is removed. Readers and later runs see the old folder or the
 * complete new one, never a mix: a rerun leaves no file of the old run behind, a failed run
 * (lhd_output_dir_abort) leaves DIR exactly as it was. POSIX has no atomic exchange of two
 * directories, so between the two renames DIR is briefly absent; a run killed there leaves
 * DIR.old.<pid> and DIR.tmp.<pid>, and the next lhd_output_dir_begin on DIR puts the old folder
 * back. lhd_output_dir_begin also removes the staging and aside directories that dead processes
 * (pid no longer alive) left next to DIR.
 *
 * Live files (the resumable journal of doe and sensitivity): a file that must survive a kill is
 * written in place in DIR itself during the run (DIR/journal.txt, created with
 * lhd_make_directory), outside the staged set; lhd_output_dir_keep names it, and the commit
 * carries it over into the new folder (hard link, or a copy where links are not supported)
 * before the swap. A killed run thus keeps its journal in DIR, whatever the state of the
 * transaction, and the resumed run finds it there.
 *
 * Errors are LHD_* codes; where a system call failed the code is LHD_EIO and errno holds its
 * cause on return (lhd_atomic_file_strerror(status, errno) gives the text for a message).
 * Limits: DIR must not be a mount point or ".", "..", "/" (it is replaced by a rename); a
 * symbolic link DIR is resolved and the directory it points to is replaced.
 */
#ifndef LHD_OUTPUT_DIR_H
#define LHD_OUTPUT_DIR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct lhd_output_dir lhd_output_dir;

/* Start a transaction on directory `dir` (created on commit if absent; its parents are created
 * now). Removes stale DIR.tmp.<pid> / DIR.old.<pid> siblings of dead processes (restoring the
 * old folder of a run killed mid-swap), then creates the empty staging directory. On success
 * *out owns the handle. Errors: LHD_EINVAL (bad path), LHD_ENOMEM, LHD_EIO (errno kept: e.g.
 * ENOTDIR when dir or a parent is a file). */
int lhd_output_dir_begin(const char *dir, lhd_output_dir **out);

/* The staging directory (where the run's files go) and the target directory; owned by od. */
const char *lhd_output_dir_staging(const lhd_output_dir *od);
const char *lhd_output_dir_target(const lhd_output_dir *od);

/* Write the staged path of file `name` into buf[size]. Errors: LHD_EINVAL, LHD_ERANGE (buf too
 * small; buf then holds an empty string). */
int lhd_output_dir_path(const lhd_output_dir *od, const char *name, char *buf, size_t size);

/* Carry the live file DIR/`name` (if it exists at commit) over into the new folder; `name` must
 * not also be staged. At most LHD_OUTPUT_DIR_MAX_KEEP names. Errors: LHD_EINVAL, LHD_ERANGE,
 * LHD_ENOMEM. */
#define LHD_OUTPUT_DIR_MAX_KEEP 4
int lhd_output_dir_keep(lhd_output_dir *od, const char *name);

/* Replace DIR with the staged folder (plus the kept files), then free the handle (also on
 * failure). On failure the staging directory is removed and DIR is as it was. Errors: LHD_EINVAL,
 * LHD_EIO (errno kept). */
int lhd_output_dir_commit(lhd_output_dir *od);

/* Remove the staging directory and free the handle; DIR is untouched. errno is preserved, so
 * that a caller may abort before reporting the failure. NULL is a no-op. */
void lhd_output_dir_abort(lhd_output_dir *od);

/* Remove what dead processes left next to `dir`: DIR.tmp.<pid> staging directories and
 * DIR.old.<pid> aside directories (an aside directory is renamed back to DIR when DIR is missing
 * and its staging directory is still there: the run was killed between the two renames). The
 * calling process counts as dead (its own transaction has not begun). Returns the number of
 * entries removed or restored, or a negative LHD_E* code (LHD_EIO with errno) when the parent
 * cannot be read; a missing parent is 0. */
int lhd_output_dir_clean(const char *dir);

#ifdef __cplusplus
}
#endif

#endif
