/* Dense symmetric positive-definite solves for the hydrodynamic mass matrix (private). */
#ifndef HYDROSHELL_LINALG_H
#define HYDROSHELL_LINALG_H

#include <stddef.h>

/* In-place Cholesky factorisation A = L L^T of the n x n row-major matrix a (leading dimension
 * n); only the lower triangle is read and L overwrites it. Returns HS_ESINGULAR if a pivot is
 * not positive (or not finite). */
int hs_cholesky(size_t n, double *a);

/* Solves L L^T x = b in place (b becomes x) with the factor from hs_cholesky. */
void hs_cholesky_solve(size_t n, const double *l, double *b);

#endif
