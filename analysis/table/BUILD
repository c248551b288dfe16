package(default_visibility = ["//visibility:public"])

cc_library(
    name = "table",
    srcs = ["table.cc"],
    hdrs = ["table.h"],
    deps = [
        "//granular/io:atomic_file",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "table_test",
    size = "small",
    srcs = ["table_test.cc"],
    deps = [
        ":table",
        "@system_libs//:gtest_main",
    ],
)
