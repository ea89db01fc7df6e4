/* The config reader's framework: the reader with its error reporting (file:line, through the
 * @include line map), the keys of a section applied to a case being assembled layer by layer
 * with where each key was set last, and the refusal of a member blamed on that line. The
 * loader (config.c) and the maps' reader (config_maps.c) both build on it. */
#include "config_reader.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/study.h"
#include "study/suggest.h"

const char *const hsi_config_sections[] = {"shell", "water", "impact", "model", "solver", "output", NULL};
#define NSECTIONS (sizeof hsi_config_sections / sizeof hsi_config_sections[0] - 1)

/* The file and line a setting was written at (line 0: none): libconfig's line in the expanded
 * text, mapped back. */
static void where(const hsi_reader *r, const config_setting_t *s, const char **file, unsigned *line)
{
    const unsigned l = s ? config_setting_source_line(s) : 0;
    *file = r->path, *line = 0;
    if (l > 0) hsi_expanded_where(&r->exp, l, file, line);
}

/* text prefixed with "file:line: " (or "file: " where no line applies) into out. */
static void located(hsi_reader *r, const config_setting_t *s, const char *text, char *out, size_t len)
{
    const char *file;
    unsigned line;
    where(r, s, &file, &line);
    if (line > 0)
        snprintf(out, len, "%s:%u: %s", file, line, text);
    else
        snprintf(out, len, "%s: %s", file, text);
}

