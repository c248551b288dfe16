#!/usr/bin/python3
"""Fig. 3.3- and Fig. 3.5(a)-style plots of one drum run from the tables the study writes.

    /usr/bin/python3 studies/ch3_rotating_drum/plot_drum.py out/ch3_rotating_drum/<stem>.h5

Reads <stem>.profiles.csv and <stem>.boxes.csv beside the run file, the layer depths and fits
from the run file's /results (h5py), and writes <stem>.profiles.png, <stem>.mu_i.png and, when
the tables carry α, <stem>.alpha.png (Fig. C.5: α over the grid, with z_th and the depth where
|γ̇^d|/2Ω = 1, and its width average against depth) and, when <stem>.surface_profile.csv is
there, <stem>.surface_profile.png (Fig. C.4: the whole surface and its departure from the central
line).
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from drum_tables import (box_grid, depth_where_deformation_falls_below, read_csv, read_results,
                         run_stem, thesis_clock_level)


def main(run):
    stem = run_stem(run)
    prof = read_csv(stem + ".profiles.csv")
    boxes = read_csv(stem + ".boxes.csv")
    res = read_results(run)
    z = prof["z_over_d"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(5, 7), sharex=True)
    top.semilogy(z, prof["speed_over_sqrt_gd"], "o", color="tab:red", ms=4)
    if "velocity_decay_length_diameters" in res:
        lam = res["velocity_decay_length_diameters"]
        zz = np.linspace(res.get("z_1_diameters", z[0]), res["z_th_diameters"], 20)
        i0 = np.nanargmin(np.abs(z - zz[0]))
        top.semilogy(zz, prof["speed_over_sqrt_gd"][i0] * np.exp(-(zz - z[i0]) / lam), "k-")
    top.set_ylabel(r"$|v|/\sqrt{g\bar d}$")
    bottom.errorbar(z, prof["delta_theta_deg"], yerr=prof["delta_theta_spread_deg"], fmt="o",
                    color="tab:blue", ms=4, label=r"3D axes, per frame (thesis rule)")
    if "delta_theta_flow_plane_deg" in prof:
        bottom.plot(z, prof["delta_theta_flow_plane_deg"], "^", color="tab:cyan", ms=3,
                    label="flow plane, time-averaged tensors")
    twin = bottom.twinx()
    twin.semilogy(z, prof["local_deformation"], "s", color="tab:green", ms=3,
                  label=r"$|\dot\gamma^d|/2\Omega$")
    # On the twin axes, which are drawn last, so no data point covers the legend.
    handles = bottom.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    twin.legend(handles, [h.get_label() for h in handles], fontsize=7, loc="upper center",
                framealpha=0.9)
    twin.axhline(1.0, color="tab:green", lw=0.8)
    # The same threshold on the thesis drum's clock.
    thesis_level = thesis_clock_level(res)
    if thesis_level is not None:
        twin.axhline(thesis_level, color="tab:green", lw=0.8, ls="--")
    twin.set_ylabel(r"$|\dot\gamma^d|/2\Omega$", color="tab:green")
    bottom.set_ylabel(r"$\delta\theta$ [deg]", color="tab:blue")
    bottom.set_xlabel(r"$z/\bar d$")
    for ax in (top, bottom):
        for key, style in (("z_surf_diameters", ":"), ("z_1_diameters", "--"),
                           ("z_2_diameters", "-."), ("z_th_diameters", "-"),
                           ("z_3_diameters", "--")):
            if key in res:
                ax.axvline(res[key], color="grey", ls=style, lw=0.8)
    top.set_title("%g°/s (thesis %g°/s), D = %g d̄" % (res["drum_speed_deg_per_s"],
                                                       res["paper_speed_deg_per_s"],
                                                       res["drum_diameter_diameters"]))
    fig.tight_layout()
    fig.savefig(stem + ".profiles.png", dpi=120)

    fig, ax = plt.subplots(figsize=(5, 4))
    ok = np.isfinite(boxes["inertial_number"]) & np.isfinite(boxes["friction_ratio"])
    ax.semilogx(boxes["inertial_number"][ok], boxes["friction_ratio"][ok], ".", color="grey",
                label="boxes")
    ok = np.isfinite(prof["inertial_number"]) & np.isfinite(prof["friction_ratio"])
    ax.semilogx(prof["inertial_number"][ok], prof["friction_ratio"][ok], "o", color="k",
                label="width averages")
    ii = np.logspace(-4, np.log10(0.3), 50)
    ax.semilogx(ii, 0.4148 + 0.8628 * ii, "b-", lw=0.8, label="thesis linear")
    ax.semilogx(ii, 0.4089 + (0.7643 - 0.4089) / (1 + 0.279 / ii), "b--", lw=0.8,
                label="thesis non-linear")
    if "mu_s" in res:
        ax.semilogx(ii, res["mu_s"] + res["mu_i_slope_b"] * ii, "r-", lw=0.8, label="ours linear")
    if "inertial_number_at_zth" in res:
        ax.axvline(res["inertial_number_at_zth"], color="grey", ls="-", lw=0.8)
    ax.set_xlabel("I")
    ax.set_ylabel(r"$\mu$")
    ax.set_ylim(0.2, 0.8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(stem + ".mu_i.png", dpi=120)

    if "alpha_deg" in boxes:
        plot_alpha(stem, boxes, prof, res)
    if os.path.exists(stem + ".surface_profile.csv"):
        plot_surface_profile(stem, read_csv(stem + ".surface_profile.csv"), res)


def plot_surface_profile(stem, surface, res):
    """Fig. C.4: the time-averaged whole surface and its departure from the central line."""
    h = surface["h_over_d"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(5, 5), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    top.plot(h, surface["surface_height_over_d"], "o", ms=3, color="k")
    slope = np.tan(np.radians(res["surface_angle_deg"]))
    top.plot(h, res["surface_height_at_axis_diameters"] + slope * h, "-", lw=0.8,
             color="tab:red", label=r"central line, $\theta_d$ = %.1f°" % res["surface_angle_deg"])
    top.set_ylabel(r"surface height / $\bar d$")
    top.set_aspect("equal", adjustable="datalim")
    top.legend(fontsize=7)
    bottom.plot(h, surface["departure_from_central_line_over_d"], "o-", ms=3, color="k")
    bottom.axhline(0.0, color="tab:red", lw=0.8)
    bottom.set_xlabel(r"$h/\bar d$ (horizontal, from the axis)")
    bottom.set_ylabel(r"departure / $\bar d$")
    if "surface_s_shape_deg" in res:
        top.set_title("ends %.1f° (upper), %.1f° (lower); S-shape %.2f°"
                      % (res["surface_angle_upper_end_deg"], res["surface_angle_lower_end_deg"],
                         res["surface_s_shape_deg"]), fontsize=8)
    fig.tight_layout()
    fig.savefig(stem + ".surface_profile.png", dpi=120)


def plot_alpha(stem, boxes, prof, res):
    xs, zs, alpha = box_grid(boxes, "alpha_deg")
    fig, (grid, side) = plt.subplots(1, 2, figsize=(6, 5), sharey=True,
                                     gridspec_kw={"width_ratios": [max(len(xs), 3), 6]})
    mesh = grid.pcolormesh(xs, zs, alpha, shading="nearest", cmap="viridis", vmin=0, vmax=60)
    fig.colorbar(mesh, ax=grid, label=r"$\alpha$ [deg]")
    grid.set_xlabel(r"$x/\bar d$")
    grid.set_ylabel(r"$z/\bar d$")
    # Above the free surface a box holds a few grazing contacts: no stress state to compare.
    bed = prof["z_over_d"] >= res.get("z_surf_diameters", -np.inf)
    side.errorbar(prof["alpha_deg"][bed], prof["z_over_d"][bed], xerr=prof["alpha_spread_deg"][bed],
                  fmt="o", ms=3, color="k")
    side.set_xlabel(r"$\alpha$ [deg], width average")
    unit_deformation = depth_where_deformation_falls_below(prof, res)
    for ax in (grid, side):
        if "z_th_diameters" in res:
            ax.axhline(res["z_th_diameters"], color="grey", lw=1.0)
        if unit_deformation is not None:
            ax.axhline(unit_deformation, color="tab:green", lw=1.0)
    grid.invert_yaxis()
    grid.set_title(r"grey $z_{th}$, green $|\dot\gamma^d|/2\Omega = 1$", fontsize=8)
    fig.tight_layout()
    fig.savefig(stem + ".alpha.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
