#!/usr/bin/python3
"""The /study table (docs/output.md, "study/"): one row per run of /runs, in its creation order,
read by xarray through both netCDF-4 engines and turned into a pandas table in one line. Every
row is checked against an independent read of its run group with h5py, in every file that a
path of hydroshell writes: a mixed study (thin layer and Wagner, two materials, a rigid run, a
sweep, a threshold and a map), the OUT.partial a SIGKILL leaves (the rows of its committed
runs), --resume of it, --resume of an edited config, --reuse, merge of shards, salvage and MPI.
Prints PASS/FAIL lines. Usage: test_study.py HYDROSHELL"""
import csv
import io
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import xarray as xr

import hstest
from hstest import check, results, wait_for, write

EXE = os.path.abspath(sys.argv[1])
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")

# validity.h's limits, written out again: the hints are judged here independently
CONTACT_ANGLE, OVALISATION, MODE_TAIL = math.radians(30.0), 0.1, 0.03
HINTS = ["contact_angle", "ovalisation", "modes", "validity_limit"]

MIXED = """
defaults = {
  shell  = { material = "aluminium"; radius = "0.5 m"; thickness = "5 mm"; };
  water  = { depth = "40 mm"; };
  impact = { velocity = "4 m/s"; };
  model  = { modes = 10; };
  output = { sample_interval = "0.05 ms"; };
};
runs = (
  { name = "al_wagner"; model = { flow = "wagner"; }; },
  { name = "gfp_thin"; shell = { material = "gfp"; }; output = { probe_angles = ["0 deg", "15 deg"]; }; },
  { name = "rigid"; model = { structure = "rigid"; }; },
  { name = "no_series"; output = { series = false; }; }
);
sweeps = ( { name = "al_h0"; vary = "shell.thickness"; values = ["3 mm", "8 mm"]; } );
maps = (
  { name = "entry"; threshold = { key = "impact.velocity"; from = "0.5 m/s"; to = "6 m/s"; tolerance = "1 m/s"; }; },
  { name = "regimes";
    map = ( { key = "impact.velocity"; from = "1 m/s"; to = "6 m/s"; steps = 2; },
            { key = "water.depth"; from = "20 mm"; to = "80 mm"; steps = 2; } );
    levels = 1; max_runs = 12; }
);
"""

# Six runs of about 0.3 s each (release build): long enough to kill the batch between runs.
SLOW = """
defaults = { model = { modes = 10; }; solver = { linear_solver = "klu"; };
             output = { sample_interval = "0.02 ms"; }; };
sweeps = ( { name = "h0"; vary = "shell.thickness";
             values = ["3 mm", "3.5 mm", "4 mm", "4.5 mm", "5 mm", "5.5 mm"]; } );
"""

STRINGS = ["run", "material", "flow", "motion", "structure", "integrator", "key", "status", "regime", "end_event",
           "hints", "hint_reasons"]


def run(*args, **kw):
    return hstest.run(EXE, *args, timeout=600, env=ENV, **kw)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def order(f):
    names, g = [], f["runs"]

    def cb(n):
        names.append(n.decode())
    g.id.links.iterate(cb, idx_type=h5py.h5.INDEX_CRT_ORDER)
    return names


def scalar(g, name):
    return float(g[name][()]) if g is not None and name in g else math.nan


