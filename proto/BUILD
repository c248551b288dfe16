package(default_visibility = ["//visibility:public"])

PROTOS = [
    "material",
    "contact",
    "boundary",
    "bodies",
    "integrator",
    "output",
    "study",
    "golden",
    "shapes",
    "sim2real",
    "mesh_dependency",
]

proto_library(
    name = "granular_proto",
    srcs = [name + ".proto" for name in PROTOS],
)

cc_proto_library(
    name = "granular_cc_proto",
    deps = [":granular_proto"],
)
