#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/error.h"
#include "hydroshell/run.h"
#include "run_impl.h"

/* The integrators, by their enum value: adding one is a file, a row here and an entry in
 * HS_INTEGRATOR_LIST (names.h), whose name the stepper carries too (a test holds the table
 * complete and each row under its own name: hsi_stepper_of). */
static const hsi_stepper *const steppers[HS_INTEGRATOR_COUNT] = {
    [HS_INTEGRATOR_CVODE] = &hsi_stepper_cvode,
    [HS_INTEGRATOR_RK4] = &hsi_stepper_rk4,
    [HS_INTEGRATOR_EXPONENTIAL] = &hsi_stepper_exponential,
};

const hsi_stepper *hsi_stepper_of(hs_integrator integrator)
{
    return (unsigned)integrator < HS_INTEGRATOR_COUNT ? steppers[integrator] : NULL;
}

hs_run_options hs_run_options_default(void)
{
    return (hs_run_options){
        /* the fastest integrator that meets the accuracy target T2 on every study of
         * config/paper (docs/integration.md, "Which integrator") */
        .integrator = HS_INTEGRATOR_EXPONENTIAL,
        .method = HS_METHOD_AUTO,
        .linear_solver = HS_LINSOL_AUTO,
        /* tolerances: automatic, each integrator's own (resolved below) */
        .rtol = 0.0,
        .atol_displacement = 0.0,
        .atol_velocity = 0.0,
        .atol_contact = 0.0,
        .stability_limit_detection = 1,
        .max_steps = 1000000,
        .rk4_step = 0.0,
        .event_tolerance = 1e-13,
        .t0 = 0.0,
        .t_end = 100.0,
        .max_contact_angle = 55.0 * HS_PI / 180.0, /* c = 0.960 R */
        .contact_gap = 1e-3,
        .capture_angle = 1e-4,
        .entry_depth = 0.3,
    };
}

void hs_run_options_resolve(hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo)
{
    const int elastic = mo->structure == HS_STRUCTURE_ELASTIC;
    if (o->t0 == 0.0) o->t0 = HS_T0_DEFAULT;
    /* Adams with fixed-point iteration is the fastest CVODE configuration measured on both
     * reference cases (benchmarks/README.md): every method is limited by the undamped membrane
     * modes, and fixed point spends nothing on Jacobians. The rigid circle's one state
     * c ~ sqrt(t) converges better under BDF (test `integrate`). */
    if (o->method == HS_METHOD_AUTO) o->method = elastic ? HS_METHOD_ADAMS : HS_METHOD_BDF;
    /* For BDF, KLU is the faster of the two Newton solvers (benchmarks/README.md); the rigid
     * circle has no sparse Jacobian. */
    if (o->linear_solver == HS_LINSOL_AUTO)
        o->linear_solver = o->method == HS_METHOD_ADAMS ? HS_LINSOL_FIXED_POINT
                           : elastic                    ? HS_LINSOL_KLU
                                                        : HS_LINSOL_DENSE;
    if ((unsigned)o->integrator < HS_INTEGRATOR_COUNT && steppers[o->integrator]->resolve)
        steppers[o->integrator]->resolve(o, nd, mo);
    /* the tolerances the integrator left automatic: CVODE's, measured (docs/integration.md,
     * "Defaults"); RK4 does not use them */
    if (o->rtol == 0.0) o->rtol = 1e-8;
    if (o->atol_displacement == 0.0) o->atol_displacement = 1e-12;
    if (o->atol_velocity == 0.0) o->atol_velocity = 1e-10;
    if (o->atol_contact == 0.0) o->atol_contact = 1e-10;
}

