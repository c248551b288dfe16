#!/usr/bin/python3
"""φ(I) of Fig. 3.2(a) read off each run's width-averaged profile at fixed inertial numbers, so
runs can be set side by side at equal I: the thesis finds "the one-to-one relation between φ
and I holds reasonably well, except for cases with W/d̄ ≃ 10".

    /usr/bin/python3 studies/ch3_rotating_drum/phi_i.py out/<dir>/<stem>.h5 [...] \
        [--levels=1e-3,3e-3,1e-2,3e-2,0.1]

Per run, from <stem>.profiles.csv and the run's z_surf:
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

import numpy as np

from drum_tables import read_csv, read_results, run_stem, runs_and_flag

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


def read_run(run, levels):
    results = read_results(run)
    profiles = read_csv(run_stem(run) + ".profiles.csv")
    log_i, phi = falling_branch(profiles["z_over_d"], profiles["inertial_number"],
                                profiles["volume_fraction"], results["z_surf_diameters"])
    return phi_at(log_i, phi, levels)


def main(argv):
    levels_text, runs = runs_and_flag(argv, "--levels", "--levels=<I>,<I>,...", "phi_i.py",
                                      __doc__)
    levels = DEFAULT_LEVELS if levels_text is None else parse_levels(levels_text)
    width = max(len(os.path.basename(run_stem(run))) for run in runs)
    print("%-*s  %s" % (width, "phi at I =", "  ".join("%8.3g" % level for level in levels)))
    table = []
    for run in runs:
        table.append(read_run(run, levels))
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
