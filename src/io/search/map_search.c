/* The threshold search and the adaptive map (include/hydroshell/map_search.h): pure
 * algorithms on the unit interval and on an integer lattice; the callers turn u and lattice
 * indices into parameter values and runs. */
#include "hydroshell/map_search.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"

HS_NAMES_DEFINE(hs_search_method, hs_search_method, HS_SEARCH_METHOD_LIST, HS_SEARCH_METHOD_COUNT, "search method")
HS_NAMES_DEFINE(hs_search_status, hs_search_status, HS_SEARCH_STATUS_LIST, HS_SEARCH_STATUS_COUNT, "search status")

/* ---- threshold search ---- */

/* What a line has seen: every evaluation (u, side, indicator) by step, the bracket as indices
 * into them, and the bracket's width after each round, for the safeguard. */
typedef struct line_state {
    double u[HS_SEARCH_STEPS_MAX], ind[HS_SEARCH_STEPS_MAX];
    int side[HS_SEARCH_STEPS_MAX];
    int n;
    int lo, hi;
    double width[HS_SEARCH_STEPS_MAX];
    int rounds;
} line_state;

/* A bracket of width w meets the tolerance; the slack absorbs the rounding of a tolerance
 * given as a fraction of the range (0.009375 / 0.6 for 1/64). */
static int narrow_enough(double w, double tolerance) { return w <= tolerance * (1.0 + 1e-9); }

int hs_search_bisection_steps(double tolerance)
{
    int k = 0;
    for (double w = 1.0; !narrow_enough(w, tolerance) && k < HS_SEARCH_STEPS_MAX; w *= 0.5) k++;
    return 2 + k;
}

/* The zero of the line through (u1, f1) and (u2, f2); NaN when it is flat. */
static double zero_of_line(double u1, double f1, double u2, double f2)
{
    if (!(f1 != f2) || !isfinite(f1) || !isfinite(f2)) return (double)NAN;
    return u1 - f1 * (u2 - u1) / (f2 - f1);
}

/* The zero of the quadratic in f through (u[k], f[k]), k < 3, as a function u(f) (inverse
 * quadratic interpolation): exact for an indicator that vanishes like a square root; NaN when
 * two f coincide. */
static double inverse_quadratic(const double *u, const double *f)
{
    if (f[0] == f[1] || f[0] == f[2] || f[1] == f[2]) return (double)NAN;
    double z = 0.0;
    for (int i = 0; i < 3; i++) {
        double w = u[i];
        for (int j = 0; j < 3; j++)
            if (j != i) w *= (0.0 - f[j]) / (f[i] - f[j]);
        z += w;
    }
    return z;
}

/* The secant's estimate of the change: regula falsi between the ends when their indicators
 * have opposite signs; else an extrapolation to the indicator's zero from one end and the
 * nearest points beyond it (the indicator known on one side only, as the wetting margin is):
 * through three points as u(f) where there are three (a margin that vanishes like a power
 * between 1/2 and 1 bends the line through two), through two otherwise, from the end whose
 * indicator is nearer zero, if it points into the bracket; NaN when neither applies. */
