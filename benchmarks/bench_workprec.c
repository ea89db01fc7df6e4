/* Work-precision of whole runs: the steel case (hs_params_steel_default: h0 5.1 mm, h' 25 mm,
 * V 3.5 m/s, 15 modes) and the glass-fibre plastic case (gfp preset, h0 2 mm, h' 10 mm,
 * V 1.5 m/s, 50 modes), each integrator configuration against a converged reference.
 *
 *   bench_workprec [--tiny] [--case steel|gfp50|all] [--csv FILE] [--quick]
 *   bench_workprec --one CASE METHOD RTOL_OR_STEP [ATOL_SCALE]   (one run, for exploring)
 *
 * Measured per run: the end event and its time t_e, c at the end, the peak inner strain at
 * theta = 0 (hs_strain_at(...).inner, the maximum over samples every `ds` h'/V, the same sample
 * times for every run), wall time, right-hand-side evaluations (those spent on Jacobians
 * included) and the solver statistics. Errors are relative to the reference run's values.
 *
 * Timing: a run with samples costs extra (CVODE returns at each sample; every sample evaluates
 * the model once for the observer), so every run whose sampled version takes under 4 s is
 * repeated without samples (3 times, the median wall time is reported, and its rhs count);
 * slower runs report the sampled run's wall time, in which the samples cost under 2 %. RK4 and
 * the exponential integrator take samples from their dense output: no rhs.
 *
 * Output: Markdown tables on stdout, one CSV row per run (--csv) for tools/plot_workprecision.
 * `--tiny`: the steel case over a short end time, two configurations (CI smoke test). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/hydroshell.h"

typedef struct wcase {
    const char *name;
    hs_params p;
    double ds;        /* sample interval for the peak strain (h'/V) */
    double t_end;     /* 0: run to the event (--tiny: a short end time) */
    double omega_max; /* highest in-vacuo frequency (units of V/h'), hs_shell_max_frequency */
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
    c.csv = NULL;
    return c;
}

typedef enum kind { K_RK4, K_BDF_DENSE, K_BDF_KLU, K_ADAMS_FP, K_ADAMS_DENSE } kind;
static const char *kind_name[] = {"rk4", "bdf-dense", "bdf-klu", "adams-fp", "adams-dense"};

typedef struct config {
    kind k;
    double x;      /* rtol, or the RK4 step */
    double ascale; /* CVODE: atol = ascale * rtol for a, b, a', b' (0: hydroshell's defaults) */
    int max_order; /* 0: CVODE's default */
} config;

