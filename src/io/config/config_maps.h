/* The `maps` section of a config (private): read with the config reader's layers and errors
 * (config_reader.h), every map's corner runs checked. */
#ifndef HYDROSHELL_CONFIG_MAPS_H
#define HYDROSHELL_CONFIG_MAPS_H

#include <libconfig.h>
#include <stddef.h>

#include "config_reader.h"
#include "hydroshell/study.h"

/* Reads `maps` into st->maps (after the runs and sweeps, cases[0..n_cases), whose names the
 * maps' runs must not take). */
int hsi_config_maps(hsi_reader *r, hs_study *st, const hsi_builder *base, const config_setting_t *maps,
                    const hs_case *cases, size_t n_cases);

#endif
