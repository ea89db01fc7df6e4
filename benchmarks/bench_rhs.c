/* Cost and accuracy of one right-hand-side evaluation (eqs 25-28), hydroshell against the
 * paper's recipe taken literally (benchmarks/literal.c), and the quadrature the loads need as
 * the shell nears the bottom. Prints Markdown (benchmarks/run puts it into RESULTS.md).
 *
 *   bench_rhs [--tiny] [--peak SSE2_GFLOPS,AVX512_GFLOPS] [--csv FILE]
 *
 * 1. Mid-impact state (the steel shell of hs_params_steel_default with N modes, c = 0.3 R on
 *    the rigid-body state, every mode slightly excited). For N = 15, 30, 50, 100 and
 *    Q = 32, 64, 128: hydroshell's error in K and S against a very fine reference (ref_hydro,
 *    8192 Gauss points), its time per evaluation (median of batches), the flop count (literal.c)
 *    and the rate; the literal baseline at the smallest grid M whose K and S are at least as
 *    accurate (M from a scan, errors measured the same way), its time, and the ratio.
 * 2. Near the bottom: states of a steel run (N = 15 and N = 50) where the minimum gap first
 *    falls below 1e-1 and 1e-2, and the contact state at 1e-3; error of K and S against Q, and
 *    the time per evaluation at the Q those need.
 * 3. Whole steel runs (N = 15, RK4 at h = 2e-5) at several Q: what the quadrature does to the
 *    outcome.
 * `--tiny` runs a smoke-sized version of 1 (N = 15, Q = 32, one M) and skips 2 and 3. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/hydroshell.h"
#include "literal.h"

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

/* The benchmark's settings, from the command line. */
typedef struct bench {
    double min_batch;           /* seconds per timed batch */
    int batches;                /* timed batches per median */
    double peak_sse2, peak_avx; /* GFLOP/s of one core (bench_peak), 0: unknown */
    FILE *csv;                  /* NULL: no CSV */
} bench;

/* median seconds per call of f over b->batches batches, each at least b->min_batch long */
typedef int (*evalfn)(void *ctx);
static double time_median(const bench *b, evalfn f, void *ctx)
{
    long reps = 1;
    for (;;) {
        const double t0 = now();
        for (long r = 0; r < reps; r++)
            if (f(ctx)) return -1.0;
        if (now() - t0 >= b->min_batch) break;
        reps *= 2;
    }
    double *ts = calloc((size_t)b->batches, sizeof *ts);
    if (!ts) return -1.0;
    for (int k = 0; k < b->batches; k++) {
        const double t0 = now();
        for (long r = 0; r < reps; r++) f(ctx);
        ts[k] = (now() - t0) / (double)reps;
    }
    qsort(ts, (size_t)b->batches, sizeof *ts, cmp);
    const double med = ts[b->batches / 2];
    free(ts);
    return med;
}

typedef struct hs_ctx {
    hs_model *m;
    const double *y;
    double *yd;
} hs_ctx;
static int hs_eval(void *p)
{
    hs_ctx *c = p;
    return hs_model_rhs(c->m, 0.0, c->y, c->yd);
}

typedef struct lit_ctx {
    lit_model *l;
    const double *y;
    double *yd;
} lit_ctx;
static int lit_eval(void *p)
{
    lit_ctx *c = p;
    return lit_rhs(c->l, c->y, c->yd);
}

/* max |x - r| / max |r| */
static double rel_err(const double *x, const double *r, size_t n)
{
    double e = 0.0, s = 0.0;
    for (size_t i = 0; i < n; i++) {
        e = fmax(e, fabs(x[i] - r[i]));
        s = fmax(s, fabs(r[i]));
    }
    return s > 0.0 ? e / s : e;
}

typedef struct errs {
    double K, S;
} errs;
static double emax(errs e) { return fmax(e.K, e.S); }

static hs_nondim steel_nd(int N)
{
    hs_params p = hs_params_steel_default();
    p.modes = N;
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    return nd;
}

/* the mid-impact state of section 1 */
static void mid_state(const hs_nondim *nd, const hs_layout *l, hs_model *m, double *y)
{
    const double t = 0.015 * nd->R;
    hs_model_rigid_start(m, t, y);
    for (int n = 2; n <= nd->modes; n++) {
        y[l->a + n] = 1e-4 / n;
        y[l->da + n] = 1e-2 / n;
    }
}

