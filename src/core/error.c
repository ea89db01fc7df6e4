#include "hydroshell/error.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *hs_strerror(int status)
{
    switch (status) {
    case HS_SUCCESS: return "success";
    case HS_EINVAL: return "invalid argument";
    case HS_ENOMEM: return "out of memory";
    case HS_EDOMAIN: return "state outside the model's domain";
    case HS_ESINGULAR: return "hydrodynamic mass matrix not positive definite";
    default: return "unknown error";
    }
}

static void format(char *buf, size_t len, const char *fmt, va_list ap)
{
    if (buf != NULL && len > 0) vsnprintf(buf, len, fmt, ap);
}

int hs_error(char *buf, size_t len, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    format(buf, len, fmt, ap);
    va_end(ap);
    return status;
}

int hs_check_fail(const char *name, const char **field, char *msg, size_t len, const char *fmt, ...)
{
    if (field != NULL) *field = name;
    va_list ap;
    va_start(ap, fmt);
    format(msg, len, fmt, ap);
    va_end(ap);
    return HS_EINVAL;
}

int hs_check_range(double v, double lo, double hi, int lo_open, int hi_open, const char *name, const char *unit,
                   const char **field, char *msg, size_t len)
{
    const int above = lo_open ? v > lo : v >= lo, below = hi_open ? v < hi : v <= hi;
    if (isfinite(v) && above && below) return HS_SUCCESS;
    const char *sp = strcmp(unit, "1") == 0 ? "" : " ", *u = strcmp(unit, "1") == 0 ? "" : unit;
    char want[128];
    if (isinf(hi) && lo == 0.0)
        snprintf(want, sizeof want, "it must be %s", lo_open ? "positive" : "non-negative");
    else if (isinf(hi))
        snprintf(want, sizeof want, "it must be %s %g%s%s", lo_open ? "above" : "at least", lo, sp, u);
    else
        snprintf(want, sizeof want, "it must lie in %c%g, %g%c%s%s", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']',
                 sp, u);
    return hs_check_fail(name, field, msg, len, "%s = %g%s%s is out of range: %s", name, v, sp, u, want);
}
