/* A config file's `maps`: what the reader makes of a threshold and an adaptive map (values in
 * SI, levels from a resolution, the default regimes, run names, the case of a point), and every
 * error it promises, each at its file:line; and that `check` refuses every map that `run` would
 * (hs_map_spec_check against the run path's own starts). Expected values are worked by hand. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "config_files.h"
#include "harness.h"
#include "hydroshell/io.h"
#include "hydroshell/map_spec.h"

static const char *const GOOD =
    "defaults = { shell = { material = \"aluminium\"; }; model = { modes = 12; }; };\n"
    "runs = ( { name = \"one\"; } );\n"
    "maps = (\n"
    "  { name = \"thr\"; model = { modes = 20; };\n"
    "    threshold = { key = \"shell.thickness\"; from = \"0.5 mm\"; to = \"3 mm\"; tolerance = \"10 um\"; };\n"
    "    over = ( { key = \"water.depth\"; values = [\"10 mm\", \"25 mm\", \"4 cm\"]; },\n"
    "             { key = \"impact.motion\"; values = [\"free\", \"constant_velocity\"]; } );\n"
    "    method = \"secant\"; max_runs = 300; },\n"
    "  { name = \"grid\";\n"
    "    map = ( { key = \"shell.thickness\"; from = \"1 mm\"; to = \"3 mm\"; steps = 5; resolution = \"0.1 mm\"; },\n"
    "            { key = \"impact.velocity\"; from = \"0.5 m/s\"; to = \"4 m/s\"; steps = 3; } );\n"
    "    levels = 2; regimes = [\"fluid_capture\"];\n"
    "    over = ( { key = \"model.modes\"; from = 25; to = 35; steps = 2; } ); }\n"
    ");\n";

static void good(ht *t)
{
    char msg[1024] = "";
    hs_study *s = load(GOOD, msg, sizeof msg);
    if (!ht_check(t, s != NULL, "a file with a threshold and a map loads (%s)", msg)) return;
    ht_check(t, s->n == 1 && s->n_maps == 2, "one run and two maps (%zu, %zu)", s->n, s->n_maps);
    const hs_map_spec *a = &s->maps[0], *b = &s->maps[1];
    ht_check(t,
             a->kind == HS_MAP_THRESHOLD && strcmp(a->axes[0].key, "shell.thickness") == 0 &&
                 strcmp(a->axes[0].unit, "m") == 0 && a->n_axes == 1,
             "the threshold's key and its SI unit");
    ht_close(t, a->axes[0].from, 5e-4, 1e-14, 1, "threshold from 0.5 mm in m");
    ht_close(t, a->axes[0].to, 3e-3, 1e-14, 1, "threshold to 3 mm in m");
    ht_close(t, a->tolerance, 1e-5, 1e-12, 1, "tolerance 10 um in m");
    ht_check(t, a->method == HS_SEARCH_SECANT && a->max_runs == 300, "method secant, max_runs 300");
    ht_check(t, a->regimes == (1u << HS_REGIME_BOTTOM_CENTRE | 1u << HS_REGIME_FLUID_CAPTURE),
             "a threshold's default side: reaching the bottom (bottom_centre, fluid_capture)");
    ht_check(t, a->n_over == 2 && a->over[0].n_values == 3 && a->over[1].n == 2 && hs_map_lines(a) == 6,
             "two over axes: 3 depths x 2 motions = 6 lines");
    ht_close(t, a->over[0].values[2], 0.04, 1e-14, 1, "over value \"4 cm\" in m");
    ht_check(t, a->over[1].values[1] == HS_MOTION_CONSTANT_VELOCITY, "an enumerated over value is its index");
    ht_check(t, a->base.params.modes == 20 && a->base.params.modes != s->cases[0].params.modes,
             "the map's own settings apply to its runs only (modes 20, the run 12)");
    ht_close(t, a->base.params.youngs_modulus, 71e9, 0, 1, "the material fills E in a map's base case");
    char name[HS_NAME_MAX];
    hs_map_threshold_name(a, 5, 7, name, sizeof name);
    ht_check(t, strcmp(name, "thr_005_07") == 0, "threshold run names <map>_<line>_<step> (%s)", name);
    hs_case c;
    const double h0 = 1.234e-3;
    hs_map_case(a, &h0, 5, name, &c);
    ht_check(t,
             c.params.thickness == h0 && c.params.depth == 0.04 && c.model.motion == HS_MOTION_CONSTANT_VELOCITY &&
                 strcmp(c.name, name) == 0,
             "the case of line 5 (the last depth, the second motion) at h0 1.234 mm");
    ht_close(t, hs_map_axis_at(&a->axes[0], 0.25), 5e-4 + 0.25 * 2.5e-3, 1e-14, 1, "u = 0.25 of the threshold's range");

    ht_check(t, b->kind == HS_MAP_ADAPTIVE && b->n_axes == 2 && b->n_over == 1, "the map: two axes, one over axis");
    /* coarse spacing 0.5 mm halved to 0.0625 <= 0.1 mm: 3 levels; the other axis takes `levels` */
    ht_check(t, b->axes[0].levels == 3 && b->axes[1].levels == 2,
             "levels: 3 from the resolution (0.5 mm / 2^3 <= 0.1 mm), 2 from `levels` (%d, %d)", b->axes[0].levels,
             b->axes[1].levels);
    ht_check(t, b->regimes == 1u << HS_REGIME_FLUID_CAPTURE && b->max_runs == 0, "regimes [fluid_capture], no cap");
    hs_map_grid g;
    hs_map_grid_of(b, &g);
    ht_check(t, g.d == 3 && hs_map_extent(&g, 0) == 32 && hs_map_extent(&g, 1) == 8 && g.slice[2] && g.n[2] == 2,
             "its lattice: 33 x 9 points, the modes a slice of 2");
    const int idx[3] = {32, 3, 1};
    hs_map_point_name(b, idx, name, sizeof name);
    ht_check(t, strcmp(name, "grid_32_3_1") == 0, "map run names <map>_<indices> (%s)", name);
    ht_close(t, hs_map_coordinate(b, 1, 3), 0.5 + 3.5 * 3.0 / 8.0, 1e-14, 1, "lattice index 3 of 8 in V");
    ht_check(t, hs_map_coordinate(b, 2, 1) == 35.0, "over index 1: 35 modes");
    double x[2] = {2e-3, 1.0};
    hs_map_case(b, x, 1, name, &c);
    ht_check(t, c.params.modes == 35 && c.params.thickness == 2e-3 && c.params.velocity == 1.0,
             "the case of a map point sets its axes and its slice");
    hs_study_free(s);

    /* a file with maps only has no runs of its own */
    s = load("maps = ( { name = \"m\"; threshold = { key = \"water.depth\"; from = \"5 mm\"; to = \"50 mm\";\n"
             "  tolerance = \"1 mm\"; }; } );\n",
             msg, sizeof msg);
    ht_check(t, s && s->n == 0 && s->n_maps == 1, "a file with only maps: no runs, one map (%s)", s ? "" : msg);
    hs_study_free(s);
}

