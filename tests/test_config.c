/* Config files: units (UDUNITS-2), layering, sweeps, and every error the reader promises,
 * each with its file:line. Expected values are worked by hand from the SI definitions. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config/units.h"
#include "config_files.h"
#include "harness.h"
#include "hydroshell/io.h"
#include "study/config_keys.h"

#define PI HS_PI

/* The options a run of c will use: converted and resolved as hs_run does. */
static hs_run_options resolved(const hs_case *c)
{
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    hs_case_setup(c, &nd, &ro, &dt, snaps, NULL, NULL, 0);
    hs_run_options_resolve(&ro, &nd, &c->model);
    return ro;
}

static void units(ht *t)
{
    hs_units *u;
    char msg[256];
    if (!ht_check(t, hs_units_alloc(&u, msg, sizeof msg) == HS_SUCCESS, "UDUNITS-2 database loads (%s)", msg)) return;
    static const struct {
        const char *text, *si;
        double want;
    } ok[] = {{"5.1 mm", "m", 5.1e-3},      {"156mm", "m", 0.156},
              {"206 GPa", "Pa", 206e9},     {"8067 kg/m3", "kg/m3", 8067.0},
              {"1 g/cm3", "kg/m3", 1000.0}, {"3.5 m/s", "m/s", 3.5},
              {"36 km/h", "m/s", 10.0},     {"10 deg", "rad", PI / 18},
              {"0 deg", "rad", 0.0},        {"-30 deg", "rad", -PI / 6},
              {"0.5", "rad", 0.5},          {"2 ms", "s", 2e-3},
              {"1e-3", "1", 1e-3},          {"25 um", "m", 25e-6},
              {" 7 mm ", "m", 7e-3}};
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        double v = (double)NAN;
        const int s = hs_units_parse(u, ok[i].text, ok[i].si, &v, msg, sizeof msg);
        char what[96];
        snprintf(what, sizeof what, "\"%s\" in %s", ok[i].text, ok[i].si);
        if (s)
            ht_check(t, 0, "%s parses (%s)", what, msg);
        else
            ht_close(t, v, ok[i].want, 1e-14, 1e-300, what);
    }
    static const struct {
        const char *text, *si, *frag;
    } bad[] = {{"5.1 mm", "Pa", "is not a pressure"}, {"5.1", "m", "is not a length"},
               {"3.5 m", "m/s", "is not a speed"},    {"mm", "m", "does not start with a number"},
               {"5 furlongz", "m", "unknown unit"},   {"10 deg", "m", "is not a length"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        double v;
        msg[0] = '\0';
        const int s = hs_units_parse(u, bad[i].text, bad[i].si, &v, msg, sizeof msg);
        ht_check(t, s == HS_EINVAL && strstr(msg, bad[i].frag), "\"%s\" as %s is refused: %s", bad[i].text, bad[i].si,
                 msg);
    }
    hs_units_free(u);
}

