package(default_visibility = ["//visibility:public"])

cc_library(
    name = "check",
    hdrs = ["check.h"],
)

cc_library(
    name = "thread_team",
    hdrs = ["thread_team.h"],
)

cc_library(
    name = "status_macros",
    hdrs = ["status_macros.h"],
    deps = ["@system_libs//:absl"],
)

cc_library(
    name = "constants",
    hdrs = ["constants.h"],
)

cc_library(
    name = "rng",
    srcs = ["rng.cc"],
    hdrs = ["rng.h"],
    deps = [":check"],
)

cc_test(
    name = "rng_test",
    size = "small",
    srcs = ["rng_test.cc"],
    deps = [
        ":rng",
        "@system_libs//:gtest_main",
    ],
)
