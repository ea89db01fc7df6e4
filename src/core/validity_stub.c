/* A stand-in for validity.c until it lands (deleted then): the hints of validity.h by its
 * comments' rules, enough for the results file's /study table to be written and tested. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hydroshell/validity.h"

unsigned hs_validity_hints(const hs_validity *v, unsigned *known)
{
    unsigned h = 0, k = 0;
    if (!isnan(v->contact_angle))
        k |= HS_HINT_CONTACT_ANGLE, h |= v->contact_angle > HS_VALIDITY_CONTACT_ANGLE ? HS_HINT_CONTACT_ANGLE : 0u;
    if (!isnan(v->ovalisation))
        k |= HS_HINT_OVALISATION, h |= v->ovalisation > HS_VALIDITY_OVALISATION ? HS_HINT_OVALISATION : 0u;
    if (!isnan(v->mode_tail)) k |= HS_HINT_MODES, h |= v->mode_tail > HS_VALIDITY_MODE_TAIL ? HS_HINT_MODES : 0u;
    if (v->at_validity_limit >= 0) k |= HS_HINT_VALIDITY_LIMIT, h |= v->at_validity_limit ? HS_HINT_VALIDITY_LIMIT : 0u;
    if (known) *known = k;
    return h;
}

const char *hs_hint_name(hs_hint h)
{
    switch (h) {
    case HS_HINT_CONTACT_ANGLE: return "contact_angle";
    case HS_HINT_OVALISATION: return "ovalisation";
    case HS_HINT_MODES: return "modes";
    case HS_HINT_VALIDITY_LIMIT: return "validity_limit";
    }
    return NULL;
}

void hs_hint_names(unsigned hints, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < HS_HINT_COUNT; i++)
        if (hints & (1u << i) && used < len)
            used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? " " : "", hs_hint_name((hs_hint)(1u << i)));
}

void hs_validity_reasons(const hs_validity *v, unsigned hints, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    if (hints & HS_HINT_CONTACT_ANGLE && used < len)
        used += (size_t)snprintf(buf + used, len - used, "%scontact angle %.1f deg beyond 30 deg", used ? "; " : "",
                                 v->contact_angle * 180.0 / 3.14159265358979323846);
    if (hints & HS_HINT_OVALISATION && used < len)
        used +=
            (size_t)snprintf(buf + used, len - used, "%sovalisation %.3g beyond 0.1", used ? "; " : "", v->ovalisation);
    if (hints & HS_HINT_MODES && used < len)
        used +=
            (size_t)snprintf(buf + used, len - used, "%smode tail %.3g beyond 0.03", used ? "; " : "", v->mode_tail);
    if (hints & HS_HINT_VALIDITY_LIMIT && used < len)
        snprintf(buf + used, len - used, "%sended at the validity limit", used ? "; " : "");
}
