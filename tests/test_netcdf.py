"""A results file as netCDF-4 readers see it (docs/output.md, "From Python"): every group of a
mixed study (thin layer and Wagner, two materials, probes and snapshots, a sweep, a threshold
with an over axis and an adaptive map) opens in xarray through both engines with every
dimension named by a scale (no phony dimensions), every variable carries a units attribute and
a name without dots, strings come back as str, and ncdump reads the file; the values xarray
gives are h5py's. Usage: test_netcdf.py HYDROSHELL"""
import os
import shutil
import subprocess
import sys
import tempfile
import warnings

import h5py
import numpy as np
import xarray as xr

with warnings.catch_warnings():
    # Debian's netCDF4 and cftime were built against an older numpy: a warning at import, harmless
    warnings.filterwarnings("ignore", message="numpy.ndarray size changed")
    import netCDF4  # noqa: F401

from hstest import check, results, run, write

CFG = """
defaults = {
  shell  = { material = "aluminium"; radius = "0.5 m"; thickness = "5 mm"; };
  water  = { depth = "40 mm"; };
  impact = { velocity = "4 m/s"; };
  model  = { modes = 8; };
  output = { sample_interval = "0.5 ms"; probe_angles = ["0 deg", "15 deg"];
             snapshot_times = ["2 ms", "4 ms"]; snapshot_points = 5; };
};
runs = ( { name = "wagner"; model = { flow = "wagner"; }; solver = { end_time = "20 ms"; }; },
         { name = "gfp"; shell = { material = "gfp"; }; solver = { end_time = "20 ms"; }; },
         { name = "rigid"; model = { structure = "rigid"; }; solver = { end_time = "10 ms"; }; } );
sweeps = ( { name = "h0"; vary = "shell.thickness"; values = ["4 mm", "6 mm"]; } );
maps = (
  { name = "entry"; threshold = { key = "impact.velocity"; from = "1 m/s"; to = "6 m/s"; tolerance = "1 m/s"; };
    over = ( { key = "water.depth"; values = ["30 mm", "50 mm"]; } ); },
  { name = "grid"; map = ( { key = "impact.velocity"; from = "2 m/s"; to = "6 m/s"; steps = 2; },
                           { key = "water.depth"; from = "20 mm"; to = "60 mm"; steps = 2; } ); levels = 1; }
);
"""


def groups(path):
    out = ["/"]
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.append(n) if isinstance(o, h5py.Group) else None)
    return out


def docs_example(out, d):
    """The lines of docs/output.md's "From Python", as a reader would paste them, on this file."""
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "..", "docs", "output.md")) as f:
        text = f.read()
    part = text.split("## From Python", 1)[1]
    lines = []
    for line in part.splitlines()[1:]:
        if line.startswith("## "):
            break
        if line.startswith("    "):
            lines.append(line[4:])
        elif lines:
            break
    code = "\n".join(lines).replace('"tools"', repr(os.path.join(here, "..", "tools"))).replace('"out.h5"', repr(out))
    script = write(d, "example.py", code + "\n")
    r = subprocess.run(["/usr/bin/python3", script], capture_output=True, text=True,
                       cwd=d)
    check(r.returncode == 0 and len(lines) == 5 and "gfp" in r.stdout and "wagner" in r.stdout,
          f"docs/output.md's {len(lines)}-line example runs and prints the table: {r.stderr[-300:]}")


def readme_example(exe, d):
    """The README's table example, on the main job's study: it runs and prints what it shows."""
    here = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    with open(os.path.join(here, "README.md")) as f:
        part = f.read().split("## The results as a table", 1)[1]
    blocks, cur = [], []
    for line in part.splitlines():
        if line.startswith("## "):
            break
        if line.startswith("    "):
            cur.append(line[4:])
        elif cur and line.strip():
            blocks.append(cur)
            cur = []
    if cur:
        blocks.append(cur)
    out = os.path.join(d, "default.h5")
    r = run(exe, "run", os.path.join(here, "config", "default.cfg"), "-o", out, "-q")
    if not check(r.returncode == 0 and len(blocks) >= 2, f"the main job's study runs ({r.returncode})"):
        return
    cmd = "\n".join(blocks[0]).replace('"default.h5"', f'"{out}"')
    p = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, cwd=here)
    got = [l.split() for l in p.stdout.splitlines()]
    want = [l.split() for l in blocks[1]]
    check(p.returncode == 0 and got == want, f"the README's table example prints what the README shows: {p.stdout!r} "
          f"{p.stderr[-200:]}")


