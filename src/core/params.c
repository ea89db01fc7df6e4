#include "hydroshell/params.h"

#include <math.h>
#include <string.h>

#include "hydroshell/error.h"

static const hs_material materials[] = {
    {"steel", 206e9, 0.3, 8067.0},
    {"aluminium", 71e9, 0.3, 2700.0},
    {"gfp", 3e9, 0.3, 1180.0},
};

size_t hs_material_count(void) { return sizeof materials / sizeof materials[0]; }

const hs_material *hs_material_get(size_t i) { return i < hs_material_count() ? &materials[i] : NULL; }

const hs_material *hs_material_find(const char *name)
{
    if (name == NULL) return NULL;
    for (size_t i = 0; i < hs_material_count(); i++)
        if (strcmp(materials[i].name, name) == 0) return &materials[i];
    return NULL;
}

hs_params hs_params_steel_default(void)
{
    const hs_material *steel = hs_material_find("steel");
    hs_params p = {
        .radius = 0.156,
        .depth = 0.025,
        .velocity = 3.5,
        .thickness = 5.1e-3,
        .youngs_modulus = steel->youngs_modulus,
        .poisson_ratio = steel->poisson_ratio,
        .shell_density = steel->density,
        .water_density = 1000.0,
        .modes = 15,
    };
    return p;
}

int hs_params_check(const hs_params *p, const char **field, char *msg, size_t len)
{
    if (p == NULL) return hs_check_fail(NULL, field, msg, len, "no parameters given");
    const struct {
        const char *name, *unit;
        double v;
    } positive[] = {{"radius", "m", p->radius},
                    {"depth", "m", p->depth},
                    {"velocity", "m/s", p->velocity},
                    {"thickness", "m", p->thickness},
                    {"youngs_modulus", "Pa", p->youngs_modulus},
                    {"shell_density", "kg/m3", p->shell_density},
                    {"water_density", "kg/m3", p->water_density}};
    for (size_t i = 0; i < sizeof positive / sizeof positive[0]; i++)
        if (hs_check_range(positive[i].v, 0.0, HUGE_VAL, 1, 1, positive[i].name, positive[i].unit, field, msg, len))
            return HS_EINVAL;
    if (hs_check_range(p->poisson_ratio, -1.0, 0.5, 1, 1, "poisson_ratio", "1", field, msg, len)) return HS_EINVAL;
    if (!(p->thickness < p->radius))
        return hs_check_fail("thickness", field, msg, len, "thickness (%g m) must be smaller than the radius (%g m)",
                             p->thickness, p->radius);
    if (p->modes < 1 || p->modes > HS_MODES_MAX)
        return hs_check_fail("modes", field, msg, len, "modes = %d is out of range: it must lie in [1, %d]", p->modes,
                             HS_MODES_MAX);
    return HS_SUCCESS;
}

/* Section 3: alpha, beta, gamma and R as defined below eqs (1)-(4). */
int hs_params_nondim(const hs_params *p, hs_nondim *nd, char *msg, size_t len)
{
    int s = hs_params_check(p, NULL, msg, len);
    if (s) return s;
    const double R = p->radius / p->depth;
    const double V2 = p->velocity * p->velocity;
    const double plate = 1.0 - p->poisson_ratio * p->poisson_ratio;
    const double h0_over_hp = p->thickness / p->depth;
    nd->R = R;
    nd->alpha = p->youngs_modulus / (p->shell_density * R * R * V2 * plate);
    nd->beta = p->youngs_modulus * h0_over_hp * h0_over_hp / (12.0 * p->shell_density * R * R * R * R * V2 * plate);
    nd->gamma = p->water_density * p->depth / (p->shell_density * p->thickness);
    nd->modes = p->modes;
    nd->thickness = h0_over_hp;
    nd->length_scale = p->depth;
    nd->time_scale = p->depth / p->velocity;
    nd->velocity_scale = p->velocity;
    nd->pressure_scale = p->water_density * V2;
    return HS_SUCCESS;
}
