/* Reading a config file's `maps` (docs/config.md, "Maps") into hs_map_spec: each map's own
 * settings as a layer over `defaults`, its axes with their ranges, and a check of the runs at
 * its corners (every end of every axis, for every point of its `over` axes) by the owners of
 * the values, so that `check` refuses what a map would run into, at the line that set it. */
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_maps.h"
#include "config_reader.h"
#include "hydroshell/error.h"
#include "hydroshell/map_spec.h"

/* Corner runs a map's check may build, at most. */
#define MAX_CORNER_RUNS 100000
#define MAX_LEVELS 16

static const char *const map_members[] = {"name",    "threshold", "map",      "over", "method",
                                          "regimes", "levels",    "max_runs", NULL};

/* Where each axis was set, for the corner check's messages. */
typedef struct axis_where {
    const config_setting_t *key, *from, *to, *values, *steps, *resolution;
} axis_where;

static int listed(const char *name, const char *const *list)
{
    for (int i = 0; list[i]; i++)
        if (strcmp(name, list[i]) == 0) return 1;
    return 0;
}

/* Every member of group g is one of `allowed` (or a section, when sections is set). */
static int only_members(hsi_reader *r, const config_setting_t *g, const char *const *allowed, const char *what)
{
    for (int i = 0; i < config_setting_length(g); i++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)i);
        const char *name = config_setting_name(s);
        if (listed(name, allowed) || (allowed == map_members && listed(name, hsi_config_sections))) continue;
        char list[256] = "";
        for (int k = 0; allowed[k]; k++) {
            strncat(list, k ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, allowed[k], sizeof list - strlen(list) - 1);
        }
        return hsi_config_fail(r, s, "unknown key '%s' in %s (it takes %s%s)", name, what, list,
                               allowed == map_members ? " and the sections" : "");
    }
    return HS_SUCCESS;
}

/* The key an axis varies: a real for a threshold or a map axis; an integer or an enumerated key
 * too for an over axis. Lists, strings, booleans and batch-wide keys cannot vary. */
static int axis_key(hsi_reader *r, const config_setting_t *where, const char *path, int over, const hsi_key **out)
{
    const hsi_key *k = hsi_key_find(path);
    if (k == NULL) return hsi_config_unknown_key(r, where, path);
    if (k->type == HSI_KEY_REAL_LIST || k->type == HSI_KEY_STRING || k->type == HSI_KEY_BOOL || k->batch_only)
        return hsi_config_fail(r, where, "%s cannot be a map axis", path);
    if (!over && k->type != HSI_KEY_REAL)
        return hsi_config_fail(r, where,
                               "%s is not a real-valued key: a threshold or map axis varies a real (an integer or "
                               "enumerated key can be an `over` axis)",
                               path);
    *out = k;
    return HS_SUCCESS;
}

/* One value of an axis: a real in the key's SI unit, an integer, or an enumerated value's index. */
static int axis_value(hsi_reader *r, const hsi_key *k, const config_setting_t *s, double *v)
{
    const int t = config_setting_type(s);
    if (k->type == HSI_KEY_REAL) return hsi_config_real(r, k, s, v);
    if (k->type == HSI_KEY_INT) {
        if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64)
            return hsi_config_fail(r, s, "%s must be an integer, not %s", k->path, hsi_config_type_name(s));
        *v = (double)config_setting_get_int64(s);
        return HS_SUCCESS;
    }
    if (t != CONFIG_TYPE_STRING)
        return hsi_config_fail(r, s, "%s must be a string, not %s", k->path, hsi_config_type_name(s));
    const int i = hs_names_find(k->names, config_setting_get_string(s));
    if (i < 0) {
        char list[256];
        return hsi_config_fail(r, s, "%s: unknown value \"%s\" (one of: %s)", k->path, config_setting_get_string(s),
                               hs_names_join(k->names, list, sizeof list));
    }
    *v = i;
    return HS_SUCCESS;
}

