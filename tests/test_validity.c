/* The validity hints (validity.h): the rule at its limits, unknown measures, the names and
 * reasons; the run's largest contact half-width and mode tail (hs_run_peaks) against a second
 * computation from the observer's dense samples of the same run; and what the tail is for, on
 * the paper's steel shell at 5 to 40 modes: it falls as N grows, and the peak strain's
 * departure from the 40-mode run stays below it where it is judged. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"

static void rule(ht *t)
{
    const double nan = (double)NAN;
    unsigned known = 0;
    hs_validity v = {nan, nan, nan, -1};
    ht_check(t, hs_validity_hints(&v, &known) == 0 && known == 0, "nothing known: no hint, nothing judged");
    v = (hs_validity){HS_VALIDITY_CONTACT_ANGLE, HS_VALIDITY_OVALISATION, HS_VALIDITY_MODE_TAIL, 0};
    ht_check(t, hs_validity_hints(&v, &known) == 0 && known == 0xFu, "at the limits: no hint, all judged");
    v = (hs_validity){nextafter(HS_VALIDITY_CONTACT_ANGLE, 1.0), nan, nan, -1};
    ht_check(t, hs_validity_hints(&v, &known) == HS_HINT_CONTACT_ANGLE && known == HS_HINT_CONTACT_ANGLE,
             "just beyond 30 deg: the contact angle alone");
    v = (hs_validity){0.1, 0.2, 0.5, 1};
    const unsigned h = hs_validity_hints(&v, &known);
    ht_check(t, h == (HS_HINT_OVALISATION | HS_HINT_MODES | HS_HINT_VALIDITY_LIMIT), "three hints: %#x", h);
    char names[128], why[1024];
    hs_hint_names(h, names, sizeof names);
    ht_check(t, strcmp(names, "ovalisation modes validity_limit") == 0, "names: '%s'", names);
    hs_validity_reasons(&v, h, why, sizeof why);
    ht_check(t,
             strstr(why, "20.0 %") && strstr(why, "50.0 %") && strstr(why, "validity limit") &&
                 !strstr(why, "contact angle"),
             "reasons: '%s'", why);
    hs_hint_names(0, names, sizeof names);
    hs_validity_reasons(&v, 0, why, sizeof why);
    ht_check(t, names[0] == '\0' && why[0] == '\0', "no hint: empty names and reasons");
    ht_check(t,
             hs_hint_name(HS_HINT_MODES) && strcmp(hs_hint_name(HS_HINT_MODES), "modes") == 0 &&
                 hs_hint_name((hs_hint)3) == NULL,
             "hs_hint_name");
    char tiny[8];
    hs_validity_reasons(&v, h, tiny, sizeof tiny);
    ht_check(t, strlen(tiny) < sizeof tiny, "a short buffer is cut, not overrun");
}

typedef struct sampled {
    hs_layout l;
    int N;
    double *amp; /* N + 1 */
    double c;
} sampled;

static int observe(void *ctx, double t, const double *y, hs_model *m)
{
    (void)t;
    sampled *s = ctx;
    for (int n = 1; n <= s->N; n++) s->amp[n] = fmax(s->amp[n], fmax(fabs(y[s->l.a + n]), fabs(y[s->l.b + n - 1])));
    s->c = fmax(s->c, hs_model_flow(m)->c);
    return 0;
}

/* The tail from the samples, by the rule of validity.h written out afresh. */
static double tail_of(const sampled *s)
{
    double all = 0.0, top = 0.0;
    for (int n = 2; n <= s->N; n++) {
        const double v = (double)n * n * s->amp[n];
        if (v > all) all = v;
        if (4 * n >= 3 * s->N && v > top) top = v; /* the top quarter: n >= 3N/4 */
    }
    return top / all;
}

/* The steel shell of section 7 at N modes; dt > 0: observed every dt. */
static int run(int N, double dt, sampled *s, hs_run_result *res, double *peak)
{
    *s = (sampled){.N = N, .c = 0.0}; /* amp NULL: the caller frees it whatever happens */
    hs_params p = hs_params_steel_default();
    p.modes = N;
    hs_nondim nd;
    hs_params_nondim(&p, &nd, NULL, 0);
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, NULL, &m, NULL, 0)) return 2;
    s->l = hs_model_layout(m);
    s->amp = calloc((size_t)N + 1, sizeof *s->amp);
    double *y = malloc(s->l.size * sizeof *y);
    const double theta = 0.0;
    hs_run_options o = hs_run_options_default();
    o.probe_angles = &theta;
    o.n_probe_angles = 1;
    int st = s->amp == NULL || y == NULL ? 2 : hs_run(m, &o, dt, dt > 0.0 ? observe : NULL, s, y, res);
    const double hi = res->peaks.inner_max[0].value, lo = res->peaks.inner_min[0].value;
    *peak = fabs(hi) >= fabs(lo) ? hi : lo;
    free(y);
    hs_model_free(m);
    return st;
}

int main(void)
{
    ht t = {0, 0};
    rule(&t);

    const int counts[] = {5, 10, 15, 40};
    double tail[4], peak[4];
    for (int i = 0; i < 4; i++) {
        sampled s;
        hs_run_result r;
        /* samples 1e-3 h'/V apart against the step ends the run notes */
        if (run(counts[i], i == 1 ? 1e-3 : 0.0, &s, &r, &peak[i])) {
            free(s.amp);
            return 2;
        }
        tail[i] = r.peaks.mode_tail;
        if (i == 1) {
            const double want = tail_of(&s);
            ht_check(&t, fabs(tail[i] - want) <= 0.02 * want, "N = 10: tail %.6g against the samples' %.6g", tail[i],
                     want);
            ht_check(&t, fabs(r.peaks.contact.value - s.c) <= 1e-3 * s.c && r.peaks.contact.value >= s.c * (1 - 1e-12),
                     "largest c %.9g against the samples' %.9g", r.peaks.contact.value, s.c);
        }
        free(s.amp);
    }
    for (int i = 1; i < 4; i++)
        ht_check(&t, tail[i] < tail[i - 1], "the tail falls with N: %d modes %.4g, %d modes %.4g", counts[i - 1],
                 tail[i - 1], counts[i], tail[i]);
    for (int i = 0; i < 3; i++) {
        const double dev = fabs(peak[i] - peak[3]) / fabs(peak[3]);
        ht_check(&t, dev <= tail[i], "%d modes: the peak strain is %.4g off the 40-mode run's, within the tail %.4g",
                 counts[i], dev, tail[i]);
    }
    ht_check(&t, tail[0] > HS_VALIDITY_MODE_TAIL && tail[3] < HS_VALIDITY_MODE_TAIL,
             "5 modes flagged (%.4g), 40 not (%.4g)", tail[0], tail[3]);
    for (int modes = 1; modes <= 2; modes++) {
        sampled s;
        hs_run_result r;
        double pk;
        const int st = run(modes, 0.0, &s, &r, &pk);
        free(s.amp);
        if (modes == 1)
            ht_check(&t, st == 0 && isnan(r.peaks.mode_tail) && r.peaks.contact.value > 0.0,
                     "1 mode: no tail (NaN), a contact half-width");
        else
            ht_check(&t, st == 0 && r.peaks.mode_tail == 1.0, "2 modes: the top quarter is mode 2, the tail 1 (%g)",
                     r.peaks.mode_tail);
    }
    return ht_finish(&t, "validity");
}
