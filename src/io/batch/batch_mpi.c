/* A batch over MPI processes: rank 0 owns the results file and hands out runs one at a time
 * (dynamic load balancing: runs differ in cost by orders of magnitude), every rank (rank 0
 * included, between its messages) computes runs into its own scratch file, and rank 0 copies
 * each finished run into the results file, in the slot its declaration fixed, so the file is
 * the serial batch's file whatever order the runs finish in. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch_impl.h"
#include "hydroshell/error.h"
#include "store/family.h"
#include "store/pool.h"

int hs_batch_mpi_launched(void)
{
    /* Open MPI, MPICH/Hydra and PMIx launchers each set one of these in the processes they
     * start; a build without MPI must notice too, or every process would write the file */
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

int hs_batch_mpi_supported(void)
{
#ifdef HS_HAVE_MPI
    return 1;
#else
    return 0;
#endif
}

#ifndef HS_HAVE_MPI

int hs_batch_mpi_init(int *argc, char ***argv, int *rank, int *size)
{
    (void)argc, (void)argv;
    *rank = 0, *size = 1;
    return HS_EINVAL;
}

void hs_batch_mpi_finalize(void) {}

int hs_batch_run_mpi(const hs_study *st, const hs_batch_options *opt, hs_batch_summary *sum, char *msg, size_t msglen)
{
    return hsi_batch_run_mpi_held(st, opt, 0, NULL, sum, msg, msglen);
}

int hsi_batch_run_mpi_held(const hs_study *st, const hs_batch_options *opt, int held, const hsi_batch_ctx *ctx,
                           hs_batch_summary *sum, char *msg, size_t msglen)
{
    (void)st, (void)opt, (void)held, (void)ctx;
    memset(sum, 0, sizeof *sum);
    return hs_error(msg, msglen, HS_EINVAL, "this hydroshell was built without MPI");
}

#else

#include <mpi.h>
#include <stdio.h>

enum { TAG_DONE = 1, TAG_ASSIGN = 2 };

/* A finished run as a worker reports it (index -1: the first request, no run). */
typedef struct wire {
    int index, status, regime, event, has_data, write_error;
    long pid; /* the worker's: its scratch file is OUT.scratch.<rank>.<pid> */
    double end_time, wall;
    char message[256];
    char error[512];
} wire;

int hs_batch_mpi_init(int *argc, char ***argv, int *rank, int *size)
{
    if (MPI_Init(argc, argv) != MPI_SUCCESS) return HS_EINVAL;
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    return HS_SUCCESS;
}

void hs_batch_mpi_finalize(void) { MPI_Finalize(); }

/* A process's own scratch file: ranks on different hosts may share a pid, not a rank. */
static char *scratch_of(const char *out, int rank, long pid)
{
    char suffix[48];
    snprintf(suffix, sizeof suffix, HSI_SUFFIX_SCRATCH ".%d.%ld", rank, pid);
    return hsi_family_path(out, suffix);
}

static void wire_to_info(const wire *w, const hs_case *c, hs_batch_run_info *info)
{
    memset(info, 0, sizeof *info);
    snprintf(info->name, sizeof info->name, "%s", c->name);
    info->status = (hs_run_status)w->status;
    info->regime = (hs_regime)w->regime;
    info->end_event = (hs_event_kind)w->event;
    info->end_time = w->end_time;
    info->wall_seconds = w->wall;
    snprintf(info->message, sizeof info->message, "%s", w->message);
}

/* Rank 0's state: the queue of runs, the file, what has finished. */
typedef struct coordinator {
    const hs_batch_options *opt;
    const hsi_selection *sel;
    hs_output *o;
    size_t *todo, ntodo, next;
    hs_batch_run_info *info; /* per run of sel->runs */
    char *done;              /* per run: finished (or skipped) */
    int active;              /* workers not yet told to stop */
    int stop, fatal;
    char *msg;
    size_t msglen;
} coordinator;

static int may_assign(const coordinator *c)
{
    return !c->stop && !(c->opt->interrupt && *c->opt->interrupt) && c->next < c->ntodo;
}

static void record(coordinator *c, size_t k, const hs_batch_run_info *info)
{
    c->info[k] = *info;
    c->done[k] = 1;
    if (info->status == HS_RUN_INTERRUPTED) c->stop = 1;
    if (c->opt->progress) {
        const hs_progress p = {
            .index = k, .count = c->sel->n, .name = info->name, .time = info->end_time, .done = info};
        c->opt->progress(c->opt->progress_ctx, &p);
    }
}

