/* A study: the runs a config file describes (docs/config.md), expanded from its `defaults`,
 * `runs` and `sweeps` into a flat, ordered table of cases with every setting resolved.
 *
 * Everything here is SI (times in s, lengths in m, angles in rad) except the names ending in
 * _nd and the run options in `run`, which are in the paper's units (h'/V for times, h' for
 * lengths). hs_case_setup turns a case into the nondimensional parameters and run options the
 * model and the integrators take.
 */
#ifndef HYDROSHELL_STUDY_H
#define HYDROSHELL_STUDY_H

#include <stddef.h>

#include "hydroshell/model.h"
#include "hydroshell/params.h"
#include "hydroshell/run.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HS_NAME_MAX 64
#define HS_PROBES_MAX 32
#define HS_SNAPSHOTS_MAX 64
/* The most runs one config may describe (runs and every sweep's product together). */
#define HS_RUNS_MAX 100000
/* The default of output.max_samples, the most samples a run may plan. */
#define HS_SAMPLES_MAX_DEFAULT 10000000L

typedef struct hs_case {
    char name[HS_NAME_MAX]; /* unique in the study; [A-Za-z0-9_.-] */
    char material[HS_NAME_MAX];
    hs_params params;
    hs_model_options model;
    /* The run's settings as hs_run takes them (nondimensional). The five below, given in SI,
     * replace their nondimensional counterpart where they are > 0 (hs_case_setup). */
    hs_run_options run;
    double time_step;       /* [s] RK4 step (run.rk4_step) */
    double end_time;        /* [s] (run.t_end) */
    double max_step;        /* [s] (run.max_step; 0: unlimited) */
    double contact_gap;     /* [m] (run.contact_gap, units of h') */
    double entry_depth;     /* [m] (run.entry_depth, units of h') */
    double sample_interval; /* [s] */
    /* The most samples the run may plan: (end time - start) / sample_interval + 2, the end
     * time being solver.end_time (the run may end earlier, at an event). */
    long max_samples;
    /* output.series: 1 writes the series, 0 not (the outcome and the peaks only); -1, not
     * given: on for a run, off for a map's point (hs_map_case) */
    int series;
    int n_probes;
    double probe_angles[HS_PROBES_MAX]; /* [rad] */
    int n_snapshots;
    double snapshot_times[HS_SNAPSHOTS_MAX]; /* [s], ascending */
    int snapshot_points;                     /* points over 0 <= x <= c in each snapshot */
    int compression;                         /* deflate level of the series (and snapshots), 0: none */
} hs_case;

typedef struct hs_study {
    char *path; /* the config file as given */
    char *text; /* its bytes, verbatim (NUL-terminated) */
    size_t text_len;
    /* Every file @include'd, in the order read (nested ones resolved against the folder of the
     * file that includes them): its path and its bytes. With the text above they are the
     * config's identity, which --resume compares (hs_study_digest). */
    size_t n_includes;
    char **include_paths, **include_texts;
    char *output_file; /* output.file of `defaults`, or NULL */
    size_t n;
    hs_case *cases; /* in expansion order: `runs` as written, then each sweep's product */
    size_t n_maps;
    struct hs_map_spec *maps; /* the `maps`, in order (maps.h): their runs are made as they go */
    /* What the reader accepted but may not be what was meant ("file:line: ...", one a line,
     * each setting once; NULL: none): a bare number for a key with a unit, read in SI. */
    char *warnings;
} hs_study;

/* Reads and validates path. On error *out is NULL and msg holds "file:line: message" (or
 * "file: message" where no line applies); nothing else happens. HS_EINVAL for a bad config,
 * HS_ENOMEM. */
int hs_study_load(const char *path, hs_study **out, char *msg, size_t msglen);
void hs_study_free(hs_study *s);

/* The config's identity: a digest of its text and of every included file's text, in order
 * ("fnv1a64:" and 16 hex digits, NUL-terminated, into out[32]). */
void hs_study_digest(const hs_study *s, char out[32]);
/* The same digest of a config's text and its included files' texts, as a results file stores
 * them. */
void hs_study_texts_digest(const char *text, size_t n_includes, char *const *include_texts, char out[32]);

/* The version of the numerics: part of every run's key, so that runs computed by code that
 * gives other results for the same inputs are never reused. The rule (docs/output.md,
 * "Resuming and reusing runs"): raised by one in the change that makes any run's datasets or
 * outcome attributes differ, bit for bit, for the same resolved case (a new formula, another
 * default that a case does not name, a changed event or regime rule, a new dataset); not raised
 * by changes that leave every run's results as they were (speed, messages, other groups); the
 * check is scripts/same_results.sh against the revision before the change. */
#define HS_NUMERICS_VERSION 1

/* "fnv1a64:" and 16 hex digits, NUL-terminated */
#define HS_KEY_LEN 32
/* A run's key: the digest of everything that determines its results (every member of the
 * resolved case but its name, and HS_NUMERICS_VERSION). Runs of equal keys give the same
 * results bit for bit, so a run of a results file whose key equals a case's is that case's run,
 * whatever the run was called or the config around it said. */
void hs_case_key(const hs_case *c, char out[HS_KEY_LEN]);

/* The case named `name`, or NULL. */
const hs_case *hs_study_find(const hs_study *s, const char *name);

/* The nondimensional parameters and run options of a case, each checked by its owner
 * (hs_params_check, hs_model_options_check, hs_run_options_check); sample_interval_nd receives
 * the sample interval and snapshots_nd (room for HS_SNAPSHOTS_MAX) the snapshot times in h'/V,
 * to which ro->snapshot_times points (so it must outlive ro's use). On failure HS_EINVAL with
 * the refused member in *field (error.h; may be NULL) and a message. */
int hs_case_setup(const hs_case *c, hs_nondim *nd, hs_run_options *ro, double *sample_interval_nd, double *snapshots_nd,
                  const char **field, char *msg, size_t msglen);

/* The default case: the paper's steel shell (hs_params_steel_default) with the solver
 * defaults of hs_run_options_default, probes at 0, 10, 20 and 30 deg. */
hs_case hs_case_default(void);

/* The closest known key to `key` ("section.name") by edit distance, or NULL if none is close. */
const char *hs_config_suggest(const char *key);

#ifdef __cplusplus
}
#endif

#endif
