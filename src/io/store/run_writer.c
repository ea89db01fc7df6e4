/* One run streamed into its scratch file: the series in chunks of CHUNK samples, snapshots,
 * and at the end the solver settings, statistics, events and final state (docs/output.md). */
#include <errno.h>
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hydroshell/error.h"
#include "output_impl.h"

#define CHUNK 256

#define NSCALAR HSI_SERIES_SCALARS
#define NCOL HSI_SERIES_COUNT

/* The series of a run, from their one list (output.h). */
const hsi_series_column hsi_series[HSI_SERIES_COUNT] = {
#define SCALAR_ROW(member, units) [HSI_SERIES_##member] = {#member, units, NULL},
#define VECTOR_ROW(member, units, scale) [HSI_SERIES_##member] = {#member, units, scale},
    HS_SERIES_SCALARS(SCALAR_ROW) HS_SERIES_VECTORS(VECTOR_ROW)
#undef SCALAR_ROW
#undef VECTOR_ROW
};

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
    int ncol;     /* NSCALAR for the rigid structure (no strains, no modes) */
    size_t fill;  /* rows buffered */
    hsize_t rows; /* rows written */
    double last_t;
    int snaps, snap_points;
    hid_t snap_group, snap_ds[5];
    int n_probes, modes, elastic;
    int deflate; /* output.compression */
    double probes_deg[HS_PROBES_MAX];
};

