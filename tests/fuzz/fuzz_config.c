/* libFuzzer target: the config reader (hs_study_load) on arbitrary bytes. The input is the main
 * file; it may @include "inc.cfg", a second file the fuzzer also writes (the input's second
 * half after a line "--8<--", when there is one), and the fixed files sub/a.cfg and
 * sub/b.cfg (a nested include). Every message must name the file; nothing may crash, leak or
 * call exit() (libconfig's scanner did, on a folder included). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config/config_impl.h"
#include "hydroshell/io.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char dir[64];
static hs_units *units;

static void put(const char *name, const void *p, size_t n)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (f == NULL) abort();
    if (n && fwrite(p, 1, n, f) != n) abort();
    fclose(f);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    snprintf(dir, sizeof dir, "/tmp/hs_fuzz_config_XXXXXX");
    if (!mkdtemp(dir)) abort();
    char sub[128];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    mkdir(sub, 0755);
    put("sub/a.cfg", "@include \"b.cfg\"\n", 17);
    put("sub/b.cfg", "model = { modes = 7; };\n", 24);
    char msg[256];
    if (hs_units_alloc(&units, msg, sizeof msg)) abort();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char cut[] = "\n--8<--\n";
    const uint8_t *second = NULL;
    for (size_t i = 0; i + sizeof cut - 1 <= size && !second; i++)
        if (memcmp(data + i, cut, sizeof cut - 1) == 0) second = data + i;
    const size_t first = second ? (size_t)(second - data) : size;
    put("main.cfg", data, first);
    if (second) put("inc.cfg", second + sizeof cut - 1, size - first - (sizeof cut - 1));
    char path[256], msg[1024];
    snprintf(path, sizeof path, "%s/main.cfg", dir);
    hs_study *st = NULL;
    if (hsi_study_load_units(path, units, &st, msg, sizeof msg) != HS_SUCCESS) {
        /* a refusal names the file it is about */
        if (st != NULL || strstr(msg, dir) == NULL) abort();
    } else {
        for (size_t i = 0; i < st->n; i++) {
            hs_nondim nd;
            hs_run_options ro;
            double dt, snaps[HS_SNAPSHOTS_MAX];
            /* what check accepted, setup accepts too */
            if (hs_case_setup(&st->cases[i], &nd, &ro, &dt, snaps, NULL, msg, sizeof msg)) abort();
        }
        char digest[32];
        hs_study_digest(st, digest);
    }
    hs_study_free(st);
    return 0;
}
