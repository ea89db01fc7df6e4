/* The run's context as the integrators see it (run_impl.h): the interrupt, the samples and
 * snapshots due, the lowest gap, and the end of a run with its terminal event. run.c makes the
 * context and judges the regime; the integrators only call in here, so that neither calls
 * back into the other. */
#include <math.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/run.h"
#include "run_impl.h"

static double snapshot_time(const hsi_run_ctx *ctx);

/* The context of a run from the resolved options: the sample grid and snapshot cursor start
 * after t0. */
hsi_run_ctx hsi_run_context(hs_model *m, const hs_run_options *o, double sample_interval, hs_observer obs,
                            void *obs_ctx, hs_run_result *res)
{
    hsi_run_ctx ctx = {
        .m = m,
        .opt = o,
        .obs = obs,
        .obs_ctx = obs_ctx,
        .sample_interval = sample_interval,
        .next_sample_grid =
            sample_interval > 0.0 ? (floor(o->t0 / sample_interval) + 1.0) * sample_interval : (double)HUGE_VAL,
        .n = hs_model_layout(m).size,
        .res = res,
        .min_gap = (double)HUGE_VAL,
    };
    while (snapshot_time(&ctx) <= o->t0) ctx.next_snapshot++;
    ctx.next_out = fmin(ctx.next_sample_grid, snapshot_time(&ctx));
    return ctx;
}

int hsi_run_interrupted(hsi_run_ctx *ctx)
{
    if (ctx->opt->interrupt && *ctx->opt->interrupt) ctx->interrupted = 1;
    return ctx->interrupted;
}

int hsi_run_sample(hsi_run_ctx *ctx, double t, const double *y)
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

static double snapshot_time(const hsi_run_ctx *ctx)
{
    const hs_run_options *o = ctx->opt;
    return ctx->next_snapshot < o->n_snapshot_times ? o->snapshot_times[ctx->next_snapshot] : (double)HUGE_VAL;
}

int hsi_run_output(hsi_run_ctx *ctx, double t, const double *y)
{
    const int sample = t == ctx->next_sample_grid, snapshot = t == snapshot_time(ctx);
    if (sample && hsi_run_sample(ctx, t, y)) return 1;
    if (ctx->pk.at_outputs && ((sample && ctx->obs) || hs_model_kinematics(ctx->m, t, y) == HS_SUCCESS)) {
        /* an observer's sample has evaluated F here */
        const hsi_point p = hsi_run_point(ctx, t, sample && ctx->obs ? 2 : 0);
        hsi_run_note_point(ctx, &p, y);
    }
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

void hsi_run_note_gap(hsi_run_ctx *ctx, double lowest)
{
    if (lowest < ctx->min_gap) ctx->min_gap = lowest;
}

void hsi_run_end(hsi_run_ctx *ctx, const int *found, hs_event_kind kind, double t, const double *yt, double *y)
{
    static const struct {
        int root;
        hs_event_kind kind;
    } order[] = {{HS_ROOT_BOTTOM, HS_EVENT_BOTTOM},
                 {HS_ROOT_REVERSAL, HS_EVENT_REVERSAL},
                 {HS_ROOT_JET, HS_EVENT_JET_BREAKDOWN},
                 {HS_ROOT_VALIDITY, HS_EVENT_VALIDITY}};
    if (yt != y) memcpy(y, yt, ctx->n * sizeof *y);
    hs_event e = {.kind = kind, .t = t};
    if (found == NULL) {
        if (kind == HS_EVENT_END_TIME && hs_model_kinematics(ctx->m, t, y) == HS_SUCCESS) {
            const hsi_point p = hsi_run_point(ctx, t, 0);
            hsi_run_note_point(ctx, &p, y);
        }
        ctx->res->end = e;
        return;
    }
    e.kind = HS_EVENT_NONE;
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
        if (found[order[i].root]) {
            e.kind = order[i].kind;
            break;
        }
    if (hs_model_kinematics(ctx->m, t, y) == HS_SUCCESS) {
        double xm, H;
        hs_model_gap_minimum(ctx->m, &xm, &H);
        if (H < ctx->min_gap) ctx->min_gap = H;
        const hsi_point p = hsi_run_point(ctx, t, 0);
        hsi_run_note_point(ctx, &p, y);
        e.x = e.kind == HS_EVENT_BOTTOM ? xm : hs_model_flow(ctx->m)->c;
    }
    e.theta = e.x / hs_model_nondim(ctx->m)->R;
    ctx->res->end = e;
}