static void layering(ht *t)
{
    char msg[1024] = "";
    hs_study *s =
        load("defaults = {\n"
             "  shell = { material = \"gfp\"; thickness = \"2 mm\"; };\n"
             "  water = { depth = \"10 mm\"; };\n"
             "  impact = { velocity = \"1.5 m/s\"; };\n"
             "  solver = { time_step_nd = 5e-4; end_time = \"30 ms\"; };\n"
             "  output = { file = \"x.h5\"; probe_angles = [\"0 deg\", \"15 deg\"]; };\n"
             "};\n"
             "runs = (\n"
             "  { name = \"a\"; },\n"
             "  { name = \"b\"; shell = { youngs_modulus = \"5 GPa\"; }; solver = { time_step = \"2 us\"; }; },\n"
             "  { name = \"c\"; shell = { material = \"steel\"; }; model = { modes = 30; structure = \"rigid\"; }; }\n"
             ");\n",
             msg, sizeof msg);
    if (!ht_check(t, s != NULL, "layered config loads (%s)", msg)) return;
    ht_check(t, s->n == 3, "three runs (%zu)", s->n);
    ht_check(t, s->output_file && strcmp(s->output_file, "x.h5") == 0, "output.file read from defaults");
    const hs_case *a = hs_study_find(s, "a"), *b = hs_study_find(s, "b"), *c = hs_study_find(s, "c");
    if (!ht_check(t, a && b && c, "runs found by name")) {
        hs_study_free(s);
        return;
    }
    ht_close(t, a->params.youngs_modulus, 3e9, 0, 1, "material gfp fills E");
    ht_close(t, a->params.shell_density, 1180.0, 0, 1, "material gfp fills the density");
    ht_close(t, a->params.thickness, 2e-3, 1e-15, 1, "thickness from defaults (m)");
    ht_close(t, a->params.radius, 0.156, 0, 1, "radius from the built-in defaults");
    ht_close(t, a->probe_angles[1], PI / 12, 1e-15, 1, "probe 15 deg in rad");
    ht_check(t, a->n_probes == 2, "two probes");
    ht_close(t, b->params.youngs_modulus, 5e9, 0, 1, "explicit E overrides the material");
    ht_close(t, b->params.shell_density, 1180.0, 0, 1, "the density still from gfp");
    ht_close(t, c->params.youngs_modulus, 206e9, 0, 1, "a run's material replaces the defaults' one");
    ht_check(t, c->params.modes == 30 && c->model.structure == HS_STRUCTURE_RIGID, "modes and structure per run");
    const hs_run_options ra = resolved(a);
    ht_check(t, ra.method == HS_METHOD_ADAMS && ra.linear_solver == HS_LINSOL_FIXED_POINT,
             "default: Adams with fixed-point iteration");
    /* time conversions: h'/V = 0.01 / 1.5 s */
    hs_nondim nd;
    hs_run_options ro;
    double dt, snaps[HS_SNAPSHOTS_MAX];
    hs_case_setup(a, &nd, &ro, &dt, snaps, NULL, msg, sizeof msg);
    const double T = 0.01 / 1.5;
    ht_close(t, ro.rk4_step, 5e-4, 1e-15, 1, "time_step_nd kept in h'/V");
    ht_close(t, ro.t_end, 0.03 / T, 1e-14, 1, "end_time 30 ms in h'/V");
    ht_close(t, dt, 1e-5 / T, 1e-14, 1, "default sample interval 10 us in h'/V");
    ht_close(t, ro.contact_gap, 1e-3, 0, 1, "default contact gap 1e-3 h'");
    hs_case_setup(b, &nd, &ro, &dt, snaps, NULL, msg, sizeof msg);
    ht_close(t, ro.rk4_step, 2e-6 / T, 1e-14, 1, "a run's time_step (s) replaces the defaults' time_step_nd");
    hs_study_free(s);

    /* the linear solver follows the method unless it is given */
    s = load("defaults = { solver = { method = \"bdf\"; }; };\nruns = ( { name = \"e\"; },\n"
             "  { name = \"r\"; model = { structure = \"rigid\"; }; },\n"
             "  { name = \"d\"; solver = { linear_solver = \"dense\"; }; } );\n",
             msg, sizeof msg);
    ht_check(t,
             s && resolved(&s->cases[0]).linear_solver == HS_LINSOL_KLU &&
                 resolved(&s->cases[1]).linear_solver == HS_LINSOL_DENSE &&
                 resolved(&s->cases[2]).linear_solver == HS_LINSOL_DENSE,
             "BDF without a linear solver: KLU (elastic), dense (rigid); a given one is kept (%s)", s ? "" : msg);
    hs_study_free(s);

    /* a file with only defaults is one run, named after the file */
    s = NULL;
    hs_study_load(write_cfg("single-case.cfg", "defaults = { shell = { thickness = 0.003; }; };\n"), &s, msg,
                  sizeof msg);
    ht_check(t, s && s->n == 1 && strcmp(s->cases[0].name, "single-case") == 0 && s->cases[0].params.thickness == 0.003,
             "defaults only: one run named after the file, bare number in SI (%s)", s ? s->cases[0].name : msg);
    hs_study_free(s);

    /* @include, relative to the including file */
    write_cfg("common.inc", "shell = { thickness = \"4 mm\"; };\n");
    s = load("defaults = {\n  @include \"common.inc\"\n};\n", msg, sizeof msg);
    ht_check(t, s && fabs(s->cases[0].params.thickness - 4e-3) < 1e-15, "@include is read (%s)", s ? "" : msg);
    hs_study_free(s);
}

