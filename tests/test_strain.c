/* Strains of section 7 (corrected) against closed forms for single-mode deformations. */
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

int main(void)
{
    ht t = {0, 0};
    hs_params p = hs_params_steel_default();
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 2;
    const hs_layout l = hs_model_layout(m);
    double *y = calloc(l.size, sizeof *y);
    if (!y) return 2;
    /* Inextensional mode 2 (b_2 = a_2 / 2 so v_theta = w): no membrane strain; the bottom
     * flattens when a_2 > 0 (w inward at theta = 0), so the inner fibre is in tension there.
     * Dimensional: w' = h' A cos 2theta, kappa = -(1/R'^2)(v'_theta + w'_thetatheta)
     * = -(h' A / R'^2)(cos 2theta - 4 cos 2theta) = 3 h' A cos 2theta / R'^2. */
    const double A = 1e-3;
    y[l.a + 2] = A;
    y[l.b + 1] = A / 2;
    const double th = 0.3;
    hs_strain s = hs_strain_at(&nd, &l, y, th);
    const double kappa = 3.0 * p.depth * A * cos(2 * th) / (p.radius * p.radius);
    ht_close(&t, s.curvature, kappa, 1e-13, 0, "mode 2 curvature [1/m]");
    ht_close(&t, s.inner, 0.5 * p.thickness * kappa, 1e-13, 0, "inner strain = (h0/2) kappa");
    ht_close(&t, s.outer, -0.5 * p.thickness * kappa, 1e-13, 0, "outer strain = -(h0/2) kappa");
    ht_check(&t, fabs(s.membrane) < 1e-18, "inextensional: no membrane strain (%.2g)", s.membrane);
    ht_check(&t, hs_strain_at(&nd, &l, y, 0.0).inner > 0, "flattened bottom: inner surface in tension");
    /* breathing mode: w' = h' a_0/2 uniform inward: eps_cl = -w'/R', no bending */
    for (size_t i = 0; i < l.size; i++) y[i] = 0.0;
    y[l.a] = 2e-3;
    s = hs_strain_at(&nd, &l, y, 1.0);
    ht_close(&t, s.membrane, -p.depth * 1e-3 / p.radius, 1e-13, 0, "breathing: eps_cl = -w'/R'");
    ht_close(&t, s.inner, s.outer, 1e-15, 0, "breathing: no bending");
    /* rigid descent a_1 = b_1 = -t: no strain at all, centre position -t */
    for (size_t i = 0; i < l.size; i++) y[i] = 0.0;
    y[l.a + 1] = y[l.b] = -0.7;
    s = hs_strain_at(&nd, &l, y, 0.4);
    ht_check(&t, fabs(s.inner) + fabs(s.membrane) < 1e-18, "rigid translation is strain-free");
    ht_close(&t, hs_centre_position(&nd, &l, y), -0.7, 1e-15, 0, "centre position f(0) = -t");
    free(y);
    hs_model_free(m);
    return ht_finish(&t, "strain");
}
