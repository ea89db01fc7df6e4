/* CVODE (SUNDIALS 6.4.1) behind the stepper interface: BDF or Adams, Newton with a dense or KLU
 * direct solver, or fixed-point iteration; root finding for the events. */
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "hydroshell/error.h"
#include "hydroshell/jacobian.h"
#include "run_impl.h"

/* Everything one CVODE run holds; freed by cv_free. */
typedef struct cv_run {
    hsi_run_ctx *ctx;
    hs_jacobian *jac;
    long jac_rhs; /* right-hand sides spent in hs_jacobian_eval */
    char message[200];
    SUNContext sctx;
    N_Vector y, atol;
    SUNMatrix A;
    SUNLinearSolver LS;
    SUNNonlinearSolver NLS;
    void *mem;
} cv_run;

/* HS_EDOMAIN / HS_ESINGULAR are recoverable: CVODE retries with a smaller step. */
static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    cv_run *d = ud;
    if (hsi_run_interrupted(d->ctx)) return -1; /* unrecoverable: CVode returns at once */
    int s = hs_model_rhs(d->ctx->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return s == HS_SUCCESS ? 0 : (s == HS_EDOMAIN || s == HS_ESINGULAR ? 1 : -1);
}

static int cv_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    cv_run *d = ud;
    if (hsi_run_interrupted(d->ctx)) return -1;
    double lowest;
    int s = hs_model_kinematics(d->ctx->m, t, N_VGetArrayPointer(y));
    if (!s) s = hsi_event_values(d->ctx->m, d->ctx->opt, g, &lowest);
    if (s) {
        snprintf(d->message, sizeof d->message, "event functions %s at t = %.9g",
                 s == HS_EINVAL ? "not finite" : "outside the model", t);
        return -1;
    }
    /* CVODE evaluates g at every step's end, so the gap is noted at the steps (and at most one
     * step past a terminal root, a difference of one step's descent) */
    hsi_run_note_gap(d->ctx, lowest);
    return 0;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t1, (void)t2, (void)t3;
    cv_run *d = ud;
    if (hsi_run_interrupted(d->ctx)) return -1;
    int s = hs_jacobian_eval(d->jac, d->ctx->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                             SUNSparseMatrix_Data(J), &d->jac_rhs);
    /* an interrupt between its columns is unrecoverable: CVode returns at once */
    if (s && hsi_run_interrupted(d->ctx)) return -1;
    return s == HS_SUCCESS ? 0 : 1;
}

static void cv_errors(int code, const char *module, const char *function, char *msg, void *ud)
{
    cv_run *d = ud;
    if (code < 0 && d->message[0] == '\0') snprintf(d->message, sizeof d->message, "%s %s: %s", module, function, msg);
}

/* Per-block absolute tolerances: displacements, velocities, contact. */
static void fill_atol(const hsi_run_ctx *ctx, double *at)
{
    const hs_run_options *o = ctx->opt;
    const hs_layout l = hs_model_layout(ctx->m);
    for (size_t i = 0; i < ctx->n; i++) at[i] = o->atol_contact;
    if (hs_model_options_get(ctx->m)->structure != HS_STRUCTURE_ELASTIC) return;
    for (size_t i = l.a; i < l.da; i++) at[i] = o->atol_displacement;
    for (size_t i = l.da; i < l.c; i++) at[i] = o->atol_velocity;
}

