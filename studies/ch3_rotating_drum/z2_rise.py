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

Then, for every case with three or more of the given runs at two or more thesis speeds (the
sweep's rule), h_f by rise against log₁₀ of the thesis speed (Fig. 3.5(b)) as a least-squares
line, every run a point, with the fit's h_f slope beside it. A case is named as `drum_sweep`
names it (the file's stem without its `_w<speed>` and `_seed<N>` parts), so the fit's slope is
the sweep's `case<k>_h_f_diameters_per_speed_decade` over the same runs.
"""
import os
import re
import sys

import numpy as np

from drum_tables import positive_number, read_csv, read_results, run_stem, runs_and_flag
from mu_i_cut import least_squares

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


_SPEED_PART = re.compile(r"_w[0-9]+\.[0-9]+(?=_|$)")
_SEED_PART = re.compile(r"_(?:seed|fill)[0-9]+(?=_|$)")


def case_label(run):
    """drum_sweep's case of a run (DrumSweepCaseLabel): its stem without the first speed part
    `_w<digits>.<digits>` and then the first seed part `_seed<digits>` or `_fill<digits>`, each
    followed by `_` or the end."""
    stem = os.path.basename(run_stem(run))
    return _SEED_PART.sub("", _SPEED_PART.sub("", stem, count=1), count=1)


def slope_per_decade(speeds, values):
    """(slope of values against log₁₀ speed, its standard error): mu_i_cut's ordinary least
    squares, every point one weight, at least three points at two or more speeds."""
    x = np.log10(np.asarray(speeds, float))
    solution, errors = least_squares(np.column_stack([np.ones_like(x), x]),
                                     np.asarray(values, float))
    return float(solution[1]), float(errors[1])


def speed_series(readings):
    """{case: (runs, speeds, rise slope and error, fit slope and error)} for the cases with at
    least three runs at two or more thesis speeds, as drum_sweep fits its speed slopes; readings
    are (run, thesis speed, h_f by rise, fit's h_f)."""
    cases = {}
    for run, speed, h_f_rise, h_f_fit in readings:
        cases.setdefault(case_label(run), []).append((speed, h_f_rise, h_f_fit))
    series = {}
    for case, points in sorted(cases.items()):
        speeds = [p[0] for p in points]
        if len(points) < 3 or len(set(speeds)) < 2 or not all(np.isfinite(p[1]) for p in points):
            continue
        series[case] = (len(points), len(set(speeds)),
                        slope_per_decade(speeds, [p[1] for p in points]),
                        slope_per_decade(speeds, [p[2] for p in points]))
    return series


def read_run(run, rise):
    """A run's (thesis speed, z_surf, fit's z_2, z_th, z_2 by rise, plateau floor)."""
    results = read_results(run)
    profiles = read_csv(run_stem(run) + ".profiles.csv")
    z_surf, z_th = results["z_surf_diameters"], results["z_th_diameters"]
    z_2_rise, floor = rise_depth(profiles["z_over_d"], profiles["delta_theta_deg"], z_surf, z_th,
                                 rise)
    return (results["paper_speed_deg_per_s"], z_surf, results["z_2_diameters"], z_th, z_2_rise,
            floor)


def series_point(run, row):
    """The (run, thesis speed, h_f by rise, fit's h_f) that speed_series takes, from read_run."""
    speed, z_surf, z_2, _, z_2_rise, _ = row
    return run, speed, z_2_rise - z_surf, z_2 - z_surf


def main(argv):
    usage = __doc__
    rise_text, runs = runs_and_flag(argv, "--rise", "--rise=<degrees>", "z2_rise.py", usage)
    rise = DEFAULT_RISE_DEG if rise_text is None else parse_rise(rise_text)
    rows = [(run, read_run(run, rise)) for run in runs]
    for run, (_, z_surf, z_2, z_th, z_2_rise, floor) in rows:
        print("%s: plateau floor %.2f deg; z_2 by a %.2f deg rise %.2f d (h_f %.2f d); "
              "fit's z_2 %.2f d (h_f %.2f d); z_th %.2f d"
              % (run, floor, rise, z_2_rise, z_2_rise - z_surf, z_2, z_2 - z_surf, z_th))
    series = speed_series([series_point(run, row) for run, row in rows])
    for case, (count, speeds, rise_line, fit_line) in series.items():
        print("%s: h_f by a %.2f deg rise %+.2f +- %.2f d per decade of thesis speed (fit's h_f "
              "%+.2f +- %.2f), %d runs at %d speeds"
              % ((case, rise) + rise_line + fit_line + (count, speeds)))


if __name__ == "__main__":
    main(sys.argv[1:])
