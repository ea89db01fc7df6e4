/* An independent, deliberately literal implementation of the thin-layer flow (eqs 9, 10, 15,
 * 17, 18, 20-22) for the tests: libm trigonometry per term, no order swap, no moments, composite
 * Simpson rules on a uniform grid. Slow and simple on purpose. */
#ifndef HS_TEST_REFERENCE_H
#define HS_TEST_REFERENCE_H

typedef struct ref_shell {
    double R;
    int N;
    double c;
    const double *a;   /* a_0..a_N */
    const double *da;  /* a_0'..a_N' */
    const double *acc; /* a_0''..a_N'' (may be NULL: zero) */
} ref_shell;

double ref_H(const ref_shell *s, double x);
double ref_ft(const ref_shell *s, double x);
/* U(x; coef) = -coef_0 x/2 - R sum coef_n/n sin(n x/R) */
double ref_U(const ref_shell *s, const double *coef, double x);

/* Jet root by eq (15) with int_0^c f_t by Simpson (intervals must be even). */
void ref_jetroot(const ref_shell *s, int intervals, double *c_dot, double *p_c);

/* Pressure p(x_i) of eq (10) on the grid x_i = i c / n (n a multiple of 2), with the nested
 * integral int_x^c u_t by cumulative Simpson on pairs of intervals; p has n + 1 entries, of
 * which the even ones are exact Simpson values (odd ones are left at 0). */
int ref_pressure_grid(const ref_shell *s, int n, double *p);

/* p_m = (2/(pi R)) int_0^c p cos(m x/R), m = 0..N, by Simpson over the even grid points of
 * ref_pressure_grid (n a multiple of 4). */
int ref_modal_pressure(const ref_shell *s, int n, double *pm);

/* S_mn by direct quadrature of eq (22) as corrected in docs/model.md (Gauss-Legendre with `nodes`
 * points, integrand formed with libm sin). S row-major (N+1)^2. */
int ref_added_mass(const ref_shell *s, int nodes, double *S);

#endif
