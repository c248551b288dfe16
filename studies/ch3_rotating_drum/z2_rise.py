#!/usr/bin/python3
"""z_2 read as the depth where δθ(z) has risen a fixed step above its plateau: a steadier
reading of the bottom of the dense layer than the breakpoint of the study's fit.

    /usr/bin/python3 studies/ch3_rotating_drum/z2_rise.py out/<dir>/<stem>.h5 [...] [--rise=1.5]

The run (drum_observables.h, analysis/layers) places z_2 at a breakpoint of a four-segment fit
to δθ(z). Below the plateau δθ bends upward gently, so a sub-degree change of the profile can
move that breakpoint by a grid row or more: between the halves and quarters of one 5 s window
z_2 spreads by ~0.8 d̄ while the profile repeats to about a degree (README "Window to window").
This reads the same bend off <stem>.profiles.csv by a level instead:
  * the profile is smoothed by a three-row running mean (the rows are 1 d̄ apart);
  * the plateau floor P is the smallest smoothed δθ between the run's z_surf and z_th (the
    thesis's dense layer, §3.4), and z_min is where it lies;
  * z_2 by rise is the first depth below z_min where the smoothed δθ reaches P + rise,
    interpolated linearly between the two rows around it; h_f by rise = z_2 − z_surf.
It is a diagnostic beside the thesis's rule, not a replacement: the rise (degrees, default
1.5) is a choice, and the printout gives the run's own z_2 and h_f beside it.
"""
import sys

import numpy as np

from drum_tables import positive_number, read_csv, read_results, run_stem, runs_and_flag

DEFAULT_RISE_DEG = 1.5


def parse_rise(text):
    """The --rise value in degrees, > 0; anything else exits naming the flag."""
    return positive_number(text, "z2_rise.py", "--rise", "a number of degrees > 0")


def smoothed(z, delta_theta):
    """Rows with a δθ, and the three-row running mean at the inner ones."""
    keep = np.isfinite(delta_theta)
    z, delta_theta = z[keep], delta_theta[keep]
    mean = (delta_theta[:-2] + delta_theta[1:-1] + delta_theta[2:]) / 3.0
    return z[1:-1], mean


def rise_depth(z, delta_theta, z_surf, z_th, rise):
    """(z_2 by rise, plateau floor P); z_2 is NaN where δθ never reaches P + rise below the
    floor, P is NaN where no smoothed row lies in [z_surf, z_th]."""
    depth, mean = smoothed(np.asarray(z, float), np.asarray(delta_theta, float))
    dense = np.flatnonzero((depth >= z_surf) & (depth <= z_th))
    if dense.size == 0:
        return float("nan"), float("nan")
    floor_row = dense[np.argmin(mean[dense])]
    floor = mean[floor_row]
    level = floor + rise
    for row in range(floor_row, depth.size - 1):
        if mean[row + 1] >= level:
            share = (level - mean[row]) / (mean[row + 1] - mean[row])
            return float(depth[row] + share * (depth[row + 1] - depth[row])), float(floor)
    return float("nan"), float(floor)


def main(argv):
    usage = __doc__
    rise_text, runs = runs_and_flag(argv, "--rise", "--rise=<degrees>", "z2_rise.py", usage)
    rise = DEFAULT_RISE_DEG if rise_text is None else parse_rise(rise_text)
    for run in runs:
        results = read_results(run)
        profiles = read_csv(run_stem(run) + ".profiles.csv")
        z_surf, z_2, z_th = (results["z_surf_diameters"], results["z_2_diameters"],
                             results["z_th_diameters"])
        z_2_rise, floor = rise_depth(profiles["z_over_d"], profiles["delta_theta_deg"], z_surf,
                                     z_th, rise)
        print("%s: plateau floor %.2f deg; z_2 by a %.2f deg rise %.2f d (h_f %.2f d); "
              "fit's z_2 %.2f d (h_f %.2f d); z_th %.2f d"
              % (run, floor, rise, z_2_rise, z_2_rise - z_surf, z_2, z_2 - z_surf, z_th))


if __name__ == "__main__":
    main(sys.argv[1:])
