#!/usr/bin/env bash
# bazel run //benchmarks:vs_yade_lsdem -- [--steps=N] [--skip_ours_only] [--history=]
set -euo pipefail
runfiles="${RUNFILES_DIR:-$0.runfiles}"
here="$runfiles/granular/benchmarks"
exec /usr/bin/python3 "$here/vs_yade_lsdem.py" --ours="$here/lsdem_workload" \
  --config="$here/configs/yade_lsdem.pbtxt" --frames_config="$here/configs/lsdem_frames.pbtxt" \
  --grains_config="$here/configs/lsdem_grains_2d.pbtxt" "$@"
