/* /study: the study as one table, one row per run (study_table.h; layout in docs/output.md).
 * Each column is a dataset along the dimension `run` (chunked, unlimited), the strains' peaks
 * along `probe_angle` too; both are dimension scales, so that netCDF-4 readers (xarray's
 * engines) name the dimensions. A row is rewritten in place by its index, so a commit costs the
 * same whatever the number of runs. */
#include "study_table.h"

#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5util.h"
#include "hydroshell/validity.h"
#include "keys.h"
#include "output_impl.h"

/* Rows per chunk: a commit rewrites one chunk of each column, so small ones keep it cheap. */
#define ROWS 64
/* The most rows held in memory before they are written (a row takes about 4 KiB). */
#define STAGED_MAX 1024
/* Probe angles per chunk of the (run x probe_angle) columns. */
#define ANGLES 4

typedef struct study_row {
    size_t index; /* its row */
    char run[HS_NAME_MAX], material[32], flow[32], motion[32], structure[32], integrator[32], key[HS_KEY_LEN];
    char status[32], regime[32], end_event[32], hints[128], hint_reasons[2048];
    double youngs_modulus, poisson_ratio, shell_density, water_density, thickness, radius, depth, velocity, modes;
    double end_time, contact_half_width, penetration, centre_pressure_max, force_max, ovalisation_max;
    double contact_angle_max, mode_tail;
    signed char hint_contact_angle, hint_ovalisation, hint_modes, hint_validity_limit;
    int n_probes;
    double probe[HS_PROBES_MAX]; /* degree */
    double strain_inner_peak[HS_PROBES_MAX], strain_outer_peak[HS_PROBES_MAX];
    double strain_inner_peak_time[HS_PROBES_MAX], strain_outer_peak_time[HS_PROBES_MAX];
} study_row;

typedef enum { COL_STR, COL_NUM, COL_HINT, COL_PROBE } col_kind;
typedef struct column {
    const char *name;
    col_kind kind;
    size_t offset;
    const char *units, *long_name;
} column;

#define STR(m, l)                                   \
    {                                               \
#m, COL_STR, offsetof(study_row, m), "1", l \
    }
#define NUM(m, u, l)                              \
    {                                             \
#m, COL_NUM, offsetof(study_row, m), u, l \
    }
#define HINT(m, l)                                   \
    {                                                \
#m, COL_HINT, offsetof(study_row, m), "1", l \
    }
#define PROBE(m, u, l)                              \
    {                                               \
#m, COL_PROBE, offsetof(study_row, m), u, l \
    }
/* In the order a reader lists them (the group tracks creation order); `run` first, the scale. */
static const column columns[] = {
    STR(run, "run name"),
    STR(material, "shell material"),
    STR(flow, "flow model"),
    STR(motion, "impact motion"),
    STR(structure, "structure model"),
    STR(integrator, "time integrator"),
    STR(key, "run key: digest of the inputs that decide its results"),
    NUM(youngs_modulus, "Pa", "Young's modulus of the shell"),
    NUM(poisson_ratio, "1", "Poisson's ratio of the shell"),
    NUM(shell_density, "kg m-3", "density of the shell"),
    NUM(water_density, "kg m-3", "density of the water"),
    NUM(thickness, "m", "shell thickness h0"),
    NUM(radius, "m", "shell radius R'"),
    NUM(depth, "m", "water depth h'"),
    NUM(velocity, "m s-1", "impact velocity V"),
    NUM(modes, "1", "number of modes N"),
    STR(status, "run status"),
    STR(regime, "regime"),
    STR(end_event, "terminal event"),
    NUM(end_time, "s", "time of the terminal event"),
    NUM(contact_half_width, "m", "contact half-width c at the end"),
    NUM(penetration, "m", "deepest point below the undisturbed surface"),
    PROBE(strain_inner_peak, "1", "peak inner strain (signed, of larger magnitude)"),
    PROBE(strain_inner_peak_time, "s", "time of the peak inner strain"),
    PROBE(strain_outer_peak, "1", "peak outer strain (signed, of larger magnitude)"),
    PROBE(strain_outer_peak_time, "s", "time of the peak outer strain"),
    NUM(centre_pressure_max, "Pa", "largest pressure at the centre"),
    NUM(force_max, "N m-1", "largest vertical force per unit length"),
    NUM(ovalisation_max, "1", "largest |a_2| over the radius"),
    NUM(contact_angle_max, "rad", "largest contact angle c/R'"),
    NUM(mode_tail, "1", "share of the curvature in the top quarter of the modes"),
    HINT(hint_contact_angle, "validity hint: contact angle beyond the flow model's limit"),
    HINT(hint_ovalisation, "validity hint: ovalisation beyond small deflections"),
    HINT(hint_modes, "validity hint: too few modes"),
    HINT(hint_validity_limit, "validity hint: ended at the validity limit"),
    STR(hints, "validity hints set, space-separated"),
    STR(hint_reasons, "reasons of the validity hints"),
};
#define NCOLUMNS (sizeof columns / sizeof columns[0])

