/* Batches into HDF5: the file read back with the HDF5 C API and checked against the library
 * and against closed forms (the rigid circle's centre moves at -V t), and the batch's
 * promises: failures recorded while the batch goes on, no silent overwrite, resume, interrupt. */
#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "harness.h"
#include "hydroshell/io.h"

static char dir[64];

static const char *config_text =
    "defaults = {\n"
    "  model = { modes = 8; };\n"
    "  solver = { linear_solver = \"klu\"; end_time = \"1 ms\"; };\n"
    "  output = { sample_interval = \"0.05 ms\"; probe_angles = [\"0 deg\", \"20 deg\"];\n"
    "             snapshot_times = [\"0.5 ms\"]; snapshot_points = 11; };\n"
    "};\n"
    "runs = (\n"
    "  { name = \"elastic\"; },\n"
    "  { name = \"rigid\"; model = { structure = \"rigid\"; }; solver = { linear_solver = \"dense\"; }; },\n"
    "  { name = \"fails\"; solver = { integrator = \"cvode\"; max_steps = 3; }; },\n"
    "  { name = \"after\"; model = { modes = 4; }; impact = { motion = \"constant_velocity\"; };\n"
    "    solver = { end_time = \"0.3 ms\"; }; output = { snapshot_times = [\"0.2 ms\"]; }; }\n"
    ");\n";

static char *path_in(const char *name)
{
    static char p[4][256];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

static int exists(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0;
}

static void read_attr(hid_t loc, const char *name, char *out, size_t len)
{
    out[0] = '\0';
    if (H5Aexists(loc, name) <= 0) return;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    char *v = NULL;
    if (H5Aread(a, t, &v) >= 0 && v) snprintf(out, len, "%s", v);
    if (v) H5free_memory(v);
    H5Aclose(a);
    H5Tclose(t);
}

/* A whole dataset as doubles (malloc'd), its element count in *n. */
static double *read_all(hid_t loc, const char *name, size_t *n)
{
    *n = 0;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return NULL;
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT), sp = H5Dget_space(d);
    const hssize_t count = H5Sget_simple_extent_npoints(sp);
    double *v = malloc((size_t)(count > 0 ? count : 1) * sizeof *v);
    if (v && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0) *n = (size_t)count;
    H5Sclose(sp);
    H5Dclose(d);
    return v;
}

typedef struct visit_ctx {
    int datasets, without_units;
} visit_ctx;

static herr_t visit(hid_t obj, const char *name, const H5O_info_t *info, void *data)
{
    visit_ctx *v = data;
    if (info->type != H5O_TYPE_DATASET) return 0;
    v->datasets++;
    hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
    if (H5Aexists(d, "units") <= 0) {
        printf("  no units: %s\n", name);
        v->without_units++;
    }
    H5Dclose(d);
    return 0;
}

typedef struct order_ctx {
    char names[8][64];
    int n;
} order_ctx;

static herr_t list_runs(hid_t g, const char *name, const H5L_info_t *li, void *data)
{
    (void)g, (void)li;
    order_ctx *o = data;
    if (o->n < 8) snprintf(o->names[o->n++], 64, "%s", name);
    return 0;
}

/* The samples the library produces for a case, taken here by an observer of our own. */
typedef struct lib_series {
    int n;
    double t[64], c[64], strain20[64];
    const hs_case *cs;
} lib_series;

static int observe(void *ctx, double t, const double *y, hs_model *m)
{
    lib_series *s = ctx;
    if (s->n >= 64) return 1;
    const hs_layout l = hs_model_layout(m);
    s->t[s->n] = t;
    s->c[s->n] = hs_model_flow(m)->c;
    s->strain20[s->n] = hs_strain_at(hs_model_nondim(m), &l, y, s->cs->probe_angles[1]).inner;
    s->n++;
    return 0;
}

