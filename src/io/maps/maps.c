/* Maps as batches (maps.h): every evaluation the algorithms of map_search.h ask for becomes a
 * run named after its place in the map, every round of them one batch appended to the results
 * file (with --resume's semantics, so runs an interrupted attempt completed are not run again),
 * and the answers are read back from the file: on rank 0 under MPI, handed to every rank, so
 * that every rank takes the same decisions and the next round is the same batch everywhere.
 * Every round is a batch held in OUT.partial (batch_impl.h, hsi_batch_run_held): the study
 * (study_run.c) holds the lock from its runs to its last map's group. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch/batch_impl.h"
#include "hydroshell/error.h"
#include "hydroshell/maps.h"
#include "maps_impl.h"
#include "store/store.h"

#ifdef HS_HAVE_MPI
#include <mpi.h>
#endif

/* An evaluation callback's status for a batch that was interrupted (SIGINT, SIGTERM). */
#define MAP_INTERRUPTED 100

typedef struct driver {
    const hs_study *st;
    const hs_map_spec *m;
    const hs_batch_options *opt;
    const char *partial; /* OUT.partial, where the study's batches and maps go */
    const hsi_batch_ctx *ctx;
    int use_mpi, rank;
    hs_batch_summary *sum;
    char *msg;
    size_t msglen;
    hsi_map_record *rec; /* every point so far, in evaluation order */
    size_t n_rec, cap_rec;
    long *line_rec; /* threshold: the record of (line, step), -1 none */
    unsigned *ends; /* threshold: per line, bit e set when end e ended in a wetting reversal */
} driver;

void hsi_maps_share(int use_mpi, void *buf, size_t bytes)
{
#ifdef HS_HAVE_MPI
    if (use_mpi && bytes > 0) MPI_Bcast(buf, (int)bytes, MPI_BYTE, 0, MPI_COMM_WORLD);
#else
    (void)use_mpi, (void)buf, (void)bytes;
#endif
}

static void share(const driver *dv, void *buf, size_t bytes) { hsi_maps_share(dv->use_mpi, buf, bytes); }

int hsi_maps_rank(int use_mpi)
{
    int rank = 0;
#ifdef HS_HAVE_MPI
    if (use_mpi) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
#else
    (void)use_mpi;
#endif
    return rank;
}

/* Appends a batch's summary to the whole call's. */
static int tally(hs_batch_summary *sum, const hs_batch_summary *add)
{
    if (add->n == 0) return HS_SUCCESS;
    hs_batch_run_info *v = realloc(sum->runs, (sum->n + add->n) * sizeof *v);
    if (v == NULL) return HS_ENOMEM;
    sum->runs = v;
    memcpy(sum->runs + sum->n, add->runs, add->n * sizeof *v);
    sum->n += add->n;
    sum->completed += add->completed, sum->failed += add->failed;
    sum->interrupted += add->interrupted, sum->skipped += add->skipped, sum->reused += add->reused;
    /* what the rounds' resumes noticed (damaged runs of a --reuse file) */
    hsi_batch_note(sum->notice, sizeof sum->notice, add->notice);
    return HS_SUCCESS;
}

/* The most runs map m can take: its cap, else a threshold's bisection (both ends, then one
 * run a halving down to the tolerance, per line); 0 for an adaptive map without a cap. */
static size_t run_bound(const hs_map_spec *m)
{
    if (m->max_runs > 0) return (size_t)m->max_runs;
    if (m->kind != HS_MAP_THRESHOLD || !(m->tolerance > 0.0)) return 0;
    const double halvings = ceil(log2(fmax(1.0, fabs(m->axes[0].to - m->axes[0].from) / m->tolerance)));
    return hs_map_lines(m) * (size_t)(2.0 + halvings);
}

/* A round's progress as the map's: its runs counted on from the map's earlier rounds. */
typedef struct round_progress {
    const driver *dv;
    size_t before;
} round_progress;

static void map_progress(void *ctx, const hs_progress *p)
{
    const round_progress *rp = ctx;
    hs_progress q = *p;
    q.index += rp->before, q.count += rp->before;
    q.map = rp->dv->m->name;
    q.bound = run_bound(rp->dv->m);
    rp->dv->opt->progress(rp->dv->opt->progress_ctx, &q);
}

