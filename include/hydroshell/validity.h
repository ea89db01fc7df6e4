/* Where a run's answer stands against the model's own premises (docs/model.md, "Validity
 * hints"): a hint is a flag with its reason, never a refusal. The measures come from the run's
 * peaks (run.h) and end event; the limits are fixed here, one place, and documented.
 *
 * - contact angle: the paper ("Fluid-structure interaction during the impact of a cylindrical
 *   shell on a thin layer of water", section 7) questions its shallow-water flow and its flat
 *   turnover region once the contact region reaches theta >= 30 deg; a run whose largest
 *   c / R' passes HS_VALIDITY_CONTACT_ANGLE is flagged, under either flow.
 * - ovalisation: eqs (1)-(2) are a linear ring, of deflections small against the radius; a run
 *   whose largest |a_2| passes HS_VALIDITY_OVALISATION of R' is flagged.
 * - modes: the truncated series is judged by its own tail: the largest over the run of
 *   n^2 |a_n| (the modes' share of the curvature, which the strains follow) among the top
 *   quarter of the modes, against the largest over all modes n >= 2. Above HS_VALIDITY_MODE_TAIL
 *   the modes left out would carry strain of about that share.
 * - validity limit: the run ended at c = R theta_max (the event validity_limit). */
#ifndef HYDROSHELL_VALIDITY_H
#define HYDROSHELL_VALIDITY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HS_VALIDITY_CONTACT_ANGLE 0.52359877559829887 /* 30 deg, rad */
#define HS_VALIDITY_OVALISATION 0.1
#define HS_VALIDITY_MODE_TAIL 0.03

typedef enum hs_hint {
    HS_HINT_CONTACT_ANGLE = 1u << 0,
    HS_HINT_OVALISATION = 1u << 1,
    HS_HINT_MODES = 1u << 2,
    HS_HINT_VALIDITY_LIMIT = 1u << 3
} hs_hint;
#define HS_HINT_COUNT 4

/* A run's measures; NaN (or at_validity_limit < 0) where the run or the file does not say. */
typedef struct hs_validity {
    double contact_angle; /* largest c / R' reached, rad */
    double ovalisation;   /* largest |a_2| / R' (NaN: rigid) */
    double mode_tail;     /* the tail share above (NaN: rigid, fewer than 2 modes, or unknown) */
    int at_validity_limit;
} hs_validity;

/* The hints that hold (a bit set of hs_hint) and, in *known, those that could be judged. */
unsigned hs_validity_hints(const hs_validity *v, unsigned *known);
/* "contact_angle", "ovalisation", "modes", "validity_limit"; NULL for anything else. */
const char *hs_hint_name(hs_hint h);
/* The names of the hints set in `hints`, space-separated ("" for none), into buf. */
void hs_hint_names(unsigned hints, char *buf, size_t len);
/* One clause a hint set in `hints` ("contact angle 37.1 deg beyond 30 deg, the paper's limit of
 * its flow model; ..."), "; "-separated, into buf ("" for none). */
void hs_validity_reasons(const hs_validity *v, unsigned hints, char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif
