#!/usr/bin/python3
"""alpha_columns.py on a box field whose column means are known exactly."""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import alpha_columns  # noqa: E402

LAYERS = {"z_surf_diameters": 1.0, "z_1_diameters": 5.0, "z_th_diameters": 12.0}


def box_field():
    """Columns x = -3..4 d, rows z = 0..20 d. α = z (deg) in the centre, + 10 deg in the two
    outermost columns, + 0.5·x elsewhere; the box at (x = 0, z = 8) has no value."""
    xs, zs = np.meshgrid(np.arange(-3.0, 5.0), np.arange(0.0, 21.0), indexing="ij")
    x, z = xs.ravel(), zs.ravel()
    alpha = z + 0.5 * x
    alpha[(x == -3) | (x == 4)] = z[(x == -3) | (x == 4)] + 10.0
    alpha[(x == 0) & (z == 8)] = np.nan
    return {"x_over_d": x, "z_over_d": z, "alpha_deg": alpha}


class SummariseTest(unittest.TestCase):
    def test_bands_columns_centre_and_walls(self):
        flowing, dense, both = alpha_columns.summarise(box_field(), LAYERS)
        # Flowing band z = 1..5: mean z = 3.
        self.assertAlmostEqual(flowing["columns"][-2.0], 3.0 - 1.0)
        self.assertAlmostEqual(flowing["columns"][4.0], 13.0)
        self.assertAlmostEqual(flowing["centre"], 3.0)  # x = -1, 0, 1: the 0.5 x cancel
        self.assertAlmostEqual(flowing["walls"], 13.0)
        self.assertAlmostEqual(flowing["largest_wall_box"], 15.0)
        self.assertEqual(flowing["wall_columns"], [-3.0, 4.0])
        # Dense band z = 5..12, the empty box at (0, 8) left out: column 0 has mean
        # (5+6+7+9+10+11+12)/7.
        self.assertAlmostEqual(dense["columns"][0.0], 60.0 / 7.0)
        self.assertAlmostEqual(dense["columns"][1.0], 8.5 + 0.5)
        # The centre mean is over boxes: 8 + 8 + 7 of them.
        expected_centre = ((8.5 - 0.5) * 8 + 60.0 + (8.5 + 0.5) * 8) / 23.0
        self.assertAlmostEqual(dense["centre"], expected_centre)
        self.assertAlmostEqual(both["walls"], 6.5 + 10.0)
        self.assertAlmostEqual(both["largest_wall_box"], 22.0)

    def test_a_band_without_boxes_reads_nan(self):
        layers = dict(LAYERS, z_surf_diameters=30.0, z_1_diameters=40.0)
        flowing = alpha_columns.summarise(box_field(), layers)[0]
        self.assertTrue(np.isnan(flowing["centre"]))
        self.assertTrue(np.isnan(flowing["largest_wall_box"]))


class CommandLineTest(unittest.TestCase):
    def write_run(self, directory, stem, layers, boxes):
        with h5py.File(os.path.join(directory, stem + ".h5"), "w") as f:
            for key, value in layers.items():
                f.create_dataset("results/" + key, data=value)
        if boxes is not None:
            with open(os.path.join(directory, stem + ".boxes.csv"), "w") as table:
                table.write("x_over_d,z_over_d,alpha_deg\n")
                for x, z, a in zip(boxes["x_over_d"], boxes["z_over_d"], boxes["alpha_deg"]):
                    table.write("%g,%g,%s\n" % (x, z, "" if np.isnan(a) else "%.17g" % a))
        return os.path.join(directory, stem + ".h5")

    def test_layers_from_another_run(self):
        with tempfile.TemporaryDirectory() as directory:
            run = self.write_run(directory, "box1", dict(LAYERS, z_1_diameters=2.0), box_field())
            layers = self.write_run(directory, "own", LAYERS, None)
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                alpha_columns.main([run, "--layers_from=" + layers])
            # With the other run's z_1 = 5 the flowing band's wall columns read 13.0.
            self.assertIn("z_1 5.0", out.getvalue())
            self.assertIn("wall columns 13.0 deg", out.getvalue())

    def test_unknown_flag_is_refused(self):
        with self.assertRaises(SystemExit) as refused:
            alpha_columns.main(["--layers=x.h5"])
        self.assertIn("--layers_from", str(refused.exception.code))


if __name__ == "__main__":
    unittest.main()
