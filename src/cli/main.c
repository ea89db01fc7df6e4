/* hydroshell: the command line (run, check, info, materials). Exit codes in usage(). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "git_commit.h"
#include "hydroshell/error.h"
#include "hydroshell/io.h"

enum { EXIT_OK = 0, EXIT_ERROR = 1, EXIT_USAGE = 2, EXIT_RUNS_FAILED = 3, EXIT_INTERRUPTED = 130 };

/* The one piece of process-wide state: a signal handler can only reach a global. */
static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

/* Each command's own usage: `hydroshell CMD --help`, and the part of `hydroshell --help`. */
static const struct command_help {
    const char *name, *usage, *text;
} commands[] = {
    {"run", "run FILE [-o OUT] [--only NAME]... [--shard I/N] [--resume] [--force] [--reuse FILE]... [--quiet]",
     "compute the runs of config FILE into the HDF5 file OUT (default: the config's\n"
     "output.file, else FILE's name with .h5 in the current directory).\n"
     "OUT is written as OUT.partial and renamed over OUT when the batch ends; while it\n"
     "runs, OUT.lock keeps a second hydroshell off OUT (it refuses, changing nothing).\n"
     "--only NAME  run only NAME, a run or a map (repeatable)\n"
     "--shard I/N  run only the runs I, I+N, I+2N, ... (0 <= I < N) of the\n"
     "             selection, for job arrays; combine with `merge`\n"
     "--resume     continue OUT.partial (or OUT), skipping the completed runs that\n"
     "             verify and whose inputs are unchanged (the run's key); damaged\n"
     "             ones are computed again (the damaged file is kept as *.damaged).\n"
     "             After an edit of the config, every run whose key the study still\n"
     "             has is kept (renamed if its name changed) and only the others are\n"
     "             computed; refused, changing nothing, if OUT holds completed runs\n"
     "             the study no longer has (named), or its config cannot be read\n"
     "--force      start over: OUT.partial is replaced at once, OUT only when the\n"
     "             new batch has ended. With --resume: drop the runs the study no\n"
     "             longer has\n"
     "--reuse FILE take the completed runs of the results file FILE whose key is a\n"
     "             run's of this study instead of computing them, each verified first\n"
     "             (a damaged one is computed, and said so); repeatable\n"
     "--quiet      no progress on stderr\n"
     "Under mpirun (mpirun -n K hydroshell run ...) the runs are spread over the\n"
     "K processes; the file is the same as a serial run's. The config's maps\n"
     "(thresholds, adaptive maps) run after its runs, level by level. SIGINT or\n"
     "SIGTERM stops the current run within one step (exit 130; continue with --resume)."},
    {"check", "check FILE",
     "validate FILE and print the expanded run table (material, h0, h', V, modes,\n"
     "structure, flow, integrator and its tolerance or step) and the maps;\n"
     "computes nothing. A bare number for a key with a unit (thickness = 5) is\n"
     "read in SI (5 m): check and run warn of it, naming its file, line and key"},
    {"merge", "merge OUT FILE... [--force]",
     "combine results files into OUT (a new file, renamed over OUT when whole;\n"
     "never one of the inputs): the shards of one batch give the file one batch\n"
     "writes. OUT holds every input's runs, in the first input's order, then the\n"
     "others' new names, and the first input's config. A run in several inputs is\n"
     "taken once (a completed copy first) when its keys agree; a run whose copies\n"
     "differ (other settings: another key) stops the merge, naming it and both\n"
     "files. Every run taken is verified first: a damaged one stops the merge"},
    {"info", "info OUT [--format table|csv|json]",
     "table of the runs in results file OUT: status, regime, end event, flow, h0, h',\n"
     "V, peak inner strain at each probe (completed runs only; \"-\" for the others);\n"
     "every run verified (exit 1 if one is damaged); the thresholds and maps.\n"
     "--format csv   one row a run, with a header: name, status, regime, end_event,\n"
     "               end_time_ms, flow, material, thickness_mm, radius_mm, depth_mm,\n"
     "               velocity (m/s), modes, integrator, key, then peak_inner_<A>deg\n"
     "               (microstrain) for each probe angle A; empty where none\n"
     "--format json  the same as a JSON array of objects (null where none)\n"
     "The maps are printed with the table only (docs/output.md, \"hydroshell info\")"},
    {"salvage", "salvage DAMAGED OUT [--force]",
     "copy every readable completed run of a damaged results file into the new\n"
     "file OUT, the others declared pending: `run FILE -o OUT --resume` then\n"
     "computes them"},
    {"materials", "materials", "the material presets"},
};

