/* Near misses for error messages (private to the I/O layer). */
#ifndef HYDROSHELL_SUGGEST_H
#define HYDROSHELL_SUGGEST_H

#include <stddef.h>

/* Levenshtein distance (SIZE_MAX for strings longer than 63 bytes). */
size_t hsi_edit_distance(const char *a, const char *b);

/* The closest of names[0..n) to `word` within `max_distance` edits, or NULL. */
const char *hsi_nearest(const char *word, const char *const *names, size_t n, size_t max_distance);

#endif
