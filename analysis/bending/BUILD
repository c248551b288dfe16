package(default_visibility = ["//visibility:public"])

cc_library(
    name = "bending",
    srcs = ["bending.cc"],
    hdrs = ["bending.h"],
    deps = [
        "//analysis/fit:least_squares",
        "//analysis/fit:model_fits",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "bending_test",
    size = "small",
    srcs = ["bending_test.cc"],
    deps = [
        ":bending",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)
