"""study_golden_test: runs a study binary on its config and checks its golden file."""

def study_golden_test(name, binary, config, golden, size = "medium", **kwargs):
    native.sh_test(
        name = name,
        size = size,
        srcs = ["//studies/common:run_golden_test.sh"],
        args = [
            "$(rootpath %s)" % binary,
            "$(rootpath %s)" % config,
            "$(rootpath %s)" % golden,
        ],
        data = [binary, config, golden],
        **kwargs
    )
