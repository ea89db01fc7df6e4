/* Whole runs under Wagner's deep-water flow against closed forms of Wagner's theory and against
 * each other: the rigid circle at constant speed (its exact contact law, the flat plate's centre
 * pressure and force, the parabola's law in the limit), the freely falling circle (momentum),
 * the elastic ring (CVODE against RK4, independence of the nominal depth h', convergence in the
 * number of modes). Runs in the release build only (suite "integration"). */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

#define MAXS 2048

typedef struct series {
    int n;
    double t[MAXS], c[MAXS], cdot[MAXS], p0[MAXS], force[MAXS], z[MAXS], zdot[MAXS], strain[MAXS];
} series;

static int record(void *ctx, double t, const double *y, hs_model *m)
{
    series *s = ctx;
    if (s->n >= MAXS) return 1;
    const hs_flow *f = hs_model_flow(m);
    const hs_layout l = hs_model_layout(m);
    const int i = s->n++;
    s->t[i] = t;
    s->c[i] = f->c;
    s->cdot[i] = f->c_dot;
    hs_model_pressure(m, 0.0, &s->p0[i]);
    hs_model_force(m, &s->force[i]);
    s->z[i] = hs_model_shape(m, 0.0);
    const hs_structure st = hs_model_options_get(m)->structure;
    s->zdot[i] = st == HS_STRUCTURE_RIGID_FREE ? y[l.da] : 0.0;
    s->strain[i] = st == HS_STRUCTURE_ELASTIC ? hs_strain_at(hs_model_nondim(m), &l, y, 0.0).inner : 0.0;
    return 0;
}

static hs_run_result run(const hs_params *p, hs_structure structure, hs_run_options o, double dt, series *s)
{
    hs_nondim nd;
    hs_params_nondim(p, &nd, NULL, 0);
    hs_model_options mo = hs_model_options_default();
    mo.structure = structure;
    mo.flow = HS_FLOW_WAGNER;
    hs_model *m = NULL;
    hs_run_result r = {.regime = HS_REGIME_FAILED};
    if (hs_model_alloc(&nd, &mo, &m, r.message, sizeof r.message)) return r;
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    s->n = 0;
    if (y) hs_run(m, &o, dt, record, s, y, &r);
    free(y);
    hs_model_free(m);
    return r;
}

/* CVODE (named: the default integrator may change) at tight tolerances. */
static hs_run_options tight(double t_end)
{
    hs_run_options o = hs_run_options_default();
    o.integrator = HS_INTEGRATOR_CVODE;
    o.rtol = 1e-11;
    o.atol_displacement = 1e-14;
    o.atol_velocity = 1e-12;
    o.atol_contact = 1e-12;
    o.t_end = t_end;
    return o;
}

/* E(k) by Gauss-Legendre on sqrt(1 - k^2 sin^2 u), smooth for k <= 0.96 */
static double ellipe(double k)
{
    double z[200], w[200], s = 0.0;
    hs_gauss_legendre(200, z, w);
    for (int q = 0; q < 200; q++) {
        const double u = 0.25 * HS_PI * (1.0 + z[q]);
        s += 0.25 * HS_PI * w[q] * sqrt(1.0 - k * k * sin(u) * sin(u));
    }
    return s;
}

static series sa, sb;

/* The rigid circle at unit speed: Wagner's condition int_0^c (R - sqrt(R^2 - x^2) - t) /
 * sqrt(c^2 - x^2) dx = 0 gives t(c) = R (1 - (2/pi) E(c/R)) exactly; on the flat plate
 * phi = -sqrt(c^2 - x^2), so p(0) = c' and the force is d/dt (pi c^2 / 2) = pi c c'. */