def expected(path):
    """Every row of the table as read from the run groups: {name: {column: value}}, the probe
    angles' union, the runs in creation order."""
    rows, angles = {}, set()
    with h5py.File(path, "r") as f:
        names = order(f)
        for name in names:
            g = f["runs"][name]
            p = g.get("parameters")
            a = dict(g.attrs)
            r = {"run": name, "key": text(a.get("key", "")), "status": text(a.get("status", "")),
                 "regime": text(a.get("regime", "")), "end_event": text(a.get("end_event", "")),
                 "end_time": float(a["end_time"]) if "end_time" in a else math.nan}
            for k in ["material", "flow", "motion", "structure"]:
                r[k] = text(p.attrs[k]) if p is not None else ""
            r["integrator"] = text(g["solver"].attrs["integrator"]) if "solver" in g else ""
            for k in ["youngs_modulus", "poisson_ratio", "shell_density", "water_density", "thickness", "radius",
                      "depth", "velocity", "modes"]:
                r[k] = scalar(p, k)
            for k in ["contact_half_width", "penetration", "centre_pressure_max", "force_max", "ovalisation_max",
                      "contact_angle_max", "mode_tail"]:
                r[k] = math.nan
            r["peaks"] = {}
            r.update({h: -1 for h in ["hint_" + x for x in HINTS]}, hints="", hint_reasons=None)
            if r["status"] == "completed":
                if "series" in g:
                    r["contact_half_width"] = float(g["series/contact_half_width"][-1])
                else:
                    r["contact_half_width"] = float(g["final_state"][-1]) * scalar(p, "length_scale")
                r["penetration"] = scalar(g, "max_penetration")
                pk = g["peaks"]
                if "probe_angle" in pk:
                    for j, ang in enumerate(pk["probe_angle"][()]):
                        angles.add(float(ang))
                        pe = {}
                        for side in ["inner", "outer"]:
                            hi, lo = pk[f"strain_{side}_max"][j], pk[f"strain_{side}_min"][j]
                            low = abs(lo) > abs(hi)
                            pe[side] = float(lo if low else hi)
                            pe[side + "_time"] = float(pk[f"strain_{side}_{'min' if low else 'max'}_time"][j])
                        r["peaks"][float(ang)] = pe
                r["centre_pressure_max"] = scalar(pk, "centre_pressure")
                r["force_max"] = scalar(pk, "force")
                r["ovalisation_max"] = scalar(pk, "modal_a2") / r["radius"]
                r["mode_tail"] = scalar(pk, "mode_tail")
                c = scalar(pk, "contact_half_width")
                r["contact_angle_max"] = (r["contact_half_width"] if math.isnan(c) else c) / r["radius"]
                measures = {"contact_angle": (r["contact_angle_max"], CONTACT_ANGLE),
                            "ovalisation": (r["ovalisation_max"], OVALISATION),
                            "modes": (r["mode_tail"], MODE_TAIL)}
                on = []
                for h in HINTS:
                    if h == "validity_limit":
                        flag = int(r["end_event"] == "validity_limit")
                    else:
                        v, lim = measures[h]
                        flag = -1 if math.isnan(v) else int(v > lim)
                    r["hint_" + h] = flag
                    if flag == 1:
                        on.append(h)
                r["hints"] = " ".join(on)
            else:
                r["hint_reasons"] = ""
            rows[name] = r
    return rows, sorted(angles), names


def same_value(a, b):
    if isinstance(a, float) or isinstance(b, float):
        a, b = float(a), float(b)
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b


def table_matches(path, what, engine="h5netcdf"):
    """The table of path read by xarray equals the independent read, row by row (a failing
    check names the first difference)."""
    want, angles, names = expected(path)
    ds = xr.open_dataset(path, group="study", engine=engine)
    bad = []
    got_names = [text(x) for x in ds["run"].values]
    if got_names != names:
        bad.append(f"runs {got_names} != /runs' order {names}")
    if list(ds["probe_angle"].values) != angles:
        bad.append(f"probe angles {list(ds['probe_angle'].values)} != {angles}")
    for i, name in enumerate(names if not bad else []):
        w = want[name]
        for k, v in w.items():
            if k == "peaks":
                continue
            got = ds[k].values[i]
            got = text(got) if k in STRINGS else got
            if k == "hint_reasons":
                ok = (got != "") == (w["hints"] != "") if v is None else got == v
            else:
                ok = same_value(got, v)
            if not ok:
                bad.append(f"{name}.{k} = {got!r}, the run says {v!r}")
        for j, ang in enumerate(angles):
            for col, side in [("strain_inner_peak", "inner"), ("strain_outer_peak", "outer"),
                              ("strain_inner_peak_time", "inner_time"), ("strain_outer_peak_time", "outer_time")]:
                v = w["peaks"].get(ang, {}).get(side, math.nan)
                got = float(ds[col].values[i, j])
                if not same_value(got, v):
                    bad.append(f"{name}.{col}[{ang}] = {got!r}, the run says {v!r}")
    ds.close()
    return check(not bad, f"{what}: every row of /study ({len(names)} runs, {len(angles)} probe angles) equals "
                 f"its run group read with h5py ({engine})" + (": " + "; ".join(bad[:4]) if bad else ""))