/* Provenance attributes and the config text at the root. */
static void check_provenance(ht *t, hid_t f)
{
    char a[4096];
    static const char *const root_attrs[] = {"program", "version",      "git_commit",
                                             "created", "hdf5_version", "sundials_version"};
    for (size_t i = 0; i < 6; i++) {
        read_attr(f, root_attrs[i], a, sizeof a);
        ht_check(t, a[0] != '\0', "root attribute %s = \"%s\"", root_attrs[i], a);
    }
    read_attr(f, "version", a, sizeof a);
    ht_check(t, strcmp(a, HS_VERSION) == 0, "version attribute is HS_VERSION");
    hid_t d = H5Dopen2(f, "config", H5P_DEFAULT), ty = H5Tcopy(H5T_C_S1);
    H5Tset_size(ty, H5T_VARIABLE);
    H5Tset_cset(ty, H5T_CSET_UTF8);
    char *text = NULL;
    H5Dread(d, ty, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
    ht_check(t, text && strcmp(text, config_text) == 0, "/config holds the config text verbatim");
    if (text) H5free_memory(text);
    H5Tclose(ty);
    H5Dclose(d);
}

/* The runs in order, with units everywhere and the status, regime and event each should have. */
static void check_runs(ht *t, hid_t f, hid_t runs)
{
    order_ctx o = {.n = 0};
    H5Literate(runs, H5_INDEX_CRT_ORDER, H5_ITER_INC, NULL, list_runs, &o);
    ht_check(t,
             o.n == 4 && !strcmp(o.names[0], "elastic") && !strcmp(o.names[1], "rigid") &&
                 !strcmp(o.names[2], "fails") && !strcmp(o.names[3], "after"),
             "runs in the config's order (creation order)");
    visit_ctx v = {0, 0};
    H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &v);
    ht_check(t, v.datasets > 100 && v.without_units == 0, "every one of %d datasets has a units attribute", v.datasets);
    static const struct {
        const char *run, *status, *regime, *event;
    } want[] = {{"elastic", "completed", "time_limit", "end_time"},
                {"rigid", "completed", "time_limit", "end_time"},
                {"fails", "failed", "failed", "failure"},
                {"after", "completed", "time_limit", "end_time"}};
    for (size_t i = 0; i < 4; i++) {
        hid_t g = H5Gopen2(runs, want[i].run, H5P_DEFAULT);
        char s[64], r[64], e[64];
        read_attr(g, "status", s, sizeof s);
        read_attr(g, "regime", r, sizeof r);
        read_attr(g, "end_event", e, sizeof e);
        ht_check(t, !strcmp(s, want[i].status) && !strcmp(r, want[i].regime) && !strcmp(e, want[i].event),
                 "%s: status %s, regime %s, end event %s", want[i].run, s, r, e);
        H5Gclose(g);
    }
    char a[4096];
    hid_t g = H5Gopen2(runs, "fails", H5P_DEFAULT);
    read_attr(g, "message", a, sizeof a);
    ht_check(t, strstr(a, "CVODE") != NULL, "the failed run keeps the solver's message: %s", a);
    H5Gclose(g);
}

/* The elastic run's series, scales, snapshot and parameters against the library, sampled by the
 * test's own observer. */
