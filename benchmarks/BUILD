# Google Benchmark suites. Speed targets live here (as ratios against peers), never in tests.
cc_binary(
    name = "contact_kernel_benchmark",
    srcs = ["contact_kernel_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        "//granular/common:rng",
        "//granular/contact:hooke_contact",
        "//granular/contact:rolling_resistance",
        "@system_libs//:benchmark_main",
    ],
)