int hsi_config_fail(hsi_reader *r, const config_setting_t *s, const char *fmt, ...)
{
    char text[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (r->msg && r->msglen) located(r, s, text, r->msg, r->msglen);
    return HS_EINVAL;
}

/* Past this many, a warning more is one line more the user scrolls past. */
#define WARNINGS_MAX 20

static void append_warning(hsi_reader *r, const char *line)
{
    const size_t n = strlen(line);
    char *w = realloc(r->warnings, r->warnings_len + n + 2);
    if (w == NULL) return; /* a warning lost to a full memory is no error of the config */
    memcpy(w + r->warnings_len, line, n);
    w[r->warnings_len + n] = '\n';
    w[r->warnings_len + n + 1] = '\0';
    r->warnings = w;
    r->warnings_len += n + 1;
}

void hsi_config_warn(hsi_reader *r, const config_setting_t *s, const char *fmt, ...)
{
    for (size_t i = 0; i < r->n_warned; i++)
        if (r->warned[i] == s) return;
    if (r->n_warned == r->warned_cap) {
        const size_t cap = r->warned_cap ? 2 * r->warned_cap : 8;
        const config_setting_t **w = realloc(r->warned, cap * sizeof *w);
        if (w == NULL) return;
        r->warned = w, r->warned_cap = cap;
    }
    r->warned[r->n_warned++] = s;
    if (r->n_warned > WARNINGS_MAX + 1) return;
    if (r->n_warned == WARNINGS_MAX + 1) {
        append_warning(r, "(further warnings left out)");
        return;
    }
    char text[768], line_text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    located(r, s, text, line_text, sizeof line_text);
    append_warning(r, line_text);
}

/* A bare number for a length or a time is read in SI, which is rarely what was meant (a
 * thickness of 5 is 5 m, not 5 mm; an end time of 20 is 20 s): accepted, with a warning. Where
 * the SI value is the natural one to write (an angle in radians, E in Pa, a density, a speed in
 * m/s) there is none, nor for zero, which is the same in every unit. */
static void warn_bare(hsi_reader *r, const hsi_key *k, const config_setting_t *s, double v)
{
    if (v == 0.0) return;
    static const struct {
        const char *si, *meant;
    } likely[] = {{"m", "mm"}, {"s", "ms"}};
    const char *meant = NULL;
    for (size_t i = 0; i < sizeof likely / sizeof likely[0]; i++)
        if (strcmp(k->unit, likely[i].si) == 0) meant = likely[i].meant;
    if (meant)
        hsi_config_warn(r, s,
                        "%s = %g is a bare number: read as %g %s (SI); write \"%g %s\" if %s was meant, or "
                        "\"%g %s\" to say so",
                        k->path, v, v, k->unit, v, meant, meant, v, k->unit);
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

const char *hsi_config_type_name(const config_setting_t *s)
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
static int check_value(hsi_reader *r, const config_setting_t *s, const hsi_key *k, double v)
{
    char m[384];
    if (k->field != NULL) {
        if (isfinite(v)) return HS_SUCCESS;
        return hsi_config_fail(r, s, "%s = %g is not a finite number", k->path, v);
    }
    if (hs_check_range(v, k->lo, k->hi, k->lo_open, k->hi_open, k->path, k->unit, NULL, m, sizeof m))
        return hsi_config_fail(r, s, "%s", m);
    return HS_SUCCESS;
}

/* A real in the key's SI unit: a bare number is SI, a string carries its unit. */
int hsi_config_real(hsi_reader *r, const hsi_key *k, const config_setting_t *s, double *v)
{
    if (is_number(s)) {
        *v = config_setting_get_float(s);
        if (config_setting_type(s) != CONFIG_TYPE_FLOAT) *v = (double)config_setting_get_int64(s);
        warn_bare(r, k, s, *v);
    } else if (config_setting_type(s) == CONFIG_TYPE_STRING) {
        char m[384];
        if (hs_units_parse(r->units, config_setting_get_string(s), k->unit, v, m, sizeof m))
            return hsi_config_fail(r, s, "%s: %s", k->path, m);
    } else {
        return hsi_config_fail(r, s, "%s must be a number or a string with a unit (e.g. \"5.1 mm\"), not %s", k->path,
                               hsi_config_type_name(s));
    }
    return check_value(r, s, k, *v);
}

/* Records where key k was set: the line a refusal of its member will name. */
void hsi_config_note_set(hsi_reader *r, hsi_builder *b, const hsi_key *k, const config_setting_t *at)
{
    const int i = key_index(k);
    unsigned line;
    where(r, at, &b->file[i], &line);
    b->line[i] = (int)line;
    b->seq[i] = ++b->applied;
}

static int apply_string(hsi_reader *r, hsi_builder *b, const hsi_key *k, const config_setting_t *s)
{
    const char *v = config_setting_get_string(s);
    if (strcmp(k->path, "shell.material") == 0) {
        if (hs_material_find(v) == NULL) {
            char list[256] = "";
            for (size_t i = 0; i < hs_material_count(); i++) {
                strcat(list, i ? ", " : "");
                strncat(list, hs_material_get(i)->name, sizeof list - strlen(list) - 3);
            }
            return hsi_config_fail(r, s, "unknown material \"%s\" (known: %s)", v, list);
        }
        snprintf(b->c.material, sizeof b->c.material, "%s", v);
    }
    /* output.file is read once for the batch (hs_study_load) */
    return HS_SUCCESS;
}

int hsi_config_value(hsi_reader *r, hsi_builder *b, const hsi_key *k, const config_setting_t *s)
{
    const int t = config_setting_type(s);
    switch (k->type) {
    case HSI_KEY_REAL: {
        double v;
        if (hsi_config_real(r, k, s, &v)) return HS_EINVAL;
        hsi_key_set_real(k, &b->c, v);
        break;
    }
    case HSI_KEY_INT: {
        if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64)
            return hsi_config_fail(r, s, "%s must be an integer, not %s", k->path, hsi_config_type_name(s));
        const long long v = config_setting_get_int64(s);
        if (check_value(r, s, k, (double)v)) return HS_EINVAL;
        if (hsi_key_set_int(k, &b->c, v))
            return hsi_config_fail(r, s, "%s = %lld is out of range: too large", k->path, v);
        break;
    }
    case HSI_KEY_ENUM: {
        if (t != CONFIG_TYPE_STRING)
            return hsi_config_fail(r, s, "%s must be a string, not %s", k->path, hsi_config_type_name(s));
        const char *v = config_setting_get_string(s);
        const int found = hs_names_find(k->names, v);
        if (found < 0) {
            char list[256];
            return hsi_config_fail(r, s, "%s: unknown value \"%s\" (one of: %s)", k->path, v,
                                   hs_names_join(k->names, list, sizeof list));
        }
        hsi_key_set_int(k, &b->c, found);
        break;
    }
    case HSI_KEY_BOOL:
        if (t != CONFIG_TYPE_BOOL)
            return hsi_config_fail(r, s, "%s must be true or false, not %s", k->path, hsi_config_type_name(s));
        hsi_key_set_int(k, &b->c, config_setting_get_bool(s) ? 1 : 0);
        break;
    case HSI_KEY_STRING:
        if (t != CONFIG_TYPE_STRING)
            return hsi_config_fail(r, s, "%s must be a string, not %s", k->path, hsi_config_type_name(s));
        if (apply_string(r, b, k, s)) return HS_EINVAL;
        break;
    case HSI_KEY_REAL_LIST: {
        double v[HS_SNAPSHOTS_MAX > HS_PROBES_MAX ? HS_SNAPSHOTS_MAX : HS_PROBES_MAX];
        int n = 0;
        if (t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST) {
            n = config_setting_length(s);
            if (n > k->list_max) return hsi_config_fail(r, s, "%s has %d values; at most %d", k->path, n, k->list_max);
            for (int i = 0; i < n; i++)
                if (hsi_config_real(r, k, config_setting_get_elem(s, (unsigned)i), &v[i])) return HS_EINVAL;
        } else {
            n = 1;
            if (hsi_config_real(r, k, s, &v[0])) return HS_EINVAL;
        }
        if (strcmp(k->path, "output.snapshot_times") == 0)
            for (int i = 1; i < n; i++)
                if (!(v[i] > v[i - 1]))
                    return hsi_config_fail(r, s, "%s must be strictly ascending (value %d: %g s after %g s)", k->path,
                                           i + 1, v[i], v[i - 1]);
        k->set_list(&b->c, v, n);
        break;
    }
    }
    hsi_config_note_set(r, b, k, s);
    return HS_SUCCESS;
}

int hsi_config_unknown_key(hsi_reader *r, const config_setting_t *s, const char *path)
{
    const char *near = hs_config_suggest(path);
    if (near) return hsi_config_fail(r, s, "unknown key '%s' (did you mean '%s'?)", path, near);
    return hsi_config_fail(r, s, "unknown key '%s' (docs/config.md lists the keys)", path);
}

static int apply_section(hsi_reader *r, hsi_builder *b, const config_setting_t *g, const char *section, int is_defaults)
{
    const int n = config_setting_length(g);
    for (int i = 0; i < n; i++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)i);
        char path[128];
        snprintf(path, sizeof path, "%s.%s", section, config_setting_name(s));
        const hsi_key *k = hsi_key_find(path);
        if (k == NULL) return hsi_config_unknown_key(r, s, path);
        if (k->batch_only && !is_defaults)
            return hsi_config_fail(r, s, "%s applies to the whole batch: set it in `defaults` (or use -o)", path);
        if (config_setting_type(s) == CONFIG_TYPE_GROUP)
            return hsi_config_fail(r, s, "%s is a group; expected a value", path);
        if (hsi_config_value(r, b, k, s)) return HS_EINVAL;
    }
    static const char *const pairs[][2] = {{"time_step", "time_step_nd"}, {"end_time", "end_time_nd"}};
    for (size_t p = 0; p < 2; p++) {
        const config_setting_t *x = config_setting_get_member(g, pairs[p][0]);
        const config_setting_t *y = config_setting_get_member(g, pairs[p][1]);
        if (x && y)
            return hsi_config_fail(r, y, "%s.%s and %s.%s both given; set one", section, pairs[p][0], section,
                                   pairs[p][1]);
    }
    return HS_SUCCESS;
}

