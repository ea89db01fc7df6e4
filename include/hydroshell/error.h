/* Status codes shared by every hydroshell function that can fail.
 *
 * Functions return HS_SUCCESS (0) or one of the positive codes below; where a
 * caller passes a message buffer, it receives a sentence naming the offending
 * quantity. hs_strerror() gives the generic text for a code.
 */
#ifndef HYDROSHELL_ERROR_H
#define HYDROSHELL_ERROR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum hs_status {
    HS_SUCCESS = 0,
    HS_EINVAL = 1,   /* invalid argument or parameter */
    HS_ENOMEM = 2,   /* allocation failed */
    HS_EDOMAIN = 3,  /* state outside the model (recoverable: a solver may retry a smaller step) */
    HS_ESINGULAR = 4 /* the hydrodynamic mass matrix is not positive definite */
};

/* Generic English text for a status code; never NULL. */
const char *hs_strerror(int status);

/* Formats a message into buf (when buf is non-NULL and len > 0) and returns status, so that
 * error paths read `return hs_error(msg, len, HS_EINVAL, "...", ...);`. */
int hs_error(char *buf, size_t len, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

#ifdef __cplusplus
}
#endif

#endif
