#!/usr/bin/python3
"""α (App. C.5) read at several window lengths, and the bracket its noise bias leaves.

    /usr/bin/python3 studies/ch3_rotating_drum/alpha_window.py <run.h5> <block.h5> [...]

The first file is the full run (or its lite record); the others are re-analyses of the same run
over parts of its window (`drum_reanalyse --sampling_block=k/n --output_run=...`). Each file's
window length is its /results sample_window_s.

α is the angle between the major axes of the time-averaged stress and strain-rate deviators. The
noise left in those averages tilts the axes in random directions, and an angle taken as a
magnitude only grows with noise: α read over a window of length T is the true α plus a bias
that grows as T shrinks. Per box, α(σ) = E|θ + σ Z| with noise σ ∝ T^(-1/2) is convex and
increasing in σ, and so is any mean of such boxes over a depth band. Hence, in expectation:

  * α over the longest window is an upper bound of the true α;
  * the straight line through the two longest windows in σ ∝ T^(-1/2), followed to σ = 0, is a
    lower bound (a convex function lies above its secant lines outside their interval).

The lower bound needs every box's noise below the random-axis saturation (two random axes in 3D
are 1 rad ≈ 57° apart on average), where α(σ) bends over and stops being convex. Sampled
tensors (alpha_window_test) keep the bound while the shorter window's α stays below about 30°;
so each band reports how many of its boxes read above SATURATION_GUARD_DEG over the shorter
window, and its lower bound is marked not guaranteed when any does.

Both bands use the full run's layers for every file (z_surf..z_th, and z_th..z_3, as
drum_observables's alpha_flowing_deg and alpha_creep_deg), so a window changes only the α
profile, not the band it is averaged over. Per window length, the mean over its blocks is taken.
"""
import sys

import numpy as np

from drum_tables import read_csv, read_results, run_stem

BANDS = ("flowing", "creep")
SATURATION_GUARD_DEG = 25.0
# The mean angle between two random axes in 3D (density sin θ on [0, 90°]: ∫ θ sin θ dθ = 1 rad).
# A band that reads this or more over its whole window is noise throughout: its readings need
# not rise as the window shortens, and it brackets nothing.
RANDOM_AXES_MEAN_DEG = float(np.degrees(1.0))
WINDOW_GROUP_TOLERANCE = 0.1


def band_rows(z, layers):
    """Masks of the depths z in z_surf..z_th and in z_th < z <= z_3."""
    # Exact comparisons, as drum_observables makes them in metres: z_th is a grid depth, and
    # which band its row falls in is decided there by rounding, which dividing both sides by
    # the same d̄ keeps.
    z_surf, z_th, z_3 = (layers["z_surf_diameters"], layers["z_th_diameters"],
                         layers["z_3_diameters"])
    return {"flowing": (z >= z_surf) & (z <= z_th), "creep": (z > z_th) & (z <= z_3)}


def band_means(profiles, layers):
    """Mean α over each band's rows of the width-averaged profile (as drum_observables's
    AddDepthRangeMean), NaN where a band has no row with an α."""
    alpha = profiles["alpha_deg"]
    has = np.isfinite(alpha)
    return {band: float(np.mean(alpha[rows & has])) if (rows & has).any() else float("nan")
            for band, rows in band_rows(profiles["z_over_d"], layers).items()}


def boxes_over_guard(boxes, layers):
    """Per band: (boxes with α above SATURATION_GUARD_DEG, boxes with an α)."""
    alpha = boxes["alpha_deg"]
    has = np.isfinite(alpha)
    return {band: (int(np.sum(rows & has & (alpha > SATURATION_GUARD_DEG))),
                   int(np.sum(rows & has)))
            for band, rows in band_rows(boxes["z_over_d"], layers).items()}


def by_window(readings):
    """[(T, {band: mean α}, [readings])] per window length, longest first. Blocks end on frame
    times, so the k/n blocks of one run differ by a frame or so: a file joins a group when its
    window is within WINDOW_GROUP_TOLERANCE of the group's longest, and the group's T and α
    are the means over its files."""
    groups = []
    for reading in sorted(readings, key=lambda r: -r["window_s"]):
        longest_s = groups[-1][0]["window_s"] if groups else None
        if groups and reading["window_s"] > (1.0 - WINDOW_GROUP_TOLERANCE) * longest_s:
            groups[-1].append(reading)
        else:
            groups.append([reading])
    return [(float(np.mean([r["window_s"] for r in group])),
             {b: float(np.mean([r["alpha"][b] for r in group])) for b in BANDS}, group)
            for group in groups]


