/* In-vacuo modes of the ring. */
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

int main(void)
{
    ht t = {0, 0};
    hs_params p = hs_params_steel_default();
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    const double al = nd.alpha, be = nd.beta;

    for (int n = 1; n <= 40; n++) {
        double lam[2], vec[2][2];
        hs_shell_mode(&nd, n, lam, vec);
        const double n2 = (double)n * n;
        /* trace and determinant of the (a_n, b_n) block (docs/model.md, "The ring in vacuo") */
        ht_close(&t, lam[0] + lam[1], al * (1 + n2) + be * (n2 * n2 + n2), 1e-13, 0, "trace");
        if (n > 1) {
            ht_close(&t, lam[0] * lam[1], al * be * n2 * (n2 - 1) * (n2 - 1), 1e-10, 0, "determinant");
            /* Classical inextensional ring: omega^2 = beta n^2 (n^2 - 1)^2 / (n^2 + 1); the
             * extensible ring differs by O(beta n^4 / alpha). */
            const double ring = be * n2 * (n2 - 1) * (n2 - 1) / (n2 + 1);
            ht_close(&t, lam[0], ring, 2.0 * be * n2 * n2 / al + 1e-12, 0, "bending branch vs ring formula");
            ht_close(&t, lam[1], al * (1 + n2), 2.0 * be * n2 * n2 / al + 1e-12, 0,
                     "membrane branch ~ alpha (1 + n^2)");
        }
        /* eigenvectors: K v = lambda v */
        hs_stiffness k = hs_shell_stiffness(&nd, n);
        for (int i = 0; i < 2; i++) {
            double r0 = k.k_aa * vec[i][0] + k.k_ab * vec[i][1] - lam[i] * vec[i][0];
            double r1 = k.k_ab * vec[i][0] + k.k_bb * vec[i][1] - lam[i] * vec[i][1];
            ht_check(&t, hypot(r0, r1) <= 1e-12 * lam[1], "n = %d eigenvector %d residual %.2g", n, i, hypot(r0, r1));
        }
    }
    double lam[2], vec[2][2];
    hs_shell_mode(&nd, 1, lam, vec);
    ht_check(&t, fabs(lam[0]) <= 1e-12 * lam[1], "mode 1 has a zero eigenvalue (%.3g)", lam[0]);
    ht_close(&t, vec[0][0], vec[0][1], 1e-14, 0, "mode 1 rigid eigenvector has a_1 = b_1");
    hs_shell_mode(&nd, 2, lam, vec);
    ht_close(&t, hs_shell_frequency_hz(&nd, lam[0]), 136.8, 5e-3, 0, "steel f_2 [Hz]");
    hs_shell_mode(&nd, 3, lam, vec);
    ht_close(&t, hs_shell_frequency_hz(&nd, lam[0]), 387.0, 5e-3, 0, "steel f_3 [Hz]");
    hs_shell_mode(&nd, 0, lam, vec);
    ht_close(&t, hs_shell_frequency_hz(&nd, lam[0]), 5404.0, 5e-3, 0, "steel breathing mode [Hz]");
    /* Dimensional cross-check of f_2 from the SI inputs alone. */
    const double D =
        p.youngs_modulus * p.thickness * p.thickness / (12 * p.shell_density * pow(p.radius, 4) * (1 - 0.09));
    ht_close(&t, hs_shell_frequency_hz(&nd, 4.0 * 9.0 / 5.0 * nd.beta), sqrt(D * 36.0 / 5.0) / (2 * HS_PI), 1e-12, 0,
             "f from nondimensional beta = f from SI bending stiffness");

    /* The right-hand side uses exactly these blocks: with the water made negligible
     * (gamma = 1e-14) the structural Jacobian of y' = F(y) is -K. */
    hs_nondim dry = nd;
    dry.gamma = 1e-14;
    hs_model *m = NULL;
    if (hs_model_alloc(&dry, NULL, &m, NULL, 0)) return 2;
    hs_layout l = hs_model_layout(m);
    double *y = calloc(l.size, sizeof *y), *f0 = calloc(l.size, sizeof *y), *f1 = calloc(l.size, sizeof *y);
    if (!y || !f0 || !f1) return 2;
    const double t0 = 1e-3;
    hs_model_rigid_start(m, t0, y);
    hs_model_rhs(m, t0, y, f0);
    double worst = 0.0;
    for (int n = 1; n <= nd.modes; n++) {
        hs_stiffness k = hs_shell_stiffness(&nd, n);
        const double d = 1e-6;
        y[l.a + n] += d;
        hs_model_rhs(m, t0, y, f1);
        y[l.a + n] -= d;
        worst = fmax(worst, fabs((f1[l.da + n] - f0[l.da + n]) / d + k.k_aa) / k.k_aa);
        worst = fmax(worst, fabs((f1[l.db + n - 1] - f0[l.db + n - 1]) / d + k.k_ab) / fabs(k.k_ab));
    }
    ht_check(&t, worst < 1e-6, "rhs structural Jacobian equals the stiffness blocks (rel %.2g)", worst);
    free(y);
    free(f0);
    free(f1);
    hs_model_free(m);
    /* the highest frequency: the membrane root of mode N from the closed-form trace and
     * determinant, against the breathing mode sqrt(alpha) */
    for (int N = 1; N <= 60; N += 59) {
        hs_nondim q = nd;
        q.modes = N;
        const double n2 = (double)N * N, tr = al * (1 + n2) + be * (n2 * n2 + n2),
                     det = al * be * n2 * (n2 - 1) * (n2 - 1);
        const double want = sqrt(fmax(al, 0.5 * tr + sqrt(0.25 * tr * tr - det)));
        ht_close(&t, hs_shell_max_frequency(&q), want, 1e-12, 0, "highest in-vacuo frequency");
    }
    return ht_finish(&t, "shell");
}
