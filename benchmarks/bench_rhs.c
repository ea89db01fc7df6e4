/* Cost of one right-hand-side evaluation (eqs 25-28) for the steel shell at N modes and Q
 * quadrature nodes: median over repeated timed batches. `--tiny` runs a smoke-sized version.
 * Prints one line per (N, Q): microseconds per evaluation and evaluations per second. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/hydroshell.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bench(int N, int Q, int batches, double min_batch_s, double *median_us)
{
    hs_params p = hs_params_steel_default();
    p.modes = N;
    hs_nondim nd;
    if (hs_params_nondim(&p, &nd, NULL, 0)) return 1;
    hs_model_options o = hs_model_options_default();
    o.quadrature_nodes = Q;
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, &o, &m, NULL, 0)) return 1;
    const hs_layout l = hs_model_layout(m);
    double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd);
    double *times = calloc((size_t)batches, sizeof *times);
    int rc = 1;
    if (!y || !yd || !times) goto done;
    /* mid-impact: c = 0.3 R on the rigid-body state, with every mode slightly excited so no
     * sum is trivially zero */
    const double t = 0.015 * nd.R;
    hs_model_rigid_start(m, t, y);
    for (int n = 2; n <= N; n++) {
        y[l.a + n] = 1e-4 / n;
        y[l.da + n] = 1e-2 / n;
    }
    long reps = 1;
    for (;;) { /* calibrate the batch length */
        double t0 = now();
        for (long r = 0; r < reps; r++)
            if (hs_model_rhs(m, t, y, yd)) goto done;
        if (now() - t0 >= min_batch_s) break;
        reps *= 2;
    }
    for (int b = 0; b < batches; b++) {
        double t0 = now();
        for (long r = 0; r < reps; r++) hs_model_rhs(m, t, y, yd);
        times[b] = (now() - t0) / (double)reps;
    }
    qsort(times, (size_t)batches, sizeof *times, cmp);
    *median_us = 1e6 * times[batches / 2];
    rc = 0;
done:
    free(y);
    free(yd);
    free(times);
    hs_model_free(m);
    return rc;
}

int main(int argc, char **argv)
{
    const int tiny = argc > 1 && strcmp(argv[1], "--tiny") == 0;
    const int Ns_full[] = {15, 30, 50, 100}, Qs_full[] = {32, 64, 128};
    const int Ns_tiny[] = {15}, Qs_tiny[] = {32};
    const int *Ns = tiny ? Ns_tiny : Ns_full, *Qs = tiny ? Qs_tiny : Qs_full;
    const int nN = tiny ? 1 : 4, nQ = tiny ? 1 : 3;
    printf("# one right-hand-side evaluation, steel shell, c = 0.3 R; median of %d batches\n",
           tiny ? 3 : 15);
    printf("%5s %5s %14s %14s\n", "N", "Q", "us/eval", "evals/s");
    for (int i = 0; i < nN; i++)
        for (int j = 0; j < nQ; j++) {
            double us;
            if (bench(Ns[i], Qs[j], tiny ? 3 : 15, tiny ? 1e-3 : 0.05, &us)) {
                fprintf(stderr, "bench_rhs: N = %d, Q = %d failed\n", Ns[i], Qs[j]);
                return 1;
            }
            printf("%5d %5d %14.3f %14.0f\n", Ns[i], Qs[j], us, 1e6 / us);
        }
    return 0;
}