static int is_section(const char *name)
{
    for (size_t i = 0; i < NSECTIONS; i++)
        if (strcmp(name, hsi_config_sections[i]) == 0) return 1;
    return 0;
}

/* A group of sections (`defaults`, a run, a sweep), whose other allowed members are `extra`. */
int hsi_config_layer(hsi_reader *r, hsi_builder *b, const config_setting_t *g, const char *const *extra,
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
                return hsi_config_fail(r, s, "'%s' must be a group ({ ... }), not %s", name, hsi_config_type_name(s));
            if (apply_section(r, b, s, name, extra == NULL)) return HS_EINVAL;
            continue;
        }
        /* a key written without its section ("thickness = ...") or a misspelt section */
        size_t nk;
        const hsi_key *keys = hsi_keys(&nk);
        for (size_t k = 0; k < nk; k++) {
            const char *dot = strchr(keys[k].path, '.');
            if (strcmp(dot + 1, name) == 0)
                return hsi_config_fail(r, s, "unknown key '%s' in %s (did you mean '%s'?)", name, what, keys[k].path);
        }
        hsi_suggest sg = hsi_suggest_begin(name, 2);
        hsi_suggest_offer_all(&sg, hsi_config_sections, SIZE_MAX);
        if (extra) hsi_suggest_offer_all(&sg, extra, SIZE_MAX);
        const char *best = sg.best;
        if (best) return hsi_config_fail(r, s, "unknown key '%s' in %s (did you mean '%s'?)", name, what, best);
        return hsi_config_fail(r, s, "unknown key '%s' in %s", name, what);
    }
    return HS_SUCCESS;
}

