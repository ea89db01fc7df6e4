/* A run's peaks, tracked during the integration (run.h, hs_run_peaks; docs/integration.md,
 * "Peaks"). The strains at the probes and a_2 are linear forms of (a, b): their values need only
 * the state, their rates only the velocities the state holds, so an extremum inside a step is
 * the root of a rate on the step's continuous extension, found as the events are, with no
 * right-hand side. The margin, the force and the centre pressure come from the model's point
 * where the integrator has evaluated it anyway (step ends). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/run.h"
#include "hydroshell/shell.h"
#include "hydroshell/strain.h"
#include "run_impl.h"

static const hs_extreme unseen = {(double)NAN, (double)NAN};

int hsi_peaks_alloc(hsi_run_ctx *ctx)
{
    hsi_peaks *pk = &ctx->pk;
    hs_run_peaks *out = &ctx->res->peaks;
    *out = (hs_run_peaks){.n_probes = ctx->opt->n_probe_angles,
                          .margin = unseen,
                          .ovalisation = unseen,
                          .force = unseen,
                          .centre_pressure = unseen,
                          .contact = unseen,
                          .mode_tail = (double)NAN};
    for (size_t i = 0; i < HS_RUN_PROBES_MAX; i++)
        out->inner_max[i] = out->inner_min[i] = out->outer_max[i] = out->outer_min[i] = unseen;
    memset(pk, 0, sizeof *pk);
    if (hs_model_options_get(ctx->m)->structure != HS_STRUCTURE_ELASTIC) return HS_SUCCESS;
    const hs_nondim *nd = hs_model_nondim(ctx->m);
    const hs_layout l = hs_model_layout(ctx->m);
    const size_t N = (size_t)nd->modes;
    pk->np = ctx->opt->n_probe_angles;
    pk->nc = 2 * N + 1;
    pk->nf = 2 * pk->np + (N >= 2);
    pk->w_max = hs_shell_max_frequency(nd);
    if (N >= 2) {
        pk->mode_amp = calloc(N + 1, sizeof *pk->mode_amp);
        if (pk->mode_amp == NULL) return HS_ENOMEM;
        pk->modes = N;
    }
    if (pk->nf == 0) return HS_SUCCESS;
    double *p = calloc(pk->nf * pk->nc + 5 * pk->nf + 2 * ctx->n, sizeof *p);
    if (p == NULL) return HS_ENOMEM;
    pk->coef = p;
    pk->d0 = p + pk->nf * pk->nc;
    pk->d1 = pk->d0 + pk->nf;
    pk->v = pk->d1 + pk->nf;
    pk->v0 = pk->v + pk->nf;
    pk->v1 = pk->v0 + pk->nf;
    pk->ys = pk->v1 + pk->nf;
    /* the forms' coefficients are hs_strain_at of the unit states, so that they are the
     * series' strains term by term */
    double *e = pk->ys + ctx->n;
    for (size_t k = 0; k < pk->nc; k++) {
        const size_t at = k <= N ? l.a + k : l.b + (k - N - 1);
        e[at] = 1.0;
        for (size_t i = 0; i < pk->np; i++) {
            const hs_strain s = hs_strain_at(nd, &l, e, ctx->opt->probe_angles[i]);
            pk->coef[(2 * i) * pk->nc + k] = s.inner;
            pk->coef[(2 * i + 1) * pk->nc + k] = s.outer;
        }
        e[at] = 0.0;
    }
    if (N >= 2) pk->coef[(pk->nf - 1) * pk->nc + 2] = 1.0;
    return HS_SUCCESS;
}

void hsi_peaks_free(hsi_run_ctx *ctx)
{
    free(ctx->pk.coef);
    ctx->pk.coef = NULL;
    free(ctx->pk.mode_amp);
    ctx->pk.mode_amp = NULL;
}

/* The modes' amplitudes at y, for the tail: the step ends are enough for an indicator whose
 * limit is a share, not a value to the integration's accuracy. */
static void note_modes(hsi_run_ctx *ctx, const double *y)
{
    hsi_peaks *pk = &ctx->pk;
    if (pk->modes == 0) return;
    const hs_layout l = hs_model_layout(ctx->m);
    for (size_t n = 1; n <= pk->modes; n++) {
        const double v = fmax(fabs(y[l.a + n]), fabs(y[l.b + n - 1]));
        if (v > pk->mode_amp[n]) pk->mode_amp[n] = v;
    }
}

