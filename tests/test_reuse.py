#!/usr/bin/python3
"""Studies that grow: a run is reused wherever its key (the digest of its resolved inputs) is
unchanged, whatever else in the config changed. An edited comment, a reordered sweep and a
renamed run compute nothing and leave every run bit-identical (datasets and attributes); one
changed value computes exactly the runs it touches; a changed integrator, tolerance or mode
count computes the runs again; a run the edited study no longer has is refused (nothing
changed) unless --force, which drops it; --reuse takes runs from another file and computes a
damaged one again; a map whose max_runs is raised computes only the points beyond the old cap
and ends equal to the map computed in one go with the higher cap.

Usage: test_reuse.py HYDROSHELL"""
import os
import re
import shutil
import sys
import tempfile

import h5py
import numpy as np

from hstest import check, results, write
import hstest

EXE = sys.argv[1]

BASE = """# a small study
defaults = { model = { modes = 6; }; solver = { end_time = "0.5 ms"; };
             output = { snapshot_times = ["0.2 ms"]; }; };
runs = ( { name = "a"; }, { name = "b"; impact = { velocity = "2 m/s"; }; } );
sweeps = ( { name = "V"; vary = "impact.velocity"; values = ["1 m/s", "1.5 m/s", "2.5 m/s", "3 m/s"]; } );
"""

# The rigid circle's map (test_maps.py): cheap runs, a boundary in closed form.
MAP = """
defaults = { model = { structure = "rigid"; }; impact = { velocity = "3.5 m/s"; };
             output = { sample_interval = "0.01 ms"; }; };
maps = ( { name = "tb"; map = ( { key = "solver.end_time"; from = "1 ms"; to = "5 ms"; steps = 5; },
                                { key = "water.depth"; from = "5 mm"; to = "15 mm"; steps = 3; } ); levels = 2;CAP } );
"""

# what a reference to another object holds differs between two files; the file's provenance too
SKIP_ATTRS = {"DIMENSION_LIST", "REFERENCE_LIST"}


def run(*args):
    return hstest.run(EXE, *args)


def dump(path):
    """Every attribute and dataset of each run, by run name, bit for bit."""
    out = {}
    with h5py.File(path, "r") as f:
        for name in f["runs"]:
            items = {}
            g = f["runs"][name]
            for k, v in g.attrs.items():
                items["@" + k] = v

            def visit(sub, obj, items=items):
                for k, v in obj.attrs.items():
                    if k not in SKIP_ATTRS:
                        items[f"{sub}@{k}"] = v
                if isinstance(obj, h5py.Dataset):
                    items[sub] = obj[()]
            g.visititems(visit)
            out[name] = items
    return out


def equal(x, y, computed_apart=False):
    """Bit for bit; computed_apart: two computations of one case, which share all but the
    wall time (and the digest, which covers it)."""
    if x.keys() != y.keys():
        return False
    for k in x:
        if computed_apart and ("wall" in k or k == "@digest"):
            continue
        a, b = np.asarray(x[k]), np.asarray(y[k])
        if a.shape != b.shape or a.dtype != b.dtype:
            return False
        if a.dtype.kind == "f":
            if a.tobytes() != b.tobytes():
                return False
        elif not np.all(a == b):
            return False
    return True


def bits(v):
    a = np.asarray(v)
    return (a.shape, a.dtype.str, a.tobytes() if a.dtype.kind != "O" else [str(x) for x in a.flat])


def counts(r):
    m = re.search(r"(\d+) completed, (\d+) failed, (\d+) interrupted, (\d+) skipped, (\d+) reused", r.stdout)
    return tuple(int(v) for v in m.groups()) if m else None


def computed(r):
    c = counts(r)
    return None if c is None else c[0] + c[1]


