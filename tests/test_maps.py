#!/usr/bin/python3
"""Maps through the command line, on real runs: a threshold found by search has the bracket
of the fine uniform sweep of the same points, an adaptive map's boundary cells are those of
the uniform grid of its finest resolution and hold the boundary known in closed form, the
results file's /maps group is complete (every dataset with units), `info` prints the
thresholds, --only and --shard treat maps as documented, a map `run` would refuse is refused by
`check` first (and by `run` before it writes anything), a map killed with SIGKILL resumes
to the same file as a straight run, and under mpirun (where built) gives the same file too.
A study with maps is one change of its output: commands racing it on the same file (salvage,
merge, run --force, info) change nothing, --force interrupted during the maps leaves the old
file whole, random SIGKILLs and a file-size limit met while the maps are written resume to the
straight run's file, and a study with an @include runs its maps.

The rigid circle is the test case: it descends at the impact speed, so its lowest point
reaches the bottom (gap `contact_gap` = 1e-3 h') at t = 0.999 h'/V exactly, and a run whose end
time comes first ends `time_limit`: the map over (end time, depth) has the boundary
end_time = 0.999 h'/V. With --real, the steel shell's threshold thickness (15 modes, h' 25 mm,
V 3.5 m/s) by bisection and by the secant method against a uniform sweep at 0.01 mm.

Usage: test_maps.py HYDROSHELL [--real]"""
import functools
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import h5py
import numpy as np

import hstest
from hstest import check, results, write

EXE = os.path.abspath(sys.argv[1])
# HDF5 leaks a few blocks of its own on its error paths through damaged files (tests/lsan.supp),
# which the byte-flipped copies of the safety trials reach (H5Aexists on a damaged root header)
SUPP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lsan.supp")
os.environ["LSAN_OPTIONS"] = (os.environ.get("LSAN_OPTIONS", "") + f":suppressions={SUPP}").lstrip(":")
REAL = "--real" in sys.argv[2:]

RIGID = """
defaults = { model = { structure = "rigid"; }; impact = { velocity = "3.5 m/s"; };
             output = { sample_interval = "0.01 ms"; }; };
sweeps = (
  { name = "u"; vary = ( { key = "water.depth"; values = ["5 mm", "10 mm"]; },
                         { key = "model.max_contact_angle"; from = 0.3; to = 0.9; steps = 65; } ); },
  { name = "g"; vary = ( { key = "solver.end_time"; from = "1 ms"; to = "5 ms"; steps = 17; },
                         { key = "water.depth"; from = "5 mm"; to = "15 mm"; steps = 9; } ); } );
maps = (
  { name = "tb"; map = ( { key = "solver.end_time"; from = "1 ms"; to = "5 ms"; steps = 5; },
                         { key = "water.depth"; from = "5 mm"; to = "15 mm"; steps = 3; } ); levels = 2; },
  { name = "theta"; threshold = { key = "model.max_contact_angle"; from = 0.3; to = 0.9; tolerance = 0.009375; };
    over = ( { key = "water.depth"; values = ["5 mm", "10 mm"]; } ); }
);
"""

# For the crash test: the map alone, with a fine sample grid so that its runs take a while.
RIGID_SLOW = """
defaults = { model = { structure = "rigid"; }; impact = { velocity = "3.5 m/s"; };
             output = { sample_interval = "0.0005 ms"; }; };
maps = ( { name = "tb"; map = ( { key = "solver.end_time"; from = "1 ms"; to = "5 ms"; steps = 5; },
                                { key = "water.depth"; from = "5 mm"; to = "15 mm"; steps = 3; } ); levels = 2; } );
"""

# A plain run, a map of two levels and a threshold: the study the safety trials act on
# (about 1 s); the threshold's rounds come after the map's group is written. The maps' runs
# write their series (output.series, off for a map's runs by default): a trial damages one.
STUDY = """
defaults = { model = { structure = "rigid"; }; impact = { velocity = "3.5 m/s"; };
             output = { sample_interval = "0.005 ms"; series = true; }; };
runs = ( { name = "plain"; } );
maps = ( { name = "tb"; map = ( { key = "solver.end_time"; from = "1 ms"; to = "5 ms"; steps = 5; },
                                { key = "water.depth"; from = "5 mm"; to = "15 mm"; steps = 3; } ); levels = 2; },
         { name = "theta"; threshold = { key = "model.max_contact_angle"; from = 0.3; to = 0.9; tolerance = 0.0375; };
           over = ( { key = "water.depth"; values = ["5 mm", "10 mm"]; } ); } );
"""

