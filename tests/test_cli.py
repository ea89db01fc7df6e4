#!/usr/bin/python3
"""The command line as a user meets it: help, version, exit codes, errors on stderr, nothing
written for a bad config, no silent overwrite, a failed run's exit code, and crashes: a real
batch killed with SIGKILL keeps its completed runs readable and --resume completes it to the
same numbers as a straight run; SIGTERM marks the current run interrupted (exit 130); a full
disk (a file-size limit) gives a clear error; merge reconciles runs by name and key. Prints
PASS/FAIL lines.

Usage: test_cli.py HYDROSHELL [CUT_SHIM] [-k WORD]   (CUT_SHIM: tests/shim/cut_at_flush.c built,
for the kill inside HDF5's flush; -k WORD: only the tests whose name holds WORD, e.g. merge)"""
import functools
import glob
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

import hstest
from hstest import check, results, write

ARGS = sys.argv[1:]
# -k WORD: only the tests whose name holds WORD (as pytest -k), e.g. -k merge
ONLY = ARGS[ARGS.index("-k") + 1] if "-k" in ARGS[:-1] else ""
if "-k" in ARGS:
    del ARGS[ARGS.index("-k"):ARGS.index("-k") + 2]
EXE = os.path.abspath(ARGS[0])
SHIM = os.path.abspath(ARGS[1]) if len(ARGS) > 1 else None



run = functools.partial(hstest.run, EXE, timeout=600)


# CVODE with KLU named: the signal tests below time their signals to its runs (about 0.3 s each)
STUDY = """
defaults = {
  model = { modes = 10; };
  solver = { integrator = "cvode"; linear_solver = "klu"; };
  output = { sample_interval = "0.02 ms"; };
};
sweeps = ( { name = "h0"; vary = "shell.thickness";
             values = ["3 mm", "3.5 mm", "4 mm", "4.5 mm", "5 mm", "5.5 mm"]; } );
"""

SMALL = """
defaults = { model = { modes = 6; }; solver = { end_time = "0.5 ms"; };
             output = { snapshot_times = ["0.2 ms", "0.4 ms"]; }; };
runs = ( { name = "a"; }, { name = "b"; impact = { velocity = "2 m/s"; }; } );
"""

FAILING = """
defaults = { model = { modes = 6; }; solver = { end_time = "0.5 ms"; }; };
runs = ( { name = "ok"; }, { name = "bad"; solver = { max_steps = 2; }; } );
"""



def statuses(path):
    with h5py.File(path, "r") as f:
        return {k: f["runs"][k].attrs["status"] for k in f["runs"]}


def datasets(path):
    """Every dataset of every run except the wall time, as arrays."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.endswith("wall_time"):
                out[name] = obj[()]
        f["runs"].visititems(visit)
    return out


def same(a, b):
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, np.ndarray) and x.dtype.kind == "f":
            if x.shape != y.shape or not np.array_equal(x, y, equal_nan=True):
                print("  differs:", k)
                return False
        elif not np.array_equal(np.asarray(x), np.asarray(y)):
            print("  differs:", k)
            return False
    return True


def basics(d):
    r = run("--help")
    check(r.returncode == 0 and "Usage: hydroshell" in r.stdout and r.stderr == "", "--help on stdout, exit 0")
    r = run("--version")
    check(r.returncode == 0 and r.stdout.startswith("hydroshell 0.1.0"), "--version: " + r.stdout.strip())
    mpi = "MPI: yes" in r.stdout
    r = run()
    check(r.returncode == 2 and "Usage" in r.stderr, "no command: usage on stderr, exit 2")
    r = run("frobnicate")
    check(r.returncode == 2 and r.stderr.startswith("hydroshell: unknown command"), "unknown command: exit 2")
    r = run("run", "x.cfg", "--bogus")
    check(r.returncode == 2 and "--bogus" in r.stderr, "unknown option: exit 2")
    r = run("materials")
    check(r.returncode == 0 and all(m in r.stdout for m in ("steel", "aluminium", "gfp")), "materials lists the presets")
    cfg = write(d, "small.cfg", SMALL)
    r = run("check", cfg)
    check(r.returncode == 0 and "2 runs" in r.stdout and "\na " in r.stdout, "check prints the run table")
    bad = write(d, "bad.cfg", "defaults = {\n  shell = { thicknes = \"2 mm\"; };\n};\n")
    if not mpi:
        # without MPI support, a launch by mpirun is refused rather than letting every process
        # write the same file
        before = set(os.listdir(d))
        r = run("run", cfg, cwd=d, env=dict(os.environ, OMPI_COMM_WORLD_SIZE="2"))
        check(r.returncode == 1 and "no MPI support" in r.stderr and set(os.listdir(d)) == before,
              "a build without MPI refuses an MPI launch: " + r.stderr.strip())
    r = run("check", bad)
    check(r.returncode == 1 and f"{bad}:2:" in r.stderr and "shell.thickness" in r.stderr,
          "check of a bad config: file:line and the suggestion on stderr, exit 1")
    before = set(os.listdir(d))
    r = run("run", bad, "-o", os.path.join(d, "bad.h5"), cwd=d)
    check(r.returncode == 1 and set(os.listdir(d)) == before, "run of a bad config writes nothing")
    r = run("run", os.path.join(d, "missing.cfg"))
    check(r.returncode == 1 and "missing.cfg: cannot open" in r.stderr, "missing config: " + r.stderr.strip())
    out = os.path.join(d, "small.h5")
    r = run("run", cfg, "-o", out)
    check(r.returncode == 0 and os.path.exists(out) and "2 completed, 0 failed" in r.stdout,
          "run: exit 0, summary table on stdout")
    check(statuses(out) == {"a": "completed", "b": "completed"}, "both runs completed in the file")
    nc = subprocess.run(["ncdump", "-h", out], capture_output=True, text=True)
    check(nc.returncode == 0 and "time = UNLIMITED" in nc.stdout and "strain_inner(time, probe_angle)" in nc.stdout,
          "netCDF-4 reads the file with named dimensions (ncdump -h) " + nc.stderr.strip())
    r = run("info", out)
    check(r.returncode == 0 and "\na " in r.stdout and "time_limit" in r.stdout and "0:" in r.stdout,
          "info prints the run table with peak strains")
    mtime = os.stat(out).st_mtime_ns
    r = run("run", cfg, "-o", out)
    check(r.returncode == 1 and "exists" in r.stderr and os.stat(out).st_mtime_ns == mtime,
          "an existing output is not overwritten without --force")
    r = run("run", cfg, "-o", out, "--force")
    check(r.returncode == 0 and os.stat(out).st_mtime_ns != mtime, "--force replaces it")
    r = run("run", write(d, "failing.cfg", FAILING), "-o", os.path.join(d, "failing.h5"))
    check(r.returncode == 3 and "1 failed" in r.stdout, "a failed run: the batch ends with exit 3")
    check(statuses(os.path.join(d, "failing.h5")) == {"ok": "completed", "bad": "failed"}, "failed run recorded")
    r = run("run", cfg, "-o", "/nonexistent/dir/x.h5")
    check(r.returncode == 1 and "/nonexistent/dir/x.h5" in r.stderr, "unwritable output: " + r.stderr.strip())


def wait_for(proc, marker, limit=300):
    """Reads the batch's stderr (plain progress lines: not a terminal) until marker appears."""
    t0 = time.time()
    seen = ""
    while time.time() - t0 < limit:
        line = proc.stderr.readline()
        if not line:
            break
        seen += line
        if marker in line:
            return True
    return False


