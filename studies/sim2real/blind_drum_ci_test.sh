#!/bin/bash
# ci subset of the blind suite on the second study (README.md, "ci test"): the rotating drum's
# drum_a (side-wall friction withheld) and drum_c (null). As blind_ci_test: truths generated
# inside the test with the engine as built, a clean run cache in TEST_TMPDIR, one thread; the
# scorer exits 1 unless drum_a is named and shrunk by >= 70 % and drum_c is "no significant gap".
set -euo pipefail
dir="${TEST_TMPDIR}/blind"
cases=drum_a,drum_c
studies/sim2real/blind_suite --generate --blind_dir="${dir}" --cases="${cases}" --threads=1
exec studies/sim2real/blind_suite --blind_dir="${dir}" --cases="${cases}" --require_pass --threads=1 --verbose
