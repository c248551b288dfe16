#!/bin/bash
# A ci subset of the blind suite (README.md, "ci tests"), the cases given as the one argument
# (comma-separated). The truths are generated inside the test (//studies/sim2real:blind
# --generate, into TEST_TMPDIR, with the engine as built), then the cases are diagnosed from a
# clean run cache (TEST_TMPDIR/cache); the scorer exits 1 unless every effect case is named and
# its validation gap shrunk by >= 70 % and every null case reads "no significant gap". Nothing
# outside the test's own directories is read or written, so the result cannot depend on an
# older engine's cached runs.
set -euo pipefail
if [[ $# -ne 1 || -z "$1" ]]; then
  echo "usage: blind_ci_test.sh <case>[,<case>...]" >&2
  exit 2
fi
dir="${TEST_TMPDIR}/blind"
cases="$1"
studies/sim2real/blind_suite --generate --blind_dir="${dir}" --cases="${cases}" --threads=1
exec studies/sim2real/blind_suite --blind_dir="${dir}" --cases="${cases}" --require_pass --threads=1 --verbose
