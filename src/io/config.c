/* Reading a study from a libconfig file: layers (built-in defaults, `defaults`, a run or a
 * sweep's overrides, a sweep's axis values) applied in turn to one case, every value checked
 * where it is read so that the message can name its file and line. */
#include <ctype.h>
#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_impl.h"
#include "config_include.h"
#include "config_keys.h"
#include "digest.h"
#include "hydroshell/error.h"
#include "hydroshell/study.h"
#include "suggest.h"
#include "units.h"

#define MAX_KEYS 64
#define MAX_AXES 8

static const char *const sections[] = {"shell", "water", "impact", "model", "solver", "output"};
#define NSECTIONS (sizeof sections / sizeof sections[0])

typedef struct reader {
    const char *path;
    config_t cfg;
    hs_units *units;
    hsi_expanded exp; /* the text libconfig parses, and where each of its lines came from */
    char *msg;
    size_t msglen;
} reader;

/* A case being assembled, with where each key was last set (line 0: never) and in which order
 * the keys were applied (seq), so that a refused member is blamed on the key that set it last. */
typedef struct builder {
    hs_case c;
    int line[MAX_KEYS];
    const char *file[MAX_KEYS];
    unsigned seq[MAX_KEYS];
    unsigned applied;
    const config_setting_t *origin; /* the run or sweep that defines it */
} builder;

/* The file and line a setting was written at (line 0: none): libconfig's line in the expanded
 * text, mapped back. */
static void where(const reader *r, const config_setting_t *s, const char **file, unsigned *line)
{
    const unsigned l = s ? config_setting_source_line(s) : 0;
    *file = r->path, *line = 0;
    if (l > 0) hsi_expanded_where(&r->exp, l, file, line);
}

static int fail(reader *r, const config_setting_t *s, const char *fmt, ...)
{
    char text[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    const char *file;
    unsigned line;
    where(r, s, &file, &line);
    if (line > 0) return hs_error(r->msg, r->msglen, HS_EINVAL, "%s:%u: %s", file, line, text);
    return hs_error(r->msg, r->msglen, HS_EINVAL, "%s: %s", file, text);
}

static int key_index(const hsi_key *k)
{
    size_t n;
    return (int)(k - hsi_keys(&n));
}

static int is_number(const config_setting_t *s)
{
    const int t = config_setting_type(s);
    return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 || t == CONFIG_TYPE_FLOAT;
}

static const char *type_name(const config_setting_t *s)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_GROUP: return "a group";
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64: return "an integer";
    case CONFIG_TYPE_FLOAT: return "a number";
    case CONFIG_TYPE_STRING: return "a string";
    case CONFIG_TYPE_BOOL: return "a boolean";
    case CONFIG_TYPE_ARRAY: return "an array";
    case CONFIG_TYPE_LIST: return "a list";
    default: return "a value of unknown type";
    }
}

/* The reader's own range check, for keys of the I/O layer (a key with a field is judged by its
 * owner once the case is complete). Non-finite values are refused for every key. */
static int check_value(reader *r, const config_setting_t *s, const hsi_key *k, double v)
{
    char m[384];
    if (k->field != NULL) {
        if (isfinite(v)) return HS_SUCCESS;
        return fail(r, s, "%s = %g is not a finite number", k->path, v);
    }
    if (hs_check_range(v, k->lo, k->hi, k->lo_open, k->hi_open, k->path, k->unit, NULL, m, sizeof m))
        return fail(r, s, "%s", m);
    return HS_SUCCESS;
}

/* A real in the key's SI unit: a bare number is SI, a string carries its unit. */
static int parse_real(reader *r, const hsi_key *k, const config_setting_t *s, double *v)
{
    if (is_number(s)) {
        *v = config_setting_get_float(s);
        if (config_setting_type(s) != CONFIG_TYPE_FLOAT) *v = (double)config_setting_get_int64(s);
    } else if (config_setting_type(s) == CONFIG_TYPE_STRING) {
        char m[384];
        if (hs_units_parse(r->units, config_setting_get_string(s), k->unit, v, m, sizeof m))
            return fail(r, s, "%s: %s", k->path, m);
    } else {
        return fail(r, s, "%s must be a number or a string with a unit (e.g. \"5.1 mm\"), not %s", k->path,
                    type_name(s));
    }
    return check_value(r, s, k, *v);
}

/* Records where key k was set: the line a refusal of its member will name. */
static void note_set(reader *r, builder *b, const hsi_key *k, const config_setting_t *at)
{
    const int i = key_index(k);
    unsigned line;
    where(r, at, &b->file[i], &line);
    b->line[i] = (int)line;
    b->seq[i] = ++b->applied;
}

static int apply_string(reader *r, builder *b, const hsi_key *k, const config_setting_t *s)
{
    const char *v = config_setting_get_string(s);
    if (strcmp(k->path, "shell.material") == 0) {
        if (hs_material_find(v) == NULL) {
            char list[256] = "";
            for (size_t i = 0; i < hs_material_count(); i++) {
                strcat(list, i ? ", " : "");
                strncat(list, hs_material_get(i)->name, sizeof list - strlen(list) - 3);
            }
            return fail(r, s, "unknown material \"%s\" (known: %s)", v, list);
        }
        snprintf(b->c.material, sizeof b->c.material, "%s", v);
    }
    /* output.file is read once for the batch (hs_study_load) */
    return HS_SUCCESS;
}

