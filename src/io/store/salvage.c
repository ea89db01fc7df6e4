/* New results files from the readable runs of a damaged one: the repair a resume makes of its
 * .partial, and `hydroshell salvage`. Only verified runs are copied (every byte read, every
 * checksum and digest right); the others are declared pending, for --resume to compute. */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "family.h"
#include "hydroshell/error.h"
#include "output_impl.h"

static int in_table(const char *const *names, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(names[i], name) == 0) return 1;
    return 0;
}

/* A name a run can have (docs/config.md): what a damaged table may hold otherwise is skipped. */
static int run_name(const char *s)
{
    if (s[0] == '\0' || s[0] == '.' || strlen(s) >= HS_NAME_MAX) return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '-' || *p == '.')) return 0;
    return 1;
}

int hsi_output_rebuild(const hs_results *r, const hsi_scan *sc, const char *path, const hs_study *st,
                       const char *const *names, size_t n, const char *shard, hs_output **out, char *msg, size_t msglen)
{
    if (out) *out = NULL;
    hs_output *o = NULL;
    int s = hs_output_create(path, st, names, n, shard, &o, msg, msglen);
    /* in the file's order: the good runs copied, the others of the table declared again, in
     * their place (a name a damaged listing made up, in neither the new table nor the file's
     * own, holds nothing to keep; a map's run is in the file's table, not the batch's, and
     * declared at the end of the file by its round it would leave the straight run's order) */
    const char *const *had = (const char *const *)r->table;
    for (size_t i = 0; !s && i < sc->n; i++) {
        const hsi_scan_run *x = &sc->runs[i];
        if (x->state == HSI_RUN_GOOD)
            s = hsi_output_copy_run(o, r->runs, x->name, msg, msglen);
        else if (run_name(x->name) && (in_table(names, n, x->name) || (had && in_table(had, r->n_table, x->name))))
            s = hs_output_run_declare(o, x->name, msg, msglen);
    }
    for (size_t i = 0; !s && i < n; i++)
        if (run_name(names[i])) s = hs_output_run_declare(o, names[i], msg, msglen);
    if (!s) s = hsi_output_flush(o, msg, msglen);
    if (o && (s || out == NULL)) {
        char m2[256];
        if (hs_output_close(o, m2, sizeof m2) && !s) s = hs_error(msg, msglen, HS_EINVAL, "%s", m2);
        o = NULL;
    }
    if (s) unlink(path); /* this call's own new file */
    if (out) *out = o;
    return s;
}

void hs_salvage_report_free(hs_salvage_report *rep)
{
    if (rep == NULL) return;
    free(rep->runs);
    memset(rep, 0, sizeof *rep);
}

/* What HDF5 cannot open or would loop on, repaired in a copy beside out (malloc'd name; NULL
 * if path needs no repair or the copy fails), the input itself never touched: a damaged
 * superblock, which makes HDF5 refuse the whole file although every run behind it may be
 * intact, is repaired (hsi_h5_superblock_repair: HDF5 then checks each object header it reads
 * against its own checksum); a file cut short (a full disk, an interrupted copy), which HDF5
 * refuses as a whole although what lies before the cut may be intact, is padded with zeros to
 * its recorded length (whatever the cut took then fails its checksum); a global heap
 * collection HDF5 would read forever is made free space (the strings in it are lost, and
 * reported so). note receives what was done. */
static char *private_copy(const char *path, const char *out, char *note, size_t len)
{
    struct stat sb;
    if (stat(path, &sb) != 0) return NULL;
    unsigned char super[HSI_H5_SUPERBLOCK];
    unsigned long long eof;
    const int fixed = hsi_h5_superblock_repair(path, super, &eof);
    if (!fixed) eof = hsi_h5_recorded_eof(path);
    /* a recorded length far beyond the file is a damaged superblock, not a cut: no padding to it */
    const unsigned long long size = (unsigned long long)sb.st_size;
    const int cut = eof > size && eof <= 64 * size + ((unsigned long long)64 << 20);
    const long long trap = hsi_h5_heap_trap(path, 0);
    if (!fixed && !cut && trap < 0) return NULL;
    char *copy = hsi_own_path(out, HSI_SUFFIX_COPY);
    FILE *from = copy ? fopen(path, "rb") : NULL, *to = from ? fopen(copy, "wb") : NULL;
    int ok = to != NULL;
    char buf[65536];
    for (size_t n; ok && (n = fread(buf, 1, sizeof buf, from)) > 0;) ok = fwrite(buf, 1, n, to) == n;
    if (ok && fixed) ok = fseek(to, 0, SEEK_SET) == 0 && fwrite(super, 1, sizeof super, to) == sizeof super;
    if (to && fclose(to) != 0) ok = 0;
    if (from) fclose(from);
    if (ok && cut) ok = truncate(copy, (off_t)eof) == 0;
    if (ok && (trap >= 0 || cut)) hsi_h5_heap_trap(copy, 1);
    if (!ok && copy) {
        unlink(copy);
        free(copy);
        return NULL;
    }
    size_t used = 0;
    note[0] = '\0';
    if (fixed)
        used += (size_t)snprintf(note, len, "%s: its superblock is damaged (%s): read from a copy with it repaired",
                                 path, fixed == 1 ? "one bit, found by its checksum" : "rebuilt");
    if (cut && used < len)
        used += (size_t)snprintf(note + used, len - used,
                                 "%s%s is cut short (%lld of %llu bytes): read from a copy padded to its length",
                                 used ? "; " : "", path, (long long)sb.st_size, eof);
    if (trap >= 0 && used < len)
        snprintf(note + used, len - used,
                 "%s%s: its global heap is damaged at byte %lld: read from a copy where that part is dropped",
                 used ? "; " : "", path, trap);
    return copy;
}

