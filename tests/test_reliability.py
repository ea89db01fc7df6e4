#!/usr/bin/python3
"""No data lost, whatever the user or the machine does. Each section plays a hostile user or a
failing machine against the real command and checks what is left on disk:

  concurrent   two batches on one OUT: the second is refused by the lock and changes nothing,
               scratch files included; the first finishes with every run
  force        --force killed or interrupted: the old OUT intact, byte for byte; a non-regular
               OUT refused
  resume       a failed --resume (another config, a damaged /config) leaves OUT or OUT.partial
               exactly as it was; an edited @include is refused
  merge        merge into one of its inputs refused, inputs unchanged; a failed merge leaves the
               old OUT and the inputs alone, with no stray system error in the message
  repair       a damaged run group or damaged data in a .partial: --resume recomputes that run
               and ends with the straight run's data; a .partial too damaged to resume names
               the runs salvage can still copy
  mutants      byte-flipped and truncated results files: info, merge and --resume end without a
               signal, name a damaged run, never carry damaged data; a refused resume names
               salvage unless nothing can be saved (salvage then copies no run either)
  legacy       the same for a file in the format before checksums (what hydroshell wrote before):
               no signal exit, no hang
  superblock   every one-bit mutant of the 48-byte superblock of a finished file (all 384; under
               AddressSanitizer one bit of each byte, 48): recovered by --resume, or by salvage
               and a resume of what it saved, equal to the original; the mutant never written
  skills       SIGKILL at random moments of salvages that work from a private copy (a file cut
               short, a damaged superblock); the next command on the same OUT leaves no file
               but OUT (and what is meant to stay: OUT.partial, OUT.damaged)
  kills        SIGKILL at random moments of a small batch; every trial resumes to the straight
               run's data
  edit_kills   SIGKILL at random moments of a resume with an edited config: OUT stays as it was
               until the resume ends, and the next resume ends with the edited study's data
  listing_crash  a file a kill left whose /runs index crashes HDF5 when listed (tests/data/):
               info, salvage and --resume without a signal exit, the resume rebuilding it
  signals      SIGTERM, and SIGINT under BDF (its Jacobian's columns), honoured within a second at
               1000 modes; SIGXFSZ reported as the write error it is
  disk         file-size limits swept from 8 KiB to 2 MiB and a full filesystem (a small tmpfs):
               no signal exit, what is left readable by info, --resume ends with the straight
               run's data; a complete OUT replaced under a limit stays as it was
  config       check linear in the runs (1e6-run sweep refused at once), the caps, @include
               relative to the including file, a directory included, messages of the CLI

Usage: test_reliability.py HYDROSHELL [--kills N] [--salvage-kills N] [--mutants N] [--seed S]
Prints PASS/FAIL lines; the counts of the trials at the end."""
import argparse
import functools
import hashlib
import lzma
import os
import random
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time

import h5py

from h5content import runs_content, same
import hstest
from hstest import check, results, wait_for, write

ap = argparse.ArgumentParser()
ap.add_argument("exe")
ap.add_argument("--kills", type=int, default=12, help="random SIGKILL trials")
ap.add_argument("--salvage-kills", type=int, default=16, help="random SIGKILL trials of salvage")
ap.add_argument("--mutants", type=int, default=None, help="byte-flipped and truncated files (default 40, 20 "
                "under AddressSanitizer)")
ap.add_argument("--legacy", type=int, default=None, help="the same for a file in the format before checksums "
                "(default 12, 6 under AddressSanitizer)")
ap.add_argument("--seed", type=int, default=20240613)
ap.add_argument("--only", default="", help="comma-separated sections")
ARGS = ap.parse_args()
EXE = os.path.abspath(ARGS.exe)
counts = {}
# under AddressSanitizer the model runs several times slower: timings scale, counts stay
SANITIZED = b"libasan" in subprocess.run(["ldd", EXE], capture_output=True).stdout
# HDF5 leaks a few blocks of its own on its error paths through damaged files (tests/lsan.supp)
if ARGS.mutants is None:
    ARGS.mutants = 20 if SANITIZED else 40
if ARGS.legacy is None:
    ARGS.legacy = 6 if SANITIZED else 12
SUPP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lsan.supp")
os.environ["LSAN_OPTIONS"] = (os.environ.get("LSAN_OPTIONS", "") + f":suppressions={SUPP}").lstrip(":")



run = functools.partial(hstest.run, EXE, timeout=600)



def digest(path):
    try:
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    except OSError:
        return None


def tree(d):
    """Every entry of folder d: name -> sha256 of a regular file, or its kind."""
    out = {}
    for n in sorted(os.listdir(d)):
        p = os.path.join(d, n)
        st = os.lstat(p)
        out[n] = digest(p) if stat.S_ISREG(st.st_mode) else stat.S_IFMT(st.st_mode)
    return out


def signalled(rc):
    return rc < 0 or rc > 128 and rc != 130


# A study of six runs of about 0.3 s each (release build): long enough to act while it runs.
STUDY = """
defaults = {
  model = { modes = 10; };
  solver = { linear_solver = "klu"; };
  output = { sample_interval = "0.02 ms"; };
};
sweeps = ( { name = "h0"; vary = "shell.thickness";
             values = ["3 mm", "3.5 mm", "4 mm", "4.5 mm", "5 mm", "5.5 mm"]; } );
"""

# Four short runs (about 0.02 s each), snapshots included: the random-kill trials' batch.
TINY = """
defaults = { model = { modes = 6; }; solver = { end_time = "1 ms"; };
             output = { sample_interval = "0.02 ms"; snapshot_times = ["0.5 ms"]; snapshot_points = 11; }; };
runs = ( { name = "a"; }, { name = "b"; impact = { velocity = "2 m/s"; }; },
         { name = "c"; model = { structure = "rigid"; }; }, { name = "d"; shell = { thickness = "4 mm"; }; } );
"""


def order(path):
    with h5py.File(path, "r") as f:
        g = f["runs"]
        names = []

        def cb(n):
            names.append(n.decode())
        g.id.links.iterate(cb, idx_type=h5py.h5.INDEX_CRT_ORDER)
        return names


def content(path):
    """Everything a results file holds of its runs except wall times: attributes, datasets and
    the order of the runs; None if h5py cannot read all of it."""
    try:
        return content_of(path)
    except (OSError, KeyError, RuntimeError, ValueError) as e:
        print(f"  h5py cannot read {os.path.basename(path)}: {e}")
        return None


def content_of(path):
    out = runs_content(path)
    out["order"] = order(path)
    return out


def statuses(path):
    with h5py.File(path, "r") as f:
        return {k: f["runs"][k].attrs["status"] for k in f["runs"]}


def scratch_files(d, base):
    return sorted(n for n in os.listdir(d) if n.startswith(base + ".scratch"))


