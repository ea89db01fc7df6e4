/* The paper's method: classical fourth-order Runge-Kutta with a fixed step, kept as the
 * reference. Events: a sign change of an event function over a step (falling through zero, as
 * in CVODE) is located inside the step by bisection on the step length, each trial point being
 * one RK4 step of that length from the step's start (so located states are as accurate as the
 * steps themselves), to opt->event_tolerance in time.
 * Samples inside a step come from the cubic Hermite interpolant of its two ends and their
 * derivatives (both computed anyway), so they cost no right-hand side.
 * The start is singular (c ~ sqrt(t)), so no fixed step can leave t0 = 1e-6: the steps are
 * kappa t until that reaches the user's step h, then fixed, with kappa = min(0.05, 50 h) so
 * that the start's error also falls like h^4 and the method stays fourth order overall. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/shell.h"
#include "run_impl.h"

typedef struct rk4_work {
    hs_model *m;
    size_t n;
    double *k1, *k2, *k3, *k4, *tmp;
    long rhs, roots;
} rk4_work;

/* y1 = RK4 step of length h from (t, y) with k1 = F(t, y) given. */
static int rk4_step(rk4_work *w, double t, const double *y, const double *k1, double h, double *y1)
{
    const size_t n = w->n;
    int s;
    for (size_t i = 0; i < n; i++) w->tmp[i] = y[i] + 0.5 * h * k1[i];
    if ((s = hs_model_rhs(w->m, t + 0.5 * h, w->tmp, w->k2))) return s;
    for (size_t i = 0; i < n; i++) w->tmp[i] = y[i] + 0.5 * h * w->k2[i];
    if ((s = hs_model_rhs(w->m, t + 0.5 * h, w->tmp, w->k3))) return s;
    for (size_t i = 0; i < n; i++) w->tmp[i] = y[i] + h * w->k3[i];
    if ((s = hs_model_rhs(w->m, t + h, w->tmp, w->k4))) return s;
    w->rhs += 3;
    for (size_t i = 0; i < n; i++) y1[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * (w->k2[i] + w->k3[i]) + w->k4[i]);
    return HS_SUCCESS;
}

/* The cubic Hermite interpolant of the step from (y0, f0) to (y1, f1) at the fraction theta:
 * dense output from what the step computed anyway (no right-hand side). Its error is O(h^4)
 * and does not accumulate, so sampled values stay fourth order (test `integrate`). */
static void hermite(size_t n, double theta, double h, const double *y0, const double *y1, const double *f0,
                    const double *f1, double *y)
{
    const double t2 = theta * theta, t3 = t2 * theta;
    const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = (t3 - 2.0 * t2 + theta) * h;
    const double h01 = -2.0 * t3 + 3.0 * t2, h11 = (t3 - t2) * h;
    for (size_t i = 0; i < n; i++) y[i] = h00 * y0[i] + h10 * f0[i] + h01 * y1[i] + h11 * f1[i];
}

static int roots_at(rk4_work *w, const hs_run_options *o, double t, const double *y, double *g)
{
    w->roots++;
    return hs_event_functions(w->m, o, t, y, g);
}

/* Bisection for root r inside [0, h] of the step from (t, y): g_r(0) > 0 >= g_r(h). */
static int locate(rk4_work *w, const hs_run_options *o, int r, double t, const double *y, const double *k1, double h,
                  double *s_out, double *ys)
{
    double lo = 0.0, hi = h, g[HS_NROOTS];
    while (hi - lo > o->event_tolerance * fmax(1.0, t)) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        int s = rk4_step(w, t, y, k1, mid, ys);
        if (!s) s = roots_at(w, o, t + mid, ys, g);
        if (s) return s;
        if (g[r] > 0.0)
            lo = mid;
        else
            hi = mid;
    }
    *s_out = hi;
    return rk4_step(w, t, y, k1, hi, ys);
}

/* The step's Hermite interpolant as the peaks' continuous extension. */
typedef struct rk4_dense {
    size_t n;
    double h;
    const double *y0, *y1, *f0, *f1;
} rk4_dense;

static void dense_peaks(void *d, double sigma, double *y)
{
    const rk4_dense *r = d;
    hermite(r->n, sigma, r->h, r->y0, r->y1, r->f0, r->f1, y);
}

