/* Eqs (14)-(15) satisfy the conservation laws (11)-(13). */
#include "harness.h"
#include "hydroshell/jetroot.h"

int main(void)
{
    ht t = {0, 0};
    ht_rng rng = {0x9E3779B97F4A7C15ULL};
    double worst[3] = {0, 0, 0};
    int count = 0;
    for (int i = 0; i < 2000; i++) {
        /* gaps from barely above the layer to several depths, fluxes of both signs */
        const double Hc = 1.0 + pow(10.0, ht_uniform(&rng, -8.0, 1.0));
        const double Uc = ht_uniform(&rng, -5.0, 20.0);
        hs_jetroot j;
        if (hs_jetroot_solve(Hc, Uc, &j)) continue;
        count++;
        const double cd = j.c_dot, u0 = j.u_0, pc = j.p_c, hj = j.h_j;
        /* (11) mass, (12) Bernoulli, (13) momentum, each relative to its largest term */
        const double mass = fabs(cd - hj * cd - Hc * u0) / fmax(fabs(cd), fabs(Hc * u0));
        const double bern = fabs(cd * cd - 2 * pc - u0 * u0) / fmax(cd * cd, 2 * fabs(pc) + u0 * u0);
        const double mom = fabs((pc + u0 * u0) * Hc - cd * cd * (1 + hj)) / (cd * cd * (1 + hj));
        worst[0] = fmax(worst[0], mass);
        worst[1] = fmax(worst[1], bern);
        worst[2] = fmax(worst[2], mom);
    }
    ht_check(&t, count == 2000, "all %d cases solvable", count);
    ht_check(&t, worst[0] < 1e-13, "mass conservation (11): worst rel residual %.2g", worst[0]);
    ht_check(&t, worst[1] < 1e-13, "Bernoulli (12): worst rel residual %.2g", worst[1]);
    ht_check(&t, worst[2] < 1e-13, "momentum (13): worst rel residual %.2g", worst[2]);
    /* u_0 is the inflow relative to the turnover point: c' - U_c/H_c */
    hs_jetroot j;
    hs_jetroot_solve(1.44, 3.0, &j);
    ht_close(&t, j.u_0, j.c_dot - 3.0 / 1.44, 1e-15, 0, "u_0 = c' - u_c");
    ht_close(&t, j.h_j, 0.04, 1e-14, 0, "h_j = (sqrt(1.44) - 1)^2");
    ht_close(&t, j.c_dot, 3.0 / (2 * (1.44 - 1.2)), 1e-14, 0, "c' = U_c / (2 (H_c - sqrt H_c))");
    ht_close(&t, j.p_c, 9.0 / (2 * 1.44 * 1.44 * 0.2), 1e-14, 0, "p_c = U_c^2 / (2 H_c^2 (sqrt H_c - 1))");
    ht_check(&t, hs_jetroot_solve(1.0, 1.0, &j) == 3, "H_c = 1 is outside the model");
    ht_check(&t, hs_jetroot_solve(0.5, 1.0, &j) == 3, "H_c < 1 is outside the model");
    ht_check(&t, hs_jetroot_solve((double)NAN, 1.0, &j) == 3, "NaN gap rejected");
    ht_check(&t, hs_jetroot_solve(1.5, -1.0, &j) == 0 && j.c_dot < 0, "U_c < 0 gives c' < 0 (reversal)");
    return ht_finish(&t, "jetroot");
}
