"""The quantities the reference stores, read from granflow's outputs.

Run files: the final state (its SHA-256 and the positions themselves), the MD
series or the AQS per-step table, the AQS event list. analyze and fssa: the
numbers of their summary JSON. Everything is returned as plain JSON values.
"""
import hashlib
import json

import h5py
import numpy as np

# Significant digits of the stored final positions: far below the
# across-kernel tolerance, small enough to keep the files short.
POSITION_DIGITS = 12

SERIES = ["step", "strain", "potential_energy", "kinetic_energy", "pressure", "shear_stress", "coordination"]
# Not the AQS coordination nor iteration counts: a one-ulp change of the start
# flips contacts at zero overlap in a minimum and changes the iterations
# FIRE needs (tests/data/README.md); the final-state hash covers them per build.
AQS_STEPS = ["step", "strain", "potential_energy", "pressure", "shear_stress"]
EVENTS = ["step", "strain", "energy_drop", "stress_drop", "moved_particles", "participation_ratio",
          "radius_of_gyration"]
# Summary keys that are timings, not results.
TIMING_KEYS = ("seconds",)


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def provenance(run_file):
    """The run's code version, pair-kernel path, compiler and resolved config."""
    with h5py.File(run_file, "r") as f:
        p = f["/granflow/provenance"]
        return {
            "code_version": _text(p.attrs.get("code_version", "unknown")),
            "pair_kernel": _text(p.attrs.get("pair_kernel", "unknown")),
            "compiler": _text(p.attrs.get("compiler", "unknown")),
            "config": _text(p["config"][()]),
        }


def _le(array, dtype):
    return np.ascontiguousarray(np.asarray(array), dtype=np.dtype(dtype).newbyteorder("<")).tobytes()


def final_state(run_file):
    """The last frame: SHA-256 of step (int64), positions and velocities (tag
    order; velocities only when the frame has them), box edges, Lees-Edwards
    offset and strain, all little-endian float64; the positions rounded to
    POSITION_DIGITS for the across-kernel check."""
    with h5py.File(run_file, "r") as f:
        P = "/particles/all"
        step = int(f[P + "/position/step"][-1])
        pos = f[P + "/position/value"][-1]
        vel = f[P + "/velocity/value"][-1] if P + "/velocity" in f else None
        edges = f[P + "/box/edges/value"][-1]
        offset = float(f["/observables/lees_edwards_offset/value"][-1])
        strain = float(f["/observables/strain/value"][-1])
    h = hashlib.sha256()
    h.update(_le([step], "i8"))
    h.update(_le(pos, "f8"))
    if vel is not None:
        h.update(_le(vel, "f8"))
    h.update(_le(edges, "f8"))
    h.update(_le([offset, strain], "f8"))
    return {
        "sha256": h.hexdigest(),
        "hashed": "step, position" + (", velocity" if vel is not None else "") + ", box edges, offset, strain",
        "step": step,
        "strain": strain,
        "offset": offset,
        "box_edges": edges.tolist(),
        "positions": [[float(f"{x:.{POSITION_DIGITS}g}") for x in row] for row in pos],
    }


def _columns(run_file, group, names):
    with h5py.File(run_file, "r") as f:
        g = f[group]
        return {n: g[n][()].tolist() for n in names}


def series(run_file):
    """MD: /granflow/series, one value per sample."""
    return _columns(run_file, "/granflow/series", SERIES)


def aqs_steps(run_file):
    """AQS: the per-step table."""
    return _columns(run_file, "/granflow/aqs", AQS_STEPS)


def events(run_file):
    """AQS: the event list."""
    return _columns(run_file, "/granflow/events", EVENTS)


def summary(json_file):
    """A summary JSON without its timings."""
    with open(json_file) as f:
        s = json.load(f)
    return {k: v for k, v in s.items() if not k.startswith(TIMING_KEYS)}


def quantities(kind, work, name):
    """Everything stored for one case, read from its outputs in `work`."""
    base = f"{work}/{name}"
    if kind == "md":
        return {"final_state": final_state(base + ".h5"), "series": series(base + ".h5")}
    if kind == "aqs":
        return {"final_state": final_state(base + ".h5"), "steps": aqs_steps(base + ".h5"),
                "events": events(base + ".h5")}
    if kind in ("analyze", "fssa"):
        return {"summary": summary(base + ".json")}
    return {}
