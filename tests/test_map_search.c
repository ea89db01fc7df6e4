/* The threshold search and the adaptive map (map_search.h) on synthetic regime functions
 * with known boundaries, no physics: a step along a line, a straight boundary, a circle, a
 * sphere. Expected evaluation counts are worked out by hand (bisection: 2 + ceil(log2(1/tol));
 * a straight boundary across a 2-D grid: below), expected boundary cells by brute force over
 * the uniform grid of the finest resolution. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/error.h"
#include "hydroshell/map_search.h"

/* ---- threshold search ---- */

/* A line's change at ustar[line]; side 1 above it. The indicator: 0 none, 1 linear and signed,
 * 2 known above the change only (as the wetting margin is), 3 a square root above only, 4 noise
 * (a continuous indicator that lies). */
typedef struct step_fn {
    const double *ustar;
    int indicator;
    int rounds, evals;
    int undecided_at;    /* a u within 1e-3 of this is undecided (-1: never) */
    int interrupt_after; /* rounds (0: never) */
    unsigned long long noise;
} step_fn;

static int eval_step(void *ctx, size_t n, const hs_search_point *p, hs_search_outcome *out)
{
    step_fn *f = ctx;
    if (f->interrupt_after && f->rounds == f->interrupt_after) return 7;
    f->rounds++;
    for (size_t i = 0; i < n; i++) {
        const double us = f->ustar[p[i].line], u = p[i].u;
        f->evals++;
        out[i].side = u > us;
        if (f->undecided_at >= 0 && fabs(u - 0.5) < 1e-3 && p[i].line == (size_t)f->undecided_at) out[i].side = -1;
        switch (f->indicator) {
        case 1: out[i].indicator = 3.0 * (u - us); break;
        case 2: out[i].indicator = u > us ? 2.0 * (u - us) : (double)NAN; break;
        case 3: out[i].indicator = u > us ? sqrt(u - us) : (double)NAN; break;
        case 4: {
            f->noise = f->noise * 6364136223846793005ULL + 1442695040888963407ULL;
            out[i].indicator = (double)(f->noise >> 11) / 9007199254740992.0 - 0.5;
            break;
        }
        default: out[i].indicator = (double)NAN;
        }
    }
    return 0;
}

static int brackets(const hs_search_line *l, double us, double tol)
{
    return l->status == HS_SEARCH_CONVERGED && l->lo <= us && us < l->hi && l->hi - l->lo <= tol && l->side_lo == 0;
}

static void search_bisection(ht *t)
{
    static const double us[] = {0.31415926, 0.0001, 0.99991, 0.5 + 1e-9, 0.777};
    const size_t n = sizeof us / sizeof us[0];
    for (int k = 0; k < 3; k++) {
        const double tol = k == 0 ? 0.01 : k == 1 ? 1.0 / 150 : 1e-4;
        step_fn f = {.ustar = us, .undecided_at = -1};
        hs_search_line lines[8];
        const hs_search_options o = {.method = HS_SEARCH_BISECTION, .tolerance = tol, .max_steps = 40};
        char msg[256] = "";
        const int s = hs_threshold_search(n, &o, eval_step, &f, lines, msg, sizeof msg);
        const int want = hs_search_bisection_steps(tol);
        int ok = s == HS_SUCCESS, exact = 1;
        for (size_t l = 0; l < n; l++) {
            ok &= brackets(&lines[l], us[l], tol);
            exact &= lines[l].steps == want;
        }
        ht_check(t, ok, "bisection, tol %g: every line's bracket holds its change and is no wider than tol", tol);
        ht_check(t, exact && f.evals == (int)n * want && f.rounds == want - 1,
                 "bisection, tol %g: %d evaluations per line = 2 + ceil(log2(1/tol)), all lines in %d rounds "
                 "(got %d evaluations in %d rounds)",
                 tol, want, want - 1, f.evals, f.rounds);
    }
    ht_check(t,
             hs_search_bisection_steps(0.01) == 9 && hs_search_bisection_steps(1.0 / 150) == 10 &&
                 hs_search_bisection_steps(1.0 / 370) == 11,
             "bisection counts: 9 runs for 1/100 of the range, 10 for 1/150, 11 for 1/370");
}