typedef struct outcome {
    int ok;
    hs_event_kind end;
    double t_end, c_end, peak, t_peak;
    double wall;
    long rhs, jac_rhs, steps, jac, setups, nliters, nlfails, etfails, samples;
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
    const double e = hs_strain_at(hs_model_nondim(m), &l, y, 0.0).inner;
    if (e > o->peak) {
        o->peak = e;
        o->t_peak = t;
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
    }
    if (c->k != K_RK4) {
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
    if (c->k == K_RK4)
        snprintf(buf, n, "rk4 h=%.3g", c->x);
    else if (c->ascale > 0)
        snprintf(buf, n, "%s rtol=%.0e atol=%.0e*rtol%s", kind_name[c->k], c->x, c->ascale,
                 c->max_order ? " q<=2" : "");
    else
        snprintf(buf, n, "%s rtol=%.0e%s", kind_name[c->k], c->x, c->max_order ? " q<=2" : "");
}

static void report(const wcase *wc, const config *c, const outcome *o, const outcome *ref)
{
    char d[96];
    describe(c, d, sizeof d);
    if (!o->ok) {
        printf("| %s | failed | | | | | | | | |\n", d);
        if (wc->csv) fprintf(wc->csv, "%s,%s,%g,%g,failed,,,,,,,,,\n", wc->name, kind_name[c->k], c->x, c->ascale);
        return;
    }
    const double et = rel(o->t_end, ref->t_end), ec = rel(o->c_end, ref->c_end),
                 ep = rel(o->peak, ref->peak);
    printf("| %s | %.2e | %.2e | %.2e | %.3f%s | %ld | %ld | %.2f | %ld | %ld | %ld/%ld/%ld |\n", d, et,
           ec, ep, o->wall, o->timed_clean ? "" : "+", o->rhs, o->steps,
           wc->omega_max * o->t_end / (double)o->steps, o->jac, o->setups, o->nliters, o->nlfails, o->etfails);
    if (wc->csv)
        fprintf(wc->csv, "%s,%s,%g,%g,%s,%.10e,%.10e,%.10e,%.3e,%.3e,%.3e,%.6e,%ld,%ld\n", wc->name,
                kind_name[c->k], c->x, c->ascale, hs_event_name(o->end), o->t_end, o->c_end, o->peak, et,
                ec, ep, o->wall, o->rhs, o->steps);
    fflush(stdout);
    if (wc->csv) fflush(wc->csv);
}

static void reference_row(const char *what, const outcome *o, const outcome *ref)
{
    printf("| %s | %s | %.12f | %.12f | %.9e (t=%.4f) | %.1e | %.1e | %.1e | %.2f | %ld |\n", what,
           hs_event_name(o->end), o->t_end, o->c_end, o->peak, o->t_peak, rel(o->t_end, ref->t_end),
           rel(o->c_end, ref->c_end), rel(o->peak, ref->peak), o->wall, o->rhs);
}

static int run_case(const wcase *wc, int quick)
{
    const int steel = strcmp(wc->name, "steel") == 0;
    hs_nondim nd;
    hs_params_nondim(&wc->p, &nd, NULL, 0);
    const double omega_max = wc->omega_max;
    printf("## Work-precision: %s (N = %d, h' = %g mm, h0 = %g mm, V = %g m/s; h'/V = %.4g ms)\n\n",
           wc->name, wc->p.modes, wc->p.depth * 1e3, wc->p.thickness * 1e3, wc->p.velocity,
           nd.time_scale * 1e3);
    /* the reference: Richardson extrapolation of RK4 at two fine steps (fourth order: the
     * finer run's error is about 1/15 of the difference), checked against CVODE BDF KLU at
     * rtol 1e-11 */
    const config cbdf = {K_BDF_KLU, 1e-11, 1e-3, 0};
    const config r4a = {K_RK4, steel ? 1e-5 : 2e-5, 0, 0}, r4b = {K_RK4, steel ? 5e-6 : 1e-5, 0, 0};
    outcome bdf, oa, ob;
    if (measure(wc, &cbdf, &bdf) || !bdf.ok) return 1;
    if (measure(wc, &r4a, &oa) || measure(wc, &r4b, &ob) || !oa.ok || !ob.ok) return 1;
    outcome ref = ob;
    ref.t_end = ob.t_end + (ob.t_end - oa.t_end) / 15.0;
    ref.c_end = ob.c_end + (ob.c_end - oa.c_end) / 15.0;
    ref.peak = ob.peak + (ob.peak - oa.peak) / 15.0;
    printf("Reference: Richardson extrapolation of RK4 at h = %g and %g (fourth order: X_ref = "
           "X(h/2) + (X(h/2) - X(h))/15), checked against CVODE BDF KLU at rtol 1e-11, atol 1e-14 "
           "(all components). Peak strain: the maximum of eps_inner(theta = 0) over samples every "
           "%g h'/V (the same sample times in every run).\n\n", r4a.x, r4b.x, wc->ds);
    printf("| run | end event | t_e (h'/V) | c_end | peak eps_inner(0) | d t_e | d c | d peak | wall s | rhs |\n"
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
           "stable for h w_max < 2 sqrt(2) (its reach along the imaginary axis), i.e. h < %.2e.\n\n",
           rel(oa.t_end, ob.t_end), rel(oa.c_end, ob.c_end), rel(oa.peak, ob.peak), nd.modes, omega_max,
           omega_max / (2.0 * HS_PI * nd.time_scale), HS_RK4_STABILITY_LIMIT / omega_max);

    config cs[64];
    int n = 0;
    const double rk_steel[] = {7.5e-4, 7e-4, 5e-4, 2.5e-4, 1e-4, 5e-5, 2e-5};
    const double rk_gfp[] = {7.5e-4, 7e-4, 5e-4, 2.5e-4, 1e-4, 5e-5};
    const double *rk = steel ? rk_steel : rk_gfp;
    const int nrk = steel ? 7 : 6;
    for (int i = 0; i < nrk; i++) cs[n++] = (config){K_RK4, rk[i], 0, 0};
    const double tols[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
    const kind ks[] = {K_BDF_KLU, K_BDF_DENSE, K_ADAMS_FP, K_ADAMS_DENSE};
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 7; i++) {
            /* the 50-mode case: dense BDF and Adams-dense only at a few tolerances (each run
             * costs 30 s and more at tight ones) */
            if (!steel && (ks[j] == K_BDF_DENSE || ks[j] == K_ADAMS_DENSE) && (i % 2 || i > 4)) continue;
            if (quick && i % 2) continue;
            cs[n++] = (config){ks[j], tols[i], 1e-3, 0};
        }
    /* hydroshell's default absolute tolerances (1e-12 a, b; 1e-10 a', b', c) at two rtols */
    cs[n++] = (config){K_BDF_KLU, 1e-6, 0, 0};
    cs[n++] = (config){K_BDF_KLU, 1e-8, 0, 0};
    cs[n++] = (config){K_ADAMS_FP, 1e-8, 0, 0};
    printf("| run | d t_e | d c_end | d peak | wall s | rhs | steps | mean h w_max | Jacobians | "
           "lin. setups | Newton iters/fails/err-test fails |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    report(wc, &cbdf, &bdf, &ref);
    report(wc, &r4a, &oa, &ref);
    report(wc, &r4b, &ob, &ref);
    for (int i = 0; i < n; i++) {
        outcome o;
        if (measure(wc, &cs[i], &o)) return 1;
        report(wc, &cs[i], &o, &ref);
    }
    printf("\n`+`: wall time of the sampled run (samples cost under 2 %%); otherwise the median of "
           "3 unsampled runs. atol = s*rtol: the same absolute tolerance for a, b, a', b' and c.\n\n");
    return 0;
}

static int parse_kind(const char *s, kind *k)
{
    for (int i = 0; i < 5; i++)
        if (strcmp(s, kind_name[i]) == 0) {
            *k = (kind)i;
            return 0;
        }
    return 1;
}

int main(int argc, char **argv)
{
    const char *which = "all";
    int tiny = 0, quick = 0;
    FILE *csv = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0) {
            tiny = 1;
        } else if (strcmp(argv[i], "--quick") == 0) {
            quick = 1;
        } else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc) {
            which = argv[++i];
        } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
            csv = fopen(argv[++i], "w");
            if (!csv) return 2;
            fprintf(csv, "case,method,rtol_or_step,atol_scale,end,t_end,c_end,peak,err_t,err_c,err_peak,"
                         "wall_s,rhs,steps\n");
        } else if (strcmp(argv[i], "--one") == 0 && i + 3 < argc) {
            const wcase wc = make_case(argv[i + 1]);
            config c = {K_RK4, atof(argv[i + 3]), i + 4 < argc ? atof(argv[i + 4]) : 0, 0};
            if (i + 5 < argc) c.max_order = atoi(argv[i + 5]);
            if (parse_kind(argv[i + 2], &c.k)) return 2;
            outcome o;
            memset(&o, 0, sizeof o);
            if (run_once(&wc, &c, 1, &o)) return 1;
            printf("%s %s %g %g: %s t_e=%.12f c=%.12f peak=%.10e (t=%.4f) wall=%.3f rhs=%ld steps=%ld "
                   "jac=%ld (rhs %ld) setups=%ld nl=%ld/%ld etf=%ld\n",
                   wc.name, kind_name[c.k], c.x, c.ascale, hs_event_name(o.end), o.t_end, o.c_end, o.peak,
                   o.t_peak, o.wall, o.rhs, o.steps, o.jac, o.jac_rhs, o.setups, o.nliters, o.nlfails, o.etfails);
            return 0;
        } else {
            fprintf(stderr, "usage: bench_workprec [--tiny] [--quick] [--case steel|gfp50|all] [--csv FILE]\n"
                            "       bench_workprec --one CASE METHOD RTOL_OR_STEP [ATOL_SCALE [MAXORD]]\n");
            return 2;
        }
    }
    if (tiny) {
        wcase wc = make_case("steel");
        wc.t_end = 0.05;
        const config c[2] = {{K_BDF_KLU, 1e-6, 1e-3, 0}, {K_RK4, 5e-4, 0, 0}};
        outcome ref, o;
        if (measure(&wc, &c[0], &ref) || measure(&wc, &c[1], &o)) return 1;
        printf("| run | d t_e | d c_end | d peak | wall s | rhs | steps | mean h w_max | Jacobians | "
               "lin. setups | Newton iters/fails/err-test fails |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
        report(&wc, &c[1], &o, &ref);
        return ref.ok && o.ok ? 0 : 1;
    }
    int rc = 0;
    if (strcmp(which, "all") == 0 || strcmp(which, "steel") == 0) {
        wcase wc = make_case("steel");
        wc.csv = csv;
        rc = run_case(&wc, quick);
    }
    if (!rc && (strcmp(which, "all") == 0 || strcmp(which, "gfp50") == 0)) {
        wcase wc = make_case("gfp50");
        wc.csv = csv;
        rc = run_case(&wc, quick);
    }
    if (csv) fclose(csv);
    return rc;
}
