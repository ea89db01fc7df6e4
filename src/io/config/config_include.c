#include "config_include.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hydroshell/error.h"

char *hsi_read_text(const char *path, size_t *len, char *msg, size_t msglen)
{
    const int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        hs_error(msg, msglen, HS_EINVAL, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    struct stat sb;
    memset(&sb, 0, sizeof sb);
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        close(fd);
        hs_error(msg, msglen, HS_EINVAL, "%s: not a regular file%s", path, S_ISDIR(sb.st_mode) ? " (a directory)" : "");
        return NULL;
    }
    if ((size_t)sb.st_size > HSI_CONFIG_MAX_BYTES) {
        close(fd);
        hs_error(msg, msglen, HS_EINVAL, "%s: %lld bytes; a config file holds at most %zu", path, (long long)sb.st_size,
                 HSI_CONFIG_MAX_BYTES);
        return NULL;
    }
    size_t cap = (size_t)sb.st_size + 1, n = 0;
    char *buf = malloc(cap);
    int err = buf == NULL;
    while (!err) {
        if (n + 1 >= cap) {
            /* the file grew while read: take what fits the limit */
            if (cap > HSI_CONFIG_MAX_BYTES) break;
            char *nb = realloc(buf, 2 * cap);
            if (nb == NULL) {
                err = 1;
                break;
            }
            buf = nb, cap *= 2;
        }
        const ssize_t r = read(fd, buf + n, cap - n - 1);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) err = 2;
        if (r <= 0) break;
        n += (size_t)r;
    }
    close(fd);
    if (err) {
        free(buf);
        hs_error(msg, msglen, err == 1 ? HS_ENOMEM : HS_EINVAL, "%s: %s", path,
                 err == 1 ? "out of memory" : "read error");
        return NULL;
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        free(buf);
        hs_error(msg, msglen, HS_EINVAL, "%s: not a text file (contains NUL bytes)", path);
        return NULL;
    }
    *len = n;
    return buf;
}

/* ---- the expanded text ---- */

typedef struct out_buf {
    hsi_expanded *e;
    size_t len, cap, lines_cap;
} out_buf;

static int append_line(out_buf *o, const char *s, size_t n, unsigned file, unsigned line)
{
    hsi_expanded *e = o->e;
    if (o->len + n + 2 > o->cap) {
        size_t cap = o->cap ? o->cap : 4096;
        while (o->len + n + 2 > cap) cap *= 2;
        char *t = realloc(e->text, cap);
        if (t == NULL) return HS_ENOMEM;
        e->text = t, o->cap = cap;
    }
    if (e->n_lines == o->lines_cap) {
        const size_t cap = o->lines_cap ? 2 * o->lines_cap : 256;
        unsigned *f = realloc(e->line_file, cap * sizeof *f);
        if (f) e->line_file = f;
        unsigned *l = f ? realloc(e->line_no, cap * sizeof *l) : NULL;
        if (l == NULL) return HS_ENOMEM;
        e->line_no = l, o->lines_cap = cap;
    }
    memcpy(e->text + o->len, s, n);
    o->len += n;
    e->text[o->len++] = '\n';
    e->text[o->len] = '\0';
    e->line_file[e->n_lines] = file;
    e->line_no[e->n_lines] = line;
    e->n_lines++;
    return HS_SUCCESS;
}

/* libconfig's lexical states that matter here: inside a string or a block comment a line
 * that starts with @include is not a directive. */
enum { NORMAL, STRING, COMMENT };

/* Advances the state over one line (without its newline). */
static int scan_line(const char *s, size_t n, int state)
{
    for (size_t i = 0; i < n; i++) {
        const char c = s[i], next = i + 1 < n ? s[i + 1] : '\0';
        if (state == STRING) {
            if (c == '\\')
                i++;
            else if (c == '"')
                state = NORMAL;
        } else if (state == COMMENT) {
            if (c == '*' && next == '/') state = NORMAL, i++;
        } else if (c == '"') {
            state = STRING;
        } else if (c == '#' || (c == '/' && next == '/')) {
            break; /* to the end of the line */
        } else if (c == '/' && next == '*') {
            state = COMMENT, i++;
        }
    }
    return state;
}