static void sweeps(ht *t)
{
    char msg[1024] = "";
    hs_study *s = load(
        "sweeps = (\n"
        "  { name = \"h0\"; vary = \"shell.thickness\"; values = [\"1 mm\", \"2 mm\", \"3 mm\"];\n"
        "    water = { depth = \"50 mm\"; }; },\n"
        "  { name = \"map\"; vary = ( { key = \"shell.thickness\"; values = [\"1 mm\", \"2 mm\"]; },\n"
        "      { key = \"impact.velocity\"; from = \"0.5 m/s\"; to = \"3.5 m/s\"; steps = 13; } ); },\n"
        "  { name = \"n\"; vary = \"model.modes\"; from = 10; to = 40; steps = 4; },\n"
        "  { name = \"lg\"; vary = \"water.depth\"; from = \"1 mm\"; to = \"100 mm\"; steps = 3; spacing = \"log\"; }\n"
        ");\n",
        msg, sizeof msg);
    if (!ht_check(t, s != NULL, "sweeps load (%s)", msg)) return;
    ht_check(t, s->n == 3 + 26 + 4 + 3, "3 + 2x13 + 4 + 3 runs (%zu)", s->n);
    ht_check(t, strcmp(s->cases[0].name, "h0_000") == 0 && strcmp(s->cases[2].name, "h0_002") == 0,
             "sweep names h0_000..h0_002 in order");
    ht_close(t, s->cases[1].params.thickness, 2e-3, 1e-15, 1, "h0_001 has the second value");
    ht_close(t, s->cases[1].params.depth, 0.05, 1e-15, 1, "a sweep's override applies to its runs");
    /* row-major: the first axis slowest */
    const hs_case *m14 = hs_study_find(s, "map_014");
    ht_check(t, m14 != NULL, "map_014 exists");
    if (m14) {
        ht_close(t, m14->params.thickness, 2e-3, 1e-15, 1, "map_014: second thickness (14 = 1*13 + 1)");
        ht_close(t, m14->params.velocity, 0.75, 1e-14, 1, "map_014: second velocity 0.5 + 0.25");
    }
    const hs_case *m25 = hs_study_find(s, "map_025");
    if (m25) ht_close(t, m25->params.velocity, 3.5, 0, 1, "the range ends exactly at `to`");
    const hs_case *n2 = hs_study_find(s, "n_002");
    ht_check(t, n2 && n2->params.modes == 30, "integer range 10, 20, 30, 40");
    const hs_case *l1 = hs_study_find(s, "lg_001");
    if (l1) ht_close(t, l1->params.depth, 0.01, 1e-13, 1, "log spacing: 1, 10, 100 mm");
    hs_study_free(s);
}