static void search_secant(ht *t)
{
    static const double us[] = {0.31415926, 0.05, 0.93, 0.62, 0.5001};
    const size_t n = sizeof us / sizeof us[0];
    const double tol = 1e-3;
    const int bis = hs_search_bisection_steps(tol);
    static const char *const what[] = {"", "a linear signed indicator", "a linear indicator known on one side",
                                       "a square-root indicator on one side", "an indicator that is noise"};
    for (int ind = 1; ind <= 4; ind++) {
        step_fn f = {.ustar = us, .indicator = ind, .undecided_at = -1, .noise = 12345};
        hs_search_line lines[8];
        const hs_search_options o = {.method = HS_SEARCH_SECANT, .tolerance = tol, .max_steps = HS_SEARCH_STEPS_MAX};
        char msg[256] = "";
        const int s = hs_threshold_search(n, &o, eval_step, &f, lines, msg, sizeof msg);
        int ok = s == HS_SUCCESS, worst = 0;
        for (size_t l = 0; l < n; l++) {
            ok &= brackets(&lines[l], us[l], tol);
            if (lines[l].steps > worst) worst = lines[l].steps;
        }
        ht_check(t, ok, "secant with %s: every bracket holds its change, no wider than tol", what[ind]);
        /* the bounds: a linear indicator is exact, so regula falsi and one step past the
         * estimate on each side: 4; known on one side it may take bisections until two points
         * lie on that side; the safeguard bisects whenever two rounds did not halve the bracket */
        const int bound = ind == 1 ? 4 : ind == 2 ? 8 : 2 * bis + 2;
        ht_check(t, worst <= bound, "secant with %s: at most %d evaluations per line (worst %d; bisection %d)",
                 what[ind], bound, worst, bis);
    }
}

static void search_edges(ht *t)
{
    static const double us[] = {0.3, 2.0, 0.7};
    step_fn f = {.ustar = us, .undecided_at = 2};
    hs_search_line lines[3];
    const hs_search_options o = {.method = HS_SEARCH_BISECTION, .tolerance = 0.01, .max_steps = 40};
    char msg[256] = "";
    int s = hs_threshold_search(3, &o, eval_step, &f, lines, msg, sizeof msg);
    ht_check(t, s == HS_SUCCESS && brackets(&lines[0], 0.3, 0.01), "a plain line converges beside the others");
    ht_check(t, lines[1].status == HS_SEARCH_NOT_BRACKETED && lines[1].steps == 2,
             "both ends on one side: not bracketed after its 2 runs (%s)", hs_search_status_name(lines[1].status));
    ht_check(t,
             lines[2].status == HS_SEARCH_UNDECIDED && lines[2].steps == 3 && lines[2].lo == 0.0 && lines[2].hi == 1.0,
             "an evaluation that cannot tell its side stops the line, the bracket so far kept (%s, %d steps)",
             hs_search_status_name(lines[2].status), lines[2].steps);
    const hs_search_options capped = {.method = HS_SEARCH_BISECTION, .tolerance = 0.001, .max_steps = 5};
    f = (step_fn){.ustar = us, .undecided_at = -1};
    s = hs_threshold_search(1, &capped, eval_step, &f, lines, msg, sizeof msg);
    ht_check(t,
             s == HS_SUCCESS && lines[0].status == HS_SEARCH_CAPPED && lines[0].steps == 5 && lines[0].lo < 0.3 &&
                 0.3 <= lines[0].hi && fabs(lines[0].hi - lines[0].lo - 0.125) < 1e-15,
             "the step cap stops a line with the bracket it reached (%s, width %g)",
             hs_search_status_name(lines[0].status), lines[0].hi - lines[0].lo);
    f = (step_fn){.ustar = us, .undecided_at = -1, .interrupt_after = 3};
    s = hs_threshold_search(1, &o, eval_step, &f, lines, msg, sizeof msg);
    ht_check(t, s == 7 && lines[0].status == HS_SEARCH_ACTIVE && lines[0].steps == 4,
             "a callback's failure stops the search with its status, the line still active (%d, %d steps)", s,
             lines[0].steps);
    const hs_search_options bad = {.method = HS_SEARCH_BISECTION, .tolerance = 1.5, .max_steps = 40};
    s = hs_threshold_search(1, &bad, eval_step, &f, lines, msg, sizeof msg);
    ht_check(t, s == HS_EINVAL && strstr(msg, "tolerance"), "a tolerance beyond the range is refused: %s", msg);
}