/* A command's text, each line indented by `indent`. */
static void print_text(FILE *f, const char *indent, const char *text)
{
    for (const char *p = text; *p;) {
        const char *nl = strchr(p, '\n');
        const int n = nl ? (int)(nl - p) : (int)strlen(p);
        fprintf(f, "%s%.*s\n", indent, n, p);
        p += n + (nl != NULL);
    }
}

static void command_usage(FILE *f, const struct command_help *c)
{
    fprintf(f, "Usage: hydroshell %s\n", c->usage);
    print_text(f, "  ", c->text);
}

static void usage(FILE *f)
{
    fprintf(f, "Usage: hydroshell COMMAND [OPTIONS]\n"
               "Water impact of an elastic cylindrical shell on a thin layer (Korobkin's model)\n"
               "or on deep water (Wagner's).\n"
               "\n"
               "Commands (hydroshell COMMAND --help for one):\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        const struct command_help *c = &commands[i];
        fprintf(f, "  %s\n", c->usage);
        print_text(f, "        ", c->text);
    }
    fprintf(f, "  --help        this text;  --version  the version\n"
               "\n"
               "Exit status: 0 success; 1 error (bad config, unwritable output, a file in use or\n"
               "damaged, ...); 2 bad usage; 3 some runs failed (recorded in OUT); 130 interrupted\n"
               "by SIGINT/SIGTERM (resume with --resume).\n"
               "Documentation: docs/config.md, docs/output.md, docs/parallel.md.\n");
}

static int die_usage(const char *fmt, const char *arg)
{
    fprintf(stderr, "hydroshell: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\nTry 'hydroshell --help'.\n");
    return EXIT_USAGE;
}

static int cmd_materials(void)
{
    printf("%-10s %14s %8s %12s\n", "material", "E [GPa]", "nu", "rho [kg/m3]");
    for (size_t i = 0; i < hs_material_count(); i++) {
        const hs_material *m = hs_material_get(i);
        printf("%-10s %14.4g %8.3g %12.6g\n", m->name, m->youngs_modulus / 1e9, m->poisson_ratio, m->density);
    }
    return EXIT_OK;
}

/* The integrator column of `check`: the settings a run will use (resolved). */
static void describe_solver(const hs_case *c, char *integ, size_t ilen, char *tol, size_t tlen)
{
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    if (hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, NULL, 0)) {
        snprintf(integ, ilen, "?");
        snprintf(tol, tlen, "?");
        return;
    }
    hs_run_options_resolve(&ro, &nd, &c->model);
    if (ro.integrator == HS_INTEGRATOR_RK4) {
        snprintf(integ, ilen, "%s", hs_integrator_name(ro.integrator));
        if (!isnan(c->time_step))
            snprintf(tol, tlen, "step %.4g s", c->time_step);
        else if (c->run.rk4_step > 0)
            snprintf(tol, tlen, "step %.4g h'/V", c->run.rk4_step);
        else
            snprintf(tol, tlen, "step automatic (%.4g h'/V)", ro.rk4_step);
    } else if (ro.integrator == HS_INTEGRATOR_EXPONENTIAL) {
        snprintf(integ, ilen, "exp/%s", hs_expo_scheme_name(ro.expo_scheme));
        if (ro.rk4_step > 0)
            snprintf(tol, tlen, "step %.4g h'/V", ro.rk4_step);
        else
            snprintf(tol, tlen, "rtol %.3g", ro.rtol);
    } else {
        snprintf(integ, ilen, "%s/%s", hs_method_name(ro.method), hs_linear_solver_name(ro.linear_solver));
        snprintf(tol, tlen, "rtol %.3g", ro.rtol);
    }
}

