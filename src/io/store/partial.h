/* OUT.partial, the results file while work on it goes on (private): the one path by which a
 * batch, a study with maps and their resumes change a results file's family, with OUT's lock
 * held (family.h): open (create, resume, repair, replace), then the runs committed through
 * output.h, then hsi_partial_finish. */
#ifndef HYDROSHELL_PARTIAL_H
#define HYDROSHELL_PARTIAL_H

#include <stddef.h>

#include "hydroshell/output.h"
#include "hydroshell/study.h"

typedef struct hsi_partial_req {
    const hs_study *st;
    /* The study whose runs and maps OUT holds (NULL: st): a batch of only some of them (a
     * study's straight runs, a map's round) resumed with an edited config keeps the others. */
    const hs_study *whole;
    const char *out;            /* OUT */
    const char *partial;        /* OUT.partial */
    int force, resume;          /* as hs_batch_options */
    const char *const *table;   /* the run table */
    size_t n_table;             /* its names */
    const char *const *declare; /* the runs a new file declares (this process's shard of them) */
    size_t n_declare;
    const char *shard; /* "i/n", or NULL */
    /* 1: OUT.partial is this process's own, opened and verified earlier under the lock it still
     * holds (a map's rounds after the study's runs): continued as it is */
    int own;
} hsi_partial_req;

/* Opens OUT.partial for q: --resume continues OUT.partial, or a complete OUT (renamed to
 * OUT.partial), checked read-only first (the config's identity, every completed run verified,
 * /maps read whole) so that a refusal changes nothing, and rebuilt from its sound runs when
 * any part is damaged (the damaged file kept as <file>.damaged[.k], notice saying so). A file
 * written from another config is rebuilt as a new OUT.partial from the runs whose keys the
 * study has (renamed where their names changed) and the points of the study's maps, OUT left
 * as it is until the study ends; completed runs the study has neither by name nor by key are
 * refused, naming them, unless q->force (then left out);
 * otherwise a new OUT.partial, made whole under this process's own name and then renamed
 * (--force replaces an unfinished one; an existing OUT or OUT.partial without --force or
 * --resume is refused). OUT and OUT.partial must be regular files or absent. */
int hsi_partial_open(const hsi_partial_req *q, hs_output **o, char *notice, size_t nlen, char *msg, size_t msglen);

/* Renames partial over out: the one moment an earlier complete output is replaced. */
int hsi_partial_finish(const char *out, const char *partial, char *msg, size_t msglen);

/* 1 if path names anything (lstat). */
int hsi_partial_exists(const char *path);

#endif
