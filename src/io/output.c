#include "hydroshell/output.h"

#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_version.h>
#include <time.h>
#include <unistd.h>

#include "hydroshell/error.h"
#include "hydroshell/hydroshell.h"
#include "git_commit.h"

#define CHUNK 256

HS_NAMES_DEFINE(hs_run_status, hs_run_status, HS_RUN_STATUS_LIST, HS_RUN_STATUS_COUNT, "run status")

void hs_output_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

/* ---- small HDF5 helpers: each returns 0 or -1 ---- */

static hid_t str_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return t;
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

static int attr_str(hid_t loc, const char *name, const char *value)
{
    if (H5Aexists(loc, name) > 0 && H5Adelete(loc, name) < 0) return -1;
    hid_t t = str_type(), sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int s = a < 0 ? -1 : H5Awrite(a, t, &value) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return s;
}

static int attr_double(hid_t loc, const char *name, double v)
{
    if (H5Aexists(loc, name) > 0 && H5Adelete(loc, name) < 0) return -1;
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int s = a < 0 ? -1 : H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return s;
}

static int read_attr_str(hid_t loc, const char *name, char *out, size_t len)
{
    out[0] = '\0';
    if (H5Aexists(loc, name) <= 0) return -1;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = str_type();
    char *v = NULL;
    int s = a < 0 ? -1 : H5Aread(a, t, &v) < 0 ? -1 : 0;
    if (!s && v) snprintf(out, len, "%s", v);
    if (v) H5free_memory(v);
    if (a >= 0) H5Aclose(a);
    H5Tclose(t);
    return s;
}

static int ds_write(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data,
                    const char *units)
{
    hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
    hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int s = d < 0 ? -1 : 0;
    if (!s && data && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) s = -1;
    if (!s && attr_str(d, "units", units)) s = -1;
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    return s;
}

static int ds_double(hid_t loc, const char *name, double v, const char *units)
{
    return ds_write(loc, name, H5T_NATIVE_DOUBLE, 0, NULL, &v, units);
}

static int ds_long(hid_t loc, const char *name, long v, const char *units)
{
    return ds_write(loc, name, H5T_NATIVE_LONG, 0, NULL, &v, units);
}

static int ds_vector(hid_t loc, const char *name, size_t n, const double *v, const char *units)
{
    const hsize_t dims[1] = {n};
    return ds_write(loc, name, H5T_NATIVE_DOUBLE, 1, dims, v, units);
}

static int h5_fail(char *msg, size_t msglen, const char *what, const char *path)
{
    const int e = errno;
    if (e == ENOSPC || e == EFBIG || e == EDQUOT || e == EACCES || e == EROFS || e == ENOENT)
        return hs_error(msg, msglen, HS_EINVAL, "%s: %s: %s", path, what, strerror(e));
    return hs_error(msg, msglen, HS_EINVAL, "%s: %s (HDF5 error)", path, what);
}

/* ---- the results file ---- */

struct hs_output {
    hid_t file, runs;
    char *path;
};

static void iso_time(char *buf, size_t len)
{
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

static int write_names(hid_t loc, const char *name, const char *const *names, size_t n)
{
    hid_t t = str_type();
    const hsize_t dims[1] = {n};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int s = d < 0 || (n > 0 && H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, names) < 0) || attr_str(d, "units", "1");
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(t);
    return s ? -1 : 0;
}

/* 1 if the string dataset `name` holds exactly names[0..n), 0 if not, -1 if unreadable. */
static int names_equal(hid_t loc, const char *name, const char *const *names, size_t n)
{
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT), sp = H5Dget_space(d), t = str_type();
    const hssize_t m = H5Sget_simple_extent_npoints(sp);
    int eq = -1;
    char **v = m >= 0 ? calloc((size_t)m + 1, sizeof *v) : NULL;
    if (v && (m == 0 || H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0)) {
        eq = (size_t)m == n;
        for (size_t i = 0; eq && i < n; i++) eq = v[i] && strcmp(v[i], names[i]) == 0;
        for (hssize_t i = 0; i < m; i++)
            if (v[i]) H5free_memory(v[i]);
    }
    free(v);
    H5Tclose(t);
    H5Sclose(sp);
    H5Dclose(d);
    return eq;
}

static hs_output *output_new(const char *path)
{
    hs_output *o = calloc(1, sizeof *o);
    if (o != NULL && (o->path = strdup(path)) == NULL) {
        free(o);
        o = NULL;
    }
    return o;
}

