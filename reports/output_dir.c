#define _XOPEN_SOURCE 700 /* realpath */
#include "lhd_output_dir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "lhd_atomic_file.h"
#include "lhd_error.h"

struct lhd_output_dir {
  char *target;  /* DIR, no trailing slash */
  char *parent;  /* its directory ("." for a bare name) */
  char *staging; /* DIR.tmp.<pid> */
  char *aside;   /* DIR.old.<pid> */
  char *keep[LHD_OUTPUT_DIR_MAX_KEEP];
  size_t n_keep;
};

/* malloc'ed formatted string, NULL when out of memory (errno ENOMEM). */
static char *format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *format(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) return NULL;
  char *s = malloc((size_t)n + 1);
  if (!s) return NULL;
  va_start(ap, fmt);
  vsnprintf(s, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return s;
}

/* rm -rf without following symbolic links; 0 or -1 with errno of the first failure. */
static int remove_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
  if (!S_ISDIR(st.st_mode)) return unlink(path);
  DIR *d = opendir(path);
  if (!d) return -1;
  int failed = 0, first = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    char *child = format("%s/%s", path, e->d_name);
    if (!child || remove_tree(child) != 0) {
      if (!failed) first = child ? errno : ENOMEM;
      failed = 1;
    }
    free(child);
  }
  closedir(d);
  if (rmdir(path) != 0 && !failed) {
    first = errno;
    failed = 1;
  }
  if (failed) errno = first;
  return failed ? -1 : 0;
}

/* fsync a directory so that the renames in it are durable; filesystems that cannot (EINVAL)
 * are not an error. */
static int sync_directory(const char *path) {
  int fd = open(path, O_RDONLY);
  if (fd < 0) return -1;
  int status = fsync(fd) != 0 && errno != EINVAL && errno != EROFS ? -1 : 0;
  int saved = errno;
  close(fd);
  errno = saved;
  return status;
}

