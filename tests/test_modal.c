/* The exponential integrator's building blocks: the phi functions of one oscillator against
 * their integral definition, the model's cos and sin on [0, 1] against libm, and the water-loaded modal basis against the closed-form in-vacuo
 * modes and its defining identities. */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "modal.h"
#include "oscillator.h"
#include "trig.h"

/* phi_k(i theta) = int_0^1 e^(i theta (1 - s)) s^(k-1) / (k-1)! ds (k >= 1), by composite
 * Gauss-Legendre, in the form the module returns: alpha_k = Re phi_k, beta_k = Im phi_k / theta
 * (sin(theta u) / theta evaluated as u sinc, so that theta -> 0 is no special case). */
static void phi_by_quadrature(double theta, int k, double *alpha, double *beta)
{
    double z[16], w[16];
    hs_gauss_legendre(16, z, w);
    const int panels = 64 + (int)(theta / 2.0);
    double fact = 1.0;
    for (int i = 2; i < k; i++) fact *= i;
    double re = 0.0, im = 0.0;
    for (int p = 0; p < panels; p++) {
        const double a = (double)p / panels, b = (double)(p + 1) / panels;
        for (int q = 0; q < 16; q++) {
            const double s = 0.5 * (a + b) + 0.5 * (b - a) * z[q], wq = 0.5 * (b - a) * w[q];
            const double u = 1.0 - s, x = theta * u;
            const double sinc = x == 0.0 ? 1.0 : sin(x) / x;
            const double g = pow(s, k - 1) / fact;
            re += wq * cos(x) * g;
            im += wq * u * sinc * g;
        }
    }
    *alpha = re;
    *beta = im;
}

static void test_phi(ht *t)
{
    const double thetas[] = {0.0, 1e-9, 1e-4, 0.3, 0.999999, 1.0, 1.000001, 2.5, 17.0, 100.0, 2e3};
    double worst_q = 0.0, worst_rec = 0.0, worst_exp = 0.0;
    for (size_t i = 0; i < sizeof thetas / sizeof thetas[0]; i++) {
        const double th = thetas[i];
        double al[HS_PHI_ORDER], be[HS_PHI_ORDER];
        hsi_oscillator_phi(th, al, be);
        /* phi_0 = e^(i theta) */
        worst_exp = fmax(worst_exp, fabs(al[0] - cos(th)));
        if (th > 0) worst_exp = fmax(worst_exp, fabs(be[0] * th - sin(th)));
        for (int k = 1; k < HS_PHI_ORDER; k++) {
            double qa, qb;
            phi_by_quadrature(th, k, &qa, &qb);
            /* phi_k is bounded by 1/k!: errors relative to that scale */
            const double scale = 1.0 / (k == 3 ? 6.0 : k == 2 ? 2.0 : 1.0);
            worst_q = fmax(worst_q, fmax(fabs(al[k] - qa), fabs(be[k] - qb)) / scale);
        }
        /* phi_k(z) = z phi_{k+1}(z) + 1/k!: alpha_k = 1/k! - theta^2 beta_{k+1} */
        const double inv_fact[3] = {1.0, 1.0, 0.5};
        for (int k = 0; k < 3; k++)
            worst_rec = fmax(worst_rec,
                             fabs(al[k] - (inv_fact[k] - th * th * be[k + 1])) / fmax(1.0, th * th * fabs(be[k + 1])));
    }
    ht_check(t, worst_exp < 1e-15, "phi_0 = exp(i theta) (max err %.2g)", worst_exp);
    ht_check(t, worst_q < 2e-14,
             "phi_1..phi_3 agree with their integral definition by quadrature, theta = 0 .. 2000, "
             "both sides of the series threshold (max err %.2g of 1/k!)",
             worst_q);
    ht_check(t, worst_rec < 1e-14, "recurrence phi_k = z phi_{k+1} + 1/k! (max err %.2g)", worst_rec);
    /* the series and the closed form meet at the threshold: no jump */
    double a1[HS_PHI_ORDER], b1[HS_PHI_ORDER], a2[HS_PHI_ORDER], b2[HS_PHI_ORDER];
    hsi_oscillator_phi(nextafter(HS_PHI_SERIES, 0.0), a1, b1);
    hsi_oscillator_phi(HS_PHI_SERIES, a2, b2);
    double jump = 0.0;
    for (int k = 0; k < HS_PHI_ORDER; k++) jump = fmax(jump, fmax(fabs(a1[k] - a2[k]), fabs(b1[k] - b2[k])));
    ht_check(t, jump < 1e-15, "series and closed form meet at theta = %g (jump %.2g)", HS_PHI_SERIES, jump);
}

