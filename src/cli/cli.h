/* Pieces of the command line (private). */
#ifndef HYDROSHELL_CLI_H
#define HYDROSHELL_CLI_H

/* `hydroshell info FILE`: prints the run table of a results file; nonzero (after a message on
 * stderr) if the file cannot be read. */
int hs_cli_info(const char *path);

#endif
