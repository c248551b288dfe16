package(default_visibility = ["//visibility:public"])

cc_library(
    name = "rigid_body",
    srcs = ["rigid_body.cc"],
    hdrs = ["rigid_body.h"],
    deps = [
        "//granular/common:check",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "rigid_body_test",
    size = "small",
    srcs = ["rigid_body_test.cc"],
    deps = [
        ":rigid_body",
        "@system_libs//:gtest_main",
    ],
)
