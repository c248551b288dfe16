#!/usr/bin/python3
"""φ(I) of Fig. 3.2(a) read off each run's width-averaged profile at fixed inertial numbers, so
runs can be set side by side at equal I: the thesis finds "the one-to-one relation between φ
and I holds reasonably well, except for cases with W/d̄ ≃ 10".

    /usr/bin/python3 studies/ch3_rotating_drum/phi_i.py out/<dir>/<stem>.h5 [...] \
        [--levels=1e-3,3e-3,1e-2,3e-2,0.1] [--columns=-1,1]

Per run, from <stem>.profiles.csv (the drum-width averages) and the run's z_surf, or with
--columns=lo,hi from the mean over the grid columns lo <= x/d̄ <= hi of <stem>.boxes.csv (the
width average is that mean over every column, so a narrow drum's wall columns can be told from
its centre):
  * the rows from z_surf down, as long as I falls from row to row: I decreases with depth
    through the flowing layer, and the first row where it does not (the creep layer's noise,
    or the bottom) ends the branch, so each I on it names one depth;
  * at each level, φ interpolated linearly in log₁₀ I between the two rows around it (NaN
    where the branch does not reach the level).
Then, over all the runs given, each level's mean and sample sd (n − 1): pass one drum width's
runs to see its collapse, and another's to see how far it lies from it.
"""
import os
import sys
import warnings

import numpy as np

from drum_tables import box_grid, read_csv, read_results, run_stem, runs_and_flags

DEFAULT_LEVELS = (1e-3, 3e-3, 1e-2, 3e-2, 0.1)


def parse_levels(text):
    """The --levels value: comma-separated inertial numbers, each finite and > 0, increasing;
    anything else exits naming the flag and the value."""
    try:
        levels = [float(part) for part in text.split(",")]
    except ValueError:
        levels = []
    if (not levels or not all(np.isfinite(level) and level > 0.0 for level in levels)
            or any(b <= a for a, b in zip(levels, levels[1:]))):
        sys.exit("phi_i.py: --levels=%s: allowed is a comma-separated increasing list of "
                 "inertial numbers > 0" % text)
    return levels


def falling_branch(z, inertial_number, volume_fraction, z_surf):
    """(log₁₀ I, φ) on the rows from z_surf down while I falls strictly from row to row (rows
    without a positive I or a φ are skipped, not counted as a break)."""
    z = np.asarray(z, float)
    inertial_number = np.asarray(inertial_number, float)
    volume_fraction = np.asarray(volume_fraction, float)
    order = np.argsort(z)
    log_i, phi = [], []
    for row in order:
        if z[row] < z_surf or not (inertial_number[row] > 0.0) or np.isnan(volume_fraction[row]):
            continue
        value = np.log10(inertial_number[row])
        if log_i and value >= log_i[-1]:
            break
        log_i.append(value)
        phi.append(volume_fraction[row])
    return np.array(log_i), np.array(phi)


def phi_at(log_i, phi, levels):
    """φ at each inertial number in levels, linear in log₁₀ I on the branch; NaN outside it."""
    if log_i.size < 2:
        return [float("nan")] * len(levels)
    # np.interp wants increasing abscissae; the branch has I falling with depth.
    return [float(np.interp(np.log10(level), log_i[::-1], phi[::-1], left=np.nan, right=np.nan))
            for level in levels]


def parse_columns(text):
    """The --columns value: lo,hi in d̄ with lo <= hi; anything else exits naming the flag."""
    try:
        bounds = [float(part) for part in text.split(",")]
    except ValueError:
        bounds = []
    if len(bounds) != 2 or not all(np.isfinite(bounds)) or bounds[0] > bounds[1]:
        sys.exit("phi_i.py: --columns=%s: allowed is lo,hi (grid x in d̄, lo <= hi)" % text)
    return bounds


def column_profile(boxes, columns):
    """(z, I, φ) per grid row: the means over the boxes with columns[0] <= x/d̄ <= columns[1]
    (boxes without a value skipped, as the width average skips them); None when no column lies
    in the range."""
    xs, zs, inertial = box_grid(boxes, "inertial_number")
    _, _, phi = box_grid(boxes, "volume_fraction")
    inside = (xs >= columns[0]) & (xs <= columns[1])
    if not np.any(inside):
        return None
    with warnings.catch_warnings():  # a row with no value in the range reads NaN, as it should
        warnings.simplefilter("ignore", RuntimeWarning)
        return zs, np.nanmean(inertial[:, inside], axis=1), np.nanmean(phi[:, inside], axis=1)


def read_run(run, levels, columns=None):
    results = read_results(run)
    if columns is None:
        profiles = read_csv(run_stem(run) + ".profiles.csv")
        z, inertial, phi = (profiles["z_over_d"], profiles["inertial_number"],
                            profiles["volume_fraction"])
    else:
        profile = column_profile(read_csv(run_stem(run) + ".boxes.csv"), columns)
        if profile is None:
            sys.exit("phi_i.py: %s has no grid column in --columns=%g,%g"
                     % (run, columns[0], columns[1]))
        z, inertial, phi = profile
    log_i, branch_phi = falling_branch(z, inertial, phi, results["z_surf_diameters"])
    return phi_at(log_i, branch_phi, levels)


def main(argv):
    flags, runs = runs_and_flags(argv, ("--levels", "--columns"),
                                 "--levels=<I>,<I>,..., --columns=<lo>,<hi>", "phi_i.py", __doc__)
    levels = DEFAULT_LEVELS if "--levels" not in flags else parse_levels(flags["--levels"])
    columns = parse_columns(flags["--columns"]) if "--columns" in flags else None
    width = max(len(os.path.basename(run_stem(run))) for run in runs)
    print("%-*s  %s" % (width, "phi at I =", "  ".join("%8.3g" % level for level in levels)))
    table = []
    for run in runs:
        table.append(read_run(run, levels, columns))
        print("%-*s  %s" % (width, os.path.basename(run_stem(run)),
                            "  ".join("%8.4f" % value for value in table[-1])))
    if len(runs) >= 2:
        values = np.array(table)
        counts = np.sum(np.isfinite(values), axis=0)
        means = [np.nanmean(column) if n else np.nan for column, n in zip(values.T, counts)]
        sds = [np.nanstd(column, ddof=1) if n >= 2 else np.nan
               for column, n in zip(values.T, counts)]
        print("%-*s  %s" % (width, "mean", "  ".join("%8.4f" % m for m in means)))
        print("%-*s  %s" % (width, "sd (n - 1)", "  ".join("%8.4f" % s for s in sds)))


if __name__ == "__main__":
    main(sys.argv[1:])
