/* Loading a study from a libconfig file: its @includes expanded, `defaults`, `runs`, `sweeps`
 * and `maps` read as layers (config_reader.h) applied in turn to one case, every value checked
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
#include "config_maps.h"
#include "config_reader.h"
#include "hydroshell/error.h"
#include "hydroshell/study.h"
#include "study/config_keys.h"
#include "study/digest.h"
#include "study/suggest.h"
#include "units.h"

#define MAX_AXES 8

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

static int add_case(hsi_reader *r, table *t, hsi_builder *b, const config_setting_t *where)
{
    if (2 * (t->n + 1) > t->nslot && grow_index(t)) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
    const size_t slot = find_slot(t, b->c.name);
    if (t->slot[slot]) return hsi_config_fail(r, where, "duplicate run name '%s'", b->c.name);
    if (t->n >= HS_RUNS_MAX)
        return hsi_config_fail(r, where, "more than %d runs: a config may describe at most %d", HS_RUNS_MAX,
                               HS_RUNS_MAX);
    if (t->n == t->cap) {
        const size_t cap = t->cap ? 2 * t->cap : 16;
        hs_case *v = realloc(t->v, cap * sizeof *v);
        if (v == NULL) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        t->v = v, t->cap = cap;
    }
    if (hsi_config_finish(r, b, &t->v[t->n])) return HS_EINVAL;
    t->slot[slot] = ++t->n;
    return HS_SUCCESS;
}

static int read_runs(hsi_reader *r, table *t, const hsi_builder *base, const config_setting_t *runs)
{
    if (config_setting_type(runs) != CONFIG_TYPE_LIST)
        return hsi_config_fail(r, runs, "'runs' must be a list of groups: runs = ( { name = \"...\"; ... } );");
    static const char *const extra[] = {"name", NULL};
    const int n = config_setting_length(runs);
    for (int i = 0; i < n; i++) {
        const config_setting_t *g = config_setting_get_elem(runs, (unsigned)i);
        if (config_setting_type(g) != CONFIG_TYPE_GROUP)
            return hsi_config_fail(r, g, "runs[%d] must be a group { name = \"...\"; ... }, not %s", i,
                                   hsi_config_type_name(g));
        const char *name;
        if (!config_setting_lookup_string(g, "name", &name))
            return hsi_config_fail(r, g, "runs[%d] needs a string `name`", i);
        if (!hsi_config_valid_name(name))
            return hsi_config_fail(r, config_setting_get_member(g, "name"),
                                   "run name \"%s\": use 1 to %d letters, digits, '_', '-' or '.'", name,
                                   HS_NAME_MAX - 1);
        hsi_builder b = *base;
        b.origin = g;
        snprintf(b.c.name, sizeof b.c.name, "%s", name);
        if (hsi_config_layer(r, &b, g, extra, "a run")) return HS_EINVAL;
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
static int read_axis(hsi_reader *r, axis *a, const config_setting_t *g, const char *keypath,
                     const config_setting_t *where)
{
    memset(a, 0, sizeof *a);
    a->where = where;
    a->key = hsi_key_find(keypath);
    if (a->key == NULL && strchr(keypath, '.') == NULL) {
        /* a key's name without its section: every key of that name (density is two) */
        char list[256] = "";
        size_t nk, found = 0;
        const hsi_key *keys = hsi_keys(&nk);
        for (size_t k = 0; k < nk; k++)
            if (strcmp(strchr(keys[k].path, '.') + 1, keypath) == 0) {
                const size_t at = strlen(list);
                snprintf(list + at, sizeof list - at, "%s'%s'", found++ ? " or " : "", keys[k].path);
            }
        if (found)
            return hsi_config_fail(r, where, "unknown key '%s': a sweep varies a full key (did you mean %s?)", keypath,
                                   list);
    }
    if (a->key == NULL) return hsi_config_unknown_key(r, where, keypath);
    if (a->key->type == HSI_KEY_REAL_LIST || a->key->type == HSI_KEY_BOOL || a->key->batch_only)
        return hsi_config_fail(r, where, "%s cannot be swept", keypath);
    const config_setting_t *values = config_setting_get_member(g, "values");
    const config_setting_t *from = config_setting_get_member(g, "from");
    const config_setting_t *to = config_setting_get_member(g, "to");
    const config_setting_t *steps = config_setting_get_member(g, "steps");
    if (values && (from || to || steps))
        return hsi_config_fail(r, values, "give either `values` or `from`/`to`/`steps`, not both");
    if (values) {
        const int t = config_setting_type(values);
        if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
            return hsi_config_fail(r, values, "`values` must be a list or array, not %s", hsi_config_type_name(values));
        a->n = config_setting_length(values);
        if (a->n < 1) return hsi_config_fail(r, values, "`values` is empty");
        a->values = values;
        return HS_SUCCESS;
    }
    if (!from || !to || !steps)
        return hsi_config_fail(r, where, "sweep over %s needs `values` or all of `from`, `to`, `steps`", keypath);
    if (a->key->type != HSI_KEY_REAL && a->key->type != HSI_KEY_INT)
        return hsi_config_fail(r, from, "%s takes `values`, not a range", keypath);
    hsi_key real = *a->key;
    real.type = HSI_KEY_REAL;
    if (hsi_config_real(r, &real, from, &a->from) || hsi_config_real(r, &real, to, &a->to)) return HS_EINVAL;
    if (config_setting_type(steps) != CONFIG_TYPE_INT && config_setting_type(steps) != CONFIG_TYPE_INT64)
        return hsi_config_fail(r, steps, "`steps` must be an integer, not %s", hsi_config_type_name(steps));
    const long long steps_v = config_setting_get_int64(steps);
    if (steps_v < 1 || steps_v > HS_RUNS_MAX)
        return hsi_config_fail(r, steps, "`steps` = %lld must lie in [1, %d] (the most runs a config may describe)",
                               steps_v, HS_RUNS_MAX);
    a->n = (int)steps_v;
    return hsi_config_spacing(r, g, a->from, a->to, from, &a->log);
}

