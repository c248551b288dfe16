# Google Benchmark suites. Speed targets live here (as ratios against peers), never in tests.
cc_binary(
    name = "contact_kernel_benchmark",
    srcs = ["contact_kernel_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        "//granular/common:rng",
        "//granular/contact:hooke_batch",
        "//granular/contact:hooke_contact",
        "//granular/contact:pair_parameters",
        "//granular/contact:rolling_resistance",
        "@system_libs//:benchmark_main",
    ],
)

cc_binary(
    name = "settle_workload",
    srcs = ["settle_workload.cc"],
    tags = ["benchmark"],
    deps = [
        "//granular/sim:build_system",
        "//granular/sim:study_config",
        "@system_libs//:absl",
    ],
)

# The LIGGGHTS comparison (issue 3). Needs `bash tools/setup.sh --with-peers`.
sh_binary(
    name = "vs_liggghts",
    srcs = ["vs_liggghts.sh"],
    data = [
        "configs/settle_anchor.pbtxt",
        "vs_liggghts.py",
        ":settle_workload",
    ],
    tags = ["benchmark"],
)

cc_binary(
    name = "lsdem_workload",
    srcs = ["lsdem_workload.cc"],
    tags = ["benchmark"],
    deps = [
        "//granular/sim:build_system",
        "//granular/sim:study_config",
        "@system_libs//:absl",
        "@system_libs//:eigen",
    ],
)

# The YADE LS-DEM comparison (issue 6) and this engine's frame and 2D-grain settles. Needs
# `bash tools/setup.sh --with-peers` (YADE 2023.02a).
sh_binary(
    name = "vs_yade_lsdem",
    srcs = ["vs_yade_lsdem.sh"],
    data = [
        "configs/lsdem_frames.pbtxt",
        "configs/lsdem_grains_2d.pbtxt",
        "configs/yade_lsdem.pbtxt",
        "vs_yade_lsdem.py",
        ":lsdem_workload",
    ],
    tags = ["benchmark"],
)
