#!/usr/bin/python3
"""Fig. 3.5-style plots of a drum sweep from the tables drum_sweep writes.

    /usr/bin/python3 studies/ch3_rotating_drum/plot_sweep.py out/<dir>/<prefix>.h5

Reads <prefix>.members.csv, .mu_i_points.csv and .creep_points.csv and the pooled fits in the
.h5's /results and the case names in its /metadata (h5py); writes <prefix>.fig3_5.png with
(a) mu(I) of every member with the pooled and the thesis fits, mu against delta-theta in the
creep layers, (b) h_f = z_2 - z_surf (and z_th - z_surf: the thesis has z_2 = z_th, and z_th comes from the
smoother |v| profile) and (c) I_th against the thesis speed, one line per case, read at z_th
and (dashed) at z_2, where the thesis reads it. Members of one case at one speed are seeds of
one flow field: (b) and (c) join the fields' means and draw the seeds' sample sd as error bars
(drum_sweep's .fields.csv lists the same means and sds).
"""
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from drum_tables import read_csv, run_stem, text

THESIS = {"mu_s": 0.4148, "b": 0.8628, "mu_1": 0.4089, "mu_2": 0.7643, "i_0": 0.279}


def draw_against_speed(ax, speeds, values, log, style, colour, label):
    """One case's values against the thesis speed. Members at one speed are seeds of one flow
    field (drum_sweep.h): the line joins the fields' means, with the sample sd (n − 1) as an
    error bar where a field has several seeds (for an inertial number, of log10), and each
    seed is a dot. Returns the line."""
    keep = np.isfinite(values) & (values > 0 if log else True)
    speeds, values = speeds[keep], (np.log10(values[keep]) if log else values[keep])
    field_speeds = np.unique(speeds)
    mean = np.array([np.mean(values[speeds == w]) for w in field_speeds])
    sd = np.array([np.std(values[speeds == w], ddof=1) if np.sum(speeds == w) > 1 else 0.0
                   for w in field_speeds])
    if log:
        y = 10.0 ** mean
        err = [y - 10.0 ** (mean - sd), 10.0 ** (mean + sd) - y]
    else:
        y, err = mean, sd
    kwargs = {"color": colour} if colour is not None else {}
    seeded = len(field_speeds) < len(speeds)
    line = ax.errorbar(field_speeds, y, yerr=err if seeded else None, fmt=style, capsize=2,
                       label=label + (" (seed mean ± sd)" if seeded else ""), **kwargs).lines[0]
    if seeded:
        ax.plot(speeds, 10.0 ** values if log else values, ".", color=line.get_color(), ms=3,
                alpha=0.6)
    ax.set_xscale("log")
    if log:
        ax.set_yscale("log")
    return line


def main(sweep):
    prefix = run_stem(sweep)
    members = read_csv(prefix + ".members.csv")
    points = read_csv(prefix + ".mu_i_points.csv")
    creep = read_csv(prefix + ".creep_points.csv")
    with h5py.File(sweep, "r") as f:
        res = {k: float(f["results"][k][()]) for k in f["results"]}
        extra = f["metadata"]["extra"] if "extra" in f["metadata"] else {}
        cases = {}
        for key in extra:
            if key.startswith("case_"):
                cases[int(key[5:])] = text(extra[key][()])
    fig, (ax_mu, ax_creep, ax_hf, ax_ith) = plt.subplots(1, 4, figsize=(17, 4))
    speeds = members["paper_speed_deg_per_s"]
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(speeds), 1)))
    member_case = members["case"].astype(int)
    mixed_cases = len(set(member_case)) > 1

    def case_name(k):
        return cases.get(k, "case %d" % k)

    def member_label(m):
        # Where cases are mixed, the speed alone would name two members alike.
        speed = "%g°/s" % speeds[m]
        return "%s, %s" % (case_name(member_case[m]), speed) if mixed_cases else speed

    for m, colour in enumerate(colours):
        sel = points.get("member", np.array([])) == m
        if np.any(sel):
            ax_mu.semilogx(points["inertial_number"][sel], points["friction_ratio"][sel], "o",
                           color=colour, ms=4, label=member_label(m))
        sel = creep.get("member", np.array([])) == m
        if np.any(sel):
            ax_creep.plot(creep["delta_theta_deg"][sel], creep["friction_ratio"][sel], "s",
                          color=colour, ms=4, label=member_label(m))
    i = np.logspace(-4, np.log10(0.3), 100)
    ax_mu.semilogx(i, THESIS["mu_s"] + THESIS["b"] * i, "k-", lw=1, label="thesis linear")
    ax_mu.semilogx(i, THESIS["mu_1"] + (THESIS["mu_2"] - THESIS["mu_1"]) / (1 + THESIS["i_0"] / i),
                   "k--", lw=1, label="thesis non-linear")
    if "mu_s" in res:
        ax_mu.semilogx(i, res["mu_s"] + res["mu_i_slope_b"] * i, "r-", lw=1,
                       label="sweep linear (%.3f + %.2f I)" % (res["mu_s"], res["mu_i_slope_b"]))
    if "mu_1" in res:
        ax_mu.semilogx(i, res["mu_1"] + (res["mu_2"] - res["mu_1"]) / (1 + THESIS["i_0"] / i),
                       "r--", lw=1, label="sweep non-linear")
    ax_mu.set_xlabel("I")
    ax_mu.set_ylabel(r"$\mu$")
    ax_mu.set_title("(a) z_surf ≤ z ≤ z_th")
    ax_mu.legend(fontsize=6)
    ax_creep.set_xlabel(r"$\delta\theta$ [deg]")
    ax_creep.set_ylabel(r"$\mu$")
    ax_creep.set_title("(a) creep: z_th < z ≤ z_3")
    ax_creep.legend(fontsize=6)
    for k in sorted(set(member_case)):
        in_case = members["case"] == k
        label = case_name(k)
        line = draw_against_speed(ax_hf, speeds[in_case], members["h_f_diameters"][in_case],
                                  False, "o-", None, label + r": $z_2 - z_{surf}$")
        draw_against_speed(ax_hf, speeds[in_case],
                           (members["z_th_diameters"] - members["z_surf_diameters"])[in_case],
                           False, "s--", line.get_color(), label + r": $z_{th} - z_{surf}$")
        line = draw_against_speed(ax_ith, speeds[in_case],
                                  members["inertial_number_at_zth"][in_case], True, "o-", None,
                                  label + r": at $z_{th}$")
        # Sweeps written before drum_sweep listed I at z_2 have no such column.
        if "inertial_number_at_z2" in members:
            draw_against_speed(ax_ith, speeds[in_case], members["inertial_number_at_z2"][in_case],
                               True, "s--", line.get_color(), label + r": at $z_2$")
    ax_hf.set_xlabel(r"thesis $\omega$ [°/s]")
    ax_hf.set_ylabel(r"$h_f/\bar d$")
    ax_hf.set_title("(b)")
    ax_hf.legend(fontsize=6)
    ax_ith.axhspan(1e-3, 1e-2, color="grey", alpha=0.2, label="thesis range")
    ax_ith.set_xlabel(r"thesis $\omega$ [°/s]")
    ax_ith.set_ylabel(r"$I_{th}$")
    ax_ith.set_title("(c)")
    ax_ith.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(prefix + ".fig3_5.png", dpi=120)
    print("wrote %s.fig3_5.png" % prefix)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
