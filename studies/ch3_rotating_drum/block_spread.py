#!/usr/bin/python3
"""A field's own window-to-window spread, from its kept halves and quarters, and whether two
fields differ beyond it.

    /usr/bin/python3 studies/ch3_rotating_drum/block_spread.py <record.h5> [<record.h5>]
        [--quantities=<name>,<name>,...]

Each record's blocks are the re-analyses of its run over the k-th of n consecutive parts of the
sampling window (lite_records/blocks/<stem>_b<k>of<n>.h5, `drum_reanalyse --sampling_block=k/n`;
README "Window to window"). Per /results scalar the script prints the whole window's value and
the sample sd (n − 1) of a half and of a quarter. A window average spreads as
1/√(block length), so the whole window carries the quarters' sd / √4 (the halves' sd / √2 where
no quarters are kept): that is its window error. The sd of four blocks has three degrees of
freedom, so the error is itself known to about ±40 %, and two halves' sd to a factor of two or
more: one record's halves against its quarters cannot tell a quantity that averages down from
one that does not. The README's records can ("Window to window"): the readings at breakpoints
of the fits (z_2, z_th, z_3, h_f, I at z_th and at z_2, the δθ plateau between z_1 and z_2, the
steady-creep layer below z_2) spread no less over halves than over quarters, so their window
error is printed with "≥", a lower bound, and so is any difference that involves one.

With two records, their difference (second − first), its error (the two window errors in
quadrature: windows of different runs are independent) and the difference in units of it.
This is the spread of one window of one fill only; seeds and fills spread some quantities
further (README "Seed to seed at W ≈ 21 d̄").

α is left out of the default list: it is biased upwards by the window's noise, and
alpha_window.py brackets it instead.
"""
import math
import os
import sys

import numpy as np

from drum_tables import kept_blocks, read_results, run_stem, runs_and_flag

DEFAULT_QUANTITIES = (
    "surface_angle_deg", "surface_s_shape_deg", "z_surf_diameters", "z_2_diameters",
    "z_th_diameters", "h_f_diameters", "log10_inertial_number_at_zth",
    "log10_inertial_number_at_z2", "delta_theta_plateau_deg", "mu_s", "mu_i_slope_b", "mu_2",
    "velocity_decay_length_diameters", "creep_friction_ratio", "creep_volume_fraction",
    "steady_creep_thickness_from_z2_diameters")
# Read at a breakpoint of the |v| or δθ fit, or averaged between such breakpoints: these do not
# average down with the window (README "Window to window").
BREAKPOINT_READINGS = frozenset((
    "z_2_diameters", "z_th_diameters", "z_3_diameters", "h_f_diameters",
    "inertial_number_at_zth", "inertial_number_at_z2", "log10_inertial_number_at_zth",
    "log10_inertial_number_at_z2", "delta_theta_plateau_deg",
    "steady_creep_thickness_diameters", "steady_creep_thickness_paper_clock_diameters",
    "steady_creep_thickness_from_z2_diameters",
    "steady_creep_thickness_from_z2_paper_clock_diameters"))
USAGE = __doc__


def sample_sd(values):
    """Sample sd (n − 1) of the finite values; NaN with fewer than two."""
    finite = [v for v in values if math.isfinite(v)]
    return float(np.std(finite, ddof=1)) if len(finite) >= 2 else float("nan")


def spread(halves, quarters):
    """(sd of a half, sd of a quarter, window error) of one quantity from its block values; the
    window error from the finest kept family."""
    sd_half = sample_sd(halves) if halves else float("nan")
    sd_quarter = sample_sd(quarters) if quarters else float("nan")
    if math.isfinite(sd_quarter):
        error = sd_quarter / 2.0
    elif math.isfinite(sd_half):
        error = sd_half / math.sqrt(2.0)
    else:
        error = float("nan")
    return sd_half, sd_quarter, error


def record_spreads(record, quantities):
    """{quantity: (whole, halves, quarters, sd half, sd quarter, error, lower_bound)}; exits
    naming the record when it has no kept halves or quarters, or lacks a quantity."""
    families = kept_blocks(record)
    if 2 not in families and 4 not in families:
        sys.exit("block_spread.py: %s has no kept halves or quarters (lite_records/blocks/%s_b<k>"
                 "of<n>.h5; drum_reanalyse --sampling_block=k/n writes them from the run file)"
                 % (record, os.path.basename(run_stem(record))))
    results = read_results(record)
    blocks = {n: [read_results(path) for path in families.get(n, [])] for n in (2, 4)}
    table = {}
    for quantity in quantities:
        if quantity not in results:
            sys.exit("block_spread.py: %s has no /results/%s (allowed: its /results scalars)"
                     % (record, quantity))
        halves = [b.get(quantity, float("nan")) for b in blocks[2]]
        quarters = [b.get(quantity, float("nan")) for b in blocks[4]]
        table[quantity] = ((results[quantity], halves, quarters) + spread(halves, quarters)
                           + (quantity in BREAKPOINT_READINGS,))
    return table


def difference(first, second):
    """(second − first, its error, the difference over its error) of two records' rows."""
    delta = second[0] - first[0]
    error = math.hypot(first[5], second[5])
    return delta, error, (delta / error if error > 0.0 else float("nan"))


def bounded_text(value, lower_bound):
    """An error as printed: with "≥" when it is only a lower bound."""
    return ("≥ %.4g" if lower_bound else "%.4g") % value


def main(args):
    quantities_text, records = runs_and_flag(args, "--quantities", "--quantities=<name>,...",
                                             "block_spread.py", USAGE)
    if len(records) > 2:
        sys.exit("block_spread.py: one or two records, got %d" % len(records))
    quantities = (DEFAULT_QUANTITIES if quantities_text is None
                  else [q for q in quantities_text.split(",") if q])
    if not quantities:
        sys.exit("block_spread.py: --quantities=%s names no quantity" % quantities_text)
    tables = [record_spreads(record, quantities) for record in records]
    width = max(len(q) for q in quantities)
    for record, table in zip(records, tables):
        print("%s" % record)
        print("  %-*s %12s %12s %12s %14s" % (width, "quantity", "whole", "sd of a half",
                                              "sd of a qrtr", "window error"))
        for quantity in quantities:
            row = table[quantity]
            print("  %-*s %12.6g %12.4g %12.4g %14s" % (width, quantity, row[0], row[3], row[4],
                                                        bounded_text(row[5], row[6])))
    if len(tables) == 2:
        print("difference %s − %s" % (os.path.basename(run_stem(records[1])),
                                      os.path.basename(run_stem(records[0]))))
        print("  %-*s %12s %14s %10s" % (width, "quantity", "difference", "error", "sigmas"))
        for quantity in quantities:
            first, second = tables[0][quantity], tables[1][quantity]
            delta, error, sigmas = difference(first, second)
            bound = first[6] or second[6]
            # With a lower-bound error the difference is at most that many errors, in size.
            print("  %-*s %+12.4g %14s %10s" % (
                width, quantity, delta, bounded_text(error, bound),
                ("≤ %.1f" % abs(sigmas)) if bound else ("%+.1f" % sigmas)))


if __name__ == "__main__":
    main(sys.argv[1:])
