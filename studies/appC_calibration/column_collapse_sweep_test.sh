#!/usr/bin/env bash
set -euo pipefail
exec /usr/bin/python3 "${TEST_SRCDIR}/granular/studies/appC_calibration/column_collapse_sweep_test.py"
