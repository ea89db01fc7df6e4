/* The exponential integrator: the ring's linear oscillator solved exactly in its water-loaded
 * eigenbasis (modal.h), everything else integrated by a fourth-order exponential Runge-Kutta
 * method (docs/integration.md, "The exponential integrator").
 *
 * In modal coordinates z = (eta, zeta, s), eta = P q, zeta = P q' (q = (a, b), modal.h) and
 * s = c^2, the state obeys
 *     eta' = zeta,   zeta' = -Omega^2 eta + n(t, y),   s' = 2 c c',
 * with n = P q'' + Omega^2 eta from one right-hand side: N(y) = f(y) - L y, whatever the motion
 * (free, imposed) puts into f. Each mode's 2x2 block of L has closed-form phi functions
 * (oscillator.h), so a step costs its right-hand sides plus O(nq^2) transforms, with no
 * stability limit from the ring's frequencies.
 *
 * c is integrated as s = c^2: c ~ sqrt(6 R t) is singular at the start, c^2 ~ 6 R t is not, so
 * the steps can grow geometrically from t0 without a prescribed ramp. The rigid circle has no
 * modes: the same code then runs with nq = 0, i.e. classical RK4 on s with the step control
 * below.
 *
 * Steps: adaptive under rtol/atol (error_norm) or fixed (rk4_step > 0, reached through a ramp
 * from t0). Events and samples come from the step's continuous extension (dense_state). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "modal.h"
#include "oscillator.h"
#include "run_impl.h"

enum { TAU_HALF = 0, TAU_FULL = 1, TAU_DENSE = 2, NTAU = 3 };
enum { NU = 0, NA, NB, NC, ND, NEND, NNV }; /* the N vectors of one step */
enum { RECENT = 4 };                        /* steps in the refresh rule's current cost */

/* The work since the last basis refresh (maintain_basis). */
typedef struct basis_cost {
    long steps, work;
    double time;
    double recent_work[RECENT], recent_h[RECENT];
} basis_cost;

typedef struct expo {
    hsi_run_ctx *ctx;
    hs_model *m;
    const hs_run_options *o;
    hsi_modal *basis; /* NULL for the rigid circle */
    hs_expo_scheme scheme;
    size_t n;  /* physical state size */
    size_t nq; /* modal coordinates (0 for the rigid circle) */
    size_t nz; /* 2 nq + 1 */
    size_t nm;
    size_t ic; /* c in the physical state */
    double *al[NTAU][HS_PHI_ORDER], *be[NTAU][HS_PHI_ORDER];
    double tau[NTAU];
    double *z, *z1, *zs[4], *zt; /* modal states: start, end, stages, dense */
    double *N[NNV];              /* forces n_k (nq) and the rate of s (1) */
    double *Nmid;                /* the midpoint value of the quadratic that interpolates N */
    double *y, *y1, *ydot, *ydot1, *ytmp, *ydtmp, *err;
    double *M;   /* mass at the end of the last step */
    double t, h; /* the step last taken (dense output) */
    long rhs, roots, refreshes, rejected;
    basis_cost cost;
    double refresh_rhs; /* a refresh's cost in right-hand sides (maintain_basis) */
} expo;

/* ---- The linear part ----------------------------------------------------------------------- */

static void phi_table(expo *e, int ti, double tau)
{
    e->tau[ti] = tau;
    if (e->nq == 0) return;
    const double *w = hsi_modal_omega(e->basis);
    double a[HS_PHI_ORDER], b[HS_PHI_ORDER];
    for (size_t k = 0; k < e->nq; k++) {
        hsi_oscillator_phi(tau * w[k], a, b);
        for (int j = 0; j < HS_PHI_ORDER; j++) {
            e->al[ti][j][k] = a[j];
            e->be[ti][j][k] = b[j];
        }
    }
}

/* zout = exp(tau L) zin */
static void apply_exp(const expo *e, int ti, const double *zin, double *zout)
{
    const size_t nq = e->nq;
    const double tau = e->tau[ti];
    const double *w2 = nq ? hsi_modal_omega2(e->basis) : NULL;
    const double *a0 = e->al[ti][0], *b0 = e->be[ti][0];
    for (size_t k = 0; k < nq; k++) {
        const double eta = zin[k], zeta = zin[nq + k];
        zout[k] = a0[k] * eta + b0[k] * tau * zeta;
        zout[nq + k] = a0[k] * zeta - b0[k] * tau * w2[k] * eta;
    }
    zout[2 * nq] = zin[2 * nq];
}

