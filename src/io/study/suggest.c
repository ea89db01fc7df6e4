#include "suggest.h"

#include <stdint.h>
#include <string.h>

size_t hsi_edit_distance(const char *a, const char *b)
{
    const size_t n = strlen(a), m = strlen(b);
    if (n > 63 || m > 63) return SIZE_MAX;
    size_t row[64];
    for (size_t j = 0; j <= m; j++) row[j] = j;
    for (size_t i = 1; i <= n; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= m; j++) {
            const size_t up = row[j];
            size_t best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[m];
}

hsi_suggest hsi_suggest_begin(const char *word, size_t max_distance)
{
    return (hsi_suggest){.word = word, .best = NULL, .distance = max_distance + 1};
}

void hsi_suggest_offer_at(hsi_suggest *s, const char *name, size_t distance)
{
    if (distance < s->distance) s->distance = distance, s->best = name;
}

void hsi_suggest_offer(hsi_suggest *s, const char *name)
{
    hsi_suggest_offer_at(s, name, hsi_edit_distance(s->word, name));
}

void hsi_suggest_offer_all(hsi_suggest *s, const char *const *names, size_t n)
{
    for (size_t i = 0; i < n && names[i]; i++) hsi_suggest_offer(s, names[i]);
}
