/* The singular start. On the rigid-body asymptotic state c = sqrt(6 R t), the
 * wetting speed tends to c/(2t) and the centre pressure to 3R (Korobkin 1995), with errors
 * shrinking like t; for a very stiff, very heavy elastic shell and for the rigid circle. */
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

static void check_start(ht *t, const hs_nondim *nd, hs_structure st, const char *name)
{
    hs_model_options o = hs_model_options_default();
    o.structure = st;
    hs_model *m = NULL;
    if (hs_model_alloc(nd, &o, &m, NULL, 0)) {
        ht_check(t, 0, "%s: model allocates", name);
        return;
    }
    const hs_layout l = hs_model_layout(m);
    double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd);
    if (!y || !yd) return;
    const double ts[] = {1e-2, 1e-3, 1e-4, 1e-5};
    double ec[4], ep[4];
    for (int i = 0; i < 4; i++) {
        const double tt = ts[i];
        hs_model_rigid_start(m, tt, y);
        int s = hs_model_rhs(m, tt, y, yd);
        if (s) {
            ht_check(t, 0, "%s: rhs at t = %g (%s)", name, tt, hs_strerror(s));
            break;
        }
        const double c = sqrt(6.0 * nd->R * tt);
        double p0;
        hs_model_pressure(m, 0.0, &p0);
        ec[i] = fabs(yd[l.c] - c / (2.0 * tt)) / (c / (2.0 * tt));
        ep[i] = fabs(p0 - 3.0 * nd->R) / (3.0 * nd->R);
        printf("%s t = %.0e: rel err c' %.3e  p(0) %.3e\n", name, tt, ec[i], ep[i]);
    }
    for (int i = 0; i + 1 < 4; i++) {
        const double rc = ec[i] / ec[i + 1], rp = ep[i] / ep[i + 1];
        ht_check(t, rc > 7.0 && rc < 14.0, "%s: c' error shrinks like t (ratio %.2f per decade)", name, rc);
        ht_check(t, rp > 7.0 && rp < 14.0, "%s: p(0) error shrinks like t (ratio %.2f per decade)", name, rp);
    }
    ht_check(t, ec[3] < 1e-4 && ep[3] < 1e-4, "%s: at t = 1e-5 c' and p(0) within 1e-4", name);
    free(y);
    free(yd);
    hs_model_free(m);
}

int main(void)
{
    ht t = {0, 0};
    /* Very stiff (alpha, beta large) and very heavy (gamma small): the shell cannot deform
     * or slow down during the start. */
    hs_nondim nd = {.R = 6.24,
                    .alpha = 1e10,
                    .beta = 1e6,
                    .gamma = 1e-8,
                    .modes = 15,
                    .length_scale = 1,
                    .time_scale = 1,
                    .velocity_scale = 1,
                    .pressure_scale = 1};
    check_start(&t, &nd, HS_STRUCTURE_ELASTIC, "stiff heavy shell");
    check_start(&t, &nd, HS_STRUCTURE_RIGID, "rigid circle");
    /* Depth independence in SI: c' = sqrt(6 R' V t') whatever h'. */
    for (int k = 0; k < 2; k++) {
        hs_params p = hs_params_steel_default();
        p.depth = k ? 0.1 : 0.01;
        hs_nondim n2;
        hs_params_nondim(&p, &n2, NULL, 0);
        const double tsi = 2e-5, tt = tsi / n2.time_scale;
        ht_close(&t, sqrt(6.0 * n2.R * tt) * n2.length_scale, sqrt(6.0 * p.radius * p.velocity * tsi), 1e-14, 0,
                 "sqrt(6 R t) in SI is sqrt(6 R' V t')");
    }
    return ht_finish(&t, "rigid_start");
}
