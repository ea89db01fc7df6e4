/* The automatic quadrature rule (quadrature_nodes = 0, picked per point: model.h
 * hs_model_quadrature_nodes): at many modes the added mass S and the forcing K need
 * int_0^c cos(k xi/R)/H up to k = 2N, an argument of 2N c/R. At N = 200 and c = 0.6 R (240 rad)
 * the rule gives S and K to 1e-11 of an independent fine rule (composite 16-point Gauss-Legendre
 * panels, libm sin and cos per term, S formed from eq (22) without the moments, K from eq (20)
 * with the model's jet-root values), which the old fixed Q = 64 misses by orders of magnitude; at
 * N = 50 far from the bottom it meets round-off with fewer than 64 nodes. Near bottom contact
 * (min H 1e-3 and 1e-4, centred and off the centre, N = 25 and 70) it meets 1e-11 and 1e-10 where
 * Q = 64 does not, and its node count follows its formula from the dip's true x* and d.
 * hs_model_quadrature_auto is the fixed rule of the earlier automatic setting. */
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

/* The thin-steel capture run's shell (R' 156 mm, h0 0.5 mm, h' 5 mm, V 3.5 m/s) */
static hs_nondim capture_nondim(int modes)
{
    hs_params p = material_params("steel", 0.5e-3, 5e-3, 3.5, modes);
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    return nd;
}

/* H - a_0/2 of eq (17) at x for the radial modes a (libm per term) */
static double gap_part(const hs_nondim *nd, const double *a, double x)
{
    const double R = nd->R;
    double H = 1.0 + R - sqrt(R * R - x * x);
    for (int n = 1; n <= nd->modes; n++) H += a[n] * cos(n * x / R);
    return H;
}

/* A descending shell wetted to c = 0.6 R whose gap has its minimum h at x = 0 (centred) or, with
 * A cos(8 xi/R) added (a dip near pi R/8 = 0.35 c), off the centre: a_0 is set from the minimum
 * of the rest found on a grid of 20001 points and refined by golden sections. The dip's x* and
 * its pole distance sqrt(2 h / H''(x*)) (H'' by central differences) into *xs, *ds. */
static void dip_state(const hs_nondim *nd, double h, int off, double *y, double *xs, double *ds)
{
    const int N = nd->modes;
    const double R = nd->R, c = 0.6 * R;
    memset(y, 0, (size_t)(4 * N + 3) * sizeof *y);
    double *a = y, *da = y + 2 * N + 1;
    da[0] = -2.0; /* f_t = -1 */
    for (int n = 1; n <= N; n++) da[n] = 0.2 * (n % 2 ? 1.0 : -1.0) / (n * n);
    if (off) a[8] = 0.8;
    const int G = 20000;
    int im = 0;
    double hm = HUGE_VAL;
    for (int i = 0; i <= G; i++) {
        const double v = gap_part(nd, a, c * i / G);
        if (v < hm) hm = v, im = i;
    }
    double lo = c * (im > 0 ? im - 1 : 0) / G, hi = c * (im < G ? im + 1 : G) / G;
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    for (int it = 0; it < 80; it++) {
        const double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
        if (gap_part(nd, a, x1) < gap_part(nd, a, x2))
            hi = x2;
        else
            lo = x1;
    }
    const double x = 0.5 * (lo + hi), e = 1e-3;
    a[0] = 2.0 * (h - gap_part(nd, a, x));
    const double h2 = x < e ? 2.0 * (gap_part(nd, a, e) - gap_part(nd, a, 0.0)) / (e * e)
                            : (gap_part(nd, a, x + e) - 2.0 * gap_part(nd, a, x) + gap_part(nd, a, x - e)) / (e * e);
    *xs = x;
    *ds = sqrt(2.0 * h / h2);
    y[4 * N + 2] = c;
}

static const int ladder[] = {16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024, 1536, 2048, 3072, 4096};

static int next_entry(int q)
{
    int k = 0;
    while (k < 16 && ladder[k] <= q) k++;
    return ladder[k];
}

/* The ladder entry the rule's formula asks for at a dip (x*, d) on [0, c] (model.h) */
static int expected_nodes(int N, double R, double c, double x, double d)
{
    const double u = 2.0 * x / c - 1.0, v = 2.0 * d / c;
    const double semi = 0.5 * (hypot(u - 1.0, v) + hypot(u + 1.0, v)), rho = semi + sqrt(semi * semi - 1.0);
    const double osc = 1.1 * N * c / R, need = fmax(osc, 0.5 * osc + 16.0 / log(rho));
    int k = 0;
    while (k < 16 && ladder[k] < need) k++;
    return ladder[k];
}

/* K and S near bottom contact, min H = 1e-3 and 1e-4, centred and off the centre, at N = 25 and
 * 70: the per-point rule against the fine rule (converged by halving its panels), the fixed
 * Q = 64 failing the same tolerance; its node count against the formula's from the dip's true
 * x* and d. */