static double secant_estimate(const line_state *s)
{
    const double ulo = s->u[s->lo], uhi = s->u[s->hi], flo = s->ind[s->lo], fhi = s->ind[s->hi];
    if (isfinite(flo) && isfinite(fhi) && flo * fhi < 0.0) return zero_of_line(ulo, flo, uhi, fhi);
    double best = (double)NAN, best_f = HUGE_VAL;
    for (int e = 0; e < 2; e++) {
        const int end = e ? s->hi : s->lo;
        const double ue = s->u[end], fe = s->ind[end];
        if (!isfinite(fe) || fe == 0.0) continue;
        /* the two nearest evaluations beyond this end, with indicators of the same sign */
        int near[2] = {-1, -1};
        for (int k = 0; k < s->n; k++) {
            const int beyond = e ? s->u[k] > ue : s->u[k] < ue;
            if (k == end || !beyond || !isfinite(s->ind[k]) || s->ind[k] * fe <= 0.0) continue;
            const double d = fabs(s->u[k] - ue);
            if (near[0] < 0 || d < fabs(s->u[near[0]] - ue))
                near[1] = near[0], near[0] = k;
            else if (near[1] < 0 || d < fabs(s->u[near[1]] - ue))
                near[1] = k;
        }
        if (near[0] < 0) continue;
        double z = zero_of_line(ue, fe, s->u[near[0]], s->ind[near[0]]);
        if (near[1] >= 0) {
            const double u3[3] = {ue, s->u[near[0]], s->u[near[1]]};
            const double f3[3] = {fe, s->ind[near[0]], s->ind[near[1]]};
            const double q = inverse_quadratic(u3, f3);
            /* kept only where it lies between the end and the line's zero or beyond it on the
             * bracket's side: a bend the other way is the quadratic's, not the indicator's */
            if (isfinite(q) && (e ? q < ue : q > ue)) z = q;
        }
        const int inside = e ? z < ue : z > ue;
        if (isfinite(z) && inside && fabs(fe) < best_f) best = z, best_f = fabs(fe);
    }
    return best;
}

/* The next u of an active line. */
static double propose(const line_state *s, const hs_search_options *o)
{
    const double lo = s->u[s->lo], hi = s->u[s->hi], w = hi - lo, mid = 0.5 * (lo + hi);
    if (o->method == HS_SEARCH_BISECTION) return mid;
    /* safeguard: two rounds that did not halve the bracket make the next one a bisection */
    if (s->rounds >= 2 && w > 0.5 * s->width[s->rounds - 2]) return mid;
    const double est = secant_estimate(s);
    /* an estimate outside the bracket contradicts what the bracket knows: bisect */
    if (!isfinite(est) || est <= lo || est >= hi) return mid;
    /* Step just past the estimate towards the end farther from it: if the estimate is within
     * 0.45 tol of the change, this moves that end to within 0.45 tol, and the next round's
     * does the same for the other: a bracket of 0.9 tol in two rounds. */
    const double delta = 0.45 * o->tolerance;
    double u = est + (est - lo > hi - est ? -delta : delta);
    const double m = 0.25 * o->tolerance;
    if (u < lo + m) u = lo + m;
    if (u > hi - m) u = hi - m;
    return u;
}

static void line_result(const line_state *s, hs_search_status status, hs_search_line *out)
{
    *out = (hs_search_line){.status = status,
                            .lo = s->u[s->lo],
                            .hi = s->u[s->hi],
                            .lo_step = s->lo,
                            .hi_step = s->hi,
                            .side_lo = s->side[s->lo],
                            .steps = s->n};
}

/* Records one evaluation of an active line and says how the line stands after it. */
static hs_search_status line_update(line_state *s, const hs_search_options *o, double u, const hs_search_outcome *r)
{
    const int k = s->n++;
    s->u[k] = u, s->side[k] = r->side, s->ind[k] = r->indicator;
    if (r->side != 0 && r->side != 1) return HS_SEARCH_UNDECIDED;
    if (r->side == s->side[s->lo])
        s->lo = k;
    else
        s->hi = k;
    s->width[s->rounds++] = s->u[s->hi] - s->u[s->lo];
    if (narrow_enough(s->u[s->hi] - s->u[s->lo], o->tolerance)) return HS_SEARCH_CONVERGED;
    if (s->n >= o->max_steps) return HS_SEARCH_CAPPED;
    return HS_SEARCH_ACTIVE;
}