static int apply_value(reader *r, builder *b, const hsi_key *k, const config_setting_t *s)
{
    const int t = config_setting_type(s);
    switch (k->type) {
    case HSI_KEY_REAL: {
        double v;
        if (parse_real(r, k, s, &v)) return HS_EINVAL;
        hsi_key_set_real(k, &b->c, v);
        break;
    }
    case HSI_KEY_INT: {
        if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64)
            return fail(r, s, "%s must be an integer, not %s", k->path, type_name(s));
        const long long v = config_setting_get_int64(s);
        if (check_value(r, s, k, (double)v)) return HS_EINVAL;
        if (hsi_key_set_int(k, &b->c, v)) return fail(r, s, "%s = %lld is out of range: too large", k->path, v);
        break;
    }
    case HSI_KEY_ENUM: {
        if (t != CONFIG_TYPE_STRING) return fail(r, s, "%s must be a string, not %s", k->path, type_name(s));
        const char *v = config_setting_get_string(s);
        const int found = hs_names_find(k->names, v);
        if (found < 0) {
            char list[256];
            return fail(r, s, "%s: unknown value \"%s\" (one of: %s)", k->path, v,
                        hs_names_join(k->names, list, sizeof list));
        }
        hsi_key_set_int(k, &b->c, found);
        break;
    }
    case HSI_KEY_STRING:
        if (t != CONFIG_TYPE_STRING) return fail(r, s, "%s must be a string, not %s", k->path, type_name(s));
        if (apply_string(r, b, k, s)) return HS_EINVAL;
        break;
    case HSI_KEY_REAL_LIST: {
        double v[HS_SNAPSHOTS_MAX > HS_PROBES_MAX ? HS_SNAPSHOTS_MAX : HS_PROBES_MAX];
        int n = 0;
        if (t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST) {
            n = config_setting_length(s);
            if (n > k->list_max) return fail(r, s, "%s has %d values; at most %d", k->path, n, k->list_max);
            for (int i = 0; i < n; i++)
                if (parse_real(r, k, config_setting_get_elem(s, (unsigned)i), &v[i])) return HS_EINVAL;
        } else {
            n = 1;
            if (parse_real(r, k, s, &v[0])) return HS_EINVAL;
        }
        if (strcmp(k->path, "output.snapshot_times") == 0)
            for (int i = 1; i < n; i++)
                if (!(v[i] > v[i - 1]))
                    return fail(r, s, "%s must be strictly ascending (value %d: %g s after %g s)", k->path, i + 1, v[i],
                                v[i - 1]);
        k->set_list(&b->c, v, n);
        break;
    }
    }
    note_set(r, b, k, s);
    return HS_SUCCESS;
}

static int unknown_key(reader *r, const config_setting_t *s, const char *path)
{
    const char *near = hs_config_suggest(path);
    if (near) return fail(r, s, "unknown key '%s' (did you mean '%s'?)", path, near);
    return fail(r, s, "unknown key '%s' (docs/config.md lists the keys)", path);
}

static int apply_section(reader *r, builder *b, const config_setting_t *g, const char *section, int is_defaults)
{
    const int n = config_setting_length(g);
    for (int i = 0; i < n; i++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)i);
        char path[128];
        snprintf(path, sizeof path, "%s.%s", section, config_setting_name(s));
        const hsi_key *k = hsi_key_find(path);
        if (k == NULL) return unknown_key(r, s, path);
        if (k->batch_only && !is_defaults)
            return fail(r, s, "%s applies to the whole batch: set it in `defaults` (or use -o)", path);
        if (config_setting_type(s) == CONFIG_TYPE_GROUP) return fail(r, s, "%s is a group; expected a value", path);
        if (apply_value(r, b, k, s)) return HS_EINVAL;
    }
    static const char *const pairs[][2] = {{"time_step", "time_step_nd"}, {"end_time", "end_time_nd"}};
    for (size_t p = 0; p < 2; p++) {
        const config_setting_t *x = config_setting_get_member(g, pairs[p][0]);
        const config_setting_t *y = config_setting_get_member(g, pairs[p][1]);
        if (x && y)
            return fail(r, y, "%s.%s and %s.%s both given; set one", section, pairs[p][0], section, pairs[p][1]);
    }
    return HS_SUCCESS;
}

static int is_section(const char *name)
{
    for (size_t i = 0; i < NSECTIONS; i++)
        if (strcmp(name, sections[i]) == 0) return 1;
    return 0;
}

