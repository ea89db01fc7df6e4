#include "config_keys.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "suggest.h"

/* Enum members are stored as ints (hsi_key_set_int); every enum of names.h is one. */
_Static_assert(sizeof(hs_structure) == sizeof(int) && sizeof(hs_motion) == sizeof(int) &&
                   sizeof(hs_integrator) == sizeof(int) && sizeof(hs_method) == sizeof(int) &&
                   sizeof(hs_linear_solver) == sizeof(int) && sizeof(hs_expo_scheme) == sizeof(int) &&
                   sizeof(hs_flow_model) == sizeof(int),
               "enum members must be int-sized");

/* Keys that set more than one member. A time step (or end time) in seconds replaces one given
 * in h'/V and vice versa: the later layer (run over defaults) says what it wants. NaN marks an
 * SI value as not given (hs_case_setup). */
static void set_atol(hs_case *c, double v)
{
    c->run.atol_displacement = c->run.atol_velocity = c->run.atol_contact = v;
}
static void set_step(hs_case *c, double v) { c->time_step = v; }
static void set_step_nd(hs_case *c, double v) { c->run.rk4_step = v, c->time_step = (double)NAN; }
static void set_end(hs_case *c, double v) { c->end_time = v; }
static void set_end_nd(hs_case *c, double v) { c->run.t_end = v, c->end_time = (double)NAN; }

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

#define MEMBER(m) .offset = offsetof(hs_case, m), .size = sizeof(((hs_case *)0)->m)
/* a value judged by the check of its member (error.h) */
#define REAL(p, u, f, m)                                                  \
    {                                                                     \
        .path = p, .type = HSI_KEY_REAL, .unit = u, .field = f, MEMBER(m) \
    }
#define REAL_SET(p, u, f, fn)                                                  \
    {                                                                          \
        .path = p, .type = HSI_KEY_REAL, .unit = u, .field = f, .set_real = fn \
    }
#define INT(p, f, m)                                                       \
    {                                                                      \
        .path = p, .type = HSI_KEY_INT, .unit = "1", .field = f, MEMBER(m) \
    }
#define ENUM(p, set, f, m)                                                    \
    {                                                                         \
        .path = p, .type = HSI_KEY_ENUM, .names = &set, .field = f, MEMBER(m) \
    }
/* a value of the I/O layer, with its range */
#define IO_REAL(p, u, lo_, hi_, m)                                                                              \
    {                                                                                                           \
        .path = p, .type = HSI_KEY_REAL, .unit = u, .lo = lo_, .hi = hi_, .lo_open = 1, .hi_open = 1, MEMBER(m) \
    }
#define IO_INT(p, lo_, hi_, m)                                                       \
    {                                                                                \
        .path = p, .type = HSI_KEY_INT, .unit = "1", .lo = lo_, .hi = hi_, MEMBER(m) \
    }
#define IO_LIST(p, u, lo_, hi_, fn, max)                                                                       \
    {                                                                                                          \
        .path = p, .type = HSI_KEY_REAL_LIST, .unit = u, .lo = lo_, .hi = hi_, .set_list = fn, .list_max = max \
    }
#define IO_BOOL(p, m)                                                             \
    {                                                                             \
        .path = p, .type = HSI_KEY_BOOL, .unit = "1", .lo = 0, .hi = 1, MEMBER(m) \
    }
/* strings (material, output.file) are read by the reader itself */
#define STRING(p, batch)                                       \
    {                                                          \
        .path = p, .type = HSI_KEY_STRING, .batch_only = batch \
    }

static const hsi_key keys[] = {
    STRING("shell.material", 0),
    REAL("shell.radius", "m", "radius", params.radius),
    REAL("shell.thickness", "m", "thickness", params.thickness),
    REAL("shell.youngs_modulus", "Pa", "youngs_modulus", params.youngs_modulus),
    REAL("shell.poisson_ratio", "1", "poisson_ratio", params.poisson_ratio),
    REAL("shell.density", "kg/m3", "shell_density", params.shell_density),
    REAL("water.depth", "m", "depth", params.depth),
    REAL("water.density", "kg/m3", "water_density", params.water_density),
    REAL("impact.velocity", "m/s", "velocity", params.velocity),
    ENUM("impact.motion", hs_motion_names, "motion", model.motion),
    ENUM("model.structure", hs_structure_names, "structure", model.structure),
    ENUM("model.flow", hs_flow_model_names, "flow", model.flow),
    INT("model.modes", "modes", params.modes),
    INT("model.quadrature_nodes", "quadrature_nodes", model.quadrature_nodes),
    REAL("model.max_contact_angle", "rad", "max_contact_angle", run.max_contact_angle),
    REAL("model.contact_gap", "m", "contact_gap", contact_gap),
    REAL("model.capture_angle", "rad", "capture_angle", run.capture_angle),
    REAL("model.entry_depth", "m", "entry_depth", entry_depth),
    ENUM("solver.integrator", hs_integrator_names, "integrator", run.integrator),
    ENUM("solver.method", hs_method_names, "method", run.method),
    ENUM("solver.linear_solver", hs_linear_solver_names, "linear_solver", run.linear_solver),
    ENUM("solver.exponential_scheme", hs_expo_scheme_names, "expo_scheme", run.expo_scheme),
    REAL("solver.rtol", "1", "rtol", run.rtol),
    REAL_SET("solver.atol", "1", "atol_displacement atol_velocity atol_contact", set_atol),
    REAL("solver.atol_displacement", "1", "atol_displacement", run.atol_displacement),
    REAL("solver.atol_velocity", "1", "atol_velocity", run.atol_velocity),
    REAL("solver.atol_contact", "1", "atol_contact", run.atol_contact),
    REAL_SET("solver.time_step", "s", "rk4_step", set_step),
    REAL_SET("solver.time_step_nd", "1", "rk4_step", set_step_nd),
    REAL_SET("solver.end_time", "s", "t_end", set_end),
    REAL_SET("solver.end_time_nd", "1", "t_end", set_end_nd),
    REAL("solver.start_time_nd", "1", "t0", run.t0),
    INT("solver.max_steps", "max_steps", run.max_steps),
    INT("solver.max_order", "max_order", run.max_order),
    REAL("solver.max_step", "s", "max_step", max_step),
    STRING("output.file", 1),
    IO_REAL("output.sample_interval", "s", 0, HUGE_VAL, sample_interval),
    IO_INT("output.max_samples", 1, 1e15, max_samples),
    IO_BOOL("output.series", series),
    IO_LIST("output.probe_angles", "rad", -HS_PI, HS_PI, set_probes, HS_PROBES_MAX),
    IO_LIST("output.snapshot_times", "s", 0, HUGE_VAL, set_snapshots, HS_SNAPSHOTS_MAX),
    IO_INT("output.snapshot_points", 2, 100000, snapshot_points),
    IO_INT("output.compression", 0, 9, compression),
};

