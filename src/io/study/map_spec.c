/* A map's definition (maps.h): the values of its axes, its lines and lattice, the names of its
 * runs, and the case of each of its points. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "config_keys.h"
#include "hydroshell/error.h"
#include "hydroshell/map_spec.h"

HS_NAMES_DEFINE(hs_map_kind, hs_map_kind, HS_MAP_KIND_LIST, HS_MAP_KIND_COUNT, "map kind")

/* The value at fraction s in [0, 1] of a range (the ends exact). */
static double range_value(const hs_map_axis *a, double s)
{
    if (s <= 0.0) return a->from;
    if (s >= 1.0) return a->to;
    if (a->log) return exp(log(a->from) + s * (log(a->to) - log(a->from)));
    return a->from + s * (a->to - a->from);
}

double hs_map_axis_value(const hs_map_axis *a, int i)
{
    if (a->n_values > 0) return a->values[i];
    return a->n <= 1 ? a->from : range_value(a, (double)i / (a->n - 1));
}

double hs_map_axis_at(const hs_map_axis *a, double u) { return range_value(a, u); }

double hs_map_coordinate(const hs_map_spec *m, int i, long idx)
{
    if (i >= m->n_axes) return hs_map_axis_value(&m->over[i - m->n_axes], (int)idx);
    const hs_map_axis *a = &m->axes[i];
    const long extent = (long)(a->n - 1) << a->levels;
    return range_value(a, (double)idx / (double)extent);
}

const char *hs_map_value_text(const char *key, double v, char *buf, size_t len)
{
    const hsi_key *k = hsi_key_find(key);
    const char *unit = k && k->unit ? k->unit : "1";
    if (k && k->type == HSI_KEY_ENUM && v >= 0 && v < k->names->count)
        snprintf(buf, len, "%s", k->names->name[(int)v]);
    else if (strcmp(unit, "m") == 0)
        snprintf(buf, len, "%.6g mm", v * 1e3);
    else if (strcmp(unit, "s") == 0)
        snprintf(buf, len, "%.6g ms", v * 1e3);
    else if (strcmp(unit, "1") == 0)
        snprintf(buf, len, "%.6g", v);
    else
        snprintf(buf, len, "%.6g %s", v, unit);
    return buf;
}

const char *hs_map_regimes_text(unsigned mask, char *buf, size_t len)
{
    size_t used = 0;
    if (len) buf[0] = '\0';
    for (int g = 0; g < HS_REGIME_COUNT && used + 1 < len; g++)
        if (mask >> g & 1u) {
            const int n = snprintf(buf + used, len - used, "%s%s", used ? " " : "", hs_regime_name((hs_regime)g));
            if (n < 0) break;
            used += (size_t)n;
        }
    return buf;
}

size_t hs_map_lines(const hs_map_spec *m)
{
    size_t n = 1;
    for (int i = 0; i < m->n_over; i++) n *= (size_t)m->over[i].n;
    return n;
}

void hs_map_grid_of(const hs_map_spec *m, hs_map_grid *g)
{
    memset(g, 0, sizeof *g);
    g->d = m->n_axes + m->n_over;
    for (int i = 0; i < m->n_axes; i++) g->n[i] = m->axes[i].n, g->levels[i] = m->axes[i].levels;
    for (int i = 0; i < m->n_over; i++) g->n[m->n_axes + i] = m->over[i].n, g->slice[m->n_axes + i] = 1;
    g->max_evals = m->max_runs;
}

int hs_map_threshold_steps(const hs_map_spec *m)
{
    const long lines = (long)hs_map_lines(m);
    long steps = HS_SEARCH_STEPS_MAX;
    if (m->max_runs > 0 && m->max_runs / lines < steps) steps = m->max_runs / lines;
    return (int)steps;
}

/* A threshold: its lines (before any product is taken in size_t), the steps its cap leaves each
 * of them, and hs_threshold_search's own refusals. */
static int check_threshold(const hs_map_spec *m, double lines, const char **member, char *msg, size_t msglen)
{
    if (lines > HS_MAP_COARSE_MAX)
        return hs_check_fail("over", member, msg, msglen,
                             "map '%s': its `over` axes have %.0f points, one line of the search each; at most %d",
                             m->name, lines, HS_MAP_COARSE_MAX);
    const size_t n = hs_map_lines(m);
    const hs_search_options o = {.method = m->method,
                                 .tolerance = m->tolerance / fabs(m->axes[0].to - m->axes[0].from),
                                 .max_steps = hs_map_threshold_steps(m)};
    if (o.max_steps < 2)
        return hs_check_fail("max_runs", member, msg, msglen,
                             "map '%s': `max_runs` = %ld leaves fewer than 2 runs to each of its %zu line%s (it "
                             "needs at least %zu)",
                             m->name, m->max_runs, n, n == 1 ? "" : "s", 2 * n);
    char why[200];
    const char *f = "tolerance";
    if (hs_search_options_check(&o, &f, why, sizeof why))
        return hs_check_fail(strcmp(f, "method") == 0 ? "method" : "tolerance", member, msg, msglen, "map '%s': %s",
                             m->name, why);
    return HS_SUCCESS;
}

