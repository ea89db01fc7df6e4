/* A tiny deterministic test harness: each check prints one PASS or FAIL line; the program's
 * exit status is nonzero when any check failed. State lives in a struct the test owns. */
#ifndef HS_TEST_HARNESS_H
#define HS_TEST_HARNESS_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

typedef struct ht {
    int passed, failed;
} ht;

#if defined(__GNUC__)
#define HT_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define HT_PRINTF(a, b)
#endif

static inline HT_PRINTF(3, 4) int ht_check(ht *t, int ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs(ok ? "PASS " : "FAIL ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
    if (ok)
        t->passed++;
    else
        t->failed++;
    return ok;
}

/* |got - want| <= tol * max(|want|, floor): relative, with an absolute floor for zeros. */
static inline int ht_close(ht *t, double got, double want, double tol, double floor, const char *what)
{
    double scale = fabs(want) > floor ? fabs(want) : floor;
    double err = fabs(got - want) / scale;
    return ht_check(t, err <= tol, "%s: got %.15g want %.15g (rel err %.3g, tol %.3g)", what, got, want, err, tol);
}

/* max_i |x_i - ref_i| / max_i |ref_i| over n entries: a vector's error against a reference. */
static inline double ht_rel_max(const double *x, const double *ref, size_t n)
{
    double e = 0.0, s = 0.0;
    for (size_t i = 0; i < n; i++) {
        e = fmax(e, fabs(x[i] - ref[i]));
        s = fmax(s, fabs(ref[i]));
    }
    return e / s;
}

static inline int ht_finish(const ht *t, const char *name)
{
    printf("%s: %d passed, %d failed\n", name, t->passed, t->failed);
    return t->failed == 0 ? 0 : 1;
}

/* Deterministic uniform numbers in [lo, hi) (xorshift64*), so every run checks the same cases. */
typedef struct ht_rng {
    unsigned long long s;
} ht_rng;

static inline double ht_uniform(ht_rng *r, double lo, double hi)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    unsigned long long v = r->s * 2685821657736338717ULL;
    return lo + (hi - lo) * (double)(v >> 11) * (1.0 / 9007199254740992.0);
}

#endif
