#!/usr/bin/python3
"""How much of a run's δθ(z) is the per-frame scatter of the fabric's major axes.

    /usr/bin/python3 studies/ch3_rotating_drum/dtheta_scatter.py out/<dir>/<stem>.h5 [...]

The thesis's rule (3D major axes of each frame's χ^c and χ^f, then the frame average) adds each
frame's sampling scatter of the two axes to their true misalignment. For N contacts per box and
frame, an axis picked from a tensor of deviatoric anisotropy a scatters by ~1/(a √N), so a
scatter-dominated δθ follows C/(a_c √N) with one constant C. Per run this prints, over
z_surf <= z <= z_3 (from the run file's /results and <stem>.profiles.csv beside it): C = δθ a_c √N
(median and range), the log-log slope and correlation of δθ against a_c √N, a_c, N and δθ at
both ends of the plateau z_1..z_2, and the mean α (App. C.5) above and below z_th.
"""
import sys

import numpy as np

from drum_tables import read_csv, read_results, run_stem


def report(run):
    stem = run_stem(run)
    profiles = read_csv(stem + ".profiles.csv")
    z = profiles["z_over_d"]
    delta_theta = profiles["delta_theta_deg"]
    anisotropy = profiles["contact_anisotropy"]
    contacts = profiles["contacts_per_box_frame"]
    alpha = profiles["alpha_deg"]
    res = read_results(run)
    z_surf, z_1, z_2 = res["z_surf_diameters"], res["z_1_diameters"], res["z_2_diameters"]
    z_3, z_th = res["z_3_diameters"], res["z_th_diameters"]
    sharpness = anisotropy * np.sqrt(contacts)
    bed = (z >= z_surf) & (z <= z_3) & np.isfinite(delta_theta) & np.isfinite(sharpness)
    constant = delta_theta[bed] * sharpness[bed]
    x, y = np.log(sharpness[bed]), np.log(delta_theta[bed])
    slope = np.polyfit(x, y, 1)[0]
    print("%s: C = δθ a_c √N over z_surf..z_3 = %.0f° (median; %.0f-%.0f°), "
          "δθ ∝ (a_c √N)^%.2f, r = %.2f, %d depths"
          % (stem, np.median(constant), constant.min(), constant.max(), slope,
             np.corrcoef(x, y)[0, 1], bed.sum()))
    plateau = np.where((z >= z_1) & (z <= z_2) & np.isfinite(sharpness))[0]
    if plateau.size:
        first, last = plateau[0], plateau[-1]
        print("  plateau z = %.1f..%.1f d̄: a_c %.2f -> %.2f, N %.0f -> %.0f, a_c √N %.1f -> %.1f, "
              "δθ %.1f -> %.1f°" % (z[first], z[last], anisotropy[first], anisotropy[last],
                                    contacts[first], contacts[last], sharpness[first],
                                    sharpness[last], delta_theta[first], delta_theta[last]))
    flowing = (z >= z_surf) & (z <= z_th)
    creep = (z > z_th) & (z <= z_3)
    print("  α: %.1f° (max %.1f°) for z_surf..z_th, %.1f° (max %.1f°) for z_th..z_3"
          % (np.nanmean(alpha[flowing]), np.nanmax(alpha[flowing]), np.nanmean(alpha[creep]),
             np.nanmax(alpha[creep])))


if __name__ == "__main__":
    for path in sys.argv[1:]:
        report(path)
