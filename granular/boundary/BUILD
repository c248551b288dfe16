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