def concurrent(d, ref):
    """A second batch on the same OUT while the first runs: plain, --resume and --force."""
    cfg = write(d, "conc/study.cfg", STUDY)
    out = os.path.join(d, "conc", "out.h5")
    a = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    started = wait_for(a, "[1/6]")
    check(started, "the first batch is under way")
    for extra in ([], ["--resume"], ["--force"]):
        before = scratch_files(os.path.dirname(out), "out.h5")
        r = run("run", cfg, "-o", out, "--quiet", *extra)
        after = scratch_files(os.path.dirname(out), "out.h5")
        check(r.returncode == 1 and "in use by another hydroshell" in r.stderr and before and set(before) <= set(after)
              and os.path.exists(out + ".partial"),
              f"a second batch {' '.join(extra) or '(plain)'} is refused and leaves the first one's files: "
              f"{r.stderr.strip()} {before} -> {after}")
    a.stderr.read()
    rc = a.wait()
    check(rc == 0 and os.path.exists(out) and not os.path.exists(out + ".partial"),
          f"the first batch finishes (exit {rc})")
    check(os.path.exists(out) and same(ref, content(out)), "every run of the first batch is there, equal to a straight run")
    left = [n for n in os.listdir(os.path.dirname(out)) if n != "study.cfg" and n != "out.h5"]
    check(left == [], f"no scratch, lock or partial file left: {left}")


