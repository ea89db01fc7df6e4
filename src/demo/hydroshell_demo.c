/* hydroshell-demo: evaluates the coupled model once for the steel shell of the paper's
 * section 7 and prints the parameters, the in-vacuo modes and the flow at the rigid-body start
 * state. A stand-in for the main job until time integration and batch runs exist. */
#include <hdf5.h>
#include <klu.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_config.h>

#include "hydroshell/hydroshell.h"

/* Parses a number or returns 0 after an error message naming the option. */
static int number(const char *opt, const char *text, double lo, double hi, double *out)
{
    char *end = NULL;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !(v >= lo && v <= hi)) {
        fprintf(stderr, "hydroshell-demo: %s expects a number in [%g, %g], got '%s'\n", opt, lo, hi,
                text);
        return 0;
    }
    *out = v;
    return 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: hydroshell-demo [--modes N] [--depth METRES] [--time SECONDS]\n"
            "Evaluates one right-hand side of the coupled model for the steel shell\n"
            "(R' 0.156 m, h0 5.1 mm, V 3.5 m/s; default h' 0.025 m, 15 modes) at the\n"
            "rigid-body start state at the given time after first contact (default 1e-4 s).\n");
}

int main(int argc, char **argv)
{
    hs_params p = hs_params_steel_default();
    double t_si = 1e-4;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (i + 1 < argc && strcmp(argv[i], "--modes") == 0) {
            double v;
            if (!number("--modes", argv[++i], 1, HS_MODES_MAX, &v)) return 2;
            p.modes = (int)v;
        } else if (i + 1 < argc && strcmp(argv[i], "--depth") == 0) {
            if (!number("--depth", argv[++i], 1e-6, 10.0, &p.depth)) return 2;
        } else if (i + 1 < argc && strcmp(argv[i], "--time") == 0) {
            if (!number("--time", argv[++i], 1e-12, 1.0, &t_si)) return 2;
        } else {
            fprintf(stderr, "hydroshell-demo: unknown argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    char msg[256];
    hs_nondim nd;
    if (hs_params_nondim(&p, &nd, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell-demo: %s\n", msg);
        return 2;
    }
    unsigned hmaj, hmin, hrel;
    H5get_libversion(&hmaj, &hmin, &hrel);
    printf("hydroshell %s (SUNDIALS %s, KLU %d.%d.%d, HDF5 %u.%u.%u)\n\n", HS_VERSION,
           SUNDIALS_VERSION, KLU_MAIN_VERSION, KLU_SUB_VERSION, KLU_SUBSUB_VERSION, hmaj, hmin,
           hrel);
    printf("steel shell: R' = %.3f m, h0 = %.2f mm, V = %.2f m/s, h' = %.1f mm, N = %d\n",
           p.radius, p.thickness * 1e3, p.velocity, p.depth * 1e3, p.modes);
    printf("nondimensional: R = %.4f  alpha = %.5g  beta = %.5g  gamma = %.5g  (T = %.4g s)\n\n",
           nd.R, nd.alpha, nd.beta, nd.gamma, nd.time_scale);

    printf("in-vacuo modes   bending [Hz]   membrane [Hz]\n");
    for (int n = 0; n <= (p.modes < 5 ? p.modes : 5); n++) {
        double lam[2], vec[2][2];
        hs_shell_mode(&nd, n, lam, vec);
        printf("  n = %-3d  %15.2f %15.1f\n", n, n == 0 ? 0.0 : hs_shell_frequency_hz(&nd, lam[0]),
               hs_shell_frequency_hz(&nd, lam[1]));
    }

    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell-demo: %s\n", msg);
        return 1;
    }
    const hs_layout lay = hs_model_layout(m);
    double *y = calloc(lay.size, sizeof *y), *ydot = calloc(lay.size, sizeof *ydot);
    int status = 1;
    if (y == NULL || ydot == NULL) {
        fprintf(stderr, "hydroshell-demo: out of memory\n");
        goto done;
    }
    const double t = t_si / nd.time_scale;
    hs_model_rigid_start(m, t, y);
    int s = hs_model_rhs(m, t, y, ydot);
    if (s) {
        fprintf(stderr, "hydroshell-demo: right-hand side failed: %s\n", hs_strerror(s));
        goto done;
    }
    const hs_flow *fl = hs_model_flow(m);
    double p0, force;
    hs_model_pressure(m, 0.0, &p0);
    hs_model_force(m, &force);
    const double L = nd.length_scale, Vs = nd.velocity_scale, P = nd.pressure_scale;
    printf("\nflow at t' = %.3g s (t = %.4g) from the rigid-body start state:\n", t_si, t);
    printf("  contact half-width c'    %12.5g m      (start state: sqrt(6 R' V t'))\n", fl->c * L);
    printf("  wetting speed dc'/dt'    %12.5g m/s    (rigid law c'/(2 t') = %.5g m/s)\n",
           fl->c_dot * Vs, fl->c * L / (2.0 * t_si));
    printf("  gap at the jet root H_c  %12.6f h'\n", fl->H_c);
    printf("  turnover pressure p_c    %12.5g Pa\n", fl->p_c * P);
    printf("  centre pressure p(0)     %12.5g Pa     (rigid limit 3 rho V^2 R'/h' = %.5g Pa)\n",
           p0 * P, 3.0 * P * nd.R);
    printf("  spray-jet thickness h_j  %12.5g m\n", fl->h_j * L);
    printf("  vertical force           %12.5g N/m\n", force * P * L);
    const double *acc = hs_model_acceleration(m);
    printf("  a_1'' (rigid deceleration, nondim) %.5g\n", acc[1]);
    status = 0;
done:
    free(y);
    free(ydot);
    hs_model_free(m);
    return status;
}
