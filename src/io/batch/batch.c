#include "hydroshell/batch.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch_impl.h"
#include "hydroshell/error.h"
#include "hydroshell/hydroshell.h"
#include "hydroshell/output.h"
#include "store/family.h"
#include "store/partial.h"
#include "store/pool.h"
#include "store/store.h"
#include "study/suggest.h"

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
    const hs_nondim *nd = r->nd;
    const double L = nd->length_scale, V = nd->velocity_scale, P = nd->pressure_scale, T = nd->time_scale;
    const hs_flow *f = hs_model_flow(m);
    double p0 = 0.0, force = 0.0, holding = 0.0, xmin, Hmin;
    hs_model_pressure(m, 0.0, &p0);
    hs_model_force(m, &force);
    hs_model_holding_force(m, &holding);
    hs_model_gap_minimum(m, &xmin, &Hmin);
    const hs_sample s = {
        .time = t * T,
        .time_nd = t,
        .contact_half_width = f->c * L,
        .wetting_speed = f->c_dot * V,
        .contact_pressure = f->p_c * P,
        .jet_thickness = f->h_j * L,
        .centre_pressure = p0 * P,
        .centre_position = hs_model_shape(m, 0.0) * L,
        .lowest_position = (Hmin - 1.0) * L,
        .lowest_x = xmin * L,
        .force = force * P * L,
        .holding_force = holding * P * L,
        .strain_inner = r->ein,
        .strain_outer = r->eout,
        .strain_membrane = r->emem,
        .modal_a = r->a,
        .modal_b = r->b,
    };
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

