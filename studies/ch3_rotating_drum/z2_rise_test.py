#!/usr/bin/python3
"""z2_rise.py on δθ profiles whose rise depth is known in closed form, and on a kept record."""
import contextlib
import glob
import io
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import z2_rise  # noqa: E402

Z = np.arange(0.0, 31.0)


def ramp(start, slope, floor=10.0):
    """δθ = floor down to `start`, then rising by `slope` degrees per d̄, with a steep
    collisional top (z < 3) the floor search must skip (it lies above z_surf = 3)."""
    delta_theta = np.where(Z <= start, floor, floor + slope * (Z - start))
    delta_theta[Z < 3] = 20.0
    return delta_theta


class RiseDepthTest(unittest.TestCase):
    def test_linear_ramp(self):
        # A line is its own three-row mean away from the kink, so a 1.5° rise on a 1°/d̄ ramp
        # from 14 d̄ is reached at 15.5 d̄ (smoothed rows 15: 11.0°, 16: 12.0°).
        depth, floor = z2_rise.rise_depth(Z, ramp(14.0, 1.0), 3.0, 20.0, 1.5)
        self.assertAlmostEqual(floor, 10.0, places=12)
        self.assertAlmostEqual(depth, 15.5, places=12)

    def test_gentler_ramp_reads_deeper(self):
        # 0.5°/d̄: 3° above the floor lies 6 d̄ below the kink; the kink's smoothing (row 14
        # reads 10.1667°) does not reach that far.
        depth, _ = z2_rise.rise_depth(Z, ramp(14.0, 0.5), 3.0, 20.0, 3.0)
        self.assertAlmostEqual(depth, 20.0, places=12)

    def test_alternating_noise_on_the_plateau_moves_it_a_sixth_of_a_row(self):
        # ±0.3° row to row on the plateau (+ at even depths) averages to 9.9° or 10.1° over
        # three rows, so the floor is 9.9° and the level 11.4°. Smoothed row 15 reads
        # (10.3 + 11 + 12) / 3 = 11.1° and row 16 12.0°: the level lies 0.3 / 0.9 of a row
        # below 15 d̄, a sixth of a row above the noiseless 15.5 d̄.
        noisy = ramp(14.0, 1.0)
        plateau = (Z >= 3) & (Z <= 14)
        noisy[plateau] += np.where(Z[plateau] % 2 == 0, 0.3, -0.3)
        depth, floor = z2_rise.rise_depth(Z, noisy, 3.0, 20.0, 1.5)
        self.assertAlmostEqual(floor, 9.9, places=12)
        self.assertAlmostEqual(depth, 15.0 + 0.3 / 0.9, places=12)

    def test_no_rise_and_no_dense_rows(self):
        flat = np.full(Z.size, 10.0)
        depth, floor = z2_rise.rise_depth(Z, flat, 3.0, 20.0, 1.5)
        self.assertTrue(np.isnan(depth))
        self.assertAlmostEqual(floor, 10.0, places=12)
        depth, floor = z2_rise.rise_depth(Z, flat, 40.0, 50.0, 1.5)
        self.assertTrue(np.isnan(depth) and np.isnan(floor))

    def test_rows_without_delta_theta_are_skipped(self):
        with_gap = ramp(14.0, 1.0)
        with_gap[8] = np.nan
        depth, _ = z2_rise.rise_depth(Z, with_gap, 3.0, 20.0, 1.5)
        self.assertAlmostEqual(depth, 15.5, places=12)

    def test_bad_rise_is_refused_by_name(self):
        for text in ("0", "-1", "abc", "inf"):
            with self.subTest(rise=text), self.assertRaises(SystemExit) as refused:
                z2_rise.parse_rise(text)
            self.assertIn("--rise=%s" % text, str(refused.exception))

    def test_slope_per_decade_in_closed_form(self):
        # Speeds 1, 10, 100: x = 0, 1, 2. On y = 3 + 2x the line is exact (error 0); on y = 0,
        # 1, 3 the slope is Σ dx dy / Σ dx² = 3 / 2, the residuals 1/6, −1/3, 1/6, and the
        # error √(SSR / (n − 2) / Σ dx²) = √((1/6) / 1 / 2) = √(1/12).
        slope, error = z2_rise.slope_per_decade([1.0, 10.0, 100.0], [3.0, 5.0, 7.0])
        self.assertAlmostEqual(slope, 2.0, places=12)
        self.assertAlmostEqual(error, 0.0, places=12)
        slope, error = z2_rise.slope_per_decade([1.0, 10.0, 100.0], [0.0, 1.0, 3.0])
        self.assertAlmostEqual(slope, 1.5, places=12)
        self.assertAlmostEqual(error, (1.0 / 12.0) ** 0.5, places=12)

    def test_case_label_is_drum_sweeps(self):
        # drum_sweep_test's CaseLabelDropsOnlyTheSpeedAndTheSeed cases, as paths of run files.
        for stem, case in (
                ("drum_periodic_w33.69_ci", "drum_periodic_ci"),
                ("drum_w21_mu0.4_w02.59_lite", "drum_w21_mu0.4_lite"),
                ("drum_w10_mu0.4_w67.38", "drum_w10_mu0.4"),
                ("column_collapse", "column_collapse"),
                ("drum_w21_mu0.4_mur0.05_w02.59_lite", "drum_w21_mu0.4_mur0.05_lite"),
                ("drum_w10_mu0.4_w67.", "drum_w10_mu0.4_w67."),
                ("drum_periodic_w67.38_lite_seed2", "drum_periodic_lite"),
                ("drum_periodic_w67.38_seed12_lite", "drum_periodic_lite"),
                ("drum_periodic_w67.38_lite_seed", "drum_periodic_lite_seed"),
                ("drum_periodic_w67.38_lite_seedless", "drum_periodic_lite_seedless"),
                ("drum_w21_mu0.2_w05.73_lite_fill2", "drum_w21_mu0.2_lite"),
                ("drum_w21_mu0.2_w05.73_fill3_lite_seed2", "drum_w21_mu0.2_lite_seed2"),
                ("drum_w21_mu0.2_w05.73_lite_fill", "drum_w21_mu0.2_lite_fill"),
                ("drum_w21_mu0.2_w05.73_lite_filled", "drum_w21_mu0.2_lite_filled")):
            with self.subTest(stem=stem):
                self.assertEqual(z2_rise.case_label("/some/dir/%s.h5" % stem), case)

    def test_speed_series_groups_cases_and_skips_one_speed(self):
        # Case a: h_f by rise 9, 10, 11 d̄ at 1, 10, 100 °/s (1 d̄ per decade), the fit's 8, 10,
        # 12; its seed copy at 10 °/s joins it. Case b has three runs at one speed and case c
        # two speeds but two runs, as few as drum_sweep fits: both are left out.
        readings = [("a_w1.0_lite.h5", 1.0, 9.0, 8.0), ("a_w10.0_lite.h5", 10.0, 10.0, 10.0),
                    ("a_w10.0_lite_seed2.h5", 10.0, 10.0, 10.0),
                    ("a_w100.0_lite.h5", 100.0, 11.0, 12.0)]
        readings += [("b_w10.0_lite_seed%d.h5" % k, 10.0, 5.0, 5.0) for k in (1, 2, 3)]
        readings += [("c_w1.0.h5", 1.0, 5.0, 5.0), ("c_w10.0.h5", 10.0, 6.0, 6.0)]
        series = z2_rise.speed_series(readings)
        self.assertEqual(list(series), ["a_lite"])
        count, speeds, (rise_slope, rise_error), (fit_slope, _) = series["a_lite"]
        self.assertEqual((count, speeds), (4, 3))
        self.assertAlmostEqual(rise_slope, 1.0, places=12)
        self.assertAlmostEqual(rise_error, 0.0, places=12)
        self.assertAlmostEqual(fit_slope, 2.0, places=12)

    def test_prints_every_kept_record(self):
        records = sorted(glob.glob(os.path.join(HERE, "lite_records", "*.h5")))
        self.assertTrue(records)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            z2_rise.main(records)
        lines = out.getvalue().splitlines()
        series = z2_rise.speed_series(
            [z2_rise.series_point(r, z2_rise.read_run(r, 1.5)) for r in records])
        self.assertIn("drum_w21_mu0.4_lite", series)
        self.assertEqual(len(lines), len(records) + len(series))
        for line in lines[:len(records)]:
            self.assertRegex(line, r"z_2 by a 1\.50 deg rise \d+\.\d\d d")
        for line in lines[len(records):]:
            self.assertRegex(line, r"h_f by a 1\.50 deg rise [+-]\d+\.\d\d.* per decade")


if __name__ == "__main__":
    unittest.main()
