load("//studies/common:golden.bzl", "study_golden_test")

package(default_visibility = ["//visibility:public"])

exports_files(glob(["configs/*.pbtxt", "golden/*.pbtxt"]))

cc_library(
    name = "column_collapse_observables",
    srcs = ["column_collapse_observables.cc"],
    hdrs = ["column_collapse_observables.h"],
    deps = [
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_binary(
    name = "column_collapse",
    srcs = ["column_collapse_main.cc"],
    data = glob(["configs/*.pbtxt"]),
    deps = [
        ":column_collapse_observables",
        "//studies/common:study_main",
    ],
)

study_golden_test(
    name = "column_collapse_ci_golden_test",
    size = "large",
    binary = ":column_collapse",
    config = "configs/column_collapse_ci.pbtxt",
    golden = "golden/column_collapse_ci.golden.pbtxt",
)
