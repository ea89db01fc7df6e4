#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "hydroshell/maps.h"
#include "hydroshell/output.h"

/* A recorded name, or "-" for none. */
static const char *or_dash(int recorded, const char *name) { return recorded ? name : "-"; }

int hs_cli_info(const char *path)
{
    hs_results *r;
    char msg[1024];
    if (hs_results_open(path, &r, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return 1;
    }
    const size_t n = hs_results_count(r);
    size_t by_status[HS_RUN_STATUS_COUNT + 1] = {0}, damaged = 0;
    printf("%-20s %-12s %-15s %-16s %10s  %s\n", "run", "status", "regime", "end event", "end [ms]",
           "peak inner strain [microstrain] at probe [deg]");
    for (size_t i = 0; i < n; i++) {
        hs_results_run run;
        /* a run is shown only once every byte of it has been read back (the checksums) */
        if (hs_results_run_read(r, i, &run, msg, sizeof msg) || hs_results_run_verify(r, i, msg, sizeof msg)) {
            fprintf(stderr, "hydroshell: %s\n", msg);
            printf("%-20s %-12s\n", run.name, "damaged");
            damaged++;
            continue;
        }
        by_status[run.status]++;
        printf("%-20s %-12s %-15s %-16s %10.5g ", run.name,
               or_dash(run.status != HS_RUN_STATUS_COUNT, hs_run_status_name(run.status)),
               or_dash(run.regime != HS_REGIME_COUNT, hs_regime_name(run.regime)),
               or_dash(run.end_event != HS_EVENT_COUNT, hs_event_name(run.end_event)), run.end_time * 1e3);
        for (int j = 0; j < run.n_probes; j++) printf(" %g:%.1f", run.probe_angle[j], run.peak_inner[j] * 1e6);
        printf("\n");
    }
    if (n == 0) {
        printf("%s holds no runs\n", path);
    } else {
        printf("%zu run%s:", n, n == 1 ? "" : "s");
        const char *sep = " ";
        for (int k = 0; k < HS_RUN_STATUS_COUNT; k++)
            if (by_status[k]) {
                printf("%s%zu %s", sep, by_status[k], hs_run_status_name((hs_run_status)k));
                sep = ", ";
            }
        if (damaged) printf("%s%zu damaged", sep, damaged);
        printf("\n");
    }
    hs_results_close(r);
    int status = damaged ? 1 : 0;
    if (hs_cli_maps(path)) status = 1;
    return status;
}

/* ---- maps ---- */

static void print_threshold(const hs_map_info *mi)
{
    char a[64], b[64];
    printf("  %-24s", mi->n_over ? mi->over[0] : "");
    for (int i = 1; i < mi->n_over; i++) printf(" %-20s", mi->over[i]);
    printf(" %-13s %-13s %5s  %-13s %s\n", "lower", "upper", "runs", "status", "the runs that bound it");
    for (size_t k = 0; k < mi->n_thresholds; k++) {
        const hs_map_threshold *t = &mi->thresholds[k];
        printf("  %-24s", mi->n_over ? hs_map_value_text(mi->over[0], t->over[0], a, sizeof a) : "");
        for (int i = 1; i < mi->n_over; i++) printf(" %-20s", hs_map_value_text(mi->over[i], t->over[i], a, sizeof a));
        const int have = !isnan(t->lower);
        printf(" %-13s %-13s %5d  %-13s", have ? hs_map_value_text(mi->axes[0], t->lower, a, sizeof a) : "-",
               have ? hs_map_value_text(mi->axes[0], t->upper, b, sizeof b) : "-", t->runs,
               hs_search_status_name(t->status));
        if (have) printf(" %s (%s), %s (%s)", t->lower_run, t->lower_regime, t->upper_run, t->upper_regime);
        printf("\n");
    }
}

int hs_cli_maps(const char *path)
{
    hs_map_info *maps;
    size_t n;
    char msg[1024];
    if (hs_results_maps(path, &maps, &n, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return 1;
    }
    for (size_t i = 0; i < n; i++) {
        const hs_map_info *mi = &maps[i];
        printf("\nmap %s: %s of ", mi->name, mi->kind == HS_MAP_THRESHOLD ? "threshold" : "map");
        for (int j = 0; j < mi->n_axes; j++) printf("%s%s", j ? " x " : "", mi->axes[j]);
        if (mi->kind == HS_MAP_THRESHOLD) {
            char tol[64];
            printf(" by %s to %s", mi->method, hs_map_value_text(mi->axes[0], mi->tolerance, tol, sizeof tol));
        }
        for (int j = 0; j < mi->n_over; j++) printf("%s%s", j ? ", " : ", for every ", mi->over[j]);
        printf("; %s: %s\n", mi->kind == HS_MAP_THRESHOLD ? "one side" : "classes",
               mi->regimes[0] ? mi->regimes : "every regime its own");
        printf("  %s, %ld runs (a uniform %s: %.0f)", mi->status, mi->runs,
               mi->kind == HS_MAP_THRESHOLD ? "sweep at the tolerance" : "grid of the finest resolution",
               mi->uniform_runs);
        if (mi->kind == HS_MAP_ADAPTIVE)
            printf(", %d of %d levels, %zu boundary cells", mi->levels_done, mi->finest_level, mi->n_cells);
        if (mi->kind == HS_MAP_ADAPTIVE && mi->next_level_runs > 0)
            printf("; the cap stopped it before level %d, which needs %ld more runs", mi->levels_done + 1,
                   mi->next_level_runs);
        printf("\n  points:");
        for (int g = 0; g < HS_REGIME_COUNT; g++)
            if (mi->regime_count[g]) printf(" %ld %s", mi->regime_count[g], hs_regime_name((hs_regime)g));
        printf("\n");
        if (mi->kind == HS_MAP_THRESHOLD) print_threshold(mi);
    }
    hs_map_info_free(maps, n);
    return 0;
}

void hs_cli_check_maps(const hs_study *st)
{
    for (size_t i = 0; i < st->n_maps; i++) {
        const hs_map_spec *m = &st->maps[i];
        char a[64], b[64];
        printf("%s  %s:", i ? "" : "\nmaps:\n", m->name);
        hs_map_grid g;
        hs_map_grid_of(m, &g);
        const size_t lines = hs_map_lines(m);
        if (m->kind == HS_MAP_THRESHOLD) {
            const hs_map_axis *x = &m->axes[0];
            char c[64];
            printf(" threshold of %s from %s to %s to %s by %s", x->key,
                   hs_map_value_text(x->key, x->from, a, sizeof a), hs_map_value_text(x->key, x->to, b, sizeof b),
                   hs_map_value_text(x->key, m->tolerance, c, sizeof c), hs_search_method_name(m->method));
        } else {
            printf(" map of");
            for (int j = 0; j < m->n_axes; j++) {
                const hs_map_axis *x = &m->axes[j];
                printf("%s %s (%s to %s, %d points, %d levels)", j ? "," : "", x->key,
                       hs_map_value_text(x->key, x->from, a, sizeof a), hs_map_value_text(x->key, x->to, b, sizeof b),
                       x->n, x->levels);
            }
        }
        for (int j = 0; j < m->n_over; j++)
            printf("%s%s (%d values)", j ? ", " : ", for every ", m->over[j].key, m->over[j].n);
        printf("\n");
        if (m->kind == HS_MAP_THRESHOLD) {
            const int per = hs_search_bisection_steps(m->tolerance / fabs(m->axes[0].to - m->axes[0].from));
            printf("    %zu line%s; a bisection takes %d runs a line, %zu in all", lines, lines == 1 ? "" : "s", per,
                   (size_t)per * lines);
        } else {
            long coarse = 1;
            double uniform = 1.0;
            for (int j = 0; j < g.d; j++) coarse *= g.n[j], uniform *= (double)(hs_map_extent(&g, j) + 1);
            printf("    coarse grid %ld runs; the uniform grid of the finest resolution %.0f runs", coarse, uniform);
        }
        if (m->max_runs) printf("; at most %ld runs", m->max_runs);
        printf("\n");
    }
}
