/* The study's data model (study.h): the default case, a study's identity and its cases, and
 * the setup of one case (SI in, the model's units out) with every owner's check, used by the
 * config reader to refuse at read time what a run would refuse at compute time. */
#include "hydroshell/study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "digest.h"
#include "hydroshell/error.h"

hs_case hs_case_default(void)
{
    hs_case c = {
        .material = "steel",
        .params = hs_params_steel_default(),
        .model = hs_model_options_default(),
        .run = hs_run_options_default(),
        .time_step = (double)NAN,
        .end_time = (double)NAN,
        .max_step = (double)NAN,
        .contact_gap = (double)NAN,
        .entry_depth = (double)NAN,
        .sample_interval = 1e-5,
        .max_samples = HS_SAMPLES_MAX_DEFAULT,
        .series = -1,
        .n_probes = 4,
        .snapshot_points = 101,
    };
    for (int i = 0; i < 4; i++) c.probe_angles[i] = 10.0 * i * HS_PI / 180.0;
    return c;
}

void hs_study_free(hs_study *s)
{
    if (s == NULL) return;
    free(s->path);
    free(s->text);
    free(s->output_file);
    free(s->warnings);
    free(s->cases);
    free(s->maps);
    for (size_t i = 0; i < s->n_includes; i++) {
        free(s->include_paths[i]);
        free(s->include_texts[i]);
    }
    free(s->include_paths);
    free(s->include_texts);
    free(s);
}

void hs_study_texts_digest(const char *text, size_t n_includes, char *const *include_texts, char out[32])
{
    hsi_digest d = hsi_digest_begin();
    hsi_digest_str(&d, text);
    for (size_t i = 0; i < n_includes; i++) hsi_digest_str(&d, include_texts[i]);
    char hex[HSI_DIGEST_LEN];
    hsi_digest_hex(&d, hex);
    snprintf(out, 32, "%s", hex);
}

void hs_study_digest(const hs_study *s, char out[32])
{
    hs_study_texts_digest(s->text, s->n_includes, s->include_texts, out);
}

const hs_case *hs_study_find(const hs_study *s, const char *name)
{
    for (size_t i = 0; i < s->n; i++)
        if (strcmp(s->cases[i].name, name) == 0) return &s->cases[i];
    return NULL;
}

/* The SI settings of c in the units of the paper, each refused when it is no longer a finite
 * number there (1e308 s over a time scale below 1 s). */
static int convert_si(const hs_case *c, double T, double L, hs_run_options *ro, const char **field, char *msg,
                      size_t len)
{
    const struct {
        double si, scale;
        double *nd;
        const char *name, *unit;
    } v[] = {{c->time_step, T, &ro->rk4_step, "rk4_step", "s"},
             {c->end_time, T, &ro->t_end, "t_end", "s"},
             {c->max_step, T, &ro->max_step, "max_step", "s"},
             {c->contact_gap, L, &ro->contact_gap, "contact_gap", "m"},
             {c->entry_depth, L, &ro->entry_depth, "entry_depth", "m"}};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        if (isnan(v[i].si)) continue; /* not given */
        *v[i].nd = v[i].si / v[i].scale;
        if (!isfinite(*v[i].nd))
            return hs_check_fail(v[i].name, field, msg, len, "%g %s is too large: %g in the model's units", v[i].si,
                                 v[i].unit, *v[i].nd);
    }
    return HS_SUCCESS;
}

/* The time-related settings of the I/O layer against the run they belong to: the end after
 * the start, the snapshots after the start, the planned samples under the cap. t0 and t_end
 * in units of T (t0 0: the default start). A snapshot after the end time is allowed (a layer's
 * snapshots apply to runs of every length, and runs end early at events anyway): `check`
 * lists those a run will not take. */
static int check_times(const hs_case *c, const hs_nondim *nd, const hs_run_options *ro, double dt, const char **field,
                       char *msg, size_t len)
{
    const double T = nd->time_scale, t0 = ro->t0 > 0.0 ? ro->t0 : HS_T0_DEFAULT;
    if (!isnan(c->end_time) && !(ro->t_end > t0))
        return hs_check_fail("t_end", field, msg, len,
                             "end time %g s is not after the start of the run (t0 = %g h'/V = %g s)", c->end_time, t0,
                             t0 * T);
    for (int i = 0; i < c->n_snapshots; i++) {
        const double t = c->snapshot_times[i];
        if (!(t / T > t0))
            return hs_check_fail("snapshot_times", field, msg, len,
                                 "%g s is not after the start of the run (t0 = %g s)", t, t0 * T);
    }
    const double planned = floor((ro->t_end - t0) / dt) + 2.0;
    if (planned > (double)c->max_samples) {
        /* the series a sample appends (docs/output.md): 12 scalars at most, 3 strains per probe
         * and 2 N + 1 modal amplitudes for the elastic shell */
        const int elastic = c->model.structure == HS_STRUCTURE_ELASTIC;
        const double per = 8.0 * (12 + (elastic ? 3 * c->n_probes + 2 * c->params.modes + 1 : 0));
        const double bytes = planned * per;
        char size[32];
        if (bytes >= 1e9)
            snprintf(size, sizeof size, "%.3g GB", bytes / 1e9);
        else
            snprintf(size, sizeof size, "%.3g MB", bytes / 1e6);
        return hs_check_fail(
            "sample_interval", field, msg, len,
            "%.0f samples planned (end time %g s, output.sample_interval %g s), about %s uncompressed: "
            "more than output.max_samples = %ld; raise output.max_samples, lengthen the interval or "
            "shorten solver.end_time",
            planned, ro->t_end * T, c->sample_interval, size, c->max_samples);
    }
    return HS_SUCCESS;
}

int hs_case_setup(const hs_case *c, hs_nondim *nd, hs_run_options *ro, double *sample_interval_nd, double *snapshots_nd,
                  const char **field, char *msg, size_t msglen)
{
    if (field) *field = NULL;
    int s = hs_params_check(&c->params, field, msg, msglen);
    if (!s) s = hs_params_nondim(&c->params, nd, msg, msglen);
    if (!s) s = hs_model_options_check(&c->model, field, msg, msglen);
    if (!s) s = hs_flow_depth_check(&c->params, &c->model, field, msg, msglen);
    if (s) return s;
    const double T = nd->time_scale, L = nd->length_scale;
    *ro = c->run;
    /* the SI settings, where given (NaN: not given) */
    if (convert_si(c, T, L, ro, field, msg, msglen)) return HS_EINVAL;
    *sample_interval_nd = c->sample_interval / T;
    for (int i = 0; i < c->n_snapshots; i++) snapshots_nd[i] = c->snapshot_times[i] / T;
    ro->snapshot_times = c->n_snapshots ? snapshots_nd : NULL;
    ro->n_snapshot_times = (size_t)c->n_snapshots;
    ro->probe_angles = c->n_probes > 0 ? c->probe_angles : NULL;
    ro->n_probe_angles = (size_t)c->n_probes;
    /* the I/O layer's view first: its messages speak in seconds */
    s = check_times(c, nd, ro, *sample_interval_nd, field, msg, msglen);
    if (!s) s = hs_run_options_check(ro, nd, &c->model, field, msg, msglen);
    return s;
}
