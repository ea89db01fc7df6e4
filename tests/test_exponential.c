/* The exponential integrator on whole runs: exact free vibration with the water switched off,
 * fourth order by Richardson differences, the reference cases against CVODE at rtol 1e-11,
 * events, samples, the rigid circle and the imposed motion. Runs in the release build only
 * (suite "integration"). */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "hydroshell/study.h"
#include "states.h"

#define MAXS 8192

typedef struct series {
    int n;
    double t[MAXS], c[MAXS], centre[MAXS], com[MAXS]; /* com: the centre of mass, (a_1 + b_1)/2 */
    double peak; /* max over samples and the probes 0, 10, 20, 30 deg of the inner strain */
} series;

static int record(void *ctx, double t, const double *y, hs_model *m)
{
    series *s = ctx;
    const hs_nondim *nd = hs_model_nondim(m);
    const hs_layout l = hs_model_layout(m);
    if (s->n >= MAXS) return 1;
    s->t[s->n] = t;
    s->c[s->n] = y[l.c];
    if (hs_model_options_get(m)->structure == HS_STRUCTURE_ELASTIC) {
        s->centre[s->n] = hs_centre_position(nd, &l, y);
        s->com[s->n] = 0.5 * (y[l.a + 1] + y[l.b]);
        for (int k = 0; k < 4; k++) {
            const double e = hs_strain_at(nd, &l, y, k * 10.0 * HS_PI / 180.0).inner;
            if (e > s->peak) s->peak = e;
        }
    }
    s->n++;
    return 0;
}

typedef struct outcome {
    hs_run_result r;
    double y_end[512];
} outcome;

/* One run; nd_edit may change the nondimensional parameters (the water switched off). */
static outcome run(const hs_params *p, double gamma_scale, hs_model_options mo, hs_run_options o, double dt, series *s)
{
    outcome out;
    memset(&out, 0, sizeof out);
    out.r.regime = HS_REGIME_FAILED;
    out.r.end.kind = HS_EVENT_FAILURE;
    hs_nondim nd;
    hs_params_nondim(p, &nd, NULL, 0);
    nd.gamma *= gamma_scale;
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, &mo, &m, NULL, 0)) return out;
    if (s) {
        s->n = 0;
        s->peak = -(double)INFINITY;
    }
    hs_run(m, &o, dt, s ? record : NULL, s, out.y_end, &out.r);
    hs_model_free(m);
    return out;
}

static hs_run_options expo(void)
{
    hs_run_options o = hs_run_options_default();
    o.integrator = HS_INTEGRATOR_EXPONENTIAL;
    return o;
}

static hs_run_options cvode_tight(void)
{
    hs_run_options o = hs_run_options_default();
    o.integrator = HS_INTEGRATOR_CVODE;
    o.method = HS_METHOD_ADAMS;
    o.rtol = 1e-11;
    o.atol_displacement = o.atol_velocity = o.atol_contact = 1e-14;
    o.max_steps = 10000000;
    return o;
}

/* The ring in vacuo from (q0, v0) at t0: every mode n >= 1 its own 2x2 oscillator with the
 * closed-form modes of shell.c, mode 0 the breathing mode at omega^2 = alpha, the rigid mode
 * (n = 1, lambda = 0) moving at constant speed. */
static void free_vibration(const hs_nondim *nd, const hs_layout *l, const double *y0, double dt, double *y)
{
    memcpy(y, y0, l->size * sizeof *y);
    const double w0 = sqrt(hs_shell_stiffness(nd, 0).k_aa);
    y[l->a] = y0[l->a] * cos(w0 * dt) + y0[l->da] / w0 * sin(w0 * dt);
    y[l->da] = -y0[l->a] * w0 * sin(w0 * dt) + y0[l->da] * cos(w0 * dt);
    for (int n = 1; n <= nd->modes; n++) {
        double lam[2], v[2][2];
        hs_shell_mode(nd, n, lam, v);
        const size_t ia = l->a + (size_t)n, ib = l->b + (size_t)n - 1, iva = l->da + (size_t)n,
                     ivb = l->db + (size_t)n - 1;
        double q[2] = {0, 0}, u[2] = {0, 0};
        for (int i = 0; i < 2; i++) {
            const double c = v[i][0] * y0[ia] + v[i][1] * y0[ib], d = v[i][0] * y0[iva] + v[i][1] * y0[ivb];
            const double w = sqrt(fmax(lam[i], 0.0));
            const double ct = w > 0 ? c * cos(w * dt) + d / w * sin(w * dt) : c + d * dt;
            const double dtt = w > 0 ? -c * w * sin(w * dt) + d * cos(w * dt) : d;
            for (int j = 0; j < 2; j++) {
                q[j] += ct * v[i][j];
                u[j] += dtt * v[i][j];
            }
        }
        y[ia] = q[0];
        y[ib] = q[1];
        y[iva] = u[0];
        y[ivb] = u[1];
    }
}

