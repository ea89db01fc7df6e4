#include "units.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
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
    } names[] = {{"m", "a length"}, {"Pa", "a pressure"}, {"kg/m3", "a density"}, {"m/s", "a speed"},
                 {"s", "a time"},   {"rad", "an angle"},  {"1", "a pure number"}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(names[i].si, si) == 0) return names[i].name;
    return si;
}

/* The end of a decimal number at s ([+-] digits [. digits] [e [+-] digits], or one starting
 * with the point), or NULL: no hexadecimal, no inf or nan. */
static const char *decimal_end(const char *s)
{
    const char *p = s;
    if (*p == '+' || *p == '-') p++;
    const char *digits = p;
    while (isdigit((unsigned char)*p)) p++;
    int any = p > digits;
    if (*p == '.') {
        p++;
        const char *frac = p;
        while (isdigit((unsigned char)*p)) p++;
        any |= p > frac;
    }
    if (!any) return NULL;
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        if (*q == '+' || *q == '-') q++;
        const char *exp = q;
        while (isdigit((unsigned char)*q)) q++;
        if (q > exp) p = q;
    }
    return p;
}

/* A unit as one expression of unit symbols (letters, an optional power such as m3, m-3, s^-1),
 * multiplied or divided ("kg/m3", "N m", "kg.m-3"): no second number ("5 100 mm" would be
 * 500 mm), no offset ("@", "after", "from", "since", "ref": UDUNITS would shift the origin), no
 * parentheses (logarithmic units). 0, or -1 with the reason in why. */
static int plain_unit(const char *u, char *why, size_t len)
{
    static const char *const shifts[] = {"after", "from", "since", "ref"};
    for (const char *p = u; *p;) {
        if (*p == ' ' || *p == '\t' || *p == '*' || *p == '/' || *p == '.') {
            p++;
            continue;
        }
        if (*p == '@' || *p == '(' || *p == ')') {
            snprintf(why, len, "'%c' has no place in a unit here (one number, then one unit)", *p);
            return -1;
        }
        if (!(isalpha((unsigned char)*p) || (unsigned char)*p >= 0x80 || *p == '%' || *p == '_')) {
            snprintf(why, len, "\"%s\" holds a second number (give one number, then one unit)", u);
            return -1;
        }
        const char *start = p;
        while (isalpha((unsigned char)*p) || (unsigned char)*p >= 0x80 || *p == '%' || *p == '_') p++;
        for (size_t k = 0; k < sizeof shifts / sizeof shifts[0]; k++)
            if ((size_t)(p - start) == strlen(shifts[k]) && strncasecmp(start, shifts[k], strlen(shifts[k])) == 0) {
                snprintf(why, len, "'%s' would shift the unit's origin (offsets are not read)", shifts[k]);
                return -1;
            }
        /* its power: m3, m-3, s^-1 */
        if (*p == '^') p++;
        if ((*p == '-' || *p == '+') && isdigit((unsigned char)p[1])) p++;
        while (isdigit((unsigned char)*p)) p++;
        if (*p && !(*p == ' ' || *p == '\t' || *p == '*' || *p == '/' || *p == '.')) {
            snprintf(why, len, "cannot read the unit \"%s\"", u);
            return -1;
        }
    }
    return 0;
}

/* The angle units read (UDUNITS counts the radian a pure number, so a steradian or a percent
 * would convert to one). */
static int angle_unit(const char *u)
{
    static const char *const ok[] = {"rad",        "radian", "radians",   "mrad",      "urad",   "\xc2\xb5rad",
                                     "deg",        "degree", "degrees",   "\xc2\xb0",  "arcmin", "arcminute",
                                     "arcminutes", "arcsec", "arcsecond", "arcseconds"};
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++)
        if (strcmp(u, ok[i]) == 0) return 1;
    return 0;
}

int hs_units_parse(hs_units *u, const char *text, const char *si, double *value, char *msg, size_t msglen)
{
    char buf[256];
    if (strlen(text) >= sizeof buf) return hs_error(msg, msglen, HS_EINVAL, "value too long");
    strcpy(buf, text);
    ut_trim(buf, UT_UTF8);
    /* The number is read apart from its unit: UDUNITS would read "0 deg" as a unit scaled
     * by zero, which it rejects. */
    const char *end = decimal_end(buf);
    if (end == NULL)
        return hs_error(msg, msglen, HS_EINVAL, "\"%s\" does not start with a number (e.g. \"5.1 mm\")", text);
    if ((*end == 'x' || *end == 'X') && end > buf && end[-1] == '0')
        return hs_error(msg, msglen, HS_EINVAL, "\"%s\": write the number in decimal", text);
    char num[128];
    snprintf(num, sizeof num, "%.*s", (int)(end - buf), buf);
    const double number = strtod(num, NULL);
    if (!isfinite(number)) return hs_error(msg, msglen, HS_EINVAL, "\"%s\": the number is too large", text);
    while (*end == ' ' || *end == '\t') end++;
    char why[256];
    if (*end && plain_unit(end, why, sizeof why)) return hs_error(msg, msglen, HS_EINVAL, "\"%s\": %s", text, why);
    if (*end && strcmp(si, "1") == 0)
        return hs_error(msg, msglen, HS_EINVAL, "\"%s\": a pure number takes no unit (write %s)", text, num);
    if (*end && strcmp(si, "rad") == 0 && !angle_unit(end))
        return hs_error(msg, msglen, HS_EINVAL,
                        "\"%s\" is not an angle (units: rad, mrad, deg, degree, arcmin, arcsec)", text);
    ut_unit *q = *end ? ut_parse(u->sys, end, UT_UTF8) : ut_get_dimensionless_unit_one(u->sys);
    if (q == NULL) return hs_error(msg, msglen, HS_EINVAL, "cannot read \"%s\": unknown unit \"%s\"", text, end);
    ut_unit *target = ut_parse(u->sys, si, UT_ASCII);
    int status = HS_SUCCESS;
    if (target == NULL) {
        status = hs_error(msg, msglen, HS_EINVAL, "internal: unit %s unknown to UDUNITS-2", si);
    } else if (!ut_are_convertible(q, target)) {
        status = hs_error(msg, msglen, HS_EINVAL, "\"%s\" is not %s (expected a unit convertible to %s)", text,
                          dimension_name(si), si);
    } else {
        cv_converter *cv = ut_get_converter(q, target);
        if (cv == NULL) {
            status = hs_error(msg, msglen, HS_EINVAL, "cannot convert \"%s\" to %s", text, si);
        } else {
            *value = cv_convert_double(cv, number);
            cv_free(cv);
            if (!isfinite(*value)) status = hs_error(msg, msglen, HS_EINVAL, "\"%s\" is too large in %s", text, si);
        }
    }
    ut_free(target);
    ut_free(q);
    return status;
}
