/* libFuzzer target: every reader of a results file on arbitrary bytes, as `info`, `merge`,
 * `salvage` and `run --resume` meet them: the validating open and each run read and verified,
 * the lenient open and scan a resume makes (with the identity check against the file's own
 * config), a salvage into a new file and a merge of the input alone. Nothing may crash or
 * hang (libFuzzer's -timeout), and a failure must come with a message. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hydroshell/io.h"
#include "store/output_impl.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char dir[64], in[128], out[128];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    hs_output_library_init();
    snprintf(dir, sizeof dir, "/tmp/hs_fuzz_results_XXXXXX");
    if (!mkdtemp(dir)) abort();
    snprintf(in, sizeof in, "%s/in.h5", dir);
    snprintf(out, sizeof out, "%s/out.h5", dir);
    return 0;
}

static void info_path(void)
{
    hs_results *r;
    char msg[1024] = "";
    if (hs_results_open(in, &r, msg, sizeof msg)) {
        if (msg[0] == '\0') abort();
        return;
    }
    for (size_t i = 0; i < hs_results_count(r); i++) {
        hs_results_run run;
        msg[0] = '\0';
        if (hs_results_run_read(r, i, &run, msg, sizeof msg) && msg[0] == '\0') abort();
        msg[0] = '\0';
        if (hs_results_run_verify(r, i, msg, sizeof msg) && msg[0] == '\0') abort();
    }
    hs_results_close(r);
}

static void resume_path(void)
{
    hs_results *r;
    char msg[1024] = "";
    if (hsi_results_open(in, 1, &r, msg, sizeof msg)) return;
    hsi_scan sc;
    if (hsi_results_scan(r, &sc, msg, sizeof msg) == 0) {
        if (r->config) {
            const hs_study st = {.path = "fuzz.cfg",
                                 .text = r->config,
                                 .n_includes = r->n_includes,
                                 .include_paths = r->include_paths,
                                 .include_texts = r->include_texts};
            hsi_output_identity(r->file, in, &st, (const char *const *)r->table, r->table ? r->n_table : 0,
                                r->shard[0] ? r->shard : NULL, msg, sizeof msg);
        }
        hsi_scan_free(&sc);
    }
    hs_results_close(r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fopen(in, "wb");
    if (f == NULL || (size && fwrite(data, 1, size, f) != size)) abort();
    fclose(f);
    info_path();
    resume_path();
    char msg[1024];
    hs_salvage_report rep;
    if (hs_output_salvage(in, out, 1, &rep, msg, sizeof msg) == 0) hs_salvage_report_free(&rep);
    unlink(out);
    const char *inputs[1] = {in};
    hs_output_merge(out, inputs, 1, 1, msg, sizeof msg);
    unlink(out);
    return 0;
}
