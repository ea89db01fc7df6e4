/* A file in the format before HDF5 1.8 (superblock version 0 or 1: every results file
 * hydroshell wrote before it wrote checksums) has no checksum on any metadata, and HDF5 1.10
 * parses damaged metadata unchecked: it may crash or never return. Before a reader trusts such
 * a file, what it will do with it is done first, item by item, in a child process with a time
 * limit; an item the child does not come back from is poisoned, and the reader never touches
 * it (private). The trial itself is the reader's (results.c): this module knows nothing of
 * results files. */
#ifndef HYDROSHELL_ISOLATE_H
#define HYDROSHELL_ISOLATE_H

#include <stddef.h>

/* What the child does: open the file (the number of its items, or -1 when it refuses the
 * file: a refusal, not a crash), each item i in turn, then close (may be NULL). */
typedef struct hsi_trial {
    long (*open)(void *ctx, const char *path);
    void (*item)(void *ctx, size_t i);
    void (*close)(void *ctx);
} hsi_trial;

/* Runs the trial on path in a child process, again from the item after the one a child did not
 * come back from, until one ends; *poison (malloc'd, *n entries, one per item) marks those.
 * HS_EINVAL with a message when the child does not survive opening the file at all; where no
 * child can be made, HS_SUCCESS with nothing poisoned (the reader reads directly). */
int hsi_isolate(const char *path, const hsi_trial *trial, void *ctx, unsigned char **poison, size_t *n, char *msg,
                size_t msglen);

#endif