_Static_assert(sizeof keys / sizeof keys[0] <= HSI_KEYS_MAX, "the key table outgrew HSI_KEYS_MAX (config_keys.h)");

const hsi_key *hsi_keys(size_t *count)
{
    *count = sizeof keys / sizeof keys[0];
    return keys;
}

const hsi_key *hsi_key_find(const char *path)
{
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (strcmp(keys[i].path, path) == 0) return &keys[i];
    return NULL;
}

const char *hsi_key_label(const char *path)
{
    /* the paper's symbols (primes: dimensional) */
    static const struct {
        const char *path, *label;
    } labels[] = {{"shell.radius", "shell radius R'"},
                  {"shell.thickness", "wall thickness h0"},
                  {"shell.youngs_modulus", "Young's modulus E"},
                  {"shell.poisson_ratio", "Poisson's ratio nu"},
                  {"shell.density", "shell density rho_s"},
                  {"water.depth", "layer depth h'"},
                  {"water.density", "water density rho"},
                  {"impact.velocity", "impact speed V"},
                  {"impact.motion", "motion (0 free, 1 constant velocity)"},
                  {"model.modes", "ring modes N"}};
    for (size_t i = 0; i < sizeof labels / sizeof labels[0]; i++)
        if (strcmp(labels[i].path, path) == 0) return labels[i].label;
    return path;
}

void hsi_key_name(const char *path, char *out, size_t len)
{
    size_t i = 0;
    for (; len > 0 && path[i] && i + 1 < len; i++) out[i] = path[i] == '.' ? '_' : path[i];
    if (len > 0) out[i] = '\0';
}

void hsi_key_set_real(const hsi_key *k, hs_case *c, double v)
{
    if (k->set_real)
        k->set_real(c, v);
    else
        memcpy((char *)c + k->offset, &v, sizeof v);
}

int hsi_key_set_int(const hsi_key *k, hs_case *c, long long v)
{
    if (k->size == sizeof(int)) {
        if (v < INT_MIN || v > INT_MAX) return -1;
        const int i = (int)v;
        memcpy((char *)c + k->offset, &i, sizeof i);
    } else {
        if (v < LONG_MIN || v > LONG_MAX) return -1;
        const long l = (long)v;
        memcpy((char *)c + k->offset, &l, sizeof l);
    }
    return 0;
}

int hsi_key_has_field(const hsi_key *k, const char *field)
{
    /* a key of the I/O layer is judged under its own name (output.max_samples: max_samples) */
    if (k->field == NULL) return strcmp(strchr(k->path, '.') + 1, field) == 0;
    const size_t n = strlen(field);
    for (const char *p = k->field; p && *p;) {
        const char *end = strchr(p, ' ');
        const size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len == n && strncmp(p, field, n) == 0) return 1;
        p = end ? end + 1 : p + len;
    }
    return 0;
}

const char *hs_config_suggest(const char *key)
{
    hsi_suggest sg = hsi_suggest_begin(key, 3);
    const char *dot = strchr(key, '.');
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        size_t d = hsi_edit_distance(key, keys[i].path);
        /* a right name in the wrong section ("shell.depth") is a near miss too */
        const char *kd = strchr(keys[i].path, '.');
        if (dot && kd && strcmp(dot, kd) == 0 && d > 2) d = 2;
        /* and so is a truncated name ("shell.thick") */
        if (strlen(key) > 4 && strncmp(keys[i].path, key, strlen(key)) == 0 && d > 1) d = 1;
        /* and a name without its section ("thickness", or misspelt, "thicknes"): one edit more
         * than the name's own */
        if (dot == NULL && kd) {
            const size_t dn = hsi_edit_distance(key, kd + 1);
            if (dn != SIZE_MAX && dn + 1 < d) d = dn + 1;
        }
        hsi_suggest_offer_at(&sg, keys[i].path, d);
    }
    return sg.best;
}