static hid_t extendable(hid_t loc, const char *name, hsize_t width, hsize_t chunk_rows, int deflate)
{
    const int rank = width ? 2 : 1;
    hsize_t dims[2] = {0, width}, maxd[2] = {H5S_UNLIMITED, width}, chunk[2] = {chunk_rows, width ? width : 1};
    hid_t sp = H5Screate_simple(rank, dims, maxd), pl = hsi_h5_dcpl_series(rank, chunk, deflate);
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
    /* 0: the automatic rule, whose node count varies from point to point (model.h) */
    const int Q = c->model.quadrature_nodes > 0 ? c->model.quadrature_nodes : 0;
    hid_t g = H5Gcreate2(file, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    const hs_params *p = &c->params;
    int s = hsi_h5_attr_str(g, "material", c->material) || hsi_h5_ds_double(g, "radius", p->radius, "m") ||
            hsi_h5_ds_double(g, "thickness", p->thickness, "m") || hsi_h5_ds_double(g, "depth", p->depth, "m") ||
            hsi_h5_ds_double(g, "velocity", p->velocity, "m/s") ||
            hsi_h5_ds_double(g, "youngs_modulus", p->youngs_modulus, "Pa") ||
            hsi_h5_ds_double(g, "poisson_ratio", p->poisson_ratio, "1") ||
            hsi_h5_ds_double(g, "shell_density", p->shell_density, "kg/m3") ||
            hsi_h5_ds_double(g, "water_density", p->water_density, "kg/m3") ||
            hsi_h5_ds_long(g, "modes", p->modes, "1") || hsi_h5_ds_long(g, "quadrature_nodes", Q, "1") ||
            hsi_h5_ds_double(g, "R", nd->R, "1") || hsi_h5_ds_double(g, "alpha", nd->alpha, "1") ||
            hsi_h5_ds_double(g, "beta", nd->beta, "1") || hsi_h5_ds_double(g, "gamma", nd->gamma, "1") ||
            hsi_h5_ds_double(g, "time_scale", nd->time_scale, "s") ||
            hsi_h5_ds_double(g, "length_scale", nd->length_scale, "m") ||
            hsi_h5_ds_double(g, "pressure_scale", nd->pressure_scale, "Pa") ||
            hsi_h5_attr_str(g, "structure", hs_structure_name(c->model.structure)) ||
            hsi_h5_attr_str(g, "motion", hs_motion_name(c->model.motion)) ||
            hsi_h5_attr_str(g, "flow", hs_flow_model_name(c->model.flow)) ||
            hsi_h5_attr_str(g, "quadrature", Q > 0 ? "gauss_legendre_fixed" : "gauss_legendre_per_point");
    H5Gclose(g);
    return s ? -1 : 0;
}

int hs_run_writer_alloc(const char *path, const hs_case *c, const hs_nondim *nd, hs_run_writer **out, char *msg,
                        size_t msglen)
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
    w->deflate = c->compression;
    for (int i = 0; i < c->n_probes; i++) w->probes_deg[i] = c->probe_angles[i] * 180.0 / HS_PI;
    const int elastic = c->model.structure == HS_STRUCTURE_ELASTIC;
    w->elastic = elastic;
    for (int i = 0; i < NCOL; i++) {
        const char *scale = hsi_series[i].scale;
        w->col[i] = (column){.name = hsi_series[i].name, .units = hsi_series[i].units, .ds = -1};
        if (scale)
            w->col[i].width = (hsize_t)(strcmp(scale, "probe_angle") == 0 ? c->n_probes
                                        : strcmp(scale, "mode_a") == 0    ? c->params.modes + 1
                                                                          : c->params.modes);
    }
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
    unlink(path); /* this process's own scratch file (batch.c names it after the process) */
    w->file = hsi_h5_create(path, 0);
    s = w->file < 0;
    if (!s) s = write_parameters(w->file, c, nd);
    /* output.series = false: the outcome and the peaks only */
    if (!s && c->series) s = (w->series = H5Gcreate2(w->file, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0;
    for (int i = 0; i < w->ncol && !s && w->series >= 0; i++) {
        /* strains with no probes are skipped: an empty second dimension helps nobody */
        if (hsi_series[i].scale && strcmp(hsi_series[i].scale, "probe_angle") == 0 && c->n_probes == 0) continue;
        /* the holding force exists only where a force holds the speed */
        if (i == HSI_SERIES_holding_force && !(elastic && c->model.motion == HS_MOTION_CONSTANT_VELOCITY)) continue;
        w->col[i].ds = extendable(w->series, w->col[i].name, w->col[i].width, CHUNK, w->deflate);
        s = w->col[i].ds < 0 || hsi_h5_attr_str(w->col[i].ds, "units", w->col[i].units);
    }
    if (!s && elastic && c->n_probes > 0 && w->series >= 0)
        s = hsi_h5_ds_vector(w->series, "probe_angle", (size_t)c->n_probes, w->probes_deg, "degree");
    if (!s && elastic && w->series >= 0) {
        const int N = c->params.modes;
        double *k = malloc(((size_t)N + 1) * sizeof *k);
        if (k == NULL) s = 1;
        for (int n = 0; !s && n <= N; n++) k[n] = n;
        if (!s)
            s = hsi_h5_ds_vector(w->series, "mode_a", (size_t)N + 1, k, "1") ||
                hsi_h5_ds_vector(w->series, "mode_b", (size_t)N, k + 1, "1");
        free(k);
    }
    if (s) {
        hsi_h5_fail(msg, msglen, "cannot write the scratch file", path);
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
#define SCALAR_VALUE(member, units) s->member,
#define VECTOR_VALUE(member, units, scale) s->member,
    const double scalars[NSCALAR] = {HS_SERIES_SCALARS(SCALAR_VALUE)};
    for (int i = 0; i < NSCALAR; i++) w->col[i].buf[w->fill] = scalars[i];
    if (w->ncol == NCOL) {
        const double *vec[NCOL - NSCALAR] = {HS_SERIES_VECTORS(VECTOR_VALUE)};
#undef SCALAR_VALUE
#undef VECTOR_VALUE
        for (int i = NSCALAR; i < NCOL; i++)
            if (w->col[i].width)
                memcpy(w->col[i].buf + w->fill * w->col[i].width, vec[i - NSCALAR], w->col[i].width * sizeof(double));
    }
    if (++w->fill == CHUNK && flush_rows(w)) return HS_EINVAL;
    return HS_SUCCESS;
}

int hs_run_writer_snapshot(hs_run_writer *w, double t, int n, const double *x, const double *f, const double *u,
                           const double *p)
{
    static const char *const names[5] = {"time", "x", "shape", "velocity", "pressure"};
    static const char *const units[5] = {"s", "m", "m", "m/s", "Pa"};
    if (n != w->snap_points) return HS_EINVAL;
    if (w->snap_group < 0) {
        w->snap_group = H5Gcreate2(w->file, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (w->snap_group < 0) return HS_EINVAL;
        for (int i = 0; i < 5; i++) {
            w->snap_ds[i] = extendable(w->snap_group, names[i], i ? (hsize_t)n : 0, 8, w->deflate);
            if (w->snap_ds[i] < 0 || hsi_h5_attr_str(w->snap_ds[i], "units", units[i])) return HS_EINVAL;
        }
        /* the point index: a scale for dimension 1, without which netCDF-4 cannot map the
         * (time x point) datasets onto dimensions */
        double *k = malloc((size_t)n * sizeof *k);
        if (k == NULL) return HS_ENOMEM;
        for (int j = 0; j < n; j++) k[j] = j;
        const int s = hsi_h5_ds_vector(w->snap_group, "point", (size_t)n, k, "1");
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
    int s = hsi_h5_attr_str(g, "integrator", hs_integrator_name(ro->integrator)) ||
            hsi_h5_attr_str(g, "method", hs_method_name(ro->method)) ||
            hsi_h5_attr_str(g, "linear_solver", hs_linear_solver_name(ro->linear_solver)) ||
            hsi_h5_attr_str(g, "exponential_scheme", hs_expo_scheme_name(ro->expo_scheme)) ||
            hsi_h5_ds_double(g, "rtol", ro->rtol, "1") ||
            hsi_h5_ds_double(g, "atol_displacement", ro->atol_displacement, "1") ||
            hsi_h5_ds_double(g, "atol_velocity", ro->atol_velocity, "1") ||
            hsi_h5_ds_double(g, "atol_contact", ro->atol_contact, "1") ||
            hsi_h5_ds_double(g, "time_step", ro->rk4_step * T, "s") ||
            hsi_h5_ds_double(g, "end_time", ro->t_end * T, "s") || hsi_h5_ds_double(g, "start_time", ro->t0 * T, "s") ||
            hsi_h5_ds_double(g, "max_contact_angle", ro->max_contact_angle, "rad") ||
            hsi_h5_ds_double(g, "contact_gap", ro->contact_gap * L, "m") ||
            hsi_h5_ds_double(g, "capture_angle", ro->capture_angle, "rad") ||
            hsi_h5_ds_double(g, "entry_depth", ro->entry_depth * L, "m") ||
            hsi_h5_ds_long(g, "max_steps", ro->max_steps, "1") ||
            hsi_h5_ds_double(g, "max_step", ro->max_step * T, "s") ||
            hsi_h5_ds_long(g, "max_order", ro->max_order, "1");
    hid_t st = s ? -1 : H5Gcreate2(g, "statistics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (st < 0) s = 1;
    const hs_stats *x = &res->stats;
    if (!s)
        s = hsi_h5_ds_long(st, "steps", x->steps, "1") || hsi_h5_ds_long(st, "rhs_evals", x->rhs_evals, "1") ||
            hsi_h5_ds_long(st, "rhs_evals_jacobian", x->rhs_evals_jacobian, "1") ||
            hsi_h5_ds_long(st, "jacobian_evals", x->jacobian_evals, "1") ||
            hsi_h5_ds_long(st, "linear_setups", x->linear_setups, "1") ||
            hsi_h5_ds_long(st, "nonlinear_iters", x->nonlinear_iters, "1") ||
            hsi_h5_ds_long(st, "nonlinear_fails", x->nonlinear_fails, "1") ||
            hsi_h5_ds_long(st, "error_test_fails", x->error_test_fails, "1") ||
            hsi_h5_ds_long(st, "root_evals", x->root_evals, "1") ||
            hsi_h5_ds_long(st, "stability_order_reductions", x->stability_order_reductions, "1") ||
            hsi_h5_ds_long(st, "basis_refreshes", x->basis_refreshes, "1") ||
            hsi_h5_ds_double(st, "wall_time", x->wall_seconds, "s");
    if (st >= 0) H5Gclose(st);
    H5Gclose(g);
    return s ? -1 : 0;
}

/* The terminal event as a group of one row along the dimension `event` (hsi_output_scales):
 * a compound table would hold the same, but netCDF-4 readers (xarray) skip compound types. */
static int write_events(hid_t file, const hs_run_result *res, double T, double L)
{
    hid_t g = H5Gcreate2(file, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    const char *kind = hs_event_name(res->end.kind);
    const double time = res->end.t * T, x = res->end.x * L, theta = res->end.theta;
    int s = hsi_h5_write_names(g, "kind", &kind, 1) || hsi_h5_ds_vector(g, "time", 1, &time, "s") ||
            hsi_h5_ds_vector(g, "x", 1, &x, "m") || hsi_h5_ds_vector(g, "theta", 1, &theta, "rad") ||
            hsi_h5_index(g, "event", 1);
    H5Gclose(g);
    return s ? -1 : 0;
}

/* One extreme as two datasets: its value (scaled) and its time. */
static int write_extreme(hid_t g, const char *name, const hs_extreme *x, double scale, const char *units, double T)
{
    char tn[64];
    snprintf(tn, sizeof tn, "%s_time", name);
    return hsi_h5_ds_double(g, name, x->value * scale, units) || hsi_h5_ds_double(g, tn, x->t * T, "s");
}

/* The extremes at each probe: value and time vectors. */
static int write_probe_extremes(hid_t g, const char *name, const hs_extreme *x, size_t n, double T)
{
    double v[HS_RUN_PROBES_MAX], t[HS_RUN_PROBES_MAX];
    char tn[64];
    for (size_t i = 0; i < n; i++) v[i] = x[i].value, t[i] = x[i].t * T;
    snprintf(tn, sizeof tn, "%s_time", name);
    return hsi_h5_ds_vector(g, name, n, v, "1") || hsi_h5_ds_vector(g, tn, n, t, "s");
}

/* The run's peaks (run.h, hs_run_peaks) in SI. */
static int write_peaks(const hs_run_writer *w, const hs_run_result *res, double T, double L, double P)
{
    hid_t g = H5Gcreate2(w->file, "peaks", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    const hs_run_peaks *k = &res->peaks;
    const size_t np = w->elastic ? k->n_probes : 0;
    int s = hsi_h5_attr_str(g, "strains", k->located ? "located" : "at outputs") ||
            hsi_h5_attr_str(g, "series", w->series >= 0 ? "yes" : "no") ||
            write_extreme(g, "wetting_margin", &k->margin, 1.0, "1", T) ||
            write_extreme(g, "force", &k->force, P * L, "N/m", T) ||
            write_extreme(g, "centre_pressure", &k->centre_pressure, P, "Pa", T) ||
            write_extreme(g, "contact_half_width", &k->contact, L, "m", T);
    if (!s && w->elastic && w->modes >= 2) s = hsi_h5_ds_double(g, "mode_tail", k->mode_tail, "1");
    if (!s && w->elastic && w->modes >= 2) s = write_extreme(g, "modal_a2", &k->ovalisation, L, "m", T);
    if (!s && np > 0)
        s = hsi_h5_ds_vector(g, "probe_angle", np, w->probes_deg, "degree") ||
            write_probe_extremes(g, "strain_inner_max", k->inner_max, np, T) ||
            write_probe_extremes(g, "strain_inner_min", k->inner_min, np, T) ||
            write_probe_extremes(g, "strain_outer_max", k->outer_max, np, T) ||
            write_probe_extremes(g, "strain_outer_min", k->outer_min, np, T);
    H5Gclose(g);
    return s ? -1 : 0;
}

int hs_run_writer_finish(hs_run_writer *w, const hs_run_result *res, const double *y, size_t ny, char *msg,
                         size_t msglen)
{
    errno = 0;
    double T = 0.0, L = 0.0, P = 0.0;
    {
        hid_t g = H5Gopen2(w->file, "parameters", H5P_DEFAULT), d;
        d = H5Dopen2(g, "time_scale", H5P_DEFAULT);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &T);
        H5Dclose(d);
        d = H5Dopen2(g, "length_scale", H5P_DEFAULT);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &L);
        H5Dclose(d);
        d = H5Dopen2(g, "pressure_scale", H5P_DEFAULT);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &P);
        H5Dclose(d);
        H5Gclose(g);
    }
    int s = flush_rows(w) || write_solver(w->file, res, T, L) || write_events(w->file, res, T, L) ||
            hsi_h5_ds_vector(w->file, "final_state", ny, y, "1") || hsi_h5_index(w->file, "state", ny) ||
            hsi_h5_ds_double(w->file, "max_penetration", (1.0 - res->min_gap) * L, "m") || write_peaks(w, res, T, L, P);
    for (int i = 0; i < NCOL; i++)
        if (w->col[i].ds >= 0) H5Dclose(w->col[i].ds), w->col[i].ds = -1;
    for (int i = 0; w->snap_group >= 0 && i < 5; i++) H5Dclose(w->snap_ds[i]);
    if (w->snap_group >= 0) H5Gclose(w->snap_group), w->snap_group = -1;
    if (w->series >= 0) H5Gclose(w->series), w->series = -1;
    if (H5Fclose(w->file) < 0) s = 1;
    w->file = -1;
    return s ? hsi_h5_fail(msg, msglen, "cannot write the scratch file", w->path) : HS_SUCCESS;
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
