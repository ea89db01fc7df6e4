/* Every run of the given studies (the config files of config/paper) with each integrator, against a tight
 * reference: the regime, the end event, the end time and the peak inner strain (the maximum
 * over the config's probes and sample times), and the cost. This is where the default
 * integrator is chosen from (docs/integration.md, "Which integrator").
 *
 *   bench_paper [--tiny] [--only exponential|rk4|cvode] CONFIG...
 *
 * Per run: the reference (CVODE Adams, rtol 1e-11, atol 1e-14, or BDF for the rigid circle) and
 * the config's own settings with the integrator set to cvode (the config's tolerances, CVODE's
 * defaults otherwise), rk4 (the automatic step) and exponential (the config's tolerances). T2:
 * end time within 1e-6 and peak strain within 1.5e-4 of the reference (relative); same: the
 * same regime and end event as the reference and as CVODE at the config's settings. Prints
 * Markdown: one row per run, then per study and integrator the totals and the worst errors.
 * `--tiny`: the first run of each study, over 0.05 h'/V. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/hydroshell.h"
#include "hydroshell/study.h"

enum { REF = 0, CV, RK, EX, NINT };
static const char *int_name[NINT] = {"reference", "cvode", "rk4", "exponential"};

typedef struct peak_obs {
    const double *probes;
    int n_probes;
    double peak;
} peak_obs;

static int observe(void *ctx, double t, const double *y, hs_model *m)
{
    (void)t;
    peak_obs *p = ctx;
    if (hs_model_options_get(m)->structure != HS_STRUCTURE_ELASTIC) return 0;
    const hs_layout l = hs_model_layout(m);
    for (int k = 0; k < p->n_probes; k++) {
        const double e = hs_strain_at(hs_model_nondim(m), &l, y, p->probes[k]).inner;
        if (e > p->peak) p->peak = e;
    }
    return 0;
}

typedef struct result {
    int ok;
    hs_run_result r;
    double peak;
} result;

static int run_one(const hs_case *c, int which, double t_end, result *out)
{
    memset(out, 0, sizeof *out);
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    char msg[512];
    if (hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, msg, sizeof msg)) return fprintf(stderr, "%s: %s\n", c->name, msg), 1;
    ro.snapshot_times = NULL;
    ro.n_snapshot_times = 0;
    if (t_end > 0) ro.t_end = t_end;
    const int rigid = c->model.structure == HS_STRUCTURE_RIGID;
    switch (which) {
    case REF:
        ro.integrator = HS_INTEGRATOR_CVODE;
        ro.method = rigid ? HS_METHOD_BDF : HS_METHOD_ADAMS;
        ro.linear_solver = HS_LINSOL_AUTO;
        ro.rtol = 1e-11;
        ro.atol_displacement = ro.atol_velocity = ro.atol_contact = 1e-14;
        ro.rk4_step = 0.0;
        ro.max_steps = 100000000;
        break;
    case CV: ro.integrator = HS_INTEGRATOR_CVODE; break;
    case RK:
        ro.integrator = HS_INTEGRATOR_RK4;
        ro.rk4_step = 0.0;
        break;
    case EX:
        ro.integrator = HS_INTEGRATOR_EXPONENTIAL;
        ro.rk4_step = 0.0;
        break;
    }
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, &c->model, &m, msg, sizeof msg)) return fprintf(stderr, "%s: %s\n", c->name, msg), 1;
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    if (!y) return 1;
    peak_obs p = {c->probe_angles, c->n_probes, -INFINITY};
    hs_run(m, &ro, dt, observe, &p, y, &out->r);
    out->ok = out->r.end.kind != HS_EVENT_FAILURE;
    out->peak = p.peak;
    free(y);
    hs_model_free(m);
    return 0;
}

static double rel(double x, double r) { return r == 0.0 ? fabs(x) : fabs(x - r) / fabs(r); }

typedef struct totals {
    int runs, same_ref, same_cvode, t2;
    long rhs, refreshes;
    double wall, worst_t, worst_p;
} totals;

int main(int argc, char **argv)
{
    int tiny = 0, only = -1, nfiles = 0;
    const char *files[64];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0) {
            tiny = 1;
        } else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
            only = -1;
            for (int k = CV; k < NINT; k++)
                if (strcmp(argv[i + 1], int_name[k]) == 0) only = k;
            if (only < 0) return fprintf(stderr, "bench_paper: unknown integrator %s\n", argv[i + 1]), 2;
            i++;
        } else if (nfiles < 64) {
            files[nfiles++] = argv[i];
        }
    }
    if (nfiles == 0) return fprintf(stderr, "usage: bench_paper [--tiny] [--only INTEGRATOR] CONFIG...\n"), 2;
    totals all[NINT];
    memset(all, 0, sizeof all);
    printf("| study | run | reference | d t_e: cvode / rk4 / exponential | d peak: cvode / rk4 / exponential | "
           "rhs: cvode / rk4 / exponential (refreshes) | wall s: cvode / rk4 / exponential |\n"
           "|---|---|---|---|---|---|---|\n");
    for (int f = 0; f < nfiles; f++) {
        hs_study *st = NULL;
        char msg[1024];
        if (hs_study_load(files[f], &st, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
        const char *base = strrchr(files[f], '/') ? strrchr(files[f], '/') + 1 : files[f];
        totals tot[NINT];
        memset(tot, 0, sizeof tot);
        for (size_t i = 0; i < (tiny ? 1 : st->n); i++) {
            const hs_case *c = &st->cases[i];
            result r[NINT];
            memset(r, 0, sizeof r);
            for (int k = 0; k < NINT; k++) {
                if (k != REF && k != CV && only >= 0 && k != only) continue;
                if (run_one(c, k, tiny ? 0.05 : 0.0, &r[k])) return 1;
                if (k == REF) continue;
                totals *t = &tot[k];
                t->runs++;
                t->same_ref += r[k].r.regime == r[REF].r.regime && r[k].r.end.kind == r[REF].r.end.kind;
                t->same_cvode += r[k].r.regime == r[CV].r.regime && r[k].r.end.kind == r[CV].r.end.kind;
                const double dte = rel(r[k].r.end.t, r[REF].r.end.t);
                const double dp = c->model.structure == HS_STRUCTURE_ELASTIC ? rel(r[k].peak, r[REF].peak) : 0.0;
                t->t2 += r[k].ok && dte <= 1e-6 && dp <= 1.5e-4 && r[k].r.end.kind == r[REF].r.end.kind;
                t->worst_t = fmax(t->worst_t, dte);
                t->worst_p = fmax(t->worst_p, dp);
                t->rhs += r[k].r.stats.rhs_evals;
                t->refreshes += r[k].r.stats.basis_refreshes;
                t->wall += r[k].r.stats.wall_seconds;
            }
            char dts[3][32], dps[3][32], rhs[3][32], wall[3][32];
            for (int k = CV; k < NINT; k++) {
                const int have = k == CV || only < 0 || k == only;
                if (!have) {
                    snprintf(dts[k - 1], 32, "-");
                    snprintf(dps[k - 1], 32, "-");
                    snprintf(rhs[k - 1], 32, "-");
                    snprintf(wall[k - 1], 32, "-");
                    continue;
                }
                const int same = r[k].r.regime == r[REF].r.regime && r[k].r.end.kind == r[REF].r.end.kind;
                snprintf(dts[k - 1], 32, "%s%.1e", same ? "" : "**DIFFERS** ", rel(r[k].r.end.t, r[REF].r.end.t));
                snprintf(dps[k - 1], 32, "%.1e", rel(r[k].peak, r[REF].peak));
                if (k == EX)
                    snprintf(rhs[k - 1], 32, "%ld (%ld)", r[k].r.stats.rhs_evals, r[k].r.stats.basis_refreshes);
                else
                    snprintf(rhs[k - 1], 32, "%ld", r[k].r.stats.rhs_evals);
                snprintf(wall[k - 1], 32, "%.3f", r[k].r.stats.wall_seconds);
            }
            printf("| %s | %s | %s (%s) at %.6g | %s / %s / %s | %s / %s / %s | %s / %s / %s | %s / %s / %s |\n", base,
                   c->name, hs_regime_name(r[REF].r.regime), hs_event_name(r[REF].r.end.kind), r[REF].r.end.t, dts[0],
                   dts[1], dts[2], dps[0], dps[1], dps[2], rhs[0], rhs[1], rhs[2], wall[0], wall[1], wall[2]);
            fflush(stdout);
        }
        for (int k = CV; k < NINT; k++) {
            all[k].runs += tot[k].runs;
            all[k].same_ref += tot[k].same_ref;
            all[k].same_cvode += tot[k].same_cvode;
            all[k].t2 += tot[k].t2;
            all[k].rhs += tot[k].rhs;
            all[k].refreshes += tot[k].refreshes;
            all[k].wall += tot[k].wall;
            all[k].worst_t = fmax(all[k].worst_t, tot[k].worst_t);
            all[k].worst_p = fmax(all[k].worst_p, tot[k].worst_p);
        }
        hs_study_free(st);
    }
    printf("\n| integrator | runs | same regime and end event as the reference | as CVODE at the config's settings | "
           "within T2 | worst d t_e | worst d peak | rhs | basis refreshes | wall s |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int k = CV; k < NINT; k++)
        if (all[k].runs)
            printf("| %s | %d | %d | %d | %d | %.1e | %.1e | %ld | %ld | %.2f |\n", int_name[k], all[k].runs,
                   all[k].same_ref, all[k].same_cvode, all[k].t2, all[k].worst_t, all[k].worst_p, all[k].rhs,
                   all[k].refreshes, all[k].wall);
    printf("\n");
    return 0;
}
