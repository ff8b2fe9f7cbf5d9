#!/usr/bin/python3
"""Checks of AQS run files for tests/cli/test_aqs.sh.

  layout RUN D           the aqs layout: displacement frames without velocity or time,
                         the per-step and event tables, event energies from the per-step U
  same A B               the per-step table, events and last frame identical bit for bit
  bracket COARSE FINE M  every event of the refined run FINE lies within one step of at most M
                         and its first event inside the step of COARSE's first event
"""
import sys

import h5py
import numpy as np

P = "/particles/all"
failures = []


def need(cond, what):
    if not cond:
        failures.append(what)
    return cond


def layout(path, d):
    d = int(d)
    f = h5py.File(path, "r")
    need(text(f["/granflow/provenance"].attrs["mode"]) == "aqs", "mode is not aqs")
    need(f"{P}/displacement/value" in f, "no displacement frames")
    need(f"{P}/velocity" not in f, "aqs frames hold velocities")
    need(f"{P}/position/time" not in f, "aqs frames have a time")
    disp = f[f"{P}/displacement/value"]
    n = f[f"{P}/species"].shape[0]
    need(disp.shape[1:] == (n, d), f"displacement shape {disp.shape}")
    need(np.all(disp[0] == 0), "the first frame's displacement is not zero")
    aqs = f["/granflow/aqs"]
    for col in ("strain", "potential_energy", "pressure_tensor", "pressure", "shear_stress", "coordination",
                "iterations", "force_evaluations", "residual", "step"):
        need(col in aqs, f"/granflow/aqs lacks {col}")
    need(aqs["pressure_tensor"].shape[1:] == (d, d), "pressure_tensor shape")
    need(np.all(np.diff(aqs["strain"][()]) > 0), "strain not increasing")
    need(np.all(aqs["residual"][()] <= 1e-11), f"residual above the tolerance: {aqs['residual'][()].max()}")
    need(np.all(aqs["force_evaluations"][()] >= 1), "a minimisation without evaluations")
    need(f["/observables/strain/value"][-1] == aqs["strain"][-1], "the last frame is not at the last step")
    if "/granflow/events" not in f:
        need(False, "no events table (the test run should have events)")
        return
    ev = f["/granflow/events"]
    drops = ev["energy_drop"][()]
    need(np.all(drops > 0), "an event without an energy drop")
    strain, u, sigma = aqs["strain"][()], aqs["potential_energy"][()], aqs["shear_stress"][()]
    for k in range(len(drops)):
        after = np.flatnonzero(strain == ev["strain"][k])
        before = np.flatnonzero(strain == ev["strain_before"][k])
        if not need(len(after) == 1, f"event {k}: strain {ev['strain'][k]} not a step of the table"):
            continue
        u0 = u[before[0]] if len(before) else None
        if u0 is not None:
            need(u0 - u[after[0]] == drops[k], f"event {k}: energy_drop {drops[k]} != U before - U after")
            need(sigma[before[0]] - sigma[after[0]] == ev["stress_drop"][k], f"event {k}: stress_drop sign or value")
    need(np.all(ev["participation_ratio"][()] > 0) and np.all(ev["participation_ratio"][()] <= 1), "PR outside (0, 1]")
    need(np.all(ev["moved_particles"][()] >= 0), "negative moved_particles")
    fields = f["/granflow/event_fields/displacement"]
    need(fields.shape == (len(drops), n, d), f"event fields shape {fields.shape}")


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def same(a, b):
    fa, fb = h5py.File(a, "r"), h5py.File(b, "r")
    for group in ("/granflow/aqs", "/granflow/events"):
        for name in fa[group]:
            x, y = fa[f"{group}/{name}"][()], fb[f"{group}/{name}"][()]
            need(x.shape == y.shape and np.array_equal(x, y), f"{group}/{name} differs")
    for name in ("position", "displacement"):
        x, y = fa[f"{P}/{name}/value"][-1], fb[f"{P}/{name}/value"][-1]
        need(np.array_equal(x, y), f"last frame {name} differs (max {np.abs(x - y).max():.3g})")