/* The ring's stiffness Kf and mass Mf (modal.h) written out densely, for independent checks. */
static void dense_pencil(const hs_nondim *nd, const double *M, double *K, double *Mf)
{
    const size_t N = (size_t)nd->modes, nm = N + 1, nq = 2 * N + 1;
    memset(K, 0, nq * nq * sizeof *K);
    memset(Mf, 0, nq * nq * sizeof *Mf);
    K[0] = 0.5 * hs_shell_stiffness(nd, 0).k_aa;
    for (size_t n = 1; n < nm; n++) {
        const hs_stiffness k = hs_shell_stiffness(nd, (int)n);
        K[n * nq + n] = k.k_aa;
        K[n * nq + nm + n - 1] = K[(nm + n - 1) * nq + n] = k.k_ab;
        K[(nm + n - 1) * nq + nm + n - 1] = k.k_bb;
    }
    for (size_t i = 0; i < nm; i++)
        for (size_t j = 0; j < nm; j++) Mf[i * nq + j] = M[i * nm + j];
    for (size_t i = nm; i < nq; i++) Mf[i * nq + i] = 1.0;
}

static void test_basis(ht *t, const char *name, hs_params p, double gamma_scale, double tb)
{
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    nd.gamma *= gamma_scale;
    hs_model *m = NULL;
    hsi_modal *b = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0) || hsi_modal_alloc(&nd, &b)) {
        ht_check(t, 0, "%s: allocation", name);
        return;
    }
    const size_t N = (size_t)nd.modes, nm = N + 1, nq = 2 * N + 1;
    const hs_layout l = hs_model_layout(m);
    double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd), *M = calloc(nm * nm, sizeof *M);
    double *K = calloc(nq * nq, sizeof *K), *Mf = calloc(nq * nq, sizeof *Mf), *phi = calloc(nq * nq, sizeof *phi);
    double *e = calloc(nq, sizeof *e), *x = calloc(nq, sizeof *x);
    hs_model_rigid_start(m, tb, y);
    const int s = hs_model_rhs(m, tb, y, yd) || hs_model_mass(m, M) || hsi_modal_build(b, M);
    ht_check(t, s == 0, "%s: basis built at t = %g (c = %.3g)", name, tb, y[l.c]);
    dense_pencil(&nd, M, K, Mf);
    /* the columns of Phi, one unit vector at a time */
    for (size_t k = 0; k < nq; k++) {
        memset(e, 0, nq * sizeof *e);
        e[k] = 1.0;
        hsi_modal_to_phys(b, 1, e, phi + k * nq);
    }
    const double *w2 = hsi_modal_omega2(b);
    double orth = 0.0, diag = 0.0, inv = 0.0;
    double *Mphi = calloc(nq * nq, sizeof *Mphi), *Kphi = calloc(nq * nq, sizeof *Kphi);
    for (size_t k = 0; k < nq; k++)
        for (size_t r = 0; r < nq; r++)
            for (size_t c = 0; c < nq; c++) {
                Mphi[k * nq + r] += Mf[r * nq + c] * phi[k * nq + c];
                Kphi[k * nq + r] += K[r * nq + c] * phi[k * nq + c];
            }
    for (size_t j = 0; j < nq; j++)
        for (size_t k = 0; k < nq; k++) {
            double mjk = 0.0, kjk = 0.0;
            for (size_t r = 0; r < nq; r++) {
                mjk += phi[j * nq + r] * Mphi[k * nq + r];
                kjk += phi[j * nq + r] * Kphi[k * nq + r];
            }
            orth = fmax(orth, fabs(mjk - (j == k)));
            diag = fmax(diag, fabs(kjk - (j == k ? w2[k] : 0.0)) / w2[nq - 1]);
        }
    free(Mphi);
    free(Kphi);
    for (size_t k = 0; k < nq; k++) {
        hsi_modal_from_phys(b, 1, phi + k * nq, x);
        for (size_t j = 0; j < nq; j++) inv = fmax(inv, fabs(x[j] - (j == k)));
    }
    ht_check(t, orth < 1e-12, "%s: Phi^T Mf Phi = I (max err %.2g)", name, orth);
    ht_check(t, diag < 1e-12, "%s: Phi^T Kf Phi = Omega^2 (max err %.2g of omega_max^2)", name, diag);
    ht_check(t, inv < 1e-12, "%s: P Phi = I (max err %.2g)", name, inv);
    ht_check(t, hsi_modal_drift(b, M, 1.0) < 1e-13, "%s: no drift under the basis' own mass (%.2g)", name,
             hsi_modal_drift(b, M, 1.0));
    if (gamma_scale < 1e-100) {
        /* the water switched off: the closed-form 2x2 modes of shell.c, sorted */
        double *lam = calloc(nq, sizeof *lam);
        lam[0] = hs_shell_stiffness(&nd, 0).k_aa;
        for (size_t n = 1; n < nm; n++) {
            double ln[2], v[2][2];
            hs_shell_mode(&nd, (int)n, ln, v);
            lam[2 * n - 1] = fmax(ln[0], 0.0);
            lam[2 * n] = ln[1];
        }
        for (size_t i = 1; i < nq; i++)
            for (size_t j = i; j > 0 && lam[j] < lam[j - 1]; j--) {
                const double tmp = lam[j];
                lam[j] = lam[j - 1];
                lam[j - 1] = tmp;
            }
        /* a symmetric eigensolver is accurate to eps ||K|| in each eigenvalue */
        double worst = 0.0;
        for (size_t k = 0; k < nq; k++) worst = fmax(worst, fabs(w2[k] - lam[k]) / lam[nq - 1]);
        ht_check(t, worst < 1e-14,
                 "%s, water off: omega_k^2 are the in-vacuo modes of shell.c (max err %.2g of "
                 "omega_max^2)",
                 name, worst);
        free(lam);
    } else {
        /* the added mass only lowers frequencies (Rayleigh): every omega_k below its in-vacuo value */
        hsi_modal *bv = NULL;
        double *Mv = calloc(nm * nm, sizeof *Mv);
        for (size_t i = 0; i < nm; i++) Mv[i * nm + i] = i ? 1.0 : 0.5;
        int below = hsi_modal_alloc(&nd, &bv) == 0 && hsi_modal_build(bv, Mv) == 0;
        const double *wv = below ? hsi_modal_omega2(bv) : NULL;
        for (size_t k = 0; below && k < nq; k++) below = w2[k] <= wv[k] + 1e-14 * wv[nq - 1];
        ht_check(t, below,
                 "%s: the water lowers every frequency (the lowest elastic one: %.4g in water, %.4g in vacuo)", name,
                 sqrt(w2[1]), wv ? sqrt(wv[1]) : 0.0);
        /* a change of the mass shows as drift in the modes it touches: M_00 + eps moves mode k
         * by eps phi_0k^2 */
        memcpy(Mv, M, nm * nm * sizeof *Mv);
        Mv[0] += 1e-3;
        double want = 0.0;
        for (size_t k = 0; k < nq; k++) want = fmax(want, 1e-3 * phi[k * nq] * phi[k * nq]);
        ht_close(t, hsi_modal_drift(b, Mv, 1e9), want, 1e-10, 0, "drift of a change in M_00: eps max_k phi_0k^2");
        free(Mv);
        hsi_modal_free(bv);
    }
    free(y);
    free(yd);
    free(M);
    free(K);
    free(Mf);
    free(phi);
    free(e);
    free(x);
    hsi_modal_free(b);
    hs_model_free(m);
}

