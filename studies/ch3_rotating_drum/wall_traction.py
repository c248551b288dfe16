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
and the mean |f_t|/(μ_w |f_n|). μ_w is the sliding friction of the free beads' material against
the front wall's material or the rear glued beads' material, from the config's pairs or its
default pair, as the engine resolves it.
"""
import sys

import h5py
import numpy as np

from drum_tables import read_text_format, text

SLIDING = 0.99  # |f_t| at >= 99 % of the Coulomb limit counts as sliding
MANTLE_SHARE = 0.9


def _one(message, field, default=None):
    values = message.get(field)
    return values[0] if values else default


def wall_frictions(config_text):
    """(wall names in config order, μ_w at the front plane, μ_w at the rear wall's glued beads),
    resolved as the engine does: the coefficients of the pair (free beads' material, the other
    side's material), else the default pair."""
    try:
        config = read_text_format(config_text)
    except ValueError as error:
        sys.exit("wall_traction: the run's config_text: %s" % error)
    walls = config.get("walls", [])
    names = [_one(wall, "name") for wall in walls]
    free = {_one(block, "material") for block in config.get("particles", [])
            if "glued_layer" not in block}
    if len(free) != 1:
        sys.exit("wall_traction: the config has %d free-bead materials (%s); one is needed"
                 % (len(free), sorted(free)))
    bead = free.pop()
    contact = _one(config, "contact", {})

    def sliding_friction(other):
        for pair in contact.get("pairs", []):
            if {_one(pair, "first"), _one(pair, "second")} == {bead, other}:
                return _one(_one(pair, "coefficients", {}), "sliding_friction", 0.0)
        return _one(_one(contact, "default_pair", {}), "sliding_friction", 0.0)

    def material_of(wall):
        return _one(walls[names.index(wall)], "material") if wall in names else None

    rear_glued = [_one(block, "material") for block in config.get("particles", [])
                  if _one(_one(block, "glued_layer", {}), "wall") == "rear"]
    rear = rear_glued[0] if rear_glued else material_of("rear")
    mu_front = sliding_friction(material_of("front")) if "front" in names else None
    mu_rear = sliding_friction(rear) if rear is not None else None
    return names, mu_front, mu_rear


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
        names, mu_front, mu_rear = wall_frictions(text(run["metadata"]["config_text"][()]))
        d = float(text(run["metadata"]["extra"]["mean_diameter_m"][()]))
        if "front" not in names:
            sys.exit("%s: the config has no wall named 'front' (walls: %s)" % (path, names))
        if mu_rear is None:
            sys.exit("%s: the config has no wall named 'rear' nor beads glued to one" % path)
        frames = sorted(run["frames"])[::every]
        front, rear = [], []
        for name in frames:
            f, r = frame_ratios(run["frames"][name], names.index("front"), d)
            front.append(f)
            rear.append(r)
    rows = []
    walls = (("front plane", front, mu_front), ("rear glued beads", rear, mu_rear))
    for label, ratios, mu_w in walls:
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
