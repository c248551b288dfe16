#!/usr/bin/env bash
set -euo pipefail
d="${TEST_SRCDIR}/granular/studies/ch3_rotating_drum"
ROTATING_DRUM="$d/rotating_drum" DRUM_REANALYSE="$d/drum_reanalyse" \
  DRUM_CALIBRATION="${TEST_SRCDIR}/granular/studies/appC_calibration/drum_calibration" \
  exec /usr/bin/python3 "$d/lite_field_test.py"