static void check_elastic(ht *t, hid_t runs, const hs_case *cs)
{
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    char msg[256];
    hs_case_setup(cs, &nd, &ro, &dt, snaps, NULL, msg, sizeof msg);
    ro.snapshot_times = NULL, ro.n_snapshot_times = 0;
    hs_model *m;
    hs_model_alloc(&nd, &cs->model, &m, msg, sizeof msg);
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    lib_series ls = {.n = 0, .cs = cs};
    hs_run_result res;
    hs_run(m, &ro, dt, observe, &ls, y, &res);
    hid_t se = H5Gopen2(runs, "elastic/series", H5P_DEFAULT);
    size_t nt, nc, ne, ntn;
    double *time = read_all(se, "time", &nt), *c = read_all(se, "contact_half_width", &nc);
    double *ein = read_all(se, "strain_inner", &ne), *tnd = read_all(se, "time_nd", &ntn);
    /* 1 ms at 0.05 ms: the start, 20 grid samples, the end (which is the 20th) */
    ht_check(t, nt == (size_t)ls.n && nc == nt && ne == 2 * nt, "%zu samples, as many as the library's %d", nt, ls.n);
    const double h = cs->params.depth, T = cs->params.depth / cs->params.velocity;
    double et = 0, ec = 0, ee = 0;
    for (size_t i = 0; i < nt && i < (size_t)ls.n; i++) {
        et = fmax(et, fabs(time[i] - ls.t[i] * T) / T);
        et = fmax(et, fabs(tnd[i] - ls.t[i]));
        ec = fmax(ec, fabs(c[i] - ls.c[i] * h) / h);
        ee = fmax(ee, fabs(ein[2 * i + 1] - ls.strain20[i]) / 1e-6);
    }
    ht_check(t, et < 1e-14, "time = time_nd h'/V, as the library's samples (err %.2g)", et);
    ht_check(t, ec < 1e-14, "contact_half_width = c h' (err %.2g)", ec);
    ht_check(t, ee < 1e-12, "strain_inner at the 20 deg probe (err %.2g microstrain)", ee);
    ht_close(t, time[nt - 1], 1e-3, 1e-12, 1, "the last sample is at end_time");
    /* dimension scales */
    hid_t dtime = H5Dopen2(se, "time", H5P_DEFAULT), dein = H5Dopen2(se, "strain_inner", H5P_DEFAULT);
    hid_t dprobe = H5Dopen2(se, "probe_angle", H5P_DEFAULT);
    ht_check(t, H5DSis_scale(dtime) > 0 && H5DSis_attached(dein, dtime, 0) > 0 && H5DSis_attached(dein, dprobe, 1) > 0,
             "time and probe_angle are dimension scales of strain_inner");
    size_t np;
    double *probe = read_all(se, "probe_angle", &np);
    ht_check(t, np == 2 && fabs(probe[1] - 20.0) < 1e-12, "probe_angle in degrees: 0, 20");
    H5Dclose(dtime), H5Dclose(dein), H5Dclose(dprobe);
    /* snapshot at 0.5 ms = the 10th grid sample: its last x is c there, its p(0) the centre pressure */
    hid_t sn = H5Gopen2(runs, "elastic/snapshots", H5P_DEFAULT);
    size_t ns, nx, npr, npc;
    double *stime = read_all(sn, "time", &ns), *sx = read_all(sn, "x", &nx), *sp = read_all(sn, "pressure", &npr);
    double *pc = read_all(se, "centre_pressure", &npc);
    ht_check(t, ns == 1 && nx == 11, "one snapshot of 11 points");
    if (ns == 1 && nx == 11 && nt > 11) {
        ht_close(t, stime[0], 0.5e-3, 1e-12, 1, "snapshot time");
        ht_close(t, sx[10], c[10], 1e-9, 1e-12, "snapshot's last x is the contact half-width");
        ht_close(t, sp[0], pc[10], 1e-7, 1.0, "snapshot's p(0) is the centre pressure");
    }
    free(stime), free(sx), free(sp), free(pc), free(probe);
    H5Gclose(sn);
    free(time), free(c), free(ein), free(tnd);
    H5Gclose(se);
    hid_t p = H5Gopen2(runs, "elastic/parameters", H5P_DEFAULT);
    size_t n1;
    double *th = read_all(p, "thickness", &n1);
    hid_t d = H5Dopen2(p, "thickness", H5P_DEFAULT);
    char a[64];
    read_attr(d, "units", a, sizeof a);
    ht_check(t, th && n1 == 1 && th[0] == 5.1e-3 && !strcmp(a, "m"), "parameters/thickness = 5.1e-3 m");
    H5Dclose(d);
    free(th);
    H5Gclose(p);
    free(y);
    hs_model_free(m);
}

/* The imposed speed writes the holding force (N/m); the free run does not. At the start, before
 * the shell deforms and with c/R about 2e-3, it is the pressure's resultant, the same as `force`
 * to O((c/R)^2). */
