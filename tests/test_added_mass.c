/* The added-mass matrix S. diag(1/2, 1, ...) S is symmetric and positive semi-definite (in
 * exact arithmetic definite, a Gram matrix of independent functions, but at 21 modes on a
 * narrow wetted region nearly singular, so only semi-definiteness is asserted); the
 * water-loaded mass M = W^-1 + gamma G that the right-hand side factorises is positive
 * definite (its Cholesky factorisation, done here independently, has positive pivots); S from
 * the cosine moments equals S by direct quadrature of eq (22). */
#include <math.h>
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "reference.h"
#include "states.h"

int main(void)
{
    ht t = {0, 0};
    const hs_nondim nd = steel_nondim(20);
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 2;
    const hs_layout l = hs_model_layout(m);
    const int N = nd.modes, nm = N + 1;
    double *y = calloc(l.size, sizeof *y), *S = calloc((size_t)(nm * nm), sizeof *S);
    double *Sr = calloc((size_t)(nm * nm), sizeof *Sr), *x = calloc((size_t)nm, sizeof *x);
    if (!y || !S || !Sr || !x) return 2;
    ht_rng rng = {777};
    for (int trial = 0; trial < 3; trial++) {
        const double c = 0.8 + 1.0 * trial;
        random_state(m, &rng, c, y);
        hs_model_hydro(m, 0.0, y, NULL, S);
        ref_shell rs = {nd.R, N, c, y + l.a, y + l.da, NULL};
        ref_added_mass(&rs, 20000, Sr);
        double err = 0.0, scale = 0.0, asym = 0.0;
        for (int i = 0; i < nm; i++)
            for (int j = 0; j < nm; j++) {
                err = fmax(err, fabs(S[i * nm + j] - Sr[i * nm + j]));
                scale = fmax(scale, fabs(Sr[i * nm + j]));
                const double wi = i == 0 ? 0.5 : 1.0, wj = j == 0 ? 0.5 : 1.0;
                asym = fmax(asym, fabs(wi * S[i * nm + j] - wj * S[j * nm + i]));
            }
        ht_check(&t, err <= 1e-11 * scale, "c = %.1f: S from moments = S by direct quadrature (rel %.2g)", c,
                 err / scale);
        ht_check(&t, asym <= 1e-14 * scale, "c = %.1f: diag(1/2,1,...) S symmetric (rel %.2g)", c, asym / scale);
        /* the paper's printed S_00 = (2/(pi R)) int xi^2/H is twice the consistent value */
        ht_close(&t, S[0], Sr[0], 1e-11, 0, "S_00 = (1/(pi R)) int xi^2/H");
        ht_close(&t, S[0 * nm + 3], 2.0 * S[3 * nm + 0], 1e-13, 0, "S_0n = 2 S_n0");
        double worst = 0.0;
        for (int k = 0; k < 2000; k++) {
            double q = 0.0, norm = 0.0;
            for (int i = 0; i < nm; i++) x[i] = ht_uniform(&rng, -1.0, 1.0) / (1.0 + i);
            for (int i = 0; i < nm; i++) {
                norm += x[i] * x[i];
                for (int j = 0; j < nm; j++) q += x[i] * (i == 0 ? 0.5 : 1.0) * S[i * nm + j] * x[j];
            }
            worst = fmin(worst, q / norm);
        }
        ht_check(&t, worst >= -1e-14 * scale, "c = %.1f: x^T diag(1/2,1,...) S x >= 0 (min %.2g)", c, worst);
        /* the matrix the rhs's Cholesky solves: definite, with a margin a factorisation in
         * double sees (the smallest pivot against the largest diagonal entry) */
        double *M = calloc((size_t)(nm * nm), sizeof *M);
        if (M == NULL) return 2;
        const int got = hs_model_mass(m, M);
        double dmax = 0.0, pmin = HUGE_VAL;
        for (int i = 0; i < nm; i++) dmax = fmax(dmax, M[i * nm + i]);
        for (int j = 0; !got && j < nm; j++) {
            double d = M[j * nm + j];
            for (int k = 0; k < j; k++) d -= M[j * nm + k] * M[j * nm + k];
            pmin = fmin(pmin, d);
            if (!(d > 0.0)) break;
            const double r = sqrt(d);
            M[j * nm + j] = r;
            for (int i = j + 1; i < nm; i++) {
                double v = M[i * nm + j];
                for (int k = 0; k < j; k++) v -= M[i * nm + k] * M[j * nm + k];
                M[i * nm + j] = v / r;
            }
        }
        ht_check(&t, got == 0 && pmin > 1e-10 * dmax,
                 "c = %.1f: the water-loaded mass W^-1 + gamma G positive definite (smallest Cholesky pivot %.3g of "
                 "the largest diagonal %.3g)",
                 c, pmin, dmax);
        free(M);
    }
    free(y);
    free(S);
    free(Sr);
    free(x);
    hs_model_free(m);
    return ht_finish(&t, "added_mass");
}
