/* Work-precision of whole runs: the steel case (hs_params_steel_default: h0 5.1 mm, h' 25 mm,
 * V 3.5 m/s, 15 modes) and the glass-fibre plastic case (gfp preset, h0 2 mm, h' 10 mm,
 * V 1.5 m/s, 50 modes), each integrator configuration against a converged reference.
 *
 *   bench_workprec [--tiny] [--case steel|gfp50|all] [--csv FILE] [--quick] [--no-cvode]
 *   bench_workprec --one CASE METHOD RTOL_OR_STEP [ATOL_SCALE]   (one run, for exploring)
 *
 * Measured per run: the end event and its time t_e, c at the end, the peak inner strain (the
 * maximum over the probes 0, 10, 20, 30 deg of hs_strain_at(...).inner and over samples every
 * `ds` h'/V, the same sample times for every run), wall time, right-hand-side evaluations
 * (those spent on Jacobians included), the exponential integrator's basis refreshes, and the
 * solver statistics. Errors are relative to the reference run's values. rhs-equivalents: rhs
 * plus basis refreshes times the cost of one refresh in rhs, measured in this process at a
 * mid-impact state of the case.
 *
 * Targets: T1 = end time within 1e-5 and peak strain within 1e-3 (relative), T2 = 1e-6 and
 * 1.5e-4. The summary gives, per integrator, the cheapest setting of the scan that meets each
 * target together with every finer setting of the same integrator (errors at loose settings
 * are not monotone, so one lucky setting does not count).
 *
 * Timing: a run with samples costs extra (CVODE returns at each sample; every sample evaluates
 * the model once for the observer), so every run whose sampled version takes under 4 s is
 * repeated without samples (3 times, the median wall time is reported, and its rhs count);
 * slower runs report the sampled run's wall time, in which the samples cost under 2 %. RK4 and
 * the exponential integrator take samples from their dense output: no rhs.
 *
 * Output: Markdown tables on stdout, one CSV row per run (--csv) for tools/plot_workprecision.
 * `--tiny`: the steel case over a short end time, three configurations (CI smoke test). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/hydroshell.h"
#include "modal.h"
#include <time.h>

typedef struct wcase {
    const char *name;
    hs_params p;
    double ds;        /* sample interval for the peak strain (h'/V) */
    double t_end;     /* 0: run to the event (--tiny: a short end time) */
    double omega_max; /* highest in-vacuo frequency (units of V/h'), hs_shell_max_frequency */
    double basis_rhs; /* one modal basis (dsygvd) in rhs, measured */
    FILE *csv;        /* one row per run, or NULL */
} wcase;

static wcase make_case(const char *name)
{
    wcase c;
    c.name = name;
    c.p = hs_params_steel_default();
    c.ds = 1e-3;
    if (strcmp(name, "gfp50") == 0) {
        const hs_material *g = hs_material_find("gfp");
        c.p.youngs_modulus = g->youngs_modulus;
        c.p.poisson_ratio = g->poisson_ratio;
        c.p.shell_density = g->density;
        c.p.thickness = 2e-3;
        c.p.depth = 0.01;
        c.p.velocity = 1.5;
        c.p.modes = 50;
        c.ds = 2e-3;
    }
    hs_nondim nd;
    hs_params_nondim(&c.p, &nd, NULL, 0);
    c.omega_max = hs_shell_max_frequency(&nd);
    c.t_end = 0.0;
    c.basis_rhs = 0.0;
    c.csv = NULL;
    return c;
}

typedef enum kind {
    K_RK4,
    K_BDF_DENSE,
    K_BDF_KLU,
    K_ADAMS_FP,
    K_ADAMS_DENSE,
    K_EXPO,       /* exponential, Krogstad (the default scheme), adaptive */
    K_EXPO_CM,    /* Cox-Matthews */
    K_EXPO_HO,    /* Hochbruck-Ostermann */
    K_EXPO_FIXED, /* Krogstad, fixed step */
    NKIND
} kind;
static const char *kind_name[] = {"rk4",         "bdf-dense",   "bdf-klu",          "adams-fp",
                                  "adams-dense", "exponential", "exp-cox-matthews", "exp-hochbruck-ostermann",
                                  "exp-fixed"};