/* from, to (and steps, spacing when n_min > 0) of a range. */
static int read_range(hsi_reader *r, const hsi_key *k, const config_setting_t *g, int n_min, hs_map_axis *a,
                      axis_where *w)
{
    w->from = config_setting_get_member(g, "from");
    w->to = config_setting_get_member(g, "to");
    const config_setting_t *steps = w->steps = config_setting_get_member(g, "steps");
    if (!w->from || !w->to || (n_min > 0 && !steps))
        return hsi_config_fail(r, g, "the axis over %s needs `from`, `to`%s", k->path, n_min > 0 ? " and `steps`" : "");
    if (axis_value(r, k, w->from, &a->from) || axis_value(r, k, w->to, &a->to)) return HS_EINVAL;
    if (a->from == a->to) return hsi_config_fail(r, w->to, "%s: `from` and `to` are the same value", k->path);
    a->n = 2;
    if (n_min > 0) {
        if (config_setting_type(steps) != CONFIG_TYPE_INT)
            return hsi_config_fail(r, steps, "`steps` must be an integer");
        a->n = config_setting_get_int(steps);
        if (a->n < n_min || a->n > 100000) return hsi_config_fail(r, steps, "`steps` must lie in [%d, 100000]", n_min);
    }
    if (hsi_config_spacing(r, g, a->from, a->to, w->from, &a->log)) return HS_EINVAL;
    if (k->type == HSI_KEY_INT)
        for (int i = 0; i < a->n; i++) {
            const double v = hs_map_axis_value(a, i);
            if (fabs(v - round(v)) > 1e-9 * fmax(1.0, fabs(v)))
                return hsi_config_fail(r, g, "the range of %s gives %g, not an integer", k->path, v);
        }
    if (k->type == HSI_KEY_ENUM) return hsi_config_fail(r, g, "%s takes `values`, not a range", k->path);
    return HS_SUCCESS;
}

static int axis_start(hsi_reader *r, const config_setting_t *g, int over, hs_map_axis *a, axis_where *w,
                      const hsi_key **k)
{
    memset(a, 0, sizeof *a);
    memset(w, 0, sizeof *w);
    const char *path;
    if (config_setting_type(g) != CONFIG_TYPE_GROUP || !config_setting_lookup_string(g, "key", &path))
        return hsi_config_fail(r, g, "each axis is a group { key = \"...\"; ... }");
    w->key = config_setting_get_member(g, "key");
    if (axis_key(r, w->key, path, over, k)) return HS_EINVAL;
    snprintf(a->key, sizeof a->key, "%s", path);
    snprintf(a->unit, sizeof a->unit, "%s", (*k)->unit ? (*k)->unit : "1");
    return HS_SUCCESS;
}

/* An over axis: `values` (a list) or `from`, `to`, `steps` (and `spacing`), as a sweep's. */
static int read_over_axis(hsi_reader *r, const config_setting_t *g, hs_map_axis *a, axis_where *w)
{
    static const char *const allowed[] = {"key", "values", "from", "to", "steps", "spacing", NULL};
    const hsi_key *k;
    if (axis_start(r, g, 1, a, w, &k) || only_members(r, g, allowed, "an `over` axis")) return HS_EINVAL;
    w->values = config_setting_get_member(g, "values");
    if (w->values == NULL) return read_range(r, k, g, 1, a, w);
    if (config_setting_get_member(g, "from") || config_setting_get_member(g, "to") ||
        config_setting_get_member(g, "steps"))
        return hsi_config_fail(r, w->values, "give either `values` or `from`/`to`/`steps`, not both");
    const int t = config_setting_type(w->values);
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
        return hsi_config_fail(r, w->values, "`values` must be a list or array, not %s",
                               hsi_config_type_name(w->values));
    a->n = a->n_values = config_setting_length(w->values);
    if (a->n < 1 || a->n > HS_MAP_VALUES_MAX)
        return hsi_config_fail(r, w->values, "`values` holds 1 to %d values, not %d", HS_MAP_VALUES_MAX, a->n);
    for (int i = 0; i < a->n; i++)
        if (axis_value(r, k, config_setting_get_elem(w->values, (unsigned)i), &a->values[i])) return HS_EINVAL;
    return HS_SUCCESS;
}

