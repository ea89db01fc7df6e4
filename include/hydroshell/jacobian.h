/* Sparse Jacobian of the elastic right-hand side, in compressed-sparse-column form, for
 * CVODE's KLU linear solver. The pattern is fixed and contains the diagonal, row indices
 * sorted in each column:
 *   rows a_n  : column a_n' (value 1)          rows b_n  : column b_n' (value 1)
 *   rows a_n'': columns a, b, a', c (dense)    rows b_n'': columns a_n, b_n (the stiffness)
 *   row  c    : columns a, a', c
 * Under the imposed speed (HS_MOTION_CONSTANT_VELOCITY) row b_1'' = -a_1'' is dense like the
 * a'' rows. The linear structural entries are exact; the hydrodynamic rows (a'', c' and that
 * b_1'') come from forward differences of hs_model_rhs over the columns a, b, a', c (none of
 * them depends on b'). */
#ifndef HYDROSHELL_JACOBIAN_H
#define HYDROSHELL_JACOBIAN_H

#include <signal.h>
#include <stddef.h>

#include "hydroshell/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hs_jacobian hs_jacobian;

int hs_jacobian_alloc(const hs_model *m, hs_jacobian **out);
void hs_jacobian_free(hs_jacobian *j);

size_t hs_jacobian_nnz(const hs_jacobian *j);
/* colptr has size + 1 entries, rowind nnz entries. */
const size_t *hs_jacobian_colptr(const hs_jacobian *j);
const size_t *hs_jacobian_rowind(const hs_jacobian *j);

/* A flag polled before every column's right-hand side (NULL: never; a signal handler sets it):
 * at 1000 modes one evaluation is thousands of right-hand sides, tens of seconds in all. */
void hs_jacobian_set_interrupt(hs_jacobian *j, const volatile sig_atomic_t *flag);

/* Values (nnz) at (t, y) with fy = F(t, y). Counts the right-hand sides it spent in *nrhs.
 * Returns HS_EDOMAIN if no difference could be taken inside the model, HS_EINVAL (values
 * incomplete) once the interrupt flag is set. The model's current point is left undefined. */
int hs_jacobian_eval(hs_jacobian *j, hs_model *m, double t, const double *y, const double *fy, double *values,
                     long *nrhs);

#ifdef __cplusplus
}
#endif

#endif