struct hsi_study {
    hsi_keys *rows; /* run name -> row */
    size_t n_rows;  /* rows the table holds once the staged ones are written */
    size_t n_file;  /* rows in the file */
    int have_table; /* /study exists */
    double *angles; /* the probe_angle scale in the file, sorted */
    size_t n_angles;
    study_row *staged;
    size_t n_staged, cap_staged;
    /* the group and its columns, open from the first write on (a commit then opens none) */
    hid_t group, ds[NCOLUMNS], angle;
    /* writes with a conversion buffer of a few rows: HDF5's default zeroes 1 MiB (and as much
     * again for the background) at every write of strings, which dwarfed the rest of a commit */
    hid_t dxpl;
};

void hsi_study_free(hsi_study *s)
{
    if (s == NULL) return;
    for (size_t c = 0; c < NCOLUMNS; c++)
        if (s->ds[c] >= 0) H5Dclose(s->ds[c]);
    if (s->angle >= 0) H5Dclose(s->angle);
    if (s->group >= 0) H5Gclose(s->group);
    if (s->dxpl >= 0) H5Pclose(s->dxpl);
    hsi_keys_free(s->rows);
    free(s->angles);
    free(s->staged);
    free(s);
}

/* ---- a row from its run group ---- */

/* The 1-D dataset `name` of g into v (n values exactly): 0, or -1 when it is not that. */
static int vector(hid_t g, const char *name, double *v, int n)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT), sp = d >= 0 ? H5Dget_space(d) : -1;
    const int s = sp < 0 || H5Sget_simple_extent_ndims(sp) != 1 || H5Sget_simple_extent_npoints(sp) != n ||
                  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return s ? -1 : 0;
}

/* The length of the 1-D dataset `name` of g (0 if absent or not one, or beyond max). */
static int length(hid_t g, const char *name, int max)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT), sp = d >= 0 ? H5Dget_space(d) : -1;
    const hssize_t n = sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 ? H5Sget_simple_extent_npoints(sp) : 0;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return n > 0 && n <= max ? (int)n : 0;
}

static hid_t open_group(hid_t loc, const char *name)
{
    return loc >= 0 && H5Lexists(loc, name, H5P_DEFAULT) > 0 ? H5Gopen2(loc, name, H5P_DEFAULT) : -1;
}

/* The signed extreme of larger magnitude of the strain `which` (strain_inner, strain_outer) at
 * each probe, and its time, as hydroshell info takes it. */
