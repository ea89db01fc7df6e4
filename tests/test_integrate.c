/* Whole impacts: integrator agreement, event times, the start, the
 * jet-volume invariant, the rigid problem, the 50-mode case and regimes. Runs in the release
 * build only (suite "integration"): the runs take seconds, not milliseconds. */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "states.h"

#define MAXS 4096

typedef struct series {
    int n;
    double t[MAXS], c[MAXS], centre[MAXS], strain[MAXS], a2[MAXS], jet[MAXS], volume;
    double com[MAXS], hold[MAXS], force[MAXS]; /* centre of mass (a_1 + b_1)/2, holding and pressure force */
} series;

static int record(void *ctx, double t, const double *y, hs_model *m)
{
    series *s = ctx;
    const hs_nondim *nd = hs_model_nondim(m);
    const hs_layout l = hs_model_layout(m);
    if (s->n >= MAXS) return 1;
    const hs_flow *f = hs_model_flow(m);
    s->t[s->n] = t;
    s->c[s->n] = f->c;
    s->jet[s->n] = f->h_j * f->c_dot;
    hs_model_holding_force(m, &s->hold[s->n]);
    hs_model_force(m, &s->force[s->n]);
    if (hs_model_options_get(m)->structure == HS_STRUCTURE_ELASTIC) {
        s->centre[s->n] = hs_centre_position(nd, &l, y);
        s->strain[s->n] = hs_strain_at(nd, &l, y, 0.0).inner;
        s->a2[s->n] = y[l.a + 2];
        s->com[s->n] = 0.5 * (y[l.a + 1] + y[l.b]);
    }
    /* -int_0^c f dx by a 200-point Gauss rule */
    double z[200], w[200], v = 0.0;
    hs_gauss_legendre(200, z, w);
    for (int q = 0; q < 200; q++) v -= 0.5 * f->c * w[q] * hs_model_shape(m, 0.5 * f->c * (1 + z[q]));
    s->volume = v;
    s->n++;
    return 0;
}

static hs_run_result run(const hs_params *p, hs_model_options mo, hs_run_options o, double dt, series *s, double *yout)
{
    hs_nondim nd;
    hs_params_nondim(p, &nd, NULL, 0);
    hs_model *m = NULL;
    hs_run_result r;
    memset(&r, 0, sizeof r);
    r.regime = HS_REGIME_FAILED;
    if (hs_model_alloc(&nd, &mo, &m, NULL, 0)) return r;
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    if (s) s->n = 0;
    if (y) hs_run(m, &o, dt, s ? record : NULL, s, y, &r);
    if (yout && y) memcpy(yout, y, hs_model_layout(m).size * sizeof *y);
    free(y);
    hs_model_free(m);
    return r;
}

/* max over the samples of |a - b| (absolute: the Richardson differences of the RK4 test) */
static double max_diff(const double *a, const double *b, int n)
{
    double e = 0.0;
    for (int i = 0; i < n; i++) e = fmax(e, fabs(a[i] - b[i]));
    return e;
}

static series s_ref, s_cmp, s_rk[4];

/* CVODE at its defaults (the default integrator is the exponential one): the tests below that
 * set a CVODE method, linear solver or tolerance, or measure CVODE, name it. */
static hs_run_options cvode_default(void)
{
    hs_run_options o = hs_run_options_default();
    o.integrator = HS_INTEGRATOR_CVODE;
    return o;
}

/* The fine-step RK4 reference of the integrator comparisons. */
static hs_run_options rk4_reference(void)
{
    hs_run_options rk = cvode_default();
    rk.integrator = HS_INTEGRATOR_RK4;
    rk.rk4_step = 1e-5;
    return rk;
}

/* RK4's stability limit: a step just beyond 2 sqrt(2)/omega_max is refused, one just inside
 * runs to the same bottom contact, and the automatic step is 1/omega_max (omega_max from the
 * closed form of mode N's membrane root, test `shell`) */
