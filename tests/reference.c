#include "reference.h"

#include <math.h>
#include <stdlib.h>

#include "hydroshell/params.h"

static const double PI = HS_PI;

double ref_H(const ref_shell *s, double x)
{
    double f = s->R - sqrt(s->R * s->R - x * x) + s->a[0] / 2.0;
    for (int n = 1; n <= s->N; n++) f += s->a[n] * cos(n * x / s->R);
    return 1.0 + f;
}

double ref_ft(const ref_shell *s, double x)
{
    double v = s->da[0] / 2.0;
    for (int n = 1; n <= s->N; n++) v += s->da[n] * cos(n * x / s->R);
    return v;
}

double ref_U(const ref_shell *s, const double *coef, double x)
{
    if (coef == NULL) return 0.0;
    double v = -coef[0] * x / 2.0;
    for (int n = 1; n <= s->N; n++) v -= s->R * coef[n] / n * sin(n * x / s->R);
    return v;
}

void ref_jetroot(const ref_shell *s, int n, double *c_dot, double *p_c)
{
    const double h = s->c / n;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
        double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * ref_ft(s, i * h);
    }
    const double I = sum * h / 3.0; /* int_0^c f_t */
    const double Hc = ref_H(s, s->c);
    *c_dot = -I / (2.0 * (Hc - sqrt(Hc)));
    *p_c = I * I / (2.0 * Hc * Hc * (sqrt(Hc) - 1.0));
}

static double u_of(const ref_shell *s, double x) { return ref_U(s, s->da, x) / ref_H(s, x); }

static double ut_of(const ref_shell *s, double x)
{
    const double H = ref_H(s, x);
    return ref_U(s, s->acc, x) / H - ref_U(s, s->da, x) * ref_ft(s, x) / (H * H);
}

int ref_pressure_grid(const ref_shell *s, int n, double *p)
{
    if (n % 2) return -1;
    const double h = s->c / n;
    double c_dot, p_c;
    ref_jetroot(s, n, &c_dot, &p_c);
    const double uc = u_of(s, s->c);
    double inner = 0.0; /* int_{x_i}^{c} u_t, accumulated from c downwards */
    for (int i = 0; i <= n; i++) p[i] = 0.0;
    for (int i = n; i >= 0; i -= 2) {
        if (i < n) {
            const double x0 = i * h;
            inner += h / 3.0 * (ut_of(s, x0) + 4.0 * ut_of(s, x0 + h) + ut_of(s, x0 + 2.0 * h));
        }
        const double u = u_of(s, i * h);
        p[i] = p_c + 0.5 * (uc * uc - u * u) + inner;
    }
    return 0;
}

int ref_modal_pressure(const ref_shell *s, int n, double *pm)
{
    if (n % 4) return -1;
    double *p = malloc((size_t)(n + 1) * sizeof *p);
    if (p == NULL) return -1;
    ref_pressure_grid(s, n, p);
    const double H2 = 2.0 * s->c / n; /* spacing of the even points */
    const int ne = n / 2;             /* number of intervals between even points */
    for (int m = 0; m <= s->N; m++) {
        double sum = 0.0;
        for (int j = 0; j <= ne; j++) {
            double w = (j == 0 || j == ne) ? 1.0 : (j % 2 ? 4.0 : 2.0);
            double x = j * H2;
            sum += w * p[2 * j] * cos(m * x / s->R);
        }
        pm[m] = 2.0 / (PI * s->R) * sum * H2 / 3.0;
    }
    free(p);
    return 0;
}

/* The coefficient of a_n'' in p_m follows from substituting U(xi; a'') into eq (10) and
 * projecting with (2/(pi R)) cos(m x/R): the a_0'' term carries x/2, the a_n'' term
 * (R/n) sin(n x/R), and the swapped outer integral Phi_m, all evaluated here directly. */
int ref_added_mass(const ref_shell *s, int n, double *S)
{
    if (n % 2) return -1;
    const int N = s->N;
    const double h = s->c / n, R = s->R;
    double *wih = malloc((size_t)(n + 1) * sizeof *wih);
    if (wih == NULL) return -1;
    for (int i = 0; i <= n; i++) {
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        wih[i] = w / ref_H(s, i * h);
    }
    for (int m = 0; m <= N; m++)
        for (int k = 0; k <= N; k++) {
            double sum = 0.0;
            for (int i = 0; i <= n; i++) {
                const double x = i * h;
                const double phi_m = m == 0 ? x : R / m * sin(m * x / R);
                const double g_k = k == 0 ? x / 2.0 : R / k * sin(k * x / R);
                sum += wih[i] * phi_m * g_k;
            }
            S[m * (N + 1) + k] = 2.0 / (PI * R) * sum * h / 3.0;
        }
    free(wih);
    return 0;
}
