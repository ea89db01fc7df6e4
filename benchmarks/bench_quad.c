/* The per-point quadrature rule (quadrature_nodes = 0, model.h hs_model_quadrature_nodes) against
 * fixed Gauss-Legendre rules.
 *
 * Section 1 (the error table the rule's constants were chosen from): states of three runs (the
 * thin-steel capture run, R' 156 mm, h0 0.5 mm, h' 5 mm, V 3.5 m/s, at N = 25 and 70; the paper's
 * steel case, h0 5.1 mm, h' 25 mm, at 15 modes; the glass-fibre case, h0 2 mm, h' 10 mm, V 1.5 m/s,
 * at 50 modes; each run with a fixed Q = 256 to its bottom contact at gap 1e-3), taken where the
 * minimum gap first falls below 1, 0.3, 0.1, 0.03, 0.01, 0.003 and at the contact. For each: the
 * dip the rule sees (x*, d), its Q, the relative error (largest entry) of K and G from the rule and
 * from fixed Q = 16 ... 128 against a fixed 2048-node rule.
 *
 * Section 2: whole runs (default options: the exponential integrator, the default tolerances),
 * old (fixed hs_model_quadrature_auto, the setting before) against new (per point) alternating in
 * this one process, with the end time against a fixed Q = 256 reference; wall is the best of the
 * rounds.
 *
 *   bench_quad [--tiny] [--rounds R] [--errors | --runs] [--rtol RTOL] [--case K] */
#include <math.h>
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

typedef struct casedef {
    const char *name, *material;
    double h0, depth, V;
    int N;
} casedef;

static const casedef cases[] = {
    {"capture", "steel", 0.5e-3, 5e-3, 3.5, 25}, {"capture", "steel", 0.5e-3, 5e-3, 3.5, 35},
    {"capture", "steel", 0.5e-3, 5e-3, 3.5, 50}, {"capture", "steel", 0.5e-3, 5e-3, 3.5, 70},
    {"steel", "steel", 5.1e-3, 25e-3, 3.5, 15},  {"gfp", "gfp", 2e-3, 10e-3, 1.5, 50},
};
#define NCASES ((int)(sizeof cases / sizeof cases[0]))

static int nondim_of(const casedef *c, hs_nondim *nd)
{
    hs_params p = hs_params_steel_default();
    const hs_material *mat = hs_material_find(c->material);
    if (mat == NULL) return 1;
    p.youngs_modulus = mat->youngs_modulus;
    p.poisson_ratio = mat->poisson_ratio;
    p.shell_density = mat->density;
    p.thickness = c->h0;
    p.depth = c->depth;
    p.velocity = c->V;
    p.modes = c->N;
    return hs_params_nondim(&p, nd, NULL, 0);
}

static double g_rtol = 0.0; /* --rtol: 0, the integrator's default */
static int g_case = -1;     /* --case: only that row of cases[] */

static hs_run_options run_options(const hs_nondim *nd)
{
    hs_run_options o = hs_run_options_default();
    o.rtol = g_rtol;
    o.t_end = 0.1 / nd->time_scale;
    o.contact_gap = 1e-3;
    return o;
}

static int run_case(const hs_nondim *nd, int Q, double sample, hs_observer obs, void *ctx, double *y, hs_run_result *r)
{
    hs_model_options mo = hs_model_options_default();
    mo.quadrature_nodes = Q;
    hs_model *m = NULL;
    if (hs_model_alloc(nd, &mo, &m, NULL, 0)) return 1;
    const hs_run_options o = run_options(nd);
    const int s = hs_run(m, &o, sample, obs, ctx, y, r);
    hs_model_free(m);
    return s;
}

#define NTHR 6
static const double thresholds[NTHR] = {1.0, 0.3, 0.1, 0.03, 0.01, 0.003};

typedef struct grab {
    int got;
    size_t n;
    double states[NTHR + 1][600];
} grab;

static int grab_obs(void *ctx, double t, const double *y, hs_model *m)
{
    (void)t;
    grab *g = ctx;
    double x, H;
    hs_model_gap_minimum(m, &x, &H);
    while (g->got < NTHR && H <= thresholds[g->got]) memcpy(g->states[g->got++], y, g->n * sizeof *y);
    return 0;
}

static double rel_err(const double *x, const double *r, size_t n)
{
    double e = 0.0, s = 0.0;
    for (size_t i = 0; i < n; i++) {
        e = fmax(e, fabs(x[i] - r[i]));
        s = fmax(s, fabs(r[i]));
    }
    return e / s;
}

/* K and S at (t, y) with Q nodes (0: per point, its Q in *used, its min H in *hmin) */
static int hydro(const hs_nondim *nd, int Q, double t, const double *y, double *K, double *S, int *used, double *xm,
                 double *hmin)
{
    hs_model_options mo = hs_model_options_default();
    mo.quadrature_nodes = Q;
    hs_model *m = NULL;
    if (hs_model_alloc(nd, &mo, &m, NULL, 0)) return 1;
    const int s = hs_model_hydro(m, t, y, K, S);
    if (used) *used = hs_model_quadrature_nodes(m);
    if (hmin) hs_model_gap_minimum(m, xm, hmin);
    hs_model_free(m);
    return s;
}

