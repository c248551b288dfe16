package(default_visibility = ["//visibility:public"])

cc_library(
    name = "coordination",
    srcs = ["coordination.cc"],
    hdrs = ["coordination.h"],
    deps = [
        "//analysis/region",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "coordination_test",
    size = "small",
    srcs = ["coordination_test.cc"],
    deps = [
        ":coordination",
        "@system_libs//:gtest_main",
    ],
)