/* zout += coef phi_k(tau L) N, N acting on zeta (and on s, whose linear part is 0) */
static void add_phi(const expo *e, int ti, int k, double coef, const double *N, double *zout)
{
    static const double inv_fact[HS_PHI_ORDER] = {1.0, 1.0, 0.5, 1.0 / 6.0};
    const size_t nq = e->nq;
    const double ct = coef * e->tau[ti];
    const double *a = e->al[ti][k], *b = e->be[ti][k];
    for (size_t j = 0; j < nq; j++) {
        zout[j] += ct * b[j] * N[j];
        zout[nq + j] += coef * a[j] * N[j];
    }
    zout[2 * nq] += coef * inv_fact[k] * N[nq];
}

/* ---- The nonlinear part -------------------------------------------------------------------- */

static void to_phys(const expo *e, const double *z, double *y)
{
    if (e->nq) hsi_modal_to_phys(e->basis, 2, z, y); /* (q, q') are y[0 .. 2 nq) (layout) */
    y[e->ic] = sqrt(z[e->nz - 1]);
}

/* N at (t, z): y and ydot receive the physical state and its derivative. */
static int eval_N(expo *e, double t, const double *z, double *y, double *ydot, double *N)
{
    const double s = z[e->nz - 1];
    if (!(s > 0.0) || !isfinite(s)) return HS_EDOMAIN;
    to_phys(e, z, y);
    e->rhs++;
    const int st = hs_model_rhs(e->m, t, y, ydot);
    if (st) return st;
    const size_t nq = e->nq;
    if (nq) {
        hsi_modal_from_phys(e->basis, 1, ydot + nq, N);
        const double *w2 = hsi_modal_omega2(e->basis);
        for (size_t k = 0; k < nq; k++) N[k] += w2[k] * z[k];
    }
    N[nq] = 2.0 * y[e->ic] * ydot[e->ic];
    return HS_SUCCESS;
}

/* The modal state and N of the physical point (y, ydot) in the current basis. */
static void project(expo *e, const double *y, const double *ydot, double *z, double *N)
{
    const size_t nq = e->nq;
    if (nq) {
        hsi_modal_from_phys(e->basis, 2, y, z);
        hsi_modal_from_phys(e->basis, 1, ydot + nq, N);
        const double *w2 = hsi_modal_omega2(e->basis);
        for (size_t k = 0; k < nq; k++) N[k] += w2[k] * z[k];
    }
    z[2 * nq] = y[e->ic] * y[e->ic];
    N[nq] = 2.0 * y[e->ic] * ydot[e->ic];
}

static int refresh(expo *e)
{
    if (e->nq == 0) return HS_SUCCESS;
    int s = hsi_modal_build(e->basis, e->M);
    if (s) return s;
    /* the right-hand side's solve against the new basis's mass: no factorisation per rhs */
    if (!e->o->mass_direct && (s = hs_model_set_mass_reference(e->m, e->M))) return s;
    e->refreshes++;
    e->tau[TAU_HALF] = e->tau[TAU_FULL] = (double)NAN; /* the tables belong to the old frequencies */
    project(e, e->y, e->ydot, e->z, e->N[NU]);
    return HS_SUCCESS;
}

/* ---- One step ------------------------------------------------------------------------------ */

static void combine_final(const expo *e, const double *Nu, const double *Nmid, const double *Nc, double h, double *z1)
{
    /* the exponential quadrature of the quadratic through N(0) = Nu, N(1/2) = Nmid, N(1) = Nc:
     * b1 = phi1 - 3 phi2 + 4 phi3, b_mid = 4 phi2 - 8 phi3, b_end = 4 phi3 - phi2 */
    apply_exp(e, TAU_FULL, e->z, z1);
    add_phi(e, TAU_FULL, 1, h, Nu, z1);
    add_phi(e, TAU_FULL, 2, -3.0 * h, Nu, z1);
    add_phi(e, TAU_FULL, 3, 4.0 * h, Nu, z1);
    add_phi(e, TAU_FULL, 2, 4.0 * h, Nmid, z1);
    add_phi(e, TAU_FULL, 3, -8.0 * h, Nmid, z1);
    add_phi(e, TAU_FULL, 2, -h, Nc, z1);
    add_phi(e, TAU_FULL, 3, 4.0 * h, Nc, z1);
}

