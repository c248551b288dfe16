#!/usr/bin/python3
"""wall_traction.py on a run file whose wall contacts carry known force ratios."""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wall_traction  # noqa: E402

D = 1.0e-3  # [m]
# The drum configs' shape: walls in this order (front is index 2), free beads of one material
# paired with the front's and the glued beads' materials, glass-glass from the default pair.
CONFIG = """materials { name: "glass" density_kg_per_m3: 2450 }
materials { name: "wall_glass" density_kg_per_m3: 2450 }
contact {
  default_pair { sliding_friction: 0.4 rolling_friction: 0.03 }
  pairs { first: "wall_glass" second: "glass" coefficients { sliding_friction: 0.8 } }
  pairs { first: "glass" second: "front_glass" coefficients { sliding_friction: 0.5 } }
}
particles { material: "glass" lattice { max_count: 10 } }
particles { material: "wall_glass" glued_layer { wall: "mantle" coverage: 0.5 } }
particles { material: "wall_glass" glued_layer { wall: "rear" coverage: 0.5 } }
walls { name: "mantle" material: "wall_glass" cylinder { radius_m: 0.05 } }
walls { name: "rear" material: "wall_glass" plane { normal { x: 1 } } }
walls { name: "front" material: "front_glass" plane { point_m { x: 0.02 } } }
"""
# The same config as someone might write it by hand: other line breaks, comments, optional
# colons and separators, <> for a message.
CONFIG_BY_HAND = """# drum
materials { name: "glass"; density_kg_per_m3: 2450 }
materials < name: "wall_glass" density_kg_per_m3: 2450 >
walls {
  name: "mantle"   # the cylinder
  material: "wall_glass"
  cylinder { radius_m: 5e-2 }
}
walls { name: "rear", material: "wall_glass" plane { normal { x: 1 } } }
walls {
  name: "front"
  material: "front_glass"
  plane { point_m { x: 0.02 } }
}
particles { material: "glass" lattice { max_count: 10 } }
particles { material: "wall_glass" glued_layer { wall: "rear" } }
contact {
  pairs {
    first: "glass" second: "front_glass"
    coefficients { sliding_friction: 0.5 }
  }
  pairs { first: "glass" second: "wall_glass" coefficients: { sliding_friction: 0.8 } }
  default_pair { sliding_friction: 0.4 }
}
"""

# Particles: 0 free; 1 glued on the rear wall (x < d, near the axis); 2 glued in the mantle's
# layer (x < d too, but at the outermost radius); 3 free.
POSITIONS = [[0.005, 0.0, 0.0], [0.0005, 0.01, 0.0], [0.0005, 0.0, 0.0495],
             [0.01, 0.0, 0.02]]
FIXED = [0, 1, 1, 0]


def contact(first, second, wall, f_n, f_t):
    return first, second, wall, [f_n, 0.0, 0.0], [0.0, f_t, 0.0]


# Per frame: front contacts with |f_t|/|f_n| = 0.5 (sliding at μ_w 0.5), 0.475 (95 % of the
# limit: sticking) and 0.25; a rear-bead
# contact at 0.8 (sliding at μ_w 0.8) and one at 0.2; a mantle-bead, a free-free, a mantle-wall
# and an unloaded front contact, all to be left out.
CONTACTS = [contact(0, -1, 2, 2.0, 1.0), contact(3, -1, 2, 4.0, 1.0), contact(3, -1, 2, 2.0, 0.95),
            contact(0, 1, -1, 1.0, 0.8), contact(1, 3, -1, 5.0, 1.0),
            contact(0, 2, -1, 1.0, 0.8), contact(0, 3, -1, 1.0, 0.4),
            contact(3, -1, 0, 1.0, 0.8), contact(0, -1, 2, 0.0, 0.0)]


def write_run(path, frames=3):
    with h5py.File(path, "w") as run:
        run["metadata/config_text"] = CONFIG.encode()
        run["metadata/extra/mean_diameter_m"] = repr(D).encode()
        for k in range(frames):
            frame = run.create_group("frames/%07d" % k)
            # Particles stored out of id order, as a run file need not keep it.
            order = [3, 1, 0, 2]
            frame["particles/ids"] = np.array(order, dtype=np.int64)
            frame["particles/positions"] = np.array([POSITIONS[i] for i in order])
            frame["particles/is_fixed"] = np.array([FIXED[i] for i in order], dtype=np.uint8)
            first, second, wall, f_n, f_t = zip(*CONTACTS)
            frame["contacts/first_ids"] = np.array(first, dtype=np.int64)
            frame["contacts/second_ids"] = np.array(second, dtype=np.int64)
            frame["contacts/wall_indices"] = np.array(wall, dtype=np.int32)
            frame["contacts/normal_forces"] = np.array(f_n)
            frame["contacts/tangential_forces"] = np.array(f_t)


class WallTractionTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "run.h5")
        write_run(self.path)

    def tearDown(self):
        self.dir.cleanup()

    def test_front_and_rear_bead_contacts_against_their_own_friction(self):
        frame_count, rows = wall_traction.analyse(self.path, every=1)
        self.assertEqual(frame_count, 3)
        (front, mu_front, n_front, sliding_front, ratio_front, mobilised_front), rear = rows
        self.assertEqual((front, mu_front, n_front), ("front plane", 0.5, 9))
        self.assertAlmostEqual(sliding_front, 100.0 / 3)
        self.assertAlmostEqual(ratio_front, (0.5 + 0.25 + 0.475) / 3)
        self.assertAlmostEqual(mobilised_front, (1.0 + 0.5 + 0.95) / 3)
        label, mu_rear, n_rear, sliding_rear, ratio_rear, mobilised_rear = rear
        self.assertEqual((label, mu_rear, n_rear), ("rear glued beads", 0.8, 6))
        self.assertAlmostEqual(sliding_rear, 50.0)
        self.assertAlmostEqual(ratio_rear, (0.8 + 0.2) / 2)
        self.assertAlmostEqual(mobilised_rear, (1.0 + 0.25) / 2)

    def test_every_takes_every_nth_frame(self):
        frame_count, rows = wall_traction.analyse(self.path, every=2)
        self.assertEqual(frame_count, 2)
        self.assertEqual(rows[0][2], 6)

    def test_command_line_prints_both_walls_and_rejects_a_bad_every(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            wall_traction.main(["--every=1", self.path])
        printed = out.getvalue()
        self.assertIn("front plane       mu_w 0.50:      9 contacts,  33.3 % sliding", printed)
        self.assertIn("rear glued beads  mu_w 0.80:      6 contacts,  50.0 % sliding", printed)
        with self.assertRaises(SystemExit) as bad:
            wall_traction.main(["--every=0", self.path])
        self.assertIn("--every=0", str(bad.exception))

    def replace_config(self, config):
        with h5py.File(self.path, "r+") as run:
            del run["metadata/config_text"]
            run["metadata/config_text"] = config.encode()

    def test_the_config_reads_the_same_however_it_is_laid_out(self):
        expected = wall_traction.analyse(self.path, every=1)
        self.replace_config(CONFIG_BY_HAND)
        self.assertEqual(wall_traction.analyse(self.path, every=1), expected)

    def test_a_wall_without_its_own_pair_takes_the_default_pair(self):
        self.replace_config(CONFIG.replace('second: "front_glass"', 'second: "lid_glass"'))
        _, rows = wall_traction.analyse(self.path, every=1)
        self.assertEqual(rows[0][1], 0.4)  # the front plane now at the default 0.4
        self.assertEqual(rows[1][1], 0.8)

    def test_the_config_reader_keeps_strings_numbers_lists_and_words(self):
        read = wall_traction.read_text_format(
            'name: "d̄ \\"x\\"\\n" seed: -1.5e-3 walls { axis: [1, 0] model: EPSD2 } walls { }')
        self.assertEqual(read, {"name": ['d̄ "x"\n'], "seed": [-1.5e-3],
                                "walls": [{"axis": [1.0, 0.0], "model": ["EPSD2"]}, {}]})

    def test_an_unreadable_config_is_named(self):
        self.replace_config(CONFIG + "walls { name: ")
        with self.assertRaises(SystemExit) as bad:
            wall_traction.analyse(self.path, every=1)
        self.assertIn("config_text", str(bad.exception))

    def test_a_config_without_a_front_wall_is_named(self):
        with h5py.File(self.path, "r+") as run:
            del run["metadata/config_text"]
            run["metadata/config_text"] = CONFIG.replace('name: "front"', 'name: "lid"').encode()
        with self.assertRaises(SystemExit) as missing:
            wall_traction.analyse(self.path, every=1)
        self.assertIn("no wall named 'front'", str(missing.exception))


if __name__ == "__main__":
    unittest.main()