/* The round's n cases as one batch appended to the file, then their outcomes (every rank). */
static int round_run(driver *dv, hs_case *cases, size_t n, hsi_map_outcome *out)
{
    /* the study's identity whole (its text and included files): the round's batch resumes
     * the study's own file */
    hs_study batch = *dv->st;
    batch.n = n, batch.cases = cases, batch.n_maps = 0, batch.maps = NULL;
    hs_batch_options bo = *dv->opt;
    bo.force = 0, bo.resume = 1, bo.only = NULL, bo.n_only = 0, bo.shard_index = bo.shard_count = 0;
    round_progress rp = {dv, dv->n_rec};
    if (bo.progress) bo.progress = map_progress, bo.progress_ctx = &rp;
    hs_batch_summary rs;
    int s = dv->use_mpi ? hsi_batch_run_mpi_held(&batch, &bo, 1, dv->ctx, &rs, dv->msg, dv->msglen)
                        : hsi_batch_run_held(&batch, &bo, 1, dv->ctx, &rs, dv->msg, dv->msglen);
    if (tally(dv->sum, &rs) && !s) s = hs_error(dv->msg, dv->msglen, HS_ENOMEM, "out of memory");
    /* rank 0 says whether the batch ended and what its runs gave */
    int state[2] = {s, rs.partial};
    hs_batch_summary_free(&rs);
    if (!state[0] && !state[1] && dv->rank == 0) {
        const char **names = calloc(n + 1, sizeof *names);
        if (names == NULL) state[0] = hs_error(dv->msg, dv->msglen, HS_ENOMEM, "out of memory");
        for (size_t i = 0; names && i < n; i++) names[i] = cases[i].name;
        if (names) state[0] = hsi_map_read_outcomes(dv->partial, n, names, out, dv->msg, dv->msglen);
        free(names);
    }
    share(dv, state, sizeof state);
    if (state[0]) {
        if (dv->rank != 0 && !s) hs_error(dv->msg, dv->msglen, HS_EINVAL, "the map failed (rank 0 reports why)");
        return state[0];
    }
    if (state[1]) {
        dv->sum->partial = 1;
        return MAP_INTERRUPTED;
    }
    share(dv, out, n * sizeof *out);
    return HS_SUCCESS;
}

static int add_record(driver *dv, const hsi_map_record *r)
{
    if (dv->n_rec == dv->cap_rec) {
        const size_t cap = dv->cap_rec ? 2 * dv->cap_rec : 64;
        hsi_map_record *v = realloc(dv->rec, cap * sizeof *v);
        if (v == NULL) return HS_ENOMEM;
        dv->rec = v, dv->cap_rec = cap;
    }
    dv->rec[dv->n_rec++] = *r;
    return HS_SUCCESS;
}

/* The values of the over axes at `line` (the first axis slowest) into x. */
static void over_values(const hs_map_spec *m, size_t line, double *x)
{
    size_t rest = line;
    for (int i = m->n_over - 1; i >= 0; i--) {
        x[i] = hs_map_axis_value(&m->over[i], (int)(rest % (size_t)m->over[i].n));
        rest /= (size_t)m->over[i].n;
    }
}

static int is_reversal(hs_regime g) { return g == HS_REGIME_REFLECTION || g == HS_REGIME_NO_ENTRY; }

/* A threshold's side: in its regimes (1) or not (0); a failed run or one stopped by the end
 * time tells neither (-1). */
static int side_of(const hs_map_spec *m, hs_regime g)
{
    if (g == HS_REGIME_FAILED || g == HS_REGIME_TIME_LIMIT) return -1;
    return (m->regimes >> g & 1u) != 0;
}

/* A map's class: the regime itself, or (with `regimes`) in them (1) or not (0); a failed run
 * is a class of its own either way. */
static int class_of(const hs_map_spec *m, hs_regime g)
{
    if (m->regimes == 0) return (int)g;
    if (g == HS_REGIME_FAILED) return 2;
    return (m->regimes >> g & 1u) != 0;
}

/* The cases of a round and their outcomes. */
typedef struct round_buf {
    hs_case *cases;
    hsi_map_outcome *out;
} round_buf;

static int round_alloc(driver *dv, round_buf *b, size_t n)
{
    b->cases = calloc(n + 1, sizeof *b->cases);
    b->out = calloc(n + 1, sizeof *b->out);
    if (b->cases && b->out) return HS_SUCCESS;
    free(b->cases), free(b->out);
    return hs_error(dv->msg, dv->msglen, HS_ENOMEM, "out of memory");
}

static void round_free(round_buf *b) { free(b->cases), free(b->out); }