def crashes(d):
    cfg = write(d, "study.cfg", STUDY)
    straight = os.path.join(d, "straight.h5")
    r = run("run", cfg, "-o", straight, "--quiet")
    check(r.returncode == 0, "the straight study runs")
    ref = datasets(straight)

    out = os.path.join(d, "killed.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ok = wait_for(p, "[2/6]")
    # into the third run's computation: a kill while its start is being marked in the file may
    # leave it cut short (docs/output.md, "Crash safety"), the case test_maps' trials salvage
    time.sleep(0.1)
    p.send_signal(signal.SIGKILL)
    p.wait()
    check(ok and p.returncode == -signal.SIGKILL, "a real batch killed with SIGKILL after its second run")
    partial = out + ".partial"
    try:
        st = statuses(partial)
        readable = True
        with h5py.File(partial, "r") as f:
            for k, v in st.items():
                if v == "completed":
                    t = f["runs"][k]["series"]["time"][()]
                    readable = readable and t.size > 10 and np.all(np.isfinite(f["runs"][k]["series"]["strain_inner"][()]))
    except OSError as e:
        st, readable = {}, False
        print("  cannot read:", e)
    done = [k for k, v in st.items() if v == "completed"]
    check(readable and len(done) >= 2 and not os.path.exists(out),
          f"the killed file is readable, its {len(done)} completed runs intact: {st}")
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and os.path.exists(out) and not os.path.exists(partial), "--resume completes the study")
    check(all(v == "completed" for v in statuses(out).values()), "every run completed after the resume")
    check(same(ref, datasets(out)), "the resumed study equals the straight one, dataset by dataset")

    out = os.path.join(d, "term.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ok = wait_for(p, "[1/6]")
    time.sleep(0.1)  # into the second run (about 0.3 s); between runs nothing is interrupted
    p.send_signal(signal.SIGTERM)
    so, se = p.communicate(timeout=300)
    st = statuses(out + ".partial")
    check(ok and p.returncode == 130 and "--resume" in se, "SIGTERM: exit 130, resume advice on stderr")
    # the C test `output` interrupts a run deterministically; here the signal may also land
    # between two runs, when there is no current run to mark
    check(st.get("h0_000") == "completed" and st.get("h0_001") in ("interrupted", "pending")
          and "running" not in st.values(), f"SIGTERM: earlier run intact, the current one interrupted: {st}")

    out = os.path.join(d, "full.h5")
    # a file-size limit stands in for a full disk (EFBIG instead of ENOSPC, same write path)
    # 600 KiB: room for the first run, not the second
    sh = f"trap '' XFSZ; ulimit -f 600; exec '{EXE}' run '{cfg}' -o '{out}' --quiet"
    r = subprocess.run(["bash", "-c", sh], capture_output=True, text=True, timeout=600)
    check(r.returncode == 1 and r.stderr.startswith("hydroshell: ") and ("too large" in r.stderr or "disk" in r.stderr),
          "full disk: a clear error, exit 1: " + r.stderr.strip().splitlines()[-1] if r.stderr else "no message")
    try:
        with h5py.File(out + ".partial", "r") as f:
            intact = "runs" in f and "config" in f
    except OSError:
        intact = False
    check(intact, "full disk: the results file is still readable")


def filters(dset):
    """The filters of an h5py dataset, by HDF5 id, with their parameters."""
    plist = dset.id.get_create_plist()
    return {plist.get_filter(i)[0]: plist.get_filter(i)[2] for i in range(plist.get_nfilters())}


def compression(d):
    """output.compression: 0 (the default) stores the series with their checksum alone, a level
    deflates them after a shuffle; the values read back are the same bit for bit, the file is
    smaller, and a level outside 0-9 is refused naming the file, line and key."""
    outs = {}
    for level in (None, 4):
        extra = "" if level is None else f"compression = {level};"
        cfg = write(d, f"deflate{level}.cfg", SMALL.replace("output = {", "output = { " + extra, 1))
        outs[level] = os.path.join(d, f"deflate{level}.h5")
        r = run("run", cfg, "-o", outs[level], "--quiet")
        check(r.returncode == 0, f"compression = {level}: the study runs")
    with h5py.File(outs[None], "r") as plain, h5py.File(outs[4], "r") as packed:
        fp = filters(plain["runs/a/series/strain_inner"])
        fz = filters(packed["runs/a/series/strain_inner"])
        check(set(fp) == {h5py.h5z.FILTER_FLETCHER32}, f"the default: the series' checksum alone, filters {sorted(fp)}")
        check(set(fz) == {h5py.h5z.FILTER_SHUFFLE, h5py.h5z.FILTER_DEFLATE, h5py.h5z.FILTER_FLETCHER32} and
              fz[h5py.h5z.FILTER_DEFLATE] == (4,), f"compression = 4: shuffle, deflate level 4, checksum: {fz}")
        snap = filters(packed["runs/a/snapshots/pressure"])
        check(h5py.h5z.FILTER_DEFLATE in snap, "compression = 4 deflates the snapshots too")
        names = [k for k in plain["runs/a/series"] if isinstance(plain["runs/a/series"][k], h5py.Dataset)]
        check(len(names) > 10 and all(np.array_equal(plain["runs/a/series"][k][()], packed["runs/a/series"][k][()])
                                      for k in names), f"the {len(names)} series read back equal, bit for bit")
        size = [sum(f["runs/a/series"][k].id.get_storage_size() for k in names) for f in (plain, packed)]
        check(size[1] < size[0], f"deflated series take less room: {size[1]} against {size[0]} bytes")
    bad = write(d, "deflate_bad.cfg", SMALL.replace("output = {", "output = { compression = 10;", 1))
    r = run("check", bad)
    check(r.returncode == 1 and f"{bad}:3:" in r.stderr and "output.compression" in r.stderr,
          "compression = 10 is refused with file, line and key: " + r.stderr.strip())


def cut_in_flush(d):
    """A SIGKILL inside HDF5's flush, after it has cut the file to a shorter end and before it
    has written the superblock that records it (the LD_PRELOAD shim of tests/shim): --resume
    pads the file to its recorded end, verifies every run and completes the study to the numbers
    of a straight run, and says so; a resume that is refused leaves the cut file as it was."""
    if SHIM is None or not os.path.exists(SHIM):
        check(False, "cut in a flush: the shim was not given (meson passes it)")
        return
    cfg = write(d, "cut.cfg", SMALL.replace('runs = ( { name = "a"; },', 'runs = ( { name = "a"; }, { name = "c"; },'))
    ref = os.path.join(d, "cut_ref.h5")
    r = run("run", cfg, "-o", ref, "--quiet")
    check(r.returncode == 0, "cut in a flush: the straight study runs")
    out = os.path.join(d, "cut.h5")
    partial = out + ".partial"
    # which of HDF5's cuts falls on the results file (and not a scratch file) depends on the
    # layout of what the runs write: the first that leaves it short is the trial
    for k in range(1, 12):
        for p in glob.glob(out + "*"):
            os.remove(p)
        env = dict(os.environ, LD_PRELOAD=SHIM, HSI_CUT_AT=str(k),
                   ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") + ":verify_asan_link_order=0")
        p = subprocess.run([EXE, "run", cfg, "-o", out, "--quiet"], env=env, capture_output=True, text=True,
                           timeout=600)
        size = os.path.getsize(partial) if os.path.exists(partial) else 0
        head = b""
        if os.path.exists(partial):
            with open(partial, "rb") as f:
                head = f.read(48)
        recorded = int.from_bytes(head[28:36], "little") if len(head) == 48 else 0
        if p.returncode != -signal.SIGKILL or recorded > size:
            break
    check(p.returncode == -signal.SIGKILL and 0 < recorded - size <= 65536,
          f"killed inside a flush (exit {p.returncode}): the file {recorded - size} bytes short of its recorded end")
    with open(partial, "rb") as f:
        before = f.read()
    # a study without the first runs: the resume would drop a's completed run, and refuses
    other = write(d, "cut_other.cfg", SMALL.replace('{ name = "a"; }, ', ""))
    r = run("run", other, "-o", out, "--resume", "--quiet")
    with open(partial, "rb") as f:
        after = f.read()
    check(r.returncode == 1 and after == before, "a refused resume (runs the edited study lacks) leaves the cut file "
          f"as it was, byte for byte: {r.stderr.strip()[:160]}")
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and "cut short at its end" in r.stderr and "padded" in r.stderr,
          "--resume pads the cut file, verifies it and says so: " + r.stderr.strip()[:200])
    check(os.path.exists(out) and same(datasets(ref), datasets(out)),
          "the resumed study equals the straight one, dataset by dataset")


def wild_reference(d):
    """A string's heap reference in /run_table (contiguous data, no checksum) damaged to an
    index past its collection's objects, which HDF5 1.10 follows to a wild pointer (a crash the
    results-file fuzzer found): info reports the damage, salvage copies every run, and --resume
    rebuilds the file from its runs to the straight study's numbers."""
    cfg = write(d, "wild.cfg", SMALL)
    good = os.path.join(d, "wild_good.h5")
    r = run("run", cfg, "-o", good, "--quiet")
    with h5py.File(good, "r") as f:
        at = f["run_table"].id.get_offset()
    ok = r.returncode == 0 and at is not None
    check(ok, "wild reference: the study runs, /run_table's data is contiguous")
    if not ok:
        return
    bad = os.path.join(d, "wild.h5")
    with open(good, "rb") as f:
        data = bytearray(f.read())
    data[at + 12:at + 16] = (0xFFF0).to_bytes(4, "little")  # the first name's index
    with open(bad, "wb") as f:
        f.write(data)
    r = run("info", bad)
    check(r.returncode == 1 and "run_table" in r.stderr, "info: the damaged reference reported, no crash: "
          f"exit {r.returncode}, {r.stderr.strip()[:120]}")
    r = run("salvage", bad, os.path.join(d, "wild_salvaged.h5"))
    check(r.returncode == 0 and "2 of 2 runs copied" in r.stdout, f"salvage copies both runs: exit {r.returncode}")
    r = run("run", cfg, "-o", bad, "--resume", "--quiet")
    check(r.returncode == 0 and "rebuilt" in r.stderr and same(datasets(good), datasets(bad)),
          f"--resume rebuilds it from its runs to the straight numbers: exit {r.returncode}")


def shipped_configs():
    """Every config file the repository ships validates (they are documentation too)."""
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config")
    for dirpath, _, names in sorted(os.walk(root)):
        for n in sorted(names):
            if n.endswith(".cfg"):
                r = run("check", os.path.join(dirpath, n))
                check(r.returncode == 0, f"shipped config {os.path.relpath(os.path.join(dirpath, n), root)} "
                      f"validates: {(r.stdout.splitlines() or [r.stderr])[0]}")


def rigid_report(d):
    """The rigid-body rows of docs/validation.md, through the whole pipeline: config/paper/rigid.cfg
    run by the CLI under both readings of the motion (the imposed-speed twin made as scripts/paper.sh
    makes it), read back by tools/validation_report (c = sqrt(6 R' V t), p(0) = 3 rho V^2 R'/h'):
    both verdicts agree, and the two readings' runs are identical."""
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    res = os.path.join(d, "paper")
    os.makedirs(os.path.join(res, "imposed"))
    cfg = os.path.join(root, "config", "paper", "rigid.cfg")
    twin = os.path.join(res, "imposed", "rigid.cfg")
    with open(cfg) as f:
        text = f.read()
    with open(twin, "w") as f:
        f.write(text.replace('motion = "free";', 'motion = "constant_velocity";'))
    r = run("run", cfg, "-o", os.path.join(res, "rigid.h5"), "--quiet")
    r2 = run("run", twin, "-o", os.path.join(res, "imposed", "rigid.h5"), "--quiet")
    out = os.path.join(d, "validation.md")
    v = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "validation_report"), res, out],
                       capture_output=True, text=True)
    text = open(out).read() if os.path.exists(out) else ""
    rows = [l for l in text.splitlines() if l.startswith("| Rigid circle")]
    check(open(twin).read().count('motion = "constant_velocity";') == 1,
          "the imposed-speed twin of config/paper/rigid.cfg changes its one motion setting")
    check(r.returncode == 0 and r2.returncode == 0 and v.returncode == 0 and len(rows) == 2 and
          all(l.count("**agree**:") == 2 for l in rows) and all("identical, sample for sample" in l for l in rows),
          "validation_report: both rigid-body limits agree under both readings, which give identical runs " +
          v.stderr.strip())