static void rigid_circle(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    const double R = nd.R;
    hs_run_result r = run(&steel, HS_STRUCTURE_RIGID, tight(1.5), 0.01, &sa);
    ht_check(t, r.end.kind == HS_EVENT_END_TIME && sa.n > 100, "rigid circle: runs to the end time (%s, %d samples)",
             hs_event_name(r.end.kind), sa.n);
    double et = 0.0, ep = 0.0, ef = 0.0;
    for (int i = 1; i < sa.n; i++) {
        const double tc = R * (1.0 - 2.0 / HS_PI * ellipe(sa.c[i] / R));
        et = fmax(et, fabs(sa.t[i] - tc) / sa.t[i]);
        ep = fmax(ep, fabs(sa.p0[i] / sa.cdot[i] - 1.0));
        ef = fmax(ef, fabs(sa.force[i] / (HS_PI * sa.c[i] * sa.cdot[i]) - 1.0));
    }
    ht_check(t, et < 1e-7, "rigid circle: t(c) = R (1 - (2/pi) E(c/R)), Wagner's exact law (rel %.2g)", et);
    ht_check(t, ep < 1e-12, "rigid circle: centre pressure p(0) = rho V c' of the flat plate (rel %.2g)", ep);
    ht_check(t, ef < 1e-12, "rigid circle: force = d/dt (rho pi c^2 V / 2) = pi c c' (rel %.2g)", ef);
    /* the parabola R' - sqrt(R'^2 - x^2) ~ x^2/(2R'): c -> 2 sqrt(R V t), force -> 2 pi rho R V^2,
     * with the circle's departures O(c^2/R^2), i.e. O(t): tenfold per decade of t */
    const double ts[3] = {1e-4, 1e-3, 1e-2};
    double ec[3], eF[3];
    for (int k = 0; k < 3; k++) {
        hs_run_result rk = run(&steel, HS_STRUCTURE_RIGID, tight(ts[k]), 0.0, &sb);
        (void)rk;
        const int i = sb.n - 1;
        ec[k] = sb.c[i] / (2.0 * sqrt(R * sb.t[i])) - 1.0;
        eF[k] = sb.force[i] / (2.0 * HS_PI * R) - 1.0;
    }
    ht_check(t, fabs(ec[0]) < 1e-4 && fabs(ec[0] / ec[1] - 0.1) < 0.01 && fabs(ec[1] / ec[2] - 0.1) < 0.02,
             "parabola limit: c / (2 sqrt(R V t)) - 1 = %.3g, %.3g, %.3g at t = 1e-4, 1e-3, 1e-2 (O(t))", ec[0], ec[1],
             ec[2]);
    ht_check(t, fabs(eF[0]) < 1e-3 && fabs(eF[0] / eF[1] - 0.1) < 0.01 && fabs(eF[1] / eF[2] - 0.1) < 0.02,
             "parabola limit: force / (2 pi rho R' V^2) - 1 = %.3g, %.3g, %.3g (O(t))", eF[0], eF[1], eF[2]);
}

/* The freely falling circle of mass m per unit length: the water's force is d/dt of the added
 * mass's momentum, so (m + rho pi c^2 / 2) V = m V0 at every instant (here: equal to its value
 * at the start t0, where c is already 2 sqrt(R t0)). */
static void free_fall(ht *t)
{
    hs_params p = hs_params_steel_default();
    p.thickness = 1e-3; /* a light shell, slowed a lot */
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    const double mass = 2.0 * HS_PI * nd.R / nd.gamma;
    hs_run_result r = run(&p, HS_STRUCTURE_RIGID_FREE, tight(1.5), 0.01, &sa);
    const double P0 = (mass + HS_PI * sa.c[0] * sa.c[0] / 2.0) * -sa.zdot[0];
    double e = 0.0;
    for (int i = 0; i < sa.n; i++) e = fmax(e, fabs((mass + HS_PI * sa.c[i] * sa.c[i] / 2.0) * -sa.zdot[i] / P0 - 1.0));
    ht_check(t, r.end.kind == HS_EVENT_END_TIME && -sa.zdot[sa.n - 1] < 0.5,
             "free fall: runs to the end time, slowed to %.3f V", -sa.zdot[sa.n - 1]);
    ht_check(t, e < 1e-8, "free fall: (m + rho pi c^2/2) V = m V0 (rel %.2g over %d samples)", e, sa.n);
}

