/* lhdopt report DIR - the report of an output folder: DIR/report.html and DIR/figures/. */
#include <stdio.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"

static const char usage_text[] =
    "usage: lhdopt report DIR\n\n"
    "Write DIR/report.html - one self-contained page (figures embedded, no network) that reads\n"
    "on a phone and prints - and every figure as DIR/figures/NAME.png and NAME.svg, for the\n"
    "output folder DIR of modes (--export), response, simulate, optimize, doe, sensitivity,\n"
    "retrofit, seattest, calibrate or wbv. The command is recognised by the folder's files;\n"
    "every number on the page is read from them (docs/report.md). The page and the figures\n"
    "folder are replaced whole; a folder that is not lhdopt's is an error and nothing is\n"
    "written.\n";

int lhd_cmd_report(int argc, char **argv) {
  const char *dir = NULL;
  for (int i = 1; i < argc; i++) {
    if (cli_is_help(argv[i])) {
      fputs(usage_text, stdout);
      return LHD_EXIT_OK;
    }
    int status = cli_other_argument("report", argv[i], 0, usage_text, &dir);
    if (status) return status;
  }
  if (!dir) {
    cli_error("report: missing output folder\nsee 'lhdopt report --help'");
    return LHD_EXIT_USAGE;
  }
  lhd_diag diag = {0};
  int status = cli_report_write(dir, &diag);
  if (status) {
    cli_error("report: %s", lhd_diag_text(&diag, status));
    return LHD_EXIT_FAILURE;
  }
  char path[4096];
  printf("%s\n", cli_join_path(path, sizeof path, dir, "report.html"));
  return LHD_EXIT_OK;
}
