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

/* The validators (hs_params_check, hs_model_options_check, hs_run_options_check) report the
 * field they refuse through `field` (when non-NULL): the member's name in its struct
 * ("thickness", "rtol"), so that a caller such as the config reader can point at the line that
 * set it. Member names are unique across hs_params, hs_model_options and hs_run_options.
 *
 * hs_check_range refuses v outside the interval from lo to hi (open ends per lo_open, hi_open;
 * hi = HUGE_VAL for none) and any non-finite v, with the message
 *     "NAME = V UNIT is out of range: it must lie in (lo, hi) UNIT"   ("must be positive", ...)
 * (no unit printed for "1"). HS_SUCCESS or HS_EINVAL. */
int hs_check_range(double v, double lo, double hi, int lo_open, int hi_open, const char *name, const char *unit,
                   const char **field, char *msg, size_t len);
/* A refusal of field `name` with a formatted message (sets *field). Returns HS_EINVAL. */
int hs_check_fail(const char *name, const char **field, char *msg, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

#ifdef __cplusplus
}
#endif

#endif
