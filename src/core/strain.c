#include "hydroshell/strain.h"

#include <math.h>

/* Section 7 (iv)-(vi) as corrected (docs/model.md, "Strains"); w_thetatheta and v_theta mode by mode. */
hs_strain hs_strain_at(const hs_nondim *nd, const hs_layout *l, const double *y, double theta)
{
    const double *a = y + l->a, *b = y + l->b;
    double w = 0.5 * a[0], v_t = 0.0, w_tt = 0.0;
    for (int n = 1; n <= nd->modes; n++) {
        const double cn = cos(n * theta), dn = n;
        w += a[n] * cn;
        v_t += dn * b[n - 1] * cn;
        w_tt -= dn * dn * a[n] * cn;
    }
    const double R = nd->R;
    hs_strain s;
    s.membrane = (v_t - w) / R;
    const double bending = -0.5 * nd->thickness / (R * R) * (v_t + w_tt);
    s.inner = s.membrane + bending;
    s.outer = s.membrane - bending;
    s.curvature = -(v_t + w_tt) / (R * R * nd->length_scale);
    return s;
}

double hs_centre_position(const hs_nondim *nd, const hs_layout *l, const double *y)
{
    double f = 0.5 * y[l->a];
    for (int n = 1; n <= nd->modes; n++) f += y[l->a + n];
    return f;
}
