#include "hydroshell/jacobian.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/shell.h"

struct hs_jacobian {
    hs_layout l;
    int N;
    int imposed; /* HS_MOTION_CONSTANT_VELOCITY: b_1'' = -a_1'' is a hydrodynamic row */
    size_t n, nnz;
    size_t *colptr, *rowind;
    double *yp, *fp; /* perturbed state and its rhs */
    const volatile sig_atomic_t *interrupt;
};

enum { BLK_A, BLK_B, BLK_DA, BLK_DB, BLK_C };

static int block_of(const hs_layout *l, size_t i)
{
    if (i == l->c) return BLK_C;
    if (i >= l->db) return BLK_DB;
    if (i >= l->da) return BLK_DA;
    if (i >= l->b) return BLK_B;
    return BLK_A;
}

/* Mode number of index i within its block. */
static size_t mode_of(const hs_layout *l, size_t i)
{
    switch (block_of(l, i)) {
    case BLK_A: return i - l->a;
    case BLK_B: return i - l->b + 1;
    case BLK_DA: return i - l->da;
    case BLK_DB: return i - l->db + 1;
    default: return 0;
    }
}

/* Rows that come from forward differences: a'' and c', and b_1'' under the imposed speed. */
static int hydro_row(const hs_jacobian *j, size_t row)
{
    const int br = block_of(&j->l, row);
    return br == BLK_DA || br == BLK_C || (j->imposed && br == BLK_DB && mode_of(&j->l, row) == 1);
}

/* The pattern described in the header. */
static int in_pattern(const hs_jacobian *j, size_t row, size_t col)
{
    if (row == col) return 1;
    const hs_layout *l = &j->l;
    const int br = block_of(l, row), bc = block_of(l, col);
    const size_t mr = mode_of(l, row), mc = mode_of(l, col);
    if (j->imposed && br == BLK_DB && mr == 1) return bc != BLK_DB;
    switch (br) {
    case BLK_A: return bc == BLK_DA && mc == mr;
    case BLK_B: return bc == BLK_DB && mc == mr;
    case BLK_DA: return bc != BLK_DB;
    case BLK_DB: return (bc == BLK_A || bc == BLK_B) && mc == mr;
    case BLK_C: return bc == BLK_A || bc == BLK_DA || bc == BLK_C;
    }
    return 0;
}

int hs_jacobian_alloc(const hs_model *m, hs_jacobian **out)
{
    *out = NULL;
    if (hs_model_options_get(m)->structure != HS_STRUCTURE_ELASTIC) return HS_EINVAL;
    hs_jacobian *j = calloc(1, sizeof *j);
    if (j == NULL) return HS_ENOMEM;
    j->l = hs_model_layout(m);
    j->N = hs_model_nondim(m)->modes;
    j->imposed = hs_model_options_get(m)->motion == HS_MOTION_CONSTANT_VELOCITY;
    j->n = j->l.size;
    const size_t n = j->n;
    size_t nnz = 0;
    for (size_t c = 0; c < n; c++)
        for (size_t r = 0; r < n; r++) nnz += (size_t)in_pattern(j, r, c);
    j->nnz = nnz;
    j->colptr = malloc((n + 1) * sizeof *j->colptr);
    j->rowind = malloc(nnz * sizeof *j->rowind);
    j->yp = malloc(n * sizeof *j->yp);
    j->fp = malloc(n * sizeof *j->fp);
    if (!j->colptr || !j->rowind || !j->yp || !j->fp) {
        hs_jacobian_free(j);
        return HS_ENOMEM;
    }
    size_t k = 0;
    for (size_t c = 0; c < n; c++) {
        j->colptr[c] = k;
        for (size_t r = 0; r < n; r++)
            if (in_pattern(j, r, c)) j->rowind[k++] = r;
    }
    j->colptr[n] = k;
    *out = j;
    return HS_SUCCESS;
}

void hs_jacobian_free(hs_jacobian *j)
{
    if (j == NULL) return;
    free(j->colptr);
    free(j->rowind);
    free(j->yp);
    free(j->fp);
    free(j);
}

void hs_jacobian_set_interrupt(hs_jacobian *j, const volatile sig_atomic_t *flag) { j->interrupt = flag; }

size_t hs_jacobian_nnz(const hs_jacobian *j) { return j->nnz; }
const size_t *hs_jacobian_colptr(const hs_jacobian *j) { return j->colptr; }
const size_t *hs_jacobian_rowind(const hs_jacobian *j) { return j->rowind; }

int hs_jacobian_eval(hs_jacobian *j, hs_model *m, double t, const double *y, const double *fy, double *values,
                     long *nrhs)
{
    const hs_layout *l = &j->l;
    const hs_nondim *nd = hs_model_nondim(m);
    const size_t n = j->n;
    memcpy(j->yp, y, n * sizeof *y);
    for (size_t col = 0; col < n; col++) {
        const int bc = block_of(l, col);
        const int hydro = bc != BLK_DB; /* columns the hydrodynamic rows depend on */
        double inc = 0.0;
        if (hydro) {
            if (j->interrupt && *j->interrupt) return HS_EINVAL;
            /* sqrt(eps) relative, with a floor of sqrt(eps) in the O(1) nondimensional scale;
             * step back if the forward point leaves the model (e.g. c at its limit) */
            inc = sqrt(DBL_EPSILON) * fmax(fabs(y[col]), 1e-2);
            int s = HS_EDOMAIN;
            for (int sign = 0; sign < 2 && s; sign++) {
                const double h = sign ? -inc : inc;
                j->yp[col] = y[col] + h;
                inc = j->yp[col] - y[col]; /* the increment actually representable */
                s = hs_model_rhs(m, t, j->yp, j->fp);
                (*nrhs)++;
            }
            j->yp[col] = y[col];
            if (s) return HS_EDOMAIN;
        }
        for (size_t k = j->colptr[col]; k < j->colptr[col + 1]; k++) {
            const size_t row = j->rowind[k];
            const int br = block_of(l, row);
            const size_t mr = mode_of(l, row);
            double v = 0.0;
            if (hydro_row(j, row)) {
                v = hydro ? (j->fp[row] - fy[row]) / inc : 0.0;
            } else if (br == BLK_A) {
                v = bc == BLK_DA ? 1.0 : 0.0;
            } else if (br == BLK_B) {
                v = bc == BLK_DB ? 1.0 : 0.0;
            } else if (br == BLK_DB) {
                hs_stiffness s = hs_shell_stiffness(nd, (int)mr);
                v = bc == BLK_A ? -s.k_ab : (bc == BLK_B ? -s.k_bb : 0.0);
            }
            values[k] = v;
        }
    }
    return HS_SUCCESS;
}