static void probe_peaks(hid_t pk, const char *which, int n, double *peak, double *when)
{
    double hi[HS_PROBES_MAX], lo[HS_PROBES_MAX], thi[HS_PROBES_MAX], tlo[HS_PROBES_MAX];
    char a[64], b[64], c[64], d[64];
    snprintf(a, sizeof a, "%s_max", which);
    snprintf(b, sizeof b, "%s_min", which);
    snprintf(c, sizeof c, "%s_max_time", which);
    snprintf(d, sizeof d, "%s_min_time", which);
    if (vector(pk, a, hi, n) || vector(pk, b, lo, n)) return;
    const int timed = !vector(pk, c, thi, n) && !vector(pk, d, tlo, n);
    for (int j = 0; j < n; j++) {
        const int low = fabs(lo[j]) > fabs(hi[j]);
        peak[j] = low ? lo[j] : hi[j];
        when[j] = !timed ? (double)NAN : low ? tlo[j] : thi[j];
    }
}

/* The row of run `name` of the group runs: what its group holds now ("" and NaN where it holds
 * nothing: a pending run, a group that cannot be opened). The outcomes and hints of completed
 * runs only. */
static void row_read(hid_t runs, const char *name, study_row *r)
{
    const size_t index = r->index;
    memset(r, 0, sizeof *r);
    r->index = index;
    snprintf(r->run, sizeof r->run, "%s", name);
    double *nums[] = {&r->youngs_modulus,
                      &r->poisson_ratio,
                      &r->shell_density,
                      &r->water_density,
                      &r->thickness,
                      &r->radius,
                      &r->depth,
                      &r->velocity,
                      &r->modes,
                      &r->end_time,
                      &r->contact_half_width,
                      &r->penetration,
                      &r->centre_pressure_max,
                      &r->force_max,
                      &r->ovalisation_max,
                      &r->contact_angle_max,
                      &r->mode_tail};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) *nums[i] = (double)NAN;
    for (int j = 0; j < HS_PROBES_MAX; j++)
        r->strain_inner_peak[j] = r->strain_outer_peak[j] = r->strain_inner_peak_time[j] =
            r->strain_outer_peak_time[j] = (double)NAN;
    r->hint_contact_angle = r->hint_ovalisation = r->hint_modes = r->hint_validity_limit = -1;
    hid_t g = open_group(runs, name);
    if (g < 0) return;
    hsi_h5_read_attr_str(g, "status", r->status, sizeof r->status);
    hsi_h5_read_attr_str(g, "regime", r->regime, sizeof r->regime);
    hsi_h5_read_attr_str(g, "end_event", r->end_event, sizeof r->end_event);
    hsi_h5_read_attr_str(g, "key", r->key, sizeof r->key);
    if (hsi_h5_read_attr_double(g, "end_time", &r->end_time)) r->end_time = (double)NAN;
    hid_t p = open_group(g, "parameters");
    if (p >= 0) {
        hsi_h5_read_attr_str(p, "material", r->material, sizeof r->material);
        hsi_h5_read_attr_str(p, "flow", r->flow, sizeof r->flow);
        hsi_h5_read_attr_str(p, "motion", r->motion, sizeof r->motion);
        hsi_h5_read_attr_str(p, "structure", r->structure, sizeof r->structure);
        r->youngs_modulus = hsi_h5_scalar(p, "youngs_modulus");
        r->poisson_ratio = hsi_h5_scalar(p, "poisson_ratio");
        r->shell_density = hsi_h5_scalar(p, "shell_density");
        r->water_density = hsi_h5_scalar(p, "water_density");
        r->thickness = hsi_h5_scalar(p, "thickness");
        r->radius = hsi_h5_scalar(p, "radius");
        r->depth = hsi_h5_scalar(p, "depth");
        r->velocity = hsi_h5_scalar(p, "velocity");
        r->modes = hsi_h5_scalar(p, "modes");
    }
    hid_t sv = open_group(g, "solver");
    if (sv >= 0) {
        hsi_h5_read_attr_str(sv, "integrator", r->integrator, sizeof r->integrator);
        H5Gclose(sv);
    }
    if (strcmp(r->status, hs_run_status_name(HS_RUN_COMPLETED)) == 0) {
        /* c at the end: the last sample, else the state's last entry (model.h: c ends every
         * layout), nondimensional in units of h' */
        hid_t se = open_group(g, "series");
        r->contact_half_width = hsi_h5_last(se, "contact_half_width");
        if (se >= 0) H5Gclose(se);
        if (isnan(r->contact_half_width))
            r->contact_half_width = hsi_h5_last(g, "final_state") * hsi_h5_scalar(p, "length_scale");
        r->penetration = hsi_h5_scalar(g, "max_penetration");
        hid_t pk = open_group(g, "peaks");
        if (pk >= 0) {
            const int n = length(pk, "probe_angle", HS_PROBES_MAX);
            if (n > 0 && !vector(pk, "probe_angle", r->probe, n)) {
                r->n_probes = n;
                probe_peaks(pk, "strain_inner", n, r->strain_inner_peak, r->strain_inner_peak_time);
                probe_peaks(pk, "strain_outer", n, r->strain_outer_peak, r->strain_outer_peak_time);
            }
            r->centre_pressure_max = hsi_h5_scalar(pk, "centre_pressure");
            r->force_max = hsi_h5_scalar(pk, "force");
            H5Gclose(pk);
        }
        const hs_validity v = hsi_run_validity(g, r->contact_half_width);
        r->ovalisation_max = v.ovalisation;
        r->mode_tail = v.mode_tail;
        r->contact_angle_max = v.contact_angle;
        unsigned known = 0;
        const unsigned set = hs_validity_hints(&v, &known);
        signed char *flag[HS_HINT_COUNT] = {&r->hint_contact_angle, &r->hint_ovalisation, &r->hint_modes,
                                            &r->hint_validity_limit};
        const unsigned bit[HS_HINT_COUNT] = {HS_HINT_CONTACT_ANGLE, HS_HINT_OVALISATION, HS_HINT_MODES,
                                             HS_HINT_VALIDITY_LIMIT};
        for (int k = 0; k < HS_HINT_COUNT; k++) *flag[k] = !(known & bit[k]) ? -1 : (set & bit[k]) ? 1 : 0;
        hs_hint_names(set, r->hints, sizeof r->hints);
        hs_validity_reasons(&v, set, r->hint_reasons, sizeof r->hint_reasons);
    }
    if (p >= 0) H5Gclose(p);
    H5Gclose(g);
}