/* The half-step stage b of Krogstad's scheme, which Hochbruck and Ostermann's shares:
 * exp(hL/2) z + (h/2) phi1 N_u + h phi2 (N_a - N_u) at tau = h/2, and N there. */
static int krogstad_b(expo *e, double h, double th, const double *Nu, const double *Na, double *zb, double *Nb)
{
    apply_exp(e, TAU_HALF, e->z, zb);
    add_phi(e, TAU_HALF, 1, 0.5 * h, Nu, zb);
    add_phi(e, TAU_HALF, 2, h, Na, zb);
    add_phi(e, TAU_HALF, 2, -h, Nu, zb);
    return eval_N(e, th, zb, e->ytmp, e->ydtmp, Nb);
}

/* The stages of one step from (t, z) with N(t, z) in N[NU]; z1 and N[NEND] receive the end,
 * Nmid and the end stage (N[NC] or N[ND]) what the continuous extension needs. */
static int stages(expo *e, double t, double h)
{
    const size_t nv = e->nq + 1;
    if (e->tau[TAU_FULL] != h) {
        phi_table(e, TAU_HALF, 0.5 * h);
        phi_table(e, TAU_FULL, h);
    }
    double *Nu = e->N[NU], *Na = e->N[NA], *Nb = e->N[NB], *Nc = e->N[NC], *Nd = e->N[ND];
    double *za = e->zs[0], *zb = e->zs[1], *zc = e->zs[2], *zd = e->zs[3];
    const double th = t + 0.5 * h;
    int s;
    /* a = exp(hL/2) u + h/2 phi1(hL/2) N(u): the same first stage in all three schemes */
    apply_exp(e, TAU_HALF, e->z, za);
    add_phi(e, TAU_HALF, 1, 0.5 * h, Nu, za);
    if ((s = eval_N(e, th, za, e->ytmp, e->ydtmp, Na))) return s;
    const double *Nend_stage = Nc;
    switch (e->scheme) {
    case HS_EXPO_COX_MATTHEWS:
        apply_exp(e, TAU_HALF, e->z, zb);
        add_phi(e, TAU_HALF, 1, 0.5 * h, Na, zb);
        if ((s = eval_N(e, th, zb, e->ytmp, e->ydtmp, Nb))) return s;
        apply_exp(e, TAU_HALF, za, zc);
        for (size_t i = 0; i < nv; i++) Nd[i] = 2.0 * Nb[i] - Nu[i];
        add_phi(e, TAU_HALF, 1, 0.5 * h, Nd, zc);
        if ((s = eval_N(e, t + h, zc, e->ytmp, e->ydtmp, Nc))) return s;
        for (size_t i = 0; i < nv; i++) e->Nmid[i] = 0.5 * (Na[i] + Nb[i]);
        break;
    case HS_EXPO_KROGSTAD:
        if ((s = krogstad_b(e, h, th, Nu, Na, zb, Nb))) return s;
        apply_exp(e, TAU_FULL, e->z, zc);
        add_phi(e, TAU_FULL, 1, h, Nu, zc);
        add_phi(e, TAU_FULL, 2, 2.0 * h, Nb, zc);
        add_phi(e, TAU_FULL, 2, -2.0 * h, Nu, zc);
        if ((s = eval_N(e, t + h, zc, e->ytmp, e->ydtmp, Nc))) return s;
        for (size_t i = 0; i < nv; i++) e->Nmid[i] = 0.5 * (Na[i] + Nb[i]);
        break;
    case HS_EXPO_HOCHBRUCK_OSTERMANN:
    default:
        /* stage 3 as Krogstad's b */
        if ((s = krogstad_b(e, h, th, Nu, Na, zb, Nb))) return s;
        /* U4 = exp(hL) u + h (phi1 - 2 phi2) N_u + h phi2 (N_2 + N_3) */
        apply_exp(e, TAU_FULL, e->z, zc);
        add_phi(e, TAU_FULL, 1, h, Nu, zc);
        add_phi(e, TAU_FULL, 2, -2.0 * h, Nu, zc);
        add_phi(e, TAU_FULL, 2, h, Na, zc);
        add_phi(e, TAU_FULL, 2, h, Nb, zc);
        if ((s = eval_N(e, t + h, zc, e->ytmp, e->ydtmp, Nc))) return s;
        /* U5 = exp(hL/2) u + h [phi1(hL/2)/2 N_u + phi2(hL/2)/4 (N_4 - N_u)
         *                       + a52 (N_2 + N_3 - N_u - N_4)],
         * a52 = phi2(hL/2)/2 - phi3(hL) + phi2(hL)/4 - phi3(hL/2)/2 */
        apply_exp(e, TAU_HALF, e->z, zd);
        add_phi(e, TAU_HALF, 1, 0.5 * h, Nu, zd);
        add_phi(e, TAU_HALF, 2, 0.25 * h, Nc, zd);
        add_phi(e, TAU_HALF, 2, -0.25 * h, Nu, zd);
        for (size_t i = 0; i < nv; i++) e->Nmid[i] = Na[i] + Nb[i] - Nu[i] - Nc[i];
        add_phi(e, TAU_HALF, 2, 0.5 * h, e->Nmid, zd);
        add_phi(e, TAU_FULL, 3, -h, e->Nmid, zd);
        add_phi(e, TAU_FULL, 2, 0.25 * h, e->Nmid, zd);
        add_phi(e, TAU_HALF, 3, -0.5 * h, e->Nmid, zd);
        if ((s = eval_N(e, th, zd, e->ytmp, e->ydtmp, Nd))) return s;
        memcpy(e->Nmid, Nd, nv * sizeof *Nd);
        break;
    }
    combine_final(e, Nu, e->Nmid, Nend_stage, h, e->z1);
    if ((s = eval_N(e, t + h, e->z1, e->y1, e->ydot1, e->N[NEND]))) return s;
    if (e->nq && (s = hs_model_mass(e->m, e->M))) return s;
    return HS_SUCCESS;
}