/* A group of sections (`defaults`, a run, a sweep), whose other allowed members are `extra`. */
static int apply_layer(reader *r, builder *b, const config_setting_t *g, const char *const *extra, const char *what)
{
    const int n = config_setting_length(g);
    for (int i = 0; i < n; i++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)i);
        const char *name = config_setting_name(s);
        int skip = 0;
        for (int e = 0; extra && extra[e]; e++) skip |= strcmp(name, extra[e]) == 0;
        if (skip) continue;
        if (is_section(name)) {
            if (config_setting_type(s) != CONFIG_TYPE_GROUP)
                return fail(r, s, "'%s' must be a group ({ ... }), not %s", name, type_name(s));
            if (apply_section(r, b, s, name, extra == NULL)) return HS_EINVAL;
            continue;
        }
        /* a key written without its section ("thickness = ...") or a misspelt section */
        size_t nk;
        const hsi_key *keys = hsi_keys(&nk);
        for (size_t k = 0; k < nk; k++) {
            const char *dot = strchr(keys[k].path, '.');
            if (strcmp(dot + 1, name) == 0)
                return fail(r, s, "unknown key '%s' in %s (did you mean '%s'?)", name, what, keys[k].path);
        }
        const char *best = NULL;
        size_t bd = 3;
        for (size_t k = 0; k < NSECTIONS; k++) {
            const size_t d = hsi_edit_distance(name, sections[k]);
            if (d < bd) bd = d, best = sections[k];
        }
        for (int e = 0; extra && extra[e]; e++) {
            const size_t d = hsi_edit_distance(name, extra[e]);
            if (d < bd) bd = d, best = extra[e];
        }
        if (best) return fail(r, s, "unknown key '%s' in %s (did you mean '%s'?)", name, what, best);
        return fail(r, s, "unknown key '%s' in %s", name, what);
    }
    return HS_SUCCESS;
}

/* A refusal by the check of member `field`, reported where the key that set it last was set
 * (or where the run is defined, when the value is a default or no key names the member). */
static int member_fail(reader *r, const builder *b, const char *field, const char *text)
{
    size_t nk;
    const hsi_key *keys = hsi_keys(&nk);
    int best = -1;
    for (size_t i = 0; field && i < nk; i++)
        if (b->line[i] > 0 && hsi_key_has_field(&keys[i], field) && (best < 0 || b->seq[i] > b->seq[best]))
            best = (int)i;
    if (best >= 0)
        return hs_error(r->msg, r->msglen, HS_EINVAL, "%s:%d: run '%s': %s: %s", b->file[best], b->line[best],
                        b->c.name, keys[best].path, text);
    return fail(r, b->origin, "run '%s': %s", b->c.name, text);
}

/* The material's constants where no key set them, then every check of the owners (through
 * hs_case_setup), so that `check` refuses what a run would refuse. */
static int finish(reader *r, builder *b, hs_case *out)
{
    hs_case *c = &b->c;
    hsi_config_fill_material(b);
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    const char *field = NULL;
    char m[512];
    if (hs_case_setup(c, &nd, &ro, &dt, snaps, &field, m, sizeof m)) return member_fail(r, b, field, m);
    *out = *c;
    return HS_SUCCESS;
}

hs_case hs_case_default(void)
{
    hs_case c = {
        .material = "steel",
        .params = hs_params_steel_default(),
        .model = hs_model_options_default(),
        .run = hs_run_options_default(),
        .time_step = (double)NAN,
        .end_time = (double)NAN,
        .max_step = (double)NAN,
        .contact_gap = (double)NAN,
        .entry_depth = (double)NAN,
        .sample_interval = 1e-5,
        .max_samples = HS_SAMPLES_MAX_DEFAULT,
        .n_probes = 4,
        .snapshot_points = 101,
    };
    for (int i = 0; i < 4; i++) c.probe_angles[i] = 10.0 * i * HS_PI / 180.0;
    return c;
}

static int valid_name(const char *s)
{
    if (s[0] == '\0' || s[0] == '.' || strlen(s) >= HS_NAME_MAX) return 0;
    for (const char *p = s; *p; p++)
        if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-' && *p != '.') return 0;
    return 1;
}

/* The cases read so far, with a hash index of their names (open addressing, at most half
 * full), so that the duplicate check costs the same for the millionth run as for the first. */
typedef struct table {
    hs_case *v;
    size_t n, cap;
    size_t *slot; /* index + 1 into v; 0: empty */
    size_t nslot; /* a power of 2 */
} table;

static size_t name_hash(const char *s)
{
    hsi_digest d = hsi_digest_begin();
    hsi_digest_bytes(&d, s, strlen(s));
    return (size_t)d.h;
}

/* The slot of name: where it is, or the empty one where it would go. */
static size_t find_slot(const table *t, const char *name)
{
    size_t i = name_hash(name) & (t->nslot - 1);
    while (t->slot[i] && strcmp(t->v[t->slot[i] - 1].name, name) != 0) i = (i + 1) & (t->nslot - 1);
    return i;
}

static int grow_index(table *t)
{
    const size_t nslot = t->nslot ? 2 * t->nslot : 64;
    size_t *slot = calloc(nslot, sizeof *slot);
    if (slot == NULL) return HS_ENOMEM;
    free(t->slot);
    t->slot = slot, t->nslot = nslot;
    for (size_t k = 0; k < t->n; k++) t->slot[find_slot(t, t->v[k].name)] = k + 1;
    return HS_SUCCESS;
}

static void table_free(table *t)
{
    free(t->v);
    free(t->slot);
    memset(t, 0, sizeof *t);
}

