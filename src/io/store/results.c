/* Reading a results file: what `hydroshell info` prints, what `merge` combines, what a resume
 * or a salvage keeps. Every value is validated (type, rank, counts) before it is used, so a
 * damaged file gives a message; a run is verified (every byte read, so that HDF5 checks every
 * checksum, and its digest) before it is trusted. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hydroshell/error.h"
#include "isolate.h"
#include "output_impl.h"

void hs_results_close(hs_results *r)
{
    if (r == NULL) return;
    if (r->runs >= 0) H5Gclose(r->runs);
    if (r->file >= 0) H5Fclose(r->file);
    free(r->path);
    free(r->config);
    free(r->config_path);
    hsi_h5_free_names(r->include_paths, r->n_includes);
    hsi_h5_free_names(r->include_texts, r->n_includes);
    hsi_h5_free_names(r->table, r->n_table);
    hsi_h5_free_names(r->names, r->n);
    free(r->poison);
    free(r);
}

/* Notes the first thing a lenient open could not read. */
static void missing(hs_results *r, const char *what)
{
    if (r->why[0] == '\0') snprintf(r->why, sizeof r->why, "%s", what);
}

/* The included files' texts (none when the config includes nothing). */
static void read_includes(hs_results *r)
{
    char **p = NULL, **t = NULL;
    size_t np = 0;
    if (hsi_output_read_includes(r->file, &p, &t, &np)) {
        missing(r, "its /config_includes cannot be read");
        free(r->config);
        r->config = NULL; /* a config without its includes is no identity */
        return;
    }
    r->include_paths = p, r->include_texts = t, r->n_includes = np;
}

/* The rehearsal of a file in the format before checksums (isolate.h), in the child: what the
 * readers do with it (open and list it, read and verify every run, copy every sound one into
 * a file of the child's own, removed when it ends), run by run. */
typedef struct rehearsal {
    hs_results *r;
    hs_output *o;
    char tmp[64];
    int made;
    int by_table; /* the runs named by the run table, the listing left alone */
} rehearsal;

static int open_raw(const char *path, int lenient, int by_table, hs_results **out, char *msg, size_t msglen);

static long rehearse_open(void *ctx, const char *path)
{
    rehearsal *h = ctx;
    char msg[512];
    if (open_raw(path, 1, h->by_table, &h->r, msg, sizeof msg)) return -1;
    snprintf(h->tmp, sizeof h->tmp, "/tmp/hydroshell-rehearsal-XXXXXX");
    const int t = mkstemp(h->tmp);
    if (t >= 0) {
        close(t);
        unlink(h->tmp);
        h->made = 1;
        const hs_study st = {.path = "", .text = (char *)""};
        if (hs_output_create(h->tmp, &st, NULL, 0, NULL, &h->o, msg, sizeof msg)) h->o = NULL;
        /* gone from the folder at once: a child that crashes (what the rehearsal is for)
         * leaves nothing behind, its space freed when it ends */
        if (h->o) unlink(h->tmp);
        h->made = h->o == NULL;
    }
    return (long)h->r->n;
}

static void rehearse_run(void *ctx, size_t i)
{
    rehearsal *h = ctx;
    hs_results *r = h->r;
    char msg[512];
    hs_results_run run;
    hs_results_run_read(r, i, &run, msg, sizeof msg);
    if (hs_results_run_verify(r, i, msg, sizeof msg) == 0 && run.status == HS_RUN_COMPLETED && h->o &&
        strlen(r->names[i]) < HS_NAME_MAX)
        hsi_output_copy_run(h->o, r->runs, r->names[i], msg, sizeof msg);
}

static void rehearse_close(void *ctx)
{
    rehearsal *h = ctx;
    if (h->o) {
        char msg[512];
        hs_output_close(h->o, msg, sizeof msg);
    }
    if (h->made) unlink(h->tmp);
}

/* 1 if HDF5 crashes or hangs listing the runs of the file at path, tried in a child process.
 * The format's checksums guard what HDF5 reads, not every structure it frees: a kill inside
 * HDF5's flush can leave the index of /runs so that iterating it frees an invalid pointer
 * (H5G__dense_iterate, HDF5 1.10.8; a map study killed at random, about 1 in 100). */
