#include <stdio.h>
#include <string.h>

#include "hydroshell/names.h"

int hs_names_find(const hs_names *set, const char *text)
{
    for (int i = 0; text != NULL && i < set->count; i++)
        if (strcmp(set->name[i], text) == 0) return i;
    return -1;
}

const char *hs_names_join(const hs_names *set, char *buf, size_t len)
{
    size_t used = 0;
    if (len == 0) return buf;
    buf[0] = '\0';
    for (int i = 0; i < set->count && used + 1 < len; i++) {
        const int n = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", set->name[i]);
        if (n < 0) break;
        used += (size_t)n;
    }
    return buf;
}

HS_NAMES_DEFINE(hs_structure, hs_structure, HS_STRUCTURE_LIST, HS_STRUCTURE_COUNT, "structure")
HS_NAMES_DEFINE(hs_flow_model, hs_flow_model, HS_FLOW_LIST, HS_FLOW_COUNT, "flow")
HS_NAMES_DEFINE(hs_motion, hs_motion, HS_MOTION_LIST, HS_MOTION_COUNT, "motion")
HS_NAMES_DEFINE(hs_integrator, hs_integrator, HS_INTEGRATOR_LIST, HS_INTEGRATOR_COUNT, "integrator")
HS_NAMES_DEFINE(hs_expo_scheme, hs_expo_scheme, HS_EXPO_SCHEME_LIST, HS_EXPO_SCHEME_COUNT, "exponential scheme")
HS_NAMES_DEFINE(hs_method, hs_method, HS_METHOD_LIST, HS_METHOD_COUNT, "method")
HS_NAMES_DEFINE(hs_linear_solver, hs_linear_solver, HS_LINEAR_SOLVER_LIST, HS_LINSOL_COUNT, "linear solver")
HS_NAMES_DEFINE(hs_event_kind, hs_event, HS_EVENT_LIST, HS_EVENT_COUNT, "event")
HS_NAMES_DEFINE(hs_regime, hs_regime, HS_REGIME_LIST, HS_REGIME_COUNT, "regime")
