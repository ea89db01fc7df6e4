/* Combining the shard files of one batch (hydroshell merge) into the file one batch would have
 * written: the same groups, data and order. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hydroshell/error.h"
#include "output_impl.h"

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
                return hs_error(msg, msglen, HS_EINVAL, "run %s is in both %s and %s", t->table[k],
                                in[owner[k]]->path, in[i]->path);
            owner[k] = (int)i;
        }
    }
    return HS_SUCCESS;
}

/* Copies run `name` of src into o, with its scales made again there. */
static int copy_run(hs_output *o, const hs_results *src, const char *name, char *msg, size_t msglen)
{
    errno = 0;
    if (H5Ocopy(src->runs, name, o->runs, name, H5P_DEFAULT, H5P_DEFAULT) < 0)
        return hsi_h5_fail(msg, msglen, "cannot copy a run", o->path);
    hid_t g = H5Gopen2(o->runs, name, H5P_DEFAULT);
    const int s = g < 0 || H5Ovisit(g, H5_INDEX_NAME, H5_ITER_NATIVE, strip_one, NULL) < 0 || hsi_output_scales(g);
    if (g >= 0) H5Gclose(g);
    return s ? hsi_h5_fail(msg, msglen, "cannot copy a run", o->path) : HS_SUCCESS;
}

/* The merged file: the first input's config and table, each run copied from its owner, the
 * runs no shard holds left pending. */
static int write_merged(const char *out, hs_results *const *in, const int *owner, char *msg, size_t msglen)
{
    const hs_results *t = in[0];
    const hs_study st = {.path = t->config_path, .text = t->config, .text_len = strlen(t->config)};
    hs_output *o = NULL;
    int s = hs_output_create(out, &st, (const char *const *)t->table, t->n_table, NULL, &o, msg, msglen);
    for (size_t k = 0; !s && k < t->n_table; k++)
        s = owner[k] < 0 ? hs_output_run_declare(o, t->table[k], msg, msglen)
                         : copy_run(o, in[owner[k]], t->table[k], msg, msglen);
    if (o) {
        char m2[256];
        if (hs_output_close(o, m2, sizeof m2) && !s) s = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
        if (s) unlink(out);
    }
    return s;
}

int hs_output_merge(const char *out, const char *const *inputs, size_t n, int force, char *msg, size_t msglen)
{
    if (n == 0) return hs_error(msg, msglen, HS_EINVAL, "merge: no input files");
    hs_results **in = calloc(n, sizeof *in);
    if (in == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    int s = open_shards(inputs, n, in, msg, msglen);
    int *owner = s ? NULL : calloc(in[0]->n_table + 1, sizeof *owner);
    if (!s && owner == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (!s) s = find_owners(in, n, owner, msg, msglen);
    if (!s) {
        if (!force && access(out, F_OK) == 0)
            s = hs_error(msg, msglen, HS_EINVAL, "%s exists; use --force to replace it", out);
        else if (force && access(out, F_OK) == 0 && unlink(out))
            s = hs_error(msg, msglen, HS_EINVAL, "cannot remove %s: %s", out, strerror(errno));
    }
    if (!s) s = write_merged(out, in, owner, msg, msglen);
    for (size_t i = 0; i < n; i++) hs_results_close(in[i]);
    free(in);
    free(owner);
    return s;
}
