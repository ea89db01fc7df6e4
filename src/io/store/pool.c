/* The reuse pool (pool.h): the other files' completed runs by key. */
#include "pool.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "family.h"
#include "hydroshell/error.h"
#include "keys.h"
#include "output_impl.h"

typedef struct where {
    size_t file, run; /* index of the file, of the run in its names */
    int bad;          /* found damaged: not offered again */
} where;

struct hsi_pool {
    hs_results **files;
    size_t n_files;
    hsi_keys *keys; /* tag: index into at */
    where *at;
    size_t n, cap;
};

void hsi_pool_free(hsi_pool *p)
{
    if (p == NULL) return;
    for (size_t i = 0; i < p->n_files; i++) hs_results_close(p->files[i]);
    free(p->files);
    hsi_keys_free(p->keys);
    free(p->at);
    free(p);
}

/* Indexes the completed runs of file f that carry a key. */
static int index_file(hsi_pool *p, size_t f)
{
    const hs_results *r = p->files[f];
    for (size_t i = 0; r->runs >= 0 && i < r->n; i++) {
        if (strlen(r->names[i]) >= HS_NAME_MAX || (r->poison && r->poison[i])) continue;
        char key[HS_KEY_LEN];
        hs_run_status status;
        if (hsi_run_key(r->runs, r->names[i], &status, key) || key[0] == '\0') continue;
        if (p->n == p->cap) {
            const size_t cap = p->cap ? 2 * p->cap : 64;
            where *v = realloc(p->at, cap * sizeof *v);
            if (v == NULL) return -1;
            p->at = v, p->cap = cap;
        }
        p->at[p->n] = (where){.file = f, .run = i};
        if (hsi_keys_add(p->keys, key, r->names[i], (int)p->n)) return -1;
        p->n++;
    }
    return 0;
}

int hsi_pool_open(const char *const *paths, size_t n, const char *out, hsi_pool **out_pool, char *msg, size_t msglen)
{
    *out_pool = NULL;
    if (n == 0) return HS_SUCCESS;
    char *partial = hsi_family_path(out, HSI_SUFFIX_PARTIAL);
    hsi_pool *p = calloc(1, sizeof *p);
    if (p) p->files = calloc(n, sizeof *p->files);
    if (p) p->keys = hsi_keys_alloc();
    int s = partial && p && p->files && p->keys ? HS_SUCCESS : hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (size_t i = 0; !s && i < n; i++) {
        /* the output's own runs are reused by --resume, under its lock; read here they could
         * change under the reader */
        if (hsi_same_file(paths[i], out) || hsi_same_file(paths[i], partial)) {
            s = hs_error(msg, msglen, HS_EINVAL,
                         "--reuse %s: that is the output (or its .partial); --resume reuses its runs", paths[i]);
            break;
        }
        char why[768];
        if (hsi_results_open(paths[i], 1, &p->files[i], why, sizeof why)) {
            s = hs_error(msg, msglen, HS_EINVAL, "--reuse %s: %s", paths[i], why);
            break;
        }
        p->n_files = i + 1;
        if (index_file(p, i)) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    free(partial);
    if (s) {
        hsi_pool_free(p);
        return s;
    }
    *out_pool = p;
    return HS_SUCCESS;
}

int hsi_pool_take(hsi_pool *p, const char *key, hs_output *o, const char *name, char *from, size_t flen, char *why,
                  size_t wlen, char *msg, size_t msglen)
{
    from[0] = why[0] = '\0';
    int tag = -1;
    if (p == NULL || hsi_keys_find(p->keys, key, NULL, &tag) == NULL || p->at[tag].bad) return 0;
    where *w = &p->at[tag];
    const hs_results *r = p->files[w->file];
    char m[768];
    if (hs_results_run_verify(r, w->run, m, sizeof m)) {
        w->bad = 1;
        snprintf(why, wlen, "%s", m);
        return 0;
    }
    snprintf(from, flen, "%s run %s", r->path, r->names[w->run]);
    return hsi_output_copy_run_as(o, r->runs, r->names[w->run], name, msg, msglen) ? -1 : 1;
}
