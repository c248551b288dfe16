#!/usr/bin/python3
"""phi_i.py on profiles whose φ(I) is known in closed form, and on the kept records."""
import contextlib
import glob
import io
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import phi_i  # noqa: E402

Z = np.arange(-2.0, 30.0)


def profile():
    """I = 0.3 · 10^(−z/5) below z = 0 (a decade every 5 d̄) and φ = 0.58 − 0.01 log₁₀(I/0.1),
    linear in log I, so interpolation in log I is exact; above the surface (z < 0) dilute rows
    with a larger I that the branch must not start from."""
    inertial = 0.3 * 10.0 ** (-Z / 5.0)
    phi = 0.58 - 0.01 * np.log10(inertial / 0.1)
    phi[Z < 0] = 0.05
    return inertial, phi


class PhiAtInertialNumberTest(unittest.TestCase):
    def test_log_linear_profile_is_read_exactly(self):
        inertial, phi = profile()
        log_i, branch_phi = phi_i.falling_branch(Z, inertial, phi, 0.0)
        values = phi_i.phi_at(log_i, branch_phi, [1e-3, 1e-2, 0.1])
        for level, value in zip([1e-3, 1e-2, 0.1], values):
            self.assertAlmostEqual(value, 0.58 - 0.01 * np.log10(level / 0.1), places=12)

    def test_branch_ends_where_i_stops_falling(self):
        # From z = 10 d̄ on I rises again (creep-layer noise): I there is 3·10⁻³, so 10⁻³
        # (z ≈ 12.4 d̄ on the clean profile) is off the branch, 10⁻² (z ≈ 7.4 d̄) is on it.
        inertial, phi = profile()
        inertial[Z > 10] = inertial[Z == 10] * 2.0
        log_i, branch_phi = phi_i.falling_branch(Z, inertial, phi, 0.0)
        low, high = phi_i.phi_at(log_i, branch_phi, [1e-3, 1e-2])
        self.assertTrue(np.isnan(low))
        self.assertAlmostEqual(high, 0.59, places=12)

    def test_rows_without_values_are_skipped_not_breaks(self):
        inertial, phi = profile()
        inertial[Z == 5] = np.nan
        phi[Z == 6] = np.nan
        log_i, branch_phi = phi_i.falling_branch(Z, inertial, phi, 0.0)
        (value,) = phi_i.phi_at(log_i, branch_phi, [1e-3])
        self.assertAlmostEqual(value, 0.60, places=12)

    def test_surface_excludes_the_dilute_rows(self):
        # Started at z = −2 the dilute rows (I larger, φ 0.05) would join the branch.
        inertial, phi = profile()
        inertial[Z < 0] = 10.0
        log_i, branch_phi = phi_i.falling_branch(Z, inertial, phi, 0.0)
        self.assertAlmostEqual(10.0 ** log_i[0], 0.3, places=12)
        self.assertTrue(np.all(branch_phi > 0.5))

    def test_bad_levels_are_refused_by_name(self):
        for text in ("0.1,0.01", "0,0.1", "abc", "1e-3,,0.1", "-1", "inf"):
            with self.subTest(levels=text), self.assertRaises(SystemExit) as refused:
                phi_i.parse_levels(text)
            self.assertIn("--levels=%s" % text, str(refused.exception))
        self.assertEqual(phi_i.parse_levels("1e-3,0.1"), [1e-3, 0.1])

    def test_prints_every_kept_record_and_the_spread(self):
        records = sorted(glob.glob(os.path.join(HERE, "lite_records", "*.h5")))
        self.assertGreater(len(records), 1)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            phi_i.main(records)
        lines = out.getvalue().splitlines()
        self.assertEqual(len(lines), 1 + len(records) + 2)
        self.assertTrue(lines[-2].startswith("mean") and lines[-1].startswith("sd (n - 1)"))
        for line in lines[1:-2]:
            values = [float(v) for v in line.split()[1:]]
            self.assertEqual(len(values), len(phi_i.DEFAULT_LEVELS))
            self.assertTrue(all(0.4 < v < 0.7 for v in values), line)


class ColumnsTest(unittest.TestCase):
    def test_columns_average_only_the_boxes_in_their_range(self):
        # Four columns x = −1, 0, 1, 2 d̄ on the log-linear profile; the wall column x = 2 d̄
        # reads φ 0.05 lower and has an empty box at z = 4 d̄, which is skipped, not read as 0.
        inertial, phi = profile()
        xs = np.repeat([-1.0, 0.0, 1.0, 2.0], Z.size)
        boxes = {"x_over_d": xs, "z_over_d": np.tile(Z, 4),
                 "inertial_number": np.tile(inertial, 4),
                 "volume_fraction": np.concatenate([phi, phi, phi, phi - 0.05])}
        boxes["volume_fraction"][(xs == 2.0) & (boxes["z_over_d"] == 4.0)] = np.nan
        for columns, offset in (((-1.0, 1.0), 0.0), ((2.0, 2.0), -0.05), ((-5.0, 5.0), -0.0125)):
            with self.subTest(columns=columns):
                z, rows_i, rows_phi = phi_i.column_profile(boxes, columns)
                np.testing.assert_array_equal(z, Z)
                np.testing.assert_allclose(rows_i, inertial, rtol=1e-15)
                expected = phi + offset
                if columns == (-5.0, 5.0):
                    expected[Z == 4.0] = phi[Z == 4.0]  # three columns there, all interior
                if columns == (2.0, 2.0):
                    expected[Z == 4.0] = np.nan  # its one box there is empty
                np.testing.assert_allclose(rows_phi, expected, atol=1e-15)
        self.assertIsNone(phi_i.column_profile(boxes, (3.0, 4.0)))

    def test_every_column_is_the_width_average_of_each_record(self):
        # The engine's drum-width average is the mean over the boxes of a row: read over all
        # columns, the boxes give each kept record's profile reading to round-off.
        records = sorted(glob.glob(os.path.join(HERE, "lite_records", "*.h5")))
        self.assertGreater(len(records), 1)
        for record in records:
            with self.subTest(record=os.path.basename(record)):
                whole = phi_i.read_run(record, phi_i.DEFAULT_LEVELS)
                columns = phi_i.read_run(record, phi_i.DEFAULT_LEVELS, (-100.0, 100.0))
                np.testing.assert_allclose(columns, whole, atol=1e-12)

    def test_bad_columns_are_refused_by_name(self):
        for text in ("1,-1", "1", "a,b", "0,inf", "1,2,3"):
            with self.subTest(columns=text), self.assertRaises(SystemExit) as refused:
                phi_i.parse_columns(text)
            self.assertIn("--columns=%s" % text, str(refused.exception))
        self.assertEqual(phi_i.parse_columns("-1,1"), [-1.0, 1.0])
        with self.assertRaises(SystemExit) as refused:
            phi_i.main(["--columns=1,-1", "any.h5"])
        self.assertIn("--columns=1,-1", str(refused.exception))


if __name__ == "__main__":
    unittest.main()
