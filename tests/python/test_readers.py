"""read_run, read_analysis and read_fssa: what they return, and the CLI's
messages for files of the wrong kind."""
import numpy as np
import pytest

import granflow


def test_read_run_holds_the_frames_and_series(md_run):
    run = granflow.read_run(str(md_run[0]))
    assert run["mode"] == "md" and run["dimension"] == 3
    n, frames = run["particles"], run["frames"]
    count = frames["position"].shape[0]
    assert frames["position"].shape == frames["velocity"].shape == (count, n, 3)
    assert frames["box_edges"].shape == (count, 3, 3)
    np.testing.assert_array_equal(frames["box_edges"][:, 1, 0], frames["lees_edwards_offset"])
    assert np.all(frames["box_edges"][:, 0, 0] == run["box_length"])
    assert run["radius"].shape == (n,) and run["species"].shape == (n,)
    assert "[system]" in run["config"]
    assert run["attributes"]["format_version"].startswith("2.")
    assert run["series"]["potential_energy"].shape == run["series"]["strain"].shape
    assert frames["strain"][0] == 0 and np.all(np.diff(frames["strain"]) > 0)
    assert "shear_stress" in frames["observables"]


def test_read_run_picks_frames(md_run):
    whole = granflow.read_run(str(md_run[0]))
    last = granflow.read_run(str(md_run[0]), frames=[-1])
    np.testing.assert_array_equal(last["frames"]["position"][0], whole["frames"]["position"][-1])
    count = whole["frames"]["position"].shape[0]
    with pytest.raises(granflow.IoError, match=f"has {count} frames; there is no frame {count}"):
        granflow.read_run(str(md_run[0]), frames=[count])


def test_read_analysis(md_run):
    a = granflow.read_analysis(str(md_run[1]))
    assert a["attrs"]["dimension"] == 3
    assert a["options"]["fit_k_max"] == 5.3
    assert {"spectrum", "correlation", "pdf", "vorticity", "clusters"} <= set(a)
    assert a["spectrum"]["k"].shape == a["spectrum"]["E"].shape


def test_read_fssa(fssa_runs):
    f = granflow.read_fssa(str(fssa_runs[1]))
    assert "md" in f and f["attrs"]["format_version"].startswith("2.")
    assert f["md"]["L_0"]["catalogue"]["energy_drop"].size > 0


def test_wrong_kinds_of_file_are_refused_with_the_cli_messages(md_run, tmp_path):
    run, analysis, _ = md_run
    with pytest.raises(granflow.IoError, match="is not a granflow analysis file"):
        granflow.read_analysis(str(run))
    with pytest.raises(granflow.IoError, match="not a granflow fssa file"):
        granflow.read_fssa(str(analysis))
    with pytest.raises(OSError, match="no such file"):
        granflow.read_run(str(tmp_path / "missing.h5"))
    text = tmp_path / "text.h5"
    text.write_text("not HDF5\n")
    with pytest.raises(granflow.IoError, match="text.h5"):
        granflow.read_run(str(text))
