/* The ring's linear oscillator in its water-loaded eigenbasis (private; used by the
 * exponential integrator).
 *
 * With q = (a_0..a_N, b_1..b_N) (nq = 2N + 1 coordinates, the first 2N + 1 entries of the state,
 * model.h) the free ring of eqs (23)-(26) reads Mf q'' + Kf q = F with
 *     Mf = blockdiag(M, I_N),  M = W^-1 + gamma G (hs_model_mass),
 *     Kf = the 2x2 blocks [[k_aa, k_ab], [k_ab, k_bb]] of each mode n >= 1 (shell.h), and
 *          W^-1 k_aa = k_aa / 2 for mode 0,
 *     F  = (W^-1 gamma K, 0).
 * A basis freezes M at M0 (the added mass at one contact width) and solves the generalised
 * eigenproblem Kf phi_k = omega_k^2 Mf0 phi_k (LAPACK dsygvd), phi_k^T Mf0 phi_l = delta_kl.
 * In the coordinates eta = P q, P = Phi^T Mf0 (so q = Phi eta), each mode is the oscillator
 * eta_k'' = -omega_k^2 eta_k plus a force: eta'' = P q'' exactly, so whatever the right-hand side
 * does beyond the frozen oscillator (the loads, the change of M since M0, an imposed motion) is
 *     n = P q'' + Omega^2 eta. */
#ifndef HYDROSHELL_MODAL_H
#define HYDROSHELL_MODAL_H

#include <stddef.h>

#include "hydroshell/params.h"

typedef struct hsi_modal hsi_modal;

int hsi_modal_alloc(const hs_nondim *nd, hsi_modal **out);
void hsi_modal_free(hsi_modal *b);
size_t hsi_modal_size(const hsi_modal *b); /* nq */

/* Builds the basis for the mass M (row-major (N+1) x (N+1), symmetric positive definite).
 * HS_ESINGULAR if LAPACK fails (M not positive definite); the previous basis is then lost. */
int hsi_modal_build(hsi_modal *b, const double *M);

const double *hsi_modal_omega(const hsi_modal *b);  /* omega_k, ascending (the rigid mode ~ 0) */
const double *hsi_modal_omega2(const hsi_modal *b); /* omega_k^2 as used (>= 0) */

/* x = Phi z for ncol vectors of length nq stored one after the other (z and x may not alias),
 * and z = P x. */
void hsi_modal_to_phys(const hsi_modal *b, int ncol, const double *z, double *x);
void hsi_modal_from_phys(const hsi_modal *b, int ncol, const double *x, double *z);

/* The Rayleigh-quotient drift of the basis under the mass M: delta_k = phi_k^T (Mf - Mf0) phi_k,
 * so that omega_k^2(M) = omega_k^2 / (1 + delta_k) to first order. Returns max over k of
 * |delta_k| min(1, h omega_k): a drift matters only in modes that a step of h does not
 * resolve (the rigid mode, omega = 0, never drifts). */
double hsi_modal_drift(hsi_modal *b, const double *M, double h);

#endif
