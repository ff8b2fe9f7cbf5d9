#!/usr/bin/env python3
"""Unit tests of scripts/report/gfinputs.py, the report's reader of run,
analyze and fssa files. Each test writes the few HDF5 groups a reader needs
into a temporary folder, so a value or a message it gets wrong fails here
without a granflow binary."""
import math
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "report"))
import gfinputs  # noqa: E402
import units  # noqa: E402


def config_text(dimension=3, particles=4, phi=0.66, rate=1e-4, strain=2.0, steps=None, steady=1.0):
    lines = ["[system]", f"dimension = {dimension}", f"particles = {particles}", f"volume_fraction = {phi}",
             "[shear]", f"rate = {rate}", f"strain = {strain}",
             "[aqs]", f"strain = {strain}",
             "[output]", f"steady_strain = {steady}"]
    if steps is not None:
        lines += ["[md]", f"steps = {steps}"]
    return "\n".join(lines) + "\n"


def write_run(path, route="md", radii=(0.5, 0.5, 0.7, 0.7), config=None, strain=(0.0, 0.5, 1.0, 1.5, 2.0),
              stress=(0.0, 0.1, 0.2, 0.3, 0.4), pressure=True, frames=(0.0, 2.0), events=3, box=3.0,
              drop=()):
    """A minimal md or aqs run file; `drop` lists paths to leave out."""
    table = "series" if route == "md" else "aqs"
    with h5py.File(path, "w") as f:
        g = f.create_group("granflow")
        g.attrs["box_length"] = box
        prov = g.create_group("provenance")
        prov.attrs["mode"] = route
        if "config" not in drop:
            prov["config"] = config if config is not None else config_text()
        t = g.create_group(table)
        if "strain" not in drop:
            t["strain"] = np.asarray(strain, dtype=float)
        t["shear_stress"] = np.asarray(stress, dtype=float)
        if pressure:
            t["pressure"] = np.asarray(stress, dtype=float) * 10
        t["potential_energy"] = np.asarray(stress, dtype=float) * 100
        if route == "aqs" and events is not None:
            f["granflow/events/energy_drop"] = np.arange(events, dtype=float)
        if "radius" not in drop:
            f["particles/all/radius"] = np.asarray(radii, dtype=float)
        f["observables/strain/value"] = np.asarray(frames, dtype=float)
    return path


def write_analysis(path, dimension=3, mean_diameter=1.2, version="2.0", inputs=(), modes=("md",),
                   particles=4, box=3.0, options='{"only": "all"}'):
    with h5py.File(path, "w") as f:
        g = f.create_group("granflow")
        if version is not None:
            g.attrs["format_version"] = version
        prov = g.create_group("provenance")
        prov.attrs["input_modes"] = list(modes)
        prov.attrs["inputs"] = list(inputs) if inputs else [""]
        prov["options"] = options
        a = f.create_group("analysis")
        a.attrs["dimension"] = dimension
        a.attrs["particles"] = particles
        a.attrs["box_length"] = box
        a.attrs["snapshots"] = 7
        if mean_diameter is not None:
            a.attrs["mean_diameter"] = mean_diameter
        s = a.create_group("spectrum")
        s["k"] = np.array([1.0, 2.0, 3.0])
        s.attrs["exponent"] = 0.5
        s.create_group("windows")["exponent"] = np.array([0.4, 0.6])
    return path


def write_fssa(path, dimension=3, mean_diameter=1.2, version="2.1", runs=()):
    with h5py.File(path, "w") as f:
        top = f.create_group("fssa")
        if version is not None:
            top.attrs["format_version"] = version
        top.attrs["dimension"] = dimension
        if mean_diameter is not None:
            top.attrs["mean_diameter"] = mean_diameter
        top.attrs["routes"] = ["md", "aqs"]        # aqs is named but absent: skipped
        md = top.create_group("md")
        md.attrs["tau"] = 1.3
        for k, n_events in enumerate((5, 9)):
            s = md.create_group(f"L_{k}")
            s.attrs["events"] = n_events
            c = s.create_group("ccdf_energy_drop")
            c["energy_drop"] = np.array([1.0, 2.0])
            c["energy_drop"].attrs["unit"] = "k_s d_m^2"
            c["probability"] = np.array([1.0, 0.5])
            c.attrs["cut"] = 0.25
        md.create_group("threshold_scan")["multiple"] = np.array([1.0, 2.0, 4.0])
        if runs:
            f.create_group("fssa/inputs").attrs["run_files"] = list(runs)
    return path