static void rk4_stability(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    const double w = hs_shell_max_frequency(&nd);
    hs_run_options o = cvode_default();
    o.integrator = HS_INTEGRATOR_RK4;
    o.rk4_step = 1.01 * HS_RK4_STABILITY_LIMIT / w;
    hs_model *m;
    hs_model_alloc(&nd, NULL, &m, NULL, 0);
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    hs_run_result r;
    const int s = hs_run(m, &o, 0.0, NULL, NULL, y, &r);
    ht_check(t, s == HS_EINVAL && strstr(r.message, "stability limit"), "RK4 beyond its stability limit is refused: %s",
             r.message);
    o.rk4_step = 0.0;
    hs_run(m, &o, 0.0, NULL, NULL, y, &r);
    ht_close(t, r.options.rk4_step, 1.0 / w, 1e-15, 0, "automatic RK4 step is 1/omega_max");
    ht_check(t, r.end.kind == HS_EVENT_BOTTOM && fabs(r.end.t - 1.424425942) < 2e-6,
             "automatic RK4 step: bottom contact at t = %.9g (1.424425942 at fine steps)", r.end.t);
    o.rk4_step = 0.99 * HS_RK4_STABILITY_LIMIT / w;
    hs_run(m, &o, 0.0, NULL, NULL, y, &r);
    ht_check(t, r.end.kind == HS_EVENT_BOTTOM && fabs(r.end.t - 1.424425942) < 1e-4,
             "RK4 at 0.99 of the limit is still stable: bottom contact at t = %.9g", r.end.t);
    free(y);
    hs_model_free(m);
}

/* CVODE (BDF dense, BDF KLU, Adams) against RK4 at a fine step, steel case */
static void cvode_against_rk4(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    const hs_model_options el = hs_model_options_default();
    const hs_run_options rk = rk4_reference();
    hs_run_result rr = run(&steel, el, rk, 0.01, &s_ref, NULL);
    ht_check(t, rr.end.kind == HS_EVENT_BOTTOM, "steel, RK4 1e-5: ends at bottom contact (%s, t = %.9g)",
             hs_event_name(rr.end.kind), rr.end.t);
    const struct {
        const char *name;
        hs_method me;
        hs_linear_solver ls;
    } cv[] = {{"BDF dense", HS_METHOD_BDF, HS_LINSOL_DENSE},
              {"BDF KLU", HS_METHOD_BDF, HS_LINSOL_KLU},
              {"Adams", HS_METHOD_ADAMS, HS_LINSOL_DENSE},
              {"Adams fixed point", HS_METHOD_ADAMS, HS_LINSOL_FIXED_POINT}};
    for (int i = 0; i < 4; i++) {
        hs_run_options o = cvode_default();
        o.method = cv[i].me;
        o.linear_solver = cv[i].ls;
        o.rtol = 1e-10;
        o.atol_displacement = 1e-13;
        o.atol_velocity = 1e-11;
        hs_run_result r = run(&steel, el, o, 0.01, &s_cmp, NULL);
        const int n = s_cmp.n < s_ref.n ? s_cmp.n : s_ref.n;
        ht_check(t, s_cmp.n == s_ref.n, "%s: same number of samples (%d, %d)", cv[i].name, s_cmp.n, s_ref.n);
        const int last = n - 1; /* the event samples differ in time; compare the grid */
        ht_check(t, ht_rel_max(s_cmp.c, s_ref.c, last) < 1e-5, "%s vs RK4: c(t) (rel %.2g)", cv[i].name,
                 ht_rel_max(s_cmp.c, s_ref.c, last));
        ht_check(t, ht_rel_max(s_cmp.centre, s_ref.centre, last) < 1e-5, "%s vs RK4: centre position (rel %.2g)",
                 cv[i].name, ht_rel_max(s_cmp.centre, s_ref.centre, last));
        ht_check(t, ht_rel_max(s_cmp.strain, s_ref.strain, last) < 1e-5, "%s vs RK4: inner strain at 0 (rel %.2g)",
                 cv[i].name, ht_rel_max(s_cmp.strain, s_ref.strain, last));
        ht_check(t, r.end.kind == rr.end.kind && fabs(r.end.t - rr.end.t) < 1e-6 * rr.end.t,
                 "%s vs RK4: event time %.10g vs %.10g (rel %.2g)", cv[i].name, r.end.t, rr.end.t,
                 fabs(r.end.t - rr.end.t) / rr.end.t);
        ht_check(t, r.stats.steps > 0 && r.stats.rhs_evals > 0 && r.stats.root_evals > 0 && r.stats.wall_seconds > 0,
                 "%s: statistics reported (%ld steps, %ld rhs, %ld jac, %ld setups, %ld g)", cv[i].name, r.stats.steps,
                 r.stats.rhs_evals, r.stats.jacobian_evals, r.stats.linear_setups, r.stats.root_evals);
    }
}

