/* Gauss-Legendre rules: exactness to degree 2q - 1, symmetry, failure one degree beyond. */
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/params.h"
#include "hydroshell/quadrature.h"

int main(void)
{
    ht t = {0, 0};
    const int qs[] = {1, 2, 3, 5, 8, 16, 33, 64, 128, 257};
    for (size_t i = 0; i < sizeof qs / sizeof qs[0]; i++) {
        const int q = qs[i];
        double *x = malloc((size_t)q * sizeof *x), *w = malloc((size_t)q * sizeof *w);
        if (!x || !w) return 2;
        ht_check(&t, hs_gauss_legendre(q, x, w) == 0, "q = %d builds", q);
        double worst = 0.0, sumw = 0.0, asym = 0.0;
        for (int j = 0; j < q; j++) {
            sumw += w[j];
            asym = fmax(asym, fabs(x[j] + x[q - 1 - j]) + fabs(w[j] - w[q - 1 - j]));
        }
        /* int_{-1}^{1} x^k = 2/(k+1) for even k; check every even degree up to 2q - 2 and
         * odd degrees vanish by symmetry. */
        for (int k = 0; k <= 2 * q - 1; k++) {
            double s = 0.0;
            for (int j = 0; j < q; j++) s += w[j] * pow(x[j], k);
            double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
            worst = fmax(worst, fabs(s - exact));
        }
        ht_check(&t, worst < 2e-14 * (q > 64 ? 4 : 1), "q = %d integrates x^k exactly up to k = %d (err %.2g)", q,
                 2 * q - 1, worst);
        ht_close(&t, sumw, 2.0, 1e-14, 0, "weights sum to 2");
        ht_check(&t, asym < 1e-15, "q = %d symmetric (%.2g)", q, asym);
        /* One degree further the error is the classical remainder
         * 2^(2q+1) (q!)^4 / ((2q+1) ((2q)!)^2) for x^(2q): the rule's degree really is 2q - 1. */
        if (q <= 16) {
            double s = 0.0, lf = lgamma(q + 1.0), l2f = lgamma(2.0 * q + 1.0);
            for (int j = 0; j < q; j++) s += w[j] * pow(x[j], 2 * q);
            const double remainder = exp((2 * q + 1) * log(2.0) + 4 * lf - log1p(2.0 * q) - 2 * l2f);
            ht_close(&t, 2.0 / (2 * q + 1) - s, remainder, 1e-5, 0, "Gauss remainder for x^(2q)");
        }
        free(x);
        free(w);
    }
    double x[4], w[4];
    ht_check(&t, hs_gauss_legendre(0, x, w) != 0, "q = 0 rejected");
    /* Smooth non-polynomial: int_0^pi sin = 2 on a mapped 16-point rule. */
    double xx[16], ww[16], s = 0.0;
    hs_gauss_legendre(16, xx, ww);
    for (int j = 0; j < 16; j++) s += ww[j] * sin(0.5 * HS_PI * (xx[j] + 1.0));
    ht_close(&t, s * 0.5 * HS_PI, 2.0, 1e-14, 0, "int_0^pi sin");
    return ht_finish(&t, "quadrature");
}
