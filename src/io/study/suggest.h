/* Near misses for error messages (private to the I/O layer). */
#ifndef HYDROSHELL_SUGGEST_H
#define HYDROSHELL_SUGGEST_H

#include <stddef.h>

/* Levenshtein distance (SIZE_MAX for strings longer than 63 bytes). */
size_t hsi_edit_distance(const char *a, const char *b);

/* The search for the name nearest to a misspelt word, within a number of edits: every name
 * that could be meant is offered in turn, and the first of the nearest is kept (NULL while
 * none is within reach). One rule for every did-you-mean of the messages. */
typedef struct hsi_suggest {
    const char *word;
    const char *best;
    size_t distance; /* best's, or the bound plus one while there is none */
} hsi_suggest;

hsi_suggest hsi_suggest_begin(const char *word, size_t max_distance);
/* Offers name at its edit distance from the word. */
void hsi_suggest_offer(hsi_suggest *s, const char *name);
/* Offers name at `distance`, where the caller reads it nearer than its edits (a right name in
 * the wrong section). */
void hsi_suggest_offer_at(hsi_suggest *s, const char *name, size_t distance);
/* Offers names[0..n) (n SIZE_MAX: up to a NULL). */
void hsi_suggest_offer_all(hsi_suggest *s, const char *const *names, size_t n);

#endif
