#!/usr/bin/python3
"""Batches over MPI and shards: `mpirun -n 3` writes the serial batch's file (same runs, same
order, the same data bit for bit, provenance and wall times apart) for a study whose runs
differ in cost; shards merged equal it too; merge reconciles runs by name and key; an MPI batch
killed with SIGKILL leaves a file that --resume completes to the same numbers.
Prints PASS/FAIL lines. Usage: test_mpi.py HYDROSHELL"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import h5py

from h5content import runs_content, same
from hstest import check, results

EXE = os.path.abspath(sys.argv[1])
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")

# Costs from 0.01 s (rigid) to about 1 s (30 modes, thin wall): the dynamic schedule matters.
STUDY = """
defaults = {
  solver = { linear_solver = "klu"; };
  output = { sample_interval = "0.02 ms"; snapshot_times = ["2 ms"]; };
};
runs = (
  { name = "thin30"; shell = { thickness = "2.5 mm"; }; model = { modes = 30; }; },
  { name = "rigid"; model = { structure = "rigid"; }; solver = { linear_solver = "dense"; }; },
  { name = "short"; solver = { end_time = "1 ms"; }; },
  { name = "fails"; solver = { max_steps = 3; }; }
);
sweeps = ( { name = "h0"; vary = "shell.thickness"; values = ["3 mm", "4 mm", "5.1 mm"]; } );
"""



def hydro(*args, mpi=0, **kw):
    cmd = ([ "mpirun", "-n", str(mpi)] if mpi else []) + [EXE, *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=600, **kw)


def content(path):
    """Everything a run holds except wall times, with the run table."""
    return runs_content(path)


def order(path):
    """Run names in the file's creation order (what `hydroshell info` lists)."""
    r = hydro("info", path)
    # the table's rows, between its header and the summary line ("7 runs: ..."), which a legend
    # of the hints may follow
    rows = []
    for line in r.stdout.splitlines()[1:]:
        if re.match(r"\d+ runs?:", line):
            break
        if line.strip():
            rows.append(line.split()[0])
    return rows


def launch(cmd):
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENV,
                            start_new_session=True)


def wait_done(p, limit=300):
    """Until the batch reports its first finished run."""
    t0 = time.time()
    while time.time() - t0 < limit:
        line = p.stderr.readline()
        if not line or (line.startswith("[") and "completed" in line):
            return


def processes_of(group):
    """The hydroshell processes of the session this test started for mpirun (its ranks)."""
    out = []
    for e in os.listdir("/proc"):
        if not e.isdigit():
            continue
        try:
            with open(f"/proc/{e}/stat") as f:
                fields = f.read().rsplit(")", 1)
            comm = fields[0].split("(", 1)[1]
            session = int(fields[1].split()[3])  # Open MPI gives each rank a process group of its own
        except (OSError, IndexError, ValueError):
            continue
        if session == group and comm == "hydroshell":
            out.append(int(e))
    return out


