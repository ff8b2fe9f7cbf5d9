#!/usr/bin/env python3
"""Unit tests of scripts/report/units.py: code units -> report units
(docs/physics.md section 1) at the default and at a set mean diameter."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "report"))
import units  # noqa: E402


class UnitsTest(unittest.TestCase):
    def tearDown(self):
        units.set_mean_diameter(1.2)

    def test_default_mean_diameter_is_that_of_size_ratio_1_4(self):
        self.assertEqual(units.D_M, 1.2)
        self.assertAlmostEqual(units.length(2.4), 2.0, places=15)

    def test_conversions_follow_set_mean_diameter(self):
        units.set_mean_diameter(1.5)
        self.assertEqual(units.D_M, 1.5)
        self.assertAlmostEqual(units.length(3.0), 2.0, places=15)
        self.assertAlmostEqual(units.wavenumber(2.0), 3.0, places=15)
        self.assertAlmostEqual(units.energy(4.5), 2.0, places=15)
        self.assertAlmostEqual(units.velocity(0.75), 0.5, places=15)

    def test_set_mean_diameter_takes_numbers_of_any_type(self):
        units.set_mean_diameter("1.25")
        self.assertIsInstance(units.D_M, float)
        self.assertEqual(units.D_M, 1.25)

    def test_stress_is_per_length_to_the_d_minus_2(self):
        units.set_mean_diameter(1.5)
        # 2D: k_s per length^0, unchanged; 3D: k_s / length, times d_m.
        self.assertAlmostEqual(units.stress(0.1, 2), 0.1, places=15)
        self.assertAlmostEqual(units.stress(0.1, 3), 0.15, places=15)
        self.assertEqual(units.stress_unit(2), "k_s")
        self.assertEqual(units.stress_unit(3), "k_s/d_m")

    def test_length_and_wavenumber_are_inverse(self):
        units.set_mean_diameter(1.7)
        k = 2 * math.pi / 5.0
        self.assertAlmostEqual(units.wavenumber(k) * units.length(5.0), 2 * math.pi, places=12)

    def test_volume_fraction_3d(self):
        # 10 small (R = 0.5) and 10 large (R = 0.7) spheres in a box of side 4.
        expected = 10 * 4.0 / 3.0 * math.pi * (0.5 ** 3 + 0.7 ** 3) / 4.0 ** 3
        self.assertAlmostEqual(units.volume_fraction(20, 4.0, 3, 1.2), expected, places=14)

    def test_volume_fraction_2d_and_other_size_ratio(self):
        # d_m = 1.5: large radius 1.0.
        expected = 3 * math.pi * (0.5 ** 2 + 1.0 ** 2) / 3.0 ** 2
        self.assertAlmostEqual(units.volume_fraction(6, 3.0, 2, 1.5), expected, places=14)

    def test_volume_fraction_does_not_use_the_set_mean_diameter(self):
        units.set_mean_diameter(2.0)
        self.assertAlmostEqual(units.volume_fraction(20, 4.0, 3, 1.2),
                               10 * 4.0 / 3.0 * math.pi * (0.5 ** 3 + 0.7 ** 3) / 64.0, places=14)

    def test_unit_names(self):
        self.assertEqual(units.LENGTH, "d_m")
        self.assertEqual(units.WAVENUMBER, "1/d_m")
        self.assertEqual(units.ENERGY, "k_s d_m^2")
        self.assertEqual(units.VELOCITY, "d_m/t0")


if __name__ == "__main__":
    unittest.main(verbosity=2)
