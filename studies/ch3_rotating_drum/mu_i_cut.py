#!/usr/bin/python3
"""μ(I) refitted with the dense layer ending at another depth: how much of a field's μ_s and b
comes from the points between z_2 (where δθ(z) starts to rise again) and z_th (where |v| leaves
its exponential).

    /usr/bin/python3 studies/ch3_rotating_drum/mu_i_cut.py out/<dir>/<stem>.h5 [...]
        [--cut=z_th|z_2|<depth in d>]

The run (drum_observables.h, step 7) fits the width-averaged points of <stem>.profiles.csv
with z_surf <= z <= z_th and 0 < I <= 0.3 (the dilute-gas limit kDiluteInertialNumber). The
thesis has z_2 = z_th (§3.4); where the two differ, as in the narrow lite drum, --cut=z_2 ends
the fit at z_2 instead, and a number ends it at that depth. With --cut=z_th (the default) the
printout repeats the run's own mu_s, mu_i_slope_b, mu_1 and mu_2. Each run is printed, then,
for several runs, the fit over all their points (as drum_sweep pools them).

Each run's line also gives I at the cut depth, interpolated in log I between the grid rows
around it as analysis/layers InterpolateProfile does. At --cut=z_th that is the run's own I_th
(inertial_number_at_zth); at --cut=z_2 it is I_th read where the thesis reads it when
z_2 = z_th, "where the misalignment between χ^c and χ^f begins" (§3.4).

Both fits are linear least squares, unweighted, with standard errors from the scatter
(s² = residual sum / (n − 2)), as analysis/fit/least_squares.h: μ = μ_s + b I, and
μ = μ_1 (1 − w) + μ_2 w with w = I / (I + I_0), I_0 = 0.279 held fixed as in the thesis.
"""
import sys

import numpy as np

from drum_tables import positive_number, read_csv, read_results, run_stem, runs_and_flag

DILUTE_INERTIAL_NUMBER = 0.3  # drum_observables.h kDiluteInertialNumber (§3.4)
THESIS_I_0 = 0.279  # drum_observables.h kThesisI0 (§3.4)
CUTS = ("z_th", "z_2")


def parse_cut(text):
    """"z_th", "z_2" or a positive depth in d̄; anything else exits naming the flag."""
    if text in CUTS:
        return text
    return positive_number(text, "mu_i_cut.py", "--cut",
                           "z_th, z_2 or a depth > 0 in mean diameters")


def cut_depth(cut, layers):
    return layers[cut + "_diameters"] if cut in CUTS else cut


def fit_points(profiles, layers, cut):
    """The (I, μ) points the run's fit rule takes, with the dense layer ending at `cut`."""
    z, inertial, mu = (profiles["z_over_d"], profiles["inertial_number"],
                       profiles["friction_ratio"])
    keep = ((z >= layers["z_surf_diameters"]) & (z <= cut_depth(cut, layers)) &
            (inertial > 0.0) & (inertial <= DILUTE_INERTIAL_NUMBER) & np.isfinite(mu))
    return inertial[keep], mu[keep]


def inertial_number_at(profiles, depth):
    """I at `depth` [d̄], log-linear between the rows with a value around it; None outside them
    or where a neighbour's I is not positive."""
    z, inertial = profiles["z_over_d"], profiles["inertial_number"]
    has_value = np.isfinite(inertial)
    z, inertial = z[has_value], inertial[has_value]
    if z.size == 0 or not z[0] <= depth <= z[-1]:
        return None
    upper = max(1, int(np.searchsorted(z, depth, side="left")))
    if upper >= z.size:
        return float(inertial[-1])
    lower = upper - 1
    a, b = inertial[lower], inertial[upper]
    if not (a > 0.0 and b > 0.0):
        return None
    t = (depth - z[lower]) / (z[upper] - z[lower])
    return float(np.exp(np.log(a) + t * (np.log(b) - np.log(a))))


def least_squares(design, values):
    """Parameters and their standard errors from the scatter; None below 3 points."""
    points, parameters = design.shape
    if points < max(3, parameters + 1):
        return None
    solution, _, _, _ = np.linalg.lstsq(design, values, rcond=None)
    residual = values - design @ solution
    variance = residual @ residual / (points - parameters)
    errors = np.sqrt(np.diag(np.linalg.inv(design.T @ design)) * variance)
    return solution, errors


def fit_mu_i(inertial, mu):
    """{mu_s, b, mu_1, mu_2: (value, standard error)}; {} below 3 points."""
    linear = least_squares(np.column_stack([np.ones_like(inertial), inertial]), mu)
    if linear is None:
        return {}
    weight = inertial / (inertial + THESIS_I_0)
    non_linear = least_squares(np.column_stack([1.0 - weight, weight]), mu)
    names = ("mu_s", "b", "mu_1", "mu_2")
    values = np.concatenate([linear[0], non_linear[0]])
    errors = np.concatenate([linear[1], non_linear[1]])
    return {name: (v, e) for name, v, e in zip(names, values, errors)}


def line(label, inertial, mu):
    fits = fit_mu_i(inertial, mu)
    if not fits:
        return "  %s: %d points, too few to fit" % (label, inertial.size)
    return ("  %s: %d points, I = %.2g .. %.2g: " % (label, inertial.size, inertial.min(),
                                                       inertial.max()) +
            ", ".join("%s %.3f +- %.3f" % (name, value, error)
                      for name, (value, error) in fits.items()))


def main(args):
    cut_text, runs = runs_and_flag(args, "--cut", "--cut=z_th|z_2|<depth>", "mu_i_cut.py",
                                   __doc__)
    cut = parse_cut(cut_text or "z_th")
    pooled_inertial, pooled_mu = [], []
    for run in runs:
        layers = read_results(run)
        table = read_csv(run_stem(run) + ".profiles.csv")
        inertial, mu = fit_points(table, layers, cut)
        depth = cut_depth(cut, layers)
        at_cut = inertial_number_at(table, depth)
        print("%s: z_surf %.1f .. %s = %.1f d, I there %s" % (
            run, layers["z_surf_diameters"], cut, depth,
            "n/a" if at_cut is None else "%.3g" % at_cut))
        print(line("fit", inertial, mu))
        pooled_inertial.append(inertial)
        pooled_mu.append(mu)
    if len(runs) > 1:
        print("pooled over %d runs, each to its own %s:" % (len(runs), cut))
        print(line("fit", np.concatenate(pooled_inertial), np.concatenate(pooled_mu)))


if __name__ == "__main__":
    main(sys.argv[1:])
