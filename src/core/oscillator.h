/* The phi functions of one undamped oscillator (private; the exponential integrator's
 * building block).
 *
 * For x' = B x with B = [[0, 1], [-omega^2, 0]] (x = (displacement, velocity)), (tau B)^2 =
 * -theta^2 I with theta = tau omega, so every power series in tau B collapses to
 *     phi_k(tau B) = alpha_k I + beta_k tau B,
 * alpha_k = Re phi_k(i theta), beta_k = Im phi_k(i theta) / theta, where phi_0(z) = e^z and
 * phi_{k+1}(z) = (phi_k(z) - 1/k!) / z. In closed form
 *     alpha_0 = cos theta,  beta_0 = sin theta / theta,     beta_1 = (1 - cos theta) / theta^2,
 *     beta_2 = (theta - sin theta) / theta^3,  beta_3 = (cos theta - 1 + theta^2/2) / theta^4,
 * and alpha_k = beta_{k-1} for k >= 1. The closed forms lose about 2 log10(1/theta) digits to
 * cancellation as theta -> 0, so below HS_PHI_SERIES the series
 *     beta_k = sum_j (-1)^j theta^(2j) / (2j + k + 1)!
 * is summed instead (alternating with decreasing terms for theta < 1: no cancellation).
 * theta = 0 (the rigid mode, or a state with no linear part) gives phi_k(0) = 1/k!. */
#ifndef HYDROSHELL_OSCILLATOR_H
#define HYDROSHELL_OSCILLATOR_H

#define HS_PHI_ORDER 4    /* phi_0 .. phi_3 */
#define HS_PHI_SERIES 1.0 /* theta below which the series is used */

/* alpha[k], beta[k] of phi_k(tau B), k = 0..3, for theta = tau omega >= 0. */
void hsi_oscillator_phi(double theta, double alpha[HS_PHI_ORDER], double beta[HS_PHI_ORDER]);

#endif
