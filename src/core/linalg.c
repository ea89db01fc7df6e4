#include "linalg.h"

#include <math.h>

#include "hydroshell/error.h"
#include "lapack.h"

/* The size from which LAPACK's factorisation (OpenBLAS) is the faster: measured by
 * benchmarks/bench_linalg, the hand-written loop up to N = 50 modes (n = 51, 0.9x its time),
 * LAPACK from N = 60 (0.6x to 0.8x). */
#define HS_CHOLESKY_LAPACK_MIN ((size_t)56)

/* Row-oriented (Cholesky-Crout) so that each inner product runs over two contiguous rows. */
int hsi_cholesky_crout(size_t n, double *a)
{
    for (size_t j = 0; j < n; j++) {
        double *rj = a + j * n;
        const double d = rj[j] - hsi_dot(rj, rj, j);
        if (!(d > 0.0) || !isfinite(d)) return HS_ESINGULAR;
        const double ljj = sqrt(d);
        rj[j] = ljj;
        const double inv = 1.0 / ljj;
        for (size_t i = j + 1; i < n; i++) {
            double *ri = a + i * n;
            ri[j] = (ri[j] - hsi_dot(ri, rj, j)) * inv;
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
        b[i] = (b[i] - hsi_dot(ri, b, i)) / ri[i];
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