# Another config's small file: what the racing commands would write over the study's.
OTHER = """
defaults = { model = { structure = "rigid"; }; solver = { end_time = "1 ms"; }; };
runs = ( { name = "x"; } );
"""

STEEL = """
defaults = { shell = { material = "steel"; radius = "156 mm"; }; water = { depth = "25 mm"; };
             impact = { velocity = "3.5 m/s"; }; model = { modes = 15; };
             output = { sample_interval = "0.05 ms"; }; };
sweeps = ( { name = "h0"; vary = "shell.thickness"; from = "0.66 mm"; to = "0.98 mm"; steps = 33; } );
maps = (
  { name = "bis"; threshold = { key = "shell.thickness"; from = "0.66 mm"; to = "0.98 mm"; tolerance = "0.01 mm"; }; },
  { name = "sec"; method = "secant";
    threshold = { key = "shell.thickness"; from = "0.66 mm"; to = "0.98 mm"; tolerance = "0.01 mm"; }; }
);
"""



run = functools.partial(hstest.run, EXE)



def s(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def datasets(path, group, skip_wall=True):
    out = {}
    with h5py.File(path, "r") as f:
        if group not in f:
            return out

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not (skip_wall and name.endswith("wall_time")):
                out[name] = obj[()]
        f[group].visititems(visit)
    return out


def same(a, b):
    if a.keys() != b.keys():
        print("  keys differ:", sorted(set(a) ^ set(b))[:5])
        return False
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        eq = np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.array_equal(x, y)
        if not eq:
            print("  differs:", k)
            return False
    return True


def regimes_of(f, names):
    return [s(f["runs"][n].attrs["regime"]) for n in names]


def layout(f, name):
    """Every dataset of /maps/<name> carries units; the points are the map's runs, completed."""
    g = f["maps"][name]
    missing = []

    def visit(n, obj):
        if isinstance(obj, h5py.Dataset) and "units" not in obj.attrs:
            missing.append(n)
    g.visititems(visit)
    runs = [s(r) for r in g["points/run"][()]]
    ok = all(r in f["runs"] and s(f["runs"][r].attrs["status"]) == "completed" for r in runs)
    return missing, runs, ok


def series_maps(d):
    """A map's runs write no series unless asked (output.series), and the maps come out the same
    either way: the same points, labels, margins and ovalisations, read from the runs' peaks."""
    maps_only = RIGID.split("sweeps =")[0] + "maps =" + RIGID.split("maps =")[1]
    off = write(d, "maps_off.cfg", maps_only)
    on = write(d, "maps_on.cfg", maps_only.replace('sample_interval = "0.01 ms";',
                                                   'sample_interval = "0.01 ms"; series = true;'))
    fo, fn = os.path.join(d, "maps_off.h5"), os.path.join(d, "maps_on.h5")
    r1 = run("run", off, "-o", fo, "--quiet")
    r2 = run("run", on, "-o", fn, "--quiet")
    check(r1.returncode == 0 and r2.returncode == 0, "the maps run with and without their runs' series")
    with h5py.File(fo, "r") as a, h5py.File(fn, "r") as b:
        names = list(a["runs"])
        check(names == list(b["runs"]) and len(names) > 20 and
              not any("series" in a["runs"][n] for n in names) and all("series" in b["runs"][n] for n in names) and
              all("peaks" in a["runs"][n] for n in names),
              f"a map's {len(names)} runs: no series by default, series with output.series = true, peaks always")
        for m in ("tb", "theta"):
            pa, pb = a["maps"][m]["points"], b["maps"][m]["points"]
            ok = same({k: pa[k][()] for k in ("run", "regime", "margin", "ovalisation", "end_time")},
                      {k: pb[k][()] for k in ("run", "regime", "margin", "ovalisation", "end_time")})
            check(ok and list(pa) == list(pb), f"map {m}: the same points, labels and outcomes with series off and on")
        ca, cb = a["maps/tb/cells"], b["maps/tb/cells"]
        check(all(np.array_equal(ca[k][()], cb[k][()]) for k in ca), "map tb: the same boundary cells")


def rigid(d):
    cfg = write(d, "rigid.cfg", RIGID)
    r = run("check", cfg)
    check(r.returncode == 0 and "tb: map of solver.end_time" in r.stdout and "theta: threshold of" in r.stdout,
          "check prints the maps" + ("" if r.returncode == 0 else ": " + r.stderr.strip()))
    out = os.path.join(d, "rigid.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    if not check(r.returncode == 0 and os.path.exists(out), "the rigid study with its two maps runs" +
                 ("" if r.returncode == 0 else ": " + r.stderr.strip()[-300:])):
        return None
    with h5py.File(out, "r") as f:
        # the threshold of the contact angle at which the validity limit comes before the bottom
        missing, runs, ok = layout(f, "theta")
        check(not missing and ok, f"/maps/theta: every dataset has units ({missing}); its points are its completed runs")
        g = f["maps/theta"]
        t = g["thresholds"]
        depths = [0.005, 0.01]
        for line, h in enumerate(depths):
            sweep = [f"u_{line * 65 + k:03d}" for k in range(65)]
            theta = np.array([float(f["runs"][n]["solver"]["max_contact_angle"][()]) for n in sweep])
            regs = regimes_of(f, sweep)
            bottom = np.array([x == "bottom_centre" for x in regs])
            changes = int(np.sum(bottom[1:] != bottom[:-1]))
            k = int(np.argmax(bottom))
            lo, hi = float(t["lower"][line]), float(t["upper"][line])
            check(changes == 1 and lo == theta[k - 1] and hi == theta[k],
                  f"h' {h * 1e3:g} mm: the search's bracket [{lo:.6f}, {hi:.6f}] rad is the uniform sweep's "
                  f"[{theta[k - 1]:.6f}, {theta[k]:.6f}] (65 runs, one change)")
            check(int(t["runs"][line]) == 8 and s(t["status"][line]) == "converged" and
                  s(t["lower_regime"][line]) == "validity_limit" and s(t["upper_regime"][line]) == "bottom_centre",
                  f"h' {h * 1e3:g} mm: 8 runs = 2 + log2(64), converged, validity_limit below, bottom_centre above")
            lr, ur = s(t["lower_run"][line]), s(t["upper_run"][line])
            check(float(f["runs"][lr]["solver"]["max_contact_angle"][()]) == lo and
                  float(f["runs"][ur]["solver"]["max_contact_angle"][()]) == hi,
                  f"the two runs that bound it ({lr}, {ur}) are the bracket's ends")
        check(float(g["uniform_runs"][()]) == 2 * 65 and int(g["runs"][()]) == 16 and g["tolerance"].attrs["units"] == "rad",
              "the threshold records its runs (16), the uniform sweep's (130) and its tolerance in rad")

        # the map over (end time, depth): boundary end_time = 0.999 h'/V
        missing, runs, ok = layout(f, "tb")
        check(not missing and ok, f"/maps/tb: every dataset has units ({missing}); its points are its completed runs")
        g = f["maps/tb"]
        p = g["points"]
        te, h = p["solver_end_time"][()], p["water_depth"][()]
        regs = [s(x) for x in p["regime"][()]]
        want = ["time_limit" if a < 0.999 * b / 3.5 else "bottom_centre" for a, b in zip(te, h)]
        check(regs == want, f"every point of the map ends as the closed form says ({len(regs)} points)")
        cells_t, cells_h = g["cells/solver_end_time"][()], g["cells/water_depth"][()]
        crossed = all(c0 < 0.999 * h1 / 3.5 and c1 > 0.999 * h0 / 3.5 for (c0, c1), (h0, h1) in zip(cells_t, cells_h))
        check(len(cells_t) > 0 and crossed, f"each of the {len(cells_t)} boundary cells holds end_time = 0.999 h'/V")
        # the uniform grid of the finest resolution (17 x 9), run as sweep g: its cells whose corners differ
        grid = np.array([s(x) == "bottom_centre" for x in regimes_of(f, [f"g_{k:03d}" for k in range(17 * 9)])])
        grid = grid.reshape(17, 9)
        uni = {(i, j) for i in range(16) for j in range(8) if len({grid[i, j], grid[i + 1, j], grid[i, j + 1],
                                                                   grid[i + 1, j + 1]}) > 1}
        dt, dh = 4e-3 / 16, 10e-3 / 8
        mine = {(int(round((c0 - 1e-3) / dt)), int(round((h0 - 5e-3) / dh))) for (c0, _), (h0, _) in zip(cells_t, cells_h)}
        check(mine == uni, f"the map's boundary cells are those of the uniform grid of its finest resolution ({len(uni)})")
        check(float(g["uniform_runs"][()]) == 153 and int(g["runs"][()]) < 153 and s(g.attrs["status"]) == "complete"
              and int(g["levels_done"][()]) == 2,
              f"the map: {int(g['runs'][()])} runs against 153 uniform, 2 levels, complete")
        names = set(f["runs"])
        check(names == {s(x) for x in f["run_table"][()]} and len(names) == 130 + 153 + int(g["runs"][()]) + 16,
              "/run_table lists every run of the file, the maps' included")
    r = run("info", out)
    check(r.returncode == 0 and "map theta: threshold of model.max_contact_angle by bisection" in r.stdout and
          "validity_limit" in r.stdout and "map tb: map of solver.end_time x water.depth" in r.stdout,
          "info prints the maps after the run table")
    lines = [l for l in r.stdout.splitlines() if l.strip().startswith("5 mm")]
    with h5py.File(out, "r") as f:
        lo = float(f["maps/theta/thresholds/lower"][0])
    check(len(lines) == 1 and f"{lo:.6g}" in lines[0] and "converged" in lines[0],
          "info's threshold line for h' 5 mm gives the bracket: " + (lines[0].strip() if lines else "none"))
    damaged = os.path.join(d, "damaged.h5")
    shutil.copy(out, damaged)
    with h5py.File(damaged, "r+") as f:
        del f["maps/theta/thresholds/lower"]
    r = run("info", damaged)
    check(r.returncode == 1 and "/maps/theta cannot be read" in r.stderr and "\nu_000 " in r.stdout,
          "info on a damaged /maps: the runs still listed, then a message and exit 1: " + r.stderr.strip())
    return out


def capped(d, serial):
    """A cap that leaves out the last level: the map stops there and says what it would cost."""
    if serial is None:
        return
    with h5py.File(serial, "r") as f:
        g = f["maps/tb"]
        lvl = g["points/level"][()]
        k1, total = int(np.sum(lvl <= 1)), int(g["runs"][()])
    text = RIGID_SLOW.replace("0.0005 ms", "0.01 ms").replace("levels = 2; }", f"levels = 2; max_runs = {k1}; }}")
    out = os.path.join(d, "capped.h5")
    r = run("run", write(d, "capped.cfg", text), "-o", out, "--quiet")
    with h5py.File(out, "r") as f:
        g = f["maps/tb"]
        ok = (s(g.attrs["status"]) == "capped" and int(g["runs"][()]) == k1 and int(g["levels_done"][()]) == 1 and
              int(g["next_level_runs"][()]) == total - k1)
    check(r.returncode == 0 and ok and "which needs" in r.stdout,
          f"max_runs {k1}: the map stops after level 1, capped, and counts the {total - k1} runs level 2 needs")


def options(d):
    cfg = write(d, "rigid.cfg", RIGID)
    out = os.path.join(d, "only.h5")
    r = run("run", cfg, "-o", out, "--only", "theta", "--quiet")
    with h5py.File(out, "r") as f:
        names = list(f["runs"])
        maps = list(f.get("maps", {}))
    check(r.returncode == 0 and maps == ["theta"] and all(n.startswith("theta_") for n in names) and len(names) == 16,
          f"--only THE_MAP runs that map only ({len(names)} runs, maps {maps})")
    r = run("run", cfg, "-o", os.path.join(d, "shard.h5"), "--shard", "0/2")
    check(r.returncode == 1 and "maps cannot be sharded" in r.stderr, "--shard refuses maps: " + r.stderr.strip())
    r = run("run", cfg, "-o", os.path.join(d, "shard.h5"), "--shard", "0/2", "--only", "u_000", "--quiet")
    check(r.returncode == 0, "--shard with --only leaving the maps out runs")
    bad = write(d, "bad.cfg", "maps = (\n  { name = \"m\";\n    threshold = { key = \"model.modes\"; from = 1; to = 9; tolerance = 1; }; }\n);\n")
    before = set(os.listdir(d))
    r = run("run", bad, "-o", os.path.join(d, "bad.h5"))
    check(r.returncode == 1 and f"{bad}:3:" in r.stderr and set(os.listdir(d)) == before,
          "a bad map: file:line on stderr, exit 1, nothing written")


def refused(d):
    """Maps that `run` used to refuse only after it had written an empty OUT: `check` refuses
    them at the line at fault, and so does `run`, before it creates any file."""
    axis = '{ key = "water.depth"; from = "10 mm"; to = "20 mm"; steps = %d; }'
    thr = 'threshold = { key = "water.depth"; from = "10 mm"; to = "20 mm"; tolerance = "1 mm"; };'
    cases = (("levels", f'{{ name = "m"; levels = 16;\n    map = ( {axis % 1000} ); }}', 2, "intervals"),
             ("max_runs = 1", f'{{ name = "m"; {thr}\n    max_runs = 1; }}', 3, "max_runs"),
             ("max_runs below the coarse grid", f'{{ name = "m"; levels = 1; map = ( {axis % 5} );\n'
              '    max_runs = 4; }', 3, "coarse grid"),
             ("a coarse grid of 1e10 points", f'{{ name = "m"; levels = 0;\n    map = ( {axis % 100000},\n'
              '      { key = "impact.velocity"; from = 1.0; to = 4.0; steps = 100000; } ); }', 3, "10000000000"))
    for i, (what, body, line, frag) in enumerate(cases):
        sub = os.path.join(d, f"refused{i}")
        os.makedirs(sub)
        cfg = write(sub, "m.cfg", f"maps = (\n  {body}\n);\n")
        before = sorted(os.listdir(sub))
        c = run("check", cfg)
        t0 = time.time()
        r = run("run", cfg, "-o", os.path.join(sub, "out.h5"))
        dt = time.time() - t0
        check(c.returncode == 1 and r.returncode == 1 and f"{cfg}:{line}:" in c.stderr and frag in c.stderr and
              r.stderr == c.stderr and sorted(os.listdir(sub)) == before and dt < 1.0,
              f"{what}: check and run refuse it alike at m.cfg:{line}, run in {dt:.2f} s writing nothing: "
              f"{r.stderr.strip()}")


def crash(d):
    cfg = write(d, "slow.cfg", RIGID_SLOW)
    straight = os.path.join(d, "straight.h5")
    r = run("run", cfg, "-o", straight, "--quiet")
    if not check(r.returncode == 0, "the slow map runs straight"):
        return
    with h5py.File(straight, "r") as f:
        p = f["maps/tb/points"]
        level1 = [s(n) for n, l in zip(p["run"][()], p["level"][()]) if l == 1]
    out = os.path.join(d, "killed.h5")
    proc = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen, t0 = False, time.time()
    while time.time() - t0 < 600:
        line = proc.stderr.readline()
        if not line:
            break
        if f"{level1[0]}: completed" in line:
            seen = True
            break
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with h5py.File(out + ".partial", "r") as f:
        done = sum(1 for n in f["runs"] if s(f["runs"][n].attrs["status"]) == "completed")
        has_map = "maps" in f
    total = len(datasets(straight, "maps")["tb/points/run"])
    check(seen and 15 < done < total and not has_map,
          f"SIGKILL during the map's first refinement level: {done} of {total} runs completed, no /maps yet")
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and os.path.exists(out) and not os.path.exists(out + ".partial"), "--resume completes the map")
    check(same(datasets(straight, "maps"), datasets(out, "maps")), "the resumed /maps equals the straight run's")
    check(same(datasets(straight, "runs"), datasets(out, "runs")), "and so does every run, dataset by dataset")
    with h5py.File(straight, "r") as a, h5py.File(out, "r") as b:
        check(list(a["runs"]) == list(b["runs"]), "the runs in the same order")