void hsi_peaks_finish(hsi_run_ctx *ctx)
{
    const hsi_peaks *pk = &ctx->pk;
    if (pk->modes == 0) return;
    const size_t N = pk->modes, top = N - N / 4;
    double all = 0.0, tail = 0.0;
    for (size_t n = 2; n <= N; n++) {
        /* n^2: the strains follow the curvature, n^2 a_n of each mode (strain.h) */
        const double v = (double)(n * n) * pk->mode_amp[n];
        all = fmax(all, v);
        if (n >= top) tail = fmax(tail, v);
    }
    ctx->res->peaks.mode_tail = all > 0.0 ? tail / all : (double)NAN;
}

/* The forms at y (rate: 0, values of the displacements; 1, rates from the velocities). */
static void forms(const hsi_run_ctx *ctx, const double *y, int rate, double *out)
{
    const hsi_peaks *pk = &ctx->pk;
    const hs_layout l = hs_model_layout(ctx->m);
    const size_t N = (pk->nc - 1) / 2;
    const double *a = y + (rate ? l.da : l.a), *b = y + (rate ? l.db : l.b);
    for (size_t f = 0; f < pk->nf; f++) {
        const double *c = pk->coef + f * pk->nc;
        double s = 0.0;
        for (size_t k = 0; k <= N; k++) s += c[k] * a[k];
        for (size_t k = 0; k < N; k++) s += c[N + 1 + k] * b[k];
        out[f] = s;
    }
}

static void keep_max(hs_extreme *x, double v, double t)
{
    if (isfinite(v) && !(v <= x->value)) *x = (hs_extreme){v, t};
}

static void keep_min(hs_extreme *x, double v, double t)
{
    if (isfinite(v) && !(v >= x->value)) *x = (hs_extreme){v, t};
}

/* The records form f's values are measured against: its largest and smallest so far. */
static void records(const hsi_run_ctx *ctx, size_t f, double *hi, double *lo)
{
    const hs_run_peaks *out = &ctx->res->peaks;
    const size_t i = f / 2;
    if (i >= ctx->pk.np) {
        /* |a_2|: either sign's extremum can be the record */
        *hi = out->ovalisation.value, *lo = -out->ovalisation.value;
    } else if (f % 2 == 0) {
        *hi = out->inner_max[i].value, *lo = out->inner_min[i].value;
    } else {
        *hi = out->outer_max[i].value, *lo = out->outer_min[i].value;
    }
}

/* Form f's value v at t, as a candidate for its largest and smallest. */
static void note_form(hsi_run_ctx *ctx, size_t f, double v, double t)
{
    hs_run_peaks *out = &ctx->res->peaks;
    const size_t i = f / 2;
    if (i >= ctx->pk.np) {
        keep_max(&out->ovalisation, fabs(v), t);
    } else if (f % 2 == 0) {
        keep_max(&out->inner_max[i], v, t);
        keep_min(&out->inner_min[i], v, t);
    } else {
        keep_max(&out->outer_max[i], v, t);
        keep_min(&out->outer_min[i], v, t);
    }
}

hsi_point hsi_run_point(const hsi_run_ctx *ctx, double t, int evaluated)
{
    hsi_point p = {.t = t, .margin = (double)NAN, .force = (double)NAN, .centre_pressure = (double)NAN};
    const hs_flow *fl = hs_model_flow(ctx->m);
    p.margin = fl->c * fl->c_dot / (3.0 * hs_model_nondim(ctx->m)->R);
    p.contact = fl->c;
    double v;
    if (evaluated >= 1 && hs_model_force(ctx->m, &v) == HS_SUCCESS) p.force = v;
    if (evaluated >= 2 && hs_model_pressure(ctx->m, 0.0, &v) == HS_SUCCESS) p.centre_pressure = v;
    return p;
}

void hsi_run_note_point(hsi_run_ctx *ctx, const hsi_point *p, const double *y)
{
    hs_run_peaks *out = &ctx->res->peaks;
    keep_min(&out->margin, p->margin, p->t);
    keep_max(&out->force, p->force, p->t);
    keep_max(&out->centre_pressure, p->centre_pressure, p->t);
    keep_max(&out->contact, p->contact, p->t);
    if (y != NULL) note_modes(ctx, y);
    if (y == NULL || ctx->pk.nf == 0) return;
    forms(ctx, y, 0, ctx->pk.v);
    for (size_t f = 0; f < ctx->pk.nf; f++) note_form(ctx, f, ctx->pk.v[f], p->t);
}

/* The root of form f's rate inside (lo, hi) (fractions of the step), r(lo) and r(hi) of
 * opposite signs, by the Illinois variant of regula falsi as the events' (integrate_*.c); the
 * form's value there is noted. */
