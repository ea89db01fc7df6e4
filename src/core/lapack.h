/* The few LAPACK routines hydroshell calls (private). Debian's OpenBLAS exports the reference
 * Fortran interface (and no LAPACKE), so the prototypes are declared here: every argument by
 * pointer, 32-bit integers (OpenBLAS's USE_64BITINT is off on Debian), and gfortran's hidden
 * length of each character argument appended as a size_t (the ABI since GCC 8). Matrices are
 * column-major; hydroshell's symmetric row-major matrices are their own transposes. */
#ifndef HYDROSHELL_LAPACK_H
#define HYDROSHELL_LAPACK_H

#include <stddef.h>

typedef int hsi_lapack_int;

/* Generalised symmetric-definite eigenproblem A x = lambda B x (itype 1), divide and conquer. */
void dsygvd_(const hsi_lapack_int *itype, const char *jobz, const char *uplo, const hsi_lapack_int *n, double *a,
             const hsi_lapack_int *lda, double *b, const hsi_lapack_int *ldb, double *w, double *work,
             const hsi_lapack_int *lwork, hsi_lapack_int *iwork, const hsi_lapack_int *liwork, hsi_lapack_int *info,
             size_t jobz_len, size_t uplo_len);

/* Standard symmetric eigenproblem by relatively robust representations (MRRR). */
void dsyevr_(const char *jobz, const char *range, const char *uplo, const hsi_lapack_int *n, double *a,
             const hsi_lapack_int *lda, const double *vl, const double *vu, const hsi_lapack_int *il,
             const hsi_lapack_int *iu, const double *abstol, hsi_lapack_int *m, double *w, double *z,
             const hsi_lapack_int *ldz, hsi_lapack_int *isuppz, double *work, const hsi_lapack_int *lwork,
             hsi_lapack_int *iwork, const hsi_lapack_int *liwork, hsi_lapack_int *info, size_t jobz_len,
             size_t range_len, size_t uplo_len);

/* Cholesky factorisation and the solve with its factor. */
void dpotrf_(const char *uplo, const hsi_lapack_int *n, double *a, const hsi_lapack_int *lda, hsi_lapack_int *info,
             size_t uplo_len);
void dpotrs_(const char *uplo, const hsi_lapack_int *n, const hsi_lapack_int *nrhs, const double *a,
             const hsi_lapack_int *lda, double *b, const hsi_lapack_int *ldb, hsi_lapack_int *info, size_t uplo_len);

/* Triangular solve with several right-hand sides (BLAS 3), and the general matrix products. */
void dtrsm_(const char *side, const char *uplo, const char *transa, const char *diag, const hsi_lapack_int *m,
            const hsi_lapack_int *n, const double *alpha, const double *a, const hsi_lapack_int *lda, double *b,
            const hsi_lapack_int *ldb, size_t side_len, size_t uplo_len, size_t transa_len, size_t diag_len);
void dgemm_(const char *transa, const char *transb, const hsi_lapack_int *m, const hsi_lapack_int *n,
            const hsi_lapack_int *k, const double *alpha, const double *a, const hsi_lapack_int *lda, const double *b,
            const hsi_lapack_int *ldb, const double *beta, double *c, const hsi_lapack_int *ldc, size_t transa_len,
            size_t transb_len);
void dgemv_(const char *trans, const hsi_lapack_int *m, const hsi_lapack_int *n, const double *alpha, const double *a,
            const hsi_lapack_int *lda, const double *x, const hsi_lapack_int *incx, const double *beta, double *y,
            const hsi_lapack_int *incy, size_t trans_len);

#endif
