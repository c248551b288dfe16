#!/usr/bin/python3
"""One PNG per observable from a diagnosis residual CSV: measured ± σ_meas and simulated ± σ_sim
against the coordinate (or the condition for scalars), with z underneath.
Usage: plot_residuals.py residuals.csv out_dir   (Debian python3-matplotlib)."""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(path, out_dir):
    rows = list(csv.DictReader(open(path)))
    os.makedirs(out_dir, exist_ok=True)
    for name in sorted({r["observable"] for r in rows}):
        sel = [r for r in rows if r["observable"] == name]
        fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 5),
                                          gridspec_kw={"height_ratios": [2, 1]})
        for cond in sorted({r["condition"] for r in sel}):
            pts = [r for r in sel if r["condition"] == cond]
            xs = [float(r["coordinate"]) if r["coordinate"] else i for i, r in enumerate(pts)]
            f = lambda k: [float(r[k]) for r in pts]
            top.errorbar(xs, f("measured"), yerr=f("measured_sigma"), fmt="o", label=f"real {cond}")
            top.errorbar(xs, f("simulated"), yerr=f("simulated_sigma"), fmt="s", mfc="none",
                         label=f"sim {cond}")
            bottom.plot(xs, f("standardised"), "o-", label=cond)
        for z in (-3, 3):
            bottom.axhline(z, color="r", ls="--", lw=0.8)
        bottom.axhline(0, color="k", lw=0.5)
        top.set_ylabel(name)
        top.legend(fontsize=7)
        bottom.set_ylabel("z")
        bottom.set_xlabel("coordinate" if sel[0]["coordinate"] else "row")
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, f"{name}.png"), dpi=100)
        plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
