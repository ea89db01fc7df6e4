#include "linalg.h"

#include <math.h>

#include "hydroshell/error.h"

/* Row-oriented (Cholesky-Crout) so that each inner product runs over two contiguous rows:
 * the compiler vectorises it, and at N <= 100 an unblocked loop beats a library call. */
int hs_cholesky(size_t n, double *a)
{
    for (size_t j = 0; j < n; j++) {
        double *rj = a + j * n;
        double d = rj[j];
        for (size_t k = 0; k < j; k++) d -= rj[k] * rj[k];
        if (!(d > 0.0) || !isfinite(d)) return HS_ESINGULAR;
        const double ljj = sqrt(d);
        rj[j] = ljj;
        const double inv = 1.0 / ljj;
        for (size_t i = j + 1; i < n; i++) {
            double *ri = a + i * n;
            double s = ri[j];
            for (size_t k = 0; k < j; k++) s -= ri[k] * rj[k];
            ri[j] = s * inv;
        }
    }
    return HS_SUCCESS;
}

void hs_cholesky_solve(size_t n, const double *l, double *b)
{
    for (size_t i = 0; i < n; i++) {
        const double *ri = l + i * n;
        double s = b[i];
        for (size_t k = 0; k < i; k++) s -= ri[k] * b[k];
        b[i] = s / ri[i];
    }
    for (size_t i = n; i-- > 0;) {
        double s = b[i];
        for (size_t k = i + 1; k < n; k++) s -= l[k * n + i] * b[k];
        b[i] = s / l[i * n + i];
    }
}
