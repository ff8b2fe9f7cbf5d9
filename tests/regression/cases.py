"""The fixed runs of the regression reference set, and running them.

Every case is one granflow command with fixed seeds and small sizes (each a
second or less alone). Outputs are written with relative names into one work
directory, so the command recorded with the reference is exactly the one that
made it. Later cases read the outputs of earlier ones (analyze reads md_3d,
fssa reads the fssa_* runs and the analyze output).
"""
import os
import shlex
import subprocess
import time

# A fast, short sheared run of a relaxed random start: rate 1e-2 reaches
# strain ~2.8 in 1000 steps; a loose relaxation keeps the start cheap. 1000
# steps, because the flow is chaotic: a one-ulp change of the start grows
# about 1000-fold per 500 steps (tests/data/README.md), and the reference
# must stay comparable within a tolerance across kernel paths and compilers.
def _md(name, seed, *extra):
    return ["md", "--set", "packing.relax_kinetic_energy=1e-4", "--set", "shear.rate=1e-2",
            "--set", f"system.seed={seed}", *extra, "--threads", "1", "--quiet", "-o", name + ".h5"]


# The twelve runs fssa groups into two sizes: a series of every step for
# MD energy-drop detection (about 7 events per run past strain 1), no frames
# but the last.
FSSA_SIZES_SEEDS = [(n, s) for n in (256, 512) for s in range(1, 7)]
FSSA_RUNS = [f"fssa_md_n{n}_s{s}" for n, s in FSSA_SIZES_SEEDS]


# name -> (kind, arguments after the binary). Kinds: md, aqs (run files with
# a final state), analyze, fssa (summary JSON), input (an fssa input only).
CASES = {
    "md_3d": ("md", _md("md_3d", 1, "--set", "system.particles=256", "--set", "md.steps=1000",
                        "--set", "output.sample_every=10", "--set", "output.snapshot_every=0.25")),
    "md_2d": ("md", _md("md_2d", 1, "--set", "system.dimension=2", "--set", "system.volume_fraction=0.84",
                        "--set", "system.particles=256", "--set", "md.steps=1000",
                        "--set", "output.sample_every=10")),
    # Seed 3: its four events survive a one-ulp change of the start; FIRE's
    # inertial path through a system-spanning event need not (seed 7's at
    # step 116 lands in another minimum: tests/data/README.md).
    "aqs_3d": ("aqs", ["aqs", "--set", "system.particles=128", "--set", "system.seed=3",
                       "--set", "aqs.strain=0.03", "--set", "aqs.strain_step=2e-4", "--set", "aqs.snapshot_every=50",
                       "--threads", "1", "--quiet", "-o", "aqs_3d.h5"]),
    # L ~ 7 here: the default E(k) fit range holds fewer than 3 shells, so widen it.
    "analyze_md_3d": ("analyze", ["analyze", "md_3d.h5", "--fit-k-max", "5.3", "--threads", "1",
                                  "-o", "analyze_md_3d.h5", "--summary-json", "analyze_md_3d.json"]),
    **{f"fssa_md_n{n}_s{s}": ("input", _md(f"fssa_md_n{n}_s{s}", s, "--set", f"system.particles={n}",
                                           "--set", "md.steps=1000", "--set", "output.sample_every=1"))
       for n, s in FSSA_SIZES_SEEDS},
    "fssa_md": ("fssa", ["fssa", *[n + ".h5" for n in FSSA_RUNS], "--analysis", "analyze_md_3d.h5",
                         "--bootstrap", "20", "--seed", "1", "--quiet",
                         "-o", "fssa_md.h5", "--summary-json", "fssa_md.json"]),
}


def command_text(name):
    """The case's command as a user would type it (granflow from PATH)."""
    return "granflow " + shlex.join(CASES[name][1])


class RunError(Exception):
    pass


def run_all(granflow, work, names=None, log=print):
    """Runs the cases (all, or those named, in CASES order) in `work`.
    Returns name -> wall seconds; raises RunError naming the failed command."""
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, OMP_WAIT_POLICY=os.environ.get("OMP_WAIT_POLICY", "PASSIVE"))
    seconds = {}
    for name, (_, args) in CASES.items():
        if names is not None and name not in names:
            continue
        t0 = time.monotonic()
        p = subprocess.run([granflow, *args], cwd=work, env=env, capture_output=True, text=True)
        seconds[name] = time.monotonic() - t0
        if p.returncode != 0:
            tail = (p.stderr.strip().splitlines() or ["(no stderr)"])[-1]
            raise RunError(f"case {name}: '{command_text(name)}' exited {p.returncode}: {tail}")
        log(f"  ran {name} ({seconds[name]:.2f} s)")
    return seconds
