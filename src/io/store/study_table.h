/* The results file's /study group (private): the study as one table, one row per run of /runs
 * in its creation order (docs/output.md, "study/"). Derived data: every row is built from its
 * run group by one function, whatever path wrote the run (a commit, a copy by merge, salvage,
 * a resume or --reuse, a declaration), staged, and written before the file's next flush, so
 * that a commit's flush holds its run's row. Never read to trust a run: a resume rebuilds it
 * from the runs. */
#ifndef HYDROSHELL_STUDY_TABLE_H
#define HYDROSHELL_STUDY_TABLE_H

#include "hydroshell/output.h"

typedef struct hsi_study hsi_study;

/* Stages the row of run `name` of o, built from its group as it stands (a new name gets the
 * next row), writing the staged rows when they are many: 0, or -1 (out of memory, or the write
 * failed: errno as the system left it). */
int hsi_study_put(hs_output *o, const char *name);
/* Writes the staged rows (the space reserved first; the table created where the file has
 * none): 0 or -1 (errno as the system left it). Call before a flush. */
int hsi_study_sync(hs_output *o);
/* Drops the table and stages every run's row again, in /runs' creation order (written by the
 * next hsi_study_sync): after runs were deleted, or where the table may be stale. */
int hsi_study_rebuild(hs_output *o);
void hsi_study_free(hsi_study *s);

#endif
