#!/usr/bin/python3
"""Fig. 3.4(c) and Fig. C.5 of the thesis: δθ and α over the drum's width and depth, one panel
per drum configuration at one speed, side by side on one depth axis and one colour scale.

    /usr/bin/python3 studies/ch3_rotating_drum/plot_panels.py <run>.h5 [...] --out=<name>.png

Each run (a run file or a kept lite record) gives a column of two panels drawn from
<stem>.boxes.csv beside it: δθ over the box grid (top, Fig. 3.4(c)) and α (bottom, Fig. C.5),
with z_th (grey) and the depth where |γ̇^d|/2Ω falls under 1 (green; dashed on the thesis
drum's clock, where a scaled drum turns faster than the thesis's). The panels follow the
thesis's order: W ≈ 10 d̄, periodic, then W ≈ 21 d̄ by rising wall friction; each is as wide
as its box grid, so a periodic slice is narrower than a walled drum. All runs must be at one
thesis speed (the figures compare configurations at 33.69 °/s).
"""
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from drum_tables import (box_grid, depth_where_deformation_falls_below, read_csv, read_results,
                         run_stem, runs_and_flag, thesis_clock_level)

# The thesis's left-to-right order of Figs. 3.4(c) and C.5.
_CASE_ORDER = {"w10": 0, "periodic": 1, "w21": 2}
_CASE = re.compile(r"drum_(w10|w21|periodic)(?:_mu([0-9.]+))?")


def case_of(stem):
    """The configuration part of a run's name ("w21_mu0.8", "periodic"), and the key that
    sorts it into the thesis's order; a name outside the thesis's cases sorts last."""
    name = stem.rsplit("/", 1)[-1]
    found = _CASE.match(name)
    if not found:
        return name, (len(_CASE_ORDER), 0.0, name)
    wall_friction = float(found.group(2)) if found.group(2) else 0.0
    label = found.group(1) + ("_mu" + found.group(2) if found.group(2) else "")
    return label, (_CASE_ORDER[found.group(1)], wall_friction, name)


def read_panel(run):
    stem = run_stem(run)
    results = read_results(run)
    label, order = case_of(stem)
    return {"label": label, "order": order, "results": results,
            "boxes": read_csv(stem + ".boxes.csv"),
            "profiles": read_csv(stem + ".profiles.csv")}


def colour_limits(panels, column):
    """From 0 to the 98th percentile of every panel's boxes together, so one box with a few
    contacts does not wash out the others."""
    values = np.concatenate([p["boxes"][column] for p in panels if column in p["boxes"]])
    values = values[np.isfinite(values)]
    return 0.0, float(np.percentile(values, 98.0)) if values.size else 1.0


def draw_lines(ax, panel):
    results, profiles = panel["results"], panel["profiles"]
    if "z_th_diameters" in results:
        ax.axhline(results["z_th_diameters"], color="grey", lw=1.0)
    own = depth_where_deformation_falls_below(profiles, results)
    if own is not None:
        ax.axhline(own, color="tab:green", lw=1.0)
    thesis_level = thesis_clock_level(results)
    if thesis_level is not None:
        thesis_clock = depth_where_deformation_falls_below(profiles, results, thesis_level)
        if thesis_clock is not None:
            ax.axhline(thesis_clock, color="tab:green", lw=1.0, ls="--")


def main(args):
    out, runs = runs_and_flag(args, "--out", "--out=<figure>.png", "plot_panels.py", __doc__)
    if not out or not out.endswith(".png"):
        sys.exit("plot_panels.py: --out must name the figure, ending in .png (got %r)" % out)
    panels = sorted((read_panel(run) for run in runs), key=lambda p: p["order"])
    speeds = sorted({round(p["results"]["paper_speed_deg_per_s"], 6) for p in panels})
    if len(speeds) > 1:
        sys.exit("plot_panels.py: the runs are at thesis speeds %s deg/s; the panels compare "
                 "configurations at one speed" % ", ".join("%g" % s for s in speeds))
    rows = [("delta_theta_deg", r"$\delta\theta$ [deg]", "magma")]
    if all("alpha_deg" in p["boxes"] for p in panels):
        rows.append(("alpha_deg", r"$\alpha$ [deg]", "viridis"))
    # Widths to scale, but a 3-box periodic slice still wide enough for its tick labels.
    widths = [max(len(np.unique(p["boxes"]["x_over_d"])), 5) for p in panels]
    fig, axes = plt.subplots(len(rows), len(panels), sharey=True, squeeze=False,
                             figsize=(1.2 + 0.16 * sum(widths) + 0.4 * len(panels),
                                      4.2 * len(rows)),
                             gridspec_kw={"width_ratios": widths})
    for row, (column, name, colours) in enumerate(rows):
        low, high = colour_limits(panels, column)
        for k, panel in enumerate(panels):
            ax = axes[row][k]
            xs, zs, grid = box_grid(panel["boxes"], column)
            mesh = ax.pcolormesh(xs, zs, grid, shading="nearest", cmap=colours, vmin=low,
                                 vmax=high)
            draw_lines(ax, panel)
            ax.set_xlabel(r"$x/\bar d$")
            ax.locator_params(axis="x", nbins=4)
            if row == 0:
                ax.set_title(panel["label"], fontsize=8)
        axes[row][0].set_ylabel(r"$z/\bar d$")
        fig.colorbar(mesh, ax=list(axes[row]), label=name, fraction=0.03, pad=0.02)
    axes[0][0].invert_yaxis()
    fig.suptitle("thesis %g°/s; grey $z_{th}$, green $|\\dot\\gamma^d|/2\\Omega = 1$ "
                 "(dashed: on the thesis drum's clock)" % speeds[0], fontsize=8)
    fig.savefig(out, dpi=120)
    print("%s: %s" % (out, ", ".join(p["label"] for p in panels)))


if __name__ == "__main__":
    main(sys.argv[1:])