/* 1 if the line is `[ \t]*@include[ \t]+"path"`: the path (escapes \" and \\ undone) into
 * path, and in *rest where the line goes on after the closing quote; -1 for a directive whose
 * path does not close on its line. */
static int directive(const char *s, size_t n, char *path, size_t plen, const char **rest)
{
    size_t i = 0;
    while (i < n && (s[i] == ' ' || s[i] == '\t')) i++;
    if (i + 8 > n || strncmp(s + i, "@include", 8) != 0) return 0;
    i += 8;
    const size_t ws = i;
    while (i < n && (s[i] == ' ' || s[i] == '\t')) i++;
    if (i == ws || i >= n || s[i] != '"') return 0;
    size_t j = 0;
    for (i++; i < n && s[i] != '"'; i++) {
        if (s[i] == '\\' && i + 1 < n) i++;
        if (j + 1 < plen) path[j++] = s[i];
    }
    path[j] = '\0';
    if (i >= n) return -1;
    *rest = s + i + 1;
    return 1;
}

/* Nothing but blanks or a comment after the directive. */
static int blank_rest(const char *s, const char *end)
{
    while (s < end && (*s == ' ' || *s == '\t' || *s == '\r')) s++;
    return s == end || *s == '#' || (end - s >= 2 && s[0] == '/' && (s[1] == '/' || s[1] == '*'));
}

static int add_file(hsi_expanded *e, char *path, char *text)
{
    if (e->n_files == e->cap_files) {
        const size_t cap = e->cap_files ? 2 * e->cap_files : 4;
        hsi_source *f = realloc(e->files, cap * sizeof *f);
        if (f == NULL) return HS_ENOMEM;
        e->files = f, e->cap_files = cap;
    }
    e->files[e->n_files++] = (hsi_source){.path = path, .text = text};
    return HS_SUCCESS;
}

/* path relative to the folder of `from` (unless absolute), malloc'd */
static char *resolve(const char *from, const char *path)
{
    const char *slash = strrchr(from, '/');
    const size_t dir = path[0] == '/' || slash == NULL ? 0 : (size_t)(slash - from) + 1;
    char *p = malloc(dir + strlen(path) + 1);
    if (p) {
        memcpy(p, from, dir);
        strcpy(p + dir, path);
    }
    return p;
}

typedef struct expander {
    out_buf o;
    char *msg;
    size_t msglen;
    /* the chain of files being expanded, for cycles: device and inode of each */
    dev_t dev[HSI_INCLUDE_DEPTH + 1];
    ino_t ino[HSI_INCLUDE_DEPTH + 1];
} expander;

