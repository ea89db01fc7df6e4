/* The text of a config file with its @include directives expanded (private to the reader).
 *
 * libconfig 1.5 would open included files itself: relative to one folder for every file
 * (nested includes not relative to the including file), and its scanner calls exit() on a
 * file it cannot read (a directory). The reader therefore expands the includes here, with
 * libconfig's rule for what is a directive (`@include "path"` at the start of a line, outside
 * strings and comments), reading each file once and keeping, for every line of the expanded
 * text, the file and line it came from; libconfig then parses a string that holds no include. */
#ifndef HYDROSHELL_CONFIG_INCLUDE_H
#define HYDROSHELL_CONFIG_INCLUDE_H

#include <stddef.h>

/* How deep includes may nest, and the largest file read. */
#define HSI_INCLUDE_DEPTH 10
#define HSI_CONFIG_MAX_BYTES ((size_t)16 << 20)

typedef struct hsi_source {
    char *path; /* as resolved: an included file's path joined to its includer's folder */
    char *text; /* verbatim */
} hsi_source;

typedef struct hsi_expanded {
    char *text; /* the expanded config */
    size_t n_lines;
    unsigned *line_file; /* per line of text: index into files */
    unsigned *line_no;   /* per line of text: its line in that file (1-based) */
    hsi_source *files;   /* [0]: the main file, then the included ones in the order read */
    size_t n_files, cap_files;
} hsi_expanded;

/* Reads a file of text: NUL-free, at most HSI_CONFIG_MAX_BYTES, a regular file (malloc'd, or
 * NULL with "path: reason" in msg). */
char *hsi_read_text(const char *path, size_t *len, char *msg, size_t msglen);

/* Expands main_text, the text of the file at path. On error HS_EINVAL (HS_ENOMEM) with
 * "file:line: message" in msg, the line being the directive's. */
int hsi_expand_includes(const char *path, const char *main_text, hsi_expanded *e, char *msg, size_t msglen);
void hsi_expanded_free(hsi_expanded *e);

/* The file and line (1-based) that line `line` (1-based) of the expanded text came from; the
 * main file and `line` itself when out of range. */
void hsi_expanded_where(const hsi_expanded *e, unsigned line, const char **file, unsigned *file_line);

/* Line `line` (1-based) of the expanded text, without its newline, into out. */
void hsi_expanded_line(const hsi_expanded *e, unsigned line, char *out, size_t len);

#endif