static int add_case(reader *r, table *t, builder *b, const config_setting_t *where)
{
    if (2 * (t->n + 1) > t->nslot && grow_index(t)) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
    const size_t slot = find_slot(t, b->c.name);
    if (t->slot[slot]) return fail(r, where, "duplicate run name '%s'", b->c.name);
    if (t->n >= HS_RUNS_MAX)
        return fail(r, where, "more than %d runs: a config may describe at most %d", HS_RUNS_MAX, HS_RUNS_MAX);
    if (t->n == t->cap) {
        const size_t cap = t->cap ? 2 * t->cap : 16;
        hs_case *v = realloc(t->v, cap * sizeof *v);
        if (v == NULL) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        t->v = v, t->cap = cap;
    }
    if (finish(r, b, &t->v[t->n])) return HS_EINVAL;
    t->slot[slot] = ++t->n;
    return HS_SUCCESS;
}

static int read_runs(reader *r, table *t, const builder *base, const config_setting_t *runs)
{
    if (config_setting_type(runs) != CONFIG_TYPE_LIST)
        return fail(r, runs, "'runs' must be a list of groups: runs = ( { name = \"...\"; ... } );");
    static const char *const extra[] = {"name", NULL};
    const int n = config_setting_length(runs);
    for (int i = 0; i < n; i++) {
        const config_setting_t *g = config_setting_get_elem(runs, (unsigned)i);
        if (config_setting_type(g) != CONFIG_TYPE_GROUP)
            return fail(r, g, "runs[%d] must be a group { name = \"...\"; ... }, not %s", i, type_name(g));
        const char *name;
        if (!config_setting_lookup_string(g, "name", &name)) return fail(r, g, "runs[%d] needs a string `name`", i);
        if (!valid_name(name))
            return fail(r, config_setting_get_member(g, "name"),
                        "run name \"%s\": use 1 to %d letters, digits, '_', '-' or '.'", name, HS_NAME_MAX - 1);
        builder b = *base;
        b.origin = g;
        snprintf(b.c.name, sizeof b.c.name, "%s", name);
        if (apply_layer(r, &b, g, extra, "a run")) return HS_EINVAL;
        if (add_case(r, t, &b, g)) return HS_EINVAL;
    }
    return HS_SUCCESS;
}

typedef struct axis {
    const hsi_key *key;
    const config_setting_t *where;  /* the key (or vary) setting */
    const config_setting_t *values; /* list of values, or NULL for a range */
    double from, to;
    int n, log;
} axis;

/* An axis from a group holding `values` or `from`/`to`/`steps` (and `spacing`). */
static int read_axis(reader *r, axis *a, const config_setting_t *g, const char *keypath, const config_setting_t *where)
{
    memset(a, 0, sizeof *a);
    a->where = where;
    a->key = hsi_key_find(keypath);
    if (a->key == NULL) return unknown_key(r, where, keypath);
    if (a->key->type == HSI_KEY_REAL_LIST || a->key->batch_only) return fail(r, where, "%s cannot be swept", keypath);
    const config_setting_t *values = config_setting_get_member(g, "values");
    const config_setting_t *from = config_setting_get_member(g, "from");
    const config_setting_t *to = config_setting_get_member(g, "to");
    const config_setting_t *steps = config_setting_get_member(g, "steps");
    if (values && (from || to || steps))
        return fail(r, values, "give either `values` or `from`/`to`/`steps`, not both");
    if (values) {
        const int t = config_setting_type(values);
        if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
            return fail(r, values, "`values` must be a list or array, not %s", type_name(values));
        a->n = config_setting_length(values);
        if (a->n < 1) return fail(r, values, "`values` is empty");
        a->values = values;
        return HS_SUCCESS;
    }
    if (!from || !to || !steps)
        return fail(r, where, "sweep over %s needs `values` or all of `from`, `to`, `steps`", keypath);
    if (a->key->type != HSI_KEY_REAL && a->key->type != HSI_KEY_INT)
        return fail(r, from, "%s takes `values`, not a range", keypath);
    hsi_key real = *a->key;
    real.type = HSI_KEY_REAL;
    if (parse_real(r, &real, from, &a->from) || parse_real(r, &real, to, &a->to)) return HS_EINVAL;
    if (config_setting_type(steps) != CONFIG_TYPE_INT && config_setting_type(steps) != CONFIG_TYPE_INT64)
        return fail(r, steps, "`steps` must be an integer, not %s", type_name(steps));
    const long long steps_v = config_setting_get_int64(steps);
    if (steps_v < 1 || steps_v > HS_RUNS_MAX)
        return fail(r, steps, "`steps` = %lld must lie in [1, %d] (the most runs a config may describe)", steps_v,
                    HS_RUNS_MAX);
    a->n = (int)steps_v;
    const config_setting_t *sp = config_setting_get_member(g, "spacing");
    if (sp && config_setting_type(sp) != CONFIG_TYPE_STRING)
        return fail(r, sp, "`spacing` is \"linear\" or \"log\", not %s", type_name(sp));
    const char *spacing;
    if (config_setting_lookup_string(g, "spacing", &spacing)) {
        if (strcmp(spacing, "log") == 0)
            a->log = 1;
        else if (strcmp(spacing, "linear") != 0)
            return fail(r, config_setting_get_member(g, "spacing"), "`spacing` is \"linear\" or \"log\"");
        if (a->log && !(a->from > 0.0 && a->to > 0.0))
            return fail(r, from, "a log range needs positive `from` and `to`");
    }
    return HS_SUCCESS;
}

static double axis_value(const axis *a, int i)
{
    if (a->n == 1) return a->from;
    const double s = (double)i / (a->n - 1);
    if (a->log) return exp(log(a->from) + s * (log(a->to) - log(a->from)));
    return i == a->n - 1 ? a->to : a->from + s * (a->to - a->from);
}