static void errors(ht *t)
{
    expect_error(t, "syntax", "defaults = {\n shell = { thickness = ; };\n};\n", 2, "syntax error", NULL);
    expect_error(t, "an unquoted unit", "defaults = {\n water = { depth = 40 mm; };\n};\n", 2,
                 "a value with a unit must be a quoted string", "write depth = \"40 mm\";");
    expect_error(t, "an unquoted unit, no space", "defaults = {\n impact = { velocity = 3.5m/s; };\n};\n", 2,
                 "quoted string", "write velocity = \"3.5 m/s\";");
    expect_error(t, "an unquoted unit in a list", "defaults = { output = {\n probe_angles = [0 deg, 10 deg]; }; };\n",
                 2, "quoted string", "write \"0 deg\"");
    expect_error(t, "a 64-bit integer is no unit", "defaults = {\n model = { modes = 5L x; };\n};\n", 2, "syntax error",
                 NULL);
    expect_error(t, "a sweep over a key without its section",
                 "sweeps = ( { name = \"s\";\n vary = \"thickness\"; values = [\"3 mm\"]; } );\n", 2,
                 "a sweep varies a full key", "did you mean 'shell.thickness'?");
    expect_error(t, "a sweep over a key two sections have",
                 "sweeps = ( { name = \"s\";\n vary = \"density\"; values = [1000]; } );\n", 2,
                 "'shell.density' or 'water.density'", NULL);
    expect_error(t, "a sweep axis of a misspelt key without its section",
                 "sweeps = ( { name = \"s\";\n vary = ( { key = \"velocty\"; values = [\"2 m/s\"]; } ); } );\n", 2,
                 "velocty", "did you mean 'impact.velocity'");
    expect_error(t, "unknown key with suggestion", "defaults = {\n  shell = {\n    thicknes = \"1 mm\";\n  };\n};\n", 3,
                 "shell.thicknes", "did you mean 'shell.thickness'");
    expect_error(t, "key in the wrong section", "defaults = {\n  shell = { depth = \"1 mm\"; };\n};\n", 2,
                 "shell.depth", "water.depth");
    expect_error(t, "unknown section", "defaults = {\n  sheel = { };\n};\n", 2, "sheel", "did you mean 'shell'");
    expect_error(t, "unknown top-level key", "default = { };\n", 1, "default", "did you mean 'defaults'");
    expect_error(t, "wrong type", "defaults = {\n  model = { modes = \"15\"; };\n};\n", 2, "model.modes",
                 "must be an integer");
    expect_error(t, "wrong dimension", "defaults = {\n  shell = { thickness = \"5 m/s\"; };\n};\n", 2,
                 "shell.thickness", "is not a length");
    expect_error(t, "missing unit", "defaults = {\n  impact = { velocity = \"3.5\"; };\n};\n", 2, "impact.velocity",
                 "is not a speed");
    expect_error(t, "out of range", "defaults = {\n  shell = { poisson_ratio = 0.7; };\n};\n", 2, "shell.poisson_ratio",
                 "out of range");
    expect_error(t, "negative thickness", "defaults = {\n  shell = { thickness = \"-1 mm\"; };\n};\n", 2,
                 "shell.thickness", "out of range");
    expect_error(t, "unknown material", "defaults = {\n  shell = { material = \"wood\"; };\n};\n", 2,
                 "unknown material \"wood\"", "steel");
    expect_error(t, "bad enum", "defaults = {\n  solver = { method = \"rk45\"; };\n};\n", 2, "solver.method",
                 "bdf, adams");
    expect_error(t, "sweep over an unknown key",
                 "sweeps = (\n  { name = \"s\";\n    vary = \"shell.thick\"; values = [1, 2]; }\n);\n", 3,
                 "shell.thick", "shell.thickness");
    expect_error(t, "duplicate run names", "runs = (\n  { name = \"a\"; },\n  { name = \"a\"; }\n);\n", 3,
                 "duplicate run name 'a'", NULL);
    expect_error(t, "sweep name clashing with a run",
                 "runs = ( { name = \"s_000\"; } );\nsweeps = (\n  { name = \"s\"; vary = \"model.modes\"; values = "
                 "[5]; }\n);\n",
                 3, "duplicate run name 's_000'", NULL);
    expect_error(t, "both time_step and time_step_nd",
                 "defaults = {\n  solver = { time_step = \"1 us\";\n    time_step_nd = 1e-5; };\n};\n", 3,
                 "time_step_nd", "set one");
    expect_error(t, "batch-only key in a run",
                 "runs = (\n  { name = \"a\";\n    output = { file = \"b.h5\"; }; }\n);\n", 3, "output.file",
                 "whole batch");
    expect_error(t, "fixed point without adams",
                 "defaults = {\n  solver = { method = \"bdf\";\n    linear_solver = \"fixed_point\"; };\n};\n", 3,
                 "fixed_point", "adams");
    expect_error(t, "run without a name", "runs = (\n  { shell = { }; }\n);\n", 2, "needs a string `name`", NULL);
    expect_error(t, "bad run name", "runs = (\n  { name = \"a/b\"; }\n);\n", 2, "run name \"a/b\"", NULL);
    expect_error(t, "snapshot times not ascending",
                 "defaults = {\n  output = { snapshot_times = [\"2 ms\", \"1 ms\"]; };\n};\n", 2, "strictly ascending",
                 NULL);
    expect_error(
        t, "sweep with values and a range",
        "sweeps = (\n  { name = \"s\"; vary = \"model.modes\";\n    values = [5]; from = 1; to = 2; steps = 2; }\n);\n",
        3, "either `values`", NULL);
    expect_error(t, "non-integer range of an integer key",
                 "sweeps = (\n  { name = \"s\"; vary = \"model.modes\"; from = 10; to = 11; steps = 3; }\n);\n", 2,
                 "not an integer", NULL);
    expect_error(t, "thickness above the radius",
                 "defaults = {\n  shell = { radius = \"10 mm\";\n    thickness = \"20 mm\"; };\n};\n", 3,
                 "smaller than the radius", NULL);
    /* an error inside an included file names that file */
    write_cfg("bad.inc", "\nshell = { thickness = \"-2 mm\"; };\n");
    char msg[1024] = "";
    hs_study *s = load("defaults = {\n  @include \"bad.inc\"\n};\n", msg, sizeof msg);
    ht_check(t, s == NULL && strstr(msg, "bad.inc:2:"), "an error inside an @include names that file and line (%s)",
             msg);
    hs_study_free(s);
    s = NULL;
    const int st = hs_study_load("/nonexistent/dir/x.cfg", &s, msg, sizeof msg);
    ht_check(t, st == HS_EINVAL && s == NULL && strstr(msg, "/nonexistent/dir/x.cfg") && strstr(msg, "No such file"),
             "a missing config file: %s", msg);
}