static errs hs_errors(const hs_nondim *nd, int Q, const double *y, const double *Kr, const double *Sr)
{
    const size_t n1 = (size_t)nd->modes + 1;
    hs_model_options o = hs_model_options_default();
    o.quadrature_nodes = Q;
    hs_model *m = NULL;
    errs e = {HUGE_VAL, HUGE_VAL};
    double *K = calloc(n1, sizeof *K), *S = calloc(n1 * n1, sizeof *S);
    if (K && S && !hs_model_alloc(nd, &o, &m, NULL, 0) && !hs_model_hydro(m, 0.0, y, K, S)) {
        e.K = rel_err(K, Kr, n1);
        e.S = rel_err(S, Sr, n1 * n1);
    }
    hs_model_free(m);
    free(K);
    free(S);
    return e;
}

static errs lit_errors(const hs_nondim *nd, int M, const double *y, const double *Kr, const double *Sr)
{
    const size_t n1 = (size_t)nd->modes + 1;
    errs e = {HUGE_VAL, HUGE_VAL};
    lit_model *l = lit_alloc(nd, M);
    double *K = calloc(n1, sizeof *K), *S = calloc(n1 * n1, sizeof *S);
    if (l && K && S && !lit_hydro(l, y, K, S)) {
        e.K = rel_err(K, Kr, n1);
        e.S = rel_err(S, Sr, n1 * n1);
    }
    lit_free(l);
    free(K);
    free(S);
    return e;
}

static double hs_time(const bench *b, const hs_nondim *nd, int Q, const double *y)
{
    hs_model_options o = hs_model_options_default();
    o.quadrature_nodes = Q;
    hs_model *m = NULL;
    if (hs_model_alloc(nd, &o, &m, NULL, 0)) return -1.0;
    double *yd = calloc(hs_model_layout(m).size, sizeof *yd);
    hs_ctx c = {m, y, yd};
    const double t = yd ? time_median(b, hs_eval, &c) : -1.0;
    free(yd);
    hs_model_free(m);
    return t;
}

static double lit_time(const bench *b, const hs_nondim *nd, int M, const double *y, double *acc_err,
                       const double *acc_hs)
{
    lit_model *l = lit_alloc(nd, M);
    const size_t n = 4 * (size_t)nd->modes + 3, n1 = (size_t)nd->modes + 1;
    double *yd = calloc(n, sizeof *yd);
    if (!l || !yd) return -1.0;
    lit_ctx c = {l, y, yd};
    const double t = time_median(b, lit_eval, &c);
    if (acc_err) *acc_err = rel_err(yd + 2 * nd->modes + 1, acc_hs, n1);
    lit_free(l);
    free(yd);
    return t;
}

/* grid sizes of the literal scan: multiples of 4 growing by about 2^(1/4) */
static int next_M(int M)
{
    int n = (int)ceil(M * 1.189207115);
    return (n + 3) / 4 * 4;
}

#define MAX_SCAN 80

typedef struct scan {
    int n;
    int M[MAX_SCAN];
    double e[MAX_SCAN];
} scan;

static void lit_scan(const hs_nondim *nd, const double *y, const double *Kr, const double *Sr, int Mmax, scan *s)
{
    s->n = 0;
    for (int M = 16; M <= Mmax && s->n < MAX_SCAN; M = next_M(M)) {
        s->M[s->n] = M;
        s->e[s->n] = emax(lit_errors(nd, M, y, Kr, Sr));
        s->n++;
    }
}

/* smallest scanned M whose error is <= target; else the M of the smallest error (flagged) */
static int match_M(const scan *s, double target, int *reached)
{
    int best = 0;
    for (int i = 0; i < s->n; i++) {
        if (s->e[i] <= target) {
            *reached = 1;
            return i;
        }
        if (s->e[i] < s->e[best]) best = i;
    }
    *reached = 0;
    return best;
}

typedef struct tol_row {
    int N;
    double tol;
    int Q;
    double eq, t;
    int M;
    double em, tl;
} tol_row;

