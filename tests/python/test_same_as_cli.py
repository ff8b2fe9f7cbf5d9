"""The module's analyses on the frames read_run returns equal what
`granflow analyze` and `granflow fssa` computed from the same files.

Both run the same C++ on the same doubles with the same thread count, so
the results agree to round-off; they are compared to a relative 1e-12
(in practice they are identical)."""
import json

import numpy as np
import pytest

import granflow
from conftest import ANALYZE_OPTIONS, FSSA_BOOTSTRAP, STEADY_STRAIN, THREADS

RTOL = 1e-12


def frames_of(run):
    f = run["frames"]
    return f["position"], f["velocity"], run["radius"], f["box_edges"]


@pytest.fixture(scope="module")
def cli(md_run):
    run_path, analysis_path, summary_path = md_run
    return granflow.read_run(str(run_path)), granflow.read_analysis(str(analysis_path)), \
        json.load(open(summary_path))


def close(a, b):
    """Equal to RTOL; None (the summary's null) stands for NaN."""
    nan_for_none = (lambda v: np.nan if v is None else v)
    np.testing.assert_allclose(nan_for_none(a), nan_for_none(b), rtol=RTOL, atol=0, equal_nan=True)


def test_spectrum_equals_analyze(cli):
    run, analysis, summary = cli
    s = granflow.spectrum(*frames_of(run), threads=THREADS, **ANALYZE_OPTIONS)
    stored = analysis["spectrum"]
    for key in ("k", "k_mean", "e", "E", "wavevectors"):
        close(s[key], stored[key])
    close(s["exponent"], summary["spectrum_exponent"])
    close(s["exponent_stderr"], summary["spectrum_exponent_stderr"])
    close(s["exponent_shell_centre"], stored["attrs"]["exponent_shell_centre"])
    assert s["snapshots"] == analysis["attrs"]["snapshots"]


def test_direct_spectrum_within_the_nufft_tolerance(cli):
    run, _, _ = cli
    fast = granflow.spectrum(*frames_of(run), threads=THREADS, **ANALYZE_OPTIONS)
    direct = granflow.spectrum(*frames_of(run), method="direct", threads=THREADS, **ANALYZE_OPTIONS)
    assert direct["method"] == "direct"
    np.testing.assert_allclose(direct["e"], fast["e"], rtol=1e-5)


def test_correlations_equal_analyze(cli):
    run, analysis, summary = cli
    c = granflow.correlation(*frames_of(run), threads=THREADS, **ANALYZE_OPTIONS)
    stored = analysis["correlation"]
    for key in ("r", "C", "C_stderr", "C_pair", "C_pair_stderr", "C_field"):
        close(c[key], stored[key])
    close(c["xi_s"]["xi"], stored["attrs"]["xi_s"])
    close(c["xi_s_pair"]["xi"], summary["xi_s_pair"])
    close(c["xi_s_field"]["xi"], summary["xi_s_field"])


def test_vorticity_and_cluster_labels_equal_the_kept_fields(cli):
    run, analysis, _ = cli
    v = granflow.vorticity(*frames_of(run), threads=THREADS, **ANALYZE_OPTIONS)
    cl = granflow.clusters(*frames_of(run), threads=THREADS, **ANALYZE_OPTIONS)
    kept = analysis["fields"]
    names = sorted(k for k in kept if k.startswith("snapshot_"))
    assert len(names) == v["omega"].shape[0]
    for i, name in enumerate(names):
        close(v["rho"][i], kept[name]["rho"])
        close(v["omega"][i].ravel(), kept[name]["omega"].ravel())
        np.testing.assert_array_equal(cl["label"][i], kept[name]["cluster_label"])


def test_cluster_statistics_equal_analyze(cli):
    run, analysis, summary = cli
    cl = granflow.clusters(*frames_of(run), threads=THREADS, **ANALYZE_OPTIONS)
    stored = analysis["clusters"]
    close(cl["P"], stored["P"])
    close(cl["alpha"], summary["cluster_alpha"])
    close(cl["nu"], summary["cluster_nu"])
    close(cl["xi_c"], summary["xi_c"])
    close(cl["multiaxial_fraction"], summary["multiaxial_fraction"])


def test_one_frame_has_no_frame_axis(cli):
    run, _, _ = cli
    pos, vel, radius, edges = frames_of(run)
    v = granflow.vorticity(pos[-1], vel[-1], radius, edges[-1], threads=THREADS)
    assert v["omega"].shape == (pos.shape[1], 3)
    # The box as a length and the offset apart give the same field.
    w = granflow.vorticity(pos[-1], vel[-1], radius, run["box_length"],
                           offset=run["frames"]["lees_edwards_offset"][-1], threads=THREADS)
    close(v["omega"], w["omega"])


def test_energy_drops_and_collapses_equal_fssa(fssa_runs):
    paths, fssa_path, summary_path = fssa_runs
    runs = []
    for path in paths:
        run = granflow.read_run(str(path), frames=[])  # synthetic runs: a series, no frame
        s = run["series"]
        drops = granflow.energy_drops(s["strain"], s["potential_energy"], s["shear_stress"], s["step"], s["time"],
                                      steady_strain=STEADY_STRAIN)
        drops["box_length"] = run["box_length"]
        runs.append(drops)
        d_m = run["radius"].min() + run["radius"].max()
    result = granflow.collapse(runs, dimension=3, mean_diameter=d_m, bootstrap=FSSA_BOOTSTRAP)["md"]
    stored = granflow.read_fssa(str(fssa_path))["md"]
    attrs = stored["attrs"]
    for ours, theirs in (("tau", "tau"), ("d_f", "d_f"), ("collapse_quality", "collapse_quality"),
                         ("d_f_ccdf", "d_f_ccdf"), ("drop_threshold", "drop_threshold")):
        close(result[ours], attrs[theirs])
    close(result["tau_ci"], (attrs["tau_ci_low"], attrs["tau_ci_high"]))
    close(result["d_f_ccdf_ci"], (attrs["d_f_ccdf_ci_low"], attrs["d_f_ccdf_ci_high"]))
    for k, size in enumerate(result["sizes"]):
        close(size["catalogue"]["energy_drop"], stored[f"L_{k}"]["catalogue"]["energy_drop"])
    summary = json.load(open(summary_path))
    close(result["d_f"], summary["d_f"])