/* ---- the table in the file ---- */

static hid_t file_type(col_kind k)
{
    return k == COL_STR ? hsi_h5_str_type() : H5Tcopy(k == COL_HINT ? H5T_STD_I8LE : H5T_IEEE_F64LE);
}

static hid_t create_column(hid_t g, const char *name, col_kind kind, int rank, const char *units, const char *long_name)
{
    hsize_t dims[2] = {0, 0}, maxd[2] = {H5S_UNLIMITED, H5S_UNLIMITED}, chunk[2] = {ROWS, ANGLES};
    if (strcmp(name, "probe_angle") == 0) chunk[0] = ANGLES;
    hid_t sp = H5Screate_simple(rank, dims, maxd), pl = H5Pcreate(H5P_DATASET_CREATE), t = file_type(kind);
    H5Pset_chunk(pl, rank, chunk);
    /* HDF5 puts no filter on variable-length strings */
    if (kind != COL_STR) H5Pset_fletcher32(pl);
    const double nan = (double)NAN;
    const signed char unknown = -1;
    if (kind == COL_HINT) H5Pset_fill_value(pl, H5T_NATIVE_SCHAR, &unknown);
    if (kind == COL_NUM || kind == COL_PROBE) H5Pset_fill_value(pl, H5T_NATIVE_DOUBLE, &nan);
    hid_t d = H5Dcreate2(g, name, t, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    if (d >= 0 && (hsi_h5_attr_str(d, "units", units) || hsi_h5_attr_str(d, "long_name", long_name))) {
        H5Dclose(d);
        d = -1;
    }
    H5Tclose(t);
    H5Pclose(pl);
    H5Sclose(sp);
    return d;
}

/* An empty /study: every column, `run` and `probe_angle` the scales of their dimensions. */
static int table_create(hid_t file)
{
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    hid_t g = H5Gcreate2(file, "study", H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    if (g < 0) return -1;
    int s = hsi_h5_attr_str(g, "description",
                            "one row per run of /runs, derived from the runs (docs/output.md, \"study/\")");
    hid_t run = s ? -1 : create_column(g, "run", COL_STR, 1, "1", "run name");
    hid_t angle = run < 0 ? -1 : create_column(g, "probe_angle", COL_NUM, 1, "degree", "probe angle");
    s = s || run < 0 || angle < 0 || H5DSset_scale(run, "run") < 0 || H5DSset_scale(angle, "probe_angle") < 0;
    for (size_t i = 1; !s && i < NCOLUMNS; i++) {
        const column *c = &columns[i];
        hid_t d = create_column(g, c->name, c->kind, c->kind == COL_PROBE ? 2 : 1, c->units, c->long_name);
        s = d < 0 || H5DSattach_scale(d, run, 0) < 0 || (c->kind == COL_PROBE && H5DSattach_scale(d, angle, 1) < 0);
        if (d >= 0) H5Dclose(d);
    }
    if (angle >= 0) H5Dclose(angle);
    if (run >= 0) H5Dclose(run);
    H5Gclose(g);
    return s ? -1 : 0;
}

typedef struct listing {
    char **v;
    size_t n, cap;
} listing;

static herr_t list_one(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g, (void)info;
    listing *l = data;
    if (l->n == l->cap) {
        const size_t cap = l->cap ? 2 * l->cap : 64;
        char **v = realloc(l->v, cap * sizeof *v);
        if (v == NULL) return -1;
        l->v = v, l->cap = cap;
    }
    return (l->v[l->n] = strdup(name)) != NULL ? (l->n++, 0) : -1;
}

/* The names of /runs in creation order (NULL when they cannot be listed). */
static char **list_runs(hid_t runs, size_t *n)
{
    listing l = {0};
    *n = 0;
    if (H5Literate(runs, H5_INDEX_CRT_ORDER, H5_ITER_INC, NULL, list_one, &l) < 0 ||
        (l.v == NULL && !(l.v = malloc(sizeof *l.v)))) {
        hsi_h5_free_names(l.v, l.n);
        return NULL;
    }
    *n = l.n;
    return l.v;
}

/* The state of o's table, read once: its rows are /runs' names in creation order where the
 * table holds as many (every change writes both in one flush); otherwise it is rebuilt. */
static hsi_study *study_load(hs_output *o, int rebuild)
{
    if (o->study) return o->study;
    hsi_study *s = calloc(1, sizeof *s);
    if (s) {
        s->group = s->angle = -1;
        for (size_t c = 0; c < NCOLUMNS; c++) s->ds[c] = -1;
        s->dxpl = H5Pcreate(H5P_DATASET_XFER);
    }
    if (s == NULL || s->dxpl < 0 || H5Pset_buffer(s->dxpl, 4096, NULL, NULL) < 0 ||
        (s->rows = hsi_keys_alloc()) == NULL) {
        hsi_study_free(s);
        return NULL;
    }
    size_t n = 0;
    char **names = list_runs(o->runs, &n);
    if (names == NULL) {
        hsi_study_free(s);
        return NULL;
    }
    hsize_t rows = 0, na = 0;
    int sound = !rebuild && H5Lexists(o->file, "study", H5P_DEFAULT) > 0;
    hid_t g = sound ? H5Gopen2(o->file, "study", H5P_DEFAULT) : -1;
    hid_t d = g >= 0 && H5Lexists(g, "run", H5P_DEFAULT) > 0 ? H5Dopen2(g, "run", H5P_DEFAULT) : -1;
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    sound = sound && sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 &&
            H5Sget_simple_extent_dims(sp, &rows, NULL) == 1 && rows == n;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    if (sound) {
        na = (hsize_t)length(g, "probe_angle", 1 << 20);
        s->angles = malloc((na + 1) * sizeof *s->angles);
        sound = s->angles && (na == 0 || !vector(g, "probe_angle", s->angles, (int)na));
        s->n_angles = (size_t)na;
    }
    if (g >= 0) H5Gclose(g);
    if (!sound) {
        /* a table of another count, or none (a file from before it): made again from the runs */
        if (H5Lexists(o->file, "study", H5P_DEFAULT) > 0 && H5Ldelete(o->file, "study", H5P_DEFAULT) < 0) {
            hsi_h5_free_names(names, n);
            hsi_study_free(s);
            return NULL;
        }
        free(s->angles);
        s->angles = NULL;
        s->n_angles = 0;
    }
    s->have_table = sound;
    s->n_file = sound ? n : 0;
    o->study = s;
    int bad = 0;
    for (size_t i = 0; !bad && i < n; i++) {
        if (strlen(names[i]) >= HS_NAME_MAX) continue; /* not a run's name: no row */
        if (sound) {
            bad = hsi_keys_add(s->rows, names[i], names[i], (int)i);
            s->n_rows = i + 1;
        } else {
            bad = hsi_study_put(o, names[i]);
        }
    }
    hsi_h5_free_names(names, n);
    return bad ? NULL : s;
}

int hsi_study_put(hs_output *o, const char *name)
{
    hsi_study *s = study_load(o, 0);
    if (s == NULL || strlen(name) >= HS_NAME_MAX) return s == NULL ? -1 : 0;
    int tag = -1;
    if (hsi_keys_find(s->rows, name, NULL, &tag) == NULL) {
        tag = (int)s->n_rows++;
        if (hsi_keys_add(s->rows, name, name, tag)) return -1;
    }
    /* the row staged last for this index is the one written */
    if (s->n_staged == s->cap_staged) {
        const size_t cap = s->cap_staged ? 2 * s->cap_staged : 8;
        study_row *v = realloc(s->staged, cap * sizeof *v);
        if (v == NULL) return -1;
        s->staged = v, s->cap_staged = cap;
    }
    study_row *r = &s->staged[s->n_staged++];
    r->index = (size_t)tag;
    row_read(o->runs, name, r);
    /* a study of many runs declared at once is written a block at a time, not held whole */
    return s->n_staged >= STAGED_MAX ? hsi_study_sync(o) : 0;
}

int hsi_study_rebuild(hs_output *o)
{
    hsi_study_free(o->study);
    o->study = NULL;
    return study_load(o, 1) ? 0 : -1;
}

static int by_index(const void *a, const void *b)
{
    const study_row *x = a, *y = b;
    if (x->index != y->index) return x->index < y->index ? -1 : 1;
    /* the later staging of one row wins: qsort is not stable, so the address decides */
    return x < y ? -1 : x > y;
}

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static long angle_at(const double *v, size_t n, double a)
{
    for (size_t i = 0; i < n; i++)
        if (v[i] == a) return (long)i;
    return -1;
}

/* The probe angles of the staged rows joined to the table's: where that adds any, the scale
 * grows and the (run x probe_angle) columns already written are laid out again. */
static int grow_angles(hsi_study *s)
{
    size_t m = s->n_angles, cap = m + 1;
    double *u = malloc(cap * sizeof *u);
    if (u == NULL) return -1;
    if (m) memcpy(u, s->angles, m * sizeof *u);
    for (size_t i = 0; i < s->n_staged; i++)
        for (int j = 0; j < s->staged[i].n_probes; j++) {
            const double a = s->staged[i].probe[j];
            if (isnan(a) || angle_at(u, m, a) >= 0) continue;
            if (m == cap) {
                double *v = realloc(u, 2 * cap * sizeof *v);
                if (v == NULL) {
                    free(u);
                    return -1;
                }
                u = v, cap *= 2;
            }
            u[m++] = a;
        }
    if (m == s->n_angles) {
        free(u);
        return 0;
    }
    qsort(u, m, sizeof *u, by_value);
    int bad = 0;
    const size_t n = s->n_file, old = s->n_angles;
    double *from = n && old ? malloc(n * old * sizeof *from) : NULL, *to = n ? malloc(n * m * sizeof *to) : NULL;
    if ((n && old && from == NULL) || (n && to == NULL)) bad = 1;
    for (size_t c = 0; !bad && c < NCOLUMNS; c++) {
        if (columns[c].kind != COL_PROBE) continue;
        const hid_t d = s->ds[c];
        bad = from && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, from) < 0;
        const hsize_t dims[2] = {n, m};
        if (!bad) bad = H5Dset_extent(d, dims) < 0;
        for (size_t i = 0; !bad && i < n * m; i++) to[i] = (double)NAN;
        for (size_t j = 0; !bad && from && j < old; j++) {
            const long k = angle_at(u, m, s->angles[j]);
            for (size_t i = 0; i < n; i++) to[i * m + (size_t)k] = from[i * old + j];
        }
        if (!bad && n) bad = H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, to) < 0;
    }
    free(from);
    free(to);
    const hsize_t dm = m;
    if (!bad)
        bad = H5Dset_extent(s->angle, &dm) < 0 ||
              H5Dwrite(s->angle, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, u) < 0;
    if (bad) {
        free(u);
        return -1;
    }
    free(s->angles);
    s->angles = u;
    s->n_angles = m;
    return 0;
}

