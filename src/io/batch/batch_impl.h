/* The pieces of a batch (private), shared by the serial driver (batch.c) and the MPI one
 * (batch_mpi.c): which runs, the results file, computing one run into a scratch file, and
 * committing it. */
#ifndef HYDROSHELL_BATCH_IMPL_H
#define HYDROSHELL_BATCH_IMPL_H

#include "hydroshell/batch.h"
#include "hydroshell/output.h"

/* The batch's run table (after --only: every shard of one batch has the same) and the runs
 * this process's batch does (after --shard). Both arrays point into st and are malloc'd. */
typedef struct hsi_selection {
    const hs_case **table;
    size_t n_table;
    const hs_case **runs;
    size_t n;
    const char **names; /* of table */
    char shard[32];     /* "i/n" or "" */
} hsi_selection;

int hsi_batch_select(const hs_study *st, const hs_batch_options *opt, hsi_selection *sel, char *msg, size_t msglen);
void hsi_batch_selection_free(hsi_selection *sel);

/* The output path names a file (not "", not a folder's name). */
int hsi_batch_check_output(const char *out, char *msg, size_t msglen);

struct hsi_pool;

/* What a batch that is part of a study needs of the study (NULL members: the batch's own):
 * the study whose runs and maps the output holds, the --reuse files, opened once, and whether
 * OUT.partial is the study's own by now (its runs' batch opened it, every run verified, and the
 * lock has been held since): a map's round then continues it without verifying every run again. */
typedef struct hsi_batch_ctx {
    const hs_study *whole;
    struct hsi_pool *pool;
    int own_partial;
} hsi_batch_ctx;

/* Opens or creates opt->output + ".partial" as --force/--resume say (with the lock of
 * opt->output held), and declares the runs; a repair made by a resume is described in notice. */
int hsi_batch_open(const hs_study *st, const hs_batch_options *opt, const hsi_batch_ctx *ctx, const hsi_selection *sel,
                   const char *partial, hs_output **o, char *notice, size_t nlen, char *msg, size_t msglen);

/* Whether case c needs computing: 1 (info says how) if --resume finds its run completed in o
 * with c's key (skipped), or the same case's run is taken by key from another run of o (under
 * --resume) or from the pool (reused); 0 if it must be computed (a damaged run of the pool
 * said so in notice); -1 for a write error (msg). */
int hsi_batch_done_before(hs_output *o, const hs_batch_options *opt, struct hsi_pool *pool, const hs_case *c,
                          hs_batch_run_info *info, char *notice, size_t nlen, char *msg, size_t msglen);

/* Appends text to a summary's notice, "; "-separated (cut where the notice is full). */
void hsi_batch_note(char *notice, size_t nlen, const char *text);

/* The pool of opt->reuse (NULL when none), for a batch not given one by its study. */
int hsi_batch_pool(const hs_batch_options *opt, const hsi_batch_ctx *ctx, struct hsi_pool **own, char *msg,
                   size_t msglen);

/* Computes case c into the scratch file (nothing else is written). info receives the outcome,
 * *has_data whether the scratch file holds a run (not when it could not start). Nonzero only
 * for a write error (msg), which ends the batch. */
int hsi_batch_compute(const hs_case *c, const char *scratch, const hs_batch_options *opt, size_t index, size_t count,
                      hs_batch_run_info *info, int *has_data, char *msg, size_t msglen);

/* Records a computed run of case c in the results file (from scratch if has_data), with c's key. */
int hsi_batch_commit(hs_output *o, const hs_case *c, const hs_batch_run_info *info, const char *scratch, int has_data,
                     char *msg, size_t msglen);

/* Adds a finished run to the summary; returns 1 if the batch must stop (interrupted). */
int hsi_batch_tally(hs_batch_summary *sum, const hs_batch_run_info *info);

/* Appends to a write error without a system reason (a refusal by the file's structure) the
 * way on: salvage, then resume. */
void hsi_batch_write_hint(char *msg, size_t msglen);

/* Closes the file and, unless held, renames partial over the output when the batch ended. */
int hsi_batch_close(const hs_batch_options *opt, hs_output *o, const char *partial, int held, hs_batch_summary *sum,
                    int status, char *msg, size_t msglen);

/* A study that is several batches on one output (its runs, then every round of its maps) is
 * one change of that output: the study takes the lock once, before the first batch, and lets
 * go after the last, and OUT.partial is renamed over OUT only when the last has ended, so that
 * no other process gets in between two rounds and an interrupted or refused map leaves an
 * earlier OUT whole. With `held`, the caller holds the lock (and cleaned up), and the batch
 * leaves OUT.partial for the next; otherwise as hs_batch_run / hs_batch_run_mpi. */
int hsi_batch_run_held(const hs_study *st, const hs_batch_options *opt, int held, const hsi_batch_ctx *ctx,
                       hs_batch_summary *sum, char *msg, size_t msglen);
int hsi_batch_run_mpi_held(const hs_study *st, const hs_batch_options *opt, int held, const hsi_batch_ctx *ctx,
                           hs_batch_summary *sum, char *msg, size_t msglen);

#endif
