/* Pieces of the command line (private). */
#ifndef HYDROSHELL_CLI_H
#define HYDROSHELL_CLI_H

/* The forms of `info`'s run table: the text table (with the maps), CSV, JSON. */
typedef enum hs_info_format { HS_INFO_TABLE, HS_INFO_CSV, HS_INFO_JSON } hs_info_format;

/* `hydroshell info FILE --format F`: prints the run table of a results file; nonzero (after a
 * message on stderr) if the file cannot be read or a run is damaged. */
int hs_cli_info(const char *path, hs_info_format format);

/* The thresholds and maps of results file path (after `info`'s run table; `run` prints them
 * too); nonzero after a message if they cannot be read. */
int hs_cli_maps(const char *path);

/* The maps of a study as `check` prints them: axes, levels, what they cost. */
struct hs_study;
void hs_cli_check_maps(const struct hs_study *st);

#endif