static int apply_axis(reader *r, builder *b, const axis *a, int i)
{
    if (a->values) return apply_value(r, b, a->key, config_setting_get_elem(a->values, (unsigned)i));
    const double v = axis_value(a, i);
    if (a->key->type == HSI_KEY_INT) {
        if (fabs(v - round(v)) > 1e-9 * fmax(1.0, fabs(v)))
            return fail(r, a->where, "the range of %s gives %g, not an integer", a->key->path, v);
        if (hsi_key_set_int(a->key, &b->c, (long long)round(v)))
            return fail(r, a->where, "the range of %s gives %g, out of range", a->key->path, v);
    } else {
        hsi_key_set_real(a->key, &b->c, v);
    }
    note_set(r, b, a->key, a->where);
    return HS_SUCCESS;
}

static int read_sweep(reader *r, table *t, const builder *base, const config_setting_t *g, int index)
{
    static const char *const extra[] = {"name", "vary", "values", "from", "to", "steps", "spacing", NULL};
    if (config_setting_type(g) != CONFIG_TYPE_GROUP)
        return fail(r, g, "sweeps[%d] must be a group, not %s", index, type_name(g));
    const char *name;
    if (!config_setting_lookup_string(g, "name", &name)) return fail(r, g, "sweeps[%d] needs a string `name`", index);
    if (!valid_name(name) || strlen(name) > HS_NAME_MAX - 12)
        return fail(r, config_setting_get_member(g, "name"),
                    "sweep name \"%s\": use 1 to %d letters, digits, '_', '-' or '.'", name, HS_NAME_MAX - 12);
    const config_setting_t *vary = config_setting_get_member(g, "vary");
    if (vary == NULL) return fail(r, g, "sweep '%s' needs `vary`", name);
    axis ax[MAX_AXES];
    int na = 0;
    if (config_setting_type(vary) == CONFIG_TYPE_STRING) {
        na = 1;
        if (read_axis(r, &ax[0], g, config_setting_get_string(vary), vary)) return HS_EINVAL;
    } else if (config_setting_type(vary) == CONFIG_TYPE_LIST) {
        static const char *const axis_keys[] = {"key", "values", "from", "to", "steps", "spacing"};
        na = config_setting_length(vary);
        if (na < 1 || na > MAX_AXES) return fail(r, vary, "`vary` needs 1 to %d axes", MAX_AXES);
        if (config_setting_get_member(g, "values") || config_setting_get_member(g, "from"))
            return fail(r, vary, "with a list of axes, give `values` or `from`/`to`/`steps` in each axis");
        for (int i = 0; i < na; i++) {
            const config_setting_t *e = config_setting_get_elem(vary, (unsigned)i);
            const char *key;
            if (config_setting_type(e) != CONFIG_TYPE_GROUP || !config_setting_lookup_string(e, "key", &key))
                return fail(r, e, "each axis of `vary` is a group { key = \"...\"; values = [...]; }");
            for (int m = 0; m < config_setting_length(e); m++) {
                const config_setting_t *s = config_setting_get_elem(e, (unsigned)m);
                int ok = 0;
                for (size_t k = 0; k < sizeof axis_keys / sizeof axis_keys[0]; k++)
                    ok |= strcmp(config_setting_name(s), axis_keys[k]) == 0;
                if (!ok) return fail(r, s, "unknown key '%s' in a sweep axis", config_setting_name(s));
            }
            if (read_axis(r, &ax[i], e, key, config_setting_get_member(e, "key"))) return HS_EINVAL;
            for (int j = 0; j < i; j++)
                if (ax[j].key == ax[i].key) return fail(r, e, "%s is swept twice", key);
        }
    } else {
        return fail(r, vary, "`vary` is a key (\"shell.thickness\") or a list of axes, not %s", type_name(vary));
    }
    double total = 1.0;
    for (int i = 0; i < na; i++) total *= ax[i].n;
    /* refused before anything is expanded: a product of axes can be astronomical */
    if (total + (double)t->n > HS_RUNS_MAX)
        return fail(r, g,
                    "sweep '%s' expands to %.0f runs, %.0f in all with the %zu before it: a config may "
                    "describe at most %d runs",
                    name, total, total + (double)t->n, t->n, HS_RUNS_MAX);
    builder sb = *base;
    sb.origin = g;
    if (apply_layer(r, &sb, g, extra, "a sweep")) return HS_EINVAL;
    const long n = (long)total;
    int width = 3;
    for (long m = 1000; m <= n - 1 && width < 7; m *= 10) width++;
    for (long run = 0; run < n; run++) {
        builder b = sb;
        char number[8];
        snprintf(number, sizeof number, "%0*ld", width, run % 10000000L);
        snprintf(b.c.name, sizeof b.c.name, "%.*s_%s", HS_NAME_MAX - 12, name, number);
        /* row-major: the first axis varies slowest */
        long rest = run;
        int idx[MAX_AXES];
        for (int i = na - 1; i >= 0; i--) {
            idx[i] = (int)(rest % ax[i].n);
            rest /= ax[i].n;
        }
        for (int i = 0; i < na; i++)
            if (apply_axis(r, &b, &ax[i], idx[i])) return HS_EINVAL;
        if (add_case(r, t, &b, g)) return HS_EINVAL;
    }
    return HS_SUCCESS;
}

