# Cross-package integration tests: config validation, determinism, checkpoint/restart.
exports_files(glob(["configs/*.pbtxt"]))

cc_test(
    name = "config_validation_test",
    size = "small",
    srcs = ["config_validation_test.cc"],
    data = ["configs/tiny_collapse.pbtxt"],
    deps = [
        "//granular/sim:build_system",
        "//granular/sim:study_config",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "study_configs_test",
    size = "small",
    srcs = ["study_configs_test.cc"],
    data = glob(["configs/*.pbtxt"]) + [
        "//studies/appC_calibration:study_configs",
        "//studies/ch3_rotating_drum:study_configs",
        "//studies/sim2real:study_configs",
    ],
    deps = [
        "//granular/sim:study_config",
        "@system_libs//:absl",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "restart_testing",
    testonly = True,
    srcs = ["restart_testing.cc"],
    hdrs = ["restart_testing.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "//tests/dem:dem_test_util",
        "@system_libs//:absl",
        "@system_libs//:gtest",
    ],
)

cc_test(
    name = "checkpoint_restart_test",
    size = "medium",
    srcs = ["checkpoint_restart_test.cc"],
    data = ["configs/tiny_collapse.pbtxt"],
    deps = [
        ":restart_testing",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "@system_libs//:gtest_main",
    ],
)

# Shell tests that drive the column-collapse study binary on the tiny fixture: determinism
# across thread counts, --set overrides, restart after SIGKILL, a lengthened restart, and
# --reanalyse of a finished run.
[sh_test(
    name = name,
    size = "medium",
    srcs = [name + ".sh"],
    args = [
        "$(rootpath //studies/appC_calibration:column_collapse)",
        "$(rootpath configs/tiny_collapse.pbtxt)",
    ],
    data = [
        "configs/tiny_collapse.pbtxt",
        "//studies/appC_calibration:column_collapse",
    ],
) for name in [
    "study_determinism_test",
    "study_override_run_test",
    "sigkill_restart_test",
    "lengthen_restart_test",
    "study_reanalyse_test",
]]

cc_test(
    name = "guard_test",
    size = "small",
    srcs = ["guard_test.cc"],
    data = ["configs/tiny_collapse.pbtxt"],
    deps = [
        "//granular/sim:dem_system",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "//tests/dem:dem_test_util",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "steady_stop_test",
    size = "small",
    srcs = ["steady_stop_test.cc"],
    data = ["//studies/sim2real:configs/drum_fast.pbtxt"],
    deps = [
        "//granular/sim:steady_window",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)

cc_test(
    name = "stage_motion_test",
    size = "medium",
    srcs = ["stage_motion_test.cc"],
    data = ["//studies/sim2real:configs/drum_fast.pbtxt"],
    deps = [
        ":restart_testing",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "//tests/dem:dem_test_util",
        "@system_libs//:absl",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)
