/* Running a study into one results file: the runs in order, each recorded as it ends, a
 * solver failure recorded in its run while the batch goes on (docs/output.md).
 *
 * The files of a batch on OUT (docs/parallel.md): the lock OUT.lock, held for the whole
 * batch (a second process on OUT refuses before it touches anything); OUT.partial, the results
 * so far, renamed over OUT when the batch ends; this process's scratch file
 * OUT.scratch.<pid> (.scratch.<rank>.<pid> under MPI), which only it removes, and new files
 * OUT.partial.new.<pid>, renamed when whole. A later batch holding the lock removes what a
 * killed one left of these. A study with maps (hs_study_run, maps.h) holds the lock and
 * OUT.partial from its runs to its last map, and renames once. */
#ifndef HYDROSHELL_BATCH_H
#define HYDROSHELL_BATCH_H

#include <signal.h>
#include <stddef.h>

#include "hydroshell/output.h"
#include "hydroshell/run.h"
#include "hydroshell/study.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hs_batch_run_info {
    char name[HS_NAME_MAX];
    hs_run_status status;
    hs_regime regime;
    hs_event_kind end_event;
    double end_time; /* [s] */
    double wall_seconds;
    char message[256];
} hs_batch_run_info;

typedef struct hs_progress {
    size_t index, count; /* run index (0-based) among the selected runs */
    const char *name;
    double time;                   /* simulated time [s] */
    const hs_batch_run_info *done; /* non-NULL when the run has just ended */
    /* A map's round: the map's name (NULL otherwise); index and count then count the map's
     * runs so far, across its rounds and levels, and bound is the most it can take (its
     * max_runs, or a threshold's bisection steps), 0 where nothing bounds it. */
    const char *map;
    size_t bound;
} hs_progress;

typedef void (*hs_progress_fn)(void *ctx, const hs_progress *p);

typedef struct hs_batch_options {
    const char *output;      /* results file; written as output.partial, renamed when the batch ends */
    int force;               /* start over: an existing output.partial is replaced at once, an
                            existing output only when the new batch has ended (renamed over it);
                            with resume: drop the runs the study no longer has */
    int resume;              /* continue output.partial (or output), skipping the completed runs
                            that verify and whose key is the case's; damaged runs are computed
                            again. Written from another config, the runs are reused by key
                            (partial.h); completed runs the study no longer has are refused
                            unless force is set too (then dropped). A resume that is refused
                            (an unreadable file, runs it would drop) changes nothing */
    const char *const *only; /* run only these (NULL: all) */
    size_t n_only;
    int shard_index, shard_count; /* shard_count > 0: only the runs i, i + n, i + 2n, ... of
                                     the selection (hydroshell run --shard i/n) */
    /* Results files whose completed runs are taken, by key, instead of computing the same
     * case again (hydroshell run --reuse); each run verified first, a damaged one computed */
    const char *const *reuse;
    size_t n_reuse;
    hs_progress_fn progress;
    void *progress_ctx;
    /* Polled at every step of a run (hs_run_options.interrupt); when it becomes nonzero the
     * current run is stopped and marked "interrupted" (a run that reached its end is kept as
     * completed), and the batch ends, leaving output.partial for --resume. */
    volatile sig_atomic_t *interrupt;
} hs_batch_options;

typedef struct hs_batch_summary {
    size_t n;
    hs_batch_run_info *runs; /* the selected runs, in order (those never reached: absent) */
    size_t completed, failed, interrupted, skipped;
    size_t reused;     /* taken by key: a run of OUT under another name, or of a --reuse file */
    int partial;       /* the batch did not end: results left in output.partial */
    int kept;          /* with partial: output, an earlier complete file, is still there */
    char notice[1024]; /* "" or what the user should know: damaged runs a resume computes
                          again, and where the damaged file was kept */
} hs_batch_summary;

/* HS_SUCCESS when the batch was carried out (failed and interrupted runs included: see sum);
 * HS_EINVAL with msg for anything that stops it (existing output, another process on it,
 * unknown --only name, an unwritable or full disk, a resume refused), in which case results
 * already flushed stay intact and nothing else was changed. */
int hs_batch_run(const hs_study *st, const hs_batch_options *opt, hs_batch_summary *sum, char *msg, size_t msglen);
void hs_batch_summary_free(hs_batch_summary *sum);

/* 1 if this process was started by an MPI launcher (mpirun/mpiexec), with or without MPI
 * support in this build (hs_batch_mpi_init then fails). */
int hs_batch_mpi_launched(void);
/* 1 if this build has MPI support (meson option mpi). */
int hs_batch_mpi_supported(void);
/* hs_batch_run spread over the processes of MPI_COMM_WORLD with dynamic load balancing; rank 0
 * writes the file (the same file hs_batch_run writes) and fills sum, the other ranks compute.
 * Call between MPI_Init and MPI_Finalize (hs_batch_mpi_init / _finalize); every rank returns
 * the same status. HS_EINVAL without MPI support. */
int hs_batch_run_mpi(const hs_study *st, const hs_batch_options *opt, hs_batch_summary *sum, char *msg, size_t msglen);
int hs_batch_mpi_init(int *argc, char ***argv, int *rank, int *size);
void hs_batch_mpi_finalize(void);

#ifdef __cplusplus
}
#endif

#endif
