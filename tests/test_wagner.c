/* Wagner's flat-disc flow (src/core/wagner.c) against independent computations: the plate
 * potential by the Green's function of the mixed problem (a log kernel, integrated numerically),
 * the added mass by a double quadrature of that potential, Wagner's condition by quadrature of
 * its defining integrals, and the c-derivatives by finite differences (docs/wagner.md). */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "wagner.h"

#define NQ 96

typedef struct rule {
    double x[NQ], w[NQ]; /* Gauss-Legendre on [0, 1] */
} rule;

static rule make_rule(void)
{
    rule r = {{0.0}, {0.0}};
    hs_gauss_legendre(NQ, r.x, r.w);
    for (int q = 0; q < NQ; q++) r.x[q] = 0.5 * (1.0 + r.x[q]), r.w[q] *= 0.5;
    return r;
}

/* psi_0 = 1/2, psi_j = cos(j x/R): the ring's modes on the plate */
static double psi(int j, double x, double R) { return j == 0 ? 0.5 : cos(j * x / R); }

/* The plate problem's Green's function: phi(x) = (1/pi) int_{-c}^{c} v(xi) L(x, xi) dxi,
 * L = ln|(c^2 - x xi + sqrt((c^2 - x^2)(c^2 - xi^2))) / (c (x - xi))|, for v = psi_j, with
 * xi = c cos(t), each side of the log singularity graded cubically towards it. */
static double phi_green(const rule *r, int j, double x, double c, double R)
{
    const double tx = acos(x / c);
    if (!(tx > 0.0)) return 0.0; /* the edge, where phi vanishes */
    double sum = 0.0;
    const double ends[2][2] = {{0.0, tx}, {HS_PI, tx}}; /* from the regular end to the singular one */
    for (int side = 0; side < 2; side++) {
        const double a = ends[side][0], b = ends[side][1];
        for (int q = 0; q < NQ; q++) {
            const double u = r->x[q], g = 1.0 - (1.0 - u) * (1.0 - u) * (1.0 - u);
            const double t = a + (b - a) * g, dt = (b - a) * 3.0 * (1.0 - u) * (1.0 - u);
            const double xi = c * cos(t);
            if (xi == x) continue; /* a node on the (integrable) singularity itself */
            const double L = log(fabs((c * c - x * xi + sqrt((c * c - x * x) * (c * c - xi * xi))) / (c * (x - xi))));
            sum += r->w[q] * fabs(dt) * psi(j, xi, R) * L * c * sin(t);
        }
    }
    return sum / HS_PI;
}

/* G_mn = (2/(pi R)) int_0^c phi_green[psi_n] psi_m dx, with x = c cos(t), t in [0, pi/2]. */
static double G_direct(const rule *r, int m, int n, double c, double R)
{
    double sum = 0.0;
    for (int q = 0; q < NQ; q++) {
        const double t = 0.5 * HS_PI * r->x[q], x = c * cos(t);
        sum += 0.5 * HS_PI * r->w[q] * phi_green(r, n, x, c, R) * psi(m, x, R) * c * sin(t);
    }
    return 2.0 / (HS_PI * R) * sum;
}

