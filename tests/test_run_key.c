/* A run's key (hs_case_key): a digest of every member of a resolved case that decides its
 * results, and of nothing else. Equal keys let a run be reused or merged as the same run, so a
 * member the key missed would let two different runs pass for one, and a name or a build order
 * in it would keep one run from being recognised. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/study.h"

/* A probe or a snapshot at the end of a case's list. */
static void add_probe(hs_case *c, double angle) { c->probe_angles[c->n_probes++] = angle; }

static void add_snapshot(hs_case *c, double time) { c->snapshot_times[c->n_snapshots++] = time; }

/* The default case with one member changed by `edit` must have another key than the default's. */
typedef struct variant {
    const char *what;
    void (*edit)(hs_case *c);
} variant;

#define EDIT(fname, stmt) \
    static void fname(hs_case *c) { stmt; }

EDIT(e_radius, c->params.radius *= 1.01)
EDIT(e_depth, c->params.depth *= 1.01)
EDIT(e_velocity, c->params.velocity *= 1.01)
EDIT(e_thickness, c->params.thickness *= 1.01)
EDIT(e_youngs, c->params.youngs_modulus *= 1.01)
EDIT(e_poisson, c->params.poisson_ratio *= 1.01)
EDIT(e_shell_density, c->params.shell_density *= 1.01)
EDIT(e_water_density, c->params.water_density *= 1.01)
/* the smallest change of a double: the key takes its bits, not a rounded decimal form */
EDIT(e_velocity_ulp, c->params.velocity = nextafter(c->params.velocity, (double)INFINITY))
EDIT(e_modes, c->params.modes += 1)
EDIT(e_structure,
     c->model.structure = c->model.structure == HS_STRUCTURE_RIGID ? HS_STRUCTURE_ELASTIC : HS_STRUCTURE_RIGID)
EDIT(e_motion, c->model.motion = c->model.motion == HS_MOTION_FREE ? HS_MOTION_CONSTANT_VELOCITY : HS_MOTION_FREE)
EDIT(e_quadrature, c->model.quadrature_nodes += 8)
EDIT(e_flow, c->model.flow = c->model.flow == HS_FLOW_WAGNER ? HS_FLOW_THIN_LAYER : HS_FLOW_WAGNER)
EDIT(e_integrator, c->run.integrator = c->run.integrator == HS_INTEGRATOR_RK4 ? HS_INTEGRATOR_CVODE : HS_INTEGRATOR_RK4)
EDIT(e_rtol, c->run.rtol = c->run.rtol > 0 ? c->run.rtol * 0.5 : 1e-9)
EDIT(e_t_end, c->run.t_end = c->run.t_end > 0 ? c->run.t_end * 0.5 : 3.0)
EDIT(e_end_time, c->end_time = 2e-3)
EDIT(e_contact_gap, c->contact_gap = 1e-4)
EDIT(e_sample_interval, c->sample_interval *= 2.0)
EDIT(e_series, c->series = 0)
EDIT(e_probe_angle, c->probe_angles[1] += 1e-3)
EDIT(e_n_probes, c->n_probes -= 1)
EDIT(e_compression, c->compression = c->compression ? 0 : 4)
EDIT(e_material, snprintf(c->material, sizeof c->material, "%s", "aluminium"))

static const variant variants[] = {
    {"params.radius", e_radius},
    {"params.depth", e_depth},
    {"params.velocity", e_velocity},
    {"params.thickness", e_thickness},
    {"params.youngs_modulus", e_youngs},
    {"params.poisson_ratio", e_poisson},
    {"params.shell_density", e_shell_density},
    {"params.water_density", e_water_density},
    {"params.velocity by one ulp", e_velocity_ulp},
    {"params.modes", e_modes},
    {"model.structure", e_structure},
    {"model.motion", e_motion},
    {"model.quadrature_nodes", e_quadrature},
    {"model.flow", e_flow},
    {"run.integrator", e_integrator},
    {"run.rtol", e_rtol},
    {"run.t_end", e_t_end},
    {"end_time", e_end_time},
    {"contact_gap", e_contact_gap},
    {"sample_interval", e_sample_interval},
    {"series 0 (the default -1 writes them)", e_series},
    {"probe_angles[1]", e_probe_angle},
    {"n_probes", e_n_probes},
    {"compression", e_compression},
    {"material", e_material},
};

