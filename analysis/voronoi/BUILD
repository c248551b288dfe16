package(default_visibility = ["//visibility:public"])

cc_library(
    name = "voronoi",
    srcs = ["voronoi.cc"],
    hdrs = ["voronoi.h"],
    deps = [
        "//analysis/region",
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:voro",
    ],
)

cc_test(
    name = "voronoi_test",
    size = "small",
    srcs = ["voronoi_test.cc"],
    deps = [
        ":voronoi",
        "//granular/common:constants",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)
