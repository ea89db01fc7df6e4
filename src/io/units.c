#include "units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

#include "hydroshell/error.h"

struct hs_units {
    ut_system *sys;
};

int hs_units_alloc(hs_units **out, char *msg, size_t msglen)
{
    *out = NULL;
    /* UDUNITS reports through a process-wide handler; the messages it would print (database
     * overrides, parse failures) are replaced by ours. */
    ut_set_error_message_handler(ut_ignore);
    hs_units *u = calloc(1, sizeof *u);
    if (u == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    u->sys = ut_read_xml(NULL);
    if (u->sys == NULL) {
        free(u);
        return hs_error(msg, msglen, HS_EINVAL,
                        "cannot read the UDUNITS-2 unit database (libudunits2-data installed?)");
    }
    ut_unit *deg = ut_parse(u->sys, "degree", UT_ASCII);
    if (deg == NULL || ut_map_symbol_to_unit("deg", UT_ASCII, deg) != UT_SUCCESS) {
        ut_free(deg);
        hs_units_free(u);
        return hs_error(msg, msglen, HS_EINVAL, "UDUNITS-2 has no unit 'degree'");
    }
    ut_free(deg);
    *out = u;
    return HS_SUCCESS;
}

void hs_units_free(hs_units *u)
{
    if (u == NULL) return;
    ut_free_system(u->sys);
    free(u);
}

static const char *dimension_name(const char *si)
{
    static const struct {
        const char *si, *name;
    } names[] = {{"m", "a length"},        {"Pa", "a pressure"}, {"kg/m3", "a density"},
                 {"m/s", "a speed"},       {"s", "a time"},      {"rad", "an angle"},
                 {"1", "a pure number"}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(names[i].si, si) == 0) return names[i].name;
    return si;
}

int hs_units_parse(hs_units *u, const char *text, const char *si, double *value, char *msg,
                   size_t msglen)
{
    char buf[256];
    if (strlen(text) >= sizeof buf) return hs_error(msg, msglen, HS_EINVAL, "value too long");
    strcpy(buf, text);
    ut_trim(buf, UT_UTF8);
    /* The number is read apart from its unit: UDUNITS would read "0 deg" as a unit scaled
     * by zero, which it rejects. */
    char *end;
    const double number = strtod(buf, &end);
    if (end == buf || !isfinite(number))
        return hs_error(msg, msglen, HS_EINVAL, "\"%s\" does not start with a number (e.g. \"5.1 mm\")",
                        text);
    while (*end == ' ' || *end == '\t') end++;
    ut_unit *q = *end ? ut_parse(u->sys, end, UT_UTF8) : ut_get_dimensionless_unit_one(u->sys);
    if (q == NULL)
        return hs_error(msg, msglen, HS_EINVAL, "cannot read \"%s\": unknown unit \"%s\"", text, end);
    ut_unit *target = ut_parse(u->sys, si, UT_ASCII);
    int status = HS_SUCCESS;
    if (target == NULL) {
        status = hs_error(msg, msglen, HS_EINVAL, "internal: unit %s unknown to UDUNITS-2", si);
    } else if (!ut_are_convertible(q, target)) {
        status = hs_error(msg, msglen, HS_EINVAL, "\"%s\" is not %s (expected a unit convertible to %s)",
                          text, dimension_name(si), si);
    } else {
        cv_converter *cv = ut_get_converter(q, target);
        if (cv == NULL) {
            status = hs_error(msg, msglen, HS_EINVAL, "cannot convert \"%s\" to %s", text, si);
        } else {
            *value = cv_convert_double(cv, number);
            cv_free(cv);
        }
    }
    ut_free(target);
    ut_free(q);
    return status;
}
