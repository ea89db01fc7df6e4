/* A config's `maps` run (docs/config.md, "Maps"): threshold searches and adaptive regime maps
 * whose every evaluation is an ordinary run of the batch, in a group of its own with a
 * deterministic name, and what the results file records of them under /maps/<name>/
 * (docs/output.md). A map's definition is map_spec.h. */
#ifndef HYDROSHELL_MAPS_H
#define HYDROSHELL_MAPS_H

#include <stddef.h>

#include "hydroshell/batch.h"
#include "hydroshell/map_spec.h"
#include "hydroshell/study.h"
#include "hydroshell/validity.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The study's runs, then its maps, into opt->output: hs_batch_run (use_mpi: hs_batch_run_mpi,
 * on every rank) for the runs, then each map level by level, every level's runs one batch
 * appended to the file (completed runs skipped, as --resume does, so an interrupted map
 * resumes where it stopped), and /maps/<name>/ written when the map ends. With maps, the whole
 * study is one change of the output: its lock is held from the runs to the last map, and
 * output.partial renamed over the output only when the last map has been written, so that an
 * interrupted or refused map leaves an earlier output whole. --only names runs and maps;
 * --shard is refused for maps. sum receives every run of the call in order, and partial when
 * it was interrupted or a map failed. Statuses as hs_batch_run's. */
int hs_study_run(const hs_study *st, const hs_batch_options *opt, int use_mpi, hs_batch_summary *sum, char *msg,
                 size_t msglen);

/* ---- what a results file records of its maps (hydroshell info) ---- */

typedef struct hs_map_threshold {
    double over[HS_MAP_AXES_MAX]; /* the over point (SI; an enumerated key's index) */
    hs_search_status status;
    double lower, upper; /* the bracket (SI); NaN when there is none */
    char lower_run[HS_NAME_MAX], upper_run[HS_NAME_MAX];
    char lower_regime[32], upper_regime[32];
    int runs;
} hs_map_threshold;

typedef struct hs_map_info {
    char name[HS_NAME_MAX];
    hs_map_kind kind;
    char method[32], status[32], regimes[256];
    int n_axes, n_over;
    char axes[HS_MAP_AXES_MAX][HS_MAP_KEY_MAX], axis_units[HS_MAP_AXES_MAX][16];
    char over[HS_MAP_AXES_MAX][HS_MAP_KEY_MAX], over_units[HS_MAP_AXES_MAX][16];
    double tolerance; /* threshold */
    long runs, max_runs;
    double uniform_runs; /* a uniform grid (sweep) of the same resolution (tolerance) */
    int levels_done, finest_level;
    long next_level_runs; /* map stopped by its cap: the runs its next level needs */
    size_t n_points, n_cells;
    long regime_count[HS_REGIME_COUNT]; /* points by regime */
    /* The points with a validity hint (validity.h), and by hint in hs_hint's bit order; -1 in
     * a file written before the map recorded them. */
    long hinted, hint_count[HS_HINT_COUNT];
    size_t n_thresholds;
    hs_map_threshold *thresholds;
} hs_map_info;

/* The maps of results file path (none: *n = 0). */
int hs_results_maps(const char *path, hs_map_info **maps, size_t *n, char *msg, size_t msglen);
void hs_map_info_free(hs_map_info *maps, size_t n);

#ifdef __cplusplus
}
#endif

#endif
