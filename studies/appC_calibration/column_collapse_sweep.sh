#!/usr/bin/env bash
# bazel run //studies/appC_calibration:column_collapse_sweep -- --parameter=... --values=...
set -euo pipefail
runfiles="${RUNFILES_DIR:-$0.runfiles}"
here="$runfiles/granular/studies/appC_calibration"
exec /usr/bin/python3 "$here/column_collapse_sweep.py" --binary="$here/column_collapse" "$@"