/* RK4 is fourth order. Richardson differences e(h) = max over the samples (t0, 0.005,
 * ..., 0.5) of |y_h - y_{h/2}|, steel case, h = 2e-4, 1e-4, 5e-5, 2.5e-5; the ratio
 * e(h)/e(h/2) is 16 for a fourth-order method. Why this window (docs/integration.md, "RK4
 * convergence"): with h >= 2e-4 the fastest membrane modes (omega about 3600 h'/V at 15
 * modes, h omega >= 0.7) are not yet in RK4's asymptotic range; the round-off floor (about
 * 4e-13 in c, 1e-13 in the centre position, 1e-14 in a_2) is reached at h = 5e-5 in c, so c
 * is only taken from the first pair; the inner strain at theta = 0 is dominated by the
 * membrane modes and settles only from h = 1e-4, so it is taken from the second; and single
 * sample times are not used, since the error oscillates in time and a sample near one of
 * its zeros gives any ratio (the origin of the earlier 7.7 / 1.8 at t = 0.3 alone). */
static void rk4_order(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    const hs_model_options el = hs_model_options_default();
    const double h[4] = {2e-4, 1e-4, 5e-5, 2.5e-5};
    hs_run_options o = rk4_reference();
    o.t_end = 0.5;
    for (int k = 0; k < 4; k++) {
        o.rk4_step = h[k];
        run(&steel, el, o, 0.005, &s_rk[k], NULL);
    }
    const int n = s_rk[0].n;
    int same = n == 101;
    for (int k = 1; k < 4; k++) same = same && s_rk[k].n == n;
    ht_check(t, same, "RK4 order: 101 samples in every run (%d)", n);
    double ec[3], ece[3], ea[3], es[3];
    for (int k = 0; k < 3; k++) {
        ec[k] = max_diff(s_rk[k].c, s_rk[k + 1].c, n);
        ece[k] = max_diff(s_rk[k].centre, s_rk[k + 1].centre, n);
        ea[k] = max_diff(s_rk[k].a2, s_rk[k + 1].a2, n);
        es[k] = max_diff(s_rk[k].strain, s_rk[k + 1].strain, n);
    }
    const struct {
        const char *what;
        double r;
    } q[] = {{"c, h = 2e-4 / 1e-4", ec[0] / ec[1]},
             {"centre position, h = 2e-4 / 1e-4", ece[0] / ece[1]},
             {"centre position, h = 1e-4 / 5e-5", ece[1] / ece[2]},
             {"a_2, h = 2e-4 / 1e-4", ea[0] / ea[1]},
             {"a_2, h = 1e-4 / 5e-5", ea[1] / ea[2]},
             {"inner strain at 0, h = 1e-4 / 5e-5", es[1] / es[2]}};
    for (size_t i = 0; i < sizeof q / sizeof q[0]; i++)
        ht_check(t, q[i].r > 12.0 && q[i].r < 20.0, "RK4 order: error ratio %.2f for %s (16 +- 25 %%)", q[i].r,
                 q[i].what);
}