/* A map axis: from, to, steps (at least 2), spacing and an optional resolution. */
static int read_map_axis(hsi_reader *r, const config_setting_t *g, const config_setting_t *levels, hs_map_axis *a,
                         axis_where *w)
{
    static const char *const allowed[] = {"key", "from", "to", "steps", "spacing", "resolution", NULL};
    const hsi_key *k;
    if (axis_start(r, g, 0, a, w, &k) || only_members(r, g, allowed, "a map axis") || read_range(r, k, g, 2, a, w))
        return HS_EINVAL;
    const config_setting_t *res = w->resolution = config_setting_get_member(g, "resolution");
    if (res == NULL) {
        if (levels == NULL)
            return hsi_config_fail(r, g, "the map axis over %s needs a `resolution`, or the map `levels`", k->path);
        a->levels = config_setting_get_int(levels);
        return HS_SUCCESS;
    }
    if (a->log) return hsi_config_fail(r, res, "`resolution` is for a linear axis (this one is log-spaced)");
    double h;
    if (hsi_config_real(r, k, res, &h)) return HS_EINVAL;
    const double spacing = fabs(a->to - a->from) / (a->n - 1);
    if (!(h > 0.0)) return hsi_config_fail(r, res, "`resolution` must be positive");
    /* the levels that halve the coarse spacing down to the resolution */
    int l = 0;
    while (l < MAX_LEVELS && spacing / (double)(1 << l) > h * (1.0 + 1e-12)) l++;
    if (spacing / (double)(1 << l) > h * (1.0 + 1e-12))
        return hsi_config_fail(r, res, "`resolution` needs more than %d levels from the coarse spacing", MAX_LEVELS);
    a->levels = l;
    return HS_SUCCESS;
}

static int read_regimes(hsi_reader *r, const config_setting_t *s, hs_map_kind kind, unsigned *mask)
{
    const int t = config_setting_type(s);
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
        return hsi_config_fail(r, s, "`regimes` is a list of regimes: [\"bottom_centre\", \"fluid_capture\"]");
    *mask = 0;
    for (int i = 0; i < config_setting_length(s); i++) {
        const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
        hs_regime g;
        if (config_setting_type(e) != CONFIG_TYPE_STRING || hs_regime_parse(config_setting_get_string(e), &g)) {
            char list[256];
            return hsi_config_fail(r, e, "`regimes`: not a regime (one of: %s)",
                                   hs_names_join(&hs_regime_names, list, sizeof list));
        }
        if (kind == HS_MAP_THRESHOLD && (g == HS_REGIME_FAILED || g == HS_REGIME_TIME_LIMIT))
            return hsi_config_fail(r, e, "`regimes`: %s tells neither side of a threshold (such a run stops its line)",
                                   hs_regime_name(g));
        *mask |= 1u << g;
    }
    if (*mask == 0) return hsi_config_fail(r, s, "`regimes` is empty");
    return HS_SUCCESS;
}

/* Checks the run at every corner of the map (each end of each axis) for every over point, by
 * the values' owners, as the runs would; names each run as the map will. */
static int check_corners(hsi_reader *r, const config_setting_t *g_map, const hsi_builder *mb, const hs_map_spec *m,
                         const axis_where *aw, const axis_where *ow)
{
    const size_t lines = hs_map_lines(m);
    const size_t corners = (size_t)1 << m->n_axes;
    if ((double)lines * (double)corners > MAX_CORNER_RUNS)
        return hsi_config_fail(r, g_map,
                               "map '%s' has %zu points of its over axes and %zu corners: at most %d runs "
                               "to check",
                               m->name, lines, corners, MAX_CORNER_RUNS);
    hs_map_grid g;
    hs_map_grid_of(m, &g);
    for (size_t line = 0; line < lines; line++) {
        for (size_t b = 0; b < corners; b++) {
            hsi_builder *cb = hsi_builder_clone(r, mb, NULL);
            if (cb == NULL) return HS_ENOMEM;
            size_t rest = line;
            int idx[HS_MAP_AXES_MAX] = {0};
            for (int i = m->n_over - 1; i >= 0; i--) {
                const int j = (int)(rest % (size_t)m->over[i].n);
                rest /= (size_t)m->over[i].n;
                const config_setting_t *where = ow[i].values ? config_setting_get_elem(ow[i].values, (unsigned)j)
                                                : j == 0     ? ow[i].from
                                                             : ow[i].to;
                if (!ow[i].values && j > 0 && j < m->over[i].n - 1) where = ow[i].key;
                hsi_config_set(r, cb, hsi_key_find(m->over[i].key), hs_map_axis_value(&m->over[i], j), where);
                idx[m->n_axes + i] = j;
            }
            for (int i = 0; i < m->n_axes; i++) {
                const int up = (int)(b >> i & 1u);
                hsi_config_set(r, cb, hsi_key_find(m->axes[i].key), up ? m->axes[i].to : m->axes[i].from,
                               up ? aw[i].to : aw[i].from);
                idx[i] = up ? (int)hs_map_extent(&g, i) : 0;
            }
            hs_case *c = hsi_builder_case(cb);
            if (m->kind == HS_MAP_THRESHOLD)
                hs_map_threshold_name(m, line, (int)b, c->name, sizeof c->name);
            else
                hs_map_point_name(m, idx, c->name, sizeof c->name);
            hs_case out;
            const int s = hsi_config_finish(r, cb, &out);
            free(cb);
            if (s) return s;
        }
    }
    return HS_SUCCESS;
}

