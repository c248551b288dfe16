#!/usr/bin/env bash
set -euo pipefail
exec /usr/bin/python3 "${TEST_SRCDIR}/granular/studies/ch3_rotating_drum/block_spread_test.py"
