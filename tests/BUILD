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

cc_test(
    name = "checkpoint_restart_test",
    size = "medium",
    srcs = ["checkpoint_restart_test.cc"],
    data = ["configs/tiny_collapse.pbtxt"],
    deps = [
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "@system_libs//:gtest_main",
    ],
)

sh_test(
    name = "study_determinism_test",
    size = "medium",
    srcs = ["study_determinism_test.sh"],
    args = [
        "$(rootpath //studies/appC_calibration:column_collapse)",
        "$(rootpath configs/tiny_collapse.pbtxt)",
    ],
    data = [
        "configs/tiny_collapse.pbtxt",
        "//studies/appC_calibration:column_collapse",
    ],
)

sh_test(
    name = "study_override_run_test",
    size = "medium",
    srcs = ["study_override_run_test.sh"],
    args = [
        "$(rootpath //studies/appC_calibration:column_collapse)",
        "$(rootpath configs/tiny_collapse.pbtxt)",
    ],
    data = [
        "configs/tiny_collapse.pbtxt",
        "//studies/appC_calibration:column_collapse",
    ],
)

sh_test(
    name = "sigkill_restart_test",
    size = "medium",
    srcs = ["sigkill_restart_test.sh"],
    args = [
        "$(rootpath //studies/appC_calibration:column_collapse)",
        "$(rootpath configs/tiny_collapse.pbtxt)",
    ],
    data = [
        "configs/tiny_collapse.pbtxt",
        "//studies/appC_calibration:column_collapse",
    ],
)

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
