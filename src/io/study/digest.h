/* A 64-bit FNV-1a digest (private): the identity of a config (its text and every included
 * file's) and the check of the strings HDF5 keeps without a checksum of its own (variable-
 * length strings live in the global heap, which the 1.10 format does not checksum). Not a
 * cryptographic hash: it detects changes and damage, not an adversary. */
#ifndef HYDROSHELL_DIGEST_H
#define HYDROSHELL_DIGEST_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef struct hsi_digest {
    uint64_t h;
} hsi_digest;

/* "fnv1a64:" and 16 hex digits */
#define HSI_DIGEST_LEN 25

static inline hsi_digest hsi_digest_begin(void) { return (hsi_digest){14695981039346656037ULL}; }

static inline void hsi_digest_bytes(hsi_digest *d, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) d->h = (d->h ^ b[i]) * 1099511628211ULL;
}

/* A string with its length first, so that ("ab", "c") and ("a", "bc") differ. */
static inline void hsi_digest_str(hsi_digest *d, const char *s)
{
    const size_t n = s ? strlen(s) : 0;
    const uint64_t len = (uint64_t)n;
    hsi_digest_bytes(d, &len, sizeof len);
    if (n) hsi_digest_bytes(d, s, n);
}

static inline void hsi_digest_hex(const hsi_digest *d, char out[HSI_DIGEST_LEN])
{
    snprintf(out, HSI_DIGEST_LEN, "fnv1a64:%016llx", (unsigned long long)d->h);
}

#endif
