#!/usr/bin/python3
"""plot_panels.py (Figs. 3.4(c), C.5): the box grid, the |γ̇^d|/2Ω = 1 depth, the thesis's
panel order, and the figure from the kept lite records; runs at two speeds are refused."""
import contextlib
import glob
import io
import os
import shutil
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import plot_panels  # noqa: E402
from drum_tables import box_grid, depth_where_deformation_falls_below  # noqa: E402

RECORDS = sorted(glob.glob(os.path.join(HERE, "lite_records", "*_w33.69_lite.h5")))


class BoxGridTest(unittest.TestCase):
    def test_values_land_in_their_cells_and_missing_boxes_are_nan(self):
        # Shuffled rows, one box (x = 1, z = 2) absent: value = 10 z + x.
        xs, zs = np.meshgrid([-1.0, 0.0, 1.0], [0.0, 1.0, 2.0], indexing="ij")
        x, z = xs.ravel(), zs.ravel()
        keep = ~((x == 1.0) & (z == 2.0))
        order = np.random.default_rng(3).permutation(np.count_nonzero(keep))
        boxes = {"x_over_d": x[keep][order], "z_over_d": z[keep][order]}
        boxes["v"] = 10.0 * boxes["z_over_d"] + boxes["x_over_d"]
        grid_x, grid_z, grid = box_grid(boxes, "v")
        np.testing.assert_array_equal(grid_x, [-1.0, 0.0, 1.0])
        np.testing.assert_array_equal(grid_z, [0.0, 1.0, 2.0])
        self.assertEqual(grid.shape, (3, 3))
        self.assertTrue(np.isnan(grid[2, 2]))
        grid[2, 2] = 21.0
        np.testing.assert_array_equal(grid, 10.0 * grid_z[:, None] + grid_x[None, :])


class UnitDeformationTest(unittest.TestCase):
    PROFILES = {"z_over_d": np.arange(0.0, 10.0),
                # Grazing beads above the surface read low; then 2^(5 - z) below it.
                "local_deformation": np.array([0.1, 0.2] + [2.0 ** (5 - z) for z in range(2, 10)])}

    def test_first_depth_under_the_threshold_below_the_surface(self):
        results = {"z_surf_diameters": 1.5}
        self.assertEqual(depth_where_deformation_falls_below(self.PROFILES, results), 6.0)
        self.assertEqual(depth_where_deformation_falls_below(self.PROFILES, results, 0.3), 7.0)

    def test_never_under_the_threshold(self):
        results = {"z_surf_diameters": 1.5}
        self.assertIsNone(depth_where_deformation_falls_below(self.PROFILES, results, 1e-6))


class OrderTest(unittest.TestCase):
    def test_thesis_order(self):
        names = ["out/drum_w21_mu0.8_w33.69_lite", "drum_periodic_w33.69_lite",
                 "drum_w21_mu0.2_w33.69_lite", "other_run", "drum_w10_mu0.4_w33.69_lite"]
        ordered = sorted(names, key=lambda n: plot_panels.case_of(n)[1])
        self.assertEqual([plot_panels.case_of(n)[0] for n in ordered],
                         ["w10_mu0.4", "periodic", "w21_mu0.2", "w21_mu0.8", "other_run"])


class FigureTest(unittest.TestCase):
    def setUp(self):
        self.assertTrue(RECORDS, "no 33.69 deg/s lite records")
        self.dir = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_draws_the_records(self):
        out = os.path.join(self.dir, "panels.png")
        with contextlib.redirect_stdout(io.StringIO()) as printed:
            plot_panels.main(RECORDS + ["--out=" + out])
        self.assertGreater(os.path.getsize(out), 10000)
        self.assertIn("periodic", printed.getvalue())

    def test_refuses_two_speeds(self):
        # A copy of one record, relabelled as a run at 11.23 deg/s.
        stem = RECORDS[0][:-3]
        copy = os.path.join(self.dir, "drum_periodic_w11.23_lite")
        for path in glob.glob(stem + ".*"):
            shutil.copy(path, copy + path[len(stem):])
        with h5py.File(copy + ".h5", "r+") as f:
            f["results"]["paper_speed_deg_per_s"][()] = 11.23
        with self.assertRaises(SystemExit) as refused:
            plot_panels.main([RECORDS[0], copy + ".h5",
                              "--out=" + os.path.join(self.dir, "p.png")])
        self.assertIn("11.23, 33.69", str(refused.exception.code))

    def test_out_must_be_a_png(self):
        with self.assertRaises(SystemExit) as refused:
            plot_panels.main(RECORDS + ["--out=" + os.path.join(self.dir, "p.pdf")])
        self.assertIn("--out", str(refused.exception.code))


if __name__ == "__main__":
    unittest.main()
