/* Nondimensionalisation against hand values, and rejection of bad input. */
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

static void expect_reject(ht *t, hs_params p, const char *word)
{
    char msg[256] = "";
    const char *field = NULL;
    int s = hs_params_check(&p, &field, msg, sizeof msg);
    ht_check(t, s == HS_EINVAL && strstr(msg, word) != NULL && field && strcmp(field, word) == 0,
             "rejects bad %s, names the field: \"%s\" (%s)", word, msg, field ? field : "no field");
}

int main(void)
{
    ht t = {0, 0};
    hs_params p = hs_params_steel_default();
    hs_nondim nd;
    char msg[256];
    ht_check(&t, hs_params_nondim(&p, &nd, msg, sizeof msg) == HS_SUCCESS, "steel case is valid");
    /* Hand values: h' 25 mm, V 3.5 m/s, h0 5.1 mm. */
    ht_close(&t, nd.R, 6.24, 1e-12, 0, "R = R'/h'");
    ht_close(&t, nd.alpha, 5.883e4, 5e-4, 0, "alpha");
    ht_close(&t, nd.beta, 5.24, 5e-4, 0, "beta");
    ht_close(&t, nd.gamma, 0.6077, 5e-4, 0, "gamma");
    /* Independent route: alpha and beta are the squared dimensional ring coefficients times T^2,
     * E/(rho0 R'^2 (1-nu^2)) and E h0^2/(12 rho0 R'^4 (1-nu^2)). */
    const double T = p.depth / p.velocity, Rp = p.radius, pl = 1.0 - 0.09;
    ht_close(&t, nd.alpha, 206e9 / (8067.0 * Rp * Rp * pl) * T * T, 1e-13, 0, "alpha = E T^2/(rho0 R'^2 (1-nu^2))");
    ht_close(&t, nd.beta, 206e9 * 5.1e-3 * 5.1e-3 / (12 * 8067.0 * Rp * Rp * Rp * Rp * pl) * T * T, 1e-13, 0,
             "beta = E h0^2 T^2/(12 rho0 R'^4 (1-nu^2))");
    ht_close(&t, nd.time_scale, 0.025 / 3.5, 1e-15, 0, "time scale h'/V");
    ht_close(&t, nd.pressure_scale, 1000.0 * 3.5 * 3.5, 1e-15, 0, "pressure scale rho V^2");
    /* The paper's slip (docs/model.md): nondimensional step 5e-4 is 3.57e-6 s at h' = 25 mm and 1.43e-5 s at 100 mm. */
    ht_close(&t, 5e-4 * nd.time_scale, 3.57e-6, 1e-3, 0, "dt 5e-4 at h' = 25 mm in seconds");
    hs_params p100 = p;
    p100.depth = 0.1;
    hs_params_nondim(&p100, &nd, msg, sizeof msg);
    ht_close(&t, 5e-4 * nd.time_scale, 1.43e-5, 1e-3, 0, "dt 5e-4 at h' = 100 mm in seconds");

    const hs_material *al = hs_material_find("aluminium"), *g = hs_material_find("gfp");
    ht_check(&t, al && al->youngs_modulus == 71e9 && al->density == 2700.0, "aluminium preset");
    ht_check(&t, g && g->youngs_modulus == 3e9 && g->density == 1180.0 && g->poisson_ratio == 0.3, "gfp preset");
    ht_check(&t, hs_material_find("wood") == NULL, "unknown material not found");
    ht_check(&t, hs_material_count() == 3, "three presets");

    hs_params b;
    b = p;
    b.radius = 0.0;
    expect_reject(&t, b, "radius");
    b = p;
    b.depth = -1.0;
    expect_reject(&t, b, "depth");
    b = p;
    b.velocity = (double)NAN;
    expect_reject(&t, b, "velocity");
    b = p;
    b.thickness = 0.0;
    expect_reject(&t, b, "thickness");
    b = p;
    b.thickness = 0.2;
    expect_reject(&t, b, "thickness");
    b = p;
    b.youngs_modulus = -5;
    expect_reject(&t, b, "youngs_modulus");
    b = p;
    b.poisson_ratio = 0.5;
    expect_reject(&t, b, "poisson_ratio");
    b = p;
    b.poisson_ratio = -1.0;
    expect_reject(&t, b, "poisson_ratio");
    b = p;
    b.shell_density = 0;
    expect_reject(&t, b, "shell_density");
    b = p;
    b.water_density = HUGE_VAL;
    expect_reject(&t, b, "water_density");
    b = p;
    b.modes = 0;
    expect_reject(&t, b, "modes");
    b = p;
    b.modes = HS_MODES_MAX + 1;
    expect_reject(&t, b, "modes");
    return ht_finish(&t, "params");
}
