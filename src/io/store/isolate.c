/* A trial in a child process with a time limit (isolate.h): what a library may crash or hang
 * on is found out where it costs only the child. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "isolate.h"

#include "hydroshell/error.h"

/* The child: the trial's items from `start` on, each announced ("B i") and finished ("E i")
 * on fd; "N n" once the file is open, "D" at the end, "X" if the file does not open (a
 * refusal, not a crash). Never returns. */
static void rehearse(const char *path, const hsi_trial *trial, void *ctx, size_t start, int fd, unsigned seconds)
{
    alarm(seconds);
    const long n = trial->open(ctx, path);
    if (n < 0) {
        dprintf(fd, "X\n");
        _exit(0);
    }
    dprintf(fd, "N %ld\n", n);
    for (size_t i = start; i < (size_t)n; i++) {
        dprintf(fd, "B %zu\n", i);
        alarm(seconds);
        trial->item(ctx, i);
        dprintf(fd, "E %zu\n", i);
    }
    if (trial->close) trial->close(ctx);
    dprintf(fd, "D\n");
    _exit(0);
}

int hsi_isolate(const char *path, const hsi_trial *trial, void *ctx, unsigned char **poison, size_t *n, char *msg,
                size_t msglen)
{
    *poison = NULL, *n = 0;
    struct stat sb;
    /* a generous limit per run: a second per MiB of the file on top of ten */
    const unsigned seconds = 10 + (stat(path, &sb) == 0 ? (unsigned)((unsigned long long)sb.st_size >> 20) : 0);
    size_t start = 0, total = 0;
    int listed = 0;
    unsigned char *bad = NULL;
    for (;;) {
        int fds[2];
        if (pipe(fds) != 0) break; /* no child possible: read directly, as before */
        fflush(NULL);
        const pid_t pid = fork();
        if (pid < 0) {
            close(fds[0]);
            close(fds[1]);
            break;
        }
        if (pid == 0) {
            close(fds[0]);
            rehearse(path, trial, ctx, start, fds[1], seconds);
        }
        close(fds[1]);
        FILE *in = fdopen(fds[0], "r");
        char line[64];
        long long begun = -1, ended = -1;
        int done = 0;
        while (in && fgets(line, sizeof line, in)) {
            size_t k;
            if (line[0] == 'N' && sscanf(line, "N %zu", &k) == 1 && !listed) {
                listed = 1, total = k;
                bad = calloc(total + 1, 1);
                if (bad == NULL) {
                    fclose(in);
                    kill(pid, SIGKILL);
                    waitpid(pid, NULL, 0);
                    return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
                }
            } else if (line[0] == 'B' && sscanf(line, "B %zu", &k) == 1) {
                begun = (long long)k;
            } else if (line[0] == 'E' && sscanf(line, "E %zu", &k) == 1) {
                ended = (long long)k;
            } else if (line[0] == 'D' || line[0] == 'X') {
                done = 1;
            }
        }
        if (in)
            fclose(in);
        else
            close(fds[0]);
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        if (done && WIFEXITED(status)) break;
        if (!listed) {
            return hs_error(msg, msglen, HS_EINVAL, "%s: HDF5 %s opening this damaged file; it cannot be read", path,
                            WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM ? "does not return" : "crashes");
        }
        /* the run the child did not come back from; the next child goes on after it */
        if (begun < 0) break; /* it died before its first run this time: nothing more to learn */
        if (begun > ended && (size_t)begun < total) bad[begun] = 1;
        start = (size_t)(begun > ended ? begun : ended) + 1;
        if (start >= total) break;
    }
    *poison = bad, *n = total;
    return HS_SUCCESS;
}