def main():
    with tempfile.TemporaryDirectory() as d:
        cfg = os.path.join(d, "study.cfg")
        with open(cfg, "w") as f:
            f.write(STUDY)
        serial = os.path.join(d, "serial.h5")
        t0 = time.time()
        r = hydro("run", cfg, "-o", serial, "--quiet")
        ts = time.time() - t0
        check(r.returncode == 3, f"serial study: exit 3 (one run fails on purpose), {ts:.1f} s")
        ref = content(serial)

        par = os.path.join(d, "mpi.h5")
        t0 = time.time()
        r = hydro("run", cfg, "-o", par, mpi=3)
        tp = time.time() - t0
        check(r.returncode == 3 and r.stdout.count("completed") >= 6,
              f"mpirun -n 3: exit 3, the summary printed once, {tp:.1f} s" + (" " + r.stderr[-300:] if r.returncode != 3 else ""))
        check(r.stdout.count("6 completed, 1 failed") == 1, "one summary line, from rank 0")
        check(os.path.exists(par) and not [n for n in os.listdir(d) if ".scratch" in n or n.endswith(".partial")],
              "the file is complete; no scratch or partial file left")
        check(same(ref, content(par)), "mpirun -n 3 gives the serial file, run by run and dataset by dataset")
        check(order(par) == order(serial) == ["thin30", "rigid", "short", "fails", "h0_000", "h0_001", "h0_002"],
              f"the same order of runs: {order(par)}")

        one = os.path.join(d, "one.h5")
        r = hydro("run", cfg, "-o", one, "--quiet", mpi=1)
        check(r.returncode == 3 and same(ref, content(one)), "mpirun -n 1 gives the serial file")

        # an edited config resumed under mpirun: the runs it keeps reused by key, the one it
        # changes computed by the ranks, the file the serial run of the edited study's
        edited = os.path.join(d, "edited.cfg")
        with open(edited, "w") as f:
            f.write("# edited\n" + STUDY.replace('"1 ms"', '"1.5 ms"'))
        ser2 = os.path.join(d, "serial_edited.h5")
        hydro("run", edited, "-o", ser2, "--quiet")
        r = hydro("run", edited, "-o", par, "--resume", "--reuse", serial, mpi=3)
        check(r.returncode == 3 and "1 completed, 1 failed" in r.stdout and "5 runs reused" in r.stdout and
              same(content(ser2), content(par)),
              "mpirun -n 3 --resume of an edited config: 5 runs reused, the changed one (and the failing one) "
              "computed, the serial file of the edited study: " + r.stdout.strip().splitlines()[-1])
        fresh = os.path.join(d, "fresh.h5")
        r = hydro("run", edited, "-o", fresh, "--reuse", serial, mpi=3)
        check(r.returncode == 3 and "0 skipped, 5 reused" in r.stdout and same(content(ser2), content(fresh)),
              "mpirun -n 3 --reuse of the earlier file into a new one: 5 runs taken by key, the file the serial one")

        shards = []
        for i in range(3):
            s = os.path.join(d, f"shard.{i}.h5")
            r = hydro("run", cfg, "--shard", f"{i}/3", "-o", s, "--quiet")
            shards.append(s)
        with h5py.File(shards[1], "r") as f:
            check(sorted(f["runs"]) == ["h0_000", "rigid"] and f.attrs["shard"] == "1/3",
                  f"shard 1/3 holds every third run: {sorted(f['runs'])}")
        merged = os.path.join(d, "merged.h5")
        r = hydro("merge", merged, *shards)
        check(r.returncode == 0, "merge of the three shards " + r.stderr.strip())
        check(same(ref, content(merged)) and order(merged) == order(serial), "shards + merge give the serial file")

        # runs are reconciled by name and key: a shard given twice holds the same runs, taken once
        dup = os.path.join(d, "dup.h5")
        r = hydro("merge", dup, shards[0], shards[0], shards[1])
        with h5py.File(dup, "r") as f:
            pending = sorted(k for k in f["runs"] if f["runs"][k].attrs["status"] == "pending")
        check(r.returncode == 0 and order(dup) == order(serial) and pending == ["h0_001", "short"],
              f"a shard given twice: its runs taken once, the third shard's pending {pending} " + r.stderr.strip())
        other_cfg = os.path.join(d, "other.cfg")
        with open(other_cfg, "w") as f:
            f.write(STUDY.replace('"5.1 mm"', '"5.2 mm"'))
        # h0_002, the run the other config changes, is in shard 0/3
        other = os.path.join(d, "other.0.h5")
        hydro("run", other_cfg, "--shard", "0/3", "-o", other, "--quiet")
        mix = os.path.join(d, "mix.h5")
        r = hydro("merge", mix, shards[1], other, shards[2])
        with h5py.File(mix, "r") as f, h5py.File(other, "r") as g:
            taken = f["runs/h0_002"].attrs["key"] == g["runs/h0_002"].attrs["key"]
        check(r.returncode == 0 and taken, "shards of configs differing in one run, no name in two: merged, "
              "that run from its shard " + r.stderr.strip())
        r = hydro("merge", os.path.join(d, "clash.h5"), serial, other)
        check(r.returncode == 1 and "run h0_002" in r.stderr and serial in r.stderr and other in r.stderr,
              "merge refuses a run of one name with different keys, naming both files: " + r.stderr.strip())
        plain = os.path.join(d, "plain.h5")
        r = hydro("merge", plain, serial)
        check(r.returncode == 0 and same(ref, content(plain)), "merge of a file that is not a shard copies it "
              + r.stderr.strip())
        r = hydro("merge", merged, *shards)
        check(r.returncode == 1 and "exists" in r.stderr, "merge does not overwrite without --force")

        killed = os.path.join(d, "killed.h5")
        p = subprocess.Popen(["mpirun", "-n", "2", EXE, "run", cfg, "-o", killed], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True, env=ENV, start_new_session=True)
        seen, t0 = False, time.time()
        while time.time() - t0 < 300:
            line = p.stderr.readline()
            if not line:
                break
            if line.startswith("[") and "completed" in line:
                seen = True
                break
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        time.sleep(0.5)  # the ranks die with the process group
        try:
            with h5py.File(killed + ".partial", "r") as f:
                st = {k: f["runs"][k].attrs["status"] for k in f["runs"]}
        except OSError as e:
            st = {}
            print("  cannot read:", e)
        done = [k for k, v in st.items() if v == "completed"]
        check(seen and len(done) >= 1 and not os.path.exists(killed),
              f"an MPI batch killed with SIGKILL leaves a readable file, {len(done)} runs completed: {st}")
        r = hydro("run", cfg, "-o", killed, "--resume", "--quiet", mpi=2)
        check(r.returncode == 3 and os.path.exists(killed), "--resume under mpirun completes it")
        check(same(ref, content(killed)), "the resumed MPI study equals the serial one")

        # killed again, then resumed serially: the dead ranks' scratch files are removed by the
        # process that holds the lock, and nothing of the batch's own is left
        again = os.path.join(d, "again.h5")
        p = launch(["mpirun", "-n", "3", EXE, "run", cfg, "-o", again])
        wait_done(p)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        time.sleep(0.5)
        stale = [n for n in os.listdir(d) if n.startswith("again.h5.scratch")]
        r = hydro("run", cfg, "-o", again, "--resume", "--quiet")
        left = [n for n in os.listdir(d) if n.startswith("again.h5.")]
        check(r.returncode == 3 and stale and left == [] and same(ref, content(again)),
              f"a serial --resume after killed MPI ranks: {stale} removed, nothing left ({left}), the serial file")

        # SIGTERM to the hydroshell processes (a scheduler's cancel): every rank exits 130, and
        # so does mpirun (a signal to mpirun itself makes Open MPI's mpirun exit 1, docs/parallel.md)
        term = os.path.join(d, "term.h5")
        p = launch(["mpirun", "-n", "2", EXE, "run", cfg, "-o", term])
        wait_done(p)
        ranks = processes_of(p.pid)
        for pid in ranks:
            os.kill(pid, signal.SIGTERM)
        p.communicate(timeout=120)
        with h5py.File(term + ".partial", "r") as f:
            st = {k: f["runs"][k].attrs["status"] for k in f["runs"]}
        check(len(ranks) == 2 and p.returncode == 130 and "interrupted" in st.values() and "running" not in st.values(),
              f"SIGTERM to both ranks: mpirun exits {p.returncode}, runs {st}")
    print(f"mpi: {results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