static int eval_threshold(void *ctx, size_t n, const hs_search_point *p, hs_search_outcome *res)
{
    driver *dv = ctx;
    const hs_map_spec *m = dv->m;
    round_buf b;
    if (round_alloc(dv, &b, n)) return HS_ENOMEM;
    for (size_t i = 0; i < n; i++) {
        char name[HS_NAME_MAX];
        hs_map_threshold_name(m, p[i].line, p[i].step, name, sizeof name);
        const double x = hs_map_axis_at(&m->axes[0], p[i].u);
        hs_map_case(m, &x, p[i].line, name, &b.cases[i]);
    }
    int s = round_run(dv, b.cases, n, b.out);
    for (size_t i = 0; !s && i < n; i++) {
        hsi_map_record r = {.level = p[i].step, .line = (long)p[i].line, .out = b.out[i]};
        snprintf(r.run, sizeof r.run, "%s", b.cases[i].name);
        r.x[0] = hs_map_axis_at(&m->axes[0], p[i].u);
        over_values(m, p[i].line, r.x + 1);
        dv->line_rec[p[i].line * HS_SEARCH_STEPS_MAX + (size_t)p[i].step] = (long)dv->n_rec;
        s = add_record(dv, &r);
        if (p[i].step <= 1 && is_reversal(b.out[i].regime)) dv->ends[p[i].line] |= 1u << p[i].step;
    }
    /* The wetting margin is the secant's indicator where one end of the line reverses the
     * wetting and the other does not (reflection against bottom contact): it falls to 0 on
     * the way to a reversal and is 0 past it, so it is given on the other side only. */
    for (size_t i = 0; !s && i < n; i++) {
        const unsigned e = dv->ends[p[i].line];
        res[i].side = side_of(m, b.out[i].regime);
        res[i].indicator = (e == 1u || e == 2u) && !is_reversal(b.out[i].regime) ? b.out[i].margin : (double)NAN;
    }
    round_free(&b);
    return s;
}

/* The over point (line) of lattice indices: the slice axes' indices, the first slowest. */
static size_t line_of(const hs_map_spec *m, const int *idx)
{
    size_t line = 0;
    for (int i = 0; i < m->n_over; i++) line = line * (size_t)m->over[i].n + (size_t)idx[m->n_axes + i];
    return line;
}

static int eval_map(void *ctx, size_t n, hs_map_point *p)
{
    driver *dv = ctx;
    const hs_map_spec *m = dv->m;
    round_buf b;
    if (round_alloc(dv, &b, n)) return HS_ENOMEM;
    for (size_t i = 0; i < n; i++) {
        char name[HS_NAME_MAX];
        hs_map_point_name(m, p[i].idx, name, sizeof name);
        double x[HS_MAP_AXES_MAX];
        for (int j = 0; j < m->n_axes; j++) x[j] = hs_map_coordinate(m, j, p[i].idx[j]);
        hs_map_case(m, x, line_of(m, p[i].idx), name, &b.cases[i]);
    }
    int s = round_run(dv, b.cases, n, b.out);
    for (size_t i = 0; !s && i < n; i++) {
        hsi_map_record r = {.level = p[i].level, .line = -1, .out = b.out[i]};
        snprintf(r.run, sizeof r.run, "%s", b.cases[i].name);
        for (int j = 0; j < m->n_axes + m->n_over; j++) r.x[j] = hs_map_coordinate(m, j, p[i].idx[j]);
        s = add_record(dv, &r);
        p[i].cls = class_of(m, b.out[i].regime);
    }
    round_free(&b);
    return s;
}

/* After an edit of the map: its earlier points that it took under new names go, those it no
 * longer has stay unless --force (store.h, hsi_output_prune_map). */
static int prune(driver *dv)
{
    const char **names = calloc(dv->n_rec + 1, sizeof *names);
    if (names == NULL) return hs_error(dv->msg, dv->msglen, HS_ENOMEM, "out of memory");
    for (size_t i = 0; i < dv->n_rec; i++) names[i] = dv->rec[i].run;
    size_t renamed, kept, dropped;
    const int s = hsi_output_prune_map(dv->partial, dv->m->name, names, dv->n_rec, dv->opt->force, &renamed, &kept,
                                       &dropped, dv->msg, dv->msglen);
    free(names);
    char text[512];
    if (!s && kept) {
        snprintf(text, sizeof text,
                 "map %s: %zu earlier point%s that the edited map does not use kept in the file (--resume --force "
                 "drops them)",
                 dv->m->name, kept, kept == 1 ? "" : "s");
        hsi_batch_note(dv->sum->notice, sizeof dv->sum->notice, text);
    }
    if (!s && dropped) {
        snprintf(text, sizeof text, "map %s: %zu earlier point%s that the edited map does not use dropped (--force)",
                 dv->m->name, dropped, dropped == 1 ? "" : "s");
        hsi_batch_note(dv->sum->notice, sizeof dv->sum->notice, text);
    }
    (void)renamed; /* the same runs under the map's new names: nothing is lost */
    return s;
}

