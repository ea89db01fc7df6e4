/* Shared by the integrators (private): the run context (run_context.c), sampling, the end of
 * a run and the stepper vtable. Every integrator is one file defining one hsi_stepper, listed
 * in the table of run.c under its enum value (names.h). */
#ifndef HYDROSHELL_RUN_IMPL_H
#define HYDROSHELL_RUN_IMPL_H

#include "hydroshell/run.h"

/* The tracker of a run's peaks (peaks.c): the strains at the probes and a_2 are linear forms of
 * the displacements (a, b), so their rates are the same forms of the velocities (a', b'). */
typedef struct hsi_peaks {
    size_t nf;           /* forms: inner and outer strain per probe, then a_2 where N >= 2 */
    size_t np;           /* probes */
    size_t nc;           /* coefficients per form: a_0..a_N, b_1..b_N */
    double *coef;        /* nf x nc */
    double *d0, *d1;     /* nf rates at the ends of a piece of a step */
    double *v0, *v1, *v; /* nf values there, and scratch */
    double *ys;          /* n: a state of the continuous extension */
    double w_max;        /* the ring's highest in-vacuo frequency: a step's pieces are pi / w_max long */
    double *mode_amp;    /* N + 1: the largest max(|a_n|, |b_n|) seen so far (elastic, N >= 2) */
    size_t modes;        /* N where mode_amp is tracked, else 0 */
    int at_outputs;      /* note the points where samples are due (an integrator without steps of its own) */
} hsi_peaks;

/* The state of a step's continuous extension at the fraction sigma of the step (no model call). */
typedef void (*hsi_dense)(void *dctx, double sigma, double *y);

typedef struct hsi_run_ctx {
    hs_model *m;
    const hs_run_options *opt; /* resolved (hs_run_options_resolve) and checked */
    hs_observer obs;
    void *obs_ctx;
    double sample_interval;
    double next_sample_grid; /* the next multiple of sample_interval to sample at */
    size_t next_snapshot;    /* index of the next snapshot time */
    double next_out;         /* the next output time: min(next_sample_grid, next snapshot) */
    double last_sample;      /* time of the last sample taken */
    size_t n;                /* state size */
    double *work;            /* n doubles of scratch for the sampler */
    hs_run_result *res;
    int observer_stopped;
    int interrupted; /* opt->interrupt was seen set (hsi_run_interrupted) */
    double min_gap;  /* smallest min over [0, c] of H noted so far (hsi_run_note_gap) */
    hsi_peaks pk;
} hsi_run_ctx;

/* One integrator. resolve (optional) fills the automatic values of the options it owns; check
 * (optional) refuses what it cannot integrate, naming the field (error.h); both see options
 * whose common part run.c has already resolved. run integrates from (t0, y) to the terminal
 * event, ending with hsi_run_end (which fills res->end), and fills res->stats and, on failure,
 * res->message; y receives the final state. run returns HS_SUCCESS when the run was carried
 * out (whatever its ending) or HS_ENOMEM. */
typedef struct hsi_stepper {
    const char *name; /* its value of solver.integrator, as HS_INTEGRATOR_LIST names it */
    void (*resolve)(hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo);
    int (*check)(const hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo, const char **field,
                 char *msg, size_t msglen);
    int (*run)(hsi_run_ctx *ctx, double t0, double *y);
} hsi_stepper;

extern const hsi_stepper hsi_stepper_cvode;
extern const hsi_stepper hsi_stepper_rk4;
extern const hsi_stepper hsi_stepper_exponential;

/* The stepper of an integrator (NULL: none, or not an integrator). */
const hsi_stepper *hsi_stepper_of(hs_integrator integrator);

/* The context of a run from the resolved options: the sample grid and snapshot cursor start
 * after t0 (ctx.work is the caller's to allocate). */
hsi_run_ctx hsi_run_context(hs_model *m, const hs_run_options *o, double sample_interval, hs_observer obs,
                            void *obs_ctx, hs_run_result *res);

/* 1 (and the run marked interrupted) once opt->interrupt is set: every integrator polls it at
 * each step and before each right-hand side, and stops as on a failure when it is 1. */
int hsi_run_interrupted(hsi_run_ctx *ctx);

/* Evaluates the model at (t, y) and calls the observer; returns nonzero if the observer asked
 * to stop (or the state could not be evaluated). */
int hsi_run_sample(hsi_run_ctx *ctx, double t, const double *y);

/* Called by an integrator with the state at t = ctx->next_out: takes the sample and/or the
 * snapshot due there and advances next_out. Nonzero as hsi_run_sample. */
int hsi_run_output(hsi_run_ctx *ctx, double t, const double *y);

/* The event functions at the model's current point (set by hs_model_rhs or
 * hs_model_kinematics), so an integrator that has just evaluated F there need not evaluate the
 * kinematics again, and *lowest the smallest 1 + f over [0, c] (the gap H under the thin
 * layer). HS_EINVAL if any is NaN. */
int hsi_event_values(const hs_model *m, const hs_run_options *opt, double *g, double *lowest);

/* Notes the lowest point's gap min_x H of an accepted step (hsi_event_values) for the
 * penetration record that tells no_entry from reflection. */
void hsi_run_note_gap(hsi_run_ctx *ctx, double lowest);

/* The peaks tracker of ctx (the forms' coefficients from hs_strain_at), and res->peaks reset;
 * HS_ENOMEM or HS_SUCCESS. hsi_peaks_free frees it. */
int hsi_peaks_alloc(hsi_run_ctx *ctx);
void hsi_peaks_free(hsi_run_ctx *ctx);
/* Sets the peaks that summarise the whole run (the mode tail) once it has ended. */
void hsi_peaks_finish(hsi_run_ctx *ctx);

/* What the model's current point (t, y) gives the peaks: the margin c c' / (3 R) from the
 * kinematics; where hs_model_rhs was called there (evaluated >= 1) the force, and with
 * evaluated 2 the centre pressure too (its quadrature costs a quarter of a right-hand side: the
 * start and the end only); NaN otherwise. Taken before anything moves the model's point, noted
 * once the point is known to lie before the run's end. */
typedef struct hsi_point {
    double t, margin, force, centre_pressure, contact;
} hsi_point;
hsi_point hsi_run_point(const hsi_run_ctx *ctx, double t, int evaluated);
/* Notes p, and the forms' values at y unless y is NULL (hsi_run_note_step noted them). */
void hsi_run_note_point(hsi_run_ctx *ctx, const hsi_point *p, const double *y);
/* Notes the forms over the accepted step from (t, y0) to the fraction sigma_end of the step of
 * length h, y1 the state there: at the ends of pieces pi / w_max long, and every extremum where
 * a form's rate changes sign over a piece, located on the continuous extension dense to
 * opt->event_tolerance in time. */
void hsi_run_note_step(hsi_run_ctx *ctx, double t, double h, double sigma_end, const double *y0, const double *y1,
                       hsi_dense dense, void *dctx);

/* Ends the run at (t, yt): copies yt into y (unless they are the same array) and records the
 * terminal event in ctx->res->end: the one among the roots flagged in found[] (priority:
 * bottom, reversal, jet, validity; x and theta from the model evaluated at (t, yt), whose gap is
 * noted too) or, with found NULL, `kind` (end time or failure) at t. */
void hsi_run_end(hsi_run_ctx *ctx, const int *found, hs_event_kind kind, double t, const double *yt, double *y);

#endif