/* Rows r[0..k) (consecutive indices) into column c. */
static int write_block(hid_t d, const column *c, const study_row *r, size_t k, const hsi_study *s, void *buf)
{
    const size_t m = s->n_angles;
    const int rank = c->kind == COL_PROBE ? 2 : 1;
    if (rank == 2 && m == 0) return 0;
    hsize_t off[2] = {r[0].index, 0}, count[2] = {k, m};
    hid_t fs = H5Dget_space(d), ms = H5Screate_simple(rank, count, NULL), mt = -1;
    for (size_t i = 0; i < k; i++) {
        const char *at = (const char *)&r[i] + c->offset;
        if (c->kind == COL_STR) ((const char **)buf)[i] = at;
        if (c->kind == COL_NUM) ((double *)buf)[i] = *(const double *)(const void *)at;
        if (c->kind == COL_HINT) ((signed char *)buf)[i] = *(const signed char *)at;
        if (c->kind == COL_PROBE) {
            double *row = (double *)buf + i * m;
            for (size_t j = 0; j < m; j++) row[j] = (double)NAN;
            for (int j = 0; j < r[i].n_probes; j++) {
                const long a = angle_at(s->angles, m, r[i].probe[j]);
                if (a >= 0) row[a] = ((const double *)(const void *)at)[j];
            }
        }
    }
    mt = c->kind == COL_STR ? hsi_h5_str_type() : H5Tcopy(c->kind == COL_HINT ? H5T_NATIVE_SCHAR : H5T_NATIVE_DOUBLE);
    const int bad = fs < 0 || ms < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, off, NULL, count, NULL) < 0 ||
                    H5Dwrite(d, mt, ms, fs, s->dxpl, buf) < 0;
    H5Tclose(mt);
    if (ms >= 0) H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    return bad ? -1 : 0;
}