/* The stem of the file name, made a valid run name: the name of a file's only run. */
static void stem_name(const char *path, char *out, size_t len)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t j = 0;
    for (const char *p = base; *p && *p != '.' && j + 1 < len; p++)
        out[j++] = (isalnum((unsigned char)*p) || *p == '-' || *p == '_') ? *p : '_';
    out[j] = '\0';
    if (j == 0) snprintf(out, len, "run");
}

/* libconfig's message for a syntax error, with the key named where libconfig names none. */
static int syntax_error(reader *r)
{
    const char *file;
    unsigned line;
    hsi_expanded_where(&r->exp, (unsigned)config_error_line(&r->cfg), &file, &line);
    const char *text = config_error_text(&r->cfg);
    if (text && strcmp(text, "duplicate setting name") == 0) {
        /* the last name set on that line is the one given twice in its group */
        char l[512], name[128] = "";
        hsi_expanded_line(&r->exp, (unsigned)config_error_line(&r->cfg), l, sizeof l);
        for (const char *p = l; *p; p++) {
            if (*p == '"') {
                for (p++; *p && *p != '"'; p++)
                    if (*p == '\\' && p[1]) p++;
                if (!*p) break;
                continue;
            }
            if (!(isalpha((unsigned char)*p) || *p == '*') ||
                (p > l && (isalnum((unsigned char)p[-1]) || p[-1] == '_')))
                continue;
            size_t n = 0;
            while (isalnum((unsigned char)p[n]) || p[n] == '_' || p[n] == '-' || p[n] == '*') n++;
            const char *q = p + n;
            while (*q == ' ' || *q == '\t') q++;
            if ((*q == '=' || *q == ':') && n < sizeof name) snprintf(name, sizeof name, "%.*s", (int)n, p);
            p += n - 1;
        }
        if (name[0])
            return hs_error(r->msg, r->msglen, HS_EINVAL, "%s:%u: syntax error: '%s' is set twice in the same group",
                            file, line, name);
    }
    return hs_error(r->msg, r->msglen, HS_EINVAL, "%s:%u: syntax error: %s", file, line, text ? text : "?");
}

