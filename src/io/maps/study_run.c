/* A study run (maps.h, hs_study_run): its runs, then its maps, as one change of the output
 * when it has maps: the lock taken by rank 0 before the runs and let go after the last map's
 * group, OUT.partial renamed over OUT once, at the end (store/partial.h). */
#include <stdlib.h>
#include <string.h>

#include "batch/batch_impl.h"
#include "hydroshell/error.h"
#include "hydroshell/maps.h"
#include "maps_impl.h"
#include "store/family.h"
#include "store/partial.h"
#include "store/pool.h"

int hs_study_run(const hs_study *st, const hs_batch_options *opt, int use_mpi, hs_batch_summary *sum, char *msg,
                 size_t msglen)
{
    memset(sum, 0, sizeof *sum);
    /* --only: names of runs go to the batch, names of maps select maps */
    const char **only = calloc(opt->n_only + 1, sizeof *only);
    char *chosen = calloc(st->n_maps + 1, 1);
    if (only == NULL || chosen == NULL) {
        free(only), free(chosen);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    size_t n_only = 0, n_chosen = 0;
    for (size_t j = 0; j < opt->n_only; j++) {
        size_t k = 0;
        while (k < st->n_maps && strcmp(st->maps[k].name, opt->only[j]) != 0) k++;
        if (k < st->n_maps)
            n_chosen += !chosen[k], chosen[k] = 1;
        else
            only[n_only++] = opt->only[j];
    }
    if (opt->n_only == 0)
        for (size_t k = 0; k < st->n_maps; k++) chosen[k] = 1, n_chosen++;
    int s = HS_SUCCESS;
    /* every refusal a map's definition can meet, before any file is touched (the config reader
     * made the same; a caller may have built the spec itself) */
    for (size_t k = 0; !s && k < st->n_maps; k++)
        if (chosen[k]) s = hs_map_spec_check(&st->maps[k], NULL, NULL, msg, msglen);
    if (!s && n_chosen > 0 && opt->shard_count > 0)
        s = hs_error(
            msg, msglen, HS_EINVAL,
            "--shard: maps cannot be sharded (each level's runs follow from the last's); run them whole (under "
            "mpirun to spread them), or leave them out with --only");
    hs_study runs = *st;
    hs_batch_options ro = *opt;
    ro.only = only, ro.n_only = n_only;
    if (opt->n_only > 0 && n_only == 0) runs.n = 0; /* maps only */
    /* with maps, the study's one change of its output begins: the lock, taken by rank 0 */
    const int held = n_chosen > 0;
    const int rank = hsi_maps_rank(use_mpi);
    hsi_lock *lock = NULL;
    char *partial = NULL;
    if (!s && held) {
        partial = hsi_family_path(opt->output, HSI_SUFFIX_PARTIAL);
        if (partial == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        if (!s && rank == 0) s = hsi_batch_check_output(opt->output, msg, msglen);
        if (!s && rank == 0) s = hsi_lock_take(opt->output, &lock, msg, msglen);
        if (!s && rank == 0) hsi_lock_clean(opt->output);
        int ok = s;
        hsi_maps_share(use_mpi, &ok, sizeof ok);
        if (ok && !s) s = hs_error(msg, msglen, HS_EINVAL, "the study failed (rank 0 reports why)");
    }
    /* the --reuse files, opened once for the study by the rank that writes (they are read
     * between the rounds, and their runs are taken by rank 0 only) */
    hsi_batch_ctx ctx = {.whole = st};
    if (!s && rank == 0) s = hsi_pool_open(opt->reuse, opt->n_reuse, opt->output, &ctx.pool, msg, msglen);
    /* every rank learns whether they opened (the workers would otherwise wait for a batch
     * rank 0 does not start) */
    int bad = s;
    hsi_maps_share(use_mpi, &bad, sizeof bad);
    if (bad && !s) s = hs_error(msg, msglen, HS_EINVAL, "the study failed (rank 0 reports why)");
    if (!s)
        s = use_mpi ? hsi_batch_run_mpi_held(&runs, &ro, held, &ctx, sum, msg, msglen)
                    : hsi_batch_run_held(&runs, &ro, held, &ctx, sum, msg, msglen);
    /* from here on OUT.partial is this study's: a map that fails leaves it for --resume */
    const int ours = !s;
    ctx.own_partial = held && ours;
    /* every rank must know whether the runs' batch ended before the maps begin */
    if (!s && use_mpi) {
        int partial_left = sum->partial;
        hsi_maps_share(use_mpi, &partial_left, sizeof partial_left);
        sum->partial = partial_left;
    }
    for (size_t k = 0; !s && !sum->partial && k < st->n_maps; k++)
        if (chosen[k]) s = hsi_map_run(st, &st->maps[k], opt, partial, use_mpi, &ctx, sum, msg, msglen);
    if (held && rank == 0 && lock) {
        /* the study's end: OUT replaced by the whole new file, or left as it was */
        if (!s && !sum->partial) s = hsi_partial_finish(opt->output, partial, msg, msglen);
        if (s && ours) sum->partial = 1;
        if (sum->partial) sum->kept = hsi_partial_exists(opt->output);
        hsi_lock_release(lock);
    }
    if (held && use_mpi) {
        int all[2] = {s, sum->partial};
        hsi_maps_share(use_mpi, all, sizeof all);
        if (rank != 0 && all[0] && !s) hs_error(msg, msglen, HS_EINVAL, "the study failed (rank 0 reports why)");
        s = all[0], sum->partial = all[1];
    }
    hsi_pool_free(ctx.pool);
    free(partial);
    free(only), free(chosen);
    return s;
}
