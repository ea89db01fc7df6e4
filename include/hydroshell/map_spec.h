/* A map of a config's `maps` (docs/config.md, "Maps") as the study holds it: a threshold
 * search or an adaptive regime map, its axes, the lattice and names of its points and the case
 * of each, and every refusal of its definition. Part of the study's data model: what runs a map
 * and what the results file records of it is maps.h. The algorithms are those of
 * map_search.h. */
#ifndef HYDROSHELL_MAP_SPEC_H
#define HYDROSHELL_MAP_SPEC_H

#include <stddef.h>

#include "hydroshell/map_search.h"
#include "hydroshell/study.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HS_MAP_KIND_LIST(X)          \
    X(HS_MAP_THRESHOLD, "threshold") \
    X(HS_MAP_ADAPTIVE, "map")
HS_NAMES_DECLARE(hs_map_kind, hs_map_kind, HS_MAP_KIND_LIST, HS_MAP_KIND_COUNT)

/* Values of an `over` axis given as a list, at most. */
#define HS_MAP_VALUES_MAX 64
#define HS_MAP_KEY_MAX 48

/* One axis: the key it sets, a range (from, to, n points, linear or log) or a list of values
 * (over axes only; an enumerated key's values as their index), and for a map axis its levels. */
typedef struct hs_map_axis {
    char key[HS_MAP_KEY_MAX]; /* "shell.thickness" */
    char unit[16];            /* the key's SI unit ("m", "m/s", "1") */
    int n;                    /* points: of the coarse grid (map axis) or of the over axis */
    double from, to;          /* SI; a range when n_values is 0 */
    int log;                  /* log spacing of a range */
    int n_values;             /* > 0: the axis is values[0..n_values) */
    double values[HS_MAP_VALUES_MAX];
    int levels; /* map axes: refinement levels */
} hs_map_axis;

typedef struct hs_map_spec {
    char name[HS_NAME_MAX];
    hs_map_kind kind;
    hs_case base; /* every point's settings but its axes' (defaults and the map's own) */
    int n_axes;   /* threshold: 1, the searched key (from, to); map: its axes */
    hs_map_axis axes[HS_MAP_AXES_MAX];
    int n_over; /* a threshold or map for every point of these */
    hs_map_axis over[HS_MAP_AXES_MAX];
    double tolerance; /* threshold: the bracket's width to reach, in the key's SI unit */
    hs_search_method method;
    unsigned regimes; /* bit r set: regime r on one side (threshold) / in one class (map);
                             0 (maps only): every regime a class of its own */
    long max_runs;    /* 0: no cap */
} hs_map_spec;

/* The value of an axis at point index i (0 <= i < n) of a range or a list, and at a fraction u
 * in [0, 1] of a range (the threshold's key; linear). */
double hs_map_axis_value(const hs_map_axis *a, int i);
double hs_map_axis_at(const hs_map_axis *a, double u);
/* The value of a map's lattice index idx along column i: i < n_axes, its axis on the finest
 * lattice ((n - 1) 2^levels intervals); else over axis i - n_axes at its idx-th point. */
double hs_map_coordinate(const hs_map_spec *m, int i, long idx);

/* A value of key `key` for people: lengths in mm, times in ms, an enumerated key's name, else
 * SI with its unit ("0.785 mm", "constant_velocity", "3.5 m/s"). */
const char *hs_map_value_text(const char *key, double v, char *buf, size_t len);

/* The regimes of a mask as "a b c" (buf of len), "" for 0. */
const char *hs_map_regimes_text(unsigned mask, char *buf, size_t len);

/* The lines of a threshold (the product of its over axes) or the lattice of a map (its axes,
 * then its over axes as slices) and the deterministic names of their runs:
 *   threshold  <map>_<line>_<step>       line 0-based over the over axes (the first slowest),
 *                                        step 0 the `from` end, 1 the `to` end, then 2, 3, ...
 *   map        <map>_<i1>_<i2>...        finest-lattice indices of the map axes, then the
 *                                        index of each over axis
 * each index zero-padded to the width of its largest value. */
size_t hs_map_lines(const hs_map_spec *m);
void hs_map_grid_of(const hs_map_spec *m, hs_map_grid *g);
int hs_map_threshold_name(const hs_map_spec *m, size_t line, int step, char *out, size_t len);
int hs_map_point_name(const hs_map_spec *m, const int *idx, char *out, size_t len);

/* The runs a threshold gives each of its lines: HS_SEARCH_STEPS_MAX, or max_runs shared out
 * over the lines when that is fewer (a map hs_map_spec_check accepts). */
int hs_map_threshold_steps(const hs_map_spec *m);

/* Every refusal hs_study_run would make of map m's definition, made before anything runs, so
 * that the config reader refuses the same maps (`check` and `run` cannot disagree): a lattice
 * hs_map_grid_check refuses (an axis past 2^24 intervals at its finest level, a coarse grid of
 * more than HS_MAP_COARSE_MAX points or more than max_runs), a threshold of more than
 * HS_MAP_COARSE_MAX lines, or whose max_runs leaves a line fewer than 2 runs, or whose options
 * hs_search_options_check refuses. Counts are taken in double, never overflowed. HS_SUCCESS
 * or HS_EINVAL with msg ("map 'NAME': ..."); *member (when non-NULL) receives the config member
 * at fault ("steps", "levels", "max_runs", "over", "tolerance", "method", "map") and *axis its
 * axis (0..n_axes-1 the map's axes, n_axes + j over axis j; -1 none). */
int hs_map_spec_check(const hs_map_spec *m, const char **member, int *axis, char *msg, size_t msglen);

/* The case of a map's point: its base with the axes' values (axis_values: the map axes' SI
 * values, NULL for none; line: the over point), named `name`. */
void hs_map_case(const hs_map_spec *m, const double *axis_values, size_t line, const char *name, hs_case *out);

#ifdef __cplusplus
}
#endif

#endif
