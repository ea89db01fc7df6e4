/* Where a regime changes, in as few evaluations as possible: the two algorithms behind a
 * config file's `maps` (docs/config.md, "Maps"), free of the physics. Each takes an evaluation
 * callback that is handed every point of one round at once (a batch of runs, in hydroshell;
 * a synthetic regime function in the tests), and is deterministic: the same answers give the
 * same rounds, points and results, which is what lets an interrupted map resume from the runs
 * it completed.
 *
 * - hs_threshold_search: along n independent lines u in [0, 1], the point where a binary
 *   outcome (the side) changes, by bisection or by a safeguarded secant on a continuous
 *   indicator, to a tolerance in u. Every line advances one evaluation per round.
 * - hs_adaptive_map: on a d-dimensional lattice, a coarse grid, then, level by level, the
 *   corners of the halves of every cell whose evaluated corners fall in different classes.
 */
#ifndef HYDROSHELL_MAP_SEARCH_H
#define HYDROSHELL_MAP_SEARCH_H

#include <stddef.h>

#include "hydroshell/names.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HS_MAP_AXES_MAX 8
/* Evaluations of one line of a threshold search, at most (the two ends included). */
#define HS_SEARCH_STEPS_MAX 64

/* ---- threshold search ---- */

#define HS_SEARCH_METHOD_LIST(X)        \
    X(HS_SEARCH_BISECTION, "bisection") \
    X(HS_SEARCH_SECANT, "secant")
HS_NAMES_DECLARE(hs_search_method, hs_search_method, HS_SEARCH_METHOD_LIST, HS_SEARCH_METHOD_COUNT)

/* How a line ended: its bracket is narrower than the tolerance (converged); its two ends are on
 * the same side, so no change is bracketed (an even number of changes, or none); an evaluation
 * could not say which side it is on (undecided: the bracket so far is kept); the step cap. */
#define HS_SEARCH_STATUS_LIST(X)                \
    X(HS_SEARCH_CONVERGED, "converged")         \
    X(HS_SEARCH_NOT_BRACKETED, "not_bracketed") \
    X(HS_SEARCH_UNDECIDED, "undecided")         \
    X(HS_SEARCH_CAPPED, "capped")               \
    X(HS_SEARCH_ACTIVE, "active")
HS_NAMES_DECLARE(hs_search_status, hs_search_status, HS_SEARCH_STATUS_LIST, HS_SEARCH_STATUS_COUNT)

/* One evaluation a search asks for: line, its step (0: u = 0, 1: u = 1, then 2, 3, ...) and u. */
typedef struct hs_search_point {
    size_t line;
    int step;
    double u;
} hs_search_point;

/* Its answer: side 0 or 1, or -1 when the evaluation cannot tell (the line stops, undecided);
 * indicator: a continuous quantity whose zero approximates the change (NaN: none), read by the
 * secant method only. */
typedef struct hs_search_outcome {
    int side;
    double indicator;
} hs_search_outcome;

/* Evaluates the n points of one round into out[0..n); nonzero stops the search, which returns
 * that status (an interrupted batch, a write error). */
typedef int (*hs_search_eval_fn)(void *ctx, size_t n, const hs_search_point *p, hs_search_outcome *out);

typedef struct hs_search_options {
    hs_search_method method;
    double tolerance; /* in u, in (0, 1): a line converges when its bracket is no wider */
    int max_steps;    /* evaluations per line, in [2, HS_SEARCH_STEPS_MAX] */
} hs_search_options;

typedef struct hs_search_line {
    hs_search_status status;
    double lo, hi;        /* the bracket, lo < hi (not_bracketed: 0 and 1) */
    int lo_step, hi_step; /* the steps that evaluated lo and hi */
    int side_lo;          /* the side at lo (the one at hi is the other, when bracketed) */
    int steps;            /* evaluations of this line */
} hs_search_line;

/* The evaluations a bisection of one line takes to the tolerance: 2 + ceil(log2(1/tol)). */
int hs_search_bisection_steps(double tolerance);