def release(path):
    """Each event's release U(affine) - U(minimised) exceeds its net drop U(before) - U(minimised) by the
    affine step's work on the state before, sigma_xy V dgamma to first order (the stress of the table row
    at strain_before)."""
    f = h5py.File(path, "r")
    ev, tab = f["/granflow/events"], f["/granflow/aqs"]
    rel, drop = ev["release"][()], ev["energy_drop"][()]
    need(len(rel) == len(drop) > 0, "no events to check the release of")
    need(np.all(rel >= 0), f"a negative release: {rel.min()}")
    d = int(f["/particles/all/box"].attrs["dimension"])
    volume = float(f["/granflow"].attrs["box_length"]) ** d
    row_of = {round(x, 12): i for i, x in enumerate(tab["strain"][()])}
    pairs = []
    for k in range(len(rel)):
        i = row_of.get(round(float(ev["strain_before"][k]), 12))
        if i is not None:
            pairs.append((k, tab["shear_stress"][i] * volume * (ev["strain"][k] - ev["strain_before"][k])))
    # The second-order (elastic modulus) term matters where sigma crosses zero: a margin of the scale.
    margin = 0.02 * max((abs(w) for _, w in pairs), default=0)
    for k, work in pairs:
        need(abs(rel[k] - drop[k] - work) <= 0.1 * abs(work) + margin,
             f"event {k}: release - drop = {rel[k] - drop[k]:.4g}, the affine work {work:.4g}")
    checked = len(pairs)
    need(checked >= len(rel) // 2, f"only {checked} of {len(rel)} events have their state before in the table")


def regrowth(path, step, min_step):
    """With refinement the sub-step doubles after each accepted one: a full step holding e events takes at
    most 1 + 2 e log2(step / min_step) accepted sub-steps (at a fixed small step after an event, the rest
    of the step took up to step / min_step)."""
    f = h5py.File(path, "r")
    rows = np.bincount(f["/granflow/aqs/step"][()])
    events = np.bincount(f["/granflow/events/step"][()], minlength=len(rows))
    bound = 1 + 2 * events[:len(rows)] * np.ceil(np.log2(float(step) / float(min_step)))
    worst = int(np.argmax(rows - bound))
    need(np.all(rows <= bound), f"step {worst}: {rows[worst]} sub-steps for {events[worst]} event(s), "
                                f"more than {bound[worst]:.0f}")


def bracket(coarse, fine, min_step):
    c, f = h5py.File(coarse, "r"), h5py.File(fine, "r")
    fe = f["/granflow/events"]
    width = fe["strain"][()] - fe["strain_before"][()]
    need(np.all(width <= float(min_step) * (1 + 1e-9)), f"a refined event spans {width.max():.3g} > {min_step}")
    ce = c["/granflow/events"]
    lo, hi = ce["strain_before"][0], ce["strain"][0]
    first = fe["strain"][0]
    need(lo < first <= hi, f"first refined event at {first} outside the coarse step ({lo}, {hi}]")


def matched(fixed, adaptive, unit, rel):
    """The adaptive step finds the events of the fixed refined run: the same count, each at the same strain
    bracket (both bisect on the grid of the finest sub-step `unit`: equal up to rounding, 1e-3 unit), and
    equal energy and stress drops and moved particles, within `rel` of the drop (the minimisers' tolerance:
    two paths to the same minima; a stress drop within rel of max |sigma|, as small stress drops carry the
    stresses' own error)."""
    fa, fb = h5py.File(fixed, "r"), h5py.File(adaptive, "r")
    ea, eb = fa["/granflow/events"], fb["/granflow/events"]
    na, nb = len(ea["strain"]), len(eb["strain"])
    need(na == nb and na > 0, f"{na} events at the fixed step, {nb} adaptive")
    unit, rel = float(unit), float(rel)
    # A stress difference carries the minimiser's error of the stress itself: rel of the run's largest |sigma|.
    sigma_scale = float(np.abs(fa["/granflow/aqs/shear_stress"][()]).max())
    worst = {"strain": 0.0, "energy_drop": 0.0, "stress_drop": 0.0}
    for k in range(min(na, nb)):
        for col in ("strain", "strain_before"):
            d = abs(ea[col][k] - eb[col][k])
            worst["strain"] = max(worst["strain"], d / unit)
            need(d <= 1e-3 * unit, f"event {k}: {col} {ea[col][k]:.10g} (fixed) vs {eb[col][k]:.10g} (adaptive)")
        for col in ("energy_drop", "stress_drop"):
            a, b = float(ea[col][k]), float(eb[col][k])
            scale = abs(a) if col == "energy_drop" else max(abs(a), sigma_scale)
            worst[col] = max(worst[col], abs(a - b) / scale)
            need(abs(a - b) <= rel * scale, f"event {k}: {col} {a:.12g} (fixed) vs {b:.12g} (adaptive)")
        need(ea["moved_particles"][k] == eb["moved_particles"][k], f"event {k}: moved_particles differ")
    print(f"matched {min(na, nb)} events; worst |strain difference| / unit {worst['strain']:.2g}, relative "
          f"energy_drop difference {worst['energy_drop']:.2g}, stress_drop {worst['stress_drop']:.2g}")


if __name__ == "__main__":
    {"layout": layout, "same": same, "bracket": bracket, "release": release,
     "regrowth": regrowth, "matched": matched}[sys.argv[1]](*sys.argv[2:])
    for f in failures:
        print("FAIL(check_aqs):", f)
    sys.exit(1 if failures else 0)
