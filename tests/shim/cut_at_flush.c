/* LD_PRELOAD shim for test_cli: reproduces a kill inside HDF5's flush at the one moment that
 * leaves a file cut short. HDF5 (sec2 driver) gives space at the file's end back by cutting
 * the file to the new end, and writes the superblock that records that end only after; this
 * shim lets the HSI_CUT_AT-th such cut (counted over cuts below the superblock's recorded end)
 * happen and then kills the process with SIGKILL, before the superblock is written. */
/* both names defined below: the headers must not rename ftruncate to ftruncate64 */
#undef _FILE_OFFSET_BITS
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

static int (*real_ftruncate)(int, off_t);

/* The end of file the superblock (versions 2 and 3, 8-byte addresses) records, 0 if none. */
static unsigned long long recorded_end(int fd)
{
    unsigned char b[48];
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    if (pread(fd, b, sizeof b, 0) != (ssize_t)sizeof b || memcmp(b, sig, 8) != 0 || (b[8] != 2 && b[8] != 3)) return 0;
    unsigned long long v = 0;
    for (int i = 7; i >= 0; i--) v = v << 8 | b[28 + i];
    return v;
}

int ftruncate(int fd, off_t length)
{
    if (real_ftruncate == NULL) *(void **)&real_ftruncate = dlsym(RTLD_NEXT, "ftruncate");
    const unsigned long long end = recorded_end(fd);
    const int r = real_ftruncate(fd, length);
    if (r == 0 && end > (unsigned long long)length) {
        const char *at = getenv("HSI_CUT_AT");
        char *stop;
        const long k = at ? strtol(at, &stop, 10) : 0;
        static long seen;
        if (k > 0 && ++seen == k) kill(getpid(), SIGKILL);
    }
    return r;
}

int ftruncate64(int fd, off64_t length) { return ftruncate(fd, (off_t)length); }
