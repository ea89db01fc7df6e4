/* Config texts written to a test's scratch folder and loaded, and the check that a load fails
 * at a given line of the file with given fragments in its message: the config-reader tests'
 * common ground. Each test sets cfg_dir (mkdtemp) and names its main file cfg_name. */
#ifndef HYDROSHELL_TESTS_CONFIG_FILES_H
#define HYDROSHELL_TESTS_CONFIG_FILES_H

#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/io.h"

static char cfg_dir[64];
static const char *cfg_name = "t.cfg";

/* Writes text to cfg_dir/name; the path (static storage, valid until the next call). */
static inline const char *write_cfg(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", cfg_dir, name);
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
    return path;
}

/* Loads text as cfg_name; the study (NULL on error, message in msg). */
static inline hs_study *load(const char *text, char *msg, size_t len)
{
    hs_study *s = NULL;
    hs_study_load(write_cfg(cfg_name, text), &s, msg, len);
    return s;
}

/* The load must fail with a message holding "<cfg_name>:line:" and every fragment given. */
static inline void expect_error(ht *t, const char *what, const char *text, int line, const char *frag1,
                                const char *frag2)
{
    char msg[1024] = "";
    hs_study *s = load(text, msg, sizeof msg);
    char where[96];
    snprintf(where, sizeof where, "%s:%d:", cfg_name, line);
    const int ok = s == NULL && strstr(msg, where) && (!frag1 || strstr(msg, frag1)) && (!frag2 || strstr(msg, frag2));
    ht_check(t, ok, "%s: error names line %d and '%s'%s%s (got: %s)", what, line, frag1 ? frag1 : "",
             frag2 ? " and " : "", frag2 ? frag2 : "", msg);
    hs_study_free(s);
}

#endif