static void check_holding_force(ht *t, hid_t runs)
{
    hid_t sa = H5Gopen2(runs, "after/series", H5P_DEFAULT), sfree = H5Gopen2(runs, "elastic/series", H5P_DEFAULT);
    size_t nh, nf;
    double *hold = read_all(sa, "holding_force", &nh), *force = read_all(sa, "force", &nf);
    char u[32] = "";
    if (H5Lexists(sa, "holding_force", H5P_DEFAULT) > 0) {
        hid_t d = H5Dopen2(sa, "holding_force", H5P_DEFAULT);
        read_attr(d, "units", u, sizeof u);
        H5Dclose(d);
    }
    ht_check(t, nh > 2 && nh == nf && !strcmp(u, "N/m"), "imposed speed: series/holding_force, %zu samples, units %s",
             nh, u);
    ht_check(t, H5Lexists(sfree, "holding_force", H5P_DEFAULT) == 0, "free motion: no holding_force series");
    if (nh > 2 && nh == nf) ht_close(t, hold[0], force[0], 1e-4, 0, "holding force at t0 = the pressure's resultant");
    free(hold), free(force);
    H5Gclose(sa), H5Gclose(sfree);
}

/* The rigid circle: f(0, t) = -t, so centre_position = -V t exactly, and c = sqrt(6 R' V t) at
 * small t (the rigid-body start, docs/model.md). */
static void check_rigid(ht *t, hid_t runs, const hs_params *pr)
{
    hid_t rs = H5Gopen2(runs, "rigid/series", H5P_DEFAULT);
    size_t n1, n2, n3;
    double *rt = read_all(rs, "time", &n1), *rc = read_all(rs, "centre_position", &n2);
    double *rw = read_all(rs, "contact_half_width", &n3);
    double e = 0;
    for (size_t i = 0; i < n1 && i < n2; i++) e = fmax(e, fabs(rc[i] + pr->velocity * rt[i]));
    ht_check(t, n1 > 10 && n1 == n2 && e < 1e-15, "rigid: centre_position = -V t (max err %.2g m)", e);
    if (n3 > 2)
        ht_close(t, rw[1], sqrt(6.0 * pr->radius * pr->velocity * rt[1]), 0.02, 1e-9,
                 "rigid: c = sqrt(6 R' V t) at 0.05 ms (2 %)");
    ht_check(t, H5Lexists(rs, "strain_inner", H5P_DEFAULT) == 0, "rigid: no strain series");
    free(rt), free(rc), free(rw);
    H5Gclose(rs);
}

typedef struct integrity_ctx {
    int datasets, checked, unchecked;
} integrity_ctx;

/* Each dataset is checked on reading: chunked with Fletcher32, or compact (its data inside the
 * object header, which the 1.8 format checksums), or a variable-length string dataset (no
 * filter possible; the strings carry a digest). */
static herr_t integrity(hid_t obj, const char *name, const H5O_info_t *info, void *data)
{
    integrity_ctx *c = data;
    if (info->type != H5O_TYPE_DATASET) return 0;
    c->datasets++;
    hid_t d = H5Dopen2(obj, name, H5P_DEFAULT), pl = H5Dget_create_plist(d), ty = H5Dget_type(d);
    const H5D_layout_t layout = H5Pget_layout(pl);
    int fletcher = 0;
    for (int i = 0; i < H5Pget_nfilters(pl); i++) {
        unsigned flags;
        size_t nelem = 0;
        char fname[64];
        if (H5Pget_filter2(pl, (unsigned)i, &flags, &nelem, NULL, sizeof fname, fname, NULL) == H5Z_FILTER_FLETCHER32)
            fletcher = 1;
    }
    const int vstring = H5Tget_class(ty) == H5T_STRING && H5Tis_variable_str(ty) > 0;
    if ((layout == H5D_CHUNKED && fletcher) || layout == H5D_COMPACT || vstring) {
        c->checked++;
    } else {
        printf("  unchecked dataset: %s\n", name);
        c->unchecked++;
    }
    H5Tclose(ty);
    H5Pclose(pl);
    H5Dclose(d);
    return 0;
}

