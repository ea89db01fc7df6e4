/* The results file a batch writes: created or reopened, runs declared, marked running and
 * committed from their scratch files (layout in docs/output.md); the config's identity a
 * resume compares; a run's digest; copying a run between files (merge, salvage). */
#include <ctype.h>
#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_version.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "git_commit.h"
#include "hydroshell/error.h"
#include "hydroshell/version.h"
#include "keys.h"
#include "output_impl.h"
#include "study/digest.h"
#include "study_table.h"

HS_NAMES_DEFINE(hs_run_status, hs_run_status, HS_RUN_STATUS_LIST, HS_RUN_STATUS_COUNT, "run status")

void hs_output_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

void hs_output_library_init(void)
{
    H5dont_atexit();
    hs_output_quiet();
}

void hs_output_library_close(void) { H5close(); }

/* ---- the results file ---- */

static void iso_time(char *buf, size_t len)
{
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* 1 if the string dataset `name` holds exactly names[0..n), 0 if not, -1 if unreadable. */
static int names_equal(hid_t loc, const char *name, const char *const *names, size_t n)
{
    size_t m;
    char **v = hsi_h5_read_names(loc, name, &m);
    if (v == NULL) return -1;
    int eq = m == n;
    for (size_t i = 0; eq && i < n; i++) eq = strcmp(v[i], names[i]) == 0;
    hsi_h5_free_names(v, m);
    return eq;
}

/* A new handle (no file yet) for path; *out is cleared and errno too, so that a failure names
 * the system's reason. */
static hs_output *output_new(const char *path, hs_output **out)
{
    *out = NULL;
    errno = 0;
    hs_output *o = calloc(1, sizeof *o);
    if (o != NULL && (o->path = strdup(path)) == NULL) {
        free(o);
        return NULL;
    }
    if (o) o->file = o->runs = -1;
    return o;
}

/* Frees a handle whose file could not be made ready (status s is returned). */
static int output_abandon(hs_output *o, int s)
{
    hsi_keys_free(o->keys);
    hsi_study_free(o->study);
    if (o->runs >= 0) H5Gclose(o->runs);
    if (o->file >= 0) H5Fclose(o->file);
    free(o->path);
    free(o);
    return s;
}

/* What a change of the results file that writes no run data may add to it (a group, attributes,
 * the run table), reserved before it so that a full disk stops it before HDF5 writes: the links
 * of /runs live in a fractal heap, which grows by blocks of up to 64 KiB. */
#define META_RESERVE ((unsigned long long)128 << 10)

/* Flushed, then what was reserved and not used given back. Twice: a flush gives back the space
 * its predecessor left at the file's end (strace: 460 to 1536 bytes after a commit) by cutting
 * the file, which also drops the reservation's allocated blocks and takes a while, and only then
 * writes the superblock with the new end; a kill in between leaves a file cut short, which
 * --resume pads (partial.c). Given back by a second flush at once, the space is gone before the
 * next change, whose flush then cuts nothing below the recorded end (a kill just after a run's
 * progress line: 2 of 4 files cut short with one flush, 0 of 4 with two). */
static int output_flush(hid_t f)
{
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) return -1;
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) return -1;
    hsi_h5_release(f);
    return 0;
}

/* /config (the main text, verbatim, with its path and the identity's digest) and, when the
 * config includes files, /config_includes/path and /config_includes/text. */