/* The nonlinear or linear solver the options name. HS_ENOMEM or HS_EINVAL on failure. */
static int attach_solver(cv_run *d)
{
    const hs_run_options *o = d->ctx->opt;
    const sunindextype n = (sunindextype)d->ctx->n;
    if (o->linear_solver == HS_LINSOL_FIXED_POINT) {
        d->NLS = SUNNonlinSol_FixedPoint(d->y, 0, d->sctx);
        if (!d->NLS) return HS_ENOMEM;
        return CVodeSetNonlinearSolver(d->mem, d->NLS) ? HS_EINVAL : HS_SUCCESS;
    }
    if (o->linear_solver == HS_LINSOL_KLU) {
        if (hs_jacobian_alloc(d->ctx->m, &d->jac)) return HS_ENOMEM;
        hs_jacobian_set_interrupt(d->jac, o->interrupt);
        const size_t nnz = hs_jacobian_nnz(d->jac);
        d->A = SUNSparseMatrix(n, n, (sunindextype)nnz, CSC_MAT, d->sctx);
        if (!d->A) return HS_ENOMEM;
        sunindextype *cp = SUNSparseMatrix_IndexPointers(d->A), *ri = SUNSparseMatrix_IndexValues(d->A);
        const size_t *jcp = hs_jacobian_colptr(d->jac), *jri = hs_jacobian_rowind(d->jac);
        for (size_t i = 0; i <= d->ctx->n; i++) cp[i] = (sunindextype)jcp[i];
        for (size_t i = 0; i < nnz; i++) ri[i] = (sunindextype)jri[i];
        d->LS = SUNLinSol_KLU(d->y, d->A, d->sctx);
        if (!d->LS) return HS_ENOMEM;
        return CVodeSetLinearSolver(d->mem, d->LS, d->A) || CVodeSetJacFn(d->mem, cv_jac) ? HS_EINVAL : HS_SUCCESS;
    }
    d->A = SUNDenseMatrix(n, n, d->sctx);
    d->LS = d->A ? SUNLinSol_Dense(d->y, d->A, d->sctx) : NULL;
    if (!d->LS) return HS_ENOMEM;
    return CVodeSetLinearSolver(d->mem, d->LS, d->A) ? HS_EINVAL : HS_SUCCESS;
}

/* CVODE from (t0, y) with the options, the solver and the event functions. HS_ENOMEM or
 * HS_EINVAL (a setting CVODE refused, in d->message). */
static int cv_setup(cv_run *d, double t0, const double *y)
{
    const hs_run_options *o = d->ctx->opt;
    const sunindextype n = (sunindextype)d->ctx->n;
    if (SUNContext_Create(NULL, &d->sctx)) return HS_ENOMEM;
    d->y = N_VNew_Serial(n, d->sctx);
    d->atol = N_VNew_Serial(n, d->sctx);
    d->mem = CVodeCreate(o->method == HS_METHOD_ADAMS ? CV_ADAMS : CV_BDF, d->sctx);
    if (!d->y || !d->atol || !d->mem) return HS_ENOMEM;
    memcpy(N_VGetArrayPointer(d->y), y, d->ctx->n * sizeof *y);
    fill_atol(d->ctx, N_VGetArrayPointer(d->atol));
    int f = CVodeInit(d->mem, cv_rhs, t0, d->y);
    f = f ? f : CVodeSetUserData(d->mem, d);
    f = f ? f : CVodeSetErrHandlerFn(d->mem, cv_errors, d);
    f = f ? f : CVodeSVtolerances(d->mem, o->rtol, d->atol);
    f = f ? f : CVodeSetMaxNumSteps(d->mem, o->max_steps);
    f = f ? f : CVodeSetStopTime(d->mem, o->t_end);
    if (!f && o->max_order > 0) f = CVodeSetMaxOrd(d->mem, o->max_order);
    if (!f && o->max_step > 0) f = CVodeSetMaxStep(d->mem, o->max_step);
    if (!f && o->method == HS_METHOD_BDF)
        f = CVodeSetStabLimDet(d->mem, o->stability_limit_detection ? SUNTRUE : SUNFALSE);
    if (f) return HS_EINVAL;
    const int s = attach_solver(d);
    if (s) return s;
    if (CVodeRootInit(d->mem, HS_NROOTS, cv_roots)) return HS_ENOMEM;
    int dirs[HS_NROOTS];
    for (int i = 0; i < HS_NROOTS; i++) dirs[i] = -1; /* every event is a fall through zero */
    CVodeSetRootDirection(d->mem, dirs);
    CVodeSetNoInactiveRootWarn(d->mem);
    return HS_SUCCESS;
}

