/* Random but admissible shell states for the model tests, and the steel case they start from
 * (shared by several test programs). */
#ifndef HS_TEST_STATES_H
#define HS_TEST_STATES_H

#include <math.h>

#include "harness.h"
#include "hydroshell/model.h"

/* The paper's steel shell (hs_params_steel_default) with `modes` modes, nondimensional. */
static inline hs_nondim steel_nondim(int modes)
{
    hs_params p = hs_params_steel_default();
    p.modes = modes;
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    return nd;
}

/* The paper's shell of material preset `material` (its E, nu and density, hs_material_find),
 * wall h0, layer depth, impact speed V (SI) and `modes` modes, otherwise the steel default's. */
static inline hs_params material_params(const char *material, double h0, double depth, double V, int modes)
{
    hs_params p = hs_params_steel_default();
    const hs_material *mat = hs_material_find(material);
    p.youngs_modulus = mat->youngs_modulus;
    p.poisson_ratio = mat->poisson_ratio;
    p.shell_density = mat->density;
    p.thickness = h0;
    p.depth = depth;
    p.velocity = V;
    p.modes = modes;
    return p;
}

/* Fills y with a deformed, descending shell wetted up to c (c/R <= 0.6): a_1 = b_1 near half
 * the circle's sag d at c, a_1' = b_1' near -1, the other coefficients random, of size d/10 and
 * decaying with n, so that H > 0 on [0, c] and H_c > 1. */
static inline void random_state(const hs_model *m, ht_rng *r, double c, double *y)
{
    const hs_layout l = hs_model_layout(m);
    const int N = hs_model_nondim(m)->modes;
    const double R = hs_model_nondim(m)->R, d = R - sqrt(R * R - c * c);
    for (size_t i = 0; i < l.size; i++) y[i] = 0.0;
    y[l.a] = ht_uniform(r, -0.1, 0.1) * d;
    y[l.da] = ht_uniform(r, -0.5, 0.5);
    for (int n = 1; n <= N; n++) {
        const double n2 = (double)n * n;
        y[l.a + n] = (n == 1 ? -0.5 * d : 0.0) + ht_uniform(r, -0.1, 0.1) * d / n2;
        y[l.da + n] = (n == 1 ? -1.0 : 0.0) + ht_uniform(r, -0.5, 0.5) / n;
        y[l.b + n - 1] = (n == 1 ? -0.5 * d : 0.0) + ht_uniform(r, -0.1, 0.1) * d / n2;
        y[l.db + n - 1] = (n == 1 ? -1.0 : 0.0) + ht_uniform(r, -0.5, 0.5) / n;
    }
    y[l.c] = c;
}

#endif
