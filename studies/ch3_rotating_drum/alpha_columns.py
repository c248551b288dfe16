#!/usr/bin/python3
"""α (App. C.5) column by column across the drum's width: how far the side walls turn the
principal axes of the stress away from those of the strain rate.

    /usr/bin/python3 studies/ch3_rotating_drum/alpha_columns.py out/<dir>/<stem>.h5 [...]
        [--layers_from=out/<dir>/<other>.h5]

Per run this prints, from <stem>.boxes.csv beside the run file, the mean box α of each grid
column x over three depth bands: the flowing layer z_surf..z_1, the dense layer z_1..z_th and
both, z_surf..z_th, then the mean over the centre columns (|x| <= 1 d̄) and over the two outermost
columns (the ones nearest the side walls), and the largest single box value of those two.

The layer depths come from the run file's /results, or from --layers_from: a re-analysis with
smaller boxes (box_length_xz_diameters = 1, to reach nearer the walls) places z_1 where its
noisier δθ(z) first dips, so the bands of the run itself are the ones to compare with.
"""
import sys

import numpy as np

from drum_tables import read_csv, read_results, run_stem, runs_and_flag


def mean_or_nan(values):
    return float(np.mean(values)) if values.size else float("nan")


def column_means(x, z, alpha, columns, z_begin, z_end):
    """Mean α of each column over z_begin <= z <= z_end, NaN where no box has a value; and the
    mask of the boxes inside the band that have one."""
    inside = (z >= z_begin) & (z <= z_end) & ~np.isnan(alpha)
    return {column: mean_or_nan(alpha[inside & (x == column)]) for column in columns}, inside


def summarise(boxes, layers):
    """Per depth band: its name, the column means, the centre and wall-column means over
    the boxes (not over the column means), and the largest wall-column box."""
    x, z, alpha = boxes["x_over_d"], boxes["z_over_d"], boxes["alpha_deg"]
    z_surf, z_1, z_th = (layers["z_surf_diameters"], layers["z_1_diameters"],
                         layers["z_th_diameters"])
    columns = sorted(set(x))
    centre = [c for c in columns if abs(c) <= 1.0]
    walls = [columns[0], columns[-1]]
    bands = []
    for name, z_begin, z_end in [("flowing z_surf..z_1", z_surf, z_1),
                                 ("dense z_1..z_th", z_1, z_th),
                                 ("z_surf..z_th", z_surf, z_th)]:
        means, inside = column_means(x, z, alpha, columns, z_begin, z_end)
        at_walls = alpha[inside & np.isin(x, walls)]
        bands.append({
            "name": name, "columns": means,
            "centre": mean_or_nan(alpha[inside & np.isin(x, centre)]),
            "walls": mean_or_nan(at_walls),
            "largest_wall_box": float(np.max(at_walls)) if at_walls.size else float("nan"),
            "wall_columns": walls,
        })
    return bands


def report(run, layers_run):
    layers = read_results(layers_run)
    print("%s (layers from %s: z_surf %.1f, z_1 %.1f, z_th %.1f d)" %
          (run, layers_run, layers["z_surf_diameters"], layers["z_1_diameters"],
           layers["z_th_diameters"]))
    for band in summarise(read_csv(run_stem(run) + ".boxes.csv"), layers):
        print("  %-20s " % band["name"] +
              " ".join("%g:%.1f" % (c, m) for c, m in band["columns"].items()))
        print("  %-20s centre %.1f deg, wall columns %.1f deg (x = %g, %g d), largest wall box "
              "%.1f deg" % ("", band["centre"], band["walls"], band["wall_columns"][0],
                            band["wall_columns"][1], band["largest_wall_box"]))


def main(args):
    layers_from, runs = runs_and_flag(args, "--layers_from", "--layers_from=<run.h5>",
                                      "alpha_columns.py", __doc__)
    for run in runs:
        report(run, layers_from or run)


if __name__ == "__main__":
    main(sys.argv[1:])
