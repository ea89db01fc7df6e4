#include <math.h>

#include "hydroshell/error.h"
#include "hydroshell/run.h"
#include "run_impl.h"

const char *hs_event_name(hs_event_kind k)
{
    switch (k) {
    case HS_EVENT_NONE: return "none";
    case HS_EVENT_REVERSAL: return "wetting_reversal";
    case HS_EVENT_BOTTOM: return "bottom_contact";
    case HS_EVENT_JET_BREAKDOWN: return "jet_root_breakdown";
    case HS_EVENT_VALIDITY: return "validity_limit";
    case HS_EVENT_END_TIME: return "end_time";
    case HS_EVENT_FAILURE: return "failure";
    }
    return "unknown";
}

const char *hs_regime_name(hs_regime r)
{
    switch (r) {
    case HS_REGIME_BOTTOM_CENTRE: return "bottom_centre";
    case HS_REGIME_FLUID_CAPTURE: return "fluid_capture";
    case HS_REGIME_REFLECTION: return "reflection";
    case HS_REGIME_NO_ENTRY: return "no_entry";
    case HS_REGIME_VALIDITY_LIMIT: return "validity_limit";
    case HS_REGIME_TIME_LIMIT: return "time_limit";
    case HS_REGIME_FAILED: return "failed";
    }
    return "unknown";
}

/* Each function is smooth in (t, y), O(1) in the nondimensional variables, decreasing through
 * zero at its event, and never clamped, so CVODE's root finder can bracket it. */
int hs_event_values(const hs_model *m, const hs_run_options *opt, double *g)
{
    const hs_flow *f = hs_model_flow(m);
    double xmin, Hmin;
    hs_model_gap_minimum(m, &xmin, &Hmin);
    const double R = hs_model_nondim(m)->R;
    g[HS_ROOT_REVERSAL] = f->U_c;
    g[HS_ROOT_BOTTOM] = Hmin - opt->contact_gap;
    g[HS_ROOT_JET] = f->H_c - 1.0;
    g[HS_ROOT_VALIDITY] = R * sin(opt->max_contact_angle) - f->c;
    for (int i = 0; i < HS_NROOTS; i++)
        if (!isfinite(g[i])) return HS_EINVAL;
    return HS_SUCCESS;
}

int hs_event_functions(hs_model *m, const hs_run_options *opt, double t, const double *y,
                       double *g)
{
    int s = hs_model_kinematics(m, t, y);
    return s ? s : hs_event_values(m, opt, g);
}
