#include "hydroshell/shell.h"

#include <math.h>

/* Coefficients of eqs (23)-(24), i.e. the diagonals D1, D2, D3 of eqs (25)-(26). */
hs_stiffness hs_shell_stiffness(const hs_nondim *nd, int n)
{
    const double a = nd->alpha, b = nd->beta, dn = n, n2 = dn * dn;
    hs_stiffness k;
    k.k_aa = a + b * n2 * n2;
    k.k_ab = n == 0 ? 0.0 : -(a * dn + b * n2 * dn);
    k.k_bb = n == 0 ? 0.0 : (a + b) * n2;
    return k;
}

/* Symmetric 2x2 eigenproblem. The small (bending) eigenvalue is det/lambda_max rather than the
 * difference of two nearly equal numbers, so it keeps its relative accuracy when the membrane
 * branch is 10^4 times stiffer. */
void hs_shell_mode(const hs_nondim *nd, int n, double lambda[2], double vec[2][2])
{
    const hs_stiffness k = hs_shell_stiffness(nd, n);
    if (n == 0) {
        lambda[0] = lambda[1] = k.k_aa;
        vec[0][0] = vec[1][0] = 1.0;
        vec[0][1] = vec[1][1] = 0.0;
        return;
    }
    const double half_tr = 0.5 * (k.k_aa + k.k_bb);
    const double half_diff = 0.5 * (k.k_aa - k.k_bb);
    const double rad = hypot(half_diff, k.k_ab);
    const double big = half_tr + rad;
    const double det = k.k_aa * k.k_bb - k.k_ab * k.k_ab;
    lambda[1] = big;
    lambda[0] = det / big;
    for (int i = 0; i < 2; i++) {
        /* (K - lambda I) v = 0: take the better-conditioned of the two rows. */
        double v0, v1;
        if (fabs(k.k_aa - lambda[i]) >= fabs(k.k_bb - lambda[i])) {
            v0 = -k.k_ab;
            v1 = k.k_aa - lambda[i];
        } else {
            v0 = k.k_bb - lambda[i];
            v1 = -k.k_ab;
        }
        const double norm = hypot(v0, v1);
        vec[i][0] = v0 / norm;
        vec[i][1] = v1 / norm;
    }
}

double hs_shell_frequency_hz(const hs_nondim *nd, double lambda)
{
    const double two_pi = 6.283185307179586476925;
    return lambda > 0.0 ? sqrt(lambda) / (two_pi * nd->time_scale) : 0.0;
}

double hs_shell_max_frequency(const hs_nondim *nd)
{
    double big = hs_shell_stiffness(nd, 0).k_aa;
    for (int n = 1; n <= nd->modes; n++) {
        double lambda[2], vec[2][2];
        hs_shell_mode(nd, n, lambda, vec);
        if (lambda[1] > big) big = lambda[1];
    }
    return sqrt(big);
}
