#!/usr/bin/python3
"""The kept lite records (lite_records/: each a frame-less run file written by
`drum_reanalyse --output_run`, with its tables beside it) still load, and each record's tables
are the ones its /results came from.

Lite fields cost 2-20 core-hours and their 1-4 GB run files do not outlive a working machine;
the records are what later sweeps (drum_sweep, mu_i_cut.py, alpha_columns.py, plot_drum.py)
pool. So this checks, per record:
  * /results holds the scalars a sweep needs, and the seed is in /metadata;
  * the μ(I) fit that drum_observables.h step 7 made (mu_s, mu_i_slope_b, mu_1, mu_2) is what
    the record's own profiles.csv gives with that rule (mu_i_cut.py at z_th), so a table and a
    /results from two different analyses are caught;
The block re-analyses kept beside some records (lite_records/blocks/: halves and quarters of the
window, for "Window to window" and alpha_window.py) are checked to be parts of their record: the
same run file and config, blocks 1..n all there, their frames adding up to the record's, and
their μ(I) fits from their own tables too.
Then this checks that drum_sweep pools all records (it reads the same files a user would pass it) with
each one's wall friction read from its own config, that z2_rise.py's speed series groups them
into the sweep's cases and fits the sweep's h_f slopes, and that the README's grid of the 30
fields names every record.
"""
import glob
import os
import re
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mu_i_cut  # noqa: E402
import z2_rise  # noqa: E402
from drum_tables import kept_blocks, read_csv, read_results, run_stem, text  # noqa: E402

RECORDS = sorted(glob.glob(os.path.join(HERE, "lite_records", "*.h5")))
BLOCKS = sorted(glob.glob(os.path.join(HERE, "lite_records", "blocks", "*.h5")))
NEEDED = ("paper_speed_deg_per_s", "surface_angle_deg", "z_surf_diameters", "z_2_diameters",
          "z_th_diameters", "delta_theta_plateau_deg", "mu_s", "mu_i_slope_b")
# profiles.csv keeps every double to 17 digits, so a refit from it gives the run's own fit to
# rounding (seen: < 1e-15 on a ci record); scaling one row's μ by 1.001 moves μ_s by 6e-5.
FIT_TOLERANCE = 1e-9


