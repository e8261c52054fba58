/* commands.h - the lhdopt subcommands; one file per command (cmd_<name>.c).
 *
 * Every command: int fn(int argc, char **argv) with argv[0] the command name; returns the process
 * exit status: 0 ok, 1 failure (bad input, numerical trouble), 2 usage error.
 */
#ifndef LHD_CLI_COMMANDS_H
#define LHD_CLI_COMMANDS_H

#define LHD_EXIT_OK 0
#define LHD_EXIT_FAILURE 1
#define LHD_EXIT_USAGE 2

int lhd_cmd_modes(int argc, char **argv);
int lhd_cmd_wbv(int argc, char **argv);
int lhd_cmd_response(int argc, char **argv);
int lhd_cmd_simulate(int argc, char **argv);
int lhd_cmd_optimize(int argc, char **argv);
int lhd_cmd_doe(int argc, char **argv);
int lhd_cmd_sensitivity(int argc, char **argv);
int lhd_cmd_retrofit(int argc, char **argv);
int lhd_cmd_seattest(int argc, char **argv);
int lhd_cmd_calibrate(int argc, char **argv);
int lhd_cmd_report(int argc, char **argv);

#endif