/* Marks the next run running and returns its index, or -1 if none is to be given out. */
static int take(coordinator *c)
{
    if (!may_assign(c)) return -1;
    const size_t k = c->todo[c->next++];
    if (hs_output_run_begin(c->o, c->sel->runs[k]->name, c->msg, c->msglen)) {
        hsi_batch_write_hint(c->msg, c->msglen);
        c->stop = c->fatal = 1;
        return -1;
    }
    return (int)k;
}

/* One message from a worker: commit its run (if any) and give it the next one or stop it. */
static void service(coordinator *c, const wire *w, int src)
{
    if (w->index >= 0) {
        const size_t k = (size_t)w->index;
        hs_batch_run_info info;
        wire_to_info(w, c->sel->runs[k], &info);
        if (w->write_error) {
            if (!c->fatal) hs_error(c->msg, c->msglen, HS_EINVAL, "rank %d: %s", src, w->error);
            c->stop = c->fatal = 1;
        } else if (!c->fatal) {
            char *scratch = scratch_of(c->opt->output, src, w->pid);
            if (scratch == NULL ||
                hsi_batch_commit(c->o, c->sel->runs[k], &info, scratch, w->has_data, c->msg, c->msglen))
                c->stop = c->fatal = 1;
            else
                record(c, k, &info);
            free(scratch);
        }
    }
    const int next = take(c);
    MPI_Send(&next, 1, MPI_INT, src, TAG_ASSIGN, MPI_COMM_WORLD);
    if (next < 0) c->active--;
}

static void poll_workers(coordinator *c)
{
    for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_DONE, MPI_COMM_WORLD, &flag, &st);
        if (!flag) return;
        wire w;
        MPI_Recv(&w, (int)sizeof w, MPI_BYTE, st.MPI_SOURCE, TAG_DONE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        service(c, &w, st.MPI_SOURCE);
    }
}

/* While rank 0 computes, its progress callback is where it answers the workers. */
typedef struct relay {
    coordinator *c;
} relay;

static void relay_progress(void *ctx, const hs_progress *p)
{
    relay *r = ctx;
    poll_workers(r->c);
    if (r->c->opt->progress) r->c->opt->progress(r->c->opt->progress_ctx, p);
}

static int run_coordinator(const hs_study *st, const hs_batch_options *opt, const hsi_selection *sel, int held,
                           const hsi_batch_ctx *ctx, hs_batch_summary *sum, int size, char *msg, size_t msglen)
{
    char *partial = hsi_family_path(opt->output, HSI_SUFFIX_PARTIAL);
    coordinator c = {.opt = opt, .sel = sel, .active = size - 1, .msg = msg, .msglen = msglen};
    /* rank 0 holds the lock for the whole job, taken before any file is touched; the workers
     * create their scratch files only after the broadcast below */
    hsi_lock *lock = NULL;
    int s = hsi_batch_check_output(opt->output, msg, msglen);
    if (!s && !held) s = hsi_lock_take(opt->output, &lock, msg, msglen);
    hsi_pool *own_pool = NULL;
    if (!s) s = hsi_batch_pool(opt, ctx, &own_pool, msg, msglen);
    hsi_pool *pool = own_pool ? own_pool : ctx ? ctx->pool : NULL;
    if (!s) {
        if (!held) hsi_lock_clean(opt->output);
        s = partial ? hsi_batch_open(st, opt, ctx, sel, partial, &c.o, sum->notice, sizeof sum->notice, msg, msglen)
                    : hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    int ok = s == HS_SUCCESS;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD); /* the workers wait for it, whatever happened */
    if (!ok) {
        free(partial);
        hsi_pool_free(own_pool);
        hsi_lock_release(lock);
        return s;
    }
    c.todo = calloc(sel->n + 1, sizeof *c.todo);
    c.info = calloc(sel->n + 1, sizeof *c.info);
    c.done = calloc(sel->n + 1, 1);
    sum->runs = calloc(sel->n + 1, sizeof *sum->runs);
    if (!c.todo || !c.info || !c.done || !sum->runs) {
        s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        c.stop = c.fatal = 1;
    }
    for (size_t i = 0; !s && i < sel->n; i++) {
        const int done = hsi_batch_done_before(c.o, opt, pool, sel->runs[i], &c.info[i], sum->notice,
                                               sizeof sum->notice, msg, msglen);
        if (done < 0) {
            s = HS_EINVAL;
            c.stop = c.fatal = 1;
        } else if (done) {
            c.done[i] = 1;
        } else {
            c.todo[c.ntodo++] = i;
        }
    }
    char *scratch = scratch_of(opt->output, 0, (long)getpid());
    if (!scratch && !s) {
        s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        c.stop = c.fatal = 1;
    }
    relay r = {&c};
    hs_batch_options mine = *opt;
    mine.progress = relay_progress;
    mine.progress_ctx = &r;
    while (c.active > 0 || may_assign(&c)) {
        if (may_assign(&c)) {
            const int k = take(&c);
            if (k < 0) continue;
            hs_batch_run_info info;
            int has_data;
            if (hsi_batch_compute(sel->runs[k], scratch, &mine, (size_t)k, sel->n, &info, &has_data, msg, msglen) ||
                hsi_batch_commit(c.o, sel->runs[k], &info, scratch, has_data, msg, msglen)) {
                c.stop = c.fatal = 1;
                continue;
            }
            record(&c, (size_t)k, &info);
        } else {
            wire w;
            MPI_Status stt;
            MPI_Recv(&w, (int)sizeof w, MPI_BYTE, MPI_ANY_SOURCE, TAG_DONE, MPI_COMM_WORLD, &stt);
            service(&c, &w, stt.MPI_SOURCE);
        }
    }
    if (scratch) unlink(scratch);
    free(scratch);
    /* the summary in the order of the runs, whichever finished first */
    for (size_t i = 0; sum->runs && i < sel->n; i++) {
        if (!c.done[i])
            sum->partial = 1;
        else
            (void)hsi_batch_tally(sum, &c.info[i]);
    }
    if (opt->interrupt && *opt->interrupt) sum->partial = 1;
    s = hsi_batch_close(opt, c.o, partial, held, sum, c.fatal ? HS_EINVAL : s, msg, msglen);
    hsi_pool_free(own_pool);
    hsi_lock_release(lock);
    free(partial);
    free(c.todo);
    free(c.info);
    free(c.done);
    return s;
}

