package(default_visibility = ["//visibility:public"])

cc_library(
    name = "layers",
    srcs = ["layers.cc"],
    hdrs = ["layers.h"],
    deps = [
        "//analysis/fit:least_squares",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "layers_test",
    size = "small",
    srcs = ["layers_test.cc"],
    deps = [
        ":layers",
        "//granular/common:constants",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)
