/* Wagner's flat-disc model of the flow under the shell in deep water (private to the model):
 * the plate |x| < c on the undisturbed surface, moving with the body's vertical velocity,
 * expanded in Chebyshev functions of x/c in which every plate integral is a Bessel function
 * (docs/wagner.md, equations W1-W14). Nondimensional as the rest of the core.
 *
 * The modes are those of the ring, psi_0 = 1/2, psi_j = cos(j x/R): for the plate velocity
 * f_t = sum_j a_j' psi_j the potential on the plate is phi = sum_j a_j' phi_j with
 *     phi_j(c cos th) = sum_{k odd} (c/k) C_jk sin(k th),
 *     C_jk = (-1)^((k-1)/2) (2k/beta_j) J_k(beta_j),  beta_j = j c/R,  C_0k = delta_k1 / 2   (W4, W5). */
#ifndef HYDROSHELL_WAGNER_H
#define HYDROSHELL_WAGNER_H

#include <stddef.h>

typedef struct hsi_wagner hsi_wagner;

/* Tables for modes 0..N of a shell of radius R (units of h') whose contact half-width stays
 * below R. NULL when out of memory. */
hsi_wagner *hsi_wagner_alloc(int N, double R);
void hsi_wagner_free(hsi_wagner *w);

/* Sets the contact half-width c (0 < c < R) and the Bessel functions J_0, J_1 of every beta_j
 * (all Wagner's condition needs); the coefficients C_jk and their c-derivatives are made when
 * first needed at this c. */
void hsi_wagner_set_contact(hsi_wagner *w, double c);

/* The added mass at the current c (W7): G_mn = (c^2/(2R)) sum_{k odd} C_mk C_nk / k and its
 * derivative dG/dc, both (N+1) x (N+1) row-major, symmetric; G is positive semi-definite.
 * Either may be NULL. */
void hsi_wagner_added_mass(hsi_wagner *w, double *G, double *dG);

/* The derivatives of Wagner's condition Gw(c, t) = int_0^c f / sqrt(c^2 - x^2) dx = 0 (W9) for
 * the shape f = R - sqrt(R^2 - x^2) + sum_j a_j psi_j (a: N + 1 coefficients; NULL: no
 * deflection) moving with f_t = sum_j da_j psi_j:
 *     Gw_t = (pi/2) [da_0/2 + sum_n da_n J_0(beta_n)]                          (W10)
 *     Gw_c = (R/c) (K(c/R) - E(c/R)) - (pi/2) sum_n a_n (n/R) J_1(beta_n)      (W11)
 * so that c' = -Gw_t / Gw_c. */
void hsi_wagner_condition(const hsi_wagner *w, const double *a, const double *da, double *Gt, double *Gc);

/* phi_j(x), and d(phi_j)/dc at fixed x, for j = 0..N at 0 <= x < c (W4, W12). Uses the
 * tables' scratch rows, hence the non-const w. */
void hsi_wagner_potential(hsi_wagner *w, double x, double *phi, double *dphi_dc);

/* d(phi_j)/dx on the plate, j = 0..N, at 0 <= x < c (the liquid velocity is sum_j a_j' of it). */
void hsi_wagner_slope(hsi_wagner *w, double x, double *dphi_dx);

/* The circle's part of Gw_c, int_0^1 c s^2 / (sqrt(R^2 - c^2 s^2) sqrt(1 - s^2)) ds
 * = (R/c) (K(k) - E(k)), k = c/R, by the arithmetic-geometric mean (exposed for the tests). */
double hsi_wagner_circle_slope(double c, double R);

#endif
