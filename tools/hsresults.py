"""Reading hydroshell results files from Python (Debian's /usr/bin/python3): what tools/plot and
tools/validation_report both read, written once, and the file as xarray objects (docs/output.md,
"From Python"):

    import sys; sys.path.insert(0, "tools")      # or PYTHONPATH=tools
    import hsresults
    study = hsresults.open_study("out.h5")        # xarray.Dataset along `run`
    df = study.to_dataframe()                     # pandas, one row per run (and probe angle)

Values are in SI, as the file holds them; strings come back as str, whether h5py gives bytes or
str. The h5py readers need h5py and numpy only; the open_* functions import xarray when called."""
import os

# a file a batch is writing (OUT.partial) is read without HDF5's lock, as tools/plot does
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

ENGINE = "h5netcdf"


def _open(path, group, engine):
    import xarray as xr
    # times stay seconds (float), whatever xarray would make of their units
    return xr.open_dataset(path, group=group, engine=engine or ENGINE, decode_timedelta=False)


def open_study(path, engine=None):
    """The study table, /study: one row per run along `run` (the names), per-probe outcomes
    along `probe_angle` (degree) too. KeyError for a file written before the table (`hydroshell
    merge OLD.h5 -o NEW.h5` writes a file that has it)."""
    import h5py
    with h5py.File(path, "r") as f:
        if "study" not in f:
            raise KeyError(f"{path}: no /study table (a file written before it: hydroshell merge it into a new file)")
    return _open(path, "study", engine)


def open_series(path, run, engine=None):
    """A run's time series, runs/<run>/series, along `time` (s), `probe_angle`, `mode_a`,
    `mode_b`."""
    return _open(path, f"runs/{run}/series", engine)


def open_map(path, name, engine=None):
    """A map's or threshold's points, maps/<name>/points, along `point`, its axes' variables as
    coordinates (each with `config_key`, `long_name` and `units`), the group's attributes (kind,
    method, status, regimes) as the dataset's attributes."""
    import h5py
    ds = _open(path, f"maps/{name}/points", engine)
    with h5py.File(path, "r") as f:
        g = f["maps"][name]
        keys = [text(k) for k in g["axes"][()]] + [text(k) for k in g["over"][()]]
        attrs = {k: text(v) for k, v in g.attrs.items()}
    ds = ds.set_coords([var(k) for k in keys if var(k) in ds])
    ds.attrs.update(attrs)
    return ds


def open_thresholds(path, name, engine=None):
    """A threshold's lines, maps/<name>/thresholds, along `line`: the bracket `lower`, `upper`
    and its runs, regimes and status per over point."""
    return _open(path, f"maps/{name}/thresholds", engine)


def text(v):
    """A string attribute or dataset element as str (h5py returns bytes for some)."""
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if hasattr(v, "item") and not isinstance(v, str):
        v = v.item()
        if isinstance(v, bytes):
            return v.decode("utf-8", "replace")
    return str(v)


def var(key):
    """The name of a config key's variable in a results file (`shell.thickness` ->
    `shell_thickness`: netCDF readers take it as an attribute name)."""
    return key.replace(".", "_")


def key_data(g, key):
    """The dataset of config key `key` in group g: under its variable name, or under the key
    itself in a file written before variable names lost their dots."""
    return g[var(key)] if var(key) in g else g[key]


def events(run):
    """A run's events as a list of dicts {kind, time, x, theta} (SI, rad): from the group
    `events/` (one dataset per field), or from the compound table of older files."""
    e = run["events"]
    if hasattr(e, "keys"):
        n = len(e["time"])
        return [{"kind": text(e["kind"][i]), "time": float(e["time"][i]), "x": float(e["x"][i]),
                 "theta": float(e["theta"][i])} for i in range(n)]
    return [{"kind": text(r["kind"]), "time": float(r["time"]), "x": float(r["x"]),
             "theta": float(r["theta"])} for r in e[()]]


class MapGroup:
    """One /maps/<name>/ group, read once (docs/output.md, "maps/"): its kind, method, status and
    regimes; its axes and over axes with their units; the runs it used and what a uniform grid
    of its resolution would have; per point its coordinates (`coords`, by key), regime, run,
    ovalisation and level; a threshold's `thresholds` (by dataset name) and `tolerance`; a map's
    boundary `cells` (by key), `levels_done`, `finest` and `next_level_runs`. What the group
    does not hold is None. A group that cannot be read raises (KeyError, OSError, ...)."""

    def __init__(self, name, g):
        self.name = name
        self.kind = text(g.attrs.get("kind", ""))
        self.method = text(g.attrs.get("method", ""))
        self.status = text(g.attrs.get("status", ""))
        self.regimes = text(g.attrs.get("regimes", ""))
        self.axes = [text(k) for k in g["axes"][()]]
        self.axis_units = [text(k) for k in g["axis_units"][()]]
        self.over = [text(k) for k in g["over"][()]]
        self.over_units = [text(k) for k in g["over_units"][()]]
        self.runs = int(g["runs"][()])
        self.uniform = float(g["uniform_runs"][()])
        p = g["points"]
        self.coords = {k: key_data(p, k)[()] for k in self.axes + self.over}
        self.regime = [text(v) for v in p["regime"][()]]
        self.run = [text(v) for v in p["run"][()]]
        self.ovalisation = p["ovalisation"][()]
        # each point's validity hints (space-separated names; None in a file from before them)
        self.hints = [text(v) for v in p["hints"][()]] if "hints" in p else None
        self.level = p["level"][()] if "level" in p else None
        self.thresholds = None
        if "thresholds" in g:
            t = g["thresholds"]
            self.thresholds = {k: t[k][()] for k in t}
            # the over keys by their config key too
            self.thresholds.update({k: key_data(t, k)[()] for k in self.over})
        self.tolerance = float(g["tolerance"][()]) if "tolerance" in g else None
        self.cells = {k: key_data(g["cells"], k)[()] for k in self.axes + self.over} if "cells" in g else None
        self.levels_done = int(g["levels_done"][()]) if "levels_done" in g else None
        self.finest = int(g["finest_level"][()]) if "finest_level" in g else None
        self.next_level_runs = int(g["next_level_runs"][()]) if "next_level_runs" in g else 0
