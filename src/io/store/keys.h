/* An index of runs by key (private): which run of a results file, or of the files a batch
 * reuses, holds the results of a case (hs_case_key). Several runs may share a key (a study
 * that names the same case twice); the index returns the first one added. A run's name may
 * serve as the key too (shorter than HS_NAME_MAX), for an index by name. */
#ifndef HYDROSHELL_KEYS_H
#define HYDROSHELL_KEYS_H

#include <stddef.h>

#include "hydroshell/study.h"

typedef struct hsi_keys hsi_keys;

hsi_keys *hsi_keys_alloc(void);
void hsi_keys_free(hsi_keys *k);
/* Adds (key, name, tag); -1 when out of memory. tag is the caller's (a file's index). */
int hsi_keys_add(hsi_keys *k, const char *key, const char *name, int tag);
/* Removes every entry named `name` (its run is computed again). */
void hsi_keys_remove_name(hsi_keys *k, const char *name);
/* The first entry of key `key` other than one named `not_name` (NULL: any): its name and tag,
 * or NULL. */
const char *hsi_keys_find(const hsi_keys *k, const char *key, const char *not_name, int *tag);

#endif