static int section_errors(int tiny)
{
    const int Qs[] = {16, 24, 32, 48, 64, 96, 128};
    const int nQ = (int)(sizeof Qs / sizeof Qs[0]);
    printf("## Per-point quadrature (bench_quad)\n\n### 1. K and G against a fixed 2048-node rule\n\n");
    printf("States of each run (fixed Q = 256, default tolerances) where min H first falls below 1, 0.3, 0.1, "
           "0.03, 0.01, 0.003, and the bottom contact (1e-3); x* the gap minimum; new Q the per-point rule's "
           "choice; each cell the relative error (largest entry) of K / G.\n\n");
    printf("| case | N | min H | x* | c/R | new Q | new | ");
    for (int j = 0; j < nQ; j++) printf("Q=%d | ", Qs[j]);
    printf("\n|---|---|---|---|---|---|---|");
    for (int j = 0; j < nQ; j++) printf("---|");
    printf("\n");
    for (int k = 0; k < NCASES; k++) {
        if (tiny && k > 0) break;
        if (cases[k].N == 35 || cases[k].N == 50) {
            if (strcmp(cases[k].name, "capture") == 0) continue;
        }
        hs_nondim nd;
        if (nondim_of(&cases[k], &nd)) return 1;
        const size_t n = (size_t)(4 * cases[k].N + 3), nm = (size_t)cases[k].N + 1;
        grab *g = calloc(1, sizeof *g);
        double *K = calloc(nm, sizeof *K), *S = calloc(nm * nm, sizeof *S);
        double *Kr = calloc(nm, sizeof *Kr), *Sr = calloc(nm * nm, sizeof *Sr);
        if (!g || !K || !S || !Kr || !Sr || n > 600) return 1;
        g->n = n;
        hs_run_result r;
        if (run_case(&nd, 256, 1e-3, grab_obs, g, g->states[NTHR], &r)) return 1;
        for (int s = 0; s <= NTHR; s++) {
            if (s < NTHR && s >= g->got) continue;
            const double *y = g->states[s];
            int used;
            double xm, hm;
            if (hydro(&nd, 2048, 0.0, y, Kr, Sr, NULL, &xm, &hm) || hydro(&nd, 0, 0.0, y, K, S, &used, NULL, NULL))
                return 1;
            printf("| %s | %d | %.1e | %.3g | %.3f | %d | %.0e/%.0e |", cases[k].name, cases[k].N, hm, xm,
                   y[n - 1] / nd.R, used, rel_err(K, Kr, nm), rel_err(S, Sr, nm * nm));
            for (int j = 0; j < nQ; j++) {
                if (hydro(&nd, Qs[j], 0.0, y, K, S, NULL, NULL, NULL)) return 1;
                printf(" %.0e/%.0e |", rel_err(K, Kr, nm), rel_err(S, Sr, nm * nm));
            }
            printf("\n");
            fflush(stdout);
        }
        free(g);
        free(K);
        free(S);
        free(Kr);
        free(Sr);
    }
    printf("\n");
    return 0;
}

static int section_runs(int tiny, int rounds)
{
    printf("### 2. Whole runs: fixed hs_model_quadrature_auto (old) against the per-point rule (new)\n\n");
    printf("Exponential integrator, rtol %g (0: its default), contact gap 1e-3; end time relative to the same "
           "run with a fixed Q = 256; wall the best of %d alternating rounds in one process.\n\n",
           g_rtol, rounds);
    printf("| case | N | t_end Q=256 | rel. d t_end old | rel. d t_end new | steps old / new | rejected old / new | "
           "rhs old / new | wall old (s) | wall new (s) | new / old |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < NCASES; k++) {
        if ((tiny && k > 0) || (g_case >= 0 && k != g_case)) continue;
        hs_nondim nd;
        if (nondim_of(&cases[k], &nd)) return 1;
        const size_t n = (size_t)(4 * cases[k].N + 3);
        double *y = calloc(n, sizeof *y);
        if (!y) return 1;
        hs_run_result ref, r[2];
        double wall[2] = {HUGE_VAL, HUGE_VAL};
        if (run_case(&nd, 256, 0.0, NULL, NULL, y, &ref)) return 1;
        const int Qold = hs_model_quadrature_auto(cases[k].N);
        for (int round = 0; round < rounds; round++)
            for (int v = 0; v < 2; v++) {
                const double t0 = now();
                if (run_case(&nd, v ? 0 : Qold, 0.0, NULL, NULL, y, &r[v])) return 1;
                wall[v] = fmin(wall[v], now() - t0);
            }
        printf("| %s | %d | %.12f | %.1e | %.1e | %ld / %ld | %ld / %ld | %ld / %ld | %.3f | %.3f | %.3f |\n",
               cases[k].name, cases[k].N, ref.end.t, r[0].end.t / ref.end.t - 1.0, r[1].end.t / ref.end.t - 1.0,
               r[0].stats.steps, r[1].stats.steps, r[0].stats.error_test_fails, r[1].stats.error_test_fails,
               r[0].stats.rhs_evals, r[1].stats.rhs_evals, wall[0], wall[1], wall[1] / wall[0]);
        fflush(stdout);
        free(y);
    }
    return 0;
}

int main(int argc, char **argv)
{
    int tiny = 0, rounds = 3, only = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0)
            tiny = 1;
        else if (strcmp(argv[i], "--rounds") == 0 && i + 1 < argc)
            rounds = atoi(argv[++i]);
        else if (strcmp(argv[i], "--errors") == 0)
            only = 1;
        else if (strcmp(argv[i], "--runs") == 0)
            only = 2;
        else if (strcmp(argv[i], "--rtol") == 0 && i + 1 < argc)
            g_rtol = atof(argv[++i]);
        else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc)
            g_case = atoi(argv[++i]);
    }
    if (tiny) rounds = 1;
    if (only != 2 && section_errors(tiny)) return 1;
    if (only != 1 && section_runs(tiny, rounds)) return 1;
    return 0;
}