int hs_output_salvage(const char *in, const char *out, int force, hs_salvage_report *rep, char *msg, size_t msglen)
{
    memset(rep, 0, sizeof *rep);
    if (hsi_same_file(in, out))
        return hs_error(msg, msglen, HS_EINVAL, "salvage: %s is the damaged file itself; give a new name", out);
    hsi_lock *lock;
    if (hsi_lock_take(out, &lock, msg, msglen)) return HS_EINVAL;
    hsi_lock_clean(out);
    struct stat sb;
    int s = HS_SUCCESS;
    if (lstat(out, &sb) == 0 && !S_ISREG(sb.st_mode))
        s = hs_error(msg, msglen, HS_EINVAL, "%s is not a regular file; salvage writes only regular files", out);
    else if (lstat(out, &sb) == 0 && !force)
        s = hs_error(msg, msglen, HS_EINVAL, "%s exists; use --force to replace it", out);
    hs_results *r = NULL;
    char *padded = NULL;
    if (!s && hsi_results_open(in, 1, &r, msg, msglen)) {
        padded = private_copy(in, out, rep->note, sizeof rep->note);
        if (padded == NULL || hsi_results_open(padded, 1, &r, msg, msglen)) s = HS_EINVAL;
    }
    hsi_scan sc = {0};
    if (!s) s = hsi_results_scan(r, &sc, msg, msglen);
    char *tmp = s ? NULL : hsi_own_path(out, HSI_SUFFIX_NEW);
    if (!s && tmp == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    if (!s) {
        if (r->config == NULL) {
            const size_t used = strlen(rep->note);
            snprintf(rep->note + used, sizeof rep->note - used,
                     "%s%s: %s; %s holds an empty /config and cannot be resumed", used ? "; " : "", in, r->why, out);
        }
        const hs_study st = {.path = r->config_path,
                             .text = r->config ? r->config : (char *)"",
                             .text_len = r->config ? strlen(r->config) : 0,
                             .n_includes = r->config ? r->n_includes : 0,
                             .include_paths = r->include_paths,
                             .include_texts = r->include_texts};
        /* the table the file had, or the runs it lists when the table is gone */
        const char **names = r->table ? (const char **)r->table : calloc(sc.n + 1, sizeof *names);
        const size_t n = r->table ? r->n_table : sc.n;
        if (names == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        for (size_t i = 0; !s && !r->table && i < sc.n; i++) names[i] = sc.runs[i].name;
        if (!s) s = hsi_output_rebuild(r, &sc, tmp, &st, names, n, r->shard[0] ? r->shard : NULL, NULL, msg, msglen);
        if (!r->table) free((void *)names);
    }
    if (!s && rename(tmp, out)) {
        s = hs_error(msg, msglen, HS_EINVAL, "cannot rename %s to %s: %s", tmp, out, strerror(errno));
        unlink(tmp);
    }
    if (!s) {
        rep->runs = calloc(sc.n + 1, sizeof *rep->runs);
        if (rep->runs == NULL) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
        for (size_t i = 0; !s && i < sc.n; i++) {
            hs_salvage_run *x = &rep->runs[rep->n++];
            snprintf(x->name, sizeof x->name, "%s", sc.runs[i].name);
            x->copied = sc.runs[i].state == HSI_RUN_GOOD;
            snprintf(x->why, sizeof x->why, "%s",
                     sc.runs[i].state == HSI_RUN_DAMAGED ? sc.runs[i].why
                     : x->copied                         ? ""
                                                         : "not completed");
            rep->copied += (size_t)x->copied;
            rep->damaged += sc.runs[i].state == HSI_RUN_DAMAGED;
        }
    }
    free(tmp);
    hsi_scan_free(&sc);
    hs_results_close(r);
    if (padded) unlink(padded);
    free(padded);
    hsi_lock_release(lock);
    return s;
}