/* Steps to each output time until a root, the end time, a failure or the observer stops it. */
static void cv_loop(cv_run *d, double t0, double *y)
{
    hsi_run_ctx *ctx = d->ctx;
    const hs_run_options *o = ctx->opt;
    double t = t0;
    for (;;) {
        const int f = CVode(d->mem, fmin(ctx->next_out, o->t_end), d->y, &t, CV_NORMAL);
        const double *yd = N_VGetArrayPointer(d->y);
        if (f == CV_ROOT_RETURN) {
            int found[HS_NROOTS];
            CVodeGetRootInfo(d->mem, found);
            hsi_run_end(ctx, found, HS_EVENT_NONE, t, yd, y);
            return;
        }
        if (f == CV_TSTOP_RETURN || (f == CV_SUCCESS && t >= o->t_end)) {
            hsi_run_end(ctx, NULL, HS_EVENT_END_TIME, t, yd, y);
            return;
        }
        if (f < 0) {
            hsi_run_end(ctx, NULL, HS_EVENT_FAILURE, t, yd, y);
            char *flag = CVodeGetReturnFlagName(f); /* malloc'ed by SUNDIALS */
            snprintf(ctx->res->message, sizeof ctx->res->message, "CVODE failed (%s) at t = %.9g: %s",
                     flag ? flag : "?", t, d->message[0] ? d->message : "no message");
            free(flag);
            return;
        }
        if (hsi_run_output(ctx, t, yd)) {
            hsi_run_end(ctx, NULL, HS_EVENT_FAILURE, t, yd, y);
            return;
        }
    }
}

/* CVODE's counters into res->stats; right-hand sides spent on Jacobians are counted in both
 * rhs_evals and rhs_evals_jacobian. */
static void cv_statistics(const cv_run *d, hs_stats *st)
{
    const hs_run_options *o = d->ctx->opt;
    long v;
    if (!CVodeGetNumSteps(d->mem, &v)) st->steps = v;
    if (!CVodeGetNumRhsEvals(d->mem, &v)) st->rhs_evals = v;
    if (!CVodeGetNumErrTestFails(d->mem, &v)) st->error_test_fails = v;
    if (!CVodeGetNumNonlinSolvIters(d->mem, &v)) st->nonlinear_iters = v;
    if (!CVodeGetNumNonlinSolvConvFails(d->mem, &v)) st->nonlinear_fails = v;
    if (!CVodeGetNumGEvals(d->mem, &v)) st->root_evals = v;
    if (o->method == HS_METHOD_BDF && !CVodeGetNumStabLimOrderReds(d->mem, &v)) st->stability_order_reductions = v;
    if (o->linear_solver != HS_LINSOL_FIXED_POINT) {
        if (!CVodeGetNumLinSolvSetups(d->mem, &v)) st->linear_setups = v;
        if (!CVodeGetNumJacEvals(d->mem, &v)) st->jacobian_evals = v;
        if (!CVodeGetNumLinRhsEvals(d->mem, &v)) st->rhs_evals_jacobian = v;
    }
    st->rhs_evals_jacobian += d->jac_rhs;
    st->rhs_evals += st->rhs_evals_jacobian;
}

static void cv_free(cv_run *d)
{
    CVodeFree(&d->mem);
    SUNLinSolFree(d->LS);
    SUNNonlinSolFree(d->NLS);
    SUNMatDestroy(d->A);
    N_VDestroy(d->y);
    N_VDestroy(d->atol);
    hs_jacobian_free(d->jac);
    SUNContext_Free(&d->sctx);
}

static int run_cvode(hsi_run_ctx *ctx, double t0, double *y)
{
    cv_run d = {.ctx = ctx};
    /* CVODE steps inside CVode(): the peaks are those of its outputs (samples, snapshots) and
     * its end, not located */
    ctx->pk.at_outputs = 1;
    const int s = cv_setup(&d, t0, y);
    if (s) {
        hsi_run_end(ctx, NULL, HS_EVENT_FAILURE, t0, y, y);
        snprintf(ctx->res->message, sizeof ctx->res->message, "CVODE set-up failed: %s",
                 d.message[0] ? d.message : (s == HS_ENOMEM ? "out of memory" : "bad option"));
    } else {
        cv_loop(&d, t0, y);
        cv_statistics(&d, &ctx->res->stats);
    }
    cv_free(&d);
    return s == HS_ENOMEM ? HS_ENOMEM : HS_SUCCESS;
}

/* RK4's step means nothing here: recorded as 0. */
static void resolve_cvode(hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo)
{
    (void)nd, (void)mo;
    o->rk4_step = 0.0;
}

const hsi_stepper hsi_stepper_cvode = {.name = "cvode", .resolve = resolve_cvode, .run = run_cvode};
