/* Combining the shard files of one batch (hydroshell merge) into the file one batch would have
 * written: the same groups, data and order. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "family.h"
#include "hydroshell/error.h"
#include "output_impl.h"

/* Opens the inputs and checks that they are distinct shards of one batch: written with
 * --shard, from the same config, with the same run table and shard count. */
static int open_shards(const char *const *paths, size_t n, hs_results **in, char *msg, size_t msglen)
{
    int *index = calloc(n, sizeof *index), count0 = 0;
    if (index == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    int s = HS_SUCCESS;
    for (size_t i = 0; !s && i < n; i++) {
        int count;
        if ((s = hs_results_open(paths[i], &in[i], msg, msglen))) break;
        if (sscanf(in[i]->shard, "%d/%d", &index[i], &count) != 2) {
            s = hs_error(msg, msglen, HS_EINVAL, "%s is not a shard (written without --shard i/n)", paths[i]);
            break;
        }
        if (i == 0) {
            count0 = count;
            continue;
        }
        if (strcmp(in[i]->config, in[0]->config) != 0)
            s = hs_error(msg, msglen, HS_EINVAL, "%s and %s were written from different configs", paths[0], paths[i]);
        int same = in[i]->n_table == in[0]->n_table && count == count0;
        for (size_t k = 0; same && k < in[i]->n_table; k++) same = strcmp(in[i]->table[k], in[0]->table[k]) == 0;
        if (!s && !same)
            s = hs_error(msg, msglen, HS_EINVAL, "%s and %s are shards of different batches", paths[0], paths[i]);
        for (size_t j = 0; !s && j < i; j++)
            if (index[j] == index[i])
                s = hs_error(msg, msglen, HS_EINVAL, "%s and %s are the same shard %d/%d", paths[j], paths[i], index[i],
                             count);
    }
    free(index);
    return s;
}

/* owner[k]: the input holding run k of the table (-1: none); a run in two inputs is refused. */
static int find_owners(hs_results *const *in, size_t n, int *owner, char *msg, size_t msglen)
{
    const hs_results *t = in[0];
    for (size_t k = 0; k < t->n_table; k++) {
        owner[k] = -1;
        for (size_t i = 0; i < n; i++) {
            if (H5Lexists(in[i]->runs, t->table[k], H5P_DEFAULT) <= 0) continue;
            if (owner[k] >= 0)
                return hs_error(msg, msglen, HS_EINVAL, "run %s is in both %s and %s", t->table[k], in[owner[k]]->path,
                                in[i]->path);
            owner[k] = (int)i;
        }
    }
    return HS_SUCCESS;
}

/* Verifies every run the merged file will take (every byte and digest), so that merge never
 * carries damaged data into a file that looks whole. */
static int verify_owned(hs_results *const *in, const int *owner, char *msg, size_t msglen)
{
    const hs_results *t = in[0];
    for (size_t k = 0; k < t->n_table; k++) {
        if (owner[k] < 0) continue;
        const hs_results *r = in[owner[k]];
        for (size_t i = 0; i < r->n; i++) {
            if (strcmp(r->names[i], t->table[k]) != 0) continue;
            if (hs_results_run_verify(r, i, msg, msglen)) {
                const size_t used = strlen(msg);
                snprintf(msg + used, msglen - used,
                         "; nothing was merged (hydroshell salvage copies the readable runs "
                         "of that shard, --resume of it computes the damaged one again)");
                return HS_EINVAL;
            }
        }
    }
    return HS_SUCCESS;
}

/* The merged file at path (a new one): the first input's config and table, each run copied
 * from its owner, the runs no shard holds left pending. */
static int write_merged(const char *path, hs_results *const *in, const int *owner, char *msg, size_t msglen)
{
    const hs_results *t = in[0];
    const hs_study st = {.path = t->config_path,
                         .text = t->config,
                         .text_len = strlen(t->config),
                         .n_includes = t->n_includes,
                         .include_paths = t->include_paths,
                         .include_texts = t->include_texts};
    hs_output *o = NULL;
    int s = hs_output_create(path, &st, (const char *const *)t->table, t->n_table, NULL, &o, msg, msglen);
    for (size_t k = 0; !s && k < t->n_table; k++)
        s = owner[k] < 0 ? hs_output_run_declare(o, t->table[k], msg, msglen)
                         : hsi_output_copy_run(o, in[owner[k]]->runs, t->table[k], msg, msglen);
    if (o) {
        char m2[256];
        if (hs_output_close(o, m2, sizeof m2) && !s) s = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
        if (s) unlink(path); /* this call's own new file */
    }
    return s;
}

/* 1 if a and b name the same file (both existing). */
static int same_file(const char *a, const char *b)
{
    struct stat x, y;
    return stat(a, &x) == 0 && stat(b, &y) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino;
}

int hs_output_merge(const char *out, const char *const *inputs, size_t n, int force, char *msg, size_t msglen)
{
    if (n == 0) return hs_error(msg, msglen, HS_EINVAL, "merge: no input files");
    /* before anything: an output that is one of the inputs would be replaced by the merge of
     * itself (or, before, deleted when a later input failed) */
    for (size_t i = 0; i < n; i++)
        if (same_file(out, inputs[i]))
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
    int s = in ? open_shards(inputs, n, in, msg, msglen) : hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    int *owner = s ? NULL : calloc(in[0]->n_table + 1, sizeof *owner);
    if (!s && owner == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (!s) s = find_owners(in, n, owner, msg, msglen);
    if (!s) s = verify_owned(in, owner, msg, msglen);
    /* written beside the output under this process's name, renamed over it when whole: a
     * replaced output stays as it was until then, and no input is ever removed */
    char *tmp = s ? NULL : hsi_own_path(out, HSI_SUFFIX_NEW);
    if (!s && tmp == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (!s) s = write_merged(tmp, in, owner, msg, msglen);
    if (!s && rename(tmp, out)) {
        s = hs_error(msg, msglen, HS_EINVAL, "cannot rename %s to %s: %s", tmp, out, strerror(errno));
        unlink(tmp);
    }
    for (size_t i = 0; in && i < n; i++) hs_results_close(in[i]);
    free(in);
    free(owner);
    free(tmp);
    hsi_lock_release(lock);
    return s;
}