static int expand(expander *x, unsigned fi, int depth)
{
    hsi_expanded *e = x->o.e;
    int state = NORMAL;
    unsigned line = 0;
    for (const char *s = e->files[fi].text; *s;) {
        const char *nl = strchr(s, '\n');
        const size_t n = nl ? (size_t)(nl - s) : strlen(s);
        line++;
        char path[4096];
        const char *rest = NULL;
        const int d = state == NORMAL ? directive(s, n, path, sizeof path, &rest) : 0;
        const char *where = e->files[fi].path;
        if (d < 0)
            return hs_error(x->msg, x->msglen, HS_EINVAL, "%s:%u: @include: the file name's closing quote is missing",
                            where, line);
        if (d > 0) {
            if (!blank_rest(rest, s + n))
                return hs_error(x->msg, x->msglen, HS_EINVAL,
                                "%s:%u: put nothing but a comment after @include \"%s\" on its line", where, line,
                                path);
            if (path[0] == '\0')
                return hs_error(x->msg, x->msglen, HS_EINVAL, "%s:%u: @include of an empty file name", where, line);
            if (depth >= HSI_INCLUDE_DEPTH)
                return hs_error(x->msg, x->msglen, HS_EINVAL, "%s:%u: @include \"%s\": includes nest deeper than %d",
                                where, line, path, HSI_INCLUDE_DEPTH);
            char *full = resolve(where, path);
            if (full == NULL) return hs_error(x->msg, x->msglen, HS_ENOMEM, "out of memory");
            char why[1024];
            size_t len;
            char *text = hsi_read_text(full, &len, why, sizeof why);
            struct stat sb;
            if (text == NULL || stat(full, &sb) != 0) {
                free(full);
                free(text);
                return hs_error(x->msg, x->msglen, HS_EINVAL, "%s:%u: @include \"%s\": %s", where, line, path, why);
            }
            for (int k = 0; k <= depth; k++)
                if (x->dev[k] == sb.st_dev && x->ino[k] == sb.st_ino) {
                    free(full);
                    free(text);
                    return hs_error(x->msg, x->msglen, HS_EINVAL, "%s:%u: @include \"%s\" includes itself (a cycle)",
                                    where, line, path);
                }
            if (add_file(e, full, text)) {
                free(full);
                free(text);
                return hs_error(x->msg, x->msglen, HS_ENOMEM, "out of memory");
            }
            x->dev[depth + 1] = sb.st_dev, x->ino[depth + 1] = sb.st_ino;
            const int s2 = expand(x, (unsigned)(e->n_files - 1), depth + 1);
            if (s2) return s2;
        } else {
            if (append_line(&x->o, s, n, fi, line)) return hs_error(x->msg, x->msglen, HS_ENOMEM, "out of memory");
            state = scan_line(s, n, state);
        }
        s = nl ? nl + 1 : s + n;
    }
    return HS_SUCCESS;
}

int hsi_expand_includes(const char *path, const char *main_text, hsi_expanded *e, char *msg, size_t msglen)
{
    memset(e, 0, sizeof *e);
    char *p = strdup(path), *t = strdup(main_text);
    if (p == NULL || t == NULL || add_file(e, p, t)) {
        free(p);
        free(t);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    }
    expander x = {.o = {.e = e}, .msg = msg, .msglen = msglen};
    struct stat sb;
    if (stat(path, &sb) == 0) x.dev[0] = sb.st_dev, x.ino[0] = sb.st_ino;
    int s = expand(&x, 0, 0);
    if (!s && e->text == NULL && append_line(&x.o, "", 0, 0, 1)) s = hs_error(msg, msglen, HS_ENOMEM, "out of memory");
    return s;
}

void hsi_expanded_free(hsi_expanded *e)
{
    for (size_t i = 0; i < e->n_files; i++) {
        free(e->files[i].path);
        free(e->files[i].text);
    }
    free(e->files);
    free(e->text);
    free(e->line_file);
    free(e->line_no);
    memset(e, 0, sizeof *e);
}

void hsi_expanded_where(const hsi_expanded *e, unsigned line, const char **file, unsigned *file_line)
{
    if (line >= 1 && line <= e->n_lines) {
        *file = e->files[e->line_file[line - 1]].path;
        *file_line = e->line_no[line - 1];
    } else {
        *file = e->n_files ? e->files[0].path : "";
        *file_line = line;
    }
}

void hsi_expanded_line(const hsi_expanded *e, unsigned line, char *out, size_t len)
{
    out[0] = '\0';
    if (line < 1 || line > e->n_lines) return;
    const char *s = e->text;
    for (unsigned k = 1; k < line && s; k++) {
        s = strchr(s, '\n');
        if (s) s++;
    }
    if (s == NULL) return;
    const char *nl = strchr(s, '\n');
    const size_t n = nl ? (size_t)(nl - s) : strlen(s);
    snprintf(out, len, "%.*s", (int)(n < len ? n : len - 1), s);
}
