#include "hydroshell/batch.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config_keys.h"
#include "hydroshell/error.h"
#include "hydroshell/hydroshell.h"
#include "hydroshell/output.h"

/* What the observer needs to turn the model's point into a sample. */
typedef struct recorder {
    const hs_case *c;
    const hs_nondim *nd;
    hs_layout l;
    hs_run_writer *w;
    double *ein, *eout, *emem, *a, *b;
    double *sx, *sf, *su, *sp;
    const hs_batch_options *opt;
    hs_progress progress;
    int write_failed, interrupted;
} recorder;

static int record_sample(void *ctx, double t, const double *y, hs_model *m)
{
    recorder *r = ctx;
    if (r->opt->interrupt && *r->opt->interrupt) {
        r->interrupted = 1;
        return 1;
    }
    const hs_nondim *nd = r->nd;
    const double L = nd->length_scale, V = nd->velocity_scale, P = nd->pressure_scale, T = nd->time_scale;
    const hs_flow *f = hs_model_flow(m);
    double p0 = 0.0, force = 0.0, xmin, Hmin;
    hs_model_pressure(m, 0.0, &p0);
    hs_model_force(m, &force);
    hs_model_gap_minimum(m, &xmin, &Hmin);
    hs_sample s = {t * T, t, f->c * L, f->c_dot * V, f->p_c * P, f->h_j * L, p0 * P, hs_model_shape(m, 0.0) * L,
                   (Hmin - 1.0) * L, xmin * L, force * P * L, r->ein, r->eout, r->emem, r->a, r->b};
    if (r->c->model.structure == HS_STRUCTURE_ELASTIC) {
        for (int i = 0; i < r->c->n_probes; i++) {
            const hs_strain e = hs_strain_at(nd, &r->l, y, r->c->probe_angles[i]);
            r->ein[i] = e.inner, r->eout[i] = e.outer, r->emem[i] = e.membrane;
        }
        for (int n = 0; n <= nd->modes; n++) r->a[n] = y[r->l.a + n] * L;
        for (int n = 1; n <= nd->modes; n++) r->b[n - 1] = y[r->l.b + n - 1] * L;
    }
    if (hs_run_writer_sample(r->w, &s)) {
        r->write_failed = 1;
        return 1;
    }
    if (r->opt->progress) {
        r->progress.time = t * T;
        r->opt->progress(r->opt->progress_ctx, &r->progress);
    }
    return 0;
}

