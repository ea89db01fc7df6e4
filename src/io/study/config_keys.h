/* The keys a config file may set (private to the I/O layer): one table, part of the study's
 * data model, from which the config reader parses, stores, checks and suggests near misses, a
 * map learns what its axes may vary, and docs/config.md is kept honest (test `config` checks
 * that every key is documented).
 *
 * A key's value is checked once, by the module that owns it: keys naming a `field` (a member of
 * hs_params, hs_model_options or hs_run_options, error.h) are judged by that struct's check
 * when the case is complete, and the reader points the refusal at the line that set the key;
 * keys of the I/O layer itself (samples, probes, snapshots) carry their range here. */
#ifndef HYDROSHELL_CONFIG_KEYS_H
#define HYDROSHELL_CONFIG_KEYS_H

#include <stddef.h>

#include "hydroshell/study.h"

typedef enum hsi_key_type {
    HSI_KEY_REAL, /* a number in SI, or a string "number unit" */
    HSI_KEY_INT,
    HSI_KEY_ENUM, /* one of `names` */
    HSI_KEY_STRING,
    HSI_KEY_REAL_LIST, /* a list or array of reals as above */
    HSI_KEY_BOOL       /* true or false, into an int member */
} hsi_key_type;

typedef struct hsi_key {
    const char *path; /* "section.name" */
    hsi_key_type type;
    const char *unit; /* SI unit of reals ("m", "Pa", "kg/m3", "m/s", "s", "rad", "1") */
    /* The member(s) whose owner checks the value, space-separated; NULL: the range below. */
    const char *field;
    double lo, hi; /* the reader's own range (field NULL; for lists: of each element) */
    int lo_open, hi_open;
    int batch_only;        /* allowed in `defaults` only (applies to the whole batch) */
    const hs_names *names; /* enum values */
    /* Where a plain value goes: offset into hs_case and, for integers and enums, the member's
     * size. Keys that set more than one member have a setter instead. */
    size_t offset, size;
    void (*set_real)(hs_case *c, double v);
    void (*set_list)(hs_case *c, const double *v, int n);
    int list_max;
} hsi_key;

/* The most keys the table may hold: the config reader keeps, per case being read, where each
 * key was set (a static assertion beside the table keeps it within this). */
#define HSI_KEYS_MAX 64

const hsi_key *hsi_keys(size_t *count);
const hsi_key *hsi_key_find(const char *path);
/* How a key is named in a results file: its label for a reader's axes (`long_name`: the
 * physical name and the paper's symbol, "wall thickness h0"; the path itself for keys without
 * one), and the name of its variable there, the path with '_' for '.' ("shell_thickness"),
 * which netCDF readers can use as an attribute name. */
const char *hsi_key_label(const char *path);
void hsi_key_name(const char *path, char *out, size_t len);
/* Stores a parsed value: a real (SI), an integer or an enum index (checked to fit the member). */
void hsi_key_set_real(const hsi_key *k, hs_case *c, double v);
int hsi_key_set_int(const hsi_key *k, hs_case *c, long long v);
/* 1 if the key is judged by the check of member `field` (a key of the I/O layer: `field` is
 * its name after the section, output.sample_interval: "sample_interval"). */
int hsi_key_has_field(const hsi_key *k, const char *field);

#endif