/* the start: the default t0 = 1e-6 against 1e-8 changes the solution at t = 0.5 by < 1e-6 */
static void start_and_jet_volume(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    const hs_model_options el = hs_model_options_default();
    hs_run_options o = cvode_default();
    o.rtol = 1e-11;
    o.atol_displacement = 1e-14;
    o.atol_velocity = 1e-12;
    o.atol_contact = 1e-12;
    o.t_end = 0.5;
    o.t0 = 1e-8;
    run(&steel, el, o, 0.0, &s_ref, NULL);
    o.t0 = 0.0; /* the default, 1e-6 */
    run(&steel, el, o, 0.0, &s_cmp, NULL);
    const int a = s_ref.n - 1, b = s_cmp.n - 1;
    ht_check(t, fabs(s_ref.c[a] - s_cmp.c[b]) < 1e-6 * s_ref.c[a], "t0 x100: c(0.5) changes by %.2g (rel)",
             fabs(s_ref.c[a] - s_cmp.c[b]) / s_ref.c[a]);
    ht_check(t, fabs(s_ref.centre[a] - s_cmp.centre[b]) < 1e-6 * fabs(s_ref.centre[a]),
             "t0 x100: centre position changes by %.2g (rel)",
             fabs(s_ref.centre[a] - s_cmp.centre[b]) / fabs(s_ref.centre[a]));
    ht_check(t, fabs(s_ref.strain[a] - s_cmp.strain[b]) < 1e-6 * fabs(s_ref.strain[a]),
             "t0 x100: strain changes by %.2g (rel)", fabs(s_ref.strain[a] - s_cmp.strain[b]) / fabs(s_ref.strain[a]));

    /* the jet volume int_0^t h_j c' dt = -int_0^c f dx, Simpson over samples 0, 1e-3, ... */
    o.t0 = 0.0;
    o.t_end = 1.0;
    run(&steel, el, o, 1e-3, &s_ref, NULL);
    /* samples: t0, then k * 1e-3 for k = 1..1000 (the last at t_end); h_j c' -> 0 as t^1.5 */
    double sum = 0.0;
    const int K = 1000;
    ht_check(t, s_ref.n == K + 1, "jet volume: %d samples", s_ref.n);
    for (int k = 0; k <= K && k < s_ref.n; k++) {
        const double v = k == 0 ? 0.0 : s_ref.jet[k];
        sum += v * (k == 0 || k == K ? 1.0 : (k % 2 ? 4.0 : 2.0));
    }
    sum *= 1e-3 / 3.0;
    ht_close(t, sum, s_ref.volume, 1e-6, 0, "jet volume identity at t = 1 (docs/model.md)");
}

/* The rigid circle at unit speed */
static void rigid_circle(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    hs_model_options ro = hs_model_options_default();
    ro.structure = HS_STRUCTURE_RIGID;
    hs_run_options o = cvode_default();
    /* BDF: Adams (the default) stalls near 3e-10 against its own rtol 1e-12 run here, where
     * c ~ sqrt(t) makes the start stiff in a way the membrane modes do not */
    o.method = HS_METHOD_BDF;
    o.linear_solver = HS_LINSOL_DENSE;
    o.rtol = 1e-10;
    o.atol_contact = 1e-12;
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    o.t_end = 1e-3;
    run(&steel, ro, o, 1e-4, &s_ref, NULL);
    /* at t = 1e-4 (sample 1) c = sqrt(6 R t) (1 + O(t)) */
    const double c_as = sqrt(6 * nd.R * s_ref.t[1]);
    ht_check(t, fabs(s_ref.c[1] / c_as - 1) < 3e-4, "rigid: c = sqrt(6 R t) at t = 1e-4 (rel %.2g)",
             fabs(s_ref.c[1] / c_as - 1));
    o.t_end = 100.0;
    hs_run_result r = run(&steel, ro, o, 0.0, NULL, NULL);
    ht_check(t, r.regime == HS_REGIME_BOTTOM_CENTRE, "rigid: regime %s", hs_regime_name(r.regime));
    ht_close(t, r.end.t, 1.0 - o.contact_gap, 1e-9, 0, "rigid: bottom at t = 1 - gap");
    double ce[3];
    const double tols[3] = {1e-6, 1e-8, 1e-10};
    double cref;
    o.t_end = 0.5;
    o.rtol = 1e-12;
    run(&steel, ro, o, 0.0, &s_cmp, NULL);
    cref = s_cmp.c[s_cmp.n - 1];
    for (int i = 0; i < 3; i++) {
        o.rtol = tols[i];
        run(&steel, ro, o, 0.0, &s_cmp, NULL);
        ce[i] = fabs(s_cmp.c[s_cmp.n - 1] - cref) / cref;
    }
    ht_check(t, ce[1] < ce[0] && ce[2] < ce[1] && ce[2] < 1e-9, "rigid: c(0.5) converges in rtol (%.2g %.2g %.2g)",
             ce[0], ce[1], ce[2]);
    hs_run_options r4 = rk4_reference();
    r4.t_end = 0.5;
    r4.rk4_step = 1e-4;
    run(&steel, ro, r4, 0.0, &s_cmp, NULL);
    ht_check(t, fabs(s_cmp.c[s_cmp.n - 1] - cref) < 1e-9 * cref, "rigid: RK4 1e-4 agrees with CVODE (rel %.2g)",
             fabs(s_cmp.c[s_cmp.n - 1] - cref) / cref);
}