def edits(d):
    cfg = write(d, "base.cfg", BASE)
    out = os.path.join(d, "out.h5")
    r = run("run", cfg, "-o", out, "--quiet")
    check(r.returncode == 0 and computed(r) == 6, "the study: 6 runs computed")
    d0 = dump(out)

    r = run("run", write(d, "comment.cfg", BASE.replace("# a small study", "# a small study, commented\n# twice")),
            "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and computed(r) == 0 and "6 runs reused, 0 computed" in r.stdout,
          "an edited comment: 0 runs computed, 6 reused: " + r.stdout.strip().splitlines()[-1])
    d1 = dump(out)
    check(d1.keys() == d0.keys() and all(equal(d0[n], d1[n]) for n in d0),
          "... every run bit-identical to before (datasets and attributes)")
    with h5py.File(out, "r") as f:
        text = f["config"][()]
    check(b"twice" in (text if isinstance(text, bytes) else text.encode()),
          "... and the file holds the edited config")

    rev = BASE.replace('["1 m/s", "1.5 m/s", "2.5 m/s", "3 m/s"]', '["3 m/s", "2.5 m/s", "1.5 m/s", "1 m/s"]')
    r = run("run", write(d, "reorder.cfg", rev), "-o", out, "--resume", "--quiet")
    d2 = dump(out)
    swapped = {"V_000": "V_003", "V_001": "V_002", "V_002": "V_001", "V_003": "V_000", "a": "a", "b": "b"}
    check(r.returncode == 0 and computed(r) == 0 and d2.keys() == d0.keys() and
          all(equal(d2[n], d0[swapped[n]]) for n in d2),
          "a reordered sweep: 0 runs computed, each run the earlier run of its value under its new name, bit for bit")

    ren = rev.replace('name = "b"', 'name = "bee"')
    r = run("run", write(d, "rename.cfg", ren), "-o", out, "--resume", "--quiet")
    d3 = dump(out)
    check(r.returncode == 0 and computed(r) == 0 and "bee" in d3 and "b" not in d3 and equal(d3["bee"], d0["b"]),
          "a renamed run: 0 computed, the run under its new name bit-identical, the old name gone")

    one = ren.replace('name = "bee"; impact = { velocity = "2 m/s"; }', 'name = "bee"; impact = { velocity = "2.2 m/s"; }')
    r = run("run", write(d, "one.cfg", one), "-o", out, "--resume", "--quiet")
    d4 = dump(out)
    check(r.returncode == 0 and computed(r) == 1 and not equal(d4["bee"], d0["b"]) and
          all(equal(d4[n], d3[n]) for n in d3 if n != "bee"),
          "one changed value: exactly the run it touches computed, the others unchanged: "
          + r.stdout.strip().splitlines()[-1])

    for what, text in (("the integrator", one.replace('solver = { end_time = "0.5 ms"; }',
                                                       'solver = { end_time = "0.5 ms"; integrator = "cvode"; }')),
                       ("the tolerance", one.replace("model = { modes = 6; };",
                                                      "model = { modes = 6; }; solver = { rtol = 1e-9; };"
                                                      ).replace('solver = { end_time = "0.5 ms"; };',
                                                                'solver = { end_time = "0.5 ms"; rtol = 1e-9; };')
                        .replace("solver = { rtol = 1e-9; };", "")),
                       ("the mode count", one.replace("modes = 6", "modes = 8"))):
        c = write(d, "changed.cfg", text)
        chk = run("check", c)
        r = run("run", c, "-o", out, "--resume", "--quiet")
        check(chk.returncode == 0 and r.returncode == 0 and computed(r) == 6,
              f"a changed {what}: every run computed again ({computed(r)}): {r.stderr.strip()[:200]}")
        run("run", write(d, "one.cfg", one), "-o", out, "--resume", "--quiet")

    # a run of the study missing from OUT, and a run of OUT missing from the study
    grown = one.replace('runs = ( { name = "a"; },', 'runs = ( { name = "c"; impact = { velocity = "4 m/s"; }; },')
    with open(out, "rb") as f:
        before = f.read()
    r = run("run", write(d, "grown.cfg", grown), "-o", out, "--resume", "--quiet")
    with open(out, "rb") as f:
        after = f.read()
    check(r.returncode == 1 and "no longer has (a)" in r.stderr and after == before and
          not os.path.exists(out + ".partial"),
          "a run of OUT the study no longer has: refused, naming it, OUT unchanged byte for byte: " + r.stderr.strip())
    r = run("run", write(d, "grown.cfg", grown), "-o", out, "--resume", "--force", "--quiet")
    d5 = dump(out)
    with h5py.File(out, "r") as f:
        table = [s.decode() if isinstance(s, bytes) else s for s in f["run_table"][()]]
    check(r.returncode == 0 and computed(r) == 1 and "c" in d5 and "a" not in d5 and
          sorted(d5) == sorted(["c", "bee", "V_000", "V_001", "V_002", "V_003"]) and sorted(table) == sorted(d5) and
          "dropped (--force): a" in r.stderr,
          "... with --force: the new run computed, the dropped one gone, the file holds exactly the study: "
          + r.stderr.strip())
    return out, d5


