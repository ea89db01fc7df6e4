/* Quantities with units ("5.1 mm", "206 GPa", "10 deg") read by UDUNITS-2 (private). */
#ifndef HYDROSHELL_UNITS_H
#define HYDROSHELL_UNITS_H

#include <stddef.h>

typedef struct hs_units hs_units;

/* Loads UDUNITS-2's unit database and adds the symbol "deg" for the arc degree. */
int hs_units_alloc(hs_units **out, char *msg, size_t msglen);
void hs_units_free(hs_units *u);

/* The value of `text`, one decimal number followed by one unit (or a bare number: SI), in the
 * SI unit `si` ("m", "Pa", "kg/m3", "m/s", "s", "rad", "1"). HS_EINVAL, with a message naming
 * the text, if it does not parse, has no number or a second one, an offset, a unit for a pure
 * number ("1") or a unit other than an angle's for "rad", or is not convertible to `si`. */
int hs_units_parse(hs_units *u, const char *text, const char *si, double *value, char *msg, size_t msglen);

#endif
