/* Physical parameters (SI) and their nondimensional form (paper, section 3).
 *
 * Scales: length h' (layer depth), time T = h'/V, velocity V, pressure rho V^2.
 */
#ifndef HYDROSHELL_PARAMS_H
#define HYDROSHELL_PARAMS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* pi, for every module (C17 has no M_PI). */
#define HS_PI 3.14159265358979323846

/* Upper bound on the number of modes: beyond it the membrane frequencies and the O(N^3) solve
 * make a run meaningless long before memory runs out. */
#define HS_MODES_MAX 1000

/* Dimensional inputs, all SI. */
typedef struct hs_params {
    double radius;         /* R', outer radius of the shell [m] */
    double depth;          /* h', depth of the water layer [m] */
    double velocity;       /* V, impact speed [m/s] */
    double thickness;      /* h0, shell wall thickness [m] */
    double youngs_modulus; /* E [Pa] */
    double poisson_ratio;  /* nu [1] */
    double shell_density;  /* rho0 [kg/m3] */
    double water_density;  /* rho [kg/m3] */
    int modes;             /* N, highest mode number kept (modes 0..N) */
} hs_params;

/* Elastic constants of a named material (the presets of the paper's section 7). */
typedef struct hs_material {
    const char *name;
    double youngs_modulus; /* [Pa] */
    double poisson_ratio;  /* [1] */
    double density;        /* [kg/m3] */
} hs_material;

/* The preset called `name` ("steel", "aluminium", "gfp"), or NULL. */
const hs_material *hs_material_find(const char *name);
/* Number of presets and the i-th one, for listing. */
size_t hs_material_count(void);
const hs_material *hs_material_get(size_t i);

/* The steel shell of the paper's first study: R' 0.156 m, h0 5.1 mm, V 3.5 m/s, h' 25 mm,
 * water 1000 kg/m3, 15 modes. A convenient, documented starting point. */
hs_params hs_params_steel_default(void);

/* Nondimensional parameters and the scales that convert back to SI. */
typedef struct hs_nondim {
    double R;              /* R'/h' */
    double alpha;          /* E / (rho0 R^2 V^2 (1 - nu^2)) */
    double beta;           /* E h0^2 / (12 rho0 R^4 V^2 h'^2 (1 - nu^2)) */
    double gamma;          /* rho h' / (rho0 h0) */
    int modes;             /* N */
    double thickness;      /* h0/h', for the strains */
    double length_scale;   /* h' [m] */
    double time_scale;     /* h'/V [s] */
    double velocity_scale; /* V [m/s] */
    double pressure_scale; /* rho V^2 [Pa] */
} hs_nondim;

/* Checks every input; on failure returns HS_EINVAL, names the member in *field (error.h) and
 * writes a message naming it. */
int hs_params_check(const hs_params *p, const char **field, char *msg, size_t msglen);

/* Validates p and computes its nondimensional form. */
int hs_params_nondim(const hs_params *p, hs_nondim *nd, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif
