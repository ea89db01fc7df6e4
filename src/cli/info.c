#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hydroshell/maps.h"
#include "hydroshell/output.h"

/* A recorded name, or "-" for none. */
static const char *or_dash(int recorded, const char *name) { return recorded ? name : "-"; }

/* The peaks of a run that did not complete are those of the part it computed, which may miss
 * the largest strain: shown for completed runs alone. */
static int peaks_valid(const hs_results_run *run) { return run->status == HS_RUN_COMPLETED; }

/* A run's row, read and verified (a run is shown only once every byte of it has been read
 * back: the checksums); damaged 1 (after a message on stderr) if it cannot be. */
typedef struct info_row {
    hs_results_run run;
    int damaged;
    /* the validity hints (validity.h): their names, reasons and letters ("" for a run that is
     * not judged, "-" for none) */
    char hints[64], reasons[768], letters[8];
} info_row;

/* One letter a hint, in the bits' order: the table's short form. */
static const char hint_letters[HS_HINT_COUNT + 1] = "aoml";

static void judge(info_row *row)
{
    unsigned known = 0;
    const unsigned h = hs_validity_hints(&row->run.validity, &known);
    hs_hint_names(h, row->hints, sizeof row->hints);
    hs_validity_reasons(&row->run.validity, h, row->reasons, sizeof row->reasons);
    size_t k = 0;
    for (unsigned i = 0; i < HS_HINT_COUNT; i++)
        if (h & (1u << i)) row->letters[k++] = hint_letters[i];
    if (k == 0 && known) row->letters[k++] = '-';
    row->letters[k] = '\0';
}

/* The probe angles of every run, in the order first met: the columns of csv and json. */
typedef struct probe_columns {
    double angle[HS_PROBES_MAX * 4];
    int n;
} probe_columns;

static void add_probes(probe_columns *pc, const hs_results_run *run)
{
    for (int j = 0; j < run->n_probes; j++) {
        int seen = 0;
        for (int k = 0; k < pc->n; k++) seen |= pc->angle[k] == run->probe_angle[j];
        if (!seen && pc->n < (int)(sizeof pc->angle / sizeof pc->angle[0])) pc->angle[pc->n++] = run->probe_angle[j];
    }
}

/* Run's peak inner strain at probe angle a [microstrain]; NaN where it has no such probe or
 * its peaks are not valid. */
static double peak_at(const hs_results_run *run, double a)
{
    if (!peaks_valid(run)) return (double)NAN;
    for (int j = 0; j < run->n_probes; j++)
        if (run->probe_angle[j] == a) return run->peak_inner[j] * 1e6;
    return (double)NAN;
}

/* v in a table cell of %.4g, "-" where none is recorded. */
static const char *cell(double v, char *out, size_t len)
{
    if (isfinite(v))
        snprintf(out, len, "%.4g", v);
    else
        snprintf(out, len, "-");
    return out;
}

static void print_table(const info_row *rows, size_t n)
{
    char h0[32], depth[32], speed[32];
    printf("%-20s %-12s %-15s %-16s %10s %-10s %7s %7s %7s %-5s  %s\n", "run", "status", "regime", "end event",
           "end [ms]", "flow", "h0[mm]", "h'[mm]", "V[m/s]", "hints", "peak inner strain [microstrain] at probe [deg]");
    for (size_t i = 0; i < n; i++) {
        const hs_results_run *run = &rows[i].run;
        if (rows[i].damaged) {
            printf("%-20s %-12s\n", run->name, "damaged");
            continue;
        }
        printf("%-20s %-12s %-15s %-16s %10.5g %-10s %7s %7s %7s %-5s ", run->name,
               or_dash(run->status != HS_RUN_STATUS_COUNT, hs_run_status_name(run->status)),
               or_dash(run->regime != HS_REGIME_COUNT, hs_regime_name(run->regime)),
               or_dash(run->end_event != HS_EVENT_COUNT, hs_event_name(run->end_event)), run->end_time * 1e3,
               or_dash(run->flow[0] != '\0', run->flow), cell(run->thickness * 1e3, h0, sizeof h0),
               cell(run->depth * 1e3, depth, sizeof depth), cell(run->velocity, speed, sizeof speed),
               rows[i].letters[0] ? rows[i].letters : "");
        for (int j = 0; j < run->n_probes; j++) {
            if (peaks_valid(run))
                printf(" %g:%.1f", run->probe_angle[j], run->peak_inner[j] * 1e6);
            else
                printf(" %g:-", run->probe_angle[j]);
        }
        printf("\n");
    }
}

/* The text fields of a row, as csv and json name them. */
static const char *const text_fields[] = {"name",     "status",     "regime", "end_event", "flow",
                                          "material", "integrator", "key",    "hints",     "hint_reasons"};

static const char *text_field(const info_row *row, int f)
{
    const hs_results_run *run = &row->run;
    switch (f) {
    case 0: return run->name;
    case 1: return row->damaged ? "damaged" : run->status != HS_RUN_STATUS_COUNT ? hs_run_status_name(run->status) : "";
    case 2: return !row->damaged && run->regime != HS_REGIME_COUNT ? hs_regime_name(run->regime) : "";
    case 3: return !row->damaged && run->end_event != HS_EVENT_COUNT ? hs_event_name(run->end_event) : "";
    case 4: return row->damaged ? "" : run->flow;
    case 5: return row->damaged ? "" : run->material;
    case 6: return row->damaged ? "" : run->integrator;
    case 7: return row->damaged ? "" : run->key;
    case 8: return row->damaged ? "" : row->hints;
    default: return row->damaged ? "" : row->reasons;
    }
}

/* The numeric fields, in their units (NaN: none). */
static const char *const number_fields[] = {"end_time_ms", "thickness_mm", "radius_mm",
                                            "depth_mm",    "velocity",     "modes"};

static double number_field(const info_row *row, int f)
{
    const hs_results_run *run = &row->run;
    if (row->damaged) return (double)NAN;
    switch (f) {
    case 0: return run->end_time * 1e3;
    case 1: return run->thickness * 1e3;
    case 2: return run->radius * 1e3;
    case 3: return run->depth * 1e3;
    case 4: return run->velocity;
    default: return run->modes >= 0 ? (double)run->modes : (double)NAN;
    }
}

/* The columns in order: name, status, regime, end_event, end_time_ms, flow, material, then the
 * numbers, integrator, key, then the peaks. Negative: a text field (-1 - index). */
static const int column_order[] = {-1, -2, -3, -4, 0, -5, -6, 1, 2, 3, 4, 5, -7, -8, -9, -10};
#define NCOLUMNS (sizeof column_order / sizeof column_order[0])

static void probe_name(double angle, char *out, size_t len) { snprintf(out, len, "peak_inner_%gdeg", angle); }

/* A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break. */
static void csv_text(const char *s)
{
    if (strpbrk(s, ",\"\r\n") == NULL) {
        fputs(s, stdout);
        return;
    }
    putchar('"');
    for (const char *p = s; *p; p++) {
        if (*p == '"') putchar('"');
        putchar(*p);
    }
    putchar('"');
}

/* 15 digits: 5.1 mm as 5.1, not the 5.1000000000000005 of its product by 1e3; NaN is an
 * empty field (csv) or null (json). */
static void number(double v, const char *none)
{
    if (isfinite(v))
        printf("%.15g", v);
    else
        fputs(none, stdout);
}

static void print_csv(const info_row *rows, size_t n, const probe_columns *pc)
{
    char name[64];
    for (size_t c = 0; c < NCOLUMNS; c++)
        printf("%s%s", c ? "," : "",
               column_order[c] < 0 ? text_fields[-1 - column_order[c]] : number_fields[column_order[c]]);
    for (int k = 0; k < pc->n; k++) {
        probe_name(pc->angle[k], name, sizeof name);
        printf(",%s", name);
    }
    printf("\n");
    for (size_t i = 0; i < n; i++) {
        for (size_t c = 0; c < NCOLUMNS; c++) {
            if (c) putchar(',');
            if (column_order[c] < 0)
                csv_text(text_field(&rows[i], -1 - column_order[c]));
            else
                number(number_field(&rows[i], column_order[c]), "");
        }
        for (int k = 0; k < pc->n; k++) {
            putchar(',');
            number(rows[i].damaged ? (double)NAN : peak_at(&rows[i].run, pc->angle[k]), "");
        }
        printf("\n");
    }
}

/* A JSON string: quotes, backslashes and control characters escaped. */
static void json_text(const char *s)
{
    putchar('"');
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            printf("\\%c", *p);
        else if (*p < 0x20)
            printf("\\u%04x", *p);
        else
            putchar(*p);
    }
    putchar('"');
}

static void print_json(const info_row *rows, size_t n, const probe_columns *pc)
{
    char name[64];
    printf("[");
    for (size_t i = 0; i < n; i++) {
        printf("%s\n  {", i ? "," : "");
        for (size_t c = 0; c < NCOLUMNS; c++) {
            const int f = column_order[c];
            printf("%s", c ? ", " : "");
            json_text(f < 0 ? text_fields[-1 - f] : number_fields[f]);
            printf(": ");
            if (f < 0)
                json_text(text_field(&rows[i], -1 - f));
            else
                number(number_field(&rows[i], f), "null");
        }
        for (int k = 0; k < pc->n; k++) {
            probe_name(pc->angle[k], name, sizeof name);
            printf(", \"%s\": ", name);
            number(rows[i].damaged ? (double)NAN : peak_at(&rows[i].run, pc->angle[k]), "null");
        }
        printf("}");
    }
    printf("%s]\n", n ? "\n" : "");
}

/* What the letters of the hints column mean, once, where a run has one. */
static void hint_legend(const info_row *rows, size_t n)
{
    unsigned seen = 0;
    for (size_t i = 0; i < n; i++)
        for (unsigned k = 0; k < HS_HINT_COUNT; k++)
            if (strchr(rows[i].letters, hint_letters[k])) seen |= 1u << k;
    if (seen == 0) return;
    printf("hints (docs/model.md, \"Validity hints\"; --format csv gives each run's reasons):");
    static const char *const what[HS_HINT_COUNT] = {"contact angle beyond 30 deg", "ovalisation beyond 10 % of R'",
                                                    "too few modes (mode tail above 0.03)",
                                                    "ended at the validity limit"};
    const char *sep = " ";
    for (unsigned k = 0; k < HS_HINT_COUNT; k++)
        if (seen & (1u << k)) {
            printf("%s%c %s", sep, hint_letters[k], what[k]);
            sep = "; ";
        }
    printf("\n");
}

int hs_cli_info(const char *path, hs_info_format format)
{
    hs_results *r;
    char msg[1024];
    if (hs_results_open(path, &r, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return 1;
    }
    const size_t n = hs_results_count(r);
    info_row *rows = calloc(n ? n : 1, sizeof *rows);
    if (rows == NULL) {
        hs_results_close(r);
        fprintf(stderr, "hydroshell: out of memory\n");
        return 1;
    }
    size_t by_status[HS_RUN_STATUS_COUNT + 1] = {0}, damaged = 0;
    probe_columns pc = {.n = 0};
    for (size_t i = 0; i < n; i++) {
        hs_results_run *run = &rows[i].run;
        if (hs_results_run_read(r, i, run, msg, sizeof msg) || hs_results_run_verify(r, i, msg, sizeof msg)) {
            fprintf(stderr, "hydroshell: %s\n", msg);
            rows[i].damaged = 1;
            damaged++;
            continue;
        }
        by_status[run->status]++;
        add_probes(&pc, run);
        judge(&rows[i]);
    }
    hs_results_close(r);
    if (format == HS_INFO_CSV) {
        print_csv(rows, n, &pc);
    } else if (format == HS_INFO_JSON) {
        print_json(rows, n, &pc);
    } else {
        print_table(rows, n);
        if (n == 0) {
            printf("%s holds no runs\n", path);
        } else {
            printf("%zu run%s:", n, n == 1 ? "" : "s");
            const char *sep = " ";
            for (int k = 0; k < HS_RUN_STATUS_COUNT; k++)
                if (by_status[k]) {
                    printf("%s%zu %s", sep, by_status[k], hs_run_status_name((hs_run_status)k));
                    sep = ", ";
                }
            if (damaged) printf("%s%zu damaged", sep, damaged);
            printf("\n");
            hint_legend(rows, n);
        }
    }
    free(rows);
    int status = damaged ? 1 : 0;
    /* the maps are the table's: csv and json hold the runs alone */
    if (format == HS_INFO_TABLE && hs_cli_maps(path)) status = 1;
    return status;
}

/* ---- maps ---- */

static void print_threshold(const hs_map_info *mi)
{
    char a[64], b[64];
    printf("  %-24s", mi->n_over ? mi->over[0] : "");
    for (int i = 1; i < mi->n_over; i++) printf(" %-20s", mi->over[i]);
    printf(" %-13s %-13s %5s  %-13s %s\n", "lower", "upper", "runs", "status", "the runs that bound it");
    for (size_t k = 0; k < mi->n_thresholds; k++) {
        const hs_map_threshold *t = &mi->thresholds[k];
        printf("  %-24s", mi->n_over ? hs_map_value_text(mi->over[0], t->over[0], a, sizeof a) : "");
        for (int i = 1; i < mi->n_over; i++) printf(" %-20s", hs_map_value_text(mi->over[i], t->over[i], a, sizeof a));
        const int have = !isnan(t->lower);
        printf(" %-13s %-13s %5d  %-13s", have ? hs_map_value_text(mi->axes[0], t->lower, a, sizeof a) : "-",
               have ? hs_map_value_text(mi->axes[0], t->upper, b, sizeof b) : "-", t->runs,
               hs_search_status_name(t->status));
        if (have) printf(" %s (%s), %s (%s)", t->lower_run, t->lower_regime, t->upper_run, t->upper_regime);
        printf("\n");
    }
}

int hs_cli_maps(const char *path)
{
    hs_map_info *maps;
    size_t n;
    char msg[1024];
    if (hs_results_maps(path, &maps, &n, msg, sizeof msg)) {
        fprintf(stderr, "hydroshell: %s\n", msg);
        return 1;
    }
    for (size_t i = 0; i < n; i++) {
        const hs_map_info *mi = &maps[i];
        printf("\nmap %s: %s of ", mi->name, mi->kind == HS_MAP_THRESHOLD ? "threshold" : "map");
        for (int j = 0; j < mi->n_axes; j++) printf("%s%s", j ? " x " : "", mi->axes[j]);
        if (mi->kind == HS_MAP_THRESHOLD) {
            char tol[64];
            printf(" by %s to %s", mi->method, hs_map_value_text(mi->axes[0], mi->tolerance, tol, sizeof tol));
        }
        for (int j = 0; j < mi->n_over; j++) printf("%s%s", j ? ", " : ", for every ", mi->over[j]);
        printf("; %s: %s\n", mi->kind == HS_MAP_THRESHOLD ? "one side" : "classes",
               mi->regimes[0] ? mi->regimes : "every regime its own");
        printf("  %s, %ld runs (a uniform %s: %.0f)", mi->status, mi->runs,
               mi->kind == HS_MAP_THRESHOLD ? "sweep at the tolerance" : "grid of the finest resolution",
               mi->uniform_runs);
        if (mi->kind == HS_MAP_ADAPTIVE)
            printf(", %d of %d levels, %zu boundary cells", mi->levels_done, mi->finest_level, mi->n_cells);
        if (mi->kind == HS_MAP_ADAPTIVE && mi->next_level_runs > 0)
            printf("; the cap stopped it before level %d, which needs %ld more runs", mi->levels_done + 1,
                   mi->next_level_runs);
        printf("\n  points:");
        for (int g = 0; g < HS_REGIME_COUNT; g++)
            if (mi->regime_count[g]) printf(" %ld %s", mi->regime_count[g], hs_regime_name((hs_regime)g));
        printf("\n");
        if (mi->hinted > 0) {
            printf("  validity hints at %ld of %zu points:", mi->hinted, mi->n_points);
            const char *sep = " ";
            for (unsigned b = 0; b < HS_HINT_COUNT; b++)
                if (mi->hint_count[b]) {
                    printf("%s%s %ld", sep, hs_hint_name((hs_hint)(1u << b)), mi->hint_count[b]);
                    sep = ", ";
                }
            printf(" (docs/model.md, \"Validity hints\")\n");
        }
        if (mi->kind == HS_MAP_THRESHOLD) print_threshold(mi);
    }
    hs_map_info_free(maps, n);
    return 0;
}

void hs_cli_check_maps(const hs_study *st)
{
    for (size_t i = 0; i < st->n_maps; i++) {
        const hs_map_spec *m = &st->maps[i];
        char a[64], b[64];
        printf("%s  %s:", i ? "" : "\nmaps:\n", m->name);
        hs_map_grid g;
        hs_map_grid_of(m, &g);
        const size_t lines = hs_map_lines(m);
        if (m->kind == HS_MAP_THRESHOLD) {
            const hs_map_axis *x = &m->axes[0];
            char c[64];
            printf(" threshold of %s from %s to %s to %s by %s", x->key,
                   hs_map_value_text(x->key, x->from, a, sizeof a), hs_map_value_text(x->key, x->to, b, sizeof b),
                   hs_map_value_text(x->key, m->tolerance, c, sizeof c), hs_search_method_name(m->method));
        } else {
            printf(" map of");
            for (int j = 0; j < m->n_axes; j++) {
                const hs_map_axis *x = &m->axes[j];
                printf("%s %s (%s to %s, %d points, %d levels)", j ? "," : "", x->key,
                       hs_map_value_text(x->key, x->from, a, sizeof a), hs_map_value_text(x->key, x->to, b, sizeof b),
                       x->n, x->levels);
            }
        }
        for (int j = 0; j < m->n_over; j++)
            printf("%s%s (%d values)", j ? ", " : ", for every ", m->over[j].key, m->over[j].n);
        printf("\n");
        if (m->kind == HS_MAP_THRESHOLD) {
            const int per = hs_search_bisection_steps(m->tolerance / fabs(m->axes[0].to - m->axes[0].from));
            printf("    %zu line%s; a bisection takes %d runs a line, %zu in all", lines, lines == 1 ? "" : "s", per,
                   (size_t)per * lines);
        } else {
            long coarse = 1;
            double uniform = 1.0;
            for (int j = 0; j < g.d; j++) coarse *= g.n[j], uniform *= (double)(hs_map_extent(&g, j) + 1);
            printf("    coarse grid %ld runs; the uniform grid of the finest resolution %.0f runs", coarse, uniform);
        }
        if (m->max_runs) printf("; at most %ld runs", m->max_runs);
        printf("\n");
    }
}