int main(void)
{
    ht t = {0};
    const hs_case base = hs_case_default();
    char k0[HS_KEY_LEN], k1[HS_KEY_LEN];
    hs_case_key(&base, k0);
    hs_case_key(&base, k1);
    ht_check(&t, strcmp(k0, k1) == 0, "the default case's key is the same in two calls (%s, %s)", k0, k1);
    ht_check(&t, strncmp(k0, "fnv1a64:", 8) == 0 && strlen(k0) == 8 + 16, "the key is \"fnv1a64:\" and 16 digits: %s",
             k0);

    hs_case c = base;
    snprintf(c.name, sizeof c.name, "%s", "another_name");
    hs_case_key(&c, k1);
    ht_check(&t, strcmp(k0, k1) == 0, "a changed name leaves the key as it was (%s, %s)", k0, k1);

    for (size_t i = 0; i < sizeof variants / sizeof variants[0]; i++) {
        c = base;
        variants[i].edit(&c);
        hs_case_key(&c, k1);
        ht_check(&t, strcmp(k0, k1) != 0, "a changed %s changes the key (%s, %s)", variants[i].what, k0, k1);
    }

    /* series: -1 (not given) writes the series as 1 does, so the two are the same run */
    c = base;
    c.series = 1;
    hs_case_key(&c, k1);
    ht_check(&t, base.series == -1 && strcmp(k0, k1) == 0, "series 1 has the key of series -1 (%s, %s)", k0, k1);

    /* snapshot times: the default has none; one snapshot, then another time for it */
    hs_case s1 = base, s2 = base;
    s1.n_snapshots = s2.n_snapshots = 1;
    s1.snapshot_times[0] = 2e-4;
    s2.snapshot_times[0] = 3e-4;
    char ks1[HS_KEY_LEN], ks2[HS_KEY_LEN];
    hs_case_key(&s1, ks1);
    hs_case_key(&s2, ks2);
    ht_check(&t, strcmp(ks1, k0) != 0, "a snapshot added changes the key (%s, %s)", k0, ks1);
    ht_check(&t, strcmp(ks1, ks2) != 0, "a changed snapshot time changes the key (%s, %s)", ks1, ks2);

    /* Two cases of the same settings built in different orders: the first set directly; the
     * second with its members set in the reverse order, a fifth probe and a snapshot added and
     * removed again on the way (the slots they used keep their values, which no run reads). */
    hs_case a = base;
    snprintf(a.name, sizeof a.name, "%s", "a");
    snprintf(a.material, sizeof a.material, "%s", "aluminium");
    a.params.velocity = 3.0;
    a.params.thickness = 4e-3;
    a.end_time = 1e-3;
    a.probe_angles[3] = 0.7;
    hs_case b = base;
    add_snapshot(&b, 5e-4);
    add_probe(&b, 1.2);
    b.probe_angles[3] = 0.7;
    b.n_probes--;
    b.n_snapshots--;
    b.end_time = 1e-3;
    b.params.thickness = 4e-3;
    b.params.velocity = 3.0;
    snprintf(b.material, sizeof b.material, "%s", "aluminium");
    snprintf(b.name, sizeof b.name, "%s", "b");
    char ka[HS_KEY_LEN], kb[HS_KEY_LEN];
    hs_case_key(&a, ka);
    hs_case_key(&b, kb);
    ht_check(&t, strcmp(ka, kb) == 0 && strcmp(ka, k0) != 0,
             "two cases of the same settings built in other orders have one key (%s, %s; default %s)", ka, kb, k0);
    return ht_finish(&t, "run_key");
}
