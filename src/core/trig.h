/* cos and sin of many angles in [0, 1] (private). The model evaluates them at every node of
 * every right-hand side (build_nodes in model.c), where libm's sincos, one call per node, took
 * about a ninth of a 15-mode run. On [0, 1] the Taylor series in x^2 converge fast and
 * without cancellation (the terms alternate and decrease): to x^20 and x^21 the truncation is
 * below 1e-21, so the sums are exact to rounding (test `modal` checks them against libm), and
 * a loop of multiply-adds vectorises. The model's angles xi/R lie in [0, c/R), c < R. */
#ifndef HYDROSHELL_TRIG_H
#define HYDROSHELL_TRIG_H

#include <math.h>
#include <stddef.h>

static inline void hsi_sincos_unit(size_t n, const double *restrict x, double *restrict c, double *restrict s)
{
    /* 1/(2k)! and 1/(2k+1)!, k = 1..10 */
    static const double ic[10] = {1.0 / 2,
                                  1.0 / 24,
                                  1.0 / 720,
                                  1.0 / 40320,
                                  1.0 / 3628800,
                                  1.0 / 479001600,
                                  1.0 / 87178291200.0,
                                  1.0 / 20922789888000.0,
                                  1.0 / 6402373705728000.0,
                                  1.0 / 2432902008176640000.0};
    static const double is[10] = {1.0 / 6,
                                  1.0 / 120,
                                  1.0 / 5040,
                                  1.0 / 362880,
                                  1.0 / 39916800,
                                  1.0 / 6227020800.0,
                                  1.0 / 1307674368000.0,
                                  1.0 / 355687428096000.0,
                                  1.0 / 121645100408832000.0,
                                  1.0 / 51090942171709440000.0};
    for (size_t i = 0; i < n; i++) {
        const double x2 = x[i] * x[i];
        double pc = ic[9], ps = is[9];
        for (int k = 8; k >= 0; k--) {
            pc = ic[k] - x2 * pc;
            ps = is[k] - x2 * ps;
        }
        c[i] = 1.0 - x2 * pc;
        s[i] = x[i] * (1.0 - x2 * ps);
    }
}

#endif
