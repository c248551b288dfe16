package(default_visibility = ["//visibility:public"])

cc_library(
    name = "pair_parameters",
    hdrs = ["pair_parameters.h"],
)

cc_library(
    name = "hooke_contact",
    srcs = ["hooke_contact.cc"],
    hdrs = ["hooke_contact.h"],
    deps = [
        ":pair_parameters",
        "//granular/common:check",
        "//granular/common:constants",
        "@system_libs//:eigen",
    ],
)

cc_library(
    name = "rolling_resistance",
    hdrs = ["rolling_resistance.h"],
    deps = [
        ":hooke_contact",
        ":pair_parameters",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "hooke_contact_test",
    size = "small",
    srcs = ["hooke_contact_test.cc"],
    deps = [
        ":hooke_contact",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "level_set_contact",
    srcs = ["level_set_contact.cc"],
    hdrs = ["level_set_contact.h"],
    deps = [
        "//granular/common:check",
        "//granular/geometry:level_set_shape",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "level_set_contact_test",
    size = "small",
    srcs = ["level_set_contact_test.cc"],
    deps = [
        ":level_set_contact",
        "//granular/common:constants",
        "//granular/geometry:level_set_shape",
        "//granular/geometry:shape_sources",
        "@system_libs//:gtest_main",
    ],
)
