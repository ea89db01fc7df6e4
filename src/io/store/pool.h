/* The runs of other results files a batch may take instead of computing them (private):
 * `hydroshell run --reuse FILE...`. Opened read-only once for a whole study, indexed by key;
 * a run is verified (every byte, its digest) when it is taken, never before. */
#ifndef HYDROSHELL_POOL_H
#define HYDROSHELL_POOL_H

#include <stddef.h>

#include "hydroshell/output.h"

typedef struct hsi_pool hsi_pool;

/* Opens paths[0..n) (none may be the output `out` or its .partial): HS_EINVAL naming the file
 * that cannot be opened as a results file. *p NULL when n is 0. */
int hsi_pool_open(const char *const *paths, size_t n, const char *out, hsi_pool **p, char *msg, size_t msglen);
void hsi_pool_free(hsi_pool *p);

/* Copies into o, as run `name`, a completed run of the pool of key `key`: 1 when taken (from
 * says "FILE run NAME"), 0 when the pool has none or the one it has is damaged (why says so,
 * and the run is then computed again), -1 for a write error of o (msg). */
int hsi_pool_take(hsi_pool *p, const char *key, hs_output *o, const char *name, char *from, size_t flen, char *why,
                  size_t wlen, char *msg, size_t msglen);

#endif