/* A refusal by the check of member `field`, reported where the key that set it last was set
 * (or where the run is defined, when the value is a default or no key names the member). */
static int member_fail(hsi_reader *r, const hsi_builder *b, const char *field, const char *text)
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
    return hsi_config_fail(r, b->origin, "run '%s': %s", b->c.name, text);
}

/* The material's constants where no key set them, then every check of the owners (through
 * hs_case_setup), so that `check` refuses what a run would refuse. */
int hsi_config_finish(hsi_reader *r, hsi_builder *b, hs_case *out)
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

int hsi_config_valid_name(const char *s)
{
    if (s[0] == '\0' || s[0] == '.' || strlen(s) >= HS_NAME_MAX) return 0;
    for (const char *p = s; *p; p++)
        if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-' && *p != '.') return 0;
    return 1;
}

hsi_builder *hsi_builder_clone(hsi_reader *r, const hsi_builder *b, const config_setting_t *origin)
{
    hsi_builder *c = malloc(sizeof *c);
    if (c == NULL) {
        hs_error(r->msg, r->msglen, HS_ENOMEM, "out of memory");
        return NULL;
    }
    *c = *b;
    if (origin) c->origin = origin;
    return c;
}

hs_case *hsi_builder_case(hsi_builder *b) { return &b->c; }

void hsi_config_set(hsi_reader *r, hsi_builder *b, const hsi_key *k, double v, const config_setting_t *where)
{
    if (k->type == HSI_KEY_REAL)
        hsi_key_set_real(k, &b->c, v);
    else
        hsi_key_set_int(k, &b->c, (long long)llround(v));
    hsi_config_note_set(r, b, k, where);
}

void hsi_config_fill_material(hsi_builder *b)
{
    hs_case *c = &b->c;
    const hs_material *mat = hs_material_find(c->material);
    if (!b->line[key_index(hsi_key_find("shell.youngs_modulus"))]) c->params.youngs_modulus = mat->youngs_modulus;
    if (!b->line[key_index(hsi_key_find("shell.poisson_ratio"))]) c->params.poisson_ratio = mat->poisson_ratio;
    if (!b->line[key_index(hsi_key_find("shell.density"))]) c->params.shell_density = mat->density;
}

int hsi_config_spacing(hsi_reader *r, const config_setting_t *g, double from, double to,
                       const config_setting_t *from_at, int *log)
{
    const config_setting_t *sp = config_setting_get_member(g, "spacing");
    if (sp == NULL) return HS_SUCCESS;
    if (config_setting_type(sp) != CONFIG_TYPE_STRING)
        return hsi_config_fail(r, sp, "`spacing` is \"linear\" or \"log\", not %s", hsi_config_type_name(sp));
    const char *spacing = config_setting_get_string(sp);
    if (strcmp(spacing, "log") == 0)
        *log = 1;
    else if (strcmp(spacing, "linear") != 0)
        return hsi_config_fail(r, sp, "`spacing` is \"linear\" or \"log\"");
    if (*log && !(from > 0.0 && to > 0.0))
        return hsi_config_fail(r, from_at, "a log range needs positive `from` and `to`");
    return HS_SUCCESS;
}
