/* Reading a results file: what `hydroshell info` prints and what `merge` combines. Every value
 * is validated (type, rank, counts) before it is used, so a damaged file gives a message. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "output_impl.h"

void hs_results_close(hs_results *r)
{
    if (r == NULL) return;
    if (r->runs >= 0) H5Gclose(r->runs);
    if (r->file >= 0) H5Fclose(r->file);
    free(r->path);
    free(r->config);
    free(r->config_path);
    hsi_h5_free_names(r->table, r->n_table);
    hsi_h5_free_names(r->names, r->n);
    free(r);
}

int hs_results_open(const char *path, hs_results **out, char *msg, size_t msglen)
{
    *out = NULL;
    hs_results *r = calloc(1, sizeof *r);
    if (r == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    r->file = r->runs = -1;
    r->path = strdup(path);
    if (r->path == NULL) {
        hs_results_close(r);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    r->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    char program[32];
    int s = HS_SUCCESS;
    if (r->file < 0) {
        s = hsi_h5_fail(msg, msglen, "cannot open as an HDF5 file", path);
    } else if (hsi_h5_read_attr_str(r->file, "program", program, sizeof program) || strcmp(program, "hydroshell") ||
               hsi_h5_read_text(r->file, "config", &r->config) ||
               (r->table = hsi_h5_read_names(r->file, "run_table", &r->n_table)) == NULL ||
               H5Lexists(r->file, "runs", H5P_DEFAULT) <= 0 || (r->runs = H5Gopen2(r->file, "runs", H5P_DEFAULT)) < 0 ||
               (r->names = hsi_output_links(r->runs, H5_INDEX_CRT_ORDER, &r->n)) == NULL) {
        s = hs_error(msg, msglen, HS_EINVAL, "%s: not a hydroshell results file (or a damaged one)", path);
    }
    if (!s) {
        hsi_h5_read_attr_str(r->file, "shard", r->shard, sizeof r->shard);
        hid_t d = H5Dopen2(r->file, "config", H5P_DEFAULT);
        char where[4096] = "";
        if (d >= 0) {
            hsi_h5_read_attr_str(d, "path", where, sizeof where);
            H5Dclose(d);
        }
        r->config_path = strdup(where);
        if (r->config_path == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    if (s) {
        hs_results_close(r);
        return s;
    }
    *out = r;
    return HS_SUCCESS;
}

size_t hs_results_count(const hs_results *r) { return r->n; }
const char *hs_results_config(const hs_results *r) { return r->config; }
const char *hs_results_shard(const hs_results *r) { return r->shard; }

/* The inner strain of largest magnitude at each probe, and the probe angles, from the run's
 * series; nothing (n_probes 0) for a run without strains. */
static int read_peaks(hid_t run, hs_results_run *info)
{
    info->n_probes = 0;
    if (H5Lexists(run, "series", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(run, "series", H5P_DEFAULT);
    if (g < 0) return -1;
    if (H5Lexists(g, "strain_inner", H5P_DEFAULT) <= 0 || H5Lexists(g, "probe_angle", H5P_DEFAULT) <= 0) {
        H5Gclose(g);
        return 0;
    }
    hid_t d = H5Dopen2(g, "strain_inner", H5P_DEFAULT), a = H5Dopen2(g, "probe_angle", H5P_DEFAULT);
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1, asp = a >= 0 ? H5Dget_space(a) : -1;
    hsize_t dims[2] = {0, 0};
    int s = d < 0 || a < 0 || sp < 0 || asp < 0 || H5Sget_simple_extent_ndims(sp) != 2 ||
            H5Sget_simple_extent_dims(sp, dims, NULL) < 0 || dims[1] < 1 || dims[1] > HS_PROBES_MAX ||
            H5Sget_simple_extent_npoints(asp) != (hssize_t)dims[1];
    if (!s) s = H5Dread(a, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, info->probe_angle) < 0;
    /* one row at a time: a long run's series need not fit in memory */
    double row[HS_PROBES_MAX], peak[HS_PROBES_MAX] = {0.0};
    const hsize_t count[2] = {1, dims[1]};
    hid_t ms = s ? -1 : H5Screate_simple(2, count, NULL);
    for (hsize_t i = 0; !s && i < dims[0]; i++) {
        const hsize_t off[2] = {i, 0};
        s = ms < 0 || H5Sselect_hyperslab(sp, H5S_SELECT_SET, off, NULL, count, NULL) < 0 ||
            H5Dread(d, H5T_NATIVE_DOUBLE, ms, sp, H5P_DEFAULT, row) < 0;
        for (hsize_t j = 0; !s && j < dims[1]; j++)
            if (fabs(row[j]) > fabs(peak[j])) peak[j] = row[j];
    }
    if (!s) {
        info->n_probes = (int)dims[1];
        memcpy(info->peak_inner, peak, dims[1] * sizeof *peak);
    }
    if (ms >= 0) H5Sclose(ms);
    if (asp >= 0) H5Sclose(asp);
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Dclose(a);
    if (d >= 0) H5Dclose(d);
    H5Gclose(g);
    return s ? -1 : 0;
}

int hs_results_run_read(const hs_results *r, size_t i, hs_results_run *info, char *msg, size_t msglen)
{
    *info = (hs_results_run){.status = HS_RUN_STATUS_COUNT, .regime = HS_REGIME_COUNT, .end_event = HS_EVENT_COUNT,
                             .end_time = (double)NAN};
    if (i >= r->n) return hs_error(msg, msglen, HS_EINVAL, "%s: no run %zu", r->path, i);
    snprintf(info->name, sizeof info->name, "%s", r->names[i]);
    hid_t run = H5Gopen2(r->runs, r->names[i], H5P_DEFAULT);
    if (run < 0) return hs_error(msg, msglen, HS_EINVAL, "%s: run %s cannot be opened", r->path, r->names[i]);
    char text[64];
    if (!hsi_h5_read_attr_str(run, "status", text, sizeof text)) hs_run_status_parse(text, &info->status);
    if (!hsi_h5_read_attr_str(run, "regime", text, sizeof text)) hs_regime_parse(text, &info->regime);
    if (!hsi_h5_read_attr_str(run, "end_event", text, sizeof text)) hs_event_parse(text, &info->end_event);
    hsi_h5_read_attr_double(run, "end_time", &info->end_time);
    hsi_h5_read_attr_str(run, "message", info->message, sizeof info->message);
    const int s = read_peaks(run, info);
    H5Gclose(run);
    if (s) return hs_error(msg, msglen, HS_EINVAL, "%s: run %s: the strain series cannot be read", r->path, info->name);
    return HS_SUCCESS;
}