static void errors(ht *t)
{
    const char *pre = "defaults = { model = { modes = 6; }; };\n";
    char text[2048];
#define MAP(body) (snprintf(text, sizeof text, "%smaps = (\n%s\n);\n", pre, body), text)
    expect_error(t, "neither threshold nor map", MAP("  { name = \"m\"; }"), 3, "needs one of `threshold`", NULL);
    expect_error(t, "an unknown member",
                 MAP("  { name = \"m\"; map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 2; } );\n"
                     "    level = 2; }"),
                 4, "unknown key 'level'", "levels");
    expect_error(
        t, "a threshold over an integer key",
        MAP("  { name = \"m\";\n    threshold = { key = \"model.modes\"; from = 5; to = 10; tolerance = 1; }; }"), 4,
        "model.modes", "not a real-valued key");
    expect_error(t, "an unknown over key",
                 MAP("  { name = \"m\"; threshold = { key = \"shell.thickness\"; from = \"1 mm\"; to = \"2 mm\"; "
                     "tolerance = \"0.1 mm\"; };\n"
                     "    over = ( { key = \"water.dept\"; values = [\"1 mm\"]; } ); }"),
                 4, "water.dept", "water.depth");
    expect_error(
        t, "no tolerance",
        MAP("  { name = \"m\";\n    threshold = { key = \"shell.thickness\"; from = \"1 mm\"; to = \"2 mm\"; }; }"), 4,
        "needs a `tolerance`", NULL);
    expect_error(t, "a tolerance above the range",
                 MAP("  { name = \"m\"; threshold = { key = \"shell.thickness\"; from = \"1 mm\"; to = \"2 mm\";\n"
                     "    tolerance = \"2 mm\"; }; }"),
                 4, "`tolerance` must lie", NULL);
    expect_error(t, "a tolerance of the wrong dimension",
                 MAP("  { name = \"m\"; threshold = { key = \"shell.thickness\"; from = \"1 mm\"; to = \"2 mm\";\n"
                     "    tolerance = \"2 m/s\"; }; }"),
                 4, "is not a length", NULL);
    expect_error(t, "a map axis of one step",
                 MAP("  { name = \"m\"; levels = 1;\n    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02;\n    "
                     "steps = 1; } ); }"),
                 5, "`steps` must lie in [2", NULL);
    expect_error(
        t, "no levels and no resolution",
        MAP("  { name = \"m\";\n    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 3; } ); }"), 4,
        "needs a `resolution`", "levels");
    expect_error(
        t, "a resolution on a log axis",
        MAP("  { name = \"m\"; map = ( { key = \"water.depth\"; from = 0.01; to = 0.1; steps = 3; spacing = \"log\";\n"
            "    resolution = 0.001; } ); }"),
        4, "linear axis", NULL);
    /* the sweeps' reader's rule, the same function: before, a map's non-string spacing was
     * taken silently as linear */
    expect_error(t, "a map axis's spacing not a string",
                 MAP("  { name = \"m\"; levels = 1;\n"
                     "    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 2; spacing = 1; } ); }"),
                 4, "`spacing`", "not an integer");
    expect_error(
        t, "an unknown regime",
        MAP("  { name = \"m\"; levels = 1; map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 2; } );\n"
            "    regimes = [\"bottom\"]; }"),
        4, "not a regime", "bottom_centre");
    expect_error(
        t, "failed on a threshold's side",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    regimes = [\"bottom_centre\", \"failed\"]; }"),
        4, "tells neither side", NULL);
    expect_error(
        t, "method in a map",
        MAP("  { name = \"m\"; levels = 1; map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 2; } );\n"
            "    method = \"secant\"; }"),
        4, "`method` belongs to a threshold", NULL);
    expect_error(
        t, "an unknown method",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    method = \"newton\"; }"),
        4, "bisection, secant", NULL);
    expect_error(
        t, "levels in a threshold",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    levels = 3; }"),
        4, "`levels` belongs to a `map`", NULL);
    expect_error(
        t, "an axis twice",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    over = ( { key = \"water.depth\"; values = [0.01]; } ); }"),
        4, "water.depth is an axis twice", NULL);
    expect_error(
        t, "duplicate map names",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; }; },\n"
            "  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; }; }"),
        4, "duplicate map name 'm'", NULL);
    expect_error(
        t, "a map named like a sweep's runs",
        "sweeps = ( { name = \"h0\"; vary = \"model.modes\"; values = [5, 6]; } );\nmaps = (\n"
        "  { name = \"h0\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; }; }\n);\n",
        3, "like run 'h0_000'", NULL);
    expect_error(t, "a corner the owner's check refuses, at the line of `to`",
                 MAP("  { name = \"m\"; shell = { radius = \"10 mm\"; }; water = { depth = \"5 mm\"; };\n"
                     "    threshold = { key = \"shell.thickness\"; from = \"1 mm\";\n      to = \"20 mm\"; tolerance = "
                     "\"1 mm\"; }; }"),
                 5, "run 'm_000_01'", "smaller than the radius");
    expect_error(
        t, "an over value the owner refuses",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    over = ( { key = \"shell.poisson_ratio\";\n      values = [0.3, 0.7]; } ); }"),
        5, "run 'm_001_00'", "poisson_ratio");
    expect_error(
        t, "an unknown enumerated over value",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    over = ( { key = \"impact.motion\"; values = [\"held\"]; } ); }"),
        4, "unknown value \"held\"", "constant_velocity");
    expect_error(
        t, "a batch-wide key in a map",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    output = { file = \"x.h5\"; }; }"),
        4, "whole batch", NULL);
    expect_error(
        t, "a non-positive run cap",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    max_runs = 0; }"),
        4, "`max_runs` must be a positive integer", NULL);
    expect_error(t, "maps not a list", "maps = { name = \"m\"; };\n", 1, "'maps' must be a list", NULL);
    expect_error(t, "a misspelt top-level key", "map = ( );\n", 1, "did you mean 'maps'", NULL);
#undef MAP
}

