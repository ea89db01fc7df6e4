#!/usr/bin/python3
"""tools/plot on small results files made by the hydroshell executable: a 3-run 1-D sweep with
snapshots, a rigid run beside a run that fails at its start, a 2x2 2-D sweep, a file with a
run edited behind hydroshell's back, one with a pending run, a file with a map and a threshold,
a mixed study (aluminium and gfp, a thickness sweep, a Wagner run, a threshold and a map), and
thickness sweeps of two materials and two mode counts. Checks which PNG files are written (valid
PNGs of a reasonable size, the list printed), that runs are skipped as documented, that the shape
the figure draws from the modal series matches the snapshots, and that errors give "plot: ..."
on stderr and exit status 1; that the mixed study plots under -W error with nothing on stderr,
that every title names its parameters (svg text and the figure objects), that axis labels are
symbols and never config keys, that no study figure's line joins runs differing in more than the
plotted parameters (the grouping and the lines' data), that Wagner runs have no bottom line, and
that --format svg/pdf and --dpi write files of that type and size.
Mutants: bit-flipped copies of a small finished file (a fixed seed), each plotted as
`hydroshell info` judges it: no traceback, exit 0 or 1 as info's, every run info finds damaged
named, a file info refuses refused with its message; the same files read without info (no
executable found) end without a traceback (HDF5's own crashes there are counted, not failed:
they are what the verification keeps tools/plot from). Does not judge how the figures look. Prints
PASS/FAIL lines.

Usage: test_plot.py HYDROSHELL [--mutants N] [--seed S]"""
import argparse
import html
import importlib.machinery
import importlib.util
import itertools
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from hstest import check, results, write

ap = argparse.ArgumentParser()
ap.add_argument("exe")
ap.add_argument("--mutants", type=int, default=80, help="bit-flipped copies of a small results file")
ap.add_argument("--seed", type=int, default=20251224)
ARGS = ap.parse_args()
EXE = os.path.abspath(ARGS.exe)
PLOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "plot")
# HDF5 leaks a few blocks of its own on its error paths through damaged files (tests/lsan.supp)
SUPP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lsan.supp")
os.environ["LSAN_OPTIONS"] = (os.environ.get("LSAN_OPTIONS", "") + f":suppressions={SUPP}").lstrip(":")

PER_RUN = ("strain", "centre", "shape", "velocity", "pressure", "contact")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

SWEEP = """
defaults = {
  model = { modes = 6; };
  solver = { end_time = "2 ms"; };
  output = { sample_interval = "0.02 ms"; probe_angles = ["0 deg", "15 deg", "30 deg"];
             snapshot_times = ["0.5 ms", "1 ms", "1.5 ms"]; snapshot_points = 21; };
};
sweeps = ( { name = "h0"; vary = "shell.thickness"; values = ["2 mm", "3 mm", "4 mm"]; } );
"""

RIGID = """
defaults = { solver = { end_time = "2 ms"; }; output = { sample_interval = "0.02 ms"; }; };
runs = ( { name = "rigid"; model = { structure = "rigid"; };
           output = { snapshot_times = ["0.5 ms", "1 ms"]; snapshot_points = 21; }; },
         { name = "bad"; solver = { max_steps = 2; }; } );
"""

MAPS = """
defaults = { model = { structure = "rigid"; }; impact = { velocity = "3.5 m/s"; };
             output = { sample_interval = "0.05 ms"; }; };
maps = (
  { name = "tb"; map = ( { key = "solver.end_time"; from = "1 ms"; to = "5 ms"; steps = 3; },
                         { key = "water.depth"; from = "5 mm"; to = "15 mm"; steps = 3; } ); levels = 1;
    over = ( { key = "impact.velocity"; values = ["3 m/s", "3.5 m/s"]; } ); },
  { name = "theta"; threshold = { key = "model.max_contact_angle"; from = 0.3; to = 0.9; tolerance = 0.05; };
    over = ( { key = "water.depth"; values = ["5 mm", "10 mm", "12 mm"]; } ); }
);
"""

DEEP = """
defaults = { model = { modes = 5; }; solver = { end_time = "1 ms"; };
             output = { sample_interval = "0.05 ms"; probe_angles = ["0 deg", "20 deg"]; }; };
runs = ( { name = "wagner"; model = { flow = "wagner"; }; },
         { name = "wagner2"; model = { flow = "wagner"; }; water = { depth = "100 mm"; }; } );
sweeps = ( { name = "layer"; vary = "water.depth"; values = ["20 mm", "40 mm", "80 mm"]; } );
"""

MAP = """
defaults = { model = { modes = 5; }; solver = { end_time = "1 ms"; };
             output = { sample_interval = "0.05 ms"; }; };
sweeps = ( { name = "map"; vary = ( { key = "shell.thickness"; values = ["2 mm", "4 mm"]; },
                                    { key = "water.depth"; values = ["20 mm", "30 mm"]; } ); } );
"""


