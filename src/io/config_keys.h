/* The keys a config file may set (private to the config reader): one table, from which the
 * reader parses, checks ranges, suggests near misses and docs/config.md is kept honest (test
 * `config` checks that every key is documented). */
#ifndef HYDROSHELL_CONFIG_KEYS_H
#define HYDROSHELL_CONFIG_KEYS_H

#include <stddef.h>

#include "hydroshell/study.h"

typedef enum hs_key_type {
    HS_KEY_REAL,      /* a number in SI, or a string "number unit" */
    HS_KEY_INT,
    HS_KEY_ENUM,      /* one of `names` */
    HS_KEY_STRING,
    HS_KEY_REAL_LIST  /* a list or array of reals as above */
} hs_key_type;

typedef struct hs_key {
    const char *path; /* "section.name" */
    hs_key_type type;
    const char *unit; /* SI unit of reals ("m", "Pa", "kg/m3", "m/s", "s", "rad", "1") */
    double lo, hi;    /* allowed range (for lists: of each element) */
    int lo_open, hi_open;
    int batch_only;   /* allowed in `defaults` only (applies to the whole batch) */
    const char *const *names; /* enum names, NULL-terminated */
    /* Stores a parsed value: real (SI), integer, enum index or string; the list setter gets
     * the values and their count. */
    void (*set_real)(hs_case *c, double v);
    void (*set_int)(hs_case *c, long v);
    void (*set_enum)(hs_case *c, int index);
    void (*set_list)(hs_case *c, const double *v, int n);
    int list_max;
} hs_key;

const hs_key *hs_keys(size_t *count);
const hs_key *hs_key_find(const char *path);

/* Levenshtein distance, for suggestions. */
size_t hs_edit_distance(const char *a, const char *b);

#endif