/* ---- adaptive map ---- */

typedef struct shape_fn {
    const hs_map_grid *g;
    int kind; /* 0: x > x0 (axis 0); 1: inside a circle; 2: inside a sphere; 3: circle per slice */
    double x0, cx, cy, cz, r;
    long evals;
    int rounds;
    int interrupt_after; /* rounds; 0 never */
    /* a cache of earlier answers (resuming), keyed by index; NULL: none */
    const hs_map_point *cache;
    size_t n_cache;
    long cache_hits;
} shape_fn;

/* The class at finest-lattice indices idx: in the unit cube. */
static int shape_class(const shape_fn *f, const int *idx)
{
    double u[HS_MAP_AXES_MAX] = {0};
    for (int i = 0; i < f->g->d; i++) u[i] = (double)idx[i] / (double)hs_map_extent(f->g, i);
    switch (f->kind) {
    case 0: return u[0] > f->x0;
    case 1: return hypot(u[0] - f->cx, u[1] - f->cy) < f->r;
    case 2:
        return (u[0] - f->cx) * (u[0] - f->cx) + (u[1] - f->cy) * (u[1] - f->cy) + (u[2] - f->cz) * (u[2] - f->cz) <
               f->r * f->r;
    default: return hypot(u[0] - f->cx, u[1] - f->cy) < f->r * (1.0 + 0.5 * idx[2]) ? 1 + idx[2] : 0;
    }
}

static int eval_shape(void *ctx, size_t n, hs_map_point *p)
{
    shape_fn *f = ctx;
    if (f->interrupt_after && f->rounds == f->interrupt_after) return 9;
    f->rounds++;
    for (size_t i = 0; i < n; i++) {
        int cached = 0;
        for (size_t j = 0; j < f->n_cache && !cached; j++)
            cached = memcmp(f->cache[j].idx, p[i].idx, sizeof p[i].idx) == 0;
        if (cached)
            f->cache_hits++;
        else
            f->evals++;
        p[i].cls = shape_class(f, p[i].idx);
    }
    return 0;
}

/* The boundary cells of the uniform grid of the finest resolution: every finest cell whose
 * corners differ. Compares them with the map's. */
static int same_cells_as_uniform(const hs_map_grid *g, const shape_fn *f, const hs_map_result *r, size_t *n_uniform)
{
    long ext[HS_MAP_AXES_MAX], total = 1;
    int axes[HS_MAP_AXES_MAX], k = 0;
    for (int i = 0; i < g->d; i++) {
        ext[i] = hs_map_extent(g, i);
        total *= g->slice[i] ? ext[i] + 1 : ext[i];
        if (!g->slice[i]) axes[k++] = i;
    }
    size_t found = 0;
    int ok = 1;
    for (long t = 0; t < total; t++) {
        int lo[HS_MAP_AXES_MAX] = {0};
        long rest = t;
        for (int i = g->d - 1; i >= 0; i--) {
            const long m = g->slice[i] ? ext[i] + 1 : ext[i];
            lo[i] = (int)(rest % m);
            rest /= m;
        }
        int first = -1, mixed = 0;
        for (unsigned b = 0; b < (1u << k); b++) {
            int c[HS_MAP_AXES_MAX];
            memcpy(c, lo, sizeof c);
            for (int j = 0; j < k; j++) c[axes[j]] += (int)(b >> j & 1u);
            const int cls = shape_class(f, c);
            if (first < 0)
                first = cls;
            else
                mixed |= cls != first;
        }
        if (!mixed) continue;
        found++;
        int in_map = 0;
        for (size_t e = 0; e < r->n_cells && !in_map; e++) {
            int eq = 1;
            for (int i = 0; i < g->d; i++)
                eq &= r->cells[e].lo[i] == lo[i] && r->cells[e].hi[i] == lo[i] + !g->slice[i];
            in_map = eq;
        }
        ok &= in_map;
    }
    *n_uniform = found;
    return ok && found == r->n_cells;
}

