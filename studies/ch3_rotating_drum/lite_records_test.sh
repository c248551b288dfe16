#!/usr/bin/env bash
set -euo pipefail
DRUM_SWEEP="${TEST_SRCDIR}/granular/studies/ch3_rotating_drum/drum_sweep" \
  exec /usr/bin/python3 "${TEST_SRCDIR}/granular/studies/ch3_rotating_drum/lite_records_test.py"