static void potential(ht *t, const rule *r)
{
    const int N = 12;
    const double R = 6.24, c = 2.5;
    hsi_wagner *w = hsi_wagner_alloc(N, R);
    if (!ht_check(t, w != NULL, "Wagner tables allocate")) return;
    hsi_wagner_set_contact(w, c);
    double phi[13], dphi[13], err = 0.0, big = 0.0;
    /* the rigid descent's plate potential is sqrt(c^2 - x^2)/2 per unit of a_0' */
    hsi_wagner_potential(w, 1.0, phi, dphi);
    ht_close(t, phi[0], 0.5 * sqrt(c * c - 1.0), 1e-14, 0, "phi_0 = sqrt(c^2 - x^2)/2 (uniform plate)");
    ht_close(t, dphi[0], 0.5 * c / sqrt(c * c - 1.0), 1e-14, 0, "d phi_0/dc = c / (2 sqrt(c^2 - x^2))");
    const double xs[] = {0.0, 0.7, 1.9, 2.45};
    for (size_t i = 0; i < 4; i++) {
        hsi_wagner_potential(w, xs[i], phi, NULL);
        for (int j = 0; j <= N; j += 3) {
            const double ref = phi_green(r, j, xs[i], c, R);
            err = fmax(err, fabs(phi[j] - ref));
            big = fmax(big, fabs(ref));
        }
    }
    ht_check(t, err < 1e-9 * big, "plate potential phi_j(x) = the Green's function's (max abs err %.2g of %.2g)", err,
             big);

    /* d phi/dc at fixed x and d phi/dx against centred differences */
    const double x0 = 1.3, h = 1e-5;
    double pp[13], pm[13], sl[13];
    hsi_wagner_potential(w, x0, phi, dphi);
    hsi_wagner_slope(w, x0, sl);
    hsi_wagner_set_contact(w, c + h);
    hsi_wagner_potential(w, x0, pp, NULL);
    hsi_wagner_set_contact(w, c - h);
    hsi_wagner_potential(w, x0, pm, NULL);
    double ed = 0.0, es = 0.0;
    for (int j = 0; j <= N; j++) ed = fmax(ed, fabs((pp[j] - pm[j]) / (2 * h) - dphi[j]) / (fabs(dphi[j]) + 1e-3));
    hsi_wagner_set_contact(w, c);
    hsi_wagner_potential(w, x0 + h, pp, NULL);
    hsi_wagner_potential(w, x0 - h, pm, NULL);
    for (int j = 0; j <= N; j++) es = fmax(es, fabs((pp[j] - pm[j]) / (2 * h) - sl[j]) / (fabs(sl[j]) + 1e-3));
    ht_check(t, ed < 1e-7, "d phi_j/dc at fixed x = centred difference (rel %.2g)", ed);
    ht_check(t, es < 1e-7, "d phi_j/dx = centred difference (rel %.2g)", es);
    hsi_wagner_free(w);
}

static void added_mass(ht *t, const rule *r)
{
    const int N = 10;
    const size_t nm = (size_t)N + 1;
    const double R = 6.24;
    hsi_wagner *w = hsi_wagner_alloc(N, R);
    double *G = calloc(nm * nm, sizeof *G), *dG = calloc(nm * nm, sizeof *dG);
    double *Gp = calloc(nm * nm, sizeof *Gp), *Gm = calloc(nm * nm, sizeof *Gm), *L = calloc(nm * nm, sizeof *L);
    if (!ht_check(t, w && G && dG && Gp && Gm && L, "allocations")) goto done;
    const double cs[] = {0.05, 1.0, 3.0, 5.5};
    for (size_t ic = 0; ic < 4; ic++) {
        const double c = cs[ic];
        hsi_wagner_set_contact(w, c);
        hsi_wagner_added_mass(w, G, dG);
        double err = 0.0, big = 0.0, asym = 0.0;
        for (int m = 0; m <= N; m += 2)
            for (int n = 0; n <= N; n += 3) {
                const double ref = G_direct(r, m, n, c, R);
                err = fmax(err, fabs(G[(size_t)m * nm + (size_t)n] - ref));
                big = fmax(big, fabs(ref));
            }
        for (size_t i = 0; i < nm * nm; i++) asym = fmax(asym, fabs(G[i] - G[(i % nm) * nm + i / nm]));
        ht_check(t, err < 1e-9 * big,
                 "c = %g: added mass G = (2/(pi R)) int phi[psi_n] psi_m by quadrature (abs %.2g of %.2g)", c, err,
                 big);
        /* symmetric, and positive semi-definite: a Gram matrix of the modes under the plate
         * operator, whose numerical rank is the number of Chebyshev terms that matter (modes
         * much shorter than the plate are alike to it), so Cholesky of G + 1e-12 tr(G) I
         * succeeds */
        double tr = 0.0;
        for (size_t i = 0; i < nm; i++) tr += G[i * nm + i];
        memcpy(L, G, nm * nm * sizeof *L);
        for (size_t i = 0; i < nm; i++) L[i * nm + i] += 1e-12 * tr;
        int pd = asym == 0.0;
        for (size_t j = 0; pd && j < nm; j++) {
            for (size_t k = 0; k < j; k++) L[j * nm + j] -= L[j * nm + k] * L[j * nm + k];
            pd = L[j * nm + j] > 0.0;
            if (!pd) break;
            L[j * nm + j] = sqrt(L[j * nm + j]);
            for (size_t i = j + 1; i < nm; i++) {
                for (size_t k = 0; k < j; k++) L[i * nm + j] -= L[i * nm + k] * L[j * nm + k];
                L[i * nm + j] /= L[j * nm + j];
            }
        }
        ht_check(t, pd, "c = %g: G symmetric (%.2g) and positive semi-definite", c, asym);
        const double h = 1e-6 * c;
        hsi_wagner_set_contact(w, c + h);
        hsi_wagner_added_mass(w, Gp, NULL);
        hsi_wagner_set_contact(w, c - h);
        hsi_wagner_added_mass(w, Gm, NULL);
        double ed = 0.0, bd = 0.0;
        for (size_t i = 0; i < nm * nm; i++) {
            ed = fmax(ed, fabs((Gp[i] - Gm[i]) / (2 * h) - dG[i]));
            bd = fmax(bd, fabs(dG[i]));
        }
        ht_check(t, ed < 1e-6 * bd, "c = %g: dG/dc = centred difference (abs %.2g of %.2g)", c, ed, bd);
    }
    /* the uniform descent's added mass is pi c^2 / 2 (rho = 1): pi R S_00 / 2 with S_00 = 2 G_00 */
    hsi_wagner_set_contact(w, 1.7);
    hsi_wagner_added_mass(w, G, NULL);
    ht_close(t, 4.0 * HS_PI * R * G[0], HS_PI * 1.7 * 1.7 / 2.0, 1e-14, 0,
             "added mass of the uniform plate 4 pi R G_00 = pi c^2 / 2");
done:
    hsi_wagner_free(w);
    free(G), free(dG), free(Gp), free(Gm), free(L);
}

