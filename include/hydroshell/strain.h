/* Shell deformation measures of section 7, as corrected (docs/model.md, "Strains").
 *
 * kappa = -(1/R'^2)(v'_theta + w'_thetatheta) with the dimensional displacements w' = h' w,
 * v' = h' v: positive where the bottom flattens. Membrane (middle-line) strain
 * eps_cl = (v'_theta - w')/R'. Bending strain at a surface +-(h0/2) kappa, tension (+) at the
 * inner surface where the bottom flattens (the paper's "eps = 12 M/(E h0)" has units of length).
 * A surface strain is membrane plus bending: inner = eps_cl + (h0/2) kappa,
 * outer = eps_cl - (h0/2) kappa. All strains are dimensionless (multiply by 1e6 for microstrain).
 */
#ifndef HYDROSHELL_STRAIN_H
#define HYDROSHELL_STRAIN_H

#include "hydroshell/model.h"
#include "hydroshell/params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hs_strain {
    double inner, outer, membrane; /* [1] */
    double curvature;              /* kappa [1/m] */
} hs_strain;

/* Strains at polar angle theta (rad, 0 = lowest point) for the elastic state y. */
hs_strain hs_strain_at(const hs_nondim *nd, const hs_layout *l, const double *y, double theta);

/* Vertical position of the theta = 0 point relative to first contact, nondimensional
 * (f(0, t) = a_0/2 + sum a_n; negative below the undisturbed surface). */
double hs_centre_position(const hs_nondim *nd, const hs_layout *l, const double *y);

#ifdef __cplusplus
}
#endif

#endif