def force(d, ref):
    cfg = write(d, "force/study.cfg", STUDY)
    out = os.path.join(d, "force", "out.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    old = digest(out)
    p = subprocess.Popen([EXE, "run", cfg, "-o", out, "--force"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    ok = wait_for(p, "[2/6]")
    # into the third run's computation: a kill while its start is being marked may leave the
    # new OUT.partial cut short (docs/output.md, "Crash safety"), the case `kills` salvages
    time.sleep(0.1)
    p.kill()
    p.wait()
    check(ok and digest(out) == old, "--force killed after two runs: the old OUT is intact, byte for byte")
    check(os.path.exists(out + ".partial") and statuses(out + ".partial").get("h0_001") == "completed",
          "... and the new batch's completed runs are in OUT.partial")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out, "--force"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    ok = wait_for(p, "[1/6]")
    p.send_signal(signal.SIGTERM)
    err = p.stderr.read()
    p.wait()
    check(ok and p.returncode == 130 and digest(out) == old and "--resume" in err,
          f"--force interrupted by SIGTERM: exit 130, the old OUT intact: {err.strip().splitlines()[-1:]}")
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and not os.path.exists(out + ".partial") and digest(out) != old and same(ref, content(out)),
          "--resume completes the replacement: OUT replaced at the end, equal to a straight run " + r.stderr.strip())
    fifo = os.path.join(d, "force", "fifo.h5")
    os.mkfifo(fifo)
    r = run("run", cfg, "-o", fifo, "--force", "--quiet")
    check(r.returncode == 1 and "not a regular file" in r.stderr and stat.S_ISFIFO(os.lstat(fifo).st_mode),
          "--force refuses to replace a FIFO (a non-regular file): " + r.stderr.strip())
    r = run("run", cfg, "-o", os.path.join(d, "force"), "--force", "--quiet")
    check(r.returncode == 1 and "force" in r.stderr and os.path.isdir(os.path.join(d, "force")),
          "--force refuses to replace a directory: " + r.stderr.strip())


SMALL = """
defaults = { model = { modes = 6; }; solver = { end_time = "0.5 ms"; };
             output = { snapshot_times = ["0.2 ms", "0.4 ms"]; }; };
runs = ( { name = "a"; }, { name = "b"; impact = { velocity = "2 m/s"; }; } );
"""


def resume(d):
    base = os.path.join(d, "resume")
    cfg = write(d, "resume/small.cfg", SMALL)
    # a study that no longer has run b: resuming would drop its completed run
    other = write(d, "resume/other.cfg", SMALL.replace(', { name = "b"; impact = { velocity = "2 m/s"; }; }', ""))
    out = os.path.join(base, "out.h5")
    run("run", cfg, "-o", out, "--quiet")
    before = tree(base)
    r = run("run", other, "-o", out, "--resume", "--quiet")
    check(r.returncode == 1 and "no longer has (b)" in r.stderr and tree(base) == before,
          "--resume of a study without one of OUT's runs: refused, naming it, the folder unchanged byte for byte: "
          + r.stderr.strip())
    check("--force" not in r.stderr or "stays as it is" in r.stderr,
          "... and the advice does not offer to delete the file")
    # /config replaced by a number: a damaged identity
    dam = os.path.join(base, "damaged.h5")
    run("run", cfg, "-o", dam, "--quiet")
    with h5py.File(dam, "r+") as f:
        del f["config"]
        f["config"] = 7
    before = tree(base)
    r = run("run", cfg, "-o", dam, "--resume", "--quiet")
    check(r.returncode == 1 and tree(base) == before and not os.path.exists(dam + ".partial"),
          "--resume of a file with a damaged /config: refused, nothing changed: " + r.stderr.strip())
    # the same for a .partial
    part = os.path.join(base, "p.h5")
    run("run", cfg, "-o", part + ".partial", "--quiet")
    before = tree(base)
    r = run("run", other, "-o", part, "--resume", "--quiet")
    check(r.returncode == 1 and tree(base) == before,
          "--resume of a .partial by a study without one of its runs: nothing changed")

    # an edited @include
    write(d, "resume/inc/shell.cfg", 'shell = { thickness = "4 mm"; };\n')
    main = write(d, "resume/withinc.cfg",
                 'defaults = {\n  model = { modes = 6; }; solver = { end_time = "0.5 ms"; };\n'
                 '  @include "inc/shell.cfg"\n};\nruns = ( { name = "a"; }, { name = "b"; } );\n')
    out2 = os.path.join(base, "inc.h5")
    r = run("run", main, "-o", out2, "--only", "a", "--quiet")
    check(r.returncode == 0, "a batch with an @include runs " + r.stderr.strip())
    with h5py.File(out2, "r") as f:
        stored = "config_includes" in f and any(b"4 mm" in (t if isinstance(t, bytes) else t.encode())
                                                for t in f["config_includes/text"][()])
    check(stored, "the included file's text is stored in the results file")
    write(d, "resume/inc/shell.cfg", 'shell = { thickness = "4.5 mm"; };\n')
    before = tree(base)
    r = run("run", main, "-o", out2, "--resume", "--quiet")
    with h5py.File(out2, "r") as f:
        stored = any(b"4.5 mm" in (t if isinstance(t, bytes) else t.encode()) for t in f["config_includes/text"][()])
    # a and b are one case: b's run is a's, taken by key
    check(r.returncode == 0 and "1 completed" in r.stdout and "1 reused" in r.stdout and "another config" in r.stderr
          and stored, "--resume after an edited @include: the run it changes computed again (and the same case "
          "taken from it), the new text stored: "
          + r.stdout.strip()[-80:] + " " + r.stderr.strip())


def merge(d):
    base = os.path.join(d, "merge")
    cfg = write(d, "merge/small.cfg", SMALL)
    s0, s1 = os.path.join(base, "s0.h5"), os.path.join(base, "s1.h5")
    for target in (s0, os.path.join(base, ".", "s1.h5")):
        for i, s in enumerate((s0, s1)):
            run("run", cfg, "--shard", f"{i}/2", "-o", s, "--quiet", "--force")
        before = tree(base)
        r = run("merge", target, s0, s1, "--force")
        check(r.returncode == 1 and "is also an input" in r.stderr and tree(base) == before,
              f"merge --force into one of its inputs ({os.path.relpath(target, base)}): refused, inputs unchanged: "
              + r.stderr.strip())
    for i, s in enumerate((s0, s1)):
        run("run", cfg, "--shard", f"{i}/2", "-o", s, "--quiet", "--force")
    out = os.path.join(base, "merged.h5")
    r = run("merge", out, s0, s1)
    check(r.returncode == 0, "merge of the two shards " + r.stderr.strip())
    # a later input that cannot be copied: the old OUT and the inputs stay as they were
    bad = os.path.join(base, "bad1.h5")
    shutil.copy(s1, bad)
    with h5py.File(bad, "r") as f:
        info = f["runs/b/series/time"].id.get_chunk_info(0)
    with open(bad, "r+b") as f:
        f.seek(info.byte_offset + info.size // 2)
        byte = f.read(1)
        f.seek(info.byte_offset + info.size // 2)
        f.write(bytes([byte[0] ^ 0x5A]))
    before = tree(base)
    r = run("merge", out, s0, bad, "--force")
    check(r.returncode == 1 and tree(base) == before and "b" in r.stderr and "damaged" in r.stderr,
          "merge --force with a damaged input: refused naming the run, OUT and inputs unchanged: " + r.stderr.strip())
    check(not any(e in r.stderr for e in ("No such file", "Success", "Resource temporarily")),
          "... and no leftover system error in the message")


def corrupt(path, offset, mask=0xFF):
    with open(path, "r+b") as f:
        f.seek(offset)
        b = f.read(1)
        f.seek(offset)
        f.write(bytes([b[0] ^ mask]))


def repair(d, tiny_ref):
    """Damage a .partial deterministically where a killed batch or a failing disk would."""
    base = os.path.join(d, "repair")
    cfg = write(d, "repair/tiny.cfg", TINY)
    src = os.path.join(base, "src.h5")
    r = run("run", cfg, "-o", src, "--quiet")
    # 1. a pending run's group header damaged (a batch killed while declaring or marking it)
    out = os.path.join(base, "g.h5")
    shutil.copy(src, out + ".partial")
    with h5py.File(out + ".partial", "r+") as f:
        for k in ("c", "d"):
            del f["runs"][k]
            g = f["runs"].create_group(k)
            g.attrs["status"] = "pending"
    with h5py.File(out + ".partial", "r") as f:
        addr = h5py.h5o.get_info(f["runs/c"].id).addr
    with open(out + ".partial", "r+b") as f:
        f.seek(addr)
        f.write(b"\xa5" * 16)
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and os.path.exists(out) and same(tiny_ref, content(out)),
          "--resume of a .partial with a damaged run group: the run recomputed, equal to a straight run "
          + r.stderr.strip())
    # 2. a completed run's series damaged (a failing disk): recomputed, not kept
    out = os.path.join(base, "data.h5")
    shutil.copy(src, out + ".partial")
    with h5py.File(out + ".partial", "r") as f:
        info = f["runs/b/series/strain_inner"].id.get_chunk_info(0)
    corrupt(out + ".partial", info.byte_offset + 3)
    r = run("run", cfg, "-o", out, "--resume")
    check(r.returncode == 0 and same(tiny_ref, content(out)) and "b" in r.stderr and "damaged" in r.stderr,
          "--resume of a .partial whose completed run has damaged data: that run recomputed and named: "
          + " ".join(r.stderr.split("\n")[-3:]))
    # 3. a .partial whose config can no longer be read: refused, the readable runs named
    out = os.path.join(base, "gone.h5")
    shutil.copy(src, out + ".partial")
    with h5py.File(out + ".partial", "r+") as f:
        del f["config"]
    before = tree(base)
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 1 and tree(base) == before and "salvage" in r.stderr and "a, b, c, d" in r.stderr,
          "--resume of a .partial without /config: refused, the four readable runs named with salvage: "
          + r.stderr.strip())
    sal = os.path.join(base, "salvaged.h5")
    r = run("salvage", out + ".partial", sal)
    check(r.returncode == 0 and statuses(sal) == {k: "completed" for k in "abcd"},
          "salvage copies the four readable runs into a new file " + (r.stdout + r.stderr).strip().replace("\n", "; "))
    # 4. a 96-byte .partial (what a batch killed while creating its file used to leave)
    out = os.path.join(base, "short.h5")
    with open(src, "rb") as f, open(out + ".partial", "wb") as g:
        g.write(f.read(96))
    before = tree(base)
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    check(r.returncode == 1 and tree(base) == before and "cannot" in r.stderr,
          "--resume of a truncated 96-byte .partial: refused with a reason, nothing changed: " + r.stderr.strip())


def legacy_copy(src, dst):
    """src rewritten by h5py in the format before checksums (superblock 0, object headers 1), as
    hydroshell wrote its files before it wrote checksums: data, attributes, run order."""
    with h5py.File(src, "r") as f, h5py.File(dst, "w", libver="earliest") as g:
        def copy(a, b):
            for k, v in a.attrs.items():
                if k not in ("DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME"):
                    b.attrs[k] = v
            names = []
            a.id.links.iterate(lambda n: names.append(n.decode()), idx_type=h5py.h5.INDEX_CRT_ORDER) \
                if a.name == "/runs" else names.extend(a.keys())
            for k in names:
                o = a[k]
                if isinstance(o, h5py.Group):
                    copy(o, b.create_group(k, track_order=True))
                else:
                    b.create_dataset(k, data=o[()], dtype=o.dtype)
                    for ak, av in o.attrs.items():
                        if ak not in ("DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME"):
                            b[k].attrs[ak] = av
        copy(f, g)


def mutants(d, n, legacy=False):
    """Byte flips and truncations of a small shard file (--shard 0/1: mergeable, resumable);
    with legacy, of that file in the format before checksums."""
    base = os.path.join(d, "legacy" if legacy else "mutants")
    cfg = write(d, os.path.basename(base) + "/tiny.cfg", TINY)
    src = os.path.join(base, "src.h5")
    run("run", cfg, "--shard", "0/1", "-o", src, "--quiet")
    ref = content(src)
    if legacy:
        legacy_copy(src, src + ".old")
        os.replace(src + ".old", src)
        with open(src, "rb") as f:
            check(f.read(9)[8] == 0 and same(ref, content(src)), "the legacy copy: superblock 0, the same content")
    size = os.path.getsize(src)
    rng = random.Random(ARGS.seed)
    tally = {"files": 0, "signal": 0, "info_damaged": 0, "merge_refused": 0, "merge_carried": 0,
             "resume_ok": 0, "resume_refused": 0, "salvaged_then_resumed": 0, "unrecoverable": 0,
             "resume_wrong": 0}
    reasons = []
    for i in range(n):
        m = os.path.join(base, f"m{i}.h5")
        with open(src, "rb") as f:
            data = bytearray(f.read())
        if i % 5 == 4:
            data = data[: rng.randrange(64, size)]
            kind = f"truncated to {len(data)} B"
        else:
            k = rng.randrange(1, 4)
            offs = [rng.randrange(size) for _ in range(k)]
            for o in offs:
                data[o] ^= 1 << rng.randrange(8)
            kind = f"bits flipped at {offs}"
        with open(m, "wb") as f:
            f.write(data)
        tally["files"] += 1
        bad = []
        r = run("info", m, timeout=120)
        if signalled(r.returncode):
            bad.append(f"info exit {r.returncode}")
        elif r.returncode == 1 and "damaged" in r.stderr:
            tally["info_damaged"] += 1
        out = os.path.join(base, f"merged{i}.h5")
        r = run("merge", out, m, timeout=120)
        if signalled(r.returncode):
            bad.append(f"merge exit {r.returncode}")
        elif r.returncode == 0:
            if not same(ref, content(out), quiet=True):
                tally["merge_carried"] += 1
                # without checksums (legacy) a changed number cannot be told from a right one
                if not legacy:
                    bad.append("merge carried damaged data")
        else:
            tally["merge_refused"] += 1
            if os.path.exists(out):
                bad.append("a failed merge left its output")
        res = os.path.join(base, f"res{i}.h5")
        shutil.copy(m, res + ".partial")
        r = run("run", cfg, "--shard", "0/1", "-o", res, "--resume", "--quiet", timeout=300)
        if signalled(r.returncode):
            bad.append(f"resume exit {r.returncode}")
        elif r.returncode == 0:
            if same(ref, content(res), quiet=True):
                tally["resume_ok"] += 1
            else:
                tally["resume_wrong"] += 1
                if not legacy:
                    bad.append("resume kept damaged or changed data")
        else:
            tally["resume_refused"] += 1
            reasons.append(r.stderr.strip().splitlines()[-1][:160] if r.stderr.strip() else "(no message)")
            if "salvage" not in r.stderr:
                # right only where nothing can be saved: salvage must then copy no run either
                sal = os.path.join(base, f"res{i}.salvaged.h5")
                rs = run("salvage", m, sal, timeout=120)
                if signalled(rs.returncode):
                    bad.append(f"salvage exit {rs.returncode}")
                elif rs.returncode == 0 and not rs.stdout.startswith("0 of "):
                    bad.append("resume refused without naming salvage, which saves runs: " + r.stderr.strip())
                else:
                    tally["unrecoverable"] += 1
            else:
                # the way out it names: salvage what reads, then resume the salvaged file
                sal = os.path.join(base, f"res{i}.salvaged.h5")
                r = run("salvage", m, sal, timeout=120)
                if r.returncode != 0:
                    # every path counts: the way out the refusal named must work
                    bad.append(f"salvage, which the refusal names, exit {r.returncode}: {r.stderr.strip()[-160:]}")
                else:
                    r = run("run", cfg, "--shard", "0/1", "-o", sal, "--resume", "--quiet", timeout=300)
                    if r.returncode == 0 and same(ref, content(sal), quiet=True):
                        tally["salvaged_then_resumed"] += 1
                    else:
                        bad.append(f"resume of the salvaged file: exit {r.returncode}, "
                                   f"{'data differ' if r.returncode == 0 else r.stderr.strip()[-160:]}")
        if bad:
            tally["signal"] += any("exit" in b for b in bad)
            check(False, f"mutant {i} ({kind}): " + "; ".join(bad))
        for p in os.listdir(base):
            if p.startswith((f"m{i}.", f"merged{i}.", f"res{i}.")):
                os.unlink(os.path.join(base, p))
    if legacy:
        check(tally["signal"] == 0, f"{n} damaged files in the format before checksums: no signal exit, no hang "
              f"(a changed number there cannot be detected: merge_carried and resume_wrong count those): {tally}")
    else:
        check(tally["signal"] == 0 and tally["merge_carried"] == 0 and tally["resume_wrong"] == 0,
              f"{n} damaged files: no signal exit, no damaged data carried by merge or kept by --resume: {tally}")
    counts["legacy" if legacy else "mutants"] = tally
    for why in reasons:
        print("  resume refused:", why.replace(base + "/", ""))


def superblock(d):
    """Each one-bit mutant of the superblock (version 2: 48 bytes, the last 4 its checksum) of a
    finished shard file, which HDF5 refuses as a whole although every run behind it is intact."""
    base = os.path.join(d, "superblock")
    cfg = write(d, "superblock/tiny.cfg", TINY)
    src = os.path.join(base, "src.h5")
    run("run", cfg, "--shard", "0/1", "-o", src, "--quiet")
    ref = content(src)
    with open(src, "rb") as f:
        data = f.read()
    if not check(data[8] == 2 and ref is not None, "the file to damage has a superblock of version 2"):
        return
    # every bit, or (the model runs slower under AddressSanitizer) one bit of each byte, at each
    # bit position in turn
    bits = [8 * b + b % 8 for b in range(48)] if SANITIZED else range(384)
    tally = {"mutants": 0, "resumed": 0, "salvaged_then_resumed": 0, "unrecoverable": 0, "input_changed": 0,
             "copy_left": 0}
    failures = []
    t0 = time.time()
    for bit in bits:
        m = os.path.join(base, f"m{bit}.h5")
        mutant = bytearray(data)
        mutant[bit // 8] ^= 1 << (bit % 8)
        with open(m, "wb") as f:
            f.write(mutant)
        tally["mutants"] += 1
        res = os.path.join(base, f"res{bit}.h5")
        shutil.copy(m, res)
        r = run("run", cfg, "--shard", "0/1", "-o", res, "--resume", "--quiet", timeout=300)
        why = ""
        if r.returncode == 0 and same(ref, content(res), quiet=True):
            tally["resumed"] += 1
        elif r.returncode == 0:
            why = "--resume kept changed data"
        else:
            sal = os.path.join(base, f"sal{bit}.h5")
            rs = run("salvage", m, sal, timeout=120)
            if rs.returncode == 0:
                rr = run("run", cfg, "--shard", "0/1", "-o", sal, "--resume", "--quiet", timeout=300)
                if rr.returncode == 0 and same(ref, content(sal), quiet=True):
                    tally["salvaged_then_resumed"] += 1
                else:
                    why = f"resume of the salvaged file: exit {rr.returncode}, data differ {rr.stderr.strip()}"
            else:
                why = f"resume and salvage refused: {(rs.stderr.strip().splitlines() or ['(no message)'])[-1]}"
        if why:
            tally["unrecoverable"] += 1
            failures.append(f"bit {bit} (byte {bit // 8}): {why}"[:220])
        if digest(m) != hashlib.sha256(mutant).hexdigest():
            tally["input_changed"] += 1
            failures.append(f"bit {bit}: the damaged file was written")
        if any(".copy" in p for p in os.listdir(base)):
            tally["copy_left"] += 1
        for p in os.listdir(base):
            if p.startswith((f"m{bit}.", f"res{bit}.", f"sal{bit}.")):
                os.unlink(os.path.join(base, p))
    dt = time.time() - t0
    check(tally["unrecoverable"] == 0 and tally["input_changed"] == 0 and tally["copy_left"] == 0,
          f"{tally['mutants']} one-bit superblock mutants ({dt:.0f} s): each recovered by --resume or by salvage "
          f"and a resume of the salvaged file, equal to the original, the mutant unchanged: {tally}")
    for f in failures[:12]:
        print("  " + f)
    counts["superblock"] = tally
    # more than one bit: the superblock zeroed (a sector lost) is rebuilt, not corrected
    m, sal = os.path.join(base, "zeroed.h5"), os.path.join(base, "zeroed.salvaged.h5")
    with open(m, "wb") as f:
        f.write(bytes(48) + data[48:])
    r = run("salvage", m, sal, timeout=120)
    rr = run("run", cfg, "--shard", "0/1", "-o", sal, "--resume", "--quiet", timeout=300) if r.returncode == 0 else r
    check(r.returncode == 0 and "rebuilt" in r.stderr and rr.returncode == 0 and same(ref, content(sal)),
          "a zeroed superblock: salvage rebuilds it in its copy, every run saved, equal to the original: "
          + r.stderr.strip()[-160:])


def salvage_kills(d, n):
    base = os.path.join(d, "skills")
    cfg = write(d, "skills/tiny.cfg", TINY)
    src = os.path.join(base, "src.h5")
    run("run", cfg, "--shard", "0/1", "-o", src, "--quiet")
    with open(src, "rb") as f:
        data = f.read()
    # the inputs salvage reads from a private copy beside OUT: one cut short, one whose root group
    # address has a flipped bit
    cut, sup = os.path.join(base, "cut.h5"), os.path.join(base, "super.h5")
    with open(cut, "wb") as f:
        f.write(data[: len(data) * 3 // 4])
    with open(sup, "wb") as f:
        f.write(data[:36] + bytes([data[36] ^ 0x10]) + data[37:])
    t0 = time.time()
    run("salvage", cut, os.path.join(base, "timed.h5"))
    span = time.time() - t0
    os.unlink(os.path.join(base, "timed.h5"))
    rng = random.Random(ARGS.seed + 2)
    tally = {"trials": 0, "finished_before_kill": 0, "left_by_kill": 0, "next_failed": 0, "stray_after": 0}
    for i in range(n):
        bad = cut if i % 2 == 0 else sup
        out = os.path.join(base, f"s{i}.h5")
        p = subprocess.Popen([EXE, "salvage", bad, out], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, span * 1.05))
        p.kill()
        p.wait()
        tally["trials"] += 1
        tally["finished_before_kill"] += os.path.exists(out)
        tally["left_by_kill"] += any(".new" in x for x in os.listdir(base) if x.startswith(f"s{i}."))
        # the next command on OUT: salvage again, or a batch resuming it
        nxt = "salvage" if i % 4 < 2 else "--resume"
        if nxt == "salvage":
            r = run("salvage", bad, out, "--force", timeout=120)
        else:
            r = run("run", cfg, "--shard", "0/1", "-o", out, "--resume", "--quiet", timeout=300)
        tally["next_failed"] += r.returncode != 0
        family = [x for x in os.listdir(base) if x.startswith(f"s{i}.")]
        stay = re.compile(re.escape(f"s{i}.h5") + r"(\.partial)?(\.damaged(\.\d+)?)?")
        stray = [x for x in family if not stay.fullmatch(x)]
        if stray or r.returncode != 0:
            tally["stray_after"] += bool(stray)
            check(False, f"salvage of {os.path.basename(bad)} killed (trial {i}), then {nxt}: exit {r.returncode}, left {stray} {r.stderr.strip()[-160:]}")
        for x in family:
            os.unlink(os.path.join(base, x))
    check(tally["stray_after"] == 0 and tally["next_failed"] == 0,
          f"{n} random SIGKILLs of salvage ({span * 1e3:.0f} ms straight), each followed by a command on the same "
          f"OUT: no file left but OUT: {tally}")
    counts["salvage_kills"] = tally


def kills(d, n, ref_dir):
    base = os.path.join(d, "kills")
    cfg = write(d, "kills/tiny.cfg", TINY)
    straight = os.path.join(base, "straight.h5")
    t0 = time.time()
    run("run", cfg, "-o", straight, "--quiet")
    span = time.time() - t0
    ref = content(straight)
    rng = random.Random(ARGS.seed + 1)
    tally = {"trials": 0, "finished_before_kill": 0, "resumed_equal": 0, "repaired": 0, "salvaged": 0, "failed": 0}
    for i in range(n):
        out = os.path.join(base, f"k{i}.h5")
        # a fifth of the kills in the first 60 ms: file creation and the first run's start
        delay = rng.uniform(0.0, 0.06) if i % 5 == 0 else rng.uniform(0.0, span * 1.05)
        p = subprocess.Popen([EXE, "run", cfg, "-o", out, "--quiet"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        time.sleep(delay)
        p.kill()
        p.wait()
        tally["trials"] += 1
        if os.path.exists(out):
            tally["finished_before_kill"] += 1
        r = run("run", cfg, "-o", out, "--resume", "--quiet")
        ok = r.returncode == 0 and os.path.exists(out) and same(ref, content(out), quiet=True)
        if "damaged" in r.stderr:
            tally["repaired"] += 1
        if not ok and r.returncode == 1 and "cut short" in r.stderr and "salvage" in r.stderr:
            # a kill inside a flush that shrank the file's end before HDF5 rewrote its
            # superblock (a run being marked running): --resume refuses, naming salvage, which
            # with a resume of what it saved must end with the straight run's data
            sal = os.path.join(base, f"k{i}.salvaged.h5")
            rs = run("salvage", out + ".partial", sal)
            rr = run("run", cfg, "-o", sal, "--resume", "--quiet")
            ok = rs.returncode == 0 and rr.returncode == 0 and same(ref, content(sal), quiet=True)
            tally["salvaged"] += ok
            if not ok:
                print("  salvage:", rs.stderr.strip()[-200:], rr.stderr.strip()[-200:])
        if ok:
            tally["resumed_equal"] += 1
        else:
            tally["failed"] += 1
            check(False, f"kill trial {i} at {delay * 1e3:.0f} ms: resume exit {r.returncode}: {r.stderr.strip()}")
        for p2 in os.listdir(base):
            if p2.startswith(f"k{i}."):
                os.unlink(os.path.join(base, p2))
    check(tally["failed"] == 0, f"{n} random SIGKILLs of a batch ({span:.2f} s straight): every one resumed (or, cut short, "
          f"salvaged and resumed) to the straight run's data: {tally}")
    counts["kills"] = tally


def listing_crash(d):
    """A file HDF5 crashes listing (tests/data/listing_crash.h5.partial.xz: the OUT.partial a
    SIGKILL left 0.18 s into the map study of test_maps.py, whose /runs index makes HDF5 1.10.8
    free an invalid pointer in H5Literate): info refuses it with a message, salvage copies what
    it can, and --resume rebuilds it from its sound runs and completes the study, each without a
    signal exit."""
    base = os.path.join(d, "listing_crash")
    os.makedirs(base)
    src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "listing_crash.h5.partial.xz")
    out = os.path.join(base, "out.h5")
    with lzma.open(src) as f, open(out + ".partial", "wb") as g:
        g.write(f.read())
    with h5py.File(out + ".partial", "r") as f:
        text = f["config"][()]
    cfg = write(d, "listing_crash/study.cfg", text.decode() if isinstance(text, bytes) else text)
    r = run("info", out + ".partial")
    check(r.returncode == 1 and "damaged" in r.stderr, "info on a file whose listing crashes HDF5: a message, exit 1 "
          f"(exit {r.returncode}): " + r.stderr.strip()[-160:])
    r = run("salvage", out + ".partial", os.path.join(base, "saved.h5"))
    check(r.returncode in (0, 1), f"salvage of it: no signal exit (exit {r.returncode}) " + r.stderr.strip()[-160:])
    r = run("run", cfg, "-o", out, "--resume", "--quiet")
    i = run("info", out)
    check(r.returncode == 0 and "rebuilt" in r.stderr and i.returncode == 0 and os.path.exists(out),
          f"--resume of it: rebuilt from its sound runs, the study completed (exit {r.returncode}, info {i.returncode}): "
          + r.stderr.strip()[-200:])


def edit_kills(d, n):
    """SIGKILL at random moments of a resume with an edited config (the study rebuilt as a new
    OUT.partial from the runs it reuses, then its changed runs computed): OUT stays the earlier
    study's file until the resume has ended, and the next resume ends with the data of the
    edited study run straight."""
    base = os.path.join(d, "edit_kills")
    cfg = write(d, "edit_kills/tiny.cfg", TINY)
    edited = write(d, "edit_kills/edited.cfg", "# edited: b faster, d thinner\n" + TINY.replace(
        '"2 m/s"', '"2.5 m/s"').replace('"4 mm"', '"3 mm"'))
    old = os.path.join(base, "old.h5")
    run("run", cfg, "-o", old, "--quiet")
    before = content(old)
    straight = os.path.join(base, "straight.h5")
    t0 = time.time()
    run("run", edited, "-o", straight, "--quiet")
    span = time.time() - t0
    ref = content(straight)
    rng = random.Random(ARGS.seed + 7)
    tally = {"trials": 0, "finished_before_kill": 0, "resumed_equal": 0, "out_kept": 0, "failed": 0}
    for i in range(n):
        out = os.path.join(base, f"e{i}.h5")
        shutil.copy(old, out)
        delay = rng.uniform(0.0, span * 0.8)
        p = subprocess.Popen([EXE, "run", edited, "-o", out, "--resume", "--quiet"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        time.sleep(delay)
        p.kill()
        p.wait()
        tally["trials"] += 1
        now = content(out) if os.path.exists(out) else None
        if p.returncode == 0:
            tally["finished_before_kill"] += 1
        # the earlier file, or (killed after the rename) the edited study's whole
        kept = now is not None and (same(before, now, quiet=True) or same(ref, now, quiet=True))
        tally["out_kept"] += kept
        r = run("run", edited, "-o", out, "--resume", "--quiet")
        ok = kept and r.returncode == 0 and same(ref, content(out), quiet=True)
        if ok:
            tally["resumed_equal"] += 1
        else:
            tally["failed"] += 1
            check(False, f"edit kill trial {i} at {delay * 1e3:.0f} ms: OUT kept {kept}, resume exit {r.returncode}: "
                  f"{r.stderr.strip()}")
        for p2 in os.listdir(base):
            if p2.startswith(f"e{i}."):
                os.unlink(os.path.join(base, p2))
    check(tally["failed"] == 0, f"{n} random SIGKILLs of a resume with an edited config ({span:.2f} s straight): OUT "
          f"the earlier file until the end, every one resumed to the edited study's data: {tally}")
    counts["edit_kills"] = tally


def interrupt_big(d, name, solver, sig):
    """Runs one run at 1000 modes (samples 1 ms apart), sends sig 3 s in, and checks that it is
    honoured within a second with the run marked interrupted."""
    # 1000 modes: one right-hand side takes about 0.1 s; the samples are 1 ms apart
    modes = 400 if SANITIZED else 1000
    cfg = write(d, f"signals/{name}.cfg", f'defaults = {{ model = {{ modes = {modes}; }};\n'
                f'  solver = {{ end_time = "2 ms"; {solver} }};\n  output = {{ sample_interval = "1 ms"; }}; }};\n')
    out = os.path.join(d, "signals", f"{name}.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    t0 = time.time()
    p.send_signal(sig)
    try:
        so, se = p.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        so, se = p.communicate()
    dt = time.time() - t0
    st = statuses(out + ".partial") if os.path.exists(out + ".partial") else {}
    check(p.returncode == 130 and dt < 1.0 and st.get(name) == "interrupted",
          f"{signal.Signals(sig).name} at {modes} modes ({solver or 'the default integrator'}), samples 1 ms apart: "
          f"honoured in {dt:.2f} s (exit {p.returncode}), the run marked interrupted: {st}")


def signals(d):
    base = os.path.join(d, "signals")
    interrupt_big(d, "big", "", signal.SIGTERM)
    # BDF's first step builds the Jacobian, one right-hand side a column: thousands of them
    interrupt_big(d, "bdf", 'integrator = "cvode"; method = "bdf";', signal.SIGINT)
    cfg = write(d, "signals/study.cfg", STUDY)
    out = os.path.join(base, "full.h5")
    # no `trap '' XFSZ`: the program itself must not die of the signal; 700 KiB hold the first
    # run (with /study's fixed part, a chunk index per column), not the second (each commit
    # first reserves what it may write)
    r = subprocess.run(["bash", "-c", f"ulimit -f 700; exec '{EXE}' run '{cfg}' -o '{out}' --quiet"],
                       capture_output=True, text=True, timeout=600)
    check(r.returncode == 1 and "File too large" in r.stderr,
          f"SIGXFSZ (file-size limit): exit {r.returncode}, the write error reported: {r.stderr.strip()[-200:]}")
    st = statuses(out + ".partial") if os.path.exists(out + ".partial") else {}
    check(st.get("h0_000") == "completed", f"... and the results file is readable, its first run completed: {st}")


def limits(n):
    """n file sizes from 8 KiB to 2 MiB, geometric: the study's file is 1.4 MB, so the limit falls
    on the creation, the scratch file and every one of its commits."""
    lo, hi = 8 << 10, 2 << 20
    return sorted({int(lo * (hi / lo) ** (i / (n - 1))) for i in range(n)})


def disk_trial(base, cfg, i, how, ref, tally):
    """One batch cut short by `how` (a command prefix that sets the limit and runs it, returning
    the directory the files are left in), then --resume without the limit."""
    out = os.path.join(base, f"t{i}.h5")
    r = how(out)
    left = sorted(n for n in os.listdir(base) if n.startswith(f"t{i}."))
    problems = []
    if signalled(r.returncode):
        problems.append(f"signal exit {r.returncode}")
    if r.returncode != 0 and not ("File too large" in r.stderr or "No space left" in r.stderr):
        problems.append("no reason given")
    if r.returncode == 0 and not (os.path.exists(out) and all(v == "completed" for v in statuses(out).values())):
        problems.append("exit 0 without the complete file")
    if any(".scratch" in n or ".new" in n for n in left):
        problems.append(f"left behind: {left}")
    kept = [p for p in (out, out + ".partial") if os.path.exists(p)]
    for p in kept:
        ri = run("info", p)
        if ri.returncode != 0:
            problems.append(f"info {os.path.basename(p)}: {ri.stderr.strip()[-120:]}")
    tally["complete" if r.returncode == 0 else "partial" if kept else "nothing_left"] += 1
    rr = run("run", cfg, "-o", out, "--resume", "--quiet")
    if rr.returncode != 0 or not same(ref, content(out), quiet=True):
        problems.append(f"--resume: exit {rr.returncode}, {rr.stderr.strip()[-120:]}")
    if problems:
        tally["failed"] += 1
        check(False, f"{how.__doc__} {how.limit} bytes: exit {r.returncode} ({r.stderr.strip()[-120:]}): "
              + "; ".join(problems))
    for n in os.listdir(base):
        if n.startswith(f"t{i}."):
            os.unlink(os.path.join(base, n))


def disk(d):
    """A file-size limit over a sweep of sizes, and a full filesystem (a small tmpfs in a mount
    namespace of its own): never a signal, a clear error, what is left readable, and --resume
    completes it to the straight run's data."""
    base = os.path.join(d, "disk")
    cfg = write(d, "disk/study.cfg", STUDY)
    straight = os.path.join(d, "disk", "straight.h5")
    run("run", cfg, "-o", straight, "--quiet")
    ref = content(straight)
    n_fsize, n_full = (8, 4) if SANITIZED else (16, 8)
    t0 = time.time()
    tally = {"trials": 0, "complete": 0, "partial": 0, "nothing_left": 0, "failed": 0}
    for i, limit in enumerate(limits(n_fsize)):
        def fsize(out, limit=limit):
            """file-size limit"""
            # no `trap '' XFSZ`: the program itself must not die of the signal
            return subprocess.run(["bash", "-c", f"ulimit -f {limit // 1024}; exec '{EXE}' run '{cfg}' -o '{out}' "
                                   "--quiet"], capture_output=True, text=True, errors="replace", timeout=600)
        fsize.limit = limit // 1024 * 1024
        tally["trials"] += 1
        disk_trial(base, cfg, i, fsize, ref, tally)
    check(tally["failed"] == 0, f"{n_fsize} file-size limits from 8 KiB to 2 MiB: no signal, what is left readable, "
          f"every one resumed to the straight run's data: {tally}")
    counts["fsize"] = tally

    # a tmpfs of 4 MiB filled up to `limit` bytes free, in a mount namespace of this trial's own;
    # what the batch left is copied out for the checks
    mnt = os.path.join(base, "mnt")
    os.makedirs(mnt)
    ns = ["unshare", "--mount"] if os.geteuid() == 0 else ["unshare", "--mount", "--map-root-user"]
    tally = {"trials": 0, "complete": 0, "partial": 0, "nothing_left": 0, "failed": 0}
    for i, limit in enumerate(limits(n_full)):
        def full(out, limit=limit):
            """full filesystem,"""
            name = os.path.basename(out)
            sh = (f"mount -t tmpfs -o size=4m tmpfs '{mnt}' || exit 97; "
                  f"free=$(( $(stat -f -c '%a * %S' '{mnt}') )); head -c $((free - {limit})) /dev/zero >'{mnt}/fill'; "
                  f"'{EXE}' run '{cfg}' -o '{mnt}/{name}' --quiet; rc=$?; rm '{mnt}/fill'; "
                  f"cp '{mnt}/{name}'* '{base}/' 2>/dev/null; rm -f '{base}/{name}.lock'; exit $rc")
            return subprocess.run(ns + ["bash", "-c", sh], capture_output=True, text=True, errors="replace",
                                  timeout=600)
        full.limit = limit // 4096 * 4096
        if i == 0:
            r = subprocess.run(ns + ["bash", "-c", f"mount -t tmpfs -o size=4m tmpfs '{mnt}'"], capture_output=True,
                               text=True)
            if not check(r.returncode == 0, f"a tmpfs can be mounted in a namespace of its own: {r.stderr.strip()}"):
                break
        tally["trials"] += 1
        disk_trial(base, cfg, i, full, ref, tally)
    check(tally["trials"] == n_full and tally["failed"] == 0, f"a full filesystem with {n_full} amounts of free space "
          f"from 8 KiB to 2 MiB: no signal, what is left readable, every one resumed to the straight run's data: "
          f"{tally}")
    counts["full"] = tally

    # a complete OUT replaced (--force) under a limit that cuts the new batch short: OUT untouched
    r = run("run", cfg, "-o", os.path.join(base, "old.h5"), "--quiet")
    before = digest(os.path.join(base, "old.h5"))
    r = subprocess.run(["bash", "-c", f"ulimit -f 600; exec '{EXE}' run '{cfg}' -o '{base}/old.h5' --force --quiet"],
                       capture_output=True, text=True, errors="replace", timeout=600)
    check(r.returncode == 1 and digest(os.path.join(base, "old.h5")) == before and "File too large" in r.stderr,
          f"--force over a complete OUT under a 600 KiB limit: exit {r.returncode}, OUT unchanged byte for byte: "
          f"{r.stderr.strip()[-120:]}")

    # salvage writes a new file by copying runs (as merge and a repairing --resume do)
    bad = []
    for limit in limits(4 if SANITIZED else 8):
        new = os.path.join(base, "salvaged.h5")
        r = subprocess.run(["bash", "-c", f"ulimit -f {limit // 1024}; exec '{EXE}' salvage '{straight}' '{new}'"],
                           capture_output=True, text=True, errors="replace", timeout=600)
        left = sorted(n for n in os.listdir(base) if n.startswith("salvaged.h5"))
        ok = not signalled(r.returncode) and (r.returncode == 0) == (left == ["salvaged.h5"])
        ok = ok and (r.returncode == 0 and run("info", new).returncode == 0 or not left and "File too large" in r.stderr)
        if not ok:
            bad.append(f"{limit // 1024} KiB: exit {r.returncode}, left {left}: {r.stderr.strip()[-100:]}")
        for n in left:
            os.unlink(os.path.join(base, n))
    check(not bad and same(ref, content(straight), quiet=True),
          f"salvage under file-size limits from 8 KiB to 2 MiB: no signal, a readable copy or none, the source "
          f"unchanged: {bad}")
    print(f"  disk section: {time.time() - t0:.1f} s")


def config(d):
    big = write(d, "config/big.cfg", 'sweeps = ( { name = "s"; vary = "shell.thickness"; from = "3 mm"; '
                'to = "5 mm"; steps = 1000000; } );\n')
    t0 = time.time()
    r = run("check", big, timeout=60)
    dt = time.time() - t0
    check(r.returncode == 1 and dt < 1.0 and "1000000" in r.stderr and "100000" in r.stderr,
          f"check of a 1e6-run sweep: refused in {dt:.2f} s with the numbers: {r.stderr.strip()}")
    two = write(d, "config/two.cfg", 'sweeps = ( { name = "s"; vary = "shell.thickness"; from = "3 mm"; '
                'to = "5 mm"; steps = 60000; }, { name = "t"; vary = "impact.velocity"; from = "1 m/s"; '
                'to = "5 m/s"; steps = 60000; } );\n')
    r = run("check", two, timeout=120)
    check(r.returncode == 1 and "120000" in r.stderr, "two sweeps of 60000 runs: the total is capped: "
          + r.stderr.strip())
    lin = write(d, "config/lin.cfg", 'sweeps = ( { name = "s"; vary = "shell.thickness"; from = "3 mm"; '
                'to = "5 mm"; steps = 20000; } );\n')
    t0 = time.time()
    r = run("check", lin, timeout=300)
    dt = time.time() - t0
    check(r.returncode == 0 and "20000 runs" in r.stdout and dt < (10.0 if SANITIZED else 2.0),
          f"check of a 20000-run sweep answers in {dt:.2f} s")
    slow = write(d, "config/slow.cfg", 'defaults = { impact = { velocity = "0.001 m/s"; }; };\n')
    r = run("check", slow)
    check(r.returncode == 1 and "slow.cfg:1:" in r.stderr and "output.max_samples" in r.stderr and "GB" in r.stderr,
          "a velocity of 0.001 m/s plans too many samples: refused with the number: " + r.stderr.strip())
    raised = write(d, "config/raised.cfg", 'defaults = { impact = { velocity = "0.001 m/s"; };\n'
                   '  output = { max_samples = 300000000; }; };\n')
    r = run("check", raised)
    check(r.returncode == 0, "... accepted with output.max_samples raised " + r.stderr.strip())
    # @include relative to the including file; a directory included
    write(d, "config/sub/a.cfg", '@include "b.cfg"\n')
    write(d, "config/sub/b.cfg", 'model = { modes = 7; };\n')
    nested = write(d, "config/nested.cfg", 'defaults = {\n  @include "sub/a.cfg"\n};\n')
    r = run("check", nested, cwd=d)
    check(r.returncode == 0 and " 7 " in r.stdout, "a nested @include resolves against the including file's folder "
          + r.stderr.strip())
    dot = write(d, "config/dot.cfg", 'defaults = {};\n@include "."\n')
    r = run("check", dot)
    check(r.returncode == 1 and "dot.cfg:2:" in r.stderr and "directory" in r.stderr,
          "@include of a directory: file:line and the reason, exit 1: " + r.stderr.strip())
    empty = write(d, "config/empty.cfg", 'defaults = { output = { file = ""; }; };\n')
    r = run("check", empty)
    check(r.returncode == 1 and "empty.cfg:1:" in r.stderr and "output.file" in r.stderr,
          "output.file = \"\" refused at check: " + r.stderr.strip())
    r = run("run", write(d, "config/ok.cfg", SMALL), "--shard", "0/4294967297")
    check(r.returncode == 2 and "4294967297" in r.stderr, "--shard 0/4294967297 refused: " + r.stderr.strip())


def messages(d):
    base = os.path.join(d, "messages")
    os.makedirs(base)
    text = write(d, "messages/notes.h5", "not an HDF5 file\n")
    r = run("info", text)
    check(r.returncode == 1 and "not an HDF5 file" in r.stderr and "No such file" not in r.stderr,
          "info on a text file: " + r.stderr.strip())
    r = run("info", os.path.join(base, "missing.h5"))
    check(r.returncode == 1 and "No such file" in r.stderr, "info on a missing file: " + r.stderr.strip())
    cfg = write(d, "messages/study.cfg", STUDY)
    out = os.path.join(base, "busy.h5")
    p = subprocess.Popen([EXE, "run", cfg, "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for(p, "[1/6]")
    r = run("info", out + ".partial")
    p.kill()
    p.wait()
    check(r.returncode == 1 and "open for writing by another process" in r.stderr and "HDF5 error" not in r.stderr,
          "info on a .partial a batch is writing: " + r.stderr.strip())
    empty = os.path.join(base, "empty.h5")
    shutil.copy(out + ".partial", empty)
    with h5py.File(empty, "r+") as f:
        for k in list(f["runs"]):
            del f["runs"][k]
    r = run("info", empty)
    check(r.returncode == 0 and "no runs" in r.stdout, "info on a file with no runs says so: " + r.stdout.strip())
    for cmd in ("run", "check", "info", "merge", "salvage", "materials"):
        r = run(cmd, "--help")
        check(r.returncode == 0 and f"Usage: hydroshell {cmd}" in r.stdout and "Commands:" not in r.stdout,
              f"{cmd} --help prints its own usage")
    dup = write(d, "messages/dup.cfg", 'defaults = {\n  shell = { thickness = "2 mm";\n    thickness = "3 mm"; };\n};\n')
    r = run("check", dup)
    check(r.returncode == 1 and "dup.cfg:3:" in r.stderr and "thickness" in r.stderr,
          "a key given twice: its line and name: " + r.stderr.strip())


def main():
    sections = set(ARGS.only.split(",")) if ARGS.only else None

    def want(s):
        return sections is None or s in sections
    with tempfile.TemporaryDirectory() as d:
        ref = None
        if want("concurrent") or want("force"):
            cfg = write(d, "ref/study.cfg", STUDY)
            run("run", cfg, "-o", os.path.join(d, "ref", "straight.h5"), "--quiet")
            ref = content(os.path.join(d, "ref", "straight.h5"))
        tiny_ref = None
        if want("repair"):
            cfg = write(d, "ref/tiny.cfg", TINY)
            run("run", cfg, "-o", os.path.join(d, "ref", "tiny.h5"), "--quiet")
            tiny_ref = content(os.path.join(d, "ref", "tiny.h5"))
        for name, fn in (("concurrent", lambda: concurrent(d, ref)), ("force", lambda: force(d, ref)),
                         ("resume", lambda: resume(d)), ("merge", lambda: merge(d)),
                         ("repair", lambda: repair(d, tiny_ref)), ("mutants", lambda: mutants(d, ARGS.mutants)),
                         ("legacy", lambda: mutants(d, ARGS.legacy, legacy=True)),
                         ("superblock", lambda: superblock(d)),
                         ("skills", lambda: salvage_kills(d, ARGS.salvage_kills)),
                         ("kills", lambda: kills(d, ARGS.kills, d)), ("edit_kills", lambda: edit_kills(d, ARGS.kills)),
                         ("listing_crash", lambda: listing_crash(d)),
                         ("signals", lambda: signals(d)),
                         ("disk", lambda: disk(d)),
                         ("config", lambda: config(d)), ("messages", lambda: messages(d))):
            if want(name):
                try:
                    fn()
                except Exception as e:  # a section that breaks is a failure, the others still run
                    check(False, f"section {name} raised {type(e).__name__}: {e}")
    for k, v in counts.items():
        print(f"counts {k}: {v}")
    print(f"reliability: {results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
