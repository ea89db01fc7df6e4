#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hydroshell/error.h"
#include "hydroshell/run.h"
#include "hydroshell/shell.h"
#include "run_impl.h"

hs_run_options hs_run_options_default(void)
{
    hs_run_options o;
    memset(&o, 0, sizeof o);
    o.integrator = HS_INTEGRATOR_CVODE;
    /* Adams with fixed-point iteration: the fastest CVODE configuration measured on both
     * reference cases (benchmarks/README.md); every method is limited by the undamped membrane
     * modes, and fixed point spends nothing on Jacobians. */
    o.method = HS_METHOD_ADAMS;
    o.linear_solver = HS_LINSOL_FIXED_POINT;
    o.rtol = 1e-8;
    o.atol_displacement = 1e-12;
    o.atol_velocity = 1e-10;
    o.atol_contact = 1e-10;
    o.stability_limit_detection = 1;
    o.max_steps = 1000000;
    o.rk4_step = 0.0;
    o.event_tolerance = 1e-13;
    o.t0 = 0.0;
    o.t_end = 100.0;
    o.max_contact_angle = 80.0 * 3.14159265358979323846 / 180.0;
    o.contact_gap = 1e-3;
    o.capture_angle = 1e-4;
    o.entry_depth = 0.3;
    return o;
}

static int validate(const hs_model *m, const hs_run_options *o, char *msg, size_t len)
{
    if (o->integrator != HS_INTEGRATOR_CVODE && o->integrator != HS_INTEGRATOR_RK4)
        return hs_error(msg, len, HS_EINVAL, "unknown integrator");
    if (o->method != HS_METHOD_BDF && o->method != HS_METHOD_ADAMS)
        return hs_error(msg, len, HS_EINVAL, "unknown method");
    if (o->linear_solver == HS_LINSOL_FIXED_POINT && o->method != HS_METHOD_ADAMS)
        return hs_error(msg, len, HS_EINVAL, "fixed-point iteration requires method adams");
    if (o->linear_solver == HS_LINSOL_KLU &&
        hs_model_options_get(m)->structure != HS_STRUCTURE_ELASTIC)
        return hs_error(msg, len, HS_EINVAL, "the KLU Jacobian exists for the elastic structure only");
    if (o->linear_solver < HS_LINSOL_DENSE || o->linear_solver > HS_LINSOL_FIXED_POINT)
        return hs_error(msg, len, HS_EINVAL, "unknown linear solver");
    if (!(o->rtol > 0.0 && o->rtol < 1.0)) return hs_error(msg, len, HS_EINVAL, "rtol must lie in (0, 1)");
    if (!(o->atol_displacement > 0.0) || !(o->atol_velocity > 0.0) || !(o->atol_contact > 0.0))
        return hs_error(msg, len, HS_EINVAL, "absolute tolerances must be positive");
    if (o->integrator == HS_INTEGRATOR_RK4 && !(o->rk4_step >= 0.0))
        return hs_error(msg, len, HS_EINVAL, "rk4_step must be positive (or 0: automatic)");
    if (!(o->t0 >= 0.0) || !(o->t_end > 0.0) || !(o->max_step >= 0.0))
        return hs_error(msg, len, HS_EINVAL, "t0 >= 0, t_end > 0 and max_step >= 0 required");
    if (!(o->max_contact_angle > 0.0 && o->max_contact_angle < 1.5707963267948966))
        return hs_error(msg, len, HS_EINVAL, "max_contact_angle must lie in (0, 90 deg)");
    if (!(o->contact_gap > 0.0 && o->contact_gap < 1.0))
        return hs_error(msg, len, HS_EINVAL, "contact_gap must lie in (0, 1) (units of h')");
    if (!(o->capture_angle > 0.0)) return hs_error(msg, len, HS_EINVAL, "capture_angle must be positive");
    if (!(o->entry_depth > 0.0 && o->entry_depth < 1.0))
        return hs_error(msg, len, HS_EINVAL, "entry_depth must lie in (0, 1) (units of h')");
    if (o->max_steps < 1) return hs_error(msg, len, HS_EINVAL, "max_steps must be positive");
    if (o->n_snapshot_times > 0 && o->snapshot_times == NULL)
        return hs_error(msg, len, HS_EINVAL, "snapshot_times is NULL");
    for (size_t i = 0; i < o->n_snapshot_times; i++)
        if (!isfinite(o->snapshot_times[i]) || (i > 0 && !(o->snapshot_times[i] > o->snapshot_times[i - 1])))
            return hs_error(msg, len, HS_EINVAL, "snapshot times must be finite and strictly ascending");
    return HS_SUCCESS;
}

