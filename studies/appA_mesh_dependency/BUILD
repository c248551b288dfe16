load("//studies/common:golden.bzl", "study_golden_test")

package(default_visibility = ["//visibility:public"])

exports_files(glob(["configs/*.pbtxt", "golden/*.pbtxt"]))

cc_library(
    name = "mesh_dependency",
    srcs = ["mesh_dependency.cc"],
    hdrs = ["mesh_dependency.h"],
    deps = [
        "//granular/boundary:wall",
        "//granular/common:constants",
        "//granular/common:status_macros",
        "//granular/contact:level_set_contact",
        "//granular/contact:pair_parameters",
        "//granular/geometry:level_set_shape",
        "//granular/geometry:shape_sources",
        "//granular/sim:dem_system",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_binary(
    name = "mesh_dependency_main",
    srcs = ["mesh_dependency_main.cc"],
    data = glob(["configs/*.pbtxt"]),
    deps = [
        ":mesh_dependency",
        "//granular/common:status_macros",
        "//granular/io:atomic_file",
        "//granular/io:directories",
        "//studies/common:golden",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

# Deterministic and cheap (2 bodies, ~5 s): the whole ci sweep is the golden.
study_golden_test(
    name = "mesh_dependency_ci_golden_test",
    size = "medium",
    binary = ":mesh_dependency_main",
    config = "configs/mesh_dependency_ci.pbtxt",
    golden = "golden/mesh_dependency_ci.golden.pbtxt",
)

cc_test(
    name = "mesh_dependency_test",
    size = "small",
    srcs = ["mesh_dependency_test.cc"],
    deps = [
        ":mesh_dependency",
        "@system_libs//:gtest_main",
    ],
)
