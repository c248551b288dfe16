package(default_visibility = ["//visibility:public"])

cc_library(
    name = "pair_parameters",
    hdrs = ["pair_parameters.h"],
)

cc_library(
    name = "hooke_contact",
    srcs = ["hooke_contact.cc"],
    hdrs = ["hooke_contact.h"],
    deps = [
        ":pair_parameters",
        "//granular/common:check",
        "//granular/common:constants",
        "@system_libs//:eigen",
    ],
)

cc_library(
    name = "rolling_resistance",
    hdrs = ["rolling_resistance.h"],
    deps = [
        ":hooke_contact",
        ":pair_parameters",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "hooke_contact_test",
    size = "small",
    srcs = ["hooke_contact_test.cc"],
    deps = [
        ":hooke_contact",
        "//granular/common:constants",
        "@system_libs//:gtest_main",
    ],
)

cc_library(
    name = "level_set_contact",
    srcs = ["level_set_contact.cc"],
    hdrs = ["level_set_contact.h"],
    deps = [
        "//granular/common:check",
        "//granular/geometry:level_set_shape",
        "@system_libs//:eigen",
    ],
)

cc_test(
    name = "level_set_contact_test",
    size = "small",
    srcs = ["level_set_contact_test.cc"],
    deps = [
        ":level_set_contact",
        "//granular/common:constants",
        "//granular/geometry:level_set_shape",
        "//granular/geometry:shape_sources",
        "@system_libs//:gtest_main",
    ],
)

# The batch contact kernel: one object per instruction set, each with its own -m flags
# (hooke_batch.h explains why they share no inline C++); hooke_batch.cc picks the widest the
# CPU runs. No -mfma: lanes must round exactly as the scalar kernel does.
cc_library(
    name = "hooke_batch_sse2",
    srcs = ["hooke_batch_sse2.cc"],
    hdrs = ["hooke_batch.h"],
    textual_hdrs = ["hooke_batch_body.inc"],
    visibility = ["//visibility:private"],
)

cc_library(
    name = "hooke_batch_avx2",
    srcs = ["hooke_batch_avx2.cc"],
    hdrs = ["hooke_batch.h"],
    copts = ["-mavx2"],
    textual_hdrs = ["hooke_batch_body.inc"],
    visibility = ["//visibility:private"],
)

cc_library(
    name = "hooke_batch_avx512",
    srcs = ["hooke_batch_avx512.cc"],
    hdrs = ["hooke_batch.h"],
    copts = ["-mavx512f"],
    textual_hdrs = ["hooke_batch_body.inc"],
    visibility = ["//visibility:private"],
)

cc_library(
    name = "touching_pairs_avx512",
    srcs = ["touching_pairs_avx512.cc"],
    hdrs = ["hooke_batch.h"],
    copts = [
        "-mavx512f",
        "-mavx512vl",
        "-mbmi2",
    ],
    visibility = ["//visibility:private"],
)

cc_library(
    name = "hooke_batch",
    srcs = ["hooke_batch.cc"],
    hdrs = ["hooke_batch.h"],
    deps = [
        ":pair_parameters",
        ":hooke_batch_avx2",
        ":hooke_batch_avx512",
        ":hooke_batch_sse2",
        ":touching_pairs_avx512",
    ],
)

cc_test(
    name = "hooke_batch_test",
    size = "small",
    srcs = ["hooke_batch_test.cc"],
    deps = [
        ":hooke_batch",
        ":hooke_contact",
        ":pair_parameters",
        ":rolling_resistance",
        "@system_libs//:eigen",
        "@system_libs//:gtest_main",
    ],
)
