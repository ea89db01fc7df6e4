/* A whole impact: from the rigid-body start state to the event that ends it, with CVODE, the
 * fixed-step RK4 reference or the exponential integrator behind one interface, events located
 * by root finding, and the regime the impact fell into. Times are nondimensional (units of h'/V).
 *
 * Angles: one convention, theta = x/R, the model's own identification of the shell point over
 * the horizontal position x (eq 17, the projections of eqs 19-22, the strains). The event
 * angle, the capture angle and the validity limit (c = R theta_max) all use it. */
#ifndef HYDROSHELL_RUN_H
#define HYDROSHELL_RUN_H

#include <signal.h>
#include <stddef.h>

#include "hydroshell/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The event functions (CVODE root functions; the same ones in RK4). */
enum hs_root {
    HS_ROOT_REVERSAL = 0, /* U_c: the flux at c, falls through 0 when the wetting stops */
    HS_ROOT_BOTTOM,       /* min over [0, c] of H, minus the contact gap */
    HS_ROOT_JET,          /* H_c - 1: the jet root breaks down (c' -> infinity) */
    HS_ROOT_VALIDITY,     /* c_max - c */
    HS_NROOTS
};

/* Called at every sample time, once at the start and once at the end: (t, y) and the model evaluated there
 * (hs_model_rhs was called, so flow, pressure and accelerations are current). Returning
 * nonzero stops the run (regime failed, message "stopped by observer"). */
typedef int (*hs_observer)(void *ctx, double t, const double *y, hs_model *m);

/* The settings of a run (nondimensional). The AUTO and 0 values marked below are filled in by
 * hs_run_options_resolve; hs_run_options_check holds every check of them. */
typedef struct hs_run_options {
    hs_integrator integrator;
    hs_method method;               /* CVODE; AUTO: Adams (elastic), BDF (rigid) */
    hs_linear_solver linear_solver; /* CVODE; AUTO: fixed point for Adams, else KLU (elastic) or dense */
    /* Tolerances; 0 (the default): the integrator's own, CVODE's 1e-8 and 1e-12 (a, b), 1e-10
     * (a', b', c), the exponential integrator's HS_EXPO_RTOL and rtol / 1000 for every block. */
    double rtol;
    double atol_displacement;      /* a, b */
    double atol_velocity;          /* a', b' */
    double atol_contact;           /* c */
    int max_order;                 /* 0: CVODE's default (5 BDF, 12 Adams); at most 12 */
    double max_step;               /* 0: unlimited */
    int stability_limit_detection; /* BDF only; on by default */
    long max_steps;                /* per run */
    double rk4_step;               /* RK4 step (nondimensional); 0: HS_RK4_AUTO / omega_max. The
                                 exponential integrator: a fixed step if > 0, else adaptive
                                 under rtol/atol. Set to 0 for CVODE, which does not use it */
    double event_tolerance;        /* RK4 and exponential event location, in time (nondimensional) */
    hs_expo_scheme expo_scheme;    /* exponential integrator only */
    /* The exponential integrator's modal basis is refreshed when that pays for itself (its cost
     * against the shorter steps of a stale basis, docs/integration.md); instead, if > 0: */
    double basis_drift;       /* when the Rayleigh-quotient drift of a frequency passes this */
    int basis_every;          /* every so many steps */
    int mass_direct;          /* 1: the mass factorised at every rhs (hs_model_set_mass_reference) */
    double t0;                /* start time, at most 1e-2; 0 selects HS_T0_DEFAULT */
    double t_end;             /* end time */
    double max_contact_angle; /* theta_max [rad] in (0, 1): the run ends at c = R theta_max */
    double contact_gap;       /* bottom contact when min H reaches this gap (units of h') */
    double capture_angle;     /* theta* above this [rad] at bottom contact is fluid capture */
    double entry_depth;       /* a wetting reversal before the shell's lowest point has ever been
                                 this deep (units of h') is no_entry, after it reflection */
    /* Snapshot times (nondimensional, ascending, not owned): snapshot_observer (with the
     * observer's context) is called at each one the run reaches before its terminal event,
     * with the state there, separately from the samples. NULL/0: none. */
    const double *snapshot_times;
    size_t n_snapshot_times;
    hs_observer snapshot_observer;
    /* Probe angles theta (rad, not owned, at most HS_RUN_PROBES_MAX) whose inner and outer
     * strain extremes the run tracks in hs_run_result.peaks. NULL/0: none. */
    const double *probe_angles;
    size_t n_probe_angles;
    /* The state at t0 (hs_model_layout(m).size values, not owned); NULL: the rigid-body
     * asymptotic start state (hs_model_rigid_start), which is what every config run uses. */
    const double *y0;
    /* Polled at every step (CVODE: at every right-hand side too; NULL: never): once nonzero,
     * the run stops within one step and ends as a failure with the message "interrupted"
     * (a signal handler sets it; a sample interval longer than the run does not delay it). */
    const volatile sig_atomic_t *interrupt;
} hs_run_options;

/* t0 = 1e-6 (h'/V): where the rigid-body start state's O(t0) error no longer shows at 1e-6 in
 * the solution (docs/integration.md). */
#define HS_T0_DEFAULT 1e-6