static int classes_right(const shape_fn *f, const hs_map_result *r)
{
    for (size_t i = 0; i < r->n_points; i++)
        if (r->points[i].cls != shape_class(f, r->points[i].idx)) return 0;
    return 1;
}

static void map_line(ht *t)
{
    /* A straight boundary x = x0 across a 2-D grid, between lattice lines at every level: the
     * mixed cells form one column. Refining a column of (n1 - 1) 2^l cells adds its midline,
     * (n1 - 1) 2^(l+1) + 1 points, and the midpoints of its two sides, 2 (n1 - 1) 2^l; its
     * neighbours see one class on the shared side only and stay unrefined. So
     *     evaluations = n0 n1 + sum_{l < L} ((n1 - 1) 2^(l+2) + 1),
     * and the boundary is the column's (n1 - 1) 2^L finest cells. */
    const hs_map_grid g = {.d = 2, .n = {6, 4}, .levels = {4, 4}};
    shape_fn f = {.g = &g, .kind = 0, .x0 = 0.41421356};
    hs_map_result r;
    char msg[256] = "";
    const int s = hs_adaptive_map(&g, eval_shape, &f, &r, msg, sizeof msg);
    long want = 6 * 4;
    for (int l = 0; l < 4; l++) want += 3L * (1L << (l + 2)) + 1;
    ht_check(t, s == HS_SUCCESS && (long)r.n_points == want && f.evals == want,
             "straight boundary: %ld evaluations as counted by hand (got %zu; uniform grid %g)", want, r.n_points,
             r.uniform);
    ht_check(t, r.uniform == 81.0 * 49.0 && r.levels_done == 4 && !r.capped && f.rounds == 5,
             "straight boundary: 4 levels in 5 rounds, uniform grid 81 x 49 (%d levels, %d rounds)", r.levels_done,
             f.rounds);
    int column = r.n_cells == 3 * 16;
    for (size_t e = 0; e < r.n_cells && column; e++) {
        const double a = r.cells[e].lo[0] / 80.0, b = r.cells[e].hi[0] / 80.0;
        column = a < f.x0 && f.x0 < b && r.cells[e].hi[0] - r.cells[e].lo[0] == 1;
    }
    ht_check(t, column, "straight boundary: the boundary is 48 finest cells, each holding x0 (%zu)", r.n_cells);
    hs_map_result_free(&r);
}

