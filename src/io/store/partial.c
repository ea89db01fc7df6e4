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
#include "hydroshell/map_spec.h"
#include "keys.h"
#include "output_impl.h"
#include "store.h"
#include "study_table.h"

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

/* 1 (why says where) when the file's /study table cannot be read whole (its strings' heap
 * references checked before they are read). The table is derived from the runs: the file is
 * rebuilt from them, which writes it again, rather than a damaged table be deleted in place. */
static int study_damaged(const hs_results *r, char *why, size_t len)
{
    if (H5Lexists(r->file, "study", H5P_DEFAULT) <= 0) return 0;
    /* the format before checksums: HDF5 could crash on its damage, reading or deleting it, and
     * the rehearsal covers the runs only */
    if (hsi_h5_superblock_version(r->path) < 2) {
        snprintf(why, len, "its /study table is in the format before checksums (derived from the runs: written again)");
        return 1;
    }
    hid_t g = H5Gopen2(r->file, "study", H5P_DEFAULT);
    size_t n = 0;
    char **names = g < 0 ? NULL : hsi_output_links(g, H5_INDEX_NAME, &n);
    char what[256] = "";
    int bad = names == NULL;
    for (size_t i = 0; !bad && i < n; i++) {
        hid_t d = H5Dopen2(g, names[i], H5P_DEFAULT);
        bad = d < 0 || !hsi_h5_strings_sound(d);
        if (bad) snprintf(what, sizeof what, "%s", names[i]);
        if (d >= 0) H5Dclose(d);
    }
    hsi_h5_free_names(names, n);
    if (!bad) bad = hsi_h5_verify(g, what, sizeof what) != 0;
    if (g >= 0) H5Gclose(g);
    if (bad)
        snprintf(why, len, "its /study table cannot be read (%s; the table is derived from the runs and written again)",
                 what[0] ? what : "its group");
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

/* ---- a resume with an edited config: the runs reused by key ---- */

static int in_maps(const hs_study *w, const char *name)
{
    for (size_t m = 0; m < w->n_maps; m++)
        if (hsi_map_point_of(name, w->maps[m].name)) return 1;
    return 0;
}

/* What an edited resume takes of the file: per case of the study, the run of the file that
 * holds its results (-1: none, computed); per run of the file whether it goes into the new
 * file (TAKEN by a case, KEPT as a point of one of the study's maps) or not. */
enum { PLAN_LEFT, PLAN_TAKEN, PLAN_KEPT };
typedef struct plan {
    long *src_of;        /* per case of the whole study */
    unsigned char *fate; /* per run of the scan */
    size_t same, renamed, points, replaced, orphans, unfinished;
    char orphan_names[512];
} plan;

static void plan_free(plan *p)
{
    free(p->src_of);
    free(p->fate);
}

static int make_plan(const hs_study *w, const hsi_scan *sc, plan *p, char *msg, size_t msglen)
{
    memset(p, 0, sizeof *p);
    p->src_of = malloc((w->n + 1) * sizeof *p->src_of);
    p->fate = calloc(sc->n + 1, 1);
    /* the file's runs by key and by name, the study's cases by name */
    hsi_keys *by_key = hsi_keys_alloc(), *by_name = hsi_keys_alloc(), *cases = hsi_keys_alloc();
    int s = p->src_of && p->fate && by_key && by_name && cases ? 0 : -1;
    for (size_t i = 0; !s && i < sc->n; i++) {
        if (sc->runs[i].state == HSI_RUN_GOOD && sc->runs[i].key[0])
            s = hsi_keys_add(by_key, sc->runs[i].key, sc->runs[i].name, (int)i) ||
                hsi_keys_add(by_name, sc->runs[i].name, sc->runs[i].name, (int)i);
    }
    for (size_t k = 0; !s && k < w->n; k++) s = hsi_keys_add(cases, w->cases[k].name, w->cases[k].name, (int)k);
    if (s) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    /* a case keeps the run of its own name where the key agrees, so that an unchanged run
     * is never moved; then the others take a run of their key, whatever its name */
    for (int pass = 0; !s && pass < 2; pass++) {
        for (size_t k = 0; k < w->n; k++) {
            if (pass == 0) p->src_of[k] = -1;
            if (p->src_of[k] >= 0) continue;
            char key[HS_KEY_LEN];
            hs_case_key(&w->cases[k], key);
            int tag = -1;
            if (pass == 0) {
                if (hsi_keys_find(by_name, w->cases[k].name, NULL, &tag) == NULL || p->fate[tag] ||
                    strcmp(sc->runs[tag].key, key) != 0)
                    tag = -1;
            } else if (hsi_keys_find(by_key, key, NULL, &tag) == NULL) {
                tag = -1;
            }
            if (tag < 0) continue;
            p->src_of[k] = tag;
            p->fate[tag] = PLAN_TAKEN;
            hsi_keys_remove_name(by_key, sc->runs[tag].name);
            if (pass == 0)
                p->same++;
            else
                p->renamed++;
        }
    }
    hsi_keys_free(by_key);
    hsi_keys_free(by_name);
    /* the rest: replaced by an edited case of its name, a point a map of the study may use
     * again (a map is re-derived from the points it has), or a run the study no longer has */
    size_t used = 0;
    for (size_t i = 0; !s && i < sc->n; i++) {
        const hsi_scan_run *x = &sc->runs[i];
        if (p->fate[i]) continue;
        if (x->state != HSI_RUN_GOOD) {
            p->unfinished += !hsi_keys_find(cases, x->name, NULL, NULL) && !in_maps(w, x->name);
        } else if (hsi_keys_find(cases, x->name, NULL, NULL)) {
            p->replaced++;
        } else if (in_maps(w, x->name) && x->key[0]) {
            p->fate[i] = PLAN_KEPT;
            p->points++;
        } else {
            p->orphans++;
            const size_t len = strlen(x->name) + 2;
            if (used + len + 4 < sizeof p->orphan_names)
                used += (size_t)snprintf(p->orphan_names + used, sizeof p->orphan_names - used, "%s%s",
                                         used ? ", " : "", x->name);
            else if (used + 4 < sizeof p->orphan_names)
                used += (size_t)snprintf(p->orphan_names + used, sizeof p->orphan_names - used, "...");
        }
    }
    hsi_keys_free(cases);
    return s;
}

/* The new file of an edited resume: the study's config; in the study's order, each case's run
 * copied under the case's name or, for the cases this batch runs, declared pending; then the
 * map points kept and the study's maps' groups (written again when the maps run). */
static int build_edited(const hsi_partial_req *q, const hs_results *r, const hsi_scan *sc, const plan *p,
                        const char *path, hs_output **o, char *msg, size_t msglen)
{
    const hs_study *w = q->whole ? q->whole : q->st;
    int s = hs_output_create(path, q->st, q->table, q->n_table, NULL, o, msg, msglen);
    /* the batch's runs are a selection of the study's, in its order */
    size_t j = 0;
    for (size_t k = 0; !s && k < w->n; k++) {
        const char *name = w->cases[k].name;
        const int declared = j < q->n_declare && strcmp(q->declare[j], name) == 0;
        j += declared;
        if (p->src_of[k] >= 0)
            s = hsi_output_copy_run_as(*o, r->runs, sc->runs[p->src_of[k]].name, name, msg, msglen);
        else if (declared)
            s = hs_output_run_declare(*o, name, msg, msglen);
    }
    for (size_t i = 0; !s && i < sc->n; i++)
        if (p->fate[i] == PLAN_KEPT) s = hsi_output_copy_run(*o, r->runs, sc->runs[i].name, msg, msglen);
    if (!s && H5Lexists(r->file, "maps", H5P_DEFAULT) > 0) {
        hid_t from = H5Gopen2(r->file, "maps", H5P_DEFAULT), to = -1;
        for (size_t m = 0; !s && from >= 0 && m < w->n_maps; m++) {
            if (H5Lexists(from, w->maps[m].name, H5P_DEFAULT) <= 0) continue;
            if (to < 0) to = H5Gcreate2((*o)->file, "maps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            s = to < 0 || H5Ocopy(from, w->maps[m].name, to, w->maps[m].name, H5P_DEFAULT, H5P_DEFAULT) < 0
                    ? hsi_h5_fail(msg, msglen, "cannot copy a map's group", path)
                    : 0;
        }
        if (to >= 0) H5Gclose(to);
        if (from >= 0) H5Gclose(from);
    }
    if (!s) s = hsi_output_flush(*o, msg, msglen);
    if (s && *o) {
        char m2[256];
        hs_output_close(*o, m2, sizeof m2);
        *o = NULL;
        unlink(path);
    }
    return s;
}

/* The new file `fresh` (open in *o, after status s of its making) in the place of the .partial.
 * A second name for the damaged src first (keep, NULL when src is sound), then the new file
 * renamed over the .partial: a kill at any moment leaves a file to resume under the .partial's
 * name or OUT's (a file system without hard links: moved away, a short window without a
 * .partial). On failure the new file goes. */
static int take_place(int s, const char *src, const char *keep, const char *fresh, const char *partial, hs_output **o,
                      char *msg, size_t msglen)
{
    if (!s && keep && link(src, keep) != 0 && rename(src, keep) != 0)
        s = hs_error(msg, msglen, HS_EINVAL, "cannot keep the damaged %s as %s: %s", src, keep, strerror(errno));
    if (!s) s = hsi_output_rename(*o, partial, msg, msglen);
    if (s && *o) {
        char m2[256];
        hs_output_close(*o, m2, sizeof m2);
        *o = NULL;
        unlink(fresh);
    }
    return s;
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
    int id = s ? s : hsi_output_identity(r->file, src, st, q->table, q->n_table, shard, why, sizeof why);
    /* another config: the runs whose keys the study still has are reused, whatever their
     * names; a shard's run table is what merge relies on, so a shard resumes only as written */
    const int edited = !s && id == HSI_OTHER_CONFIG && !shard;
    plan pl = {0};
    if (edited) {
        id = 0;
        s = make_plan(q->whole ? q->whole : st, &sc, &pl, msg, msglen);
        if (!s && pl.orphans && !q->force)
            s = hs_error(msg, msglen, HS_EINVAL,
                         "cannot resume: %s holds %zu completed run%s that the edited %s no longer has (%s); "
                         "nothing was changed (add %s back, or resume with --resume --force, which drops %s from "
                         "the new file; %s stays as it is until the study has ended)",
                         src, pl.orphans, pl.orphans == 1 ? "" : "s", st->path, pl.orphan_names,
                         pl.orphans == 1 ? "it" : "them", pl.orphans == 1 ? "it" : "them", q->out);
    }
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
        plan_free(&pl);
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
    const int damaged = sc.damaged || !r->listed || !r->table || maps_damaged(r, mwhy, sizeof mwhy) ||
                        study_damaged(r, mwhy, sizeof mwhy);
    if (edited) {
        /* a new file of the runs reused, under the .partial's name when whole: OUT, or the
         * .partial resumed, stays as it was until then (a damaged one is kept beside it) */
        char *fresh = hsi_own_path(partial, HSI_SUFFIX_NEW), *keep = damaged ? damaged_name(src) : NULL;
        if (fresh == NULL || (damaged && keep == NULL)) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        if (!s) s = build_edited(q, r, &sc, &pl, fresh, o, msg, msglen);
        hs_results_close(r);
        r = NULL;
        s = take_place(s, src, keep, fresh, partial, o, msg, msglen);
        if (!s) {
            int used = snprintf(notice, nlen,
                                "%s was written from another config: %zu run%s reused by key (%zu under a new name)",
                                src, pl.same + pl.renamed, pl.same + pl.renamed == 1 ? "" : "s", pl.renamed);
            if (pl.points && used >= 0 && (size_t)used < nlen)
                used += snprintf(notice + used, nlen - (size_t)used, ", %zu map point%s kept for the maps to reuse",
                                 pl.points, pl.points == 1 ? "" : "s");
            if (pl.replaced && used >= 0 && (size_t)used < nlen)
                used += snprintf(notice + used, nlen - (size_t)used,
                                 ", %zu whose inputs changed left to compute (or to take by key)", pl.replaced);
            if (pl.orphans && used >= 0 && (size_t)used < nlen)
                used += snprintf(notice + used, nlen - (size_t)used, "; dropped (--force): %s", pl.orphan_names);
            if (pl.unfinished && used >= 0 && (size_t)used < nlen)
                used += snprintf(notice + used, nlen - (size_t)used,
                                 "; %zu unfinished run%s the study no longer has left out", pl.unfinished,
                                 pl.unfinished == 1 ? "" : "s");
            if (keep && used >= 0 && (size_t)used < nlen)
                snprintf(notice + used, nlen - (size_t)used, "; %zu damaged run%s computed again, the file kept as %s",
                         sc.damaged, sc.damaged == 1 ? "" : "s", keep);
        }
        free(fresh);
        free(keep);
    } else if (damaged) {
        /* a new .partial from the sound runs; the damaged file is kept beside it */
        char rwhy[320];
        snprintf(rwhy, sizeof rwhy, "%s", r->why[0] ? r->why : mwhy[0] ? mwhy : "its list of runs is damaged");
        char *fresh = hsi_own_path(partial, HSI_SUFFIX_NEW), *keep = damaged_name(src);
        if (fresh == NULL || keep == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        if (!s) s = hsi_output_rebuild(r, &sc, fresh, st, q->table, q->n_table, shard, o, msg, msglen);
        hs_results_close(r);
        r = NULL;
        s = take_place(s, src, keep, fresh, partial, o, msg, msglen);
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
        /* a kill inside a flush can leave the table behind its runs: made again from them (the
         * runs were all read already), written with the batch's first flush */
        if (!s && hsi_study_rebuild(*o)) s = hsi_h5_fail(msg, msglen, "cannot write the /study table", partial);
    }
    hs_results_close(r);
    hsi_scan_free(&sc);
    plan_free(&pl);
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
    /* nothing but this process has written it since it was verified: verifying every run again
     * at each of a map's rounds would cost rounds x runs reads */
    if (q->own && q->resume && src == partial)
        return hs_output_open(partial, q->st, q->table, q->n_table, q->shard, o, msg, msglen);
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