int hsi_batch_open(const hs_study *st, const hs_batch_options *opt, const hsi_batch_ctx *ctx, const hsi_selection *sel,
                   const char *partial, hs_output **o, char *notice, size_t nlen, char *msg, size_t msglen)
{
    const char **declare = calloc(sel->n + 1, sizeof *declare);
    if (declare == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (size_t i = 0; i < sel->n; i++) declare[i] = sel->runs[i]->name;
    const hsi_partial_req q = {.st = st,
                               .whole = ctx ? ctx->whole : NULL,
                               .own = ctx ? ctx->own_partial : 0,
                               .out = opt->output,
                               .partial = partial,
                               .force = opt->force,
                               .resume = opt->resume,
                               .table = sel->names,
                               .n_table = sel->n_table,
                               .declare = declare,
                               .n_declare = sel->n,
                               .shard = sel->shard[0] ? sel->shard : NULL};
    int s = hsi_partial_open(&q, o, notice, nlen, msg, msglen);
    for (size_t i = 0; !s && i < sel->n; i++) s = hs_output_run_declare(*o, declare[i], msg, msglen);
    free(declare);
    if (!s && opt->resume && !sel->shard[0]) s = hs_output_update_table(*o, msg, msglen);
    if (!s) s = hsi_output_flush(*o, msg, msglen);
    if (s && *o) {
        char m2[256];
        hs_output_close(*o, m2, sizeof m2);
        *o = NULL;
    }
    return s;
}

void hsi_batch_note(char *notice, size_t nlen, const char *text)
{
    const size_t used = strlen(notice);
    if (text[0] && used + 3 < nlen)
        snprintf(notice + used, nlen - used, "%s%.*s", used ? "; " : "", (int)(nlen - used - 3), text);
}

int hsi_batch_done_before(hs_output *o, const hs_batch_options *opt, hsi_pool *pool, const hs_case *c,
                          hs_batch_run_info *info, char *notice, size_t nlen, char *msg, size_t msglen)
{
    char key[HS_KEY_LEN], have[HS_KEY_LEN];
    hs_case_key(c, key);
    *info = (hs_batch_run_info){.status = HS_RUN_SKIPPED, .regime = HS_REGIME_FAILED, .end_event = HS_EVENT_NONE};
    snprintf(info->name, sizeof info->name, "%s", c->name);
    /* a run of the file's own config, in a file from before keys, is the case's (a resume
     * with another config never brings such a run along: partial.c) */
    if (opt->resume && !hsi_output_completed_key(o, c->name, have) && (have[0] == '\0' || !strcmp(have, key))) return 1;
    info->status = HS_RUN_REUSED;
    const char *own = opt->resume ? hsi_output_find_key(o, key, c->name) : NULL;
    if (own) {
        snprintf(info->message, sizeof info->message, "run %s of this file", own);
        return hsi_output_take_own(o, own, c->name, msg, msglen) ? -1 : 1;
    }
    char why[768];
    const int taken =
        hsi_pool_take(pool, key, o, c->name, info->message, sizeof info->message, why, sizeof why, msg, msglen);
    if (taken) return taken;
    if (why[0]) {
        char text[1024];
        snprintf(text, sizeof text, "%s; %s computed again", why, c->name);
        hsi_batch_note(notice, nlen, text);
    }
    info->status = HS_RUN_SKIPPED;
    return 0;
}

int hsi_batch_pool(const hs_batch_options *opt, const hsi_batch_ctx *ctx, hsi_pool **own, char *msg, size_t msglen)
{
    *own = NULL;
    if (ctx && ctx->pool) return HS_SUCCESS;
    return hsi_pool_open(opt->reuse, opt->n_reuse, opt->output, own, msg, msglen);
}

/* The recorder's buffers in one block: strains (3 x probes), modes (2N + 1), snapshot
 * columns (4 x points). HS_ENOMEM or HS_SUCCESS. */
static int recorder_alloc(recorder *r, const hs_case *c, const hs_nondim *nd, const hs_model *m,
                          const hs_batch_options *opt, size_t index, size_t count)
{
    const size_t N = (size_t)nd->modes, P = (size_t)c->n_probes, S = (size_t)c->snapshot_points;
    double *buf = calloc(3 * P + 2 * N + 1 + 4 * S, sizeof *buf);
    if (buf == NULL) return HS_ENOMEM;
    *r = (recorder){.c = c,
                    .nd = nd,
                    .l = hs_model_layout(m),
                    .opt = opt,
                    .progress = {.index = index, .count = count, .name = c->name}};
    r->ein = buf, r->eout = buf + P, r->emem = buf + 2 * P;
    r->a = buf + 3 * P, r->b = r->a + N + 1;
    r->sx = r->b + N, r->sf = r->sx + S, r->su = r->sf + S, r->sp = r->su + S;
    return HS_SUCCESS;
}

/* What the batch records of a run's outcome. */
static void outcome(const hs_case *c, const hs_run_result *res, const recorder *r, double T, hs_batch_run_info *info)
{
    *info = (hs_batch_run_info){
        .status = r->interrupted                    ? HS_RUN_INTERRUPTED
                  : res->regime == HS_REGIME_FAILED ? HS_RUN_FAILED
                                                    : HS_RUN_COMPLETED,
        .regime = res->regime,
        .end_event = res->end.kind,
        .end_time = res->end.t * T,
        .wall_seconds = res->stats.wall_seconds,
    };
    snprintf(info->name, sizeof info->name, "%s", c->name);
    snprintf(info->message, sizeof info->message, "%s", r->interrupted ? "interrupted by a signal" : res->message);
}

int hsi_batch_compute(const hs_case *c, const char *scratch, const hs_batch_options *opt, size_t index, size_t count,
                      hs_batch_run_info *info, int *has_data, char *msg, size_t msglen)
{
    *has_data = 0;
    hs_nondim nd = {0};
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    hs_model *m = NULL;
    hs_run_writer *w = NULL;
    double *y = NULL;
    hs_run_result res = {.regime = HS_REGIME_FAILED, .end = {.kind = HS_EVENT_FAILURE}};
    recorder r = {0};
    int s = hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, res.message, sizeof res.message);
    ro.interrupt = opt->interrupt;
    if (!s) s = hs_model_alloc(&nd, &c->model, &m, res.message, sizeof res.message);
    if (!s) {
        y = calloc(hs_model_layout(m).size, sizeof *y);
        if (y == NULL || recorder_alloc(&r, c, &nd, m, opt, index, count))
            s = hs_error(res.message, sizeof res.message, HS_ENOMEM, "out of memory");
    }
    int write_error = 0;
    if (!s) {
        write_error = hs_run_writer_alloc(scratch, c, &nd, &w, msg, msglen) != HS_SUCCESS;
        r.w = w;
    }
    if (!s && !write_error) {
        ro.snapshot_observer = record_snapshot;
        if (opt->progress) opt->progress(opt->progress_ctx, &r.progress);
        /* without the series nothing is sampled: no observer, no right-hand side per sample */
        hs_run(m, &ro, dt, c->series ? record_sample : NULL, &r, y, &res);
        /* a run the signal stopped; one that reached its end before the signal was seen is
         * complete, and kept */
        r.interrupted = opt->interrupt && *opt->interrupt && res.regime == HS_REGIME_FAILED;
        if (r.write_failed) {
            write_error = 1;
            hs_error(msg, msglen, HS_EINVAL, "%s: cannot write the scratch file (disk full?)", scratch);
        } else if (hs_run_writer_finish(w, &res, y, hs_model_layout(m).size, msg, msglen)) {
            write_error = 1;
        } else {
            *has_data = 1;
        }
    }
    outcome(c, &res, &r, nd.time_scale, info);
    hs_run_writer_free(w);
    free(y);
    free(r.ein);
    hs_model_free(m);
    return write_error ? HS_EINVAL : HS_SUCCESS;
}