/* What the config reader accepted but a user may not have meant (hs_study.warnings). */
static void print_warnings(const hs_study *st)
{
    for (const char *p = st->warnings; p && *p;) {
        const char *nl = strchr(p, '\n');
        const int n = nl ? (int)(nl - p) : (int)strlen(p);
        fprintf(stderr, "hydroshell: warning: %.*s\n", n, p);
        p += n + (nl != NULL);
    }
}

static int cmd_check(const char *path)
{
    hs_study *st;
    char msg[1024];
    if (hs_study_load(path, &st, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return EXIT_ERROR;
    }
    print_warnings(st);
    printf("%s: %zu run%s\n", path, st->n, st->n == 1 ? "" : "s");
    printf("%-20s %-9s %8s %8s %8s %6s %-7s %-10s %-17s %s\n", "run", "material", "h0[mm]", "h'[mm]", "V[m/s]", "modes",
           "struct", "flow", "integrator", "tolerance/step");
    for (size_t i = 0; i < st->n; i++) {
        const hs_case *c = &st->cases[i];
        char integ[48], tol[64];
        describe_solver(c, integ, sizeof integ, tol, sizeof tol);
        printf("%-20s %-9s %8.4g %8.4g %8.4g %6d %-7s %-10s %-17s %s\n", c->name, c->material,
               c->params.thickness * 1e3, c->params.depth * 1e3, c->params.velocity, c->params.modes,
               hs_structure_name(c->model.structure), hs_flow_model_name(c->model.flow), integ, tol);
    }
    /* what a run will not record: snapshot times after its end time (the others, before it,
     * are refused by the reader) */
    size_t noted = 0;
    for (size_t i = 0; i < st->n && noted < 20; i++) {
        const hs_case *c = &st->cases[i];
        hs_nondim nd;
        hs_run_options ro;
        double dt, snaps[HS_SNAPSHOTS_MAX];
        if (hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, NULL, 0)) continue;
        for (int k = 0; k < c->n_snapshots; k++)
            if (snaps[k] > ro.t_end) {
                printf("note: run '%s': snapshot at %g ms is after its end time %g ms, and not taken\n", c->name,
                       c->snapshot_times[k] * 1e3, ro.t_end * nd.time_scale * 1e3);
                if (++noted == 20) printf("note: (further notes left out)\n");
                break;
            }
    }
    hs_cli_check_maps(st);
    hs_study_free(st);
    return EXIT_OK;
}

typedef struct progress_state {
    int tty, quiet;
    double start, last;
    size_t done;
} progress_state;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* "3/12", or for a map "map m: 14 of at most 40" (its runs so far, across rounds and levels). */
static void counter(const hs_progress *p, char *out, size_t len)
{
    if (p->map == NULL)
        snprintf(out, len, "%zu/%zu", p->index + 1, p->count);
    else if (p->bound > 0)
        snprintf(out, len, "map %s: %zu of at most %zu", p->map, p->index + 1, p->bound);
    else
        snprintf(out, len, "map %s: %zu", p->map, p->index + 1);
}