# The same run with and without its series, sampled finely enough that the series' maxima are
# within 1e-5 of the located peaks
SERIES = """
defaults = { model = { modes = 10; }; output = { sample_interval = "0.001 ms"; }; };
runs = ( { name = "on"; }, { name = "off"; output = { series = false; }; } );
"""


def info_peaks(text):
    """`info`'s peak strains per run: {name: ["0:471.4", ...]}."""
    out = {}
    for line in text.splitlines()[1:]:
        f = line.split()
        if len(f) > 5 and f[1] == "completed":
            out[f[0]] = [x for x in f[5:] if ":" in x]
    return out


def series_off(d):
    """output.series = false: no series group, the peaks group there; `info` prints the same peak
    strains as for the run with series, and they lie at or beyond the series' extremes by no more
    than the sampling error; a file from before the peaks (the group removed) falls back on the
    series; a non-boolean value is refused at its line."""
    cfg = write(d, "series.cfg", SERIES)
    out = os.path.join(d, "series.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    check(r.returncode == 0, "a run with and one without series " + r.stderr.strip())
    with h5py.File(out, "r") as f:
        on, off = f["runs/on"], f["runs/off"]
        check("series" in on and "series" not in off and "peaks" in on and "peaks" in off,
              "output.series = false writes no series group, both runs their peaks")
        units = all("units" in off["peaks"][k].attrs for k in off["peaks"])
        check(units and off["peaks"].attrs["series"] == "no" and on["peaks"].attrs["series"] == "yes",
              "every peaks dataset has units; the group says whether the series were written")
        pk, s = off["peaks"], on["series"]
        ok = True
        for name, col, sense in (("strain_inner_max", "strain_inner", 1), ("strain_inner_min", "strain_inner", -1),
                                 ("strain_outer_max", "strain_outer", 1), ("strain_outer_min", "strain_outer", -1)):
            got = pk[name][()]
            want = s[col][()].max(0) if sense > 0 else s[col][()].min(0)
            size = np.abs(s[col][()]).max(0)
            d_ = sense * (got - want) / size
            ok = ok and np.all(d_ >= -1e-12) and np.all(d_ <= 1e-5)
            if not ok:
                print("  ", name, got, want, d_)
        a2 = np.abs(s["modal_a"][:, 2]).max()
        ok = ok and 0 <= (pk["modal_a2"][()] - a2) / a2 <= 1e-5
        same_pk = all(np.array_equal(on["peaks"][k][()], off["peaks"][k][()]) for k in off["peaks"])
        check(ok and same_pk, "the peaks without series equal those with, at or beyond the series' extremes by "
              "at most 1e-5 of the peak")
    r = run("info", out)
    p = info_peaks(r.stdout)
    check(r.returncode == 0 and len(p.get("off", [])) == 4 and p.get("off") == p.get("on"),
          "info prints the run without series' peak strains, those of the run with: " + str(p))
    old = os.path.join(d, "old.h5")
    shutil.copy(out, old)
    with h5py.File(old, "r+") as f:
        del f["runs/on/peaks"]
        del f["runs/on"].attrs["digest"]
    with h5py.File(out, "r") as f:
        want = [f"{a:g}:{abs(v) * 1e6:.1f}" for a, v in zip(f["runs/on/series/probe_angle"][()],
                                                           np.abs(f["runs/on/series/strain_inner"][()]).max(0))]
    r = run("info", old)
    p = info_peaks(r.stdout)
    check(r.returncode == 0 and p.get("on") == want, f"a file without peaks: info reads the series ({p.get('on')})")
    bad = write(d, "bad_series.cfg", 'defaults = { output = {\n series = "no"; }; };\nruns = ( { name = "a"; } );\n')
    r = run("check", bad)
    check(r.returncode == 1 and "bad_series.cfg:2" in r.stderr and "output.series" in r.stderr,
          "output.series = \"no\" is refused at its line: " + r.stderr.strip())


def order(path):
    with h5py.File(path, "r") as f:
        return list(f["run_table"].asstr()[()]), sorted(f["runs"])


def config_text(path):
    with h5py.File(path, "r") as f:
        return f["config"].asstr()[()]


def merge_keys(d):
    """merge reconciles runs by name and key: shards of one batch give the one batch's file,
    shards of configs that differ by a comment merge, a run of one name with different keys (or
    without a key to tell) is refused naming both files, a run in two inputs with equal keys is
    taken once (a completed copy over a pending one), new names come after the first input's."""
    base = os.path.join(d, "merge_keys")
    os.makedirs(base)
    at = functools.partial(os.path.join, base)
    cfg = write(base, "small.cfg", SMALL)
    one = at("one.h5")
    r = run("run", cfg, "-o", one, "--quiet")
    check(r.returncode == 0, "merge_keys: the one-batch file " + r.stderr.strip())
    ref = datasets(one)
    s0, s1 = at("s0.h5"), at("s1.h5")
    for i, s in enumerate((s0, s1)):
        run("run", cfg, "--shard", f"{i}/2", "-o", s, "--quiet")
    r = run("merge", at("m.h5"), s0, s1)
    check(r.returncode == 0 and "merged 2 files" in r.stdout and same(ref, datasets(at("m.h5")))
          and order(at("m.h5")) == order(one) == (["a", "b"], ["a", "b"]),
          "merge of two shards: the one batch's datasets bit for bit, in its order " + r.stderr.strip())

    # a comment edited between the shards: other config text, the same runs and keys
    edited = write(base, "edited.cfg", "# b's velocity checked again\n" + SMALL)
    e1 = at("e1.h5")
    run("run", edited, "--shard", "1/2", "-o", e1, "--quiet")
    r = run("merge", at("me.h5"), s0, e1)
    check(r.returncode == 0 and same(ref, datasets(at("me.h5"))) and config_text(at("me.h5")) == SMALL,
          "shards of configs differing by a comment merge to the one batch's datasets, with the first's config "
          + r.stderr.strip())

    # b's velocity changed before its shard was written: one name, two runs
    faster = write(base, "faster.cfg", SMALL.replace('velocity = "2 m/s"', 'velocity = "2.5 m/s"'))
    f1 = at("f1.h5")
    run("run", faster, "--shard", "1/2", "-o", f1, "--quiet")
    for inputs, holder in (((s1, f1), s1), ((one, s0, f1), one)):
        r = run("merge", at("mf.h5"), *inputs)
        check(r.returncode == 1 and "run b" in r.stderr and holder in r.stderr and f1 in r.stderr
              and "key" in r.stderr and not os.path.exists(at("mf.h5")),
              f"a run of one name with different keys in {len(inputs)} inputs: refused naming it and both files, "
              "nothing written: " + r.stderr.strip())
    r = run("merge", at("m0f.h5"), s0, f1)
    with h5py.File(f1, "r") as f, h5py.File(at("m0f.h5"), "r") as g:
        taken = g["runs/b"].attrs["key"] == f["runs/b"].attrs["key"]
    check(r.returncode == 0 and taken, "shards of configs differing in b's velocity, no name in both: merged "
          + r.stderr.strip())

    # the same runs in two inputs, keys equal: each taken once, from the first input
    r = run("merge", at("m2.h5"), one, s0, s1)
    check(r.returncode == 0 and same(ref, datasets(at("m2.h5"))) and order(at("m2.h5")) == order(one),
          "the same runs in two inputs with equal keys: taken once " + r.stderr.strip())
    # a pending copy (a merge of shard 0 alone leaves b pending) loses to a completed one
    r = run("merge", at("pa.h5"), s0)
    check(r.returncode == 0 and statuses(at("pa.h5")) == {"a": "completed", "b": "pending"},
          "shard 0 alone: a completed, b pending " + r.stderr.strip())
    r = run("merge", at("pb.h5"), at("pa.h5"), s1)
    check(r.returncode == 0 and same(ref, datasets(at("pb.h5"))) and statuses(at("pb.h5")) == {"a": "completed",
                                                                                               "b": "completed"},
          "b pending in the first input, completed in the second: the completed one taken " + r.stderr.strip())

    # a completed copy without a key (a file written before keys) cannot be told the same run
    old = at("old.h5")
    shutil.copy(one, old)
    with h5py.File(old, "r+") as f:
        del f["runs/b"].attrs["key"]
    r = run("merge", at("mo.h5"), s1, old)
    check(r.returncode == 1 and "run b" in r.stderr and "no key" in r.stderr and old in r.stderr
          and not os.path.exists(at("mo.h5")), "a completed run without a key beside one with a key: refused "
          + r.stderr.strip())

    # another config's new names come after the first input's, the first input's config kept
    other_text = 'defaults = { model = { modes = 6; }; solver = { end_time = "0.3 ms"; }; };\n' \
                 'runs = ( { name = "c"; } );\n'
    other = write(base, "other.cfg", other_text)
    oc = at("c.h5")
    run("run", other, "-o", oc, "--quiet")
    r = run("merge", at("mc.h5"), one, oc)
    check(r.returncode == 0 and order(at("mc.h5")) == (["a", "b", "c"], ["a", "b", "c"])
          and config_text(at("mc.h5")) == SMALL and statuses(at("mc.h5"))["c"] == "completed",
          "a file of another config: its new run after the first input's, the first's config " + r.stderr.strip())
    r = run("merge", at("mc2.h5"), oc, one)
    check(r.returncode == 0 and order(at("mc2.h5"))[0] == ["c", "a", "b"] and config_text(at("mc2.h5")) == other_text,
          "... and in the other order, the other's first " + r.stderr.strip())


def new_user(d):
    """The messages a new user meets: an unquoted unit names its line and the quoting; a run
    into a missing folder or onto an existing output prints the error alone, no summary; a bare
    number for a key with a unit is read in SI with a warning naming file, line and key (none for
    a pure number, a zero or a quoted value), once however many runs apply it; a sweep over a
    key without its section gets the full key; Wagner's flow takes a depth beyond the radius."""
    cfg = write(d, "user/unquoted.cfg", 'defaults = {\n  water = { depth = 40 mm; };\n};\n')
    r = run("check", cfg)
    check(r.returncode == 1 and f"{cfg}:2:" in r.stderr and "quoted string" in r.stderr and
          'depth = "40 mm";' in r.stderr, "an unquoted unit: file:line, quote it: " + r.stderr.strip())
    cfg = write(d, "user/unquoted_list.cfg", 'sweeps = ( { name = "s"; vary = "water.depth";\n'
                '  values = [3 mm, 4mm]; } );\n')
    r = run("check", cfg)
    check(r.returncode == 1 and f"{cfg}:2:" in r.stderr and 'write "3 mm"' in r.stderr,
          "an unquoted unit in a list: " + r.stderr.strip())
    cfg = write(d, "user/unquoted_mixed.cfg", 'sweeps = ( { name = "s"; vary = "water.depth";\n'
                '  values = ["3 mm", 4 mm]; } );\n')
    r = run("check", cfg)
    check(r.returncode == 1 and f"{cfg}:2:" in r.stderr and '"4 mm"' in r.stderr,
          "an unquoted unit after a quoted one: " + r.stderr.strip())
    cfg = write(d, "user/small.cfg", SMALL)
    r = run("run", cfg, "-o", os.path.join(d, "user", "nosuchdir", "out.h5"))
    check(r.returncode == 1 and r.stdout == "" and "nosuchdir does not exist" in r.stderr
          and "lock" not in r.stderr, "a missing folder: named, and no summary: " + r.stderr.strip())
    out = os.path.join(d, "user", "small.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    check(r.returncode == 0, "the small study runs")
    r = run("run", cfg, "-o", out)
    check(r.returncode == 1 and r.stdout == "" and "exists" in r.stderr,
          "a run refused on an existing output prints the error alone: " + repr(r.stdout[:80]))
    bare = write(d, "user/bare.cfg", SMALL.replace("model = { modes = 6; };",
                                                   "model = { modes = 6; };\n shell = { thickness = 0.004; poisson_ratio = 0.3; };\n"
                                                   " water = { density = \"1000 kg/m3\"; };", 1).replace("solver = {", "solver = { max_step = 0;", 1)
                 .replace('impact = { velocity = "2 m/s"; }', "impact = { velocity = 2; }"))
    r = run("check", bare)
    warn = [l for l in r.stderr.splitlines() if "warning" in l]
    check(any(f"{bare}:3:" in l and "shell.thickness" in l and "bare number: read as 0.004 m (SI)" in l and '"0.004 mm"' in l
              for l in warn) and len(warn) == 1 and r.returncode == 0,
          "check warns of a bare length at its line, not of a bare speed (m/s is what one writes), a zero or a pure "
          "number: " + str(warn))
    bare = write(d, "user/bare2.cfg", 'defaults = { model = { modes = 6; }; solver = { end_time = "0.5 ms"; };\n'
                 '  shell = { thickness = 0.005; poisson_ratio = 0.3; }; };\n'
                 'sweeps = ( { name = "v"; vary = "impact.velocity"; values = ["2 m/s", "3 m/s", "4 m/s"]; } );\n')
    r = run("run", bare, "-o", os.path.join(d, "user", "bare2.h5"), "--quiet")
    warn = [l for l in r.stderr.splitlines() if "warning" in l]
    check(r.returncode == 0 and len(warn) == 1 and f"{bare}:2:" in warn[0] and "shell.thickness" in warn[0]
          and "read as 0.005 m" in warn[0], "run warns once of a bare number a sweep applies to 3 runs; none for a "
          "pure number: " + str(warn))
    with h5py.File(os.path.join(d, "user", "bare2.h5"), "r") as f:
        check(f["runs/v_000/parameters/thickness"][()] == 0.005, "the bare number is read in SI (0.005 m)")
    r = run("check", cfg)
    check(r.returncode == 0 and "warning" not in r.stderr, "quoted values: no warning " + r.stderr.strip())
    sweep = write(d, "user/vary.cfg", 'sweeps = ( { name = "s";\n  vary = "thickness"; values = ["3 mm"]; } );\n')
    r = run("check", sweep)
    check(r.returncode == 1 and f"{sweep}:2:" in r.stderr and "'shell.thickness'" in r.stderr,
          "vary = \"thickness\": did you mean shell.thickness: " + r.stderr.strip())
    sweep = write(d, "user/vary2.cfg", 'sweeps = ( { name = "s";\n  vary = "density"; values = [1000]; } );\n')
    r = run("check", sweep)
    check(r.returncode == 1 and "'shell.density' or 'water.density'" in r.stderr,
          "vary = \"density\": both full keys offered: " + r.stderr.strip())
    sweep = write(d, "user/vary3.cfg", 'sweeps = ( { name = "s";\n  vary = "thicknes"; values = ["3 mm"]; } );\n')
    r = run("check", sweep)
    check(r.returncode == 1 and "did you mean 'shell.thickness'" in r.stderr,
          "vary = \"thicknes\": did you mean shell.thickness: " + r.stderr.strip())
    r = run("check", cfg)
    header = r.stdout.splitlines()[1].split() if r.returncode == 0 else []
    row = r.stdout.splitlines()[2].split() if r.returncode == 0 else []
    check("flow" in header and len(row) == len(header) + 1 and row[header.index("flow")] == "thin_layer",
          "check shows each run's flow: " + " ".join(row))
    # a depth beyond the radius: Wagner's flow takes it (h' is its unit of length), the thin layer not
    deep = ('defaults = { model = { modes = 6; flow = "wagner"; }; water = { depth = "200 mm"; };\n'
            '             solver = { end_time = "0.5 ms"; }; };\n')
    cfg = write(d, "user/deep_wagner.cfg", deep)
    r = run("run", cfg, "-o", os.path.join(d, "user", "deep.h5"), "--quiet")
    check(r.returncode == 0, "flow = \"wagner\" with a depth (200 mm) beyond the radius runs: " + r.stderr.strip())
    cfg = write(d, "user/deep_thin.cfg", deep.replace(' flow = "wagner";', ""))
    r = run("check", cfg)
    check(r.returncode == 1 and f"{cfg}:1:" in r.stderr and "water.depth" in r.stderr and "wagner" in r.stderr,
          "the thin layer refuses it at the depth's line, naming Wagner's flow as the way: " + r.stderr.strip())


def map_progress(d):
    """A map's progress counts its runs on across its rounds and levels, with the most it can
    take (max_runs, or a threshold's bisection steps: both ends, then a halving to the
    tolerance), where a round's own counter would start again at 1."""
    cfg = write(d, "progress/maps.cfg",
                'defaults = { shell = { material = "aluminium"; radius = "0.5 m"; thickness = "5 mm"; };\n'
                '             water = { depth = "40 mm"; }; model = { modes = 6; }; };\n'
                'maps = ( { name = "thr"; threshold = { key = "impact.velocity"; from = "1 m/s"; to = "6 m/s";\n'
                '           tolerance = "0.5 m/s"; }; },\n'
                '         { name = "grid"; map = ( { key = "impact.velocity"; from = "1 m/s"; to = "6 m/s"; steps = 3; },\n'
                '           { key = "water.depth"; from = "20 mm"; to = "80 mm"; steps = 3; } ); levels = 1;\n'
                '           max_runs = 20; } );\n')
    r = run("run", cfg, "-o", os.path.join(d, "progress", "maps.h5"))
    thr = [l for l in r.stderr.splitlines() if l.startswith("[map thr: ")]
    grid = [l for l in r.stderr.splitlines() if l.startswith("[map grid: ")]
    # thr: 5 m/s over 0.5 m/s is 4 halvings, so 2 + 4 runs at most on its one line
    want = [f"[map thr: {i} of at most 6]" for i in range(1, len(thr) + 1)]
    check(r.returncode == 0 and 4 <= len(thr) <= 6 and [l.split("]")[0] + "]" for l in thr] == want,
          "a threshold's counter runs on over its rounds, of at most 6: " + " | ".join(thr))
    check(len(grid) >= 5 and all(l.startswith(f"[map grid: {i} of at most 20]") for i, l in enumerate(grid, 1)),
          "a map's counter runs on over its levels, of at most its max_runs: " + " | ".join(grid[:2] + grid[-1:]))


def info_formats(d):
    """info --format csv and json: one row (object) a run with its status, outcome, parameters
    as stored under /runs/<name>/parameters (mm, m/s), integrator, key and peak inner strain per
    probe in microstrain, equal to the file's peaks; a failed run's peaks left empty (null), and
    shown as "-" by the table, which also has the flow, h0, h' and V columns; a bad format is
    refused."""
    import csv
    import io
    import json
    cfg = write(d, "fmt/f.cfg", FAILING.replace("runs = (", 'runs = ( { name = "w"; model = { flow = "wagner"; }; '
                                                 'water = { depth = "30 mm"; }; impact = { velocity = "2 m/s"; }; },', 1))
    out = os.path.join(d, "fmt", "f.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    check(r.returncode == 3, "the study with a failed run runs (exit 3)")
    rc = run("info", out, "--format", "csv")
    rj = run("info", out, "--format=json")
    rt = run("info", out, "--format", "table")
    rows = list(csv.DictReader(io.StringIO(rc.stdout))) if rc.returncode == 0 else []
    try:
        objs = json.loads(rj.stdout)
    except ValueError:
        objs = []
    check(rc.returncode == 0 and len(rows) == 3 and rj.returncode == 0 and len(objs) == 3,
          f"csv parses to 3 rows, json to 3 objects: exit {rc.returncode}, {rj.returncode}")
    cols = ["name", "status", "regime", "end_event", "end_time_ms", "flow", "material", "thickness_mm", "radius_mm",
            "depth_mm", "velocity", "modes", "integrator", "key"]
    check(rows and list(rows[0])[:len(cols)] == cols and list(objs[0])[:len(cols)] == cols,
          "the columns, in order: " + ",".join(list(rows[0]) if rows else []))
    ok = len(rows) == 3
    with h5py.File(out, "r") as f:
        for row, obj in zip(rows, objs):
            g = f["runs"][row["name"]]
            p = g["parameters"]
            want = {"status": g.attrs["status"], "regime": g.attrs["regime"], "end_event": g.attrs["end_event"],
                    "flow": p.attrs["flow"], "material": p.attrs["material"],
                    "integrator": g["solver"].attrs["integrator"], "key": g.attrs.get("key", "")}
            nums = {"end_time_ms": g.attrs["end_time"] * 1e3, "thickness_mm": p["thickness"][()] * 1e3,
                    "radius_mm": p["radius"][()] * 1e3, "depth_mm": p["depth"][()] * 1e3,
                    "velocity": p["velocity"][()], "modes": p["modes"][()]}
            angles = g["peaks/probe_angle"][()]
            hi, lo = g["peaks/strain_inner_max"][()], g["peaks/strain_inner_min"][()]
            for a, x, y in zip(angles, hi, lo):
                nums[f"peak_inner_{a:g}deg"] = (y if abs(y) > abs(x) else x) * 1e6
            for k, v in want.items():
                v = v.decode() if isinstance(v, bytes) else v
                ok = ok and row[k] == v and obj[k] == v
            for k, v in nums.items():
                if k.startswith("peak") and want["status"] != "completed":
                    ok = ok and row[k] == "" and obj[k] is None
                else:
                    ok = ok and abs(float(row[k]) - v) <= 1e-12 * abs(v) and abs(obj[k] - v) <= 1e-12 * abs(v)
            if not ok:
                print("  differs:", row["name"], row, want, nums)
                break
    check(ok, "every field equals the file's: parameters, outcome, key, peaks (empty for the failed run)")
    # the validity hints, judged afresh from the peaks by the limits of docs/model.md
    got, want = {}, {}
    with h5py.File(out, "r") as f:
        for row in rows:
            g = f["runs"][row["name"]]
            got[row["name"]] = row["hints"].split()
            if g.attrs["status"] != "completed":
                want[row["name"]] = []
                continue
            k, radius = g["peaks"], g["parameters/radius"][()]
            w = []
            if k["contact_half_width"][()] / radius > math.radians(30):
                w.append("contact_angle")
            if "modal_a2" in k and k["modal_a2"][()] / radius > 0.1:
                w.append("ovalisation")
            if "mode_tail" in k and k["mode_tail"][()] > 0.03:
                w.append("modes")
            if g.attrs["end_event"] == "validity_limit":
                w.append("validity_limit")
            want[row["name"]] = w
    check(got == want and got.get("bad") == [] and any(got.values()),
          f"the hints of csv are the limits applied to the file's peaks: {got}")
    check(all(("contact angle" in r["hint_reasons"]) == ("contact_angle" in r["hints"]) for r in rows),
          "a reason for every hint and none without")
    check([o["flow"] for o in objs] == ["wagner", "thin_layer", "thin_layer"] and objs[0]["depth_mm"] == 30 and
          objs[0]["velocity"] == 2 and all(o["key"].startswith("fnv1a64:") for o in objs),
          "the Wagner run's flow, h' and V; every run's key")
    lines = {l.split()[0]: l.split() for l in rt.stdout.splitlines()[1:4]}
    head = rt.stdout.splitlines()[0] if rt.stdout else ""
    check(all(h in head for h in ("flow", "h0[mm]", "h'[mm]", "V[m/s]")) and lines.get("w", [])[5:9] ==
          ["wagner", "5.1", "30", "2"] and all(x.endswith(":-") for x in lines.get("bad", [])[9:]) and
          len(lines.get("bad", [])) > 9 and not any(x.endswith(":-") for x in lines.get("ok", [])),
          "the table: flow, h0, h', V; a failed run's peaks '-': " + str(lines.get("bad")))
    r = run("info", out, "--format", "xml")
    check(r.returncode == 2 and "table, csv or json" in r.stderr, "--format xml refused: " + r.stderr.strip())
    r = run("info", "--help")
    check(r.returncode == 0 and "--format" in r.stdout, "info --help names --format")


def main():
    # HS_TEST_ONLY=name,name runs only those groups, -k WORD those whose name holds WORD (for a
    # quick check of one change)
    only = [x for x in os.environ.get("HS_TEST_ONLY", "").split(",") if x]
    with tempfile.TemporaryDirectory() as d:
        for group in (shipped_configs, series_off, basics, new_user, map_progress, info_formats, compression, cut_in_flush,
                      wild_reference, rigid_report, crashes, merge_keys):
            if (not only or group.__name__ in only) and ONLY in group.__name__:
                group() if group is shipped_configs else group(d)
    print(f"cli: {results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
