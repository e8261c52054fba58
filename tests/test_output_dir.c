/* reports/output_dir.c and the errno path of reports/atomic_file.c: an output folder is
 * replaced all or nothing, an abort leaves the old folder, stale staging directories of dead
 * processes go, live files (the journal) are carried over, and a failing write names errno. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>

#include "lhd_atomic_file.h"
#include "lhd_error.h"
#include "lhd_output_dir.h"
#include "test_helpers.h"

/* Every test starts in a fresh scratch directory "t". */
static int setup(void **state) {
  (void)state;
  if (enter_scratch_dir()) return -1;
  return system("rm -rf t && mkdir t") == 0 ? 0 : -1;
}

static int exists(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0;
}

static char *read_text(const char *path, char *buf, size_t size) {
  FILE *f = fopen(path, "r");
  buf[0] = '\0';
  if (!f) return NULL;
  size_t n = fread(buf, 1, size - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* Entries of directory `dir` (without . and ..). */
static int count_entries(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

/* Stage file `name` with `text` through lhd_atomic_file; returns the commit status. */
static int stage(lhd_output_dir *od, const char *name, const char *text) {
  char path[1024];
  lhd_atomic_file *f;
  int status = lhd_output_dir_path(od, name, path, sizeof path);
  if (!status) status = lhd_atomic_file_open(path, &f);
  if (status) return status;
  fputs(text, lhd_atomic_file_stream(f));
  return lhd_atomic_file_commit(f);
}

/* A pid that is no longer alive: a child that has exited and been reaped. */
static long dead_pid(void) {
  pid_t pid = fork();
  if (pid == 0) _exit(0);
  assert_true(pid > 0);
  waitpid(pid, NULL, 0);
  assert_int_equal(kill(pid, 0), -1);
  return (long)pid;
}

static void test_commit_replaces_old_folder(void **state) {
  (void)state;
  char buf[256];
  assert_int_equal(system("mkdir -p t/out/sub && echo old > t/out/pareto.csv && "
                          "echo old > t/out/summary.json && echo x > t/out/sub/deep && "
                          "echo torn > t/out/best.csv.tmp.abc123"),
                   0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/out/", &od), LHD_OK);
  assert_string_equal(lhd_output_dir_target(od), "t/out");
  char expect[64];
  snprintf(expect, sizeof expect, "t/out.tmp.%ld", (long)getpid());
  assert_string_equal(lhd_output_dir_staging(od), expect);
  assert_true(exists(expect));
  assert_int_equal(stage(od, "pareto.csv", "new pareto\n"), LHD_OK);
  /* until the commit the old folder is intact */
  assert_string_equal(read_text("t/out/pareto.csv", buf, sizeof buf), "old\n");
  assert_int_equal(lhd_output_dir_commit(od), LHD_OK);
  assert_string_equal(read_text("t/out/pareto.csv", buf, sizeof buf), "new pareto\n");
  /* nothing of the old run is left, nor any staging or aside directory */
  assert_int_equal(count_entries("t/out"), 1);
  assert_int_equal(count_entries("t"), 1);
}

static void test_first_run_creates_parents(void **state) {
  (void)state;
  char buf[64];
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/a/b/out", &od), LHD_OK);
  assert_false(exists("t/a/b/out"));
  assert_int_equal(stage(od, "x.csv", "1\n"), LHD_OK);
  assert_int_equal(stage(od, "y.csv", "2\n"), LHD_OK);
  assert_int_equal(lhd_output_dir_commit(od), LHD_OK);
  assert_string_equal(read_text("t/a/b/out/y.csv", buf, sizeof buf), "2\n");
  assert_int_equal(count_entries("t/a/b/out"), 2);
  assert_int_equal(count_entries("t/a/b"), 1);
}

static void test_abort_leaves_old_folder(void **state) {
  (void)state;
  char buf[64];
  assert_int_equal(system("mkdir -p t/out && echo old > t/out/a.csv"), 0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  assert_int_equal(stage(od, "a.csv", "new\n"), LHD_OK);
  assert_int_equal(stage(od, "b.csv", "new\n"), LHD_OK);
  errno = EFBIG;
  lhd_output_dir_abort(od);
  assert_int_equal(errno, EFBIG); /* preserved for the caller's message */
  assert_string_equal(read_text("t/out/a.csv", buf, sizeof buf), "old\n");
  assert_int_equal(count_entries("t/out"), 1);
  assert_int_equal(count_entries("t"), 1);
  /* an aborted first run leaves nothing at all */
  assert_int_equal(lhd_output_dir_begin("t/new", &od), LHD_OK);
  assert_int_equal(stage(od, "a.csv", "new\n"), LHD_OK);
  lhd_output_dir_abort(od);
  assert_false(exists("t/new"));
  assert_int_equal(count_entries("t"), 1);
  lhd_output_dir_abort(NULL);
}

static void test_stale_staging_of_dead_pid_removed(void **state) {
  (void)state;
  char dead[64], dead_old[64], live[64], cmd[512];
  long pid = dead_pid();
  snprintf(dead, sizeof dead, "t/out.tmp.%ld", pid);
  snprintf(dead_old, sizeof dead_old, "t/out.old.%ld", pid);
  snprintf(live, sizeof live, "t/out.tmp.%ld", (long)getppid());
  snprintf(cmd, sizeof cmd,
           "mkdir -p t/out %s/sub %s %s && echo half > %s/pareto.csv && echo x > %s/sub/y && "
           "echo old > t/out/a.csv && mkdir t/out.tmp.12x t/other.tmp.1",
           dead, dead_old, live, dead, dead);
  assert_int_equal(system(cmd), 0);
  /* DIR exists: the dead run's staging and aside directories both go; a live process's
     staging directory and names that only look alike stay */
  assert_int_equal(lhd_output_dir_clean("t/out"), 2);
  assert_false(exists(dead));
  assert_false(exists(dead_old));
  assert_true(exists(live));
  assert_true(exists("t/out.tmp.12x"));
  assert_true(exists("t/other.tmp.1"));
  assert_true(exists("t/out/a.csv"));
  /* begin cleans too, and a staging directory of this very pid (reused) is stale */
  char own[64];
  snprintf(own, sizeof own, "t/out.tmp.%ld", (long)getpid());
  snprintf(cmd, sizeof cmd, "mkdir -p %s %s && echo torn > %s/x.csv", dead, own, own);
  assert_int_equal(system(cmd), 0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  assert_false(exists(dead));
  assert_int_equal(count_entries(own), 0);
  lhd_output_dir_abort(od);
  assert_false(exists(own));
  assert_true(exists(live));
  /* nothing next to a missing parent */
  assert_int_equal(lhd_output_dir_clean("t/none/out"), 0);
  assert_int_equal(lhd_output_dir_clean(""), LHD_EINVAL);
}

static void test_killed_mid_swap_restores_old_folder(void **state) {
  (void)state;
  char cmd[512], buf[64];
  long pid = dead_pid();
  /* killed between "DIR -> DIR.old.P" and "DIR.tmp.P -> DIR": DIR is missing */
  snprintf(cmd, sizeof cmd,
           "mkdir -p t/out.old.%ld t/out.tmp.%ld && echo old > t/out.old.%ld/a.csv && "
           "echo new > t/out.tmp.%ld/a.csv",
           pid, pid, pid, pid);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(lhd_output_dir_clean("t/out"), 2);
  assert_string_equal(read_text("t/out/a.csv", buf, sizeof buf), "old\n");
  assert_int_equal(count_entries("t"), 1);
  /* an aside directory alone (its removal failed, then DIR was deleted) is not resurrected */
  snprintf(cmd, sizeof cmd, "rm -rf t/out && mkdir t/out.old.%ld", pid);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(lhd_output_dir_clean("t/out"), 1);
  assert_int_equal(count_entries("t"), 0);
}

static void test_keep_carries_journal_over(void **state) {
  (void)state;
  char buf[64];
  assert_int_equal(system("mkdir -p t/out && echo old > t/out/doe.csv"), 0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  assert_int_equal(lhd_output_dir_keep(od, "journal.txt"), LHD_OK);
  assert_int_equal(lhd_output_dir_keep(od, "absent.txt"), LHD_OK);
  assert_int_equal(lhd_output_dir_keep(od, "a/b"), LHD_EINVAL);
  /* the live journal is written in DIR during the run */
  write_text_file("t/out/journal.txt", "lhdopt-journal 1 abc\n1 0 1 2\n");
  assert_int_equal(stage(od, "doe.csv", "new\n"), LHD_OK);
  assert_int_equal(lhd_output_dir_commit(od), LHD_OK);
  assert_string_equal(read_text("t/out/doe.csv", buf, sizeof buf), "new\n");
  assert_string_equal(read_text("t/out/journal.txt", buf, sizeof buf),
                      "lhdopt-journal 1 abc\n1 0 1 2\n");
  assert_int_equal(count_entries("t/out"), 2);
  assert_int_equal(count_entries("t"), 1);
  /* at most LHD_OUTPUT_DIR_MAX_KEEP names */
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  for (int i = 0; i < LHD_OUTPUT_DIR_MAX_KEEP; i++)
    assert_int_equal(lhd_output_dir_keep(od, "journal.txt"), LHD_OK);
  assert_int_equal(lhd_output_dir_keep(od, "journal.txt"), LHD_ERANGE);
  lhd_output_dir_abort(od);
}

static void test_failed_commit_leaves_old_folder(void **state) {
  (void)state;
  char buf[64];
  assert_int_equal(system("mkdir -p t/out && echo old > t/out/a.csv"), 0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  /* a kept name that is staged too cannot be carried over: the commit fails cleanly */
  assert_int_equal(lhd_output_dir_keep(od, "a.csv"), LHD_OK);
  assert_int_equal(stage(od, "a.csv", "new\n"), LHD_OK);
  assert_int_equal(lhd_output_dir_commit(od), LHD_EIO);
  assert_int_equal(errno, EEXIST);
  assert_string_equal(read_text("t/out/a.csv", buf, sizeof buf), "old\n");
  assert_int_equal(count_entries("t"), 1);
  assert_int_equal(lhd_output_dir_commit(NULL), LHD_EINVAL);
}

static void test_symlinked_folder_replaced_in_place(void **state) {
  (void)state;
  char buf[64];
  assert_int_equal(system("mkdir -p t/real && echo old > t/real/a.csv && ln -s real t/link"), 0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/link", &od), LHD_OK);
  assert_int_equal(stage(od, "b.csv", "new\n"), LHD_OK);
  assert_int_equal(lhd_output_dir_commit(od), LHD_OK);
  struct stat st;
  assert_int_equal(lstat("t/link", &st), 0);
  assert_true(S_ISLNK(st.st_mode));
  assert_string_equal(read_text("t/link/b.csv", buf, sizeof buf), "new\n");
  assert_false(exists("t/real/a.csv"));
  assert_int_equal(count_entries("t"), 2);
}

static void test_bad_paths(void **state) {
  (void)state;
  lhd_output_dir *od = NULL;
  char buf[8];
  assert_int_equal(lhd_output_dir_begin("", &od), LHD_EINVAL);
  assert_int_equal(lhd_output_dir_begin(".", &od), LHD_EINVAL);
  assert_int_equal(lhd_output_dir_begin("t/..", &od), LHD_EINVAL);
  assert_int_equal(lhd_output_dir_begin("/", &od), LHD_EINVAL);
  assert_int_equal(lhd_output_dir_begin(NULL, &od), LHD_EINVAL);
  assert_null(od);
  /* a file where the folder or a parent should be: ENOTDIR in errno and in the message */
  write_text_file("t/file", "x");
  errno = 0;
  assert_int_equal(lhd_output_dir_begin("t/file", &od), LHD_EIO);
  assert_int_equal(errno, ENOTDIR);
  errno = 0;
  assert_int_equal(lhd_output_dir_begin("t/file/out", &od), LHD_EIO);
  assert_int_equal(errno, ENOTDIR);
  assert_string_equal(lhd_atomic_file_strerror(LHD_EIO, errno), strerror(ENOTDIR));
  assert_null(od);
  assert_int_equal(lhd_make_directory("t/file/sub"), LHD_EIO);
  assert_int_equal(errno, ENOTDIR);
  /* lhd_strerror when there is no system cause */
  assert_string_equal(lhd_atomic_file_strerror(LHD_EINVAL, ENOTDIR), lhd_strerror(LHD_EINVAL));
  assert_string_equal(lhd_atomic_file_strerror(LHD_EIO, 0), lhd_strerror(LHD_EIO));
  /* a staged path that does not fit */
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  assert_int_equal(lhd_output_dir_path(od, "pareto.csv", buf, sizeof buf), LHD_ERANGE);
  assert_string_equal(buf, "");
  assert_int_equal(lhd_output_dir_path(od, "", buf, sizeof buf), LHD_EINVAL);
  lhd_output_dir_abort(od);
  assert_int_equal(count_entries("t"), 1);
}

/* A write that fails (here over RLIMIT_FSIZE: EFBIG, as ENOSPC on a full disk) is reported with
 * its errno, not as a bare "input/output error", and nothing is left behind. */
static void test_write_error_reports_errno(void **state) {
  (void)state;
  struct rlimit old, small;
  assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
  assert_int_equal(system("mkdir -p t/out && echo old > t/out/a.csv"), 0);
  lhd_output_dir *od;
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  char path[1024], line[128];
  assert_int_equal(lhd_output_dir_path(od, "big.csv", path, sizeof path), LHD_OK);
  memset(line, 'x', sizeof line - 1);
  line[sizeof line - 2] = '\n';
  line[sizeof line - 1] = '\0';
  small = old;
  small.rlim_cur = 16384;
  assert_int_equal(setrlimit(RLIMIT_FSIZE, &small), 0);
  /* errors within the writes, data still buffered at the commit */
  lhd_atomic_file *f;
  assert_int_equal(lhd_atomic_file_open(path, &f), LHD_OK);
  for (int i = 0; i < 2000; i++) fputs(line, lhd_atomic_file_stream(f));
  errno = 0; /* whatever happened since the failing write */
  int status = lhd_atomic_file_commit(f);
  int err = errno;
  /* the failing write was the last one, its buffer discarded: the commit probes the file */
  assert_int_equal(lhd_atomic_file_open(path, &f), LHD_OK);
  for (int i = 0; i < 2000; i++) fputs(line, lhd_atomic_file_stream(f));
  fflush(lhd_atomic_file_stream(f));
  errno = 0;
  int status2 = lhd_atomic_file_commit(f);
  int err2 = errno;
  /* a writer that returned LHD_EIO on ferror: finish commits, which names the cause */
  assert_int_equal(lhd_atomic_file_open(path, &f), LHD_OK);
  for (int i = 0; i < 2000; i++) fputs(line, lhd_atomic_file_stream(f));
  int status3 = lhd_atomic_file_finish(f, ferror(lhd_atomic_file_stream(f)) ? LHD_EIO : LHD_OK);
  int err3 = errno;
  assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
  signal(SIGXFSZ, old_handler);
  assert_int_equal(status, LHD_EIO);
  assert_int_equal(err, EFBIG);
  assert_string_equal(lhd_atomic_file_strerror(status, err), strerror(EFBIG));
  assert_string_not_equal(lhd_atomic_file_strerror(status, err), lhd_strerror(LHD_EIO));
  assert_int_equal(status2, LHD_EIO);
  assert_int_equal(err2, EFBIG);
  assert_int_equal(status3, LHD_EIO);
  assert_int_equal(err3, EFBIG);
  /* a writer's own error aborts and is returned as it is */
  assert_int_equal(lhd_atomic_file_open(path, &f), LHD_OK);
  assert_int_equal(lhd_atomic_file_finish(f, LHD_ENOMEM), LHD_ENOMEM);
  assert_int_equal(count_entries(lhd_output_dir_staging(od)), 0); /* no temporary file left */
  lhd_output_dir_abort(od);
  assert_int_equal(count_entries("t/out"), 1);
  assert_int_equal(count_entries("t"), 1);
  /* a successful commit clears errno */
  assert_int_equal(lhd_output_dir_begin("t/out", &od), LHD_OK);
  errno = EIO;
  assert_int_equal(stage(od, "a.csv", "new\n"), LHD_OK);
  assert_int_equal(errno, 0);
  assert_int_equal(lhd_output_dir_commit(od), LHD_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup(test_commit_replaces_old_folder, setup),
      cmocka_unit_test_setup(test_first_run_creates_parents, setup),
      cmocka_unit_test_setup(test_abort_leaves_old_folder, setup),
      cmocka_unit_test_setup(test_stale_staging_of_dead_pid_removed, setup),
      cmocka_unit_test_setup(test_killed_mid_swap_restores_old_folder, setup),
      cmocka_unit_test_setup(test_keep_carries_journal_over, setup),
      cmocka_unit_test_setup(test_failed_commit_leaves_old_folder, setup),
      cmocka_unit_test_setup(test_symlinked_folder_replaced_in_place, setup),
      cmocka_unit_test_setup(test_bad_paths, setup),
      cmocka_unit_test_setup(test_write_error_reports_errno, setup),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