/* What `run` refused after writing an empty results file, each refused by `check` at the line
 * of the member at fault, with the numbers. */
static void run_refusals(ht *t)
{
    const char *pre = "defaults = { model = { modes = 6; }; };\n";
    char text[2048];
#define MAP(body) (snprintf(text, sizeof text, "%smaps = (\n%s\n);\n", pre, body), text)
    expect_error(t, "levels past 2^24 intervals",
                 MAP("  { name = \"m\"; levels = 16;\n"
                     "    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 1000; } ); }"),
                 3, "65470464 intervals", "`levels`");
    expect_error(t, "a resolution past 2^24 intervals, at the line of `resolution`",
                 MAP("  { name = \"m\";\n    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 1000;\n"
                     "      resolution = 5e-10; } ); }"),
                 5, "axis water.depth", "at most 16777216");
    expect_error(
        t, "a threshold with max_runs = 1",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    max_runs = 1; }"),
        4, "`max_runs` = 1 leaves fewer than 2 runs", NULL);
    expect_error(
        t, "a threshold whose max_runs leaves its 3 lines 1 run each",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; };\n"
            "    over = ( { key = \"shell.thickness\"; values = [\"3 mm\", \"4 mm\", \"5 mm\"]; } );\n"
            "    max_runs = 5; }"),
        5, "its 3 lines", "at least 6");
    expect_error(
        t, "max_runs below the coarse grid",
        MAP("  { name = \"m\"; levels = 1; map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 5; "
            "} );\n    max_runs = 4; }"),
        4, "the coarse grid has 5 points, more than the cap of 4 runs", "`max_runs`");
    expect_error(t, "a coarse grid of 1e10 points",
                 MAP("  { name = \"m\"; levels = 0;\n"
                     "    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 100000; },\n"
                     "            { key = \"impact.velocity\"; from = 1.0; to = 4.0; steps = 100000; } ); }"),
                 4, "10000000000 points", "at most 100000");
    expect_error(t, "a coarse grid of 1e20 points, counted without overflow",
                 MAP("  { name = \"m\"; levels = 0;\n"
                     "    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 100000; },\n"
                     "            { key = \"impact.velocity\"; from = 1.0; to = 4.0; steps = 100000; },\n"
                     "            { key = \"shell.thickness\"; from = 0.001; to = 0.003; steps = 100000; },\n"
                     "            { key = \"shell.density\"; from = 2000.0; to = 8000.0; steps = 100000; } ); }"),
                 4, "100000000000000000000 points", "`steps`");
    expect_error(t, "a coarse grid over the cap through its over axis",
                 MAP("  { name = \"m\"; levels = 1;\n"
                     "    map = ( { key = \"water.depth\"; from = 0.01; to = 0.02; steps = 2000; } );\n"
                     "    over = ( { key = \"impact.velocity\"; from = 1.0; to = 4.0; steps = 60; } ); }"),
                 4, "120000 points", "at most 100000");
    expect_error(
        t, "a threshold of 1e20 lines, counted without overflow",
        MAP("  { name = \"m\"; threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = 0.001; "
            "};\n"
            "    over = ( { key = \"impact.velocity\"; from = 1.0; to = 4.0; steps = 100000; },\n"
            "             { key = \"shell.thickness\"; from = 0.001; to = 0.003; steps = 100000; },\n"
            "             { key = \"shell.density\"; from = 2000.0; to = 8000.0; steps = 100000; },\n"
            "             { key = \"water.density\"; from = 900.0; to = 1100.0; steps = 100000; } ); }"),
        4, "100000000000000000000 points", "`over`");
