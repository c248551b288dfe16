#!/usr/bin/env bash
# Regenerates every study's golden file from the code. Give the reason in the commit message.
set -euo pipefail
cd "$(dirname "$0")/.."
bazel build //studies/...
./bazel-bin/studies/appC_calibration/column_collapse \
  --config=studies/appC_calibration/configs/column_collapse_ci.pbtxt \
  --output_dir=out/goldens \
  --tolerances=studies/appC_calibration/golden/column_collapse_ci.tolerances.pbtxt \
  --write_golden="$PWD/studies/appC_calibration/golden/column_collapse_ci.golden.pbtxt"
./bazel-bin/studies/appA_mesh_dependency/mesh_dependency_main \
  --config=studies/appA_mesh_dependency/configs/mesh_dependency_ci.pbtxt \
  --output_dir=out/goldens \
  --tolerances=studies/appA_mesh_dependency/golden/mesh_dependency_ci.tolerances.pbtxt \
  --write_golden="$PWD/studies/appA_mesh_dependency/golden/mesh_dependency_ci.golden.pbtxt"
./bazel-bin/studies/ch3_rotating_drum/rotating_drum \
  --config=studies/ch3_rotating_drum/configs/drum_periodic_w33.69_ci.pbtxt \
  --output_dir=out/goldens --threads=1 \
  --tolerances=studies/ch3_rotating_drum/golden/drum_periodic_w33.69_ci.tolerances.pbtxt \
  --write_golden="$PWD/studies/ch3_rotating_drum/golden/drum_periodic_w33.69_ci.golden.pbtxt"
