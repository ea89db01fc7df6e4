#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void attr_string(hid_t loc, const char *name, char *out, size_t len)
{
    snprintf(out, len, "-");
    if (H5Aexists(loc, name) <= 0) return;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    char *v = NULL;
    if (a >= 0 && H5Aread(a, t, &v) >= 0 && v) snprintf(out, len, "%s", v);
    if (v) H5free_memory(v);
    if (a >= 0) H5Aclose(a);
    H5Tclose(t);
}

/* Peak inner strain (the value of largest magnitude) at each probe, in microstrain. */
static int peaks(hid_t run, double *peak, double *angle, int max)
{
    if (H5Lexists(run, "series", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(run, "series", H5P_DEFAULT);
    if (g < 0) return 0;
    int np = 0;
    if (H5Lexists(g, "strain_inner", H5P_DEFAULT) > 0 && H5Lexists(g, "probe_angle", H5P_DEFAULT) > 0) {
        hid_t d = H5Dopen2(g, "strain_inner", H5P_DEFAULT), sp = H5Dget_space(d);
        hsize_t dims[2] = {0, 0};
        H5Sget_simple_extent_dims(sp, dims, NULL);
        double *v = malloc((dims[0] * dims[1] + 1) * sizeof *v);
        if (v && dims[1] <= (hsize_t)max && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0) {
            np = (int)dims[1];
            for (int j = 0; j < np; j++) {
                peak[j] = 0.0;
                for (hsize_t i = 0; i < dims[0]; i++)
                    if (fabs(v[i * dims[1] + (hsize_t)j]) > fabs(peak[j])) peak[j] = v[i * dims[1] + (hsize_t)j];
                peak[j] *= 1e6;
            }
            hid_t a = H5Dopen2(g, "probe_angle", H5P_DEFAULT);
            if (a < 0 || H5Dread(a, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, angle) < 0) np = 0;
            if (a >= 0) H5Dclose(a);
        }
        free(v);
        H5Sclose(sp);
        H5Dclose(d);
    }
    H5Gclose(g);
    return np;
}

typedef struct info_ctx {
    int header;
} info_ctx;

static herr_t one(hid_t runs, const char *name, const H5L_info_t *li, void *data)
{
    (void)li;
    info_ctx *ctx = data;
    hid_t run = H5Gopen2(runs, name, H5P_DEFAULT);
    if (run < 0) return 0;
    char status[32], regime[32], event[32];
    attr_string(run, "status", status, sizeof status);
    attr_string(run, "regime", regime, sizeof regime);
    attr_string(run, "end_event", event, sizeof event);
    double end = NAN;
    if (H5Aexists(run, "end_time") > 0) {
        hid_t a = H5Aopen(run, "end_time", H5P_DEFAULT);
        H5Aread(a, H5T_NATIVE_DOUBLE, &end);
        H5Aclose(a);
    }
    double peak[64], angle[64];
    const int np = peaks(run, peak, angle, 64);
    if (!ctx->header) {
        printf("%-20s %-12s %-15s %-16s %10s  %s\n", "run", "status", "regime", "end event", "end [ms]",
               "peak inner strain [microstrain] at probe [deg]");
        ctx->header = 1;
    }
    printf("%-20s %-12s %-15s %-16s %10.5g ", name, status, regime, event, end * 1e3);
    for (int j = 0; j < np; j++) printf(" %g:%.1f", angle[j], peak[j]);
    printf("\n");
    H5Gclose(run);
    return 0;
}

int hs_cli_info(const char *path)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        fprintf(stderr, "hydroshell: %s: cannot open as an HDF5 file\n", path);
        return 1;
    }
    hid_t runs = H5Lexists(f, "runs", H5P_DEFAULT) > 0 ? H5Gopen2(f, "runs", H5P_DEFAULT) : -1;
    if (runs < 0) {
        fprintf(stderr, "hydroshell: %s: not a hydroshell results file (no /runs)\n", path);
        H5Fclose(f);
        return 1;
    }
    info_ctx ctx = {0};
    H5Literate(runs, H5_INDEX_CRT_ORDER, H5_ITER_INC, NULL, one, &ctx);
    H5Gclose(runs);
    H5Fclose(f);
    return 0;
}