static int is_expo(kind k) { return k >= K_EXPO && k <= K_EXPO_FIXED; }
static int is_fixed(kind k) { return k == K_RK4 || k == K_EXPO_FIXED; }

typedef struct config {
    kind k;
    double x;      /* rtol, or the step (RK4, exp-fixed) */
    double ascale; /* CVODE: atol = ascale * rtol for a, b, a', b' (0: hydroshell's defaults) */
    int max_order; /* 0: CVODE's default */
    int every;     /* exponential: basis every so many steps (0: the default rule) */
    double drift;  /* exponential: basis on this Rayleigh drift (0: the default rule) */
} config;

typedef struct outcome {
    int ok;
    hs_event_kind end;
    double t_end, c_end, peak, t_peak;
    double wall;
    long rhs, jac_rhs, steps, jac, setups, nliters, nlfails, etfails, samples, refreshes;
    int timed_clean; /* wall and rhs from a run without samples */
} outcome;

typedef struct obs_ctx {
    double peak, t_peak;
    long samples;
} obs_ctx;

static int peak_obs(void *ctx, double t, const double *y, hs_model *m)
{
    obs_ctx *o = ctx;
    const hs_layout l = hs_model_layout(m);
    for (int k = 0; k < 4; k++) {
        const double e = hs_strain_at(hs_model_nondim(m), &l, y, k * 10.0 * HS_PI / 180.0).inner;
        if (e > o->peak) {
            o->peak = e;
            o->t_peak = t;
        }
    }
    o->samples++;
    return 0;
}

static hs_run_options options_for(const config *c)
{
    hs_run_options o = hs_run_options_default();
    switch (c->k) {
    case K_RK4:
        o.integrator = HS_INTEGRATOR_RK4;
        o.rk4_step = c->x;
        break;
    case K_BDF_DENSE: o.linear_solver = HS_LINSOL_DENSE; break;
    case K_BDF_KLU: o.linear_solver = HS_LINSOL_KLU; break;
    case K_ADAMS_FP:
        o.method = HS_METHOD_ADAMS;
        o.linear_solver = HS_LINSOL_FIXED_POINT;
        break;
    case K_ADAMS_DENSE:
        o.method = HS_METHOD_ADAMS;
        o.linear_solver = HS_LINSOL_DENSE;
        break;
    default:
        o.integrator = HS_INTEGRATOR_EXPONENTIAL;
        o.expo_scheme = c->k == K_EXPO_CM   ? HS_EXPO_COX_MATTHEWS
                        : c->k == K_EXPO_HO ? HS_EXPO_HOCHBRUCK_OSTERMANN
                                            : HS_EXPO_KROGSTAD;
        o.basis_every = c->every;
        o.basis_drift = c->drift;
        if (c->k == K_EXPO_FIXED) o.rk4_step = c->x;
        break;
    }
    if (is_expo(c->k) && c->k != K_EXPO_FIXED) o.rtol = c->x;
    if (!is_expo(c->k) && c->k != K_RK4) {
        o.integrator = HS_INTEGRATOR_CVODE;
        o.rtol = c->x;
        if (c->ascale > 0) {
            o.atol_displacement = c->ascale * c->x;
            o.atol_velocity = c->ascale * c->x;
            o.atol_contact = c->ascale * c->x;
        }
        o.max_order = c->max_order;
    }
    o.max_steps = 100000000;
    return o;
}

