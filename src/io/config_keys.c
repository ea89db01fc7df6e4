#include "config_keys.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Setters: one per key, so each knows its field and type (no offsets into enums). */
#define REAL_SETTER(fn, field)                                                                   \
    static void fn(hs_case *c, double v) { c->field = v; }
REAL_SETTER(set_radius, params.radius)
REAL_SETTER(set_thickness, params.thickness)
REAL_SETTER(set_youngs, params.youngs_modulus)
REAL_SETTER(set_poisson, params.poisson_ratio)
REAL_SETTER(set_shell_density, params.shell_density)
REAL_SETTER(set_depth, params.depth)
REAL_SETTER(set_water_density, params.water_density)
REAL_SETTER(set_velocity, params.velocity)
REAL_SETTER(set_max_angle, max_contact_angle)
REAL_SETTER(set_contact_gap, contact_gap)
REAL_SETTER(set_capture_angle, capture_angle)
REAL_SETTER(set_entry_depth, entry_depth)
REAL_SETTER(set_rtol, rtol)
REAL_SETTER(set_atol_d, atol_displacement)
REAL_SETTER(set_atol_v, atol_velocity)
REAL_SETTER(set_atol_c, atol_contact)
REAL_SETTER(set_start_nd, start_time_nd)
REAL_SETTER(set_sample, sample_interval)
REAL_SETTER(set_max_step, max_step)

static void set_atol(hs_case *c, double v) { c->atol_displacement = c->atol_velocity = c->atol_contact = v; }
/* A time step (or end time) in seconds replaces one given in h'/V and vice versa: the later
 * layer (run over defaults) says what it wants. */
static void set_step(hs_case *c, double v) { c->time_step = v, c->time_step_nd = 0.0; }
static void set_step_nd(hs_case *c, double v) { c->time_step_nd = v, c->time_step = 0.0; }
static void set_end(hs_case *c, double v) { c->end_time = v, c->end_time_nd = 0.0; }
static void set_end_nd(hs_case *c, double v) { c->end_time_nd = v, c->end_time = 0.0; }

static void set_modes(hs_case *c, long v) { c->params.modes = (int)v; }
static void set_nodes(hs_case *c, long v) { c->model.quadrature_nodes = (int)v; }
static void set_max_steps(hs_case *c, long v) { c->max_steps = v; }
static void set_max_order(hs_case *c, long v) { c->max_order = (int)v; }
static void set_snap_points(hs_case *c, long v) { c->snapshot_points = (int)v; }

static const char *const motion_names[] = {"free", "constant_velocity", NULL};
static const char *const structure_names[] = {"elastic", "rigid", NULL};
static const char *const integrator_names[] = {"cvode", "rk4", NULL};
static const char *const method_names[] = {"bdf", "adams", NULL};
static const char *const linsol_names[] = {"dense", "klu", "fixed_point", NULL};

static void set_motion(hs_case *c, int i) { c->model.motion = i ? HS_MOTION_CONSTANT_VELOCITY : HS_MOTION_FREE; }
static void set_structure(hs_case *c, int i) { c->model.structure = i ? HS_STRUCTURE_RIGID : HS_STRUCTURE_ELASTIC; }
static void set_integrator(hs_case *c, int i) { c->integrator = i ? HS_INTEGRATOR_RK4 : HS_INTEGRATOR_CVODE; }
static void set_method(hs_case *c, int i) { c->method = i ? HS_METHOD_ADAMS : HS_METHOD_BDF; }
static void set_linsol(hs_case *c, int i)
{
    c->linear_solver = i == 0 ? HS_LINSOL_DENSE : i == 1 ? HS_LINSOL_KLU : HS_LINSOL_FIXED_POINT;
}

static void set_probes(hs_case *c, const double *v, int n)
{
    c->n_probes = n;
    memcpy(c->probe_angles, v, (size_t)n * sizeof *v);
}
static void set_snapshots(hs_case *c, const double *v, int n)
{
    c->n_snapshots = n;
    memcpy(c->snapshot_times, v, (size_t)n * sizeof *v);
}

/* Strings (material, output.file) are handled by the reader itself: setters stay NULL. */
#define R(path, unit, lo, hi, lo_open, hi_open, fn)                                              \
    {path, HS_KEY_REAL, unit, lo, hi, lo_open, hi_open, 0, NULL, fn, NULL, NULL, NULL, 0}
#define I(path, lo, hi, fn) {path, HS_KEY_INT, "1", lo, hi, 0, 0, 0, NULL, NULL, fn, NULL, NULL, 0}
#define E(path, names, fn) {path, HS_KEY_ENUM, NULL, 0, 0, 0, 0, 0, names, NULL, NULL, fn, NULL, 0}
#define L(path, unit, lo, hi, fn, max)                                                           \
    {path, HS_KEY_REAL_LIST, unit, lo, hi, 0, 0, 0, NULL, NULL, NULL, NULL, fn, max}