static int run_rk4(hsi_run_ctx *ctx, double t0, double *y)
{
    const hs_run_options *o = ctx->opt;
    hs_run_result *res = ctx->res;
    const size_t n = ctx->n;
    rk4_work w = {.m = ctx->m, .n = n};
    double *block = malloc(9 * n * sizeof *block);
    if (block == NULL) return HS_ENOMEM;
    w.k1 = block;
    w.k2 = block + n;
    w.k3 = block + 2 * n;
    w.k4 = block + 3 * n;
    w.tmp = block + 4 * n;
    double *y1 = block + 5 * n, *ys = block + 6 * n, *ye = block + 7 * n, *k1_next = block + 8 * n;
    double g0[HS_NROOTS], g1[HS_NROOTS], low0, low1;
    double t = t0;
    long steps = 0;
    const double kappa = fmin(0.05, 50.0 * o->rk4_step);
    int s = hs_model_rhs(ctx->m, t, y, w.k1);
    w.rhs++;
    w.roots++;
    if (!s) s = hsi_event_values(ctx->m, o, g0, &low0);
    int ended = 0;
    while (!s) {
        if (hsi_run_interrupted(ctx)) break;
        if (steps >= o->max_steps) {
            snprintf(res->message, sizeof res->message, "RK4: max_steps (%ld) reached at t = %.9g", o->max_steps, t);
            break;
        }
        const double h = fmin(fmin(o->rk4_step, kappa * t), o->t_end - t);
        s = rk4_step(&w, t, y, w.k1, h, y1);
        /* F at the step's end is the next step's k1; the event functions reuse its kinematics */
        if (!s) s = hs_model_rhs(ctx->m, t + h, y1, k1_next);
        if (!s) {
            w.rhs++;
            w.roots++;
            s = hsi_event_values(ctx->m, o, g1, &low1);
        }
        if (s) {
            snprintf(res->message, sizeof res->message,
                     "RK4: state left the model inside the step from t = %.9g (%s); reduce rk4_step", t,
                     hs_strerror(s));
            break;
        }
        /* the step's end as F there left the model, before the event location moves it */
        const hsi_point p1 = hsi_run_point(ctx, t + h, 2);
        /* earliest falling crossing inside the step */
        double t_event = (double)INFINITY;
        int found[HS_NROOTS] = {0};
        for (int r = 0; r < HS_NROOTS; r++) {
            if (!(g0[r] > 0.0 && g1[r] <= 0.0)) continue;
            double sr;
            if ((s = locate(&w, o, r, t, y, w.k1, h, &sr, ys))) break;
            if (t + sr < t_event) {
                t_event = t + sr;
                memcpy(ye, ys, n * sizeof *ye);
                memset(found, 0, sizeof found);
            }
            if (t + sr == t_event) found[r] = 1;
        }
        if (s) {
            snprintf(res->message, sizeof res->message, "RK4: event location failed near t = %.9g", t);
            break;
        }
        /* samples inside the step (before the event), from the step's dense output */
        const double t_stop = fmin(t_event, t + h);
        while (ctx->next_out <= t_stop) {
            hermite(n, (ctx->next_out - t) / h, h, y, y1, w.k1, k1_next, ys);
            if (hsi_run_output(ctx, ctx->next_out, ys)) {
                s = HS_EINVAL;
                break;
            }
        }
        if (s) break;
        steps++;
        rk4_dense dd = {.n = n, .h = h, .y0 = y, .y1 = y1, .f0 = w.k1, .f1 = k1_next};
        if (isfinite(t_event)) {
            hsi_run_note_step(ctx, t, h, (t_event - t) / h, y, ye, dense_peaks, &dd);
            hsi_run_end(ctx, found, HS_EVENT_NONE, t_event, ye, y);
            ended = 1;
            break;
        }
        hsi_run_note_step(ctx, t, h, 1.0, y, y1, dense_peaks, &dd);
        hsi_run_note_point(ctx, &p1, NULL);
        t += h;
        memcpy(y, y1, n * sizeof *y);
        memcpy(g0, g1, sizeof g0);
        low0 = low1;
        hsi_run_note_gap(ctx, low0);
        memcpy(w.k1, k1_next, n * sizeof *w.k1);
        if (t >= o->t_end) {
            hsi_run_end(ctx, NULL, HS_EVENT_END_TIME, t, y, y);
            ended = 1;
            break;
        }
    }
    if (!ended) hsi_run_end(ctx, NULL, HS_EVENT_FAILURE, t, y, y);
    res->stats.steps = steps;
    res->stats.rhs_evals = w.rhs;
    res->stats.root_evals = w.roots;
    free(block);
    return HS_SUCCESS;
}

/* The automatic step, and the refusal of one beyond the stability limit (run.h). The rigid
 * circle has no modes: its automatic step is 1e-4 h'/V (c ~ sqrt(t) is the only scale). */
static void resolve_rk4(hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo)
{
    if (o->rk4_step != 0.0) return;
    o->rk4_step = mo->structure == HS_STRUCTURE_ELASTIC ? HS_RK4_AUTO / hs_shell_max_frequency(nd) : 1e-4;
}

static int check_rk4(const hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo, const char **field,
                     char *msg, size_t len)
{
    if (mo->structure != HS_STRUCTURE_ELASTIC) return HS_SUCCESS;
    const double w = hs_shell_max_frequency(nd);
    if (o->rk4_step * w > HS_RK4_STABILITY_LIMIT)
        return hs_check_fail("rk4_step", field, msg, len,
                             "rk4_step %.4g h'/V is beyond RK4's stability limit %.4g h'/V (2 sqrt(2) / omega_max, "
                             "omega_max = %.5g for %d modes); use a smaller step or 0 (automatic: %.4g)",
                             o->rk4_step, HS_RK4_STABILITY_LIMIT / w, w, nd->modes, HS_RK4_AUTO / w);
    return HS_SUCCESS;
}

const hsi_stepper hsi_stepper_rk4 = {.name = "rk4", .resolve = resolve_rk4, .check = check_rk4, .run = run_rk4};