/* The imposed speed (the body-force reading, docs/model.md). The centre of mass, at height
 * (a_1 + b_1)/2, is at -t to round-off at every sample of the steel run with CVODE (a linear
 * multistep method keeps the linear invariant (a_1 + b_1)'' = 0 of the right-hand side exactly;
 * the exponential integrator, whose linear part is the free ring's, keeps it to its accuracy:
 * test `exponential`), and the holding force
 * is downward throughout. A shell 1e4 times denser (gamma 1e4 times smaller: the pressure can
 * no longer deform it) is held by the force on the rigid circle of the same size (its own code
 * path, f = circle - t), up to the O((c/R)^2) by which eq (17)'s modal descent
 * (f_t = -cos(x/R)) and p_1 (weight cos(x/R)) differ from the circle's f_t = -1 and p_0. */
static void imposed_speed(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    const hs_model_options el = hs_model_options_default();
    hs_model_options imp = el;
    imp.motion = HS_MOTION_CONSTANT_VELOCITY;
    hs_run_options o = cvode_default();
    hs_run_result r = run(&steel, imp, o, 0.01, &s_cmp, NULL);
    double dev = 0.0, minhold = HUGE_VAL;
    for (int i = 0; i < s_cmp.n; i++) {
        dev = fmax(dev, fabs(s_cmp.com[i] + s_cmp.t[i]) / fmax(1.0, s_cmp.t[i]));
        if (s_cmp.t[i] > 0.005) minhold = fmin(minhold, s_cmp.hold[i]);
    }
    ht_check(t, r.end.kind != HS_EVENT_FAILURE && s_cmp.n > 50, "steel, imposed speed: %s at t = %.6g, %d samples",
             hs_event_name(r.end.kind), r.end.t, s_cmp.n);
    ht_check(t, dev <= 1e-12, "imposed speed: centre of mass at -t to round-off (max deviation %.2g h')", dev);
    ht_check(t, minhold > 0.0, "imposed speed: the holding force points down throughout (min %.4g rho V^2 h')",
             minhold);
    hs_params heavy = steel;
    heavy.shell_density *= 1e4;
    o.t_end = 0.2;
    run(&heavy, imp, o, 0.05, &s_rk[0], NULL);
    hs_model_options ro = el;
    ro.structure = HS_STRUCTURE_RIGID;
    hs_run_options orr = cvode_default();
    orr.method = HS_METHOD_BDF;
    orr.linear_solver = HS_LINSOL_DENSE;
    orr.t_end = 0.2;
    run(&steel, ro, orr, 0.05, &s_ref, NULL);
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    for (int i = 1; i < s_ref.n && i < s_rk[0].n; i++) {
        const double th = s_ref.c[i] / nd.R, rel = fabs(s_rk[0].hold[i] / s_ref.force[i] - 1.0);
        ht_check(t, s_rk[0].t[i] == s_ref.t[i] && rel <= th * th,
                 "heavy shell, t = %.2f: holding force %.6g vs rigid circle's %.6g (rel %.2g <= (c/R)^2 = %.2g)",
                 s_ref.t[i], s_rk[0].hold[i], s_ref.force[i], rel, th * th);
    }
    /* the free shell under the same load slows down: its centre of mass lags -t */
    run(&steel, el, o, 0.01, &s_ref, NULL);
    ht_check(t, s_ref.com[s_ref.n - 1] > -s_ref.t[s_ref.n - 1] && s_ref.hold[s_ref.n - 1] == 0.0,
             "free: centre of mass at %.4g above -t = %.4g, no holding force", s_ref.com[s_ref.n - 1],
             -s_ref.t[s_ref.n - 1]);
}

