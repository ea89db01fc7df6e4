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

const char *hsi_nearest(const char *word, const char *const *names, size_t n, size_t max_distance)
{
    const char *best = NULL;
    size_t bd = max_distance + 1;
    for (size_t i = 0; i < n; i++) {
        const size_t d = hsi_edit_distance(word, names[i]);
        if (d < bd) bd = d, best = names[i];
    }
    return best;
}