/* The file's integrity: the checksummed format, every dataset checked, the event kind a
 * variable-length string as docs/output.md says, the digest of every completed run. */
static void check_integrity(ht *t, hid_t f, hid_t runs)
{
    H5F_info2_t fi;
    memset(&fi, 0, sizeof fi);
    ht_check(t, H5Fget_info2(f, &fi) >= 0 && fi.super.version >= 2,
             "superblock version %u (>= 2: the 1.8 format, metadata checksummed)", fi.super.version);
    integrity_ctx c = {0, 0, 0};
    H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, integrity, &c);
    ht_check(t, c.datasets > 100 && c.unchecked == 0, "%d datasets, every one checked on reading (%d unchecked)",
             c.datasets, c.unchecked);
    hid_t d = H5Dopen2(runs, "elastic/events/kind", H5P_DEFAULT), ty = H5Dget_type(d);
    ht_check(
        t, ty >= 0 && H5Tget_class(ty) == H5T_STRING && H5Tis_variable_str(ty) > 0 && H5Tget_cset(ty) == H5T_CSET_UTF8,
        "events/kind is a variable-length UTF-8 string");
    H5Tclose(ty);
    H5Dclose(d);
    hid_t g = H5Gopen2(runs, "elastic", H5P_DEFAULT);
    ht_check(t, H5Aexists(g, "digest") > 0, "a completed run carries the digest of its strings");
    H5Gclose(g);
}

static void check_file(ht *t, const char *file, const hs_study *st)
{
    hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (!ht_check(t, f >= 0, "results file opens with the HDF5 C API")) return;
    check_provenance(t, f);
    hid_t runs = H5Gopen2(f, "runs", H5P_DEFAULT);
    check_runs(t, f, runs);
    check_integrity(t, f, runs);
    const hs_case *cs = hs_study_find(st, "elastic");
    check_elastic(t, runs, cs);
    check_holding_force(t, runs);
    check_rigid(t, runs, &hs_study_find(st, "rigid")->params);
    H5Gclose(runs);
    H5Fclose(f);
}

static int file_equal(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int eq = fa && fb;
    while (eq) {
        const int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb) eq = 0;
        if (ca == EOF || cb == EOF) break;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return eq;
}

static int copy_file(const char *from, const char *to)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", from, to);
    return system(cmd);
}

typedef struct stopper {
    const char *at;
    volatile sig_atomic_t *flag;
} stopper;

static void stop_at(void *ctx, const hs_progress *p)
{
    stopper *s = ctx;
    if (p->done == NULL && strcmp(p->name, s->at) == 0) *s->flag = 1;
}

/* The same at the run's first sample (t0 > 0), past its start. */
static void stop_after_start(void *ctx, const hs_progress *p)
{
    stopper *s = ctx;
    if (p->done == NULL && strcmp(p->name, s->at) == 0 && p->time > 0.0) *s->flag = 1;
}

/* An interrupt is seen at the next step, not at the next sample: with one sample at the start
 * and the next at the end, a flag raised at the first sample stops the run at once (before,
 * the run went on to its end and was then marked interrupted all the same). */
static void interrupt_between_samples(ht *t)
{
    const char *cfg = path_in("sparse.cfg");
    FILE *f = fopen(cfg, "w");
    fputs("defaults = { model = { modes = 8; }; solver = { end_time = \"2 ms\"; };\n"
          "             output = { sample_interval = \"2 ms\"; }; };\n",
          f);
    fclose(f);
    hs_study *st = NULL;
    char msg[1024] = "";
    if (!ht_check(t, hs_study_load(cfg, &st, msg, sizeof msg) == 0, "sparse config loads (%s)", msg)) return;
    volatile sig_atomic_t flag = 0;
    stopper sp = {"sparse", &flag};
    hs_batch_options bo = {
        .output = path_in("sparse.h5"), .progress = stop_after_start, .progress_ctx = &sp, .interrupt = &flag};
    hs_batch_summary sum;
    const int s = hs_batch_run(st, &bo, &sum, msg, sizeof msg);
    const double end = sum.n ? sum.runs[0].end_time : -1.0;
    ht_check(t, s == 0 && sum.interrupted == 1 && end >= 0.0 && end < 0.1e-3,
             "an interrupt between two samples 2 ms apart stops the run at the next step (at %.3g ms)", end * 1e3);
    hs_batch_summary_free(&sum);
    hs_study_free(st);
}

