/* K and S converge spectrally in the number of Gauss-Legendre nodes Q. */
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "states.h"

static int eval(const hs_nondim *nd, int Q, const double *y, double *K, double *S)
{
    hs_model_options o = hs_model_options_default();
    o.quadrature_nodes = Q;
    hs_model *m = NULL;
    if (hs_model_alloc(nd, &o, &m, NULL, 0)) return 1;
    int s = hs_model_hydro(m, 0.0, y, K, S);
    hs_model_free(m);
    return s;
}

static double maxdiff(const double *a, const double *b, int n, double *scale)
{
    double e = 0.0, s = 0.0;
    for (int i = 0; i < n; i++) {
        e = fmax(e, fabs(a[i] - b[i]));
        s = fmax(s, fabs(b[i]));
    }
    *scale = s;
    return e;
}

int main(void)
{
    ht t = {0, 0};
    const hs_nondim nd = steel_nondim(50);
    const int N = nd.modes, nm = N + 1;
    hs_model *m0 = NULL;
    if (hs_model_alloc(&nd, NULL, &m0, NULL, 0)) return 2;
    const size_t size = hs_model_layout(m0).size;
    double *y = calloc(size, sizeof *y);
    double *Kr = calloc((size_t)nm, sizeof *Kr), *Sr = calloc((size_t)(nm * nm), sizeof *Sr);
    double *K = calloc((size_t)nm, sizeof *K), *S = calloc((size_t)(nm * nm), sizeof *S);
    int failed = !y || !Kr || !Sr || !K || !S;
    if (!failed) {
        ht_rng rng = {4242};
        random_state(m0, &rng, 0.6 * nd.R, y);
        failed = eval(&nd, 512, y, Kr, Sr);
    }
    hs_model_free(m0);
    const int Qs[] = {8, 16, 32, 64};
    double eK[4] = {0}, eS[4] = {0}, sK, sS;
    for (int i = 0; i < 4 && !failed; i++) {
        if ((failed = eval(&nd, Qs[i], y, K, S))) break;
        eK[i] = maxdiff(K, Kr, nm, &sK) / sK;
        eS[i] = maxdiff(S, Sr, nm * nm, &sS) / sS;
        printf("Q = %3d: rel error K %.3e  S %.3e\n", Qs[i], eK[i], eS[i]);
    }
    if (failed) {
        free(y), free(Kr), free(Sr), free(K), free(S);
        return 2;
    }
    /* Spectral, not algebraic: the gain per doubling grows (an order-p rule would give a
     * constant 2^p), to round-off at Q = 32 for 50 modes at c/R = 0.6. */
    ht_check(&t, eK[1] < eK[0] / 20 && eS[1] < eS[0] / 20, "Q 8 -> 16 gains more than 20x (K %.3g, S %.3g)",
             eK[0] / eK[1], eS[0] / eS[1]);
    ht_check(&t, eK[2] / eK[1] < 1e-2 * eK[1] / eK[0] && eS[2] / eS[1] < 1e-2 * eS[1] / eS[0],
             "gain per doubling grows by 100x from (8 -> 16) to (16 -> 32)");
    ht_check(&t, eK[2] < 1e-11 && eS[2] < 1e-11, "Q = 32 at round-off (K %.2g, S %.2g)", eK[2], eS[2]);
    ht_check(&t, eK[3] < 1e-12 && eS[3] < 1e-12, "Q = 64 at round-off (K %.2g, S %.2g)", eK[3], eS[3]);
    ht_check(&t, eK[0] > 1e-8, "Q = 8 visibly under-resolved (K %.2g): the test can fail", eK[0]);
    free(y);
    free(Kr);
    free(Sr);
    free(K);
    free(S);
    return ht_finish(&t, "convergence");
}
