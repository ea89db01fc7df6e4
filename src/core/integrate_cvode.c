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

typedef struct cv_data {
    hs_run_ctx *ctx;
    hs_jacobian *jac;
    long jac_rhs;
    char message[200];
} cv_data;

/* HS_EDOMAIN / HS_ESINGULAR are recoverable: CVODE retries with a smaller step. */
static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    cv_data *d = ud;
    int s = hs_model_rhs(d->ctx->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return s == HS_SUCCESS ? 0 : (s == HS_EDOMAIN || s == HS_ESINGULAR ? 1 : -1);
}

static int cv_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    cv_data *d = ud;
    int s = hs_event_functions(d->ctx->m, d->ctx->opt, t, N_VGetArrayPointer(y), g);
    if (s) {
        snprintf(d->message, sizeof d->message, "event functions %s at t = %.9g",
                 s == HS_EINVAL ? "not finite" : "outside the model", t);
        return -1;
    }
    /* CVODE evaluates g at every step's end, so the gap is noted at the steps (and at most one
     * step past a terminal root, a difference of one step's descent) */
    hs_run_note_gap(d->ctx, g);
    return 0;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)t1, (void)t2, (void)t3;
    cv_data *d = ud;
    int s = hs_jacobian_eval(d->jac, d->ctx->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                             SUNSparseMatrix_Data(J), &d->jac_rhs);
    return s == HS_SUCCESS ? 0 : 1;
}

static void cv_errors(int code, const char *module, const char *function, char *msg, void *ud)
{
    cv_data *d = ud;
    if (code < 0 && d->message[0] == '\0')
        snprintf(d->message, sizeof d->message, "%s %s: %s", module, function, msg);
}