static void progress(void *ctx, const hs_progress *p)
{
    progress_state *ps = ctx;
    if (ps->quiet) return;
    const double t = now();
    if (p->done) {
        ps->done++;
        const hs_batch_run_info *d = p->done;
        if (ps->tty) fprintf(stderr, "\r\033[K");
        char where[128];
        counter(p, where, sizeof where);
        fprintf(stderr, "[%s] %s: %s, %s at %.4g ms (%.2f s)\n", where, d->name, hs_run_status_name(d->status),
                hs_regime_name(d->regime), d->end_time * 1e3, d->wall_seconds);
        return;
    }
    if (!ps->tty || t - ps->last < 0.2) return;
    ps->last = t;
    const double elapsed = t - ps->start;
    char eta[48] = "", where[128];
    if (ps->done > 0) {
        /* a map's rounds are not known ahead: its bound, where it has one, bounds the time */
        const size_t to = p->map ? p->bound : p->count;
        const double left = elapsed / (double)ps->done * (double)(to > p->index ? to - p->index : 0);
        if (!p->map || p->bound > 0) snprintf(eta, sizeof eta, ", ETA %s%.0f s", p->map ? "at most " : "", left);
    }
    counter(p, where, sizeof where);
    fprintf(stderr, "\r\033[K[%s] %s  t = %.4f ms%s", where, p->name, p->time * 1e3, eta);
}

static void default_output(const hs_study *st, char *out, size_t len)
{
    if (st->output_file) {
        snprintf(out, len, "%s", st->output_file);
        return;
    }
    const char *base = strrchr(st->path, '/');
    base = base ? base + 1 : st->path;
    snprintf(out, len, "%s", base);
    char *dot = strrchr(out, '.');
    if (dot && dot != out) *dot = '\0';
    strncat(out, ".h5", len - strlen(out) - 1);
}

/* The arguments of `run`. */
typedef struct run_args {
    const char *file, *out;
    int force, resume, quiet, shard_i, shard_n;
    const char **only; /* argc entries */
    size_t n_only;
    const char **reuse; /* argc entries */
    size_t n_reuse;
} run_args;

/* A decimal integer in [0, INT_MAX] spanning [s, end); -1 if not. */
static long long decimal(const char *s, const char *end)
{
    if (s == end || end - s > 10) return -1;
    long long v = 0;
    for (const char *p = s; p < end; p++) {
        if (*p < '0' || *p > '9') return -1;
        v = 10 * v + (*p - '0');
    }
    return v <= 2147483647LL ? v : -1;
}

/* "I/N" with 0 <= I < N, both decimal ints: sscanf's %d would wrap 4294967297 to 1. */
static int parse_shard(const char *text, int *i, int *n)
{
    const char *slash = strchr(text, '/');
    if (slash == NULL) return -1;
    const long long a = decimal(text, slash), b = decimal(slash + 1, slash + strlen(slash));
    if (a < 0 || b < 1 || a >= b) return -1;
    *i = (int)a, *n = (int)b;
    return 0;
}

