/* The I/O layer's one header (libhydroshell_io), the core's (hydroshell.h) with it: what a
 * program that reads configs, runs studies and reads results files needs, in one include, so
 * that a header moved or split inside the layer changes no such program. */
#ifndef HYDROSHELL_IO_H
#define HYDROSHELL_IO_H

#include "hydroshell/batch.h"
#include "hydroshell/hydroshell.h"
#include "hydroshell/map_spec.h"
#include "hydroshell/maps.h"
#include "hydroshell/output.h"
#include "hydroshell/study.h"

#endif