/* The error estimate: the end stage's N replaced by N at the step's end, h b_end (N_c - N_end),
 * in the physical variables (with RK4's stages, the classic embedded pair of order 3 that
 * reuses the first stage of the next step). The replaced value is second-order accurate, so the
 * estimate is O(h^4), one order above the method's local error. Measured as the WRMS norm under
 * rtol/atol over every component (CVODE's), and the contact half-width c alone: the mean over
 * 4N + 3 components lets one component's error reach sqrt(4N + 3) times the tolerance, and c
 * sets every event (measured: docs/integration.md). */
static double error_norm(expo *e, double h)
{
    const size_t nq = e->nq, nv = nq + 1, nz = e->nz;
    double *D = e->N[ND], *ze = e->zt;
    for (size_t i = 0; i < nv; i++) D[i] = e->N[NC][i] - e->N[NEND][i];
    memset(ze, 0, nz * sizeof *ze);
    add_phi(e, TAU_FULL, 2, -h, D, ze);
    add_phi(e, TAU_FULL, 3, 4.0 * h, D, ze);
    double *ep = e->err;
    if (nq) hsi_modal_to_phys(e->basis, 2, ze, ep);
    const double c1 = e->y1[e->ic];
    ep[e->ic] = ze[nz - 1] / (2.0 * c1);
    const hs_run_options *o = e->o;
    double sum = 0.0, rc = 0.0;
    for (size_t i = 0; i < e->n; i++) {
        const double atol = i == e->ic ? o->atol_contact : i < nq ? o->atol_displacement : o->atol_velocity;
        const double w = o->rtol * fmax(fabs(e->y[i]), fabs(e->y1[i])) + atol;
        const double r = ep[i] / w;
        sum += r * r;
        if (i == e->ic) rc = fabs(r);
    }
    return fmax(sqrt(sum / (double)e->n), rc);
}

/* The continuous extension at t + sigma h (0 < sigma <= 1) of the step just taken: the
 * quadratic through N(0), Nmid, N(1) of the step integrated exactly against exp((s - r) L),
 *     z(sigma) = exp(sigma h L) z + h [(sigma phi1 - 3 sigma^2 phi2 + 4 sigma^3 phi3) N_u
 *                + (4 sigma^2 phi2 - 8 sigma^3 phi3) N_mid + (4 sigma^3 phi3 - sigma^2 phi2) N_c]
 * with every phi at sigma h L; at sigma = 1 it is the step's end. */