/* The checks every integrator shares; the stepper's own follow. */
static int check_common(const hs_run_options *o, const hs_model_options *mo, const char **f, char *msg, size_t len)
{
    if (hsi_stepper_of(o->integrator) == NULL)
        return hs_check_fail("integrator", f, msg, len, "unknown integrator %d", (int)o->integrator);
    if ((unsigned)o->method >= HS_METHOD_COUNT)
        return hs_check_fail("method", f, msg, len, "unknown method %d", (int)o->method);
    if ((unsigned)o->linear_solver >= HS_LINSOL_COUNT)
        return hs_check_fail("linear_solver", f, msg, len, "unknown linear solver %d", (int)o->linear_solver);
    if (o->linear_solver == HS_LINSOL_FIXED_POINT && o->method != HS_METHOD_ADAMS)
        return hs_check_fail("linear_solver", f, msg, len, "linear_solver \"fixed_point\" needs method \"adams\"");
    if (o->linear_solver == HS_LINSOL_KLU && mo->structure != HS_STRUCTURE_ELASTIC)
        return hs_check_fail("linear_solver", f, msg, len, "the KLU Jacobian exists for the elastic structure only");
    const struct {
        const char *name;
        double v, lo, hi;
        int lo_open, hi_open;
    } ranges[] = {
        {"rtol", o->rtol, 0.0, 1.0, 1, 1},
        {"atol_displacement", o->atol_displacement, 0.0, HUGE_VAL, 1, 1},
        {"atol_velocity", o->atol_velocity, 0.0, HUGE_VAL, 1, 1},
        {"atol_contact", o->atol_contact, 0.0, HUGE_VAL, 1, 1},
        {"rk4_step", o->rk4_step, 0.0, HUGE_VAL, 0, 1},
        {"event_tolerance", o->event_tolerance, 0.0, HUGE_VAL, 1, 1},
        /* the rigid-body start state is an asymptotic one (docs/integration.md, "Start") */
        {"t0", o->t0, 0.0, 1e-2, 0, 0},
        {"t_end", o->t_end, 0.0, HUGE_VAL, 1, 1},
        {"max_step", o->max_step, 0.0, HUGE_VAL, 0, 1},
        /* theta = x/R (run.h): the run ends at c = R theta_max, and c < R */
        {"max_contact_angle", o->max_contact_angle, 0.0, 1.0, 1, 1},
        {"contact_gap", o->contact_gap, 0.0, 1.0, 1, 1},
        {"capture_angle", o->capture_angle, 0.0, HS_PI / 2, 1, 1},
        {"entry_depth", o->entry_depth, 0.0, 1.0, 1, 1},
    };
    for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++)
        if (hs_check_range(ranges[i].v, ranges[i].lo, ranges[i].hi, ranges[i].lo_open, ranges[i].hi_open,
                           ranges[i].name, "1", f, msg, len))
            return HS_EINVAL;
    if (!(o->t0 < o->t_end))
        return hs_check_fail("t_end", f, msg, len, "t_end = %g must come after the start t0 = %g", o->t_end, o->t0);
    if (o->max_steps < 1)
        return hs_check_fail("max_steps", f, msg, len, "max_steps = %ld is out of range: it must be at least 1",
                             o->max_steps);
    if (o->max_order < 0 || o->max_order > 12)
        return hs_check_fail("max_order", f, msg, len,
                             "max_order = %d is out of range: it must lie in [1, 12] (or 0: CVODE's)", o->max_order);
    if (o->n_snapshot_times > 0 && o->snapshot_times == NULL)
        return hs_check_fail("snapshot_times", f, msg, len, "snapshot_times is NULL");
    if (o->n_probe_angles > HS_RUN_PROBES_MAX || (o->n_probe_angles > 0 && o->probe_angles == NULL))
        return hs_check_fail("probe_angles", f, msg, len, "%zu probe angles: at most %d, and not NULL",
                             o->n_probe_angles, HS_RUN_PROBES_MAX);
    for (size_t i = 0; i < o->n_snapshot_times; i++)
        if (!isfinite(o->snapshot_times[i]) || (i > 0 && !(o->snapshot_times[i] > o->snapshot_times[i - 1])))
            return hs_check_fail("snapshot_times", f, msg, len, "snapshot times must be finite and strictly ascending");
    return HS_SUCCESS;
}

int hs_run_options_check(const hs_run_options *opt, const hs_nondim *nd, const hs_model_options *mo, const char **field,
                         char *msg, size_t msglen)
{
    hs_run_options o = *opt;
    hs_run_options_resolve(&o, nd, mo);
    int s = check_common(&o, mo, field, msg, msglen);
    /* the rigid-body start (c = sqrt(6 R t0), docs/model.md) must lie inside the contact limit
     * c = R theta_max: beyond it the validity event function starts negative and never falls
     * through zero, and the run would go on past its limit without a word */
    if (!s && !(sqrt(6.0 * nd->R * o.t0) < nd->R * o.max_contact_angle))
        s = hs_check_fail("max_contact_angle", field, msg, msglen,
                          "the start's contact half-width sqrt(6 R t0) = %g h' is beyond the limit R max_contact_angle "
                          "= %g h': raise max_contact_angle or lower t0",
                          sqrt(6.0 * nd->R * o.t0), nd->R * o.max_contact_angle);
    if (!s && steppers[o.integrator]->check) s = steppers[o.integrator]->check(&o, nd, mo, field, msg, msglen);
    return s;
}

/* The paper's regimes (abstract, section 7): the wetting stops (U_c falls through 0) both when
 * the shell "does not enter the water" and when it "penetrates the liquid, but the size of the
 * contact region decreases before the shell reaches the bottom"; what tells them apart is how
 * deep the shell got, 1 - min_gap (docs/integration.md, "Regimes against the paper"). */
