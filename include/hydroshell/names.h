/* Every set of names hydroshell reads or writes (config values, results attributes, messages),
 * each written once as an X-macro list X(ENUMERATOR, "name") from which the enum, the name
 * function and the parser are generated, so that a value is spelt alike wherever it is read or
 * written, and a value added in one place is known everywhere.
 *
 * For a list HS_FOO_LIST of type hs_foo this header gives
 *     typedef enum hs_foo { ..., HS_FOO_COUNT } hs_foo;
 *     const char *hs_foo_name(hs_foo v);              "unknown" outside the enum
 *     int hs_foo_parse(const char *text, hs_foo *v);  0, or nonzero for an unknown name
 *     extern const hs_names hs_foo_names;             for listings and error messages
 * Adding a value is one line in its list.
 */
#ifndef HYDROSHELL_NAMES_H
#define HYDROSHELL_NAMES_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One set of names, indexed by its enum. */
typedef struct hs_names {
    const char *what;        /* "integrator", "linear solver", ... */
    const char *const *name; /* name[v] for v in [0, count) */
    int count;
} hs_names;

/* The index of `text` in set, or -1. */
int hs_names_find(const hs_names *set, const char *text);
/* "a, b, c": the names of set joined into buf (truncated to len). */
const char *hs_names_join(const hs_names *set, char *buf, size_t len);

#define HS_NAMES_ENUMERATOR(e, name) e,
#define HS_NAMES_DECLARE(type, stem, LIST, COUNT)               \
    typedef enum type { LIST(HS_NAMES_ENUMERATOR) COUNT } type; \
    const char *stem##_name(type v);                            \
    int stem##_parse(const char *text, type *v);                \
    extern const hs_names stem##_names;

/* Defines the functions of one list, in the library that owns it (names.c, batch.c). */
#define HS_NAMES_ENTRY(e, name) [e] = name,
#define HS_NAMES_DEFINE(type, stem, LIST, COUNT, what)                                                      \
    static const char *const stem##_table[] = {LIST(HS_NAMES_ENTRY)};                                       \
    const hs_names stem##_names = {what, stem##_table, COUNT};                                              \
    const char *stem##_name(type v) { return (unsigned)v < (unsigned)COUNT ? stem##_table[v] : "unknown"; } \
    int stem##_parse(const char *text, type *v)                                                             \
    {                                                                                                       \
        const int i = hs_names_find(&stem##_names, text);                                                   \
        if (i < 0) return 1;                                                                                \
        *v = (type)i;                                                                                       \
        return 0;                                                                                           \
    }

/* ---- the lists ---- */

#define HS_STRUCTURE_LIST(X)                                                                      \
    X(HS_STRUCTURE_ELASTIC, "elastic")       /* the ring of eqs (23)-(24) */                      \
    X(HS_STRUCTURE_RIGID, "rigid")           /* rigid circle at constant unit speed, state (c) */ \
    X(HS_STRUCTURE_RIGID_FREE, "rigid_free") /* rigid circle of the shell's mass, falling freely */
HS_NAMES_DECLARE(hs_structure, hs_structure, HS_STRUCTURE_LIST, HS_STRUCTURE_COUNT)

/* The water under the shell: Korobkin's thin layer (the paper), or Wagner's deep water. */
#define HS_FLOW_LIST(X)                 \
    X(HS_FLOW_THIN_LAYER, "thin_layer") \
    X(HS_FLOW_WAGNER, "wagner")
HS_NAMES_DECLARE(hs_flow_model, hs_flow_model, HS_FLOW_LIST, HS_FLOW_COUNT)

#define HS_MOTION_LIST(X)     \
    X(HS_MOTION_FREE, "free") \
    X(HS_MOTION_CONSTANT_VELOCITY, "constant_velocity")
HS_NAMES_DECLARE(hs_motion, hs_motion, HS_MOTION_LIST, HS_MOTION_COUNT)

#define HS_INTEGRATOR_LIST(X)       \
    X(HS_INTEGRATOR_CVODE, "cvode") \
    X(HS_INTEGRATOR_RK4, "rk4")     \
    X(HS_INTEGRATOR_EXPONENTIAL, "exponential")
HS_NAMES_DECLARE(hs_integrator, hs_integrator, HS_INTEGRATOR_LIST, HS_INTEGRATOR_COUNT)

/* The exponential integrator's fourth-order scheme (docs/integration.md, "The exponential
 * integrator"). */
#define HS_EXPO_SCHEME_LIST(X)              \
    X(HS_EXPO_KROGSTAD, "krogstad")         \
    X(HS_EXPO_COX_MATTHEWS, "cox_matthews") \
    X(HS_EXPO_HOCHBRUCK_OSTERMANN, "hochbruck_ostermann")
HS_NAMES_DECLARE(hs_expo_scheme, hs_expo_scheme, HS_EXPO_SCHEME_LIST, HS_EXPO_SCHEME_COUNT)

/* AUTO: resolved by hs_run_options_resolve (run.h) for the structure at hand. */
#define HS_METHOD_LIST(X)     \
    X(HS_METHOD_AUTO, "auto") \
    X(HS_METHOD_BDF, "bdf")   \
    X(HS_METHOD_ADAMS, "adams")
HS_NAMES_DECLARE(hs_method, hs_method, HS_METHOD_LIST, HS_METHOD_COUNT)

#define HS_LINEAR_SOLVER_LIST(X)                                                                  \
    X(HS_LINSOL_AUTO, "auto")               /* follows the method and the structure */            \
    X(HS_LINSOL_DENSE, "dense")             /* Newton, SUNDenseMatrix, DQ Jacobian */             \
    X(HS_LINSOL_KLU, "klu")                 /* Newton, SUNSparseMatrix + KLU, hs_jacobian_eval */ \
    X(HS_LINSOL_FIXED_POINT, "fixed_point") /* no linear solver (Adams only) */
HS_NAMES_DECLARE(hs_linear_solver, hs_linear_solver, HS_LINEAR_SOLVER_LIST, HS_LINSOL_COUNT)

#define HS_EVENT_LIST(X)                            \
    X(HS_EVENT_NONE, "none")                        \
    X(HS_EVENT_REVERSAL, "wetting_reversal")        \
    X(HS_EVENT_BOTTOM, "bottom_contact")            \
    X(HS_EVENT_JET_BREAKDOWN, "jet_root_breakdown") \
    X(HS_EVENT_VALIDITY, "validity_limit")          \
    X(HS_EVENT_END_TIME, "end_time")                \
    X(HS_EVENT_FAILURE, "failure")
HS_NAMES_DECLARE(hs_event_kind, hs_event, HS_EVENT_LIST, HS_EVENT_COUNT)

#define HS_REGIME_LIST(X)                         \
    X(HS_REGIME_BOTTOM_CENTRE, "bottom_centre")   \
    X(HS_REGIME_FLUID_CAPTURE, "fluid_capture")   \
    X(HS_REGIME_REFLECTION, "reflection")         \
    X(HS_REGIME_NO_ENTRY, "no_entry")             \
    X(HS_REGIME_VALIDITY_LIMIT, "validity_limit") \
    X(HS_REGIME_TIME_LIMIT, "time_limit")         \
    X(HS_REGIME_FAILED, "failed")
HS_NAMES_DECLARE(hs_regime, hs_regime, HS_REGIME_LIST, HS_REGIME_COUNT)

#ifdef __cplusplus
}
#endif

#endif
