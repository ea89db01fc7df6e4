/* The config reader's framework (private), shared by the loader (config.c) and the maps'
 * reader (config_maps.c): the reader, with its error reporting (file:line), and a case being
 * assembled layer by layer with where each key was set. */
#ifndef HYDROSHELL_CONFIG_READER_H
#define HYDROSHELL_CONFIG_READER_H

#include <libconfig.h>
#include <stddef.h>

#include "config_include.h"
#include "hydroshell/study.h"
#include "study/config_keys.h"
#include "units.h"

typedef struct hsi_reader hsi_reader;
typedef struct hsi_builder hsi_builder;

struct hsi_reader {
    const char *path;
    config_t cfg;
    hs_units *units;
    hsi_expanded exp; /* the text libconfig parses, and where each of its lines came from */
    char *msg;
    size_t msglen;
    /* the warnings so far (hs_study.warnings: malloc'd, one a line), and the settings they
     * name, each warned of once however many runs apply it */
    char *warnings;
    size_t warnings_len, n_warned, warned_cap;
    const config_setting_t **warned;
};

/* A case being assembled, with where each key was last set (line 0: never) and in which order
 * the keys were applied (seq), so that a refused member is blamed on the key that set it last. */
struct hsi_builder {
    hs_case c;
    int line[HSI_KEYS_MAX];
    const char *file[HSI_KEYS_MAX];
    unsigned seq[HSI_KEYS_MAX];
    unsigned applied;
    const config_setting_t *origin; /* the run or sweep that defines it */
};

/* The sections of a layer (`defaults`, a run, a sweep, a map), NULL-terminated. */
extern const char *const hsi_config_sections[];

/* HS_EINVAL with "file:line: message" for setting s (its file, or the config's). */
int hsi_config_fail(hsi_reader *r, const config_setting_t *s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* A warning "file:line: message" for setting s, once per setting (the first ones: a config
 * that gets many says so and stops adding). */
void hsi_config_warn(hsi_reader *r, const config_setting_t *s, const char *fmt, ...)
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
/* The `spacing` of a range in group g (a sweep's axis, a map's): "linear" (also when absent)
 * or "log" (*log 1), which needs a positive from and to (a refusal at from_at). */
int hsi_config_spacing(hsi_reader *r, const config_setting_t *g, double from, double to,
                       const config_setting_t *from_at, int *log);
/* Key k set from setting s (any type the key takes), noted as set there. */
int hsi_config_value(hsi_reader *r, hsi_builder *b, const hsi_key *k, const config_setting_t *s);
/* Notes that key k was set at `at`, the latest of the case's settings. */
void hsi_config_note_set(hsi_reader *r, hsi_builder *b, const hsi_key *k, const config_setting_t *at);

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

#endif
