"""The measurements of benchmarks/runcost (which builds both executables and calls this):
    runcost.py OLD_EXE NEW_EXE TMPDIR OLD_LABEL NEW_LABEL REPEATS [CASE...]
Each case's command runs REPEATS times with each executable, alternating, in TMPDIR; the wall
time is the whole command's. Markdown on stdout."""
import math
import os
import statistics
import subprocess
import sys
import time

import h5py

old, new, tmp, old_label, new_label = sys.argv[1:6]
repeats = int(sys.argv[6])
cases = sys.argv[7:] or ["sweep", "gfp50", "capture", "modes", "map"]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

POINT = """defaults = {{
  shell  = {{ material = "{material}"; radius = "{radius}"; thickness = "{thickness}"; }};
  impact = {{ velocity = "{velocity}"; }};
  water  = {{ depth = "{depth}"; }};
  model  = {{ modes = {modes}; }};
  solver = {{ end_time = "100 ms"; }};
}};
runs = ( {{ name = "point"; }} );
"""
CAPTURE = dict(material="steel", radius="156 mm", thickness="0.5 mm", velocity="3.5 m/s", depth="5 mm")
GFP50 = dict(material="gfp", radius="156 mm", thickness="2 mm", velocity="1.5 m/s", depth="10 mm", modes=50)


def point_config(name, **kw):
    path = os.path.join(tmp, name + ".cfg")
    with open(path, "w") as f:
        f.write(POINT.format(**kw))
    return path


def run(exe, cfg, out):
    """Wall time of one `hydroshell run`, and the totals of its runs' statistics."""
    t = time.perf_counter()
    subprocess.run([exe, "run", cfg, "-o", out, "--force", "--quiet"], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    tot = {"runs": 0, "steps": 0, "rhs_evals": 0, "basis_refreshes": 0, "integration": 0.0}
    with h5py.File(out, "r") as f:
        for g in f["runs"].values():
            s = g["solver/statistics"]
            tot["runs"] += 1
            for k in ("steps", "rhs_evals", "basis_refreshes"):
                tot[k] += int(s[k][()])
            tot["integration"] += float(s["wall_time"][()])
    tot["bytes"] = os.path.getsize(out)
    return wall, tot


def measure(cfg, k):
    """k alternating runs of each executable: median walls and the last statistics of each."""
    walls = {old: [], new: []}
    stats = {}
    for _ in range(k):
        for exe in (old, new):
            w, s = run(exe, cfg, os.path.join(tmp, "out.h5"))
            walls[exe].append(w)
            stats[exe] = s
    return statistics.median(walls[old]), statistics.median(walls[new]), stats[old], stats[new]


def row(label, cfg, k):
    wo, wn, so, sn = measure(cfg, k)
    print(f"| {label} | {so['runs']} | {wo:.3f} | {wn:.3f} | {wn / wo:.3f} | {so['integration']:.3f} | "
          f"{sn['integration']:.3f} | {so['rhs_evals']} | {sn['rhs_evals']} | {so['bytes'] / 1e6:.1f} | "
          f"{sn['bytes'] / 1e6:.1f} |")
    return wo, wn, so, sn


print(f"Whole `hydroshell run` commands, old = {old_label}, new = {new_label}; medians of {repeats} "
      "alternating repeats (maps and the modes scan from 100 modes: one), wall time of the command; "
      "`integration` is the sum of the runs' own solver wall times (samples included).")
print()
print("| case | runs | old wall (s) | new wall (s) | new/old | old integration (s) | new integration (s) | "
      "old rhs | new rhs | old file (MB) | new file (MB) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
if "sweep" in cases:
    row("sweep200 (15 modes, samples every 0.01 ms)", os.path.join(root, "benchmarks", "sweep200.cfg"), repeats)
if "gfp50" in cases:
    row("glass-fibre, 50 modes", point_config("gfp50", **GFP50), repeats)
if "capture" in cases:
    for n in (25, 70):
        row(f"thin-steel capture point, {n} modes", point_config(f"cap{n}", modes=n, **CAPTURE), repeats)
if "map" in cases:
    row("gfp_map (regime map, at most 400 runs)", os.path.join(root, "config", "paper", "gfp_map.cfg"), 1)
sys.stdout.flush()

if "modes" in cases:
    print()
    print("The thin-steel capture point against the mode count:")
    print()
    print("| N | old wall (s) | new wall (s) | new/old | old steps | new steps | old rhs | new rhs | "
          "old bases | new bases |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    ns, wold, wnew = [], [], []
    for n in (15, 25, 35, 50, 70, 100, 140, 200):
        cfg = point_config(f"n{n}", modes=n, **CAPTURE)
        wo, wn, so, sn = measure(cfg, repeats if n < 100 else 1)
        print(f"| {n} | {wo:.3f} | {wn:.3f} | {wn / wo:.3f} | {so['steps']} | {sn['steps']} | {so['rhs_evals']} | "
              f"{sn['rhs_evals']} | {so['basis_refreshes']} | {sn['basis_refreshes']} |")
        sys.stdout.flush()
        if n >= 25:
            ns.append(n), wold.append(wo), wnew.append(wn)

    def slope(x, y):
        lx, ly = [math.log(v) for v in x], [math.log(v) for v in y]
        mx, my = statistics.fmean(lx), statistics.fmean(ly)
        return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)

    print()
    print(f"Wall time ~ N^p over N = 25-200: old p = {slope(ns, wold):.2f}, new p = {slope(ns, wnew):.2f}.")
