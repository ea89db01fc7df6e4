/* j0 and j1 are X/Open functions of <math.h> */
#define _XOPEN_SOURCE 700

#include "wagner.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/params.h"

struct hsi_wagner {
    int N, K;  /* modes 0..N; odd k = 1, 3, ..., up to K (K odd) for any c < R */
    size_t nk; /* (K + 1) / 2: the row length of C and dC */
    double R, c;
    int tables;      /* C, dC and len hold the current c */
    size_t *len;     /* coefficients of mode j that count at the current c (<= nk) */
    double *C, *dC;  /* C_jk and dC_jk/dc, row j, column (k - 1)/2 */
    double *J0, *J1; /* J_0(beta_j), J_1(beta_j) */
    double *J;       /* J_0..J_{K+1} of one beta (scratch) */
    double *sk, *ck; /* sin(k th), cos(k th) of one point (scratch) */
};

/* Enough odd k that J_k(b) is negligible beyond them for every beta <= b: J_k decays faster
 * than exponentially once k exceeds beta by a few beta^(1/3) (test `wagner` checks the sums
 * against longer ones). */
static int order_for(double b)
{
    int K = (int)ceil(b + 10.0 * cbrt(b) + 25.0);
    return K % 2 ? K : K + 1;
}

hsi_wagner *hsi_wagner_alloc(int N, double R)
{
    hsi_wagner *w = calloc(1, sizeof *w);
    if (w == NULL) return NULL;
    w->N = N;
    w->R = R;
    w->K = order_for((double)N); /* beta_N = N c/R < N */
    w->nk = (size_t)(w->K + 1) / 2;
    const size_t nm = (size_t)N + 1;
    w->C = calloc(nm * w->nk, sizeof *w->C);
    w->dC = calloc(nm * w->nk, sizeof *w->dC);
    w->J0 = calloc(nm, sizeof *w->J0);
    w->J1 = calloc(nm, sizeof *w->J1);
    w->J = calloc((size_t)w->K + 3, sizeof *w->J);
    w->len = calloc(nm, sizeof *w->len);
    w->sk = calloc(w->nk, sizeof *w->sk);
    w->ck = calloc(w->nk, sizeof *w->ck);
    if (!w->C || !w->dC || !w->J0 || !w->J1 || !w->J || !w->sk || !w->ck || !w->len) {
        hsi_wagner_free(w);
        return NULL;
    }
    return w;
}

void hsi_wagner_free(hsi_wagner *w)
{
    if (w == NULL) return;
    free(w->C);
    free(w->dC);
    free(w->J0);
    free(w->J1);
    free(w->J);
    free(w->len);
    free(w->sk);
    free(w->ck);
    free(w);
}

/* J_0..J_{n-1}(x) into J for x > 0 by Miller's backward recurrence J_{k-1} = (2k/x) J_k - J_{k+1},
 * started far above the largest order wanted and normalised by J_0 + 2 sum J_{2j} = 1;
 * rescaled on the way down so that nothing overflows. */
static void bessel_all(double x, double *J, size_t n, size_t start)
{
    double next = 0.0, cur = 1e-300, norm = 0.0;
    for (size_t k = 0; k < n; k++) J[k] = 0.0;
    for (size_t k = start; k > 0; k--) {
        /* cur = J_k (unnormalised), next = J_{k+1} */
        const double prev = 2.0 * (double)k / x * cur - next;
        next = cur;
        cur = prev; /* J_{k-1} */
        if (k - 1 < n) J[k - 1] = cur;
        if ((k - 1) % 2 == 0 && k - 1 > 0) norm += 2.0 * cur;
        if (fabs(cur) > 1e250) {
            cur *= 1e-250, next *= 1e-250, norm *= 1e-250;
            for (size_t i = 0; i < n; i++) J[i] *= 1e-250;
        }
    }
    norm += cur; /* J_0 */
    for (size_t k = 0; k < n; k++) J[k] /= norm;
}

void hsi_wagner_set_contact(hsi_wagner *w, double c)
{
    w->c = c;
    w->tables = 0;
    w->J0[0] = 1.0;
    w->J1[0] = 0.0;
    for (int j = 1; j <= w->N; j++) {
        const double beta = j * c / w->R;
        w->J0[j] = j0(beta);
        w->J1[j] = j1(beta);
    }
}

/* The coefficients C_jk and dC_jk/dc at the current c (W5), made on first use. */
static void make_tables(hsi_wagner *w)
{
    if (w->tables) return;
    const size_t nk = w->nk;
    const double c = w->c;
    /* mode 0: psi_0 = 1/2 is constant, C_01 = 1/2 */
    memset(w->C, 0, nk * sizeof *w->C);
    memset(w->dC, 0, nk * sizeof *w->dC);
    w->C[0] = 0.5;
    w->len[0] = 1;
    for (int j = 1; j <= w->N; j++) {
        const double beta = j * c / w->R, dbeta = j / w->R;
        size_t len = (size_t)(order_for(beta) + 1) / 2;
        if (len > nk) len = nk;
        w->len[j] = len;
        /* Miller's algorithm is accurate when it starts well above both the orders and beta */
        const size_t need = 2 * len + 1; /* J_0..J_{2 len} */
        const size_t start = (size_t)ceil(fmax((double)need, beta) + 20.0 + 4.0 * cbrt(beta + 1.0));
        bessel_all(beta, w->J, need + 1, start);
        double *Cj = w->C + (size_t)j * nk, *dCj = w->dC + (size_t)j * nk;
        const double ib = 1.0 / beta;
        for (size_t i = 0; i < len; i++) {
            const double k = (double)(2 * i + 1), sign = i % 2 ? -1.0 : 1.0;
            const double Jk = w->J[2 * i + 1], Jk1 = w->J[2 * i + 2];
            Cj[i] = sign * 2.0 * k * ib * Jk;
            /* d/dbeta (J_k / beta) = (k - 1) J_k / beta^2 - J_{k+1} / beta: no cancellation at
             * small beta, where the start is */
            dCj[i] = sign * 2.0 * k * ((k - 1.0) * Jk * ib * ib - Jk1 * ib) * dbeta;
        }
    }
    w->tables = 1;
}

