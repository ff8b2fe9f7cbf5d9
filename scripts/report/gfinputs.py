"""Reads granflow outputs (md/aqs run files, analyze and fssa outputs) into
plain records the figure code uses. Values stay in code units here; the
figure and table code converts them (units.py)."""
import json
import math
import os
import tomllib
from dataclasses import dataclass, field

import h5py
import numpy as np

import units


class InputError(Exception):
    """A bad input; the message names the file."""


def _text(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.shape == ():
        return _text(v[()])
    return str(v)


def _string_list(v):
    if isinstance(v, (str, bytes)):
        return [_text(v)]
    return [_text(x) for x in v]


def _attr(g, name, default=math.nan):
    if name not in g.attrs:
        return default
    v = g.attrs[name]
    if isinstance(v, (bytes, str)):
        return _text(v)
    if isinstance(v, np.ndarray) and v.size == 1:
        return v.reshape(-1)[0].item()
    if isinstance(v, np.generic):
        return v.item()
    return v


def _config_of(f, path):
    if "granflow/provenance/config" not in f:
        raise InputError(f"'{path}' has no /granflow/provenance/config (not a granflow run file?)")
    try:
        return tomllib.loads(_text(f["granflow/provenance/config"][()]))
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"'{path}': the stored config is not valid TOML ({e})")


def _get(cfg, dotted, default=None):
    cur = cfg
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return default
        cur = cur[part]
    return cur


def block_mean(x, blocks=10):
    """Mean and its standard error from `blocks` block averages (NaN error below 2 blocks)."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return math.nan, math.nan
    nb = min(blocks, x.size)
    if nb < 2:
        return float(x.mean()), math.nan
    means = np.array([b.mean() for b in np.array_split(x, nb)])
    return float(x.mean()), float(means.std(ddof=1) / math.sqrt(nb))


@dataclass
class Run:
    path: str
    route: str                 # "md" or "aqs"
    dimension: int
    particles: int
    volume_fraction: float
    rate: float                # gammadot t0 (md); nan for aqs
    steady_strain: float
    box_length: float          # code lengths
    mean_diameter: float       # d_m = R_S + R_L from the radii, code lengths
    strain: np.ndarray         # the series (md) or per-step table (aqs)
    shear_stress: np.ndarray   # code units
    pressure: np.ndarray
    potential_energy: np.ndarray
    events: int                # aqs: rows of /granflow/events; md: -1 (detected by fssa)
    finished: bool

    def steady(self):
        return self.strain > self.steady_strain

    def label(self):
        r = f", rate {self.rate:g}" if self.route == "md" else ""
        return f"{self.route} N={self.particles} phi={self.volume_fraction:.3f}{r}"


def _column(f, group, name, path):
    key = f"granflow/{group}/{name}"
    if key not in f:
        return None
    v = np.asarray(f[key][()], dtype=float)
    return v


def _run_mean_diameter(f, path):
    """d_m = smallest + largest radius of a run file's particles."""
    if "particles/all/radius" not in f:
        raise InputError(f"'{path}' has no /particles/all/radius")
    r = np.asarray(f["particles/all/radius"][()], dtype=float).reshape(-1)
    if r.size == 0 or not np.all(np.isfinite(r)) or r.min() <= 0:
        raise InputError(f"'{path}': /particles/all/radius must hold positive finite radii")
    return float(r.min() + r.max())


def _recorded_mean_diameter(group, path, what):
    """The d_m an analyze or fssa output recorded; older outputs lack it."""
    d_m = _attr(group, "mean_diameter")
    if not isinstance(d_m, (int, float)) or not math.isfinite(d_m) or d_m <= 0:
        raise InputError(f"'{path}': {what} records no positive mean_diameter; rerun it with this granflow")
    return float(d_m)