static void reliability(ht *t, const hs_study *st, const char *out)
{
    char msg[1024] = "";
    hs_batch_summary sum;
    /* no silent overwrite */
    copy_file(out, path_in("before.h5"));
    hs_batch_options bo = {.output = out};
    msg[0] = '\0';
    int s = hs_batch_run(st, &bo, &sum, msg, sizeof msg);
    ht_check(t, s == HS_EINVAL && strstr(msg, "exists") && strstr(msg, "--force"), "existing output refused: %s", msg);
    ht_check(t, file_equal(out, path_in("before.h5")), "the existing file is untouched");
    hs_batch_summary_free(&sum);
    /* --only, then --resume completes the rest, skipping what is done */
    const char *out2 = path_in("resume.h5");
    const char *only[] = {"rigid"};
    hs_batch_options b1 = {.output = out2, .only = only, .n_only = 1};
    msg[0] = '\0';
    s = hs_batch_run(st, &b1, &sum, msg, sizeof msg);
    ht_check(t, s == 0 && sum.completed == 1 && sum.n == 1, "--only rigid runs one run (%s)", msg);
    hs_batch_summary_free(&sum);
    hs_batch_options b2 = {.output = out2, .resume = 1};
    msg[0] = '\0';
    s = hs_batch_run(st, &b2, &sum, msg, sizeof msg);
    ht_check(t, s == 0 && sum.skipped == 1 && sum.completed == 2 && sum.failed == 1 && exists(out2),
             "--resume skips the completed run and does the other three (%s)", msg);
    hs_batch_summary_free(&sum);
    /* an interrupt during run 'rigid': it is marked interrupted, the earlier run stays, the
     * file stays .partial; --resume finishes it */
    const char *out3 = path_in("interrupt.h5");
    volatile sig_atomic_t flag = 0;
    stopper sp = {"rigid", &flag};
    hs_batch_options b3 = {.output = out3, .progress = stop_at, .progress_ctx = &sp, .interrupt = &flag};
    msg[0] = '\0';
    s = hs_batch_run(st, &b3, &sum, msg, sizeof msg);
    char partial[300];
    snprintf(partial, sizeof partial, "%s.partial", out3);
    ht_check(t, s == 0 && sum.partial && sum.completed == 1 && sum.interrupted == 1 && exists(partial) && !exists(out3),
             "interrupt: 1 completed, 1 interrupted, results left in .partial (%s)", msg);
    hs_batch_summary_free(&sum);
    hid_t f = H5Fopen(partial, H5F_ACC_RDONLY, H5P_DEFAULT);
    char st1[32] = "", st2[32] = "", st3[32] = "";
    if (f >= 0) {
        hid_t g = H5Gopen2(f, "runs/elastic", H5P_DEFAULT);
        read_attr(g, "status", st1, sizeof st1);
        H5Gclose(g);
        g = H5Gopen2(f, "runs/rigid", H5P_DEFAULT);
        read_attr(g, "status", st2, sizeof st2);
        H5Gclose(g);
        g = H5Gopen2(f, "runs/after", H5P_DEFAULT);
        read_attr(g, "status", st3, sizeof st3);
        H5Gclose(g);
        H5Fclose(f);
    }
    ht_check(t, !strcmp(st1, "completed") && !strcmp(st2, "interrupted") && !strcmp(st3, "pending"),
             "statuses after the interrupt: %s, %s, %s", st1, st2, st3);
    flag = 0;
    hs_batch_options b4 = {.output = out3, .resume = 1};
    msg[0] = '\0';
    s = hs_batch_run(st, &b4, &sum, msg, sizeof msg);
    ht_check(t, s == 0 && sum.skipped == 1 && sum.completed == 2 && !sum.partial && exists(out3) && !exists(partial),
             "--resume after the interrupt completes the batch (%s)", msg);
    hs_batch_summary_free(&sum);
    /* a resumed file equals a straight one, run by run, in the numbers (rigid's series) */
    hid_t fa = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(out3, H5F_ACC_RDONLY, H5P_DEFAULT);
    size_t na, nb;
    double *va = read_all(fa, "runs/rigid/series/contact_half_width", &na);
    double *vb = read_all(fb, "runs/rigid/series/contact_half_width", &nb);
    ht_check(t, na > 0 && na == nb && memcmp(va, vb, na * sizeof *va) == 0, "resumed run identical to a straight run");
    free(va), free(vb);
    H5Fclose(fa), H5Fclose(fb);
    /* a resume by a study that has none of the file's runs is refused (it would drop them) */
    hs_study *other = NULL;
    FILE *cf = fopen(path_in("other.cfg"), "w");
    fputs("defaults = { model = { modes = 5; }; };\n", cf);
    fclose(cf);
    hs_study_load(path_in("other.cfg"), &other, msg, sizeof msg);
    hs_batch_options b5 = {.output = out3, .resume = 1};
    s = other ? hs_batch_run(other, &b5, &sum, msg, sizeof msg) : -1;
    ht_check(t, s == HS_EINVAL && strstr(msg, "no longer has (elastic, rigid, after)"),
             "--resume by a study without the file's runs refused, naming them: %s", msg);
    hs_batch_summary_free(&sum);
    hs_study_free(other);
    /* unknown --only name, unwritable path */
    const char *bad[] = {"rigdi"};
    hs_batch_options b6 = {.output = path_in("x.h5"), .only = bad, .n_only = 1};
    msg[0] = '\0';
    s = hs_batch_run(st, &b6, &sum, msg, sizeof msg);
    ht_check(t, s == HS_EINVAL && strstr(msg, "rigdi") && strstr(msg, "did you mean rigid"), "unknown --only: %s", msg);
    hs_batch_summary_free(&sum);
    hs_batch_options b7 = {.output = "/nonexistent/dir/out.h5"};
    msg[0] = '\0';
    s = hs_batch_run(st, &b7, &sum, msg, sizeof msg);
    ht_check(t,
             s == HS_EINVAL && strstr(msg, "/nonexistent/dir/out.h5") &&
                 strstr(msg, "the folder /nonexistent/dir does not exist"),
             "an output in a missing folder names the folder: %s", msg);
    hs_batch_summary_free(&sum);
}