static void test_exactness(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    nd.gamma *= 1e-300;
    hs_model *m = NULL;
    hs_model_alloc(&nd, NULL, &m, NULL, 0);
    const hs_layout l = hs_model_layout(m);
    double y0[512], want[512];
    const double t0 = 1e-3, t_end = 0.6;
    /* the rigid descent plus a vibration of every mode, small enough to keep the flow regular */
    hs_model_rigid_start(m, t0, y0);
    y0[l.a] = 1e-4;
    for (int n = 1; n <= nd.modes; n++) {
        y0[l.a + n] += 1e-4 / (n * n);
        y0[l.b + n - 1] += 1e-4 / (n * n * n);
        y0[l.da + n] += 1e-3 / (n * n);
    }
    hs_model_free(m);
    free_vibration(&nd, &l, y0, t_end - t0, want);
    const double wmax = hs_shell_max_frequency(&nd);
    const double steps[2] = {100.0 / wmax, 0.0}; /* h omega_max = 100, and adaptive */
    for (int k = 0; k < 2; k++) {
        hs_run_options o = expo();
        o.t0 = t0;
        o.t_end = t_end;
        o.y0 = y0;
        o.rk4_step = steps[k];
        outcome r = run(&steel, 1e-300, hs_model_options_default(), o, 0.0, NULL);
        double eq = 0.0, ev = 0.0, sq = 0.0, sv = 0.0;
        for (size_t i = l.a; i < l.da; i++) {
            eq = fmax(eq, fabs(r.y_end[i] - want[i]));
            sq = fmax(sq, fabs(want[i]));
        }
        for (size_t i = l.da; i < l.c; i++) {
            ev = fmax(ev, fabs(r.y_end[i] - want[i]));
            sv = fmax(sv, fabs(want[i]));
        }
        const double hw = steps[k] > 0 ? steps[k] * wmax : wmax * (t_end - t0) / (double)r.r.stats.steps;
        ht_check(t, r.r.end.kind == HS_EVENT_END_TIME && eq < 1e-12 * sq && ev < 1e-12 * sv,
                 "water off, %s (h omega_max %s %.0f, %ld steps): the analytic free vibration at t = %g to %.1e "
                 "(displacements) and %.1e (velocities) of their largest",
                 k ? "adaptive" : "fixed step", k ? "on average" : "=", hw, r.r.stats.steps, t_end, eq / sq, ev / sv);
    }
}

/* Fourth order: steel, fixed steps H = 2.5e-3 .. 1.5625e-4 over the whole run, the basis
 * rebuilt at every step so that the splitting does not change with H (with the drift rule the
 * refreshes fall at different times for different H, which scatters the error constant); the
 * Richardson differences e(H) = |X_H - X_{H/2}| fall 16x per halving. */