int hs_search_options_check(const hs_search_options *o, const char **field, char *msg, size_t msglen)
{
    if (!(o->tolerance > 0.0 && o->tolerance < 1.0))
        return hs_check_fail("tolerance", field, msg, msglen, "search tolerance %g: it must lie in (0, 1) of the range",
                             o->tolerance);
    if (o->max_steps < 2 || o->max_steps > HS_SEARCH_STEPS_MAX)
        return hs_check_fail("max_steps", field, msg, msglen, "search steps %d: at most %d, at least 2", o->max_steps,
                             HS_SEARCH_STEPS_MAX);
    if ((unsigned)o->method >= HS_SEARCH_METHOD_COUNT)
        return hs_check_fail("method", field, msg, msglen, "unknown search method");
    return HS_SUCCESS;
}

int hs_threshold_search(size_t n_lines, const hs_search_options *o, hs_search_eval_fn eval, void *ctx,
                        hs_search_line *lines, char *msg, size_t msglen)
{
    if (hs_search_options_check(o, NULL, msg, msglen)) return HS_EINVAL;
    if (n_lines == 0) return HS_SUCCESS;
    line_state *st = calloc(n_lines, sizeof *st);
    hs_search_point *pts = calloc(2 * n_lines, sizeof *pts);
    hs_search_outcome *out = calloc(2 * n_lines, sizeof *out);
    size_t *which = calloc(2 * n_lines, sizeof *which);
    if (!st || !pts || !out || !which) {
        free(st), free(pts), free(out), free(which);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    /* round 0: both ends of every line */
    for (size_t l = 0; l < n_lines; l++) {
        pts[2 * l] = (hs_search_point){.line = l, .step = 0, .u = 0.0};
        pts[2 * l + 1] = (hs_search_point){.line = l, .step = 1, .u = 1.0};
        lines[l] = (hs_search_line){.status = HS_SEARCH_ACTIVE, .lo = 0.0, .hi = 1.0, .lo_step = 0, .hi_step = 1};
    }
    int s = eval(ctx, 2 * n_lines, pts, out);
    size_t active = 0;
    for (size_t l = 0; !s && l < n_lines; l++) {
        line_state *ls = &st[l];
        for (int e = 0; e < 2; e++) {
            ls->u[e] = (double)e, ls->side[e] = out[2 * l + (size_t)e].side,
            ls->ind[e] = out[2 * l + (size_t)e].indicator;
        }
        ls->n = 2, ls->lo = 0, ls->hi = 1;
        hs_search_status status = HS_SEARCH_ACTIVE;
        if (ls->side[0] < 0 || ls->side[0] > 1 || ls->side[1] < 0 || ls->side[1] > 1)
            status = HS_SEARCH_UNDECIDED;
        else if (ls->side[0] == ls->side[1])
            status = HS_SEARCH_NOT_BRACKETED;
        else if (o->max_steps <= 2)
            status = HS_SEARCH_CAPPED;
        line_result(ls, status, &lines[l]);
        active += status == HS_SEARCH_ACTIVE;
    }
    /* then one evaluation per active line and round */
    while (!s && active > 0) {
        size_t n = 0;
        for (size_t l = 0; l < n_lines; l++) {
            if (lines[l].status != HS_SEARCH_ACTIVE) continue;
            pts[n] = (hs_search_point){.line = l, .step = st[l].n, .u = propose(&st[l], o)};
            which[n++] = l;
        }
        s = eval(ctx, n, pts, out);
        for (size_t i = 0; !s && i < n; i++) {
            const size_t l = which[i];
            const hs_search_status status = line_update(&st[l], o, pts[i].u, &out[i]);
            line_result(&st[l], status, &lines[l]);
            if (status != HS_SEARCH_ACTIVE) active--;
        }
    }
    free(st), free(pts), free(out), free(which);
    /* a callback's allocation failure may come without a word */
    return s == HS_ENOMEM ? hs_error(msg, msglen, s, "out of memory") : s;
}

/* ---- adaptive map ---- */

/* A set of lattice keys (d ints each) with their insertion index: open addressing. */
typedef struct keyset {
    int d;
    size_t n, cap; /* keys stored */
    int *keys;     /* cap x d */
    size_t *slot;  /* tcap entries: key index + 1, 0 empty */
    size_t tcap;
} keyset;

static uint64_t key_hash(const int *k, int d)
{
    uint64_t h = 1469598103934665603ULL;
    for (int i = 0; i < d; i++) {
        h ^= (uint64_t)(uint32_t)k[i];
        h *= 1099511628211ULL;
        h ^= h >> 29;
    }
    return h;
}

static void keyset_free(keyset *ks)
{
    free(ks->keys), free(ks->slot);
    memset(ks, 0, sizeof *ks);
}

static size_t keyset_find(const keyset *ks, const int *k)
{
    if (ks->tcap == 0) return (size_t)-1;
    for (size_t j = key_hash(k, ks->d) & (ks->tcap - 1);; j = (j + 1) & (ks->tcap - 1)) {
        const size_t e = ks->slot[j];
        if (e == 0) return (size_t)-1;
        if (memcmp(&ks->keys[(e - 1) * (size_t)ks->d], k, (size_t)ks->d * sizeof *k) == 0) return e - 1;
    }
}

static int keyset_rehash(keyset *ks, size_t tcap)
{
    size_t *slot = calloc(tcap, sizeof *slot);
    if (slot == NULL) return HS_ENOMEM;
    for (size_t e = 0; e < ks->n; e++) {
        size_t j = key_hash(&ks->keys[e * (size_t)ks->d], ks->d) & (tcap - 1);
        while (slot[j]) j = (j + 1) & (tcap - 1);
        slot[j] = e + 1;
    }
    free(ks->slot);
    ks->slot = slot, ks->tcap = tcap;
    return HS_SUCCESS;
}

/* Adds k unless present; *index receives its index, *added whether it is new. */
static int keyset_add(keyset *ks, const int *k, size_t *index, int *added)
{
    const size_t found = keyset_find(ks, k);
    *added = found == (size_t)-1;
    if (!*added) {
        *index = found;
        return HS_SUCCESS;
    }
    if (ks->n == ks->cap) {
        const size_t cap = ks->cap ? 2 * ks->cap : 64;
        int *keys = realloc(ks->keys, cap * (size_t)ks->d * sizeof *keys);
        if (keys == NULL) return HS_ENOMEM;
        ks->keys = keys, ks->cap = cap;
    }
    if (2 * (ks->n + 1) > ks->tcap && keyset_rehash(ks, ks->tcap ? 2 * ks->tcap : 128)) return HS_ENOMEM;
    memcpy(&ks->keys[ks->n * (size_t)ks->d], k, (size_t)ks->d * sizeof *k);
    size_t j = key_hash(k, ks->d) & (ks->tcap - 1);
    while (ks->slot[j]) j = (j + 1) & (ks->tcap - 1);
    ks->slot[j] = ++ks->n;
    *index = ks->n - 1;
    return HS_SUCCESS;
}

long hs_map_extent(const hs_map_grid *g, int i)
{
    if (g->slice[i]) return g->n[i] - 1;
    return (long)(g->n[i] - 1) << g->levels[i];
}

/* The state of a map between levels. */
typedef struct mapper {
    const hs_map_grid *g;
    int d;
    int finest;
    long extent[HS_MAP_AXES_MAX];
    keyset points; /* every evaluated point, index = its position in res->points */
    hs_map_result *res;
    size_t cap_points;
} mapper;

/* Cell size along axis i at level l (slice axes: 0, a cell holds one of their values). */
static int cell_size(const mapper *m, int i, int l)
{
    if (m->g->slice[i]) return 0;
    const int li = m->g->levels[i];
    return 1 << (li - (l < li ? l : li));
}

static int cmp_keys(const int *a, const int *b, int d)
{
    for (int i = 0; i < d; i++)
        if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
    return 0;
}

static int cmp_point(const void *a, const void *b)
{
    const hs_map_point *p = a, *q = b;
    return cmp_keys(p->idx, q->idx, HS_MAP_AXES_MAX);
}

static int cmp_cell(const void *a, const void *b)
{
    const hs_map_cell *p = a, *q = b;
    return cmp_keys(p->lo, q->lo, HS_MAP_AXES_MAX);
}

/* The number of corners of a cell and the map axes they vary along. */
static int map_axes(const mapper *m, int *axes)
{
    int k = 0;
    for (int i = 0; i < m->d; i++)
        if (!m->g->slice[i]) axes[k++] = i;
    return k;
}

/* 1 if the evaluated corners of the cell at `lo` (level l) fall in two or more classes. */
static int cell_mixed(const mapper *m, const int *lo, int l)
{
    int axes[HS_MAP_AXES_MAX];
    const int k = map_axes(m, axes);
    int first = -1;
    for (unsigned b = 0; b < (1u << k); b++) {
        int c[HS_MAP_AXES_MAX] = {0};
        memcpy(c, lo, (size_t)m->d * sizeof *c);
        for (int j = 0; j < k; j++)
            if (b >> j & 1u) c[axes[j]] += cell_size(m, axes[j], l);
        const size_t e = keyset_find(&m->points, c);
        if (e == (size_t)-1) continue;
        const int cls = m->res->points[e].cls;
        if (first < 0)
            first = cls;
        else if (cls != first)
            return 1;
    }
    return 0;
}

/* Adds the level-l cells that have point p as a corner to the candidate set. */
static int cells_around(const mapper *m, const int *p, int l, keyset *cells)
{
    int axes[HS_MAP_AXES_MAX];
    const int k = map_axes(m, axes);
    for (unsigned b = 0; b < (1u << k); b++) {
        int lo[HS_MAP_AXES_MAX] = {0};
        memcpy(lo, p, (size_t)m->d * sizeof *lo);
        int ok = 1;
        for (int j = 0; j < k && ok; j++) {
            const int i = axes[j], s = cell_size(m, i, l);
            if (b >> j & 1u) lo[i] -= s;
            ok = lo[i] >= 0 && lo[i] + s <= m->extent[i] && lo[i] % s == 0;
        }
        size_t index;
        int added;
        if (ok && keyset_add(cells, lo, &index, &added)) return HS_ENOMEM;
    }
    return HS_SUCCESS;
}

/* The unevaluated corners of the level-(l + 1) halves of the level-l cell at lo, into fresh. */
static int split_cell(mapper *m, const int *lo, int l, keyset *fresh)
{
    int axes[HS_MAP_AXES_MAX];
    const int k = map_axes(m, axes);
    /* the 3 (split axes) or 2 (axes already at their finest) lattice lines of the cell */
    int lines[HS_MAP_AXES_MAX], step[HS_MAP_AXES_MAX];
    long total = 1;
    for (int j = 0; j < k; j++) {
        const int i = axes[j], s = cell_size(m, i, l), s1 = cell_size(m, i, l + 1);
        step[j] = s1;
        lines[j] = s / s1 + 1;
        total *= lines[j];
    }
    for (long t = 0; t < total; t++) {
        int c[HS_MAP_AXES_MAX] = {0};
        memcpy(c, lo, (size_t)m->d * sizeof *c);
        long rest = t;
        for (int j = 0; j < k; j++) {
            c[axes[j]] += (int)(rest % lines[j]) * step[j];
            rest /= lines[j];
        }
        if (keyset_find(&m->points, c) != (size_t)-1) continue;
        size_t index;
        int added;
        if (keyset_add(fresh, c, &index, &added)) return HS_ENOMEM;
    }
    return HS_SUCCESS;
}

/* Evaluates the points of fresh (level l) as one round, in index order, and records them. */
static int evaluate(mapper *m, const keyset *fresh, int l, hs_map_eval_fn eval, void *ctx)
{
    hs_map_result *res = m->res;
    if (res->n_points + fresh->n > m->cap_points) {
        size_t cap = m->cap_points ? m->cap_points : 64;
        while (cap < res->n_points + fresh->n) cap *= 2;
        hs_map_point *p = realloc(res->points, cap * sizeof *p);
        if (p == NULL) return HS_ENOMEM;
        res->points = p, m->cap_points = cap;
    }
    hs_map_point *round = res->points + res->n_points;
    for (size_t e = 0; e < fresh->n; e++) {
        round[e] = (hs_map_point){.level = l, .cls = -1};
        memcpy(round[e].idx, &fresh->keys[e * (size_t)m->d], (size_t)m->d * sizeof(int));
    }
    qsort(round, fresh->n, sizeof *round, cmp_point);
    const int s = eval(ctx, fresh->n, round);
    if (s) return s;
    for (size_t e = 0; e < fresh->n; e++) {
        size_t index;
        int added;
        if (keyset_add(&m->points, round[e].idx, &index, &added)) return HS_ENOMEM;
    }
    res->n_points += fresh->n;
    return HS_SUCCESS;
}

int hs_map_grid_check(const hs_map_grid *g, const char **field, int *axis, char *msg, size_t msglen)
{
    *axis = -1;
    if (g->d < 1 || g->d > HS_MAP_AXES_MAX)
        return hs_check_fail("d", field, msg, msglen, "a map has 1 to %d axes, not %d", HS_MAP_AXES_MAX, g->d);
    int mapped = 0;
    double coarse = 1.0; /* in double: the product of eight axes' points overflows any integer */
    for (int i = 0; i < g->d; i++) {
        *axis = i;
        if (g->n[i] < (g->slice[i] ? 1 : 2))
            return hs_check_fail("n", field, msg, msglen, "%d points; a map axis needs at least 2", g->n[i]);
        if (!g->slice[i] && (g->levels[i] < 0 || g->levels[i] > 20))
            return hs_check_fail("levels", field, msg, msglen, "%d levels; at most 20", g->levels[i]);
        const double extent = g->slice[i] ? g->n[i] - 1.0 : (g->n[i] - 1.0) * ldexp(1.0, g->levels[i]);
        if (extent > 1 << 24)
            return hs_check_fail("levels", field, msg, msglen,
                                 "%d points refined %d times: %.0f intervals at the finest level; at most %d", g->n[i],
                                 g->levels[i], extent, 1 << 24);
        mapped += !g->slice[i];
        coarse *= g->n[i];
    }
    *axis = -1;
    if (mapped == 0) return hs_check_fail("slice", field, msg, msglen, "a map needs an axis that is not a slice");
    if (g->max_evals < 0) return hs_check_fail("max_evals", field, msg, msglen, "a map's run cap must not be negative");
    if (coarse > HS_MAP_COARSE_MAX)
        return hs_check_fail("n", field, msg, msglen, "the coarse grid has %.0f points; at most %d", coarse,
                             HS_MAP_COARSE_MAX);
    if (g->max_evals > 0 && coarse > (double)g->max_evals)
        return hs_check_fail("max_evals", field, msg, msglen,
                             "the coarse grid has %.0f points, more than the cap of %ld runs", coarse, g->max_evals);
    return HS_SUCCESS;
}

/* The boundary cells: the mixed cells of level l among the candidates, sorted. */
static int collect_cells(mapper *m, const keyset *cand, int l)
{
    hs_map_result *res = m->res;
    size_t n = 0;
    for (size_t e = 0; e < cand->n; e++) n += (size_t)cell_mixed(m, &cand->keys[e * (size_t)m->d], l);
    res->cells = calloc(n ? n : 1, sizeof *res->cells);
    if (res->cells == NULL) return HS_ENOMEM;
    for (size_t e = 0; e < cand->n; e++) {
        const int *lo = &cand->keys[e * (size_t)m->d];
        if (!cell_mixed(m, lo, l)) continue;
        hs_map_cell *c = &res->cells[res->n_cells++];
        for (int i = 0; i < m->d; i++) c->lo[i] = lo[i], c->hi[i] = lo[i] + cell_size(m, i, l);
    }
    if (res->n_cells) qsort(res->cells, res->n_cells, sizeof *res->cells, cmp_cell);
    return HS_SUCCESS;
}

int hs_adaptive_map(const hs_map_grid *g, hs_map_eval_fn eval, void *ctx, hs_map_result *res, char *msg, size_t msglen)
{
    memset(res, 0, sizeof *res);
    char why[200];
    int axis;
    if (hs_map_grid_check(g, NULL, &axis, why, sizeof why))
        return axis < 0 ? hs_error(msg, msglen, HS_EINVAL, "%s", why)
                        : hs_error(msg, msglen, HS_EINVAL, "map axis %d: %s", axis + 1, why);
    mapper m = {.g = g, .d = g->d, .res = res, .points = {.d = g->d}};
    res->uniform = 1.0;
    for (int i = 0; i < g->d; i++) {
        m.extent[i] = hs_map_extent(g, i);
        res->uniform *= (double)(m.extent[i] + 1);
        if (!g->slice[i] && g->levels[i] > m.finest) m.finest = g->levels[i];
    }
    res->finest = m.finest;
    keyset fresh = {.d = g->d}, cand = {.d = g->d};
    int s = HS_SUCCESS;
    /* level 0: the coarse grid */
    long total = 1; /* at most HS_MAP_COARSE_MAX (hs_map_grid_check) */
    for (int i = 0; i < g->d; i++) total *= g->n[i];
    for (long t = 0; !s && t < total; t++) {
        int c[HS_MAP_AXES_MAX] = {0};
        long rest = t;
        for (int i = g->d - 1; i >= 0; i--) {
            const int j = (int)(rest % g->n[i]);
            rest /= g->n[i];
            c[i] = g->slice[i] ? j : j << g->levels[i];
        }
        size_t index;
        int added;
        if (keyset_add(&fresh, c, &index, &added)) s = HS_ENOMEM;
    }
    if (!s) s = evaluate(&m, &fresh, 0, eval, ctx);
    /* the level-0 candidates: every coarse cell */
    for (size_t e = 0; !s && e < fresh.n; e++) s = cells_around(&m, &fresh.keys[e * (size_t)g->d], 0, &cand);
    int l = 0;
    while (!s && l < m.finest) {
        keyset next = {.d = g->d};
        keyset_free(&fresh);
        fresh.d = g->d;
        size_t mixed = 0;
        for (size_t e = 0; !s && e < cand.n; e++) {
            const int *lo = &cand.keys[e * (size_t)g->d];
            if (!cell_mixed(&m, lo, l)) continue;
            mixed++;
            s = split_cell(&m, lo, l, &fresh);
        }
        if (s || mixed == 0) {
            keyset_free(&next);
            break;
        }
        if (g->max_evals > 0 && (long)(res->n_points + fresh.n) > g->max_evals) {
            res->capped = 1;
            res->next_evals = fresh.n;
            keyset_free(&next);
            break;
        }
        s = evaluate(&m, &fresh, l + 1, eval, ctx);
        /* the level-(l + 1) candidates: every cell with a new point as a corner (the halves of
         * the mixed cells, and neighbours whose faces the new points lie on) */
        for (size_t e = 0; !s && e < fresh.n; e++) s = cells_around(&m, &fresh.keys[e * (size_t)g->d], l + 1, &next);
        keyset_free(&cand);
        cand = next;
        if (!s) l++;
    }
    res->levels_done = l;
    if (!s) s = collect_cells(&m, &cand, l);
    keyset_free(&fresh);
    keyset_free(&cand);
    keyset_free(&m.points);
    /* the keysets' allocation failures come without a word */
    return s == HS_ENOMEM ? hs_error(msg, msglen, s, "out of memory") : s;
}

void hs_map_result_free(hs_map_result *res)
{
    if (res == NULL) return;
    free(res->points);
    free(res->cells);
    memset(res, 0, sizeof *res);
}
