"""What two hydroshell results files must share to hold the same runs, for the tests that
compare a file with a straight serial run (test_mpi.py, test_reliability.py): the run table,
every run's attributes and datasets, wall times and the run digest (which covers them) aside."""
import h5py
import numpy as np


def runs_content(path):
    out = {}
    with h5py.File(path, "r") as f:
        out["run_table"] = [s.decode() if isinstance(s, bytes) else s for s in f["run_table"][()]]
        for name in f["runs"]:
            g = f["runs"][name]
            for k, v in g.attrs.items():
                # the digest covers the wall times, which two computations do not share
                if k != "digest":
                    out[f"{name}@{k}"] = v

            def visit(sub, obj, name=name):
                if isinstance(obj, h5py.Dataset) and not sub.endswith("wall_time"):
                    out[f"{name}/{sub}"] = obj[()]
            g.visititems(visit)
    return out


def same(a, b, quiet=False):
    """Equal keys and values (NaN equal to NaN); None, a file that could not be read, is never."""
    if a is None or b is None:
        return False
    if a.keys() != b.keys():
        if not quiet:
            print("  keys differ:", sorted(set(a) ^ set(b))[:6])
        return False
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        eq = x.shape == y.shape and (np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.all(x == y))
        if not eq:
            if not quiet:
                print("  differs:", k)
            return False
    return True
