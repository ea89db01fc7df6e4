/* What the store offers the rest of the I/O layer beyond output.h (private): the batch flushes
 * the file it declared its runs in, the maps' writer lists a group's links. The members of
 * hs_output and hs_results stay the store's own (output_impl.h, included only in
 * src/io/store/). */
#ifndef HYDROSHELL_STORE_H
#define HYDROSHELL_STORE_H

#include <hdf5.h>
#include <stddef.h>

#include "hydroshell/output.h"

/* Flushes the file; renames it (open) to `to`, keeping the handle. */
int hsi_output_flush(hs_output *o, char *msg, size_t msglen);
int hsi_output_rename(hs_output *o, const char *to, char *msg, size_t msglen);

/* The names of the links of group g in creation order (NULL-terminated, malloc'd; NULL when out
 * of memory or unreadable), freed with hsi_h5_free_names(v, n). */
char **hsi_output_links(hid_t g, H5_index_t order, size_t *n);

#endif
