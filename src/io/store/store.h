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

/* 1 if `name` is a run of the map called `map` (its name, then "_" and digits, repeated). */
int hsi_map_point_of(const char *name, const char *map);

/* What a map whose definition changed leaves of its earlier points in the results file at
 * path, once its group is written: the points `names[0..n)` are the map's; an earlier point of
 * the map (hsi_map_point_of) outside them whose key one of them holds was taken under its new
 * name and goes (*renamed counts them); one whose key none holds is a point the edited map no
 * longer has: kept (*kept) unless force (then dropped, *dropped). The run table follows. */
int hsi_output_prune_map(const char *path, const char *map, const char *const *names, size_t n, int force,
                         size_t *renamed, size_t *kept, size_t *dropped, char *msg, size_t msglen);

/* A completed run's validity measures (validity.h) from its group: the largest c of its peaks
 * (else c_fallback, m) and its largest |a_2| over parameters/radius, its mode tail, whether its
 * end_event is the validity limit; NaN (at_validity_limit -1) where the run does not say. The
 * one reading of them, for info, /study and a map's points. */
hs_validity hsi_run_validity(hid_t run, double c_fallback);

/* The names of the links of group g in creation order (NULL-terminated, malloc'd; NULL when out
 * of memory or unreadable), freed with hsi_h5_free_names(v, n). */
char **hsi_output_links(hid_t g, H5_index_t order, size_t *n);

#endif