#undef MAP
}

/* A run-path stand-in for the evaluations: the map got past its checks. */
#define PASSED 99
static int stop_search(void *ctx, size_t n, const hs_search_point *p, hs_search_outcome *out)
{
    (void)ctx, (void)n, (void)p, (void)out;
    return PASSED;
}
static int stop_map(void *ctx, size_t n, hs_map_point *p)
{
    (void)ctx, (void)n, (void)p;
    return PASSED;
}

/* Whether the run path gets to its first batch with map m: the adaptive map's own start, or
 * the threshold's cap shared out over its lines as hs_study_run does (fewer than 2 a line is
 * refused) and the search's start. NULL lines: more than the run path could allocate. */
static int run_path_accepts(const hs_map_spec *m)
{
    char msg[256] = "";
    if (m->kind == HS_MAP_ADAPTIVE) {
        hs_map_grid g;
        hs_map_grid_of(m, &g);
        hs_map_result res;
        const int s = hs_adaptive_map(&g, stop_map, NULL, &res, msg, sizeof msg);
        hs_map_result_free(&res);
        return s == PASSED;
    }
    const size_t lines = hs_map_lines(m);
    long steps = HS_SEARCH_STEPS_MAX;
    if (m->max_runs > 0 && m->max_runs / (long)lines < steps) steps = m->max_runs / (long)lines;
    if (steps < 2) return 0;
    const hs_search_options o = {.method = m->method,
                                 .tolerance = m->tolerance / fabs(m->axes[0].to - m->axes[0].from),
                                 .max_steps = (int)steps};
    hs_search_line *l = calloc(lines, sizeof *l);
    const int s = l ? hs_threshold_search(lines, &o, stop_search, NULL, l, msg, sizeof msg) : HS_ENOMEM;
    free(l);
    return s == PASSED;
}

