#include "modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/shell.h"
#include "lapack.h"

struct hsi_modal {
    size_t nm, nq;
    hsi_lapack_int n, lwork, liwork;
    double *K;      /* Kf, nq x nq (symmetric, so row- and column-major alike) */
    double *phi;    /* eigenvectors, column-major: phi_k at phi + k nq */
    double *P;      /* Phi^T Mf0, column-major nq x nq */
    double *w, *w2; /* omega_k, omega_k^2 */
    double *lam;    /* omega_k^2 before the rigid mode's round-off is clipped */
    double *delta;  /* phi_k^T (M - M0) phi_k of the last drift evaluation */
    double *M0;     /* M at the build, nm x nm */
    double *A, *B;  /* LAPACK's copies of Kf and Mf0 */
    double *dM, *X; /* drift: M - M0 (nm x nm) and (M - M0) Phi_a (nm x nq) */
    double *work;
    hsi_lapack_int *iwork;
};

int hsi_modal_alloc(const hs_nondim *nd, hsi_modal **out)
{
    *out = NULL;
    hsi_modal *b = calloc(1, sizeof *b);
    if (b == NULL) return HS_ENOMEM;
    const size_t N = (size_t)nd->modes, nm = N + 1, nq = 2 * N + 1;
    b->nm = nm;
    b->nq = nq;
    b->n = (hsi_lapack_int)nq;
    b->lwork = (hsi_lapack_int)(1 + 6 * nq + 2 * nq * nq); /* dsygvd, JOBZ = 'V' */
    b->liwork = (hsi_lapack_int)(3 + 5 * nq);
    b->K = calloc(nq * nq, sizeof *b->K);
    b->phi = calloc(nq * nq, sizeof *b->phi);
    b->P = calloc(nq * nq, sizeof *b->P);
    b->w = calloc(nq, sizeof *b->w);
    b->w2 = calloc(nq, sizeof *b->w2);
    b->lam = calloc(nq, sizeof *b->lam);
    b->delta = calloc(nq, sizeof *b->delta);
    b->M0 = calloc(nm * nm, sizeof *b->M0);
    b->A = calloc(nq * nq, sizeof *b->A);
    b->B = calloc(nq * nq, sizeof *b->B);
    b->dM = calloc(nm * nm, sizeof *b->dM);
    b->X = calloc(nm * nq, sizeof *b->X);
    b->work = calloc((size_t)b->lwork, sizeof *b->work);
    b->iwork = calloc((size_t)b->liwork, sizeof *b->iwork);
    if (!b->K || !b->phi || !b->P || !b->w || !b->w2 || !b->lam || !b->delta || !b->M0 || !b->A || !b->B || !b->dM ||
        !b->X || !b->work || !b->iwork) {
        hsi_modal_free(b);
        return HS_ENOMEM;
    }
    /* a_n at n, b_n at nm + n - 1 */
    b->K[0] = 0.5 * hs_shell_stiffness(nd, 0).k_aa;
    for (size_t n = 1; n < nm; n++) {
        const hs_stiffness k = hs_shell_stiffness(nd, (int)n);
        const size_t ia = n, ib = nm + n - 1;
        b->K[ia * nq + ia] = k.k_aa;
        b->K[ia * nq + ib] = b->K[ib * nq + ia] = k.k_ab;
        b->K[ib * nq + ib] = k.k_bb;
    }
    *out = b;
    return HS_SUCCESS;
}

void hsi_modal_free(hsi_modal *b)
{
    if (b == NULL) return;
    free(b->K);
    free(b->phi);
    free(b->P);
    free(b->w);
    free(b->w2);
    free(b->lam);
    free(b->delta);
    free(b->M0);
    free(b->A);
    free(b->B);
    free(b->dM);
    free(b->X);
    free(b->work);
    free(b->iwork);
    free(b);
}

size_t hsi_modal_size(const hsi_modal *b) { return b->nq; }
const double *hsi_modal_omega(const hsi_modal *b) { return b->w; }
const double *hsi_modal_omega2(const hsi_modal *b) { return b->w2; }