static int listing_crashes(const char *path)
{
    struct stat sb;
    const unsigned seconds = 10 + (stat(path, &sb) == 0 ? (unsigned)((unsigned long long)sb.st_size >> 20) : 0);
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) return 0; /* no child possible: read directly, as before */
    if (pid == 0) {
        alarm(seconds);
        char msg[256];
        hid_t f = hsi_h5_open(path, 0, msg, sizeof msg);
        hid_t g = f >= 0 && H5Lexists(f, "runs", H5P_DEFAULT) > 0 ? H5Gopen2(f, "runs", H5P_DEFAULT) : -1;
        size_t n = 0;
        if (g >= 0) hsi_h5_free_names(hsi_output_links(g, H5_INDEX_CRT_ORDER, &n), n);
        _exit(0);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    /* a signal, or a sanitizer's report of HDF5's invalid free (an exit status of its own) */
    return !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

int hsi_results_open(const char *path, int lenient, hs_results **out, char *msg, size_t msglen)
{
    *out = NULL;
    unsigned char *poison = NULL;
    size_t np = 0;
    /* no checksums in the format before them: HDF5 could crash or hang on any damage, so every
     * run is rehearsed; in the later format, a listing that crashes is the damage a kill can
     * leave, and the runs are then rehearsed by the run table's names */
    const int v = hsi_h5_superblock_version(path);
    static const hsi_trial trial = {.open = rehearse_open, .item = rehearse_run, .close = rehearse_close};
    const int by_table = v >= 2 && listing_crashes(path);
    rehearsal h = {.by_table = by_table};
    if ((v == 0 || v == 1 || by_table) && hsi_isolate(path, &trial, &h, &poison, &np, msg, msglen)) return HS_EINVAL;
    int s = open_raw(path, lenient, by_table, out, msg, msglen);
    if (s == HS_SUCCESS && poison) {
        hs_results *r = *out;
        r->poison = calloc(r->n + 1, 1);
        if (r->poison == NULL) {
            hs_results_close(r);
            *out = NULL;
            free(poison);
            return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        }
        for (size_t i = 0; i < r->n && i < np; i++) r->poison[i] = poison[i];
    }
    free(poison);
    return s;
}

int hsi_results_open_raw(const char *path, int lenient, hs_results **out, char *msg, size_t msglen)
{
    return open_raw(path, lenient, 0, out, msg, msglen);
}

/* by_table: the runs are named by the run table, the listing of /runs (which crashes HDF5:
 * listing_crashes) left alone. */
static int open_raw(const char *path, int lenient, int by_table, hs_results **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_results *r = calloc(1, sizeof *r);
    if (r == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    r->file = r->runs = -1;
    r->path = strdup(path);
    if (r->path == NULL) {
        hs_results_close(r);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    r->file = hsi_h5_open(path, 0, msg, msglen);
    if (r->file < 0) {
        hs_results_close(r);
        return HS_EINVAL;
    }
    char program[32];
    if (hsi_h5_read_attr_str(r->file, "program", program, sizeof program) || strcmp(program, "hydroshell"))
        missing(r, "it carries no program = \"hydroshell\" attribute");
    if (hsi_h5_read_text(r->file, "config", &r->config))
        missing(r, "its /config cannot be read");
    else
        read_includes(r);
    if ((r->table = hsi_h5_read_names(r->file, "run_table", &r->n_table)) == NULL)
        missing(r, "its /run_table cannot be read");
    if (H5Lexists(r->file, "runs", H5P_DEFAULT) <= 0 || (r->runs = H5Gopen2(r->file, "runs", H5P_DEFAULT)) < 0)
        missing(r, "its /runs group cannot be opened");
    else if (by_table)
        missing(r, "HDF5 crashes listing its /runs group (a kill inside HDF5's flush can leave its index so)");
    else if ((r->names = hsi_output_links(r->runs, H5_INDEX_CRT_ORDER, &r->n)) == NULL)
        missing(r, "its /runs group cannot be listed");
    else
        r->listed = 1;
    if (!r->listed && r->table && r->runs >= 0) {
        /* the run table names the runs the listing cannot */
        r->names = calloc(r->n_table + 1, sizeof *r->names);
        for (size_t i = 0; r->names && i < r->n_table; i++)
            if ((r->names[i] = strdup(r->table[i])) != NULL) r->n = i + 1;
    }
    int s = HS_SUCCESS;
    if (r->why[0] && !lenient)
        s = hs_error(msg, msglen, HS_EINVAL, "%s: not a hydroshell results file, or a damaged one: %s", path, r->why);
    if (!s) {
        hsi_h5_read_attr_str(r->file, "shard", r->shard, sizeof r->shard);
        char where[4096] = "";
        if (H5Lexists(r->file, "config", H5P_DEFAULT) > 0) {
            hid_t d = H5Dopen2(r->file, "config", H5P_DEFAULT);
            if (d >= 0) {
                hsi_h5_read_attr_str(d, "path", where, sizeof where);
                H5Dclose(d);
            }
        }
        r->config_path = strdup(where);
        if (r->config_path == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    if (s) {
        hs_results_close(r);
        return s;
    }
    *out = r;
    return HS_SUCCESS;
}

int hs_results_open(const char *path, hs_results **out, char *msg, size_t msglen)
{
    return hsi_results_open(path, 0, out, msg, msglen);
}

size_t hs_results_count(const hs_results *r) { return r->n; }

/* The 1-D dataset `name` of g into v (at most max values): its length; 0 if absent, -1 if it is
 * not such a dataset. */
static int small_vector(hid_t g, const char *name, double *v, size_t max)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT), sp = d >= 0 ? H5Dget_space(d) : -1;
    const hssize_t n = sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 ? H5Sget_simple_extent_npoints(sp) : -1;
    const int s = n < 1 || (size_t)n > max || H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return s ? -1 : (int)n;
}

/* The inner strain of largest magnitude at each probe from the run's peaks group (1; 0 if it
 * has none, as a file written before it). */
static int read_peaks_group(hid_t run, hs_results_run *info)
{
    if (H5Lexists(run, "peaks", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(run, "peaks", H5P_DEFAULT);
    if (g < 0) return -1;
    double hi[HS_PROBES_MAX] = {0.0}, lo[HS_PROBES_MAX] = {0.0};
    const int n = small_vector(g, "probe_angle", info->probe_angle, HS_PROBES_MAX);
    int s = n < 0;
    if (!s && n > 0)
        s = small_vector(g, "strain_inner_max", hi, HS_PROBES_MAX) != n ||
            small_vector(g, "strain_inner_min", lo, HS_PROBES_MAX) != n;
    for (int j = 0; !s && j < n; j++) info->peak_inner[j] = fabs(lo[j]) > fabs(hi[j]) ? lo[j] : hi[j];
    if (!s) info->n_probes = n;
    H5Gclose(g);
    return s ? -1 : 1;
}

/* The inner strain of largest magnitude at each probe, and the probe angles: from the run's
 * peaks, else (a file written before them) from its series; nothing (n_probes 0) for a run
 * without strains. */
static int read_peaks(hid_t run, hs_results_run *info)
{
    info->n_probes = 0;
    const int pk = read_peaks_group(run, info);
    if (pk) return pk < 0 ? -1 : 0;
    if (H5Lexists(run, "series", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(run, "series", H5P_DEFAULT);
    if (g < 0) return -1;
    if (H5Lexists(g, "strain_inner", H5P_DEFAULT) <= 0 || H5Lexists(g, "probe_angle", H5P_DEFAULT) <= 0) {
        H5Gclose(g);
        return 0;
    }
    hid_t d = H5Dopen2(g, "strain_inner", H5P_DEFAULT), a = H5Dopen2(g, "probe_angle", H5P_DEFAULT);
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1, asp = a >= 0 ? H5Dget_space(a) : -1;
    hsize_t dims[2] = {0, 0};
    int s = d < 0 || a < 0 || sp < 0 || asp < 0 || H5Sget_simple_extent_ndims(sp) != 2 ||
            H5Sget_simple_extent_dims(sp, dims, NULL) < 0 || dims[1] < 1 || dims[1] > HS_PROBES_MAX ||
            H5Sget_simple_extent_ndims(asp) != 1 || H5Sget_simple_extent_npoints(asp) != (hssize_t)dims[1];
    if (!s) s = H5Dread(a, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, info->probe_angle) < 0;
    /* one row at a time: a long run's series need not fit in memory */
    double row[HS_PROBES_MAX], peak[HS_PROBES_MAX] = {0.0};
    const hsize_t count[2] = {1, dims[1]};
    hid_t ms = s ? -1 : H5Screate_simple(2, count, NULL);
    for (hsize_t i = 0; !s && i < dims[0]; i++) {
        const hsize_t off[2] = {i, 0};
        s = ms < 0 || H5Sselect_hyperslab(sp, H5S_SELECT_SET, off, NULL, count, NULL) < 0 ||
            H5Dread(d, H5T_NATIVE_DOUBLE, ms, sp, H5P_DEFAULT, row) < 0;
        for (hsize_t j = 0; !s && j < dims[1]; j++)
            if (fabs(row[j]) > fabs(peak[j])) peak[j] = row[j];
    }
    if (!s) {
        info->n_probes = (int)dims[1];
        memcpy(info->peak_inner, peak, dims[1] * sizeof *peak);
    }
    if (ms >= 0) H5Sclose(ms);
    if (asp >= 0) H5Sclose(asp);
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Dclose(a);
    if (d >= 0) H5Dclose(d);
    H5Gclose(g);
    return s ? -1 : 0;
}

/* What the run was computed with (info's columns): its parameters and its integrator; a run
 * not yet stored has neither group, and keeps the blanks. */
static void read_parameters(hid_t run, hs_results_run *info)
{
    hsi_h5_read_attr_str(run, "key", info->key, sizeof info->key);
    if (H5Lexists(run, "parameters", H5P_DEFAULT) > 0) {
        hid_t g = H5Gopen2(run, "parameters", H5P_DEFAULT);
        if (g >= 0) {
            hsi_h5_read_attr_str(g, "material", info->material, sizeof info->material);
            hsi_h5_read_attr_str(g, "flow", info->flow, sizeof info->flow);
            hsi_h5_read_attr_str(g, "structure", info->structure, sizeof info->structure);
            info->thickness = hsi_h5_scalar(g, "thickness");
            info->radius = hsi_h5_scalar(g, "radius");
            info->depth = hsi_h5_scalar(g, "depth");
            info->velocity = hsi_h5_scalar(g, "velocity");
            const double m = hsi_h5_scalar(g, "modes");
            info->modes = isfinite(m) && m >= 0 && m < 1e9 ? (long)m : -1;
            H5Gclose(g);
        }
    }
    if (H5Lexists(run, "solver", H5P_DEFAULT) > 0) {
        hid_t g = H5Gopen2(run, "solver", H5P_DEFAULT);
        if (g >= 0) {
            hsi_h5_read_attr_str(g, "integrator", info->integrator, sizeof info->integrator);
            H5Gclose(g);
        }
    }
}

/* The validity measures from the run's peaks (absent ones stay NaN) and its end event. */
hs_validity hsi_run_validity(hid_t run, double c_fallback)
{
    hs_validity v = {(double)NAN, (double)NAN, (double)NAN, -1};
    char end[64];
    hs_event_kind kind;
    if (!hsi_h5_read_attr_str(run, "end_event", end, sizeof end) && !hs_event_parse(end, &kind))
        v.at_validity_limit = kind == HS_EVENT_VALIDITY;
    hid_t p = H5Lexists(run, "parameters", H5P_DEFAULT) > 0 ? H5Gopen2(run, "parameters", H5P_DEFAULT) : -1;
    const double R = hsi_h5_scalar(p, "radius");
    if (p >= 0) H5Gclose(p);
    hid_t g = H5Lexists(run, "peaks", H5P_DEFAULT) > 0 ? H5Gopen2(run, "peaks", H5P_DEFAULT) : -1;
    const double c = hsi_h5_scalar(g, "contact_half_width");
    v.contact_angle = (isnan(c) ? c_fallback : c) / R;
    v.ovalisation = hsi_h5_scalar(g, "modal_a2") / R;
    v.mode_tail = hsi_h5_scalar(g, "mode_tail");
    if (g >= 0) H5Gclose(g);
    return v;
}

static int poisoned(const hs_results *r, size_t i, char *msg, size_t msglen)
{
    return hs_error(msg, msglen, HS_EINVAL,
                    "%s: run %s is damaged: HDF5 crashes or does not return reading it (a "
                    "file in the format before checksums)",
                    r->path, r->names[i]);
}

int hs_results_run_read(const hs_results *r, size_t i, hs_results_run *info, char *msg, size_t msglen)
{
    *info = (hs_results_run){.status = HS_RUN_STATUS_COUNT,
                             .regime = HS_REGIME_COUNT,
                             .end_event = HS_EVENT_COUNT,
                             .end_time = (double)NAN,
                             .thickness = (double)NAN,
                             .radius = (double)NAN,
                             .depth = (double)NAN,
                             .velocity = (double)NAN,
                             .modes = -1,
                             .validity = {(double)NAN, (double)NAN, (double)NAN, -1}};
    if (i >= r->n) return hs_error(msg, msglen, HS_EINVAL, "%s: no run %zu", r->path, i);
    snprintf(info->name, sizeof info->name, "%s", r->names[i]);
    if (r->poison && r->poison[i]) return poisoned(r, i, msg, msglen);
    hid_t run = r->runs < 0 ? -1 : H5Gopen2(r->runs, r->names[i], H5P_DEFAULT);
    if (run < 0)
        return hs_error(msg, msglen, HS_EINVAL, "%s: run %s is damaged: its group cannot be opened", r->path,
                        info->name);
    char text[64];
    if (!hsi_h5_read_attr_str(run, "status", text, sizeof text)) hs_run_status_parse(text, &info->status);
    if (!hsi_h5_read_attr_str(run, "regime", text, sizeof text)) hs_regime_parse(text, &info->regime);
    if (!hsi_h5_read_attr_str(run, "end_event", text, sizeof text)) hs_event_parse(text, &info->end_event);
    hsi_h5_read_attr_double(run, "end_time", &info->end_time);
    hsi_h5_read_attr_str(run, "message", info->message, sizeof info->message);
    read_parameters(run, info);
    const int s = read_peaks(run, info);
    if (!s && info->status == HS_RUN_COMPLETED) info->validity = hsi_run_validity(run, (double)NAN);
    H5Gclose(run);
    if (s)
        return hs_error(msg, msglen, HS_EINVAL, "%s: run %s is damaged: its strain series cannot be read", r->path,
                        info->name);
    return HS_SUCCESS;
}

/* What every completed run holds (run_writer.c writes them all; series/time unless its peaks
 * say the series were not written, output.series = false). */
static const char *const required[] = {"parameters", "series/time", "solver", "events", "final_state"};

static int without_series(hid_t g)
{
    char text[8];
    if (H5Lexists(g, "peaks", H5P_DEFAULT) <= 0) return 0;
    hid_t p = H5Gopen2(g, "peaks", H5P_DEFAULT);
    if (p < 0) return 0;
    const int off =
        H5Aexists(p, "series") > 0 && !hsi_h5_read_attr_str(p, "series", text, sizeof text) && strcmp(text, "no") == 0;
    H5Gclose(p);
    return off;
}

/* Verifies run group g (named name): every object and byte readable, the digest of its
 * strings right; a completed run has what one always has. */
static int verify_group(hid_t g, const char *name, const char *path, char *msg, size_t msglen)
{
    char what[512], text[32];
    hs_run_status status = HS_RUN_STATUS_COUNT;
    if (hsi_h5_read_attr_str(g, "status", text, sizeof text) || hs_run_status_parse(text, &status))
        return hs_error(msg, msglen, HS_EINVAL, "%s: run %s is damaged: its status cannot be read", path, name);
    if (hsi_h5_verify(g, what, sizeof what))
        return hs_error(msg, msglen, HS_EINVAL, "%s: run %s is damaged: %s cannot be read", path, name, what);
    for (size_t k = 0; status == HS_RUN_COMPLETED && k < sizeof required / sizeof required[0]; k++) {
        /* H5Lexists of "a/b" needs "a" first */
        if (strcmp(required[k], "series/time") == 0 && without_series(g)) continue;
        const char *slash = strchr(required[k], '/');
        char parent[32];
        snprintf(parent, sizeof parent, "%.*s", slash ? (int)(slash - required[k]) : 0, required[k]);
        if ((slash && H5Lexists(g, parent, H5P_DEFAULT) <= 0) || H5Lexists(g, required[k], H5P_DEFAULT) <= 0)
            return hs_error(msg, msglen, HS_EINVAL, "%s: run %s is damaged: it is completed but has no %s", path, name,
                            required[k]);
    }
    char want[64], have[HSI_DIGEST_LEN];
    if (H5Aexists(g, "digest") > 0 &&
        (hsi_h5_read_attr_str(g, "digest", want, sizeof want) || hsi_output_run_digest(g, have) || strcmp(want, have)))
        return hs_error(msg, msglen, HS_EINVAL,
                        "%s: run %s is damaged: its values or texts (status, messages, units) do not "
                        "match their digest",
                        path, name);
    return HS_SUCCESS;
}

int hs_results_run_verify(const hs_results *r, size_t i, char *msg, size_t msglen)
{
    if (i >= r->n) return hs_error(msg, msglen, HS_EINVAL, "%s: no run %zu", r->path, i);
    if (r->poison && r->poison[i]) return poisoned(r, i, msg, msglen);
    hid_t g = r->runs < 0 ? -1 : H5Gopen2(r->runs, r->names[i], H5P_DEFAULT);
    if (g < 0)
        return hs_error(msg, msglen, HS_EINVAL, "%s: run %s is damaged: its group cannot be opened", r->path,
                        r->names[i]);
    const int s = verify_group(g, r->names[i], r->path, msg, msglen);
    H5Gclose(g);
    return s;
}

int hsi_results_scan(const hs_results *r, hsi_scan *sc, char *msg, size_t msglen)
{
    memset(sc, 0, sizeof *sc);
    sc->runs = calloc(r->n + 1, sizeof *sc->runs);
    if (sc->runs == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (size_t i = 0; i < r->n; i++) {
        hsi_scan_run *x = &sc->runs[sc->n++];
        snprintf(x->name, sizeof x->name, "%s", r->names[i]);
        const int long_name = strlen(r->names[i]) >= HS_NAME_MAX, poisoned_run = r->poison && r->poison[i];
        hid_t g = r->runs < 0 || long_name || poisoned_run ? -1 : H5Gopen2(r->runs, r->names[i], H5P_DEFAULT);
        char text[32];
        hs_run_status status;
        if (poisoned_run) {
            x->state = HSI_RUN_DAMAGED;
            snprintf(x->why, sizeof x->why, "HDF5 crashes or does not return reading it");
        } else if (long_name) {
            x->state = HSI_RUN_DAMAGED;
            snprintf(x->why, sizeof x->why, "its name is longer than a run's can be");
        } else if (g < 0) {
            x->state = HSI_RUN_DAMAGED;
            snprintf(x->why, sizeof x->why, "its group cannot be opened");
        } else if (hsi_h5_read_attr_str(g, "status", text, sizeof text) || hs_run_status_parse(text, &status)) {
            x->state = HSI_RUN_DAMAGED;
            snprintf(x->why, sizeof x->why, "its status cannot be read");
        } else if (status != HS_RUN_COMPLETED) {
            x->state = HSI_RUN_REDO;
        } else {
            char m[512];
            x->state = verify_group(g, r->names[i], r->path, m, sizeof m) ? HSI_RUN_DAMAGED : HSI_RUN_GOOD;
            if (x->state == HSI_RUN_GOOD && H5Aexists(g, "key") > 0)
                hsi_h5_read_attr_str(g, "key", x->key, sizeof x->key);
            if (x->state == HSI_RUN_DAMAGED) {
                const char *why = strstr(m, "is damaged: ");
                why = why ? why + 12 : m;
                snprintf(x->why, sizeof x->why, "%.*s", (int)(sizeof x->why - 1), why);
            }
        }
        if (g >= 0) H5Gclose(g);
        if (x->state == HSI_RUN_GOOD) sc->good++;
        if (x->state == HSI_RUN_DAMAGED) sc->damaged++;
    }
    return HS_SUCCESS;
}

void hsi_scan_free(hsi_scan *sc)
{
    free(sc->runs);
    memset(sc, 0, sizeof *sc);
}

void hsi_scan_names(const hsi_scan *sc, hsi_run_state state, char *out, size_t len)
{
    out[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < sc->n; i++) {
        if (sc->runs[i].state != state) continue;
        const size_t n = strlen(sc->runs[i].name) + 2;
        if (used + n + 4 >= len) {
            snprintf(out + used, len - used, "...");
            return;
        }
        used += (size_t)snprintf(out + used, len - used, "%s%s", used ? ", " : "", sc->runs[i].name);
    }
}