/* What hs_study_run would refuse of the map (hs_map_spec_check), at the line of the member at
 * fault: so that `check` refuses it, and `run` before it writes anything. */
static int check_spec(hsi_reader *r, const config_setting_t *g, const hs_map_spec *m, const axis_where *aw,
                      const axis_where *ow)
{
    const char *member = "map";
    int axis = -1;
    char why[512];
    if (!hs_map_spec_check(m, &member, &axis, why, sizeof why)) return HS_SUCCESS;
    const axis_where *w = axis < 0 ? NULL : axis < m->n_axes ? &aw[axis] : &ow[axis - m->n_axes];
    const config_setting_t *at = NULL;
    if (strcmp(member, "levels") == 0)
        at = w && w->resolution ? w->resolution : config_setting_get_member(g, "levels");
    else if (strcmp(member, "steps") == 0 && w)
        at = w->steps ? w->steps : w->values;
    else if (strcmp(member, "steps") == 0 || strcmp(member, "map") == 0)
        at = config_setting_get_member(g, "map");
    else if (strcmp(member, "tolerance") == 0 && config_setting_get_member(g, "threshold"))
        at = config_setting_get_member(config_setting_get_member(g, "threshold"), "tolerance");
    else
        at = config_setting_get_member(g, member); /* max_runs, over, method */
    if (at == NULL && w) at = w->key;
    return hsi_config_fail(r, at ? at : g, "%s", why);
}

/* The map's name: valid, its runs' names short enough, none of them taken. */
static int check_name(hsi_reader *r, const config_setting_t *where, const hs_map_spec *m, const hs_study *st,
                      const hs_case *cases, size_t n_cases)
{
    char longest[256];
    int too_long;
    if (m->kind == HS_MAP_THRESHOLD) {
        too_long = hs_map_threshold_name(m, hs_map_lines(m) - 1, HS_SEARCH_STEPS_MAX - 1, longest, sizeof longest);
    } else {
        hs_map_grid g;
        hs_map_grid_of(m, &g);
        int idx[HS_MAP_AXES_MAX] = {0};
        for (int i = 0; i < g.d; i++) idx[i] = (int)hs_map_extent(&g, i);
        too_long = hs_map_point_name(m, idx, longest, sizeof longest);
    }
    if (too_long)
        return hsi_config_fail(r, where,
                               "map name \"%s\" is too long for its runs' names (\"%s\" has more than %d characters)",
                               m->name, longest, HS_NAME_MAX - 1);
    const size_t len = strlen(m->name);
    for (size_t i = 0; i < n_cases; i++)
        if (strcmp(cases[i].name, m->name) == 0 ||
            (strncmp(cases[i].name, m->name, len) == 0 && cases[i].name[len] == '_'))
            return hsi_config_fail(r, where, "map '%s' would name its runs like run '%s': give it another name",
                                   m->name, cases[i].name);
    for (size_t i = 0; i < st->n_maps; i++) {
        const char *o = st->maps[i].name;
        const size_t lo = strlen(o);
        if (strcmp(o, m->name) == 0) return hsi_config_fail(r, where, "duplicate map name '%s'", m->name);
        if ((strncmp(o, m->name, len) == 0 && o[len] == '_') || (strncmp(m->name, o, lo) == 0 && m->name[lo] == '_'))
            return hsi_config_fail(r, where, "maps '%s' and '%s' would name their runs alike", o, m->name);
    }
    return HS_SUCCESS;
}