def whole(path):
    """The runs and maps of a finished file (None if it cannot be read)."""
    try:
        return {**datasets(path, "runs"), **{"maps/" + k: v for k, v in datasets(path, "maps").items()}}
    except OSError:
        return None


def file_bytes(path):
    """The bytes of a file, None if it is not there."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        return None


def salvaged(cfg, damaged, sal, ref):
    """`salvage DAMAGED SAL` then `run --resume` of SAL: (True, "") when that ends with the
    straight run's data ref, else (False, why)."""
    rs = run("salvage", damaged, sal)
    rr = run("run", cfg, "-o", sal, "--resume", "--quiet") if rs.returncode == 0 else rs
    if rr.returncode == 0 and same(ref, whole(sal) or {}):
        return True, ""
    return False, f"salvage {rs.returncode}, resume {rr.returncode} {rr.stderr.strip()[-150:]}"


def safety(d):
    # under AddressSanitizer every run costs several times more: fewer random trials there
    sanitized = b"libasan" in subprocess.run(["ldd", EXE], capture_output=True).stdout
    base = os.path.join(d, "safety")
    os.makedirs(base)
    cfg = write(base, "study.cfg", STUDY)
    straight = os.path.join(base, "straight.h5")
    t0 = time.time()
    r = run("run", cfg, "-o", straight, "--quiet")
    span = time.time() - t0
    if not check(r.returncode == 0, f"the safety study runs straight ({span:.2f} s)"):
        return
    ref = whole(straight)
    other_cfg = write(base, "other.cfg", OTHER)
    other = os.path.join(base, "other.h5")
    run("run", other_cfg, "-o", other, "--quiet")

    # an @include'd defaults group: the maps' rounds carry the study's whole identity
    write(base, "common.cfg", STUDY.split("runs =")[0])
    inc = write(base, "inc.cfg", '@include "common.cfg"\n' + "runs =" + STUDY.split("runs =")[1])
    out = os.path.join(base, "inc.h5")
    r = run("run", inc, "-o", out, "--quiet")
    check(r.returncode == 0 and same(ref, whole(out) or {}),
          "a study whose defaults are @include'd runs its map: " + (r.stderr.strip()[-200:] or "the straight file"))

    # commands racing the study on its output: from the moment it holds the lock (its .partial
    # exists) through the map's rounds and the writing of its group, to the threshold's first
    # run, well before the study lets go (a command started later may rightly get in)
    out = os.path.join(base, "race.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    lines = []
    reader = threading.Thread(target=lambda: lines.extend(p.stderr), daemon=True)
    reader.start()
    t0 = time.time()
    while not os.path.exists(out + ".partial") and p.poll() is None and time.time() - t0 < 60:
        time.sleep(0.002)
    tried, got_in = 0, []
    races = [["salvage", other, out], ["merge", out, other], ["run", other_cfg, "-o", out, "--force", "--quiet"],
             ["info", out]]
    while p.poll() is None and not any("theta_" in line and "completed" in line for line in list(lines)):
        cmd = races[tried % len(races)]
        r = run(*cmd)
        tried += 1
        if r.returncode == 0 and cmd[0] != "info":
            got_in.append(cmd[0])
    p.wait()
    reader.join(timeout=60)
    check(p.returncode == 0 and tried >= 4 and not got_in and same(ref, whole(out) or {}),
          f"{tried} commands racing the study on its output: none got in ({got_in[:4]}), the study's file equals "
          "the straight run's" + (": " + "".join(lines).strip()[-200:] if p.returncode else ""))

    # --force over another config's complete file, interrupted during the map
    out = os.path.join(base, "force.h5")
    shutil.copy(other, out)
    before = file_bytes(out)
    p = subprocess.Popen([EXE, "run", cfg, "-o", out, "--force"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    seen, t0 = False, time.time()
    while time.time() - t0 < 600:
        line = p.stderr.readline()
        if not line:
            break
        if "tb_04_4: completed" in line:
            seen = True
            break
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=600)
    check(seen and p.returncode == 130 and file_bytes(out) == before and os.path.exists(out + ".partial"),
          f"--force interrupted during the map (exit {p.returncode}): the old file is whole, the new one left to resume")
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and same(ref, whole(out) or {}) and not os.path.exists(out + ".partial"),
          "... and --resume of it ends with the straight run's file" + (": " + r.stderr.strip()[-200:] if r.returncode else ""))

    # a map's run damaged in a finished file (one byte of its data): --resume computes it
    # again, in its place in the run table
    out = os.path.join(base, "damaged.h5")
    shutil.copy(straight, out)
    with h5py.File(straight, "r") as f:
        order = [s(n) for n in f["run_table"][()]]
        victim = order[len(order) // 2]
        info = f["runs"][victim]["series"]["time"].id.get_chunk_info(0)
    with open(out, "r+b") as fh:
        fh.seek(info.byte_offset + info.size // 2)
        b = fh.read(1)
        fh.seek(info.byte_offset + info.size // 2)
        fh.write(bytes([b[0] ^ 0xFF]))
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    with h5py.File(out, "r") as f:
        after = [s(n) for n in f["run_table"][()]]
    check(r.returncode == 0 and victim in r.stderr and same(ref, whole(out) or {}) and after == order,
          f"the map's run {victim} damaged: --resume computes it again, in its place ({after.index(victim) if victim in after else None} "
          f"of {len(order)}), to the straight run's file" + (": " + r.stderr.strip()[-200:] if r.returncode else ""))

    # byte-flipped copies of the finished file: --resume ends with the straight run's file, or
    # refuses without a signal and changing nothing; where it names salvage, salvage and a
    # resume of what it saved end with the straight run's file
    rng = random.Random(11)
    size = os.path.getsize(straight)
    bad, tally = [], {"resumed": 0, "salvaged": 0, "refused": 0}
    mutants = 4 if sanitized else 10
    for i in range(mutants):
        out = os.path.join(base, f"mut{i}.h5")
        shutil.copy(straight, out)
        # half in the first 64 KiB (the root, the run table, /runs' index), half anywhere
        at = rng.randrange(0, min(size, 65536)) if i % 2 == 0 else rng.randrange(0, size)
        with open(out, "r+b") as fh:
            fh.seek(at)
            b = fh.read(1)
            fh.seek(at)
            fh.write(bytes([b[0] ^ (1 << rng.randrange(8))]))
        before = file_bytes(out)
        r = run("run", cfg, "-o", out, "--resume", "--quiet")
        if r.returncode < 0 or r.returncode > 128:
            bad.append(f"byte {at}: resume exit {r.returncode}")
        elif r.returncode == 0:
            if same(ref, whole(out) or {}):
                tally["resumed"] += 1
            else:
                bad.append(f"byte {at}: resumed to other data")
        elif file_bytes(out) != before:
            bad.append(f"byte {at}: a refused resume changed the file")
        elif "salvage" in r.stderr:
            ok, why = salvaged(cfg, out, os.path.join(base, f"mut{i}.salvaged.h5"), ref)
            if ok:
                tally["salvaged"] += 1
            else:
                bad.append(f"byte {at}: {why}")
        else:
            tally["refused"] += 1
        for name in os.listdir(base):
            if name.startswith(f"mut{i}."):
                os.unlink(os.path.join(base, name))
    check(not bad, f"{mutants} byte-flipped copies of the map study's file: {tally} {bad[:2]}")

    # random SIGKILLs of the study, each resumed; a kill while HDF5 has recorded a file end the
    # file has not reached yet leaves it cut short, which --resume refuses naming salvage:
    # salvage and a resume of what it saved must then end with the straight run's file
    rng = random.Random(7)
    trials = 4 if sanitized else 8
    bad, tally = [], {"resumed": 0, "salvaged": 0}
    for i in range(trials):
        out = os.path.join(base, f"kill{i}.h5")
        p = subprocess.Popen([EXE, "run", cfg, "-o", out, "--quiet"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        delay = rng.uniform(0.0, span * 1.05)
        time.sleep(delay)
        p.kill()
        p.wait()
        r = run("run", cfg, "-o", out, "--resume", "--quiet")
        if r.returncode == 0 and same(ref, whole(out) or {}):
            tally["resumed"] += 1
        elif r.returncode == 1 and "cut short" in r.stderr and "salvage" in r.stderr:
            ok, why = salvaged(cfg, out + ".partial", os.path.join(base, f"kill{i}.salvaged.h5"), ref)
            if ok:
                tally["salvaged"] += 1
            else:
                bad.append(f"{delay:.2f} s: {why}")
        else:
            bad.append(f"{delay:.2f} s: exit {r.returncode} {r.stderr.strip()[:300]}")
        for name in os.listdir(base):
            if name.startswith(f"kill{i}."):
                os.unlink(os.path.join(base, name))
    check(not bad, f"{trials} random SIGKILLs of the map study: each resumed, or salvaged and resumed, to the "
          f"straight run's file: {tally} {bad[:2]}")

    # a file-size limit met while the map's group is written (the runs all fit): no signal
    # exit, and --resume without the limit ends with the straight run's file
    size = os.path.getsize(straight)
    bad = []
    limits = [size - k * 4096 for k in ((3,) if sanitized else (1, 3, 9))]
    for i, lim in enumerate(limits):
        out = os.path.join(base, f"fsize{i}.h5")
        r = subprocess.run(["bash", "-c", f"ulimit -f {lim // 1024}; exec '{EXE}' run '{cfg}' -o '{out}' --quiet"],
                           capture_output=True, text=True, timeout=600)
        first = r.returncode
        r2 = run("run", cfg, "-o", out, "--resume", "--quiet")
        if first < 0 or first > 128 or r2.returncode != 0 or not same(ref, whole(out) or {}):
            bad.append(f"limit {lim // 1024} KiB: exit {first}, resume {r2.returncode} {r2.stderr.strip()[-150:]}")
    check(not bad, f"file-size limits {limits[-1] // 1024}-{limits[0] // 1024} KiB during the map's write: no signal "
          f"exit, each resumed to the straight run's file {bad[:2]}")


def mpi(d, serial):
    r = run("--version")
    if "MPI: yes" not in r.stdout or shutil.which("mpirun") is None or serial is None:
        print("note: no MPI in this build; the map under mpirun is not tested")
        return
    # Open MPI's own allocations would fail a sanitizer build's leak check (test `mpi` runs
    # the release build only, for the same reason)
    ldd = subprocess.run(["ldd", EXE], capture_output=True, text=True)
    if "libasan" in ldd.stdout:
        print("note: a sanitizer build; the map under mpirun is tested in the release build")
        return
    cfg = write(d, "rigid.cfg", RIGID)
    out = os.path.join(d, "mpi.h5")
    r = subprocess.run(["mpirun", "--oversubscribe", "--allow-run-as-root", "-n", "2", EXE, "run", cfg, "-o", out,
                        "--quiet"], capture_output=True, text=True, timeout=900)
    check(r.returncode == 0, "the maps run under mpirun -n 2" + ("" if r.returncode == 0 else ": " + r.stderr[-300:]))
    check(same(datasets(serial, "maps"), datasets(out, "maps")) and same(datasets(serial, "runs"), datasets(out, "runs")),
          "mpirun -n 2 writes the serial file's maps and runs")


def steel(d):
    cfg = write(d, "steel.cfg", STEEL)
    out = os.path.join(d, "steel.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    if not check(r.returncode == 0, "the steel threshold and its sweep run" + ("" if r.returncode == 0 else r.stderr[-300:])):
        return
    with h5py.File(out, "r") as f:
        sweep = [f"h0_{k:03d}" for k in range(33)]
        h0 = np.array([float(f["runs"][n]["parameters"]["thickness"][()]) for n in sweep])
        bottom = np.array([g in ("bottom_centre", "fluid_capture") for g in regimes_of(f, sweep)])
        changes = int(np.sum(bottom[1:] != bottom[:-1]))
        k = int(np.argmax(bottom))
        t = f["maps/bis/thresholds"]
        lo, hi = float(t["lower"][0]), float(t["upper"][0])
        check(changes == 1 and lo == h0[k - 1] and hi == h0[k] and int(t["runs"][0]) == 7,
              f"steel: bisection's bracket [{lo * 1e3:.2f}, {hi * 1e3:.2f}] mm in 7 runs is the 33-run sweep's "
              f"[{h0[k - 1] * 1e3:.2f}, {h0[k] * 1e3:.2f}] mm")
        t = f["maps/sec/thresholds"]
        slo, shi = float(t["lower"][0]), float(t["upper"][0])
        check(s(t["status"][0]) == "converged" and shi - slo <= 1e-5 * (1 + 1e-9) and slo < h0[k] and shi > h0[k - 1],
              f"steel: the secant's bracket [{slo * 1e3:.4f}, {shi * 1e3:.4f}] mm ({int(t['runs'][0])} runs) meets the "
              "sweep's and is no wider than 0.01 mm")


def main():
    d = tempfile.mkdtemp(prefix="hs_maps_")
    try:
        if REAL:
            steel(d)
        else:
            series_maps(d)
            serial = rigid(d)
            capped(d, serial)
            options(d)
            refused(d)
            crash(d)
            safety(d)
            mpi(d, serial)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print(f"maps: {results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