int hs_output_create(const char *path, const hs_study *study, const char *const *names, size_t n,
                     const char *shard, hs_output **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_output *o = output_new(path);
    if (o == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    errno = 0;
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_link_creation_order(fcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    o->file = H5Fcreate(path, H5F_ACC_EXCL, fcpl, H5P_DEFAULT);
    H5Pclose(fcpl);
    if (o->file < 0) {
        free(o->path);
        free(o);
        return h5_fail(msg, msglen, "cannot create the results file", path);
    }
    char when[32], hdf5v[32], sunv[32];
    unsigned maj, min, rel;
    H5get_libversion(&maj, &min, &rel);
    snprintf(hdf5v, sizeof hdf5v, "%u.%u.%u", maj, min, rel);
    if (SUNDIALSGetVersion(sunv, (int)sizeof sunv)) snprintf(sunv, sizeof sunv, "unknown");
    iso_time(when, sizeof when);
    int s = attr_str(o->file, "program", "hydroshell") || attr_str(o->file, "version", HS_VERSION) ||
            attr_str(o->file, "git_commit", HS_GIT_COMMIT) || attr_str(o->file, "created", when) ||
            attr_str(o->file, "hdf5_version", hdf5v) || attr_str(o->file, "sundials_version", sunv) ||
            (shard && attr_str(o->file, "shard", shard)) || write_names(o->file, "run_table", names, n);
    if (!s) {
        hid_t t = str_type(), sp = H5Screate(H5S_SCALAR);
        hid_t d = H5Dcreate2(o->file, "config", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const char *text = study->text;
        s = d < 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0 || attr_str(d, "units", "1") ||
            attr_str(d, "path", study->path);
        if (d >= 0) H5Dclose(d);
        H5Sclose(sp);
        H5Tclose(t);
    }
    if (!s) {
        hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
        H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
        o->runs = H5Gcreate2(o->file, "runs", H5P_DEFAULT, gcpl, H5P_DEFAULT);
        H5Pclose(gcpl);
        s = o->runs < 0;
    }
    if (!s) s = H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0;
    if (s) {
        h5_fail(msg, msglen, "cannot write the results file", path);
        if (o->runs > 0) H5Gclose(o->runs);
        H5Fclose(o->file);
        unlink(path);
        free(o->path);
        free(o);
        return HS_EINVAL;
    }
    *out = o;
    return HS_SUCCESS;
}

int hs_output_open(const char *path, const hs_study *study, const char *const *names, size_t n,
                   const char *shard, hs_output **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_output *o = output_new(path);
    if (o == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    errno = 0;
    o->file = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    int s = HS_SUCCESS;
    char program[64];
    if (o->file < 0) {
        s = h5_fail(msg, msglen, "cannot open as an HDF5 file", path);
    } else if (read_attr_str(o->file, "program", program, sizeof program) || strcmp(program, "hydroshell")) {
        s = hs_error(msg, msglen, HS_EINVAL, "%s: not a hydroshell results file", path);
    } else {
        hid_t d = H5Dopen2(o->file, "config", H5P_DEFAULT), t = str_type();
        char *text = NULL;
        if (d < 0 || H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0)
            s = hs_error(msg, msglen, HS_EINVAL, "%s: has no readable /config", path);
        else if (strcmp(text, study->text) != 0)
            s = hs_error(msg, msglen, HS_EINVAL,
                         "%s was written from a different config than %s; use --force to start over", path,
                         study->path);
        if (text) H5free_memory(text);
        if (d >= 0) H5Dclose(d);
        H5Tclose(t);
        char have[64];
        read_attr_str(o->file, "shard", have, sizeof have);
        /* a shard's run table is what merge relies on; a plain batch may be resumed with
         * another --only selection, its table then follows the runs it holds */
        if (!s && shard && names_equal(o->file, "run_table", names, n) != 1)
            s = hs_error(msg, msglen, HS_EINVAL, "%s holds another selection of runs (--only/--shard) than this batch", path);
        if (!s && strcmp(have, shard ? shard : "") != 0)
            s = hs_error(msg, msglen, HS_EINVAL, "%s is shard \"%s\", this batch is shard \"%s\"", path,
                         have[0] ? have : "none", shard ? shard : "none");
        if (!s && (o->runs = H5Gopen2(o->file, "runs", H5P_DEFAULT)) < 0)
            s = hs_error(msg, msglen, HS_EINVAL, "%s: has no /runs group", path);
    }
    if (s) {
        if (o->runs > 0) H5Gclose(o->runs);
        if (o->file >= 0) H5Fclose(o->file);
        free(o->path);
        free(o);
        return s;
    }
    *out = o;
    return HS_SUCCESS;
}

int hs_output_close(hs_output *o, char *msg, size_t msglen)
{
    if (o == NULL) return HS_SUCCESS;
    int s = HS_SUCCESS;
    errno = 0;
    if (H5Gclose(o->runs) < 0 || H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(o->file) < 0)
        s = h5_fail(msg, msglen, "cannot finish the results file", o->path);
    free(o->path);
    free(o);
    return s;
}

int hs_output_run_status(hs_output *o, const char *name, hs_run_status *status)
{
    if (H5Lexists(o->runs, name, H5P_DEFAULT) <= 0) return HS_EINVAL;
    hid_t g = H5Gopen2(o->runs, name, H5P_DEFAULT);
    if (g < 0) return HS_EINVAL;
    char text[32];
    const int s = read_attr_str(g, "status", text, sizeof text) || hs_run_status_parse(text, status);
    H5Gclose(g);
    return s ? HS_EINVAL : HS_SUCCESS;
}

int hs_output_run_declare(hs_output *o, const char *name, char *msg, size_t msglen)
{
    if (H5Lexists(o->runs, name, H5P_DEFAULT) > 0) return HS_SUCCESS;
    errno = 0;
    hid_t g = H5Gcreate2(o->runs, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const int s = g < 0 || attr_str(g, "status", hs_run_status_name(HS_RUN_PENDING));
    if (g >= 0) H5Gclose(g);
    return s ? h5_fail(msg, msglen, "cannot create a run group", o->path) : HS_SUCCESS;
}

static herr_t collect_name(hid_t g, const char *name, const H5L_info_t *info, void *data);

int hs_output_update_table(hs_output *o, char *msg, size_t msglen)
{
    char **names = calloc(1, sizeof *names);
    int s = names == NULL || H5Literate(o->runs, H5_INDEX_CRT_ORDER, H5_ITER_INC, NULL, collect_name, &names) < 0;
    size_t n = 0;
    while (!s && names[n]) n++;
    if (!s && H5Lexists(o->file, "run_table", H5P_DEFAULT) > 0) s = H5Ldelete(o->file, "run_table", H5P_DEFAULT) < 0;
    if (!s) s = write_names(o->file, "run_table", (const char *const *)names, n);
    for (size_t i = 0; names && names[i]; i++) free(names[i]);
    free(names);
    return s ? h5_fail(msg, msglen, "cannot write the run table", o->path) : HS_SUCCESS;
}

static herr_t collect_name(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g, (void)info;
    char ***names = data;
    size_t n = 0;
    while ((*names)[n]) n++;
    char **v = realloc(*names, (n + 2) * sizeof *v);
    if (v == NULL) return -1;
    *names = v;
    v[n] = strdup(name);
    v[n + 1] = NULL;
    return v[n] ? 0 : -1;
}

int hs_output_run_begin(hs_output *o, const char *name, char *msg, size_t msglen)
{
    if (hs_output_run_declare(o, name, msg, msglen)) return HS_EINVAL;
    errno = 0;
    hid_t g = H5Gopen2(o->runs, name, H5P_DEFAULT);
    int s = g < 0;
    /* a rerun (resume) replaces whatever an interrupted attempt left */
    char **names = calloc(1, sizeof *names);
    if (!s && names) s = H5Literate(g, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, collect_name, &names) < 0;
    for (size_t i = 0; names && names[i]; i++) {
        if (!s) s = H5Ldelete(g, names[i], H5P_DEFAULT) < 0;
        free(names[i]);
    }
    free(names);
    static const char *const attrs[] = {"regime", "end_event", "message", "end_time"};
    for (size_t i = 0; !s && i < sizeof attrs / sizeof attrs[0]; i++)
        if (H5Aexists(g, attrs[i]) > 0) s = H5Adelete(g, attrs[i]) < 0;
    if (!s) s = attr_str(g, "status", hs_run_status_name(HS_RUN_RUNNING));
    if (g >= 0) H5Gclose(g);
    if (!s) s = H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0;
    return s ? h5_fail(msg, msglen, "cannot mark a run as running", o->path) : HS_SUCCESS;
}

/* ---- one run, streamed into a scratch file ---- */

enum { C_TIME, C_TIME_ND, C_C, C_CDOT, C_PC, C_HJ, C_P0, C_CENTRE, C_LOW, C_LOWX, C_FORCE, NSCALAR };
enum { C_EIN = NSCALAR, C_EOUT, C_EMEM, C_A, C_B, NCOL };

typedef struct column {
    const char *name, *units;
    hsize_t width; /* 0: a 1-D series */
    hid_t ds;
    double *buf;
} column;

struct hs_run_writer {
    char *path;
    hid_t file, series;
    column col[NCOL];
    int ncol;      /* NSCALAR for the rigid structure (no strains, no modes) */
    size_t fill;   /* rows buffered */
    hsize_t rows;  /* rows written */
    double last_t;
    int snaps, snap_points;
    hid_t snap_group, snap_ds[5];
    int n_probes, modes;
    double probes_deg[HS_PROBES_MAX];
};

static hid_t extendable(hid_t loc, const char *name, hsize_t width, hsize_t chunk_rows)
{
    const int rank = width ? 2 : 1;
    hsize_t dims[2] = {0, width}, maxd[2] = {H5S_UNLIMITED, width}, chunk[2] = {chunk_rows, width ? width : 1};
    hid_t sp = H5Screate_simple(rank, dims, maxd), pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(pl, rank, chunk);
    H5Pset_shuffle(pl);
    H5Pset_deflate(pl, 1);
    hid_t d = H5Dcreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    H5Pclose(pl);
    H5Sclose(sp);
    return d;
}

static int append_rows(hid_t d, hsize_t start, hsize_t rows, hsize_t width, const double *data)
{
    const int rank = width ? 2 : 1;
    hsize_t size[2] = {start + rows, width}, off[2] = {start, 0}, count[2] = {rows, width};
    if (H5Dset_extent(d, size) < 0) return -1;
    hid_t fs = H5Dget_space(d), ms = H5Screate_simple(rank, count, NULL);
    int s = H5Sselect_hyperslab(fs, H5S_SELECT_SET, off, NULL, count, NULL) < 0 ||
            H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, data) < 0;
    H5Sclose(ms);
    H5Sclose(fs);
    return s ? -1 : 0;
}

static int write_parameters(hid_t file, const hs_case *c, const hs_nondim *nd)
{
    hid_t g = H5Gcreate2(file, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    const hs_params *p = &c->params;
    int s = attr_str(g, "material", c->material) || ds_double(g, "radius", p->radius, "m") ||
            ds_double(g, "thickness", p->thickness, "m") || ds_double(g, "depth", p->depth, "m") ||
            ds_double(g, "velocity", p->velocity, "m/s") ||
            ds_double(g, "youngs_modulus", p->youngs_modulus, "Pa") ||
            ds_double(g, "poisson_ratio", p->poisson_ratio, "1") ||
            ds_double(g, "shell_density", p->shell_density, "kg/m3") ||
            ds_double(g, "water_density", p->water_density, "kg/m3") || ds_long(g, "modes", p->modes, "1") ||
            ds_long(g, "quadrature_nodes", c->model.quadrature_nodes > 0 ? c->model.quadrature_nodes : HS_QUADRATURE_DEFAULT, "1") ||
            ds_double(g, "R", nd->R, "1") || ds_double(g, "alpha", nd->alpha, "1") ||
            ds_double(g, "beta", nd->beta, "1") || ds_double(g, "gamma", nd->gamma, "1") ||
            ds_double(g, "time_scale", nd->time_scale, "s") ||
            ds_double(g, "length_scale", nd->length_scale, "m") ||
            ds_double(g, "pressure_scale", nd->pressure_scale, "Pa") ||
            attr_str(g, "structure", hs_structure_name(c->model.structure)) ||
            attr_str(g, "motion", hs_motion_name(c->model.motion));
    H5Gclose(g);
    return s ? -1 : 0;
}

int hs_run_writer_alloc(const char *path, const hs_case *c, const hs_nondim *nd, hs_run_writer **out,
                        char *msg, size_t msglen)
{
    *out = NULL;
    hs_run_writer *w = calloc(1, sizeof *w);
    if (w == NULL || (w->path = strdup(path)) == NULL) {
        free(w);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    w->file = w->series = w->snap_group = -1;
    for (int i = 0; i < 5; i++) w->snap_ds[i] = -1;
    w->last_t = -1.0;
    w->n_probes = c->n_probes;
    w->modes = c->params.modes;
    w->snap_points = c->snapshot_points;
    for (int i = 0; i < c->n_probes; i++) w->probes_deg[i] = c->probe_angles[i] * 180.0 / 3.14159265358979323846;
    const int elastic = c->model.structure == HS_STRUCTURE_ELASTIC;
    const column cols[NCOL] = {
        {"time", "s", 0, -1, NULL},
        {"time_nd", "1", 0, -1, NULL},
        {"contact_half_width", "m", 0, -1, NULL},
        {"wetting_speed", "m/s", 0, -1, NULL},
        {"contact_pressure", "Pa", 0, -1, NULL},
        {"jet_thickness", "m", 0, -1, NULL},
        {"centre_pressure", "Pa", 0, -1, NULL},
        {"centre_position", "m", 0, -1, NULL},
        {"lowest_position", "m", 0, -1, NULL},
        {"lowest_x", "m", 0, -1, NULL},
        {"force", "N/m", 0, -1, NULL},
        {"strain_inner", "1", (hsize_t)c->n_probes, -1, NULL},
        {"strain_outer", "1", (hsize_t)c->n_probes, -1, NULL},
        {"strain_membrane", "1", (hsize_t)c->n_probes, -1, NULL},
        {"modal_a", "m", (hsize_t)c->params.modes + 1, -1, NULL},
        {"modal_b", "m", (hsize_t)c->params.modes, -1, NULL},
    };
    memcpy(w->col, cols, sizeof cols);
    w->ncol = elastic ? NCOL : NSCALAR;
    int s = 0;
    for (int i = 0; i < NCOL && !s; i++) {
        const hsize_t width = w->col[i].width ? w->col[i].width : 1;
        w->col[i].buf = malloc(CHUNK * width * sizeof(double));
        s = w->col[i].buf == NULL;
    }
    if (s) {
        hs_run_writer_free(w);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    w->ncol = elastic ? NCOL : NSCALAR;
    unlink(path);
    errno = 0;
    w->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    s = w->file < 0;
    if (!s) s = write_parameters(w->file, c, nd);
    if (!s) s = (w->series = H5Gcreate2(w->file, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0;
    for (int i = 0; i < w->ncol && !s; i++) {
        /* strains with no probes are skipped: an empty second dimension helps nobody */
        if (i >= C_EIN && i <= C_EMEM && c->n_probes == 0) continue;
        w->col[i].ds = extendable(w->series, w->col[i].name, w->col[i].width, CHUNK);
        s = w->col[i].ds < 0 || attr_str(w->col[i].ds, "units", w->col[i].units);
    }
    if (!s && elastic && c->n_probes > 0)
        s = ds_vector(w->series, "probe_angle", (size_t)c->n_probes, w->probes_deg, "degree");
    if (!s && elastic) {
        const int N = c->params.modes;
        double *k = malloc(((size_t)N + 1) * sizeof *k);
        if (k == NULL) s = 1;
        for (int n = 0; !s && n <= N; n++) k[n] = n;
        if (!s) s = ds_vector(w->series, "mode_a", (size_t)N + 1, k, "1") || ds_vector(w->series, "mode_b", (size_t)N, k + 1, "1");
        free(k);
    }
    if (s) {
        h5_fail(msg, msglen, "cannot write the scratch file", path);
        hs_run_writer_free(w);
        return HS_EINVAL;
    }
    *out = w;
    return HS_SUCCESS;
}

static int flush_rows(hs_run_writer *w)
{
    if (w->fill == 0) return 0;
    for (int i = 0; i < w->ncol; i++) {
        if (w->col[i].ds < 0) continue;
        if (append_rows(w->col[i].ds, w->rows, w->fill, w->col[i].width, w->col[i].buf)) return -1;
    }
    w->rows += w->fill;
    w->fill = 0;
    return 0;
}

int hs_run_writer_sample(hs_run_writer *w, const hs_sample *s)
{
    if (!(s->time > w->last_t)) return HS_SUCCESS;
    w->last_t = s->time;
    const double scalars[NSCALAR] = {s->time, s->time_nd, s->contact_half_width, s->wetting_speed,
                                     s->contact_pressure, s->jet_thickness, s->centre_pressure,
                                     s->centre_position, s->lowest_position, s->lowest_x, s->force};
    for (int i = 0; i < NSCALAR; i++) w->col[i].buf[w->fill] = scalars[i];
    if (w->ncol == NCOL) {
        const double *vec[5] = {s->strain_inner, s->strain_outer, s->strain_membrane, s->modal_a, s->modal_b};
        for (int i = NSCALAR; i < NCOL; i++)
            if (w->col[i].width)
                memcpy(w->col[i].buf + w->fill * w->col[i].width, vec[i - NSCALAR], w->col[i].width * sizeof(double));
    }
    if (++w->fill == CHUNK && flush_rows(w)) return HS_EINVAL;
    return HS_SUCCESS;
}

int hs_run_writer_snapshot(hs_run_writer *w, double t, int n, const double *x, const double *f,
                           const double *u, const double *p)
{
    static const char *const names[5] = {"time", "x", "shape", "velocity", "pressure"};
    static const char *const units[5] = {"s", "m", "m", "m/s", "Pa"};
    if (n != w->snap_points) return HS_EINVAL;
    if (w->snap_group < 0) {
        w->snap_group = H5Gcreate2(w->file, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (w->snap_group < 0) return HS_EINVAL;
        for (int i = 0; i < 5; i++) {
            w->snap_ds[i] = extendable(w->snap_group, names[i], i ? (hsize_t)n : 0, 8);
            if (w->snap_ds[i] < 0 || attr_str(w->snap_ds[i], "units", units[i])) return HS_EINVAL;
        }
        /* the point index: a scale for dimension 1, without which netCDF-4 cannot map the
         * (time x point) datasets onto dimensions */
        double *k = malloc((size_t)n * sizeof *k);
        if (k == NULL) return HS_ENOMEM;
        for (int j = 0; j < n; j++) k[j] = j;
        const int s = ds_vector(w->snap_group, "point", (size_t)n, k, "1");
        free(k);
        if (s) return HS_EINVAL;
    }
    const double *data[5] = {&t, x, f, u, p};
    for (int i = 0; i < 5; i++)
        if (append_rows(w->snap_ds[i], (hsize_t)w->snaps, 1, i ? (hsize_t)n : 0, data[i])) return HS_EINVAL;
    w->snaps++;
    return HS_SUCCESS;
}

/* The settings as run (resolved) and the statistics. */
static int write_solver(hid_t file, const hs_run_result *res, double T, double L)
{
    hid_t g = H5Gcreate2(file, "solver", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    const hs_run_options *ro = &res->options;
    int s = attr_str(g, "integrator", hs_integrator_name(ro->integrator)) ||
            attr_str(g, "method", hs_method_name(ro->method)) ||
            attr_str(g, "linear_solver", hs_linear_solver_name(ro->linear_solver)) ||
            ds_double(g, "rtol", ro->rtol, "1") || ds_double(g, "atol_displacement", ro->atol_displacement, "1") ||
            ds_double(g, "atol_velocity", ro->atol_velocity, "1") || ds_double(g, "atol_contact", ro->atol_contact, "1") ||
            ds_double(g, "time_step", ro->rk4_step * T, "s") || ds_double(g, "end_time", ro->t_end * T, "s") ||
            ds_double(g, "start_time", ro->t0 * T, "s") ||
            ds_double(g, "max_contact_angle", ro->max_contact_angle, "rad") ||
            ds_double(g, "contact_gap", ro->contact_gap * L, "m") ||
            ds_double(g, "capture_angle", ro->capture_angle, "rad") || ds_double(g, "entry_depth", ro->entry_depth * L, "m") ||
            ds_long(g, "max_steps", ro->max_steps, "1") || ds_double(g, "max_step", ro->max_step * T, "s") ||
            ds_long(g, "max_order", ro->max_order, "1");
    hid_t st = s ? -1 : H5Gcreate2(g, "statistics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (st < 0) s = 1;
    const hs_stats *x = &res->stats;
    if (!s)
        s = ds_long(st, "steps", x->steps, "1") || ds_long(st, "rhs_evals", x->rhs_evals, "1") ||
            ds_long(st, "rhs_evals_jacobian", x->rhs_evals_jacobian, "1") ||
            ds_long(st, "jacobian_evals", x->jacobian_evals, "1") || ds_long(st, "linear_setups", x->linear_setups, "1") ||
            ds_long(st, "nonlinear_iters", x->nonlinear_iters, "1") ||
            ds_long(st, "nonlinear_fails", x->nonlinear_fails, "1") ||
            ds_long(st, "error_test_fails", x->error_test_fails, "1") || ds_long(st, "root_evals", x->root_evals, "1") ||
            ds_long(st, "stability_order_reductions", x->stability_order_reductions, "1") ||
            ds_double(st, "wall_time", x->wall_seconds, "s");
    if (st >= 0) H5Gclose(st);
    H5Gclose(g);
    return s ? -1 : 0;
}

typedef struct event_row {
    char kind[24];
    double time, x, theta;
} event_row;

static int write_events(hid_t file, const hs_run_result *res, double T, double L)
{
    hid_t kind = H5Tcopy(H5T_C_S1);
    H5Tset_size(kind, sizeof ((event_row *)0)->kind);
    hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(event_row));
    H5Tinsert(t, "kind", HOFFSET(event_row, kind), kind);
    H5Tinsert(t, "time", HOFFSET(event_row, time), H5T_NATIVE_DOUBLE);
    H5Tinsert(t, "x", HOFFSET(event_row, x), H5T_NATIVE_DOUBLE);
    H5Tinsert(t, "theta", HOFFSET(event_row, theta), H5T_NATIVE_DOUBLE);
    event_row row;
    memset(&row, 0, sizeof row);
    snprintf(row.kind, sizeof row.kind, "%s", hs_event_name(res->end.kind));
    row.time = res->end.t * T;
    row.x = res->end.x * L;
    row.theta = res->end.theta;
    const hsize_t dims[1] = {1};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(file, "events", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int s = d < 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &row) < 0 ||
            attr_str(d, "units", "kind: 1, time: s, x: m, theta: rad");
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(t);
    H5Tclose(kind);
    return s ? -1 : 0;
}

int hs_run_writer_finish(hs_run_writer *w, const hs_run_result *res, const double *y, size_t ny, char *msg,
                         size_t msglen)
{
    errno = 0;
    double T = 0.0, L = 0.0;
    {
        hid_t g = H5Gopen2(w->file, "parameters", H5P_DEFAULT), d;
        d = H5Dopen2(g, "time_scale", H5P_DEFAULT);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &T);
        H5Dclose(d);
        d = H5Dopen2(g, "length_scale", H5P_DEFAULT);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &L);
        H5Dclose(d);
        H5Gclose(g);
    }
    int s = flush_rows(w) || write_solver(w->file, res, T, L) || write_events(w->file, res, T, L) ||
            ds_vector(w->file, "final_state", ny, y, "1") ||
            ds_double(w->file, "max_penetration", (1.0 - res->min_gap) * L, "m");
    for (int i = 0; i < NCOL; i++)
        if (w->col[i].ds >= 0) H5Dclose(w->col[i].ds), w->col[i].ds = -1;
    for (int i = 0; w->snap_group >= 0 && i < 5; i++) H5Dclose(w->snap_ds[i]);
    if (w->snap_group >= 0) H5Gclose(w->snap_group), w->snap_group = -1;
    if (w->series >= 0) H5Gclose(w->series), w->series = -1;
    if (H5Fclose(w->file) < 0) s = 1;
    w->file = -1;
    return s ? h5_fail(msg, msglen, "cannot write the scratch file", w->path) : HS_SUCCESS;
}

void hs_run_writer_free(hs_run_writer *w)
{
    if (w == NULL) return;
    for (int i = 0; i < NCOL; i++) {
        if (w->col[i].ds >= 0) H5Dclose(w->col[i].ds);
        free(w->col[i].buf);
    }
    for (int i = 0; w->snap_group >= 0 && i < 5; i++)
        if (w->snap_ds[i] >= 0) H5Dclose(w->snap_ds[i]);
    if (w->snap_group >= 0) H5Gclose(w->snap_group);
    if (w->series >= 0) H5Gclose(w->series);
    if (w->file >= 0) H5Fclose(w->file);
    free(w->path);
    free(w);
}

/* ---- commit ---- */

static int attach(hid_t g, const char *ds, const char *scale, unsigned dim)
{
    if (H5Lexists(g, ds, H5P_DEFAULT) <= 0 || H5Lexists(g, scale, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(g, ds, H5P_DEFAULT), sc = H5Dopen2(g, scale, H5P_DEFAULT);
    int s = d < 0 || sc < 0 || H5DSattach_scale(d, sc, dim) < 0;
    if (d >= 0) H5Dclose(d);
    if (sc >= 0) H5Dclose(sc);
    return s ? -1 : 0;
}

static int make_scale(hid_t g, const char *name)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    int s = d < 0 || H5DSset_scale(d, name) < 0;
    if (d >= 0) H5Dclose(d);
    return s ? -1 : 0;
}

static herr_t copy_child(hid_t src, const char *name, const H5L_info_t *info, void *data)
{
    (void)info;
    return H5Ocopy(src, name, *(hid_t *)data, name, H5P_DEFAULT, H5P_DEFAULT) < 0 ? -1 : 0;
}

static int scales(hid_t run)
{
    static const char *const series1[] = {"time_nd", "contact_half_width", "wetting_speed", "contact_pressure",
                                          "jet_thickness", "centre_pressure", "centre_position",
                                          "lowest_position", "lowest_x", "force", "strain_inner",
                                          "strain_outer", "strain_membrane", "modal_a", "modal_b"};
    int s = 0;
    if (H5Lexists(run, "series", H5P_DEFAULT) > 0) {
        hid_t g = H5Gopen2(run, "series", H5P_DEFAULT);
        s = g < 0 || make_scale(g, "time") || make_scale(g, "probe_angle") || make_scale(g, "mode_a") ||
            make_scale(g, "mode_b");
        for (size_t i = 0; !s && i < sizeof series1 / sizeof series1[0]; i++) s = attach(g, series1[i], "time", 0);
        static const char *const strains[] = {"strain_inner", "strain_outer", "strain_membrane"};
        for (size_t i = 0; !s && i < 3; i++) s = attach(g, strains[i], "probe_angle", 1);
        if (!s) s = attach(g, "modal_a", "mode_a", 1) || attach(g, "modal_b", "mode_b", 1);
        if (g >= 0) H5Gclose(g);
    }
    if (!s && H5Lexists(run, "snapshots", H5P_DEFAULT) > 0) {
        hid_t g = H5Gopen2(run, "snapshots", H5P_DEFAULT);
        s = g < 0 || make_scale(g, "time") || make_scale(g, "point");
        static const char *const snaps[] = {"x", "shape", "velocity", "pressure"};
        for (size_t i = 0; !s && i < 4; i++) s = attach(g, snaps[i], "time", 0) || attach(g, snaps[i], "point", 1);
        if (g >= 0) H5Gclose(g);
    }
    return s;
}

int hs_output_run_commit(hs_output *o, const char *name, const char *scratch, hs_run_status status,
                         hs_regime regime, hs_event_kind end_event, double end_time, const char *message, char *msg,
                         size_t msglen)
{
    errno = 0;
    hid_t run = H5Gopen2(o->runs, name, H5P_DEFAULT);
    int s = run < 0;
    if (!s && scratch) {
        hid_t src = H5Fopen(scratch, H5F_ACC_RDONLY, H5P_DEFAULT);
        hid_t root = src < 0 ? -1 : H5Gopen2(src, "/", H5P_DEFAULT);
        s = root < 0 || H5Literate(root, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, copy_child, &run) < 0;
        if (root >= 0) H5Gclose(root);
        if (src >= 0) H5Fclose(src);
        if (!s) s = scales(run);
    }
    if (!s)
        s = attr_str(run, "regime", hs_regime_name(regime)) || attr_str(run, "end_event", hs_event_name(end_event)) ||
            attr_str(run, "message", message) || attr_double(run, "end_time", end_time) ||
            attr_str(run, "status", hs_run_status_name(status));
    if (run >= 0) H5Gclose(run);
    if (!s) s = H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0;
    return s ? h5_fail(msg, msglen, "cannot store a run", o->path) : HS_SUCCESS;
}

/* ---- merging shards ---- */

/* The dimension-scale attributes of a copied run point into the file it came from: dropped,
 * then made again in the destination by scales(). */
static herr_t strip_one(hid_t obj, const char *name, const H5O_info_t *info, void *data)
{
    (void)data;
    if (info->type != H5O_TYPE_DATASET) return 0;
    hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
    if (d < 0) return -1;
    static const char *const attrs[] = {"DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME"};
    int s = 0;
    for (size_t i = 0; !s && i < 4; i++)
        if (H5Aexists(d, attrs[i]) > 0) s = H5Adelete(d, attrs[i]) < 0;
    H5Dclose(d);
    return s ? -1 : 0;
}

typedef struct merge_input {
    const char *path;
    hid_t file, runs;
    int shard_i, shard_n;
} merge_input;

static int read_text_dataset(hid_t f, const char *name, char **out)
{
    *out = NULL;
    if (H5Lexists(f, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT), t = str_type();
    char *v = NULL;
    const int s = H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0;
    H5Tclose(t);
    H5Dclose(d);
    if (s || v == NULL) return -1;
    *out = strdup(v);
    H5free_memory(v);
    return *out ? 0 : -1;
}

static char **read_names(hid_t f, size_t *n)
{
    *n = 0;
    if (H5Lexists(f, "run_table", H5P_DEFAULT) <= 0) return NULL;
    hid_t d = H5Dopen2(f, "run_table", H5P_DEFAULT), sp = H5Dget_space(d), t = str_type();
    const hssize_t m = H5Sget_simple_extent_npoints(sp);
    char **v = m >= 0 ? calloc((size_t)m + 1, sizeof *v) : NULL;
    if (v && m > 0 && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0) {
        free(v);
        v = NULL;
    }
    if (v) *n = (size_t)m;
    H5Tclose(t);
    H5Sclose(sp);
    H5Dclose(d);
    return v;
}

static void free_names(char **v, size_t n)
{
    for (size_t i = 0; v && i < n; i++)
        if (v[i]) H5free_memory(v[i]);
    free(v);
}

int hs_output_merge(const char *out, const char *const *inputs, size_t n, int force, char *msg, size_t msglen)
{
    if (n == 0) return hs_error(msg, msglen, HS_EINVAL, "merge: no input files");
    merge_input *in = calloc(n, sizeof *in);
    if (in == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; i++) in[i].file = in[i].runs = -1;
    char *config = NULL, *cfg_path = NULL, **names = NULL;
    size_t nnames = 0;
    int s = HS_SUCCESS;
    for (size_t i = 0; !s && i < n; i++) {
        in[i].path = inputs[i];
        in[i].file = H5Fopen(inputs[i], H5F_ACC_RDONLY, H5P_DEFAULT);
        char program[32] = "", shard[64] = "";
        if (in[i].file < 0) {
            s = h5_fail(msg, msglen, "cannot open as an HDF5 file", inputs[i]);
            break;
        }
        read_attr_str(in[i].file, "program", program, sizeof program);
        read_attr_str(in[i].file, "shard", shard, sizeof shard);
        char *text = NULL;
        size_t nn = 0;
        char **nm = NULL;
        if (strcmp(program, "hydroshell") || read_text_dataset(in[i].file, "config", &text) ||
            (nm = read_names(in[i].file, &nn)) == NULL || (in[i].runs = H5Gopen2(in[i].file, "runs", H5P_DEFAULT)) < 0) {
            s = hs_error(msg, msglen, HS_EINVAL, "%s: not a hydroshell results file", inputs[i]);
        } else if (sscanf(shard, "%d/%d", &in[i].shard_i, &in[i].shard_n) != 2) {
            s = hs_error(msg, msglen, HS_EINVAL, "%s is not a shard (written without --shard i/n)", inputs[i]);
        } else if (i == 0) {
            config = text, text = NULL;
            names = nm, nnames = nn, nm = NULL;
            char where[4096];
            hid_t d = H5Dopen2(in[0].file, "config", H5P_DEFAULT);
            read_attr_str(d, "path", where, sizeof where);
            H5Dclose(d);
            cfg_path = strdup(where);
        } else if (strcmp(text, config) != 0) {
            s = hs_error(msg, msglen, HS_EINVAL, "%s and %s were written from different configs", inputs[0], inputs[i]);
        } else if (nn != nnames || in[i].shard_n != in[0].shard_n) {
            s = hs_error(msg, msglen, HS_EINVAL, "%s and %s are shards of different batches", inputs[0], inputs[i]);
        } else {
            for (size_t k = 0; !s && k < nn; k++)
                if (strcmp(nm[k], names[k]) != 0)
                    s = hs_error(msg, msglen, HS_EINVAL, "%s and %s are shards of different batches", inputs[0],
                                 inputs[i]);
            for (size_t j = 0; !s && j < i; j++)
                if (in[j].shard_i == in[i].shard_i)
                    s = hs_error(msg, msglen, HS_EINVAL, "%s and %s are the same shard %d/%d", in[j].path, inputs[i],
                                 in[i].shard_i, in[i].shard_n);
        }
        free(text);
        free_names(nm, nn);
    }
    /* each run in at most one input */
    int *owner = s ? NULL : calloc(nnames ? nnames : 1, sizeof *owner);
    if (!s && owner == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (size_t k = 0; !s && k < nnames; k++) {
        owner[k] = -1;
        for (size_t i = 0; !s && i < n; i++) {
            if (H5Lexists(in[i].runs, names[k], H5P_DEFAULT) <= 0) continue;
            if (owner[k] >= 0)
                s = hs_error(msg, msglen, HS_EINVAL, "run %s is in both %s and %s", names[k], in[owner[k]].path,
                             in[i].path);
            owner[k] = (int)i;
        }
    }
    hs_output *o = NULL;
    if (!s) {
        if (!force && access(out, F_OK) == 0)
            s = hs_error(msg, msglen, HS_EINVAL, "%s exists; use --force to replace it", out);
        else if (force && access(out, F_OK) == 0 && unlink(out))
            s = hs_error(msg, msglen, HS_EINVAL, "cannot remove %s: %s", out, strerror(errno));
    }
    if (!s) {
        hs_study st = {.path = cfg_path, .text = config, .text_len = strlen(config)};
        s = hs_output_create(out, &st, (const char *const *)names, nnames, NULL, &o, msg, msglen);
    }
    for (size_t k = 0; !s && k < nnames; k++) {
        if (owner[k] < 0) {
            s = hs_output_run_declare(o, names[k], msg, msglen);
            continue;
        }
        hid_t src = in[owner[k]].runs;
        if (H5Ocopy(src, names[k], o->runs, names[k], H5P_DEFAULT, H5P_DEFAULT) < 0) {
            s = h5_fail(msg, msglen, "cannot copy a run", out);
            break;
        }
        hid_t g = H5Gopen2(o->runs, names[k], H5P_DEFAULT);
        s = g < 0 || H5Ovisit(g, H5_INDEX_NAME, H5_ITER_NATIVE, strip_one, NULL) < 0 || scales(g);
        if (g >= 0) H5Gclose(g);
        if (s) s = h5_fail(msg, msglen, "cannot copy a run", out);
    }
    if (o) {
        char m2[256];
        if (hs_output_close(o, m2, sizeof m2) && !s) s = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
        if (s) unlink(out);
    }
    for (size_t i = 0; i < n; i++) {
        if (in[i].runs >= 0) H5Gclose(in[i].runs);
        if (in[i].file >= 0) H5Fclose(in[i].file);
    }
    free(in);
    free(owner);
    free(config);
    free(cfg_path);
    free_names(names, nnames);
    return s;
}
