/* A file in the format before HDF5 1.8 (superblock version 0 or 1: every results file
 * hydroshell wrote before it wrote checksums) has no checksum on any metadata, and HDF5 1.10
 * parses damaged metadata unchecked: it may crash or never return. Before a reader trusts such
 * a file, what it will do with it (open, list, read and verify every run, copy every sound one)
 * is done first in a child process with a time limit; a run the child does not come back from
 * is poisoned, and the reader never touches it. Files hydroshell writes now are read directly:
 * their metadata is checksummed and HDF5 refuses damage before it parses it. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hydroshell/error.h"
#include "output_impl.h"

/* The child: everything a reader does, run by run, each announced ("B i") and finished
 * ("E i") on fd; "N n" once the file is open and listed, "D" at the end, "X" if the file does
 * not open (a refusal, not a crash). Never returns. */
static void rehearse(const char *path, size_t start, int fd, unsigned seconds)
{
    alarm(seconds);
    hs_results *r = NULL;
    char msg[512];
    if (hsi_results_open_raw(path, 1, &r, msg, sizeof msg)) {
        dprintf(fd, "X\n");
        _exit(0);
    }
    dprintf(fd, "N %zu\n", r->n);
    /* the copies go to a file of the child's own, removed when it ends */
    char tmp[] = "/tmp/hydroshell-rehearsal-XXXXXX";
    const int t = mkstemp(tmp);
    if (t >= 0) {
        close(t);
        unlink(tmp);
    }
    const hs_study st = {.path = "", .text = (char *)""};
    hs_output *o = NULL;
    if (t >= 0 && hs_output_create(tmp, &st, NULL, 0, NULL, &o, msg, sizeof msg)) o = NULL;
    for (size_t i = start; i < r->n; i++) {
        dprintf(fd, "B %zu\n", i);
        alarm(seconds);
        hs_results_run run;
        hs_results_run_read(r, i, &run, msg, sizeof msg);
        if (hs_results_run_verify(r, i, msg, sizeof msg) == 0 && run.status == HS_RUN_COMPLETED && o &&
            strlen(r->names[i]) < HS_NAME_MAX)
            hsi_output_copy_run(o, r->runs, r->names[i], msg, sizeof msg);
        dprintf(fd, "E %zu\n", i);
    }
    if (o) hs_output_close(o, msg, sizeof msg);
    if (t >= 0) unlink(tmp);
    dprintf(fd, "D\n");
    _exit(0);
}

int hsi_rehearse(const char *path, unsigned char **poison, size_t *n, char *msg, size_t msglen)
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
            rehearse(path, start, fds[1], seconds);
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
            return hs_error(msg, msglen, HS_EINVAL,
                            "%s: HDF5 %s opening this file, which is in the format "
                            "before checksums and damaged; it cannot be read",
                            path, WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM ? "does not return" : "crashes");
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
