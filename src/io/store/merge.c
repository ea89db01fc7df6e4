/* Combining results files (hydroshell merge): the shard files of one batch into the file one
 * batch would have written (the same groups, data and order), or any results files into one,
 * their runs reconciled by name and key (hs_case_key). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "family.h"
#include "hydroshell/error.h"
#include "output_impl.h"

/* One input's names, sorted, for lookups: its /runs listing (with each name's place in it) and
 * its run table. */
typedef struct name_at {
    const char *name;
    size_t i;
} name_at;
typedef struct sorted_names {
    name_at *runs, *table;
} sorted_names;

static int by_name(const void *a, const void *b)
{
    return strcmp(((const name_at *)a)->name, ((const name_at *)b)->name);
}

static name_at *sort_names(char *const *names, size_t n)
{
    name_at *v = malloc((n + 1) * sizeof *v);
    if (v == NULL) return NULL;
    for (size_t i = 0; i < n; i++) v[i] = (name_at){names[i], i};
    if (n) qsort(v, n, sizeof *v, by_name);
    return v;
}

/* The place of name in v (n entries, sorted), or -1. */
static long find_name(const name_at *v, size_t n, const char *name)
{
    const name_at key = {name, 0};
    const name_at *hit = n ? bsearch(&key, v, n, sizeof *v, by_name) : NULL;
    return hit ? (long)hit->i : -1;
}

/* 1 if input i names run `name` (in its listing or its table). */
static int names_run(const hs_results *r, const sorted_names *s, const char *name)
{
    return find_name(s->runs, r->n, name) >= 0 || find_name(s->table, r->n_table, name) >= 0;
}

/* The merged file's names: the first input's run table (then its runs that the table lacks),
 * then each later input's names that no earlier input has, in the same order. Borrowed from
 * the inputs. */
static int union_names(hs_results *const *in, const sorted_names *sn, size_t n, const char ***out, size_t *count,
                       char *msg, size_t msglen)
{
    size_t cap = 0;
    for (size_t i = 0; i < n; i++) cap += in[i]->n_table + in[i]->n;
    const char **v = malloc((cap + 1) * sizeof *v);
    if (v == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const hs_results *r = in[i];
        for (size_t pass = 0; pass < 2; pass++) {
            char *const *names = pass == 0 ? r->table : r->names;
            const size_t k = pass == 0 ? r->n_table : r->n;
            for (size_t a = 0; a < k; a++) {
                /* a listed run of this input that its own table names came in the first pass */
                int seen = pass == 1 && find_name(sn[i].table, r->n_table, names[a]) >= 0;
                for (size_t j = 0; !seen && j < i; j++) seen = names_run(in[j], &sn[j], names[a]);
                if (!seen) v[m++] = names[a];
            }
        }
    }
    *out = v;
    *count = m;
    return HS_SUCCESS;
}

/* The order in which copies of one run are preferred: a completed run, then one that ended
 * otherwise (its outcome committed), then one that never ended (pending, running). */
static int rank(hs_run_status s)
{
    if (s == HS_RUN_COMPLETED) return 0;
    if (s == HS_RUN_FAILED || s == HS_RUN_INTERRUPTED || s == HS_RUN_SKIPPED) return 1;
    return 2;
}

static int damaged(char *msg, size_t msglen)
{
    const size_t used = strlen(msg);
    snprintf(msg + used, msglen > used ? msglen - used : 0,
             "; nothing was merged (hydroshell salvage copies the readable runs of that input, --resume "
             "of it computes the damaged one again)");
    return HS_EINVAL;
}

/* The input (*from, -1: none) and the place in its listing (*at) of the copy of run `name` that
 * the merged file takes; refuses copies that are not the same run: different keys, or two
 * completed copies of which one has no key to tell. */
static int choose(hs_results *const *in, const sorted_names *sn, size_t n, const char *name, int *from, size_t *at,
                  char *msg, size_t msglen)
{
    *from = -1;
    int best = 3, first_keyed = -1, first_done = -1, done_keyed = 0;
    char keyed[HS_KEY_LEN] = "";
    hs_results_run run;
    for (size_t i = 0; i < n; i++) {
        const long k = find_name(sn[i].runs, in[i]->n, name);
        if (k < 0) continue;
        if (hs_results_run_read(in[i], (size_t)k, &run, msg, msglen)) return damaged(msg, msglen);
        const int done = run.status == HS_RUN_COMPLETED;
        if (run.key[0] && first_keyed >= 0 && strcmp(run.key, keyed) != 0)
            return hs_error(msg, msglen, HS_EINVAL,
                            "run %s differs between %s (key %s) and %s (key %s): written from different settings "
                            "(or by another numerics version); nothing was merged (merge only one of them, or "
                            "rename the run in one config)",
                            name, in[first_keyed]->path, keyed, in[i]->path, run.key);
        if (done && first_done >= 0 && (!run.key[0] || !done_keyed))
            return hs_error(msg, msglen, HS_EINVAL,
                            "run %s is completed in both %s and %s, but %s no key (written before runs had keys), "
                            "so they cannot be told to be the same run; nothing was merged",
                            name, in[first_done]->path, in[i]->path,
                            !run.key[0] && !done_keyed ? "neither carries"
                            : run.key[0]               ? "the first carries"
                                                       : "the second carries");
        if (run.key[0] && first_keyed < 0) {
            first_keyed = (int)i;
            snprintf(keyed, sizeof keyed, "%s", run.key);
        }
        if (done && first_done < 0) {
            first_done = (int)i;
            done_keyed = run.key[0] != '\0';
        }
        if (rank(run.status) < best) {
            best = rank(run.status);
            *from = (int)i;
            *at = (size_t)k;
        }
    }
    return HS_SUCCESS;
}

