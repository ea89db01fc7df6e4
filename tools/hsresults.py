"""Reading hydroshell results files from Python (h5py, Debian's /usr/bin/python3): what
tools/plot and tools/validation_report both read, written once. Values are in SI, as the file
holds them (docs/output.md); strings come back as str, whether h5py gives bytes or str."""


def text(v):
    """A string attribute or dataset element as str (h5py returns bytes for some)."""
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if hasattr(v, "item") and not isinstance(v, str):
        v = v.item()
        if isinstance(v, bytes):
            return v.decode("utf-8", "replace")
    return str(v)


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
        self.coords = {k: p[k][()] for k in self.axes + self.over}
        self.regime = [text(v) for v in p["regime"][()]]
        self.run = [text(v) for v in p["run"][()]]
        self.ovalisation = p["ovalisation"][()]
        self.level = p["level"][()] if "level" in p else None
        self.thresholds = {k: g["thresholds"][k][()] for k in g["thresholds"]} if "thresholds" in g else None
        self.tolerance = float(g["tolerance"][()]) if "tolerance" in g else None
        self.cells = {k: g["cells"][k][()] for k in g["cells"]} if "cells" in g else None
        self.levels_done = int(g["levels_done"][()]) if "levels_done" in g else None
        self.finest = int(g["finest_level"][()]) if "finest_level" in g else None
        self.next_level_runs = int(g["next_level_runs"][()]) if "next_level_runs" in g else 0
