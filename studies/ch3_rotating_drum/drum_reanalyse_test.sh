#!/usr/bin/env bash
set -euo pipefail
d="${TEST_SRCDIR}/granular/studies/ch3_rotating_drum"
ROTATING_DRUM="$d/rotating_drum" DRUM_REANALYSE="$d/drum_reanalyse" \
  exec /usr/bin/python3 "$d/drum_reanalyse_test.py"