void hsi_wagner_added_mass(hsi_wagner *w, double *G, double *dG)
{
    make_tables(w);
    const size_t nm = (size_t)w->N + 1, nk = w->nk;
    const double c = w->c, s = c * c / (2.0 * w->R), ds = c / w->R;
    for (size_t m = 0; m < nm; m++) {
        const double *Cm = w->C + m * nk, *dCm = w->dC + m * nk;
        for (size_t n = m; n < nm; n++) {
            const double *Cn = w->C + n * nk, *dCn = w->dC + n * nk;
            const size_t len = w->len[m] < w->len[n] ? w->len[m] : w->len[n];
            double g = 0.0, dg = 0.0;
            for (size_t i = 0; i < len; i++) {
                const double inv = 1.0 / (double)(2 * i + 1);
                g += Cm[i] * Cn[i] * inv;
                dg += (dCm[i] * Cn[i] + Cm[i] * dCn[i]) * inv;
            }
            if (G) G[m * nm + n] = G[n * nm + m] = s * g;
            if (dG) dG[m * nm + n] = dG[n * nm + m] = ds * g + s * dg;
        }
    }
}

/* K(k) - E(k) by the arithmetic-geometric mean: with a_0 = 1, b_0 = sqrt(1 - k^2),
 * c_n = (a_{n-1} - b_{n-1})/2, K = pi/(2 a_inf) and K - E = K (k^2/2 + sum 2^(n-1) c_n^2), a sum
 * of positive terms, so that K - E (about pi k^2/4 at small k) keeps its relative accuracy. */
double hsi_wagner_circle_slope(double c, double R)
{
    const double k = c / R;
    double a = 1.0, b = sqrt((1.0 - k) * (1.0 + k)), sum = 0.5 * k * k, pow2 = 0.5;
    for (int i = 0; i < 40 && fabs(a - b) > 1e-16 * a; i++) {
        const double an = 0.5 * (a + b), cn = 0.5 * (a - b);
        b = sqrt(a * b);
        a = an;
        pow2 *= 2.0;
        sum += pow2 * cn * cn;
    }
    const double K = HS_PI / (2.0 * a);
    return (R / c) * K * sum;
}

void hsi_wagner_condition(const hsi_wagner *w, const double *a, const double *da, double *Gt, double *Gc)
{
    double t = 0.5 * da[0], s = 0.0;
    for (int n = 1; n <= w->N; n++) {
        t += da[n] * w->J0[n];
        if (a) s += a[n] * (n / w->R) * w->J1[n];
    }
    *Gt = 0.5 * HS_PI * t;
    *Gc = hsi_wagner_circle_slope(w->c, w->R) - 0.5 * HS_PI * s;
}

/* sin(k th), cos(k th) for the odd k of the expansion, by the rotation recurrence. */
static void angles(const hsi_wagner *w, double th, double *sk, double *ck)
{
    const double s1 = sin(th), c1 = cos(th), s2 = 2.0 * s1 * c1, c2 = c1 * c1 - s1 * s1;
    double s = s1, c = c1;
    for (size_t i = 0; i < w->nk; i++) {
        sk[i] = s, ck[i] = c;
        const double sn = s * c2 + c * s2;
        c = c * c2 - s * s2;
        s = sn;
    }
}

void hsi_wagner_potential(hsi_wagner *w, double x, double *phi, double *dphi_dc)
{
    const size_t nm = (size_t)w->N + 1, nk = w->nk;
    const double c = w->c, th = acos(fmin(1.0, fmax(-1.0, x / c)));
    const double cot = cos(th) / sin(th); /* x < c: th > 0 */
    make_tables(w);
    angles(w, th, w->sk, w->ck);
    for (size_t j = 0; j < nm; j++) {
        const double *Cj = w->C + j * nk, *dCj = w->dC + j * nk;
        double p = 0.0, d = 0.0;
        for (size_t i = 0; i < w->len[j]; i++) {
            const double k = (double)(2 * i + 1);
            p += c / k * Cj[i] * w->sk[i];
            d += (Cj[i] + c * dCj[i]) / k * w->sk[i] + Cj[i] * w->ck[i] * cot;
        }
        phi[j] = p;
        if (dphi_dc) dphi_dc[j] = d;
    }
}

void hsi_wagner_slope(hsi_wagner *w, double x, double *dphi_dx)
{
    const size_t nm = (size_t)w->N + 1, nk = w->nk;
    const double th = acos(fmin(1.0, fmax(-1.0, x / w->c))), st = sin(th);
    make_tables(w);
    angles(w, th, w->sk, w->ck);
    for (size_t j = 0; j < nm; j++) {
        const double *Cj = w->C + j * nk;
        double d = 0.0;
        for (size_t i = 0; i < w->len[j]; i++) d += Cj[i] * w->ck[i];
        dphi_dx[j] = -d / st;
    }
}
