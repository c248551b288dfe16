#!/usr/bin/python3
"""How much of the side walls' friction the flow uses: per contact |f_t| / |f_n| at the flat
front plane and at the glued beads of the rear wall, against the Coulomb limit μ_w.

    /usr/bin/python3 studies/ch3_rotating_drum/wall_traction.py out/<dir>/<stem>.h5 [...]
        [--every=10]

The thesis varies "the surface friction coefficient associated with the wall spheres and the
front plane (... the wall friction)" (§3.2) and attributes the narrow drum's I_th to the
"effective wall friction" [4] (§3.4). What a wall passes on is |f_t| per contact, which reaches
μ_w only where the bead slides; a sticking contact carries less. So this prints, over every
--every-th frame of each run file (the drum configs keep frames from the sampling stage on,
with their contacts: write_contacts: true):
  * front: contacts with the wall named "front" (its index is its place among the config's walls);
  * rear beads: bead-bead contacts between a free bead and a glued one on the rear wall (a fixed
    bead within d̄ of x = 0 and not in the mantle's layer, i.e. nearer the axis than 0.9 of the
    outermost fixed bead);
each with the contact count, the share sliding (|f_t| >= 0.99 μ_w |f_n|), the mean |f_t|/|f_n|
and the mean |f_t|/(μ_w |f_n|). μ_w is read from the config's pairs: the sliding friction of
the free beads' material against the wall's material ("front") or the glued beads' material.
"""
import re
import sys

import h5py
import numpy as np

from drum_tables import text

SLIDING = 0.99  # |f_t| at >= 99 % of the Coulomb limit counts as sliding
MANTLE_SHARE = 0.9


def wall_names(config):
    return re.findall(r'^walls \{ name: "([^"]+)"', config, flags=re.M)


def wall_material(config, wall):
    found = re.search(r'^walls \{ name: "%s" material: "([^"]+)"' % re.escape(wall), config,
                      flags=re.M)
    if not found:
        sys.exit("wall_traction: no wall named '%s' with a material in the run's config" % wall)
    return found.group(1)


def pair_friction(config, material, wall_materials):
    """Sliding friction of `material` against a material that is not a wall's."""
    for first, second, mu in re.findall(
            r'pairs \{ first: "([^"]+)" second: "([^"]+)" coefficients \{ sliding_friction: '
            r'([0-9.eE+-]+)', config):
        if material in (first, second):
            other = second if first == material else first
            if other not in wall_materials:
                return float(mu)
    sys.exit("wall_traction: no sliding_friction for material '%s' against the beads" % material)


def summarise(ratio_to_normal, mu_w):
    ratio_to_normal = np.asarray(ratio_to_normal, dtype=float)
    if ratio_to_normal.size == 0:
        return 0, float("nan"), float("nan"), float("nan")
    mobilised = ratio_to_normal / mu_w
    return (ratio_to_normal.size, 100.0 * float(np.mean(mobilised >= SLIDING)),
            float(np.mean(ratio_to_normal)), float(np.mean(mobilised)))


def frame_ratios(frame, front_index, d):
    """(|f_t|/|f_n| at the front plane, the same at the rear wall's glued beads) of one frame."""
    contacts, particles = frame["contacts"], frame["particles"]
    f_n = np.linalg.norm(contacts["normal_forces"][...], axis=1)
    f_t = np.linalg.norm(contacts["tangential_forces"][...], axis=1)
    wall = contacts["wall_indices"][...]
    loaded = f_n > 0.0
    front = (wall == front_index) & loaded

    ids = particles["ids"][...]
    order = np.argsort(ids)
    sorted_ids = ids[order]
    fixed = particles["is_fixed"][...].astype(bool)[order]
    position = particles["positions"][...][order]
    radial = np.hypot(position[:, 1], position[:, 2])
    outermost = radial[fixed].max() if fixed.any() else 0.0
    rear_bead = fixed & (position[:, 0] < d) & (radial < MANTLE_SHARE * outermost)
    pair = (wall < 0) & loaded
    first = np.searchsorted(sorted_ids, contacts["first_ids"][...])
    second = np.searchsorted(sorted_ids, np.where(pair, contacts["second_ids"][...], sorted_ids[0]))
    first, second = np.clip(first, 0, ids.size - 1), np.clip(second, 0, ids.size - 1)
    one_glued = fixed[first] ^ fixed[second]
    glued_side = np.where(fixed[first], first, second)
    rear = pair & one_glued & rear_bead[glued_side]
    return f_t[front] / f_n[front], f_t[rear] / f_n[rear]


def analyse(path, every):
    with h5py.File(path, "r") as run:
        config = text(run["metadata"]["config_text"][()])
        d = float(text(run["metadata"]["extra"]["mean_diameter_m"][()]))
        names = wall_names(config)
        if "front" not in names:
            sys.exit("%s: the config has no wall named 'front' (walls: %s)" % (path, names))
        materials = {wall_material(config, name) for name in names}
        mu_front = pair_friction(config, wall_material(config, "front"), materials)
        # The rear wall's glued beads take its material (glued_layer).
        mu_rear = pair_friction(config, wall_material(config, "rear"), materials)
        frames = sorted(run["frames"])[::every]
        front, rear = [], []
        for name in frames:
            f, r = frame_ratios(run["frames"][name], names.index("front"), d)
            front.append(f)
            rear.append(r)
    rows = []
    for label, ratios, mu_w in (("front plane", front, mu_front), ("rear glued beads", rear, mu_rear)):
        rows.append((label, mu_w) + summarise(np.concatenate(ratios) if ratios else [], mu_w))
    return len(frames), rows


def main(argv):
    every = 10
    runs = []
    for arg in argv:
        if arg.startswith("--every="):
            every = int(arg.split("=", 1)[1])
            if every < 1:
                sys.exit("--every=%d: must be >= 1" % every)
        elif arg.startswith("--"):
            sys.exit("unknown flag %s\n%s" % (arg, __doc__))
        else:
            runs.append(arg)
    if not runs:
        sys.exit(__doc__)
    for path in runs:
        frame_count, rows = analyse(path, every)
        print("%s: %d frames" % (path, frame_count))
        for label, mu_w, count, sliding, mean_ratio, mobilised in rows:
            print("  %-17s mu_w %.2f: %6d contacts, %5.1f %% sliding, |f_t|/|f_n| %.3f, "
                  "|f_t|/(mu_w |f_n|) %.3f" % (label, mu_w, count, sliding, mean_ratio, mobilised))


if __name__ == "__main__":
    main(sys.argv[1:])
