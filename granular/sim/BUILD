package(default_visibility = ["//visibility:public"])

cc_library(
    name = "particles",
    hdrs = ["particles.h"],
    deps = ["@system_libs//:eigen"],
)

cc_library(
    name = "dem_system",
    srcs = ["dem_system.cc"],
    hdrs = ["dem_system.h"],
    copts = ["-fopenmp"],
    deps = [
        ":particles",
        "//granular/boundary:wall",
        "//granular/common:check",
        "//granular/contact:hooke_contact",
        "//granular/contact:pair_parameters",
        "//granular/contact:rolling_resistance",
        "//granular/io:snapshot",
        "//granular/neighbor:periodic_box",
        "//granular/neighbor:verlet_list",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:openmp",
    ],
)

cc_library(
    name = "study_config",
    srcs = ["study_config.cc"],
    hdrs = ["study_config.h"],
    deps = [
        "//granular/common:status_macros",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_library(
    name = "liggghts_data_file",
    srcs = ["liggghts_data_file.cc"],
    hdrs = ["liggghts_data_file.h"],
    deps = [
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_library(
    name = "build_system",
    srcs = ["build_system.cc"],
    hdrs = ["build_system.h"],
    deps = [
        ":dem_system",
        ":liggghts_data_file",
        ":study_config",
        "//granular/common:constants",
        "//granular/common:rng",
        "//granular/common:status_macros",
        "//granular/contact:hooke_contact",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
    ],
)

cc_library(
    name = "checkpoint",
    srcs = ["checkpoint.cc"],
    hdrs = ["checkpoint.h"],
    deps = [
        ":dem_system",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_library(
    name = "study_runner",
    srcs = ["study_runner.cc"],
    hdrs = ["study_runner.h"],
    deps = [
        ":build_system",
        ":checkpoint",
        "//granular/common:status_macros",
        "//granular/io:snapshot",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)
