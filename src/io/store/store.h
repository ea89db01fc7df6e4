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

/* The key of run `name` of o if it is completed (HS_SUCCESS; "" when the run predates keys);
 * HS_EINVAL if it is absent or not completed. */
int hsi_output_completed_key(hs_output *o, const char *name, char key[HS_KEY_LEN]);
/* A completed run of o of key `key` other than `not_name`, or NULL (the name stays valid until
 * o changes). */
const char *hsi_output_find_key(hs_output *o, const char *key, const char *not_name);
/* Copies o's completed run `from` as `to` (what o held under `to` replaced). */
int hsi_output_take_own(hs_output *o, const char *from, const char *to, char *msg, size_t msglen);

/* The names of the links of group g in creation order (NULL-terminated, malloc'd; NULL when out
 * of memory or unreadable), freed with hsi_h5_free_names(v, n). */
char **hsi_output_links(hid_t g, H5_index_t order, size_t *n);

#endif
