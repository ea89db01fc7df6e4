#!/usr/bin/python3
"""The mode tail against the peak strains' convergence (docs/model.md, "Validity hints").

    scripts/mode_tail.py RESULTS.h5

Runs are grouped by their name's prefix (`<case>_<index>`, as a sweep over model.modes names
them); within a group the run of the most modes is the reference. Per run: N, the regime, the
tail (peaks/mode_tail), and the largest relative departure of the peak inner strain (the signed
value of larger magnitude of peaks/strain_inner_max and _min) over the probes from the
reference's, relative to the reference's largest."""
import sys

import h5py
import numpy as np


def peak(run):
    hi, lo = run["peaks/strain_inner_max"][()], run["peaks/strain_inner_min"][()]
    return np.where(np.abs(hi) >= np.abs(lo), hi, lo)


def main(path):
    with h5py.File(path, "r") as f:
        groups = {}
        for name in f["runs"]:
            groups.setdefault(name.rsplit("_", 1)[0], []).append(f["runs"][name])
        print("| case | N | regime | tail | departure |")
        print("|---|---|---|---|---|")
        for case, runs in groups.items():
            runs.sort(key=lambda r: int(r["parameters/modes"][()]))
            ref = peak(runs[-1])
            for r in runs[:-1]:
                dev = np.max(np.abs(peak(r) - ref)) / np.max(np.abs(ref))
                print(f"| {case} | {int(r['parameters/modes'][()])} | {r.attrs['regime']} | "
                      f"{r['peaks/mode_tail'][()]:.3f} | {dev:.3f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
