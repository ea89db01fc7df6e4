#include "literal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI HS_PI

struct lit_model {
    hs_nondim nd;
    int N, M;
    double *kaa, *kab, *kbb;
    double *cn, *sn;     /* cos, sin(n x/R) at one grid point, n = 0..N */
    double *g, *usq, *I; /* U f_t / H^2, u^2 and int_x^c U f_t / H^2 on the grid */
    double *T;           /* upper triangle of sum_i w_i s_m s_n / H_i, row 0: x s_n, T00: x^2 */
    double *K, *S, *A, *rhs;
};

lit_model *lit_alloc(const hs_nondim *nd, int M)
{
    if (M < 4 || M % 2) return NULL;
    lit_model *l = calloc(1, sizeof *l);
    if (!l) return NULL;
    l->nd = *nd;
    l->N = nd->modes;
    l->M = M;
    const size_t n = (size_t)l->N + 1, g = (size_t)M + 1;
    l->kaa = calloc(n, sizeof(double));
    l->kab = calloc(n, sizeof(double));
    l->kbb = calloc(n, sizeof(double));
    l->cn = calloc(n, sizeof(double));
    l->sn = calloc(n, sizeof(double));
    l->g = calloc(g, sizeof(double));
    l->usq = calloc(g, sizeof(double));
    l->I = calloc(g, sizeof(double));
    l->T = calloc(n * n, sizeof(double));
    l->K = calloc(n, sizeof(double));
    l->S = calloc(n * n, sizeof(double));
    l->A = calloc(n * n, sizeof(double));
    l->rhs = calloc(n, sizeof(double));
    if (!l->kaa || !l->kab || !l->kbb || !l->cn || !l->sn || !l->g || !l->usq || !l->I || !l->T || !l->K || !l->S ||
        !l->A || !l->rhs) {
        lit_free(l);
        return NULL;
    }
    for (size_t k = 0; k < n; k++) {
        const hs_stiffness s = hs_shell_stiffness(nd, (int)k);
        l->kaa[k] = s.k_aa;
        l->kab[k] = s.k_ab;
        l->kbb[k] = s.k_bb;
    }
    return l;
}

void lit_free(lit_model *l)
{
    if (!l) return;
    free(l->kaa);
    free(l->kab);
    free(l->kbb);
    free(l->cn);
    free(l->sn);
    free(l->g);
    free(l->usq);
    free(l->I);
    free(l->T);
    free(l->K);
    free(l->S);
    free(l->A);
    free(l->rhs);
    free(l);
}

/* cos(n th), sin(n th), n = 0..N: one libm sincos, then the angle-addition recurrence */
static void trig(int N, double th, double *cn, double *sn)
{
    const double c1 = cos(th), s1 = sin(th);
    cn[0] = 1.0;
    sn[0] = 0.0;
    for (int n = 1; n <= N; n++) {
        cn[n] = cn[n - 1] * c1 - sn[n - 1] * s1;
        sn[n] = sn[n - 1] * c1 + cn[n - 1] * s1;
    }
}

/* eq (17) and U(x; a') at x, with the current trig tables */
static void kin(const lit_model *l, const double *y, double x, double *H, double *ft, double *U)
{
    const int N = l->N;
    const double R = l->nd.R;
    const double *a = y, *da = y + 2 * N + 1; /* hydroshell's layout: a, b, a', b', c */
    double h = 1.0 + R - sqrt(R * R - x * x) + 0.5 * a[0], f = 0.5 * da[0], u = -0.5 * da[0] * x;
    for (int n = 1; n <= N; n++) {
        h += a[n] * l->cn[n];
        f += da[n] * l->cn[n];
        u -= R * da[n] / n * l->sn[n];
    }
    *H = h;
    *ft = f;
    *U = u;
}

static double simpson_weight(int i, int M) { return (i == 0 || i == M) ? 1.0 : (i % 2 ? 4.0 : 2.0); }