static int run_cvode(hs_run_ctx *ctx, double t0, double *y)
{
    const hs_run_options *o = ctx->opt;
    hs_run_result *res = ctx->res;
    const hs_layout l = hs_model_layout(ctx->m);
    const sunindextype n = (sunindextype)ctx->n;
    const int elastic = hs_model_options_get(ctx->m)->structure == HS_STRUCTURE_ELASTIC;
    cv_data d = {ctx, NULL, 0, ""};
    SUNContext sctx = NULL;
    N_Vector yv = NULL, atol = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    SUNNonlinearSolver NLS = NULL;
    void *mem = NULL;
    int status = HS_ENOMEM;
    if (SUNContext_Create(NULL, &sctx)) goto done;
    yv = N_VNew_Serial(n, sctx);
    atol = N_VNew_Serial(n, sctx);
    mem = CVodeCreate(o->method == HS_METHOD_ADAMS ? CV_ADAMS : CV_BDF, sctx);
    if (!yv || !atol || !mem) goto done;
    memcpy(N_VGetArrayPointer(yv), y, ctx->n * sizeof *y);
    double *at = N_VGetArrayPointer(atol);
    for (size_t i = 0; i < ctx->n; i++) at[i] = o->atol_contact;
    if (elastic) {
        for (size_t i = l.a; i < l.da; i++) at[i] = o->atol_displacement;
        for (size_t i = l.da; i < l.c; i++) at[i] = o->atol_velocity;
    }
    status = HS_EINVAL;
    int f = CVodeInit(mem, cv_rhs, t0, yv);
    f = f ? f : CVodeSetUserData(mem, &d);
    f = f ? f : CVodeSetErrHandlerFn(mem, cv_errors, &d);
    f = f ? f : CVodeSVtolerances(mem, o->rtol, atol);
    f = f ? f : CVodeSetMaxNumSteps(mem, o->max_steps);
    f = f ? f : CVodeSetStopTime(mem, o->t_end);
    if (!f && o->max_order > 0) f = CVodeSetMaxOrd(mem, o->max_order);
    if (!f && o->max_step > 0) f = CVodeSetMaxStep(mem, o->max_step);
    if (!f && o->method == HS_METHOD_BDF) f = CVodeSetStabLimDet(mem, o->stability_limit_detection ? SUNTRUE : SUNFALSE);
    if (f) goto done;
    status = HS_ENOMEM;
    if (o->linear_solver == HS_LINSOL_FIXED_POINT) {
        NLS = SUNNonlinSol_FixedPoint(yv, 0, sctx);
        if (!NLS || CVodeSetNonlinearSolver(mem, NLS)) goto done;
    } else if (o->linear_solver == HS_LINSOL_KLU) {
        if (hs_jacobian_alloc(ctx->m, &d.jac)) goto done;
        const size_t nnz = hs_jacobian_nnz(d.jac);
        A = SUNSparseMatrix(n, n, (sunindextype)nnz, CSC_MAT, sctx);
        if (!A) goto done;
        sunindextype *cp = SUNSparseMatrix_IndexPointers(A), *ri = SUNSparseMatrix_IndexValues(A);
        const size_t *jcp = hs_jacobian_colptr(d.jac), *jri = hs_jacobian_rowind(d.jac);
        for (size_t i = 0; i <= ctx->n; i++) cp[i] = (sunindextype)jcp[i];
        for (size_t i = 0; i < nnz; i++) ri[i] = (sunindextype)jri[i];
        LS = SUNLinSol_KLU(yv, A, sctx);
        if (!LS || CVodeSetLinearSolver(mem, LS, A) || CVodeSetJacFn(mem, cv_jac)) goto done;
    } else {
        A = SUNDenseMatrix(n, n, sctx);
        LS = A ? SUNLinSol_Dense(yv, A, sctx) : NULL;
        if (!LS || CVodeSetLinearSolver(mem, LS, A)) goto done;
    }
    if (CVodeRootInit(mem, HS_NROOTS, cv_roots)) goto done;
    int dirs[HS_NROOTS];
    for (int i = 0; i < HS_NROOTS; i++) dirs[i] = -1; /* every event is a fall through zero */
    CVodeSetRootDirection(mem, dirs);
    CVodeSetNoInactiveRootWarn(mem);

    status = HS_SUCCESS;
    double t = t0;
    for (;;) {
        const double tout = fmin(ctx->next_out, o->t_end);
        f = CVode(mem, tout, yv, &t, CV_NORMAL);
        double *yd = N_VGetArrayPointer(yv);
        if (f == CV_ROOT_RETURN) {
            int found[HS_NROOTS];
            CVodeGetRootInfo(mem, found);
            memcpy(y, yd, ctx->n * sizeof *y);
            res->end = hs_run_event_from_roots(ctx, found, t, y);
            break;
        }
        if (f == CV_TSTOP_RETURN || (f == CV_SUCCESS && t >= o->t_end)) {
            memcpy(y, yd, ctx->n * sizeof *y);
            res->end = (hs_event){HS_EVENT_END_TIME, t, 0.0, 0.0};
            break;
        }
        if (f < 0) {
            memcpy(y, yd, ctx->n * sizeof *y);
            res->end = (hs_event){HS_EVENT_FAILURE, t, 0.0, 0.0};
            char *flag = CVodeGetReturnFlagName(f); /* malloc'ed by SUNDIALS */
            snprintf(res->message, sizeof res->message, "CVODE failed (%s) at t = %.9g: %s",
                     flag ? flag : "?", t, d.message[0] ? d.message : "no message");
            free(flag);
            break;
        }
        if (hs_run_output(ctx, t, yd)) {
            memcpy(y, yd, ctx->n * sizeof *y);
            res->end = (hs_event){HS_EVENT_FAILURE, t, 0.0, 0.0};
            break;
        }
    }
    hs_stats *st = &res->stats;
    long v;
    if (!CVodeGetNumSteps(mem, &v)) st->steps = v;
    if (!CVodeGetNumRhsEvals(mem, &v)) st->rhs_evals = v;
    if (!CVodeGetNumErrTestFails(mem, &v)) st->error_test_fails = v;
    if (!CVodeGetNumNonlinSolvIters(mem, &v)) st->nonlinear_iters = v;
    if (!CVodeGetNumNonlinSolvConvFails(mem, &v)) st->nonlinear_fails = v;
    if (!CVodeGetNumGEvals(mem, &v)) st->root_evals = v;
    if (o->method == HS_METHOD_BDF && !CVodeGetNumStabLimOrderReds(mem, &v)) st->stability_order_reductions = v;
    if (o->linear_solver != HS_LINSOL_FIXED_POINT) {
        if (!CVodeGetNumLinSolvSetups(mem, &v)) st->linear_setups = v;
        if (!CVodeGetNumJacEvals(mem, &v)) st->jacobian_evals = v;
        if (!CVodeGetNumLinRhsEvals(mem, &v)) st->rhs_evals_jacobian = v;
    }
    st->rhs_evals_jacobian += d.jac_rhs;
    st->rhs_evals += st->rhs_evals_jacobian;
done:
    if (status == HS_ENOMEM || status == HS_EINVAL) {
        res->end = (hs_event){HS_EVENT_FAILURE, t0, 0.0, 0.0};
        snprintf(res->message, sizeof res->message, "CVODE set-up failed: %s",
                 d.message[0] ? d.message : (status == HS_ENOMEM ? "out of memory" : "bad option"));
    }
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNNonlinSolFree(NLS);
    SUNMatDestroy(A);
    N_VDestroy(yv);
    N_VDestroy(atol);
    hs_jacobian_free(d.jac);
    SUNContext_Free(&sctx);
    return status == HS_ENOMEM ? HS_ENOMEM : HS_SUCCESS;
}

const hs_stepper_type hs_stepper_cvode = {"cvode", run_cvode};
