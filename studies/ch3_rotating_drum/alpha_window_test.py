#!/usr/bin/python3
"""alpha_window.py: its bracket on sampled noisy tensors whose true α is known, its bands against
drum_observables's α on the kept records, its premise on the records' kept blocks, and a run
with block files written here."""
import contextlib
import csv
import glob
import io
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import alpha_window  # noqa: E402
from drum_tables import kept_blocks, read_csv, read_results  # noqa: E402

RECORDS = sorted(glob.glob(os.path.join(HERE, "lite_records", "*.h5")))

# Simple shear in the xz plane, the drum's flow: major axis at 45° between x and z.
SHEAR_RATE_DEVIATOR = np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])


def rotation_about_y(angle_rad):
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def major_axes(tensors):
    """As analysis/stress/codirectionality.cc: the symmetric deviator's top eigenvector."""
    symmetric = 0.5 * (tensors + np.swapaxes(tensors, 1, 2))
    trace = np.trace(symmetric, axis1=1, axis2=2)
    deviators = symmetric - trace[:, None, None] / 3.0 * np.eye(3)
    return np.linalg.eigh(deviators)[1][:, :, 2]


def mean_misalignment_deg(true_alpha_deg, noise, rng, samples=40000):
    """Mean angle between the major axes of a stress deviator turned by true_alpha_deg from the
    shear rate's and the rate's own, both with i.i.d. Gaussian noise of sd `noise` (in units of
    the deviators' size) on every component: a box's time average over a window T has
    noise ∝ T^-1/2."""
    turn = rotation_about_y(np.radians(true_alpha_deg))
    stress = turn @ SHEAR_RATE_DEVIATOR @ turn.T
    stress_axes = major_axes(stress + noise * rng.normal(size=(samples, 3, 3)))
    rate_axes = major_axes(SHEAR_RATE_DEVIATOR + noise * rng.normal(size=(samples, 3, 3)))
    cosine = np.clip(np.abs(np.sum(stress_axes * rate_axes, axis=1)), 0.0, 1.0)
    return float(np.degrees(np.mean(np.arccos(cosine))))


class BracketOnSampledTensorsTest(unittest.TestCase):
    # The sampled means carry ~0.03° of noise at 40,000 samples; the lower bound multiplies it
    # by about 1/(√2 − 1) ≈ 2.4 per reading, so 0.25° covers both readings at several sd.
    TOLERANCE_DEG = 0.25

    def test_bracket_holds_below_saturation(self):
        rng = np.random.default_rng(11)
        # Noise up to the level where a 0° field reads 21° over the half window; the larger
        # true angles only to where their half window stays below 30°, the claimed regime.
        cases = [(true_alpha, noise) for true_alpha in (0.0, 2.0, 5.0, 10.0)
                 for noise in (0.01, 0.03, 0.06, 0.12)]
        cases += [(20.0, 0.01), (20.0, 0.03), (20.0, 0.06), (28.0, 0.01), (28.0, 0.03)]
        for true_alpha, noise in cases:
            with self.subTest(true_alpha=true_alpha, noise=noise):
                full = mean_misalignment_deg(true_alpha, noise, rng)
                half = mean_misalignment_deg(true_alpha, noise * np.sqrt(2.0), rng)
                self.assertLess(half, 30.0)
                self.assertGreaterEqual(full, true_alpha - self.TOLERANCE_DEG)
                self.assertLessEqual(alpha_window.lower_bound(5.0, full, 2.5, half),
                                     true_alpha + self.TOLERANCE_DEG)

    def test_bracket_is_narrow_where_noise_is_small(self):
        rng = np.random.default_rng(12)
        full = mean_misalignment_deg(10.0, 0.01, rng)
        half = mean_misalignment_deg(10.0, 0.01 * np.sqrt(2.0), rng)
        self.assertLess(full - alpha_window.lower_bound(5.0, full, 2.5, half), 0.5)

    def test_lower_bound_fails_at_saturation(self):
        # The limit the guard stands for: with the half window's α past 30°, α(σ) bends over
        # and the line lands above the true α of 0°.
        rng = np.random.default_rng(13)
        full = mean_misalignment_deg(0.0, 0.2, rng)
        half = mean_misalignment_deg(0.0, 0.2 * np.sqrt(2.0), rng)
        self.assertGreater(half, 30.0)
        self.assertGreater(alpha_window.lower_bound(5.0, full, 2.5, half),
                           self.TOLERANCE_DEG)