/* The rigid circle is the same under either reading (its speed is kinematic), and its validity
 * limit is at c = R theta_max with theta = x/R, the event's angle too (run.h). */
static void rigid_either_reading(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    hs_model_options ro = hs_model_options_default(), rc = ro;
    ro.structure = rc.structure = HS_STRUCTURE_RIGID;
    rc.motion = HS_MOTION_CONSTANT_VELOCITY;
    hs_run_options o = cvode_default();
    o.method = HS_METHOD_BDF;
    o.linear_solver = HS_LINSOL_DENSE;
    hs_run_result a = run(&steel, ro, o, 0.0, NULL, NULL), b = run(&steel, rc, o, 0.0, NULL, NULL);
    ht_check(t, a.end.kind == b.end.kind && a.end.t == b.end.t && a.stats.rhs_evals == b.stats.rhs_evals,
             "rigid circle: the same run under both readings (%s at %.12g, %ld rhs)", hs_event_name(a.end.kind),
             a.end.t, a.stats.rhs_evals);
    o.max_contact_angle = 0.5;
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    a = run(&steel, ro, o, 0.0, NULL, NULL);
    ht_check(t,
             a.regime == HS_REGIME_VALIDITY_LIMIT && fabs(a.end.x - 0.5 * nd.R) <= 1e-9 * nd.R &&
                 fabs(a.end.theta - 0.5) <= 1e-9,
             "validity limit theta_max = 0.5 rad: ends at c = %.10g R, event theta %.10g rad", a.end.x / nd.R,
             a.end.theta);
}

/* Glass-fibre plastic, h0 2 mm, h' 10 mm, V 1.5 m/s: 50 modes completes in an event;
 * 35 and 50 modes agree on the end time to 1 % */
static void gfp_50_modes(ht *t)
{
    const hs_model_options el = hs_model_options_default();
    hs_run_options o = cvode_default();
    o.linear_solver = HS_LINSOL_KLU;
    o.rtol = 1e-6;
    o.atol_displacement = 1e-9;
    o.atol_velocity = 1e-8;
    o.atol_contact = 1e-8;
    const hs_params p50 = material_params("gfp", 2e-3, 0.01, 1.5, 50),
                    p35 = material_params("gfp", 2e-3, 0.01, 1.5, 35);
    hs_run_result r50 = run(&p50, el, o, 0.0, NULL, NULL);
    hs_run_result r35 = run(&p35, el, o, 0.0, NULL, NULL);
    ht_check(t, r50.end.kind != HS_EVENT_FAILURE && r50.end.kind != HS_EVENT_END_TIME,
             "gfp 50 modes ends in an event: %s at t = %.6g (%s), %ld steps, %.2f s", hs_event_name(r50.end.kind),
             r50.end.t, hs_regime_name(r50.regime), r50.stats.steps, r50.stats.wall_seconds);
    ht_check(t, fabs(r50.end.t - r35.end.t) < 0.01 * r50.end.t, "gfp 35 vs 50 modes: end time %.6g vs %.6g", r35.end.t,
             r50.end.t);
}

/* Regimes. Steel h0 5.1 mm, h' 25 mm reaches the bottom at the centre (Fig. 6). */
static void regime_steel(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    const hs_model_options el = hs_model_options_default();
    hs_run_result r = run(&steel, el, cvode_default(), 0.0, NULL, NULL);
    ht_check(t, r.regime == HS_REGIME_BOTTOM_CENTRE, "steel 5.1 mm: %s (paper: reaches the bottom)",
             hs_regime_name(r.regime));
    /* bottom-contact gap: the event time moves by about the gap change over the local
     * descent speed, nothing more */
    hs_run_options o = cvode_default();
    o.contact_gap = 1e-4;
    hs_run_result r2 = run(&steel, el, o, 0.0, NULL, NULL);
    ht_check(t, r2.regime == r.regime && fabs(r2.end.t - r.end.t) < 2e-3 * r.end.t,
             "contact gap 1e-3 -> 1e-4: bottom time %.7g -> %.7g", r.end.t, r2.end.t);
}

