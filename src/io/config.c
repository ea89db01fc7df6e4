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
#include "config_keys.h"
#include "suggest.h"
#include "hydroshell/error.h"
#include "hydroshell/study.h"
#include "units.h"

#define MAX_KEYS 64
#define MAX_AXES 8
#define MAX_RUNS 1000000

static const char *const sections[] = {"shell", "water", "impact", "model", "solver", "output"};
#define NSECTIONS (sizeof sections / sizeof sections[0])

typedef struct reader {
    const char *path;
    config_t cfg;
    hs_units *units;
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

static const char *file_of(const reader *r, const config_setting_t *s)
{
    const char *f = s ? config_setting_source_file(s) : NULL;
    return f ? f : r->path;
}

static int fail(reader *r, const config_setting_t *s, const char *fmt, ...)
{
    char text[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    const unsigned line = s ? config_setting_source_line(s) : 0;
    if (line > 0)
        return hs_error(r->msg, r->msglen, HS_EINVAL, "%s:%u: %s", file_of(r, s), line, text);
    return hs_error(r->msg, r->msglen, HS_EINVAL, "%s: %s", file_of(r, s), text);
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
        return fail(r, s, "%s must be a number or a string with a unit (e.g. \"5.1 mm\"), not %s",
                    k->path, type_name(s));
    }
    return check_value(r, s, k, *v);
}

/* Records where key k was set: the line a refusal of its member will name. */
static void note_set(reader *r, builder *b, const hsi_key *k, const config_setting_t *where)
{
    const int i = key_index(k);
    b->line[i] = (int)config_setting_source_line(where);
    b->file[i] = file_of(r, where);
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
            return fail(r, s, "%s: unknown value \"%s\" (one of: %s)", k->path, v, hs_names_join(k->names, list, sizeof list));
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
                    return fail(r, s, "%s must be strictly ascending (value %d: %g s after %g s)", k->path,
                                i + 1, v[i], v[i - 1]);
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

static int apply_section(reader *r, builder *b, const config_setting_t *g, const char *section,
                         int is_defaults)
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
        if (config_setting_type(s) == CONFIG_TYPE_GROUP)
            return fail(r, s, "%s is a group; expected a value", path);
        if (apply_value(r, b, k, s)) return HS_EINVAL;
    }
    static const char *const pairs[][2] = {{"time_step", "time_step_nd"}, {"end_time", "end_time_nd"}};
    for (size_t p = 0; p < 2; p++) {
        const config_setting_t *x = config_setting_get_member(g, pairs[p][0]);
        const config_setting_t *y = config_setting_get_member(g, pairs[p][1]);
        if (x && y)
            return fail(r, y, "%s.%s and %s.%s both given; set one", section, pairs[p][0], section,
                        pairs[p][1]);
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
static int apply_layer(reader *r, builder *b, const config_setting_t *g, const char *const *extra,
                       const char *what)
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

typedef struct table {
    hs_case *v;
    size_t n, cap;
} table;

static int add_case(reader *r, table *t, builder *b, const config_setting_t *where)
{
    for (size_t i = 0; i < t->n; i++)
        if (strcmp(t->v[i].name, b->c.name) == 0)
            return fail(r, where, "duplicate run name '%s'", b->c.name);
    if (t->n == t->cap) {
        const size_t cap = t->cap ? 2 * t->cap : 16;
        hs_case *v = realloc(t->v, cap * sizeof *v);
        if (v == NULL) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        t->v = v, t->cap = cap;
    }
    if (finish(r, b, &t->v[t->n])) return HS_EINVAL;
    t->n++;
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
        if (!config_setting_lookup_string(g, "name", &name))
            return fail(r, g, "runs[%d] needs a string `name`", i);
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
static int read_axis(reader *r, axis *a, const config_setting_t *g, const char *keypath,
                     const config_setting_t *where)
{
    memset(a, 0, sizeof *a);
    a->where = where;
    a->key = hsi_key_find(keypath);
    if (a->key == NULL) return unknown_key(r, where, keypath);
    if (a->key->type == HSI_KEY_REAL_LIST || a->key->batch_only)
        return fail(r, where, "%s cannot be swept", keypath);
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
    if (config_setting_type(steps) != CONFIG_TYPE_INT) return fail(r, steps, "`steps` must be an integer");
    a->n = config_setting_get_int(steps);
    if (a->n < 1 || a->n > MAX_RUNS) return fail(r, steps, "`steps` must lie in [1, %d]", MAX_RUNS);
    const char *spacing;
    if (config_setting_lookup_string(g, "spacing", &spacing)) {
        if (strcmp(spacing, "log") == 0) a->log = 1;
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
    if (total > MAX_RUNS) return fail(r, g, "sweep '%s' expands to %.0f runs (at most %d)", name, total, MAX_RUNS);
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

static char *read_text(const char *path, size_t *len, char *msg, size_t msglen)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        hs_error(msg, msglen, HS_EINVAL, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - n - 1, f);
        if (n < cap - 1) break;
        char *nb = realloc(buf, 2 * cap);
        if (nb == NULL) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = nb, cap *= 2;
    }
    const int err = ferror(f);
    fclose(f);
    if (buf == NULL) {
        hs_error(msg, msglen, HS_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    if (err) {
        free(buf);
        hs_error(msg, msglen, HS_EINVAL, "%s: read error", path);
        return NULL;
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        free(buf);
        hs_error(msg, msglen, HS_EINVAL, "%s: not a text file (contains NUL bytes)", path);
        return NULL;
    }
    *len = n;
    return buf;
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

static int load(reader *r, hs_study *st, table *t)
{
    config_t *cfg = &r->cfg;
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", r->path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    else snprintf(dir, sizeof dir, ".");
    config_set_include_dir(cfg, dir);
    if (!config_read_string(cfg, st->text)) {
        const char *f = config_error_file(cfg);
        return hs_error(r->msg, r->msglen, HS_EINVAL, "%s:%d: syntax error: %s", f ? f : r->path,
                        config_error_line(cfg), config_error_text(cfg));
    }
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
            return fail(r, s, "unknown top-level key '%s' (the file holds `defaults`, `runs`, `sweeps` and `maps`)", name);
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
        else s = apply_layer(r, base, defaults, NULL, "defaults");
        const config_setting_t *out = s ? NULL : config_setting_get_member(defaults, "output");
        const char *file;
        if (out && config_setting_type(out) == CONFIG_TYPE_GROUP && config_setting_lookup_string(out, "file", &file)) {
            st->output_file = strdup(file);
            if (st->output_file == NULL) s = hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        }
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
    if (!s && t->n == 0 && st->n_maps == 0) s = fail(r, runs ? runs : sweeps ? sweeps : maps, "the file describes no runs");
    free(base);
    return s;
}

int hs_study_load(const char *path, hs_study **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_study *st = calloc(1, sizeof *st);
    if (st == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    st->path = strdup(path);
    st->text = st->path ? read_text(path, &st->text_len, msg, msglen) : NULL;
    if (st->text == NULL) {
        const int s = st->path ? HS_EINVAL : hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        hs_study_free(st);
        return s;
    }
    reader r = {path, {0}, NULL, msg, msglen};
    int s = hs_units_alloc(&r.units, msg, msglen);
    if (s) {
        hs_study_free(st);
        return s;
    }
    config_init(&r.cfg);
    table t = {0};
    s = load(&r, st, &t);
    config_destroy(&r.cfg);
    hs_units_free(r.units);
    if (s) {
        free(t.v);
        hs_study_free(st);
        return s;
    }
    st->cases = t.v;
    st->n = t.n;
    *out = st;
    return HS_SUCCESS;
}

void hs_study_free(hs_study *s)
{
    if (s == NULL) return;
    free(s->path);
    free(s->text);
    free(s->output_file);
    free(s->cases);
    free(s->maps);
    free(s);
}

const hs_case *hs_study_find(const hs_study *s, const char *name)
{
    for (size_t i = 0; i < s->n; i++)
        if (strcmp(s->cases[i].name, name) == 0) return &s->cases[i];
    return NULL;
}

int hs_case_setup(const hs_case *c, hs_nondim *nd, hs_run_options *ro, double *sample_interval_nd,
                  double *snapshots_nd, const char **field, char *msg, size_t msglen)
{
    if (field) *field = NULL;
    int s = hs_params_check(&c->params, field, msg, msglen);
    if (!s) s = hs_params_nondim(&c->params, nd, msg, msglen);
    if (!s) s = hs_model_options_check(&c->model, field, msg, msglen);
    if (s) return s;
    const double T = nd->time_scale, L = nd->length_scale;
    *ro = c->run;
    /* the SI settings, where given (NaN: not given) */
    if (!isnan(c->time_step)) ro->rk4_step = c->time_step / T;
    if (!isnan(c->end_time)) ro->t_end = c->end_time / T;
    if (!isnan(c->max_step)) ro->max_step = c->max_step / T;
    if (!isnan(c->contact_gap)) ro->contact_gap = c->contact_gap / L;
    if (!isnan(c->entry_depth)) ro->entry_depth = c->entry_depth / L;
    *sample_interval_nd = c->sample_interval / T;
    for (int i = 0; i < c->n_snapshots; i++) snapshots_nd[i] = c->snapshot_times[i] / T;
    ro->snapshot_times = c->n_snapshots ? snapshots_nd : NULL;
    ro->n_snapshot_times = (size_t)c->n_snapshots;
    return hs_run_options_check(ro, nd, &c->model, field, msg, msglen);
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

int hsi_config_real(reader *r, const hsi_key *k, const config_setting_t *s, double *v) { return parse_real(r, k, s, v); }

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
    if (k->type == HSI_KEY_REAL) hsi_key_set_real(k, &b->c, v);
    else hsi_key_set_int(k, &b->c, (long long)llround(v));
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