# Four short runs (one rigid): a file of about 270 kB whose mutants take a second each.
SMALL = """
defaults = { model = { modes = 4; }; solver = { end_time = "0.5 ms"; };
             output = { sample_interval = "0.05 ms"; probe_angles = ["0 deg", "20 deg"]; }; };
runs = ( { name = "rigid"; model = { structure = "rigid"; }; } );
sweeps = ( { name = "h"; vary = "shell.thickness"; values = ["2 mm", "3 mm", "4 mm"]; } );
"""


# A new user's mixed study: aluminium and glass-fibre shells, thin layer and Wagner, a thickness
# sweep, a threshold and a map (about 6 s).
MIXED = """
defaults = {
  shell  = { material = "aluminium"; radius = "0.5 m"; thickness = "5 mm"; };
  water  = { depth = "40 mm"; };
  impact = { velocity = "4 m/s"; };
  model  = { modes = 15; };
  output = { sample_interval = "0.05 ms"; };
};
runs = (
  { name = "al_wagner"; model = { flow = "wagner"; }; },
  { name = "gfp_thin"; shell = { material = "gfp"; }; }
);
sweeps = (
  { name = "al_h0"; vary = "shell.thickness"; values = ["3 mm", "5 mm", "8 mm"]; }
);
maps = (
  { name = "entry"; threshold = { key = "impact.velocity"; from = "0.5 m/s"; to = "6 m/s"; tolerance = "0.2 m/s"; }; },
  { name = "regimes";
    map = ( { key = "impact.velocity"; from = "1 m/s"; to = "6 m/s"; steps = 3; },
            { key = "water.depth"; from = "20 mm"; to = "80 mm"; steps = 3; } );
    levels = 1; max_runs = 40; }
);
"""

# Two materials and two mode counts, each a thickness sweep: no line of a study figure may join
# aluminium and gfp runs, or runs of 4 and 6 modes, at the same thickness.
GROUPS = """
defaults = { model = { modes = 4; }; solver = { end_time = "0.5 ms"; };
             output = { sample_interval = "0.05 ms"; probe_angles = ["0 deg"]; }; };
sweeps = (
  { name = "al4"; shell = { material = "aluminium"; }; vary = "shell.thickness"; values = ["2 mm", "3 mm", "4 mm"]; },
  { name = "gfp4"; shell = { material = "gfp"; }; vary = "shell.thickness"; values = ["2 mm", "3 mm", "4 mm"]; },
  { name = "al6"; shell = { material = "aluminium"; }; model = { modes = 6; }; vary = "shell.thickness";
    values = ["2 mm", "3 mm", "4 mm"]; }
);
"""


def simulate(d, name, text):
    cfg = write(d, name + ".cfg", text)
    out = os.path.join(d, name + ".h5")
    r = subprocess.run([EXE, "run", cfg, "-o", out], capture_output=True, text=True, timeout=300)
    return out, r


def plot(*args, env=None):
    return subprocess.run([PLOT, *args], capture_output=True, text=True, timeout=300, env=env)


def png_ok(path):
    """A PNG signature, an IHDR of a figure-sized image, and a plausible file size."""
    try:
        with open(path, "rb") as f:
            head = f.read(24)
        size = os.path.getsize(path)
    except OSError:
        return False
    if len(head) < 24 or head[:8] != PNG_MAGIC or head[12:16] != b"IHDR":
        return False
    w, h = struct.unpack(">II", head[16:24])
    return w >= 300 and h >= 200 and 5_000 < size < 5_000_000


def why(r, ok):
    """The tail of a command's stderr, for a failing check only."""
    return "" if ok else f" (exit {r.returncode}: {r.stderr.strip()[-300:]})"


def expect_figures(r, outdir, expected, absent, what):
    check(r.returncode == 0, f"{what}: exit 0" + why(r, r.returncode == 0))
    have = set(os.listdir(outdir)) if os.path.isdir(outdir) else set()
    missing = sorted(set(expected) - have)
    check(not missing, f"{what}: the expected figures are written (missing {missing})")
    extra = sorted(have & set(absent))
    check(not extra, f"{what}: no figures for what has no data ({extra})")
    bad = sorted(n for n in have if not png_ok(os.path.join(outdir, n)))
    check(have and not bad, f"{what}: {len(have)} files, each a valid PNG of a reasonable size ({bad})")
    listed = {os.path.basename(l) for l in r.stdout.split()}
    check(listed == have, f"{what}: the files written are listed on stdout")
    check(all(os.path.dirname(os.path.abspath(l)) == os.path.abspath(outdir) for l in r.stdout.split()),
          f"{what}: the listed paths are in the output folder")