int hsi_modal_build(hsi_modal *b, const double *M)
{
    const size_t nm = b->nm, nq = b->nq;
    memcpy(b->M0, M, nm * nm * sizeof *M);
    memcpy(b->A, b->K, nq * nq * sizeof *b->A);
    memset(b->B, 0, nq * nq * sizeof *b->B);
    for (size_t i = 0; i < nm; i++) memcpy(b->B + i * nq, M + i * nm, nm * sizeof *M);
    for (size_t i = nm; i < nq; i++) b->B[i * nq + i] = 1.0;
    const hsi_lapack_int itype = 1;
    hsi_lapack_int info = 0;
    dsygvd_(&itype, "V", "L", &b->n, b->A, &b->n, b->B, &b->n, b->w2, b->work, &b->lwork, b->iwork, &b->liwork, &info,
            1, 1);
    if (info != 0) return HS_ESINGULAR;
    memcpy(b->phi, b->A, nq * nq * sizeof *b->phi);
    /* the rigid mode comes out at +-1e-11 or so: as an oscillator it is a free mass */
    for (size_t k = 0; k < nq; k++) {
        if (b->w2[k] < 0.0) b->w2[k] = 0.0;
        b->lam[k] = b->w2[k];
        b->w[k] = sqrt(b->w2[k]);
    }
    /* P = Phi^T Mf0: the a columns Phi_a^T M0, the b columns Phi_b^T */
    const hsi_lapack_int inq = b->n, inm = (hsi_lapack_int)nm;
    const double one = 1.0, zero = 0.0;
    dgemm_("T", "N", &inq, &inm, &inm, &one, b->phi, &inq, b->M0, &inm, &zero, b->P, &inq, 1, 1);
    for (size_t i = nm; i < nq; i++)
        for (size_t k = 0; k < nq; k++) b->P[i * nq + k] = b->phi[k * nq + i];
    return HS_SUCCESS;
}

/* One dgemv per vector: at these sizes dgemm's packing costs more than it saves (about 2x at
 * nq = 101 for two vectors, OpenBLAS 0.3.21). */
static void matvecs(const hsi_modal *b, const double *A, int ncol, const double *z, double *x)
{
    const hsi_lapack_int n = b->n, inc = 1;
    const double one = 1.0, zero = 0.0;
    for (int j = 0; j < ncol; j++)
        dgemv_("N", &n, &n, &one, A, &n, z + (size_t)j * b->nq, &inc, &zero, x + (size_t)j * b->nq, &inc, 1);
}

void hsi_modal_to_phys(const hsi_modal *b, int ncol, const double *z, double *x) { matvecs(b, b->phi, ncol, z, x); }
void hsi_modal_from_phys(const hsi_modal *b, int ncol, const double *x, double *z) { matvecs(b, b->P, ncol, x, z); }

static void drift(hsi_modal *b, const double *M)
{
    const size_t nm = b->nm, nq = b->nq;
    for (size_t i = 0; i < nm * nm; i++) b->dM[i] = M[i] - b->M0[i];
    const hsi_lapack_int inm = (hsi_lapack_int)nm, inq = b->n;
    const double one = 1.0, zero = 0.0;
    /* X = dM Phi_a (dM symmetric: row-major = column-major) */
    dgemm_("N", "N", &inm, &inq, &inm, &one, b->dM, &inm, b->phi, &inq, &zero, b->X, &inm, 1, 1);
    for (size_t k = 0; k < nq; k++) {
        const double *p = b->phi + k * nq, *x = b->X + k * nm;
        double d = 0.0;
        for (size_t i = 0; i < nm; i++) d += p[i] * x[i];
        b->delta[k] = d;
    }
}

double hsi_modal_drift(hsi_modal *b, const double *M, double h)
{
    drift(b, M);
    double worst = 0.0;
    for (size_t k = 0; k < b->nq; k++) {
        const double wt = fmin(1.0, h * sqrt(b->lam[k]));
        if (fabs(b->delta[k]) * wt > worst) worst = fabs(b->delta[k]) * wt;
    }
    return worst;
}