def mixed(d):
    cfg = write(d, "mixed/mixed.cfg", MIXED)
    out = os.path.join(d, "mixed", "mixed.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    check(r.returncode in (0, 3) and os.path.exists(out), f"the mixed study runs (exit {r.returncode}) "
          + r.stderr.strip()[-200:])
    frames = {}
    for engine in ["h5netcdf", "netcdf4"]:
        ds = xr.open_dataset(out, group="study", engine=engine)
        check(set(ds.sizes) == {"run", "probe_angle"} and ds["run"].dims == ("run",)
              and ds["strain_inner_peak"].dims == ("run", "probe_angle"),
              f"{engine}: the dimensions are named run and probe_angle: {dict(ds.sizes)}")
        frames[engine] = xr.open_dataset(out, group="study", engine=engine).to_dataframe()
        ds.close()
    table_matches(out, "the mixed study", "h5netcdf")
    table_matches(out, "the mixed study", "netcdf4")
    df = frames["h5netcdf"]
    with h5py.File(out, "r") as f:
        n = len(f["runs"])
    check(len(df) == n * len(set(df.index.get_level_values("probe_angle"))) and df.index.names == ["run", "probe_angle"]
          and df.equals(frames["netcdf4"]),
          f"the pandas table in one line: {len(df)} rows (run x probe_angle), {len(df.columns)} columns, the same "
          "with both engines")
    one = df.xs(0.0, level="probe_angle")
    check(set(one["flow"]) == {"thin_layer", "wagner"} and set(one["material"]) == {"aluminium", "gfp"}
          and one.loc["rigid", "structure"] == "rigid" and math.isnan(one.loc["rigid", "strain_inner_peak"])
          and one.loc["rigid", "hint_ovalisation"] == -1 and not math.isnan(one.loc["al_h0_001", "strain_inner_peak"]),
          "the mixed study's table: both flows, both materials; the rigid run's strains NaN, its ovalisation "
          "unjudged (-1)")
    # the angles as the runs hold them (degrees from radians: 15 deg reads 14.999999999999998)
    near = {a: min(set(df.index.get_level_values("probe_angle")), key=lambda x: abs(x - a)) for a in (10, 15)}
    check(math.isnan(df.loc[("gfp_thin", near[10]), "strain_inner_peak"])
          and not math.isnan(df.loc[("gfp_thin", near[15]), "strain_inner_peak"])
          and math.isnan(df.loc[("al_h0_000", near[15]), "strain_inner_peak"]),
          "a probe a run lacks is NaN (gfp_thin's 15 deg, the others' 0..30 deg, in one sorted probe_angle)")
    check(any(k.startswith("entry_") for k in one.index) and any(k.startswith("regimes_") for k in one.index),
          "the threshold's and the map's runs have their rows")
    with h5py.File(out, "r") as f:
        g = f["study"]
        missing = [k for k in g if not ("units" in g[k].attrs and "long_name" in g[k].attrs)]
        chunked = [k for k in g if g[k].chunks is None or g[k].maxshape[0] is not None]
        nosum = [k for k in g if g[k].dtype.kind == "f" and not g[k].fletcher32]
        utf8 = all(h5py.check_string_dtype(g[k].dtype).encoding == "utf-8" for k in STRINGS)
        hints_i8 = all(g["hint_" + h].dtype == np.int8 for h in HINTS)
    check(not missing, f"units and long_name on every variable of /study: {missing or 'all'}")
    check(not chunked and not nosum and utf8 and hints_i8,
          f"every column chunked along an unlimited run, the numbers with Fletcher32, strings UTF-8, hints int8 "
          f"({chunked} {nosum})")
    r = run("info", out)
    check(r.returncode == 0, "hydroshell info verifies the file with its table " + r.stderr.strip()[-200:])
    # the hints as info judges them (validity.c through results.c): the same words, run by run
    info = {row["name"]: row for row in csv.DictReader(io.StringIO(run("info", out, "--format", "csv").stdout))}
    differ = [k for k in one.index if (one.loc[k, "hints"], one.loc[k, "hint_reasons"]) !=
              (info[k]["hints"], info[k]["hint_reasons"])]
    elastic = one[(one["structure"] == "elastic") & (one["status"] == "completed")]
    check(not differ and (elastic["hint_modes"] != -1).all() and one.loc["rigid", "hint_modes"] == -1,
          f"hints and hint_reasons as hydroshell info gives them for every run; the modes hint judged for every "
          f"completed elastic run, not for the rigid one {differ}")
    return cfg, out