/* The elastic steel ring (15 modes): CVODE against RK4 at a fine step. */
static void elastic(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    hs_run_options rk = hs_run_options_default();
    rk.integrator = HS_INTEGRATOR_RK4;
    rk.rk4_step = 1e-5;
    rk.t_end = 0.6;
    run(&steel, HS_STRUCTURE_ELASTIC, rk, 0.01, &sa);
    run(&steel, HS_STRUCTURE_ELASTIC, tight(0.6), 0.01, &sb);
    double ec = 0.0, es = 0.0, bs = 0.0;
    const int n = sa.n < sb.n ? sa.n : sb.n;
    for (int i = 0; i < n; i++) {
        ec = fmax(ec, fabs(sa.c[i] - sb.c[i]) / sb.c[i]);
        es = fmax(es, fabs(sa.strain[i] - sb.strain[i]));
        bs = fmax(bs, fabs(sb.strain[i]));
    }
    ht_check(t, sa.n == sb.n && sa.n == 61, "elastic: 61 samples from each integrator (%d, %d)", sa.n, sb.n);
    ht_check(t, ec < 1e-7, "elastic: CVODE against RK4, c(t) (rel %.2g)", ec);
    ht_check(t, es < 1e-6 * bs, "elastic: CVODE against RK4, inner strain at theta = 0 (rel %.2g)", es / bs);

    /* the exponential integrator on the same ring: its oscillators are built from the same
     * water-loaded mass, so it must agree to its own tolerance */
    hs_run_options ex = hs_run_options_default();
    ex.integrator = HS_INTEGRATOR_EXPONENTIAL;
    ex.rtol = 1e-10;
    ex.t_end = 0.6;
    hs_run_result re = run(&steel, HS_STRUCTURE_ELASTIC, ex, 0.01, &sa);
    ec = es = 0.0;
    for (int i = 0; i < n && i < sa.n; i++) {
        ec = fmax(ec, fabs(sa.c[i] - sb.c[i]) / sb.c[i]);
        es = fmax(es, fabs(sa.strain[i] - sb.strain[i]));
    }
    ht_check(t, re.end.kind == HS_EVENT_END_TIME && sa.n == sb.n && ec < 1e-7 && es < 1e-5 * bs,
             "elastic: exponential against CVODE, c(t) rel %.2g, inner strain rel %.2g (%d samples)", ec, es / bs,
             sa.n);

    /* the falling circle has no oscillators for it: refused by name, not run wrongly */
    hs_run_result rf = run(&steel, HS_STRUCTURE_RIGID_FREE, ex, 0.01, &sa);
    ht_check(t, rf.regime == HS_REGIME_FAILED && strstr(rf.message, "rigid_free") != NULL,
             "free fall: the exponential integrator refuses it (%s)", rf.message);
}

/* Wagner's flow has no depth: h' is only the unit of length, so runs at h' = 25 mm and at 100
 * and 300 mm (deeper than the shell's radius, 156 mm, which the thin layer refuses) that start at
 * the same instant (1 ns) give the same dimensional c(t) and strain at the same instants (samples
 * every 0.1 ms, to 3.05 ms). */