static void map_shapes(ht *t)
{
    /* a circle in 2-D */
    const hs_map_grid g2 = {.d = 2, .n = {9, 7}, .levels = {4, 4}};
    shape_fn f = {.g = &g2, .kind = 1, .cx = 0.45, .cy = 0.52, .r = 0.31};
    hs_map_result r;
    char msg[256] = "";
    int s = hs_adaptive_map(&g2, eval_shape, &f, &r, msg, sizeof msg);
    size_t nu = 0;
    int same = s == HS_SUCCESS && same_cells_as_uniform(&g2, &f, &r, &nu);
    ht_check(t, same && classes_right(&f, &r),
             "circle: the map's boundary cells are those of the uniform finest grid (%zu of %zu)", r.n_cells, nu);
    ht_check(t, (double)r.n_points * 5.0 < r.uniform, "circle: %zu evaluations against %g for the uniform grid (%.1fx)",
             r.n_points, r.uniform, r.uniform / (double)r.n_points);
    hs_map_result_free(&r);

    /* a sphere in 3-D */
    const hs_map_grid g3 = {.d = 3, .n = {5, 5, 4}, .levels = {3, 3, 3}};
    f = (shape_fn){.g = &g3, .kind = 2, .cx = 0.5, .cy = 0.47, .cz = 0.55, .r = 0.36};
    s = hs_adaptive_map(&g3, eval_shape, &f, &r, msg, sizeof msg);
    same = s == HS_SUCCESS && same_cells_as_uniform(&g3, &f, &r, &nu);
    ht_check(t, same && classes_right(&f, &r),
             "sphere: the boundary cells are those of the uniform finest grid (%zu of %zu)", r.n_cells, nu);
    ht_check(t, (double)r.n_points * 3.0 < r.uniform, "sphere: %zu evaluations against %g uniform (%.1fx)", r.n_points,
             r.uniform, r.uniform / (double)r.n_points);
    hs_map_result_free(&r);

    /* axes refined to different depths */
    const hs_map_grid ga = {.d = 2, .n = {5, 5}, .levels = {4, 1}};
    f = (shape_fn){.g = &ga, .kind = 1, .cx = 0.5, .cy = 0.5, .r = 0.33};
    s = hs_adaptive_map(&ga, eval_shape, &f, &r, msg, sizeof msg);
    same = s == HS_SUCCESS && same_cells_as_uniform(&ga, &f, &r, &nu);
    ht_check(t, same && r.uniform == 65.0 * 9.0 && r.levels_done == 4,
             "levels 4 and 1: the boundary cells are those of the 65 x 9 uniform grid (%zu of %zu)", r.n_cells, nu);
    hs_map_result_free(&r);

    /* a slice axis: two independent maps (a circle of a different size in each) */
    const hs_map_grid gs = {.d = 3, .n = {7, 7, 2}, .levels = {3, 3, 0}, .slice = {0, 0, 1}};
    f = (shape_fn){.g = &gs, .kind = 3, .cx = 0.5, .cy = 0.5, .r = 0.25};
    s = hs_adaptive_map(&gs, eval_shape, &f, &r, msg, sizeof msg);
    same = s == HS_SUCCESS && same_cells_as_uniform(&gs, &f, &r, &nu);
    int within = 1;
    for (size_t e = 0; e < r.n_cells; e++) within &= r.cells[e].lo[2] == r.cells[e].hi[2];
    ht_check(t, same && within && classes_right(&f, &r),
             "a slice axis: each slice's boundary is that of its uniform grid, no cell spans two slices (%zu cells)",
             r.n_cells);
    hs_map_result_free(&r);
}