class LineTest(unittest.TestCase):
    def test_a_reading_linear_in_noise_extrapolates_to_its_intercept(self):
        def alpha(window_s):
            return 3.0 + 2.0 * window_s ** -0.5

        self.assertAlmostEqual(alpha_window.lower_bound(5.0, alpha(5.0), 1.25, alpha(1.25)), 3.0,
                               places=12)
        self.assertAlmostEqual(alpha_window.on_line(5.0, alpha(5.0), 2.5, alpha(2.5), 1.25),
                               alpha(1.25), places=12)


class BandsOnRecordsTest(unittest.TestCase):
    def test_bands_repeat_drum_observables_alpha(self):
        self.assertTrue(RECORDS)
        for record in RECORDS:
            results = read_results(record)
            means = alpha_window.band_means(read_csv(record[:-3] + ".profiles.csv"), results)
            for band, key in (("flowing", "alpha_flowing_deg"), ("creep", "alpha_creep_deg")):
                if key in results:
                    with self.subTest(record=os.path.basename(record), band=band):
                        self.assertAlmostEqual(means[band], results[key], places=9)


class KeptBlocksTest(unittest.TestCase):
    def test_alpha_rises_as_the_window_shortens(self):
        """The bracket's premise: a box's α reads E|θ + σZ| with σ ∝ T^-1/2, which rises with σ,
        so each band's α over the halves lies above the whole window's and over the quarters
        above the halves'. A field that drifted in its window, or blocks from another run,
        could break it."""
        families = 0
        for record in RECORDS:
            blocks = kept_blocks(record)
            if not blocks:
                continue
            families += 1
            layers = read_results(record)
            runs = [record] + [path for paths in blocks.values() for path in paths]
            windows = alpha_window.by_window([alpha_window.reading(run, layers) for run in runs])
            self.assertEqual(len(windows), 1 + len(blocks))
            for band in alpha_window.BANDS:
                with self.subTest(record=os.path.basename(record), band=band):
                    alphas = [alpha[band] for _, alpha, _ in windows]
                    if "alpha_%s_deg" % band not in layers:
                        # The engine leaves out a band with no box (the narrow 67.38 °/s
                        # field's z_th lies below its z_3): no window may read one either.
                        self.assertTrue(all(np.isnan(alphas)), alphas)
                        continue
                    if layers["alpha_%s_deg" % band] >= alpha_window.RANDOM_AXES_MEAN_DEG:
                        # Random axes already over the whole window (the narrow 11.23 °/s
                        # field's creep band, 62.6°): no order to expect, and the guard must
                        # have flagged the shorter window's boxes.
                        _, _, over, counted = alpha_window.brackets(windows)[band]
                        self.assertGreater(over, counted // 2, (over, counted))
                        continue
                    self.assertEqual(alphas, sorted(alphas), "longest window first")
                    self.assertEqual(len(set(alphas)), len(alphas))
                    # The whole window is the upper bound, the engine's own scalar.
                    low, high, _, _ = alpha_window.brackets(windows)[band]
                    self.assertAlmostEqual(high, layers["alpha_%s_deg" % band], places=9)
                    self.assertLess(low, high)
        self.assertGreater(families, 0, "no lite_records/blocks")


LAYERS = {"z_surf_diameters": 1.0, "z_th_diameters": 3.0, "z_3_diameters": 5.0}


def write_run(directory, name, window_s, alpha_by_depth):
    """A run file with the layers and window, and its profile and box tables (one box per row,
    at x = 0)."""
    stem = os.path.join(directory, name)
    with h5py.File(stem + ".h5", "w") as f:
        for key, value in dict(LAYERS, sample_window_s=window_s).items():
            f.create_dataset("results/" + key, data=value)
    for table in ("profiles", "boxes"):
        with open(stem + "." + table + ".csv", "w", newline="") as out:
            writer = csv.writer(out)
            writer.writerow(["x_over_d", "z_over_d", "alpha_deg"])
            for z, alpha in alpha_by_depth.items():
                writer.writerow([0, z, alpha])
    return stem + ".h5"


class MainTest(unittest.TestCase):
    def run_main(self, args):
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            alpha_window.main(args)
        return printed.getvalue()

    def test_blocks_group_by_window_and_bracket(self):
        # α = 2 + 4 T^-1/2 in the flowing rows (z 1..3) and 10 + 4 T^-1/2 below (z 4, 5); the
        # halves are 2.50 and 2.45 s long (blocks end on frames) and join one group.
        def alpha_by_depth(window_s):
            noise = 4.0 * window_s ** -0.5
            return {0: "", 1: 2.0 + noise, 2: 2.0 + noise, 3: 2.0 + noise, 4: 10.0 + noise,
                    5: 10.0 + noise, 6: 50.0}

        with tempfile.TemporaryDirectory() as directory:
            runs = [write_run(directory, name, window_s, alpha_by_depth(window_s))
                    for name, window_s in (("full", 5.0), ("b1of2", 2.5), ("b2of2", 2.45))]
            printed = self.run_main(runs)
        self.assertIn("window  5.000 s (1 file)", printed)
        self.assertIn("window  2.475 s (2 files)", printed)
        # The lower bound: the mean of the halves' α is not exactly on the line at 2.475 s
        # (mean of T^-1/2 is not (mean T)^-1/2), so the intercept sits a hair off 2 and 10.
        self.assertRegex(printed, r"flowing true alpha in \[2\.0\d, 3\.79\] deg \(lower bound holds\)")
        self.assertRegex(printed, r"creep   true alpha in \[10\.0\d, 11\.79\] deg \(lower bound holds\)")
        self.assertNotIn("the line gives", printed)

    def test_guard_names_boxes_past_saturation(self):
        with tempfile.TemporaryDirectory() as directory:
            runs = [write_run(directory, "full", 5.0, {1: 10.0, 4: 20.0}),
                    write_run(directory, "half", 2.5, {1: 12.0, 4: 40.0})]
            printed = self.run_main(runs)
        self.assertIn("flowing true alpha in [5.17, 10.00] deg (lower bound holds)", printed)
        self.assertIn("creep   true alpha in [0.00, 20.00] deg (lower bound not guaranteed: 1 of "
                      "1 boxes read above 25 deg over the shorter window)", printed)

    def test_third_window_is_checked_against_the_line(self):
        with tempfile.TemporaryDirectory() as directory:
            runs = [write_run(directory, "full", 4.0, {1: 3.0, 4: 3.0}),
                    write_run(directory, "half", 1.0, {1: 4.0, 4: 4.0}),
                    write_run(directory, "quarter", 0.25, {1: 6.0, 4: 4.5})]
            printed = self.run_main(runs)
        # The line through (0.5, 3) and (1, 4) gives 6 at T^-1/2 = 2.
        self.assertIn("flowing at 0.250 s the line gives 6.00 deg, read 6.00: above, as convex",
                      printed)
        self.assertIn("creep   at 0.250 s the line gives 6.00 deg, read 4.50: below", printed)

    def test_bad_arguments_are_refused(self):
        with tempfile.TemporaryDirectory() as directory:
            one = write_run(directory, "full", 5.0, {1: 3.0})
            same = write_run(directory, "same", 5.0, {1: 3.0})
            for args, named in (([one], "alpha_window.py <run.h5> <block.h5>"),
                                ([one, same, "--x=1"], "alpha_window.py <run.h5> <block.h5>"),
                                ([one, same], "all files have the same window (5.000 s)")):
                with self.subTest(args=args), self.assertRaises(SystemExit) as refused:
                    self.run_main(args)
                self.assertIn(named, str(refused.exception.code))


if __name__ == "__main__":
    unittest.main()