/* The refusals hs_threshold_search begins with: HS_SUCCESS or HS_EINVAL (msg; *field, when
 * field is non-NULL, the member refused: "tolerance", "max_steps", "method"). */
int hs_search_options_check(const hs_search_options *o, const char **field, char *msg, size_t msglen);

/* Searches n_lines lines (lines[n_lines] receives the results). HS_SUCCESS, HS_EINVAL for bad
 * options (msg), HS_ENOMEM, or the callback's nonzero status (lines then hold the state so
 * far, the lines still running marked active). */
int hs_threshold_search(size_t n_lines, const hs_search_options *o, hs_search_eval_fn eval, void *ctx,
                        hs_search_line *lines, char *msg, size_t msglen);

/* ---- adaptive map ---- */

/* The lattice: axis i has n[i] coarse points; a map axis is refined levels[i] times (its finest
 * lattice has (n[i] - 1) 2^levels[i] intervals, indices 0..extent); a slice axis (slice[i]) is
 * not: cells never span two of its points, so it holds independent maps side by side (one per
 * value, e.g. a mode count). */
typedef struct hs_map_grid {
    int d;
    int n[HS_MAP_AXES_MAX];
    int levels[HS_MAP_AXES_MAX];
    int slice[HS_MAP_AXES_MAX];
    long max_evals; /* a refinement level that would take the total beyond this is not started;
                       0: no cap */
} hs_map_grid;

/* One evaluated point: finest-lattice indices, the level it was added at (0: the coarse grid),
 * and its class, which the callback fills in (points of one class are in one regime). */
typedef struct hs_map_point {
    int idx[HS_MAP_AXES_MAX];
    int level;
    int cls;
} hs_map_point;

/* A cell of the finest level reached whose corners differ: lower and upper corner indices. */
typedef struct hs_map_cell {
    int lo[HS_MAP_AXES_MAX], hi[HS_MAP_AXES_MAX];
} hs_map_cell;

typedef struct hs_map_result {
    hs_map_point *points; /* in evaluation order (each round sorted by index) */
    size_t n_points;
    hs_map_cell *cells; /* the boundary cells, sorted by lower corner */
    size_t n_cells;
    int levels_done;   /* refinement levels completed */
    int finest;        /* the deepest level of any axis */
    int capped;        /* 1: stopped by max_evals before the finest level */
    size_t next_evals; /* capped: the evaluations the level not started would have needed */
    double uniform;    /* points of the uniform grid of the finest resolution */
} hs_map_result;

/* Fills p[0..n).cls for one round (p[].idx and .level set); nonzero stops the map, which returns
 * that status (the result then holds the rounds completed before). */
typedef int (*hs_map_eval_fn)(void *ctx, size_t n, hs_map_point *p);

/* The finest lattice's largest index along axis i: (n - 1) 2^levels (slice axes: n - 1). */
long hs_map_extent(const hs_map_grid *g, int i);

/* The points of a coarse grid, at most (as a config's runs): more is refused before any is built. */
#define HS_MAP_COARSE_MAX 100000

/* The refusals hs_adaptive_map begins with, so that a caller can refuse a grid before it starts
 * anything: HS_SUCCESS or HS_EINVAL, msg the reason, *field (when non-NULL) the member refused
 * ("d", "n", "levels", "slice", "max_evals") and *axis its axis (-1: the grid as a whole; the
 * message then names no axis). Refused: an axis of too few points, more than 20 levels or 2^24
 * intervals at the finest level; a coarse grid (the product of n, in double) of more than
 * HS_MAP_COARSE_MAX points or more than max_evals. */
int hs_map_grid_check(const hs_map_grid *g, const char **field, int *axis, char *msg, size_t msglen);

/* Runs the map. HS_SUCCESS, HS_EINVAL for a bad grid (msg), HS_ENOMEM or the callback's status.
 * The result is the caller's to free with hs_map_result_free, whatever the status. */
int hs_adaptive_map(const hs_map_grid *g, hs_map_eval_fn eval, void *ctx, hs_map_result *res, char *msg, size_t msglen);
void hs_map_result_free(hs_map_result *res);

#ifdef __cplusplus
}
#endif

#endif