static int run_worker(const hs_study *st, const hs_batch_options *opt, const hsi_selection *sel, int rank)
{
    int ok = 0;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ok) return HS_EINVAL;
    (void)st;
    char *scratch = scratch_of(opt->output, rank, (long)getpid());
    hs_batch_options mine = *opt;
    mine.progress = NULL; /* progress comes from rank 0 */
    wire w;
    memset(&w, 0, sizeof w);
    w.index = -1;
    w.pid = (long)getpid();
    for (;;) {
        MPI_Send(&w, (int)sizeof w, MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
        int k;
        MPI_Recv(&k, 1, MPI_INT, 0, TAG_ASSIGN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (k < 0) break;
        memset(&w, 0, sizeof w);
        w.index = k;
        w.pid = (long)getpid();
        hs_batch_run_info info;
        if (scratch == NULL) {
            w.write_error = 1;
            snprintf(w.error, sizeof w.error, "out of memory");
        } else if (hsi_batch_compute(sel->runs[k], scratch, &mine, (size_t)k, sel->n, &info, &w.has_data, w.error,
                                     sizeof w.error)) {
            w.write_error = 1;
        } else {
            w.status = (int)info.status;
            w.regime = (int)info.regime;
            w.event = (int)info.end_event;
            w.end_time = info.end_time;
            w.wall = info.wall_seconds;
            snprintf(w.message, sizeof w.message, "%s", info.message);
        }
    }
    if (scratch) unlink(scratch);
    free(scratch);
    return HS_SUCCESS;
}

int hs_batch_run_mpi(const hs_study *st, const hs_batch_options *opt, hs_batch_summary *sum, char *msg, size_t msglen)
{
    return hsi_batch_run_mpi_held(st, opt, 0, NULL, sum, msg, msglen);
}

int hsi_batch_run_mpi_held(const hs_study *st, const hs_batch_options *opt, int held, const hsi_batch_ctx *ctx,
                           hs_batch_summary *sum, char *msg, size_t msglen)
{
    memset(sum, 0, sizeof *sum);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    hsi_selection sel;
    /* every rank read the same config, so every rank selects the same runs or fails alike */
    if (hsi_batch_select(st, opt, &sel, msg, msglen)) return HS_EINVAL;
    int s =
        rank == 0 ? run_coordinator(st, opt, &sel, held, ctx, sum, size, msg, msglen) : run_worker(st, opt, &sel, rank);
    hsi_batch_selection_free(&sel);
    int all[2] = {s, sum->partial};
    MPI_Bcast(all, 2, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank != 0 && all[0]) hs_error(msg, msglen, HS_EINVAL, "the batch failed (rank 0 reports why)");
    if (rank != 0) sum->partial = all[1]; /* so that every process exits with the same status */
    return all[0];
}

#endif