/* Lines of the study's warnings that hold fragment. */
static int warned(const hs_study *s, const char *fragment)
{
    int n = 0;
    for (const char *p = s && s->warnings ? s->warnings : ""; (p = strstr(p, fragment)) != NULL; p++) n++;
    return n;
}

static int lines_of(const char *text)
{
    int n = 0;
    for (const char *p = text ? text : ""; *p; p++) n += *p == '\n';
    return n;
}

/* A bare number for a length or a time is read in SI and warned of, once per setting, at its
 * line (an included file's own); none for a speed, a zero, a pure number or a quoted value; a
 * config with many gets the first 20 and a line saying so. */
static void bare_numbers(ht *t)
{
    char msg[1024] = "";
    write_cfg("bare.inc", "\noutput = { sample_interval = 0.0001; };\n");
    hs_study *s = load("defaults = {\n  shell = { thickness = 0.004; poisson_ratio = 0.3; };\n"
                       "  solver = { max_step = 0; rtol = 1e-6; }; impact = { velocity = 2; };\n"
                       "  @include \"bare.inc\"\n};\n"
                       "sweeps = ( { name = \"d\"; vary = \"water.depth\";\n  values = (0.02, \"30 mm\"); } );\n",
                       msg, sizeof msg);
    ht_check(t, s && s->n == 2 && s->cases[0].params.thickness == 0.004 && s->cases[0].params.depth == 0.02,
             "bare numbers are read in SI: %s", msg);
    ht_check(t, warned(s, ":2: shell.thickness = 0.004 is a bare number: read as 0.004 m (SI)") == 1,
             "the thickness warned of once, at its line: %s", s ? s->warnings : msg);
    ht_check(t, warned(s, "bare.inc:2: output.sample_interval = 0.0001 is a bare number: read as 0.0001 s") == 1,
             "in an @include: that file's line");
    ht_check(t, warned(s, ":7: water.depth = 0.02") == 1, "a sweep's bare value: at its line");
    ht_check(t,
             s && lines_of(s->warnings) == 3 && !warned(s, "max_step") && !warned(s, "rtol") && !warned(s, "poisson") &&
                 !warned(s, "velocity"),
             "nothing for a speed, a zero, a pure number or a quoted value: %s", s ? s->warnings : "");
    hs_study_free(s);
    s = load("sweeps = ( { name = \"h\"; vary = \"shell.thickness\"; values = [\"3 mm\", \"4 mm\"];\n"
             "  water = { depth = 0.03; }; } );\n",
             msg, sizeof msg);
    ht_check(t, s && s->n == 2 && warned(s, "water.depth") == 1, "a setting that two runs apply: one warning (%s)",
             s ? s->warnings : msg);
    hs_study_free(s);
    char text[4096] = "sweeps = ( { name = \"a\"; vary = \"shell.thickness\"; values = [";
    for (int i = 0; i < 30; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s0.00%d", i ? "," : "", i % 5 + 1);
    strcat(text, "]; } );\n");
    s = load(text, msg, sizeof msg);
    ht_check(t, s && lines_of(s->warnings) == 21 && warned(s, "(further warnings left out)") == 1,
             "30 bare values: 20 warnings and a line saying more were left out (%d lines)",
             s ? lines_of(s->warnings) : -1);
    hs_study_free(s);
    s = load("defaults = { shell = { thickness = \"4 mm\"; }; };\n", msg, sizeof msg);
    ht_check(t, s && s->warnings == NULL, "quoted values: no warnings");
    hs_study_free(s);
}

/* What a hostile or careless user writes, each once accepted and misread or failing only at
 * run time: refused by `check`, at the line that wrote it, naming the key. */
static void hostile(ht *t)
{
    /* unit strings: one decimal number, then one unit */
    expect_error(t, "an offset in a unit", "defaults = {\n  shell = { thickness = \"5 mm @ 20\"; };\n};\n", 2,
                 "shell.thickness", "@");
    expect_error(t, "a product of numbers", "defaults = {\n  shell = { thickness = \"5 100 mm\"; };\n};\n", 2,
                 "shell.thickness", "second number");
    expect_error(t, "a hexadecimal number", "defaults = {\n  shell = { thickness = \"0x19 mm\"; };\n};\n", 2,
                 "shell.thickness", "decimal");
    expect_error(t, "a steradian for an angle", "defaults = {\n  output = { probe_angles = [\"1 sr\"]; };\n};\n", 2,
                 "output.probe_angles", "not an angle");
    expect_error(t, "a percent for an angle", "defaults = {\n  model = { capture_angle = \"5 %\"; };\n};\n", 2,
                 "model.capture_angle", "not an angle");
    expect_error(t, "a unit for a pure number", "defaults = {\n  solver = { rtol = \"0.001 rad\"; };\n};\n", 2,
                 "solver.rtol", "takes no unit");
    expect_error(t, "a number too large", "defaults = {\n  water = { depth = \"1e400 mm\"; };\n};\n", 2, "water.depth",
                 NULL);
    expect_error(t, "spacing not a string",
                 "sweeps = (\n  { name = \"s\"; vary = \"shell.thickness\"; from = \"3 mm\"; to = \"4 mm\";\n"
                 "    steps = 3; spacing = 5; }\n);\n",
                 3, "`spacing`", "not an integer");
    /* ranges that fail only at run time */
    expect_error(t, "a layer deeper than the radius", "defaults = {\n  water = { depth = \"5.1 parsecs\"; };\n};\n", 2,
                 "water.depth", "smaller than the radius");
    expect_error(t, "an end time before the start", "defaults = {\n  solver = { end_time = \"1 ns\"; };\n};\n", 2,
                 "solver.end_time", "not after the start");
    expect_error(t, "an end time not finite in h'/V", "defaults = {\n  solver = { end_time = 1e308; };\n};\n", 2,
                 "solver.end_time", "too large");
    expect_error(t, "a snapshot at the start",
                 "defaults = {\n  output = { snapshot_times = [\"0 ms\", \"1 ms\"]; };\n};\n", 2,
                 "output.snapshot_times", "not after the start");
    expect_error(t, "a validity limit inside the start", "defaults = {\n  model = { max_contact_angle = 1e-4; };\n};\n",
                 2, "model.max_contact_angle", "beyond the limit");
    expect_error(t, "output.file empty", "defaults = {\n  output = { file = \"\"; };\n};\n", 2, "output.file",
                 "names no file");
    expect_error(t, "output.file a folder", "defaults = {\n  output = { file = \"results/\"; };\n};\n", 2,
                 "output.file", "names no file");
    /* the caps */
    expect_error(t, "too many planned samples", "defaults = {\n  impact = { velocity = \"0.001 m/s\"; };\n};\n", 1,
                 "samples planned", "output.max_samples");
    char msg[1024] = "";
    hs_study *s =
        load("defaults = {\n  impact = { velocity = \"0.001 m/s\"; };\n  output = { max_samples = 300000000; };\n};\n",
             msg, sizeof msg);
    ht_check(t, s != NULL, "output.max_samples raises the cap (%s)", s ? "" : msg);
    hs_study_free(s);
    expect_error(t, "a sweep of 1e6 runs",
                 "sweeps = (\n  { name = \"s\"; vary = \"shell.thickness\"; from = \"3 mm\"; to = \"4 mm\";\n"
                 "    steps = 1000000; }\n);\n",
                 3, "`steps`", "100000");
    expect_error(
        t, "runs over all sweeps capped",
        "sweeps = (\n  { name = \"s\"; vary = \"shell.thickness\"; from = \"3 mm\"; to = \"4 mm\"; steps = 60000; },\n"
        "  { name = \"u\"; vary = \"impact.velocity\"; from = \"1 m/s\"; to = \"3 m/s\"; steps = 60000; }\n);\n",
        3, "120000 in all", "100000");
    /* includes: nested ones relative to the including file; a directory; a cycle */
    char sub[300];
    snprintf(sub, sizeof sub, "%s/sub", cfg_dir);
    mkdir(sub, 0755);
    write_cfg("sub/outer.inc", "@include \"inner.inc\"\n");
    write_cfg("sub/inner.inc", "model = { modes = 7; };\n");
    s = load("defaults = {\n  @include \"sub/outer.inc\"\n};\n", msg, sizeof msg);
    ht_check(t,
             s && s->cases[0].params.modes == 7 && s->n_includes == 2 && strstr(s->include_paths[1], "sub/inner.inc") &&
                 strstr(s->include_texts[1], "modes = 7"),
             "a nested @include resolves against the including file's folder; both texts kept (%s)", s ? "" : msg);
    hs_study_free(s);
    expect_error(t, "@include of a directory", "defaults = { };\n@include \".\"\n", 2, "@include \".\"", "directory");
    expect_error(t, "@include of a missing file", "defaults = { };\n\n@include \"nothere.cfg\"\n", 3, "nothere.cfg",
                 "No such file");
    write_cfg("loop.inc", "@include \"loop.inc\"\n");
    s = load("defaults = {\n  @include \"loop.inc\"\n};\n", msg, sizeof msg);
    ht_check(t, s == NULL && strstr(msg, "loop.inc:1:") && strstr(msg, "cycle"), "an @include of itself: %s", msg);
    hs_study_free(s);
    write_cfg("late.inc", "\n\nmodel = { modes = 0; };\n");
    s = load("defaults = {\n  @include \"late.inc\"\n};\n", msg, sizeof msg);
    ht_check(t, s == NULL && strstr(msg, "late.inc:3:") && strstr(msg, "model.modes"),
             "a refusal of a value set in an @include names that file and line (%s)", msg);
    hs_study_free(s);
    /* an @include inside a string or a comment is no directive (libconfig's own rule) */
    s = load("/* a comment\n@include \"nothere.cfg\"\n*/\ndefaults = { };\n", msg, sizeof msg);
    ht_check(t, s != NULL, "an @include inside a block comment is ignored (%s)", s ? "" : msg);
    hs_study_free(s);
    /* messages */
    expect_error(t, "a key given twice",
                 "defaults = {\n  shell = { thickness = \"2 mm\";\n    thickness = \"3 mm\"; };\n};\n", 3,
                 "'thickness' is set twice", NULL);
    s = load("defaults = {\n  model = { modes = 0; };\n};\n", msg, sizeof msg);
    ht_check(t, s == NULL && strstr(msg, "[1, 1000]") && !strstr(msg, "] 1"), "no unit \"1\" in a message: %s", msg);
    hs_study_free(s);
}

/* Every key of the table is documented in docs/config.md, with its section and name. */
static void documented(ht *t, const char *doc)
{
    FILE *f = fopen(doc, "r");
    ht_check(t, f != NULL, "docs/config.md opens (%s)", doc);
    if (f == NULL) return;
    static char text[1 << 17];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    size_t nk;
    const hsi_key *keys = hsi_keys(&nk);
    int missing = 0;
    for (size_t i = 0; i < nk; i++) {
        char tick[96];
        snprintf(tick, sizeof tick, "`%s`", keys[i].path);
        if (!strstr(text, tick)) {
            printf("  undocumented: %s\n", keys[i].path);
            missing++;
        }
    }
    ht_check(t, missing == 0, "all %zu keys documented in docs/config.md (%d missing)", nk, missing);
}

int main(int argc, char **argv)
{
    ht t = {0, 0};
    snprintf(cfg_dir, sizeof cfg_dir, "/tmp/hs_config_XXXXXX");
    if (!mkdtemp(cfg_dir)) return 1;
    units(&t);
    layering(&t);
    sweeps(&t);
    errors(&t);
    bare_numbers(&t);
    hostile(&t);
    if (argc > 1) documented(&t, argv[1]);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", cfg_dir);
    if (system(cmd) != 0) printf("note: could not remove %s\n", cfg_dir);
    return ht_finish(&t, "config");
}
