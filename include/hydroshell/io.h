/* hydroshell's I/O layer, on top of the core (hydroshell.h): config files and the studies they
 * describe (study.h), HDF5 results files, written and read (output.h), and batches of runs,
 * serial or over MPI (batch.h). One header for the library libhydroshell_io. */
#ifndef HYDROSHELL_IO_H
#define HYDROSHELL_IO_H

#include "hydroshell/batch.h"
#include "hydroshell/hydroshell.h"
#include "hydroshell/maps.h"
#include "hydroshell/output.h"
#include "hydroshell/study.h"

#endif