/* What writing the staged rows may add to the file, reserved before it (docs/output.md,
 * "Crash safety"): the table's headers when it is new, the rows' strings in the global heap
 * (a new collection at most), the chunks that the rows beyond the written ones start, the
 * strain columns laid out again where a staged probe angle is new, and room for the headers'
 * and chunk indexes' growth. */
static unsigned long long sync_bytes(const hsi_study *s)
{
    unsigned long long bytes = ((unsigned long long)32 << 10) + (s->have_table ? 0 : (unsigned long long)64 << 10);
    size_t last = s->n_file, grow = 0;
    for (size_t i = 0; i < s->n_staged; i++) {
        const study_row *r = &s->staged[i];
        for (size_t c = 0; c < NCOLUMNS; c++)
            if (columns[c].kind == COL_STR) bytes += 32 + strlen((const char *)r + columns[c].offset);
        if (r->index + 1 > last) last = r->index + 1;
        for (int j = 0; j < r->n_probes; j++) grow += angle_at(s->angles, s->n_angles, r->probe[j]) < 0;
    }
    bytes += 4096;
    const size_t m = s->n_angles + grow, chunks = (last + ROWS - 1) / ROWS - (s->n_file + ROWS - 1) / ROWS;
    for (size_t c = 0; c < NCOLUMNS; c++) {
        const col_kind k = columns[c].kind;
        const unsigned long long row = k == COL_STR    ? 16
                                       : k == COL_HINT ? 1
                                       : k == COL_NUM  ? 8
                                                       : 8 * ANGLES * ((m + ANGLES - 1) / ANGLES);
        bytes += (chunks + 1) * ROWS * row;
    }
    if (grow) bytes += (unsigned long long)s->n_file * m * 8 * 4 * 2;
    return bytes;
}

