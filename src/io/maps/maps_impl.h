/* Between the map driver (maps.c) and the results file (map_output.c), private: what a map
 * reads of each of its runs, and what it records under /maps/<name>/ (docs/output.md). */
#ifndef HYDROSHELL_MAPS_IMPL_H
#define HYDROSHELL_MAPS_IMPL_H

#include <stddef.h>

#include "hydroshell/maps.h"

struct hsi_batch_ctx;

/* What a map reads of a run from the results file. */
typedef struct hsi_map_outcome {
    hs_run_status status;
    hs_regime regime;
    double end_time;    /* s */
    double penetration; /* the deepest point, max_penetration / h' */
    /* The wetting margin: the smallest c c' / (3 R' V) over the samples, 1 for a rigid descent
     * at the impact speed (c = sqrt(6 R' V t)), 0 where the wetting reverses; NaN if unreadable. */
    double margin;
    /* The largest |a_2| / R' over the run: the ring's ovalisation, which eqs (1)-(2) assume
     * small (NaN: no modes, the rigid circle). */
    double ovalisation;
    /* The validity hints of a completed run (validity.h) and those that could be judged. */
    unsigned hints, judged;
} hsi_map_outcome;

/* The outcomes of runs names[0..n) of the results file at path. */
int hsi_map_read_outcomes(const char *path, size_t n, const char *const *names, hsi_map_outcome *out, char *msg,
                          size_t msglen);

/* One point of a map as recorded. */
typedef struct hsi_map_record {
    char run[HS_NAME_MAX];
    double x[HS_MAP_AXES_MAX]; /* the values of the map's axes, then of its over axes (SI) */
    int level;                 /* map: the refinement level that added it; threshold: its step */
    long line;                 /* threshold: its line; map: -1 */
    hsi_map_outcome out;
} hsi_map_record;

/* A threshold's line as recorded: the search's result and the records of its bracket's ends. */
typedef struct hsi_map_line {
    hs_search_line line;
    long lo_rec, hi_rec; /* indices into the records; -1: none */
} hsi_map_line;

typedef struct hsi_map_report {
    const hs_map_spec *m;
    const hsi_map_record *rec;
    size_t n_rec;
    const hsi_map_line *lines;   /* threshold: hs_map_lines(m) of them */
    const hs_map_result *result; /* map */
    const char *status;          /* "complete", "capped" */
    long next_level_runs;        /* map, capped: what the level not started needs */
} hsi_map_report;

/* Map m of study st, every round one batch held in OUT.partial (the study holds the lock), and
 * its group written there when it ends (maps.c). HS_SUCCESS also when a round was interrupted
 * (sum->partial then says so). */
int hsi_map_run(const hs_study *st, const hs_map_spec *m, const hs_batch_options *opt, const char *partial, int use_mpi,
                const struct hsi_batch_ctx *ctx, hs_batch_summary *sum, char *msg, size_t msglen);
/* Rank 0's bytes to every rank (under MPI; nothing otherwise), and this process's rank. */
void hsi_maps_share(int use_mpi, void *buf, size_t bytes);
int hsi_maps_rank(int use_mpi);

/* Writes /maps/<name>/ of report into OUT.partial (replacing an earlier one), with OUT's lock
 * held by the study (maps.c). */
int hsi_map_write(const char *partial, const hsi_map_report *rep, char *msg, size_t msglen);

#endif