def reuse(d, src):
    """--reuse: another study meets the points of an earlier one; a damaged run is computed."""
    text = ('defaults = { model = { modes = 6; }; solver = { end_time = "0.5 ms"; };\n'
            '             output = { snapshot_times = ["0.2 ms"]; }; };\n'
            'runs = ( { name = "slow"; impact = { velocity = "1 m/s"; }; },\n'
            '         { name = "fast"; impact = { velocity = "4 m/s"; }; },\n'
            '         { name = "new"; impact = { velocity = "5 m/s"; }; } );\n')
    cfg = write(d, "other.cfg", text)
    out = os.path.join(d, "other.h5")
    r = run("run", cfg, "-o", out, "--reuse", src, "--quiet")
    got = dump(out)
    orig = dump(src)
    check(r.returncode == 0 and computed(r) == 1 and counts(r)[4] == 2 and equal(got["slow"], orig["V_003"]) and
          equal(got["fast"], orig["c"]),
          "--reuse FILE: the two runs FILE holds taken (bit-identical), the new one computed: "
          + r.stdout.strip().splitlines()[-1])
    bad = os.path.join(d, "damaged.h5")
    shutil.copy(src, bad)
    with h5py.File(bad, "r+") as f:
        fs = f["runs/V_003/final_state"]
        v = fs[()]
        v.flat[0] += 1.0
        fs[...] = v
    out2 = os.path.join(d, "other2.h5")
    r = run("run", cfg, "-o", out2, "--reuse", bad, "--quiet")
    got2 = dump(out2)
    check(r.returncode == 0 and computed(r) == 2 and "damaged" in r.stderr and "slow computed again" in r.stderr and
          equal(got2["slow"], orig["V_003"], computed_apart=True),
          "--reuse of a damaged run: verified, found damaged, computed again and said so: " + r.stderr.strip()[:300])
    r = run("run", cfg, "-o", out2, "--reuse", out2, "--force", "--quiet")
    check(r.returncode == 1 and "--resume reuses its runs" in r.stderr, "--reuse of the output itself is refused")


def maps(d):
    one = os.path.join(d, "one_go.h5")
    high = MAP.replace("CAP", " max_runs = 1000;")
    r = run("run", write(d, "map.cfg", high), "-o", one, "--quiet")
    with h5py.File(one, "r") as f:
        lvl = f["maps/tb/points/level"][()]
        total, k1 = len(lvl), int(np.sum(lvl <= 1))
    check(r.returncode == 0 and 0 < k1 < total, f"the map in one go: {total} points, {k1} up to level 1")
    out = os.path.join(d, "grown_map.h5")
    r = run("run", write(d, "capped.cfg", MAP.replace("CAP", f" max_runs = {k1};")), "-o", out, "--quiet")
    with h5py.File(out, "r") as f:
        capped = f["maps/tb"].attrs["status"]
    check(r.returncode == 0 and (capped == "capped" or capped == b"capped"), "the capped map stops at its cap")
    r = run("run", write(d, "raised.cfg", high), "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and computed(r) == total - k1,
          f"max_runs raised: only the {total - k1} points beyond the old cap computed ({computed(r)})")
    with h5py.File(out, "r") as f, h5py.File(one, "r") as g:
        same = True
        for name, obj in g["maps/tb"].items():
            if isinstance(obj, h5py.Group):
                for sub, ds in obj.items():
                    same &= bits(ds[()]) == bits(f["maps/tb"][name][sub][()])
            else:
                same &= bits(obj[()]) == bits(f["maps/tb"][name][()])
        same &= f["maps/tb"].attrs["status"] == g["maps/tb"].attrs["status"]
    check(same, "... and the map equal to the one computed in one go with the higher cap")
    a, b = dump(out), dump(one)
    check(a.keys() == b.keys() and all(equal(a[n], b[n], computed_apart=True) for n in b),
          "... its runs too, bit for bit but for their wall times")


