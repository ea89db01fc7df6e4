/* The key index (keys.h): entries in insertion order, found through an open-addressing table
 * on the key's digest, so that a map of 10^4 points looks up each of them in constant time. */
#include "keys.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "study/digest.h"

typedef struct entry {
    char key[HS_NAME_MAX]; /* a key, or a run's name (an index by name) */
    char name[HS_NAME_MAX];
    int tag, removed;
} entry;

struct hsi_keys {
    entry *e;
    size_t n, cap;
    size_t *slot; /* index + 1 into e; 0: empty */
    size_t nslot; /* a power of two, at least twice n */
};

static uint64_t hash_of(const char *key)
{
    hsi_digest d = hsi_digest_begin();
    hsi_digest_bytes(&d, key, strlen(key));
    return d.h;
}

hsi_keys *hsi_keys_alloc(void) { return calloc(1, sizeof(hsi_keys)); }

void hsi_keys_free(hsi_keys *k)
{
    if (k == NULL) return;
    free(k->e);
    free(k->slot);
    free(k);
}

static void place(hsi_keys *k, size_t i)
{
    size_t j = (size_t)hash_of(k->e[i].key) & (k->nslot - 1);
    while (k->slot[j]) j = (j + 1) & (k->nslot - 1);
    k->slot[j] = i + 1;
}

int hsi_keys_add(hsi_keys *k, const char *key, const char *name, int tag)
{
    if (k->n == k->cap) {
        const size_t cap = k->cap ? 2 * k->cap : 64;
        entry *v = realloc(k->e, cap * sizeof *v);
        if (v == NULL) return -1;
        k->e = v, k->cap = cap;
    }
    if (2 * (k->n + 1) > k->nslot) {
        const size_t nslot = k->nslot ? 2 * k->nslot : 128;
        size_t *slot = calloc(nslot, sizeof *slot);
        if (slot == NULL) return -1;
        free(k->slot);
        k->slot = slot, k->nslot = nslot;
        for (size_t i = 0; i < k->n; i++) place(k, i);
    }
    entry *x = &k->e[k->n];
    memset(x, 0, sizeof *x);
    strncpy(x->key, key, sizeof x->key - 1);
    strncpy(x->name, name, sizeof x->name - 1);
    x->tag = tag;
    place(k, k->n++);
    return 0;
}

void hsi_keys_remove_name(hsi_keys *k, const char *name)
{
    for (size_t i = 0; k && i < k->n; i++)
        if (strcmp(k->e[i].name, name) == 0) k->e[i].removed = 1;
}

const char *hsi_keys_find(const hsi_keys *k, const char *key, const char *not_name, int *tag)
{
    if (k == NULL || k->nslot == 0 || key == NULL || key[0] == '\0') return NULL;
    /* the first added of that key: the smallest index among the probes that match */
    const entry *best = NULL;
    for (size_t j = (size_t)hash_of(key) & (k->nslot - 1); k->slot[j]; j = (j + 1) & (k->nslot - 1)) {
        const entry *x = &k->e[k->slot[j] - 1];
        if (x->removed || strcmp(x->key, key) != 0 || (not_name && strcmp(x->name, not_name) == 0)) continue;
        if (best == NULL || x < best) best = x;
    }
    if (best && tag) *tag = best->tag;
    return best ? best->name : NULL;
}
