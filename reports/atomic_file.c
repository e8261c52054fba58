#define _POSIX_C_SOURCE 200809L
#include "lhd_atomic_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "lhd_error.h"

struct lhd_atomic_file {
  FILE *stream;
  char *target_path;
  char *temp_path;
};

int lhd_atomic_file_open(const char *path, lhd_atomic_file **out) {
  if (!path || !*path || !out) return LHD_EINVAL;
  lhd_atomic_file *file = calloc(1, sizeof *file);
  if (!file) return LHD_ENOMEM;
  size_t len = strlen(path);
  file->target_path = malloc(len + 1);
  file->temp_path = malloc(len + 16);
  if (!file->target_path || !file->temp_path) {
    free(file->target_path);
    free(file->temp_path);
    free(file);
    return LHD_ENOMEM;
  }
  memcpy(file->target_path, path, len + 1);
  snprintf(file->temp_path, len + 16, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(file->temp_path);
  if (fd < 0 || !(file->stream = fdopen(fd, "w"))) {
    int saved = errno;
    if (fd >= 0) {
      close(fd);
      unlink(file->temp_path);
    }
    free(file->target_path);
    free(file->temp_path);
    free(file);
    errno = saved;
    return LHD_EIO;
  }
  /* mkstemp creates mode 0600; reports are ordinary files. */
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  *out = file;
  return LHD_OK;
}

FILE *lhd_atomic_file_stream(lhd_atomic_file *file) { return file ? file->stream : NULL; }

static void atomic_file_free(lhd_atomic_file *file) {
  free(file->target_path);
  free(file->temp_path);
  free(file);
}

/* The cause of a stream error whose errno stdio has lost (glibc discards a buffer it could not
 * write, so the later flush has nothing to retry): write to the temporary file again, which is
 * discarded anyway, and take the errno of the write that fails. EIO when none fails. */
static int probe_write_error(int fd) {
  static const char zeros[8192];
  for (int i = 0; i < 64; i++) {
    ssize_t n = write(fd, zeros, sizeof zeros);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno ? errno : EIO;
  }
  return EIO;
}

int lhd_atomic_file_commit(lhd_atomic_file *file) {
  if (!file) return LHD_EINVAL;
  int err = 0, had_error = ferror(file->stream);
  int fd = fileno(file->stream);
  /* flush even after an error: a retried write reports the errno of the first failure */
  if (fflush(file->stream) != 0) err = errno ? errno : EIO;
  if (!err && had_error) err = probe_write_error(fd);
  if (!err && fsync(fd) != 0) err = errno ? errno : EIO;
  if (fclose(file->stream) != 0 && !err) err = errno ? errno : EIO;
  if (!err && rename(file->temp_path, file->target_path) != 0) err = errno ? errno : EIO;
  if (err) unlink(file->temp_path);
  atomic_file_free(file);
  errno = err;
  return err ? LHD_EIO : LHD_OK;
}

int lhd_atomic_file_finish(lhd_atomic_file *file, int status) {
  if (!file) return status ? status : LHD_EINVAL;
  if (status == LHD_OK || (status == LHD_EIO && ferror(file->stream)))
    return lhd_atomic_file_commit(file);
  lhd_atomic_file_abort(file);
  return status;
}

void lhd_atomic_file_abort(lhd_atomic_file *file) {
  if (!file) return;
  int saved = errno;
  fclose(file->stream);
  unlink(file->temp_path);
  atomic_file_free(file);
  errno = saved;
}

const char *lhd_atomic_file_strerror(int status, int saved_errno) {
  if (status == LHD_EIO && saved_errno > 0) return strerror(saved_errno);
  return lhd_strerror(status);
}

/* mkdir that accepts an existing directory. */
static int make_one(const char *path) {
  struct stat st;
  if (mkdir(path, 0777) == 0) return LHD_OK;
  if (errno != EEXIST) return LHD_EIO;
  if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) return LHD_OK;
  errno = ENOTDIR;
  return LHD_EIO;
}

int lhd_make_directory(const char *path) {
  if (!path || !*path) return LHD_EINVAL;
  size_t len = strlen(path);
  int saved = errno;
  char *copy = malloc(len + 1);
  if (!copy) return LHD_ENOMEM;
  memcpy(copy, path, len + 1);
  int status = LHD_OK;
  /* each parent in turn, then the directory itself */
  for (char *p = copy + 1; *p && !status; p++) {
    if (*p != '/') continue;
    *p = '\0';
    status = make_one(copy);
    *p = '/';
  }
  if (!status) status = make_one(copy);
  if (status) saved = errno;
  free(copy);
  errno = saved;
  return status;
}