int hs_map_spec_check(const hs_map_spec *m, const char **member, int *axis, char *msg, size_t msglen)
{
    int a = -1;
    if (axis) *axis = -1;
    double lines = 1.0; /* in double: eight over axes of 100000 points overflow a size_t */
    for (int i = 0; i < m->n_over; i++) lines *= m->over[i].n;
    if (m->kind == HS_MAP_THRESHOLD) return check_threshold(m, lines, member, msg, msglen);
    hs_map_grid g;
    hs_map_grid_of(m, &g);
    char why[200];
    const char *f = "n";
    if (!hs_map_grid_check(&g, &f, &a, why, sizeof why)) return HS_SUCCESS;
    if (axis) *axis = a;
    if (strcmp(f, "max_evals") == 0)
        return hs_check_fail("max_runs", member, msg, msglen, "map '%s': %s (`max_runs` = %ld)", m->name, why,
                             m->max_runs);
    if (a < 0)
        return hs_check_fail(strcmp(f, "n") == 0 ? "steps" : "map", member, msg, msglen,
                             "map '%s': %s (the product of every axis's `steps` and `over` axis's points)", m->name,
                             why);
    const char *key = a < m->n_axes ? m->axes[a].key : m->over[a - m->n_axes].key;
    if (strcmp(f, "levels") == 0)
        return hs_check_fail("levels", member, msg, msglen,
                             "map '%s', axis %s: %s (fewer `steps`, fewer `levels` or a coarser `resolution`)", m->name,
                             key, why);
    return hs_check_fail("steps", member, msg, msglen, "map '%s', axis %s: %s", m->name, key, why);
}

static int digits(long v)
{
    int d = 1;
    for (; v >= 10; v /= 10) d++;
    return d;
}

/* Appends "_<v>" zero-padded to width w; nonzero when it does not fit a run name. */
static int append(char *out, size_t len, size_t *used, long v, int w)
{
    const int n = snprintf(out + *used, len - *used, "_%0*ld", w, v);
    if (n < 0 || (size_t)n >= len - *used) return 1;
    *used += (size_t)n;
    return 0;
}

int hs_map_threshold_name(const hs_map_spec *m, size_t line, int step, char *out, size_t len)
{
    const size_t lines = hs_map_lines(m);
    int w = digits((long)(lines ? lines - 1 : 0));
    if (w < 3) w = 3;
    size_t used = (size_t)snprintf(out, len, "%s", m->name);
    if (used >= len) return 1;
    if (append(out, len, &used, (long)line, w) || append(out, len, &used, step, 2)) return 1;
    return used >= HS_NAME_MAX;
}

int hs_map_point_name(const hs_map_spec *m, const int *idx, char *out, size_t len)
{
    hs_map_grid g;
    hs_map_grid_of(m, &g);
    size_t used = (size_t)snprintf(out, len, "%s", m->name);
    if (used >= len) return 1;
    for (int i = 0; i < g.d; i++)
        if (append(out, len, &used, idx[i], digits(hs_map_extent(&g, i)))) return 1;
    return used >= HS_NAME_MAX;
}

static void set_key(hs_case *c, const char *path, double v)
{
    const hsi_key *k = hsi_key_find(path);
    if (k->type == HSI_KEY_REAL)
        hsi_key_set_real(k, c, v);
    else
        hsi_key_set_int(k, c, (long long)llround(v));
}

void hs_map_case(const hs_map_spec *m, const double *axis_values, size_t line, const char *name, hs_case *out)
{
    *out = m->base;
    size_t rest = line;
    for (int i = m->n_over - 1; i >= 0; i--) {
        const int j = (int)(rest % (size_t)m->over[i].n);
        rest /= (size_t)m->over[i].n;
        set_key(out, m->over[i].key, hs_map_axis_value(&m->over[i], j));
    }
    for (int i = 0; axis_values && i < m->n_axes; i++) set_key(out, m->axes[i].key, axis_values[i]);
    /* a point needs its outcome and peaks, not the series, unless the map asks for them */
    if (out->series < 0) out->series = 0;
    snprintf(out->name, sizeof out->name, "%s", name);
}
