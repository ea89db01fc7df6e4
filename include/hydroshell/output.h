/* Results files (HDF5, layout in docs/output.md): one file per batch, one group per run.
 *
 * Crash safety: a run is computed into a scratch file (hs_run_writer), streamed in chunks, and
 * copied into the results file only when it ends, followed by a flush. The results file is
 * therefore modified only in two short windows per run (marking it "running", committing it),
 * and a batch killed at any other moment leaves it consistent, every completed run readable.
 * A file changes only as OUT.partial, made whole before it is given that name, and replaces OUT
 * when the work on it has ended (docs/output.md, "Crash safety"). Every dataset is checked on
 * reading (Fletcher32 on chunked data, the 1.8 format's metadata checksums on the rest, digests
 * of their own on the strings), and a reader verifies a run before it trusts it.
 */
#ifndef HYDROSHELL_OUTPUT_H
#define HYDROSHELL_OUTPUT_H

#include <stddef.h>

#include "hydroshell/run.h"
#include "hydroshell/study.h"
#include "hydroshell/validity.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A run's status in a results file (its `status` attribute) and in a batch's summary. A run
 * that ended in any event is completed (its regime says how); failed means the solver failed
 * or the run could not start; skipped: completed by an earlier batch (--resume, summary only);
 * reused: the same case's run (equal keys, hs_case_key) taken from under another name or from
 * another file instead of computed (summary only; the run's own status says completed). */
#define HS_RUN_STATUS_LIST(X)            \
    X(HS_RUN_PENDING, "pending")         \
    X(HS_RUN_RUNNING, "running")         \
    X(HS_RUN_COMPLETED, "completed")     \
    X(HS_RUN_FAILED, "failed")           \
    X(HS_RUN_INTERRUPTED, "interrupted") \
    X(HS_RUN_SKIPPED, "skipped")         \
    X(HS_RUN_REUSED, "reused")
HS_NAMES_DECLARE(hs_run_status, hs_run_status, HS_RUN_STATUS_LIST, HS_RUN_STATUS_COUNT)

/* Silences HDF5's own error printing (process-wide); hydroshell reports errors itself. */
void hs_output_quiet(void);
/* For a program: hs_output_quiet, and HDF5's exit handler off, because HDF5 1.10 crashes in it
 * when a file's close failed (a full disk). The program then closes the library itself with
 * hs_output_library_close, and only when no write failed. */
void hs_output_library_init(void);
void hs_output_library_close(void);

typedef struct hs_output hs_output;

/* Creates a results file at path (which must not exist) with the provenance attributes, the
 * config text under /config and the batch's run table (the names of its n runs, in order,
 * under /run_table). shard is "i/n" for a shard of a batch (a root attribute), else NULL. */
int hs_output_create(const char *path, const hs_study *study, const char *const *names, size_t n, const char *shard,
                     hs_output **out, char *msg, size_t msglen);
/* Opens an existing results file for appending; HS_EINVAL if it is not a hydroshell file, or
 * its /config differs from study's text, or its run table or shard from names and shard. */
int hs_output_open(const char *path, const hs_study *study, const char *const *names, size_t n, const char *shard,
                   hs_output **out, char *msg, size_t msglen);
/* Flushes and closes (NULL allowed). */
int hs_output_close(hs_output *o, char *msg, size_t msglen);

/* The status of /runs/<name>; HS_EINVAL if the run is not in the file or its status unreadable. */
int hs_output_run_status(hs_output *o, const char *name, hs_run_status *status);
/* Creates /runs/<name> with status "pending" unless it exists (fixing the order of runs). */
int hs_output_run_declare(hs_output *o, const char *name, char *msg, size_t msglen);
/* Rewrites /run_table as the runs the file holds, in order (after a resume that added some). */
int hs_output_update_table(hs_output *o, char *msg, size_t msglen);
/* Empties /runs/<name> and marks it "running"; flushed. */
int hs_output_run_begin(hs_output *o, const char *name, char *msg, size_t msglen);

/* The series a run records, one row each, in the order of the file (docs/output.md): a
 * member of hs_sample and the dataset /runs/<name>/series/<member> with its units. The scalars
 * first: X(member, units); holding_force (downward) is written for the imposed speed only. */
#define HS_SERIES_SCALARS(X)   \
    X(time, "s")               \
    X(time_nd, "1")            \
    X(contact_half_width, "m") \
    X(wetting_speed, "m/s")    \
    X(contact_pressure, "Pa")  \
    X(jet_thickness, "m")      \
    X(centre_pressure, "Pa")   \
    X(centre_position, "m")    \
    X(lowest_position, "m")    \
    X(lowest_x, "m")           \
    X(force, "N/m")            \
    X(holding_force, "N/m")
/* Then the vectors, the elastic shell's only: X(member, units, the scale of its second
 * dimension): a value per probe (probe_angle), per mode a_0..a_N (mode_a) or b_1..b_N (mode_b). */
#define HS_SERIES_VECTORS(X)               \
    X(strain_inner, "1", "probe_angle")    \
    X(strain_outer, "1", "probe_angle")    \
    X(strain_membrane, "1", "probe_angle") \
    X(modal_a, "m", "mode_a")              \
    X(modal_b, "m", "mode_b")

/* What a run records at one sample time (SI): one member per series. */
typedef struct hs_sample {
#define HS_SAMPLE_SCALAR(member, units) double member;
#define HS_SAMPLE_VECTOR(member, units, scale) const double *member;
    HS_SERIES_SCALARS(HS_SAMPLE_SCALAR)
    HS_SERIES_VECTORS(HS_SAMPLE_VECTOR)
#undef HS_SAMPLE_SCALAR
#undef HS_SAMPLE_VECTOR
} hs_sample;

typedef struct hs_run_writer hs_run_writer;

/* A writer for one run of case c into the scratch file at path (replaced if it exists). The
 * modal and strain series exist for the elastic structure only. */
int hs_run_writer_alloc(const char *path, const hs_case *c, const hs_nondim *nd, hs_run_writer **out, char *msg,
                        size_t msglen);
/* Appends one sample (dropped if its time does not follow the previous one's). */
int hs_run_writer_sample(hs_run_writer *w, const hs_sample *s);
/* Appends one snapshot: n points x (m), f (m), u (m/s), p (Pa) at time t (s). */
int hs_run_writer_snapshot(hs_run_writer *w, double t, int n, const double *x, const double *f, const double *u,
                           const double *p);
/* Records how the run ended (events, solver settings and statistics, the final state) and
 * closes the scratch file. */
int hs_run_writer_finish(hs_run_writer *w, const hs_run_result *res, const double *y, size_t ny, char *msg,
                         size_t msglen);
/* Frees the writer (NULL allowed); the scratch file stays, for hs_output_run_commit. */
void hs_run_writer_free(hs_run_writer *w);

/* Copies the finished run in the scratch file at `scratch` into /runs/<name>, attaches the
 * dimension scales, sets the run's attributes (its key, hs_case_key, with the numerics version,
 * unless key is NULL) and flushes. scratch may be NULL (a run that failed before it started:
 * attributes only). */
int hs_output_run_commit(hs_output *o, const char *name, const char *key, const char *scratch, hs_run_status status,
                         hs_regime regime, hs_event_kind end_event, double end_time, const char *message, char *msg,
                         size_t msglen);

/* ---- reading a results file (hydroshell info, merge) ---- */

typedef struct hs_results hs_results;

/* What a results file records of one run. */
typedef struct hs_results_run {
    char name[HS_NAME_MAX];
    hs_run_status status;    /* HS_RUN_STATUS_COUNT: none recorded */
    hs_regime regime;        /* HS_REGIME_COUNT: none recorded (a pending or running run) */
    hs_event_kind end_event; /* HS_EVENT_COUNT: none recorded */
    double end_time;         /* [s]; NaN: none recorded */
    char message[256];
    char key[HS_KEY_LEN];              /* the run's key (hs_case_key) as committed; "": none recorded (a
                             pending run, a file written before keys) */
    int n_probes;                      /* 0: no strain series (rigid, pending) */
    double probe_angle[HS_PROBES_MAX]; /* [degree] */
    double peak_inner[HS_PROBES_MAX];  /* the inner strain of largest magnitude at each probe [1] */
    /* From its parameters and solver groups (written when the run is stored): "" and NaN (modes
     * -1) where absent, as for a pending run. */
    char material[32], flow[32], structure[32], integrator[32];
    double thickness, radius, depth, velocity; /* [m], [m/s] */
    long modes;
    /* A completed run's validity measures (validity.h) from its peaks and end event; NaN (and
     * at_validity_limit -1) for other runs and for what a file written before them lacks. */
    hs_validity validity;
} hs_results_run;

/* Opens a results file read-only: its provenance, /config, /run_table and the list of /runs.
 * HS_EINVAL with a message if it is no HDF5 file, not a hydroshell one or too damaged to list. */
int hs_results_open(const char *path, hs_results **out, char *msg, size_t msglen);
void hs_results_close(hs_results *r);
/* The runs in /runs (in the order they were declared). */
size_t hs_results_count(const hs_results *r);
/* Run i (< hs_results_count) with the peak inner strain at each probe. */
int hs_results_run_read(const hs_results *r, size_t i, hs_results_run *run, char *msg, size_t msglen);
/* Reads every attribute and every byte of run i (so that HDF5 checks each checksum), checks the
 * digest of its strings and, for a completed run, that it holds what one always holds.
 * HS_EINVAL with "path: run NAME is damaged: what" if anything fails. */
int hs_results_run_verify(const hs_results *r, size_t i, char *msg, size_t msglen);

/* Combines results files into out: the shards of one batch (hydroshell run --shard i/n) into
 * the file one batch would have written (the same groups, data and order), or any hydroshell
 * results files, written from one config or from several. The runs are reconciled by name and
 * key (hs_case_key): out holds the union of the inputs' runs, in the order of the first input's
 * run table, then each later input's names that no earlier one has. A name held by several
 * inputs is taken once: from the first input where it is completed, else from the first that
 * committed it (failed, interrupted, skipped), else from the first; pending and unfinished
 * copies lose to a completed one. Refused, naming the run and both files: two copies of a name
 * with different keys, and two completed copies of which one carries no key (a file written
 * before keys). Runs in no input are left "pending". out's /config (and its includes) is the
 * first input's. Also refused: an output that is one of the inputs and a run to be taken that
 * does not verify (hs_results_run_verify). out must not exist unless force; it is written under
 * a new name and renamed over out when whole, so a failed merge leaves out and every input as
 * they were. */
int hs_output_merge(const char *out, const char *const *inputs, size_t n, int force, char *msg, size_t msglen);

/* What hs_output_salvage did with each run of the damaged file. */
typedef struct hs_salvage_run {
    char name[HS_NAME_MAX];
    int copied;    /* completed and verified: copied */
    char why[256]; /* not copied: "not completed", or what is damaged */
} hs_salvage_run;
typedef struct hs_salvage_report {
    hs_salvage_run *runs; /* in the file's order */
    size_t n, copied, damaged;
    char note[512]; /* "" or what the new file lacks (a config that could not be read) */
} hs_salvage_report;

/* Copies every readable completed run of the results file `in` (verified as above) into a new
 * file `out`, with in's config and run table, and declares the others pending, so that
 * `hydroshell run CONFIG -o out --resume` computes them. Needs only that HDF5 can open `in`;
 * the runs are found by its listing or, when that is damaged, by its run table. out must not
 * exist unless force; it is written under a new name and renamed when whole. */
int hs_output_salvage(const char *in, const char *out, int force, hs_salvage_report *rep, char *msg, size_t msglen);
void hs_salvage_report_free(hs_salvage_report *rep);

#ifdef __cplusplus
}
#endif

#endif