int hsi_study_sync(hs_output *o)
{
    hsi_study *s = study_load(o, 0);
    if (s == NULL) return -1;
    if (s->have_table && s->n_staged == 0) return 0;
    errno = 0;
    if (hsi_h5_reserve(o->file, sync_bytes(s))) return -1;
    if (!s->have_table) {
        if (table_create(o->file)) return -1;
        s->have_table = 1;
    }
    if (s->group < 0 && (s->group = H5Gopen2(o->file, "study", H5P_DEFAULT)) < 0) return -1;
    for (size_t c = 0; c < NCOLUMNS; c++)
        if (s->ds[c] < 0 && (s->ds[c] = H5Dopen2(s->group, columns[c].name, H5P_DEFAULT)) < 0) return -1;
    if (s->angle < 0 && (s->angle = H5Dopen2(s->group, "probe_angle", H5P_DEFAULT)) < 0) return -1;
    int bad = grow_angles(s);
    /* the latest staging of each row, in row order */
    size_t k = 0;
    if (!bad && s->n_staged) {
        qsort(s->staged, s->n_staged, sizeof *s->staged, by_index);
        for (size_t i = 0; i < s->n_staged; i++) {
            if (k && s->staged[k - 1].index == s->staged[i].index)
                s->staged[k - 1] = s->staged[i];
            else
                s->staged[k++] = s->staged[i];
        }
    }
    const size_t rows = k && s->staged[k - 1].index + 1 > s->n_file ? s->staged[k - 1].index + 1 : s->n_file;
    for (size_t c = 0; !bad && rows > s->n_file && c < NCOLUMNS; c++) {
        const hsize_t dims[2] = {rows, s->n_angles};
        bad = H5Dset_extent(s->ds[c], dims) < 0;
    }
    const size_t width = s->n_angles > 1 ? s->n_angles : 1;
    void *buf = bad || k == 0 ? NULL : malloc(k * width * sizeof(double) + k * sizeof(char *));
    if (!bad && k && buf == NULL) bad = 1;
    for (size_t i = 0; !bad && i < k;) {
        size_t j = i + 1;
        while (j < k && s->staged[j].index == s->staged[j - 1].index + 1) j++;
        for (size_t c = 0; !bad && c < NCOLUMNS; c++)
            bad = write_block(s->ds[c], &columns[c], s->staged + i, j - i, s, buf);
        i = j;
    }
    free(buf);
    if (bad) return -1;
    s->n_file = rows;
    s->n_staged = 0;
    return 0;
}
