#!/usr/bin/env bash
# scripts/same_results.sh REV [STUDY.cfg ...]: proves that the current tree computes the results
# git revision REV computes. It builds REV in a temporary git worktree (release) and this
# checkout's build/ (release, warnings as errors), runs each study with both binaries (from the
# repository root, the same config path, so that /config compares equal; a map study's maps
# included), and compares the two results files object by object: every group and dataset
# (/runs/*, /maps/*, /run_table, /config), every attribute, types, shapes, storage (chunks,
# filters) and values, floats bit for bit (any NaN equal to any NaN), references by the name of
# what they point to. Ignored, as provenance only:
#   - datasets and attributes named *wall_time* or *wall_second* (how long a run took);
#   - the root attributes created, git_commit, version, hdf5_version, sundials_version (when and
#     with what the file was made);
#   - each run's digest attribute, which covers its wall_time (docs/output.md), so that two
#     computations never share it; everything else it covers is compared one by one.
# Prints one line per study, "SAME study.cfg: N runs, M datasets" or "DIFFERS study.cfg: ...",
# then "N same, N differ"; exit 1 if any differs, 2 on a usage or build error.
#
# Default studies: config/paper/*.cfg except steel_capture_map.cfg (about 7000 runs, 20+ minutes
# on 2 cores: name it to include it), config/default.cfg, config/examples/*.cfg and
# benchmarks/sweep200.cfg. A study is a path relative to the repository root (or absolute).
# Environment: SAME_JOBS (default 2) caps the builds' parallel jobs; SAME_KEEP=1 keeps the
# temporary directory with both results of every study (its path is printed).
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0" >&2
  exit 2
}
[ $# -ge 1 ] || usage
case $1 in -h | --help) usage ;; esac
rev=$1
shift
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
commit=$(git rev-parse --verify --quiet "$rev^{commit}") || {
  echo "same_results: $rev is not a revision of this repository" >&2
  exit 2
}

