package(default_visibility = ["//visibility:public"])

cc_library(
    name = "stress",
    srcs = ["stress.cc"],
    hdrs = ["stress.h"],
    deps = [
        "//analysis/region",
        "//granular/io:snapshot",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "stress_test",
    size = "small",
    srcs = ["stress_test.cc"],
    deps = [
        ":stress",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "codirectionality",
    srcs = ["codirectionality.cc"],
    hdrs = ["codirectionality.h"],
    deps = [
        "//analysis/fabric",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "codirectionality_test",
    size = "small",
    srcs = ["codirectionality_test.cc"],
    deps = [
        ":codirectionality",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)
