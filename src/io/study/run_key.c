/* A run's key (study.h, hs_case_key): the digest of everything that decides a run's results,
 * so that a run whose inputs did not change is reused instead of computed again
 * (docs/output.md, "Resuming and reusing runs"). Every member of the case is named here, each
 * with a label, in one fixed order; the static assertions below stop the build when a member
 * is added to one of the structures without being added to the key. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "digest.h"
#include "hydroshell/study.h"

/* The sizes on the one ABI the project builds for (x86-64 and aarch64 Linux, LP64): a change
 * means a member was added or removed, and this file must say whether it enters the key. */
#if defined(__LP64__)
_Static_assert(sizeof(hs_params) == 72, "hs_params changed: update hs_case_key");
_Static_assert(sizeof(hs_model_options) == 16, "hs_model_options changed: update hs_case_key");
_Static_assert(sizeof(hs_run_options) == 224, "hs_run_options changed: update hs_case_key");
_Static_assert(sizeof(hs_case) == 1288, "hs_case changed: update hs_case_key");
#endif

static void put_f(hsi_digest *d, const char *label, double v)
{
    hsi_digest_str(d, label);
    /* the bits, not a decimal form: equal keys mean bit-identical inputs */
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    hsi_digest_bytes(d, &bits, sizeof bits);
}

static void put_i(hsi_digest *d, const char *label, long long v)
{
    hsi_digest_str(d, label);
    const int64_t x = (int64_t)v;
    hsi_digest_bytes(d, &x, sizeof x);
}

static void put_s(hsi_digest *d, const char *label, const char *s)
{
    hsi_digest_str(d, label);
    hsi_digest_str(d, s);
}

void hs_case_key(const hs_case *c, char out[HS_KEY_LEN])
{
    hsi_digest d = hsi_digest_begin();
    put_i(&d, "numerics", HS_NUMERICS_VERSION);
    /* the material's name is written into the run (parameters/material) */
    put_s(&d, "material", c->material);
    const hs_params *p = &c->params;
    put_f(&d, "radius", p->radius);
    put_f(&d, "depth", p->depth);
    put_f(&d, "velocity", p->velocity);
    put_f(&d, "thickness", p->thickness);
    put_f(&d, "youngs_modulus", p->youngs_modulus);
    put_f(&d, "poisson_ratio", p->poisson_ratio);
    put_f(&d, "shell_density", p->shell_density);
    put_f(&d, "water_density", p->water_density);
    put_i(&d, "modes", p->modes);
    const hs_model_options *m = &c->model;
    put_i(&d, "structure", m->structure);
    put_i(&d, "motion", m->motion);
    put_i(&d, "quadrature_nodes", m->quadrature_nodes);
    put_i(&d, "flow", m->flow);
    /* the run options a case can set; the pointers (snapshot times, probes, start state,
     * observers, interrupt) are filled by the batch from the members below, or unused */
    const hs_run_options *r = &c->run;
    put_i(&d, "integrator", r->integrator);
    put_i(&d, "method", r->method);
    put_i(&d, "linear_solver", r->linear_solver);
    put_f(&d, "rtol", r->rtol);
    put_f(&d, "atol_displacement", r->atol_displacement);
    put_f(&d, "atol_velocity", r->atol_velocity);
    put_f(&d, "atol_contact", r->atol_contact);
    put_i(&d, "max_order", r->max_order);
    put_f(&d, "run.max_step", r->max_step);
    put_i(&d, "stability_limit_detection", r->stability_limit_detection);
    put_i(&d, "max_steps", r->max_steps);
    put_f(&d, "rk4_step", r->rk4_step);
    put_f(&d, "event_tolerance", r->event_tolerance);
    put_i(&d, "expo_scheme", r->expo_scheme);
    put_f(&d, "basis_drift", r->basis_drift);
    put_i(&d, "basis_every", r->basis_every);
    put_i(&d, "mass_direct", r->mass_direct);
    put_f(&d, "t0", r->t0);
    put_f(&d, "t_end", r->t_end);
    put_f(&d, "max_contact_angle", r->max_contact_angle);
    put_f(&d, "run.contact_gap", r->contact_gap);
    put_f(&d, "capture_angle", r->capture_angle);
    put_f(&d, "run.entry_depth", r->entry_depth);
    put_i(&d, "y0", r->y0 != NULL);
    put_f(&d, "time_step", c->time_step);
    put_f(&d, "end_time", c->end_time);
    put_f(&d, "max_step", c->max_step);
    put_f(&d, "contact_gap", c->contact_gap);
    put_f(&d, "entry_depth", c->entry_depth);
    /* the output options that shape the run's datasets */
    put_f(&d, "sample_interval", c->sample_interval);
    put_i(&d, "max_samples", c->max_samples);
    put_i(&d, "series", c->series != 0); /* -1 (not given) writes them, as 1 does */
    put_i(&d, "n_probes", c->n_probes);
    for (int i = 0; i < c->n_probes && i < HS_PROBES_MAX; i++) put_f(&d, "probe", c->probe_angles[i]);
    put_i(&d, "n_snapshots", c->n_snapshots);
    for (int i = 0; i < c->n_snapshots && i < HS_SNAPSHOTS_MAX; i++) put_f(&d, "snapshot", c->snapshot_times[i]);
    put_i(&d, "snapshot_points", c->snapshot_points);
    put_i(&d, "compression", c->compression);
    char hex[HSI_DIGEST_LEN];
    hsi_digest_hex(&d, hex);
    snprintf(out, HS_KEY_LEN, "%s", hex);
}