/* output.file names a file: not empty, not a folder. */
static int read_output_file(reader *r, hs_study *st, const config_setting_t *defaults)
{
    const config_setting_t *out = config_setting_get_member(defaults, "output");
    const config_setting_t *f =
        out && config_setting_type(out) == CONFIG_TYPE_GROUP ? config_setting_get_member(out, "file") : NULL;
    if (f == NULL || config_setting_type(f) != CONFIG_TYPE_STRING) return HS_SUCCESS;
    const char *file = config_setting_get_string(f);
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    if (base[0] == '\0' || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return fail(r, f, "output.file = \"%s\" names no file (a results file's name, e.g. \"study.h5\")", file);
    st->output_file = strdup(file);
    return st->output_file ? HS_SUCCESS : hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
}

static int load(reader *r, hs_study *st, table *t)
{
    config_t *cfg = &r->cfg;
    int s0 = hsi_expand_includes(r->path, st->text, &r->exp, r->msg, r->msglen);
    if (s0) return s0;
    /* the included files' texts belong to the study: its identity (hs_study_digest) */
    if (r->exp.n_files > 1) {
        const size_t n = r->exp.n_files - 1;
        st->include_paths = calloc(n, sizeof *st->include_paths);
        st->include_texts = calloc(n, sizeof *st->include_texts);
        if (st->include_paths == NULL || st->include_texts == NULL)
            return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        for (size_t i = 0; i < n; i++) {
            st->include_paths[i] = strdup(r->exp.files[i + 1].path);
            st->include_texts[i] = strdup(r->exp.files[i + 1].text);
            st->n_includes++;
            if (st->include_paths[i] == NULL || st->include_texts[i] == NULL)
                return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        }
    }
    if (!config_read_string(cfg, r->exp.text)) return syntax_error(r);
    const config_setting_t *root = config_root_setting(cfg);
    static const char *const top[] = {"defaults", "runs", "sweeps", "maps"};
    for (int i = 0; i < config_setting_length(root); i++) {
        const config_setting_t *s = config_setting_get_elem(root, (unsigned)i);
        const char *name = config_setting_name(s);
        int ok = 0;
        const char *best = NULL;
        size_t bd = 3;
        for (int k = 0; k < 4; k++) {
            ok |= strcmp(name, top[k]) == 0;
            const size_t d = hsi_edit_distance(name, top[k]);
            if (d < bd) bd = d, best = top[k];
        }
        if (!ok && best) return fail(r, s, "unknown top-level key '%s' (did you mean '%s'?)", name, best);
        if (!ok)
            return fail(r, s, "unknown top-level key '%s' (the file holds `defaults`, `runs`, `sweeps` and `maps`)",
                        name);
    }
    builder *base = calloc(1, sizeof *base);
    if (base == NULL) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
    base->c = hs_case_default();
    int s = HS_SUCCESS;
    const config_setting_t *defaults = config_setting_get_member(root, "defaults");
    if (defaults) {
        base->origin = defaults;
        if (config_setting_type(defaults) != CONFIG_TYPE_GROUP)
            s = fail(r, defaults, "`defaults` must be a group { ... }");
        else
            s = apply_layer(r, base, defaults, NULL, "defaults");
        if (!s) s = read_output_file(r, st, defaults);
    }
    const config_setting_t *runs = config_setting_get_member(root, "runs");
    const config_setting_t *sweeps = config_setting_get_member(root, "sweeps");
    if (!s && runs) s = read_runs(r, t, base, runs);
    if (!s && sweeps) {
        if (config_setting_type(sweeps) != CONFIG_TYPE_LIST)
            s = fail(r, sweeps, "'sweeps' must be a list of groups: sweeps = ( { ... } );");
        for (int i = 0; !s && i < config_setting_length(sweeps); i++)
            s = read_sweep(r, t, base, config_setting_get_elem(sweeps, (unsigned)i), i);
    }
    /* the maps' runs are made as they go (maps.c); the reader checks their corners */
    const config_setting_t *maps = config_setting_get_member(root, "maps");
    if (!s && maps) s = hsi_config_maps(r, st, base, maps, t->v, t->n);
    if (!s && !runs && !sweeps && !maps) {
        builder b = *base;
        b.origin = defaults;
        stem_name(r->path, b.c.name, sizeof b.c.name);
        s = add_case(r, t, &b, defaults);
    }
    if (!s && t->n == 0 && st->n_maps == 0)
        s = fail(r, runs ? runs : sweeps ? sweeps : maps, "the file describes no runs");
    free(base);
    return s;
}

int hsi_study_load_units(const char *path, hs_units *units, hs_study **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_study *st = calloc(1, sizeof *st);
    if (st == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    st->path = strdup(path);
    st->text = st->path ? hsi_read_text(path, &st->text_len, msg, msglen) : NULL;
    if (st->text == NULL) {
        const int s = st->path ? HS_EINVAL : hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        hs_study_free(st);
        return s;
    }
    reader r = {.path = path, .units = units, .msg = msg, .msglen = msglen};
    config_init(&r.cfg);
    table t = {0};
    int s = load(&r, st, &t);
    config_destroy(&r.cfg);
    hsi_expanded_free(&r.exp);
    free(t.slot);
    t.slot = NULL;
    if (s) {
        table_free(&t);
        hs_study_free(st);
        return s;
    }
    st->cases = t.v;
    st->n = t.n;
    *out = st;
    return HS_SUCCESS;
}

int hs_study_load(const char *path, hs_study **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_units *units;
    int s = hs_units_alloc(&units, msg, msglen);
    if (!s) s = hsi_study_load_units(path, units, out, msg, msglen);
    hs_units_free(units);
    return s;
}

void hs_study_free(hs_study *s)
{
    if (s == NULL) return;
    free(s->path);
    free(s->text);
    free(s->output_file);
    free(s->cases);
    free(s->maps);
    for (size_t i = 0; i < s->n_includes; i++) {
        free(s->include_paths[i]);
        free(s->include_texts[i]);
    }
    free(s->include_paths);
    free(s->include_texts);
    free(s);
}

void hs_study_digest(const hs_study *s, char out[32])
{
    hsi_digest d = hsi_digest_begin();
    hsi_digest_str(&d, s->text);
    for (size_t i = 0; i < s->n_includes; i++) hsi_digest_str(&d, s->include_texts[i]);
    char hex[HSI_DIGEST_LEN];
    hsi_digest_hex(&d, hex);
    snprintf(out, 32, "%s", hex);
}

const hs_case *hs_study_find(const hs_study *s, const char *name)
{
    for (size_t i = 0; i < s->n; i++)
        if (strcmp(s->cases[i].name, name) == 0) return &s->cases[i];
    return NULL;
}

/* The SI settings of c in the units of the paper, each refused when it is no longer a finite
 * number there (1e308 s over a time scale below 1 s). */
static int convert_si(const hs_case *c, double T, double L, hs_run_options *ro, const char **field, char *msg,
                      size_t len)
{
    const struct {
        double si, scale;
        double *nd;
        const char *name, *unit;
    } v[] = {{c->time_step, T, &ro->rk4_step, "rk4_step", "s"},
             {c->end_time, T, &ro->t_end, "t_end", "s"},
             {c->max_step, T, &ro->max_step, "max_step", "s"},
             {c->contact_gap, L, &ro->contact_gap, "contact_gap", "m"},
             {c->entry_depth, L, &ro->entry_depth, "entry_depth", "m"}};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        if (isnan(v[i].si)) continue; /* not given */
        *v[i].nd = v[i].si / v[i].scale;
        if (!isfinite(*v[i].nd))
            return hs_check_fail(v[i].name, field, msg, len, "%g %s is too large: %g in the model's units", v[i].si,
                                 v[i].unit, *v[i].nd);
    }
    return HS_SUCCESS;
}

/* The time-related settings of the I/O layer against the run they belong to: the end after
 * the start, the snapshots after the start, the planned samples under the cap. t0 and t_end
 * in units of T (t0 0: the default start). A snapshot after the end time is allowed (a layer's
 * snapshots apply to runs of every length, and runs end early at events anyway): `check`
 * lists those a run will not take. */
static int check_times(const hs_case *c, const hs_nondim *nd, const hs_run_options *ro, double dt, const char **field,
                       char *msg, size_t len)
{
    const double T = nd->time_scale, t0 = ro->t0 > 0.0 ? ro->t0 : HS_T0_DEFAULT;
    if (!isnan(c->end_time) && !(ro->t_end > t0))
        return hs_check_fail("t_end", field, msg, len,
                             "end time %g s is not after the start of the run (t0 = %g h'/V = %g s)", c->end_time, t0,
                             t0 * T);
    for (int i = 0; i < c->n_snapshots; i++) {
        const double t = c->snapshot_times[i];
        if (!(t / T > t0))
            return hs_check_fail("snapshot_times", field, msg, len,
                                 "%g s is not after the start of the run (t0 = %g s)", t, t0 * T);
    }
    const double planned = floor((ro->t_end - t0) / dt) + 2.0;
    if (planned > (double)c->max_samples) {
        /* the series a sample appends (docs/output.md): 12 scalars at most, 3 strains per probe
         * and 2 N + 1 modal amplitudes for the elastic shell */
        const int elastic = c->model.structure == HS_STRUCTURE_ELASTIC;
        const double per = 8.0 * (12 + (elastic ? 3 * c->n_probes + 2 * c->params.modes + 1 : 0));
        const double bytes = planned * per;
        char size[32];
        if (bytes >= 1e9)
            snprintf(size, sizeof size, "%.3g GB", bytes / 1e9);
        else
            snprintf(size, sizeof size, "%.3g MB", bytes / 1e6);
        return hs_check_fail(
            "sample_interval", field, msg, len,
            "%.0f samples planned (end time %g s, output.sample_interval %g s), about %s uncompressed: "
            "more than output.max_samples = %ld; raise output.max_samples, lengthen the interval or "
            "shorten solver.end_time",
            planned, ro->t_end * T, c->sample_interval, size, c->max_samples);
    }
    return HS_SUCCESS;
}

int hs_case_setup(const hs_case *c, hs_nondim *nd, hs_run_options *ro, double *sample_interval_nd, double *snapshots_nd,
                  const char **field, char *msg, size_t msglen)
{
    if (field) *field = NULL;
    int s = hs_params_check(&c->params, field, msg, msglen);
    if (!s) s = hs_params_nondim(&c->params, nd, msg, msglen);
    if (!s) s = hs_model_options_check(&c->model, field, msg, msglen);
    if (s) return s;
    const double T = nd->time_scale, L = nd->length_scale;
    *ro = c->run;
    /* the SI settings, where given (NaN: not given) */
    if (convert_si(c, T, L, ro, field, msg, msglen)) return HS_EINVAL;
    *sample_interval_nd = c->sample_interval / T;
    for (int i = 0; i < c->n_snapshots; i++) snapshots_nd[i] = c->snapshot_times[i] / T;
    ro->snapshot_times = c->n_snapshots ? snapshots_nd : NULL;
    ro->n_snapshot_times = (size_t)c->n_snapshots;
    /* the I/O layer's view first: its messages speak in seconds */
    s = check_times(c, nd, ro, *sample_interval_nd, field, msg, msglen);
    if (!s) s = hs_run_options_check(ro, nd, &c->model, field, msg, msglen);
    return s;
}

/* ---- for the maps' reader (config_impl.h) ---- */

int hsi_config_fail(reader *r, const config_setting_t *s, const char *fmt, ...)
{
    char text[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    return fail(r, s, "%s", text);
}

const char *hsi_config_type_name(const config_setting_t *s) { return type_name(s); }
int hsi_config_valid_name(const char *s) { return valid_name(s); }
int hsi_config_unknown_key(reader *r, const config_setting_t *s, const char *path) { return unknown_key(r, s, path); }

int hsi_config_real(reader *r, const hsi_key *k, const config_setting_t *s, double *v)
{
    return parse_real(r, k, s, v);
}

builder *hsi_builder_clone(reader *r, const builder *b, const config_setting_t *origin)
{
    builder *c = malloc(sizeof *c);
    if (c == NULL) {
        hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        return NULL;
    }
    *c = *b;
    if (origin) c->origin = origin;
    return c;
}

hs_case *hsi_builder_case(builder *b) { return &b->c; }

int hsi_config_layer(reader *r, builder *b, const config_setting_t *g, const char *const *extra, const char *what)
{
    return apply_layer(r, b, g, extra, what);
}

void hsi_config_set(reader *r, builder *b, const hsi_key *k, double v, const config_setting_t *where)
{
    if (k->type == HSI_KEY_REAL)
        hsi_key_set_real(k, &b->c, v);
    else
        hsi_key_set_int(k, &b->c, (long long)llround(v));
    note_set(r, b, k, where);
}

void hsi_config_fill_material(builder *b)
{
    hs_case *c = &b->c;
    const hs_material *mat = hs_material_find(c->material);
    if (!b->line[key_index(hsi_key_find("shell.youngs_modulus"))]) c->params.youngs_modulus = mat->youngs_modulus;
    if (!b->line[key_index(hsi_key_find("shell.poisson_ratio"))]) c->params.poisson_ratio = mat->poisson_ratio;
    if (!b->line[key_index(hsi_key_find("shell.density"))]) c->params.shell_density = mat->density;
}

int hsi_config_finish(reader *r, builder *b, hs_case *out) { return finish(r, b, out); }