static const hs_key keys[] = {
    {"shell.material", HS_KEY_STRING, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0},
    R("shell.radius", "m", 0, INFINITY, 1, 1, set_radius),
    R("shell.thickness", "m", 0, INFINITY, 1, 1, set_thickness),
    R("shell.youngs_modulus", "Pa", 0, INFINITY, 1, 1, set_youngs),
    R("shell.poisson_ratio", "1", -1, 0.5, 1, 1, set_poisson),
    R("shell.density", "kg/m3", 0, INFINITY, 1, 1, set_shell_density),
    R("water.depth", "m", 0, INFINITY, 1, 1, set_depth),
    R("water.density", "kg/m3", 0, INFINITY, 1, 1, set_water_density),
    R("impact.velocity", "m/s", 0, INFINITY, 1, 1, set_velocity),
    E("impact.motion", motion_names, set_motion),
    E("model.structure", structure_names, set_structure),
    I("model.modes", 1, HS_MODES_MAX, set_modes),
    I("model.quadrature_nodes", 4, 4096, set_nodes),
    R("model.max_contact_angle", "rad", 0, PI / 2, 1, 1, set_max_angle),
    R("model.contact_gap", "m", 0, INFINITY, 1, 1, set_contact_gap),
    R("model.capture_angle", "rad", 0, PI / 2, 1, 1, set_capture_angle),
    R("model.entry_depth", "m", 0, INFINITY, 1, 1, set_entry_depth),
    E("solver.integrator", integrator_names, set_integrator),
    E("solver.method", method_names, set_method),
    E("solver.linear_solver", linsol_names, set_linsol),
    R("solver.rtol", "1", 0, 1, 1, 1, set_rtol),
    R("solver.atol", "1", 0, INFINITY, 1, 1, set_atol),
    R("solver.atol_displacement", "1", 0, INFINITY, 1, 1, set_atol_d),
    R("solver.atol_velocity", "1", 0, INFINITY, 1, 1, set_atol_v),
    R("solver.atol_contact", "1", 0, INFINITY, 1, 1, set_atol_c),
    R("solver.time_step", "s", 0, INFINITY, 1, 1, set_step),
    R("solver.time_step_nd", "1", 0, INFINITY, 0, 1, set_step_nd),
    R("solver.end_time", "s", 0, INFINITY, 1, 1, set_end),
    R("solver.end_time_nd", "1", 0, INFINITY, 1, 1, set_end_nd),
    R("solver.start_time_nd", "1", 0, 1e-2, 1, 0, set_start_nd),
    I("solver.max_steps", 1, 1000000000L, set_max_steps),
    I("solver.max_order", 1, 12, set_max_order),
    R("solver.max_step", "s", 0, INFINITY, 1, 1, set_max_step),
    {"output.file", HS_KEY_STRING, NULL, 0, 0, 0, 0, 1, NULL, NULL, NULL, NULL, NULL, 0},
    R("output.sample_interval", "s", 0, INFINITY, 1, 1, set_sample),
    L("output.probe_angles", "rad", -PI, PI, set_probes, HS_PROBES_MAX),
    L("output.snapshot_times", "s", 0, INFINITY, set_snapshots, HS_SNAPSHOTS_MAX),
    I("output.snapshot_points", 2, 100000, set_snap_points),
};

const hs_key *hs_keys(size_t *count)
{
    *count = sizeof keys / sizeof keys[0];
    return keys;
}

const hs_key *hs_key_find(const char *path)
{
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (strcmp(keys[i].path, path) == 0) return &keys[i];
    return NULL;
}

size_t hs_edit_distance(const char *a, const char *b)
{
    const size_t n = strlen(a), m = strlen(b);
    if (n > 63 || m > 63) return (size_t)-1;
    size_t row[64];
    for (size_t j = 0; j <= m; j++) row[j] = j;
    for (size_t i = 1; i <= n; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= m; j++) {
            const size_t up = row[j];
            size_t best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[m];
}

const char *hs_config_suggest(const char *key)
{
    const char *best = NULL;
    size_t bd = (size_t)-1;
    const char *dot = strchr(key, '.');
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        size_t d = hs_edit_distance(key, keys[i].path);
        /* a right name in the wrong section ("shell.depth") is a near miss too */
        const char *kd = strchr(keys[i].path, '.');
        if (dot && kd && strcmp(dot, kd) == 0 && d > 2) d = 2;
        /* and so is a truncated name ("shell.thick") */
        if (strlen(key) > 4 && strncmp(keys[i].path, key, strlen(key)) == 0 && d > 1) d = 1;
        if (d < bd) bd = d, best = keys[i].path;
    }
    return bd <= 3 ? best : NULL;
}