static int section_mid(const bench *b, int tiny)
{
    tol_row tol_rows[16];
    int ntol = 0, nscan = 0;
    char scans[4][1024];
    const int Ns_full[] = {15, 30, 50, 100}, Qs_full[] = {32, 64, 128};
    const int Ns_tiny[] = {15}, Qs_tiny[] = {32};
    const int *Ns = tiny ? Ns_tiny : Ns_full, *Qs = tiny ? Qs_tiny : Qs_full;
    const int nN = tiny ? 1 : 4, nQ = tiny ? 1 : 3;
    const int panels = tiny ? 16 : 512;
    printf("## 1. One right-hand side: hydroshell against the literal recipe\n\n");
    printf("State: steel shell (hs_params_steel_default) with N modes, c = 0.3 R on the rigid-body "
           "state at t = 0.015 R, a_n = 1e-4/n, a_n' = 1e-2/n for n >= 2. Error = max(e_K, e_S), "
           "e_K = max_m |K_m - K_ref| / max |K_ref| and the same for S, against the composite "
           "Gauss reference (%d panels x 16 nodes, libm trigonometry, long double sums; its own "
           "error is the change from %d to %d panels, column `ref`). The literal baseline runs at "
           "the smallest grid M (scanned in steps of 2^(1/4)) whose error is no larger than "
           "hydroshell's; `*` marks an M where the baseline never gets there (its best M is "
           "used). Times: median of %d batches of >= %.0f ms; `a'' diff`: the baseline's "
           "accelerations against hydroshell's (relative). GFLOP/s from the analytic flop count "
           "(literal.c); %% of one core's peak for the build's SSE2 code (2-wide multiply + add) "
           "and for the hardware's AVX-512 FMA, both measured by bench_peak.\n\n",
           panels, panels / 2, panels, b->batches, b->min_batch * 1e3);
    printf("| N | Q | hydroshell us | error | kflop | GFLOP/s | %% SSE2 peak | %% AVX-512 peak | "
           "literal M | literal us | literal error | literal GFLOP/s | a'' diff | ratio | ref |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < nN; i++) {
        const int N = Ns[i];
        const hs_nondim nd = steel_nd(N);
        hs_model *m = NULL;
        if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 1;
        const hs_layout l = hs_model_layout(m);
        const size_t n1 = (size_t)N + 1;
        double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd);
        double *Kr = calloc(n1, sizeof *Kr), *Sr = calloc(n1 * n1, sizeof *Sr);
        double *K2 = calloc(n1, sizeof *K2), *S2 = calloc(n1 * n1, sizeof *S2);
        if (!y || !yd || !Kr || !Sr || !K2 || !S2) return 1;
        mid_state(&nd, &l, m, y);
        if (ref_hydro(&nd, y, panels, Kr, Sr) || ref_hydro(&nd, y, panels / 2, K2, S2)) return 1;
        const double eref = fmax(rel_err(K2, Kr, n1), rel_err(S2, Sr, n1 * n1));
        scan s;
        lit_scan(&nd, y, Kr, Sr, tiny ? 64 : (N >= 100 ? 1 << 16 : 1 << 17), &s);
        for (int j = 0; j < nQ; j++) {
            const int Q = Qs[j];
            const errs e = hs_errors(&nd, Q, y, Kr, Sr);
            const double t = hs_time(b, &nd, Q, y);
            /* hydroshell's accelerations at this Q, for the baseline's a'' comparison */
            hs_model_options o = hs_model_options_default();
            o.quadrature_nodes = Q;
            hs_model *mq = NULL;
            hs_model_alloc(&nd, &o, &mq, NULL, 0);
            hs_model_rhs(mq, 0.0, y, yd);
            int reached;
            const int k = match_M(&s, emax(e), &reached);
            double adiff;
            const double tl = lit_time(b, &nd, s.M[k], y, &adiff, yd + l.da);
            hs_model_free(mq);
            if (t < 0 || tl < 0) return 1;
            const double f = flops_hydroshell(N, Q, NULL), fl = flops_literal(N, s.M[k], NULL);
            const double gf = f / t * 1e-9, gfl = fl / tl * 1e-9;
            char p1[16] = "-", p2[16] = "-"; /* without --peak: no fractions */
            if (b->peak_sse2 > 0) snprintf(p1, sizeof p1, "%.0f", 100 * gf / b->peak_sse2);
            if (b->peak_avx > 0) snprintf(p2, sizeof p2, "%.1f", 100 * gf / b->peak_avx);
            printf("| %d | %d | %.2f | %.1e | %.1f | %.2f | %s | %s | %d%s | %.0f | %.1e | %.2f | %.1e "
                   "| %.0f | %.0e |\n",
                   N, Q, t * 1e6, emax(e), f * 1e-3, gf, p1, p2, s.M[k], reached ? "" : "*", tl * 1e6, s.e[k], gfl,
                   adiff, tl / t, eref);
            if (b->csv)
                fprintf(b->csv, "rhs,%d,%d,%.6e,%.3e,%.3e,%.6e,%d,%.6e,%.3e,%.6e\n", N, Q, t, e.K, e.S, f, s.M[k], tl,
                        s.e[k], fl);
            fflush(stdout);
        }
        if (!tiny) {
            /* equal accuracy at fixed targets: the smallest Q and the smallest M that reach each */
            const double tols[] = {1e-6, 1e-10, 1e-13};
            const int Qscan[] = {4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128};
            for (size_t k = 0; k < sizeof tols / sizeof tols[0]; k++) {
                int Qmin = -1;
                double eq = 0.0;
                for (size_t j = 0; j < sizeof Qscan / sizeof Qscan[0] && Qmin < 0; j++) {
                    eq = emax(hs_errors(&nd, Qscan[j], y, Kr, Sr));
                    if (eq <= tols[k]) Qmin = Qscan[j];
                }
                int reached;
                const int km = match_M(&s, tols[k], &reached);
                if (Qmin < 0 || !reached) continue;
                const double t = hs_time(b, &nd, Qmin, y), tl = lit_time(b, &nd, s.M[km], y, NULL, NULL);
                tol_rows[ntol++] = (tol_row){N, tols[k], Qmin, eq, t, s.M[km], s.e[km], tl};
            }
            char buf[1024];
            int off = snprintf(buf, sizeof buf, "N=%d:", N);
            for (int k = 0; k < s.n && off < (int)sizeof buf - 40; k += 4)
                off += snprintf(buf + off, sizeof buf - (size_t)off, " M=%d %.0e,", s.M[k], s.e[k]);
            snprintf(scans[nscan++], sizeof scans[0], "%s", buf);
        }
        free(y);
        free(yd);
        free(Kr);
        free(Sr);
        free(K2);
        free(S2);
        hs_model_free(m);
    }
    if (!tiny) {
        printf("\nThe literal baseline's error against M (every fourth scanned M):\n\n");
        for (int k = 0; k < nscan; k++) printf("- %s\n", scans[k]);
        printf("\nEqual accuracy at fixed targets: the smallest Q (of 4, 6, 8, 12, ..., 128) and "
               "the smallest scanned M whose error is at most the target, and their times.\n\n");
        printf("| N | target | Q | error | hydroshell us | M | error | literal us | ratio |\n"
               "|---|---|---|---|---|---|---|---|---|\n");
        for (int k = 0; k < ntol; k++) {
            const tol_row *r = &tol_rows[k];
            printf("| %d | %.0e | %d | %.1e | %.2f | %d | %.1e | %.0f | %.0f |\n", r->N, r->tol, r->Q, r->eq,
                   r->t * 1e6, r->M, r->em, r->tl * 1e6, r->tl / r->t);
            if (b->csv)
                fprintf(b->csv, "tol,%d,%d,%.6e,%.3e,,,%d,%.6e,%.3e,\n", r->N, r->Q, r->t, r->eq, r->M, r->tl, r->em);
        }
    }
    printf("\n");
    return 0;
}

