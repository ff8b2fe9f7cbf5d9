"""Shared inputs of the module's tests: a tiny MD run made and analysed by
the CLI, and two synthetic MD runs of two sizes put through `granflow fssa`.
ctest sets GRANFLOW_BINARY and PYTHONPATH (tests/CMakeLists.txt)."""
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_FSSA_INPUTS = os.path.join(HERE, "..", "cli", "make_fssa_inputs.py")

# The run of tests/cli/test_analyze.sh: L ~ 7, so the fit range is widened.
MD_RUN = ["--set", "system.particles=256", "--set", "packing.relax_kinetic_energy=1e-4",
          "--set", "shear.rate=1e-2", "--set", "md.steps=1500", "--set", "output.snapshot_every=0.2",
          "--threads", "2", "--quiet"]
ANALYZE_OPTIONS = {"fit_k_max": 5.3}
THREADS = 2
FSSA_BOOTSTRAP = 20
STEADY_STRAIN = 1.0


def granflow_binary():
    path = os.environ.get("GRANFLOW_BINARY")
    if not path or not os.path.isfile(path):
        pytest.skip("GRANFLOW_BINARY is not set to the built granflow binary")
    return path


def run_cli(*args, cwd):
    result = subprocess.run([granflow_binary(), *args], cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"granflow {' '.join(args)} failed ({result.returncode}): {result.stderr}")
    return result


@pytest.fixture(scope="session")
def md_run(tmp_path_factory):
    """(run file, analysis file, summary JSON) of a tiny 3D MD run."""
    work = tmp_path_factory.mktemp("md")
    run_cli("md", *MD_RUN, "-o", "run.h5", cwd=work)
    run_cli("analyze", "run.h5", "--fit-k-max", "5.3", "--threads", str(THREADS), "--keep-fields", "--quiet",
            "-o", "run.analysis.h5", "--summary-json", "summary.json", cwd=work)
    return work / "run.h5", work / "run.analysis.h5", work / "summary.json"


@pytest.fixture(scope="session")
def fssa_runs(tmp_path_factory):
    """(run files of L = 16 and 24, fssa output, summary JSON)."""
    work = tmp_path_factory.mktemp("fssa")
    runs = []
    for box, seed in ((16, 161), (24, 241)):
        name = f"md_L{box}.h5"
        subprocess.run([sys.executable, MAKE_FSSA_INPUTS, "md", str(work / name), "--box", str(box), "--seed",
                        str(seed), "--events", "1500"], check=True)
        runs.append(work / name)
    run_cli("fssa", *[str(r) for r in runs], "--bootstrap", str(FSSA_BOOTSTRAP), "--steady-strain",
            str(STEADY_STRAIN), "-o", "fssa.h5", "--summary-json", "fssa.json", "--quiet", cwd=work)
    return runs, work / "fssa.h5", work / "fssa.json"
