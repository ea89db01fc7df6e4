/* hydroshell: impact of an elastic circular cylindrical shell on a thin layer of water
 * (Korobkin's thin-layer model coupled to a normal-mode ring). The physics core's one header
 * (libhydroshell): a program includes this and has every header of the core, each of which
 * says what it holds, so that a header added or split in the core changes no program. The I/O
 * layer has its own, io.h. */
#ifndef HYDROSHELL_H
#define HYDROSHELL_H

#include "hydroshell/error.h"
#include "hydroshell/jacobian.h"
#include "hydroshell/jetroot.h"
#include "hydroshell/model.h"
#include "hydroshell/names.h"
#include "hydroshell/params.h"
#include "hydroshell/quadrature.h"
#include "hydroshell/run.h"
#include "hydroshell/shell.h"
#include "hydroshell/strain.h"
#include "hydroshell/validity.h"
#include "hydroshell/version.h"

#endif
