# DEM physics test battery: every expected value comes from an analytic argument (see each
# file's header), every tolerance says where it comes from (CONVENTIONS.md §7).
package(default_visibility = ["//visibility:private"])

cc_library(
    name = "dem_test_util",
    testonly = True,
    visibility = ["//tests:__subpackages__"],
    hdrs = ["dem_test_util.h"],
    deps = [
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest",
    ],
)

cc_test(
    name = "collision_test",
    size = "small",
    srcs = ["collision_test.cc"],
    deps = [
        ":dem_test_util",
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

[cc_test(
    name = name,
    size = "small",
    srcs = [name + ".cc"],
    deps = [
        ":dem_test_util",
        "//granular/common:rng",
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
) for name in [
    "sliding_rolling_test",
    "rolling_resistance_test",
    "centered_damped_test",
    "energy_test",
    "removed_wall_test",
    "moving_wall_reach_test",
]]

cc_library(
    name = "pile_builder",
    testonly = True,
    hdrs = ["pile_builder.h"],
    deps = [
        ":dem_test_util",
        "//granular/common:rng",
    ],
)

cc_test(
    name = "statics_test",
    size = "medium",
    srcs = ["statics_test.cc"],
    deps = [
        ":dem_test_util",
        ":pile_builder",
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

# Pairs across force blocks: a 4,800-sphere periodic gas (three blocks), the same bits for any
# thread count and kernel, and total momentum kept to round-off.
cc_test(
    name = "force_blocks_test",
    size = "small",
    srcs = ["force_blocks_test.cc"],
    copts = ["-fopenmp"],
    deps = [
        ":dem_test_util",
        "//granular/common:rng",
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
        "@system_libs//:openmp",
    ],
)

cc_test(
    name = "determinism_test",
    size = "small",
    srcs = ["determinism_test.cc"],
    copts = ["-fopenmp"],
    deps = [
        ":dem_test_util",
        ":pile_builder",
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
        "@system_libs//:openmp",
    ],
)

[cc_test(
    name = name,
    size = "small",
    srcs = [name + ".cc"],
    deps = [
        ":dem_test_util",
        "//granular/common:rng",
        "//granular/sim:dem_system",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
) for name in [
    "periodic_test",
    "disk_2d_test",
]]