/* Points log-uniform in [lo, hi], an end now and then. */
static int rand_points(ht_rng *r, int lo, int hi)
{
    const double u = ht_uniform(r, 0.0, 1.0);
    if (u < 0.1) return lo;
    if (u < 0.15) return hi;
    return (int)fmin(hi, floor(exp(ht_uniform(r, log(lo), log1p(hi)))));
}

static void random_spec(ht_rng *r, hs_map_spec *m, int small)
{
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "m");
    m->kind = ht_uniform(r, 0.0, 1.0) < 0.5 ? HS_MAP_THRESHOLD : HS_MAP_ADAPTIVE;
    double coarse = 1.0;
    if (m->kind == HS_MAP_THRESHOLD) {
        m->n_axes = 1;
        m->axes[0] = (hs_map_axis){.n = 2, .from = 0.01, .to = 0.02};
        m->tolerance = 0.01 * exp2(-ht_uniform(r, 0.05, 40.0));
        m->method = ht_uniform(r, 0.0, 1.0) < 0.5 ? HS_SEARCH_BISECTION : HS_SEARCH_SECANT;
    } else {
        m->n_axes = small ? 1 + (int)ht_uniform(r, 0.0, 3.0) : 1 + (int)ht_uniform(r, 0.0, 4.0);
        const int levels = small ? (int)ht_uniform(r, 0.0, 17.0) : (int)ht_uniform(r, 0.0, 22.0);
        for (int i = 0; i < m->n_axes; i++) {
            m->axes[i] = (hs_map_axis){.n = rand_points(r, 2, 100000), .from = 0.0, .to = 1.0, .levels = levels};
            coarse *= m->axes[i].n;
        }
    }
    m->n_over = small ? (int)ht_uniform(r, 0.0, 3.0) : (int)ht_uniform(r, 0.0, HS_MAP_AXES_MAX - m->n_axes + 1.0);
    for (int i = 0; i < m->n_over; i++) {
        m->over[i] = (hs_map_axis){.n = small ? 1 + (int)ht_uniform(r, 0.0, 4.0) : rand_points(r, 1, 100000)};
        coarse *= m->over[i].n;
    }
    /* no cap, or one about the coarse grid (two runs a line for a threshold) */
    const double want = m->kind == HS_MAP_THRESHOLD ? 2.0 * coarse : coarse;
    const double u = ht_uniform(r, 0.0, 1.0);
    if (u < 0.3)
        m->max_runs = 0;
    else if (u < 0.5)
        m->max_runs = (long)fmin(2e9, want);
    else if (u < 0.6)
        m->max_runs = (long)fmax(1.0, fmin(2e9, want - 1.0));
    else
        m->max_runs = (long)fmin(2e9, fmax(1.0, floor(want * exp(ht_uniform(r, -2.0, 2.0)))));
}

