package(default_visibility = ["//visibility:public"])

cc_library(
    name = "fabric",
    srcs = ["fabric.cc"],
    hdrs = ["fabric.h"],
    deps = [
        "//analysis/region",
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "fabric_test",
    size = "small",
    srcs = ["fabric_test.cc"],
    deps = [
        ":fabric",
        "//granular/common:constants",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)
