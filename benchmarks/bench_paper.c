/* Every run of the given studies (the config files of config/paper) with each integrator,
 * against a tight reference: the regime, the end event, the end time and the peak inner strain
 * (the maximum over the config's probes and sample times), and the cost. This is where the
 * default integrator is chosen from (docs/integration.md, "Which integrator").
 *
 *   bench_paper [--tiny] [--no-cvode] [--no-rk4] [--imposed] [--expo RTOL[:ATOL_SCALE]]... CONFIG...
 *
 * Per run: the reference (CVODE Adams, rtol 1e-11, atol 1e-14; BDF for the rigid circle), then
 * the config's own settings with the integrator set to cvode, to rk4 (the automatic step) and
 * to exponential: at the config's tolerances, or at each --expo setting (rtol, and optionally
 * every absolute tolerance set to ATOL_SCALE x rtol). T2: end time within 1e-6 and peak strain
 * within 1.5e-4 of the reference (relative), with the reference's end event. Prints Markdown:
 * one row per run (errors and rhs per integrator), then the totals per integrator: runs with the
 * reference's regime and end event, with CVODE's (at the config's settings), within T2, the
 * worst errors, rhs, basis refreshes and wall time. `--imposed`: every run with the impact
 * speed imposed (motion constant_velocity), as scripts/paper.sh runs the studies a second time.
 * `--tiny`: the first run of each study, over 0.05 h'/V. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/hydroshell.h"
#include "hydroshell/study.h"

enum { MAXI = 12 };

typedef struct setting {
    char label[96];
    hs_integrator integ; /* the reference is CVODE with ref = 1 */
    int ref;
    double rtol, ascale; /* exponential: 0 keeps the config's */
} setting;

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

static int run_one(const hs_case *c0, const setting *s, double t_end, int imposed, result *out)
{
    hs_case cc = *c0;
    if (imposed) cc.model.motion = HS_MOTION_CONSTANT_VELOCITY;
    const hs_case *c = &cc;
    memset(out, 0, sizeof *out);
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    char msg[512];
    if (hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, msg, sizeof msg))
        return fprintf(stderr, "%s: %s\n", c->name, msg), 1;
    ro.snapshot_times = NULL;
    ro.n_snapshot_times = 0;
    if (t_end > 0) ro.t_end = t_end;
    ro.integrator = s->integ;
    if (s->integ != HS_INTEGRATOR_CVODE) ro.rk4_step = 0.0; /* automatic (RK4), adaptive (exponential) */
    if (s->ref) {
        ro.method = c->model.structure == HS_STRUCTURE_RIGID ? HS_METHOD_BDF : HS_METHOD_ADAMS;
        ro.linear_solver = HS_LINSOL_AUTO;
        ro.rtol = 1e-11;
        ro.atol_displacement = ro.atol_velocity = ro.atol_contact = 1e-14;
        ro.max_steps = 100000000;
    }
    if (s->rtol > 0) ro.rtol = s->rtol;
    if (s->ascale > 0) ro.atol_displacement = ro.atol_velocity = ro.atol_contact = s->ascale * ro.rtol;
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, &c->model, &m, msg, sizeof msg)) return fprintf(stderr, "%s: %s\n", c->name, msg), 1;
    double *y = calloc(hs_model_layout(m).size, sizeof *y);
    if (!y) return 1;
    peak_obs p = {c->probe_angles, c->n_probes, -(double)INFINITY};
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

static int same_end(const result *a, const result *b)
{
    return a->r.regime == b->r.regime && a->r.end.kind == b->r.end.kind;
}