static void locate(hsi_run_ctx *ctx, size_t f, double t, double h, double lo, double hi, double rlo, double rhi,
                   hsi_dense dense, void *dctx)
{
    hsi_peaks *pk = &ctx->pk;
    /* the value is stationary at the root, so its error is second order in the root's: 1e-5 of
     * a piece (at most pi / w_max) leaves below 1e-9 of the fastest mode's amplitude */
    const double tol = fmax(ctx->opt->event_tolerance * fmax(1.0, t) / h, 1e-5 * (hi - lo));
    const double sign = rlo > 0.0 ? 1.0 : -1.0; /* the rate falls through 0 (a maximum) or rises */
    double flo = sign * rlo, fhi = sign * rhi;
    int side = 0;
    for (int it = 0; it < 200 && hi - lo > tol; it++) {
        double mid = hi - fhi * (hi - lo) / (fhi - flo);
        if (!(mid > lo + 0.5 * tol && mid < hi - 0.5 * tol)) mid = 0.5 * (lo + hi);
        dense(dctx, mid, pk->ys);
        forms(ctx, pk->ys, 1, pk->v);
        const double r = sign * pk->v[f];
        if (r > 0.0) {
            lo = mid, flo = r;
            if (side == -1) fhi *= 0.5;
            side = -1;
        } else {
            hi = mid, fhi = r;
            if (side == 1) flo *= 0.5;
            side = 1;
        }
    }
    /* the value is stationary at the root: either end of the final bracket serves */
    dense(dctx, lo, pk->ys);
    forms(ctx, pk->ys, 0, pk->v);
    note_form(ctx, f, pk->v[f], t + lo * h);
    dense(dctx, hi, pk->ys);
    forms(ctx, pk->ys, 0, pk->v);
    note_form(ctx, f, pk->v[f], t + hi * h);
}

void hsi_run_note_step(hsi_run_ctx *ctx, double t, double h, double sigma_end, const double *y0, const double *y1,
                       hsi_dense dense, void *dctx)
{
    hsi_peaks *pk = &ctx->pk;
    ctx->res->peaks.located = 1;
    if (sigma_end > 0.0) note_modes(ctx, y1);
    if (pk->nf == 0 || !(sigma_end > 0.0)) return;
    /* pieces no longer than pi / w_max, the spacing of the fastest mode's extrema: a rate that
     * changes sign twice inside one is a ripple of less than the fastest mode's period */
    const double pieces = fmin(256.0, fmax(1.0, ceil(sigma_end * h * pk->w_max / 3.14159265358979323846)));
    const int k = (int)pieces;
    forms(ctx, y0, 1, pk->d0);
    forms(ctx, y0, 0, pk->v0);
    double s0 = 0.0;
    for (int j = 1; j <= k; j++) {
        const double s1 = j == k ? sigma_end : sigma_end * j / k;
        const double *yj = y1;
        if (j < k) {
            dense(dctx, s1, pk->ys);
            yj = pk->ys;
        }
        forms(ctx, yj, 1, pk->d1);
        forms(ctx, yj, 0, pk->v1);
        for (size_t f = 0; f < pk->nf; f++) note_form(ctx, f, pk->v1[f], t + s1 * h);
        /* an extremum inside the piece rises above its ends by at most the piece's length times
         * the rate there, which the ends' rates bound to within the piece's smoothness (twice
         * their sum: a margin); one that cannot reach the record is not located */
        const double len = (s1 - s0) * h;
        for (size_t f = 0; f < pk->nf; f++) {
            const double r0 = pk->d0[f], r1 = pk->d1[f];
            double hi, lo;
            records(ctx, f, &hi, &lo);
            const double reach = 2.0 * len * (fabs(r0) + fabs(r1));
            if (r0 > 0.0 && r1 < 0.0 && !(fmax(pk->v0[f], pk->v1[f]) + reach < hi))
                locate(ctx, f, t, h, s0, s1, r0, r1, dense, dctx); /* pk->v, pk->ys are scratch */
            else if (r0 < 0.0 && r1 > 0.0 && !(fmin(pk->v0[f], pk->v1[f]) - reach > lo))
                locate(ctx, f, t, h, s0, s1, r0, r1, dense, dctx);
        }
        memcpy(pk->v0, pk->v1, pk->nf * sizeof *pk->v0);
        memcpy(pk->d0, pk->d1, pk->nf * sizeof *pk->d0);
        s0 = s1;
    }
}