static void dense_state(expo *e, double sigma, double *y)
{
    const double h = e->h, s2 = sigma * sigma, s3 = s2 * sigma;
    const double *Nc = e->N[NC];
    phi_table(e, TAU_DENSE, sigma * h);
    double *z = e->zt;
    apply_exp(e, TAU_DENSE, e->z, z);
    add_phi(e, TAU_DENSE, 1, sigma * h, e->N[NU], z);
    add_phi(e, TAU_DENSE, 2, -3.0 * s2 * h, e->N[NU], z);
    add_phi(e, TAU_DENSE, 3, 4.0 * s3 * h, e->N[NU], z);
    add_phi(e, TAU_DENSE, 2, 4.0 * s2 * h, e->Nmid, z);
    add_phi(e, TAU_DENSE, 3, -8.0 * s3 * h, e->Nmid, z);
    add_phi(e, TAU_DENSE, 2, -s2 * h, Nc, z);
    add_phi(e, TAU_DENSE, 3, 4.0 * s3 * h, Nc, z);
    to_phys(e, z, y);
}

/* Root r of the event functions inside the step, g_r(t) > 0 >= g_r(t + h), by the Illinois
 * variant of regula falsi on the continuous extension, to opt->event_tolerance max(1, t) in
 * time; sigma_out is the end of the final bracket where g_r <= 0. */
static int locate(expo *e, int r, double g_lo, double g_hi, double *sigma_out)
{
    const hs_run_options *o = e->o;
    const double tol = o->event_tolerance * fmax(1.0, e->t) / e->h;
    double lo = 0.0, hi = 1.0, flo = g_lo, fhi = g_hi, g[HS_NROOTS];
    int side = 0;
    for (int it = 0; it < 200 && hi - lo > tol; it++) {
        double mid = hi - fhi * (hi - lo) / (fhi - flo);
        /* fall back to bisection where the secant leaves the bracket's interior */
        if (!(mid > lo + 0.5 * tol && mid < hi - 0.5 * tol)) mid = 0.5 * (lo + hi);
        dense_state(e, mid, e->ytmp);
        e->roots++;
        const int s = hs_event_functions(e->m, o, e->t + mid * e->h, e->ytmp, g);
        if (s) return s;
        if (g[r] > 0.0) {
            lo = mid;
            flo = g[r];
            if (side == -1) fhi *= 0.5;
            side = -1;
        } else {
            hi = mid;
            fhi = g[r];
            if (side == 1) flo *= 0.5;
            side = 1;
        }
    }
    *sigma_out = hi;
    return HS_SUCCESS;
}

static void dense_peaks(void *e, double sigma, double *y) { dense_state(e, sigma, y); }

/* ---- The run ------------------------------------------------------------------------------- */

static void expo_free(expo *e)
{
    hs_model_set_mass_reference(e->m, NULL); /* the model goes back to the caller as it came */
    hsi_modal_free(e->basis);
    free(e->z); /* the block everything else lives in */
}

static int expo_alloc(expo *e, hsi_run_ctx *ctx)
{
    memset(e, 0, sizeof *e);
    e->ctx = ctx;
    e->m = ctx->m;
    e->o = ctx->opt;
    e->scheme = ctx->opt->expo_scheme;

    e->n = ctx->n;
    const hs_layout l = hs_model_layout(ctx->m);
    e->ic = l.c;
    if (hs_model_options_get(ctx->m)->structure == HS_STRUCTURE_ELASTIC) {
        const hs_nondim *nd = hs_model_nondim(ctx->m);
        if (hsi_modal_alloc(nd, &e->basis)) return HS_ENOMEM;
        e->nq = hsi_modal_size(e->basis);
        e->nm = (size_t)nd->modes + 1;
        /* measured (benchmarks/RESULTS.md): dsygvd costs about 20, 50 and 60 right-hand sides
         * at 15, 50 and 100 modes (OpenBLAS, Q = 64) */
        e->refresh_rhs = fmin(60.0, fmax(20.0, (double)nd->modes));
        /* to_phys writes (q, q') as one block */
        if (l.a != 0 || l.da != e->nq || l.c != 2 * e->nq) return HS_EINVAL;
    }
    const size_t nq = e->nq, nz = 2 * nq + 1, nv = nq + 1, n = e->n;
    e->nz = nz;
    const size_t total = 7 * nz + NNV * nv + nv + 7 * n + e->nm * e->nm + 2 * NTAU * HS_PHI_ORDER * nq;
    double *p = calloc(total, sizeof *p);
    if (p == NULL) return HS_ENOMEM;
#define CARVE(ptr, k) (ptr = p, p += (k))
    CARVE(e->z, nz);
    CARVE(e->z1, nz);
    for (int i = 0; i < 4; i++) CARVE(e->zs[i], nz);
    CARVE(e->zt, nz);
    for (int i = 0; i < NNV; i++) CARVE(e->N[i], nv);
    CARVE(e->Nmid, nv);
    CARVE(e->y, n);
    CARVE(e->y1, n);
    CARVE(e->ydot, n);
    CARVE(e->ydot1, n);
    CARVE(e->ytmp, n);
    CARVE(e->ydtmp, n);
    CARVE(e->err, n);
    CARVE(e->M, e->nm * e->nm);
    for (int t = 0; t < NTAU; t++)
        for (int k = 0; k < HS_PHI_ORDER; k++) {
            CARVE(e->al[t][k], nq);
            CARVE(e->be[t][k], nq);
        }
#undef CARVE
    for (int t = 0; t < NTAU; t++) e->tau[t] = (double)NAN;
    return HS_SUCCESS;
}

