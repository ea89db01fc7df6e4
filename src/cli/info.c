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
    int status = 0;
    printf("%-20s %-12s %-15s %-16s %10s  %s\n", "run", "status", "regime", "end event", "end [ms]",
           "peak inner strain [microstrain] at probe [deg]");
    for (size_t i = 0; i < hs_results_count(r); i++) {
        hs_results_run run;
        if (hs_results_run_read(r, i, &run, msg, sizeof msg)) {
            fprintf(stderr, "hydroshell: %s\n", msg);
            status = 1;
            continue;
        }
        printf("%-20s %-12s %-15s %-16s %10.5g ", run.name,
               or_dash(run.status != HS_RUN_STATUS_COUNT, hs_run_status_name(run.status)),
               or_dash(run.regime != HS_REGIME_COUNT, hs_regime_name(run.regime)),
               or_dash(run.end_event != HS_EVENT_COUNT, hs_event_name(run.end_event)), run.end_time * 1e3);
        for (int j = 0; j < run.n_probes; j++) printf(" %g:%.1f", run.probe_angle[j], run.peak_inner[j] * 1e6);
        printf("\n");
    }
    hs_results_close(r);
    return status;
}