def read_run(path, route):
    with h5py.File(path, "r") as f:
        cfg = _config_of(f, path)
        d = int(_get(cfg, "system.dimension", 0))
        if d not in (2, 3):
            raise InputError(f"'{path}': system.dimension {d} is not 2 or 3")
        table = "series" if route == "md" else "aqs"
        strain = _column(f, table, "strain", path)
        stress = _column(f, table, "shear_stress", path)
        if strain is None or stress is None:
            raise InputError(f"'{path}' has no /granflow/{table}/strain and shear_stress")
        n = min(len(strain), len(stress))
        pressure = _column(f, table, "pressure", path)
        energy = _column(f, table, "potential_energy", path)
        events = -1
        if route == "aqs":
            e = _column(f, "events", "energy_drop", path)
            events = 0 if e is None else int(len(e))
        box = float(_attr(f["granflow"], "box_length"))
        n_particles = int(_get(cfg, "system.particles", 0))
        phi = _get(cfg, "system.volume_fraction", math.nan)
        target = _get(cfg, "shear.strain" if route == "md" else "aqs.strain", math.nan)
        steps = _get(cfg, "md.steps", 0) if route == "md" else 0
        # The last frame is always written at the end of a run; md.steps, when
        # set, replaces shear.strain, so there is no target strain to compare with.
        frames = f["observables/strain/value"][()] if "observables/strain/value" in f else np.array([])
        finished = bool(steps) or not isinstance(target, (int, float)) or \
            (len(frames) > 0 and frames[-1] >= target * (1 - 1e-6))

        def cut(v):
            return np.full(n, math.nan) if v is None else v[:n]
        return Run(path=path, route=route, dimension=d, particles=n_particles, volume_fraction=float(phi),
                   rate=float(_get(cfg, "shear.rate", math.nan)) if route == "md" else math.nan,
                   steady_strain=float(_get(cfg, "output.steady_strain", 1.0)), box_length=box,
                   mean_diameter=_run_mean_diameter(f, path),
                   strain=strain[:n], shear_stress=stress[:n], pressure=cut(pressure),
                   potential_energy=cut(energy), events=events, finished=finished)


@dataclass
class Analysis:
    path: str
    route: str                 # input mode(s) of the analysed runs: "md", "aqs" or "md+aqs"
    dimension: int
    particles: int
    box_length: float
    mean_diameter: float       # d_m of the analysed runs, code lengths
    volume_fraction: float
    rate: float                # md rate of the analysed runs when their files can be read, else NaN
    snapshots: int
    inputs: list
    groups: dict = field(default_factory=dict)   # part -> {name: array} and "attrs"
    options: dict = field(default_factory=dict)

    def label(self):
        r = f", rate {self.rate:g}" if math.isfinite(self.rate) else ""
        return f"{self.route} N={self.particles} phi={self.volume_fraction:.3f}{r}"

    def series(self):
        """What the points of one line against phi share: route, N and (md) rate."""
        r = f", rate {self.rate:g}" if math.isfinite(self.rate) else ""
        return f"{self.route} N={self.particles}{r}"


def _read_group(g):
    out = {"attrs": {k: _attr(g, k) for k in g.attrs}}
    for k, v in g.items():
        if isinstance(v, h5py.Dataset):
            out[k] = v[()]
        else:
            out[k] = _read_group(v)
    return out


FORMAT_MAJOR = 2  # io/format_version.hpp


def _check_format(path, group, what):
    """The file's format_version must have this granflow's major version, as every C++ reader checks."""
    version = _text(group.attrs["format_version"]) if "format_version" in group.attrs else None
    major = version.split(".")[0] if version else None
    if major != str(FORMAT_MAJOR):
        raise InputError(f"'{path}': {what} format version {version or 'missing'}; this report reads format "
                         f"{FORMAT_MAJOR}.x: rerun it with this granflow")


def read_analysis(path):
    with h5py.File(path, "r") as f:
        _check_format(path, f["granflow"] if "granflow" in f else f, "analysis")
        a = f["analysis"]
        d = int(_attr(a, "dimension", 0))
        if d not in (2, 3):
            raise InputError(f"'{path}': /analysis dimension {d} is not 2 or 3")
        prov = f["granflow/provenance"] if "granflow/provenance" in f else None
        modes = _string_list(prov.attrs["input_modes"]) if prov is not None and "input_modes" in prov.attrs else []
        inputs = _string_list(prov.attrs["inputs"]) if prov is not None and "inputs" in prov.attrs else []
        options = {}
        if prov is not None and "options" in prov:
            try:
                options = json.loads(_text(prov["options"][()]))
            except json.JSONDecodeError:
                options = {}
        n = int(_attr(a, "particles", 0))
        box = float(_attr(a, "box_length"))
        d_m = _recorded_mean_diameter(a, path, "/analysis")
        phi, rate = _inputs_config(inputs, path)
        if math.isnan(phi):
            phi = units.volume_fraction(n, box, d, d_m)
        groups = {k: _read_group(v) for k, v in a.items() if isinstance(v, h5py.Group)}
        route = "+".join(sorted(set(modes))) if modes else "unknown"
        return Analysis(path=path, route=route, dimension=d, particles=n, box_length=box, mean_diameter=d_m,
                        volume_fraction=phi, rate=rate,
                        snapshots=int(_attr(a, "snapshots", 0)), inputs=inputs, groups=groups, options=options)