/* Samples (and snapshots) due inside the step up to t_stop, from the continuous extension. */
static int outputs(expo *e, double t_stop, double t1)
{
    hsi_run_ctx *ctx = e->ctx;
    while (ctx->next_out <= t_stop) {
        const double ts = ctx->next_out;
        if (ts == t1)
            memcpy(e->ytmp, e->y1, e->n * sizeof *e->ytmp);
        else
            dense_state(e, (ts - e->t) / e->h, e->ytmp);
        if (hsi_run_output(ctx, ts, e->ytmp)) return 1;
    }
    return 0;
}

/* The start: F, the event functions and the first basis at (t0, y). */
static int start(expo *e, double t0, const double *y, double *g0, double *lowest)
{
    memcpy(e->y, y, e->n * sizeof *y);
    e->rhs++;
    int s = hs_model_rhs(e->m, t0, e->y, e->ydot);
    if (!s && e->nq) s = hs_model_mass(e->m, e->M);
    if (!s) {
        e->roots++;
        s = hsi_event_values(e->m, e->o, g0, lowest);
    }
    if (!s) s = refresh(e);
    if (!s && e->nq == 0) project(e, e->y, e->ydot, e->z, e->N[NU]);
    return s;
}

/* The earliest falling crossing of an event function inside the step just taken: its
 * fraction of the step in *sigma (INFINITY if none) and the roots found there. */
static int crossings(expo *e, const double *g0, const double *g1, double *sigma, int *found)
{
    *sigma = (double)INFINITY;
    memset(found, 0, HS_NROOTS * sizeof *found);
    for (int r = 0; r < HS_NROOTS; r++) {
        if (!(g0[r] > 0.0 && g1[r] <= 0.0)) continue;
        double sr;
        const int s = locate(e, r, g0[r], g1[r], &sr);
        if (s) return s;
        if (sr < *sigma) {
            *sigma = sr;
            memset(found, 0, HS_NROOTS * sizeof *found);
        }
        if (sr == *sigma) found[r] = 1;
    }
    return HS_SUCCESS;
}

/* After an accepted step of length h that cost `work` right-hand sides (rejected tries
 * included): a new basis when it pays. A stale basis leaves the change of the added mass in N,
 * where it shows as error and so as shorter steps. The rule: refresh when the cost per unit time
 * of the last steps exceeds the average since the last refresh with the refresh itself counted,
 * (R + W) / T (W rhs over the time T since then, R the refresh in rhs; the rule that minimises
 * the long-run cost of a process whose running cost grows between renewals). Or, if set, on a
 * Rayleigh drift past basis_drift, or every basis_every steps. */
static int maintain_basis(expo *e, double h, long work)
{
    if (e->nq == 0) return HS_SUCCESS;
    const hs_run_options *o = e->o;
    basis_cost *b = &e->cost;
    b->steps++;
    b->work += work;
    b->time += h;
    b->recent_work[b->steps % RECENT] = (double)work;
    b->recent_h[b->steps % RECENT] = h;
    int due;
    if (o->basis_every > 0) {
        due = b->steps >= o->basis_every;
    } else if (o->basis_drift > 0.0) {
        due = hsi_modal_drift(e->basis, e->M, h) > o->basis_drift;
    } else {
        double w = 0.0, t = 0.0;
        for (int i = 0; i < RECENT; i++) {
            w += b->recent_work[i];
            t += b->recent_h[i];
        }
        due = b->steps >= RECENT && w / t * b->time > e->refresh_rhs + (double)b->work;
    }
    if (!due) return HS_SUCCESS;
    memset(b, 0, sizeof *b);
    return refresh(e);
}