static void test_order(ht *t, hs_expo_scheme scheme)
{
    const hs_params steel = hs_params_steel_default();
    static series s[5];
    const double H[5] = {2.5e-3, 1.25e-3, 6.25e-4, 3.125e-4, 1.5625e-4};
    double te[5];
    const char *name = hs_expo_scheme_name(scheme);
    for (int k = 0; k < 5; k++) {
        hs_run_options o = expo();
        o.expo_scheme = scheme;
        o.rk4_step = H[k];
        o.basis_every = 1;
        outcome r = run(&steel, 1.0, hs_model_options_default(), o, 0.01, &s[k]);
        te[k] = r.r.end.t;
    }
    int same = 1;
    for (int k = 1; k < 5; k++) same = same && s[k].n == s[0].n;
    ht_check(t, same, "%s order: the same %d samples in every run", name, s[0].n);
    for (int k = 0; k < 3; k++) {
        double ec[2] = {0, 0}, ecen[2] = {0, 0};
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < s[0].n - 1; i++) { /* the last sample is the event */
                ec[j] = fmax(ec[j], fabs(s[k + j].c[i] - s[k + j + 1].c[i]));
                ecen[j] = fmax(ecen[j], fabs(s[k + j].centre[i] - s[k + j + 1].centre[i]));
            }
        const double rt = fabs(te[k] - te[k + 1]) / fabs(te[k + 1] - te[k + 2]);
        const double rc = ec[0] / ec[1], rcen = ecen[0] / ecen[1];
        printf("%s order H = %g: e(t_e) = %.2e, e(c) = %.2e, e(centre) = %.2e\n", name, H[k], fabs(te[k] - te[k + 1]),
               ec[0], ecen[0]);
        /* from 2.5e-3 the steps are not yet asymptotic (end time 11.8 to 12.4, centre position 15
         * to 21 for the three schemes); c converges faster than h^4 here (ratios 20 to 38), so
         * it is held to "at least fourth order" */
        if (k == 0)
            ht_check(t, rc > 12 && rcen > 12 && rt > 11,
                     "%s order: Richardson ratios %.1f (c), %.1f (centre position), %.1f (end time) from H = %g: "
                     "at least fourth order (>= 12, end time >= 11), not yet asymptotic",
                     name, rc, rcen, rt, H[k]);
        else
            ht_check(
                t, rt > 12 && rt < 20 && rc > 12 && rcen > 12 && rcen < 20,
                "%s order: Richardson ratios %.1f (end time), %.1f (centre position) (16 +- 25 %%), %.1f (c, >= 12) "
                "from H = %g",
                name, rt, rcen, rc, H[k]);
    }
}

/* The reference cases against CVODE at rtol 1e-11: end event, end time, peak inner strain
 * within T1 (1e-5 and 1e-3 relative) at the exponential integrator's defaults. */
static void test_against_cvode(ht *t, const char *name, const hs_params *p, double ds)
{
    static series sr, se;
    outcome ref = run(p, 1.0, hs_model_options_default(), cvode_tight(), ds, &sr);
    outcome e = run(p, 1.0, hs_model_options_default(), expo(), ds, &se);
    const double dte = fabs(e.r.end.t - ref.r.end.t) / ref.r.end.t, dpk = fabs(se.peak - sr.peak) / sr.peak;
    ht_check(t, e.r.end.kind == ref.r.end.kind && e.r.regime == ref.r.regime, "%s: %s (%s) as CVODE rtol 1e-11", name,
             hs_event_name(e.r.end.kind), hs_regime_name(e.r.regime));
    ht_check(t, dte < 1e-5 && dpk < 1e-3,
             "%s: end time %.10g vs %.10g (rel %.1e), peak inner strain %.6e vs %.6e (rel %.1e): within T1; "
             "%ld steps, %ld rhs, %ld basis refreshes, %.3f s (CVODE %ld rhs, %.3f s)",
             name, e.r.end.t, ref.r.end.t, dte, se.peak, sr.peak, dpk, e.r.stats.steps, e.r.stats.rhs_evals,
             e.r.stats.basis_refreshes, e.r.stats.wall_seconds, ref.r.stats.rhs_evals, ref.r.stats.wall_seconds);
    ht_check(t, e.r.stats.basis_refreshes > 0, "%s: basis refreshes reported (%ld)", name, e.r.stats.basis_refreshes);
}

/* Samples come from the continuous extension: they change neither the steps nor the rhs count,
 * and the end is the same to the last bit. The event's own location: the terminal event
 * function is zero there to 1e-10 of the run's time. */