def load_plot_module():
    loader = importlib.machinery.SourceFileLoader("hydroshell_plot", PLOT)
    spec = importlib.util.spec_from_loader("hydroshell_plot", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def shape_matches_snapshots(mod, path):
    """The shape the figure draws (from modal_a, or the rigid formula) at each snapshot time
    against the snapshot's shape over 0 <= x <= c: largest difference in metres."""
    worst = 0.0
    n = 0
    with h5py.File(path, "r") as f:
        for name in f["runs"]:
            g = f["runs"][name]
            if g.attrs["status"] != "completed" or "snapshots" not in g:
                continue
            run = mod.Run(name, g)
            t = run.series["time"]
            for k, ts in enumerate(run.snapshots["time"]):
                i = int(np.argmin(np.abs(t - ts)))
                if abs(t[i] - ts) > 1e-12:
                    continue
                x = run.snapshots["x"][k]
                worst = max(worst, float(np.max(np.abs(mod.shell_shape(run, x, i)
                                                       - run.snapshots["shape"][k]))))
                n += 1
    return worst, n


def drawing_module():
    """tools/plot loaded with matplotlib (Agg) in place and its save() replaced by one that keeps
    the figures, by file stem, for their lines and titles to be read."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker  # noqa: F401
    mod = load_plot_module()
    mod.plt, mod.matplotlib = plt, matplotlib
    figs = {}

    def keep(fig, outdir, stem, written, layout=True):
        figs[stem] = fig
        written.append(stem)

    mod.save = keep
    return mod, figs


def texts(fig):
    """Every text of a figure: titles, suptitle, labels, legends, ticks."""
    return [t.get_text() for t in fig.findobj(lambda o: hasattr(o, "get_text"))]


def svg_text(path):
    """The text of an svg written with svg.fonttype = none: what its <text> elements hold."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = f.read()
    except OSError:
        return ""  # a figure not written: every check of its text fails
    return html.unescape(" ".join(re.findall(r"<text[^>]*>(.*?)</text>", doc, re.S)))


def title_words(run):
    """What a per-run title must name of a run: its material, h0, R', h' (thin layer), V, flow
    and modes, as tools/plot writes them."""
    p = run.params
    words = [run.material, f"h0 = {p['thickness'] * 1e3:.4g} mm", f"R' = {p['radius'] * 1e3:.4g} mm",
             f"V = {p['velocity']:.4g} m/s", f"N = {p['modes']:.4g} modes",
             "Wagner" if run.flow == "wagner" else "thin layer"]
    if run.flow != "wagner":
        words.append(f"h' = {p['depth'] * 1e3:.4g} mm")
    return words


def mixed_study(tmp, env):
    """(d) the mixed study plotted with warnings as errors and nothing on stderr; (a) every
    figure's title names its parameters; axis labels are symbols, never config keys; (e) the
    Wagner run's figures have no bottom; deep water pairs the Wagner run with its match only."""
    path, r = simulate(tmp, "mixed", MIXED)
    if not check(r.returncode == 0, "the mixed study runs" + why(r, r.returncode == 0)):
        return
    out = os.path.join(tmp, "mixed_svg")
    r = subprocess.run(["/usr/bin/python3", "-W", "error", PLOT, path, "-o", out, "--format", "svg"],
                       capture_output=True, text=True, timeout=300, env=env)
    check(r.returncode == 0 and r.stderr == "",
          f"(d) the mixed study plots under -W error with nothing on stderr (exit {r.returncode}: {r.stderr[-400:]!r})")
    have = sorted(os.listdir(out)) if os.path.isdir(out) else []
    per = [f"{n}_{k}.svg" for n in ("al_wagner", "gfp_thin", "al_h0_000", "al_h0_001", "al_h0_002")
           for k in PER_RUN if k != "velocity"]
    study = ["deep_water.svg", "regime_map_thickness.svg", "peak_strain_thickness.svg",
             "regime_map_youngs_modulus.svg", "peak_strain_youngs_modulus.svg", "regime_map_velocity-depth.svg",
             "threshold_entry.svg", "map_regimes.svg"]
    check(have == sorted(per + study), f"the mixed study: one figure per comparison, suffixed by its axes ({have})")
    mod = load_plot_module()
    with h5py.File(path, "r") as f:
        runs, _ = mod.load_runs(f, path, None)
    by = {r.name: r for r in runs}
    bad = []
    for name in per:
        run = by[name.rsplit("_", 1)[0]]
        t = svg_text(os.path.join(out, name))
        missing = [w for w in title_words(run) if w not in t]
        if missing:
            bad.append(f"{name}: {missing}")
    check(not bad, f"(a) every per-run title names material, h0, R', h' (thin layer), V, flow and modes ({bad[:3]})")
    fixed = {"regime_map_thickness.svg": ["h0 varies", "fixed: aluminium", "h' = 40 mm", "V = 4 m/s",
                                          "N = 15 modes", "thin layer"],
             "peak_strain_thickness.svg": ["h0 varies", "fixed: aluminium", "h' = 40 mm"],
             "regime_map_youngs_modulus.svg": ["E varies", "fixed: h0 = 5 mm", "gfp", "aluminium"],
             "regime_map_velocity-depth.svg": ["V and h' vary", "fixed: aluminium, h0 = 5 mm", "R' = 500 mm"],
             "deep_water.svg": ["fixed: aluminium, h0 = 5 mm", "V = 4 m/s", "Wagner al_wagner"],
             "map_regimes.svg": ["V, h' vary; fixed: aluminium, h0 = 5 mm", "thin layer"],
             "threshold_entry.svg": ["V varies; fixed: aluminium, h0 = 5 mm", "h' = 40 mm"]}
    bad = [f"{n}: {[w for w in ws if w not in svg_text(os.path.join(out, n))]}" for n, ws in fixed.items()
           if not all(w in svg_text(os.path.join(out, n)) for w in ws)]
    check(not bad, f"(a) every study and map title says what varies and what is held fixed ({bad})")
    labels = {"map_regimes.svg": ["V [m/s]", "h' [mm]"], "regime_map_velocity-depth.svg": ["V [m/s]", "h' [mm]"],
              "regime_map_thickness.svg": ["h0 [mm]"], "regime_map_youngs_modulus.svg": ["E [GPa]"],
              "threshold_entry.svg": ["V [m/s]"], "deep_water.svg": ["h' [mm]"]}
    bad = [n for n, ws in labels.items() if not all(w in svg_text(os.path.join(out, n)) for w in ws)]
    keys = [n for n in have if re.search(r"\b(shell|water|impact|model)\.[a-z_]+", svg_text(os.path.join(out, n)))]
    check(not bad and not keys, f"axis labels are symbols with units, no config key anywhere ({bad}, {keys})")
    wag = [n for n in ("al_wagner_centre.svg", "al_wagner_shape.svg") if "bottom" in svg_text(os.path.join(out, n))]
    thin = [n for n in ("gfp_thin_centre.svg", "gfp_thin_shape.svg") if "bottom" not in svg_text(os.path.join(out, n))]
    check(not wag and not thin,
          f"(e) the Wagner run's centre and shape have no bottom, the thin layer's do ({wag}, {thin})")
    sets = [([w.name for w in ws], [t.name for t in ts]) for ws, ts in mod.deep_water_sets(runs)]
    check(sets == [(["al_wagner"], ["al_h0_001"])],
          f"deep water pairs the Wagner run with the one thin-layer run alike in all but h' ({sets})")

    # (e) in the figures' data: no line at -h' in the Wagner run's centre and shape figures
    dmod, figs = drawing_module()
    with h5py.File(path, "r") as f:
        two, _ = dmod.load_runs(f, path, ["al_wagner", "gfp_thin"])
    for run in two:
        dmod.fig_centre(run, tmp, [])
        dmod.fig_shape(run, tmp, [])
    flat = {}
    for stem, fig in figs.items():
        run = by[stem.rsplit("_", 1)[0]]
        h = -run.params["depth"] * 1e3
        flat[stem] = any(np.allclose(l.get_ydata(), h) for ax in fig.axes for l in ax.lines if len(l.get_ydata()))
    check(flat == {"al_wagner_centre": False, "al_wagner_shape": False, "gfp_thin_centre": True,
                   "gfp_thin_shape": True}, f"(e) a line at -h' in the thin layer's figures only ({flat})")
    # (a) in the figure objects: each title of the mixed runs' figures names the run's parameters
    bad = [s for s, fig in figs.items()
           if not all(x in fig.axes[0].get_title() for x in title_words(by[s.rsplit("_", 1)[0]]))]
    check(not bad, f"(a) the titles in the figure objects name the parameters ({bad})")
    # a map figure hatches exactly the points whose runs carry a validity hint, and says so
    with h5py.File(path, "r") as f:
        maps, _ = dmod.load_maps(f, path)
        every, _ = dmod.load_runs(f, path, None)
    grid = [m for m in maps if m.name == "regimes"][0]
    dmod.fig_map(grid, {r.name: r for r in every}, tmp, [])
    fig = figs["map_regimes"]
    hatched = sum(1 for ax in fig.axes for p in ax.patches if p.get_hatch())
    want = sum(1 for h in grid.hints if h)
    words = " ".join(texts(fig))
    check(grid.hints is not None and want > 0 and hatched == want and
          f"validity hints at {want} of {len(grid.hints)} points" in words,
          f"the map hatches its {want} points with validity hints ({hatched} hatched) and its note counts them")


def grouping_study(tmp, env):
    """(b) two materials and two mode counts, each a thickness sweep: the comparisons and the
    lines of the peak-strain figures never join runs that differ in more than the plotted axes."""
    path, r = simulate(tmp, "groups", GROUPS)
    if not check(r.returncode == 0, "the two-material, two-mode study runs" + why(r, r.returncode == 0)):
        return
    mod, figs = drawing_module()
    with h5py.File(path, "r") as f:
        runs, _ = mod.load_runs(f, path, None)
    groups = mod.comparisons(runs)
    got = sorted((c.name, sorted(r.name for r in c.runs)) for c in groups)
    al4, gfp4, al6 = ([f"{s}_00{i}" for i in range(3)] for s in ("al4", "gfp4", "al6"))
    want = sorted([("thickness-modes", sorted(al4 + al6)), ("thickness-youngs_modulus", sorted(al4 + gfp4))])
    check(got == want, f"(b) the comparisons: h0 and the material, h0 and the modes ({got})")
    # the physical parameters, listed here (not taken from tools/plot); a material sets four
    material = {"material", "youngs_modulus", "poisson_ratio", "shell_density"}
    physical = ["thickness", "depth", "velocity", "radius", "modes", "water_density"] + sorted(material - {"material"})
    wrong = []
    for c in groups:
        allowed = set(c.keys())
        if allowed & material:
            allowed |= material
        for a, b in itertools.combinations(c.runs, 2):
            differ = {k for k in physical if not np.isclose(a.params[k], b.params[k], rtol=1e-12, atol=0)}
            differ |= {"material"} if a.material != b.material else set()
            if not differ <= allowed or a.flow != b.flow or a.structure != b.structure:
                wrong.append((c.name, a.name, b.name, sorted(differ)))
    check(not wrong and all(len(c.axes) <= 2 for c in groups),
          f"(b) within each comparison runs differ only in its axes ({wrong[:3]})")
    written = []
    mod.study_figures(runs, tmp, written)
    check(sorted(written) == sorted(f"{k}_{c}" for k in ("regime_map", "peak_strain")
                                    for c in ("thickness-modes", "thickness-youngs_modulus")),
          f"(b) one regime map and one peak-strain figure per comparison, suffixed ({sorted(written)})")
    peak = {r.name: mod.peak_inner(r)[0] for r in runs}
    bad, lines = [], 0
    for stem, fig in figs.items():
        if not stem.startswith("peak_strain"):
            continue
        for line in fig.axes[0].lines:
            if line.get_label().startswith("_"):
                continue  # the zero line
            pts = list(zip(line.get_xdata(), line.get_ydata()))
            on = [r for r in runs
                  if any(np.isclose(x, r.params["thickness"] * 1e3) and np.isclose(y, peak[r.name]) for x, y in pts)]
            lines += 1
            same = len({(r.material, r.params["modes"]) for r in on}) == 1
            if len(on) != len(pts) or len(pts) != 3 or not same:
                bad.append(f"{stem}: line {line.get_label()!r} joins {[r.name for r in on]}")
            elif on[0].material not in line.get_label() and \
                    f"N = {on[0].params['modes']:g} modes" not in line.get_label():
                bad.append(f"{stem}: line {line.get_label()!r} does not name its runs' set")
    check(not bad and lines == 4, f"(b) each line of h0 joins one material's or one mode count's sweep, "
                                  f"named in the legend ({lines} lines; {bad[:3]})")


def formats(sweep, tmp, env):
    """(c) --format svg and pdf write files of that type; --dpi sets the png's pixels (the
    figure's size in inches is fixed: 6.3 in wide)."""
    for fmt, magic in (("svg", b"<svg"), ("pdf", b"%PDF-")):
        out = os.path.join(tmp, f"fmt_{fmt}")
        r = plot(sweep, "-o", out, "--per-run", "h0_000", "--format", fmt, env=env)
        have = sorted(os.listdir(out)) if os.path.isdir(out) else []
        heads = []
        for n in have:
            with open(os.path.join(out, n), "rb") as f:
                heads.append(f.read(400))
        ok = r.returncode == 0 and len(have) == 8 and all(n.endswith("." + fmt) for n in have) and \
            all(magic in h for h in heads) and {os.path.basename(l) for l in r.stdout.split()} == set(have)
        check(ok, f"(c) --format {fmt}: {len(have)} files, each a {fmt} file, listed" + why(r, ok))
    widths = {}
    for dpi in (None, "80", "300"):
        out = os.path.join(tmp, f"dpi_{dpi}")
        r = plot(sweep, "-o", out, "--per-run", "h0_000", *(["--dpi", dpi] if dpi else []), env=env)
        p = os.path.join(out, "h0_000_strain.png")
        if r.returncode == 0 and os.path.exists(p):
            with open(p, "rb") as f:
                widths[dpi] = struct.unpack(">II", f.read(24)[16:24])
    check(widths == {None: (945, 645), "80": (504, 344), "300": (1890, 1290)},
          f"(c) --dpi: 6.3 x 4.3 in at 150 dpi by default, at 80 and 300 when asked ({widths})")
    for args in (["--dpi", "0"], ["--dpi", "x"], ["--format", "jpg"]):
        r = plot(sweep, "-o", os.path.join(tmp, "nope_figs"), *args, env=env)
        ok = r.returncode == 1 and r.stderr.strip().splitlines()[-1].startswith("plot: ") and not r.stdout.strip()
        check(ok, f"{' '.join(args)}: exit 1, 'plot: ...' on stderr" + why(r, ok))


def info_verdict(path):
    """hydroshell info's exit status, the runs its table calls damaged, and its last message
    (None when it printed no table: the file refused as a whole)."""
    r = subprocess.run([EXE, "info", path], capture_output=True, text=True, errors="replace", timeout=120)
    lines = r.stdout.splitlines()
    msgs = [l for l in r.stderr.splitlines() if l.startswith("hydroshell: ")]
    if not lines or not lines[0].startswith("run "):
        return r.returncode, None, msgs[-1] if msgs else ""
    return r.returncode, [l.split()[0] for l in lines[1:] if l.split()[1:] == ["damaged"]], msgs[-1] if msgs else ""


def mutants(tmp, env):
    """Bit flips of a small finished file: tools/plot against hydroshell info's verdict on each,
    and the same files read by h5py alone (tools/plot with no executable to find)."""
    d = os.path.join(tmp, "mutants")
    os.makedirs(d)
    src, r = simulate(d, "small", SMALL)
    if not check(r.returncode == 0, "the small file for the mutants is written" + why(r, r.returncode == 0)):
        return
    # a copy of tools/plot with no build/ beside it, run with no hydroshell on PATH or in $HYDROSHELL
    alone = os.path.join(d, "tools", "plot")
    os.makedirs(os.path.dirname(alone))
    shutil.copy(PLOT, alone)
    shutil.copy(os.path.join(os.path.dirname(PLOT), "hsresults.py"), os.path.dirname(alone))
    env_alone = {k: v for k, v in env.items() if k != "HYDROSHELL"}
    env_alone["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                        if p and not os.path.exists(os.path.join(p, "hydroshell")))
    with open(src, "rb") as f:
        ref = f.read()
    rng = random.Random(ARGS.seed)
    tally = {"files": 0, "sound": 0, "runs_damaged": 0, "other_damage": 0, "refused": 0, "tracebacks": 0, "bad": 0,
             "unverified_runs": 0, "unverified_tracebacks": 0, "unverified_hdf5_crashes": 0}
    for i in range(ARGS.mutants):
        data = bytearray(ref)
        offs = [rng.randrange(len(data)) for _ in range(rng.randrange(1, 4))]
        for o in offs:
            data[o] ^= 1 << rng.randrange(8)
        m = os.path.join(d, f"m{i}.h5")
        with open(m, "wb") as f:
            f.write(data)
        tally["files"] += 1
        out = os.path.join(d, f"m{i}_figs")
        # the per-run figures for every tenth: drawing is what takes the time
        args = [m, "-o", out] + ([] if i % 10 == 0 else ["--per-run"])
        bad = []
        rc, damaged, last = info_verdict(m)
        try:
            r = subprocess.run([PLOT, *args], capture_output=True, text=True, timeout=120, env=env)
        except subprocess.TimeoutExpired:
            r = None
            bad.append("tools/plot did not end in 120 s")
        if r is not None:
            if "Traceback" in r.stderr:
                tally["tracebacks"] += 1
                bad.append("a traceback: " + r.stderr.strip().splitlines()[-1][:200])
            if r.returncode not in (0, 1) or r.returncode != min(rc, 1):
                bad.append(f"exit {r.returncode} where hydroshell info exits {rc}")
            lines = r.stderr.splitlines()
            if damaged is None:
                tally["refused"] += 1
                if not lines or lines[-1] != "plot: " + last[len("hydroshell: "):]:
                    bad.append(f"refused without info's message ({last!r})")
            else:
                key = "runs_damaged" if damaged else "sound" if rc == 0 else "other_damage"
                tally[key] += 1
                unnamed = [n for n in damaged
                           if not any(re.search(rf"\brun {re.escape(n)}\b.*damaged", l) for l in lines)]
                if unnamed:
                    bad.append(f"damaged runs not named: {unnamed}")
        if damaged:
            # h5py alone, where info accepts the file as a whole: its errors name the run, no traceback
            try:
                ra = subprocess.run([alone, *args[:3], "--per-run"], capture_output=True, text=True, timeout=120,
                                    env=env_alone)
                tally["unverified_runs"] += 1
                if ra.returncode < 0:
                    # a signal inside HDF5 (a damaged link storage iterated): no Python code can catch it
                    tally["unverified_hdf5_crashes"] += 1
                elif "Traceback" in ra.stderr or ra.returncode not in (0, 1):
                    tally["unverified_tracebacks"] += 1
                    bad.append(f"unverified: exit {ra.returncode}, " + (ra.stderr.strip().splitlines() or [""])[-1][:200])
            except subprocess.TimeoutExpired:
                bad.append("unverified: tools/plot did not end in 120 s")
        if bad:
            tally["bad"] += 1
            check(False, f"mutant {i} (bits flipped at {offs}): " + "; ".join(bad))
        os.unlink(m)
        shutil.rmtree(out, ignore_errors=True)
    check(tally["bad"] == 0 and tally["tracebacks"] == 0 and tally["unverified_tracebacks"] == 0,
          f"{tally['files']} bit-flipped files: tools/plot names every run hydroshell info finds damaged, refuses "
          f"what info refuses with its message, exits as info does, never with a traceback: {tally}")


def main():
    tmp = tempfile.mkdtemp(prefix="hs_plot_")
    env = dict(os.environ, MPLCONFIGDIR=os.path.join(tmp, "mpl"), HYDROSHELL=EXE)
    os.environ["MPLCONFIGDIR"] = env["MPLCONFIGDIR"]
    try:
        check(os.access(PLOT, os.X_OK), "tools/plot exists and is executable")

        # A 1-D sweep with snapshots: every per-run figure, the regime map, the peak strains.
        sweep, r = simulate(tmp, "sweep", SWEEP)
        if check(r.returncode == 0, "the 1-D sweep runs" + why(r, r.returncode == 0)):
            out = os.path.join(tmp, "sweep_figs")
            names = [f"h0_00{i}_{k}.png" for i in range(3) for k in PER_RUN]
            expect_figures(plot(sweep, "-o", out, env=env), out,
                           names + ["regime_map.png", "peak_strain.png"], [], "1-D sweep")

            mod = load_plot_module()
            worst, n = shape_matches_snapshots(mod, sweep)
            check(n == 9 and worst < 1e-9,
                  f"the end-of-run shape formula reproduces the snapshot shapes ({n} snapshots, "
                  f"worst {worst:.2e} m)")

            # --runs: one run, so no study figures.
            out = os.path.join(tmp, "one_figs")
            expect_figures(plot(sweep, "-o", out, "--runs", "h0_001", env=env), out,
                           [f"h0_001_{k}.png" for k in PER_RUN],
                           ["regime_map.png", "peak_strain.png"] +
                           [f"h0_00{i}_{k}.png" for i in (0, 2) for k in PER_RUN], "--runs h0_001")

            # --per-run: per-run figures for one run, the study figures from all three.
            out = os.path.join(tmp, "per_run_figs")
            expect_figures(plot(sweep, "-o", out, "--per-run", "h0_002", env=env), out,
                           [f"h0_002_{k}.png" for k in PER_RUN] + ["regime_map.png", "peak_strain.png"],
                           [f"h0_00{i}_{k}.png" for i in (0, 1) for k in PER_RUN], "--per-run h0_002")
            out = os.path.join(tmp, "study_figs")
            expect_figures(plot(sweep, "-o", out, "--per-run", env=env), out, ["regime_map.png", "peak_strain.png"],
                           [f"h0_00{i}_{k}.png" for i in range(3) for k in PER_RUN], "--per-run with no name")

            # A run edited behind hydroshell's back (its digest no longer matches): named as
            # hydroshell info names it, not drawn, the others drawn, exit 1.
            edited = os.path.join(tmp, "edited.h5")
            shutil.copy(sweep, edited)
            with h5py.File(edited, "r+") as f:
                g = f["runs/h0_002"]
                g.attrs["status"] = "pending"
                del g["series"], g["snapshots"]
            out = os.path.join(tmp, "edited_figs")
            r = plot(edited, "-o", out, env=env)
            have = sorted(os.listdir(out)) if os.path.isdir(out) else []
            want = sorted([f"h0_00{i}_{k}.png" for i in (0, 1) for k in PER_RUN] + ["regime_map.png", "peak_strain.png"])
            ok = r.returncode == 1 and have == want and "Traceback" not in r.stderr and \
                f"{edited}: run h0_002 is damaged: its values or texts" in r.stderr
            check(ok, "an edited run: named damaged with hydroshell info's message, the others drawn, exit 1" + why(r, ok))

            # A pending run (what salvage declares in place of the damaged one) is skipped (and
            # said so), and the default folder is the file's stem.
            pend = os.path.join(tmp, "pending.h5")
            rs = subprocess.run([EXE, "salvage", edited, pend], capture_output=True, text=True, timeout=300)
            check(rs.returncode == 0, "salvage of the edited file declares its run pending" + why(rs, rs.returncode == 0))
            r = plot(pend, env=env)
            out = os.path.join(tmp, "pending_figures")
            expect_figures(r, out, [f"h0_00{i}_{k}.png" for i in (0, 1) for k in PER_RUN] +
                           ["regime_map.png", "peak_strain.png"],
                           [f"h0_002_{k}.png" for k in PER_RUN], "pending run, default folder")
            check("h0_002" in r.stderr and "pending" in r.stderr,
                  "the skipped pending run is reported on stderr")

            # Runs without series (output.series = false): no history to draw, no traceback, the
            # regime map drawn
            nos, r = simulate(tmp, "noseries", SWEEP.replace("snapshot_points = 21;",
                                                             "snapshot_points = 21; series = false;"))
            out = os.path.join(tmp, "noseries_figs")
            expect_figures(plot(nos, "-o", out, "--per-run", env=env), out, ["regime_map.png"],
                           [f"h0_00{i}_{k}.png" for i in range(3) for k in PER_RUN] + ["peak_strain.png"],
                           "runs without series")

        # Thin layers of three depths beside two runs of Wagner's deep water: deep_water.png, and
        # the study figures of the thin-layer runs (a Wagner run has no depth to place it at).
        deep, r = simulate(tmp, "deep", DEEP)
        if check(r.returncode == 0, "the deep-water study runs" + why(r, r.returncode == 0)):
            out = os.path.join(tmp, "deep_figs")
            expect_figures(plot(deep, "-o", out, "--per-run", env=env), out,
                           ["deep_water.png", "regime_map.png", "peak_strain.png"], [], "deep water beside layers")
            mod = load_plot_module()
            with h5py.File(deep, "r") as f:
                runs, _ = mod.load_runs(f, deep, None)
            check(sorted(r.flow for r in runs) == ["thin_layer"] * 3 + ["wagner"] * 2,
                  "the runs' flow is read from parameters@flow")
            # two Wagner runs alike (Wagner's flow has no depth): one figure, each run named
            out = os.path.join(tmp, "deep_svg")
            r = plot(deep, "-o", out, "--per-run", "--format", "svg", env=env)
            t = svg_text(os.path.join(out, "deep_water.svg"))
            named = [w for w in ("Wagner wagner, 0°", "Wagner wagner2, 0°", "thin layer, 0°", "Wagner wagner, 20°",
                                 "Wagner wagner2, 20°", "thin layer, 20°") if w not in t]
            check(r.returncode == 0 and not named and sorted(os.listdir(out)) ==
                  ["deep_water.svg", "peak_strain.svg", "regime_map.svg"],
                  f"two Wagner runs beside a depth sweep: one deep-water figure naming every curve (missing {named})")

        # A rigid run (no strains) beside a run that fails at its start (one sample).
        rigid, r = simulate(tmp, "rigid", RIGID)
        ok = r.returncode == 3 and os.path.exists(rigid)
        if check(ok, "the rigid file is written, its failing run reported (exit 3)" + why(r, ok)):
            out = os.path.join(tmp, "rigid_figs")
            expect_figures(plot(rigid, "-o", out, env=env), out,
                           [f"rigid_{k}.png" for k in PER_RUN if k != "strain"] + ["regime_map.png"],
                           ["rigid_strain.png", "peak_strain.png"] + [f"bad_{k}.png" for k in PER_RUN],
                           "rigid and failed runs")
            mod = load_plot_module()
            worst, n = shape_matches_snapshots(mod, rigid)
            check(n == 2 and worst < 1e-9,
                  f"the rigid shape formula reproduces the snapshot shapes ({n}, worst {worst:.2e} m)")

        # A 2x2 sweep without snapshots: no velocity figures; a 2-D regime map.
        grid, r = simulate(tmp, "grid", MAP)
        if check(r.returncode == 0, "the 2-D sweep runs" + why(r, r.returncode == 0)):
            out = os.path.join(tmp, "grid_figs")
            ks = [k for k in PER_RUN if k != "velocity"]
            expect_figures(plot(grid, "-o", out, env=env), out,
                           [f"map_00{i}_{k}.png" for i in range(4) for k in ks] +
                           ["regime_map.png", "peak_strain.png"],
                           [f"map_00{i}_velocity.png" for i in range(4)], "2-D sweep")
            mod = load_plot_module()
            with h5py.File(grid, "r") as f:
                runs = [mod.Run(n, f["runs"][n]) for n in f["runs"]]
            check(mod.varying_axes(runs) == [["thickness"], ["depth"]],
                  f"the swept keys are found, first axis first ({mod.varying_axes(runs)})")

        # A file with maps: a map figure and a threshold figure besides the study figures.
        maps, r = simulate(tmp, "maps", MAPS)
        if check(r.returncode == 0, "the maps run" + why(r, r.returncode == 0)):
            out = os.path.join(tmp, "maps_figs")
            expect_figures(plot(maps, "-o", out, "--per-run", env=env), out,
                           ["map_tb.png", "threshold_theta.png", "regime_map.png"], [], "maps")
            out = os.path.join(tmp, "maps_runs_figs")
            expect_figures(plot(maps, "-o", out, "--runs", "theta_000_00", "theta_000_01", env=env), out, [],
                           ["map_tb.png", "threshold_theta.png"], "maps with --runs (map figures left out)")
            mod = load_plot_module()
            with h5py.File(maps, "r") as f:
                ms, _ = mod.load_maps(f, maps)
                mp = [m for m in ms if m.name == "tb"][0]
                panels = mod.slices(mp, [])
            check(len(ms) == 2 and len(panels) == 2 and all(mask.sum() == mask.size // 2 for _, mask in panels),
                  f"a map with an over axis of two values is drawn as two panels of half its points each "
                  f"({[int(m.sum()) for _, m in panels]})")
            mod.map_geometry(mp)
            check(mp.axis_levels == [1, 1] and mp.axis_log == [False, False],
                  f"the figure finds each axis's levels and spacing from the points ({mp.axis_levels})")

        mixed_study(tmp, env)
        grouping_study(tmp, env)
        if os.path.exists(sweep):
            formats(sweep, tmp, env)

        # Errors: "plot: ..." on stderr, exit 1, nothing written.
        text_file = write(tmp, "notes.txt", "not a results file\n")
        other = os.path.join(tmp, "other.h5")
        with h5py.File(other, "w") as f:
            f["x"] = 1.0
        cases = [
            ("a missing file", [os.path.join(tmp, "missing.h5")]),
            ("a text file", [text_file]),
            ("an HDF5 file not written by hydroshell", [other]),
            ("a directory", [tmp]),
            ("no arguments", []),
        ]
        if os.path.exists(sweep):
            cases.append(("an unknown run name", [sweep, "--runs", "nope", "-o",
                                                  os.path.join(tmp, "nope_figs")]))
            cases.append(("a --hydroshell that is not an executable", [sweep, "--hydroshell", text_file, "-o",
                                                                       os.path.join(tmp, "nope_figs")]))
        for what, args in cases:
            r = plot(*args, env=env)
            lines = r.stderr.strip().splitlines()
            ok = r.returncode == 1 and bool(lines) and lines[-1].startswith("plot: ") \
                and not r.stdout.strip()
            check(ok, f"{what}: exit 1, 'plot: ...' on stderr" + why(r, ok))
        check(not os.path.exists(os.path.join(tmp, "missing_figures")) and
              not os.path.exists(os.path.join(tmp, "other_figures")) and
              not os.path.exists(os.path.join(tmp, "nope_figs")),
              "a failed plot creates no output folder")

        mutants(tmp, env)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print(f"plot: {results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