int lit_hydro(lit_model *l, const double *y, double *Kout, double *Sout)
{
    const int N = l->N, M = l->M;
    const size_t n1 = (size_t)N + 1;
    const double R = l->nd.R, c = y[4 * N + 2];
    if (!(c > 0.0 && c < R)) return -1;
    const double h = c / M;
    double *T = l->T, *cn = l->cn, *sn = l->sn;
    memset(T, 0, n1 * n1 * sizeof *T);
    /* pass 1: kinematics at every grid point; the S sums as one rank-1 update per point */
    for (int i = 0; i <= M; i++) {
        const double x = i * h;
        trig(N, x / R, cn, sn);
        double H, ft, U;
        kin(l, y, x, &H, &ft, &U);
        if (!(H > 0.0)) return -1;
        l->g[i] = U * ft / (H * H);
        l->usq[i] = (U / H) * (U / H);
        const double wh = simpson_weight(i, M) / H;
        T[0] += wh * x * x;
        for (int m = 1; m <= N; m++) {
            T[m] += wh * x * sn[m];
            const double t = wh * sn[m];
            double *Tm = T + (size_t)m * n1;
            for (int k = m; k <= N; k++) Tm[k] += t * sn[k];
        }
    }
    /* the jet root, eq (15) with U_c, H_c of eq (18) */
    trig(N, c / R, cn, sn);
    double Hc, ftc, Uc;
    kin(l, y, c, &Hc, &ftc, &Uc);
    if (!(Hc > 1.0)) return -1;
    const double sq = sqrt(Hc), uc = Uc / Hc;
    const double pc = Uc * Uc / (2.0 * Hc * Hc * (sq - 1.0));
    /* pass 2: the nested integral I(x_i) = int_{x_i}^c U f_t / H^2, cumulative Simpson from c:
     * even points by pairs from x_M, odd points by pairs from x_{M-1} (whose first interval uses
     * the quadratic through the last three points) */
    l->I[M] = 0.0;
    l->I[M - 1] = h / 12.0 * (-l->g[M - 2] + 8.0 * l->g[M - 1] + 5.0 * l->g[M]);
    for (int i = M - 2; i >= 0; i--) l->I[i] = l->I[i + 2] + h / 3.0 * (l->g[i] + 4.0 * l->g[i + 1] + l->g[i + 2]);
    /* pass 3: K(x) of eq (21) at the grid points and its projection, eq (20) */
    double *K = l->K;
    memset(K, 0, n1 * sizeof *K);
    for (int i = 0; i <= M; i++) {
        const double x = i * h;
        trig(N, x / R, cn, sn);
        const double Kx = pc + 0.5 * (uc * uc - l->usq[i]) - l->I[i];
        const double w = simpson_weight(i, M) * Kx;
        for (int m = 0; m <= N; m++) K[m] += w * cn[m];
    }
    const double sc = h / 3.0;
    for (int m = 0; m <= N; m++) K[m] *= 2.0 / (PI * R) * sc;
    /* S, eq (22) as corrected (docs/model.md, "Modal projection") */
    double *S = l->S;
    S[0] = T[0] * sc / (PI * R);
    for (int m = 1; m <= N; m++) {
        S[(size_t)m * n1] = T[m] * sc / (PI * m); /* S_m0 */
        S[m] = 2.0 * T[m] * sc / (PI * m);        /* S_0m */
        for (int k = m; k <= N; k++) {
            const double v = 2.0 * R / (PI * m * k) * T[(size_t)m * n1 + k] * sc;
            S[(size_t)m * n1 + k] = S[(size_t)k * n1 + m] = v;
        }
    }
    if (Kout) memcpy(Kout, K, n1 * sizeof *K);
    if (Sout) memcpy(Sout, S, n1 * n1 * sizeof *S);
    l->rhs[0] = Uc / (2.0 * (Hc - sq)); /* c', kept for lit_rhs */
    return 0;
}