def map_group(path, name):
    """Every dataset and attribute of /maps/<name>, bit for bit."""
    out = {}
    with h5py.File(path, "r") as f:
        g = f["maps"][name]
        for k, v in g.attrs.items():
            out["@" + k] = str(v)

        def visit(sub, obj):
            if isinstance(obj, h5py.Dataset):
                out[sub] = bits(obj[()])
        g.visititems(visit)
    return out


def run_names(path):
    with h5py.File(path, "r") as f:
        return sorted(f["runs"]), [s.decode() if isinstance(s, bytes) else s for s in f["run_table"][()]]


def refined(d):
    """A map given one level more: its runs are named on a finer lattice, so every earlier
    point is found by its key; a threshold given a finer tolerance continues its bisection."""
    two = MAP.replace("CAP", "")
    three = two.replace("levels = 2;", "levels = 3;")
    one = os.path.join(d, "three.h5")
    r = run("run", write(d, "three.cfg", three), "-o", one, "--quiet")
    total = len(run_names(one)[0])
    out = os.path.join(d, "refined.h5")
    r = run("run", write(d, "two.cfg", two), "-o", out, "--quiet")
    had = computed(r)
    r = run("run", write(d, "three.cfg", three), "-o", out, "--resume", "--quiet")
    check(r.returncode == 0 and counts(r)[4] == had and computed(r) == total - had,
          f"levels 2 -> 3: the {had} earlier points taken by key under their new names, only the "
          f"{total - had} new ones computed ({r.stdout.strip().splitlines()[-1]})")
    check(map_group(out, "tb") == map_group(one, "tb") and run_names(out) == run_names(one),
          "... the map equal to the one computed in one go, the file holding its runs only, in its order")
    r = run("run", write(d, "two.cfg", two), "-o", out, "--resume", "--quiet")
    kept = len(run_names(out)[0])
    check(r.returncode == 0 and computed(r) == 0 and kept == total and "does not use kept" in r.stderr,
          "back to 2 levels: nothing computed, the finer points it does not use kept and said so: "
          + r.stderr.strip()[-160:])
    r = run("run", write(d, "two.cfg", two), "-o", out, "--resume", "--force", "--quiet")
    check(r.returncode == 0 and computed(r) == 0 and len(run_names(out)[0]) == had and "dropped (--force)" in r.stderr,
          f"... and with --force dropped: {len(run_names(out)[0])} runs left")

    coarse = ('defaults = { model = { structure = "rigid"; }; impact = { velocity = "3.5 m/s"; };\n'
              '             output = { sample_interval = "0.01 ms"; }; };\n'
              'maps = ( { name = "theta"; threshold = { key = "model.max_contact_angle"; from = 0.3; to = 0.9;\n'
              '           tolerance = 0.0375; }; over = ( { key = "water.depth"; values = ["5 mm", "10 mm"]; } ); } );\n')
    fine = coarse.replace("0.0375", "0.009375")
    one = os.path.join(d, "fine.h5")
    run("run", write(d, "fine.cfg", fine), "-o", one, "--quiet")
    out = os.path.join(d, "tightened.h5")
    r = run("run", write(d, "coarse.cfg", coarse), "-o", out, "--quiet")
    had = computed(r)
    r = run("run", write(d, "fine.cfg", fine), "-o", out, "--resume", "--quiet")
    total = len(run_names(one)[0])
    check(r.returncode == 0 and computed(r) == total - had and map_group(out, "theta") == map_group(one, "theta"),
          f"a threshold's tolerance made finer: only its {total - had} further steps computed, the threshold that of "
          "the one computed in one go")


def main():
    d = tempfile.mkdtemp(prefix="hs_reuse_")
    try:
        src, _ = edits(d)
        reuse(d, src)
        maps(d)
        refined(d)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print(f"{results['passed']} passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
