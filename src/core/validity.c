/* The validity hints (validity.h; docs/model.md, "Validity hints"). */
#include "hydroshell/validity.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const names[HS_HINT_COUNT] = {"contact_angle", "ovalisation", "modes", "validity_limit"};

const char *hs_hint_name(hs_hint h)
{
    for (unsigned i = 0; i < HS_HINT_COUNT; i++)
        if ((unsigned)h == 1u << i) return names[i];
    return NULL;
}

unsigned hs_validity_hints(const hs_validity *v, unsigned *known)
{
    unsigned set = 0, judged = 0;
    /* an unknown measure (NaN) is neither set nor judged */
    if (!isnan(v->contact_angle)) {
        judged |= HS_HINT_CONTACT_ANGLE;
        if (v->contact_angle > HS_VALIDITY_CONTACT_ANGLE) set |= HS_HINT_CONTACT_ANGLE;
    }
    if (!isnan(v->ovalisation)) {
        judged |= HS_HINT_OVALISATION;
        if (v->ovalisation > HS_VALIDITY_OVALISATION) set |= HS_HINT_OVALISATION;
    }
    if (!isnan(v->mode_tail)) {
        judged |= HS_HINT_MODES;
        if (v->mode_tail > HS_VALIDITY_MODE_TAIL) set |= HS_HINT_MODES;
    }
    if (v->at_validity_limit >= 0) {
        judged |= HS_HINT_VALIDITY_LIMIT;
        if (v->at_validity_limit > 0) set |= HS_HINT_VALIDITY_LIMIT;
    }
    if (known) *known = judged;
    return set;
}

/* Appends s to buf (len bytes), separated by sep from what is there; truncates quietly. */
static void append(char *buf, size_t len, const char *sep, const char *s)
{
    const size_t at = strlen(buf);
    if (at + 1 >= len) return;
    snprintf(buf + at, len - at, "%s%s", at ? sep : "", s);
}

void hs_hint_names(unsigned hints, char *buf, size_t len)
{
    if (len == 0) return;
    buf[0] = '\0';
    for (unsigned i = 0; i < HS_HINT_COUNT; i++)
        if (hints & (1u << i)) append(buf, len, " ", names[i]);
}

void hs_validity_reasons(const hs_validity *v, unsigned hints, char *buf, size_t len)
{
    if (len == 0) return;
    buf[0] = '\0';
    const double deg = 180.0 / 3.14159265358979323846;
    char c[160];
    if (hints & HS_HINT_CONTACT_ANGLE) {
        snprintf(c, sizeof c,
                 "contact angle %.1f deg beyond %.0f deg, past the small slopes of the flow model (where the "
                 "paper questions its shallow water and flat turnover region)",
                 v->contact_angle * deg, HS_VALIDITY_CONTACT_ANGLE * deg);
        append(buf, len, "; ", c);
    }
    if (hints & HS_HINT_OVALISATION) {
        snprintf(c, sizeof c, "ovalisation |a_2| %.1f %% of R', beyond the %.0f %% of small deflections",
                 100.0 * v->ovalisation, 100.0 * HS_VALIDITY_OVALISATION);
        append(buf, len, "; ", c);
    }
    if (hints & HS_HINT_MODES) {
        snprintf(c, sizeof c,
                 "the top quarter of the modes carries %.1f %% of the curvature (more than %.0f %%): "
                 "too few modes for the strains",
                 100.0 * v->mode_tail, 100.0 * HS_VALIDITY_MODE_TAIL);
        append(buf, len, "; ", c);
    }
    if (hints & HS_HINT_VALIDITY_LIMIT)
        append(buf, len, "; ", "ended at the validity limit (c = R' theta_max): the answer stops where the model does");
}