static double axis_value(const axis *a, int i)
{
    if (a->n == 1) return a->from;
    const double s = (double)i / (a->n - 1);
    if (a->log) return exp(log(a->from) + s * (log(a->to) - log(a->from)));
    return i == a->n - 1 ? a->to : a->from + s * (a->to - a->from);
}

static int apply_axis(hsi_reader *r, hsi_builder *b, const axis *a, int i)
{
    if (a->values) return hsi_config_value(r, b, a->key, config_setting_get_elem(a->values, (unsigned)i));
    const double v = axis_value(a, i);
    if (a->key->type == HSI_KEY_INT) {
        if (fabs(v - round(v)) > 1e-9 * fmax(1.0, fabs(v)))
            return hsi_config_fail(r, a->where, "the range of %s gives %g, not an integer", a->key->path, v);
        if (hsi_key_set_int(a->key, &b->c, (long long)round(v)))
            return hsi_config_fail(r, a->where, "the range of %s gives %g, out of range", a->key->path, v);
    } else {
        hsi_key_set_real(a->key, &b->c, v);
    }
    hsi_config_note_set(r, b, a->key, a->where);
    return HS_SUCCESS;
}

static int read_sweep(hsi_reader *r, table *t, const hsi_builder *base, const config_setting_t *g, int index)
{
    static const char *const extra[] = {"name", "vary", "values", "from", "to", "steps", "spacing", NULL};
    if (config_setting_type(g) != CONFIG_TYPE_GROUP)
        return hsi_config_fail(r, g, "sweeps[%d] must be a group, not %s", index, hsi_config_type_name(g));
    const char *name;
    if (!config_setting_lookup_string(g, "name", &name))
        return hsi_config_fail(r, g, "sweeps[%d] needs a string `name`", index);
    if (!hsi_config_valid_name(name) || strlen(name) > HS_NAME_MAX - 12)
        return hsi_config_fail(r, config_setting_get_member(g, "name"),
                               "sweep name \"%s\": use 1 to %d letters, digits, '_', '-' or '.'", name,
                               HS_NAME_MAX - 12);
    const config_setting_t *vary = config_setting_get_member(g, "vary");
    if (vary == NULL) return hsi_config_fail(r, g, "sweep '%s' needs `vary`", name);
    axis ax[MAX_AXES];
    int na = 0;
    if (config_setting_type(vary) == CONFIG_TYPE_STRING) {
        na = 1;
        if (read_axis(r, &ax[0], g, config_setting_get_string(vary), vary)) return HS_EINVAL;
    } else if (config_setting_type(vary) == CONFIG_TYPE_LIST) {
        static const char *const axis_keys[] = {"key", "values", "from", "to", "steps", "spacing"};
        na = config_setting_length(vary);
        if (na < 1 || na > MAX_AXES) return hsi_config_fail(r, vary, "`vary` needs 1 to %d axes", MAX_AXES);
        if (config_setting_get_member(g, "values") || config_setting_get_member(g, "from"))
            return hsi_config_fail(r, vary, "with a list of axes, give `values` or `from`/`to`/`steps` in each axis");
        for (int i = 0; i < na; i++) {
            const config_setting_t *e = config_setting_get_elem(vary, (unsigned)i);
            const char *key;
            if (config_setting_type(e) != CONFIG_TYPE_GROUP || !config_setting_lookup_string(e, "key", &key))
                return hsi_config_fail(r, e, "each axis of `vary` is a group { key = \"...\"; values = [...]; }");
            for (int m = 0; m < config_setting_length(e); m++) {
                const config_setting_t *s = config_setting_get_elem(e, (unsigned)m);
                int ok = 0;
                for (size_t k = 0; k < sizeof axis_keys / sizeof axis_keys[0]; k++)
                    ok |= strcmp(config_setting_name(s), axis_keys[k]) == 0;
                if (!ok) return hsi_config_fail(r, s, "unknown key '%s' in a sweep axis", config_setting_name(s));
            }
            if (read_axis(r, &ax[i], e, key, config_setting_get_member(e, "key"))) return HS_EINVAL;
            for (int j = 0; j < i; j++)
                if (ax[j].key == ax[i].key) return hsi_config_fail(r, e, "%s is swept twice", key);
        }
    } else {
        return hsi_config_fail(r, vary, "`vary` is a key (\"shell.thickness\") or a list of axes, not %s",
                               hsi_config_type_name(vary));
    }
    double total = 1.0;
    for (int i = 0; i < na; i++) total *= ax[i].n;
    /* refused before anything is expanded: a product of axes can be astronomical */
    if (total + (double)t->n > HS_RUNS_MAX)
        return hsi_config_fail(r, g,
                               "sweep '%s' expands to %.0f runs, %.0f in all with the %zu before it: a config may "
                               "describe at most %d runs",
                               name, total, total + (double)t->n, t->n, HS_RUNS_MAX);
    hsi_builder sb = *base;
    sb.origin = g;
    if (hsi_config_layer(r, &sb, g, extra, "a sweep")) return HS_EINVAL;
    const long n = (long)total;
    int width = 3;
    for (long m = 1000; m <= n - 1 && width < 7; m *= 10) width++;
    for (long run = 0; run < n; run++) {
        hsi_builder b = sb;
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

/* The closing quote of the string that opens at p (or its line's end): what a scan of a
 * config line steps over. */
static const char *string_end(const char *p)
{
    for (p++; *p && *p != '"'; p++)
        if (*p == '\\' && p[1]) p++;
    return p;
}

/* An unquoted quantity on line l ("depth = 40 mm;", "values = [3 mm, 4 mm]"): libconfig reads
 * the number and stops at the unit with a bare "syntax error". 1 with the quantity (and the
 * name it is given to, or "") found, outside strings. */
static int unquoted_unit(const char *l, char *quantity, size_t qlen, char *name, size_t nlen)
{
    char last_name[128] = "";
    for (const char *p = l; *p; p++) {
        if (*p == '"') {
            if (!*(p = string_end(p))) break;
            continue;
        }
        if (*p == '#' || (p[0] == '/' && (p[1] == '/' || p[1] == '*'))) break;
        if (isalpha((unsigned char)*p) && (p == l || !(isalnum((unsigned char)p[-1]) || p[-1] == '_'))) {
            size_t n = 0;
            while (isalnum((unsigned char)p[n]) || p[n] == '_' || p[n] == '-') n++;
            if (n < sizeof last_name) snprintf(last_name, sizeof last_name, "%.*s", (int)n, p);
            p += n - 1;
            continue;
        }
        if (!(*p == '=' || *p == ':' || *p == '[' || *p == '(' || *p == ',')) continue;
        const char *q = p + 1;
        while (*q == ' ' || *q == '\t') q++;
        const char *num = q;
        if (*q == '+' || *q == '-') q++;
        const char *digits = q;
        while (isdigit((unsigned char)*q) || *q == '.') q++;
        if (q == digits) continue;
        if ((*q == 'e' || *q == 'E') &&
            (isdigit((unsigned char)q[1]) || ((q[1] == '-' || q[1] == '+') && isdigit((unsigned char)q[2])))) {
            q += 2;
            while (isdigit((unsigned char)*q)) q++;
        }
        const char *num_end = q;
        while (*q == ' ' || *q == '\t') q++;
        /* 5L is libconfig's 64-bit integer, 0x1F its hexadecimal */
        if (!(isalpha((unsigned char)*q) || *q == '%') || ((*q == 'L') && !isalnum((unsigned char)q[1])) ||
            (*q == 'x' && num_end == digits + 1 && *digits == '0'))
            continue;
        const char *unit = q;
        while (*q && *q != ';' && *q != ',' && *q != ']' && *q != ')' && *q != '}' && *q != '#') q++;
        while (q > unit && (q[-1] == ' ' || q[-1] == '\t')) q--;
        snprintf(quantity, qlen, "%.*s %.*s", (int)(num_end - num), num, (int)(q - unit), unit);
        snprintf(name, nlen, "%s", *p == '=' || *p == ':' ? last_name : "");
        return 1;
    }
    return 0;
}

/* libconfig's message for a syntax error, with the key named where libconfig names none. */
static int syntax_error(hsi_reader *r)
{
    const char *file;
    unsigned line;
    hsi_expanded_where(&r->exp, (unsigned)config_error_line(&r->cfg), &file, &line);
    const char *text = config_error_text(&r->cfg);
    /* an unquoted unit after a quoted value in a list is a mismatched type to libconfig */
    if (text && (strcmp(text, "syntax error") == 0 || strcmp(text, "mismatched element type in array") == 0)) {
        char l[512], quantity[160], name[128];
        hsi_expanded_line(&r->exp, (unsigned)config_error_line(&r->cfg), l, sizeof l);
        if (unquoted_unit(l, quantity, sizeof quantity, name, sizeof name)) {
            if (name[0])
                return hs_error(r->msg, r->msglen, HS_EINVAL,
                                "%s:%u: syntax error: a value with a unit must be a quoted string: write %s = \"%s\";",
                                file, line, name, quantity);
            return hs_error(r->msg, r->msglen, HS_EINVAL,
                            "%s:%u: syntax error: a value with a unit must be a quoted string: write \"%s\"", file,
                            line, quantity);
        }
    }
    if (text && strcmp(text, "duplicate setting name") == 0) {
        /* the last name set on that line is the one given twice in its group */
        char l[512], name[128] = "";
        hsi_expanded_line(&r->exp, (unsigned)config_error_line(&r->cfg), l, sizeof l);
        for (const char *p = l; *p; p++) {
            if (*p == '"') {
                if (!*(p = string_end(p))) break;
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
static int read_output_file(hsi_reader *r, hs_study *st, const config_setting_t *defaults)
{
    const config_setting_t *out = config_setting_get_member(defaults, "output");
    const config_setting_t *f =
        out && config_setting_type(out) == CONFIG_TYPE_GROUP ? config_setting_get_member(out, "file") : NULL;
    if (f == NULL || config_setting_type(f) != CONFIG_TYPE_STRING) return HS_SUCCESS;
    const char *file = config_setting_get_string(f);
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    if (base[0] == '\0' || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return hsi_config_fail(r, f, "output.file = \"%s\" names no file (a results file's name, e.g. \"study.h5\")",
                               file);
    st->output_file = strdup(file);
    return st->output_file ? HS_SUCCESS : hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
}

static int load(hsi_reader *r, hs_study *st, table *t)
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
        for (int k = 0; k < 4; k++) ok |= strcmp(name, top[k]) == 0;
        hsi_suggest sg = hsi_suggest_begin(name, 2);
        hsi_suggest_offer_all(&sg, top, 4);
        const char *best = sg.best;
        if (!ok && best) return hsi_config_fail(r, s, "unknown top-level key '%s' (did you mean '%s'?)", name, best);
        if (!ok)
            return hsi_config_fail(
                r, s, "unknown top-level key '%s' (the file holds `defaults`, `runs`, `sweeps` and `maps`)", name);
    }
    hsi_builder *base = calloc(1, sizeof *base);
    if (base == NULL) return hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
    base->c = hs_case_default();
    int s = HS_SUCCESS;
    const config_setting_t *defaults = config_setting_get_member(root, "defaults");
    if (defaults) {
        base->origin = defaults;
        if (config_setting_type(defaults) != CONFIG_TYPE_GROUP)
            s = hsi_config_fail(r, defaults, "`defaults` must be a group { ... }");
        else
            s = hsi_config_layer(r, base, defaults, NULL, "defaults");
        if (!s) s = read_output_file(r, st, defaults);
    }
    const config_setting_t *runs = config_setting_get_member(root, "runs");
    const config_setting_t *sweeps = config_setting_get_member(root, "sweeps");
    if (!s && runs) s = read_runs(r, t, base, runs);
    if (!s && sweeps) {
        if (config_setting_type(sweeps) != CONFIG_TYPE_LIST)
            s = hsi_config_fail(r, sweeps, "'sweeps' must be a list of groups: sweeps = ( { ... } );");
        for (int i = 0; !s && i < config_setting_length(sweeps); i++)
            s = read_sweep(r, t, base, config_setting_get_elem(sweeps, (unsigned)i), i);
    }
    /* the maps' runs are made as they go (maps.c); the hsi_reader checks their corners */
    const config_setting_t *maps = config_setting_get_member(root, "maps");
    if (!s && maps) s = hsi_config_maps(r, st, base, maps, t->v, t->n);
    if (!s && !runs && !sweeps && !maps) {
        hsi_builder b = *base;
        b.origin = defaults;
        stem_name(r->path, b.c.name, sizeof b.c.name);
        s = add_case(r, t, &b, defaults);
    }
    if (!s && t->n == 0 && st->n_maps == 0)
        s = hsi_config_fail(r, runs ? runs : sweeps ? sweeps : maps, "the file describes no runs");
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
    hsi_reader r = {.path = path, .units = units, .msg = msg, .msglen = msglen};
    config_init(&r.cfg);
    table t = {0};
    int s = load(&r, st, &t);
    config_destroy(&r.cfg);
    hsi_expanded_free(&r.exp);
    free(r.warned);
    st->warnings = r.warnings;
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