/* Gaussian elimination with partial pivoting, A (n x n row-major) overwritten, b -> x */
static int gauss_solve(size_t n, double *A, double *b)
{
    for (size_t k = 0; k < n; k++) {
        size_t p = k;
        for (size_t i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
        if (!(fabs(A[p * n + k]) > 0.0)) return -1;
        if (p != k) {
            for (size_t j = 0; j < n; j++) {
                const double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
            const double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        const double inv = 1.0 / A[k * n + k];
        for (size_t i = k + 1; i < n; i++) {
            const double f = A[i * n + k] * inv;
            if (f == 0.0) continue;
            for (size_t j = k + 1; j < n; j++) A[i * n + j] -= f * A[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (size_t i = n; i-- > 0;) {
        double s = b[i];
        for (size_t j = i + 1; j < n; j++) s -= A[i * n + j] * b[j];
        b[i] = s / A[i * n + i];
    }
    return 0;
}

int lit_rhs(lit_model *l, const double *y, double *ydot)
{
    if (lit_hydro(l, y, NULL, NULL)) return -1;
    const int N = l->N;
    const size_t n1 = (size_t)N + 1;
    const double cdot = l->rhs[0], gamma = l->nd.gamma;
    const double *a = y, *b = y + n1, *da = y + 2 * N + 1, *db = y + 3 * N + 2;
    double *A = l->A, *x = l->rhs;
    for (size_t i = 0; i < n1; i++) {
        const double bi = i == 0 ? 0.0 : b[i - 1];
        x[i] = gamma * l->K[i] - l->kaa[i] * a[i] - l->kab[i] * bi;
        for (size_t j = 0; j < n1; j++) A[i * n1 + j] = gamma * l->S[i * n1 + j] + (i == j ? 1.0 : 0.0);
    }
    if (gauss_solve(n1, A, x)) return -1;
    memcpy(ydot, da, n1 * sizeof *ydot);
    memcpy(ydot + n1, db, (n1 - 1) * sizeof *ydot);
    memcpy(ydot + 2 * N + 1, x, n1 * sizeof *ydot);
    for (int k = 1; k <= N; k++) ydot[3 * N + 1 + k] = -(l->kab[k] * a[k] + l->kbb[k] * b[k - 1]);
    ydot[4 * N + 2] = cdot;
    return 0;
}

/* ---- the fine reference ------------------------------------------------------------------- */

int ref_hydro(const hs_nondim *nd, const double *y, int panels, double *Kout, double *Sout)
{
    const int N = nd->modes;
    const size_t n1 = (size_t)N + 1;
    const double R = nd->R, c = y[4 * N + 2];
    const double *a = y, *da = y + 2 * N + 1;
    if (!(c > 0.0 && c < R) || panels < 1) return -1;
    double z[16], w[16];
    hs_gauss_legendre(16, z, w);
    long double *T = calloc(n1 * n1, sizeof *T), *KA = calloc(n1, sizeof *KA), *KB = calloc(n1, sizeof *KB);
    double *s = calloc(n1, sizeof *s), *co = calloc(n1, sizeof *co);
    int rc = -1;
    if (!T || !KA || !KB || !s || !co) goto done;
    const double hp = c / panels;
    for (int p = 0; p < panels; p++)
        for (int q = 0; q < 16; q++) {
            const double x = hp * (p + 0.5 * (1.0 + z[q])), wq = 0.5 * hp * w[q];
            double H = 1.0 + R - sqrt(R * R - x * x) + 0.5 * a[0], ft = 0.5 * da[0];
            double U = -0.5 * da[0] * x;
            for (int n = 1; n <= N; n++) {
                co[n] = cos(n * x / R);
                s[n] = sin(n * x / R);
                H += a[n] * co[n];
                ft += da[n] * co[n];
                U -= R * da[n] / n * s[n];
            }
            co[0] = 1.0;
            s[0] = 0.0;
            if (!(H > 0.0)) goto done;
            const long double wh = (long double)wq / (long double)H;
            const double u = U / H;
            /* K: -(1/2) int u^2 cos(m x/R) and -int U f_t Phi_m / H^2 */
            const long double wa = -0.5L * (long double)wq * (long double)u * (long double)u;
            const long double wb = -(long double)wq * (long double)U * (long double)ft / (long double)(H * H);
            KA[0] += wa;
            KB[0] += wb * (long double)x;
            for (int m = 1; m <= N; m++) {
                KA[m] += wa * (long double)co[m];
                KB[m] += wb * (long double)(R / m) * (long double)s[m];
            }
            T[0] += wh * (long double)x * (long double)x;
            for (int m = 1; m <= N; m++) {
                T[m] += wh * (long double)x * (long double)s[m];
                for (int k = m; k <= N; k++) T[(size_t)m * n1 + k] += wh * (long double)s[m] * (long double)s[k];
            }
        }
    {
        double Hc = 1.0 + R - sqrt(R * R - c * c) + 0.5 * a[0], Uc = -0.5 * da[0] * c;
        for (int n = 1; n <= N; n++) {
            Hc += a[n] * cos(n * c / R);
            Uc -= R * da[n] / n * sin(n * c / R);
        }
        if (!(Hc > 1.0)) goto done;
        const double sq = sqrt(Hc), uc = Uc / Hc;
        const double pc = Uc * Uc / (2.0 * Hc * Hc * (sq - 1.0)), edge = pc + 0.5 * uc * uc;
        if (Kout)
            for (int m = 0; m <= N; m++) {
                const double phic = m == 0 ? c : R / m * sin(m * c / R);
                Kout[m] = (double)(2.0L / (long double)(PI * R) * ((long double)(edge * phic) + KA[m] + KB[m]));
            }
    }
    if (Sout) {
        Sout[0] = (double)(T[0] / (long double)(PI * R));
        for (int m = 1; m <= N; m++) {
            Sout[(size_t)m * n1] = (double)(T[m] / (long double)(PI * m));
            Sout[m] = (double)(2.0L * T[m] / (long double)(PI * m));
            for (int k = m; k <= N; k++)
                Sout[(size_t)m * n1 + k] = Sout[(size_t)k * n1 + m] =
                    (double)(2.0L * (long double)R / (long double)(PI * m * k) * T[(size_t)m * n1 + k]);
        }
    }
    rc = 0;
done:
    free(T);
    free(KA);
    free(KB);
    free(s);
    free(co);
    return rc;
}

/* ---- flop counts ---------------------------------------------------------------------------
 * Counted from the loop nests (one flop per +, -, *, /, sqrt; constant-size scalar work
 * ignored), with n = N + 1 and q = Q rounded up to a multiple of 8 (the padded rows that the
 * 8-lane sums run over; q = Q for Q = 32, 64, 128):
 *   build_nodes            4Q + 6(N-1)Q                  xi, weights, angle; cos/sin recurrence
 *   node kinematics        13Q + 6NQ                     circle, H, f_t, U
 *   1/H                    Q
 *   K (eq 20, swapped)     11Q + N(4q + 27)              node weights; two 8-lane sums per mode
 *   S moments              2Q + (2q+7) + (N+1)(2q+7)     weights, xi^2 row, C_0..C_N
 *                          + N(5q + 7)                   C_{N+1}..C_{2N} by the 3-term recurrence
 *                          + N(2q + 9) + 3N(N+1)/2 + N   the xi sin row, G_mn from the moments
 *   system                 7n + n(n+1)/2                 right side, lower triangle of the matrix
 *   Cholesky               n(n-1)(n-2)/3 + 7n(n-1)/2 + 6n
 *   solve                  2n(n-1) + 6n
 *   rest                   17N + 4N                      U_c, H_c at c; b'' rows
 * libm: 2Q + 4 (sincos at the nodes, at c twice). Leading terms: (25N + 29) Q + n^3/3. */
double flops_hydroshell(int N, int Q, double *libm)
{
    const double n = N + 1.0, Nd = N, Qd = Q, q = (double)((Q + 7) / 8 * 8);
    double f = 4 * Qd + 6 * (Nd - 1) * Qd;
    f += 13 * Qd + 6 * Nd * Qd + 3 * Nd;
    f += Qd;
    f += 11 * Qd + Nd * (4 * q + 27);
    f += 2 * Qd + (2 * q + 7) + (Nd + 1) * (2 * q + 7) + Nd * (5 * q + 7) + Nd * (2 * q + 9) + 3 * Nd * (Nd + 1) / 2 +
         Nd;
    f += 7 * n + n * (n + 1) / 2;
    f += n * (n - 1) * (n - 2) / 3 + 3.5 * n * (n - 1) + 6 * n;
    f += 2 * n * (n - 1) + 6 * n;
    f += 21 * Nd;
    if (libm) *libm = 2 * Qd + 4;
    return f;
}

/* lit_rhs, with G = M + 1 grid points:
 *   pass 1, per point: trig recurrence 6N + 1, kinematics 7 (circle) + 3 + 1 + 2 + 8N (H, f_t
 *     each 2 per mode, U 4), g and u^2 5, weight 1, S row 0: 3 + 3N, rank-1 update N (t = w s_m)
 *     + N(N+1) (2 per upper-triangle entry)            -> G (N^2 + 19N + 23)
 *   pass 2: 6 per point                                  -> 6G
 *   pass 3, per point: trig 6N + 1, K(x) 6, weight 1, projection 2(N+1)   -> G (8N + 10)
 *   scaling and S assembly: 4n + 4N + 6 N(N+1)/2
 *   system: 4n + 2n^2; Gaussian elimination: 2n^3/3 (update) + n^2 (pivot search, multipliers)
 *     + n^2 (back substitution)
 * libm: 2 (G + G) + O(N) (sincos per grid point in passes 1 and 3). Leading: G N^2 + 2n^3/3. */
double flops_literal(int N, int M, double *libm)
{
    const double n = N + 1.0, Nd = N, G = M + 1.0;
    double f = G * (Nd * Nd + 19 * Nd + 23) + 6 * G + G * (8 * Nd + 10);
    f += 4 * n + 4 * Nd + 3 * Nd * (Nd + 1);
    f += 4 * n + 2 * n * n + 2.0 / 3.0 * n * n * n + 2 * n * n;
    if (libm) *libm = 4 * G + 4;
    return f;
}
