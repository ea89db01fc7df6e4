/* hydroshell: impact of an elastic circular cylindrical shell on a thin layer of water
 * (Korobkin's thin-layer model coupled to a normal-mode ring). One header for the physics core,
 * libhydroshell; the I/O layer (config files, results files, batches) has its own, io.h.
 *
 *   error.h       status codes and the validators' conventions
 *   names.h       every set of names (structures, motions, integrators, events, regimes, ...)
 *   params.h      SI inputs, material presets, nondimensional parameters
 *   shell.h       the ring in vacuo: stiffness blocks and frequencies (eqs 23-24)
 *   jetroot.h     the jet root: conservation laws (11)-(15)
 *   quadrature.h  Gauss-Legendre rules
 *   model.h       one right-hand side of eqs (25)-(28) and the derived flow quantities
 *   strain.h      strains and centre position (section 7, corrected)
 *   jacobian.h    sparse Jacobian for KLU
 *   run.h         a whole impact: CVODE or RK4, events, regimes
 *   version.h     the release
 */
#ifndef HYDROSHELL_H
#define HYDROSHELL_H

#include "hydroshell/error.h"
#include "hydroshell/jacobian.h"
#include "hydroshell/jetroot.h"
#include "hydroshell/model.h"
#include "hydroshell/names.h"
#include "hydroshell/params.h"
#include "hydroshell/quadrature.h"
#include "hydroshell/run.h"
#include "hydroshell/shell.h"
#include "hydroshell/strain.h"
#include "hydroshell/version.h"

#endif
