/* Batch throughput: the runs of a study, once through hs_batch_run into an HDF5 file (what
 * `hydroshell run` does) and once through hs_run alone with no observer and no output, in the
 * same process; runs per second of each and their ratio (the cost of sampling and HDF5).
 * Usage: bench_batch STUDY.cfg OUT.h5 [--limit N] (N: only the first N runs, for CI). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/io.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_batch STUDY.cfg OUT.h5 [--limit N]\n");
        return 2;
    }
    size_t limit = (size_t)-1;
    if (argc == 5 && strcmp(argv[3], "--limit") == 0) limit = (size_t)atol(argv[4]);
    hs_output_quiet();
    hs_study *st;
    char msg[1024];
    if (hs_study_load(argv[1], &st, msg, sizeof msg)) {
        fprintf(stderr, "bench_batch: %s\n", msg);
        return 1;
    }
    if (st->n > limit) st->n = limit;
    /* without output: the runs alone */
    double t0 = now();
    long steps = 0;
    for (size_t i = 0; i < st->n; i++) {
        hs_nondim nd;
        hs_run_options ro;
        double dt, snaps[HS_SNAPSHOTS_MAX];
        hs_model *m = NULL;
        if (hs_case_setup(&st->cases[i], &nd, &ro, &dt, snaps, NULL, msg, sizeof msg) ||
            hs_model_alloc(&nd, &st->cases[i].model, &m, msg, sizeof msg)) {
            fprintf(stderr, "bench_batch: %s: %s\n", st->cases[i].name, msg);
            return 1;
        }
        ro.n_snapshot_times = 0;
        double *y = calloc(hs_model_layout(m).size, sizeof *y);
        hs_run_result r;
        if (y == NULL || hs_run(m, &ro, 0.0, NULL, NULL, y, &r)) {
            fprintf(stderr, "bench_batch: %s: cannot run\n", st->cases[i].name);
            return 1;
        }
        steps += r.stats.steps;
        free(y);
        hs_model_free(m);
    }
    const double bare = now() - t0;
    /* with sampling and HDF5 output */
    hs_batch_options bo = {.output = argv[2], .force = 1};
    hs_batch_summary sum;
    t0 = now();
    const int s = hs_batch_run(st, &bo, &sum, msg, sizeof msg);
    const double full = now() - t0;
    if (s) fprintf(stderr, "bench_batch: %s\n", msg);
    printf("runs %zu  (%ld solver steps)\n", st->n, steps);
    printf("without output  %8.3f s  %8.2f runs/s\n", bare, (double)st->n / bare);
    printf("with HDF5       %8.3f s  %8.2f runs/s  (%zu completed, %zu failed)\n", full, (double)st->n / full,
           sum.completed, sum.failed);
    printf("ratio with/without %.3f\n", full / bare);
    hs_batch_summary_free(&sum);
    hs_study_free(st);
    return s ? 1 : 0;
}