/* Classical RK4 is stable for an undamped oscillation of circular frequency omega while
 * |h omega| <= 2 sqrt(2). hs_run refuses an RK4 step beyond it for the ring's highest in-vacuo
 * frequency (hs_shell_max_frequency): such a run does not fail, it ends in a spurious event. */
#define HS_RK4_STABILITY_LIMIT 2.8284271247461903
/* The automatic RK4 step: h omega_max = 1, 35 % of the limit, where RK4's error in the fastest
 * mode is already small (docs/integration.md, "RK4 convergence"). */
#define HS_RK4_AUTO 1.0
/* The exponential integrator's automatic rtol: with atol = rtol / 1000 the loosest measured that
 * meets the accuracy target T2 on every run of config/paper (benchmarks/bench_paper: 130 of 130;
 * 1e-9: 129). */
#define HS_EXPO_RTOL 3e-10

hs_run_options hs_run_options_default(void);

/* Fills the automatic values of o (AUTO method and linear solver, t0 = 0, the RK4 step) for
 * the model described by nd and mo: the one place where they are chosen. hs_run calls it. */
void hs_run_options_resolve(hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo);
/* Every check of o (resolved first, on a copy) for that model, RK4's stability limit included;
 * HS_EINVAL with the member in *field (error.h) and a message naming it. hs_run calls it. */
int hs_run_options_check(const hs_run_options *o, const hs_nondim *nd, const hs_model_options *mo, const char **field,
                         char *msg, size_t msglen);

#define HS_RUN_PROBES_MAX 32

/* One extreme of a run: its value and when (nondimensional time; NaN value: never seen). */
typedef struct hs_extreme {
    double value, t;
} hs_extreme;

/* The extremes of a run, tracked during the integration (docs/integration.md, "Peaks"): at
 * every accepted step end and at the end state, the strains' also inside the steps where the
 * integrator has a continuous extension (located: 1), independent of the sample interval.
 * Strains dimensionless (strain.h), the others in the model's units. The elastic structure's
 * only: strains and a_2 (NaN otherwise). */
typedef struct hs_run_peaks {
    size_t n_probes; /* = options.n_probe_angles */
    hs_extreme inner_max[HS_RUN_PROBES_MAX], inner_min[HS_RUN_PROBES_MAX];
    hs_extreme outer_max[HS_RUN_PROBES_MAX], outer_min[HS_RUN_PROBES_MAX];
    hs_extreme margin;          /* smallest c c' / (3 R), the wetting margin */
    hs_extreme ovalisation;     /* largest |a_2| (units of h') */
    hs_extreme force;           /* largest vertical force (hs_model_force), where F was evaluated */
    hs_extreme centre_pressure; /* largest p(0), likewise */
    hs_extreme contact;         /* largest c (units of h'), at the step ends and the end */
    /* The modal series' tail (validity.h): the largest n^2 max(|a_n|, |b_n|) over the step ends
     * among the top quarter of the modes (n >= N - N/4 = ceil(3N/4)), over the largest for n >= 2. NaN: rigid,
     * or fewer than 2 modes (with 2 or 3 the top quarter is the top mode: 2 modes give 1). */
    double mode_tail;
    int located; /* 1: strain extremes located on the continuous extension */
} hs_run_peaks;

typedef struct hs_stats {
    long steps, rhs_evals, rhs_evals_jacobian, jacobian_evals, linear_setups;
    long nonlinear_iters, nonlinear_fails, error_test_fails, root_evals, stability_order_reductions;
    long basis_refreshes; /* exponential: eigendecompositions of the water-loaded ring */
    /* exponential: the mass solves' conjugate-gradient iterations and fallbacks to the direct
     * factorisation (hs_model_mass_solve_stats; not stored in results files) */
    long mass_iterations, mass_fallbacks;
    double wall_seconds;
} hs_stats;

typedef struct hs_event {
    hs_event_kind kind;
    double t;     /* nondimensional time */
    double x;     /* where (bottom contact: x* of the minimum gap; others: c) */
    double theta; /* x / R: the shell point the model puts over x (eq 17) */
} hs_event;

typedef struct hs_run_result {
    hs_event end; /* the terminal event */
    hs_regime regime;
    hs_stats stats;
    hs_run_options options; /* the options as run: resolved (t0, the RK4 step, method, ...) */
    double min_gap;         /* smallest min over [0, c] of H seen at the steps and at the end
                           (units of h'; 1 - min_gap is the deepest penetration) */
    hs_run_peaks peaks;
    char message[256]; /* solver message when failed, else a short description */
} hs_run_result;

/* Runs one impact. y (size hs_model_layout(m).size) receives the final state. Samples are
 * taken at t0 and at multiples of sample_interval (> 0; 0 disables them), then at the end.
 * Returns HS_SUCCESS when the run was carried out (whatever regime it ended in, `failed`
 * included: see result), HS_EINVAL for bad options, HS_ENOMEM. */
int hs_run(hs_model *m, const hs_run_options *opt, double sample_interval, hs_observer obs, void *obs_ctx, double *y,
           hs_run_result *result);

/* The event functions at (t, y), g[HS_NROOTS]; also sets the model's current point.
 * Returns HS_EDOMAIN if the state is outside the model, HS_EINVAL if any g is NaN. */
int hs_event_functions(hs_model *m, const hs_run_options *opt, double t, const double *y, double *g);

#ifdef __cplusplus
}
#endif

#endif