/* hs_map_spec_check refuses exactly what the run path refuses (the run path taken for real:
 * the adaptive map's start, the threshold's cap shared out and the search's start), over
 * random specs and the edges of each limit; past HS_MAP_COARSE_MAX lines, where the run path
 * would only fail to allocate, it refuses too. */
static void spec_check_agrees(ht *t)
{
    ht_rng r = {20261224};
    int disagree = 0, refused = 0, n = 0;
    hs_map_spec m;
    for (int k = 0; k < 1500; k++, n++) {
        random_spec(&r, &m, 0);
        char msg[512] = "";
        const int ok = hs_map_spec_check(&m, NULL, NULL, msg, sizeof msg) == HS_SUCCESS;
        refused += !ok;
        double lines = 1.0;
        for (int i = 0; i < m.n_over; i++) lines *= m.over[i].n;
        const int want = m.kind == HS_MAP_THRESHOLD && lines > HS_MAP_COARSE_MAX ? 0 : run_path_accepts(&m);
        if (ok != want && disagree++ < 5)
            printf("  disagree: kind %d, axes %d (n %d, levels %d), over %d, lines %.0f, max_runs %ld: %s\n", m.kind,
                   m.n_axes, m.axes[0].n, m.axes[0].levels, m.n_over, lines, m.max_runs, msg);
        if (!ok && strncmp(msg, "map 'm'", 7) != 0 && disagree++ < 5) printf("  unnamed refusal: %s\n", msg);
    }
    /* the edges: 2^24 intervals, HS_MAP_COARSE_MAX points, a cap of the coarse grid, 2 runs a line */
    static const struct {
        int kind, n0, levels, n1;
        long max_runs;
        int ok;
    } edge[] = {{HS_MAP_ADAPTIVE, 257, 16, 0, 0, 1},    {HS_MAP_ADAPTIVE, 258, 16, 0, 0, 0},
                {HS_MAP_ADAPTIVE, 2, 20, 0, 0, 1},      {HS_MAP_ADAPTIVE, 2, 21, 0, 0, 0},
                {HS_MAP_ADAPTIVE, 1000, 0, 100, 0, 1},  {HS_MAP_ADAPTIVE, 1001, 0, 100, 0, 0},
                {HS_MAP_ADAPTIVE, 50, 3, 20, 1000, 1},  {HS_MAP_ADAPTIVE, 50, 3, 20, 999, 0},
                {HS_MAP_THRESHOLD, 0, 0, 100000, 0, 1}, {HS_MAP_THRESHOLD, 0, 0, 100001, 0, 0},
                {HS_MAP_THRESHOLD, 0, 0, 30, 60, 1},    {HS_MAP_THRESHOLD, 0, 0, 30, 59, 0},
                {HS_MAP_THRESHOLD, 0, 0, 1, 2, 1},      {HS_MAP_THRESHOLD, 0, 0, 1, 1, 0}};
    for (size_t e = 0; e < sizeof edge / sizeof edge[0]; e++, n++) {
        memset(&m, 0, sizeof m);
        snprintf(m.name, sizeof m.name, "m");
        m.kind = (hs_map_kind)edge[e].kind;
        m.n_axes = 1;
        m.axes[0] = edge[e].kind == HS_MAP_THRESHOLD
                        ? (hs_map_axis){.n = 2, .from = 0.01, .to = 0.02}
                        : (hs_map_axis){.n = edge[e].n0, .to = 1.0, .levels = edge[e].levels};
        m.tolerance = 0.001;
        if (edge[e].n1) m.n_over = 1, m.over[0] = (hs_map_axis){.n = edge[e].n1};
        m.max_runs = edge[e].max_runs;
        char msg[512] = "";
        const int ok = hs_map_spec_check(&m, NULL, NULL, msg, sizeof msg) == HS_SUCCESS;
        const int want = edge[e].n1 > HS_MAP_COARSE_MAX ? 0 : run_path_accepts(&m);
        if ((ok != want || ok != edge[e].ok) && disagree++ < 10)
            printf("  edge %zu: the check %s, the run path %s, expected %s: %s\n", e, ok ? "accepts" : "refuses",
                   want ? "accepts" : "refuses", edge[e].ok ? "accepted" : "refused", msg);
    }
    ht_check(t, disagree == 0 && refused > 100 && refused < n - 100,
             "hs_map_spec_check accepts exactly what the run path accepts: %d random and edge specs, %d refused, "
             "%d disagreements",
             n, refused, disagree);
}

