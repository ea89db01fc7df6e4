/* The store's own view of a results file (private): the members of hs_output and hs_results,
 * which only the store's modules read (the batch and the maps' writer call functions declared
 * here, never a member), so that what is checked before a file is trusted is checked in one
 * place. */
#ifndef HYDROSHELL_OUTPUT_IMPL_H
#define HYDROSHELL_OUTPUT_IMPL_H

#include <hdf5.h>

#include "h5util.h"
#include "hydroshell/output.h"
#include "store.h"
#include "study/digest.h"

/* A status of the I/O layer only: a file's identity (program, config) cannot be read, as
 * opposed to one that reads and differs (HS_EINVAL). */
#define HSI_DAMAGED 100
/* A file's identity reads and its config differs from the study's (a resume then reuses its
 * runs by key). */
#define HSI_OTHER_CONFIG 101

struct hs_output {
    hid_t file, runs;
    char *path;
    struct hsi_keys *keys;   /* its completed runs by key (keys.h), built at the first look-up */
    struct hsi_study *study; /* its /study table (study_table.h), read at the first change */
};

struct hs_results {
    hid_t file, runs; /* runs -1: /runs cannot be opened (a lenient open) */
    char *path;
    char *config;                          /* /config; NULL: unreadable (a lenient open) */
    char *config_path;                     /* its `path` attribute */
    char **include_paths, **include_texts; /* /config_includes */
    size_t n_includes;
    char shard[64]; /* "i/n" or "" */
    char **table;   /* /run_table; NULL: unreadable (a lenient open) */
    size_t n_table;
    char **names; /* the groups of /runs, in creation order; a lenient open whose /runs
                          cannot be listed takes the table's names instead */
    size_t n;
    int listed;            /* names are the listing of /runs */
    unsigned char *poison; /* per name, 1: a run HDF5 did not come back from in a rehearsal
                              (isolate.c; files in the format before checksums only), never read */
    char why[256];         /* a lenient open: what could not be read ("" if nothing) */
};

/* Opens a results file read-only. Strict (hs_results_open): every part readable. Lenient:
 * HDF5 must open the file; what cannot be read is left NULL and described in r->why. A file in
 * the format before checksums is rehearsed first in a child process (isolate.h). */
int hsi_results_open(const char *path, int lenient, hs_results **out, char *msg, size_t msglen);
/* The same without the rehearsal (the rehearsing child's own). */
int hsi_results_open_raw(const char *path, int lenient, hs_results **out, char *msg, size_t msglen);

/* What a resume or a salvage finds of each run: completed with every byte readable and its
 * digest right (GOOD), not completed (REDO: computed again), or damaged. */
typedef enum hsi_run_state { HSI_RUN_GOOD, HSI_RUN_REDO, HSI_RUN_DAMAGED } hsi_run_state;
typedef struct hsi_scan_run {
    char name[HS_NAME_MAX];
    hsi_run_state state;
    char key[HS_KEY_LEN]; /* GOOD: its key ("" in files before keys) */
    char why[256];        /* DAMAGED: what cannot be read */
} hsi_scan_run;
typedef struct hsi_scan {
    hsi_scan_run *runs; /* in the file's order (r->names) */
    size_t n, good, damaged;
} hsi_scan;
int hsi_results_scan(const hs_results *r, hsi_scan *sc, char *msg, size_t msglen);
void hsi_scan_free(hsi_scan *sc);
/* The names of the runs of state `state`, ", "-separated, into out (truncated with "..."). */
void hsi_scan_names(const hsi_scan *sc, hsi_run_state state, char *out, size_t len);

/* 0 if the file f was written from study st (its text and every included file's) and, for a
 * shard, is that shard of the same run table; HSI_OTHER_CONFIG when its config differs,
 * HS_EINVAL with another difference, HSI_DAMAGED when what it holds of its config cannot be
 * read. */
int hsi_output_identity(hid_t f, const char *path, const hs_study *st, const char *const *names, size_t n,
                        const char *shard, char *msg, size_t msglen);

/* The included files' paths and texts of file f (/config_includes; none: *n 0): 0, or -1 when
 * they cannot be read (nothing allocated then). */
int hsi_output_read_includes(hid_t f, char ***paths, char ***texts, size_t *n);

/* The digest of every variable-length string attribute of the run group `run` and of the
 * objects below it (not of `digest` itself), in name order: written last when a run is
 * committed, checked when it is verified. */
int hsi_output_run_digest(hid_t run, char out[HSI_DIGEST_LEN]);

/* The status of run `name` of the group runs and, when it is completed, its key ("" when it
 * predates keys or is not completed): 0, or -1 when the run is absent or its status unreadable
 * (*status HS_RUN_STATUS_COUNT). */
int hsi_run_key(hid_t runs, const char *name, hs_run_status *status, char key[HS_KEY_LEN]);

/* Copies run `name` of the group src_runs (another file's /runs) into o, with its dimension
 * scales made again there. */
int hsi_output_copy_run(hs_output *o, hid_t src_runs, const char *name, char *msg, size_t msglen);
/* The same under the name `to` (src_runs may be o's own /runs), replacing what o holds under
 * that name (a pending run, or one whose case changed) in its place of /runs' order. */
int hsi_output_copy_run_as(hs_output *o, hid_t src_runs, const char *from, const char *to, char *msg, size_t msglen);

/* A new results file at path holding, in the scan's order, every GOOD run of r (copied) and
 * every other run declared pending; its config is st's, its run table names[0..n), its shard
 * `shard` (NULL: none). *o receives it open (NULL: closed). */
int hsi_output_rebuild(const hs_results *r, const hsi_scan *sc, const char *path, const hs_study *st,
                       const char *const *names, size_t n, const char *shard, hs_output **o, char *msg, size_t msglen);

/* The series of a run (run_writer.c): each a dataset of /runs/<name>/series with units, 1-D in
 * time or 2-D with `scale` (probe_angle, mode_a, mode_b) the scale of its second dimension. */
enum {
#define HSI_SERIES_SCALAR(member, units) HSI_SERIES_##member,
#define HSI_SERIES_VECTOR(member, units, scale) HSI_SERIES_##member,
    HS_SERIES_SCALARS(HSI_SERIES_SCALAR) HSI_SERIES_SCALARS,
    HSI_SERIES_VECTORS_FROM = HSI_SERIES_SCALARS - 1,
    HS_SERIES_VECTORS(HSI_SERIES_VECTOR) HSI_SERIES_COUNT
#undef HSI_SERIES_SCALAR
#undef HSI_SERIES_VECTOR
};
typedef struct hsi_series_column {
    const char *name, *units, *scale;
} hsi_series_column;
extern const hsi_series_column hsi_series[HSI_SERIES_COUNT];

/* Makes the dimension scales of a run group (time, probe_angle, mode_a/b, point) and attaches
 * them to its series and snapshots. */
int hsi_output_scales(hid_t run);

#endif
