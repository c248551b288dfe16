#!/usr/bin/python3
"""Writes every rotating-drum config (thesis Table 3.1 x five speeds x three scales) from ONE
definition, so the scales cannot drift apart, and prints the cost table of the README.

    /usr/bin/python3 studies/ch3_rotating_drum/make_configs.py            # write configs/
    /usr/bin/python3 studies/ch3_rotating_drum/make_configs.py --check    # exit 1 if stale
    /usr/bin/python3 studies/ch3_rotating_drum/make_configs.py --costs    # cost table only

Geometry (all scales): drum axis = world x through the origin, gravity -z, the drum turns at
+omega about +x, so the bed is lifted on the +y side and flows towards -y. The mantle (cylinder)
and, for walled drums, the rear plane x = 0 carry glued beads (motion group = their wall); the
front wall x = W0 is a flat plane without rolling friction. Periodic drums are periodic in x.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# Thesis §3.2-3.3: glass beads, d ~ N(1.125, 0.04^2) mm clipped to [1, 1.25] mm.
D_MEAN = 1.125e-3  # [m]
D_SD = 0.04e-3
D_MIN, D_MAX = 1.0e-3, 1.25e-3
RHO = 2450.0  # [kg/m^3]
G = 9.81  # [m/s^2]
RESTITUTION = 0.82
MU_P = 0.4
MU_R = 0.03
# App. C.2: the drum calibration tries mu_r = 0, 0.03, 0.05, 0.07 (bead-bead and bead-glued-bead;
# none on the flat front glass) at the calibration speed 11.23 and the validation speeds 2.59,
# 5.73 deg/s, walled W ~ 21 d with wall friction 0.4. 0.03 (the thesis's choice) is the default
# config of every case; the others get their own files, "drum_w21_mu0.4_mur<mu_r>_w<speed>_<scale>".
CALIBRATION_CASE = "w21_mu0.4"
CALIBRATION_MU_R = [0.0, 0.05, 0.07]
CALIBRATION_SPEEDS_DEG_PER_S = [2.59, 5.73, 11.23]
D_DRUM_PAPER = 0.277  # [m], 246 d
SPEEDS_DEG_PER_S = [2.59, 5.73, 11.23, 33.69, 67.38]
# Settled solid fraction used to count the beads of a half fill (random packing, before the
# dilation of flow).
PHI_FILL = 0.60
GLUED_COVERAGE = 0.5  # projected-area fraction, near random-sequential-deposition jamming

# Table 3.1: (case, W0 [m] or None for periodic, wall friction). W = W0 - d (rear glued layer).
CASES = [
    ("w21_mu0.2", 0.025, 0.2),
    ("w21_mu0.4", 0.025, 0.4),
    ("w21_mu0.6", 0.025, 0.6),
    ("w21_mu0.8", 0.025, 0.8),
    ("periodic", None, 0.4),
    ("w10_mu0.4", 0.012, 0.4),
]

# The three scales. What each preserves and gives up is in README.md; in short:
#   paper: the thesis drum (D = 246 d, W0 = 25/12 mm, periodic 24 mm), k_n = 2e5 m g/d.
#   lite:  D = 100 d (the thesis's D/d > 100 bound), periodic slice 5 d, k_n = 2e4 m g/d.
#   ci:    D = 48 d, periodic slice 5 d, k_n = 2e3 m g/d.
# All: Froude number omega^2 R / g of the thesis speed kept (omega scaled by sqrt(R_paper/R)),
# half fill, contact law and dt = t_c/10, W/d of the walled drums.
SCALES = {
    "paper": dict(overlap_guard=0.2, drum_d=246.0, k_scale=2e5, periodic_width=0.024, min_sample_s=10.0,
                  frame_interval_s=0.1, box_length_y_d=20, max_depth_d=100, surface_half_span_d=17,
                  grid_above_d=8),
    "lite": dict(overlap_guard=0.3, drum_d=100.0, k_scale=2e4, periodic_width=5 * D_MEAN, min_sample_s=5.0,
                 frame_interval_s=0.05, box_length_y_d=20, max_depth_d=45, surface_half_span_d=17,
                 grid_above_d=6),
    "ci": dict(overlap_guard=0.4, drum_d=48.0, k_scale=2e3, periodic_width=5 * D_MEAN, min_sample_s=1.0,
               frame_interval_s=0.02, box_length_y_d=10, max_depth_d=21, surface_half_span_d=10,
               grid_above_d=5),
}
SPIN_UP_DEG = 90.0       # at least: tilt to the dynamic angle (~30 deg) plus ~60 deg of flow
SPIN_UP_MAX_DEG = 360.0  # at most one turn; the spin-up ends earlier once steady:
STEADY_WINDOW_DEG = 45.0  # over the last 45 deg (past the ~30 deg tilt-up at the 90 deg minimum),
STEADY_MAX_TILT_CHANGE_DEG = 1.0     # the centre-of-mass tilt and the kinetic energy change by
STEADY_MAX_KINETIC_ENERGY_CHANGE = 0.2  # no more than the sampling window's stationarity test allows
MIN_SAMPLE_DEG = 60.0    # sampling window at least this much rotation ...
# Engine speed [particle-steps / s / core], measured on the 2-core machine (README "Cost"):
# beds up to ~50k beads (glued ones counted) ran at 4.3-7.0e6 on one core, rounded down to 4e6;
# the W ~ 21 d lite bed (101k beads) at 3.0e6 per core on two threads (its 67.38 and 33.69 deg/s
# fields). Larger beds are taken at the larger bed's rate (paper scale is not measured).
ENGINE_SPEED_SMALL_BED = 4.0e6
ENGINE_SPEED_LARGE_BED = 3.0e6
LARGE_BED_BEADS = 60000


def engine_speed(beads):
    return ENGINE_SPEED_SMALL_BED if beads < LARGE_BED_BEADS else ENGINE_SPEED_LARGE_BED


def mean_cubed_diameter():
    # E[d^3] of the clipped normal by quadrature (the clip is at +-3.1 sd, so ~ mean^3).
    n, s, w = 2000, 0.0, 0.0
    for k in range(n + 1):
        d = D_MIN + (D_MAX - D_MIN) * k / n
        p = math.exp(-0.5 * ((d - D_MEAN) / D_SD) ** 2)
        s += p * d ** 3
        w += p
    return s / w


def collision_time(k_scale):
    m = RHO * math.pi / 6 * D_MEAN ** 3
    k = k_scale * m * G / D_MEAN
    m_eff = 0.5 * m
    ln_e = math.log(RESTITUTION)
    zeta = -ln_e / math.sqrt(math.pi ** 2 + ln_e ** 2)
    return math.pi / (math.sqrt(k / m_eff) * math.sqrt(1 - zeta ** 2))


def plan(case, scale_name, speed_paper, mu_r=MU_R):
    name, w0, wall_mu = case
    sc = SCALES[scale_name]
    radius = 0.5 * sc["drum_d"] * D_MEAN
    if scale_name == "paper":
        radius = 0.5 * D_DRUM_PAPER
    periodic = w0 is None
    if periodic:
        width0 = sc["periodic_width"]
        bed_width = width0
        x_low = 0.0
    else:
        # Walled drums keep W0/d at every scale (the W/d ~ 21 and ~ 10 of Table 3.1).
        width0 = w0
        bed_width = w0 - D_MEAN
        x_low = D_MEAN
    omega_scale = math.sqrt(0.5 * D_DRUM_PAPER / radius)
    speed = speed_paper * omega_scale  # [deg/s], same Froude number as the thesis speed
    omega = speed * math.pi / 180
    froude = omega ** 2 * radius / G
    r_free = radius - D_MAX  # free beads stay inside the glued mantle layer
    v_bead = math.pi / 6 * mean_cubed_diameter()
    count = int(PHI_FILL * 0.5 * math.pi * r_free ** 2 * bed_width / v_bead)
    glued_mantle = int(GLUED_COVERAGE * 2 * math.pi * radius * width0 / (math.pi * (D_MEAN / 2) ** 2))
    glued_rear = 0 if periodic else int(GLUED_COVERAGE * math.pi * (radius - D_MAX) ** 2 /
                                        (math.pi * (D_MEAN / 2) ** 2))
    t_fill = max(0.3, 5 * math.sqrt(radius / G))
    t_spin = SPIN_UP_DEG / speed
    t_spin_max = SPIN_UP_MAX_DEG / speed
    t_steady_window = STEADY_WINDOW_DEG / speed
    t_sample = max(MIN_SAMPLE_DEG / speed, sc["min_sample_s"])
    dt = 0.1 * collision_time(sc["k_scale"])
    steps = (t_fill + t_spin + t_sample) / dt
    beads = count + glued_mantle + glued_rear
    particle_steps = steps * beads
    rate = engine_speed(beads)
    return dict(name=name, mu_r=mu_r, scale=scale_name, periodic=periodic, width0=width0, bed_width=bed_width,
                x_low=x_low, wall_mu=wall_mu, radius=radius, speed=speed, speed_paper=speed_paper,
                froude=froude, count=count, glued=glued_mantle + glued_rear, t_fill=t_fill,
                t_spin=t_spin, t_spin_max=t_spin_max, t_steady_window=t_steady_window,
                t_sample=t_sample, dt=dt, steps=steps,
                particle_steps=particle_steps, engine_speed=rate,
                core_hours=particle_steps / rate / 3600, sc=sc)


def file_stem(p):
    variant = "" if p["mu_r"] == MU_R else "_mur%.2f" % p["mu_r"]
    return "drum_%s%s_w%05.2f_%s" % (p["name"], variant, p["speed_paper"], p["scale"])


def vec(x=0.0, y=0.0, z=0.0):
    parts = []
    if x: parts.append("x: %.9g" % x)
    if y: parts.append("y: %.9g" % y)
    if z: parts.append("z: %.9g" % z)
    return "{ %s }" % " ".join(parts) if parts else "{ }"


def config_text(p):
    sc = p["sc"]
    r = p["radius"]
    margin = 2 * D_MAX
    sizes = ("sizes { mean_diameter_m: %.9g standard_deviation_m: %.9g min_diameter_m: %.9g "
             "max_diameter_m: %.9g }" % (D_MEAN, D_SD, D_MIN, D_MAX))
    rotation = ("rotation { center_m { } axis { x: 1 } angular_speed_deg_per_s: %.9g "
                "start_time_s: %.9g }" % (p["speed"], p["t_fill"]))
    lines = []
    a = lines.append
    a("# GENERATED by studies/ch3_rotating_drum/make_configs.py -- do not edit; edit the script.")
    a("# Rotating drum (thesis §3.3, Table 3.1): case %s, thesis speed %.2f deg/s, scale %s."
      % (p["name"], p["speed_paper"], p["scale"]))
    a("# D = %.1f d (R = %.4g m), %s, omega = %.4g deg/s (Froude omega^2 R/g = %.3g, as the thesis"
      % (2 * r / D_MEAN, r, "periodic slice W = %.2f d" % (p["width0"] / D_MEAN) if p["periodic"]
         else "W0 = %.4g m (W = %.1f d), wall friction %.1f" % (p["width0"], p["bed_width"] / D_MEAN,
                                                                p["wall_mu"]), p["speed"], p["froude"]))
    a("# speed at D = 246 d), k_n = %.0e m g/d, dt = t_c/10 = %.3g s. ~%d free + ~%d glued beads;"
      % (sc["k_scale"], p["dt"], p["count"], p["glued"]))
    a("# fill %.3g s, spin-up %.3g-%.3g s (%.0f-%.0f deg: ends once steady), sampling %.3g s: "
      "%.3g particle-steps at the shortest spin-up (~%.2g core-hours at %.0e particle-steps/s)." % (
          p["t_fill"], p["t_spin"], p["t_spin_max"], SPIN_UP_DEG, SPIN_UP_MAX_DEG, p["t_sample"],
          p["particle_steps"], p["core_hours"], p["engine_speed"]))
    if p["mu_r"] != MU_R:
        a("# App. C.2 calibration variant: rolling friction mu_r = %g (bead-bead and bead-glued-bead)"
          " instead of %g." % (p["mu_r"], MU_R))
    a('name: "ch3_rotating_drum"')
    a("seed: 1")
    a("dimension: 3")
    a("domain {")
    a("  min_m %s" % vec(0.0 if p["periodic"] else -margin, -r - margin, -r - margin))
    a("  max_m %s" % vec(p["width0"] if p["periodic"] else p["width0"] + margin, r + margin, r + margin))
    if p["periodic"]:
        a("  periodic_x: true")
    a("}")
    a("gravity_m_per_s2 { z: -9.81 }")
    a('materials { name: "glass" density_kg_per_m3: %g }' % RHO)
    a('materials { name: "wall_glass" density_kg_per_m3: %g }' % RHO)
    a('materials { name: "front_glass" density_kg_per_m3: 2500 }')
    a("contact {")
    a("  hooke {")
    a("    normal_stiffness_in_mean_weight_per_diameter: %.9g" % sc["k_scale"])
    a("    tangential_to_normal_stiffness_ratio: 0.2857142857142857")
    a("    damping_from_restitution: true")
    a("  }")
    a("  rolling { model: EPSD2 }")
    a("  default_pair { sliding_friction: %g rolling_friction: %g restitution: %g }"
      % (MU_P, p["mu_r"], RESTITUTION))
    a('  pairs { first: "glass" second: "wall_glass" coefficients { sliding_friction: %g '
      'rolling_friction: %g restitution: %g } }' % (p["wall_mu"], p["mu_r"], RESTITUTION))
    a('  pairs { first: "glass" second: "front_glass" coefficients { sliding_friction: %g '
      'rolling_friction: 0 restitution: %g } }' % (p["wall_mu"], RESTITUTION))
    a("}")
    # Free beads: a lattice over the drum's bounding box clipped to the inside of the glued layer,
    # filled bottom-up until the half-fill count.
    a("particles {")
    a('  material: "glass"')
    a("  " + sizes)
    a("  lattice {")
    # Walled drums: start clear of the rear glued layer (beads up to D_MAX thick).
    a("    box_min_m %s" % vec(0.0 if p["periodic"] else D_MAX, -r, -r))
    a("    box_max_m %s" % vec(p["width0"], r, r))
    a("    spacing_in_max_diameters: 1.02")
    a("    jitter_fraction: 0.5")
    a("    max_count: %d" % p["count"])
    a("    inside_cylinder { axis_point_m { } axis { x: 1 } radius_m: %.9g }" % (r - D_MAX))
    a("  }")
    a("}")
    a("particles {")
    a('  material: "wall_glass"')
    a("  " + sizes)
    a('  glued_layer { wall: "mantle" coverage: %g }' % GLUED_COVERAGE)
    a("}")
    if not p["periodic"]:
        a("particles {")
        a('  material: "wall_glass"')
        a("  " + sizes)
        a('  glued_layer { wall: "rear" coverage: %g inside_cylinder { axis_point_m { } axis { x: 1 } '
          'radius_m: %.9g } }' % (GLUED_COVERAGE, r - D_MAX))
        a("}")
    a('walls { name: "mantle" material: "wall_glass" cylinder { axis_point_m { } axis { x: 1 } '
      'radius_m: %.9g } %s rolling_friction: true }' % (r, rotation))
    if not p["periodic"]:
        a('walls { name: "rear" material: "wall_glass" plane { point_m { } normal { x: 1 } } %s '
          'rolling_friction: true }' % rotation)
        a('walls { name: "front" material: "front_glass" plane { point_m %s normal { x: -1 } } %s '
          'rolling_friction: false }' % (vec(p["width0"]), rotation))
    a("integrator {")
    a("  scheme: VELOCITY_VERLET")
    a("  time_step_fraction_of_collision_time: 0.1")
    a("  neighbor_skin_m: %.9g" % (0.25 * D_MEAN))
    a("}")
    if sc["overlap_guard"] != 0.2:
        # Softened k_n: beads poured from the top of the drum hit the bed at sqrt(2 g 2R)
        # (~1 m/s at ci scale), a transient overlap of ~0.2-0.3 r that the default guard (0.2 r)
        # would stop; overlaps in the stationary flow stay below ~0.05 r (README).
        a("guards { max_overlap_fraction_of_radius: %g }" % sc["overlap_guard"])
    a('stages { name: "fill" duration_s: %.9g }' % p["t_fill"])
    # Spin-up until steady (README, "Stationarity criterion"): the tilt of the free beads' centre
    # of mass about the drum axis is the surface angle of the half-filled bed.
    a('stages { name: "spin_up" duration_s: %.9g minimum_duration_s: %.9g until_steady { '
      'window_s: %.9g max_tilt_change_deg: %g max_kinetic_energy_relative_change: %g '
      'axis_point_m { } axis { x: 1 } } }' % (
          p["t_spin_max"], p["t_spin"], p["t_steady_window"], STEADY_MAX_TILT_CHANGE_DEG,
          STEADY_MAX_KINETIC_ENERGY_CHANGE))
    a('stages { name: "sample" duration_s: %.9g }' % p["t_sample"])
    a('output { path: "%s.h5" frame_interval_s: %.9g frames_start_stage: "sample" write_contacts: true '
      'time_series_interval_s: %.9g }' % (file_stem(p), sc["frame_interval_s"], sc["frame_interval_s"]))
    # Analysis (drum_observables.h): the sampling window, the bed and the §3.3 grid.
    x_mid = 0.5 * (p["x_low"] + p["width0"])
    half_w = 0.5 * p["bed_width"] / D_MEAN
    if p["periodic"]:
        x_first, x_last = -math.floor(half_w) + 1, math.floor(half_w) - 1
    elif p["bed_width"] / D_MEAN > 15:
        x_first, x_last = -8, 9  # thesis grid for W ~ 21 d (origin at mid-width)
    else:
        x_first, x_last = -3, 4  # thesis grid for W ~ 10 d
    params = [
        ("drum_radius_m", r),
        ("bed_width_m", p["bed_width"]),
        ("analysis_origin_x_m", x_mid),
        ("grid_x_first_diameters", x_first),
        ("grid_x_last_diameters", x_last),
        ("grid_depth_above_axis_diameters", sc["grid_above_d"]),
        ("grid_max_depth_diameters", sc["max_depth_d"]),
        ("box_length_y_diameters", sc["box_length_y_d"]),
        ("surface_half_span_diameters", sc["surface_half_span_d"]),
        ("paper_speed_deg_per_s", p["speed_paper"]),
    ]
    for key, value in params:
        a('analysis_parameters { key: "%s" value: %.9g }' % (key, value))
    return "\n".join(lines) + "\n"


def all_plans():
    for scale in ("ci", "lite", "paper"):
        for case in CASES:
            for speed in SPEEDS_DEG_PER_S:
                yield plan(case, scale, speed)
        case = next(c for c in CASES if c[0] == CALIBRATION_CASE)
        for speed in CALIBRATION_SPEEDS_DEG_PER_S:
            for mu_r in CALIBRATION_MU_R:
                yield plan(case, scale, speed, mu_r)


def cost_table():
    rows = ["| scale | case | ω_thesis [°/s] | ω [°/s] | Fr | beads (free+glued) | Δt [s] | simulated [s] | particle-steps | core-hours |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for p in all_plans():
        rows.append("| %s | %s | %.2f | %.3g | %.2g | %d+%d | %.2g | %.3g | %.2g | %.3g |" % (
            p["scale"], p["name"], p["speed_paper"], p["speed"], p["froude"], p["count"],
            p["glued"], p["dt"], p["t_fill"] + p["t_spin"] + p["t_sample"], p["particle_steps"],
            p["core_hours"]))
    return "\n".join(rows)


def cost_summary():
    """The README's cost table: one row per scale and geometry, core-hours per thesis speed (the
    wall frictions and the C.2 rolling-friction variants cost the same as their W ~ 21 d case)."""
    rows = ["| scale | geometry | D/d̄ | beads free + glued | k_n [m̄g/d̄] | Δt [s] | particle-steps/s per core | "
            "core-hours at ω_thesis = %s °/s |" % " / ".join("%.2f" % w for w in SPEEDS_DEG_PER_S),
            "|---|---|---|---|---|---|---|---|"]
    plans = [p for p in all_plans() if p["mu_r"] == MU_R]
    seen = set()
    for p in plans:
        geometry = ("periodic, W = %.1f d̄" % (p["width0"] / D_MEAN) if p["periodic"] else
                    "W0 = %.0f mm (W ≈ %.0f d̄)" % (p["width0"] * 1e3, p["bed_width"] / D_MEAN))
        key = (p["scale"], geometry)
        if key in seen:
            continue
        seen.add(key)
        same = [q for q in plans if q["scale"] == p["scale"] and q["name"] == p["name"]]
        hours = " / ".join(rounded(q["core_hours"]) for q in sorted(same, key=lambda q: q["speed_paper"]))
        rows.append("| %s | %s | %.0f | %d + %d | %.0e | %.2g | %.1e | %s |" % (
            p["scale"], geometry, 2 * p["radius"] / D_MEAN, p["count"], p["glued"],
            p["sc"]["k_scale"], p["dt"], p["engine_speed"], hours))
    paper = [q for q in plans if q["scale"] == "paper"]
    rows.append("")
    rows.append("paper programme (%d flow fields): %.2g core-hours, %.2g particle-steps" % (
        len(paper), sum(q["core_hours"] for q in paper), sum(q["particle_steps"] for q in paper)))
    return "\n".join(rows)


def rounded(value):
    """Two significant figures, written without an exponent."""
    if value >= 100:
        digits = len(str(int(value))) - 2
        return "%d" % round(value, -digits)
    return "%.2g" % value


def main(argv):
    if "--costs" in argv:
        print(cost_table())
        return 0
    if "--cost-summary" in argv:
        print(cost_summary())
        return 0
    stale = []
    for p in all_plans():
        path = os.path.join(HERE, "configs", file_stem(p) + ".pbtxt")
        text = config_text(p)
        if "--check" in argv:
            if not os.path.exists(path) or open(path).read() != text:
                stale.append(path)
        else:
            with open(path, "w") as f:
                f.write(text)
    if stale:
        print("stale configs (run make_configs.py):\n  " + "\n  ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