static void near_bottom(ht *t)
{
    const int Ns[] = {25, 70};
    const double hs[] = {1e-3, 1e-4};
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++)
            for (int off = 0; off < 2; off++) {
                const int N = Ns[k];
                const size_t nm = (size_t)N + 1;
                const hs_nondim nd = capture_nondim(N);
                double *y = calloc((size_t)(4 * N + 3), sizeof *y), *K = calloc(nm, sizeof *K);
                double *S = calloc(nm * nm, sizeof *S), *K64 = calloc(nm, sizeof *K64);
                double *S64 = calloc(nm * nm, sizeof *S64), *Kr = calloc(nm, sizeof *Kr);
                double *Sr = calloc(nm * nm, sizeof *Sr), *Kr2 = calloc(nm, sizeof *Kr2);
                double *Sr2 = calloc(nm * nm, sizeof *Sr2);
                hs_model *m = NULL;
                hs_flow fl;
                double xs = 0.0, ds = 0.0, xm = 0.0, hm = 0.0;
                int ok = y && K && S && K64 && S64 && Kr && Sr && Kr2 && Sr2;
                if (ok) dip_state(&nd, hs[j], off, y, &xs, &ds);
                ok = ok && !hs_model_alloc(&nd, NULL, &m, NULL, 0) && !hs_model_hydro(m, 0.0, y, K, S);
                ok = ok && !hydro_at(&nd, 64, y, K64, S64, &fl);
                ok = ok && !fine_hydro(&nd, y, &fl, 2048, Sr, Kr) && !fine_hydro(&nd, y, &fl, 1024, Sr2, Kr2);
                if (!ht_check(t, ok, "N = %d, min H %.0e, %s: evaluable", N, hs[j],
                              off ? "off the centre" : "centred")) {
                    hs_model_free(m);
                    free(y), free(K), free(S), free(K64), free(S64), free(Kr), free(Sr), free(Kr2), free(Sr2);
                    continue;
                }
                hs_model_gap_minimum(m, &xm, &hm);
                const int Q = hs_model_quadrature_nodes(m), Qx = expected_nodes(N, nd.R, y[4 * N + 2], xs, ds);
                const double eref = fmax(ht_rel_max(Kr2, Kr, nm), ht_rel_max(Sr2, Sr, nm * nm));
                const double e = fmax(ht_rel_max(K, Kr, nm), ht_rel_max(S, Sr, nm * nm));
                const double e64 = fmax(ht_rel_max(K64, Kr, nm), ht_rel_max(S64, Sr, nm * nm));
                ht_check(t, fabs(hm - hs[j]) <= 1e-3 * hs[j] && fabs(xm - xs) <= 1e-6 * y[4 * N + 2],
                         "N = %d: the state's gap minimum %.4g at x = %.4g (wanted %.0e at %.4g)", N, hm, xm, hs[j],
                         xs);
                ht_check(t, eref <= 1e-12, "N = %d, min H %.0e, %s: the fine rule converged (%.2g from halving)", N,
                         hs[j], off ? "off the centre" : "centred", eref);
                const double tol = hs[j] > 5e-4 ? 1e-11 : 1e-10; /* min H 1e-3, 1e-4 */
                ht_check(t, e <= tol && e64 > tol,
                         "N = %d, min H %.0e, %s (x* %.3g, d %.3g): the rule's Q = %d gives K and S to %.2g (<= %.0e), "
                         "Q = 64 to %.2g",
                         N, hs[j], off ? "off the centre" : "centred", xs, ds, Q, e, tol, e64);
                /* the rule reads d as the narrowest over its nodes, at most the curvature's: here
                 * the formula's Q or the next entry for the parabola-like centred dip, up to twice
                 * it for the off-centre dip, whose sides rise slower than a parabola */
                ht_check(t, off ? Q >= Qx && Q <= 2 * Qx : Q == Qx || Q == next_entry(Qx),
                         "N = %d, min H %.0e, %s: Q = %d, the formula's from the true x* and d: %d", N, hs[j],
                         off ? "off the centre" : "centred", Q, Qx);
                hs_model_free(m);
                free(y), free(K), free(S), free(K64), free(S64), free(Kr), free(Sr), free(Kr2), free(Sr2);
            }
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
            /* far from the bottom (min H ~ 1) the per-point rule takes fewer nodes than Q = 64 and
             * still meets round-off */
            if (fine_hydro(&nd, y, &fl, 256, Sr, Kr)) return 2;
            hs_model *ma = NULL;
            if (hs_model_alloc(&nd, NULL, &ma, NULL, 0) || hs_model_kinematics(ma, 0.0, y)) return 2;
            const int Qa = hs_model_quadrature_nodes(ma);
            hs_model_free(ma);
            const double e = fmax(ht_rel_max(K, Kr, nm), ht_rel_max(S, Sr, nm * nm));
            const double e64 = fmax(ht_rel_max(K64, Kr, nm), ht_rel_max(S64, Sr, nm * nm));
            ht_check(&t, e <= 1e-13 && Qa < 64,
                     "N = %d, far from the bottom: the rule's Q = %d gives K and S to %.2g (Q = 64: %.2g)", N, Qa, e,
                     e64);
        } else {
            /* the reference's own error from halving its panels */
            if (fine_hydro(&nd, y, &fl, 256, Sr, Kr) || fine_hydro(&nd, y, &fl, 128, Sr2, Kr2)) return 2;
            const double eref = fmax(ht_rel_max(Kr2, Kr, nm), ht_rel_max(Sr2, Sr, nm * nm));
            ht_check(&t, eref <= 1e-13, "N = %d: the fine rule converged (%.2g from halving)", N, eref);
            const double eS = ht_rel_max(S, Sr, nm * nm), eK = ht_rel_max(K, Kr, nm);
            ht_check(&t, eS <= 1e-11 && eK <= 1e-11, "N = %d, 2N c/R = %.0f, automatic Q = %d: S to %.2g, K to %.2g", N,
                     2.0 * N * 0.6, hs_model_quadrature_auto(N), eS, eK);
            const double eS64 = ht_rel_max(S64, Sr, nm * nm), eK64 = ht_rel_max(K64, Kr, nm);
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
    near_bottom(&t);
    return ht_finish(&t, "quadrature_rule");
}
