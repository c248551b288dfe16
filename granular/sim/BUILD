package(default_visibility = ["//visibility:public"])

cc_library(
    name = "particles",
    hdrs = ["particles.h"],
    deps = ["@system_libs//:eigen"],
)

cc_library(
    name = "level_set_contacts",
    srcs = ["level_set_contacts.cc"],
    hdrs = ["level_set_contacts.h"],
    deps = [
        "//granular/boundary:wall",
        "//granular/common:check",
        "//granular/contact:hooke_contact",
        "//granular/contact:level_set_contact",
        "//granular/contact:pair_parameters",
        "//granular/geometry:level_set_shape",
        "@system_libs//:eigen",
    ],
)

cc_library(
    name = "dem_system",
    srcs = [
        "dem_system.cc",
        "sphere_pair_batch.cc",
    ],
    hdrs = ["dem_system.h"],
    copts = ["-fopenmp"],
    deps = [
        ":level_set_contacts",
        ":particles",
        "//granular/boundary:membrane",
        "//granular/boundary:wall",
        "//granular/common:check",
        "//granular/common:thread_team",
        "//granular/contact:hooke_batch",
        "//granular/contact:hooke_contact",
        "//granular/contact:pair_parameters",
        "//granular/contact:rolling_resistance",
        "//granular/geometry:level_set_shape",
        "//granular/integrate:rigid_body",
        "//granular/io:snapshot",
        "//granular/neighbor:periodic_box",
        "//granular/neighbor:verlet_list",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:openmp",
    ],
)

cc_library(
    name = "proto_vector",
    hdrs = ["proto_vector.h"],
    deps = [
        "//proto:granular_cc_proto",
        "@system_libs//:eigen",
    ],
)

# The plane walls of a study that never move (Voronoi containers of the post-processing).
cc_library(
    name = "stationary_walls",
    srcs = ["stationary_walls.cc"],
    hdrs = ["stationary_walls.h"],
    deps = [
        ":proto_vector",
        "//proto:granular_cc_proto",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "stationary_walls_test",
    size = "small",
    srcs = ["stationary_walls_test.cc"],
    deps = [
        ":stationary_walls",
        "//proto:granular_cc_proto",
        "@system_libs//:gtest_main",
    ],
)

# Which materials a study's sources use and a material pair's coefficients as the engine
# resolves them (sim2real edits, drum_sweep's wall friction).
cc_library(
    name = "study_materials",
    srcs = ["study_materials.cc"],
    hdrs = ["study_materials.h"],
    deps = ["//proto:granular_cc_proto"],
)

cc_library(
    name = "study_config",
    srcs = ["study_config.cc"],
    hdrs = ["study_config.h"],
    deps = [
        ":proto_vector",
        "//granular/common:status_macros",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_library(
    name = "study_override",
    srcs = ["study_override.cc"],
    hdrs = ["study_override.h"],
    deps = [
        "//granular/common:status_macros",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_test(
    name = "study_materials_test",
    size = "small",
    srcs = ["study_materials_test.cc"],
    deps = [
        ":study_materials",
        "//proto:granular_cc_proto",
        "@system_libs//:gtest_main",
        "@system_libs//:protobuf",
    ],
)

cc_test(
    name = "study_override_test",
    size = "small",
    srcs = ["study_override_test.cc"],
    deps = [
        ":study_config",
        ":study_override",
        "//proto:granular_cc_proto",
        "@system_libs//:gtest_main",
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
    name = "build_shapes",
    srcs = ["build_shapes.cc"],
    hdrs = ["build_shapes.h"],
    deps = [
        ":dem_system",
        ":particles",
        ":proto_vector",
        "//granular/common:constants",
        "//granular/common:rng",
        "//granular/common:status_macros",
        "//granular/geometry:level_set_shape",
        "//granular/geometry:shape_library",
        "//granular/geometry:shape_sources",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_library(
    name = "build_system",
    srcs = ["build_system.cc"],
    hdrs = ["build_system.h"],
    deps = [
        ":build_shapes",
        ":dem_system",
        ":liggghts_data_file",
        ":proto_vector",
        ":study_config",
        "//granular/boundary:membrane",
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
        "//granular/io:atomic_file",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_library(
    name = "frame_store",
    srcs = ["frame_store.cc"],
    hdrs = ["frame_store.h"],
    deps = [
        ":checkpoint",
        "//granular/common:status_macros",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "checkpoint_test",
    size = "small",
    srcs = ["checkpoint_test.cc"],
    deps = [
        ":checkpoint",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "frame_store_test",
    size = "small",
    srcs = ["frame_store_test.cc"],
    deps = [
        ":frame_store",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "restart_config",
    srcs = ["restart_config.cc"],
    hdrs = ["restart_config.h"],
    deps = [
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_test(
    name = "restart_config_test",
    size = "small",
    srcs = ["restart_config_test.cc"],
    deps = [
        ":restart_config",
        ":study_config",
        "//proto:granular_cc_proto",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "study_runner",
    srcs = ["study_runner.cc"],
    hdrs = ["study_runner.h"],
    deps = [
        ":build_system",
        ":checkpoint",
        ":frame_store",
        ":proto_vector",
        ":recent_rate",
        ":restart_config",
        ":steady_window",
        "//granular/common:status_macros",
        "//granular/io:run_metadata",
        "//granular/io:snapshot",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_library(
    name = "recent_rate",
    hdrs = ["recent_rate.h"],
)

cc_test(
    name = "recent_rate_test",
    size = "small",
    srcs = ["recent_rate_test.cc"],
    deps = [
        ":recent_rate",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "steady_window",
    srcs = ["steady_window.cc"],
    hdrs = ["steady_window.h"],
    deps = [
        "//granular/common:constants",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "steady_window_test",
    size = "small",
    srcs = ["steady_window_test.cc"],
    deps = [
        ":steady_window",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "build_system_test",
    size = "small",
    srcs = ["build_system_test.cc"],
    deps = [
        ":build_system",
        ":study_config",
        "@system_libs//:gtest_main",
    ],
)