/* Parses the arguments after `run`; EXIT_OK or EXIT_USAGE (after a message). */
static int parse_run_args(int argc, char **argv, run_args *a)
{
    for (int i = 0; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0) {
            if (i + 1 >= argc) return die_usage("%s needs a file name", arg);
            a->out = argv[++i];
        } else if (strcmp(arg, "--only") == 0) {
            if (i + 1 >= argc) return die_usage("%s needs a run name", arg);
            a->only[a->n_only++] = argv[++i];
        } else if (strcmp(arg, "--shard") == 0) {
            if (i + 1 >= argc || parse_shard(argv[i + 1], &a->shard_i, &a->shard_n))
                return die_usage("--shard needs I/N with 0 <= I < N < 2^31, in decimal (got '%s')",
                                 i + 1 < argc ? argv[i + 1] : "");
            i++;
        } else if (strcmp(arg, "--reuse") == 0) {
            if (i + 1 >= argc) return die_usage("%s needs a results file", arg);
            a->reuse[a->n_reuse++] = argv[++i];
        } else if (strcmp(arg, "--resume") == 0) {
            a->resume = 1;
        } else if (strcmp(arg, "--force") == 0) {
            a->force = 1;
        } else if (strcmp(arg, "--quiet") == 0 || strcmp(arg, "-q") == 0) {
            a->quiet = 1;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            return die_usage("run: unknown option '%s'", arg);
        } else if (a->file) {
            return die_usage("run: one config file only (extra '%s')", arg);
        } else {
            a->file = arg;
        }
    }
    if (a->file == NULL) return die_usage("%s", "run: no config file given");
    return EXIT_OK;
}

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* The summary table on stdout, and the exit status. */
static int report(const hs_batch_summary *sum, const char *out, int status, const char *msg)
{
    if (status && sum->n == 0) {
        /* refused before any run (an existing output, a missing folder, another process on it):
         * a table of nothing would read as a batch that ran */
        if (sum->notice[0]) fprintf(stderr, "hydroshell: note: %s\n", sum->notice);
        fprintf(stderr, "hydroshell: %s\n", msg[0] ? msg : hs_strerror(status));
        return EXIT_ERROR;
    }
    printf("%-20s %-12s %-15s %-16s %12s %9s\n", "run", "status", "regime", "end event", "end [ms]", "wall [s]");
    for (size_t i = 0; i < sum->n; i++) {
        const hs_batch_run_info *r = &sum->runs[i];
        const char *st = hs_run_status_name(r->status);
        if (r->status == HS_RUN_SKIPPED) {
            printf("%-20s %-12s (completed earlier)\n", r->name, st);
            continue;
        }
        if (r->status == HS_RUN_REUSED) {
            printf("%-20s %-12s (%s)\n", r->name, st, r->message);
            continue;
        }
        printf("%-20s %-12s %-15s %-16s %12.6g %9.3f\n", r->name, st, hs_regime_name(r->regime),
               hs_event_name(r->end_event), r->end_time * 1e3, r->wall_seconds);
        if (r->status == HS_RUN_FAILED) printf("    %s\n", r->message);
    }
    printf("%zu completed, %zu failed, %zu interrupted, %zu skipped, %zu reused -> %s%s\n", sum->completed, sum->failed,
           sum->interrupted, sum->skipped, sum->reused, out, sum->partial ? ".partial" : "");
    if (sum->skipped + sum->reused > 0)
        printf("%zu run%s reused, %zu computed\n", sum->skipped + sum->reused,
               sum->skipped + sum->reused == 1 ? "" : "s", sum->completed + sum->failed);
    if (sum->notice[0]) fprintf(stderr, "hydroshell: note: %s\n", sum->notice);
    if (status) {
        /* a path that set no message must not leave "hydroshell: " and nothing */
        fprintf(stderr, "hydroshell: %s\n", msg[0] ? msg : hs_strerror(status));
        return EXIT_ERROR;
    }
    if (sum->partial) {
        fprintf(stderr, "hydroshell: interrupted; results so far in %s.partial (continue with --resume)%s%s%s\n", out,
                sum->kept ? "; " : "", sum->kept ? out : "",
                sum->kept ? ", the earlier results, is kept until then" : "");
        return EXIT_INTERRUPTED;
    }
    return sum->failed ? EXIT_RUNS_FAILED : EXIT_OK;
}

