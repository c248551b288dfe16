# LS-DEM in the DEM stepping loop: analytic checks of level-set bodies (collisions against the
# DEM sphere, free rigid rotors, statics, interlocking frames, determinism, restart).
package(default_visibility = ["//visibility:private"])

cc_library(
    name = "lsdem_test_util",
    testonly = True,
    visibility = ["//tests:__subpackages__"],
    hdrs = ["lsdem_test_util.h"],
    deps = [
        "//granular/geometry:level_set_shape",
        "//granular/geometry:shape_sources",
        "//granular/sim:dem_system",
        "//tests/dem:dem_test_util",
        "@system_libs//:eigen",
        "@system_libs//:gtest",
    ],
)

[cc_test(
    name = name,
    size = "small",
    srcs = [name + ".cc"],
    deps = [
        ":lsdem_test_util",
        "//granular/geometry:level_set_shape",
        "//granular/geometry:shape_library",
        "//granular/geometry:shape_sources",
        "//granular/common:rng",
        "//granular/contact:level_set_contact",
        "//granular/integrate:rigid_body",
        "//granular/sim:checkpoint",
        "//granular/sim:dem_system",
        "//granular/sim:level_set_contacts",
        "//tests/dem:dem_test_util",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
) for name in [
    "collision_test",
    "free_rotor_test",
    "resting_cube_test",
    "determinism_test",
    "frame_interlock_test",
    "ring_interlock_test",
]]

cc_test(
    name = "node_cache_test",
    size = "small",
    srcs = ["node_cache_test.cc"],
    data = ["//tests:configs/lsdem_node_cache_pile.pbtxt"],
    deps = [
        "//granular/sim:build_system",
        "//granular/sim:study_config",
        "//tests/dem:dem_test_util",
        "@system_libs//:gtest_main",
    ],
)
