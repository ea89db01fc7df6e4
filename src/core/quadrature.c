#include "hydroshell/quadrature.h"

#include <math.h>

#include "hydroshell/error.h"
#include "hydroshell/params.h"

/* P_q(z) by the three-term recurrence (stable upward) and P_q'(z) from P_q and P_{q-1}:
 * (1 - z^2) P_q' = q (P_{q-1} - z P_q). */
static void legendre(int q, double z, double *p, double *dp)
{
    double p0 = 1.0, p1 = z;
    for (int k = 2; k <= q; k++) {
        double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    *p = p1;
    *dp = q * (p0 - z * p1) / (1.0 - z * z);
}

/* Newton's method on P_q from the Tricomi initial guess, which lies close enough to each root
 * that a handful of iterations reach round-off for every q. */
int hs_gauss_legendre(int q, double *x, double *w)
{
    if (q < 1 || q > HS_QUADRATURE_MAX || x == NULL || w == NULL) return HS_EINVAL;
    const double pi = HS_PI;
    for (int i = 0; i < (q + 1) / 2; i++) {
        double z = cos(pi * (i + 0.75) / (q + 0.5));
        double p, dp;
        for (int it = 0; it < 100; it++) {
            legendre(q, z, &p, &dp);
            double dz = p / dp;
            z -= dz;
            if (fabs(dz) <= 1e-15 * fabs(z) + 1e-300) break;
        }
        legendre(q, z, &p, &dp);
        double wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[q - 1 - i] = z;
        w[i] = wi;
        w[q - 1 - i] = wi;
    }
    if (q % 2 == 1) x[q / 2] = 0.0;
    return HS_SUCCESS;
}