static void test_samples_and_events(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    static series s;
    outcome a = run(&steel, 1.0, hs_model_options_default(), expo(), 0.0, NULL);
    outcome b = run(&steel, 1.0, hs_model_options_default(), expo(), 1e-3, &s);
    ht_check(t,
             a.r.stats.rhs_evals == b.r.stats.rhs_evals && a.r.stats.steps == b.r.stats.steps && a.r.end.t == b.r.end.t,
             "samples every 1e-3 (%d) cost no steps and no rhs: %ld steps, %ld rhs with and without", s.n,
             b.r.stats.steps, b.r.stats.rhs_evals);
    hs_nondim nd;
    hs_params_nondim(&steel, &nd, NULL, 0);
    hs_model *m = NULL;
    hs_model_alloc(&nd, NULL, &m, NULL, 0);
    hs_run_options o = a.r.options;
    double g[HS_NROOTS];
    const double dt = 1e-10 * a.r.end.t;
    hs_event_functions(m, &o, a.r.end.t, a.y_end, g);
    /* the gap closes at the descent speed, below 2 V (units of h'/V) */
    ht_check(t, a.r.end.kind == HS_EVENT_BOTTOM && g[HS_ROOT_BOTTOM] <= 0.0 && g[HS_ROOT_BOTTOM] > -2.0 * dt,
             "steel: bottom contact located to 1e-10 t_e: gap - contact_gap = %.2e at the event (>= -2 V x %.1e)",
             g[HS_ROOT_BOTTOM], dt);
    hs_model_free(m);
}

static void test_rigid_and_imposed(ht *t)
{
    const hs_params steel = hs_params_steel_default();
    /* the rigid circle: no modes, the stepper is RK4 with step control on c^2 */
    hs_model_options ro = hs_model_options_default();
    ro.structure = HS_STRUCTURE_RIGID;
    hs_run_options c = hs_run_options_default();
    c.integrator = HS_INTEGRATOR_CVODE;
    c.method = HS_METHOD_BDF;
    c.rtol = 1e-12;
    c.atol_contact = 1e-14;
    c.t_end = 0.5;
    outcome ref = run(&steel, 1.0, ro, c, 0.0, NULL);
    hs_run_options e = expo();
    e.t_end = 0.5;
    outcome r = run(&steel, 1.0, ro, e, 0.0, NULL);
    ht_check(t,
             r.r.end.kind == HS_EVENT_END_TIME && fabs(r.y_end[0] - ref.y_end[0]) < 1e-8 * ref.y_end[0] &&
                 r.r.stats.basis_refreshes == 0,
             "rigid circle: c(0.5) = %.12g vs CVODE BDF rtol 1e-12 %.12g (rel %.1e), %ld steps, no basis", r.y_end[0],
             ref.y_end[0], fabs(r.y_end[0] - ref.y_end[0]) / ref.y_end[0], r.r.stats.steps);
    c.t_end = e.t_end = 100.0;
    ref = run(&steel, 1.0, ro, c, 0.0, NULL);
    r = run(&steel, 1.0, ro, e, 0.0, NULL);
    ht_check(t, r.r.regime == ref.r.regime && fabs(r.r.end.t - ref.r.end.t) < 1e-9,
             "rigid circle: %s at t = %.12g (CVODE %.12g)", hs_regime_name(r.r.regime), r.r.end.t, ref.r.end.t);
    /* the imposed descent: the constraint is not in the oscillator, so it is part of N */
    hs_model_options im = hs_model_options_default();
    im.motion = HS_MOTION_CONSTANT_VELOCITY;
    static series sr, se;
    ref = run(&steel, 1.0, im, cvode_tight(), 1e-3, &sr);
    r = run(&steel, 1.0, im, expo(), 1e-3, &se);
    double dev = 0.0;
    for (int i = 0; i < se.n; i++) dev = fmax(dev, fabs(se.com[i] + se.t[i]));
    /* the free ring's oscillator does not keep (a_1 + b_1)'' = 0 as the right-hand side does, so
     * the centre of mass is held to the integration's accuracy (its automatic rtol and atol, some 2000
     * steps), not to round-off as with CVODE (test `integrate`) */
    ht_check(t, dev < 1e-8, "imposed descent: the centre of mass at -t to %.1e h' at the samples", dev);
    ht_check(t,
             r.r.end.kind == ref.r.end.kind && fabs(r.r.end.t - ref.r.end.t) < 1e-5 * ref.r.end.t &&
                 fabs(se.peak - sr.peak) < 1e-3 * fabs(sr.peak),
             "imposed descent, steel: %s at %.10g vs CVODE rtol 1e-11 %.10g (rel %.1e), peak strain rel %.1e; "
             "%ld steps, %ld rhs",
             hs_event_name(r.r.end.kind), r.r.end.t, ref.r.end.t, fabs(r.r.end.t - ref.r.end.t) / ref.r.end.t,
             fabs(se.peak - sr.peak) / fabs(sr.peak), r.r.stats.steps, r.r.stats.rhs_evals);
}