static int read_threshold(hsi_reader *r, const config_setting_t *t, hs_map_spec *m, axis_where *aw)
{
    static const char *const allowed[] = {"key", "from", "to", "tolerance", NULL};
    if (config_setting_type(t) != CONFIG_TYPE_GROUP)
        return hsi_config_fail(r, t,
                               "`threshold` is a group { key = \"...\"; from = ...; to = ...; tolerance = ...; }");
    const hsi_key *k;
    if (axis_start(r, t, 0, &m->axes[0], &aw[0], &k) || only_members(r, t, allowed, "a threshold") ||
        read_range(r, k, t, 0, &m->axes[0], &aw[0]))
        return HS_EINVAL;
    const config_setting_t *tol = config_setting_get_member(t, "tolerance");
    if (tol == NULL) return hsi_config_fail(r, t, "the threshold over %s needs a `tolerance` (in its unit)", k->path);
    if (hsi_config_real(r, k, tol, &m->tolerance)) return HS_EINVAL;
    const double range = fabs(m->axes[0].to - m->axes[0].from);
    if (!(m->tolerance > 0.0 && m->tolerance < range))
        return hsi_config_fail(r, tol, "`tolerance` must lie between 0 and the range |to - from| = %g %s", range,
                               m->axes[0].unit);
    m->n_axes = 1;
    if (hs_search_bisection_steps(m->tolerance / range) > HS_SEARCH_STEPS_MAX)
        return hsi_config_fail(r, tol, "`tolerance` is too fine: a bisection would take more than %d runs",
                               HS_SEARCH_STEPS_MAX);
    return HS_SUCCESS;
}

static int read_map_axes(hsi_reader *r, const config_setting_t *g, const config_setting_t *map, hs_map_spec *m,
                         axis_where *aw)
{
    if (config_setting_type(map) != CONFIG_TYPE_LIST || config_setting_length(map) < 1)
        return hsi_config_fail(
            r, map, "`map` is a list of axes: ( { key = \"...\"; from = ...; to = ...; steps = ...; }, ... )");
    const config_setting_t *levels = config_setting_get_member(g, "levels");
    if (levels) {
        if (config_setting_type(levels) != CONFIG_TYPE_INT)
            return hsi_config_fail(r, levels, "`levels` must be an integer");
        const int l = config_setting_get_int(levels);
        if (l < 0 || l > MAX_LEVELS) return hsi_config_fail(r, levels, "`levels` must lie in [0, %d]", MAX_LEVELS);
    }
    m->n_axes = config_setting_length(map);
    if (m->n_axes > HS_MAP_AXES_MAX) return hsi_config_fail(r, map, "a map has at most %d axes", HS_MAP_AXES_MAX);
    for (int i = 0; i < m->n_axes; i++)
        if (read_map_axis(r, config_setting_get_elem(map, (unsigned)i), levels, &m->axes[i], &aw[i])) return HS_EINVAL;
    return HS_SUCCESS;
}