/* Wagner's condition: Gw_t = int_0^c f_t / sqrt(c^2 - x^2) dx and
 * Gw_c = int_0^1 f_x(c s) s / sqrt(1 - s^2) ds, by quadrature with x = c sin(u). */
static void condition(ht *t, const rule *r)
{
    const int N = 15;
    const double R = 6.24;
    hsi_wagner *w = hsi_wagner_alloc(N, R);
    if (!w) return;
    double a[16], da[16];
    ht_rng rng = {7};
    for (int n = 0; n <= N; n++) {
        a[n] = ht_uniform(&rng, -0.1, 0.1) / (1 + n);
        da[n] = ht_uniform(&rng, -1.0, 1.0) / (1 + n);
    }
    const double cs[] = {0.2, 2.0, 4.9};
    for (size_t ic = 0; ic < 3; ic++) {
        const double c = cs[ic];
        hsi_wagner_set_contact(w, c);
        double Gt, Gc, rt = 0.0, rc = 0.0, rcircle = 0.0;
        hsi_wagner_condition(w, a, da, &Gt, &Gc);
        for (int q = 0; q < NQ; q++) {
            const double u = 0.5 * HS_PI * r->x[q], wq = 0.5 * HS_PI * r->w[q], s = sin(u), x = c * s;
            double ft = 0.5 * da[0], fx = x / sqrt(R * R - x * x);
            const double circle = fx * s;
            for (int n = 1; n <= N; n++) {
                ft += da[n] * cos(n * x / R);
                fx -= a[n] * n / R * sin(n * x / R);
            }
            rt += wq * ft; /* dx / sqrt(c^2 - x^2) = du */
            rc += wq * fx * s;
            rcircle += wq * circle;
        }
        ht_close(t, Gt, rt, 1e-13, 1e-12, "Wagner's condition: Gw_t against quadrature");
        ht_close(t, Gc, rc, 1e-12, 1e-12, "Wagner's condition: Gw_c against quadrature");
        ht_close(t, hsi_wagner_circle_slope(c, R), rcircle, 1e-13, 0,
                 "the circle's part (R/c)(K - E) against quadrature");
    }
    hsi_wagner_free(w);
}

int main(void)
{
    ht t = {0, 0};
    const rule r = make_rule();
    potential(&t, &r);
    added_mass(&t, &r);
    condition(&t, &r);
    return ht_finish(&t, "wagner");
}