def killed(d):
    cfg = write(d, "kill/slow.cfg", SLOW)
    out = os.path.join(d, "kill", "out.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ok = wait_for(p, "[3/6]")
    time.sleep(0.05)
    p.kill()
    p.wait()
    part = out + ".partial"
    with h5py.File(part, "r") as f:
        done = [k for k in f["runs"] if text(f["runs"][k].attrs["status"]) == "completed"]
        rows = {text(n): text(s) for n, s in zip(f["study/run"][()], f["study/status"][()])}
    check(ok and len(done) >= 2 and all(rows.get(k) == "completed" for k in done),
          f"a batch killed in its third run: OUT.partial's table has the rows of its committed runs ({done})")
    table_matches(part, "the OUT.partial a SIGKILL left")
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0, "--resume completes it " + r.stderr.strip()[-200:])
    table_matches(out, "--resume of the killed batch")
    # a table a kill inside a flush left behind its runs: the resume makes it again
    shutil.copy(out, out + ".partial")
    os.unlink(out)
    with h5py.File(out + ".partial", "r+") as f:
        f["study/status"][0] = "pending"
        f["study/thickness"][1] = 1.0
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    with h5py.File(out, "r") as f:
        st = text(f["study/status"][0])
    check(r.returncode == 0 and st == "completed", "--resume of a file whose table is stale rebuilds it from the runs")
    table_matches(out, "... and the rebuilt table")
    return cfg, out


def flip(path, at):
    with open(path, "r+b") as f:
        f.seek(at)
        b = f.read(1)
        f.seek(at)
        f.write(bytes([b[0] ^ 0x5A]))


def pruned(d, cfg, out):
    """A map made finer, then coarser again with --resume --force: the points the coarser map no
    longer has are dropped (the runs and their rows)."""
    fine = write(d, "mixed/fine.cfg", open(cfg).read().replace('from = "1 m/s"; to = "6 m/s"; steps = 2;',
                                                                 'from = "1 m/s"; to = "6 m/s"; steps = 3;'))
    r = run("run", fine, "-o", out, "--resume", "--quiet")
    with h5py.File(out, "r") as f:
        before = len(f["runs"])
    r = run("run", cfg, "-o", out, "--resume", "--force", "--quiet")
    with h5py.File(out, "r") as f:
        after = len(f["runs"])
    check(r.returncode in (0, 3) and after < before, f"a map made coarser again, resumed with --force, drops its "
          f"earlier points ({before} runs, then {after}) " + r.stderr.strip()[-200:])
    table_matches(out, "after a map's earlier points were dropped")


