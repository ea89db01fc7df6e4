/* Whole-run cost of the exponential integrator against the mode count, at the thin-steel capture
 * point (R' 156 mm, h0 0.5 mm, h' 5 mm, V 3.5 m/s, contact gap 1e-3, no samples, the default
 * tolerances and quadrature): the mass solved by conjugate gradients against the basis's mass
 * (the default) and factorised at every right-hand side (run option mass_direct, the path
 * before), alternately in this one process; each wall time is the best of the rounds.
 * Per component, unit costs at a state of the same run (the state at half its end time):
 * one right-hand side with the direct solve, the Cholesky factorisation and solve of the mass,
 * one conjugate-gradient iteration (two products with nm x nm matrices, nm = N + 1), one basis
 * (dsygvd on 2N + 1) and one modal transform; times the run's counts they split the wall time.
 * Prints Markdown and the exponent of wall against N fitted over N >= 50.
 *
 *   bench_modes [--tiny] [--rounds R] [N ...] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/hydroshell.h"
#include "lapack.h"
#include "linalg.h"
#include "modal.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct point {
    hs_nondim nd;
    hs_model *m;
    hs_run_options o;
    size_t n, nm, nq;
    double *y;
} point;

static int setup(point *p, int N)
{
    memset(p, 0, sizeof *p);
    hs_params par = hs_params_steel_default();
    par.radius = 0.156;
    par.thickness = 0.5e-3;
    par.depth = 5e-3;
    par.velocity = 3.5;
    par.modes = N;
    if (hs_params_nondim(&par, &p->nd, NULL, 0) || hs_model_alloc(&p->nd, NULL, &p->m, NULL, 0)) return 1;
    p->n = hs_model_layout(p->m).size;
    p->nm = (size_t)N + 1;
    p->nq = 2 * (size_t)N + 1;
    p->y = calloc(p->n, sizeof *p->y);
    p->o = hs_run_options_default();
    p->o.t_end = 0.1 / p->nd.time_scale;
    p->o.contact_gap = 1e-3;
    return p->y == NULL;
}

static void release(point *p)
{
    hs_model_free(p->m);
    free(p->y);
}

static int run(point *p, int direct, double t_end, hs_run_result *r)
{
    hs_run_options o = p->o;
    o.mass_direct = direct;
    if (t_end > 0.0) o.t_end = t_end;
    return hs_run(p->m, &o, 0.0, NULL, NULL, p->y, r);
}

/* seconds per call of the loop body, the best of 5 batches of at least 10 ms */
#define TIME_IT(out, body)                                    \
    do {                                                      \
        double best_ = HUGE_VAL;                              \
        for (int b_ = 0; b_ < 5; b_++) {                      \
            long reps_ = 1;                                   \
            for (;;) {                                        \
                const double t0_ = now();                     \
                for (long r_ = 0; r_ < reps_; r_++) {         \
                    body;                                     \
                }                                             \
                const double dt_ = now() - t0_;               \
                if (dt_ >= 0.01) {                            \
                    best_ = fmin(best_, dt_ / (double)reps_); \
                    break;                                    \
                }                                             \
                reps_ *= 2;                                   \
            }                                                 \
        }                                                     \
        (out) = best_;                                        \
    } while (0)

typedef struct units {
    double rhs, chol, iter, basis, transform;
} units;

/* unit costs at the state of the run at half its end time */
static int unit_costs(point *p, double t_half, units *u)
{
    hs_run_result r;
    if (run(p, 1, t_half, &r) || r.end.kind != HS_EVENT_END_TIME) return 1;
    const size_t nm = p->nm, nq = p->nq;
    double *yd = calloc(p->n, sizeof *yd), *M = calloc(nm * nm, sizeof *M), *A = calloc(nm * nm, sizeof *A);
    double *x = calloc(nq, sizeof *x), *z = calloc(nq, sizeof *z);
    hsi_modal *basis = NULL;
    int s = !yd || !M || !A || !x || !z || hsi_modal_alloc(&p->nd, &basis);
    if (!s) s = hs_model_rhs(p->m, t_half, p->y, yd) || hs_model_mass(p->m, M);
    if (!s) {
        TIME_IT(u->rhs, hs_model_rhs(p->m, t_half, p->y, yd));
        TIME_IT(u->chol, {
            memcpy(A, M, nm * nm * sizeof *A);
            for (size_t i = 0; i < nm; i++) x[i] = 1.0;
            hs_cholesky(nm, A);
            hs_cholesky_solve(nm, A, x);
        });
        const hsi_lapack_int in = (hsi_lapack_int)nm, inc = 1;
        const double one = 1.0, zero = 0.0;
        for (size_t i = 0; i < nq; i++) z[i] = 1.0 / (double)(i + 1);
        TIME_IT(u->iter, {
            dgemv_("T", &in, &in, &one, M, &in, z, &inc, &zero, x, &inc, 1);
            dgemv_("T", &in, &in, &one, A, &in, x, &inc, &zero, z, &inc, 1);
        });
        TIME_IT(u->basis, hsi_modal_build(basis, M));
        TIME_IT(u->transform, hsi_modal_to_phys(basis, 1, z, x));
    }
    hsi_modal_free(basis);
    free(yd);
    free(M);
    free(A);
    free(x);
    free(z);
    return s;
}

