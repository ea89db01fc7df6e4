/* A map's definition (maps.h): the values of its axes, its lines and lattice, the names of its
 * runs, and the case of each of its points. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "config_keys.h"
#include "hydroshell/maps.h"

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
    snprintf(out->name, sizeof out->name, "%s", name);
}
