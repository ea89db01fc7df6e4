/* Gauss-Legendre quadrature rules. */
#ifndef HYDROSHELL_QUADRATURE_H
#define HYDROSHELL_QUADRATURE_H

#ifdef __cplusplus
extern "C" {
#endif

/* Largest rule hs_gauss_legendre accepts. */
#define HS_QUADRATURE_MAX 4096

/* Nodes x[0..q-1] (ascending) and weights w[0..q-1] of the q-point Gauss-Legendre rule on
 * [-1, 1], exact for polynomials of degree 2q - 1. Returns HS_EINVAL for q outside
 * [1, HS_QUADRATURE_MAX]. */
int hs_gauss_legendre(int q, double *x, double *w);

#ifdef __cplusplus
}
#endif

#endif
