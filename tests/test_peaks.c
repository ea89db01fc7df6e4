/* A run's peaks (hs_run_result.peaks) against a second computation: the extremes of the
 * strains (hs_strain_at, evaluated by the observer at every sample) and of a_2 over samples of
 * the same run. The located extremes lie on the integrator's continuous extension, so a very
 * dense sampling approaches them from inside to its sampling error and a coarse one stays
 * inside; neither changes them. CVODE's, taken at its outputs, are the sampled ones. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

enum { NP = 4 };

typedef struct sampled {
    const hs_nondim *nd;
    hs_layout l;
    const double *theta;
    double inner_max[NP], inner_min[NP], outer_max[NP], outer_min[NP], a2, margin;
    long n;
} sampled;

static int observe(void *ctx, double t, const double *y, hs_model *m)
{
    (void)t;
    sampled *s = ctx;
    for (int i = 0; i < NP; i++) {
        const hs_strain e = hs_strain_at(s->nd, &s->l, y, s->theta[i]);
        s->inner_max[i] = fmax(s->inner_max[i], e.inner);
        s->inner_min[i] = fmin(s->inner_min[i], e.inner);
        s->outer_max[i] = fmax(s->outer_max[i], e.outer);
        s->outer_min[i] = fmin(s->outer_min[i], e.outer);
    }
    s->a2 = fmax(s->a2, fabs(y[s->l.a + 2]));
    const hs_flow *f = hs_model_flow(m);
    s->margin = fmin(s->margin, f->c * f->c_dot / (3.0 * s->nd->R));
    s->n++;
    return 0;
}

/* One run of the steel shell with samples every dt (0: none); the sampled extremes into *s. */
static int run(hs_model *m, const hs_nondim *nd, hs_integrator integ, const double *theta, double dt, sampled *s,
               hs_run_result *res)
{
    *s = (sampled){.nd = nd, .l = hs_model_layout(m), .theta = theta, .a2 = 0.0, .margin = HUGE_VAL};
    for (int i = 0; i < NP; i++)
        s->inner_max[i] = s->outer_max[i] = -HUGE_VAL, s->inner_min[i] = s->outer_min[i] = HUGE_VAL;
    hs_run_options o = hs_run_options_default();
    o.integrator = integ;
    o.probe_angles = theta;
    o.n_probe_angles = NP;
    double *y = malloc(s->l.size * sizeof *y);
    if (y == NULL) return 2;
    const int st = hs_run(m, &o, dt, dt > 0.0 ? observe : NULL, s, y, res);
    free(y);
    return st;
}

/* got against the sampled extreme want: on the far side of it (sense +1: a largest, -1: a
 * smallest) by at most slack times the peak's size. */
static void beyond(ht *t, double got, double want, int sense, double slack, double size, const char *what)
{
    const double d = sense * (got - want);
    ht_check(t, d >= -1e-15 * size && d <= slack * size, "%s: %.12g against sampled %.12g (%.2g of the peak)", what,
             got, want, d / size);
}

