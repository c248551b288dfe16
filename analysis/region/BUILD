package(default_visibility = ["//visibility:public"])

cc_library(
    name = "region",
    srcs = ["region.cc"],
    hdrs = ["region.h"],
    deps = [
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "region_test",
    size = "small",
    srcs = ["region_test.cc"],
    deps = [
        ":region",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)
