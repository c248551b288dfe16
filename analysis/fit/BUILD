package(default_visibility = ["//visibility:public"])

cc_library(
    name = "least_squares",
    srcs = ["least_squares.cc"],
    hdrs = ["least_squares.h"],
    deps = [
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "least_squares_test",
    size = "small",
    srcs = ["least_squares_test.cc"],
    deps = [
        ":least_squares",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "model_fits",
    srcs = ["model_fits.cc"],
    hdrs = ["model_fits.h"],
    deps = [
        ":least_squares",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "model_fits_test",
    size = "small",
    srcs = ["model_fits_test.cc"],
    deps = [
        ":model_fits",
        "//granular/common:rng",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "chi_squared",
    srcs = ["chi_squared.cc"],
    hdrs = ["chi_squared.h"],
)

cc_test(
    name = "chi_squared_test",
    size = "small",
    srcs = ["chi_squared_test.cc"],
    deps = [
        ":chi_squared",
        "@system_libs//:gtest_main",
    ],
)