class LiteRecordsTest(unittest.TestCase):
    def test_there_are_records(self):
        self.assertTrue(RECORDS, "no lite_records/*.h5")

    def test_each_record_is_complete_and_frame_less(self):
        for record in RECORDS + BLOCKS:
            with self.subTest(record=os.path.basename(record)):
                results = read_results(record)
                for name in NEEDED:
                    self.assertIn(name, results)
                with h5py.File(record, "r") as f:
                    self.assertIn("seed", f["metadata"].attrs)
                    self.assertEqual(len(f["frames"]) if "frames" in f else 0, 0)
                for table in ("profiles.csv", "boxes.csv"):
                    self.assertTrue(os.path.exists(run_stem(record) + "." + table), table)

    def test_each_records_fit_comes_from_its_own_profile_table(self):
        for record in RECORDS + BLOCKS:
            with self.subTest(record=os.path.basename(record)):
                results = read_results(record)
                profiles = read_csv(run_stem(record) + ".profiles.csv")
                inertial, mu = mu_i_cut.fit_points(profiles, results, "z_th")
                self.assertEqual(inertial.size, results["mu_i_fit_points"])
                fits = mu_i_cut.fit_mu_i(inertial, mu)
                for fit, scalar in (("mu_s", "mu_s"), ("b", "mu_i_slope_b"), ("mu_1", "mu_1"),
                                    ("mu_2", "mu_2")):
                    self.assertAlmostEqual(fits[fit][0], results[scalar],
                                           delta=FIT_TOLERANCE, msg=scalar)

    def test_each_block_is_a_part_of_its_record(self):
        def provenance(run):
            with h5py.File(run, "r") as f:
                extra = f["metadata"]["extra"]
                return (text(f["metadata"]["config_text"][()]),
                        text(extra["reanalysed_from"][()]),
                        text(extra["sampling_block"][()]) if "sampling_block" in extra else None)

        block_paths = []
        for record in RECORDS:
            config, source, block = provenance(record)
            self.assertIsNone(block, record)
            for blocks, paths in kept_blocks(record).items():
                block_paths.extend(paths)
                with self.subTest(record=os.path.basename(record), blocks=blocks):
                    self.assertEqual(len(paths), blocks)
                    frames = 0.0
                    for k, path in enumerate(paths, start=1):
                        self.assertEqual(provenance(path), (config, source, f"{k}/{blocks}"))
                        frames += read_results(path)["sample_frames"]
                    # drum_reanalyse splits the frames, so the blocks hold each frame once.
                    self.assertEqual(frames, read_results(record)["sample_frames"])
        # Every kept block belongs to a record's complete family, and no block path is found
        # twice (a list, not a set, so a duplicate makes the two differ).
        self.assertEqual(sorted(block_paths), BLOCKS)

    def test_drum_sweep_pools_every_record(self):
        sweep = os.environ["DRUM_SWEEP"]
        with tempfile.TemporaryDirectory() as out:
            prefix = os.path.join(out, "records")
            subprocess.run([sweep, "--runs=" + ",".join(RECORDS), "--output_prefix=" + prefix],
                           check=True, stdout=subprocess.DEVNULL)
            members = read_csv(prefix + ".members.csv")
            self.assertEqual(members["member"].size, len(RECORDS))
            self.assertTrue(np.all(np.isfinite(members["surface_angle_deg"])))
            # The wall friction comes from each record's own config; Table 3.1's value is in
            # the stem (the periodic drum's mantle: 0.4).
            for record, mu_w in zip(RECORDS, members["wall_friction"]):
                match = re.search(r"_mu(\d+\.\d+)_", os.path.basename(record))
                self.assertEqual(mu_w, float(match.group(1)) if match else 0.4, record)
            # z2_rise.py's speed series groups the records as the sweep does, and its line
            # through the fit's h_f is the sweep's h_f slope.
            with h5py.File(prefix + ".h5", "r") as f:
                extra = f["metadata"]["extra"]
                case_index = {text(extra[key][()]): int(key[len("case_"):])
                              for key in extra if key.startswith("case_")}
                case_labels = [text(extra["case_%d" % k][()]) for k in members["case"].astype(int)]
                sweep_results = {key: float(f["results"][key][()]) for key in f["results"]}
            self.assertEqual(case_labels, [z2_rise.case_label(r) for r in RECORDS])
            series = z2_rise.speed_series(
                [z2_rise.series_point(r, z2_rise.read_run(r, 1.5)) for r in RECORDS])
            self.assertIn("drum_w21_mu0.4_lite", series)
            for case, (_, _, _, (fit_slope, fit_error)) in series.items():
                with self.subTest(case=case):
                    key = "case%d_h_f_diameters_per_speed_decade" % case_index[case]
                    self.assertAlmostEqual(fit_slope, sweep_results[key], delta=1e-9)
                    if not np.isnan(fit_error):
                        self.assertAlmostEqual(fit_error, sweep_results[key + "_error"], delta=1e-9)

    def test_readme_grid_names_every_record(self):
        """The README's grid of the 30 fields ("Not done yet") says "record" exactly where
        lite_records/ holds one, so a new record cannot land without its cell."""
        with open(os.path.join(HERE, "README.md")) as readme:
            lines = readme.read().split("\n")
        grid_header = "| configuration | 2.59 °/s |"
        header = next(k for k, line in enumerate(lines) if line.startswith(grid_header))
        speeds = [cell.strip().split()[0] for cell in lines[header].strip("|").split("|")[1:]]
        cases = {"periodic": "periodic"}
        cells = {}
        for line in lines[header + 2:]:
            if not line.startswith("|"):
                break
            row = [cell.strip() for cell in line.strip().strip("|").split("|")]
            width = re.search(r"W ≈ (\d+) d̄, μ_w (\d\.\d)", row[0])
            case = f"w{width.group(1)}_mu{width.group(2)}" if width else cases[row[0]]
            for speed, cell in zip(speeds, row[1:]):
                cells[(case, float(speed))] = cell
        self.assertEqual(len(cells), 30)
        recorded = set()
        for record in RECORDS:
            match = re.match(r"drum_(.+)_w(\d+\.\d+)_lite(_seed\d+|_fill\d+)?\.h5$",
                             os.path.basename(record))
            self.assertIsNotNone(match, record)
            recorded.add((match.group(1), float(match.group(2))))
        for key, cell in cells.items():
            with self.subTest(field=key):
                self.assertEqual("record" in cell, key in recorded, cell)


if __name__ == "__main__":
    unittest.main()
