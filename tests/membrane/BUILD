# Membranes of bonded spheres in the DEM stepping loop (granular/boundary/membrane.h, thesis
# ch. 4): statics against rigid and level-set contents, determinism and restart.
package(default_visibility = ["//visibility:private"])

cc_library(
    name = "membrane_test_util",
    testonly = True,
    hdrs = ["membrane_test_util.h"],
    deps = [
        "//granular/boundary:membrane",
        "//granular/sim:dem_system",
        "//tests/dem:dem_test_util",
        "@system_libs//:eigen",
        "@system_libs//:gtest",
    ],
)

cc_test(
    name = "wall_box_test",
    size = "small",
    srcs = ["wall_box_test.cc"],
    deps = [
        ":membrane_test_util",
        "//granular/boundary:membrane",
        "//granular/sim:dem_system",
        "//tests/dem:dem_test_util",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "level_set_content_test",
    size = "small",
    srcs = ["level_set_content_test.cc"],
    deps = [
        ":membrane_test_util",
        "//granular/boundary:membrane",
        "//granular/geometry:shape_library",
        "//granular/geometry:shape_sources",
        "//granular/sim:dem_system",
        "//tests/dem:dem_test_util",
        "//tests/lsdem:lsdem_test_util",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "determinism_test",
    size = "small",
    srcs = ["determinism_test.cc"],
    copts = ["-fopenmp"],
    deps = [
        ":membrane_test_util",
        "//granular/boundary:membrane",
        "//granular/common:rng",
        "//granular/sim:checkpoint",
        "//granular/sim:dem_system",
        "//tests/dem:dem_test_util",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
        "@system_libs//:openmp",
    ],
)

cc_test(
    name = "study_restart_test",
    size = "small",
    srcs = ["study_restart_test.cc"],
    deps = [
        "//granular/sim:study_config",
        "//tests:restart_testing",
        "//granular/sim:study_runner",
        "@system_libs//:gtest_main",
    ],
)
