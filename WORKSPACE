workspace(name = "granular")

# Everything is local: this workspace builds with no network. The shims below stand in for the
# rule sets Bazel 4.2 would otherwise download; system libraries come from pinned Debian packages.
local_repository(
    name = "rules_cc",
    path = "third_party/rules_cc",
)

local_repository(
    name = "rules_java",
    path = "third_party/rules_java",
)

local_repository(
    name = "remote_coverage_tools",
    path = "third_party/remote_coverage_tools",
)

local_repository(
    name = "platforms",
    path = "/usr/share/bazel/platforms",
)

load("//third_party:system_libs.bzl", "system_libs")

system_libs(
    name = "system_libs",
    build_template = "//third_party:system_libs.BUILD.tpl",
    lock = "//third_party:debian_packages.lock",
)
