#include "hydroshell/jetroot.h"

#include <math.h>

#include "hydroshell/error.h"

/* Eqs (14)-(15). With s = sqrt(H_c): c' = U_c / (2 (H_c - s)), p_c = U_c^2 / (2 H_c^2 (s - 1)),
 * h_j = (s - 1)^2. Near H_c = 1 the differences H_c - s and s - 1 are formed as
 * (H_c - 1)/(s + 1) to keep their relative accuracy when the gap barely exceeds 1 (the start). */
int hs_jetroot_solve(double H_c, double U_c, hs_jetroot *out)
{
    if (!(H_c > 1.0) || !isfinite(H_c) || !isfinite(U_c)) return HS_EDOMAIN;
    const double s = sqrt(H_c);
    const double sm1 = (H_c - 1.0) / (s + 1.0);
    const double hc_minus_s = s * sm1;
    out->c_dot = U_c / (2.0 * hc_minus_s);
    out->p_c = U_c * U_c / (2.0 * H_c * H_c * sm1);
    out->h_j = sm1 * sm1;
    out->u_0 = out->c_dot - U_c / H_c;
    return HS_SUCCESS;
}
