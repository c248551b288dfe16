#!/usr/bin/python3
"""drum_reanalyse end to end, as the lite records are made ("Kept lite records"): a short ci
drum is run, re-read into a frame-less record and its halves, and the record must repeat the
run's /results and tables exactly, the halves must split the frames, the run file must be left
as it was, and bad flags must be refused by name."""
import hashlib
import os
import subprocess
import sys
import tempfile
import unittest

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import block_spread  # noqa: E402
from drum_tables import read_results, text  # noqa: E402

ROTATING_DRUM = os.environ["ROTATING_DRUM"]
DRUM_REANALYSE = os.environ["DRUM_REANALYSE"]
CONFIG = os.path.join(HERE, "configs", "drum_w10_mu0.4_w33.69_ci.pbtxt")
STEM = "drum_w10_mu0.4_w33.69_ci"
TABLES = ("profiles.csv", "boxes.csv", "surface.csv", "surface_profile.csv")
# The narrow ci drum (walled: the Voronoi container and the boxes' volumes end at its rear plane
# and front glass, in the run's analysis and in the re-read alike) cut short: 0.3 s fill, 0.5 s
# spin-up, 0.4 s = 21 frames of sampling. Enough frames for halves and for every analysis step
# to run; the machinery is under test here, not the flow.
SHORT = ("stages[1].duration_s=0.5,stages[1].minimum_duration_s=0.4,"
         "stages[1].until_steady.window_s=0.2,stages[2].duration_s=0.4")


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def reanalyse(*flags):
    return subprocess.run([DRUM_REANALYSE] + list(flags), capture_output=True, text=True)


class DrumReanalyseTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = os.environ.get("TEST_TMPDIR") or tempfile.mkdtemp()
        run_dir = os.path.join(cls.out, "run")
        subprocess.run([ROTATING_DRUM, "--config=" + CONFIG, "--set=" + SHORT,
                        "--output_dir=" + run_dir, "--threads=1", "--quiet"],
                       check=True, stdout=subprocess.DEVNULL)
        cls.run_file = os.path.join(run_dir, STEM + ".h5")
        cls.run_hash = sha256(cls.run_file)
        cls.records = os.path.join(cls.out, "records")
        os.makedirs(os.path.join(cls.records, "blocks"), exist_ok=True)
        cls.record = os.path.join(cls.records, STEM + ".h5")
        done = reanalyse("--run=" + cls.run_file, "--output_run=" + cls.record)
        assert done.returncode == 0, done.stderr
        cls.halves = [os.path.join(cls.records, "blocks", "%s_b%dof2.h5" % (STEM, k))
                      for k in (1, 2)]
        for k, half in enumerate(cls.halves, start=1):
            done = reanalyse("--run=" + cls.run_file, "--sampling_block=%d/2" % k,
                             "--output_run=" + half)
            assert done.returncode == 0, done.stderr

    def test_record_repeats_the_runs_results_and_tables(self):
        run, record = read_results(self.run_file), read_results(self.record)
        self.assertGreater(len(run), 40)
        self.assertEqual(set(record), set(run))
        for name, value in run.items():
            self.assertEqual(record[name], value, name)
        for table in TABLES:
            with open(self.run_file[:-3] + "." + table, "rb") as a, \
                    open(self.record[:-3] + "." + table, "rb") as b:
                self.assertEqual(a.read(), b.read(), table)

    def test_record_is_frame_less_with_the_runs_metadata(self):
        with h5py.File(self.record, "r") as rec, h5py.File(self.run_file, "r") as run:
            self.assertEqual(len(rec["frames"]) if "frames" in rec else 0, 0)
            self.assertGreater(len(run["frames"]), 0)
            self.assertEqual(text(rec["metadata"]["config_text"][()]),
                             text(run["metadata"]["config_text"][()]))
            self.assertEqual(text(rec["metadata"]["extra"]["reanalysed_from"][()]), self.run_file)
        self.assertEqual(sha256(self.run_file), self.run_hash, "the run file was modified")

    def test_halves_split_the_frames(self):
        whole = read_results(self.record)
        halves = [read_results(half) for half in self.halves]
        self.assertEqual(sum(h["sample_frames"] for h in halves), whole["sample_frames"])
        for k, (half, path) in enumerate(zip(halves, self.halves), start=1):
            self.assertLess(half["sample_window_s"], whole["sample_window_s"])
            with h5py.File(path, "r") as f:
                self.assertEqual(text(f["metadata"]["extra"]["sampling_block"][()]), "%d/2" % k)
        # The halves are analyses of their own frames, not copies of the whole.
        self.assertNotEqual(halves[0]["surface_angle_deg"], halves[1]["surface_angle_deg"])
        # And block_spread reads the family as it reads a kept record's.
        table = block_spread.record_spreads(self.record, ["surface_angle_deg", "mu_s"])
        self.assertEqual(len(table["surface_angle_deg"][1]), 2)
        self.assertGreater(table["surface_angle_deg"][5], 0.0)

    def test_bad_flags_are_refused_by_name(self):
        same = reanalyse("--run=" + self.run_file, "--output_run=" + self.run_file)
        self.assertNotEqual(same.returncode, 0)
        self.assertIn("must end in .h5 and differ from --run", same.stderr)
        for bad in ("3/2", "0/2", "x"):
            refused = reanalyse("--run=" + self.run_file, "--sampling_block=" + bad)
            self.assertNotEqual(refused.returncode, 0, bad)
            self.assertIn("--sampling_block", refused.stderr, bad)
        missing = reanalyse("--run=" + os.path.join(self.out, "none.h5"))
        self.assertNotEqual(missing.returncode, 0)
        self.assertIn("none.h5", missing.stderr)
        self.assertEqual(sha256(self.run_file), self.run_hash)


if __name__ == "__main__":
    unittest.main()