static int cmd_run(int argc, char **argv, int rank, int size)
{
    run_args a = {.quiet = rank != 0,
                  .only = calloc((size_t)argc + 1, sizeof(const char *)),
                  .reuse = calloc((size_t)argc + 1, sizeof(const char *))};
    if (a.only == NULL || a.reuse == NULL) {
        free(a.only), free(a.reuse);
        fprintf(stderr, "hydroshell: out of memory\n");
        return EXIT_ERROR;
    }
    int rc = parse_run_args(argc, argv, &a);
    hs_study *st = NULL;
    char msg[1024] = "";
    if (rc == EXIT_OK && hs_study_load(a.file, &st, msg, sizeof msg)) {
        if (rank == 0) fprintf(stderr, "hydroshell: %s\n", msg);
        rc = EXIT_ERROR;
    }
    if (rc != EXIT_OK) {
        free(a.only), free(a.reuse);
        return rc;
    }
    if (rank == 0) print_warnings(st);
    char outbuf[4096];
    if (a.out == NULL) {
        default_output(st, outbuf, sizeof outbuf);
        a.out = outbuf;
    }
    catch_signals();
    progress_state ps = {.tty = isatty(STDERR_FILENO), .quiet = a.quiet, .start = now()};
    const hs_batch_options bo = {.output = a.out,
                                 .force = a.force,
                                 .resume = a.resume,
                                 .only = a.only,
                                 .n_only = a.n_only,
                                 .reuse = a.reuse,
                                 .n_reuse = a.n_reuse,
                                 .shard_index = a.shard_i,
                                 .shard_count = a.shard_n,
                                 .progress = progress,
                                 .progress_ctx = &ps,
                                 .interrupt = &interrupted};
    hs_batch_summary sum;
    /* the runs, then the maps (docs/config.md, "Maps") */
    msg[0] = '\0';
    const int s = hs_study_run(st, &bo, size > 1, &sum, msg, sizeof msg);
    if (rank == 0) {
        if (ps.tty && !a.quiet) fprintf(stderr, "\r\033[K");
        rc = report(&sum, a.out, s, msg);
        if (!s && !sum.partial && st->n_maps && hs_cli_maps(a.out)) rc = EXIT_ERROR;
    } else {
        /* the other ranks computed; rank 0 reports (every rank exits as rank 0 does) */
        rc = s ? EXIT_ERROR : sum.partial ? EXIT_INTERRUPTED : EXIT_OK;
    }
    hs_batch_summary_free(&sum);
    hs_study_free(st);
    free(a.only), free(a.reuse);
    return rc;
}

static int cmd_merge(int argc, char **argv)
{
    int force = 0;
    const char **in = calloc((size_t)argc + 1, sizeof *in);
    const char *out = NULL;
    size_t n = 0;
    if (in == NULL) return EXIT_ERROR;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--force") == 0)
            force = 1;
        else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            free(in);
            return die_usage("merge: unknown option '%s'", argv[i]);
        } else if (out == NULL)
            out = argv[i];
        else
            in[n++] = argv[i];
    }
    if (out == NULL || n == 0) {
        free(in);
        return die_usage("%s", "merge needs OUT and at least one results file");
    }
    char msg[1024];
    const int s = hs_output_merge(out, in, n, force, msg, sizeof msg);
    free(in);
    if (s) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return EXIT_ERROR;
    }
    printf("merged %zu file%s into %s\n", n, n == 1 ? "" : "s", out);
    return EXIT_OK;
}

static int cmd_salvage(int argc, char **argv)
{
    int force = 0;
    const char *in = NULL, *out = NULL;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--force") == 0)
            force = 1;
        else if (argv[i][0] == '-' && argv[i][1] != '\0')
            return die_usage("salvage: unknown option '%s'", argv[i]);
        else if (in == NULL)
            in = argv[i];
        else if (out == NULL)
            out = argv[i];
        else
            return die_usage("salvage: one damaged file and one new file only (extra '%s')", argv[i]);
    }
    if (out == NULL) return die_usage("%s", "salvage needs DAMAGED and OUT");
    char msg[1024];
    hs_salvage_report rep;
    if (hs_output_salvage(in, out, force, &rep, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return EXIT_ERROR;
    }
    for (size_t i = 0; i < rep.n; i++) {
        const hs_salvage_run *x = &rep.runs[i];
        printf("%-20s %s%s%s\n", x->name, x->copied ? "copied" : "not copied", x->copied ? "" : ": ", x->why);
    }
    printf("%zu of %zu runs copied into %s; the others are pending (hydroshell run CONFIG -o %s --resume "
           "computes them)\n",
           rep.copied, rep.n, out, out);
    if (rep.note[0]) fprintf(stderr, "hydroshell: note: %s\n", rep.note);
    hs_salvage_report_free(&rep);
    return EXIT_OK;
}

