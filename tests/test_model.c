/* The right-hand side as a whole: it solves eq (25) exactly, honours the motion option (free,
 * or the imposed speed held by a body force) and the rigid structure, and reports states outside the model as recoverable errors. */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "reference.h"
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
    /* Imposed speed (the body-force reading, docs/model.md "Imposed speed"). A uniform
     * downward body force F per unit shell mass adds -F to eqs (23) and (24) of mode 1 only.
     * Checked against the pressure of the literal reference (tests/reference.c) built from the
     * model's own accelerations: every equation n = 0..N holds with that force, the centre of
     * mass -(a_1 + b_1)/2 does not accelerate, and F is the pressure's vertical resultant.
     * (This replaces the checks of an earlier variant that froze a_1 = b_1 = -t, which dropped
     * the a_1 equation and with it the n = 1 deformation.) */
    ht_check(&t, hs_model_rhs(mc, 0.1, y, yc) == 0, "constant-velocity rhs succeeds");
    ht_check(&t, yc[l.da + 1] + yc[l.db] == 0.0, "imposed speed: (a_1 + b_1)'' = 0 exactly (%.2g)",
             yc[l.da + 1] + yc[l.db]);
    double hold = 0.0, hold_free = -1.0;
    ht_check(&t, hs_model_holding_force(mc, &hold) == 0, "holding force available");
    const double F = nd.gamma * hold / (2.0 * HS_PI * nd.R); /* per unit shell mass */
    double *pref = calloc((size_t)nm, sizeof *pref), *pfree = calloc((size_t)nm, sizeof *pfree);
    if (!pref || !pfree) return 2;
    ref_shell rs = {nd.R, N, y[l.c], y + l.a, y + l.da, hs_model_acceleration(mc)};
    ref_modal_pressure(&rs, 8000, pref);
    double ra = 0.0, rb = 0.0, sa = 0.0;
    for (int n = 0; n <= N; n++) {
        hs_stiffness k = hs_shell_stiffness(&nd, n);
        const double b = n ? y[l.b + n - 1] : 0.0, force = n == 1 ? F : 0.0;
        ra = fmax(ra, fabs(yc[l.da + n] + k.k_aa * y[l.a + n] + k.k_ab * b - nd.gamma * pref[n] + force));
        sa = fmax(sa, fabs(k.k_aa * y[l.a + n]) + fabs(nd.gamma * pref[n]));
        if (n >= 1) rb = fmax(rb, fabs(yc[l.db + n - 1] + k.k_ab * y[l.a + n] + k.k_bb * b + force));
    }
    ht_check(&t, ra <= 1e-8 * sa, "imposed speed: eq (23) with -F on mode 1 holds for n = 0..N (rel %.2g)", ra / sa);
    ht_check(&t, rb <= 1e-8 * sa, "imposed speed: eq (24) with -F on mode 1 holds for n = 1..N (rel %.2g)", rb / sa);
    ht_close(&t, hold, HS_PI * nd.R * pref[1], 1e-8, 0,
             "holding force = vertical resultant pi R p_1 of the reference pressure");
    /* The n = 1 deformation is loaded: from a state without it (a_1 = b_1, as at the start),
     * (a_1 - b_1)'' = gamma p_1, where freezing it would give 0. */
    {
        double *y1 = calloc(l.size, sizeof *y1), *yd1 = calloc(l.size, sizeof *yd1),
               *p1 = calloc((size_t)nm, sizeof *p1);
        if (!y1 || !yd1 || !p1) return 2;
        memcpy(y1, y, l.size * sizeof *y);
        y1[l.b] = y1[l.a + 1];
        y1[l.db] = y1[l.da + 1];
        hs_model_rhs(mc, 0.1, y1, yd1);
        ref_shell r1 = {nd.R, N, y1[l.c], y1 + l.a, y1 + l.da, hs_model_acceleration(mc)};
        ref_modal_pressure(&r1, 8000, p1);
        ht_close(&t, yd1[l.da + 1] - yd1[l.db], nd.gamma * p1[1], 1e-8, 0,
                 "imposed speed, a_1 = b_1: the n = 1 deformation starts at (a_1 - b_1)'' = gamma p_1");
        ht_check(&t, fabs(nd.gamma * p1[1]) > 1.0, "... which is not small (gamma p_1 = %.3g)", nd.gamma * p1[1]);
        free(y1);
        free(yd1);
        free(p1);
    }
    /* free motion: the same equations with F = 0 */
    hs_model_rhs(m, 0.1, y, yd);
    ht_check(&t, hs_model_holding_force(m, &hold_free) == 0 && hold_free == 0.0, "free motion: no holding force");
    ref_shell rf = {nd.R, N, y[l.c], y + l.a, y + l.da, hs_model_acceleration(m)};
    ref_modal_pressure(&rf, 8000, pfree);
    ra = rb = 0.0;
    for (int n = 0; n <= N; n++) {
        hs_stiffness k = hs_shell_stiffness(&nd, n);
        const double b = n ? y[l.b + n - 1] : 0.0;
        ra = fmax(ra, fabs(yd[l.da + n] + k.k_aa * y[l.a + n] + k.k_ab * b - nd.gamma * pfree[n]));
        if (n >= 1) rb = fmax(rb, fabs(yd[l.db + n - 1] + k.k_ab * y[l.a + n] + k.k_bb * b));
    }
    ht_check(&t, ra <= 1e-8 * sa && rb <= 1e-8 * sa, "free motion: eqs (23)-(24) with F = 0 (rel %.2g, %.2g)", ra / sa,
             rb / sa);
    /* The two readings differ by the force term only: (I + gamma S)(a''_cv - a''_free) = -F e_1
     * with S from hs_model_hydro, b_1'' by -F, everything else identical. */
    res = 0.0;
    for (int i = 0; i < nm; i++) {
        double lhs = yc[l.da + i] - yd[l.da + i];
        for (int j = 0; j < nm; j++) lhs += nd.gamma * S[i * nm + j] * (yc[l.da + j] - yd[l.da + j]);
        res = fmax(res, fabs(lhs + (i == 1 ? F : 0.0)));
    }
    ht_check(&t, res <= 1e-10 * fabs(F),
             "the readings differ by the body force alone: (I + gamma S) da'' = -F e_1 (rel %.2g)", res / fabs(F));
    ht_close(&t, yc[l.db] - yd[l.db], -F, 1e-12, 0, "b_1'' differs by -F");
    int same = 1;
    for (size_t i = 0; i < l.size; i++)
        if (!(i >= l.da && i < l.da + (size_t)nm) && i != l.db) same &= yc[i] == yd[i];
    ht_check(&t, same, "every other component of y' is the same in both readings");
    /* Without water (gamma -> 0) the force vanishes and the readings coincide. */
    {
        hs_params pw = p;
        pw.water_density = 1e-9;
        hs_nondim ndw;
        hs_params_nondim(&pw, &ndw, NULL, 0);
        hs_model *mw = NULL, *mwc = NULL;
        if (hs_model_alloc(&ndw, NULL, &mw, NULL, 0) || hs_model_alloc(&ndw, &oc, &mwc, NULL, 0)) return 2;
        double *y1 = calloc(l.size, sizeof *y1), *y2 = calloc(l.size, sizeof *y2);
        if (!y1 || !y2) return 2;
        hs_model_rhs(mw, 0.1, y, y1);
        hs_model_rhs(mwc, 0.1, y, y2);
        double hw = 0.0;
        hs_model_holding_force(mwc, &hw);
        double dmax = 0.0, smax = 0.0;
        for (size_t i = 0; i < l.size; i++) {
            dmax = fmax(dmax, fabs(y1[i] - y2[i]));
            smax = fmax(smax, fabs(y1[i]));
        }
        ht_check(&t, dmax <= 1e-9 * smax, "water density 1e-9 kg/m3: the readings' y' agree (rel %.2g)", dmax / smax);
        /* per unit shell mass: the holding force's own unit rho V^2 h' shrinks with the water */
        const double Fw = ndw.gamma * hw / (2.0 * HS_PI * ndw.R);
        ht_check(&t, fabs(Fw) <= 1e-9 * fabs(F),
                 "water density 1e-9 kg/m3: body force %.2g V^2/h' per unit shell mass (against %.3g with water)", Fw,
                 F);
        free(y1);
        free(y2);
        hs_model_free(mw);
        hs_model_free(mwc);
    }
    free(pref);
    free(pfree);

    /* The rigid circle descends at unit speed by construction: either reading gives the same
     * right-hand side, bit for bit, and no holding force. */
    {
        hs_model_options rc = orig;
        rc.motion = HS_MOTION_CONSTANT_VELOCITY;
        hs_model *mrc = NULL;
        if (hs_model_alloc(&nd, &rc, &mrc, NULL, 0)) return 2;
        double yr0 = 1.5, d_free = 0.0, d_cv = 1.0, hr = -1.0;
        hs_model_rhs(mr, 0.05, &yr0, &d_free);
        hs_model_rhs(mrc, 0.05, &yr0, &d_cv);
        ht_check(&t, d_free == d_cv, "rigid circle: c' identical under both readings (%.17g)", d_free);
        ht_check(&t, hs_model_holding_force(mrc, &hr) == 0 && hr == 0.0, "rigid circle: no holding force");
        hs_model_free(mrc);
    }

    /* rigid structure: c' from the exact circle, compared by hand with eq (15) */
    double yr = 1.5, ydr;
    const double tr = 0.05;
    ht_check(&t, hs_model_rhs(mr, tr, &yr, &ydr) == 0, "rigid rhs succeeds");
    const double Hc = 1.0 + nd.R - sqrt(nd.R * nd.R - 1.5 * 1.5) - tr;
    ht_close(&t, ydr, 1.5 / (2.0 * (Hc - sqrt(Hc))), 1e-13, 0, "rigid c' = c / (2 (H_c - sqrt H_c))");
    ht_check(&t, hs_model_acceleration(mr) == NULL, "rigid circle has no modal acceleration");

    /* the freely falling circle, under either flow: Newton's law with the water's force,
     * m z'' = force, m = 2 pi R / gamma (units of rho h'^2), and at the rigid circle's speed
     * (z = -t, z' = -1) the same c' as the rigid circle */
    for (int fl = 0; fl < HS_FLOW_COUNT; fl++) {
        hs_model_options of = hs_model_options_default();
        of.structure = HS_STRUCTURE_RIGID_FREE;
        of.flow = (hs_flow_model)fl;
        hs_model *mf = NULL;
        if (hs_model_alloc(&nd, &of, &mf, NULL, 0)) return 2;
        const double yf[3] = {-tr, -1.0, 1.5};
        double ydf[3], force = 0.0;
        const int ok = hs_model_rhs(mf, tr, yf, ydf) == 0 && hs_model_force(mf, &force) == 0;
        ht_check(&t, ok && ydf[0] == -1.0, "%s free fall: rhs succeeds, z' = -1", hs_flow_model_name(of.flow));
        ht_close(&t, 2.0 * HS_PI * nd.R / nd.gamma * ydf[1], force, 1e-12, 0,
                 "free fall: mass z'' = the water's force");
        if (fl == HS_FLOW_THIN_LAYER)
            ht_close(&t, ydf[2], ydr, 1e-14, 0, "free fall at unit speed: the rigid circle's c'");
        hs_model_free(mf);
    }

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

    free(y);
    free(yd);
    free(yc);
    free(K);
    free(S);
    free(pm);
    hs_model_free(m);
    hs_model_free(mc);
    hs_model_free(mr);
    return ht_finish(&t, "model");
}