/* hsi_sincos_unit against libm on 100001 angles of [0, 1] (both ends included): within 2 ulp
 * of 1, the values' own size. */
static void test_sincos(ht *t)
{
    enum { NX = 100001 };
    double *x = malloc(3 * NX * sizeof *x);
    if (x == NULL) {
        ht_check(t, 0, "sincos: out of memory");
        return;
    }
    double *c = x + NX, *s = c + NX;
    for (int i = 0; i < NX; i++) x[i] = (double)i / (NX - 1);
    hsi_sincos_unit(NX, x, c, s);
    double ec = 0.0, es = 0.0;
    for (int i = 0; i < NX; i++) {
        ec = fmax(ec, fabs(c[i] - cos(x[i])));
        es = fmax(es, fabs(s[i] - sin(x[i])));
    }
    ht_check(t, ec <= 4.5e-16 && es <= 4.5e-16, "sincos on [0, 1] within 2 ulp of libm: cos %.2g, sin %.2g", ec, es);
    free(x);
}

int main(void)
{
    ht t = {0, 0};
    test_phi(&t);
    test_sincos(&t);
    const hs_params steel = hs_params_steel_default();
    test_basis(&t, "steel", steel, 1.0, 0.3);
    test_basis(&t, "steel", steel, 1e-300, 0.3);
    hs_params gfp = steel;
    const hs_material *g = hs_material_find("gfp");
    gfp.youngs_modulus = g->youngs_modulus;
    gfp.poisson_ratio = g->poisson_ratio;
    gfp.shell_density = g->density;
    gfp.thickness = 2e-3;
    gfp.depth = 0.01;
    gfp.velocity = 1.5;
    gfp.modes = 50;
    test_basis(&t, "gfp 50 modes", gfp, 1.0, 0.5);
    return ht_finish(&t, "modal");
}