/* The automatic RK4 step, and the refusal of one beyond the stability limit (run.h). The rigid
 * circle has no modes: its automatic step is 1e-4 h'/V (c ~ sqrt(t) is the only scale). */
static int rk4_step_for(const hs_model *m, hs_run_options *o, char *msg, size_t len)
{
    if (hs_model_options_get(m)->structure != HS_STRUCTURE_ELASTIC) {
        if (o->rk4_step == 0.0) o->rk4_step = 1e-4;
        return HS_SUCCESS;
    }
    const double w = hs_shell_max_frequency(hs_model_nondim(m));
    if (o->rk4_step == 0.0) o->rk4_step = HS_RK4_AUTO / w;
    if (o->rk4_step * w > HS_RK4_STABILITY_LIMIT)
        return hs_error(msg, len, HS_EINVAL,
                        "rk4_step %.4g h'/V is beyond RK4's stability limit %.4g h'/V (2 sqrt(2) / omega_max, "
                        "omega_max = %.5g for %d modes); use a smaller step or 0 (automatic: %.4g)",
                        o->rk4_step, HS_RK4_STABILITY_LIMIT / w, w, hs_model_nondim(m)->modes, HS_RK4_AUTO / w);
    return HS_SUCCESS;
}

int hs_run_sample(hs_run_ctx *ctx, double t, const double *y)
{
    ctx->last_sample = t;
    if (ctx->obs == NULL) return 0;
    if (hs_model_rhs(ctx->m, t, y, ctx->work)) return 1;
    if (ctx->obs(ctx->obs_ctx, t, y, ctx->m)) {
        ctx->observer_stopped = 1;
        return 1;
    }
    return 0;
}

static double snapshot_time(const hs_run_ctx *ctx)
{
    const hs_run_options *o = ctx->opt;
    return ctx->next_snapshot < o->n_snapshot_times ? o->snapshot_times[ctx->next_snapshot]
                                                     : (double)INFINITY;
}

int hs_run_output(hs_run_ctx *ctx, double t, const double *y)
{
    const int sample = t == ctx->next_sample_grid, snapshot = t == snapshot_time(ctx);
    if (sample && hs_run_sample(ctx, t, y)) return 1;
    if (snapshot && ctx->opt->snapshot_observer) {
        /* a sample taken here has already put the model at (t, y) */
        if (!(sample && ctx->obs) && hs_model_rhs(ctx->m, t, y, ctx->work)) return 1;
        if (ctx->opt->snapshot_observer(ctx->obs_ctx, t, y, ctx->m)) {
            ctx->observer_stopped = 1;
            return 1;
        }
    }
    if (sample) {
        /* k * interval rather than repeated addition, so the grid does not drift */
        ctx->next_sample_grid = (floor(t / ctx->sample_interval + 0.5) + 1.0) * ctx->sample_interval;
    }
    while (snapshot_time(ctx) <= t) ctx->next_snapshot++;
    ctx->next_out = fmin(ctx->next_sample_grid, snapshot_time(ctx));
    return 0;
}

void hs_run_note_gap(hs_run_ctx *ctx, const double *g)
{
    const double H = g[HS_ROOT_BOTTOM] + ctx->opt->contact_gap;
    if (H < ctx->min_gap) ctx->min_gap = H;
}

hs_event hs_run_event_from_roots(hs_run_ctx *ctx, const int *found, double t, const double *y)
{
    static const struct {
        int root;
        hs_event_kind kind;
    } order[] = {{HS_ROOT_BOTTOM, HS_EVENT_BOTTOM},
                 {HS_ROOT_REVERSAL, HS_EVENT_REVERSAL},
                 {HS_ROOT_JET, HS_EVENT_JET_BREAKDOWN},
                 {HS_ROOT_VALIDITY, HS_EVENT_VALIDITY}};
    hs_event e = {HS_EVENT_NONE, t, 0.0, 0.0};
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
        if (found[order[i].root]) {
            e.kind = order[i].kind;
            break;
        }
    const double R = hs_model_nondim(ctx->m)->R;
    if (hs_model_kinematics(ctx->m, t, y) == HS_SUCCESS) {
        double xm, H;
        hs_model_gap_minimum(ctx->m, &xm, &H);
        if (H < ctx->min_gap) ctx->min_gap = H;
        e.x = e.kind == HS_EVENT_BOTTOM ? xm : hs_model_flow(ctx->m)->c;
    }
    e.theta = e.x / R;
    return e;
}