int main(void)
{
    ht t = {0, 0};
    hs_output_quiet();
    snprintf(dir, sizeof dir, "/tmp/hs_output_XXXXXX");
    if (!mkdtemp(dir)) return 1;
    const char *cfg = path_in("batch.cfg");
    FILE *f = fopen(cfg, "w");
    fputs(config_text, f);
    fclose(f);
    hs_study *st = NULL;
    char msg[1024] = "";
    if (!ht_check(&t, hs_study_load(cfg, &st, msg, sizeof msg) == 0, "config loads (%s)", msg))
        return ht_finish(&t, "output");
    const char *out = path_in("batch.h5");
    hs_batch_options bo = {.output = out};
    hs_batch_summary sum;
    const int s = hs_batch_run(st, &bo, &sum, msg, sizeof msg);
    ht_check(&t, s == 0 && sum.completed == 3 && sum.failed == 1 && !sum.partial,
             "batch: 3 completed, 1 failed, the batch went on past the failure (%s)", msg);
    hs_batch_summary_free(&sum);
    char partial[300], scratch[300];
    snprintf(partial, sizeof partial, "%s.partial", out);
    snprintf(scratch, sizeof scratch, "%s.scratch", out);
    ht_check(&t, exists(out) && !exists(partial) && !exists(scratch), "renamed from .partial; no scratch file left");
    check_file(&t, out, st);
    reliability(&t, st, out);
    interrupt_between_samples(&t);
    hs_study_free(st);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) printf("note: could not remove %s\n", dir);
    return ht_finish(&t, "output");
}