def _inputs_config(inputs, analysis_path):
    """(phi, md rate) from the first analysed run file's config when it can still be read, else NaN."""
    for p in inputs:
        cand = p if os.path.isabs(p) else os.path.join(os.path.dirname(analysis_path), p)
        for c in (p, cand):
            if os.path.isfile(c):
                try:
                    with h5py.File(c, "r") as f:
                        cfg = _config_of(f, c)
                        mode = _text(f["granflow/provenance"].attrs.get("mode", ""))
                        rate = float(_get(cfg, "shear.rate", math.nan)) if mode == "md" else math.nan
                        return float(_get(cfg, "system.volume_fraction", math.nan)), rate
                except (OSError, InputError, KeyError):
                    continue
    return math.nan, math.nan


@dataclass
class Fssa:
    path: str
    dimension: int
    mean_diameter: float       # d_m of its runs, code lengths
    attrs: dict
    routes: dict               # route -> {"attrs": ..., "sizes": [ {attrs, ccdf...} ]}
    volume_fraction: float = math.nan  # of its first readable run file; NaN if unknown


def read_fssa(path):
    with h5py.File(path, "r") as f:
        top = f["fssa"]
        _check_format(path, top, "fssa")
        d = int(_attr(top, "dimension", 0))
        if d not in (2, 3):
            raise InputError(f"'{path}': /fssa dimension {d} is not 2 or 3")
        routes = {}
        for name in _string_list(top.attrs["routes"]) if "routes" in top.attrs else []:
            if name not in top:
                continue
            g = top[name]
            sizes = []
            k = 0
            while f"L_{k}" in g:
                s = g[f"L_{k}"]
                entry = {"attrs": {a: _attr(s, a) for a in s.attrs}}
                for sub in ("ccdf_energy_drop", "ccdf_stress_drop", "collapsed", "collapsed_seed",
                            "density_energy_drop"):
                    if sub in s:
                        entry[sub] = {c: s[sub][c][()] for c in s[sub]}
                        entry[sub]["units"] = {c: _attr(s[sub][c], "unit", "") for c in s[sub]}
                        entry[sub]["attrs"] = {a: _attr(s[sub], a) for a in s[sub].attrs}
                sizes.append(entry)
                k += 1
            scan = {c: g["threshold_scan"][c][()] for c in g["threshold_scan"]} if "threshold_scan" in g else {}
            routes[name] = {"attrs": {a: _attr(g, a) for a in g.attrs}, "sizes": sizes, "scan": scan}
        runs = _string_list(f["fssa/inputs"].attrs["run_files"]) if "fssa/inputs" in f and \
            "run_files" in f["fssa/inputs"].attrs else []
        phi, _ = _inputs_config(runs, path)
        return Fssa(path=path, dimension=d, mean_diameter=_recorded_mean_diameter(top, path, "/fssa"), attrs={a: _attr(top, a) for a in top.attrs}, routes=routes,
                    volume_fraction=phi)


def read_inputs(pairs):
    """pairs: [(kind, path)] with kind md, aqs, analysis or fssa. Returns (runs, analyses, fssas)."""
    runs, analyses, fssas = [], [], []
    for kind, path in pairs:
        try:
            if kind in ("md", "aqs"):
                runs.append(read_run(path, kind))
            elif kind == "analysis":
                analyses.append(read_analysis(path))
            elif kind == "fssa":
                fssas.append(read_fssa(path))
            else:
                raise InputError(f"'{path}': unknown kind '{kind}'")
        except (OSError, KeyError) as e:
            raise InputError(f"cannot read '{path}' as a {kind} file: {e}")
    dims = {}
    for item in runs + analyses + fssas:
        dims.setdefault(item.dimension, []).append(item.path)
    if len(dims) > 1:
        parts = "; ".join(f"{d}D: {', '.join(p[:3])}{' ...' if len(p) > 3 else ''}" for d, p in sorted(dims.items()))
        raise InputError(f"mixed dimensions ({parts}); a report covers one dimension")
    items = runs + analyses + fssas
    if items:
        first = items[0]
        for item in items:
            if abs(item.mean_diameter - first.mean_diameter) > 1e-9 * first.mean_diameter:
                raise InputError(f"mixed particle sizes: '{first.path}' has mean diameter d_m = {first.mean_diameter:g} "
                                 f"but '{item.path}' has {item.mean_diameter:g}; a report's lengths and energies are "
                                 f"in d_m, so give inputs of one size ratio")
        units.set_mean_diameter(first.mean_diameter)
    return runs, analyses, fssas
