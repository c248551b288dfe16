package(default_visibility = ["//visibility:public"])

exports_files(["run_golden_test.sh"])

cc_library(
    name = "version",
    hdrs = ["version.h"],
)

cc_library(
    name = "golden",
    srcs = ["golden.cc"],
    hdrs = ["golden.h"],
    deps = [
        "//granular/io:atomic_file",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_test(
    name = "golden_test",
    size = "small",
    srcs = ["golden_test.cc"],
    deps = [
        ":golden",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "run_file",
    srcs = ["run_file.cc"],
    hdrs = ["run_file.h"],
    deps = [
        ":version",
        "//granular/common:status_macros",
        "//granular/io:hdf5_reader",
        "//granular/io:hdf5_writer",
        "//granular/io:run_metadata",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "run_file_test",
    size = "small",
    srcs = ["run_file_test.cc"],
    data = ["//tests:configs/tiny_collapse.pbtxt"],
    deps = [
        ":run_file",
        "//granular/io:hdf5_reader",
        "//granular/io:hdf5_writer",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "//tests:restart_testing",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "sampling_block",
    srcs = ["sampling_block.cc"],
    hdrs = ["sampling_block.h"],
    deps = [
        "//granular/common:status_macros",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "sampling_block_test",
    size = "small",
    srcs = ["sampling_block_test.cc"],
    deps = [
        ":sampling_block",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "repeated_flag",
    srcs = ["repeated_flag.cc"],
    hdrs = ["repeated_flag.h"],
    deps = ["@system_libs//:absl"],
)

cc_test(
    name = "repeated_flag_test",
    size = "small",
    srcs = ["repeated_flag_test.cc"],
    deps = [
        ":repeated_flag",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "study_main",
    srcs = ["study_main.cc"],
    hdrs = ["study_main.h"],
    deps = [
        ":golden",
        ":repeated_flag",
        ":run_file",
        "//granular/common:status_macros",
        "//granular/io:atomic_file",
        "//granular/io:directories",
        "//granular/io:hdf5_reader",
        "//granular/io:xdmf_sidecar",
        "//granular/sim:study_config",
        "//granular/sim:study_override",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)
