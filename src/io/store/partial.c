/* OUT.partial's life (partial.h): created whole under a name of its own, or resumed (checked
 * read-only first, so that a refusal changes nothing; rebuilt from its sound runs when some
 * are damaged), and renamed over OUT once the work on it has ended. */
#include "partial.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "family.h"
#include "h5util.h"
#include "hydroshell/error.h"
#include "output_impl.h"

/* A path the batch may create, rename over or replace: absent or a regular file. */
static int regular_or_absent(const char *path, char *msg, size_t msglen)
{
    struct stat sb;
    if (lstat(path, &sb) != 0 || S_ISREG(sb.st_mode)) return HS_SUCCESS;
    return hs_error(msg, msglen, HS_EINVAL,
                    "%s is not a regular file (%s): hydroshell writes results only to regular "
                    "files; nothing was changed",
                    path,
                    S_ISDIR(sb.st_mode)   ? "a folder"
                    : S_ISLNK(sb.st_mode) ? "a symbolic link"
                                          : "a device, FIFO or socket");
}

/* A new .partial: made complete (runs declared, flushed) under this process's own name, then
 * renamed over `partial`, so that no .partial is ever a file cut short in its creation. */
static int create_partial(const hsi_partial_req *q, hs_output **o, char *msg, size_t msglen)
{
    const char *partial = q->partial;
    char *fresh = hsi_own_path(partial, HSI_SUFFIX_NEW);
    if (fresh == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    /* a plain open first, for an error message the OS words (no directory, no permission) */
    const int fd = open(fresh, O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) {
        const int e = errno;
        free(fresh);
        return hs_error(msg, msglen, HS_EINVAL, "%s: cannot create: %s", partial, strerror(e));
    }
    close(fd);
    unlink(fresh);
    int s = hs_output_create(fresh, q->st, q->table, q->n_table, q->shard, o, msg, msglen);
    for (size_t i = 0; !s && i < q->n_declare; i++) s = hs_output_run_declare(*o, q->declare[i], msg, msglen);
    if (!s) s = hsi_output_rename(*o, partial, msg, msglen);
    if (s && *o) {
        char m2[256];
        hs_output_close(*o, m2, sizeof m2);
        *o = NULL;
        unlink(fresh);
    }
    free(fresh);
    return s;
}

/* A name for the damaged file a repair keeps: src.damaged, or src.damaged.N. */
static char *damaged_name(const char *src)
{
    char *p = hsi_family_path(src, HSI_SUFFIX_DAMAGED);
    for (int k = 1; p && hsi_partial_exists(p) && k < 1000; k++) {
        free(p);
        char suffix[32];
        snprintf(suffix, sizeof suffix, HSI_SUFFIX_DAMAGED ".%d", k);
        p = hsi_family_path(src, suffix);
    }
    return p;
}

/* 1 (why says where) when the file's /maps cannot be read whole: a map's group cut short by a
 * kill or a full disk while it was written. The groups are derived from the runs and written
 * again when the maps run, so a resume rebuilds the file from its runs without them rather
 * than write into a damaged structure. Files in the format before checksums hold no maps a
 * reader could trust less than their runs, and are left to the runs' rehearsal. */
static int maps_damaged(const hs_results *r, char *why, size_t len)
{
    if (hsi_h5_superblock_version(r->path) < 2 || H5Lexists(r->file, "maps", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(r->file, "maps", H5P_DEFAULT);
    char what[256] = "";
    const int bad = g < 0 || hsi_h5_verify(g, what, sizeof what) != 0;
    if (g >= 0) H5Gclose(g);
    if (bad) snprintf(why, len, "its /maps group cannot be read (%s; maps are written again when they run)", what);
    return bad;
}

/* The most a kill inside HDF5's flush can have cut off a file's end (pad_cut_tail). */
#define HSI_CUT_TAIL_MAX (64u * 1024u)

/* HDF5's flush can give back space at the file's end: it cuts the file to the new, shorter
 * end and only then writes the superblock that records that end (strace of a run's start: the
 * 1536 bytes a commit's flush left at the end go at the next flush). A kill between the two
 * leaves a file whose superblock records an end a little past the file's own, which HDF5
 * refuses to open. What the cut took was space given back, so the file padded with zeros to
 * its recorded end is the file as its last flush meant it; every run is then verified as in
 * any resume, and one that is not sound is computed again. A larger shortfall is not this
 * (a file cut by a copy or a full disk): left to salvage. Returns the size before the padding
 * (restore_tail undoes it), or -1 if nothing was padded. */
static long long pad_cut_tail(const char *src, unsigned long long *recorded)
{
    struct stat sb;
    *recorded = hsi_h5_recorded_eof(src);
    if (stat(src, &sb) != 0 || !S_ISREG(sb.st_mode) || *recorded <= (unsigned long long)sb.st_size ||
        *recorded - (unsigned long long)sb.st_size > HSI_CUT_TAIL_MAX)
        return -1;
    return truncate(src, (off_t)*recorded) == 0 ? (long long)sb.st_size : -1;
}

/* A refused resume changes nothing: the padding goes again (a cut that fails leaves a padded
 * file, which HDF5 reads; only its length differs). */
static void restore_tail(const char *src, long long size)
{
    if (size < 0) return;
    const int cut = truncate(src, (off_t)size);
    (void)cut;
}

/* --resume of src (OUT.partial, or a complete OUT): checked read-only first (the config's
 * identity, every completed run verified), so that a refusal changes nothing; then continued
 * in place if every run is sound, or rebuilt from its sound runs if not. */
static int resume_from(const hsi_partial_req *q, const char *src, hs_output **o, char *notice, size_t nlen, char *msg,
                       size_t msglen)
{
    const hs_study *st = q->st;
    const char *shard = q->shard, *partial = q->partial;
    hs_results *r = NULL;
    char why[1024];
    unsigned long long recorded = 0;
    const long long cut = pad_cut_tail(src, &recorded);
    if (hsi_results_open(src, 1, &r, why, sizeof why)) {
        restore_tail(src, cut);
        return hs_error(msg, msglen, HS_EINVAL,
                        "cannot resume: %s; nothing was changed (`hydroshell salvage %s NEW.h5` "
                        "copies what can still be read of it; or move it away, or start over with --force)",
                        why, src);
    }
    hsi_scan sc = {0};
    int s = hsi_results_scan(r, &sc, msg, msglen);
    const int id = s ? s : hsi_output_identity(r->file, src, st, q->table, q->n_table, shard, why, sizeof why);
    if (!s && id) {
        /* refused: a damaged identity says what can still be saved, another config does not */
        char good[512];
        hsi_scan_names(&sc, HSI_RUN_GOOD, good, sizeof good);
        if (id == HSI_DAMAGED && sc.good)
            s = hs_error(
                msg, msglen, HS_EINVAL,
                "cannot resume: %s. Its %zu completed run%s that can still be read (%s) "
                "can be copied with `hydroshell salvage %s NEW.h5` and resumed from there; nothing was changed",
                why, sc.good, sc.good == 1 ? "" : "s", good, src);
        else if (id == HSI_DAMAGED)
            s = hs_error(msg, msglen, HS_EINVAL,
                         "cannot resume: %s, and no completed run can be read from it; nothing "
                         "was changed",
                         why);
        else if (sc.good)
            /* not this config's file, or one whose root is damaged: which, the reader cannot
             * tell, so both ways out are named */
            s = hs_error(msg, msglen, HS_EINVAL,
                         "cannot resume: %s; nothing was changed (resume with the config it was "
                         "written from, write elsewhere with -o, or start over with --force, which keeps %s until the "
                         "new batch has ended; if it is damaged, `hydroshell salvage %s NEW.h5` copies its %zu "
                         "completed run%s that can still be read: %s)",
                         why, q->out, src, sc.good, sc.good == 1 ? "" : "s", good);
        else
            s = hs_error(msg, msglen, HS_EINVAL,
                         "cannot resume: %s; nothing was changed (resume with the config it was "
                         "written from, write elsewhere with -o, or start over with --force, which keeps %s until the "
                         "new batch has ended)",
                         why, q->out);
    }
    if (s) {
        hs_results_close(r);
        hsi_scan_free(&sc);
        restore_tail(src, cut);
        return s;
    }
    char padnote[512] = "";
    if (cut >= 0)
        snprintf(padnote, sizeof padnote,
                 "%s: cut short at its end (%lld of its %llu bytes: a kill inside HDF5's flush, which gives "
                 "space back before it records the new end); padded to its recorded length, every run verified",
                 src, cut, recorded);
    char mwhy[320] = "";
    if (sc.damaged || !r->listed || !r->table || maps_damaged(r, mwhy, sizeof mwhy)) {
        /* a new .partial from the sound runs; the damaged file is kept beside it */
        char rwhy[320];
        snprintf(rwhy, sizeof rwhy, "%s", r->why[0] ? r->why : mwhy[0] ? mwhy : "its list of runs is damaged");
        char *fresh = hsi_own_path(partial, HSI_SUFFIX_NEW), *keep = damaged_name(src);
        if (fresh == NULL || keep == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        if (!s) s = hsi_output_rebuild(r, &sc, fresh, st, q->table, q->n_table, shard, o, msg, msglen);
        hs_results_close(r);
        r = NULL;
        /* a second name for the damaged file first, then the new one renamed over the .partial:
         * a kill at any moment leaves a file to resume under the .partial's name or OUT's (a
         * file system without hard links: moved away, a short window without a .partial) */
        if (!s && link(src, keep) != 0 && rename(src, keep) != 0)
            s = hs_error(msg, msglen, HS_EINVAL, "cannot keep the damaged %s as %s: %s", src, keep, strerror(errno));
        if (!s) s = hsi_output_rename(*o, partial, msg, msglen);
        if (s && *o) {
            char m2[256];
            hs_output_close(*o, m2, sizeof m2);
            *o = NULL;
            unlink(fresh);
        }
        if (!s) {
            char bad[512];
            hsi_scan_names(&sc, HSI_RUN_DAMAGED, bad, sizeof bad);
            const hsi_scan_run *first = NULL;
            for (size_t i = 0; i < sc.n && !first; i++)
                if (sc.runs[i].state == HSI_RUN_DAMAGED) first = &sc.runs[i];
            if (first)
                snprintf(notice, nlen,
                         "%s: run%s %s damaged (%s: %s) and computed again; the damaged file is kept as %s", src,
                         sc.damaged == 1 ? "" : "s", bad, first->name, first->why, keep);
            else
                snprintf(notice, nlen, "%s: %s; rebuilt from its %zu sound runs, the damaged file kept as %s", src,
                         rwhy, sc.good, keep);
        }
        free(fresh);
        free(keep);
    } else {
        hs_results_close(r);
        r = NULL;
        if (strcmp(src, partial) != 0 && rename(src, partial))
            s = hs_error(msg, msglen, HS_EINVAL, "%s: cannot rename to %s: %s", src, partial, strerror(errno));
        if (!s) s = hs_output_open(partial, st, q->table, q->n_table, shard, o, msg, msglen);
    }
    hs_results_close(r);
    hsi_scan_free(&sc);
    if (!s && padnote[0]) {
        const size_t used = strlen(notice);
        snprintf(notice + used, nlen - used, "%s%s", used ? "; " : "", padnote);
    }
    return s;
}

int hsi_partial_open(const hsi_partial_req *q, hs_output **o, char *notice, size_t nlen, char *msg, size_t msglen)
{
    const char *out = q->out, *partial = q->partial;
    *o = NULL;
    int s = regular_or_absent(out, msg, msglen);
    if (!s) s = regular_or_absent(partial, msg, msglen);
    if (s) return s;
    const char *src = hsi_partial_exists(partial) ? partial : hsi_partial_exists(out) ? out : NULL;
    if (q->resume && src) return resume_from(q, src, o, notice, nlen, msg, msglen);
    if (src && !q->force)
        return hs_error(msg, msglen, HS_EINVAL,
                        "%s exists; use --resume to continue it, or --force to start over (an "
                        "existing %s is replaced only when the new batch has ended)",
                        src, out);
    return create_partial(q, o, msg, msglen);
}

int hsi_partial_finish(const char *out, const char *partial, char *msg, size_t msglen)
{
    /* the one moment an earlier complete output is replaced: by the whole new file, at once */
    if (rename(partial, out))
        return hs_error(msg, msglen, HS_EINVAL, "cannot rename %s to %s: %s", partial, out, strerror(errno));
    return HS_SUCCESS;
}

int hsi_partial_exists(const char *path)
{
    struct stat sb;
    return lstat(path, &sb) == 0;
}