/* Every run of a paper study: the exponential integrator ends in the same regime and with the
 * same end event as CVODE, each at the study's own settings. (All ten studies, against a tight
 * reference too, with times and strains: benchmarks/bench_paper.) */
static void test_study(ht *t, const char *dir, const char *file)
{
    char path[1024], msg[1024];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    hs_study *st = NULL;
    if (hs_study_load(path, &st, msg, sizeof msg)) {
        ht_check(t, 0, "%s: %s", file, msg);
        return;
    }
    int same = 0;
    char differ[512] = "";
    double wall[2] = {0, 0};
    for (size_t i = 0; i < st->n; i++) {
        const hs_case *c = &st->cases[i];
        hs_run_result r[2];
        for (int k = 0; k < 2; k++) {
            hs_nondim nd;
            hs_run_options ro;
            double dt, snaps[HS_SNAPSHOTS_MAX];
            hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, msg, sizeof msg);
            ro.snapshot_times = NULL;
            ro.n_snapshot_times = 0;
            ro.integrator = k ? HS_INTEGRATOR_EXPONENTIAL : HS_INTEGRATOR_CVODE;
            hs_model *m = NULL;
            memset(&r[k], 0, sizeof r[k]);
            if (hs_model_alloc(&nd, &c->model, &m, NULL, 0) == 0) {
                double y[512];
                hs_run(m, &ro, 0.0, NULL, NULL, y, &r[k]);
            }
            hs_model_free(m);
            wall[k] += r[k].stats.wall_seconds;
        }
        if (r[0].regime == r[1].regime && r[0].end.kind == r[1].end.kind && r[0].regime != HS_REGIME_FAILED)
            same++;
        else
            snprintf(differ + strlen(differ), sizeof differ - strlen(differ), " %s (%s vs %s)", c->name,
                     hs_regime_name(r[1].regime), hs_regime_name(r[0].regime));
    }
    ht_check(t, same == (int)st->n, "%s: %d of %zu runs in CVODE's regime with its end event%s (%.1f s, CVODE %.1f s)",
             file, same, st->n, differ, wall[1], wall[0]);
    hs_study_free(st);
}

int main(int argc, char **argv)
{
    ht t = {0, 0};
    test_exactness(&t);
    for (int k = 0; k < HS_EXPO_SCHEME_COUNT; k++) test_order(&t, (hs_expo_scheme)k);
    test_samples_and_events(&t);
    test_rigid_and_imposed(&t);
    const hs_params steel = hs_params_steel_default();
    test_against_cvode(&t, "steel 5.1 mm, 15 modes", &steel, 1e-3);
    const hs_params g50 = material_params("gfp", 2e-3, 0.01, 1.5, 50);
    test_against_cvode(&t, "gfp 2 mm, h' 10 mm, V 1.5 m/s, 50 modes", &g50, 2e-3);
    if (argc > 1) {
        /* the steel studies, the rigid circle and the paper's no-entry case: 27 of the 83 runs,
         * about 15 s of CVODE (all 83: bench_paper, RESULTS.md) */
        const char *studies[] = {"steel_threshold.cfg", "steel_thickness.cfg", "steel_depths.cfg", "rigid.cfg",
                                 "gfp_fig10.cfg"};
        for (size_t i = 0; i < sizeof studies / sizeof studies[0]; i++) test_study(&t, argv[1], studies[i]);
    }
    return ht_finish(&t, "exponential");
}
