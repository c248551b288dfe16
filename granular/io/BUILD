package(default_visibility = ["//visibility:public"])

# The snapshot type alone: analysis/ depends on this and never on HDF5 or the engines.
cc_library(
    name = "snapshot",
    hdrs = ["snapshot.h"],
    deps = ["@system_libs//:eigen"],
)
