#include "family.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hydroshell/error.h"

struct hsi_lock {
    int fd;
    char *path;
};

static char *joined(const char *a, const char *b)
{
    const size_t n = strlen(a) + strlen(b) + 1;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s%s", a, b);
    return p;
}

char *hsi_family_path(const char *path, const char *suffix) { return joined(path, suffix); }

char *hsi_own_path(const char *out, const char *suffix)
{
    char tail[64];
    snprintf(tail, sizeof tail, "%s.%ld", suffix, (long)getpid());
    return joined(out, tail);
}

int hsi_lock_take(const char *out, hsi_lock **lock, char *msg, size_t msglen)
{
    *lock = NULL;
    char *path = joined(out, ".lock");
    if (path == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    for (int attempt = 0; attempt < 100; attempt++) {
        const int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (fd < 0) {
            const int e = errno;
            free(path);
            /* the usual cause: a folder of the -o path not made yet, which the user should hear
             * of rather than of a lock file */
            if (e == ENOENT) {
                const char *slash = strrchr(out, '/');
                if (slash && slash != out)
                    return hs_error(msg, msglen, HS_EINVAL, "%s: cannot write there: the folder %.*s does not exist",
                                    out, (int)(slash - out), out);
            }
            return hs_error(msg, msglen, HS_EINVAL, "%s: cannot create the lock file %s.lock: %s", out, out,
                            strerror(e));
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int e = errno;
            char pid[32] = "";
            const ssize_t n = read(fd, pid, sizeof pid - 1);
            pid[n > 0 ? n : 0] = '\0';
            pid[strcspn(pid, "\n")] = '\0';
            close(fd);
            free(path);
            if (e == EWOULDBLOCK)
                return hs_error(msg, msglen, HS_EINVAL,
                                "%s is in use by another hydroshell (process %s, lock %s.lock): wait for it to end or "
                                "write elsewhere with -o; nothing was changed",
                                out, pid[0] ? pid : "unknown", out);
            return hs_error(msg, msglen, HS_EINVAL, "%s: cannot lock %s.lock: %s", out, out, strerror(e));
        }
        /* the holder before us may have removed the file between our open and our lock */
        struct stat a, b;
        if (fstat(fd, &a) == 0 && stat(path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            if (!S_ISREG(a.st_mode)) {
                close(fd);
                free(path);
                return hs_error(msg, msglen, HS_EINVAL, "%s.lock is not a regular file", out);
            }
            char pid[32];
            const int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            if (ftruncate(fd, 0) != 0 || write(fd, pid, (size_t)n) != n) {
                /* the lock holds without the note of who holds it */
            }
            hsi_lock *l = malloc(sizeof *l);
            if (l == NULL) {
                close(fd);
                free(path);
                return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
            }
            *l = (hsi_lock){.fd = fd, .path = path};
            *lock = l;
            return HS_SUCCESS;
        }
        close(fd);
    }
    free(path);
    return hs_error(msg, msglen, HS_EINVAL, "%s: the lock file %s.lock keeps changing", out, out);
}

void hsi_lock_release(hsi_lock *l)
{
    if (l == NULL) return;
    unlink(l->path); /* while still held: see lock.h */
    close(l->fd);
    free(l->path);
    free(l);
}

/* "" or "." digits, repeated: the tail of OUT.scratch, OUT.scratch.123, OUT.scratch.1.123 */
static int numbered(const char *s, int at_least)
{
    int groups = 0;
    while (*s == '.') {
        s++;
        if (*s < '0' || *s > '9') return 0;
        while (*s >= '0' && *s <= '9') s++;
        groups++;
    }
    return *s == '\0' && groups >= at_least;
}

/* The one grammar of what a process leaves beside OUT when it is killed: a suffix and the least
 * number of "." digit groups after it (the pid; a rank before it). What must stay is matched by
 * none: OUT, OUT.partial, OUT.damaged and OUT.damaged.<k> (a resume's keep), the lock file. */
static const struct {
    const char *suffix;
    int groups;
} leftovers[] = {
    {HSI_SUFFIX_SCRATCH, 0},                /* a batch's: OUT.scratch of old, .<pid>, .<rank>.<pid> */
    {HSI_SUFFIX_PARTIAL HSI_SUFFIX_NEW, 1}, /* a new OUT.partial being written whole */
    {HSI_SUFFIX_NEW, 1},                    /* merge's and salvage's new OUT */
    {HSI_SUFFIX_COPY, 1},                   /* salvage's repaired copy of its input, as large as it */
};

void hsi_lock_clean(const char *out)
{
    const char *slash = strrchr(out, '/');
    const char *base = slash ? slash + 1 : out;
    char dir[4096];
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - out) + 1, out);
    else
        snprintf(dir, sizeof dir, "./");
    DIR *d = opendir(dir);
    if (d == NULL) return;
    const size_t nb = strlen(base);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (strncmp(e->d_name, base, nb) != 0) continue;
        const char *tail = e->d_name + nb;
        int stale = 0;
        for (size_t i = 0; !stale && i < sizeof leftovers / sizeof *leftovers; i++) {
            const size_t n = strlen(leftovers[i].suffix);
            stale = strncmp(tail, leftovers[i].suffix, n) == 0 && numbered(tail + n, leftovers[i].groups);
        }
        if (!stale) continue;
        char p[8192];
        snprintf(p, sizeof p, "%s%s", dir, e->d_name);
        struct stat sb;
        if (lstat(p, &sb) == 0 && S_ISREG(sb.st_mode)) unlink(p);
    }
    closedir(d);
}

int hsi_same_file(const char *a, const char *b)
{
    struct stat x, y;
    return stat(a, &x) == 0 && stat(b, &y) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino;
}