static int read_map(hsi_reader *r, hs_study *st, const hsi_builder *base, const config_setting_t *g, int index,
                    const hs_case *cases, size_t n_cases)
{
    if (config_setting_type(g) != CONFIG_TYPE_GROUP)
        return hsi_config_fail(r, g, "maps[%d] must be a group, not %s", index, hsi_config_type_name(g));
    hs_map_spec *m = &st->maps[st->n_maps];
    memset(m, 0, sizeof *m);
    const char *name;
    if (!config_setting_lookup_string(g, "name", &name))
        return hsi_config_fail(r, g, "maps[%d] needs a string `name`", index);
    const config_setting_t *name_s = config_setting_get_member(g, "name");
    if (!hsi_config_valid_name(name) || strlen(name) > HS_NAME_MAX - 12)
        return hsi_config_fail(r, name_s, "map name \"%s\": use 1 to %d letters, digits, '_', '-' or '.'", name,
                               HS_NAME_MAX - 12);
    snprintf(m->name, sizeof m->name, "%s", name);
    if (only_members(r, g, map_members, "a map")) return HS_EINVAL;
    const config_setting_t *thr = config_setting_get_member(g, "threshold"), *map = config_setting_get_member(g, "map");
    if (!thr == !map)
        return hsi_config_fail(r, g, "map '%s' needs one of `threshold` (a search) or `map` (axes)", name);
    m->kind = thr ? HS_MAP_THRESHOLD : HS_MAP_ADAPTIVE;
    axis_where aw[HS_MAP_AXES_MAX], ow[HS_MAP_AXES_MAX];
    memset(ow, 0, sizeof ow);
    if (thr ? read_threshold(r, thr, m, aw) : read_map_axes(r, g, map, m, aw)) return HS_EINVAL;
    const config_setting_t *s;
    if (thr && config_setting_get_member(g, "levels"))
        return hsi_config_fail(r, config_setting_get_member(g, "levels"),
                               "`levels` belongs to a `map`, not a threshold");
    if ((s = config_setting_get_member(g, "method"))) {
        if (!thr) return hsi_config_fail(r, s, "`method` belongs to a threshold (a map refines its cells)");
        if (config_setting_type(s) != CONFIG_TYPE_STRING ||
            hs_search_method_parse(config_setting_get_string(s), &m->method)) {
            char list[64];
            return hsi_config_fail(r, s, "`method`: one of %s",
                                   hs_names_join(&hs_search_method_names, list, sizeof list));
        }
    }
    m->regimes = thr ? (1u << HS_REGIME_BOTTOM_CENTRE | 1u << HS_REGIME_FLUID_CAPTURE) : 0u;
    if ((s = config_setting_get_member(g, "regimes")) && read_regimes(r, s, m->kind, &m->regimes)) return HS_EINVAL;
    if ((s = config_setting_get_member(g, "max_runs"))) {
        if (config_setting_type(s) != CONFIG_TYPE_INT || config_setting_get_int(s) < 1)
            return hsi_config_fail(r, s, "`max_runs` must be a positive integer");
        m->max_runs = config_setting_get_int(s);
    }
    if ((s = config_setting_get_member(g, "over"))) {
        if (config_setting_type(s) != CONFIG_TYPE_LIST)
            return hsi_config_fail(r, s, "`over` is a list of axes: ( { key = \"...\"; values = [...]; }, ... )");
        m->n_over = config_setting_length(s);
        if (m->n_axes + m->n_over > HS_MAP_AXES_MAX)
            return hsi_config_fail(r, s, "a map has at most %d axes, `over` included", HS_MAP_AXES_MAX);
        for (int i = 0; i < m->n_over; i++)
            if (read_over_axis(r, config_setting_get_elem(s, (unsigned)i), &m->over[i], &ow[i])) return HS_EINVAL;
    }
    for (int i = 0; i < m->n_axes + m->n_over; i++)
        for (int j = 0; j < i; j++) {
            const hs_map_axis *a = i < m->n_axes ? &m->axes[i] : &m->over[i - m->n_axes];
            const hs_map_axis *b = j < m->n_axes ? &m->axes[j] : &m->over[j - m->n_axes];
            if (strcmp(a->key, b->key) == 0)
                return hsi_config_fail(r, i < m->n_axes ? aw[i].key : ow[i - m->n_axes].key, "%s is an axis twice",
                                       a->key);
        }
    if (check_spec(r, g, m, aw, ow) || check_name(r, name_s, m, st, cases, n_cases)) return HS_EINVAL;
    /* the map's own settings over `defaults`, then the corners */
    hsi_builder *mb = hsi_builder_clone(r, base, g);
    if (mb == NULL) return HS_ENOMEM;
    int rc = hsi_config_layer(r, mb, g, map_members, "a map");
    if (!rc) {
        hsi_config_fill_material(mb);
        m->base = *hsi_builder_case(mb);
        rc = check_corners(r, g, mb, m, aw, ow);
    }
    free(mb);
    if (!rc) st->n_maps++;
    return rc;
}

int hsi_config_maps(hsi_reader *r, hs_study *st, const hsi_builder *base, const config_setting_t *maps,
                    const hs_case *cases, size_t n_cases)
{
    if (config_setting_type(maps) != CONFIG_TYPE_LIST)
        return hsi_config_fail(r, maps, "'maps' must be a list of groups: maps = ( { name = \"...\"; ... } );");
    const int n = config_setting_length(maps);
    st->maps = calloc(n ? (size_t)n : 1, sizeof *st->maps);
    if (st->maps == NULL) return hsi_config_fail(r, maps, "out of memory");
    for (int i = 0; i < n; i++)
        if (read_map(r, st, base, config_setting_get_elem(maps, (unsigned)i), i, cases, n_cases)) return HS_EINVAL;
    return HS_SUCCESS;
}
