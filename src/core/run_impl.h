/* Shared by the integrators (private): the run context, sampling and the stepper vtable. */
#ifndef HYDROSHELL_RUN_IMPL_H
#define HYDROSHELL_RUN_IMPL_H

#include "hydroshell/run.h"

typedef struct hs_run_ctx {
    hs_model *m;
    const hs_run_options *opt;
    hs_observer obs;
    void *obs_ctx;
    double sample_interval;
    double next_sample_grid; /* the next multiple of sample_interval to sample at */
    size_t next_snapshot;    /* index of the next snapshot time */
    double next_out;         /* the next output time: min(next_sample_grid, next snapshot) */
    double last_sample;      /* time of the last sample taken */
    size_t n;           /* state size */
    double *work;       /* n doubles of scratch for the sampler */
    hs_run_result *res;
    int observer_stopped;
    double min_gap;     /* smallest min over [0, c] of H noted so far (hs_run_note_gap) */
} hs_run_ctx;

/* One integrator: runs from (opt->t0 resolved, y) to the terminal event, filling res->end,
 * res->stats and res->message; y receives the final state. Returns HS_SUCCESS when the run
 * was carried out (whatever its ending) or HS_ENOMEM. */
typedef struct hs_stepper_type {
    const char *name;
    int (*run)(hs_run_ctx *ctx, double t0, double *y);
} hs_stepper_type;

extern const hs_stepper_type hs_stepper_cvode;
extern const hs_stepper_type hs_stepper_rk4;

/* Evaluates the model at (t, y) and calls the observer; returns nonzero if the observer asked
 * to stop (or the state could not be evaluated). */
int hs_run_sample(hs_run_ctx *ctx, double t, const double *y);

/* Called by an integrator with the state at t = ctx->next_out: takes the sample and/or the
 * snapshot due there and advances next_out. Nonzero as hs_run_sample. */
int hs_run_output(hs_run_ctx *ctx, double t, const double *y);

/* The event functions at the model's current point (set by hs_model_rhs or
 * hs_model_kinematics), so an integrator that has just evaluated F there need not evaluate the
 * kinematics again. HS_EINVAL if any is NaN. */
int hs_event_values(const hs_model *m, const hs_run_options *opt, double *g);

/* Notes the gap min_x H from event values g (at an accepted step) for the penetration record
 * that tells no_entry from reflection. */
void hs_run_note_gap(hs_run_ctx *ctx, const double *g);

/* The terminal event among the roots flagged in found[] (priority: bottom, reversal, jet,
 * validity), with x and theta from the current point of the model (set at (t, y) here); the
 * gap at (t, y) is noted too. */
hs_event hs_run_event_from_roots(hs_run_ctx *ctx, const int *found, double t, const double *y);

#endif