def on_line(window_long_s, alpha_long, window_short_s, alpha_short, window_s):
    """The line through the two windows' (T^-1/2, α), at window T."""
    noise_long, noise_short = window_long_s ** -0.5, window_short_s ** -0.5
    slope = (alpha_short - alpha_long) / (noise_short - noise_long)
    return alpha_long + slope * (window_s ** -0.5 - noise_long)


def lower_bound(window_long_s, alpha_long, window_short_s, alpha_short):
    """The line at T^-1/2 = 0: an endless window."""
    return on_line(window_long_s, alpha_long, window_short_s, alpha_short, float("inf"))


def reading(run, layers):
    stem = run_stem(run)
    return {"window_s": read_results(run)["sample_window_s"],
            "alpha": band_means(read_csv(stem + ".profiles.csv"), layers),
            "over_guard": boxes_over_guard(read_csv(stem + ".boxes.csv"), layers)}


def brackets(windows):
    """Per band: (lower bound, upper bound, boxes above the guard in the shorter window, boxes
    with an α there), from the two longest windows."""
    (long_s, long_alpha, _), (short_s, short_alpha, short_group) = windows[0], windows[1]
    result = {}
    for band in BANDS:
        over = sum(r["over_guard"][band][0] for r in short_group)
        counted = sum(r["over_guard"][band][1] for r in short_group)
        low = lower_bound(long_s, long_alpha[band], short_s, short_alpha[band])
        result[band] = (max(low, 0.0), long_alpha[band], over, counted)
    return result


def main(args):
    runs = [a for a in args if not a.startswith("--")]
    if len(runs) < 2 or len(runs) != len(args):
        sys.exit(__doc__)
    layers = read_results(runs[0])
    windows = by_window([reading(run, layers) for run in runs])
    if len(windows) < 2:
        sys.exit("alpha_window.py: all files have the same window (%.3f s); a bracket needs the "
                 "full run and re-analyses of a shorter part of it" % windows[0][0])
    print("%s (layers: z_surf %.1f, z_th %.1f, z_3 %.1f d)" %
          (runs[0], layers["z_surf_diameters"], layers["z_th_diameters"], layers["z_3_diameters"]))
    for window_s, alpha, group in windows:
        print("  window %6.3f s (%d file%s): alpha flowing %.2f deg, creep %.2f deg" %
              (window_s, len(group), "" if len(group) == 1 else "s", alpha["flowing"],
               alpha["creep"]))
    for band, (low, high, over, counted) in brackets(windows).items():
        guard = ("holds" if over == 0 else
                 "not guaranteed: %d of %d boxes read above %.0f deg over the shorter window"
                 % (over, counted, SATURATION_GUARD_DEG))
        if high >= RANDOM_AXES_MEAN_DEG:
            print("  %-7s %.2f deg over the whole window, at or above the %.1f deg of random axes: "
                  "noise throughout, no bracket" % (band, high, RANDOM_AXES_MEAN_DEG))
            continue
        print("  %-7s true alpha in [%.2f, %.2f] deg (lower bound %s)" % (band, low, high, guard))
    if len(windows) > 2:
        # A convex α(σ) lies above the line beyond its two points too: a check of the model.
        (long_s, long_alpha, _), (short_s, short_alpha, _) = windows[0], windows[1]
        third_s, third_alpha, _ = windows[2]
        for band in BANDS:
            line = on_line(long_s, long_alpha[band], short_s, short_alpha[band], third_s)
            print("  %-7s at %.3f s the line gives %.2f deg, read %.2f: %s" %
                  (band, third_s, line, third_alpha[band],
                   "above, as convex" if third_alpha[band] >= line else
                   "below; convex wants above, so noise of the readings is as large"))


if __name__ == "__main__":
    main(sys.argv[1:])