static int write_config(hid_t f, const hs_study *st)
{
    char digest[32];
    hs_study_digest(st, digest);
    hid_t t = hsi_h5_str_type(), sp = H5Screate(H5S_SCALAR), pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_layout(pl, H5D_COMPACT);
    hid_t d = H5Dcreate2(f, "config", t, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    const char *text = st->text;
    int s = d < 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0 || hsi_h5_attr_str(d, "units", "1") ||
            hsi_h5_attr_str(d, "path", st->path ? st->path : "") || hsi_h5_attr_str(d, "digest", digest);
    if (d >= 0) H5Dclose(d);
    H5Pclose(pl);
    H5Sclose(sp);
    H5Tclose(t);
    if (!s && st->n_includes > 0) {
        hid_t g = H5Gcreate2(f, "config_includes", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        s = g < 0 || hsi_h5_write_names(g, "path", (const char *const *)st->include_paths, st->n_includes) ||
            hsi_h5_write_names(g, "text", (const char *const *)st->include_texts, st->n_includes) ||
            hsi_h5_index_scale(g, "include", st->n_includes) || hsi_h5_attach_all(g, "include", 0);
        if (g >= 0) H5Gclose(g);
    }
    return s;
}

int hs_output_create(const char *path, const hs_study *study, const char *const *names, size_t n, const char *shard,
                     hs_output **out, char *msg, size_t msglen)
{
    hs_output *o = output_new(path, out);
    if (o == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    o->file = hsi_h5_create(path, 1);
    if (o->file < 0) return output_abandon(o, hsi_h5_fail(msg, msglen, "cannot create the results file", path));
    char when[32], hdf5v[32], sunv[32];
    unsigned maj, min, rel;
    H5get_libversion(&maj, &min, &rel);
    snprintf(hdf5v, sizeof hdf5v, "%u.%u.%u", maj, min, rel);
    if (SUNDIALSGetVersion(sunv, (int)sizeof sunv)) snprintf(sunv, sizeof sunv, "unknown");
    iso_time(when, sizeof when);
    int s = hsi_h5_attr_str(o->file, "program", "hydroshell") || hsi_h5_attr_str(o->file, "version", HS_VERSION) ||
            hsi_h5_attr_str(o->file, "git_commit", HS_GIT_COMMIT) || hsi_h5_attr_str(o->file, "created", when) ||
            hsi_h5_attr_str(o->file, "hdf5_version", hdf5v) || hsi_h5_attr_str(o->file, "sundials_version", sunv) ||
            (shard && hsi_h5_attr_str(o->file, "shard", shard)) || hsi_h5_write_names(o->file, "run_table", names, n) ||
            hsi_h5_make_scale(o->file, "run_table") || write_config(o->file, study);
    if (!s) {
        hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
        H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
        o->runs = H5Gcreate2(o->file, "runs", H5P_DEFAULT, gcpl, H5P_DEFAULT);
        H5Pclose(gcpl);
        s = o->runs < 0;
    }
    if (!s) s = H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0;
    if (s) {
        hsi_h5_fail(msg, msglen, "cannot write the results file", path);
        output_abandon(o, HS_EINVAL);
        unlink(path); /* this call's own new file */
        return HS_EINVAL;
    }
    *out = o;
    return HS_SUCCESS;
}

int hsi_output_read_includes(hid_t f, char ***paths, char ***texts, size_t *n)
{
    *paths = *texts = NULL, *n = 0;
    if (H5Lexists(f, "config_includes", H5P_DEFAULT) <= 0) return 0;
    size_t np = 0, nt = 0;
    hid_t g = H5Gopen2(f, "config_includes", H5P_DEFAULT);
    char **p = g < 0 ? NULL : hsi_h5_read_names(g, "path", &np);
    char **t = g < 0 ? NULL : hsi_h5_read_names(g, "text", &nt);
    if (g >= 0) H5Gclose(g);
    if (p == NULL || t == NULL || np != nt) {
        hsi_h5_free_names(p, np);
        hsi_h5_free_names(t, nt);
        return -1;
    }
    *paths = p, *texts = t, *n = np;
    return 0;
}

/* The texts the file was written from: /config and the included files' (n 0 when none). */
typedef struct stored_config {
    char *text;
    char **paths, **texts;
    size_t n;
    char digest[64]; /* "" when the file predates digests */
} stored_config;

static void stored_free(stored_config *c)
{
    free(c->text);
    hsi_h5_free_names(c->paths, c->n);
    hsi_h5_free_names(c->texts, c->n);
    memset(c, 0, sizeof *c);
}

/* Reads the stored config of file f; HS_EINVAL (damaged) with the reason. */
static int stored_read(hid_t f, stored_config *c, char *why, size_t len)
{
    memset(c, 0, sizeof *c);
    if (hsi_h5_read_text(f, "config", &c->text)) return hs_error(why, len, HS_EINVAL, "its /config cannot be read");
    hid_t d = H5Dopen2(f, "config", H5P_DEFAULT);
    if (d >= 0) {
        hsi_h5_read_attr_str(d, "digest", c->digest, sizeof c->digest);
        H5Dclose(d);
    }
    if (hsi_output_read_includes(f, &c->paths, &c->texts, &c->n))
        return hs_error(why, len, HS_EINVAL, "its /config_includes cannot be read");
    if (c->digest[0]) {
        char have[32];
        hs_study_texts_digest(c->text, c->n, c->texts, have);
        if (strcmp(have, c->digest) != 0)
            return hs_error(why, len, HS_EINVAL, "its stored config does not match its digest");
    }
    return HS_SUCCESS;
}

int hsi_output_identity(hid_t f, const char *path, const hs_study *st, const char *const *names, size_t n,
                        const char *shard, char *msg, size_t msglen)
{
    char program[64], why[256];
    if (hsi_h5_read_attr_str(f, "program", program, sizeof program) || strcmp(program, "hydroshell"))
        return hs_error(msg, msglen, HS_EINVAL, "%s: not a hydroshell results file (or its root is damaged)", path);
    stored_config c;
    if (stored_read(f, &c, why, sizeof why)) {
        stored_free(&c);
        return hs_error(msg, msglen, HSI_DAMAGED, "%s: %s (damaged)", path, why);
    }
    int s = HS_SUCCESS;
    if (strcmp(c.text, st->text) != 0) {
        s = hs_error(msg, msglen, HSI_OTHER_CONFIG, "%s was written from a different config than %s", path, st->path);
    } else if (c.n != st->n_includes) {
        s = hs_error(msg, msglen, HSI_OTHER_CONFIG,
                     "%s was written from a config including %zu file%s; %s includes %zu", path, c.n,
                     c.n == 1 ? "" : "s", st->path, st->n_includes);
    } else {
        for (size_t i = 0; !s && i < c.n; i++)
            if (strcmp(c.texts[i], st->include_texts[i]) != 0)
                s = hs_error(msg, msglen, HSI_OTHER_CONFIG,
                             "the included file %s has changed since %s was written (it differs from the text "
                             "stored there)",
                             st->include_paths[i], path);
    }
    stored_free(&c);
    if (s) return s;
    char have[64];
    hsi_h5_read_attr_str(f, "shard", have, sizeof have);
    /* a shard's run table is what merge relies on; a plain batch may be resumed with another
     * --only selection, its table then follows the runs it holds */
    if (shard && names_equal(f, "run_table", names, n) != 1)
        return hs_error(msg, msglen, HS_EINVAL, "%s holds another selection of runs (--only/--shard) than this batch",
                        path);
    if (strcmp(have, shard ? shard : "") != 0)
        return hs_error(msg, msglen, HS_EINVAL, "%s is shard \"%s\", this batch is shard \"%s\"", path,
                        have[0] ? have : "none", shard ? shard : "none");
    return HS_SUCCESS;
}

int hs_output_open(const char *path, const hs_study *study, const char *const *names, size_t n, const char *shard,
                   hs_output **out, char *msg, size_t msglen)
{
    hs_output *o = output_new(path, out);
    if (o == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    o->file = hsi_h5_open(path, 1, msg, msglen);
    int s = o->file < 0 ? HS_EINVAL : hsi_output_identity(o->file, path, study, names, n, shard, msg, msglen);
    if (!s && (o->runs = H5Gopen2(o->file, "runs", H5P_DEFAULT)) < 0)
        s = hs_error(msg, msglen, HS_EINVAL, "%s: has no /runs group", path);
    if (s) return output_abandon(o, s == HSI_DAMAGED || s == HSI_OTHER_CONFIG ? HS_EINVAL : s);
    *out = o;
    return HS_SUCCESS;
}

int hs_output_close(hs_output *o, char *msg, size_t msglen)
{
    if (o == NULL) return HS_SUCCESS;
    int s = HS_SUCCESS;
    errno = 0;
    const int table = hsi_study_sync(o);
    /* its open columns first, so that closing the file closes it */
    hsi_study_free(o->study);
    if (H5Gclose(o->runs) < 0 || output_flush(o->file) || H5Fclose(o->file) < 0 || table)
        s = hsi_h5_fail(msg, msglen, "cannot finish the results file", o->path);
    hsi_keys_free(o->keys);
    free(o->path);
    free(o);
    return s;
}

int hsi_output_flush(hs_output *o, char *msg, size_t msglen)
{
    errno = 0;
    return hsi_study_sync(o) || output_flush(o->file)
               ? hsi_h5_fail(msg, msglen, "cannot write the results file", o->path)
               : HS_SUCCESS;
}

int hsi_output_rename(hs_output *o, const char *to, char *msg, size_t msglen)
{
    char *p = strdup(to);
    if (p == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (hsi_output_flush(o, msg, msglen)) {
        free(p);
        return HS_EINVAL;
    }
    if (rename(o->path, to)) {
        const int e = errno;
        free(p);
        return hs_error(msg, msglen, HS_EINVAL, "cannot rename %s to %s: %s", o->path, to, strerror(e));
    }
    free(o->path);
    o->path = p;
    return HS_SUCCESS;
}

int hs_output_run_status(hs_output *o, const char *name, hs_run_status *status)
{
    if (H5Lexists(o->runs, name, H5P_DEFAULT) <= 0) return HS_EINVAL;
    hid_t g = H5Gopen2(o->runs, name, H5P_DEFAULT);
    if (g < 0) return HS_EINVAL;
    char text[32];
    const int s = hsi_h5_read_attr_str(g, "status", text, sizeof text) || hs_run_status_parse(text, status);
    H5Gclose(g);
    return s ? HS_EINVAL : HS_SUCCESS;
}

int hs_output_run_declare(hs_output *o, const char *name, char *msg, size_t msglen)
{
    if (H5Lexists(o->runs, name, H5P_DEFAULT) > 0) return HS_SUCCESS;
    errno = 0;
    if (hsi_h5_reserve(o->file, META_RESERVE)) return hsi_h5_fail(msg, msglen, "cannot create a run group", o->path);
    hid_t g = H5Gcreate2(o->runs, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int s = g < 0 || hsi_h5_attr_str(g, "status", hs_run_status_name(HS_RUN_PENDING));
    if (g >= 0) H5Gclose(g);
    if (!s) s = hsi_study_put(o, name);
    return s ? hsi_h5_fail(msg, msglen, "cannot create a run group", o->path) : HS_SUCCESS;
}

typedef struct name_list {
    char **v; /* NULL-terminated */
    size_t n, cap;
} name_list;

static herr_t collect_name(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g, (void)info;
    name_list *acc = data;
    if (acc->n + 1 >= acc->cap) {
        const size_t cap = acc->cap ? 2 * acc->cap : 16;
        char **v = realloc(acc->v, cap * sizeof *v);
        if (v == NULL) return -1;
        acc->v = v, acc->cap = cap;
    }
    acc->v[acc->n] = strdup(name);
    if (acc->v[acc->n] == NULL) return -1;
    acc->v[++acc->n] = NULL;
    return 0;
}

char **hsi_output_links(hid_t g, H5_index_t order, size_t *n)
{
    name_list acc = {.v = calloc(1, sizeof(char *)), .cap = 1};
    *n = 0;
    if (acc.v == NULL || H5Literate(g, order, H5_ITER_INC, NULL, collect_name, &acc) < 0) {
        hsi_h5_free_names(acc.v, acc.n);
        return NULL;
    }
    *n = acc.n;
    return acc.v;
}

int hs_output_update_table(hs_output *o, char *msg, size_t msglen)
{
    size_t n = 0;
    char **names = hsi_output_links(o->runs, H5_INDEX_CRT_ORDER, &n);
    int s = names == NULL;
    /* rewritten only when it changed (a resume with another --only): the root is then touched
     * in one short window, not at every resume */
    const int same = s ? 0 : names_equal(o->file, "run_table", (const char *const *)names, n) == 1;
    unsigned long long bytes = META_RESERVE;
    for (size_t i = 0; !s && !same && i < n; i++) bytes += strlen(names[i]) + 32;
    errno = 0;
    if (!s && !same) s = hsi_h5_reserve(o->file, bytes);
    if (!s && !same && H5Lexists(o->file, "run_table", H5P_DEFAULT) > 0)
        s = H5Ldelete(o->file, "run_table", H5P_DEFAULT) < 0;
    if (!s && !same)
        s = hsi_h5_write_names(o->file, "run_table", (const char *const *)names, n) ||
            hsi_h5_make_scale(o->file, "run_table");
    hsi_h5_free_names(names, n);
    if (!s && !same) s = output_flush(o->file);
    return s ? hsi_h5_fail(msg, msglen, "cannot write the run table", o->path) : HS_SUCCESS;
}

/* The attributes a run's outcome sets (status apart): removed when a rerun begins. */
static const char *const outcome_attrs[] = {"regime", "end_event",        "message", "end_time",
                                            "key",    "numerics_version", "digest"};

int hs_output_run_begin(hs_output *o, const char *name, char *msg, size_t msglen)
{
    if (hs_output_run_declare(o, name, msg, msglen)) return HS_EINVAL;
    errno = 0;
    int s = hsi_h5_reserve(o->file, META_RESERVE);
    hid_t g = s ? -1 : H5Gopen2(o->runs, name, H5P_DEFAULT);
    if (!s) s = g < 0;
    /* a rerun (resume) replaces whatever an interrupted attempt left */
    size_t n = 0;
    char **names = s ? NULL : hsi_output_links(g, H5_INDEX_NAME, &n);
    if (!s && names == NULL) s = 1;
    for (size_t i = 0; !s && i < n; i++) s = H5Ldelete(g, names[i], H5P_DEFAULT) < 0;
    hsi_h5_free_names(names, n);
    for (size_t i = 0; !s && i < sizeof outcome_attrs / sizeof outcome_attrs[0]; i++)
        if (H5Aexists(g, outcome_attrs[i]) > 0) s = H5Adelete(g, outcome_attrs[i]) < 0;
    if (!s) s = hsi_h5_attr_str(g, "status", hs_run_status_name(HS_RUN_RUNNING));
    if (g >= 0) H5Gclose(g);
    hsi_keys_remove_name(o->keys, name);
    /* its row too, so that the table a kill leaves says which run was running */
    if (!s) s = hsi_study_put(o, name) || hsi_study_sync(o) || output_flush(o->file);
    return s ? hsi_h5_fail(msg, msglen, "cannot mark a run as running", o->path) : HS_SUCCESS;
}

/* ---- a run's digest ---- */

typedef struct digest_ctx {
    hsi_digest d;
    const char *object;
    int failed;
} digest_ctx;

static herr_t digest_attr(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    digest_ctx *c = data;
    if (strcmp(name, "digest") == 0) return 0;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = a < 0 ? -1 : H5Aget_type(a);
    const int vstr = t >= 0 && H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0;
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    if (a < 0 || t < 0) {
        c->failed = 1;
        return -1;
    }
    if (!vstr) return 0;
    char value[4096];
    if (hsi_h5_read_attr_str(loc, name, value, sizeof value)) {
        c->failed = 1;
        return -1;
    }
    hsi_digest_str(&c->d, c->object);
    hsi_digest_str(&c->d, name);
    hsi_digest_str(&c->d, value);
    return 0;
}

/* A chunk's Fletcher32 checks its bytes, not which chunk the index points to: a damaged index
 * entry of the 1.8 format (v1 B-trees carry no checksum) can point at another sound chunk, and
 * only the values tell; so the digest holds every dataset's shape and values too. */
static herr_t digest_object(hid_t g, const char *name, const H5O_info_t *info, void *data)
{
    digest_ctx *c = data;
    hid_t o = H5Oopen(g, name, H5P_DEFAULT);
    if (o < 0) return -1;
    c->object = name;
    hsize_t idx = 0;
    herr_t r = H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &idx, digest_attr, c);
    if (r >= 0 && info->type == H5O_TYPE_DATASET) hsi_digest_str(&c->d, name);
    if (r >= 0 && info->type == H5O_TYPE_DATASET && hsi_h5_digest_data(o, &c->d)) {
        c->failed = 1;
        r = -1;
    }
    H5Oclose(o);
    return r < 0 ? -1 : 0;
}

int hsi_output_run_digest(hid_t run, char out[HSI_DIGEST_LEN])
{
    digest_ctx c = {.d = hsi_digest_begin()};
    if (H5Ovisit(run, H5_INDEX_NAME, H5_ITER_INC, digest_object, &c) < 0 || c.failed) return -1;
    hsi_digest_hex(&c.d, out);
    return 0;
}

/* ---- commit ---- */

static herr_t copy_child(hid_t src, const char *name, const H5L_info_t *info, void *data)
{
    (void)info;
    return H5Ocopy(src, name, *(hid_t *)data, name, H5P_DEFAULT, H5P_DEFAULT) < 0 ? -1 : 0;
}

/* Group `name` of run, or -1 where it has none (0: absent, no error). */
static hid_t open_if(hid_t run, const char *name, int *s)
{
    if (*s || H5Lexists(run, name, H5P_DEFAULT) <= 0) return -1;
    hid_t g = H5Gopen2(run, name, H5P_DEFAULT);
    if (g < 0) *s = 1;
    return g;
}

int hsi_output_scales(hid_t run)
{
    int s = 0;
    hid_t g = open_if(run, "series", &s);
    if (g >= 0) {
        s = hsi_h5_make_scale(g, "time") || hsi_h5_make_scale(g, "probe_angle") || hsi_h5_make_scale(g, "mode_a") ||
            hsi_h5_make_scale(g, "mode_b");
        /* entry 0 is time itself */
        for (size_t i = 1; !s && i < HSI_SERIES_COUNT; i++) s = hsi_h5_attach(g, hsi_series[i].name, "time", 0);
        for (size_t i = 0; !s && i < HSI_SERIES_COUNT; i++)
            if (hsi_series[i].scale) s = hsi_h5_attach(g, hsi_series[i].name, hsi_series[i].scale, 1);
        H5Gclose(g);
    }
    g = open_if(run, "snapshots", &s);
    if (g >= 0) {
        s = hsi_h5_make_scale(g, "time") || hsi_h5_make_scale(g, "point");
        static const char *const snaps[] = {"x", "shape", "velocity", "pressure"};
        for (size_t i = 0; !s && i < 4; i++)
            s = hsi_h5_attach(g, snaps[i], "time", 0) || hsi_h5_attach(g, snaps[i], "point", 1);
        H5Gclose(g);
    }
    /* the per-probe extremes along probe_angle (a run without probes has none) */
    g = open_if(run, "peaks", &s);
    if (g >= 0) {
        s = hsi_h5_make_scale(g, "probe_angle") || hsi_h5_attach_all(g, "probe_angle", 0);
        H5Gclose(g);
    }
    /* a group of one row (a file from before holds a compound dataset, left as it is); the
     * indexes `event` and `state` are the writer's (run_writer.c) */
    H5O_info_t info;
    if (!s && H5Lexists(run, "events", H5P_DEFAULT) > 0 &&
        H5Oget_info_by_name(run, "events", &info, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_GROUP) {
        g = open_if(run, "events", &s);
        if (g >= 0) {
            s = hsi_h5_make_scale(g, "event") || hsi_h5_attach_all(g, "event", 0);
            H5Gclose(g);
        }
    }
    /* only what the run holds: a copied run's digest covers its datasets */
    if (!s) s = hsi_h5_make_scale(run, "state") || hsi_h5_attach(run, "final_state", "state", 0);
    return s;
}

int hs_output_run_commit(hs_output *o, const char *name, const char *key, const char *scratch, hs_run_status status,
                         hs_regime regime, hs_event_kind end_event, double end_time, const char *message, char *msg,
                         size_t msglen)
{
    errno = 0;
    /* the copy writes about the scratch file's size (the same objects, chunks copied as they
     * are); an eighth more covers the metadata HDF5 lays out differently here */
    struct stat sb;
    const unsigned long long data = scratch && stat(scratch, &sb) == 0 ? (unsigned long long)sb.st_size : 0;
    int s = hsi_h5_reserve(o->file, data + data / 8 + META_RESERVE);
    hid_t run = s ? -1 : H5Gopen2(o->runs, name, H5P_DEFAULT);
    if (!s) s = run < 0;
    if (!s && scratch) {
        hid_t src = H5Fopen(scratch, H5F_ACC_RDONLY, H5P_DEFAULT);
        hid_t root = src < 0 ? -1 : H5Gopen2(src, "/", H5P_DEFAULT);
        s = root < 0 || H5Literate(root, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, copy_child, &run) < 0;
        if (root >= 0) H5Gclose(root);
        if (src >= 0) H5Fclose(src);
        if (!s) s = hsi_output_scales(run);
    }
    if (!s)
        s = hsi_h5_attr_str(run, "regime", hs_regime_name(regime)) ||
            hsi_h5_attr_str(run, "end_event", hs_event_name(end_event)) || hsi_h5_attr_str(run, "message", message) ||
            hsi_h5_attr_double(run, "end_time", end_time) || hsi_h5_attr_str(run, "status", hs_run_status_name(status));
    if (!s && key)
        s = hsi_h5_attr_str(run, "key", key) || hsi_h5_attr_int(run, "numerics_version", HS_NUMERICS_VERSION);
    /* last: the digest of every string the run holds (the global heap keeps them unchecked) */
    if (!s) {
        char digest[HSI_DIGEST_LEN];
        s = hsi_output_run_digest(run, digest) || hsi_h5_attr_str(run, "digest", digest);
    }
    if (run >= 0) H5Gclose(run);
    /* the run's row in the same flush: a file a kill leaves has the rows of its committed runs */
    if (!s) s = hsi_study_put(o, name) || hsi_study_sync(o) || output_flush(o->file);
    if (!s && o->keys && key && status == HS_RUN_COMPLETED && hsi_keys_add(o->keys, key, name, 0))
        s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    return s ? hsi_h5_fail(msg, msglen, "cannot store a run", o->path) : HS_SUCCESS;
}

int hsi_run_key(hid_t runs, const char *name, hs_run_status *status, char key[HS_KEY_LEN])
{
    key[0] = '\0';
    *status = HS_RUN_STATUS_COUNT;
    if (H5Lexists(runs, name, H5P_DEFAULT) <= 0) return -1;
    hid_t g = H5Gopen2(runs, name, H5P_DEFAULT);
    if (g < 0) return -1;
    char text[32];
    const int s = hsi_h5_read_attr_str(g, "status", text, sizeof text) || hs_run_status_parse(text, status);
    if (!s && *status == HS_RUN_COMPLETED && H5Aexists(g, "key") > 0) hsi_h5_read_attr_str(g, "key", key, HS_KEY_LEN);
    H5Gclose(g);
    return s ? -1 : 0;
}

int hsi_output_completed_key(hs_output *o, const char *name, char key[HS_KEY_LEN])
{
    hs_run_status status;
    return hsi_run_key(o->runs, name, &status, key) || status != HS_RUN_COMPLETED ? HS_EINVAL : HS_SUCCESS;
}

/* The index of o's completed runs by key, read from the file once. */
static int build_keys(hs_output *o)
{
    if (o->keys) return 0;
    size_t n = 0;
    char **names = hsi_output_links(o->runs, H5_INDEX_CRT_ORDER, &n);
    hsi_keys *k = names ? hsi_keys_alloc() : NULL;
    int s = k == NULL;
    for (size_t i = 0; !s && i < n; i++) {
        char key[HS_KEY_LEN];
        if (strlen(names[i]) < HS_NAME_MAX && !hsi_output_completed_key(o, names[i], key) && key[0])
            s = hsi_keys_add(k, key, names[i], 0);
    }
    hsi_h5_free_names(names, n);
    if (s) {
        hsi_keys_free(k);
        return -1;
    }
    o->keys = k;
    return 0;
}

const char *hsi_output_find_key(hs_output *o, const char *key, const char *not_name)
{
    if (build_keys(o)) return NULL;
    return hsi_keys_find(o->keys, key, not_name, NULL);
}

int hsi_output_take_own(hs_output *o, const char *from, const char *to, char *msg, size_t msglen)
{
    /* the name first: `from` may be freed by the index's growth */
    char src[HS_NAME_MAX];
    snprintf(src, sizeof src, "%s", from);
    return hsi_output_copy_run_as(o, o->runs, src, to, msg, msglen);
}

/* ---- copying a run between files ---- */

/* The dimension-scale attributes of a copied run point into the file it came from: dropped,
 * then made again in the destination by hsi_output_scales. */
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

/* What an object of a run takes in its file: its header, its index and heap of links and of
 * attributes, a dataset's chunks. */
static herr_t add_size(hid_t g, const char *name, const H5O_info_t *info, void *data)
{
    unsigned long long *bytes = data;
    *bytes += info->hdr.space.total + info->meta_size.obj.index_size + info->meta_size.obj.heap_size +
              info->meta_size.attr.index_size + info->meta_size.attr.heap_size;
    if (info->type != H5O_TYPE_DATASET) return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) return -1;
    *bytes += H5Dget_storage_size(d);
    H5Dclose(d);
    return 0;
}

int hsi_output_copy_run(hs_output *o, hid_t src_runs, const char *name, char *msg, size_t msglen)
{
    return hsi_output_copy_run_as(o, src_runs, name, name, msg, msglen);
}

/* Every attribute of src onto dst, as it is (type and value). */
static herr_t copy_attr(hid_t src, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    const hid_t dst = *(hid_t *)data;
    hid_t a = H5Aopen(src, name, H5P_DEFAULT), t = a < 0 ? -1 : H5Aget_type(a), sp = a < 0 ? -1 : H5Aget_space(a);
    const hssize_t n = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    const size_t size = t < 0 ? 0 : H5Tget_size(t);
    void *buf = n >= 0 && n <= 4096 && size > 0 ? calloc((size_t)(n ? n : 1), size) : NULL;
    int s = buf == NULL || H5Aread(a, t, buf) < 0;
    if (!s) {
        if (H5Aexists(dst, name) > 0) s = H5Adelete(dst, name) < 0;
        hid_t b = s ? -1 : H5Acreate2(dst, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
        s = b < 0 || H5Awrite(b, t, buf) < 0;
        if (b >= 0) H5Aclose(b);
        if (H5Tdetect_class(t, H5T_VLEN) > 0 || H5Tdetect_class(t, H5T_STRING) > 0)
            H5Dvlen_reclaim(t, sp, H5P_DEFAULT, buf);
    }
    free(buf);
    if (sp >= 0) H5Sclose(sp);
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    return s ? -1 : 0;
}

/* Run `name` of src_runs into the group `to` that o already holds (a pending run, or one whose
 * case changed), emptied first: the group keeps its place in /runs' creation order, so that
 * the runs, and the rows of /study, stay in the study's order. */
static int copy_into(hs_output *o, hid_t src_runs, const char *name, const char *to)
{
    hid_t g = H5Gopen2(o->runs, to, H5P_DEFAULT), src = g < 0 ? -1 : H5Gopen2(src_runs, name, H5P_DEFAULT);
    int s = g < 0 || src < 0;
    size_t n = 0;
    char **links = s ? NULL : hsi_output_links(g, H5_INDEX_NAME, &n);
    if (!s && links == NULL) s = 1;
    for (size_t i = 0; !s && i < n; i++) s = H5Ldelete(g, links[i], H5P_DEFAULT) < 0;
    hsi_h5_free_names(links, n);
    H5O_info_t info;
    while (!s && H5Oget_info2(g, &info, H5O_INFO_NUM_ATTRS) >= 0 && info.num_attrs > 0)
        s = H5Adelete_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, 0, H5P_DEFAULT) < 0;
    hsize_t idx = 0;
    if (!s) s = H5Literate(src, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, copy_child, &g) < 0;
    if (!s) s = H5Aiterate2(src, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, copy_attr, &g) < 0;
    if (src >= 0) H5Gclose(src);
    if (g >= 0) H5Gclose(g);
    return s ? -1 : 0;
}

int hsi_output_copy_run_as(hs_output *o, hid_t src_runs, const char *name, const char *to, char *msg, size_t msglen)
{
    hid_t src = H5Gopen2(src_runs, name, H5P_DEFAULT);
    unsigned long long bytes = 0;
    /* a run that cannot be sized fails in H5Ocopy's reading, before anything is written */
    if (src >= 0) H5Ovisit(src, H5_INDEX_NAME, H5_ITER_NATIVE, add_size, &bytes);
    if (src >= 0) H5Gclose(src);
    /* a damaged run's sizes can be anything: it cannot take more than its whole file */
    hid_t sf = H5Iget_file_id(src_runs);
    hsize_t whole = 0;
    if (sf >= 0 && H5Fget_filesize(sf, &whole) >= 0 && whole > 0 && bytes > whole) bytes = whole;
    if (sf >= 0) H5Fclose(sf);
    /* an eighth more, as for a commit, for what HDF5 lays out differently (strings included) */
    errno = 0;
    if (hsi_h5_reserve(o->file, bytes + bytes / 8 + META_RESERVE))
        return hsi_h5_fail(msg, msglen, "cannot copy a run", o->path);
    errno = 0;
    hsi_keys_remove_name(o->keys, to);
    const int held = H5Lexists(o->runs, to, H5P_DEFAULT) > 0;
    if (held ? copy_into(o, src_runs, name, to) : H5Ocopy(src_runs, name, o->runs, to, H5P_DEFAULT, H5P_DEFAULT) < 0)
        return hsi_h5_fail(msg, msglen, "cannot copy a run", o->path);
    hid_t g = H5Gopen2(o->runs, to, H5P_DEFAULT);
    const int s = g < 0 || H5Ovisit(g, H5_INDEX_NAME, H5_ITER_NATIVE, strip_one, NULL) < 0 || hsi_output_scales(g);
    if (g >= 0) H5Gclose(g);
    char key[HS_KEY_LEN];
    hs_run_status status;
    if (!s && o->keys && !hsi_run_key(o->runs, to, &status, key) && key[0] && hsi_keys_add(o->keys, key, to, 0))
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (!s && hsi_study_put(o, to)) return hsi_h5_fail(msg, msglen, "cannot copy a run", o->path);
    return s ? hsi_h5_fail(msg, msglen, "cannot copy a run", o->path) : HS_SUCCESS;
}

/* ---- a map's earlier points ---- */

/* hs_map_point_name and hs_map_threshold_name name a map's runs so (store.h) */
int hsi_map_point_of(const char *name, const char *map)
{
    const size_t n = strlen(map);
    if (strncmp(name, map, n) != 0 || name[n] != '_') return 0;
    for (const char *p = name + n; *p;) {
        if (*p++ != '_' || !isdigit((unsigned char)*p)) return 0;
        while (isdigit((unsigned char)*p)) p++;
    }
    return 1;
}

int hsi_output_prune_map(const char *path, const char *map, const char *const *names, size_t n, int force,
                         size_t *renamed, size_t *kept, size_t *dropped, char *msg, size_t msglen)
{
    *renamed = *kept = *dropped = 0;
    /* a handle of the store's own on the file, for the run table's update */
    hs_output tmp = {.file = -1, .runs = -1};
    tmp.file = hsi_h5_open(path, 1, msg, msglen);
    if (tmp.file < 0) return HS_EINVAL;
    tmp.runs = H5Gopen2(tmp.file, "runs", H5P_DEFAULT);
    hsi_keys *mine = hsi_keys_alloc(), *held = hsi_keys_alloc();
    size_t nl = 0;
    char **links = tmp.runs < 0 ? NULL : hsi_output_links(tmp.runs, H5_INDEX_CRT_ORDER, &nl);
    int s = mine && held && links ? 0 : -1;
    for (size_t i = 0; !s && i < n; i++) {
        char key[HS_KEY_LEN];
        hs_run_status status;
        hsi_run_key(tmp.runs, names[i], &status, key);
        s = hsi_keys_add(mine, names[i], names[i], 0) || (key[0] && hsi_keys_add(held, key, names[i], 0));
    }
    size_t gone = 0;
    for (size_t i = 0; !s && i < nl; i++) {
        const char *name = links[i];
        if (strlen(name) >= HS_NAME_MAX || !hsi_map_point_of(name, map) || hsi_keys_find(mine, name, NULL, NULL))
            continue;
        char key[HS_KEY_LEN];
        hs_run_status status;
        hsi_run_key(tmp.runs, name, &status, key);
        const int taken = key[0] && hsi_keys_find(held, key, NULL, NULL) != NULL;
        /* an unfinished point of the earlier map holds nothing to keep */
        const int done = status == HS_RUN_COMPLETED || status == HS_RUN_FAILED;
        if (!taken && done && !force) {
            (*kept)++;
            continue;
        }
        errno = 0;
        if (gone == 0 && hsi_h5_reserve(tmp.file, META_RESERVE)) s = -1;
        if (!s) s = H5Ldelete(tmp.runs, name, H5P_DEFAULT) < 0;
        gone++;
        if (taken)
            (*renamed)++;
        else
            (*dropped)++;
    }
    hsi_h5_free_names(links, nl);
    hsi_keys_free(mine);
    hsi_keys_free(held);
    if (!s && gone) {
        tmp.path = (char *)path;
        char m2[256];
        /* the rows of the runs that went: the table made again without them */
        s = hsi_study_rebuild(&tmp) || hsi_study_sync(&tmp) || output_flush(tmp.file) ||
            hs_output_update_table(&tmp, m2, sizeof m2) != HS_SUCCESS;
    }
    hsi_study_free(tmp.study);
    if (tmp.runs >= 0) H5Gclose(tmp.runs);
    if (H5Fclose(tmp.file) < 0) s = -1;
    return s ? hsi_h5_fail(msg, msglen, "cannot drop a map's earlier points", path) : HS_SUCCESS;
}
