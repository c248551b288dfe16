load("//studies/common:golden.bzl", "study_golden_test")

package(default_visibility = ["//visibility:public"])

exports_files(glob(["configs/*.pbtxt", "golden/*.pbtxt"]))

# Every Study config here, for //tests:study_configs_test.
filegroup(
    name = "study_configs",
    srcs = glob(["configs/*.pbtxt"]),
)

cc_library(
    name = "column_collapse_observables",
    srcs = ["column_collapse_observables.cc"],
    hdrs = ["column_collapse_observables.h"],
    deps = [
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "column_collapse_observables_test",
    size = "small",
    srcs = ["column_collapse_observables_test.cc"],
    deps = [
        ":column_collapse_observables",
        "@system_libs//:gtest_main",
    ],
)

cc_binary(
    name = "column_collapse",
    srcs = ["column_collapse_main.cc"],
    data = glob(["configs/*.pbtxt"]),
    deps = [
        "//granular/common:status_macros",
        ":column_collapse_observables",
        "//studies/common:study_main",
    ],
)

study_golden_test(
    name = "column_collapse_ci_golden_test",
    size = "large",
    binary = ":column_collapse",
    config = "configs/column_collapse_ci.pbtxt",
    golden = "golden/column_collapse_ci.golden.pbtxt",
)

cc_library(
    name = "drum_calibration_observables",
    srcs = ["drum_calibration_observables.cc"],
    hdrs = ["drum_calibration_observables.h"],
    deps = [
        "//granular/common:status_macros",
        "//analysis/coarse_grain:wall_velocity",
        "//analysis/layers",
        "//analysis/repose:drum_surface",
        "//analysis/repose:dynamic_angle",
        "//analysis/table",
        "//granular/common:constants",
        "//granular/sim:proto_vector",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

# No golden: the walled drum costs 0.1-1.6 core-hours even at ci scale (see
# studies/ch3_rotating_drum/README.md); the analysis is shared with the ch3 golden.
cc_binary(
    name = "drum_calibration",
    srcs = ["drum_calibration_main.cc"],
    data = ["//studies/ch3_rotating_drum:configs/drum_w21_mu0.4_w02.59_ci.pbtxt",
            "//studies/ch3_rotating_drum:configs/drum_w21_mu0.4_w05.73_ci.pbtxt",
            "//studies/ch3_rotating_drum:configs/drum_w21_mu0.4_w11.23_ci.pbtxt"],
    deps = [
        ":drum_calibration_observables",
        "//studies/common:study_main",
    ],
)

# Fig. C.1(b)-(d): theta_r against mu_p, e or mu_r, seeds per point, CSV + PNG.
sh_binary(
    name = "column_collapse_sweep",
    srcs = ["column_collapse_sweep.sh"],
    data = [
        "column_collapse_sweep.py",
        ":column_collapse",
    ] + glob(["configs/*.pbtxt"]),
)

sh_test(
    name = "column_collapse_sweep_test",
    size = "small",
    srcs = ["column_collapse_sweep_test.sh"],
    data = [
        "column_collapse_sweep.py",
        "column_collapse_sweep_test.py",
        "configs/column_collapse_paper.pbtxt",
        ":column_collapse",
    ],
)
