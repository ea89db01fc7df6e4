#include <math.h>

#include "hydroshell/error.h"
#include "hydroshell/run.h"
#include "run_impl.h"

/* Each function is smooth in (t, y), O(1) in the nondimensional variables, decreasing through
 * zero at its event, and never clamped, so CVODE's root finder can bracket it. In deep water
 * (Wagner's flow) there is no bottom and no jet root to break down: those two stay at 1. */
int hsi_event_values(const hs_model *m, const hs_run_options *opt, double *g, double *lowest)
{
    const hs_flow *f = hs_model_flow(m);
    const double R = hs_model_nondim(m)->R;
    double xmin, Hmin;
    hs_model_gap_minimum(m, &xmin, &Hmin);
    *lowest = Hmin;
    g[HS_ROOT_REVERSAL] = f->U_c;
    if (hs_model_options_get(m)->flow == HS_FLOW_WAGNER) {
        g[HS_ROOT_BOTTOM] = 1.0;
        g[HS_ROOT_JET] = 1.0;
    } else {
        g[HS_ROOT_BOTTOM] = Hmin - opt->contact_gap;
        g[HS_ROOT_JET] = f->H_c - 1.0;
    }
    g[HS_ROOT_VALIDITY] = R * opt->max_contact_angle - f->c; /* theta = x/R (run.h) */
    for (int i = 0; i < HS_NROOTS; i++)
        if (!isfinite(g[i])) return HS_EINVAL;
    return HS_SUCCESS;
}

int hs_event_functions(hs_model *m, const hs_run_options *opt, double t, const double *y, double *g)
{
    int s = hs_model_kinematics(m, t, y);
    double lowest;
    return s ? s : hsi_event_values(m, opt, g, &lowest);
}
