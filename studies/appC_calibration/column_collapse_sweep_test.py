#!/usr/bin/python3
"""The sweep's overrides reach the study binary, which accepts each parameter, a field path and
fixed overrides, and refuses a misspelt or out-of-range one; the summary table's rows."""
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import column_collapse_sweep as sweep  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "configs", "column_collapse_paper.pbtxt")
BINARY = os.path.join(HERE, "column_collapse")
TMP = os.environ.get("TEST_TMPDIR", "/tmp")


class OverridesTest(unittest.TestCase):
    def test_names_the_field_the_seed_and_the_output(self):
        self.assertEqual(sweep.overrides("rolling_friction", 0.12, 7, "x.h5"),
                         "--set=contact.default_pair.rolling_friction=0.12,seed=7,output.path=x.h5")

    def test_the_engine_accepts_each_parameter(self):
        # The study binary parses and validates the overridden config: a field name the proto
        # does not have, or a value it refuses, fails here rather than in a sweep.
        for parameter in sweep.PARAMETERS:
            done = subprocess.run([BINARY, "--config=" + CONFIG, "--validate_only",
                                   sweep.overrides(parameter, 0.25, 3, "x.h5")],
                                  capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn("config is valid", done.stdout)
            self.assertIn("contact.default_pair.%s=0.25" % parameter, done.stdout)

    def test_the_engine_refuses_a_misspelt_parameter(self):
        done = subprocess.run([BINARY, "--config=" + CONFIG, "--validate_only",
                               sweep.overrides("rolling_fricton", 0.25, 3, "x.h5")],
                              capture_output=True, text=True)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("rolling_fricton", done.stderr)

    def test_fixed_overrides_come_first_and_a_path_is_kept(self):
        self.assertEqual(
            sweep.overrides("particles[0].sizes.standard_deviation_m", 5e-05, 2, "y.h5",
                            ["contact.default_pair.rolling_friction=0"]),
            "--set=contact.default_pair.rolling_friction=0,"
            "particles[0].sizes.standard_deviation_m=5e-05,seed=2,output.path=y.h5")
        self.assertEqual(sweep.file_stem("particles[0].sizes.standard_deviation_m"),
                         "particles_0_sizes_standard_deviation_m")
        self.assertEqual(sweep.file_stem("restitution"), "restitution")

    def test_the_engine_judges_a_path_value_before_any_run(self):
        path = "particles[0].sizes.standard_deviation_m"
        fixed = ["contact.default_pair.rolling_friction=0"]
        self.assertIsNone(sweep.check_value(BINARY, CONFIG, path, 5e-05, fixed))
        error = sweep.check_value(BINARY, CONFIG, path, -1.0, fixed)
        self.assertIsNotNone(error)
        self.assertIn("standard_deviation_m", error)
        error = sweep.check_value(BINARY, CONFIG, "particles[0].sizes.sd_m", 1.0, fixed)
        self.assertIn("sd_m", error)

    def test_run_point_passes_the_overrides_and_reads_the_summary(self):
        work = os.path.join(TMP, "run_point")
        os.makedirs(work, exist_ok=True)
        fake = os.path.join(work, "fake_study")
        with open(fake, "w") as script:
            script.write('#!/bin/sh\necho "$@" > "%s/args"\n'
                         'echo "  angle_of_repose_deg                      12.5"\n' % work)
        os.chmod(fake, 0o755)
        value, seed, results = sweep.run_point(fake, work, CONFIG, "restitution", 0.5, 4)
        self.assertEqual((value, seed, results), (0.5, 4, {"angle_of_repose_deg": 12.5}))
        with open(os.path.join(work, "args")) as args:
            passed = args.read().split()
        self.assertIn("--config=" + CONFIG, passed)
        self.assertIn("--set=contact.default_pair.restitution=0.5,seed=4,"
                      "output.path=restitution_0.5_seed4.h5", passed)
        self.assertIn("--output_dir=" + work, passed)
        sweep.run_point(fake, work, CONFIG, "walls[plate].friction", 0.3, 1, ["seed=9"])
        with open(os.path.join(work, "args")) as args:
            passed = args.read().split()
        self.assertIn("--set=seed=9,walls[plate].friction=0.3,seed=1,"
                      "output.path=walls_plate_friction_0.3_seed1.h5", passed)


class SummaryTest(unittest.TestCase):
    def test_reads_the_study_summary(self):
        path = os.path.join(os.environ.get("TEST_TMPDIR", "/tmp"), "summary.log")
        with open(path, "w") as log:
            log.write("study column_collapse\n  angle_of_repose_deg                      11.0321\n"
                      "  pile_height_m                            0.009\n  wrote x.h5\n")
        self.assertEqual(sweep.read_results(path),
                         {"angle_of_repose_deg": 11.0321, "pile_height_m": 0.009})


class SummarizeTest(unittest.TestCase):
    def test_rows_hold_means_spread_failures_and_halves(self):
        def run(angle, lower, upper):
            return {"angle_of_repose_deg": angle, "pile_height_m": 0.01,
                    "angle_of_repose_lower_half_deg": lower,
                    "angle_of_repose_upper_half_deg": upper}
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
