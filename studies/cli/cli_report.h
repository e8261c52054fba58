/* cli_report.h - the report of an output folder: DIR/report.html (one self-contained page) and
 * every figure beside it as DIR/figures/NAME.png and NAME.svg (docs/report.md).
 *
 * The command that made the folder is recognised by its files (pareto.csv + summary.json:
 * optimize; retrofit.csv; seattest.csv; doe.csv; sensitivity.csv; timeseries.csv +
 * metrics.json: simulate; summary.json + scenarios.csv or psd.csv: response; fit.csv or
 * calibration.json: calibrate; bands.csv: wbv; modes.json or dofs.csv: modes). Every number on
 * the page is read from the folder's files; the figures draw them, and the few derived curves
 * (running r.m.s. and VDV of a time history, a DOE's fits and bins) say how they were made.
 *
 * Used by `lhdopt report DIR` and by the --report option of the commands that write a folder.
 */
#ifndef LHD_CLI_REPORT_H
#define LHD_CLI_REPORT_H

#include "lhd_error.h"

/* Write the report of folder dir. The figures folder and the page are each replaced whole
 * (staged, then renamed); on failure nothing is written and DIR is as it was. Returns 0, or
 * LHD_ENOTFOUND (dir is no output folder of lhdopt: diag says which files were looked for),
 * LHD_EPARSE (a file of the folder is malformed: diag gives FILE:LINE:COL), LHD_EIO (a file
 * cannot be read or written: diag names it), LHD_ENOMEM. */
int cli_report_write(const char *dir, lhd_diag *diag);

/* Remove every "--report" from argv (argc updated, argv[argc] stays NULL); 1 when there was
 * one. A command takes the flag this way before its own option parsing. */
int cli_report_take_flag(int *argc, char **argv);

/* Report dir for a command that has just written it: on failure print
 * "lhdopt: COMMAND: report: ..." and return the failure exit status 1; else 0. */
int cli_report_after(const char *command, const char *dir);

#endif
