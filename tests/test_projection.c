/* The projection identity p_m = K_m - sum S_mn a_n'' (order-swapped single
 * integrals, Gauss-Legendre, moments) against p(x) built on a fine grid from eq (10) with the
 * nested integral done directly and projected by eq (16) (tests/reference.c). Also the
 * pressure, force and right-hand side that output and dynamics use. */
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "reference.h"
#include "states.h"

#define GRID 8000

int main(void)
{
    ht t = {0, 0};
    const hs_nondim nd = steel_nondim(10);
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 2;
    const hs_layout l = hs_model_layout(m);
    const int N = nd.modes, nm = N + 1;
    double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd);
    double *K = calloc((size_t)nm, sizeof *K), *S = calloc((size_t)(nm * nm), sizeof *S);
    double *acc = calloc((size_t)nm, sizeof *acc), *pl = calloc((size_t)nm, sizeof *pl);
    double *pr = calloc((size_t)nm, sizeof *pr), *pgrid = calloc(GRID + 1, sizeof *pgrid);
    if (!y || !yd || !K || !S || !acc || !pl || !pr || !pgrid) return 2;
    ht_rng rng = {12345};
    const double cs[] = {0.4, 1.3, 2.5, 3.1};
    for (int trial = 0; trial < 4; trial++) {
        const double c = cs[trial];
        random_state(m, &rng, c, y);
        for (int n = 0; n <= N; n++) acc[n] = ht_uniform(&rng, -1.0, 1.0);
        ht_check(&t, hs_model_hydro(m, 0.3, y, K, S) == 0, "state %d (c = %.2f) inside the model", trial, c);
        double scale = 0.0, err = 0.0;
        for (int i = 0; i < nm; i++) {
            double s = K[i];
            for (int j = 0; j < nm; j++) s -= S[i * nm + j] * acc[j];
            pl[i] = s;
        }
        ref_shell rs = {nd.R, N, c, y + l.a, y + l.da, acc};
        ref_modal_pressure(&rs, GRID, pr);
        for (int i = 0; i < nm; i++) {
            scale = fmax(scale, fabs(pr[i]));
            err = fmax(err, fabs(pl[i] - pr[i]));
        }
        ht_check(&t, err <= 1e-8 * scale, "c = %.2f: K - S a'' equals the projected eq (10) (rel %.2g)", c,
                 err / scale);

        /* The dynamics: the rhs's own a'' must satisfy eq (23) with p_m from the reference. */
        ht_check(&t, hs_model_rhs(m, 0.3, y, yd) == 0, "rhs evaluates");
        const double *a2 = hs_model_acceleration(m);
        ref_shell rs2 = {nd.R, N, c, y + l.a, y + l.da, a2};
        ref_modal_pressure(&rs2, GRID, pr);
        double res = 0.0, big = 0.0;
        for (int n = 0; n <= N; n++) {
            hs_stiffness k = hs_shell_stiffness(&nd, n);
            const double b = n == 0 ? 0.0 : y[l.b + n - 1];
            const double lhs = yd[l.da + n] + k.k_aa * y[l.a + n] + k.k_ab * b;
            res = fmax(res, fabs(lhs - nd.gamma * pr[n]));
            big = fmax(big, fabs(k.k_aa * y[l.a + n]) + fabs(nd.gamma * pr[n]));
        }
        ht_check(&t, res <= 1e-9 * big, "c = %.2f: rhs a'' satisfies eq (23) with the reference p_m (rel %.2g)", c,
                 res / big);
        /* Pressure p(x) at grid points, modal pressure and force from the same state. */
        ref_pressure_grid(&rs2, GRID, pgrid);
        double perr = 0.0, pscale = 0.0;
        for (int i = 0; i <= GRID; i += 400) {
            double px;
            hs_model_pressure(m, i * c / GRID, &px);
            perr = fmax(perr, fabs(px - pgrid[i]));
            pscale = fmax(pscale, fabs(pgrid[i]));
        }
        ht_check(&t, perr <= 1e-9 * pscale, "c = %.2f: p(x) matches eq (10) on the grid (rel %.2g)", c, perr / pscale);
        /* p(0) is summed on the model's node tables, p(x > 0) by libm at each node of [x, c]:
         * two computations, and p is even and smooth, so they meet as x -> 0 (p - p(0) = O(x^2)) */
        double p0, ptiny;
        hs_model_pressure(m, 0.0, &p0);
        hs_model_pressure(m, 1e-9 * c, &ptiny);
        ht_close(&t, p0, ptiny, 1e-12, pscale, "p(0) on the node tables = p(1e-9 c) by libm");
        double pneg, ppos;
        hs_model_pressure(m, -0.5 * c, &pneg);
        hs_model_pressure(m, 0.5 * c, &ppos);
        ht_close(&t, pneg, ppos, 1e-15, 0, "p(-x) = p(x)");
        hs_model_pressure(m, 1.01 * c, &ppos);
        ht_check(&t, ppos == 0.0, "p = 0 outside the contact region");
        hs_model_pressure(m, c, &ppos);
        ht_close(&t, ppos, hs_model_flow(m)->p_c, 1e-13, 0, "p(c) = p_c");
        double force, integral = 0.0;
        hs_model_force(m, &force);
        const int ne = GRID / 2;
        for (int j = 0; j <= ne; j++) {
            double w = (j == 0 || j == ne) ? 1.0 : (j % 2 ? 4.0 : 2.0);
            integral += w * pgrid[2 * j];
        }
        integral *= 2.0 * (2.0 * c / GRID) / 3.0;
        ht_close(&t, force, integral, 1e-9, 0, "force pi R p_0 = int_{-c}^{c} p dx (Simpson)");
        hs_model_modal_pressure(m, pl);
        err = 0.0;
        for (int i = 0; i < nm; i++) err = fmax(err, fabs(pl[i] - pr[i]));
        ht_check(&t, err <= 1e-8 * scale, "modal pressure getter matches the reference (rel %.2g)", err / scale);
        /* Jet root: eq (15) with int f_t by Simpson, against the model's analytic U_c. */
        double cdot, pc;
        ref_jetroot(&rs2, GRID, &cdot, &pc);
        ht_close(&t, yd[l.c], cdot, 1e-12, 0, "c' from eq (15)");
        ht_close(&t, hs_model_flow(m)->p_c, pc, 1e-12, 0, "p_c from eq (15)");
        ht_close(&t, hs_model_shape(m, 0.7 * c), ref_H(&rs2, 0.7 * c) - 1.0, 1e-13, 1.0, "f(x), eq (17)");
        ht_close(&t, hs_model_velocity(m, 0.7 * c), ref_U(&rs2, y + l.da, 0.7 * c) / ref_H(&rs2, 0.7 * c), 1e-13, 0,
                 "u(x), eq (18)");
    }

    /* u(x) = U/H (eq 18) over -c <= x <= c against the reference's term-by-term modal series,
     * for states whose centre rises (f_t > 0 near x = 0), so that u < 0 over an inner part of
     * the wetted region and u > 0 beyond: f_t = -cos(x/R) + A cos(2x/R) plus noise gives
     * U = R sin(x/R) (1 - A cos(x/R)) + ..., negative while cos(x/R) > 1/A. (An earlier
     * hs_model_velocity returned |u| for x > 0; the single point above has u > 0.) */
    {
        const double As[] = {1.02, 1.05, 1.2};
        int npos = 0, nneg = 0;
        double err = 0.0, big = 0.0;
        for (int k = 0; k < 3; k++) {
            random_state(m, &rng, 3.1, y);
            y[l.da + 1] = -1.0;
            y[l.da + 2] = As[k];
            ht_check(&t, hs_model_kinematics(m, 0.3, y) == 0, "rising centre, A = %.2f: state inside the model", As[k]);
            ref_shell rk = {nd.R, N, 3.1, y + l.a, y + l.da, NULL};
            for (int i = -20; i <= 20; i++) {
                const double x = 3.1 * i / 20.0;
                const double want = ref_U(&rk, y + l.da, x) / ref_H(&rk, x), got = hs_model_velocity(m, x);
                err = fmax(err, fabs(got - want));
                big = fmax(big, fabs(want));
                if (x > 0.0) {
                    npos += want > 0.0;
                    nneg += want < 0.0;
                }
            }
        }
        ht_check(&t, npos >= 10 && nneg >= 10, "the states have u < 0 at %d and u > 0 at %d of the points x > 0", nneg,
                 npos);
        ht_check(&t, err <= 1e-13 * big, "u(x) over -c..c equals the reference modal series, signs included (rel %.2g)",
                 err / big);
    }
    free(y);
    free(yd);
    free(K);
    free(S);
    free(acc);
    free(pl);
    free(pr);
    free(pgrid);
    hs_model_free(m);
    return ht_finish(&t, "projection");
}
