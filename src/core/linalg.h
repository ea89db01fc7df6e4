/* Dense symmetric positive-definite solves for the hydrodynamic mass matrix (private). */
#ifndef HYDROSHELL_LINALG_H
#define HYDROSHELL_LINALG_H

#include <stddef.h>

/* sum_{k<n} a[k] b[k] with four partial sums, so that the additions do not form one serial
 * dependency chain (the compiler may not reassociate floating-point sums itself). */
static inline double hsi_dot(const double *restrict a, const double *restrict b, size_t n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t k = 0;
    for (; k + 4 <= n; k += 4) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    for (; k < n; k++) s0 += a[k] * b[k];
    return (s0 + s2) + (s1 + s3);
}

/* In-place Cholesky factorisation A = L L^T of the n x n row-major matrix a (leading dimension
 * n); only the lower triangle is read and L overwrites it. Returns HS_ESINGULAR if a pivot is
 * not positive (or not finite). The faster of the two implementations below for n: LAPACK
 * from HS_CHOLESKY_LAPACK_MIN on (benchmarks/bench_linalg, RESULTS.md). */
int hs_cholesky(size_t n, double *a);

/* Solves L L^T x = b in place (b becomes x) with the factor from hs_cholesky. */
void hs_cholesky_solve(size_t n, const double *l, double *b);

/* The two implementations, the same factor in the same place: hand-written (Crout, rows) and
 * LAPACK's dpotrf/dpotrs (the row-major lower triangle is LAPACK's column-major upper one). */
int hsi_cholesky_crout(size_t n, double *a);
void hsi_cholesky_crout_solve(size_t n, const double *l, double *b);
int hsi_cholesky_lapack(size_t n, double *a);
void hsi_cholesky_lapack_solve(size_t n, const double *l, double *b);

#endif
