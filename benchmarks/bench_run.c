/* Whole runs: the steel case (h0 5.1 mm, h' 25 mm, V 3.5 m/s, 15 modes) and the glass-fibre
 * plastic case (h0 2 mm, h' 10 mm, V 1.5 m/s, 50 modes) with each integrator: end event, its
 * time in ms, regime, steps, right-hand sides and wall time. `--tiny` runs the steel case with
 * CVODE BDF only, over a short end time; `bench_run N` runs only the 50-mode case from the N-th
 * configuration on. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/hydroshell.h"

typedef struct config {
    const char *name;
    hs_integrator integ;
    hs_method method;
    hs_linear_solver ls;
    double rk4_step;
} config;

static int run_case(const char *label, hs_params p, const config *c, double t_end)
{
    hs_nondim nd;
    char msg[256];
    if (hs_params_nondim(&p, &nd, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    if (!y) return 1;
    hs_run_options o = hs_run_options_default();
    o.integrator = c->integ;
    o.method = c->method;
    o.linear_solver = c->ls;
    o.rk4_step = c->rk4_step;
    if (t_end > 0) o.t_end = t_end;
    hs_run_result r;
    hs_run(m, &o, 0.0, NULL, NULL, y, &r);
    const hs_layout l = hs_model_layout(m);
    const hs_strain st = hs_strain_at(&nd, &l, y, 0.0);
    printf("%-6s %-18s %-20s %10.5f ms %-15s %8ld steps %9ld rhs %8.3f s  c=%.6f  eps0=%.4e  %s\n", label, c->name,
           hs_event_name(r.end.kind), r.end.t * nd.time_scale * 1e3, hs_regime_name(r.regime), r.stats.steps,
           r.stats.rhs_evals, r.stats.wall_seconds, y[l.c], st.inner, r.end.kind == HS_EVENT_FAILURE ? r.message : "");
    free(y);
    hs_model_free(m);
    return 0;
}

int main(int argc, char **argv)
{
    const int tiny = argc > 1 && strcmp(argv[1], "--tiny") == 0;
    const config cs[] = {
        {"cvode-bdf-dense", HS_INTEGRATOR_CVODE, HS_METHOD_BDF, HS_LINSOL_DENSE, 0},
        {"cvode-bdf-klu", HS_INTEGRATOR_CVODE, HS_METHOD_BDF, HS_LINSOL_KLU, 0},
        {"cvode-adams-dense", HS_INTEGRATOR_CVODE, HS_METHOD_ADAMS, HS_LINSOL_DENSE, 0},
        {"cvode-adams-fp", HS_INTEGRATOR_CVODE, HS_METHOD_ADAMS, HS_LINSOL_FIXED_POINT, 0},
        {"rk4-auto", HS_INTEGRATOR_RK4, HS_METHOD_BDF, HS_LINSOL_DENSE, 0},
        {"rk4-5e-4", HS_INTEGRATOR_RK4, HS_METHOD_BDF, HS_LINSOL_DENSE, 5e-4},
        {"rk4-1e-5", HS_INTEGRATOR_RK4, HS_METHOD_BDF, HS_LINSOL_DENSE, 1e-5},
    };
    hs_params steel = hs_params_steel_default();
    if (tiny) return run_case("steel", steel, &cs[0], 0.05);
    if (argc <= 1)
        for (size_t i = 0; i < sizeof cs / sizeof cs[0]; i++) run_case("steel", steel, &cs[i], 0);
    hs_params gfp = steel;
    const hs_material *g = hs_material_find("gfp");
    gfp.youngs_modulus = g->youngs_modulus;
    gfp.shell_density = g->density;
    gfp.thickness = 2e-3;
    gfp.depth = 0.01;
    gfp.velocity = 1.5;
    gfp.modes = 50;
    /* all but RK4 at the paper's 1e-5 (44 s, in bench_workprec) */
    const int only = argc > 1 ? atoi(argv[1]) : 0; /* bench_run N: the 50-mode case from config N */
    for (size_t i = (size_t)only; i < sizeof cs / sizeof cs[0] - 1; i++) run_case("gfp50", gfp, &cs[i], 0);
    return 0;
}