int main(void)
{
    ht t = {0, 0};
    hs_params p = hs_params_steel_default();
    p.modes = 15;
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 2;
    const double deg = 3.14159265358979323846 / 180.0;
    const double theta[NP] = {0.0, 10 * deg, 20 * deg, 30 * deg};
    sampled none, fine, coarse;
    hs_run_result r0, rf, rc;
    if (run(m, &nd, HS_INTEGRATOR_EXPONENTIAL, theta, 0.0, &none, &r0)) return 2;
    ht_check(&t, r0.regime == HS_REGIME_BOTTOM_CENTRE, "the steel run ends at the bottom (%s)",
             hs_regime_name(r0.regime));
    ht_check(&t, r0.peaks.located == 1 && r0.peaks.n_probes == NP, "exponential: strains located, %zu probes",
             r0.peaks.n_probes);
    const double T_run = r0.end.t - r0.options.t0;
    /* the fine samples 2e-5 of the run apart, the coarse ones 1 ms */
    if (run(m, &nd, HS_INTEGRATOR_EXPONENTIAL, theta, 2e-5 * T_run, &fine, &rf)) return 2;
    if (run(m, &nd, HS_INTEGRATOR_EXPONENTIAL, theta, 1e-3 / nd.time_scale, &coarse, &rc)) return 2;
    ht_check(&t, fine.n > 40000 && coarse.n > 5 && coarse.n < 20, "samples: %ld fine, %ld coarse", fine.n, coarse.n);
    /* the samples change nothing: the same peaks bit for bit */
    int same = 1;
    for (int i = 0; i < NP; i++)
        same &= r0.peaks.inner_max[i].value == rf.peaks.inner_max[i].value &&
                r0.peaks.inner_max[i].value == rc.peaks.inner_max[i].value &&
                r0.peaks.outer_min[i].value == rf.peaks.outer_min[i].value &&
                r0.peaks.outer_min[i].value == rc.peaks.outer_min[i].value &&
                r0.peaks.inner_max[i].t == rc.peaks.inner_max[i].t;
    same &= r0.peaks.ovalisation.value == rc.peaks.ovalisation.value && r0.peaks.margin.value == rf.peaks.margin.value;
    ht_check(&t, same, "the peaks do not depend on the sample interval (none, 2e-5 of the run, 1 ms)");
    /* dense sampling misses a smooth extremum by e'' dt^2 / 8: here below 1e-6 of it */
    const hs_run_peaks *k = &r0.peaks;
    for (int i = 0; i < NP; i++) {
        char w[64];
        const double size = fmax(fabs(k->inner_max[i].value), fabs(k->inner_min[i].value));
        const double so = fmax(fabs(k->outer_max[i].value), fabs(k->outer_min[i].value));
        snprintf(w, sizeof w, "probe %d inner max, fine", i);
        beyond(&t, k->inner_max[i].value, fine.inner_max[i], 1, 1e-6, size, w);
        snprintf(w, sizeof w, "probe %d inner min, fine", i);
        beyond(&t, k->inner_min[i].value, fine.inner_min[i], -1, 1e-6, size, w);
        snprintf(w, sizeof w, "probe %d outer max, fine", i);
        beyond(&t, k->outer_max[i].value, fine.outer_max[i], 1, 1e-6, so, w);
        snprintf(w, sizeof w, "probe %d outer min, fine", i);
        beyond(&t, k->outer_min[i].value, fine.outer_min[i], -1, 1e-6, so, w);
        snprintf(w, sizeof w, "probe %d inner max, coarse", i);
        beyond(&t, k->inner_max[i].value, coarse.inner_max[i], 1, 1.0, size, w);
        snprintf(w, sizeof w, "probe %d outer min, coarse", i);
        beyond(&t, k->outer_min[i].value, coarse.outer_min[i], -1, 1.0, so, w);
    }
    /* the located peak's time: the strain there is the peak (the fine samples bracket it) */
    ht_check(&t, k->inner_max[0].t > r0.options.t0 && k->inner_max[0].t < r0.end.t,
             "inner max at theta = 0 inside the run (t = %.6g)", k->inner_max[0].t);
    beyond(&t, k->ovalisation.value, fine.a2, 1, 1e-6, k->ovalisation.value, "largest |a_2|, fine");
    /* the margin is taken at the step ends and the end, not located: within the steps' spacing */
    ht_close(&t, k->margin.value, fine.margin, 1e-4, 0, "wetting margin against the fine samples");
    ht_check(&t, isfinite(k->force.value) && k->force.value > 0 && isfinite(k->centre_pressure.value),
             "force and centre pressure tracked (%.6g, %.6g)", k->force.value, k->centre_pressure.value);

    /* RK4: located on its Hermite interpolant */
    sampled rk;
    hs_run_result rr;
    if (run(m, &nd, HS_INTEGRATOR_RK4, theta, 1e-3 / nd.time_scale, &rk, &rr)) return 2;
    ht_check(&t, rr.peaks.located == 1, "RK4: strains located");
    ht_close(&t, rr.peaks.inner_max[0].value, k->inner_max[0].value, 1e-4, 0,
             "RK4's inner max against the exponential's");
    beyond(&t, rr.peaks.inner_max[0].value, rk.inner_max[0], 1, 1.0, k->inner_max[0].value, "RK4 inner max, coarse");

    /* CVODE: its peaks are those of its outputs, i.e. the samples the observer saw (to the
     * rounding of the strains as one linear form) */
    sampled cv;
    hs_run_result rv;
    if (run(m, &nd, HS_INTEGRATOR_CVODE, theta, 1e-3 / nd.time_scale, &cv, &rv)) return 2;
    ht_check(&t, rv.peaks.located == 0, "CVODE: strains at its outputs");
    ht_close(&t, rv.peaks.inner_max[0].value, cv.inner_max[0], 1e-12, 0, "CVODE's inner max is the sampled one");
    ht_close(&t, rv.peaks.outer_min[2].value, cv.outer_min[2], 1e-12, 0, "CVODE's outer min is the sampled one");

    hs_model_free(m);
    return ht_finish(&t, "peaks");
}
