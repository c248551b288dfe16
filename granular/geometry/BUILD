package(default_visibility = ["//visibility:public"])

cc_library(
    name = "level_set",
    srcs = ["level_set.cc"],
    hdrs = ["level_set.h"],
    deps = [
        "//granular/common:check",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "level_set_test",
    size = "small",
    srcs = ["level_set_test.cc"],
    deps = [
        ":level_set",
        ":shape_sources",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "shape_sources",
    srcs = ["shape_sources.cc"],
    hdrs = ["shape_sources.h"],
    deps = [
        "//granular/common:check",
        "//granular/common:constants",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "shape_sources_test",
    size = "small",
    srcs = ["shape_sources_test.cc"],
    deps = [
        ":shape_sources",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "mass_properties",
    srcs = ["mass_properties.cc"],
    hdrs = ["mass_properties.h"],
    deps = [
        ":level_set",
        "//granular/common:check",
        "//granular/common:constants",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "mass_properties_test",
    size = "small",
    srcs = ["mass_properties_test.cc"],
    deps = [
        ":level_set",
        ":mass_properties",
        ":shape_sources",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "surface_nodes",
    srcs = ["surface_nodes.cc"],
    hdrs = ["surface_nodes.h"],
    deps = [
        ":level_set",
        ":mass_properties",
        "//granular/common:check",
        "//granular/common:constants",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "surface_nodes_test",
    size = "small",
    srcs = ["surface_nodes_test.cc"],
    deps = [
        ":level_set",
        ":shape_sources",
        ":surface_nodes",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "level_set_shape",
    srcs = ["level_set_shape.cc"],
    hdrs = ["level_set_shape.h"],
    deps = [
        ":level_set",
        ":mass_properties",
        ":shape_sources",
        ":surface_nodes",
        "//granular/common:status_macros",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "level_set_shape_test",
    size = "small",
    srcs = ["level_set_shape_test.cc"],
    deps = [
        ":level_set_shape",
        ":shape_sources",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "shape_library",
    srcs = ["shape_library.cc"],
    hdrs = ["shape_library.h"],
    deps = [
        ":level_set_shape",
        ":shape_sources",
        "//granular/common:constants",
        "//granular/common:rng",
        "//granular/common:status_macros",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "shape_library_test",
    size = "small",
    srcs = ["shape_library_test.cc"],
    deps = [
        ":level_set_shape",
        ":shape_library",
        ":shape_sources",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)
