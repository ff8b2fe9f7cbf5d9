"""Bad arguments: arrays of the wrong shape, dtype or dimension are refused
naming the argument; bad options raise granflow.UsageError (a ValueError)
with the message the CLI prints for the same option."""
import subprocess
import threading
import time

import numpy as np
import pytest

import granflow
from conftest import granflow_binary


def frame(n=64, d=3, box=6.0, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, box, (n, d)), rng.normal(size=(n, d)), np.where(np.arange(n) % 2, 0.7, 0.5), box


def test_shapes_are_refused_by_name():
    pos, vel, rad, box = frame()
    with pytest.raises(ValueError, match="positions: the last axis is the dimension and must be 2 or 3"):
        granflow.vorticity(np.zeros((64, 4)), np.zeros((64, 4)), rad, box)
    with pytest.raises(ValueError, match=r"positions must have shape \(N, d\) or \(frames, N, d\)"):
        granflow.vorticity(pos.ravel(), vel.ravel(), rad, box)
    with pytest.raises(ValueError, match=r"velocities has shape \(64, 2\) but positions \(64, 3\)"):
        granflow.spectrum(pos, vel[:, :2], rad, box)
    with pytest.raises(ValueError, match=r"radii must have shape \(64,\)"):
        granflow.clusters(pos, vel, rad[:10], box)
    with pytest.raises(ValueError, match="box must be a side length"):
        granflow.correlation(pos, vel, rad, np.ones((2, 2)))
    with pytest.raises(ValueError, match="box: granflow's cell is cubic"):
        granflow.correlation(pos, vel, rad, np.array([6.0, 6.0, 7.0]))
    edges = np.diag([6.0, 6.0, 6.0])
    edges[0, 1] = 0.5
    with pytest.raises(ValueError, match="box: the edges must be the sheared cubic cell"):
        granflow.vorticity(pos, vel, rad, edges)
    with pytest.raises(ValueError, match="offset 1 of frame 0 differs from the box edges"):
        granflow.vorticity(pos, vel, rad, np.diag([6.0, 6.0, 6.0]), offset=1.0)


def test_dtypes_are_refused_by_name():
    pos, vel, rad, box = frame()
    with pytest.raises(TypeError, match="positions must be a float64 array, got dtype float32"):
        granflow.vorticity(pos.astype(np.float32), vel, rad, box)
    with pytest.raises(TypeError, match="radii must be a float64 array, got dtype int64"):
        granflow.vorticity(pos, vel, np.ones(64, dtype=np.int64), box)


def test_values_are_checked():
    pos, vel, rad, box = frame()
    vel[3, 1] = np.nan
    with pytest.raises(ValueError, match="velocities: frame 0 particle 3 is not finite"):
        granflow.vorticity(pos, vel, rad, box)
    with pytest.raises(ValueError, match="radii must be positive and below half the box length"):
        granflow.vorticity(pos, np.zeros_like(pos), rad * 10, box)


def test_options_are_checked_as_the_cli_checks_them(md_run):
    pos, vel, rad, box = frame()
    with pytest.raises(ValueError, match="unknown option 'kmax'; the options are threads, method, k_max"):
        granflow.spectrum(pos, vel, rad, box, kmax=3)
    with pytest.raises(ValueError, match="method must be 'fast'"):
        granflow.spectrum(pos, vel, rad, box, method="slow")
    with pytest.raises(ValueError, match="threads must be >= 1"):
        granflow.spectrum(pos, vel, rad, box, threads=-1)
    with pytest.raises(granflow.UsageError) as caught:
        granflow.vorticity(pos, vel, rad, box, theta_c=4.0)
    assert isinstance(caught.value, ValueError)
    # The same option given to the CLI: the same message.
    cli = subprocess.run([granflow_binary(), "analyze", str(md_run[0]), "--theta-c", "4", "-o", "x.h5", "--quiet"],
                         cwd=md_run[0].parent, capture_output=True, text=True)
    assert cli.returncode != 0
    assert str(caught.value) in cli.stderr
    with pytest.raises(granflow.UsageError, match="--fit-k-min/--fit-k-max: the fit range"):
        granflow.spectrum(pos, vel, rad, box)  # L = 6: the default fit range holds too few shells


def test_avalanche_arguments_are_checked():
    strain = np.linspace(0, 2, 50)
    with pytest.raises(ValueError, match="potential_energy has 49 samples but strain 50"):
        granflow.energy_drops(strain, np.zeros(49))
    with pytest.raises(granflow.UsageError, match="--relative-threshold -1 must be finite and >= 0"):
        granflow.energy_drops(strain, np.zeros(50), relative_threshold=-1)
    run = granflow.energy_drops(strain, -strain)
    run["box_length"] = 10.0
    with pytest.raises(granflow.UsageError, match="--bootstrap 0 must be >= 1"):
        granflow.collapse([run], dimension=3, mean_diameter=1.2, bootstrap=0)
    del run["box_length"]
    with pytest.raises(ValueError, match=r"runs\[0\] needs box_length"):
        granflow.collapse([run], dimension=3, mean_diameter=1.2)


def test_the_gil_is_released_during_the_work():
    """A Python thread runs while an analysis is in C++: with the GIL held it
    could not run in the middle of the call."""
    pos, vel, rad, box = frame(n=2048, box=14.0)
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    frames = 1
    while True:
        start = time.perf_counter()
        granflow.spectrum(np.repeat(pos[None], frames, 0), np.repeat(vel[None], frames, 0), rad, box,
                          method="direct", k_max=6.0, threads=1)
        if time.perf_counter() - start > 0.3 or frames > 64:
            break
        frames *= 2
    thread = threading.Thread(target=tick)
    thread.start()
    try:
        start = time.perf_counter()
        granflow.spectrum(np.repeat(pos[None], frames, 0), np.repeat(vel[None], frames, 0), rad, box,
                          method="direct", k_max=6.0, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        thread.join()
    middle = [t for t in ticks if start + 0.3 * (end - start) < t < end - 0.3 * (end - start)]
    assert middle, f"no tick in the middle of a {end - start:.2f} s call"
