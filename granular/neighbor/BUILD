package(default_visibility = ["//visibility:public"])

cc_library(
    name = "periodic_box",
    hdrs = ["periodic_box.h"],
    deps = ["@system_libs//:eigen"],
)

cc_library(
    name = "verlet_list",
    srcs = ["verlet_list.cc"],
    hdrs = ["verlet_list.h"],
    copts = ["-fopenmp"],
    deps = [
        ":periodic_box",
        "//granular/common:check",
        "//granular/common:thread_team",
        "@system_libs//:eigen",
        "@system_libs//:openmp",
    ],
)

cc_test(
    name = "verlet_list_test",
    size = "small",
    srcs = ["verlet_list_test.cc"],
    copts = ["-fopenmp"],
    deps = [
        ":verlet_list",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
        "@system_libs//:openmp",
    ],
)
