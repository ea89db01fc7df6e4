#include "hydroshell/error.h"

#include <stdarg.h>
#include <stdio.h>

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

int hs_error(char *buf, size_t len, int status, const char *fmt, ...)
{
    if (buf != NULL && len > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(buf, len, fmt, ap);
        va_end(ap);
    }
    return status;
}
