#include "linalg.h"

#include <math.h>

#include "hydroshell/error.h"
#include "lapack.h"

/* The size from which LAPACK's factorisation (OpenBLAS) is the faster: measured by
 * benchmarks/bench_linalg, the hand-written loop up to N = 50 modes (n = 51, 0.9x its time),
 * LAPACK from N = 60 (0.6x to 0.8x). */
#define HS_CHOLESKY_LAPACK_MIN ((size_t)56)

/* sum_{k<n} a[k] b[k] with four partial sums, so that the additions do not form one serial
 * dependency chain (the compiler may not reassociate floating-point sums itself). */
static inline double dot(const double *restrict a, const double *restrict b, size_t n)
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

/* Row-oriented (Cholesky-Crout) so that each inner product runs over two contiguous rows. */
int hsi_cholesky_crout(size_t n, double *a)
{
    for (size_t j = 0; j < n; j++) {
        double *rj = a + j * n;
        const double d = rj[j] - dot(rj, rj, j);
        if (!(d > 0.0) || !isfinite(d)) return HS_ESINGULAR;
        const double ljj = sqrt(d);
        rj[j] = ljj;
        const double inv = 1.0 / ljj;
        for (size_t i = j + 1; i < n; i++) {
            double *ri = a + i * n;
            ri[j] = (ri[j] - dot(ri, rj, j)) * inv;
        }
    }
    return HS_SUCCESS;
}

/* Forward substitution by rows (inner products), back substitution by columns of L^T, i.e.
 * rows of L (contiguous updates, no reduction). */
void hsi_cholesky_crout_solve(size_t n, const double *l, double *b)
{
    for (size_t i = 0; i < n; i++) {
        const double *ri = l + i * n;
        b[i] = (b[i] - dot(ri, b, i)) / ri[i];
    }
    for (size_t i = n; i-- > 0;) {
        const double *ri = l + i * n;
        const double xi = b[i] / ri[i];
        b[i] = xi;
        for (size_t k = 0; k < i; k++) b[k] -= ri[k] * xi;
    }
}

int hsi_cholesky_lapack(size_t n, double *a)
{
    const hsi_lapack_int in = (hsi_lapack_int)n;
    hsi_lapack_int info = 0;
    dpotrf_("U", &in, a, &in, &info, 1);
    if (info != 0) return HS_ESINGULAR;
    /* dpotrf stops at a non-positive pivot but lets NaN through */
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i * n + i])) return HS_ESINGULAR;
    return HS_SUCCESS;
}

void hsi_cholesky_lapack_solve(size_t n, const double *l, double *b)
{
    const hsi_lapack_int in = (hsi_lapack_int)n, one = 1;
    hsi_lapack_int info = 0;
    dpotrs_("U", &in, &one, l, &in, b, &in, &info, 1);
}

int hs_cholesky(size_t n, double *a)
{
    return n >= HS_CHOLESKY_LAPACK_MIN ? hsi_cholesky_lapack(n, a) : hsi_cholesky_crout(n, a);
}

void hs_cholesky_solve(size_t n, const double *l, double *b)
{
    if (n >= HS_CHOLESKY_LAPACK_MIN)
        hsi_cholesky_lapack_solve(n, l, b);
    else
        hsi_cholesky_crout_solve(n, l, b);
}
