/* The dense linear algebra behind the right-hand side and the exponential integrator, each
 * against one right-hand side at the same N (Q = 64), at a mid-impact state (the glass-fibre
 * shell of the 50-mode case, h0 2 mm, h' 10 mm, V 1.5 m/s, rigid-body state at t = 0.5 with
 * every mode slightly excited):
 *   - the Cholesky factorisation and solve of the water-loaded mass (N + 1 unknowns, every
 *     rhs does one): hydroshell's hand-written one against LAPACK's dpotrf/dpotrs, and which
 *     hs_cholesky uses;
 *   - the modal basis of the exponential integrator (dsygvd on 2N + 1 unknowns), in rhs;
 *   - one modal transform (dgemv on 2N + 1), in rhs.
 * Times are medians of 7 batches of at least 20 ms each. Prints Markdown.
 *
 *   bench_linalg [--tiny] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/hydroshell.h"
#include "linalg.h"
#include "modal.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct work {
    hs_model *m;
    hsi_modal *basis;
    size_t n, nm, nq;
    double t, *y, *ydot, *M, *A, *x, *z;
    int which; /* 0 crout, 1 lapack */
} work;

typedef void (*fn)(work *w);

static void f_rhs(work *w) { hs_model_rhs(w->m, w->t, w->y, w->ydot); }
static void f_chol(work *w)
{
    memcpy(w->A, w->M, w->nm * w->nm * sizeof *w->A);
    for (size_t i = 0; i < w->nm; i++) w->x[i] = 1.0;
    if (w->which) {
        hsi_cholesky_lapack(w->nm, w->A);
        hsi_cholesky_lapack_solve(w->nm, w->A, w->x);
    } else {
        hsi_cholesky_crout(w->nm, w->A);
        hsi_cholesky_crout_solve(w->nm, w->A, w->x);
    }
}
static void f_basis(work *w) { hsi_modal_build(w->basis, w->M); }
static void f_transform(work *w) { hsi_modal_to_phys(w->basis, 1, w->z, w->x); }

static double median_time(work *w, fn f, int tiny)
{
    double t[7] = {0};
    const int batches = tiny ? 1 : 7;
    const double min_batch = tiny ? 1e-3 : 0.02;
    for (int b = 0; b < batches; b++) {
        long reps = 1;
        for (;;) {
            const double t0 = now();
            for (long r = 0; r < reps; r++) f(w);
            const double dt = now() - t0;
            if (dt >= min_batch) {
                t[b] = dt / (double)reps;
                break;
            }
            reps *= 2;
        }
    }
    qsort(t, (size_t)batches, sizeof t[0], cmpd);
    return t[batches / 2];
}

static int setup(work *w, int N)
{
    memset(w, 0, sizeof *w);
    hs_params p = hs_params_steel_default();
    const hs_material *g = hs_material_find("gfp");
    p.youngs_modulus = g->youngs_modulus;
    p.poisson_ratio = g->poisson_ratio;
    p.shell_density = g->density;
    p.thickness = 2e-3;
    p.depth = 0.01;
    p.velocity = 1.5;
    p.modes = N;
    hs_nondim nd;
    if (hs_params_nondim(&p, &nd, NULL, 0) || hs_model_alloc(&nd, NULL, &w->m, NULL, 0)) return 1;
    if (hsi_modal_alloc(&nd, &w->basis)) return 1;
    const hs_layout l = hs_model_layout(w->m);
    w->n = l.size;
    w->nm = (size_t)N + 1;
    w->nq = 2 * (size_t)N + 1;
    w->t = 0.5;
    w->y = calloc(w->n, sizeof *w->y);
    w->ydot = calloc(w->n, sizeof *w->ydot);
    w->M = calloc(w->nm * w->nm, sizeof *w->M);
    w->A = calloc(w->nm * w->nm, sizeof *w->A);
    w->x = calloc(w->nq, sizeof *w->x);
    w->z = calloc(w->nq, sizeof *w->z);
    if (!w->y || !w->ydot || !w->M || !w->A || !w->x || !w->z) return 1;
    hs_model_rigid_start(w->m, w->t, w->y);
    for (int n = 2; n <= N; n++) w->y[l.a + (size_t)n] = 1e-3 / (n * n);
    for (size_t k = 0; k < w->nq; k++) w->z[k] = 1.0 / (double)(k + 1);
    if (hs_model_rhs(w->m, w->t, w->y, w->ydot) || hs_model_mass(w->m, w->M) || hsi_modal_build(w->basis, w->M))
        return 1;
    return 0;
}

static void release(work *w)
{
    hs_model_free(w->m);
    hsi_modal_free(w->basis);
    free(w->y);
    free(w->ydot);
    free(w->M);
    free(w->A);
    free(w->x);
    free(w->z);
}

int main(int argc, char **argv)
{
    const int tiny = argc > 1 && strcmp(argv[1], "--tiny") == 0;
    const int Ns[] = {15, 20, 25, 30, 35, 40, 50, 60, 70, 85, 100};
    const int nN = tiny ? 1 : (int)(sizeof Ns / sizeof Ns[0]);
    printf("## Dense linear algebra (bench_linalg)\n\n"
           "Glass-fibre shell at a mid-impact state, Q = 64; medians of 7 batches. The Cholesky "
           "factorisation and solve of the water-loaded mass run once per right-hand side; "
           "`hs_cholesky` takes the faster.\n\n"
           "| N | rhs (us) | Cholesky hand-written (us) | Cholesky LAPACK (us) | LAPACK / hand | hs_cholesky uses | "
           "modal basis dsygvd (us) | basis in rhs | modal transform (us) | transform in rhs |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < nN; i++) {
        work w;
        if (setup(&w, Ns[i])) return fprintf(stderr, "bench_linalg: set-up failed at N = %d\n", Ns[i]), 1;
        const double trhs = median_time(&w, f_rhs, tiny);
        w.which = 0;
        const double tc = median_time(&w, f_chol, tiny);
        w.which = 1;
        const double tl = median_time(&w, f_chol, tiny);
        const double tb = median_time(&w, f_basis, tiny);
        const double tt = median_time(&w, f_transform, tiny);
        /* what hs_cholesky does at this size: the same factor as one of the two */
        memcpy(w.A, w.M, w.nm * w.nm * sizeof *w.A);
        hs_cholesky(w.nm, w.A);
        double *B = malloc(w.nm * w.nm * sizeof *B);
        if (!B) return 1;
        memcpy(B, w.M, w.nm * w.nm * sizeof *B);
        hsi_cholesky_lapack(w.nm, B);
        int lapack = 1;
        for (size_t k = 0; k < w.nm * w.nm && lapack; k++) lapack = w.A[k] == B[k];
        free(B);
        printf("| %d | %.2f | %.2f | %.2f | %.2f | %s | %.0f | %.1f | %.2f | %.2f |\n", Ns[i], 1e6 * trhs, 1e6 * tc,
               1e6 * tl, tl / tc, lapack ? "LAPACK" : "hand-written", 1e6 * tb, tb / trhs, 1e6 * tt, tt / trhs);
        fflush(stdout);
        release(&w);
    }
    printf("\n");
    return 0;
}
