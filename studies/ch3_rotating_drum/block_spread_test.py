#!/usr/bin/python3
"""block_spread.py on records and blocks written here with known values, and on the kept
records' blocks."""
import contextlib
import glob
import io
import math
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import block_spread  # noqa: E402
from drum_tables import kept_blocks, read_results  # noqa: E402

RECORDS = sorted(glob.glob(os.path.join(HERE, "lite_records", "*.h5")))


def write_results(path, results):
    with h5py.File(path, "w") as f:
        group = f.create_group("results")
        for key, value in results.items():
            group[key] = value


def write_record(directory, stem, whole, halves, quarters):
    """A record and its blocks, each with /results {quantity: value} only."""
    os.makedirs(os.path.join(directory, "blocks"), exist_ok=True)
    record = os.path.join(directory, stem + ".h5")
    write_results(record, whole)
    for n, family in ((2, halves), (4, quarters)):
        for k, values in enumerate(family, start=1):
            write_results(os.path.join(directory, "blocks", "%s_b%dof%d.h5" % (stem, k, n)),
                          values)
    return record


def run_main(args):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        block_spread.main(args)
    return out.getvalue()


class SpreadTest(unittest.TestCase):
    def test_window_error_is_the_quarters_sd_over_two(self):
        quarters = [1.0, 2.0, 3.0, 4.0]  # sd (n − 1) = sqrt(5/3)
        sd_half, sd_quarter, error = block_spread.spread([1.5, 3.5], quarters)
        self.assertAlmostEqual(sd_half, math.sqrt(2.0), places=12)
        self.assertAlmostEqual(sd_quarter, math.sqrt(5.0 / 3.0), places=12)
        self.assertAlmostEqual(error, math.sqrt(5.0 / 3.0) / 2.0, places=12)

    def test_halves_alone_give_their_sd_over_root_two(self):
        _, sd_quarter, error = block_spread.spread([1.0, 3.0], [])
        self.assertTrue(math.isnan(sd_quarter))
        self.assertAlmostEqual(error, 1.0, places=12)  # sd √2, over √2

    def test_a_window_average_spreads_as_one_over_root_length(self):
        # Quarter means of i.i.d. noise and the halves made of them: the window error from the
        # quarters estimates the sd of the whole window's mean.
        rng = np.random.default_rng(5)
        samples = rng.normal(0.0, 1.0, size=(4000, 4, 100))
        quarters = samples.mean(axis=2)
        errors = [block_spread.spread(list(q.reshape(2, 2).mean(axis=1)), list(q))[2]
                  for q in quarters]
        whole_sd = np.std(samples.reshape(4000, -1).mean(axis=1))
        # E[sample sd] of 4 normal values is 0.921 σ; mean over 4000 draws to ~0.5 %.
        self.assertAlmostEqual(np.mean(errors) / whole_sd, 0.921, delta=0.03)


class MainTest(unittest.TestCase):
    def setUp(self):
        self.directory = tempfile.mkdtemp()

    def records(self):
        first = write_record(
            self.directory, "first",
            {"surface_angle_deg": 26.0, "z_2_diameters": 9.0},
            [{"surface_angle_deg": 25.9, "z_2_diameters": 8.0},
             {"surface_angle_deg": 26.1, "z_2_diameters": 10.0}],
            [{"surface_angle_deg": v, "z_2_diameters": z}
             for v, z in ((25.8, 9.0), (26.0, 7.0), (26.2, 11.0), (26.0, 9.0))])
        second = write_record(
            self.directory, "second",
            {"surface_angle_deg": 25.5, "z_2_diameters": 10.0},
            [{"surface_angle_deg": 25.5, "z_2_diameters": 10.0}] * 2,
            [{"surface_angle_deg": v, "z_2_diameters": 10.0}
             for v in (25.4, 25.6, 25.4, 25.6)])
        return first, second

    def test_difference_in_units_of_the_window_errors(self):
        first, second = self.records()
        text = run_main([first, second, "--quantities=surface_angle_deg,z_2_diameters"])
        # First: quarters sd 0.1633, error 0.0816; second: sd 0.1155, error 0.0577.
        error = math.hypot(np.std([25.8, 26.0, 26.2, 26.0], ddof=1) / 2,
                           np.std([25.4, 25.6, 25.4, 25.6], ddof=1) / 2)
        line = [l for l in text.splitlines() if l.split()[:1] == ["surface_angle_deg"]][-1]
        fields = line.split()
        self.assertAlmostEqual(float(fields[1]), -0.5, places=9)
        self.assertAlmostEqual(float(fields[2]), error, places=3)
        self.assertAlmostEqual(float(fields[3]), -0.5 / error, places=1)
        # z_2 is read at a breakpoint: its error is a lower bound, the sigmas an upper one.
        line = [l for l in text.splitlines() if l.split()[:1] == ["z_2_diameters"]][-1]
        self.assertIn("≥", line)
        self.assertIn("≤", line)

    def test_a_record_without_blocks_or_a_quantity_is_refused_by_name(self):
        first, _ = self.records()
        bare = os.path.join(self.directory, "bare.h5")
        write_results(bare, {"surface_angle_deg": 26.0})
        with self.assertRaises(SystemExit) as refusal:
            run_main([bare])
        self.assertIn("bare.h5 has no kept halves or quarters", str(refusal.exception))
        with self.assertRaises(SystemExit) as refusal:
            run_main([first, "--quantities=theta_x"])
        self.assertIn("no /results/theta_x", str(refusal.exception))
        with self.assertRaises(SystemExit) as refusal:
            run_main([first, "--window=2"])
        self.assertIn("unknown flag --window=2", str(refusal.exception))
        with self.assertRaises(SystemExit):
            run_main([first, first, first])


class KeptRecordsTest(unittest.TestCase):
    def test_every_kept_family_reads_with_the_default_quantities(self):
        with_blocks = [r for r in RECORDS if kept_blocks(r)]
        self.assertGreaterEqual(len(with_blocks), 8)
        for record in with_blocks:
            with self.subTest(record=os.path.basename(record)):
                table = block_spread.record_spreads(record, block_spread.DEFAULT_QUANTITIES)
                results = read_results(record)
                for quantity, row in table.items():
                    self.assertEqual(row[0], results[quantity])
                    self.assertEqual(len(row[1]), 2)
                    self.assertEqual(len(row[2]), 4)
                    self.assertTrue(math.isfinite(row[5]) or quantity.startswith(
                        "steady_creep"), quantity)


if __name__ == "__main__":
    unittest.main()