/* ---- near the bottom ---------------------------------------------------------------------- */

typedef struct grab {
    const double *thresholds; /* descending */
    int nthr, got;
    size_t n;
    double *states; /* nthr x n */
    double *gaps;
} grab;

static int grab_obs(void *ctx, double t, const double *y, hs_model *m)
{
    (void)t;
    grab *g = ctx;
    double x, H;
    hs_model_gap_minimum(m, &x, &H);
    while (g->got < g->nthr && H <= g->thresholds[g->got]) {
        memcpy(g->states + (size_t)g->got * g->n, y, g->n * sizeof *y);
        g->gaps[g->got] = H;
        g->got++;
    }
    return 0;
}

static int section_bottom(const bench *b)
{
    const int Ns[] = {15, 50};
    const int Qs[] = {16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512};
    const int nQ = (int)(sizeof Qs / sizeof Qs[0]);
    const double thr[] = {1e-1, 1e-2};
    printf("## 2. Quadrature near the bottom\n\n");
    printf("States of the steel run (CVODE BDF KLU, rtol 1e-8, defaults otherwise; samples every "
           "1e-3 h'/V) where the minimum gap min H first falls below 1e-1 and 1e-2, and the "
           "bottom-contact state (min H = contact gap 1e-3). Error of K and S against Q (as in "
           "section 1, reference 512 x 16 Gauss points); then the smallest Q reaching 1e-8 and "
           "1e-12 and the time per right-hand side there (Q = 64: the default).\n\n");
    for (int a = 0; a < 2; a++) {
        const int N = Ns[a];
        const hs_nondim nd = steel_nd(N);
        hs_model *m = NULL;
        if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 1;
        const hs_layout l = hs_model_layout(m);
        const size_t n1 = (size_t)N + 1;
        double st[3 * 400], gaps[3];
        if (l.size > 400) return 1;
        grab g = {thr, 2, 0, l.size, st, gaps};
        hs_run_options o = hs_run_options_default();
        o.linear_solver = HS_LINSOL_KLU;
        hs_run_result r;
        const double t0 = now();
        hs_run(m, &o, 1e-3, grab_obs, &g, st + 2 * l.size, &r);
        const double wall = now() - t0;
        if (r.end.kind != HS_EVENT_BOTTOM || g.got < 2) {
            printf("N = %d: the run did not reach the bottom (%s)\n\n", N, r.message);
            hs_model_free(m);
            continue;
        }
        hs_model_kinematics(m, r.end.t, st + 2 * l.size);
        double xm;
        hs_model_gap_minimum(m, &xm, &gaps[2]);
        printf("Steel, N = %d (run: %.1f s, bottom contact at t = %.6f h'/V, x* = %.3g).\n\n", N, wall, r.end.t, xm);
        printf("| min H | c/R |");
        for (int j = 0; j < nQ; j++) printf(" Q=%d |", Qs[j]);
        printf(" Q for 1e-8 | Q for 1e-12 | ref |\n|---|---|");
        for (int j = 0; j < nQ + 3; j++) printf("---|");
        printf("\n");
        int qneed[3][2];
        for (int s = 0; s < 3; s++) {
            const double *y = st + (size_t)s * l.size;
            double *Kr = calloc(n1, sizeof *Kr), *Sr = calloc(n1 * n1, sizeof *Sr);
            double *K2 = calloc(n1, sizeof *K2), *S2 = calloc(n1 * n1, sizeof *S2);
            if (!Kr || !Sr || !K2 || !S2) return 1;
            ref_hydro(&nd, y, 512, Kr, Sr);
            ref_hydro(&nd, y, 256, K2, S2);
            const double eref = fmax(rel_err(K2, Kr, n1), rel_err(S2, Sr, n1 * n1));
            printf("| %.1e | %.3f |", gaps[s], y[l.c] / nd.R);
            qneed[s][0] = qneed[s][1] = -1;
            for (int j = 0; j < nQ; j++) {
                const double e = emax(hs_errors(&nd, Qs[j], y, Kr, Sr));
                printf(" %.0e |", e);
                if (qneed[s][0] < 0 && e <= 1e-8) qneed[s][0] = Qs[j];
                if (qneed[s][1] < 0 && e <= 1e-12) qneed[s][1] = Qs[j];
                if (b->csv) fprintf(b->csv, "bottom,%d,%d,%.3e,%.3e\n", N, Qs[j], gaps[s], e);
            }
            printf(" %d | %d | %.0e |\n", qneed[s][0], qneed[s][1], eref);
            free(Kr);
            free(Sr);
            free(K2);
            free(S2);
        }
        /* cost of those Q, at the contact state */
        printf("\nTime per right-hand side at the contact state, N = %d:", N);
        const int qs_cost[] = {32, 64, 96, 128, 192, 256};
        double t64 = hs_time(b, &nd, 64, st + 2 * l.size);
        for (size_t j = 0; j < sizeof qs_cost / sizeof qs_cost[0]; j++) {
            const double t = qs_cost[j] == 64 ? t64 : hs_time(b, &nd, qs_cost[j], st + 2 * l.size);
            printf(" Q=%d %.2f us (%.2fx);", qs_cost[j], t * 1e6, t / t64);
        }
        printf("\n\n");
        hs_model_free(m);
        fflush(stdout);
    }
    return 0;
}

