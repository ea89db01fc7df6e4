#include <math.h>
#include <stdio.h>

#include "cli.h"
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
    return damaged ? 1 : 0;
}
