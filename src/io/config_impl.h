/* The config reader's private pieces: the reader with a unit system loaded once, for callers
 * that read many configs in one process (the config fuzzer; UDUNITS-2's database being the slow
 * part), and what its reader of `maps` (config_maps.c) uses: the reader with its error
 * reporting (file:line), and a case being assembled layer by layer with where each key was set,
 * both opaque outside config.c. */
#ifndef HYDROSHELL_CONFIG_IMPL_H
#define HYDROSHELL_CONFIG_IMPL_H

#include <libconfig.h>
#include <stddef.h>

#include "config_keys.h"
#include "hydroshell/study.h"
#include "units.h"

/* hs_study_load with `units` (hs_units_alloc) instead of a database of its own. */
int hsi_study_load_units(const char *path, hs_units *units, hs_study **out, char *msg, size_t msglen);

typedef struct reader hsi_reader;
typedef struct builder hsi_builder;

/* HS_EINVAL with "file:line: message" for setting s (its file, or the config's). */
int hsi_config_fail(hsi_reader *r, const config_setting_t *s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* "a group", "a string", ... for messages. */
const char *hsi_config_type_name(const config_setting_t *s);
/* 1 for a valid run name: 1 to 63 of A-Z a-z 0-9 _ - . (not starting with '.'). */
int hsi_config_valid_name(const char *s);
/* The unknown-key error, with the nearest known key. */
int hsi_config_unknown_key(hsi_reader *r, const config_setting_t *s, const char *path);
/* A real in key k's SI unit (a bare number, or a string with a unit), range-checked where the
 * reader owns the key. */
int hsi_config_real(hsi_reader *r, const hsi_key *k, const config_setting_t *s, double *v);

/* A malloc'd copy of b (free with free()), defined at origin when non-NULL. */
hsi_builder *hsi_builder_clone(hsi_reader *r, const hsi_builder *b, const config_setting_t *origin);
hs_case *hsi_builder_case(hsi_builder *b);
/* Applies the sections of group g (a run's, a sweep's, a map's; its other members `extra`). */
int hsi_config_layer(hsi_reader *r, hsi_builder *b, const config_setting_t *g, const char *const *extra,
                     const char *what);
/* Sets key k (real: SI; integer or enumerated: the value or index, integral) to v, as set at
 * `where`, which a refusal of its member then names. */
void hsi_config_set(hsi_reader *r, hsi_builder *b, const hsi_key *k, double v, const config_setting_t *where);
/* E, nu and the density from the material, where no key set them. */
void hsi_config_fill_material(hsi_builder *b);
/* The material's constants and every owner's check, errors blamed on the line that set the
 * refused member; *out receives the case. */
int hsi_config_finish(hsi_reader *r, hsi_builder *b, hs_case *out);

/* config_maps.c: reads `maps` into st->maps (after the runs and sweeps, cases[0..n_cases),
 * whose names the maps' runs must not take). */
int hsi_config_maps(hsi_reader *r, hs_study *st, const hsi_builder *base, const config_setting_t *maps,
                    const hs_case *cases, size_t n_cases);

#endif