class Case(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name
        units.set_mean_diameter(1.2)

    def tearDown(self):
        self._tmp.cleanup()
        units.set_mean_diameter(1.2)

    def path(self, name):
        return os.path.join(self.dir, name)

    def assertInputError(self, fn, *needles):
        with self.assertRaises(gfinputs.InputError) as cm:
            fn()
        for needle in needles:
            self.assertIn(needle, str(cm.exception))
        return str(cm.exception)


class BlockMeanTest(unittest.TestCase):
    def test_mean_and_standard_error_of_block_means(self):
        mean, err = gfinputs.block_mean(np.arange(20.0))
        self.assertAlmostEqual(mean, 9.5)
        block_means = np.arange(10) * 2 + 0.5
        self.assertAlmostEqual(err, block_means.std(ddof=1) / math.sqrt(10), places=12)

    def test_fewer_values_than_blocks_use_one_block_per_value(self):
        mean, err = gfinputs.block_mean([1.0, 3.0, 5.0], blocks=10)
        self.assertAlmostEqual(mean, 3.0)
        self.assertAlmostEqual(err, 2.0 / math.sqrt(3), places=12)

    def test_constant_series_has_zero_error(self):
        self.assertEqual(gfinputs.block_mean([2.0] * 30), (2.0, 0.0))

    def test_empty_and_single_values(self):
        mean, err = gfinputs.block_mean([])
        self.assertTrue(math.isnan(mean) and math.isnan(err))
        mean, err = gfinputs.block_mean([4.0])
        self.assertEqual(mean, 4.0)
        self.assertTrue(math.isnan(err))


class ReadRunTest(Case):
    def test_md_values(self):
        run = gfinputs.read_run(write_run(self.path("md.h5")), "md")
        self.assertEqual((run.route, run.dimension, run.particles), ("md", 3, 4))
        self.assertAlmostEqual(run.volume_fraction, 0.66)
        self.assertAlmostEqual(run.rate, 1e-4)
        self.assertEqual(run.steady_strain, 1.0)
        self.assertEqual(run.box_length, 3.0)
        self.assertAlmostEqual(run.mean_diameter, 1.2)
        np.testing.assert_array_equal(run.shear_stress, [0.0, 0.1, 0.2, 0.3, 0.4])
        np.testing.assert_allclose(run.pressure, [0.0, 1.0, 2.0, 3.0, 4.0])
        np.testing.assert_array_equal(run.steady(), [False, False, False, True, True])
        self.assertEqual(run.events, -1)
        self.assertTrue(run.finished)
        self.assertEqual(run.label(), "md N=4 phi=0.660, rate 0.0001")

    def test_series_are_cut_to_the_shorter_column_and_missing_ones_are_nan(self):
        run = gfinputs.read_run(write_run(self.path("md.h5"), stress=(0.0, 0.1, 0.2), pressure=False), "md")
        self.assertEqual(len(run.strain), 3)
        self.assertEqual(len(run.potential_energy), 3)
        self.assertTrue(np.all(np.isnan(run.pressure)))

    def test_finished_compares_the_last_frame_with_the_target_strain(self):
        run = gfinputs.read_run(write_run(self.path("cut.h5"), frames=(0.0, 1.2)), "md")
        self.assertFalse(run.finished)
        # md.steps replaces shear.strain: there is no target to compare with.
        run = gfinputs.read_run(write_run(self.path("steps.h5"), frames=(0.0, 1.2),
                                          config=config_text(steps=100)), "md")
        self.assertTrue(run.finished)

    def test_aqs_counts_events_and_has_no_rate(self):
        run = gfinputs.read_run(write_run(self.path("aqs.h5"), route="aqs", events=3), "aqs")
        self.assertEqual(run.events, 3)
        self.assertTrue(math.isnan(run.rate))
        self.assertEqual(run.label(), "aqs N=4 phi=0.660")
        run = gfinputs.read_run(write_run(self.path("none.h5"), route="aqs", events=None), "aqs")
        self.assertEqual(run.events, 0)

    def test_mean_diameter_is_smallest_plus_largest_radius(self):
        run = gfinputs.read_run(write_run(self.path("r2.h5"), radii=(0.5, 1.0, 0.5, 1.0)), "md")
        self.assertAlmostEqual(run.mean_diameter, 1.5)

    def test_errors_name_the_file_and_what_is_missing(self):
        p = write_run(self.path("noconfig.h5"), drop=("config",))
        self.assertInputError(lambda: gfinputs.read_run(p, "md"), p, "/granflow/provenance/config")
        p = write_run(self.path("nostrain.h5"), drop=("strain",))
        self.assertInputError(lambda: gfinputs.read_run(p, "md"), p, "/granflow/series/strain")
        # An md file read as aqs has no /granflow/aqs table.
        p = write_run(self.path("md_as_aqs.h5"))
        self.assertInputError(lambda: gfinputs.read_run(p, "aqs"), p, "/granflow/aqs/strain")
        p = write_run(self.path("noradius.h5"), drop=("radius",))
        self.assertInputError(lambda: gfinputs.read_run(p, "md"), p, "/particles/all/radius")

    def test_bad_values_are_refused(self):
        p = write_run(self.path("dim4.h5"), config=config_text(dimension=4))
        self.assertInputError(lambda: gfinputs.read_run(p, "md"), p, "dimension 4")
        p = write_run(self.path("badtoml.h5"), config="[system\n")
        self.assertInputError(lambda: gfinputs.read_run(p, "md"), p, "not valid TOML")
        for name, radii in (("zero", (0.0, 0.7)), ("nan", (0.5, math.nan)), ("empty", ())):
            p = write_run(self.path(f"radius_{name}.h5"), radii=radii)
            self.assertInputError(lambda: gfinputs.read_run(p, "md"), p, "positive finite radii")


class ReadAnalysisTest(Case):
    def test_values_groups_and_options(self):
        p = write_analysis(self.path("a.h5"), modes=("md", "aqs"))
        a = gfinputs.read_analysis(p)
        self.assertEqual((a.dimension, a.particles, a.snapshots, a.box_length), (3, 4, 7, 3.0))
        self.assertEqual(a.route, "aqs+md")
        self.assertEqual(a.mean_diameter, 1.2)
        self.assertEqual(a.options, {"only": "all"})
        np.testing.assert_array_equal(a.groups["spectrum"]["k"], [1.0, 2.0, 3.0])
        self.assertEqual(a.groups["spectrum"]["attrs"]["exponent"], 0.5)
        np.testing.assert_array_equal(a.groups["spectrum"]["windows"]["exponent"], [0.4, 0.6])

    def test_phi_and_rate_from_the_analysed_run(self):
        write_run(self.path("run.h5"), config=config_text(phi=0.62, rate=3e-5))
        # A relative input path is found beside the analysis file.
        a = gfinputs.read_analysis(write_analysis(self.path("a.h5"), inputs=("run.h5",)))
        self.assertAlmostEqual(a.volume_fraction, 0.62)
        self.assertAlmostEqual(a.rate, 3e-5)
        self.assertEqual(a.series(), "md N=4, rate 3e-05")

    def test_phi_from_the_box_when_the_runs_are_gone(self):
        a = gfinputs.read_analysis(write_analysis(self.path("a.h5"), inputs=("gone.h5",), particles=20, box=4.0))
        self.assertAlmostEqual(a.volume_fraction, units.volume_fraction(20, 4.0, 3, 1.2), places=14)
        self.assertTrue(math.isnan(a.rate))
        self.assertEqual(a.label(), f"md N=20 phi={a.volume_fraction:.3f}")

    def test_bad_options_text_gives_no_options(self):
        a = gfinputs.read_analysis(write_analysis(self.path("a.h5"), options="{not json"))
        self.assertEqual(a.options, {})

    def test_format_version(self):
        p = write_analysis(self.path("old.h5"), version="1.3")
        self.assertInputError(lambda: gfinputs.read_analysis(p), p, "format version 1.3", "format 2.x")
        p = write_analysis(self.path("none.h5"), version=None)
        self.assertInputError(lambda: gfinputs.read_analysis(p), p, "format version missing")
        gfinputs.read_analysis(write_analysis(self.path("minor.h5"), version="2.7"))

    def test_bad_dimension_and_missing_mean_diameter(self):
        p = write_analysis(self.path("d1.h5"), dimension=1)
        self.assertInputError(lambda: gfinputs.read_analysis(p), p, "dimension 1 is not 2 or 3")
        p = write_analysis(self.path("nodm.h5"), mean_diameter=None)
        self.assertInputError(lambda: gfinputs.read_analysis(p), p, "mean_diameter")
        p = write_analysis(self.path("negdm.h5"), mean_diameter=-1.0)
        self.assertInputError(lambda: gfinputs.read_analysis(p), p, "mean_diameter")


class ReadFssaTest(Case):
    def test_values(self):
        write_run(self.path("run.h5"), config=config_text(phi=0.64))
        s = gfinputs.read_fssa(write_fssa(self.path("f.h5"), runs=(self.path("run.h5"),), mean_diameter=1.2))
        self.assertEqual(s.dimension, 3)
        self.assertEqual(s.mean_diameter, 1.2)
        self.assertAlmostEqual(s.volume_fraction, 0.64)
        self.assertEqual(list(s.routes), ["md"])
        md = s.routes["md"]
        self.assertEqual(md["attrs"]["tau"], 1.3)
        self.assertEqual([x["attrs"]["events"] for x in md["sizes"]], [5, 9])
        ccdf = md["sizes"][1]["ccdf_energy_drop"]
        np.testing.assert_array_equal(ccdf["probability"], [1.0, 0.5])
        self.assertEqual(ccdf["units"]["energy_drop"], "k_s d_m^2")
        self.assertEqual(ccdf["units"]["probability"], "")
        self.assertEqual(ccdf["attrs"]["cut"], 0.25)
        np.testing.assert_array_equal(md["scan"]["multiple"], [1.0, 2.0, 4.0])

    def test_phi_unknown_without_run_files(self):
        self.assertTrue(math.isnan(gfinputs.read_fssa(write_fssa(self.path("f.h5"))).volume_fraction))

    def test_errors(self):
        p = write_fssa(self.path("old.h5"), version="3.0")
        self.assertInputError(lambda: gfinputs.read_fssa(p), p, "fssa format version 3.0")
        p = write_fssa(self.path("d5.h5"), dimension=5)
        self.assertInputError(lambda: gfinputs.read_fssa(p), p, "/fssa dimension 5")
        p = write_fssa(self.path("nodm.h5"), mean_diameter=None)
        self.assertInputError(lambda: gfinputs.read_fssa(p), p, "/fssa records no positive mean_diameter")


class ReadInputsTest(Case):
    def test_sorts_inputs_by_kind_and_sets_the_unit(self):
        run = write_run(self.path("run.h5"), radii=(0.5, 1.0))
        aqs = write_run(self.path("aqs.h5"), route="aqs", radii=(0.5, 1.0))
        ana = write_analysis(self.path("a.h5"), mean_diameter=1.5)
        fss = write_fssa(self.path("f.h5"), mean_diameter=1.5)
        runs, analyses, fssas = gfinputs.read_inputs([("md", run), ("aqs", aqs), ("analysis", ana), ("fssa", fss)])
        self.assertEqual([r.route for r in runs], ["md", "aqs"])
        self.assertEqual(len(analyses), 1)
        self.assertEqual(len(fssas), 1)
        self.assertEqual(units.D_M, 1.5)

    def test_empty_list(self):
        self.assertEqual(gfinputs.read_inputs([]), ([], [], []))

    def test_mixed_dimensions_name_the_files(self):
        a = write_run(self.path("three.h5"))
        b = write_run(self.path("two.h5"), config=config_text(dimension=2))
        self.assertInputError(lambda: gfinputs.read_inputs([("md", a), ("md", b)]),
                              "mixed dimensions", "2D: " + b, "3D: " + a)

    def test_mixed_mean_diameters_name_two_files(self):
        a = write_run(self.path("ratio14.h5"))
        b = write_analysis(self.path("ratio2.h5"), mean_diameter=1.5)
        msg = self.assertInputError(lambda: gfinputs.read_inputs([("md", a), ("analysis", b)]),
                                    "mixed particle sizes", a, b, "1.2", "1.5")
        self.assertIn("one size ratio", msg)
        self.assertEqual(units.D_M, 1.2)   # left as it was

    def test_unreadable_inputs(self):
        p = self.path("text.h5")
        with open(p, "w") as fh:
            fh.write("not hdf5\n")
        self.assertInputError(lambda: gfinputs.read_inputs([("md", p)]), f"cannot read '{p}' as a md file")
        # A KeyError inside a reader (no /analysis group) becomes an InputError naming the file.
        q = write_run(self.path("run.h5"))
        with h5py.File(q, "a") as f:
            f["granflow"].attrs["format_version"] = "2.0"
        self.assertInputError(lambda: gfinputs.read_inputs([("analysis", q)]), f"cannot read '{q}' as a analysis file")
        self.assertInputError(lambda: gfinputs.read_inputs([("movie", q)]), q, "unknown kind 'movie'")


if __name__ == "__main__":
    unittest.main(verbosity=2)
