#!/usr/bin/python3
"""The sweep's config variants: exactly the requested field changes, anything ambiguous refused."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import column_collapse_sweep as sweep  # noqa: E402

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs", "column_collapse_paper.pbtxt")


class VariantTest(unittest.TestCase):
    def setUp(self):
        with open(CONFIG) as config:
            self.text = config.read()

    def test_changes_only_the_field_the_seed_and_the_output(self):
        out = sweep.variant(self.text, "rolling_friction", 0.12, 7, "x.h5")
        self.assertIn("default_pair { sliding_friction: 0.4 rolling_friction: 0.12 restitution: 0.82 }", out)
        self.assertIn("\nseed: 7\n", out)
        self.assertIn('path: "x.h5"', out)
        changed = [(a, b) for a, b in zip(self.text.splitlines(), out.splitlines()) if a != b]
        self.assertEqual(len(changed), 3, changed)
        self.assertEqual(len(self.text.splitlines()), len(out.splitlines()))

    def test_each_parameter_is_a_default_pair_field(self):
        for parameter in sweep.PARAMETERS:
            out = sweep.variant(self.text, parameter, 0.25, 1, "x.h5")
            self.assertIn("%s: 0.25" % parameter, out)

    def test_refuses_a_config_without_the_field(self):
        text = self.text.replace("rolling_friction: 0.07 ", "")
        with self.assertRaises(SystemExit):
            sweep.variant(text, "rolling_friction", 0.1, 1, "x.h5")

    def test_reads_the_study_summary(self):
        path = os.path.join(os.environ.get("TEST_TMPDIR", "/tmp"), "summary.log")
        with open(path, "w") as log:
            log.write("study column_collapse\n  angle_of_repose_deg                      11.0321\n"
                      "  pile_height_m                            0.009\n  wrote x.h5\n")
        self.assertEqual(sweep.read_results(path), {"angle_of_repose_deg": 11.0321, "pile_height_m": 0.009})


class SummarizeTest(unittest.TestCase):
    def test_rows_hold_means_spread_failures_and_halves(self):
        def run(angle, lower, upper):
            return {"angle_of_repose_deg": angle, "pile_height_m": 0.01,
                    "angle_of_repose_lower_half_deg": lower, "angle_of_repose_upper_half_deg": upper}
        results = [(0.07, 1, run(11.0, 9.0, 13.0)), (0.07, 2, run(12.0, 10.0, 14.0)),
                   (0.2, 1, run(14.0, 12.0, 16.0)), (0.2, 2, {"error": "left the domain"})]
        rows = sweep.summarize([0.2, 0.07], results)
        self.assertEqual([r["value"] for r in rows], [0.07, 0.2])  # increasing, for the figure
        self.assertEqual([r["runs"] for r in rows], [2, 1])
        self.assertEqual([r["failed"] for r in rows], [0, 1])
        self.assertAlmostEqual(rows[0]["mean"], 11.5)
        self.assertAlmostEqual(rows[0]["sd"], 0.5 ** 0.5)
        self.assertAlmostEqual(rows[0]["lower_half"], 9.5)
        self.assertAlmostEqual(rows[0]["upper_half"], 13.5)
        self.assertTrue(rows[1]["sd"] != rows[1]["sd"])  # one run: no spread (NaN)

    def test_halves_are_nan_when_a_run_does_not_report_them(self):
        results = [(0.07, 1, {"angle_of_repose_deg": 9.0, "pile_height_m": 0.003})]
        row = sweep.summarize([0.07], results)[0]
        self.assertEqual(row["mean"], 9.0)
        self.assertTrue(row["upper_half"] != row["upper_half"])


if __name__ == "__main__":
    unittest.main()