/* The config as text of a spec random_spec(small) made, with real keys (corners valid), which
 * it gives the spec's axes too. */
static void spec_text(hs_map_spec *m, char *text, size_t len)
{
    static const char *const keys[] = {"water.depth", "impact.velocity", "shell.thickness"};
    static const double lo[] = {0.01, 1.0, 0.001}, hi[] = {0.04, 4.0, 0.003};
    for (int i = 0; i < m->n_axes; i++) snprintf(m->axes[i].key, sizeof m->axes[i].key, "%s", keys[i]);
    for (int i = 0; i < m->n_over; i++)
        snprintf(m->over[i].key, sizeof m->over[i].key, "%s", i == 0 ? "model.modes" : "impact.motion");
    size_t u = (size_t)snprintf(text, len, "defaults = { model = { modes = 6; }; };\nmaps = (\n  { name = \"m\";\n");
    if (m->kind == HS_MAP_THRESHOLD) {
        u += (size_t)snprintf(text + u, len - u,
                              "    threshold = { key = \"water.depth\"; from = 0.01; to = 0.02; tolerance = %.17g; };\n"
                              "    method = \"%s\";\n",
                              m->tolerance, hs_search_method_name(m->method));
    } else {
        u += (size_t)snprintf(text + u, len - u, "    levels = %d;\n    map = (\n", m->axes[0].levels);
        for (int i = 0; i < m->n_axes; i++)
            u +=
                (size_t)snprintf(text + u, len - u, "      { key = \"%s\"; from = %.17g; to = %.17g; steps = %d; }%s\n",
                                 keys[i], lo[i], hi[i], m->axes[i].n, i + 1 < m->n_axes ? "," : "");
        u += (size_t)snprintf(text + u, len - u, "    );\n");
    }
    if (m->n_over) {
        u += (size_t)snprintf(text + u, len - u, "    over = (\n");
        for (int i = 0; i < m->n_over; i++) {
            u += (size_t)snprintf(text + u, len - u, "      { key = \"%s\"; values = [",
                                  i == 0 ? "model.modes" : "impact.motion");
            for (int j = 0; j < m->over[i].n; j++)
                u += i == 0 ? (size_t)snprintf(text + u, len - u, "%s%d", j ? ", " : "", 6 + j)
                            : (size_t)snprintf(text + u, len - u, "%s\"%s\"", j ? ", " : "",
                                               j % 2 ? "constant_velocity" : "free");
            u += (size_t)snprintf(text + u, len - u, "]; }%s\n", i + 1 < m->n_over ? "," : "");
        }
        u += (size_t)snprintf(text + u, len - u, "    );\n");
    }
    if (m->max_runs) u += (size_t)snprintf(text + u, len - u, "    max_runs = %ld;\n", m->max_runs);
    snprintf(text + u, len - u, "  }\n);\n");
}

