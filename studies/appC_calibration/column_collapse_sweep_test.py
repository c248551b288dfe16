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


if __name__ == "__main__":
    unittest.main()
