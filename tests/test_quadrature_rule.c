/* The automatic quadrature rule (hs_model_quadrature_auto): at many modes the added mass S and
 * the forcing K need int_0^c cos(k xi/R)/H up to k = 2N, an argument of 2N c/R. At N = 200 and
 * c = 0.6 R (240 rad) the automatic Q gives S and K to 1e-11 of an independent fine rule
 * (composite 16-point Gauss-Legendre panels, libm sin and cos per term, S formed from eq (22)
 * without the moments, K from eq (20) with the model's jet-root values), which the old fixed
 * Q = 64 misses by orders of magnitude; up to N = 64 the rule is Q = 64 exactly. */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "states.h"

enum { PANEL_NODES = 16 };

/* S (row-major (N+1)^2) and K (N+1) at (c, a, a') by `panels` panels of 16 Gauss nodes */
static int fine_hydro(const hs_nondim *nd, const double *y, const hs_flow *fl, int panels, double *S, double *K)
{
    const int N = nd->modes, nm = N + 1;
    const double R = nd->R, c = fl->c;
    const double *a = y, *da = y + 2 * N + 1;
    double z[PANEL_NODES], w[PANEL_NODES];
    if (hs_gauss_legendre(PANEL_NODES, z, w)) return 1;
    double *phi = calloc((size_t)nm, sizeof *phi), *co = calloc((size_t)nm, sizeof *co);
    double *KA = calloc((size_t)nm, sizeof *KA), *KB = calloc((size_t)nm, sizeof *KB);
    if (!phi || !co || !KA || !KB) {
        free(phi);
        free(co);
        free(KA);
        free(KB);
        return 1;
    }
    memset(S, 0, (size_t)(nm * nm) * sizeof *S);
    const double hp = c / panels;
    for (int p = 0; p < panels; p++)
        for (int q = 0; q < PANEL_NODES; q++) {
            const double x = hp * (p + 0.5 * (1.0 + z[q])), wq = 0.5 * hp * w[q];
            double H = 1.0 + R - sqrt(R * R - x * x) + 0.5 * a[0], ft = 0.5 * da[0], U = -0.5 * da[0] * x;
            phi[0] = x;
            co[0] = 1.0;
            for (int n = 1; n <= N; n++) {
                co[n] = cos(n * x / R);
                phi[n] = R / n * sin(n * x / R);
                H += a[n] * co[n];
                ft += da[n] * co[n];
                U += -R * da[n] / n * sin(n * x / R);
            }
            const double u = U / H;
            for (int m = 0; m <= N; m++) {
                /* eq (22): S_mn = (2/(pi R)) int Phi_m g_n / H, g_0 = x/2, g_n = Phi_n */
                for (int n = 0; n <= N; n++) S[m * nm + n] += wq * phi[m] * (n == 0 ? 0.5 * x : phi[n]) / H;
                KA[m] += -0.5 * wq * u * u * co[m];
                KB[m] += -wq * U * ft / (H * H) * phi[m];
            }
        }
    const double scale = 2.0 / (HS_PI * R), edge = fl->p_c + 0.5 * fl->u_c * fl->u_c;
    for (int m = 0; m <= N; m++) {
        const double phic = m == 0 ? c : R / m * sin(m * c / R);
        K[m] = scale * (edge * phic + KA[m] + KB[m]);
        for (int n = 0; n <= N; n++) S[m * nm + n] *= scale;
    }
    free(phi);
    free(co);
    free(KA);
    free(KB);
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

/* K and S with Q nodes (0: automatic) at (0, y); the flow of that point into *fl */
static int hydro_at(const hs_nondim *nd, int Q, const double *y, double *K, double *S, hs_flow *fl)
{
    hs_model_options o = hs_model_options_default();
    o.quadrature_nodes = Q;
    hs_model *m = NULL;
    if (hs_model_alloc(nd, &o, &m, NULL, 0)) return 1;
    const int s = hs_model_hydro(m, 0.0, y, K, S);
    if (fl) *fl = *hs_model_flow(m);
    hs_model_free(m);
    return s;
}

int main(void)
{
    ht t = {0, 0};
    ht_check(&t,
             hs_model_quadrature_auto(15) == 64 && hs_model_quadrature_auto(64) == 64 &&
                 hs_model_quadrature_auto(65) == 72 && hs_model_quadrature_auto(70) == 72 &&
                 hs_model_quadrature_auto(200) == 200,
             "Q = max(64, N rounded up to 8): %d %d %d %d %d", hs_model_quadrature_auto(15),
             hs_model_quadrature_auto(64), hs_model_quadrature_auto(65), hs_model_quadrature_auto(70),
             hs_model_quadrature_auto(200));
    hs_model_options d = hs_model_options_default();
    ht_check(&t, d.quadrature_nodes == 0, "the default is the automatic rule");

    /* N = 200, c = 0.6 R: 2N c/R = 240 rad */
    const int Ns[] = {50, 200};
    for (int k = 0; k < 2; k++) {
        const int N = Ns[k];
        const size_t nm = (size_t)N + 1;
        const hs_nondim nd = steel_nondim(N);
        hs_model *m = NULL;
        if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 2;
        const size_t n = hs_model_layout(m).size;
        double *y = calloc(n, sizeof *y), *K = calloc(nm, sizeof *K), *S = calloc(nm * nm, sizeof *S);
        double *K64 = calloc(nm, sizeof *K64), *S64 = calloc(nm * nm, sizeof *S64);
        double *Kr = calloc(nm, sizeof *Kr), *Sr = calloc(nm * nm, sizeof *Sr);
        double *Kr2 = calloc(nm, sizeof *Kr2), *Sr2 = calloc(nm * nm, sizeof *Sr2);
        if (!y || !K || !S || !K64 || !S64 || !Kr || !Sr || !Kr2 || !Sr2) return 2;
        ht_rng rng = {2024};
        random_state(m, &rng, 0.6 * nd.R, y);
        hs_model_free(m);
        hs_flow fl;
        if (hydro_at(&nd, 0, y, K, S, &fl) || hydro_at(&nd, 64, y, K64, S64, NULL)) {
            ht_check(&t, 0, "N = %d: state evaluable", N);
            return 1;
        }
        if (N <= 64) {
            ht_check(&t, memcmp(K, K64, nm * sizeof *K) == 0 && memcmp(S, S64, nm * nm * sizeof *S) == 0,
                     "N = %d: the automatic rule is Q = 64, bit for bit", N);
        } else {
            /* the reference's own error from halving its panels */
            if (fine_hydro(&nd, y, &fl, 256, Sr, Kr) || fine_hydro(&nd, y, &fl, 128, Sr2, Kr2)) return 2;
            const double eref = fmax(rel_err(Kr2, Kr, nm), rel_err(Sr2, Sr, nm * nm));
            ht_check(&t, eref <= 1e-13, "N = %d: the fine rule converged (%.2g from halving)", N, eref);
            const double eS = rel_err(S, Sr, nm * nm), eK = rel_err(K, Kr, nm);
            ht_check(&t, eS <= 1e-11 && eK <= 1e-11, "N = %d, 2N c/R = %.0f, automatic Q = %d: S to %.2g, K to %.2g", N,
                     2.0 * N * 0.6, hs_model_quadrature_auto(N), eS, eK);
            const double eS64 = rel_err(S64, Sr, nm * nm), eK64 = rel_err(K64, Kr, nm);
            ht_check(&t, fmax(eS64, eK64) > 1e-8, "N = %d: Q = 64 would miss it (S %.2g, K %.2g)", N, eS64, eK64);
        }
        free(y);
        free(K);
        free(S);
        free(K64);
        free(S64);
        free(Kr);
        free(Sr);
        free(Kr2);
        free(Sr2);
    }
    return ht_finish(&t, "quadrature_rule");
}
