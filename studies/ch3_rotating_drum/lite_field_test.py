#!/usr/bin/python3
"""lite_field.py end to end on a short narrow ci drum: one command makes the run, the record,
its halves and quarters and the frames' readings; run again it redoes nothing; a lost output is
remade with the same bytes; a lost run is resumed from its checkpoint to the same results; bad
flags are refused by name before anything is made."""
import hashlib
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from drum_tables import read_results  # noqa: E402

STEM = "drum_w10_mu0.4_w33.69_ci"
# As drum_reanalyse_test: 0.3 s fill, 0.5 s spin-up, 0.4 s (21 frames) of sampling.
SHORT = ("stages[1].duration_s=0.5,stages[1].minimum_duration_s=0.4,"
         "stages[1].until_steady.window_s=0.2,stages[2].duration_s=0.4")
CHECKPOINT_INTERVAL_STEPS = 4000
BLOCKS = ["%s_b%dof%d" % (STEM, k, n) for n in (2, 4) for k in range(1, n + 1)]
TABLES = ("profiles.csv", "boxes.csv", "surface.csv", "surface_profile.csv")
BINARIES = ["--rotating_drum=" + os.environ["ROTATING_DRUM"],
            "--drum_reanalyse=" + os.environ["DRUM_REANALYSE"],
            "--drum_calibration=" + os.environ["DRUM_CALIBRATION"]]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def lite_field(work, records, *flags):
    command = ["/usr/bin/python3", os.path.join(HERE, "lite_field.py"), "--stem=" + STEM,
               "--work_dir=" + work, "--records_dir=" + records, "--threads=1", "--jobs=2",
               "--checkpoint_interval_steps=%d" % CHECKPOINT_INTERVAL_STEPS,
               "--set=" + SHORT] + BINARIES + list(flags)
    return subprocess.run(command, capture_output=True, text=True)


class LiteFieldTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = os.environ.get("TEST_TMPDIR") or tempfile.mkdtemp()
        cls.work = os.path.join(cls.out, "runs")
        cls.records = os.path.join(cls.out, "records")
        done = lite_field(cls.work, cls.records)
        assert done.returncode == 0, done.stdout + done.stderr
        cls.first_output = done.stdout
        cls.field = os.path.join(cls.work, STEM)
        cls.run_file = os.path.join(cls.field, STEM + ".h5")
        cls.record = os.path.join(cls.records, STEM + ".h5")
        cls.blocks = [os.path.join(cls.records, "blocks", name + ".h5") for name in BLOCKS]
        cls.frame_readings = [os.path.join(cls.field, "c2.txt"),
                              os.path.join(cls.field, "wall_traction.txt"),
                              os.path.join(cls.field, "figures.txt")]

    def outputs(self):
        return [self.run_file, self.record] + self.blocks + self.frame_readings

    def test_one_command_makes_the_record_its_blocks_and_the_frame_readings(self):
        run, record = read_results(self.run_file), read_results(self.record)
        self.assertEqual(record, run)
        for table in TABLES:
            self.assertEqual(sha256(self.run_file[:-3] + "." + table),
                             sha256(self.record[:-3] + "." + table), table)
        for n in (2, 4):
            frames = sum(read_results(path)["sample_frames"] for path in self.blocks
                         if path.endswith("of%d.h5" % n))
            self.assertEqual(frames, run["sample_frames"], n)
        for path in [self.record] + self.blocks:
            self.assertFalse(os.path.exists(path[:-3] + ".xdmf"), path)
            for table in TABLES:
                self.assertTrue(os.path.exists(path[:-3] + "." + table), (path, table))
        with open(self.frame_readings[0]) as f:
            self.assertIn("theta_d_deg", f.read())
        with open(self.frame_readings[1]) as f:
            self.assertIn("front", f.read())
        with open(self.frame_readings[2]) as f:
            figures = f.read().split()
        self.assertIn(self.run_file[:-3] + ".profiles.png", figures)
        self.assertIn(self.run_file[:-3] + ".mu_i.png", figures)
        for figure in figures:
            with open(figure, "rb") as png:
                self.assertEqual(png.read(8), b"\x89PNG\r\n\x1a\n", figure)
        self.assertTrue(os.path.exists(os.path.join(self.field, "run.done")))
        self.assertTrue(os.path.exists(os.path.join(self.field, STEM + ".ckpt")),
                        "no checkpoint was written, so resuming is not under test")

    def test_a_second_call_redoes_nothing_and_a_lost_output_is_remade_the_same(self):
        before = {path: os.stat(path).st_mtime_ns for path in self.outputs()}
        again = lite_field(self.work, self.records)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(again.stdout.count("done before"), len(before))
        for path, mtime in before.items():
            self.assertEqual(os.stat(path).st_mtime_ns, mtime, path)
        lost = self.blocks[3]  # a quarter
        results = read_results(lost)
        tables = {table: sha256(lost[:-3] + "." + table) for table in TABLES}
        os.remove(lost)
        remade = lite_field(self.work, self.records)
        self.assertEqual(remade.returncode, 0, remade.stderr)
        self.assertIn("wrote " + lost, remade.stdout)
        self.assertEqual(read_results(lost), results)
        for table, digest in tables.items():
            self.assertEqual(sha256(lost[:-3] + "." + table), digest, table)
        self.assertEqual(remade.stdout.count("done before"), len(before) - 1)

    def test_a_lost_run_resumes_from_its_checkpoint_to_the_same_results(self):
        results = read_results(self.run_file)
        tables = {table: sha256(self.run_file[:-3] + "." + table) for table in TABLES}
        other = os.path.join(self.out, "resumed")
        # A copy of the field's checkpoint in a fresh work folder, as if the run had stopped.
        resumed_field = os.path.join(other, STEM)
        os.makedirs(resumed_field)
        for suffix in (".ckpt", ".ckpt.frames"):
            source = os.path.join(self.field, STEM + suffix)
            if os.path.exists(source):
                os.link(source, os.path.join(resumed_field, STEM + suffix))
        done = lite_field(other, os.path.join(self.out, "resumed_records"))
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        self.assertIn("run: resuming", done.stdout)
        with open(os.path.join(resumed_field, "logs", "run.log")) as log:
            self.assertIn("resumed at step", log.read())
        resumed_run = os.path.join(resumed_field, STEM + ".h5")
        self.assertEqual(read_results(resumed_run), results)
        for table, digest in tables.items():
            self.assertEqual(sha256(resumed_run[:-3] + "." + table), digest, table)

    def variant(self, flag, suffix):
        """lite_field with one more flag into folders of its own: the field's name (<stem>
        with the suffix), its run file and its records folder; the call must succeed."""
        work = os.path.join(self.out, suffix.strip("_"))
        records = work + "_records"
        done = lite_field(work, records, flag)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        name = STEM + suffix
        return name, os.path.join(work, name, name + ".h5"), records

    def test_another_seed_is_another_realisation_under_its_own_name(self):
        name, run_file, records = self.variant("--seed=3", "_seed3")
        record = os.path.join(records, name + ".h5")
        self.assertEqual(read_results(record), read_results(run_file))
        for block in BLOCKS:
            self.assertTrue(os.path.exists(
                os.path.join(records, "blocks", block.replace(STEM, name) + ".h5")), block)
        with h5py.File(record, "r") as f:
            self.assertEqual(int(f["metadata"].attrs["seed"]), 3)
        # Another fill: the same scalars, other values.
        seed1 = read_results(self.record)
        self.assertNotEqual(read_results(record)["surface_angle_deg"], seed1["surface_angle_deg"])

    def test_another_fill_keeps_the_drums_glued_beads(self):
        name, run_file, records = self.variant("--fill_seed=3", "_fill3")
        self.assertTrue(os.path.exists(os.path.join(records, name + ".h5")))

        def beads(path):
            """Per bead, sorted: fixed or not, x, distance from the drum axis (x), radius; the
            mantle's beads turn about the axis, so their angle is left out."""
            with h5py.File(path, "r") as f:
                frame = f["frames"][sorted(f["frames"])[0]]["particles"]
                positions, radii = frame["positions"][()], frame["radii"][()]
                fixed = frame["is_fixed"][()].astype(bool)
            rows = np.round(np.column_stack([positions[:, 0], np.hypot(positions[:, 1],
                                                                        positions[:, 2]),
                                             radii]), 9)
            return (sorted(map(tuple, rows[fixed])), sorted(map(tuple, rows[~fixed])))

        glued, free = beads(run_file)
        glued_seed1, free_seed1 = beads(self.run_file)
        self.assertGreater(len(glued), 1000)
        self.assertEqual(glued, glued_seed1)
        self.assertNotEqual(free, free_seed1)
        with h5py.File(run_file, "r") as f:
            self.assertEqual(int(f["metadata"].attrs["seed"]), 3)

    def test_bad_flags_are_refused_by_name_and_make_nothing(self):
        empty = os.path.join(self.out, "refused")
        for flags, named in ((["--stem=drum_nowhere"], "--stem = 'drum_nowhere'"),
                             (["--threads=0"], "--threads = 0: allowed 1-64"),
                             (["--jobs=17"], "--jobs = 17: allowed 1-16"),
                             (["--checkpoint_interval_steps=10"],
                              "--checkpoint_interval_steps = 10: allowed 1000 or more"),
                             (["--set=output.checkpoint_interval_steps=5"],
                              "give output.checkpoint_interval_steps through "
                              "--checkpoint_interval_steps"),
                             (["--set=output.path=x.h5"],
                              "give output.path through --seed or --fill_seed"),
                             (["--seed=1"], "--seed = 1: allowed 2 or more"),
                             (["--fill_seed=0"], "--fill_seed = 0: allowed 2 or more"),
                             (["--seed=2", "--fill_seed=2"], "give one"),
                             (["--set=seed=3"], "give seed through --seed or --fill_seed"),
                             (["--set=seed=-1"], "seed")):
            refused = lite_field(empty, empty, *flags)
            self.assertNotEqual(refused.returncode, 0, flags)
            self.assertIn(named, refused.stderr, flags)
        self.assertFalse(os.path.exists(empty))
        no_work = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "lite_field.py"),
                                  "--stem=" + STEM] + BINARIES,
                                 capture_output=True, text=True,
                                 env={k: v for k, v in os.environ.items()
                                      if not k.startswith("BUILD_")})
        self.assertNotEqual(no_work.returncode, 0)
        self.assertIn("--work_dir is required", no_work.stderr)


if __name__ == "__main__":
    unittest.main()
