#!/usr/bin/env bash
# bazel run //studies/ch3_rotating_drum:lite_field -- --stem=<config stem> --work_dir=/abs/runs
set -euo pipefail
runfiles="${RUNFILES_DIR:-$0.runfiles}"
here="$runfiles/granular/studies/ch3_rotating_drum"
exec /usr/bin/python3 "$here/lite_field.py" --rotating_drum="$here/rotating_drum" \
  --drum_reanalyse="$here/drum_reanalyse" \
  --drum_calibration="$runfiles/granular/studies/appC_calibration/drum_calibration" "$@"