int main(int argc, char **argv)
{
    int Ns[32], nN = 0, rounds = 2, tiny = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0)
            tiny = 1;
        else if (strcmp(argv[i], "--rounds") == 0 && i + 1 < argc)
            rounds = atoi(argv[++i]);
        else if (nN < 32)
            Ns[nN++] = atoi(argv[i]);
    }
    if (nN == 0) {
        const int def[] = {15, 25, 35, 50, 70, 100, 140, 200};
        nN = tiny ? 1 : 8;
        for (int i = 0; i < nN; i++) Ns[i] = tiny ? 10 : def[i];
    }
    if (tiny) rounds = 1;
    printf("## Whole-run cost against the mode count (bench_modes)\n\n"
           "Thin-steel capture point (R' 156 mm, h0 0.5 mm, h' 5 mm, V 3.5 m/s), default tolerances and "
           "quadrature, no samples; old: the mass factorised at every rhs (`mass_direct`), new: conjugate "
           "gradients against the basis's mass; best of %d alternating rounds in one process. Unit costs at the "
           "run's state at half its end time; the split is unit cost x count (new path), the rest of the "
           "right-hand side (trigonometry, moments, K, G) is rhs minus Cholesky.\n\n",
           rounds);
    printf("| N | end time old | end time new | steps old / new | rhs old / new | refreshes | CG it/solve | "
           "fallbacks | wall old (s) | wall new (s) | new / old | us/rhs old | us/rhs new | rhs w/o solve (us) | "
           "Cholesky (us) | CG iteration (us) | basis (us) | transform (us) | new: rhs w/o solve %% | solves %% | "
           "refreshes %% | transforms %% |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    double lx[32], lo[32], ln[32];
    int nfit = 0;
    for (int k = 0; k < nN; k++) {
        point p;
        if (setup(&p, Ns[k])) return 1;
        hs_run_result r[2];
        double wall[2] = {HUGE_VAL, HUGE_VAL};
        for (int round = 0; round < rounds; round++)
            for (int d = 1; d >= 0; d--) {
                const double t0 = now();
                if (run(&p, d, 0.0, &r[d])) return 1;
                wall[d] = fmin(wall[d], now() - t0);
            }
        units u;
        if (unit_costs(&p, 0.5 * r[0].end.t, &u)) return 1;
        const hs_stats *sn = &r[0].stats, *so = &r[1].stats;
        const double rhs_rest = u.rhs - u.chol;
        const long solves = sn->rhs_evals - 1; /* the start's rhs comes before the first basis */
        const double it_per = (double)sn->mass_iterations / (double)(solves > 0 ? solves : 1);
        const double t_rest = (double)sn->rhs_evals * rhs_rest;
        /* below 30 modes the new path solves directly too (model.h) */
        const double t_solve = sn->mass_iterations == 0
                                   ? (double)sn->rhs_evals * u.chol
                                   : (double)sn->mass_iterations * u.iter + (double)sn->mass_fallbacks * u.chol;
        const double t_basis = (double)sn->basis_refreshes * u.basis;
        const double t_tr = 3.0 * (double)sn->rhs_evals * u.transform;
        printf("| %d | %.9f | %.9f | %ld / %ld | %ld / %ld | %ld | %.2f | %ld | %.3f | %.3f | %.3f | %.2f | %.2f | "
               "%.2f | %.2f | %.3f | %.0f | %.2f | %.0f | %.0f | %.0f | %.0f |\n",
               Ns[k], r[1].end.t, r[0].end.t, so->steps, sn->steps, so->rhs_evals, sn->rhs_evals, sn->basis_refreshes,
               it_per, sn->mass_fallbacks, wall[1], wall[0], wall[0] / wall[1], 1e6 * wall[1] / (double)so->rhs_evals,
               1e6 * wall[0] / (double)sn->rhs_evals, 1e6 * rhs_rest, 1e6 * u.chol, 1e6 * u.iter, 1e6 * u.basis,
               1e6 * u.transform, 100 * t_rest / wall[0], 100 * t_solve / wall[0], 100 * t_basis / wall[0],
               100 * t_tr / wall[0]);
        fflush(stdout);
        if (Ns[k] >= 50) {
            lx[nfit] = log(Ns[k]);
            lo[nfit] = log(wall[1]);
            ln[nfit] = log(wall[0]);
            nfit++;
        }
        release(&p);
    }
    if (nfit >= 2) {
        double mx = 0, mo = 0, mn = 0;
        for (int i = 0; i < nfit; i++) mx += lx[i] / nfit, mo += lo[i] / nfit, mn += ln[i] / nfit;
        double sxx = 0, sxo = 0, sxn = 0;
        for (int i = 0; i < nfit; i++) {
            sxx += (lx[i] - mx) * (lx[i] - mx);
            sxo += (lx[i] - mx) * (lo[i] - mo);
            sxn += (lx[i] - mx) * (ln[i] - mn);
        }
        printf("\nwall ~ N^p fitted over N >= 50 (least squares in logs): old p = %.2f, new p = %.2f\n", sxo / sxx,
               sxn / sxx);
    }
    return 0;
}