/* Copy a file (the fallback of link()), fsync'ed; 0 or -1 with errno. */
static int copy_file(const char *from, const char *to) {
  int in = open(from, O_RDONLY);
  if (in < 0) return -1;
  int out = open(to, O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (out < 0) {
    int saved = errno;
    close(in);
    errno = saved;
    return -1;
  }
  char buf[65536];
  int failed = 0;
  for (;;) {
    ssize_t n = read(in, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed = n < 0;
      break;
    }
    for (ssize_t done = 0; done < n && !failed;) {
      ssize_t w = write(out, buf + done, (size_t)(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) failed = 1;
      else done += w;
    }
    if (failed) break;
  }
  if (!failed && fsync(out) != 0) failed = 1;
  int saved = errno;
  if (close(out) != 0 && !failed) {
    saved = errno;
    failed = 1;
  }
  close(in);
  if (failed) unlink(to);
  errno = saved;
  return failed ? -1 : 0;
}

/* pid of a name "BASE.TAG.<digits>", or 0 when it is not one. */
static long sibling_pid(const char *name, const char *base, const char *tag) {
  size_t nb = strlen(base), nt = strlen(tag);
  if (strncmp(name, base, nb) || strncmp(name + nb, tag, nt)) return 0;
  const char *digits = name + nb + nt;
  if (!*digits || strlen(digits) > 9) return 0;
  for (const char *p = digits; *p; p++)
    if (*p < '0' || *p > '9') return 0;
  return strtol(digits, NULL, 10);
}

static int process_alive(long pid) {
  if (pid <= 0 || pid == (long)getpid()) return 0;
  return kill((pid_t)pid, 0) == 0 || errno == EPERM;
}

/* Split a path into its directory and its last component, trailing slashes dropped. */
static int split_path(const char *dir, char **target, char **parent, const char **base) {
  size_t len = strlen(dir);
  while (len > 1 && dir[len - 1] == '/') len--;
  char *t = malloc(len + 1);
  if (!t) return LHD_ENOMEM;
  memcpy(t, dir, len);
  t[len] = '\0';
  char *slash = strrchr(t, '/');
  const char *b = slash ? slash + 1 : t;
  if (!*b || !strcmp(b, ".") || !strcmp(b, "..")) {
    free(t);
    return LHD_EINVAL;
  }
  char *p = slash ? format("%.*s", slash == t ? 1 : (int)(slash - t), t) : format(".");
  if (!p) {
    free(t);
    return LHD_ENOMEM;
  }
  *target = t;
  *parent = p;
  *base = b;
  return LHD_OK;
}

typedef struct {
  char *name;
  long pid;
  int aside; /* DIR.old.<pid> rather than DIR.tmp.<pid> */
} stale_entry;

static int clean_in(const char *target, const char *parent, const char *base) {
  DIR *d = opendir(parent);
  if (!d) return errno == ENOENT ? 0 : LHD_EIO;
  stale_entry *list = NULL;
  size_t n = 0, cap = 0;
  int status = LHD_OK;
  struct dirent *e;
  /* collect first: the directory changes as entries are removed */
  while ((e = readdir(d))) {
    long pid = sibling_pid(e->d_name, base, ".tmp.");
    int aside = 0;
    if (!pid && (pid = sibling_pid(e->d_name, base, ".old."))) aside = 1;
    if (!pid || process_alive(pid)) continue;
    if (n == cap) {
      size_t grown_cap = cap ? 2 * cap : 8;
      stale_entry *grown = realloc(list, grown_cap * sizeof *grown);
      if (!grown) {
        status = LHD_ENOMEM;
        break;
      }
      list = grown;
      cap = grown_cap;
    }
    list[n].name = format("%s/%s", parent, e->d_name);
    if (!list[n].name) {
      status = LHD_ENOMEM;
      break;
    }
    list[n].pid = pid;
    list[n].aside = aside;
    n++;
  }
  closedir(d);
  int count = 0;
  struct stat st;
  /* a run killed between its two renames: DIR missing, DIR.old.P and DIR.tmp.P present */
  for (size_t i = 0; i < n && status == LHD_OK; i++) {
    if (!list[i].aside || lstat(target, &st) == 0 || errno != ENOENT) continue;
    for (size_t j = 0; j < n; j++)
      if (!list[j].aside && list[j].pid == list[i].pid && rename(list[i].name, target) == 0) {
        count++;
        free(list[i].name);
        list[i].name = NULL;
        break;
      }
  }
  for (size_t i = 0; i < n; i++) {
    if (list[i].name && remove_tree(list[i].name) == 0) count++;
    free(list[i].name);
  }
  free(list);
  return status ? status : count;
}

int lhd_output_dir_clean(const char *dir) {
  if (!dir || !*dir) return LHD_EINVAL;
  char *target, *parent;
  const char *base;
  int status = split_path(dir, &target, &parent, &base);
  if (status) return status;
  status = clean_in(target, parent, base);
  int saved = errno;
  free(target);
  free(parent);
  errno = saved;
  return status;
}

static void output_dir_free(lhd_output_dir *od) {
  int saved = errno;
  free(od->target);
  free(od->parent);
  free(od->staging);
  free(od->aside);
  for (size_t i = 0; i < od->n_keep; i++) free(od->keep[i]);
  free(od);
  errno = saved;
}

int lhd_output_dir_begin(const char *dir, lhd_output_dir **out) {
  if (!dir || !*dir || !out) return LHD_EINVAL;
  lhd_output_dir *od = calloc(1, sizeof *od);
  if (!od) return LHD_ENOMEM;
  const char *base;
  int status = split_path(dir, &od->target, &od->parent, &base);
  if (status) {
    free(od);
    return status;
  }
  struct stat st;
  if (!strcmp(od->target, "/")) status = LHD_EINVAL;
  /* a symbolic link: replace the directory it names, next to that directory */
  if (!status && lstat(od->target, &st) == 0 && S_ISLNK(st.st_mode)) {
    char *real = realpath(od->target, NULL);
    if (!real) {
      status = LHD_EIO;
    } else {
      free(od->target);
      free(od->parent);
      od->target = od->parent = NULL;
      status = split_path(real, &od->target, &od->parent, &base);
      free(real);
    }
  }
  if (!status && strcmp(od->parent, ".") && strcmp(od->parent, "/"))
    status = lhd_make_directory(od->parent);
  if (!status && stat(od->target, &st) == 0 && !S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    status = LHD_EIO;
  }
  if (!status) {
    long pid = (long)getpid();
    od->staging = format("%s.tmp.%ld", od->target, pid);
    od->aside = format("%s.old.%ld", od->target, pid);
    if (!od->staging || !od->aside) status = LHD_ENOMEM;
  }
  if (!status) {
    int cleaned = clean_in(od->target, od->parent, base);
    if (cleaned < 0) status = cleaned;
  }
  if (!status && mkdir(od->staging, 0777) != 0) status = LHD_EIO;
  if (status) {
    output_dir_free(od);
    return status;
  }
  *out = od;
  return LHD_OK;
}

const char *lhd_output_dir_staging(const lhd_output_dir *od) { return od ? od->staging : NULL; }

const char *lhd_output_dir_target(const lhd_output_dir *od) { return od ? od->target : NULL; }

int lhd_output_dir_path(const lhd_output_dir *od, const char *name, char *buf, size_t size) {
  if (!od || !name || !*name || !buf || !size) return LHD_EINVAL;
  int n = snprintf(buf, size, "%s/%s", od->staging, name);
  if (n < 0 || (size_t)n >= size) {
    buf[0] = '\0';
    return LHD_ERANGE;
  }
  return LHD_OK;
}

int lhd_output_dir_keep(lhd_output_dir *od, const char *name) {
  if (!od || !name || !*name || strchr(name, '/')) return LHD_EINVAL;
  if (od->n_keep == LHD_OUTPUT_DIR_MAX_KEEP) return LHD_ERANGE;
  char *copy = format("%s", name);
  if (!copy) return LHD_ENOMEM;
  od->keep[od->n_keep++] = copy;
  return LHD_OK;
}

/* Link (or copy) the kept live files of DIR into the staging directory. */
static int carry_over(const lhd_output_dir *od) {
  for (size_t i = 0; i < od->n_keep; i++) {
    char *from = format("%s/%s", od->target, od->keep[i]);
    char *to = format("%s/%s", od->staging, od->keep[i]);
    int failed = !from || !to;
    if (failed) errno = ENOMEM;
    if (!failed && link(from, to) != 0) {
      if (errno == ENOENT) {
        /* nothing to carry */
      } else if (errno == EEXIST) {
        failed = 1; /* the name is staged too: a misuse */
      } else {
        failed = copy_file(from, to) != 0 && errno != ENOENT;
      }
    }
    int saved = errno;
    free(from);
    free(to);
    errno = saved;
    if (failed) return -1;
  }
  return 0;
}

int lhd_output_dir_commit(lhd_output_dir *od) {
  if (!od) return LHD_EINVAL;
  int failed = carry_over(od) != 0 || sync_directory(od->staging) != 0;
  int moved_aside = 0;
  struct stat st;
  if (!failed && lstat(od->target, &st) == 0) {
    failed = rename(od->target, od->aside) != 0;
    moved_aside = !failed;
  }
  if (!failed && rename(od->staging, od->target) != 0) {
    failed = 1;
    int saved = errno;
    if (moved_aside) rename(od->aside, od->target);
    errno = saved;
  }
  if (failed) {
    int saved = errno;
    remove_tree(od->staging);
    output_dir_free(od);
    errno = saved;
    return LHD_EIO;
  }
  sync_directory(od->parent);
  if (moved_aside) remove_tree(od->aside);
  errno = 0;
  output_dir_free(od);
  return LHD_OK;
}

void lhd_output_dir_abort(lhd_output_dir *od) {
  if (!od) return;
  int saved = errno;
  remove_tree(od->staging);
  output_dir_free(od);
  errno = saved;
}