static int run_once(const wcase *wc, const config *c, int sampled, outcome *out)
{
    hs_nondim nd;
    char msg[256];
    if (hs_params_nondim(&wc->p, &nd, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
    const hs_layout l = hs_model_layout(m);
    double *y = calloc(l.size, sizeof *y);
    if (!y) return 1;
    hs_run_options o = options_for(c);
    if (wc->t_end > 0) o.t_end = wc->t_end;
    obs_ctx oc = {-HUGE_VAL, 0.0, 0};
    hs_run_result r;
    hs_run(m, &o, sampled ? wc->ds : 0.0, sampled ? peak_obs : NULL, &oc, y, &r);
    out->ok = r.end.kind != HS_EVENT_FAILURE;
    out->end = r.end.kind;
    out->t_end = r.end.t;
    out->c_end = y[l.c];
    if (sampled) {
        out->peak = oc.peak;
        out->t_peak = oc.t_peak;
        out->samples = oc.samples;
    }
    out->wall = r.stats.wall_seconds;
    out->rhs = r.stats.rhs_evals;
    out->steps = r.stats.steps;
    out->jac = r.stats.jacobian_evals;
    out->jac_rhs = r.stats.rhs_evals_jacobian;
    out->setups = r.stats.linear_setups;
    out->nliters = r.stats.nonlinear_iters;
    out->nlfails = r.stats.nonlinear_fails;
    out->etfails = r.stats.error_test_fails;
    out->refreshes = r.stats.basis_refreshes;
    if (!out->ok) fprintf(stderr, "%s %s %g: %s\n", wc->name, kind_name[c->k], c->x, r.message);
    free(y);
    hs_model_free(m);
    return 0;
}

static int cmpd(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int measure(const wcase *wc, const config *c, outcome *out)
{
    memset(out, 0, sizeof *out);
    if (run_once(wc, c, 1, out)) return 1;
    if (!out->ok || out->wall >= 4.0) return 0;
    double w[3];
    for (int i = 0; i < 3; i++) {
        outcome q;
        memset(&q, 0, sizeof q);
        if (run_once(wc, c, 0, &q)) return 1;
        w[i] = q.wall;
        out->rhs = q.rhs;
    }
    qsort(w, 3, sizeof w[0], cmpd);
    out->wall = w[1];
    out->timed_clean = 1;
    return 0;
}

static double rel(double x, double r) { return fabs(x - r) / fabs(r); }

static void describe(const config *c, char *buf, size_t n)
{
    if (is_fixed(c->k))
        snprintf(buf, n, "%s h=%.3g%s", kind_name[c->k], c->x, c->every == 1 ? " basis every step" : "");
    else if (is_expo(c->k) && (c->every || c->drift > 0))
        snprintf(buf, n, "%s rtol=%.0e basis %s %g", kind_name[c->k], c->x, c->every ? "every" : "on drift",
                 c->every ? (double)c->every : c->drift);
    else if (c->ascale > 0)
        snprintf(buf, n, "%s rtol=%.0e atol=%.0e*rtol%s", kind_name[c->k], c->x, c->ascale,
                 c->max_order ? " q<=2" : "");
    else
        snprintf(buf, n, "%s rtol=%.0e%s", kind_name[c->k], c->x, c->max_order ? " q<=2" : "");
}

static double rhs_equivalents(const wcase *wc, const outcome *o)
{
    return (double)o->rhs + wc->basis_rhs * (double)o->refreshes;
}

static void report(const wcase *wc, const config *c, const outcome *o, const outcome *ref)
{
    char d[96];
    describe(c, d, sizeof d);
    /* the CSV's series: a basis policy is a series of its own */
    char series[64];
    if (c->every)
        snprintf(series, sizeof series, "%s-basis-every-%d", kind_name[c->k], c->every);
    else if (c->drift > 0)
        snprintf(series, sizeof series, "%s-basis-drift-%g", kind_name[c->k], c->drift);
    else
        snprintf(series, sizeof series, "%s", kind_name[c->k]);
    if (!o->ok) {
        printf("| %s | failed | | | | | | | | | | |\n", d);
        if (wc->csv) fprintf(wc->csv, "%s,%s,%g,%g,failed,,,,,,,,,,,\n", wc->name, series, c->x, c->ascale);
        return;
    }
    const double et = rel(o->t_end, ref->t_end), ec = rel(o->c_end, ref->c_end), ep = rel(o->peak, ref->peak);
    printf("| %s | %.2e | %.2e | %.2e | %.3f%s | %ld | %ld | %.0f | %ld | %.2f | %ld | %ld | %ld/%ld/%ld |\n", d, et,
           ec, ep, o->wall, o->timed_clean ? "" : "+", o->rhs, o->refreshes, rhs_equivalents(wc, o), o->steps,
           wc->omega_max * o->t_end / (double)o->steps, o->jac, o->setups, o->nliters, o->nlfails, o->etfails);
    if (wc->csv)
        fprintf(wc->csv, "%s,%s,%g,%g,%s,%.10e,%.10e,%.10e,%.3e,%.3e,%.3e,%.6e,%ld,%ld,%ld,%.0f\n", wc->name, series,
                c->x, c->ascale, hs_event_name(o->end), o->t_end, o->c_end, o->peak, et, ec, ep, o->wall, o->rhs,
                o->steps, o->refreshes, rhs_equivalents(wc, o));
    fflush(stdout);
    if (wc->csv) fflush(wc->csv);
}

static void reference_row(const char *what, const outcome *o, const outcome *ref)
{
    printf("| %s | %s | %.12f | %.12f | %.9e (t=%.4f) | %.1e | %.1e | %.1e | %.2f | %ld |\n", what,
           hs_event_name(o->end), o->t_end, o->c_end, o->peak, o->t_peak, rel(o->t_end, ref->t_end),
           rel(o->c_end, ref->c_end), rel(o->peak, ref->peak), o->wall, o->rhs);
}

/* One modal basis against one rhs at a mid-impact state (rigid-body state at t = 0.5, every
 * mode slightly excited): the medians of 5 batches of 20 ms. */
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double basis_in_rhs(const hs_params *p)
{
    hs_nondim nd;
    hs_params_nondim(p, &nd, NULL, 0);
    hs_model *m = NULL;
    hsi_modal *b = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0) || hsi_modal_alloc(&nd, &b)) return (double)NAN;
    const hs_layout l = hs_model_layout(m);
    const size_t nm = (size_t)nd.modes + 1;
    double *y = calloc(l.size, sizeof *y), *yd = calloc(l.size, sizeof *yd), *M = calloc(nm * nm, sizeof *M);
    double ratio = (double)NAN;
    if (y && yd && M) {
        hs_model_rigid_start(m, 0.5, y);
        for (int n = 2; n <= nd.modes; n++) y[l.a + (size_t)n] = 1e-3 / (n * n);
        hs_model_rhs(m, 0.5, y, yd);
        hs_model_mass(m, M);
        double tr[5], tb[5];
        for (int k = 0; k < 5; k++) {
            long reps = 0;
            double t0 = now();
            while (now() - t0 < 0.02) {
                hs_model_rhs(m, 0.5, y, yd);
                reps++;
            }
            tr[k] = (now() - t0) / (double)reps;
            reps = 0;
            t0 = now();
            while (now() - t0 < 0.02) {
                hsi_modal_build(b, M);
                reps++;
            }
            tb[k] = (now() - t0) / (double)reps;
        }
        qsort(tr, 5, sizeof tr[0], cmpd);
        qsort(tb, 5, sizeof tb[0], cmpd);
        ratio = tb[2] / tr[2];
    }
    free(y);
    free(yd);
    free(M);
    hsi_modal_free(b);
    hs_model_free(m);
    return ratio;
}

/* A series of settings of one integrator from loose to fine (a scan). */
static int same_series(const config *a, const config *b)
{
    return a->k == b->k && a->ascale == b->ascale && a->max_order == b->max_order && a->every == b->every &&
           a->drift == b->drift;
}

/* finer: a smaller step or tolerance in the same series */
static int meets(const outcome *o, const outcome *ref, double et, double ep)
{
    return o->ok && o->end == ref->end && rel(o->t_end, ref->t_end) <= et && rel(o->peak, ref->peak) <= ep;
}

/* The cheapest run (rhs-equivalents) of the integrator `which` (0 RK4, 1 CVODE, 2 exponential)
 * that meets (et, ep) together with every finer run of its series; -1 if none. */
static int cheapest(const wcase *wc, const config *cs, const outcome *os, int n, int which, const outcome *ref,
                    double et, double ep)
{
    int best = -1;
    for (int i = 0; i < n; i++) {
        const int fam = cs[i].k == K_RK4 ? 0 : is_expo(cs[i].k) ? 2 : 1;
        if (fam != which || !meets(&os[i], ref, et, ep)) continue;
        int robust = 1;
        for (int j = 0; j < n && robust; j++)
            if (same_series(&cs[i], &cs[j]) && cs[j].x < cs[i].x) robust = meets(&os[j], ref, et, ep);
        if (robust && (best < 0 || rhs_equivalents(wc, &os[i]) < rhs_equivalents(wc, &os[best]))) best = i;
    }
    return best;
}

static void summary(const wcase *wc, const config *cs, const outcome *os, int n, const outcome *ref)
{
    static const char *fam[3] = {"RK4", "CVODE", "exponential"};
    const double T[2][2] = {{1e-5, 1e-3}, {1e-6, 1.5e-4}};
    int best[2][3];
    printf("### %s: the cheapest setting meeting each target\n\n"
           "T1: end time within 1e-5 and peak inner strain within 1e-3 (relative); T2: 1e-6 and 1.5e-4. Cheapest "
           "in rhs-equivalents (rhs + basis refreshes x %.1f, one refresh measured in rhs at this case's size), "
           "among the settings of the scan above that meet the target together with every finer setting of the "
           "same series.\n\n"
           "| target | integrator | setting | d t_e | d peak | rhs | refreshes | rhs-equiv. | steps | wall s |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n",
           wc->name, wc->basis_rhs);
    for (int t = 0; t < 2; t++)
        for (int f = 0; f < 3; f++) {
            const int i = best[t][f] = cheapest(wc, cs, os, n, f, ref, T[t][0], T[t][1]);
            if (i < 0) {
                printf("| T%d | %s | none in the scan | | | | | | | |\n", t + 1, fam[f]);
                continue;
            }
            char d[96];
            describe(&cs[i], d, sizeof d);
            printf("| T%d | %s | %s | %.1e | %.1e | %ld | %ld | %.0f | %ld | %.3f%s |\n", t + 1, fam[f], d,
                   rel(os[i].t_end, ref->t_end), rel(os[i].peak, ref->peak), os[i].rhs, os[i].refreshes,
                   rhs_equivalents(wc, &os[i]), os[i].steps, os[i].wall, os[i].timed_clean ? "" : "+");
        }
    printf("\nRatios, RK4's cheapest setting over the exponential integrator's. Wall times re-measured here "
           "for the two settings alternately, 5 unsampled runs each, medians (a load that changes over the scan "
           "shifts its wall times; alternating runs share the load):\n\n"
           "| target | RK4 setting | exponential setting | rhs-equivalents | wall s, RK4 | wall s, exponential | wall "
           "time |\n"
           "|---|---|---|---|---|---|---|\n");
    for (int t = 0; t < 2; t++) {
        const int r = best[t][0], e = best[t][2];
        if (r < 0 || e < 0) {
            printf("| T%d | - | - | - | - | - | - |\n", t + 1);
            continue;
        }
        double wr[5], we[5];
        for (int k = 0; k < 5; k++) {
            outcome q;
            memset(&q, 0, sizeof q);
            run_once(wc, &cs[r], 0, &q);
            wr[k] = q.wall;
            memset(&q, 0, sizeof q);
            run_once(wc, &cs[e], 0, &q);
            we[k] = q.wall;
        }
        qsort(wr, 5, sizeof wr[0], cmpd);
        qsort(we, 5, sizeof we[0], cmpd);
        char dr[96], de[96];
        describe(&cs[r], dr, sizeof dr);
        describe(&cs[e], de, sizeof de);
        printf("| T%d | %s | %s | %.1fx | %.3f | %.3f | %.1fx |\n", t + 1, dr, de,
               rhs_equivalents(wc, &os[r]) / rhs_equivalents(wc, &os[e]), wr[2], we[2], wr[2] / we[2]);
    }
    printf("\n");
}

static int run_case(const wcase *wc0, int quick, int cvode)
{
    wcase w = *wc0;
    const wcase *wc = &w;
    const int steel = strcmp(wc->name, "steel") == 0;
    hs_nondim nd;
    hs_params_nondim(&wc->p, &nd, NULL, 0);
    w.basis_rhs = basis_in_rhs(&wc->p);
    const double omega_max = wc->omega_max;
    printf("## Work-precision: %s (N = %d, h' = %g mm, h0 = %g mm, V = %g m/s; h'/V = %.4g ms)\n\n", wc->name,
           wc->p.modes, wc->p.depth * 1e3, wc->p.thickness * 1e3, wc->p.velocity, nd.time_scale * 1e3);
    /* the reference: Richardson extrapolation of RK4 at two fine steps (fourth order: the
     * finer run's error is about 1/15 of the difference), checked against CVODE BDF KLU at
     * rtol 1e-11 */
    const config cbdf = {K_BDF_KLU, 1e-11, 1e-3, 0, 0, 0};
    const config r4a = {K_RK4, steel ? 1e-5 : 2e-5, 0, 0, 0, 0}, r4b = {K_RK4, steel ? 5e-6 : 1e-5, 0, 0, 0, 0};
    outcome bdf, oa, ob;
    if (measure(wc, &cbdf, &bdf) || !bdf.ok) return 1;
    if (measure(wc, &r4a, &oa) || measure(wc, &r4b, &ob) || !oa.ok || !ob.ok) return 1;
    outcome ref = ob;
    ref.t_end = ob.t_end + (ob.t_end - oa.t_end) / 15.0;
    ref.c_end = ob.c_end + (ob.c_end - oa.c_end) / 15.0;
    ref.peak = ob.peak + (ob.peak - oa.peak) / 15.0;
    printf("Reference: Richardson extrapolation of RK4 at h = %g and %g (fourth order: X_ref = "
           "X(h/2) + (X(h/2) - X(h))/15), checked against CVODE BDF KLU at rtol 1e-11, atol 1e-14 "
           "(all components). Peak strain: the maximum of eps_inner over the probes 0, 10, 20, 30 deg and "
           "over samples every %g h'/V (the same sample times in every run).\n\n",
           r4a.x, r4b.x, wc->ds);
    printf("| run | end event | t_e (h'/V) | c_end | peak eps_inner | d t_e | d c | d peak | wall s | rhs |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    reference_row("reference (extrapolated)", &ref, &ref);
    reference_row("BDF KLU rtol 1e-11", &bdf, &ref);
    char d[64];
    snprintf(d, sizeof d, "RK4 h=%g", r4a.x);
    reference_row(d, &oa, &ref);
    snprintf(d, sizeof d, "RK4 h=%g", r4b.x);
    reference_row(d, &ob, &ref);
    printf("\nRK4 self-convergence (h -> h/2, relative differences): t_e %.1e, c %.1e, peak %.1e. Highest "
           "in-vacuo frequency (membrane branch of mode %d): w_max = %.1f V/h' (%.0f Hz); RK4 is "
           "stable for h w_max < 2 sqrt(2) (its reach along the imaginary axis), i.e. h < %.2e. One modal "
           "basis (dsygvd, %d unknowns) costs %.1f rhs here.\n\n",
           rel(oa.t_end, ob.t_end), rel(oa.c_end, ob.c_end), rel(oa.peak, ob.peak), nd.modes, omega_max,
           omega_max / (2.0 * HS_PI * nd.time_scale), HS_RK4_STABILITY_LIMIT / omega_max, 2 * nd.modes + 1,
           w.basis_rhs);

    enum { MAXC = 128 };
    static config cs[MAXC];
    static outcome os[MAXC];
    int n = 0;
    /* RK4 up to its stability limit (7.8e-4 and 7.9e-4), finely where T1 and T2 are crossed */
    const double rk[] = {7.5e-4, 7e-4, 6.5e-4, 6e-4, 5.5e-4, 5e-4, 4.5e-4, 4e-4,
                         3.5e-4, 3e-4, 2.5e-4, 2e-4, 1.5e-4, 1e-4, 5e-5};
    for (size_t i = 0; i < sizeof rk / sizeof rk[0]; i++) cs[n++] = (config){K_RK4, rk[i], 0, 0, 0, 0};
    if (cvode) {
        const double tols[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
        const kind ks[] = {K_BDF_KLU, K_BDF_DENSE, K_ADAMS_FP, K_ADAMS_DENSE};
        for (int j = 0; j < 4; j++)
            for (int i = 0; i < 7; i++) {
                /* the 50-mode case: dense BDF and Adams-dense only at a few tolerances (each run
                 * costs 30 s and more at tight ones) */
                if (!steel && (ks[j] == K_BDF_DENSE || ks[j] == K_ADAMS_DENSE) && (i % 2 || i > 4)) continue;
                if (quick && i % 2) continue;
                cs[n++] = (config){ks[j], tols[i], 1e-3, 0, 0, 0};
            }
        /* hydroshell's default absolute tolerances (1e-12 a, b; 1e-10 a', b', c) at two rtols */
        cs[n++] = (config){K_BDF_KLU, 1e-6, 0, 0, 0, 0};
        cs[n++] = (config){K_BDF_KLU, 1e-8, 0, 0, 0, 0};
        cs[n++] = (config){K_ADAMS_FP, 1e-6, 0, 0, 0, 0};
        cs[n++] = (config){K_ADAMS_FP, 1e-8, 0, 0, 0, 0};
    }
    /* the exponential integrator at hydroshell's default absolute tolerances: the three schemes
     * over rtol, fixed steps, and the basis policies at two tolerances */
    const double etols[] = {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 1e-8, 1e-9, 1e-10};
    const kind eks[] = {K_EXPO, K_EXPO_CM, K_EXPO_HO};
    for (int j = 0; j < 3; j++)
        for (size_t i = 0; i < sizeof etols / sizeof etols[0]; i++) cs[n++] = (config){eks[j], etols[i], 0, 0, 0, 0};
    const double efix[] = {0.02, 0.01, 0.007, 0.005, 0.0035, 0.0025, 0.00125};
    for (size_t i = 0; i < sizeof efix / sizeof efix[0]; i++) cs[n++] = (config){K_EXPO_FIXED, efix[i], 0, 0, 0, 0};
    const double ptol[2] = {1e-5, 1e-7};
    const int every[] = {1, 5, 20, 80, 1000000};
    const double drift[] = {3e-3, 2e-2, 1e-1};
    for (int t = 0; t < 2; t++) {
        for (size_t i = 0; i < sizeof every / sizeof every[0]; i++)
            cs[n++] = (config){K_EXPO, ptol[t], 0, 0, every[i], 0};
        for (size_t i = 0; i < sizeof drift / sizeof drift[0]; i++)
            cs[n++] = (config){K_EXPO, ptol[t], 0, 0, 0, drift[i]};
    }
    printf("| run | d t_e | d c_end | d peak | wall s | rhs | basis refreshes | rhs-equiv. | steps | mean h w_max | "
           "Jacobians | lin. setups | Newton iters/fails/err-test fails (exponential: rejected steps) |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    report(wc, &cbdf, &bdf, &ref);
    report(wc, &r4a, &oa, &ref);
    report(wc, &r4b, &ob, &ref);
    for (int i = 0; i < n; i++) {
        if (measure(wc, &cs[i], &os[i])) return 1;
        report(wc, &cs[i], &os[i], &ref);
    }
    printf("\n`+`: wall time of the sampled run (samples cost under 2 %%); otherwise the median of "
           "3 unsampled runs. atol = s*rtol: the same absolute tolerance for a, b, a', b' and c. The exponential "
           "integrator: `basis every k` / `on drift d`: the refresh rules measured against the default (the cost "
           "rule, docs/integration.md); every 1000000 is never after the start.\n\n");
    /* the policy rows are not a series of one setting: keep them out of the cheapest search */
    int nseries = n;
    while (nseries > 0 && (cs[nseries - 1].every || cs[nseries - 1].drift > 0)) nseries--;
    summary(wc, cs, os, nseries, &ref);
    return 0;
}

static int parse_kind(const char *s, kind *k)
{
    for (int i = 0; i < NKIND; i++)
        if (strcmp(s, kind_name[i]) == 0) {
            *k = (kind)i;
            return 0;
        }
    return 1;
}

int main(int argc, char **argv)
{
    const char *which = "all";
    int tiny = 0, quick = 0, cvode = 1;
    FILE *csv = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0) {
            tiny = 1;
        } else if (strcmp(argv[i], "--quick") == 0) {
            quick = 1;
        } else if (strcmp(argv[i], "--no-cvode") == 0) {
            cvode = 0;
        } else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc) {
            which = argv[++i];
        } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
            csv = fopen(argv[++i], "w");
            if (!csv) return 2;
            fprintf(csv, "case,method,rtol_or_step,atol_scale,end,t_end,c_end,peak,err_t,err_c,err_peak,"
                         "wall_s,rhs,steps,refreshes,rhs_eq\n");
        } else if (strcmp(argv[i], "--one") == 0 && i + 3 < argc) {
            const wcase wc = make_case(argv[i + 1]);
            config c = {K_RK4, atof(argv[i + 3]), i + 4 < argc ? atof(argv[i + 4]) : 0, 0, 0, 0};
            if (i + 5 < argc) c.max_order = atoi(argv[i + 5]);
            if (parse_kind(argv[i + 2], &c.k)) return 2;
            outcome o;
            memset(&o, 0, sizeof o);
            if (run_once(&wc, &c, 1, &o)) return 1;
            printf("%s %s %g %g: %s t_e=%.12f c=%.12f peak=%.10e (t=%.4f) wall=%.3f rhs=%ld steps=%ld "
                   "jac=%ld (rhs %ld) setups=%ld nl=%ld/%ld etf=%ld refreshes=%ld\n",
                   wc.name, kind_name[c.k], c.x, c.ascale, hs_event_name(o.end), o.t_end, o.c_end, o.peak, o.t_peak,
                   o.wall, o.rhs, o.steps, o.jac, o.jac_rhs, o.setups, o.nliters, o.nlfails, o.etfails, o.refreshes);
            return 0;
        } else {
            fprintf(stderr,
                    "usage: bench_workprec [--tiny] [--quick] [--no-cvode] [--case steel|gfp50|all] [--csv FILE]\n"
                    "       bench_workprec --one CASE METHOD RTOL_OR_STEP [ATOL_SCALE [MAXORD]]\n");
            return 2;
        }
    }
    if (tiny) {
        wcase wc = make_case("steel");
        wc.t_end = 0.05;
        wc.basis_rhs = basis_in_rhs(&wc.p);
        const config c[3] = {{K_BDF_KLU, 1e-6, 1e-3, 0, 0, 0}, {K_RK4, 5e-4, 0, 0, 0, 0}, {K_EXPO, 1e-6, 0, 0, 0, 0}};
        outcome ref, o, e;
        if (measure(&wc, &c[0], &ref) || measure(&wc, &c[1], &o) || measure(&wc, &c[2], &e)) return 1;
        printf(
            "| run | d t_e | d c_end | d peak | wall s | rhs | basis refreshes | rhs-equiv. | steps | mean h w_max | "
            "Jacobians | lin. setups | Newton iters/fails/err-test fails |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        report(&wc, &c[1], &o, &ref);
        report(&wc, &c[2], &e, &ref);
        return ref.ok && o.ok && e.ok ? 0 : 1;
    }
    int rc = 0;
    if (strcmp(which, "all") == 0 || strcmp(which, "steel") == 0) {
        wcase wc = make_case("steel");
        wc.csv = csv;
        rc = run_case(&wc, quick, cvode);
    }
    if (!rc && (strcmp(which, "all") == 0 || strcmp(which, "gfp50") == 0)) {
        wcase wc = make_case("gfp50");
        wc.csv = csv;
        rc = run_case(&wc, quick, cvode);
    }
    if (csv) fclose(csv);
    return rc;
}