static int record_snapshot(void *ctx, double t, const double *y, hs_model *m)
{
    (void)y;
    recorder *r = ctx;
    const hs_nondim *nd = r->nd;
    const int n = r->c->snapshot_points;
    const double c = hs_model_flow(m)->c;
    for (int j = 0; j < n; j++) {
        const double x = j == n - 1 ? c : c * j / (n - 1);
        double p = 0.0;
        hs_model_pressure(m, x, &p);
        r->sx[j] = x * nd->length_scale;
        r->sf[j] = hs_model_shape(m, x) * nd->length_scale;
        r->su[j] = hs_model_velocity(m, x) * nd->velocity_scale;
        r->sp[j] = p * nd->pressure_scale;
    }
    if (hs_run_writer_snapshot(r->w, t * nd->time_scale, n, r->sx, r->sf, r->su, r->sp)) {
        r->write_failed = 1;
        return 1;
    }
    return 0;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* Opens or creates output.partial as the options say. */
static int open_output(const hs_study *st, const hs_batch_options *opt, const char *partial, hs_output **o,
                       char *msg, size_t msglen)
{
    const char *out = opt->output;
    if (opt->resume) {
        if (!exists(partial) && exists(out) && rename(out, partial))
            return hs_error(msg, msglen, HS_EINVAL, "%s: cannot rename to %s: %s", out, partial, strerror(errno));
        if (exists(partial)) return hs_output_open(partial, st, o, msg, msglen);
    } else if (exists(out) || exists(partial)) {
        if (!opt->force)
            return hs_error(msg, msglen, HS_EINVAL, "%s exists; use --force to replace it or --resume to continue it",
                            exists(out) ? out : partial);
        if ((exists(out) && unlink(out)) || (exists(partial) && unlink(partial)))
            return hs_error(msg, msglen, HS_EINVAL, "cannot remove the old %s: %s", out, strerror(errno));
    }
    /* a plain open first, for an error message the OS words (no directory, no permission) */
    const int fd = open(partial, O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) return hs_error(msg, msglen, HS_EINVAL, "%s: cannot create: %s", partial, strerror(errno));
    close(fd);
    unlink(partial);
    return hs_output_create(partial, st, o, msg, msglen);
}

static const char *status_of(const hs_run_result *r, int interrupted)
{
    if (interrupted) return "interrupted";
    return r->regime == HS_REGIME_FAILED ? "failed" : "completed";
}

/* One run: computed into the scratch file and committed. Returns nonzero only for a write
 * failure, which ends the batch. */
static int one_run(hs_output *o, const hs_case *c, const char *scratch, const hs_batch_options *opt, size_t index,
                   size_t count, hs_batch_run_info *info, char *msg, size_t msglen)
{
    memset(info, 0, sizeof *info);
    snprintf(info->name, sizeof info->name, "%s", c->name);
    info->regime = HS_REGIME_FAILED;
    info->end_event = HS_EVENT_FAILURE;
    if (hs_output_run_begin(o, c->name, msg, msglen)) return HS_EINVAL;
    hs_nondim nd;
    memset(&nd, 0, sizeof nd);
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    hs_model *m = NULL;
    hs_run_writer *w = NULL;
    double *y = NULL, *buf = NULL;
    hs_run_result res;
    memset(&res, 0, sizeof res);
    res.regime = HS_REGIME_FAILED;
    res.end.kind = HS_EVENT_FAILURE;
    int s = hs_case_setup(c, &nd, &ro, &dt, snaps, res.message, sizeof res.message);
    if (!s) s = hs_model_alloc(&nd, &c->model, &m, res.message, sizeof res.message);
    recorder r = {0};
    int write_error = 0;
    if (!s) {
        const size_t N = (size_t)nd.modes, P = (size_t)c->n_probes, S = (size_t)c->snapshot_points;
        y = calloc(hs_model_layout(m).size, sizeof *y);
        buf = calloc(3 * P + 2 * N + 1 + 4 * S, sizeof *buf);
        if (y == NULL || buf == NULL) s = hs_error(res.message, sizeof res.message, HS_ENOMEM, "out of memory");
        r = (recorder){c, &nd, hs_model_layout(m), NULL, buf, buf + P, buf + 2 * P, buf + 3 * P, buf + 3 * P + N + 1,
                       buf + 3 * P + 2 * N + 1, buf + 3 * P + 2 * N + 1 + S, buf + 3 * P + 2 * N + 1 + 2 * S,
                       buf + 3 * P + 2 * N + 1 + 3 * S, opt, {index, count, c->name, 0.0, NULL}, 0, 0};
    }
    if (!s) {
        if (hs_run_writer_alloc(scratch, c, &nd, &w, msg, msglen)) write_error = 1;
        r.w = w;
    }
    if (!s && !write_error) {
        ro.snapshot_observer = record_snapshot;
        if (opt->progress) opt->progress(opt->progress_ctx, &r.progress);
        hs_run(m, &ro, dt, record_sample, &r, y, &res);
        if (r.write_failed) {
            write_error = 1;
            hs_error(msg, msglen, HS_EINVAL, "%s: cannot write the scratch file (disk full?)", scratch);
        } else if (hs_run_writer_finish(w, &ro, &res, y, hs_model_layout(m).size, msg, msglen)) {
            write_error = 1;
        }
    }
    info->status = status_of(&res, r.interrupted);
    info->regime = res.regime;
    info->end_event = res.end.kind;
    info->end_time = res.end.t * nd.time_scale;
    info->wall_seconds = res.stats.wall_seconds;
    snprintf(info->message, sizeof info->message, "%s", r.interrupted ? "interrupted by a signal" : res.message);
    if (!write_error) {
        /* a run that could not start (bad parameters) is recorded with its attributes only */
        if (hs_output_run_commit(o, c->name, m && w ? w : NULL, info->status, hs_regime_name(res.regime),
                                 hs_event_name(res.end.kind), info->end_time, info->message, msg, msglen))
            write_error = 1;
    }
    hs_run_writer_free(w);
    free(y);
    free(buf);
    hs_model_free(m);
    if (!write_error && opt->progress) {
        hs_progress p = {index, count, c->name, info->end_time, info};
        opt->progress(opt->progress_ctx, &p);
    }
    return write_error ? HS_EINVAL : HS_SUCCESS;
}

static int select_runs(const hs_study *st, const hs_batch_options *opt, const hs_case ***sel, size_t *n, char *msg,
                       size_t msglen)
{
    *sel = calloc(st->n ? st->n : 1, sizeof **sel);
    if (*sel == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    *n = 0;
    for (size_t j = 0; j < opt->n_only; j++) {
        if (hs_study_find(st, opt->only[j])) continue;
        const char *best = NULL;
        size_t bd = 4;
        for (size_t i = 0; i < st->n; i++) {
            const size_t d = hs_edit_distance(opt->only[j], st->cases[i].name);
            if (d < bd) bd = d, best = st->cases[i].name;
        }
        free(*sel);
        *sel = NULL;
        if (best) return hs_error(msg, msglen, HS_EINVAL, "--only %s: no such run in %s (did you mean %s?)", opt->only[j], st->path, best);
        return hs_error(msg, msglen, HS_EINVAL, "--only %s: no such run in %s", opt->only[j], st->path);
    }
    for (size_t i = 0; i < st->n; i++) {
        int take = opt->n_only == 0;
        for (size_t j = 0; j < opt->n_only && !take; j++) take = strcmp(opt->only[j], st->cases[i].name) == 0;
        if (take) (*sel)[(*n)++] = &st->cases[i];
    }
    return HS_SUCCESS;
}

int hs_batch_run(const hs_study *st, const hs_batch_options *opt, hs_batch_summary *sum, char *msg, size_t msglen)
{
    memset(sum, 0, sizeof *sum);
    const hs_case **sel;
    size_t n;
    if (select_runs(st, opt, &sel, &n, msg, msglen)) return HS_EINVAL;
    const size_t len = strlen(opt->output);
    char *partial = malloc(len + 16), *scratch = malloc(len + 16);
    sum->runs = calloc(n ? n : 1, sizeof *sum->runs);
    if (partial == NULL || scratch == NULL || sum->runs == NULL) {
        free(partial), free(scratch), free(sel);
        free(sum->runs), sum->runs = NULL;
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    snprintf(partial, len + 16, "%s.partial", opt->output);
    snprintf(scratch, len + 16, "%s.scratch", opt->output);
    hs_output *o = NULL;
    int s = open_output(st, opt, partial, &o, msg, msglen);
    for (size_t i = 0; !s && i < n; i++) s = hs_output_run_declare(o, sel[i]->name, msg, msglen);
    for (size_t i = 0; !s && i < n; i++) {
        if (opt->interrupt && *opt->interrupt) {
            sum->partial = 1;
            break;
        }
        hs_batch_run_info *info = &sum->runs[sum->n];
        char status[32];
        hs_output_run_status(o, sel[i]->name, status, sizeof status);
        if (opt->resume && strcmp(status, "completed") == 0) {
            memset(info, 0, sizeof *info);
            snprintf(info->name, sizeof info->name, "%s", sel[i]->name);
            info->status = "skipped";
            info->regime = HS_REGIME_FAILED;
            sum->n++, sum->skipped++;
            continue;
        }
        s = one_run(o, sel[i], scratch, opt, i, n, info, msg, msglen);
        if (s) break;
        sum->n++;
        if (strcmp(info->status, "completed") == 0) sum->completed++;
        else if (strcmp(info->status, "failed") == 0) sum->failed++;
        else {
            sum->interrupted++;
            sum->partial = 1;
            break;
        }
    }
    char m2[512];
    if (o && hs_output_close(o, m2, sizeof m2) && !s) s = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
    if (s && o) sum->partial = 1;
    if (!s && !sum->partial && rename(partial, opt->output))
        s = hs_error(msg, msglen, HS_EINVAL, "cannot rename %s to %s: %s", partial, opt->output, strerror(errno));
    unlink(scratch);
    free(partial);
    free(scratch);
    free(sel);
    return s;
}

void hs_batch_summary_free(hs_batch_summary *sum)
{
    if (sum == NULL) return;
    free(sum->runs);
    sum->runs = NULL;
    sum->n = 0;
}
