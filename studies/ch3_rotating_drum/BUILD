load("//studies/common:golden.bzl", "study_golden_test")

package(default_visibility = ["//visibility:public"])

exports_files(glob(["configs/*.pbtxt", "golden/*.pbtxt"]))

# Every Study config here, for //tests:study_configs_test.
filegroup(
    name = "study_configs",
    srcs = glob(["configs/*.pbtxt"]),
)

cc_library(
    name = "drum_observables",
    srcs = ["drum_observables.cc"],
    hdrs = ["drum_observables.h"],
    deps = [
        "//granular/common:status_macros",
        "//analysis/coarse_grain",
        "//analysis/fit:model_fits",
        "//analysis/layers",
        "//analysis/region",
        "//analysis/repose:drum_surface",
        "//analysis/table",
        "//analysis/voronoi",
        "//granular/common:constants",
        "//granular/io:snapshot",
        "//granular/sim:proto_vector",
        "//granular/sim:stationary_walls",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_binary(
    name = "rotating_drum",
    srcs = ["drum_main.cc"],
    data = glob(["configs/*.pbtxt"]),
    deps = [
        ":drum_observables",
        "//studies/common:study_main",
    ],
)

sh_test(
    name = "configs_up_to_date_test",
    size = "small",
    srcs = ["configs_up_to_date_test.sh"],
    data = ["make_configs.py"] + glob(["configs/*.pbtxt"]),
)

# alpha_columns.py (README "Near the walls") on a box field with known column means.
sh_test(
    name = "alpha_columns_test",
    size = "small",
    srcs = ["alpha_columns_test.sh"],
    data = [
        "alpha_columns.py",
        "alpha_columns_test.py",
        "drum_tables.py",
    ],
)

# wall_traction.py (README "Wall friction 0.8") on wall contacts with known force ratios.
sh_test(
    name = "wall_traction_test",
    size = "small",
    srcs = ["wall_traction_test.sh"],
    data = [
        "drum_tables.py",
        "wall_traction.py",
        "wall_traction_test.py",
    ],
)

# The kept lite records (README "Kept lite records"): complete, self-consistent, and pooled by
# drum_sweep.
sh_test(
    name = "lite_records_test",
    size = "small",
    srcs = ["lite_records_test.sh"],
    data = [
        ":drum_sweep",
        "README.md",
        "drum_tables.py",
        "lite_records_test.py",
        "mu_i_cut.py",
        "z2_rise.py",
    ] + glob(["lite_records/**"]),
)

# plot_panels.py (README "Figures": Figs. 3.4(c), C.5) on grids with known cells and on the kept
# lite records.
sh_test(
    name = "plot_panels_test",
    size = "small",
    srcs = ["plot_panels_test.sh"],
    data = [
        "drum_tables.py",
        "plot_panels.py",
        "plot_panels_test.py",
    ] + glob(["lite_records/*"]),
)

# phi_i.py (README "φ(I)") on profiles with a known log-linear φ(I) and on the kept records.
sh_test(
    name = "phi_i_test",
    size = "small",
    srcs = ["phi_i_test.sh"],
    data = [
        "drum_tables.py",
        "phi_i.py",
        "phi_i_test.py",
    ] + glob(["lite_records/*"]),
)

# z2_rise.py (README "Window to window") on δθ ramps with a known rise depth and on the kept
# records.
sh_test(
    name = "z2_rise_test",
    size = "small",
    srcs = ["z2_rise_test.sh"],
    data = [
        "drum_tables.py",
        "mu_i_cut.py",
        "z2_rise.py",
        "z2_rise_test.py",
    ] + glob(["lite_records/*"]),
)

# alpha_window.py (README "Window to window") on sampled noisy tensors with a known α, on
# tables written by the test, and against drum_observables's α on the kept records.
sh_test(
    name = "alpha_window_test",
    size = "small",
    srcs = ["alpha_window_test.sh"],
    data = [
        "alpha_window.py",
        "alpha_window_test.py",
        "drum_tables.py",
    ] + glob(["lite_records/**"]),
)

# One field from its config to its kept record and blocks, resumable (README "Kept lite
# records"): bazel run //studies/ch3_rotating_drum:lite_field -- --stem=... --work_dir=/abs/runs
sh_binary(
    name = "lite_field",
    srcs = ["lite_field.sh"],
    data = [
        ":drum_reanalyse",
        ":rotating_drum",
        "//studies/appC_calibration:drum_calibration",
        "drum_tables.py",
        "lite_field.py",
        "plot_drum.py",
        "wall_traction.py",
    ] + glob(["configs/*.pbtxt"]),
)

# lite_field.py end to end on short ci runs: what it makes, resuming, redoing nothing twice,
# another seed and another fill (four short runs and their re-reads, about 3 min).
sh_test(
    name = "lite_field_test",
    size = "large",
    srcs = ["lite_field_test.sh"],
    data = [
        ":drum_reanalyse",
        ":rotating_drum",
        "//studies/appC_calibration:drum_calibration",
        "configs/drum_w10_mu0.4_w33.69_ci.pbtxt",
        "drum_tables.py",
        "lite_field.py",
        "lite_field_test.py",
        "plot_drum.py",
        "wall_traction.py",
    ],
)

# drum_reanalyse end to end on a short ci run, as the lite records and their blocks are made
# (README "Kept lite records").
sh_test(
    name = "drum_reanalyse_test",
    size = "medium",
    srcs = ["drum_reanalyse_test.sh"],
    data = [
        ":drum_reanalyse",
        ":rotating_drum",
        "block_spread.py",
        "configs/drum_w10_mu0.4_w33.69_ci.pbtxt",
        "drum_reanalyse_test.py",
        "drum_tables.py",
    ],
)

# block_spread.py (README "Window to window") on records written by the test with known block
# values, and on every kept record's blocks.
sh_test(
    name = "block_spread_test",
    size = "small",
    srcs = ["block_spread_test.sh"],
    data = [
        "block_spread.py",
        "block_spread_test.py",
        "drum_tables.py",
    ] + glob(["lite_records/**"]),
)

# mu_i_cut.py (README "The narrow walled lite fields") on profiles with a known μ(I).
sh_test(
    name = "mu_i_cut_test",
    size = "small",
    srcs = ["mu_i_cut_test.sh"],
    data = [
        "drum_tables.py",
        "mu_i_cut.py",
        "mu_i_cut_test.py",
    ],
)

cc_test(
    name = "drum_observables_test",
    size = "small",
    srcs = ["drum_observables_test.cc"],
    data = [
        "configs/drum_periodic_w33.69_ci.pbtxt",
        "configs/drum_w10_mu0.4_w33.69_ci.pbtxt",
    ],
    deps = [
        ":drum_observables",
        "//analysis/coarse_grain",
        "//analysis/voronoi",
        "//granular/common:constants",
        "//granular/io:snapshot",
        "//granular/sim:study_config",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

cc_binary(
    name = "drum_reanalyse",
    srcs = ["drum_reanalyse_main.cc"],
    deps = [
        ":drum_observables",
        "//granular/common:status_macros",
        "//granular/io:atomic_file",
        "//granular/io:hdf5_reader",
        "//studies/common:run_file",
        "//studies/common:sampling_block",
        "//granular/io:hdf5_writer",
        "//granular/io:xdmf_sidecar",
        "@system_libs//:absl",
    ],
)

# ci golden: periodic slice at the Fig. 3.3(a) speed, ~2 min on one core (README.md).
study_golden_test(
    name = "rotating_drum_ci_golden_test",
    size = "large",
    binary = ":rotating_drum",
    config = "configs/drum_periodic_w33.69_ci.pbtxt",
    golden = "golden/drum_periodic_w33.69_ci.golden.pbtxt",
)

cc_library(
    name = "drum_sweep_lib",
    srcs = ["drum_sweep.cc"],
    hdrs = ["drum_sweep.h"],
    deps = [
        ":drum_observables",
        "//analysis/fit:least_squares",
        "//analysis/table",
        "//granular/io:hdf5_reader",
        "//granular/io:xdmf_sidecar",
        "//granular/sim:study_config",
        "//granular/sim:study_materials",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
    ],
)

# Thesis Fig. 3.5 over finished runs: pooled μ(I), μ against δθ in the creep layers, h_f and
# I_th against the speed (README.md "Sweeps").
cc_binary(
    name = "drum_sweep",
    srcs = ["drum_sweep_main.cc"],
    deps = [
        ":drum_sweep_lib",
        "//granular/common:status_macros",
        "//granular/io:atomic_file",
        "//granular/io:hdf5_writer",
        "//studies/common:version",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "drum_sweep_test",
    size = "small",
    srcs = ["drum_sweep_test.cc"],
    data = ["configs/drum_w21_mu0.6_w33.69_ci.pbtxt"],
    deps = [
        ":drum_sweep_lib",
        "//analysis/table",
        "//granular/io:hdf5_writer",
        "//proto:granular_cc_proto",
        "@system_libs//:gtest_main",
        "@system_libs//:protobuf",
    ],
)
