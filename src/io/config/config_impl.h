/* The config loader's entry for callers that read many configs in one process (the config
 * fuzzer), UDUNITS-2's database being the slow part of a load (private). */
#ifndef HYDROSHELL_CONFIG_IMPL_H
#define HYDROSHELL_CONFIG_IMPL_H

#include <stddef.h>

#include "hydroshell/study.h"
#include "units.h"

/* hs_study_load with `units` (hs_units_alloc) instead of a database of its own. */
int hsi_study_load_units(const char *path, hs_units *units, hs_study **out, char *msg, size_t msglen);

#endif