def main(exe):
    d = tempfile.mkdtemp(prefix="hs_netcdf_")
    try:
        cfg = write(d, "mixed.cfg", CFG)
        out = os.path.join(d, "mixed.h5")
        r = run(exe, "run", cfg, "-o", out, "-q")
        check(r.returncode == 0, f"the mixed study runs (exit {r.returncode}) {r.stderr[-300:]}")
        gs = groups(out)
        check(any(g.endswith("/snapshots") for g in gs) and any(g.endswith("/cells") for g in gs) and
              any(g.endswith("/thresholds") for g in gs) and any(g.endswith("/events") for g in gs),
              f"the file has snapshots, cells, thresholds and events groups ({len(gs)} groups)")
        bad = {"h5netcdf": [], "netcdf4": []}
        nounits, dotted, nonstr, mismatch = [], [], [], []
        with h5py.File(out, "r") as f:
            for g in gs:
                for eng in bad:
                    try:
                        with warnings.catch_warnings():
                            warnings.simplefilter("error")
                            ds = xr.open_dataset(out, group=g, engine=eng)
                    except Exception as e:  # noqa: BLE001 - every failure is the finding
                        bad[eng].append(f"{g}: {type(e).__name__}: {str(e)[:100]}")
                        continue
                    with ds:
                        if any(str(k).startswith("phony_dim") for k in ds.sizes):
                            bad[eng].append(f"{g}: phony dimensions {list(ds.sizes)}")
                        for name, v in ds.variables.items():
                            where = f"{g}/{name}"
                            if "units" not in v.attrs:
                                nounits.append(where)
                            if "." in str(name):
                                dotted.append(where)
                            if v.dtype == object and v.size and not all(isinstance(x, str) for x in v.values.ravel()):
                                nonstr.append(where)
                            if eng == "h5netcdf" and v.dtype.kind in "fiu" and v.size:
                                h = f[g][name][()] if g != "/" else f[name][()]
                                if not np.array_equal(np.asarray(h), v.values, equal_nan=v.dtype.kind == "f"):
                                    mismatch.append(where)
        for eng, b in bad.items():
            check(not b, f"every one of {len(gs)} groups opens with engine {eng}, dimensions named: {b[:3]}")
        check(not nounits, f"every variable has a units attribute: {sorted(set(nounits))[:5]}")
        check(not dotted, f"no variable name holds a dot: {sorted(set(dotted))[:5]}")
        check(not nonstr, f"xarray returns strings as str: {sorted(set(nonstr))[:5]}")
        check(not mismatch, f"xarray's values are h5py's: {mismatch[:5]}")
        with xr.open_dataset(out, group="maps/grid/points", engine="h5netcdf") as p:
            check(p["water_depth"].attrs.get("config_key") == "water.depth" and
                  p["water_depth"].attrs.get("long_name") == "layer depth h'" and p["water_depth"].attrs["units"] == "m",
                  f"a map's coordinate names its key, label and unit: {dict(p['water_depth'].attrs)}")
            check(list(p.sizes) == ["point"] and p.sizes["point"] == len(p["run"]), "a map's points lie along `point`")
        with xr.open_dataset(out, group="maps/grid/cells", engine="netcdf4") as c:
            check(c["impact_velocity"].dims == ("cell", "bound") and list(c["bound"].values) == ["lower", "upper"],
                  f"cells are (cell x bound), bound lower/upper: {c['impact_velocity'].dims}")
        with xr.open_dataset(out, group="maps/entry/thresholds", engine="h5netcdf") as t:
            check(t["water_depth"].dims == ("line",) and t.sizes["line"] == 2, "a threshold's lines lie along `line`")
        with xr.open_dataset(out, group="runs/gfp/peaks", engine="netcdf4") as p:
            check(p["strain_inner_max"].dims == ("probe_angle",) and np.allclose(p["probe_angle"].values, [0.0, 15.0]),
                  f"a run's peaks lie along probe_angle (degree): {p['strain_inner_max'].dims} "
                  f"{p['probe_angle'].values}")
        with xr.open_dataset(out, group="runs/gfp/events", engine="h5netcdf") as e:
            check(e.sizes["event"] == 1 and e["kind"].values[0] == "end_time" and e["time"].attrs["units"] == "s",
                  f"events: one row, kind {e['kind'].values}, time in s")
        with xr.open_dataset(out, group="runs/gfp/snapshots", engine="netcdf4") as s:
            check(s["shape"].dims == ("time", "point") and s.sizes["time"] == 2, "snapshots are (time x point)")
        with xr.open_dataset(out, group="runs/gfp", engine="h5netcdf") as g:
            check(g["final_state"].dims == ("state",), "final_state lies along `state`")
        with h5py.File(out, "r") as f:
            a = f["runs/gfp"].attrs["regime"]
            check(isinstance(a, str), f"h5py returns string attributes as str ({type(a).__name__})")
        # a map's points carry their runs' hints, as info judges them
        import csv
        import io
        rc = run(exe, "info", out, "--format", "csv")
        by_run = {row["name"]: row["hints"] for row in csv.DictReader(io.StringIO(rc.stdout))}
        import pandas
        df = pandas.read_csv(io.StringIO(rc.stdout), keep_default_na=False, na_values=[""])
        with h5py.File(out, "r") as f:
            names = list(f["runs"])
            h0 = {n: f["runs"][n]["parameters/thickness"][()] * 1e3 for n in names}
        check(sorted(df["name"]) == sorted(names) and df["thickness_mm"].dtype.kind in "fi" and
              all(abs(t - h0[n]) <= 1e-12 * h0[n] for n, t in zip(df["name"], df["thickness_mm"])) and
              "hints" in df.columns,
              f"pandas.read_csv reads info --format csv: {len(df)} rows, numeric columns, the file's h0")
        info = run(exe, "info", out)
        with h5py.File(out, "r") as f:
            for m in ("grid", "entry"):
                p = f["maps"][m]["points"]
                pts = [(r.decode(), h.decode()) for r, h in zip(p["run"][()], p["hints"][()])]
                check(pts and all(by_run[r] == h for r, h in pts),
                      f"map {m}: every point's hints are its run's ({len(pts)} points)")
                n = sum(1 for _, h in pts if h)
                check(n == 0 or f"validity hints at {n} of {len(pts)} points" in info.stdout,
                      f"info counts map {m}'s points with hints: {n}")
        docs_example(out, d)
        readme_example(exe, d)
        if shutil.which("ncdump"):
            nc = subprocess.run(["ncdump", "-h", out], capture_output=True, text=True)
            check(nc.returncode == 0 and "group: runs" in nc.stdout, f"ncdump -h reads the file: {nc.stderr[-200:]}")
        else:
            check(False, "ncdump (netcdf-bin, scripts/setup.sh) is installed")
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print(f"{results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
