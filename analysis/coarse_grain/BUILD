package(default_visibility = ["//visibility:public"])

cc_library(
    name = "coarse_grain",
    srcs = ["coarse_grain.cc"],
    hdrs = ["coarse_grain.h"],
    deps = [
        "//analysis/coordination",
        "//analysis/fabric",
        "//analysis/region",
        "//analysis/stress",
        "//analysis/stress:codirectionality",
        "//analysis/voronoi",
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "coarse_grain_test",
    size = "small",
    srcs = ["coarse_grain_test.cc"],
    deps = [
        ":coarse_grain",
        "//analysis/stress",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "wall_velocity",
    srcs = ["wall_velocity.cc"],
    hdrs = ["wall_velocity.h"],
    deps = [
        "//analysis/region",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "wall_velocity_test",
    size = "small",
    srcs = ["wall_velocity_test.cc"],
    deps = [
        ":wall_velocity",
        "@system_libs//:gtest_main",
    ],
)