static void depth_free(ht *t)
{
    const double depths[] = {0.1, 0.3};
    for (size_t k = 0; k < sizeof depths / sizeof depths[0]; k++) {
        hs_params a = hs_params_steel_default(), b = a;
        b.depth = depths[k];
        hs_nondim na, nb;
        hs_params_nondim(&a, &na, NULL, 0);
        hs_params_nondim(&b, &nb, NULL, 0);
        hs_run_options oa = tight(3.05e-3 / na.time_scale), ob = tight(3.05e-3 / nb.time_scale);
        oa.t0 = 1e-9 / na.time_scale;
        ob.t0 = 1e-9 / nb.time_scale;
        run(&a, HS_STRUCTURE_ELASTIC, oa, 1e-4 / na.time_scale, &sa);
        run(&b, HS_STRUCTURE_ELASTIC, ob, 1e-4 / nb.time_scale, &sb);
        double ec = 0.0, es = 0.0, bs = 0.0, et = 0.0;
        const int n = sa.n < sb.n ? sa.n : sb.n;
        for (int i = 0; i < n; i++) {
            et = fmax(et, fabs(sa.t[i] * na.time_scale - sb.t[i] * nb.time_scale));
            ec = fmax(ec, fabs(sa.c[i] * na.length_scale - sb.c[i] * nb.length_scale) / (sb.c[i] * nb.length_scale));
            es = fmax(es, fabs(sa.strain[i] - sb.strain[i]));
            bs = fmax(bs, fabs(sb.strain[i]));
        }
        const double mm = depths[k] * 1e3;
        ht_check(t, sa.n == sb.n && sa.n == 32 && et < 1e-15, "depth %g mm: 32 samples at the same instants (%d, %d)",
                 mm, sa.n, sb.n);
        ht_check(t, ec < 1e-7, "depth: c in metres the same at h' 25 and %g mm (rel %.2g)", mm, ec);
        ht_check(t, es < 1e-6 * bs, "depth: inner strain the same at h' 25 and %g mm (rel %.2g)", mm, es / bs);
    }
    /* the thin layer keeps its bound, named on the depth */
    hs_params p = hs_params_steel_default();
    p.depth = 0.3;
    hs_model_options thin = hs_model_options_default(), deep = thin;
    deep.flow = HS_FLOW_WAGNER;
    const char *field = NULL;
    char msg[256] = "";
    ht_check(t,
             hs_flow_depth_check(&p, &thin, &field, msg, sizeof msg) == HS_EINVAL && field && !strcmp(field, "depth") &&
                 strstr(msg, "smaller than the radius"),
             "the thin layer refuses a depth beyond the radius, naming the depth: %s", msg);
    ht_check(t, hs_flow_depth_check(&p, &deep, NULL, NULL, 0) == HS_SUCCESS, "Wagner's flow takes it");
}

/* The peak inner strain at theta = 0 over the first 6 ms converges in the number of modes: each
 * refinement changes it less than the one before, the last by less than 1 % (45 to 80 modes
 * stay within 0.3 % of 30: docs/wagner.md). */
static void modes(ht *t)
{
    const int Ns[4] = {10, 15, 20, 30};
    double peak[4];
    for (int k = 0; k < 4; k++) {
        hs_params p = hs_params_steel_default();
        p.modes = Ns[k];
        hs_nondim nd;
        hs_params_nondim(&p, &nd, NULL, 0);
        hs_run_options o = hs_run_options_default();
        o.integrator = HS_INTEGRATOR_CVODE;
        o.t_end = 6e-3 / nd.time_scale;
        run(&p, HS_STRUCTURE_ELASTIC, o, 2e-6 / nd.time_scale, &sa);
        peak[k] = 0.0;
        for (int i = 0; i < sa.n; i++) peak[k] = fmax(peak[k], sa.strain[i]);
    }
    const double d1 = fabs(peak[1] - peak[0]), d2 = fabs(peak[2] - peak[1]), d3 = fabs(peak[3] - peak[2]);
    ht_check(t, d3 < d2 && d2 < d1 && d3 < 0.01 * peak[3],
             "modes: peak inner strain at 0 deg %.1f, %.1f, %.1f, %.1f microstrain at 10, 15, 20, 30 modes",
             peak[0] * 1e6, peak[1] * 1e6, peak[2] * 1e6, peak[3] * 1e6);
}

int main(void)
{
    ht t = {0, 0};
    rigid_circle(&t);
    free_fall(&t);
    elastic(&t);
    depth_free(&t);
    modes(&t);
    return ht_finish(&t, "wagner_runs");
}