studies=("$@")
if [ ${#studies[@]} -eq 0 ]; then
  for f in config/paper/*.cfg; do
    # about 7000 runs, 20+ minutes on 2 cores: only when named
    [ "$f" = config/paper/steel_capture_map.cfg ] || studies+=("$f")
  done
  studies+=(config/default.cfg config/examples/*.cfg benchmarks/sweep200.cfg)
fi
for s in "${studies[@]}"; do
  [ -f "$s" ] || {
    echo "same_results: no study $s (paths are relative to $root)" >&2
    exit 2
  }
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/same_results.XXXXXX")
worktree=$tmp/rev
child=
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$child" ]; then
    kill -TERM "$child" 2>/dev/null || true
    wait "$child" 2>/dev/null || true
  fi
  if [ -d "$worktree" ] && ! git -C "$root" worktree remove --force "$worktree" >/dev/null 2>&1; then
    # half made (an interrupted add): its directory goes, then git forgets it
    rm -rf "$worktree"
    git -C "$root" worktree prune >/dev/null 2>&1 || true
  fi
  if [ "${SAME_KEEP:-0}" = 1 ]; then
    echo "same_results: kept $tmp" >&2
  else
    rm -rf "$tmp"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Each long command runs in the background and is waited for, so that a signal reaches the
# trap at once (bash defers traps until a foreground command ends) and the trap can stop it.
waitfor() {
  "$@" &
  child=$!
  local rc=0
  wait "$child" || rc=$?
  child=
  return "$rc"
}

# scripts/build.sh runs ninja with its default parallelism (cores + 2); on a shared machine the
# builds take SAME_JOBS jobs, through a ninja first on PATH.
mkdir -p "$tmp/bin"
printf '#!/bin/sh\nexec %s -j %s "$@"\n' "$(command -v ninja)" "${SAME_JOBS:-2}" >"$tmp/bin/ninja"
chmod +x "$tmp/bin/ninja"
export PATH=$tmp/bin:$PATH

echo "same_results: building $rev (${commit:0:12}) in a temporary worktree" >&2
git worktree add --detach "$worktree" "$commit" >/dev/null 2>&1 || {
  echo "same_results: git worktree add $rev failed" >&2
  exit 2
}
waitfor bash "$worktree/scripts/build.sh" build --buildtype=release ||
  { echo "same_results: the build of $rev failed" >&2; exit 2; }
echo "same_results: building the current tree in build/" >&2
waitfor bash scripts/build.sh build --buildtype=release -Dwerror=true ||
  { echo "same_results: the build of the current tree failed" >&2; exit 2; }
old=$worktree/build/hydroshell
new=$root/build/hydroshell

cat >"$tmp/compare.py" <<'PY'
"""Compares two hydroshell results files object by object; prints "N runs, M datasets" when
they hold the same results (provenance aside, as scripts/same_results.sh says), else the first
differences, and exits 1."""
import fnmatch
import sys

import h5py
import numpy as np

# how long something took: never shared by two computations
WALL = ("*wall_time*", "*wall_second*")
# when and with what the file was made
ROOT_PROVENANCE = {"created", "git_commit", "version", "hdf5_version", "sundials_version"}


def is_wall(name):
    return any(fnmatch.fnmatch(name, p) for p in WALL)


def ignored_attr(path, name):
    if is_wall(name):
        return True
    if path == "/" and name in ROOT_PROVENANCE:
        return True
    # a run's digest covers its wall_time; all else it covers is compared item by item
    parts = path.strip("/").split("/")
    return name == "digest" and len(parts) == 2 and parts[0] == "runs"


def ref_name(r, f):
    if not r:
        return None
    try:
        # HDF5's name of a referenced object is a search of the file (25 ms each, most of the
        # time of a comparison): the walk's table of object addresses is the same answer
        return PATHS[f.id][h5py.h5o.get_info(f[r].id).addr]
    except Exception as e:  # a dangling reference is a finding, not a crash
        return f"<unresolvable reference: {e}>"


def short(v):
    s = repr(v)
    return s if len(s) <= 80 else s[:77] + "..."


def diff(x, y, fx, fy):
    """None when x (of file fx) and y (of fy) are equal, else what differs."""
    if isinstance(x, h5py.h5r.Reference) or isinstance(y, h5py.h5r.Reference):
        if not (isinstance(x, h5py.h5r.Reference) and isinstance(y, h5py.h5r.Reference)):
            return f"{short(x)} != {short(y)}"
        nx, ny = ref_name(x, fx), ref_name(y, fy)
        return None if nx == ny else f"reference to {nx} != to {ny}"
    if isinstance(x, (bytes, str)) or isinstance(y, (bytes, str)):
        return None if type(x) is type(y) and x == y else f"{short(x)} != {short(y)}"
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape:
        return f"shape {x.shape} != {y.shape}"
    if x.dtype.names or y.dtype.names:
        if x.dtype.names != y.dtype.names:
            return f"fields {x.dtype.names} != {y.dtype.names}"
        for n in x.dtype.names:
            d = diff(x[n], y[n], fx, fy)
            if d:
                return f"field {n}: {d}"
        return None
    if (x.dtype.kind, x.dtype.itemsize) != (y.dtype.kind, y.dtype.itemsize):
        return f"dtype {x.dtype} != {y.dtype}"
    if x.dtype.kind == "O":
        for i, (a, b) in enumerate(zip(x.flat, y.flat)):
            d = diff(a, b, fx, fy)
            if d:
                return f"at {np.unravel_index(i, x.shape)}: {d}"
        return None
    if x.dtype.kind == "f":
        bits = np.dtype(f"u{x.dtype.itemsize}")
        ne = np.ascontiguousarray(x).view(bits) != np.ascontiguousarray(y).view(bits)
        ne &= ~(np.isnan(x) & np.isnan(y))
    else:
        ne = x != y
    ne = np.asarray(ne)
    if not ne.any():
        return None
    i = np.unravel_index(int(np.flatnonzero(ne)[0]), x.shape)
    where = f", first at {i}" if x.ndim else ""
    return f"{int(ne.sum())} of {x.size} values differ{where}: {x[i]!r} != {y[i]!r}"


PATHS = {}


def objects(f):
    out = {"/": f}
    f.visititems(lambda name, obj: out.__setitem__("/" + name, obj))
    # the first path in name order, as HDF5 would name an object with several
    paths = PATHS.setdefault(f.id, {})
    for path in sorted(out, reverse=True):
        paths[h5py.h5o.get_info(out[path].id).addr] = path
    return out


def storage(d):
    return {"chunks": d.chunks, "maxshape": d.maxshape, "compression": d.compression,
            "compression_opts": d.compression_opts, "shuffle": d.shuffle,
            "fletcher32": d.fletcher32, "scaleoffset": d.scaleoffset}


def compare(pa, pb):
    found = []
    datasets = 0
    with h5py.File(pa, "r") as fa, h5py.File(pb, "r") as fb:
        oa, ob = objects(fa), objects(fb)
        for path in sorted(set(oa) | set(ob)):
            leaf = path.rsplit("/", 1)[-1]
            a, b = oa.get(path), ob.get(path)
            if a is None or b is None:
                if not (isinstance(a or b, h5py.Dataset) and is_wall(leaf)):
                    found.append(f"{path}: only in {'the current tree' if a is None else 'REV'}'s file")
                continue
            if type(a) is not type(b):
                found.append(f"{path}: {type(a).__name__} != {type(b).__name__}")
                continue
            if isinstance(a, h5py.Dataset):
                if is_wall(leaf):
                    continue
                datasets += 1
                if a.id.get_type() != b.id.get_type():
                    found.append(f"{path}: type {a.dtype} != {b.dtype}")
                elif a.shape != b.shape:
                    found.append(f"{path}: shape {a.shape} != {b.shape}")
                elif storage(a) != storage(b):
                    found.append(f"{path}: storage {storage(a)} != {storage(b)}")
                else:
                    d = diff(a[()], b[()], fa, fb)
                    if d:
                        found.append(f"{path}: {d}")
            names = sorted(n for n in set(a.attrs) | set(b.attrs) if not ignored_attr(path, n))
            for n in names:
                if n not in a.attrs or n not in b.attrs:
                    found.append(f"{path}@{n}: only in {'REV' if n in a.attrs else 'the current tree'}'s file")
                elif a.attrs.get_id(n).get_type() != b.attrs.get_id(n).get_type():
                    found.append(f"{path}@{n}: type differs")
                else:
                    d = diff(a.attrs[n], b.attrs[n], fa, fb)
                    if d:
                        found.append(f"{path}@{n}: {d}")
        runs = len(fb["runs"]) if "runs" in fb else 0
    if found:
        more = f" ({len(found)} in all)" if len(found) > 3 else ""
        print("first differences: " + "; ".join(found[:3]) + more)
        return 1
    print(f"{runs} runs, {datasets} datasets")
    return 0


sys.exit(compare(sys.argv[1], sys.argv[2]))
PY

# runstudy BINARY STUDY OUTDIR: rc and stderr in OUTDIR, the results in OUTDIR/out.h5
runstudy() {
  mkdir -p "$3"
  local t0 rc=0
  t0=$(date +%s.%N)
  waitfor "$1" run "$2" -o "$3/out.h5" --quiet >"$3/stdout" 2>"$3/stderr" || rc=$?
  echo "$rc" >"$3/rc"
  awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }' >"$3/seconds"
}

same=0
differ=0
i=0
for s in "${studies[@]}"; do
  i=$((i + 1))
  d=$tmp/$i
  runstudy "$old" "$s" "$d/rev"
  runstudy "$new" "$s" "$d/cur"
  ra=$(cat "$d/rev/rc")
  rb=$(cat "$d/cur/rc")
  times="(${rev} $(cat "$d/rev/seconds") s, current $(cat "$d/cur/seconds") s)"
  # 0: every run completed; 3: some run failed, which the file records (and is compared)
  if [ "$ra" != "$rb" ]; then
    line="exit $ra with $rev, $rb with the current tree"
  elif [ "$ra" != 0 ] && [ "$ra" != 3 ]; then
    line="both exit $ra, nothing to compare: $(tail -n 1 "$d/cur/stderr")"
  elif line=$(/usr/bin/python3 "$tmp/compare.py" "$d/rev/out.h5" "$d/cur/out.h5" 2>&1); then
    echo "SAME $s: $line $times"
    same=$((same + 1))
    continue
  fi
  echo "DIFFERS $s: $line $times"
  differ=$((differ + 1))
done
echo "$same same, $differ differ"
[ "$differ" -eq 0 ]