/* Rank 0 writes the map's group (and drops what an edit of it left); every rank learns how
 * that went. */
static int write_report(driver *dv, const hsi_map_report *rep)
{
    int s = dv->rank == 0 ? hsi_map_write(dv->partial, rep, dv->msg, dv->msglen) : HS_SUCCESS;
    if (!s && dv->rank == 0) s = prune(dv);
    share(dv, &s, sizeof s);
    if (s && dv->rank != 0) hs_error(dv->msg, dv->msglen, HS_EINVAL, "the map failed (rank 0 reports why)");
    return s;
}

static int run_threshold(driver *dv)
{
    const hs_map_spec *m = dv->m;
    const size_t lines = hs_map_lines(m);
    hs_search_line *res = calloc(lines, sizeof *res);
    hsi_map_line *rl = calloc(lines, sizeof *rl);
    dv->line_rec = malloc(lines * HS_SEARCH_STEPS_MAX * sizeof *dv->line_rec);
    dv->ends = calloc(lines, sizeof *dv->ends);
    int s = !res || !rl || !dv->line_rec || !dv->ends ? hs_error(dv->msg, dv->msglen, HS_ENOMEM, "out of memory") : 0;
    for (size_t i = 0; !s && i < lines * HS_SEARCH_STEPS_MAX; i++) dv->line_rec[i] = -1;
    /* the cap shared out over the lines, as hs_map_spec_check judged it */
    const hs_search_options o = {.method = m->method,
                                 .tolerance = m->tolerance / fabs(m->axes[0].to - m->axes[0].from),
                                 .max_steps = hs_map_threshold_steps(m)};
    if (!s) s = hs_threshold_search(lines, &o, eval_threshold, dv, res, dv->msg, dv->msglen);
    int capped = 0;
    for (size_t l = 0; !s && l < lines; l++) {
        rl[l].line = res[l];
        rl[l].lo_rec = dv->line_rec[l * HS_SEARCH_STEPS_MAX + (size_t)res[l].lo_step];
        rl[l].hi_rec = dv->line_rec[l * HS_SEARCH_STEPS_MAX + (size_t)res[l].hi_step];
        capped |= res[l].status == HS_SEARCH_CAPPED;
    }
    if (!s) {
        const hsi_map_report rep = {
            .m = m, .rec = dv->rec, .n_rec = dv->n_rec, .lines = rl, .status = capped ? "capped" : "complete"};
        s = write_report(dv, &rep);
    }
    free(res), free(rl);
    return s == MAP_INTERRUPTED ? HS_SUCCESS : s;
}

static int run_adaptive(driver *dv)
{
    hs_map_grid g;
    hs_map_grid_of(dv->m, &g);
    hs_map_result res;
    int s = hs_adaptive_map(&g, eval_map, dv, &res, dv->msg, dv->msglen);
    if (!s) {
        const hsi_map_report rep = {.m = dv->m,
                                    .rec = dv->rec,
                                    .n_rec = dv->n_rec,
                                    .result = &res,
                                    .status = res.capped ? "capped" : "complete",
                                    .next_level_runs = (long)res.next_evals};
        s = write_report(dv, &rep);
    }
    hs_map_result_free(&res);
    return s == MAP_INTERRUPTED ? HS_SUCCESS : s;
}

int hsi_map_run(const hs_study *st, const hs_map_spec *m, const hs_batch_options *opt, const char *partial, int use_mpi,
                const hsi_batch_ctx *ctx, hs_batch_summary *sum, char *msg, size_t msglen)
{
    driver dv = {.st = st,
                 .m = m,
                 .opt = opt,
                 .partial = partial,
                 .ctx = ctx,
                 .use_mpi = use_mpi,
                 .rank = hsi_maps_rank(use_mpi),
                 .sum = sum,
                 .msg = msg,
                 .msglen = msglen};
    const int s = m->kind == HS_MAP_THRESHOLD ? run_threshold(&dv) : run_adaptive(&dv);
    free(dv.rec), free(dv.line_rec), free(dv.ends);
    return s;
}