static int cmd_info(int argc, char **argv)
{
    const char *file = NULL, *format = "table";
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--format") == 0) {
            if (i + 1 >= argc) return die_usage("%s", "info: --format needs table, csv or json");
            format = argv[++i];
        } else if (strncmp(argv[i], "--format=", 9) == 0) {
            format = argv[i] + 9;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return die_usage("info: unknown option '%s'", argv[i]);
        } else if (file) {
            return die_usage("info takes one results file (extra '%s')", argv[i]);
        } else {
            file = argv[i];
        }
    }
    if (file == NULL) return die_usage("%s", "info takes one results file");
    hs_info_format f;
    if (strcmp(format, "table") == 0)
        f = HS_INFO_TABLE;
    else if (strcmp(format, "csv") == 0)
        f = HS_INFO_CSV;
    else if (strcmp(format, "json") == 0)
        f = HS_INFO_JSON;
    else
        return die_usage("info: --format is table, csv or json, not '%s'", format);
    return hs_cli_info(file, f) ? EXIT_ERROR : EXIT_OK;
}

static int dispatch(int argc, char **argv, int rank, int size);

int main(int argc, char **argv)
{
    /* a file-size limit (ulimit -f) then makes a write fail with EFBIG, reported as the write
     * error it is, instead of killing the process without a word (merge and salvage write too) */
    signal(SIGXFSZ, SIG_IGN);
    hs_output_library_init();
    int rank = 0, size = 1;
    const int mpi = hs_batch_mpi_launched();
    if (mpi && hs_batch_mpi_init(&argc, &argv, &rank, &size)) {
        fprintf(stderr, "hydroshell: started by an MPI launcher, but %s\n",
                "this build has no MPI support (or MPI_Init failed)");
        return EXIT_ERROR;
    }
    const int rc = dispatch(argc, argv, rank, size);
    /* after a write error HDF5's own shutdown can crash (output.h) */
    if (rc != EXIT_ERROR) hs_output_library_close();
    if (mpi) hs_batch_mpi_finalize();
    return rc;
}

static int dispatch(int argc, char **argv, int rank, int size)
{
    /* under mpirun only `run` uses the other ranks; everything else is rank 0's */
    if (rank != 0 && !(argc > 1 && strcmp(argv[1], "run") == 0)) return EXIT_OK;
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        return EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("hydroshell %s (%s), MPI: %s\n", HS_VERSION, HS_GIT_COMMIT, hs_batch_mpi_supported() ? "yes" : "no");
        return EXIT_OK;
    }
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            for (size_t k = 0; k < sizeof commands / sizeof commands[0]; k++)
                if (strcmp(cmd, commands[k].name) == 0) {
                    command_usage(stdout, &commands[k]);
                    return EXIT_OK;
                }
            usage(stdout);
            return EXIT_OK;
        }
    if (strcmp(cmd, "run") == 0) return cmd_run(argc - 2, argv + 2, rank, size);
    if (strcmp(cmd, "merge") == 0) return cmd_merge(argc - 2, argv + 2);
    if (strcmp(cmd, "salvage") == 0) return cmd_salvage(argc - 2, argv + 2);
    if (strcmp(cmd, "check") == 0) {
        if (argc != 3) return die_usage("%s", "check takes one config file");
        return cmd_check(argv[2]);
    }
    if (strcmp(cmd, "info") == 0) return cmd_info(argc - 2, argv + 2);
    if (strcmp(cmd, "materials") == 0) {
        if (argc != 2) return die_usage("%s", "materials takes no argument");
        return cmd_materials();
    }
    return die_usage("unknown command '%s'", cmd);
}
