/* Shared by the results-file modules (private): output.c (the file a batch writes),
 * run_writer.c (one run's scratch file), results.c (reading) and merge.c. */
#ifndef HYDROSHELL_OUTPUT_IMPL_H
#define HYDROSHELL_OUTPUT_IMPL_H

#include <hdf5.h>

#include "h5util.h"
#include "hydroshell/output.h"

struct hs_output {
    hid_t file, runs;
    char *path;
};

struct hs_results {
    hid_t file, runs;
    char *path;
    char *config;      /* /config */
    char *config_path; /* its `path` attribute */
    char shard[64];    /* "i/n" or "" */
    char **table;      /* /run_table */
    size_t n_table;
    char **names;      /* the groups of /runs, in creation order */
    size_t n;
};

/* The series of a run (run_writer.c): each a dataset of /runs/<name>/series with units, 1-D in
 * time or 2-D with `scale` (probe_angle, mode_a, mode_b) the scale of its second dimension. */
#define HSI_SERIES_COUNT 17
typedef struct hsi_series_column {
    const char *name, *units, *scale;
} hsi_series_column;
extern const hsi_series_column hsi_series[HSI_SERIES_COUNT];

/* Makes the dimension scales of a run group (time, probe_angle, mode_a/b, point) and attaches
 * them to its series and snapshots. */
int hsi_output_scales(hid_t run);

/* The names of the links of group g in creation order (NULL-terminated, malloc'd; NULL when out
 * of memory or unreadable), freed with hsi_h5_free_names(v, n). */
char **hsi_output_links(hid_t g, H5_index_t order, size_t *n);

#endif
