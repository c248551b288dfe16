#!/usr/bin/python3
"""mu_i_cut.py on profiles whose μ(I) is known exactly above z_2 and departs from it below."""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mu_i_cut  # noqa: E402

LAYERS = {"z_surf_diameters": 2.0, "z_2_diameters": 10.0, "z_th_diameters": 20.0}
MU_S, B = 0.4, 0.8


def profiles():
    """z = 0..30 d̄, I = 0.5 exp(−z/3). μ = μ_s + b I down to z_2 and 0.25 below it, like the
    side walls' unloading of the narrow drum. Off the line but outside the fit rule: z = 1
    (above z_surf, I set to 0.28) and z = 3 (I set to 0.35, above the dilute-gas limit); z = 5
    has no μ."""
    z = np.arange(0.0, 31.0)
    inertial = 0.5 * np.exp(-z / 3.0)
    mu = np.where(z <= LAYERS["z_2_diameters"], MU_S + B * inertial, 0.25)
    inertial[z == 1], mu[z == 1] = 0.28, 0.9
    inertial[z == 3], mu[z == 3] = 0.35, 0.9
    mu[z == 5] = np.nan
    return {"z_over_d": z, "inertial_number": inertial, "friction_ratio": mu}


def straight_line(x, y):
    """Intercept, slope and their standard errors in closed form."""
    n, x_mean = x.size, x.mean()
    sxx = np.sum((x - x_mean) ** 2)
    slope = np.sum((x - x_mean) * (y - y.mean())) / sxx
    intercept = y.mean() - slope * x_mean
    s2 = np.sum((y - intercept - slope * x) ** 2) / (n - 2)
    return intercept, slope, np.sqrt(s2 * (1.0 / n + x_mean ** 2 / sxx)), np.sqrt(s2 / sxx)


class FitTest(unittest.TestCase):
    def test_cut_at_z_2_recovers_the_line(self):
        inertial, mu = mu_i_cut.fit_points(profiles(), LAYERS, "z_2")
        self.assertEqual(inertial.size, 7)  # z = 2 .. 10 less z = 3 and 5
        fits = mu_i_cut.fit_mu_i(inertial, mu)
        self.assertAlmostEqual(fits["mu_s"][0], MU_S, places=12)
        self.assertAlmostEqual(fits["b"][0], B, places=12)
        self.assertLess(fits["b"][1], 1e-12)

    def test_a_depth_cut_equals_the_named_one(self):
        named = mu_i_cut.fit_points(profiles(), LAYERS, "z_2")
        depth = mu_i_cut.fit_points(profiles(), LAYERS, 10.0)
        np.testing.assert_array_equal(named[0], depth[0])

    def test_cut_at_z_th_takes_the_deeper_points_with_their_scatter(self):
        inertial, mu = mu_i_cut.fit_points(profiles(), LAYERS, "z_th")
        self.assertEqual(inertial.size, 17)
        fits = mu_i_cut.fit_mu_i(inertial, mu)
        intercept, slope, intercept_error, slope_error = straight_line(inertial, mu)
        self.assertAlmostEqual(fits["mu_s"][0], intercept, places=12)
        self.assertAlmostEqual(fits["b"][0], slope, places=12)
        self.assertAlmostEqual(fits["mu_s"][1], intercept_error, places=12)
        self.assertAlmostEqual(fits["b"][1], slope_error, places=12)
        # The unloaded points pull μ_s down and steepen the line.
        self.assertLess(fits["mu_s"][0], MU_S - 0.05)
        self.assertGreater(fits["b"][0], B)

    def test_non_linear_law_with_the_thesis_i_0(self):
        inertial = np.geomspace(1e-3, 0.3, 12)
        mu = 0.41 + (0.76 - 0.41) / (1.0 + mu_i_cut.THESIS_I_0 / inertial)
        fits = mu_i_cut.fit_mu_i(inertial, mu)
        self.assertAlmostEqual(fits["mu_1"][0], 0.41, places=12)
        self.assertAlmostEqual(fits["mu_2"][0], 0.76, places=12)

    def test_inertial_number_at_is_exact_on_an_exponential(self):
        # Log-linear interpolation reproduces I = 0.5 exp(−z/3) on and between the rows, also
        # across a row without a value.
        table = profiles()
        table["inertial_number"][table["z_over_d"] == 12] = np.nan
        for depth in (10.0, 10.5, 12.5, 30.0):
            self.assertAlmostEqual(mu_i_cut.inertial_number_at(table, depth) /
                                   (0.5 * np.exp(-depth / 3.0)), 1.0, places=12)
        self.assertIsNone(mu_i_cut.inertial_number_at(table, 30.5))
        self.assertIsNone(mu_i_cut.inertial_number_at(table, -0.5))
        table["inertial_number"][table["z_over_d"] == 21] = 0.0
        self.assertIsNone(mu_i_cut.inertial_number_at(table, 20.5))

    def test_too_few_points(self):
        self.assertEqual(mu_i_cut.fit_mu_i(np.array([0.1, 0.2]), np.array([0.5, 0.6])), {})


class CommandLineTest(unittest.TestCase):
    def write_run(self, directory, stem):
        with h5py.File(os.path.join(directory, stem + ".h5"), "w") as f:
            for key, value in LAYERS.items():
                f.create_dataset("results/" + key, data=value)
        table = profiles()
        with open(os.path.join(directory, stem + ".profiles.csv"), "w") as out:
            out.write(",".join(table) + "\n")
            for row in zip(*table.values()):
                out.write(",".join("" if np.isnan(v) else "%.17g" % v for v in row) + "\n")
        return os.path.join(directory, stem + ".h5")

    def run_main(self, args):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            mu_i_cut.main(args)
        return out.getvalue()

    def test_each_run_and_the_pool(self):
        with tempfile.TemporaryDirectory() as directory:
            runs = [self.write_run(directory, "a"), self.write_run(directory, "b")]
            printed = self.run_main(runs + ["--cut=z_2"])
        self.assertIn("z_surf 2.0 .. z_2 = 10.0 d, I there 0.0178", printed)  # 0.5 exp(−10/3)
        self.assertEqual(printed.count("mu_s 0.400 +- 0.000, b 0.800 +- 0.000"), 3)
        self.assertIn("pooled over 2 runs", printed)
        self.assertIn("14 points", printed)

    def test_default_cut_is_z_th(self):
        with tempfile.TemporaryDirectory() as directory:
            printed = self.run_main([self.write_run(directory, "a")])
        self.assertIn(".. z_th = 20.0 d, I there 0.000636", printed)  # 0.5 exp(−20/3)
        self.assertNotIn("pooled", printed)

    def test_bad_flags_are_refused(self):
        for args, named in [(["--layers=x.h5"], "--cut=z_th|z_2"),
                            (["--cut=z_3", "x.h5"], "--cut=z_3"),
                            (["--cut=-2", "x.h5"], "depth > 0"),
                            (["--cut=inf", "x.h5"], "--cut=inf")]:
            with self.assertRaises(SystemExit) as refused:
                mu_i_cut.main(args)
            self.assertIn(named, str(refused.exception.code))


if __name__ == "__main__":
    unittest.main()