/* The next step from the error of this one: PI control (Gustafsson), the previous step's error
 * damping the response to this one's, for an error estimate of order 4. */
static double next_step(double h, double err, double *err_prev, int after_reject)
{
    const double en = fmax(err, 1e-10);
    double fac = 0.9 * pow(en, -0.7 / 4.0) * pow(*err_prev, 0.4 / 4.0);
    fac = fmin(after_reject ? 1.0 : 2.0, fmax(0.2, fac));
    *err_prev = en;
    return h * fac;
}

static int run_exponential(hsi_run_ctx *ctx, double t0, double *y)
{
    const hs_run_options *o = ctx->opt;
    hs_run_result *res = ctx->res;
    expo e;
    int s = expo_alloc(&e, ctx);
    if (s) {
        expo_free(&e);
        if (s == HS_ENOMEM) return s;
        hsi_run_end(ctx, NULL, HS_EVENT_FAILURE, t0, y, y);
        snprintf(res->message, sizeof res->message, "exponential: unexpected state layout");
        return HS_SUCCESS;
    }
    const size_t n = e.n;
    const int fixed = o->rk4_step > 0.0;
    /* a fixed step h is reached through steps kappa t from t0, kappa = min(0.1, 10 h), so that
     * the ramp's error too falls like h^4 */
    const double kappa = fmin(0.1, 10.0 * o->rk4_step);
    double g0[HS_NROOTS], g1[HS_NROOTS], t = t0, err_prev = 1.0, low0 = HUGE_VAL, low1 = HUGE_VAL;
    long steps = 0, rhs_at_step = 0;
    int after_reject = 0, ended = 0;
    const hs_mass_solve_stats ms0 = hs_model_mass_solve_stats(e.m);
    if ((s = start(&e, t0, y, g0, &low0)))
        snprintf(res->message, sizeof res->message, "exponential: start state not evaluable (%s)", hs_strerror(s));
    /* the first adaptive step: a tenth of t0, the scale of the singular start */
    double h = 0.1 * t0;
    while (!s) {
        if (hsi_run_interrupted(ctx)) break;
        if (steps >= o->max_steps) {
            snprintf(res->message, sizeof res->message, "exponential: max_steps (%ld) reached at t = %.9g",
                     o->max_steps, t);
            break;
        }
        if (fixed && !after_reject) h = fmin(o->rk4_step, kappa * t);
        if (o->max_step > 0.0) h = fmin(h, o->max_step);
        const int last = h >= o->t_end - t;
        if (last) h = o->t_end - t;
        if (!(h > 1e-14 * fmax(1.0, t))) {
            snprintf(res->message, sizeof res->message, "exponential: step size underflow at t = %.9g", t);
            break;
        }
        const int st = stages(&e, t, h);
        const double err = st || fixed ? 0.0 : error_norm(&e, h);
        if (st || !(err <= 1.0)) {
            /* a stage outside the model (H <= 0 near the bottom, c past R, ...) or too large an
             * error; a fixed step is shortened only for the step in question */
            e.rejected++;
            after_reject = 1;
            h *= st ? 0.25 : fmax(0.2, 0.9 * pow(err, -0.25));
            continue;
        }
        e.roots++;
        if ((s = hsi_event_values(e.m, o, g1, &low1))) {
            snprintf(res->message, sizeof res->message, "exponential: event functions not finite at t = %.9g", t + h);
            break;
        }
        /* the step's end as the last right-hand side left the model, before the event location
         * moves it */
        const hsi_point p1 = hsi_run_point(ctx, last ? o->t_end : t + h, 2);
        e.t = t;
        e.h = h;
        steps++;
        double sigma;
        int found[HS_NROOTS];
        if ((s = crossings(&e, g0, g1, &sigma, found))) {
            snprintf(res->message, sizeof res->message, "exponential: event location failed near t = %.9g", t);
            break;
        }
        const double t1 = last ? o->t_end : t + h;
        const double t_event = isfinite(sigma) ? (sigma == 1.0 ? t1 : t + sigma * h) : (double)INFINITY;
        if (outputs(&e, fmin(t_event, t1), t1)) break; /* the observer stopped the run */
        if (isfinite(t_event)) {
            if (sigma == 1.0)
                memcpy(e.ytmp, e.y1, n * sizeof *e.ytmp);
            else
                dense_state(&e, sigma, e.ytmp);
            hsi_run_note_step(ctx, t, h, sigma, e.y, e.ytmp, dense_peaks, &e);
            hsi_run_end(ctx, found, HS_EVENT_NONE, t_event, e.ytmp, y);
            ended = 1;
            break;
        }
        hsi_run_note_step(ctx, t, h, 1.0, e.y, e.y1, dense_peaks, &e);
        hsi_run_note_point(ctx, &p1, NULL);
        t = t1;
        memcpy(e.y, e.y1, n * sizeof *e.y);
        memcpy(e.ydot, e.ydot1, n * sizeof *e.ydot);
        memcpy(e.z, e.z1, e.nz * sizeof *e.z);
        memcpy(e.N[NU], e.N[NEND], (e.nq + 1) * sizeof *e.N[NU]);
        memcpy(g0, g1, sizeof g0);
        low0 = low1;
        hsi_run_note_gap(ctx, low0);
        if (t >= o->t_end) {
            hsi_run_end(ctx, NULL, HS_EVENT_END_TIME, t, e.y, y);
            ended = 1;
            break;
        }
        if ((s = maintain_basis(&e, h, e.rhs - rhs_at_step))) {
            snprintf(res->message, sizeof res->message, "exponential: modal basis failed at t = %.9g", t);
            break;
        }
        rhs_at_step = e.rhs;
        if (!fixed) h = next_step(h, err, &err_prev, after_reject);
        after_reject = 0;
    }
    if (!ended) hsi_run_end(ctx, NULL, HS_EVENT_FAILURE, t, e.y, y);
    res->stats.steps = steps;
    res->stats.rhs_evals = e.rhs;
    res->stats.root_evals = e.roots;
    res->stats.error_test_fails = e.rejected;
    res->stats.basis_refreshes = e.refreshes;
    const hs_mass_solve_stats ms1 = hs_model_mass_solve_stats(e.m);
    res->stats.mass_iterations = ms1.iterations - ms0.iterations;
    res->stats.mass_fallbacks = ms1.fallbacks - ms0.fallbacks;
    expo_free(&e);
    return HS_SUCCESS;
}