def many(d):
    """More runs than the table holds in memory before it writes them (1024): declared at once,
    killed early, the OUT.partial's table holds every one in order."""
    cfg = write(d, "many/many.cfg", """
defaults = { model = { structure = "rigid"; }; solver = { end_time = "0.2 ms"; }; output = { series = false; }; };
sweeps = ( { name = "v"; vary = ( { key = "impact.velocity"; from = "1 m/s"; to = "5 m/s"; steps = 1500; } ); } );
""")
    out = os.path.join(d, "many", "many.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ok = wait_for(p, "[3/1500]")
    p.kill()
    p.wait()
    check(ok, "a batch of 1500 runs killed in its third")
    table_matches(out + ".partial", "1500 runs declared at once")


def damaged_table(d, cfg, out):
    """A damaged table never makes a sound file fail: info verifies it, --resume writes the table
    again from the runs (a numeric chunk whose checksum fails, a string's heap reference)."""
    for col, at in [("thickness", 3), ("status", 12)]:
        bad = os.path.join(d, "kill", f"bad_{col}.h5")
        shutil.copy(out, bad)
        with h5py.File(bad, "r") as f:
            info = f["study/" + col].id.get_chunk_info(0)
        flip(bad, info.byte_offset + at)
        r = run("info", bad)
        check(r.returncode == 0, f"info of a file whose /study/{col} is damaged: exit 0, the runs verified "
              + r.stderr.strip()[-200:])
        r = run("run", cfg, "-o", bad, "--resume", "--quiet")
        check(r.returncode == 0 and "study" in r.stderr, "--resume of it: the table written again from the runs: "
              + r.stderr.strip()[-240:])
        table_matches(bad, f"... the table made again after /study/{col} was damaged")


def edited(d, cfg, out):
    # a value changed (one run computed), a run renamed (taken by key), the order changed
    text0 = open(cfg).read()
    ed = write(d, "kill/edited.cfg", text0.replace('"5.5 mm"', '"6 mm"').replace('"3 mm", "3.5 mm"', '"3.5 mm", "3 mm"'))
    r = run("run", ed, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and "another config" in r.stderr, "--resume of an edited config " + r.stderr.strip()[-200:])
    table_matches(out, "--resume of an edited config (partial.c's rebuild)")
    # --reuse into a new file: the taken runs keep the study's order
    new = os.path.join(d, "kill", "reused.h5")
    r = run("run", ed, "-o", new, "--reuse", out, "--quiet")
    with h5py.File(new, "r") as f:
        names = order(f)
        table = [text(x) for x in f["run_table"][()]]
    check(r.returncode == 0 and names == table, f"--reuse: every run taken by key, /runs in the study's order {names}")
    table_matches(new, "--reuse")


def merged(d, cfg):
    outs = []
    for i in range(2):
        o = os.path.join(d, "merge", f"s{i}.h5")
        os.makedirs(os.path.dirname(o), exist_ok=True)
        r = run("run", cfg, "-o", o, "--shard", f"{i}/2", "--quiet")
        outs.append(o)
    m = os.path.join(d, "merge", "merged.h5")
    r = run("merge", m, *outs)
    check(r.returncode == 0, "merge of two shards " + r.stderr.strip()[-200:])
    table_matches(m, "merge of two shards")
    with h5py.File(outs[0], "r") as f:
        check(len(f["study/run"]) == len(f["runs"]), "a shard's table holds its own runs (declared and computed)")
    return m


def salvaged(d, src):
    bad = os.path.join(d, "merge", "damaged.h5")
    shutil.copy(src, bad)
    with h5py.File(bad, "r+") as f:
        name = order(f)[1]
        f["runs"][name]["max_penetration"][()] = 7.0  # its digest no longer matches: damaged
    new = os.path.join(d, "merge", "salvaged.h5")
    r = run("salvage", bad, new)
    with h5py.File(new, "r") as f:
        st = text(f["study/status"][1])
    check(r.returncode in (0, 1) and st == "pending", f"salvage: the damaged run's row pending (exit {r.returncode})")
    table_matches(new, "salvage")


def mpi(d, cfg):
    if shutil.which("mpirun") is None:
        return
    o = os.path.join(d, "mpi", "mpi.h5")
    os.makedirs(os.path.dirname(o), exist_ok=True)
    r = run("--version")
    r = subprocess.run(["mpirun", "-n", "2", EXE, "run", cfg, "-o", o, "--quiet"], capture_output=True, text=True,
                       env=ENV, timeout=600)
    if "MPI" not in hstest.run(EXE, "--help").stdout and r.returncode != 0:
        return
    check(r.returncode == 0, "mpirun -n 2 " + r.stderr.strip()[-200:])
    table_matches(o, "an MPI batch (rank 0 writes)")


def main():
    d = tempfile.mkdtemp(prefix="hs_study_")
    try:
        mcfg, mout = mixed(d)
        pruned(d, mcfg, mout)
        cfg, out = killed(d)
        damaged_table(d, cfg, out)
        many(d)
        edited(d, cfg, out)
        m = merged(d, cfg)
        salvaged(d, m)
        mpi(d, cfg)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print(f"{results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