/* The paper's regimes (abstract, section 7): the wetting stops (U_c falls through 0) both when
 * the shell "does not enter the water" and when it "penetrates the liquid, but the size of the
 * contact region decreases before the shell reaches the bottom"; what tells them apart is how
 * deep the shell got, 1 - min_gap (docs/integration.md, "Regimes against the paper"). */
static hs_regime classify(const hs_run_options *o, const hs_event *e, double min_gap)
{
    switch (e->kind) {
    case HS_EVENT_BOTTOM:
        return e->theta > o->capture_angle ? HS_REGIME_FLUID_CAPTURE : HS_REGIME_BOTTOM_CENTRE;
    case HS_EVENT_REVERSAL: return 1.0 - min_gap < o->entry_depth ? HS_REGIME_NO_ENTRY : HS_REGIME_REFLECTION;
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

int hs_run(hs_model *m, const hs_run_options *opt, double sample_interval, hs_observer obs,
           void *obs_ctx, double *y, hs_run_result *res)
{
    memset(res, 0, sizeof *res);
    res->regime = HS_REGIME_FAILED;
    res->end.kind = HS_EVENT_FAILURE;
    hs_run_options o = opt ? *opt : hs_run_options_default();
    int s = validate(m, &o, res->message, sizeof res->message);
    if (s) return s;
    if (o.integrator == HS_INTEGRATOR_RK4) {
        s = rk4_step_for(m, &o, res->message, sizeof res->message);
        if (s) return s;
        res->rk4_step = o.rk4_step;
    }
    if (!(sample_interval >= 0.0))
        return hs_error(res->message, sizeof res->message, HS_EINVAL, "sample interval must be >= 0");
    const double t0 = o.t0 > 0.0 ? o.t0 : HS_T0_DEFAULT;
    if (!(t0 < o.t_end)) return hs_error(res->message, sizeof res->message, HS_EINVAL, "t0 must precede t_end");
    res->t0 = t0;
    hs_run_ctx ctx = {0};
    ctx.m = m;
    ctx.opt = &o;
    ctx.obs = obs;
    ctx.obs_ctx = obs_ctx;
    ctx.sample_interval = sample_interval;
    ctx.next_sample_grid = sample_interval > 0.0 ? (floor(t0 / sample_interval) + 1.0) * sample_interval
                                                 : (double)INFINITY;
    while (snapshot_time(&ctx) <= t0) ctx.next_snapshot++;
    ctx.next_out = fmin(ctx.next_sample_grid, snapshot_time(&ctx));
    ctx.n = hs_model_layout(m).size;
    ctx.res = res;
    ctx.min_gap = (double)INFINITY;
    ctx.work = malloc(ctx.n * sizeof *ctx.work);
    if (ctx.work == NULL) return hs_error(res->message, sizeof res->message, HS_ENOMEM, "out of memory");
    hs_model_rigid_start(m, t0, y);
    double g0[HS_NROOTS];
    if (hs_event_functions(m, &o, t0, y, g0) == HS_SUCCESS) hs_run_note_gap(&ctx, g0);
    const hs_stepper_type *st = o.integrator == HS_INTEGRATOR_RK4 ? &hs_stepper_rk4 : &hs_stepper_cvode;
    const double w0 = wall_now();
    if (hs_run_sample(&ctx, t0, y)) {
        res->end = (hs_event){HS_EVENT_FAILURE, t0, 0, 0};
        hs_error(res->message, sizeof res->message, 0, "%s at the start state",
                 ctx.observer_stopped ? "stopped by observer" : "model not evaluable");
        free(ctx.work);
        return HS_SUCCESS;
    }
    s = st->run(&ctx, t0, y);
    res->stats.wall_seconds = wall_now() - w0;
    if (ctx.observer_stopped) {
        res->end.kind = HS_EVENT_FAILURE;
        hs_error(res->message, sizeof res->message, 0, "stopped by observer");
    }
    res->min_gap = ctx.min_gap;
    res->regime = classify(&o, &res->end, ctx.min_gap);
    if (res->end.kind != HS_EVENT_FAILURE && !ctx.observer_stopped) {
        /* the final sample: the state at the terminal event (unless a grid sample was there) */
        if (res->end.t != ctx.last_sample) hs_run_sample(&ctx, res->end.t, y);
        if (res->message[0] == '\0')
            hs_error(res->message, sizeof res->message, 0, "%s at t = %.9g h'/V", hs_event_name(res->end.kind),
                     res->end.t);
    }
    free(ctx.work);
    return s;
}
