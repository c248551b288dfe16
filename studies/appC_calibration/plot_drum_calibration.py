#!/usr/bin/python3
"""Fig. C.3-style plots of drum_calibration runs (App. C.2): theta_d against the rotation speed,
and the front-glass velocity v_yw(z) in linear and semi-log axes.

    /usr/bin/python3 studies/appC_calibration/plot_drum_calibration.py OUT_PREFIX RUN.h5 [RUN.h5 ...]

Each run file's /results gives theta_d_deg and theta_d_sd_deg (the frame-to-frame spread, the
thesis's error bars); <run>.front_velocity.csv beside it gives v_yw(z). The thesis speed and
mu_r come from the config stem (drum_w21_mu0.4[_mur<mu_r>]_w<speed>_<scale>; no _mur part means
the default mu_r = 0.03). Writes OUT_PREFIX.fig_c3.png and prints the table it plots.
"""
import csv
import os
import re
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

STEM = re.compile(r"^drum_.*?(?:_mur(?P<mur>[0-9.]+))?_w(?P<speed>[0-9]+\.[0-9]+)_[a-z]+$")


def describe(run):
    stem = os.path.basename(run)[:-3]
    match = STEM.match(stem)
    if not match:
        sys.exit("%s: not a drum config stem (drum_..._w<speed>_<scale>)" % run)
    mur = float(match.group("mur")) if match.group("mur") else 0.03
    with h5py.File(run, "r") as f:
        res = {k: float(f["results"][k][()]) for k in f["results"]}
    for key in ("theta_d_deg", "theta_d_sd_deg"):
        if key not in res:
            sys.exit("%s: /results lacks %s (not a drum_calibration run?)" % (run, key))
    # Bands with no bead near the glass have empty cells.
    rows = [r for r in csv.DictReader(open(run[:-3] + ".front_velocity.csv"))
            if r["v_yw_m_per_s"] not in ("", "-")]
    z = np.array([float(r["z_over_d"]) for r in rows])
    v = np.array([float(r["v_yw_m_per_s"]) for r in rows])
    sd = np.array([float(r["v_yw_temporal_sd_m_per_s"] or "nan") for r in rows])
    return dict(stem=stem, mur=mur, speed=float(match.group("speed")), res=res, z=z, v=v, sd=sd)


def main(prefix, runs):
    data = sorted((describe(r) for r in runs), key=lambda d: (d["mur"], d["speed"]))
    print("%-45s %6s %8s %14s %10s %8s" % ("run", "mu_r", "w [d/s]", "theta_d [deg]", "v_max",
                                          "lambda_w"))
    for d in data:
        r = d["res"]
        print("%-45s %6.2f %8.2f %7.2f +- %4.2f %10.4f %8.2f" % (
            d["stem"], d["mur"], d["speed"], r["theta_d_deg"], r["theta_d_sd_deg"],
            r.get("front_velocity_max_m_per_s", np.nan),
            r.get("front_velocity_decay_length_diameters", np.nan)))
    fig, (ax_a, ax_b, ax_c) = plt.subplots(1, 3, figsize=(13, 4))
    markers = {2.59: "o", 5.73: "s", 11.23: "^", 33.69: "D", 67.38: "v"}
    for mur in sorted({d["mur"] for d in data}):
        sel = [d for d in data if d["mur"] == mur]
        ax_a.errorbar([d["speed"] for d in sel], [d["res"]["theta_d_deg"] for d in sel],
                      yerr=[d["res"]["theta_d_sd_deg"] for d in sel], fmt="o-", capsize=3,
                      label=r"$\mu_r$ = %.2f" % mur)
        for d in sel:
            label = r"%.2f°/s, $\mu_r$ = %.2f" % (d["speed"], mur)
            marker = markers.get(d["speed"], "x")
            ax_b.errorbar(d["v"], d["z"], xerr=d["sd"], fmt=marker, ms=4, capsize=2, label=label)
            positive = d["v"] > 0
            ax_c.semilogx(d["v"][positive], d["z"][positive], marker, ms=4, label=label)
    ax_a.set_xlabel(r"thesis $\omega$ [°/s]")
    ax_a.set_ylabel(r"$\theta_d$ [°] (front image)")
    ax_a.legend(fontsize=7)
    for ax in (ax_b, ax_c):
        ax.set_xlabel(r"$v_{yw}$ [m/s]")
        ax.set_ylabel(r"$z/\bar d$")
        ax.invert_yaxis()
        ax.legend(fontsize=6)
    ax_a.set_title("(a)")
    ax_b.set_title("(b)")
    ax_c.set_title("(c)")
    fig.tight_layout()
    fig.savefig(prefix + ".fig_c3.png", dpi=120)
    print("wrote %s.fig_c3.png" % prefix)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
