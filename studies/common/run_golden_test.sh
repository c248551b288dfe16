#!/usr/bin/env bash
# Runs a study binary on a config and compares its observables with a golden file.
# Usage (from study_golden_test): run_golden_test.sh <binary> <config> <golden>
set -euo pipefail
binary="$1"; config="$2"; golden="$3"
exec "$binary" --config="$config" --golden="$golden" --output_dir="${TEST_TMPDIR:-/tmp}/golden_run" --threads=1 --quiet