int hsi_batch_commit(hs_output *o, const hs_case *c, const hs_batch_run_info *info, const char *scratch, int has_data,
                     char *msg, size_t msglen)
{
    char key[HS_KEY_LEN];
    hs_case_key(c, key);
    /* a run that could not start (bad parameters) is recorded with its attributes only */
    return hs_output_run_commit(o, info->name, key, has_data ? scratch : NULL, info->status, info->regime,
                                info->end_event, info->end_time, info->message, msg, msglen);
}

int hsi_batch_tally(hs_batch_summary *sum, const hs_batch_run_info *info)
{
    sum->runs[sum->n++] = *info;
    if (info->status == HS_RUN_COMPLETED)
        sum->completed++;
    else if (info->status == HS_RUN_FAILED)
        sum->failed++;
    else if (info->status == HS_RUN_SKIPPED)
        sum->skipped++;
    else if (info->status == HS_RUN_REUSED)
        sum->reused++;
    else {
        sum->interrupted++;
        sum->partial = 1;
        return 1;
    }
    return 0;
}

int hsi_batch_select(const hs_study *st, const hs_batch_options *opt, hsi_selection *sel, char *msg, size_t msglen)
{
    memset(sel, 0, sizeof *sel);
    for (size_t j = 0; j < opt->n_only; j++) {
        if (hs_study_find(st, opt->only[j])) continue;
        hsi_suggest sg = hsi_suggest_begin(opt->only[j], 3);
        for (size_t i = 0; i < st->n; i++) hsi_suggest_offer(&sg, st->cases[i].name);
        const char *best = sg.best;
        if (best)
            return hs_error(msg, msglen, HS_EINVAL, "--only %s: no such run in %s (did you mean %s?)", opt->only[j],
                            st->path, best);
        return hs_error(msg, msglen, HS_EINVAL, "--only %s: no such run in %s", opt->only[j], st->path);
    }
    if (opt->shard_count < 0 ||
        (opt->shard_count > 0 && (opt->shard_index < 0 || opt->shard_index >= opt->shard_count)))
        return hs_error(msg, msglen, HS_EINVAL, "--shard %d/%d: want 0 <= i < n", opt->shard_index, opt->shard_count);
    const size_t cap = st->n ? st->n : 1;
    sel->table = calloc(cap, sizeof *sel->table);
    sel->runs = calloc(cap, sizeof *sel->runs);
    sel->names = calloc(cap, sizeof *sel->names);
    if (!sel->table || !sel->runs || !sel->names) {
        hsi_batch_selection_free(sel);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < st->n; i++) {
        int take = opt->n_only == 0;
        for (size_t j = 0; j < opt->n_only && !take; j++) take = strcmp(opt->only[j], st->cases[i].name) == 0;
        if (!take) continue;
        const size_t k = sel->n_table++;
        sel->table[k] = &st->cases[i];
        sel->names[k] = st->cases[i].name;
        if (opt->shard_count == 0 || (int)(k % (size_t)opt->shard_count) == opt->shard_index)
            sel->runs[sel->n++] = &st->cases[i];
    }
    if (opt->shard_count > 0) snprintf(sel->shard, sizeof sel->shard, "%d/%d", opt->shard_index, opt->shard_count);
    return HS_SUCCESS;
}

void hsi_batch_selection_free(hsi_selection *sel)
{
    free(sel->table);
    free(sel->runs);
    free(sel->names);
    memset(sel, 0, sizeof *sel);
}

int hsi_batch_close(const hs_batch_options *opt, hs_output *o, const char *partial, int held, hs_batch_summary *sum,
                    int status, char *msg, size_t msglen)
{
    char m2[512];
    if (o && hs_output_close(o, m2, sizeof m2) && !status) status = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
    if (status && o) sum->partial = 1;
    if (!status && !sum->partial && !held) status = hsi_partial_finish(opt->output, partial, msg, msglen);
    if (sum->partial) sum->kept = hsi_partial_exists(opt->output);
    return status;
}