static hs_regime classify(const hs_run_options *o, const hs_model_options *mo, const hs_event *e, double min_gap)
{
    switch (e->kind) {
    case HS_EVENT_BOTTOM: return e->theta > o->capture_angle ? HS_REGIME_FLUID_CAPTURE : HS_REGIME_BOTTOM_CENTRE;
    case HS_EVENT_REVERSAL:
        /* in deep water there is no layer to enter: a shrinking contact is the body's exit */
        if (mo->flow == HS_FLOW_WAGNER) return HS_REGIME_REFLECTION;
        return 1.0 - min_gap < o->entry_depth ? HS_REGIME_NO_ENTRY : HS_REGIME_REFLECTION;
    case HS_EVENT_JET_BREAKDOWN: return HS_REGIME_NO_ENTRY;
    case HS_EVENT_VALIDITY: return HS_REGIME_VALIDITY_LIMIT;
    case HS_EVENT_END_TIME: return HS_REGIME_TIME_LIMIT;
    default: return HS_REGIME_FAILED;
    }
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* After the stepper: the observer's verdict, the regime, the final sample and the message. */
static void finish(hsi_run_ctx *ctx, double *y)
{
    hs_run_result *res = ctx->res;
    if (ctx->observer_stopped || ctx->interrupted) {
        res->end.kind = HS_EVENT_FAILURE;
        hs_error(res->message, sizeof res->message, 0, ctx->interrupted ? "interrupted" : "stopped by observer");
    }
    res->min_gap = ctx->min_gap;
    res->regime = classify(ctx->opt, hs_model_options_get(ctx->m), &res->end, ctx->min_gap);
    if (res->end.kind == HS_EVENT_FAILURE) return;
    /* the final sample: the state at the terminal event (unless a grid sample was there) */
    if (res->end.t != ctx->last_sample) hsi_run_sample(ctx, res->end.t, y);
    /* the force and the pressure at the end (the peak of a bottom contact), one right-hand side */
    if (hs_model_rhs(ctx->m, res->end.t, y, ctx->work) == HS_SUCCESS) {
        const hsi_point p = hsi_run_point(ctx, res->end.t, 2);
        hsi_run_note_point(ctx, &p, NULL);
    }
    if (res->message[0] == '\0')
        hs_error(res->message, sizeof res->message, 0, "%s at t = %.9g h'/V", hs_event_name(res->end.kind), res->end.t);
}

int hs_run(hs_model *m, const hs_run_options *opt, double sample_interval, hs_observer obs, void *obs_ctx, double *y,
           hs_run_result *res)
{
    memset(res, 0, sizeof *res);
    res->regime = HS_REGIME_FAILED;
    res->end.kind = HS_EVENT_FAILURE;
    hs_run_options *o = &res->options;
    *o = opt ? *opt : hs_run_options_default();
    hs_run_options_resolve(o, hs_model_nondim(m), hs_model_options_get(m));
    int s =
        hs_run_options_check(o, hs_model_nondim(m), hs_model_options_get(m), NULL, res->message, sizeof res->message);
    if (s) return s;
    if (!(sample_interval >= 0.0))
        return hs_error(res->message, sizeof res->message, HS_EINVAL, "sample interval must be >= 0");
    hsi_run_ctx ctx = hsi_run_context(m, o, sample_interval, obs, obs_ctx, res);
    ctx.work = malloc(ctx.n * sizeof *ctx.work);
    if (ctx.work == NULL || hsi_peaks_alloc(&ctx)) {
        free(ctx.work);
        return hs_error(res->message, sizeof res->message, HS_ENOMEM, "out of memory");
    }
    if (o->y0)
        memcpy(y, o->y0, ctx.n * sizeof *y);
    else
        hs_model_rigid_start(m, o->t0, y);
    double g0[HS_NROOTS];
    double lowest;
    if (hs_model_kinematics(m, o->t0, y) == HS_SUCCESS && hsi_event_values(m, o, g0, &lowest) == HS_SUCCESS)
        hsi_run_note_gap(&ctx, lowest);
    if (hs_model_rhs(m, o->t0, y, ctx.work) == HS_SUCCESS) {
        const hsi_point p = hsi_run_point(&ctx, o->t0, 2);
        hsi_run_note_point(&ctx, &p, y);
    }
    const double w0 = wall_now();
    if (hsi_run_sample(&ctx, o->t0, y)) {
        res->end = (hs_event){.kind = HS_EVENT_FAILURE, .t = o->t0};
        hs_error(res->message, sizeof res->message, 0, "%s at the start state",
                 ctx.observer_stopped ? "stopped by observer" : "model not evaluable");
        hsi_peaks_free(&ctx);
        free(ctx.work);
        return HS_SUCCESS;
    }
    s = steppers[o->integrator]->run(&ctx, o->t0, y);
    res->stats.wall_seconds = wall_now() - w0;
    finish(&ctx, y);
    hsi_peaks_finish(&ctx);
    hsi_peaks_free(&ctx);
    free(ctx.work);
    return s;
}