/* The section 7 cases where hydroshell and the paper agree (the table and the
 * cases that disagree are in docs/integration.md, "Regimes against the paper"; those are
 * not asserted here). CVODE BDF KLU, default tolerances. */
static void regimes_of_the_paper(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    const hs_model_options el = hs_model_options_default();
    hs_run_options o = cvode_default();
    o.linear_solver = HS_LINSOL_KLU;
    const double ms = 1e3 * 0.025 / 3.5;
    /* Fig. 6: the steel shells from 1.25 to 5.1 mm reach the bottom (1.25 mm: at 22.5 ms,
     * the wetting flux U_c/c never below 0.11 of its rigid value 1) */
    hs_params p = steel;
    p.thickness = 1.25e-3;
    hs_run_result r = run(&p, el, o, 0.0, NULL, NULL);
    ht_check(t, r.regime == HS_REGIME_BOTTOM_CENTRE, "steel 1.25 mm: %s at %.2f ms (paper: reaches the bottom)",
             hs_regime_name(r.regime), r.end.t * ms);
    /* Fig. 10: glass-fibre plastic 1 mm, h' 10 mm, V 3.5 m/s, 30 modes "does not enter the
     * water": the wetting stops at 24.0 ms (c' = 94 mm) with the lowest point never deeper
     * than 0.17 h'. The label no_entry rests on the entry_depth convention (docs/integration.md),
     * so this agrees with the paper only for entry_depth above 0.167 h'. */
    const hs_params g1 = material_params("gfp", 1e-3, 0.01, 3.5, 30);
    r = run(&g1, el, o, 0.0, NULL, NULL);
    ht_check(t, r.regime == HS_REGIME_NO_ENTRY && r.end.kind == HS_EVENT_REVERSAL && 1.0 - r.min_gap < 0.2,
             "gfp 1 mm, V 3.5: %s (%s) at %.2f ms, deepest penetration %.3f h' (paper: does not enter)",
             hs_regime_name(r.regime), hs_event_name(r.end.kind), r.end.t * 1e3 * 0.01 / 3.5, 1.0 - r.min_gap);
    /* "below 0.75 m/s ... reflected before reaching the bottom", for "relatively deep water"
     * (section 8; Fig. 11's caption gives h' 25 mm): gfp 2 mm, h' 25 mm, V 0.7 m/s, 20 modes
     * (35 modes: the same end to 2e-4) reverses at 149.6 ms after entering to 0.74 h'. Only the
     * label matches the paper: the features it describes (a late fast descent, the lowest point
     * rising, a local maximum at theta = 0) do not occur (docs/validation.md, Fig. 14); this
     * asserts the label, which an earlier note counted as agreement. */
    const hs_params g2 = material_params("gfp", 2e-3, 0.025, 0.7, 20);
    r = run(&g2, el, o, 0.0, NULL, NULL);
    ht_check(t, r.regime == HS_REGIME_REFLECTION && 1.0 - r.min_gap > o.entry_depth,
             "gfp 2 mm, h' 25 mm, V 0.7: %s at %.1f ms, deepest penetration %.3f h' (paper: reflection)",
             hs_regime_name(r.regime), r.end.t * 1e3 * 0.025 / 0.7, 1.0 - r.min_gap);
}

int main(void)
{
    ht t = {0, 0};
    rk4_stability(&t);
    cvode_against_rk4(&t);
    rk4_order(&t);
    start_and_jet_volume(&t);
    rigid_circle(&t);
    imposed_speed(&t);
    rigid_either_reading(&t);
    gfp_50_modes(&t);
    regime_steel(&t);
    regimes_of_the_paper(&t);
    return ht_finish(&t, "integrate");
}