/* The merged file at path (a new one): the first input's config, the names in order, each run
 * copied from the input chosen for it, the runs no input holds left pending. */
static int write_merged(const char *path, hs_results *const *in, const char *const *names, size_t m, const int *from,
                        char *msg, size_t msglen)
{
    const hs_results *t = in[0];
    const hs_study st = {.path = t->config_path,
                         .text = t->config,
                         .text_len = strlen(t->config),
                         .n_includes = t->n_includes,
                         .include_paths = t->include_paths,
                         .include_texts = t->include_texts};
    hs_output *o = NULL;
    int s = hs_output_create(path, &st, names, m, NULL, &o, msg, msglen);
    for (size_t k = 0; !s && k < m; k++)
        s = from[k] < 0 ? hs_output_run_declare(o, names[k], msg, msglen)
                        : hsi_output_copy_run(o, in[from[k]]->runs, names[k], msg, msglen);
    if (o) {
        char m2[256];
        if (hs_output_close(o, m2, sizeof m2) && !s) s = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
        if (s) unlink(path); /* this call's own new file */
    }
    return s;
}

/* Opens the inputs, finds the merged file's names and the copy each takes, and verifies every
 * copy taken (every byte and digest), so that merge never carries damaged data into a file that
 * looks whole; then writes the merged file at tmp. */
static int merge_into(const char *tmp, const char *const *paths, size_t n, hs_results **in, sorted_names *sn, char *msg,
                      size_t msglen)
{
    int s = HS_SUCCESS;
    for (size_t i = 0; !s && i < n; i++) {
        if ((s = hs_results_open(paths[i], &in[i], msg, msglen))) break;
        sn[i].runs = sort_names(in[i]->names, in[i]->n);
        sn[i].table = sort_names(in[i]->table, in[i]->n_table);
        if (sn[i].runs == NULL || sn[i].table == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    const char **names = NULL;
    size_t m = 0;
    if (!s) s = union_names(in, sn, n, &names, &m, msg, msglen);
    int *from = s ? NULL : malloc((m + 1) * sizeof *from);
    size_t *at = s ? NULL : malloc((m + 1) * sizeof *at);
    if (!s && (from == NULL || at == NULL)) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (size_t k = 0; !s && k < m; k++) s = choose(in, sn, n, names[k], &from[k], &at[k], msg, msglen);
    for (size_t k = 0; !s && k < m; k++)
        if (from[k] >= 0 && hs_results_run_verify(in[from[k]], at[k], msg, msglen)) s = damaged(msg, msglen);
    if (!s) s = write_merged(tmp, in, names, m, from, msg, msglen);
    free(names);
    free(from);
    free(at);
    return s;
}

int hs_output_merge(const char *out, const char *const *inputs, size_t n, int force, char *msg, size_t msglen)
{
    if (n == 0) return hs_error(msg, msglen, HS_EINVAL, "merge: no input files");
    /* before anything: an output that is one of the inputs would be replaced by the merge of
     * itself (or, before, deleted when a later input failed) */
    for (size_t i = 0; i < n; i++)
        if (hsi_same_file(out, inputs[i]))
            return hs_error(msg, msglen, HS_EINVAL, "merge: the output %s is also an input (%s); give a new name", out,
                            inputs[i]);
    struct stat sb;
    if (lstat(out, &sb) == 0 && !S_ISREG(sb.st_mode))
        return hs_error(msg, msglen, HS_EINVAL, "%s is not a regular file; merge writes only regular files", out);
    if (!force && lstat(out, &sb) == 0)
        return hs_error(msg, msglen, HS_EINVAL, "%s exists; use --force to replace it", out);
    hsi_lock *lock;
    if (hsi_lock_take(out, &lock, msg, msglen)) return HS_EINVAL;
    hsi_lock_clean(out);
    hs_results **in = calloc(n, sizeof *in);
    sorted_names *sn = calloc(n, sizeof *sn);
    /* written beside the output under this process's name, renamed over it when whole: a
     * replaced output stays as it was until then, and no input is ever removed */
    char *tmp = hsi_own_path(out, HSI_SUFFIX_NEW);
    int s = in && sn && tmp ? merge_into(tmp, inputs, n, in, sn, msg, msglen)
                            : hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (!s && rename(tmp, out)) {
        s = hs_error(msg, msglen, HS_EINVAL, "cannot rename %s to %s: %s", tmp, out, strerror(errno));
        unlink(tmp);
    }
    for (size_t i = 0; in && i < n; i++) hs_results_close(in[i]);
    for (size_t i = 0; sn && i < n; i++) {
        free(sn[i].runs);
        free(sn[i].table);
    }
    free(in);
    free(sn);
    free(tmp);
    hsi_lock_release(lock);
    return s;
}
