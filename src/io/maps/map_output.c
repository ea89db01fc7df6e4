/* The results file's side of the maps (layout in docs/output.md, "/maps"): what a map reads of
 * its runs, the /maps/<name>/ group it writes when it ends, and reading that group back
 * (hydroshell info). */
#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/validity.h"
#include "maps_impl.h"
#include "store/h5util.h"
#include "store/store.h"
#include "study/config_keys.h"

/* ---- the runs' outcomes ---- */

/* Column `col` of the series `name` (1-D: col 0), malloc'd into *out; its length, 0 if absent. */
static size_t column(hid_t series, const char *name, hsize_t col, double **out)
{
    *out = NULL;
    if (H5Lexists(series, name, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(series, name, H5P_DEFAULT);
    if (d < 0) return 0;
    hid_t sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 1};
    const int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
    size_t n = 0;
    if ((rank == 1 || rank == 2) && H5Sget_simple_extent_dims(sp, dims, NULL) >= 0 && col < (rank == 2 ? dims[1] : 1) &&
        dims[0] > 0 && dims[0] < ((hsize_t)1 << 28)) {
        double *v = malloc(dims[0] * sizeof *v);
        const hsize_t off[2] = {0, col}, cnt[2] = {dims[0], 1};
        hid_t ms = H5Screate_simple(1, dims, NULL);
        const int bad = v == NULL || ms < 0 || H5Sselect_hyperslab(sp, H5S_SELECT_SET, off, NULL, cnt, NULL) < 0 ||
                        H5Dread(d, H5T_NATIVE_DOUBLE, ms, sp, H5P_DEFAULT, v) < 0;
        if (ms >= 0) H5Sclose(ms);
        if (bad)
            free(v);
        else
            *out = v, n = dims[0];
    }
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
    return n;
}

/* The margin, the ovalisation and the validity hints from the run's peaks group (1; 0 if it has none, as a file
 * written before it). */
static int read_peaks(hid_t run, hsi_map_outcome *o)
{
    if (H5Lexists(run, "peaks", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(run, "peaks", H5P_DEFAULT);
    if (g < 0) return 0;
    o->margin = hsi_h5_scalar(g, "wetting_margin");
    H5Gclose(g);
    const hs_validity v = hsi_run_validity(run, (double)NAN);
    o->ovalisation = v.ovalisation;
    o->hints = hs_validity_hints(&v, &o->judged);
    return 1;
}

static void read_series(hid_t run, hsi_map_outcome *o)
{
    hid_t p = H5Lexists(run, "parameters", H5P_DEFAULT) > 0 ? H5Gopen2(run, "parameters", H5P_DEFAULT) : -1;
    const double R = p >= 0 ? hsi_h5_scalar(p, "radius") : (double)NAN,
                 V = p >= 0 ? hsi_h5_scalar(p, "velocity") : (double)NAN;
    const double h = p >= 0 ? hsi_h5_scalar(p, "depth") : (double)NAN;
    if (p >= 0) H5Gclose(p);
    o->penetration = hsi_h5_scalar(run, "max_penetration") / h;
    if (read_peaks(run, o)) return;
    if (H5Lexists(run, "series", H5P_DEFAULT) <= 0) return;
    hid_t s = H5Gopen2(run, "series", H5P_DEFAULT);
    if (s < 0) return;
    double *c = NULL, *cd = NULL, *a2 = NULL;
    const size_t n = column(s, "contact_half_width", 0, &c), nd = column(s, "wetting_speed", 0, &cd);
    if (n > 0 && n == nd && R > 0.0 && V > 0.0) {
        double m = HUGE_VAL;
        for (size_t i = 0; i < n; i++) m = fmin(m, c[i] * cd[i] / (3.0 * R * V));
        o->margin = m;
    }
    const size_t na = column(s, "modal_a", 2, &a2);
    if (na > 0 && R > 0.0) {
        double m = 0.0;
        for (size_t i = 0; i < na; i++) m = fmax(m, fabs(a2[i]));
        o->ovalisation = m / R;
    }
    free(c), free(cd), free(a2);
    H5Gclose(s);
}

int hsi_map_read_outcomes(const char *path, size_t n, const char *const *names, hsi_map_outcome *out, char *msg,
                          size_t msglen)
{
    errno = 0;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t runs = f < 0 ? -1 : H5Gopen2(f, "runs", H5P_DEFAULT);
    if (runs < 0) {
        if (f >= 0) H5Fclose(f);
        return hsi_h5_fail(msg, msglen, "cannot read the map's runs", path);
    }
    int s = HS_SUCCESS;
    for (size_t i = 0; !s && i < n; i++) {
        hsi_map_outcome *o = &out[i];
        *o = (hsi_map_outcome){.status = HS_RUN_STATUS_COUNT,
                               .regime = HS_REGIME_FAILED,
                               .end_time = (double)NAN,
                               .penetration = (double)NAN,
                               .margin = (double)NAN,
                               .ovalisation = (double)NAN};
        hid_t g = H5Lexists(runs, names[i], H5P_DEFAULT) > 0 ? H5Gopen2(runs, names[i], H5P_DEFAULT) : -1;
        if (g < 0) {
            s = hs_error(msg, msglen, HS_EINVAL, "%s: the map's run %s is missing", path, names[i]);
            break;
        }
        char text[64];
        if (!hsi_h5_read_attr_str(g, "status", text, sizeof text)) hs_run_status_parse(text, &o->status);
        if (!hsi_h5_read_attr_str(g, "regime", text, sizeof text) && hs_regime_parse(text, &o->regime))
            o->regime = HS_REGIME_FAILED;
        hsi_h5_read_attr_double(g, "end_time", &o->end_time);
        if (o->status != HS_RUN_COMPLETED)
            o->regime = HS_REGIME_FAILED;
        else
            read_series(g, o);
        H5Gclose(g);
    }
    H5Gclose(runs);
    H5Fclose(f);
    return s;
}

/* ---- writing /maps/<name>/ ---- */

/* A 1-D dataset of n values of type t (strings: char* pointers) with units. */
static int vec(hid_t g, const char *name, hid_t t, size_t n, const void *v, const char *units)
{
    const hsize_t dims[1] = {n};
    return hsi_h5_ds_write(g, name, t, 1, dims, n ? v : NULL, units);
}

/* A key's values as the variable of its name in the file (hsi_key_name), with the key and its
 * label, of shape dims (rank 1 or 2). */
static int key_var(hid_t g, const hs_map_axis *a, int rank, const hsize_t *dims, const double *x)
{
    char name[HS_NAME_MAX];
    hsi_key_name(a->key, name, sizeof name);
    int s = hsi_h5_ds_write(g, name, H5T_NATIVE_DOUBLE, rank, dims, dims[0] ? x : NULL, a->unit);
    hid_t d = s ? -1 : H5Dopen2(g, name, H5P_DEFAULT);
    if (!s)
        s = d < 0 || hsi_h5_attr_str(d, "config_key", a->key) || hsi_h5_attr_str(d, "long_name", hsi_key_label(a->key));
    if (d >= 0) H5Dclose(d);
    return s;
}

/* The axes' names and units as two string datasets. */
static int write_axes(hid_t g, const char *name, const char *units_name, const hs_map_axis *a, int n)
{
    const char *keys[HS_MAP_AXES_MAX], *units[HS_MAP_AXES_MAX];
    for (int i = 0; i < n; i++) keys[i] = a[i].key, units[i] = a[i].unit;
    /* the names are the coordinate of their own dimension, which the units share */
    return hsi_h5_write_names(g, name, keys, (size_t)n) || hsi_h5_write_names(g, units_name, units, (size_t)n) ||
           hsi_h5_make_scale(g, name) || hsi_h5_attach(g, units_name, name, 0);
}

/* The key and unit of coordinate column i: a map or threshold axis, then an over axis. */
static const hs_map_axis *column_axis(const hs_map_spec *m, int i)
{
    return i < m->n_axes ? &m->axes[i] : &m->over[i - m->n_axes];
}

static int write_points(hid_t g, const hsi_map_report *rep)
{
    const hs_map_spec *m = rep->m;
    const size_t n = rep->n_rec;
    hid_t p = H5Gcreate2(g, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (p < 0) return -1;
    double *x = calloc(n + 1, sizeof *x);
    long *l = calloc(n + 1, sizeof *l);
    const char **str = calloc(n + 1, sizeof *str);
    int s = !x || !l || !str;
    for (int i = 0; !s && i < m->n_axes + m->n_over; i++) {
        for (size_t k = 0; k < n; k++) x[k] = rep->rec[k].x[i];
        const hsize_t dims[1] = {n};
        s = key_var(p, column_axis(m, i), 1, dims, x);
    }
    for (size_t k = 0; !s && k < n; k++) str[k] = rep->rec[k].run;
    if (!s) s = hsi_h5_write_names(p, "run", str, n);
    for (size_t k = 0; !s && k < n; k++) str[k] = hs_regime_name(rep->rec[k].out.regime);
    if (!s) s = hsi_h5_write_names(p, "regime", str, n);
    for (size_t k = 0; !s && k < n; k++) l[k] = rep->rec[k].level;
    if (!s) s = vec(p, m->kind == HS_MAP_THRESHOLD ? "step" : "level", H5T_NATIVE_LONG, n, l, "1");
    if (!s && m->kind == HS_MAP_THRESHOLD) {
        for (size_t k = 0; k < n; k++) l[k] = rep->rec[k].line;
        s = vec(p, "line", H5T_NATIVE_LONG, n, l, "1");
    }
    /* the validity hints by name (hs_hint_names), as /study and info give them */
    char *hints = calloc(n + 1, 64);
    s = s || hints == NULL;
    for (size_t k = 0; !s && k < n; k++) {
        hs_hint_names(rep->rec[k].out.hints, hints + 64 * k, 64);
        str[k] = hints + 64 * k;
    }
    if (!s) s = hsi_h5_write_names(p, "hints", str, n);
    free(hints);
    static const char *const dnames[] = {"end_time", "penetration", "margin", "ovalisation"};
    static const char *const dunits[] = {"s", "1", "1", "1"};
    for (int j = 0; !s && j < 4; j++) {
        for (size_t k = 0; k < n; k++) {
            const hsi_map_outcome *o = &rep->rec[k].out;
            x[k] = j == 0 ? o->end_time : j == 1 ? o->penetration : j == 2 ? o->margin : o->ovalisation;
        }
        s = vec(p, dnames[j], H5T_NATIVE_DOUBLE, n, x, dunits[j]);
    }
    if (!s) s = hsi_h5_index_scale(p, "point", n) || hsi_h5_attach_all(p, "point", 0);
    free(x), free(l), free(str);
    H5Gclose(p);
    return s;
}

static int write_thresholds(hid_t g, const hsi_map_report *rep)
{
    const hs_map_spec *m = rep->m;
    const size_t n = hs_map_lines(m);
    hid_t t = H5Gcreate2(g, "thresholds", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (t < 0) return -1;
    double *x = calloc(n + 1, sizeof *x);
    long *l = calloc(n + 1, sizeof *l);
    const char **str = calloc(n + 1, sizeof *str);
    int s = !x || !l || !str;
    for (int i = 0; !s && i < m->n_over; i++) {
        for (size_t k = 0; k < n; k++) {
            size_t rest = k;
            for (int j = m->n_over - 1; j >= 0; j--) {
                if (j == i) x[k] = hs_map_axis_value(&m->over[i], (int)(rest % (size_t)m->over[j].n));
                rest /= (size_t)m->over[j].n;
            }
        }
        const hsize_t dims[1] = {n};
        s = key_var(t, &m->over[i], 1, dims, x);
    }
    /* lower and upper: the bracket's ends by value (the search runs from `from` to `to`) */
    for (int end = 0; !s && end < 2; end++) {
        for (size_t k = 0; k < n; k++) {
            const hsi_map_line *ln = &rep->lines[k];
            const int bracketed = ln->line.status != HS_SEARCH_NOT_BRACKETED && ln->lo_rec >= 0 && ln->hi_rec >= 0;
            const double a = bracketed ? rep->rec[ln->lo_rec].x[0] : (double)NAN;
            const double b = bracketed ? rep->rec[ln->hi_rec].x[0] : (double)NAN;
            x[k] = end == 0 ? fmin(a, b) : fmax(a, b);
            if (!bracketed) x[k] = (double)NAN;
        }
        s = vec(t, end == 0 ? "lower" : "upper", H5T_NATIVE_DOUBLE, n, x, m->axes[0].unit);
    }
    static const char *const none = "";
    for (int j = 0; !s && j < 4; j++) {
        for (size_t k = 0; k < n; k++) {
            const hsi_map_line *ln = &rep->lines[k];
            const int bracketed = ln->line.status != HS_SEARCH_NOT_BRACKETED && ln->lo_rec >= 0 && ln->hi_rec >= 0;
            /* the run at the lower end by value */
            long lo = ln->lo_rec, hi = ln->hi_rec;
            if (bracketed && rep->rec[lo].x[0] > rep->rec[hi].x[0]) lo = ln->hi_rec, hi = ln->lo_rec;
            const long r = j % 2 == 0 ? lo : hi;
            str[k] = !bracketed ? none : j < 2 ? rep->rec[r].run : hs_regime_name(rep->rec[r].out.regime);
        }
        static const char *const names[] = {"lower_run", "upper_run", "lower_regime", "upper_regime"};
        s = hsi_h5_write_names(t, names[j], str, n);
    }
    for (size_t k = 0; !s && k < n; k++) str[k] = hs_search_status_name(rep->lines[k].line.status);
    if (!s) s = hsi_h5_write_names(t, "status", str, n);
    for (size_t k = 0; !s && k < n; k++) l[k] = rep->lines[k].line.steps;
    if (!s) s = vec(t, "runs", H5T_NATIVE_LONG, n, l, "1");
    if (!s) s = hsi_h5_index_scale(t, "line", n) || hsi_h5_attach_all(t, "line", 0);
    free(x), free(l), free(str);
    H5Gclose(t);
    return s;
}

static int write_cells(hid_t g, const hsi_map_report *rep)
{
    const hs_map_spec *m = rep->m;
    const hs_map_result *r = rep->result;
    hid_t c = H5Gcreate2(g, "cells", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (c < 0) return -1;
    const size_t n = r->n_cells;
    double *x = calloc(2 * n + 2, sizeof *x);
    int s = x == NULL;
    for (int i = 0; !s && i < m->n_axes + m->n_over; i++) {
        for (size_t k = 0; k < n; k++) {
            x[2 * k] = hs_map_coordinate(m, i, r->cells[k].lo[i]);
            x[2 * k + 1] = hs_map_coordinate(m, i, r->cells[k].hi[i]);
        }
        const hsize_t dims[2] = {n, 2};
        s = key_var(c, column_axis(m, i), 2, dims, x);
    }
    static const char *const bounds[] = {"lower", "upper"};
    if (!s)
        s = hsi_h5_index_scale(c, "cell", n) || hsi_h5_write_names(c, "bound", bounds, 2) ||
            hsi_h5_make_scale(c, "bound") || hsi_h5_attach_all(c, "cell", 0) || hsi_h5_attach_all(c, "bound", 1);
    free(x);
    H5Gclose(c);
    return s;
}

static int write_group(hid_t file, const hsi_map_report *rep)
{
    const hs_map_spec *m = rep->m;
    hid_t maps = H5Lexists(file, "maps", H5P_DEFAULT) > 0
                     ? H5Gopen2(file, "maps", H5P_DEFAULT)
                     : H5Gcreate2(file, "maps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (maps < 0) return -1;
    int s = H5Lexists(maps, m->name, H5P_DEFAULT) > 0 && H5Ldelete(maps, m->name, H5P_DEFAULT) < 0;
    hid_t g = s ? -1 : H5Gcreate2(maps, m->name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    s = g < 0;
    char regimes[256];
    hs_map_regimes_text(m->regimes, regimes, sizeof regimes);
    const double uniform =
        m->kind == HS_MAP_THRESHOLD
            ? (double)hs_map_lines(m) * (ceil(fabs(m->axes[0].to - m->axes[0].from) / m->tolerance - 1e-9) + 1.0)
            : rep->result->uniform;
    if (!s)
        s = hsi_h5_attr_str(g, "kind", hs_map_kind_name(m->kind)) ||
            hsi_h5_attr_str(g, "method", m->kind == HS_MAP_THRESHOLD ? hs_search_method_name(m->method) : "adaptive") ||
            hsi_h5_attr_str(g, "status", rep->status) || hsi_h5_attr_str(g, "regimes", regimes) ||
            hsi_h5_ds_long(g, "runs", (long)rep->n_rec, "1") || hsi_h5_ds_long(g, "max_runs", m->max_runs, "1") ||
            hsi_h5_ds_double(g, "uniform_runs", uniform, "1") ||
            write_axes(g, "axes", "axis_units", m->axes, m->n_axes) ||
            write_axes(g, "over", "over_units", m->over, m->n_over) || write_points(g, rep);
    if (!s && m->kind == HS_MAP_THRESHOLD)
        s = hsi_h5_ds_double(g, "tolerance", m->tolerance, m->axes[0].unit) || write_thresholds(g, rep);
    if (!s && m->kind == HS_MAP_ADAPTIVE)
        s = hsi_h5_ds_long(g, "levels_done", rep->result->levels_done, "1") ||
            hsi_h5_ds_long(g, "next_level_runs", rep->next_level_runs, "1") ||
            hsi_h5_ds_long(g, "finest_level", rep->result->finest, "1") || write_cells(g, rep);
    if (g >= 0) H5Gclose(g);
    H5Gclose(maps);
    return s;
}

/* What /maps/<name>/ may add to the file, reserved before it is written (hsi_h5_reserve): per
 * point its coordinates and outcomes (doubles) and its run name and regime (strings), per
 * boundary cell both corners of every axis, and room for the group's own metadata. */
static unsigned long long map_bytes(const hsi_map_report *rep)
{
    const unsigned long long axes = (unsigned long long)(rep->m->n_axes + rep->m->n_over);
    const unsigned long long cells = rep->result ? rep->result->n_cells : 0;
    const unsigned long long lines = rep->lines ? hs_map_lines(rep->m) : 0;
    return rep->n_rec * (8 * (axes + 8) + 2 * HS_NAME_MAX) + cells * 16 * axes + lines * (8 * (axes + 4) + 4 * 64) +
           ((unsigned long long)128 << 10);
}

int hsi_map_write(const char *partial, const hsi_map_report *rep, char *msg, size_t msglen)
{
    hid_t f = hsi_h5_open(partial, 1, msg, msglen);
    if (f < 0) return HS_EINVAL;
    errno = 0;
    /* a full disk must stop the write before HDF5 starts it (h5util.h) */
    if (hsi_h5_reserve(f, map_bytes(rep))) {
        const int s = hsi_h5_fail(msg, msglen, "cannot write the map", partial);
        H5Fclose(f);
        return s;
    }
    const int bad = write_group(f, rep) || H5Fflush(f, H5F_SCOPE_GLOBAL) < 0;
    int s = bad ? hsi_h5_fail(msg, msglen, "cannot write the map", partial) : HS_SUCCESS;
    if (!bad) hsi_h5_release(f);
    if (H5Fclose(f) < 0 && !s) s = hsi_h5_fail(msg, msglen, "cannot finish the map", partial);
    return s;
}

/* ---- reading /maps (hydroshell info) ---- */

static int read_axes(hid_t g, const char *name, const char *units_name, char (*keys)[HS_MAP_KEY_MAX], char (*units)[16],
                     int *n)
{
    size_t nk = 0, nu = 0;
    char **k = hsi_h5_read_names(g, name, &nk), **u = hsi_h5_read_names(g, units_name, &nu);
    const int s = k == NULL || u == NULL || nk != nu || nk > HS_MAP_AXES_MAX;
    for (size_t i = 0; !s && i < nk; i++) {
        snprintf(keys[i], HS_MAP_KEY_MAX, "%s", k[i]);
        snprintf(units[i], 16, "%s", u[i]);
    }
    *n = s ? 0 : (int)nk;
    hsi_h5_free_names(k, nk);
    hsi_h5_free_names(u, nu);
    return s;
}

/* A 1-D numeric dataset of exactly n values into v (doubles). */
static int read_vec(hid_t g, const char *name, size_t n, double *v)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t sp = H5Dget_space(d);
    const int s = sp < 0 || H5Sget_simple_extent_npoints(sp) != (hssize_t)n ||
                  (n > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0);
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
    return s ? -1 : 0;
}

/* The strings of a dataset of exactly n into out (len each). */
static int read_strs(hid_t g, const char *name, size_t n, char *out, size_t len)
{
    size_t m = 0;
    char **v = hsi_h5_read_names(g, name, &m);
    const int s = v == NULL || m != n;
    for (size_t i = 0; !s && i < n; i++) snprintf(out + i * len, len, "%s", v[i]);
    hsi_h5_free_names(v, m);
    return s ? -1 : 0;
}

static int read_thresholds(hid_t g, hs_map_info *mi)
{
    hid_t t = H5Lexists(g, "thresholds", H5P_DEFAULT) > 0 ? H5Gopen2(g, "thresholds", H5P_DEFAULT) : -1;
    if (t < 0) return -1;
    hid_t d = H5Lexists(t, "lower", H5P_DEFAULT) > 0 ? H5Dopen2(t, "lower", H5P_DEFAULT) : -1;
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    const hssize_t n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    int s = n < 0 || n > (1 << 24);
    const size_t nn = s ? 0 : (size_t)n;
    double *x = s ? NULL : calloc(nn + 1, sizeof *x);
    char *str = s ? NULL : calloc(nn + 1, 64);
    mi->thresholds = s ? NULL : calloc(nn + 1, sizeof *mi->thresholds);
    s = s || !x || !str || !mi->thresholds;
    if (!s) mi->n_thresholds = nn;
    for (int i = 0; !s && i < mi->n_over; i++) {
        /* by the key's variable name; by the key itself in a file from before them */
        char name[HS_NAME_MAX];
        hsi_key_name(mi->over[i], name, sizeof name);
        s = read_vec(t, name, nn, x) && read_vec(t, mi->over[i], nn, x);
        for (size_t k = 0; !s && k < nn; k++) mi->thresholds[k].over[i] = x[k];
    }
    for (int j = 0; !s && j < 2; j++) {
        s = read_vec(t, j ? "upper" : "lower", nn, x);
        for (size_t k = 0; !s && k < nn; k++) *(j ? &mi->thresholds[k].upper : &mi->thresholds[k].lower) = x[k];
    }
    if (!s) s = read_vec(t, "runs", nn, x);
    for (size_t k = 0; !s && k < nn; k++) mi->thresholds[k].runs = (int)x[k];
    static const char *const names[] = {"lower_run", "upper_run", "lower_regime", "upper_regime", "status"};
    for (int j = 0; !s && j < 5; j++) {
        s = read_strs(t, names[j], nn, str, 64);
        for (size_t k = 0; !s && k < nn; k++) {
            hs_map_threshold *th = &mi->thresholds[k];
            const char *v = str + k * 64;
            if (j == 0)
                snprintf(th->lower_run, sizeof th->lower_run, "%s", v);
            else if (j == 1)
                snprintf(th->upper_run, sizeof th->upper_run, "%s", v);
            else if (j == 2)
                snprintf(th->lower_regime, sizeof th->lower_regime, "%s", v);
            else if (j == 3)
                snprintf(th->upper_regime, sizeof th->upper_regime, "%s", v);
            else if (hs_search_status_parse(v, &th->status))
                s = -1;
        }
    }
    free(x), free(str);
    H5Gclose(t);
    return s;
}

static int read_map(hid_t maps, const char *name, hs_map_info *mi)
{
    hid_t g = H5Gopen2(maps, name, H5P_DEFAULT);
    if (g < 0) return -1;
    snprintf(mi->name, sizeof mi->name, "%s", name);
    char kind[32];
    int s = hsi_h5_read_attr_str(g, "kind", kind, sizeof kind) || hs_map_kind_parse(kind, &mi->kind) ||
            hsi_h5_read_attr_str(g, "method", mi->method, sizeof mi->method) ||
            hsi_h5_read_attr_str(g, "status", mi->status, sizeof mi->status);
    hsi_h5_read_attr_str(g, "regimes", mi->regimes, sizeof mi->regimes);
    double v = 0.0;
    if (!s) s = read_vec(g, "runs", 1, &v);
    mi->runs = (long)v;
    if (!s) s = read_vec(g, "max_runs", 1, &v);
    mi->max_runs = (long)v;
    if (!s) s = read_vec(g, "uniform_runs", 1, &mi->uniform_runs);
    if (!s) s = read_axes(g, "axes", "axis_units", mi->axes, mi->axis_units, &mi->n_axes);
    if (!s) s = read_axes(g, "over", "over_units", mi->over, mi->over_units, &mi->n_over);
    if (!s) {
        mi->n_points = (size_t)mi->runs;
        char *reg = calloc(mi->n_points + 1, 32);
        s = reg == NULL || read_strs(g, "points/regime", mi->n_points, reg, 32);
        for (size_t k = 0; !s && k < mi->n_points; k++) {
            hs_regime r;
            if (!hs_regime_parse(reg + 32 * k, &r)) mi->regime_count[r]++;
        }
        free(reg);
    }
    mi->hinted = -1;
    if (!s && H5Lexists(g, "points/hints", H5P_DEFAULT) > 0) {
        char *h = calloc(mi->n_points + 1, 64);
        s = h == NULL || read_strs(g, "points/hints", mi->n_points, h, 64);
        if (!s) mi->hinted = 0;
        for (size_t k = 0; !s && k < mi->n_points; k++) {
            const char *names = h + 64 * k;
            if (names[0]) mi->hinted++;
            for (unsigned b = 0; b < HS_HINT_COUNT; b++) {
                /* the names are whole words of a space-separated list */
                const char *w = hs_hint_name((hs_hint)(1u << b));
                const size_t len = strlen(w);
                for (const char *at = strstr(names, w); at; at = strstr(at + 1, w))
                    if ((at == names || at[-1] == ' ') && (at[len] == '\0' || at[len] == ' ')) {
                        mi->hint_count[b]++;
                        break;
                    }
            }
        }
        free(h);
    }
    if (!s && mi->kind == HS_MAP_THRESHOLD) s = read_vec(g, "tolerance", 1, &mi->tolerance) || read_thresholds(g, mi);
    if (!s && mi->kind == HS_MAP_ADAPTIVE) {
        s = read_vec(g, "levels_done", 1, &v);
        mi->levels_done = (int)v;
        if (!s) s = read_vec(g, "finest_level", 1, &v);
        mi->finest_level = (int)v;
        if (!s) s = read_vec(g, "next_level_runs", 1, &v);
        mi->next_level_runs = (long)v;
        hid_t c = s ? -1 : H5Gopen2(g, "cells", H5P_DEFAULT);
        char var[HS_NAME_MAX];
        hsi_key_name(mi->n_axes > 0 ? mi->axes[0] : "", var, sizeof var);
        if (c >= 0 && H5Lexists(c, var, H5P_DEFAULT) <= 0) snprintf(var, sizeof var, "%s", mi->axes[0]);
        hid_t d = c >= 0 && mi->n_axes > 0 ? H5Dopen2(c, var, H5P_DEFAULT) : -1;
        hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
        hsize_t dims[2] = {0, 0};
        if (sp < 0 || H5Sget_simple_extent_ndims(sp) != 2 || H5Sget_simple_extent_dims(sp, dims, NULL) < 0) s = -1;
        mi->n_cells = (size_t)dims[0];
        if (sp >= 0) H5Sclose(sp);
        if (d >= 0) H5Dclose(d);
        if (c >= 0) H5Gclose(c);
    }
    H5Gclose(g);
    return s;
}

void hs_map_info_free(hs_map_info *maps, size_t n)
{
    for (size_t i = 0; maps && i < n; i++) free(maps[i].thresholds);
    free(maps);
}

int hs_results_maps(const char *path, hs_map_info **maps, size_t *n, char *msg, size_t msglen)
{
    *maps = NULL, *n = 0;
    errno = 0;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) return hsi_h5_fail(msg, msglen, "cannot open as an HDF5 file", path);
    if (H5Lexists(f, "maps", H5P_DEFAULT) <= 0) {
        H5Fclose(f);
        return HS_SUCCESS;
    }
    hid_t g = H5Gopen2(f, "maps", H5P_DEFAULT);
    size_t m = 0;
    char **names = g < 0 ? NULL : hsi_output_links(g, H5_INDEX_NAME, &m);
    int s = names == NULL;
    hs_map_info *v = s ? NULL : calloc(m + 1, sizeof *v);
    if (!s && v == NULL) s = 1;
    for (size_t i = 0; !s && i < m; i++) {
        if (read_map(g, names[i], &v[i])) {
            hs_error(msg, msglen, HS_EINVAL, "%s: /maps/%s cannot be read (a damaged file?)", path, names[i]);
            hs_map_info_free(v, i + 1);
            v = NULL;
            s = 2;
        }
    }
    hsi_h5_free_names(names, m);
    if (g >= 0) H5Gclose(g);
    H5Fclose(f);
    if (s == 1) return hs_error(msg, msglen, HS_EINVAL, "%s: /maps cannot be listed", path);
    if (s) return HS_EINVAL;
    *maps = v, *n = m;
    return HS_SUCCESS;
}
