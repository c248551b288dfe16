package(default_visibility = ["//visibility:public"])

cc_library(
    name = "polar",
    srcs = ["polar.cc"],
    hdrs = ["polar.h"],
    deps = [
        "//analysis/region",
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "polar_test",
    size = "small",
    srcs = ["polar_test.cc"],
    deps = [
        ":polar",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)