/* The automatic tolerances (run.h): measured on every run of config/paper (docs/integration.md,
 * "Which integrator"): CVODE's absolute tolerances on the velocities and c (1e-10) leave the
 * end times at 1e-5, rtol / 1000 on every block brings them within 1e-6. */
static void resolve_exponential(hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo)
{
    (void)nd, (void)mo;
    if (o->rtol == 0.0) o->rtol = HS_EXPO_RTOL;
    if (o->atol_displacement == 0.0) o->atol_displacement = 1e-3 * o->rtol;
    if (o->atol_velocity == 0.0) o->atol_velocity = 1e-3 * o->rtol;
    if (o->atol_contact == 0.0) o->atol_contact = 1e-3 * o->rtol;
}

static int check_exponential(const hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo,
                             const char **field, char *msg, size_t len)
{
    (void)nd;
    /* its slow part is c alone or c with the modal oscillators; the falling circle's z, z' are
     * neither */
    if (mo->structure == HS_STRUCTURE_RIGID_FREE)
        return hs_check_fail("integrator", field, msg, len,
                             "the exponential integrator does not run structure \"rigid_free\": use integrator "
                             "\"cvode\" or \"rk4\"");
    if ((unsigned)o->expo_scheme >= HS_EXPO_SCHEME_COUNT)
        return hs_check_fail("expo_scheme", field, msg, len, "unknown exponential scheme %d", (int)o->expo_scheme);
    if (!(o->basis_drift >= 0.0))
        return hs_check_fail("basis_drift", field, msg, len, "basis_drift = %g is out of range: it must be >= 0",
                             o->basis_drift);
    if (o->basis_every < 0)
        return hs_check_fail("basis_every", field, msg, len, "basis_every = %d is out of range: it must be >= 0",
                             o->basis_every);
    return HS_SUCCESS;
}

const hsi_stepper hsi_stepper_exponential = {
    .name = "exponential", .resolve = resolve_exponential, .check = check_exponential, .run = run_exponential};
