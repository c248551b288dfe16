package(default_visibility = ["//visibility:public"])

# The snapshot type alone: analysis/ depends on this and never on HDF5 or the engines.
cc_library(
    name = "snapshot",
    hdrs = ["snapshot.h"],
    deps = ["@system_libs//:eigen"],
)

# What a run records about itself (/metadata); plain data, no HDF5.
cc_library(
    name = "run_metadata",
    hdrs = ["run_metadata.h"],
)

# Names of the file layout shared by writer, reader and sidecar (see README.md).
cc_library(
    name = "hdf5_layout",
    hdrs = ["internal/hdf5_layout.h"],
    visibility = ["//visibility:private"],
    deps = ["@system_libs//:absl"],
)

# HDF5 mechanics: deterministic property lists, typed dataset/attribute helpers.
cc_library(
    name = "hdf5_util",
    srcs = ["internal/hdf5_util.cc"],
    hdrs = ["internal/hdf5_util.h"],
    visibility = ["//visibility:private"],
    deps = [
        "@system_libs//:absl",
        "@system_libs//:hdf5",
    ],
)

# Test snapshots and metadata for this package's tests.
cc_library(
    name = "test_run",
    testonly = True,
    hdrs = ["internal/test_run.h"],
    visibility = ["//visibility:private"],
    deps = [
        ":run_metadata",
        ":snapshot",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "hdf5_util_test",
    size = "small",
    srcs = ["internal/hdf5_util_test.cc"],
    deps = [
        ":hdf5_util",
        "@system_libs//:gtest_main",
        "@system_libs//:hdf5",
    ],
)

# The XDMF 2 text that opens a run's particle frames in ParaView; no HDF5.
cc_library(
    name = "xdmf_sidecar",
    srcs = ["xdmf_sidecar.cc"],
    hdrs = ["xdmf_sidecar.h"],
    deps = [
        ":hdf5_layout",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "xdmf_sidecar_test",
    size = "small",
    srcs = ["xdmf_sidecar_test.cc"],
    deps = [
        ":xdmf_sidecar",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "hdf5_writer",
    srcs = ["hdf5_writer.cc"],
    hdrs = ["hdf5_writer.h"],
    deps = [
        ":atomic_file",
        ":hdf5_layout",
        ":hdf5_util",
        ":run_metadata",
        ":snapshot",
        ":xdmf_sidecar",
        "//granular/common:status_macros",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:hdf5",
    ],
)

cc_test(
    name = "hdf5_writer_test",
    size = "small",
    srcs = ["hdf5_writer_test.cc"],
    deps = [
        ":hdf5_writer",
        ":run_metadata",
        ":snapshot",
        ":test_run",
        ":xdmf_sidecar",
        "@system_libs//:absl",
        "@system_libs//:gtest_main",
        "@system_libs//:hdf5",
    ],
)

cc_library(
    name = "hdf5_reader",
    srcs = ["hdf5_reader.cc"],
    hdrs = ["hdf5_reader.h"],
    deps = [
        ":hdf5_layout",
        ":hdf5_util",
        ":run_metadata",
        ":snapshot",
        "//granular/common:status_macros",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:hdf5",
    ],
)

cc_test(
    name = "hdf5_reader_test",
    size = "small",
    srcs = ["hdf5_reader_test.cc"],
    deps = [
        ":hdf5_reader",
        ":hdf5_writer",
        ":run_metadata",
        ":snapshot",
        ":test_run",
        "@system_libs//:absl",
        "@system_libs//:gtest_main",
        "@system_libs//:hdf5",
    ],
)

cc_library(
    name = "directories",
    srcs = ["directories.cc"],
    hdrs = ["directories.h"],
    deps = ["@system_libs//:absl"],
)

cc_test(
    name = "directories_test",
    size = "small",
    srcs = ["directories_test.cc"],
    deps = [
        ":directories",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "atomic_file",
    srcs = ["atomic_file.cc"],
    hdrs = ["atomic_file.h"],
    deps = ["@system_libs//:absl"],
)

cc_test(
    name = "atomic_file_test",
    size = "small",
    srcs = ["atomic_file_test.cc"],
    deps = [
        ":atomic_file",
        "@system_libs//:gtest_main",
    ],
)
