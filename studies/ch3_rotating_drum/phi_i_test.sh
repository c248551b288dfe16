#!/usr/bin/env bash
set -euo pipefail
exec /usr/bin/python3 "${TEST_SRCDIR}/granular/studies/ch3_rotating_drum/phi_i_test.py"