/* ---- whole runs against Q ----------------------------------------------------------------- */

/* ctx: the largest inner strain at theta = 0 so far */
static int peak_obs(void *ctx, double t, const double *y, hs_model *m)
{
    (void)t;
    double *peak = ctx;
    const hs_layout l = hs_model_layout(m);
    const double e = hs_strain_at(hs_model_nondim(m), &l, y, 0.0).inner;
    if (e > *peak) *peak = e;
    return 0;
}

static int section_runs(void)
{
    const int Qs[] = {24, 32, 48, 64, 96, 128, 256};
    printf("## 3. Whole steel runs (N = 15) against Q\n\n");
    printf("RK4 at h = 2e-5 h'/V (its own errors, bench_workprec: t_e 5e-12, c 2e-14, peak "
           "strain 7e-11), contact gap 1e-3; peak inner strain at theta = 0 over samples every "
           "1e-3 h'/V. Differences against Q = 256 (relative for the peak).\n\n");
    printf("| Q | end event | t_end (h'/V) | d t_end | c_end | d c | peak eps_inner(0) | d peak (rel) | "
           "wall s |\n|---|---|---|---|---|---|---|---|---|\n");
    const hs_nondim nd = steel_nd(15);
    const int nQ = (int)(sizeof Qs / sizeof Qs[0]);
    double te[8], ce[8], pk[8], wall[8];
    hs_run_result rs[8];
    for (int j = 0; j < nQ; j++) {
        hs_model_options mo = hs_model_options_default();
        mo.quadrature_nodes = Qs[j];
        hs_model *m = NULL;
        if (hs_model_alloc(&nd, &mo, &m, NULL, 0)) return 1;
        const hs_layout l = hs_model_layout(m);
        double *y = calloc(l.size, sizeof *y);
        if (!y) return 1;
        hs_run_options o = hs_run_options_default();
        o.integrator = HS_INTEGRATOR_RK4;
        o.rk4_step = 2e-5;
        pk[j] = -HUGE_VAL;
        hs_run(m, &o, 1e-3, peak_obs, &pk[j], y, &rs[j]);
        te[j] = rs[j].end.t;
        ce[j] = y[l.c];
        wall[j] = rs[j].stats.wall_seconds;
        free(y);
        hs_model_free(m);
    }
    const int r = nQ - 1;
    for (int j = 0; j < nQ; j++)
        printf("| %d | %s | %.12f | %.1e | %.12f | %.1e | %.9e | %.1e | %.2f |\n", Qs[j], hs_event_name(rs[j].end.kind),
               te[j], te[j] - te[r], ce[j], ce[j] - ce[r], pk[j], (pk[j] - pk[r]) / fabs(pk[r]), wall[j]);
    printf("\n");
    return 0;
}

int main(int argc, char **argv)
{
    int tiny = 0;
    bench bb = {0.03, 11, 0.0, 0.0, NULL}, *b = &bb;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0) {
            tiny = 1;
        } else if (strcmp(argv[i], "--peak") == 0 && i + 1 < argc) {
            if (sscanf(argv[++i], "%lf,%lf", &b->peak_sse2, &b->peak_avx) != 2) return 2;
        } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
            b->csv = fopen(argv[++i], "w");
            if (!b->csv) return 2;
            fprintf(b->csv, "kind,N,Q,hs_s_or_gap,eK_or_err,eS,hs_flops,lit_M,lit_s,lit_err,lit_flops\n");
        } else {
            fprintf(stderr, "usage: bench_rhs [--tiny] [--peak SSE2,AVX512] [--csv FILE]\n");
            return 2;
        }
    }
    if (tiny) {
        b->min_batch = 1e-3;
        b->batches = 3;
    }
    int rc = section_mid(b, tiny);
    if (!rc && !tiny) rc = section_bottom(b);
    if (!rc && !tiny) rc = section_runs();
    if (b->csv) fclose(b->csv);
    return rc;
}