int main(int argc, char **argv)
{
    int tiny = 0, nfiles = 0, ns = 0, cvode = 1, rk4 = 1, nexpo = 0, imposed = 0;
    const char *files[64];
    setting set[MAXI];
    double expo_rtol[MAXI], expo_asc[MAXI];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--tiny") == 0) {
            tiny = 1;
        } else if (strcmp(argv[i], "--no-cvode") == 0) {
            cvode = 0;
        } else if (strcmp(argv[i], "--no-rk4") == 0) {
            rk4 = 0;
        } else if (strcmp(argv[i], "--imposed") == 0) {
            imposed = 1;
        } else if (strcmp(argv[i], "--expo") == 0 && i + 1 < argc && nexpo < MAXI - 3) {
            char *end;
            expo_rtol[nexpo] = strtod(argv[++i], &end);
            expo_asc[nexpo] = *end == ':' ? strtod(end + 1, NULL) : 0.0;
            nexpo++;
        } else if (nfiles < 64) {
            files[nfiles++] = argv[i];
        }
    }
    if (nfiles == 0) {
        fprintf(stderr, "usage: bench_paper [--tiny] [--no-cvode] [--no-rk4] [--imposed] [--expo RTOL[:ATOL_SCALE]]... "
                        "CONFIG...\n");
        return 2;
    }
    /* the reference and CVODE at the config's settings are always run: the others compare with both */
    set[ns++] = (setting){"reference", HS_INTEGRATOR_CVODE, 1, 0, 0};
    set[ns++] = (setting){"cvode", HS_INTEGRATOR_CVODE, 0, 0, 0};
    if (rk4) set[ns++] = (setting){"rk4", HS_INTEGRATOR_RK4, 0, 0, 0};
    if (nexpo == 0) set[ns++] = (setting){"exponential", HS_INTEGRATOR_EXPONENTIAL, 0, 0, 0};
    for (int k = 0; k < nexpo; k++) {
        set[ns] = (setting){"", HS_INTEGRATOR_EXPONENTIAL, 0, expo_rtol[k], expo_asc[k]};
        if (expo_asc[k] > 0)
            snprintf(set[ns].label, sizeof set[ns].label, "exponential rtol %g, atol %g rtol", expo_rtol[k],
                     expo_asc[k]);
        else
            snprintf(set[ns].label, sizeof set[ns].label, "exponential rtol %g", expo_rtol[k]);
        ns++;
    }
    const int first = cvode ? 1 : 2; /* the first setting reported */
    totals all[MAXI];
    memset(all, 0, sizeof all);
    printf("| study | run | reference |");
    for (int k = first; k < ns; k++) printf(" %s: d t_e, d peak, rhs |", set[k].label);
    printf("\n|---|---|---|");
    for (int k = first; k < ns; k++) printf("---|");
    printf("\n");
    for (int f = 0; f < nfiles; f++) {
        hs_study *st = NULL;
        char msg[1024];
        if (hs_study_load(files[f], &st, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
        const char *base = strrchr(files[f], '/') ? strrchr(files[f], '/') + 1 : files[f];
        for (size_t i = 0; i < (tiny ? 1 : st->n); i++) {
            const hs_case *c = &st->cases[i];
            result r[MAXI];
            for (int k = 0; k < ns; k++)
                if (run_one(c, &set[k], tiny ? 0.05 : 0.0, imposed, &r[k])) return 1;
            printf("| %s | %s | %s (%s) at %.6g |", base, c->name, hs_regime_name(r[0].r.regime),
                   hs_event_name(r[0].r.end.kind), r[0].r.end.t);
            for (int k = 1; k < ns; k++) {
                totals *t = &all[k];
                const double dte = rel(r[k].r.end.t, r[0].r.end.t);
                const double dp = c->model.structure == HS_STRUCTURE_ELASTIC ? rel(r[k].peak, r[0].peak) : 0.0;
                t->runs++;
                t->same_ref += same_end(&r[k], &r[0]);
                t->same_cvode += same_end(&r[k], &r[1]);
                t->t2 += r[k].ok && dte <= 1e-6 && dp <= 1.5e-4 && r[k].r.end.kind == r[0].r.end.kind;
                t->worst_t = fmax(t->worst_t, dte);
                t->worst_p = fmax(t->worst_p, dp);
                t->rhs += r[k].r.stats.rhs_evals;
                t->refreshes += r[k].r.stats.basis_refreshes;
                t->wall += r[k].r.stats.wall_seconds;
                if (k < first) continue;
                printf(" %s%.1e, %.1e, %ld", same_end(&r[k], &r[0]) ? "" : "**differs** ", dte, dp,
                       r[k].r.stats.rhs_evals);
                if (r[k].r.stats.basis_refreshes) printf(" (%ld bases)", r[k].r.stats.basis_refreshes);
                printf(" |");
            }
            printf("\n");
            fflush(stdout);
        }
        hs_study_free(st);
    }
    printf("\n| integrator | runs | same regime and end event as the reference | as CVODE at the config's settings | "
           "within T2 | worst d t_e | worst d peak | rhs | basis refreshes | wall s |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 1; k < ns; k++)
        printf("| %s | %d | %d | %d | %d | %.1e | %.1e | %ld | %ld | %.2f |\n", set[k].label, all[k].runs,
               all[k].same_ref, all[k].same_cvode, all[k].t2, all[k].worst_t, all[k].worst_p, all[k].rhs,
               all[k].refreshes, all[k].wall);
    printf("\n");
    return 0;
}
