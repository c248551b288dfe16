# Sim-to-real gap diagnosis (README.md): where the model misses the measurements, which
# candidate effect explains it, and how far the fitted effect closes the gap on held-out data.
package(default_visibility = ["//visibility:public"])

exports_files(glob(["configs/*.pbtxt", "models/*.pbtxt"]))

# Every Study config here, for //tests:study_configs_test.
filegroup(
    name = "study_configs",
    srcs = glob(["configs/*.pbtxt"]),
)

cc_library(
    name = "slab_profile_observables",
    srcs = ["slab_profile_observables.cc"],
    hdrs = ["slab_profile_observables.h"],
    deps = [
        "//granular/common:constants",
        "//granular/io:snapshot",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "slab_profile_observables_test",
    size = "small",
    srcs = ["slab_profile_observables_test.cc"],
    deps = [
        ":slab_profile_observables",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "effects",
    srcs = ["effects.cc"],
    hdrs = ["effects.h"],
    deps = [
        "//granular/sim:study_materials",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
    ],
)

# The registered candidates; alwayslink keeps their static registrars in every binary.
cc_library(
    name = "effect_library",
    srcs = ["effect_library.cc"],
    alwayslink = 1,
    deps = [
        ":effects",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "effects_test",
    size = "small",
    srcs = ["effects_test.cc"],
    data = glob(["configs/*.pbtxt"]),
    deps = [
        ":effect_library",
        ":effects",
        "//granular/sim:study_config",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "drum_front_observables",
    srcs = ["drum_front_observables.cc"],
    hdrs = ["drum_front_observables.h"],
    deps = [
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "//studies/appC_calibration:drum_calibration_observables",
        "@system_libs//:absl",
    ],
)

cc_test(
    name = "drum_front_observables_test",
    size = "small",
    srcs = ["drum_front_observables_test.cc"],
    deps = [
        ":drum_front_observables",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
        "@system_libs//:protobuf",
    ],
)

cc_library(
    name = "extractors",
    srcs = ["extractors.cc"],
    hdrs = ["extractors.h"],
    deps = [
        "//granular/common:status_macros",
        ":drum_front_observables",
        ":slab_profile_observables",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "//studies/appC_calibration:column_collapse_observables",
        "@system_libs//:absl",
    ],
)

cc_library(
    name = "measurements",
    srcs = ["measurements.cc"],
    hdrs = ["measurements.h"],
    deps = [
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_test(
    name = "measurements_test",
    size = "small",
    srcs = ["measurements_test.cc"],
    deps = [
        ":measurements",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "simulator",
    srcs = ["simulator.cc"],
    hdrs = ["simulator.h"],
    deps = [
        "//granular/common:status_macros",
        ":effects",
        ":extractors",
        "//granular/io:atomic_file",
        "//granular/io:directories",
        "//granular/sim:study_config",
        "//granular/sim:study_runner",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

cc_library(
    name = "diagnosis",
    srcs = ["diagnosis.cc"],
    hdrs = ["diagnosis.h"],
    deps = [
        ":effects",
        ":measurements",
        ":simulator",
        "//analysis/fit:chi_squared",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

cc_library(
    name = "report",
    srcs = ["report.cc"],
    hdrs = ["report.h"],
    deps = [
        "//granular/io:atomic_file",
        "//proto:granular_cc_proto",
        "@system_libs//:absl",
    ],
)

cc_binary(
    name = "diagnose",
    srcs = ["diagnose_main.cc"],
    data = glob(["configs/*.pbtxt", "models/*.pbtxt", "measurements/*"]) + ["plot_residuals.py"],
    deps = [
        ":diagnosis",
        ":effect_library",
        ":report",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

# Named blind_suite because a runfile called `blind` would hide the blind/ directory; the alias
# keeps `bazel run //studies/sim2real:blind`.
alias(
    name = "blind",
    actual = ":blind_suite",
)

cc_binary(
    name = "blind_suite",
    srcs = ["blind_main.cc"],
    data = glob(["configs/*.pbtxt", "models/*.pbtxt", "blind/*"]),
    deps = [
        ":diagnosis",
        ":effect_library",
        ":report",
        "//granular/common:rng",
        "//granular/io:directories",
        "@system_libs//:absl",
        "@system_libs//:protobuf",
    ],
)

# The ci subsets of the blind suite: one effect case and one null case per study, through one
# script (the cases are its argument). Each test generates its truths itself (blind --generate
# into TEST_TMPDIR) and simulates from a clean cache (TEST_TMPDIR/cache), so it is deterministic
# and cannot read runs of an older engine. Both get the eternal timeout: hundreds of short runs on
# one thread take 6-14 min here, more on a loaded CI machine, and the large size's 900 s would
# turn a slow machine into a failure.
# Slab model: slab_b (side-wall friction) is the case the narrow channel alone could not tell from
# base friction and damping; the wide-channel calibration condition separates them (README,
# "Geometries"); slab_d is null.
sh_test(
    name = "blind_ci_test",
    size = "large",
    timeout = "eternal",
    srcs = ["blind_ci_test.sh"],
    args = ["slab_b,slab_d"],
    data = [":blind_suite"] + glob(["configs/*.pbtxt", "models/*.pbtxt"]),
)

# Drum model (the suite's second study): drum_a (side-wall friction) and drum_c (null).
sh_test(
    name = "blind_drum_ci_test",
    size = "large",
    timeout = "eternal",
    srcs = ["blind_ci_test.sh"],
    args = ["drum_a,drum_c"],
    data = [":blind_suite"] + glob(["configs/*.pbtxt", "models/*.pbtxt"]),
)
