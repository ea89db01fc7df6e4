/* The right-hand side as a whole: it solves eq (25) exactly, honours the motion option and
 * the rigid structure, and reports states outside the model as recoverable errors. */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "states.h"

int main(void)
{
    ht t = {0, 0};
    hs_params p = hs_params_steel_default();
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    const int N = nd.modes, nm = N + 1;
    hs_model *m = NULL, *mc = NULL, *mr = NULL;
    hs_model_options oc = hs_model_options_default(), orig = hs_model_options_default();
    oc.motion = HS_MOTION_CONSTANT_VELOCITY;
    orig.structure = HS_STRUCTURE_RIGID;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0) || hs_model_alloc(&nd, &oc, &mc, NULL, 0) ||
        hs_model_alloc(&nd, &orig, &mr, NULL, 0))
        return 2;
    const hs_layout l = hs_model_layout(m);
    ht_check(&t, l.size == (size_t)(4 * N + 3), "elastic state has 4N + 3 entries");
    ht_check(&t, hs_model_layout(mr).size == 1, "rigid state is (c)");
    double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd);
    double *yc = calloc(l.size, sizeof *yc), *K = calloc((size_t)nm, sizeof *K);
    double *S = calloc((size_t)(nm * nm), sizeof *S), *pm = calloc((size_t)nm, sizeof *pm);
    if (!y || !yd || !yc || !K || !S || !pm) return 2;
    ht_rng rng = {99};
    random_state(m, &rng, 2.0, y);

    /* eq (25): (I + gamma S) a'' = gamma K - D1 a + D2 b, residual with K, S from hs_model_hydro */
    ht_check(&t, hs_model_rhs(m, 0.1, y, yd) == 0, "rhs succeeds");
    hs_model_hydro(m, 0.1, y, K, S);
    double res = 0.0, big = 0.0;
    for (int i = 0; i < nm; i++) {
        hs_stiffness k = hs_shell_stiffness(&nd, i);
        double lhs = yd[l.da + i];
        for (int j = 0; j < nm; j++) lhs += nd.gamma * S[i * nm + j] * yd[l.da + j];
        const double b = i ? y[l.b + i - 1] : 0.0;
        const double rhs = nd.gamma * K[i] - k.k_aa * y[l.a + i] - k.k_ab * b;
        res = fmax(res, fabs(lhs - rhs));
        big = fmax(big, fabs(rhs) + fabs(lhs));
    }
    ht_check(&t, res <= 1e-12 * big, "eq (25) solved to round-off (rel %.2g)", res / big);
    /* eqs (26)-(28) */
    int kin = 1;
    for (int i = 0; i < nm; i++) kin &= yd[l.a + i] == y[l.da + i];
    for (int n = 1; n <= N; n++) {
        hs_stiffness k = hs_shell_stiffness(&nd, n);
        kin &= yd[l.b + n - 1] == y[l.db + n - 1];
        kin &= fabs(yd[l.db + n - 1] + k.k_ab * y[l.a + n] + k.k_bb * y[l.b + n - 1]) <=
               1e-15 * (fabs(k.k_ab * y[l.a + n]) + fabs(k.k_bb * y[l.b + n - 1]));
    }
    ht_check(&t, kin, "a' = q, b' = r, r' = D2 a - D3 b");

    /* free motion: adding the two n = 1 equations, (a_1 + b_1)'' = gamma p_1 */
    hs_model_rhs(m, 0.1, y, yd);
    hs_model_modal_pressure(m, pm);
    ht_close(&t, yd[l.da + 1] + yd[l.db], nd.gamma * pm[1], 1e-9, 0, "free shell: (a_1 + b_1)'' = gamma p_1");
    ht_check(&t, fabs(pm[1]) > 0.1, "the water does load mode 1 (p_1 = %.3g)", pm[1]);
    /* imposed descent: (a_1 + b_1)'' = 0, and the other modes still satisfy their equations */
    ht_check(&t, hs_model_rhs(mc, 0.1, y, yc) == 0, "constant-velocity rhs succeeds");
    ht_check(&t, fabs(yc[l.da + 1] + yc[l.db]) <= 1e-12 * fabs(yc[l.db]), "imposed descent: (a_1 + b_1)'' = 0 (%.2g)",
             yc[l.da + 1] + yc[l.db]);
    hs_model_modal_pressure(mc, pm);
    res = 0.0;
    for (int n = 0; n <= N; n++) {
        if (n == 1) continue;
        hs_stiffness k = hs_shell_stiffness(&nd, n);
        const double b = n ? y[l.b + n - 1] : 0.0;
        res = fmax(res, fabs(yc[l.da + n] + k.k_aa * y[l.a + n] + k.k_ab * b - nd.gamma * pm[n]) /
                            (fabs(k.k_aa * y[l.a + n]) + 1.0));
    }
    ht_check(&t, res < 1e-10, "imposed descent: modes n != 1 obey eq (23) (%.2g)", res);

    /* rigid structure: c' from the exact circle, compared by hand with eq (15) */
    double yr = 1.5, ydr;
    const double tr = 0.05;
    ht_check(&t, hs_model_rhs(mr, tr, &yr, &ydr) == 0, "rigid rhs succeeds");
    const double Hc = 1.0 + nd.R - sqrt(nd.R * nd.R - 1.5 * 1.5) - tr;
    ht_close(&t, ydr, 1.5 / (2.0 * (Hc - sqrt(Hc))), 1e-13, 0, "rigid c' = c / (2 (H_c - sqrt H_c))");
    ht_check(&t, hs_model_acceleration(mr) == NULL, "rigid circle has no modal acceleration");

    /* states outside the model: recoverable, no NaN */
    memcpy(yc, y, l.size * sizeof *y);
    yc[l.c] = 0.0;
    ht_check(&t, hs_model_rhs(m, 0.1, yc, yd) == HS_EDOMAIN, "c = 0 is outside the model");
    yc[l.c] = nd.R;
    ht_check(&t, hs_model_rhs(m, 0.1, yc, yd) == HS_EDOMAIN, "c = R is outside the model");
    ht_check(&t, hs_model_acceleration(m) == NULL, "a failed evaluation leaves no current point");
    memcpy(yc, y, l.size * sizeof *y);
    yc[l.a + 1] = -1.5; /* shell pushed through the bottom at the centre */
    ht_check(&t, hs_model_rhs(m, 0.1, yc, yd) == HS_EDOMAIN, "H <= 0 inside [0, c] is outside the model");
    memcpy(yc, y, l.size * sizeof *y);
    yc[l.c] = 0.3; /* contact point still inside the undisturbed layer: H_c < 1 */
    ht_check(&t, hs_model_rhs(m, 0.1, yc, yd) == HS_EDOMAIN, "H_c <= 1 is outside the model");
    memcpy(yc, y, l.size * sizeof *y);
    yc[l.a + 3] = (double)NAN;
    ht_check(&t, hs_model_rhs(m, 0.1, yc, yd) == HS_EDOMAIN, "NaN state rejected");
    double pr;
    ht_check(&t, hs_model_pressure(m, 0.0, &pr) == HS_EINVAL, "no pressure without a current point");
    ht_check(&t, hs_model_rhs(mr, 2.0, &yr, &ydr) == HS_EDOMAIN, "rigid circle through the bottom rejected");

    /* bad options */
    char msg[128] = "";
    hs_model *bad = NULL;
    hs_model_options ob = hs_model_options_default();
    ob.quadrature_nodes = 1;
    ht_check(&t, hs_model_alloc(&nd, &ob, &bad, msg, sizeof msg) == HS_EINVAL && strstr(msg, "quadrature_nodes"),
             "Q = 1 rejected: \"%s\"", msg);
    ht_check(&t, bad == NULL, "no model on failure");

    free(y); free(yd); free(yc); free(K); free(S); free(pm);
    hs_model_free(m);
    hs_model_free(mc);
    hs_model_free(mr);
    return ht_finish(&t, "model");
}
