package(default_visibility = ["//visibility:public"])

cc_library(
    name = "pile_angle",
    srcs = ["pile_angle.cc"],
    hdrs = ["pile_angle.h"],
    deps = [
        "//analysis/fit:least_squares",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "pile_angle_test",
    size = "small",
    srcs = ["pile_angle_test.cc"],
    deps = [
        ":pile_angle",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "dynamic_angle",
    srcs = ["dynamic_angle.cc"],
    hdrs = ["dynamic_angle.h"],
    deps = [
        "//analysis/fit:least_squares",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "dynamic_angle_test",
    size = "small",
    srcs = ["dynamic_angle_test.cc"],
    deps = [
        ":dynamic_angle",
        "//granular/common:constants",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "drum_surface",
    srcs = ["drum_surface.cc"],
    hdrs = ["drum_surface.h"],
    deps = [
        "//analysis/fit:least_squares",
        "//analysis/region",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "drum_surface_test",
    size = "small",
    srcs = ["drum_surface_test.cc"],
    deps = [
        ":drum_surface",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)