static void map_cap_and_resume(ht *t)
{
    const hs_map_grid g = {.d = 2, .n = {9, 7}, .levels = {4, 4}};
    shape_fn f = {.g = &g, .kind = 1, .cx = 0.45, .cy = 0.52, .r = 0.31};
    hs_map_result full;
    char msg[256] = "";
    hs_adaptive_map(&g, eval_shape, &f, &full, msg, sizeof msg);

    /* the cap: a level that would go beyond it is not started */
    hs_map_grid gc = g;
    gc.max_evals = (long)full.n_points - 1;
    shape_fn fc = {.g = &gc, .kind = 1, .cx = 0.45, .cy = 0.52, .r = 0.31};
    hs_map_result capped;
    int s = hs_adaptive_map(&gc, eval_shape, &fc, &capped, msg, sizeof msg);
    ht_check(t,
             s == HS_SUCCESS && capped.capped && capped.levels_done == 3 && (long)capped.n_points <= gc.max_evals &&
                 capped.n_cells > 0,
             "a cap one below the full map's runs stops it after level 3 of 4, with its boundary (%zu runs, %d levels)",
             capped.n_points, capped.levels_done);
    ht_check(t, capped.n_points + capped.next_evals == full.n_points,
             "the capped map says what the level it did not start needs: %zu + %zu = the full map's %zu runs",
             capped.n_points, capped.next_evals, full.n_points);
    hs_map_result_free(&capped);
    gc.max_evals = 10;
    s = hs_adaptive_map(&gc, eval_shape, &fc, &capped, msg, sizeof msg);
    ht_check(t, s == HS_EINVAL && strstr(msg, "coarse grid"), "a cap below the coarse grid is refused: %s", msg);
    hs_map_result_free(&capped);

    /* interrupted after 3 rounds, then run again answering what the first run evaluated from
     * its cache (what --resume does with the completed runs) */
    shape_fn fi = {.g = &g, .kind = 1, .cx = 0.45, .cy = 0.52, .r = 0.31, .interrupt_after = 3};
    hs_map_result part;
    s = hs_adaptive_map(&g, eval_shape, &fi, &part, msg, sizeof msg);
    shape_fn fr = {
        .g = &g, .kind = 1, .cx = 0.45, .cy = 0.52, .r = 0.31, .cache = part.points, .n_cache = part.n_points};
    hs_map_result again;
    const int s2 = hs_adaptive_map(&g, eval_shape, &fr, &again, msg, sizeof msg);
    int same = s2 == HS_SUCCESS && again.n_points == full.n_points && again.n_cells == full.n_cells;
    for (size_t i = 0; same && i < full.n_points; i++)
        same = memcmp(&again.points[i], &full.points[i], sizeof full.points[i]) == 0;
    for (size_t i = 0; same && i < full.n_cells; i++)
        same = memcmp(&again.cells[i], &full.cells[i], sizeof full.cells[i]) == 0;
    ht_check(t, s == 9 && part.n_points > 0 && same,
             "interrupted after 3 rounds (%zu points), the map run again asks for the same points in the same order "
             "and ends as the uninterrupted one",
             part.n_points);
    ht_check(t, fr.cache_hits == (long)part.n_points && fr.evals + (long)part.n_points == (long)full.n_points,
             "resumed: the %zu points evaluated before are asked again, only the %ld others are new", part.n_points,
             fr.evals);
    hs_map_result_free(&part);
    hs_map_result_free(&again);
    hs_map_result_free(&full);

    const hs_map_grid bad = {.d = 2, .n = {1, 5}, .levels = {2, 2}};
    s = hs_adaptive_map(&bad, eval_shape, &f, &part, msg, sizeof msg);
    ht_check(t, s == HS_EINVAL && strstr(msg, "at least 2"), "a map axis of one point is refused: %s", msg);
    hs_map_result_free(&part);
}

static int silent_enomem_line(void *ctx, size_t n, const hs_search_point *p, hs_search_outcome *out)
{
    (void)ctx, (void)n, (void)p, (void)out;
    return HS_ENOMEM;
}

static int silent_enomem_map(void *ctx, size_t n, hs_map_point *p)
{
    (void)ctx, (void)n, (void)p;
    return HS_ENOMEM;
}

/* An allocation that fails without a word (a callback's, a keyset's) still ends in words: the
 * command line has nothing else to print after "hydroshell: ". */
static void out_of_memory_said(ht *t)
{
    const hs_search_options o = {.method = HS_SEARCH_BISECTION, .tolerance = 0.01, .max_steps = 20};
    hs_search_line lines[2];
    char msg[256] = "";
    int s = hs_threshold_search(2, &o, silent_enomem_line, NULL, lines, msg, sizeof msg);
    ht_check(t, s == HS_ENOMEM && strcmp(msg, "out of memory") == 0, "a threshold search's ENOMEM says so: \"%s\"",
             msg);
    const hs_map_grid g = {.d = 2, .n = {3, 3}, .levels = {2, 2}};
    hs_map_result r;
    msg[0] = '\0';
    s = hs_adaptive_map(&g, silent_enomem_map, NULL, &r, msg, sizeof msg);
    hs_map_result_free(&r);
    ht_check(t, s == HS_ENOMEM && strcmp(msg, "out of memory") == 0, "an adaptive map's ENOMEM says so: \"%s\"", msg);
}

int main(void)
{
    ht t = {0, 0};
    search_bisection(&t);
    search_secant(&t);
    search_edges(&t);
    map_line(&t);
    map_shapes(&t);
    map_cap_and_resume(&t);
    out_of_memory_said(&t);
    return ht_finish(&t, "map_search");
}
