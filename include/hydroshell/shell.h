/* The ring in vacuo: the structural part of eqs (23)-(26), mode by mode.
 *
 * For mode n the displacement is w = a_n cos(n theta), v = b_n sin(n theta) (w positive inward,
 * a_0 carrying the factor 1/2: w = a_0/2 + ...). Eqs (23)-(24) read
 *     a_n'' + k_aa a_n + k_ab b_n = gamma p_n,    b_n'' + k_ab a_n + k_bb b_n = 0,
 * with k_aa = alpha + beta n^4 (D1), k_ab = -(alpha n + beta n^3) (-D2),
 * k_bb = (alpha + beta) n^2 (D3); b_0 does not exist.
 */
#ifndef HYDROSHELL_SHELL_H
#define HYDROSHELL_SHELL_H

#include "hydroshell/params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hs_stiffness {
    double k_aa, k_ab, k_bb;
} hs_stiffness;

/* Stiffness block of mode n >= 0 (for n = 0 only k_aa is nonzero). */
hs_stiffness hs_shell_stiffness(const hs_nondim *nd, int n);

/* Eigen-decomposition of the block of mode n >= 1: lambda[0] <= lambda[1] are the squared
 * nondimensional circular frequencies (bending branch, then membrane branch) and vec[k] the
 * unit eigenvector (a_n, b_n) of lambda[k]. For n = 0 lambda[0] = lambda[1] = alpha, the
 * breathing mode, and vec = (1, 0). */
void hs_shell_mode(const hs_nondim *nd, int n, double lambda[2], double vec[2][2]);

/* The highest in-vacuo circular frequency of modes 0..nd->modes (nondimensional, 1/(h'/V)): the
 * membrane branch of the highest mode, or the breathing mode 0. The water's added mass only
 * lowers frequencies, so this bounds what an explicit integrator must keep stable. */
double hs_shell_max_frequency(const hs_nondim *nd);

/* Frequency in Hz of a nondimensional squared circular frequency lambda (negative round-off
 * near the rigid mode gives 0). */
double hs_shell_frequency_hz(const hs_nondim *nd, double lambda);

#ifdef __cplusplus
}
#endif

#endif