int hsi_batch_check_output(const char *out, char *msg, size_t msglen)
{
    const size_t n = strlen(out);
    const char *base = strrchr(out, '/');
    base = base ? base + 1 : out;
    if (n == 0 || base[0] == '\0' || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return hs_error(msg, msglen, HS_EINVAL,
                        "the output \"%s\" names no file (a results file's name, e.g. "
                        "study.h5)",
                        out);
    return HS_SUCCESS;
}

void hsi_batch_write_hint(char *msg, size_t msglen)
{
    /* no system error behind it: the file's structure refused the write (damaged where the
     * read-only checks of a resume do not look); a new file of its sound runs is the way on */
    if (strstr(msg, "(HDF5 error)") == NULL) return;
    const size_t n = strlen(msg);
    snprintf(msg + n, msglen - n,
             "; `hydroshell salvage` copies its completed runs into a new file, which --resume "
             "continues");
}

int hs_batch_run(const hs_study *st, const hs_batch_options *opt, hs_batch_summary *sum, char *msg, size_t msglen)
{
    return hsi_batch_run_held(st, opt, 0, NULL, sum, msg, msglen);
}

int hsi_batch_run_held(const hs_study *st, const hs_batch_options *opt, int held, const hsi_batch_ctx *ctx,
                       hs_batch_summary *sum, char *msg, size_t msglen)
{
    memset(sum, 0, sizeof *sum);
    hsi_selection sel;
    if (hsi_batch_check_output(opt->output, msg, msglen) || hsi_batch_select(st, opt, &sel, msg, msglen))
        return HS_EINVAL;
    /* the lock first: a process that cannot take it must not touch a file, not even a scratch */
    hsi_lock *lock = NULL;
    if (!held && hsi_lock_take(opt->output, &lock, msg, msglen)) {
        hsi_batch_selection_free(&sel);
        return HS_EINVAL;
    }
    if (!held) hsi_lock_clean(opt->output);
    char *partial = hsi_family_path(opt->output, HSI_SUFFIX_PARTIAL),
         *scratch = hsi_own_path(opt->output, HSI_SUFFIX_SCRATCH);
    sum->runs = calloc(sel.n ? sel.n : 1, sizeof *sum->runs);
    if (partial == NULL || scratch == NULL || sum->runs == NULL) {
        free(partial), free(scratch);
        free(sum->runs), sum->runs = NULL;
        hsi_batch_selection_free(&sel);
        hsi_lock_release(lock);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    hs_output *o = NULL;
    hsi_pool *own_pool = NULL;
    int s = hsi_batch_pool(opt, ctx, &own_pool, msg, msglen);
    hsi_pool *pool = own_pool ? own_pool : ctx ? ctx->pool : NULL;
    if (!s) s = hsi_batch_open(st, opt, ctx, &sel, partial, &o, sum->notice, sizeof sum->notice, msg, msglen);
    for (size_t i = 0; !s && i < sel.n; i++) {
        if (opt->interrupt && *opt->interrupt) {
            sum->partial = 1;
            break;
        }
        const hs_case *c = sel.runs[i];
        hs_batch_run_info info;
        const int done = hsi_batch_done_before(o, opt, pool, c, &info, sum->notice, sizeof sum->notice, msg, msglen);
        if (done < 0) {
            s = HS_EINVAL;
            break;
        }
        if (done) {
            hsi_batch_tally(sum, &info);
            continue;
        }
        int has_data;
        s = hs_output_run_begin(o, c->name, msg, msglen);
        if (!s) s = hsi_batch_compute(c, scratch, opt, i, sel.n, &info, &has_data, msg, msglen);
        if (!s) s = hsi_batch_commit(o, c, &info, scratch, has_data, msg, msglen);
        if (s) {
            hsi_batch_write_hint(msg, msglen);
            break;
        }
        if (opt->progress) {
            const hs_progress p = {.index = i, .count = sel.n, .name = c->name, .time = info.end_time, .done = &info};
            opt->progress(opt->progress_ctx, &p);
        }
        if (hsi_batch_tally(sum, &info)) break;
    }
    s = hsi_batch_close(opt, o, partial, held, sum, s, msg, msglen);
    hsi_pool_free(own_pool);
    unlink(scratch); /* this process's own */
    free(partial);
    free(scratch);
    hsi_batch_selection_free(&sel);
    hsi_lock_release(lock);
    return s;
}

void hs_batch_summary_free(hs_batch_summary *sum)
{
    if (sum == NULL) return;
    free(sum->runs);
    sum->runs = NULL;
    sum->n = 0;
}