/* `check` (the config reader) accepts a map exactly when hs_map_spec_check does, and refuses it
 * with that function's words at a line of the file: random specs whose other members are all
 * valid, so that only the run path's refusals can refuse them. */
static void check_agrees(ht *t)
{
    ht_rng r = {424242};
    int disagree = 0, refused = 0, n = 0;
    for (; n < 300; n++) {
        hs_map_spec m;
        random_spec(&r, &m, 1);
        if (m.n_over == 2) m.over[1].n = m.over[1].n > 2 ? 2 : m.over[1].n; /* impact.motion: 2 values */
        if (m.kind == HS_MAP_ADAPTIVE)
            for (int i = 0; i < m.n_axes; i++) m.axes[i].levels = m.axes[0].levels; /* one `levels` */
        static char text[4096];
        spec_text(&m, text, sizeof text);
        char why[512] = "", msg[1024] = "";
        const int want = hs_map_spec_check(&m, NULL, NULL, why, sizeof why) == HS_SUCCESS;
        hs_study *s = load(text, msg, sizeof msg);
        const int ok = s != NULL;
        hs_study_free(s);
        refused += !ok;
        const int same = ok == want && (ok || (strstr(msg, "m.cfg:") && strstr(msg, why)));
        if (!same && disagree++ < 5)
            printf("  disagree (the function %s): %s\n%s", want ? "accepts" : "refuses", msg, text);
    }
    ht_check(t, disagree == 0 && refused > 30 && refused < n - 30,
             "check accepts a map exactly when hs_map_spec_check does, with its message at a line of the file: "
             "%d random specs, %d refused, %d disagreements",
             n, refused, disagree);
}

/* Every member of a map and of its axes is documented in docs/config.md's "Maps" section. */
static void documented(ht *t, const char *doc)
{
    FILE *f = fopen(doc, "r");
    ht_check(t, f != NULL, "docs/config.md opens (%s)", doc);
    if (f == NULL) return;
    static char text[1 << 17];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    const char *sec = strstr(text, "\n## Maps");
    if (!ht_check(t, sec != NULL, "docs/config.md has a \"Maps\" section")) return;
    static const char *const members[] = {"name",   "threshold", "map",        "over",   "method",    "regimes",
                                          "levels", "max_runs",  "key",        "from",   "to",        "tolerance",
                                          "steps",  "spacing",   "resolution", "values", "bisection", "secant"};
    int missing = 0;
    for (size_t i = 0; i < sizeof members / sizeof members[0]; i++) {
        char tick[64];
        snprintf(tick, sizeof tick, "`%s`", members[i]);
        if (!strstr(sec, tick)) {
            printf("  undocumented: %s\n", members[i]);
            missing++;
        }
    }
    ht_check(t, missing == 0, "every member of a map is documented in docs/config.md, \"Maps\" (%d missing)", missing);
}

int main(int argc, char **argv)
{
    ht t = {0, 0};
    snprintf(cfg_dir, sizeof cfg_dir, "/tmp/hs_maps_XXXXXX");
    if (!mkdtemp(cfg_dir)) return 1;
    cfg_name = "m.cfg";
    good(&t);
    errors(&t);
    run_refusals(&t);
    spec_check_agrees(&t);
    check_agrees(&t);
    if (argc > 1) documented(&t, argv[1]);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", cfg_dir);
    if (system(cmd) != 0) printf("note: could not remove %s\n", cfg_dir);
    return ht_finish(&t, "config_maps");
}
