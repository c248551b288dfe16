#!/usr/bin/env bash
# bazel run //benchmarks:vs_liggghts -- [--workloads=dense,lattice] [--lattice_steps=N]
set -euo pipefail
runfiles="${RUNFILES_DIR:-$0.runfiles}"
here="$runfiles/granular/benchmarks"
exec /usr/bin/python3 "$here/vs_liggghts.py" --ours="$here/settle_workload" \
  --config="$here/configs/settle_anchor.pbtxt" "$@"
