/* Pieces of the command line (private). */
#ifndef HYDROSHELL_CLI_H
#define HYDROSHELL_CLI_H

/* `hydroshell info FILE`: prints the run table of a results file; nonzero (after a message on
 * stderr) if the file cannot be read. */
int hs_cli_info(const char *path);

/* The thresholds and maps of results file path (after `info`'s run table; `run` prints them
 * too); nonzero after a message if they cannot be read. */
int hs_cli_maps(const char *path);

/* The maps of a study as `check` prints them: axes, levels, what they cost. */
struct hs_study;
void hs_cli_check_maps(const struct hs_study *st);

#endif
