package(default_visibility = ["//visibility:public"])

cc_library(
    name = "wall",
    srcs = ["wall.cc"],
    hdrs = ["wall.h"],
    deps = ["@system_libs//:eigen"],
)

cc_test(
    name = "wall_test",
    size = "small",
    srcs = ["wall_test.cc"],
    deps = [
        ":wall",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "membrane",
    srcs = ["membrane.cc"],
    hdrs = ["membrane.h"],
    deps = [
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "membrane_test",
    size = "small",
    srcs = ["membrane_test.cc"],
    deps = [
        ":membrane",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)
