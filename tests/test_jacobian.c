/* The KLU Jacobian: structural entries exact, hydrodynamic rows by forward differences,
 * against a dense central-difference Jacobian computed here column by column, and zero outside
 * its pattern. */
#include <signal.h>
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "states.h"

int main(void)
{
    ht t = {0, 0};
    const hs_nondim nd = steel_nondim(8);
    for (int motion = 0; motion < 2; motion++) {
        hs_model_options o = hs_model_options_default();
        o.motion = motion ? HS_MOTION_CONSTANT_VELOCITY : HS_MOTION_FREE;
        hs_model *m = NULL;
        hs_jacobian *j = NULL;
        if (hs_model_alloc(&nd, &o, &m, NULL, 0) || hs_jacobian_alloc(m, &j)) return 2;
        const size_t n = hs_model_layout(m).size, nnz = hs_jacobian_nnz(j);
        const size_t *cp = hs_jacobian_colptr(j), *ri = hs_jacobian_rowind(j);
        double *y = calloc(n, sizeof *y), *f0 = calloc(n, sizeof *y), *fp = calloc(n, sizeof *y);
        double *fm = calloc(n, sizeof *y), *v = calloc(nnz, sizeof *v), *D = calloc(n * n, sizeof *D);
        if (!y || !f0 || !fp || !fm || !v || !D) return 2;
        ht_rng rng = {31337};
        random_state(m, &rng, 2.0, y);
        hs_model_rhs(m, 0.2, y, f0);
        long nrhs = 0;
        ht_check(&t, hs_jacobian_eval(j, m, 0.2, y, f0, v, &nrhs) == 0, "jacobian evaluates (%ld rhs)", nrhs);
        for (size_t c = 0; c < n; c++) {
            const double h = 1e-6 * fmax(1.0, fabs(y[c]));
            const double keep = y[c];
            y[c] = keep + h;
            hs_model_rhs(m, 0.2, y, fp);
            y[c] = keep - h;
            hs_model_rhs(m, 0.2, y, fm);
            y[c] = keep;
            for (size_t r = 0; r < n; r++) D[r * n + c] = (fp[r] - fm[r]) / (2 * h);
        }
        double scale = 0.0;
        for (size_t i = 0; i < n * n; i++) scale = fmax(scale, fabs(D[i]));
        int sorted = 1, diag = 1;
        double err = 0.0, outside = 0.0;
        for (size_t c = 0; c < n; c++) {
            int has_diag = 0;
            for (size_t k = cp[c]; k < cp[c + 1]; k++) {
                if (k > cp[c] && ri[k] <= ri[k - 1]) sorted = 0;
                if (ri[k] == c) has_diag = 1;
                err = fmax(err, fabs(v[k] - D[ri[k] * n + c]));
                D[ri[k] * n + c] = 0.0; /* consumed */
            }
            diag &= has_diag;
        }
        for (size_t i = 0; i < n * n; i++) outside = fmax(outside, fabs(D[i]));
        ht_check(&t, sorted && diag, "motion %d: pattern sorted and contains the diagonal", motion);
        ht_check(&t, err <= 1e-6 * scale, "motion %d: KLU Jacobian = dense difference quotient (rel %.2g)", motion,
                 err / scale);
        ht_check(&t, outside <= 1e-9 * scale, "motion %d: dense Jacobian vanishes outside the pattern (rel %.2g)",
                 motion, outside / scale);
        ht_check(&t, nnz < n * n, "motion %d: pattern is sparse (%zu of %zu)", motion, nnz, n * n);
        /* at 1000 modes an evaluation takes thousands of right-hand sides: a signal must stop it */
        volatile sig_atomic_t flag = 1;
        hs_jacobian_set_interrupt(j, &flag);
        nrhs = 0;
        const int si = hs_jacobian_eval(j, m, 0.2, y, f0, v, &nrhs);
        ht_check(&t, si == HS_EINVAL && nrhs == 0,
                 "motion %d: an interrupt set stops it before any right-hand side "
                 "(status %d, %ld rhs)",
                 motion, si, nrhs);
        flag = 0;
        nrhs = 0;
        ht_check(&t, hs_jacobian_eval(j, m, 0.2, y, f0, v, &nrhs) == 0 && nrhs > 0,
                 "motion %d: with the flag clear it evaluates (%ld rhs)", motion, nrhs);
        free(y);
        free(f0);
        free(fp);
        free(fm);
        free(v);
        free(D);
        hs_jacobian_free(j);
        hs_model_free(m);
    }
    return ht_finish(&t, "jacobian");
}
