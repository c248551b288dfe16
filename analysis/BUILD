package(default_visibility = ["//visibility:public"])

# Command-line front end: bazel run //analysis:granular_analyze -- <command> <run.h5> [--flags]
# The only analysis target that reads HDF5 (through granular/io's RunReader).
cc_binary(
    name = "granular_analyze",
    srcs = ["granular_analyze.cc"],
    deps = [
        "//analysis/coarse_grain",
        "//analysis/coarse_grain:wall_velocity",
        "//analysis/coordination",
        "//analysis/fabric",
        "//analysis/layers",
        "//analysis/polar",
        "//analysis/region",
        "//analysis/repose:dynamic_angle",
        "//analysis/repose:pile_angle",
        "//analysis/stress",
        "//analysis/table",
        "//analysis/voronoi",
        "//granular/common:constants",
        "//granular/common:status_macros",
        "//granular/io:hdf5_reader",
        "//granular/io:snapshot",
        "//granular/sim:stationary_walls",
        "//granular/sim:study_config",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "granular_analyze_test",
    size = "small",
    srcs = ["granular_analyze_test.cc"],
    data = [":granular_analyze"],
    deps = [
        "//granular/io:hdf5_writer",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)
