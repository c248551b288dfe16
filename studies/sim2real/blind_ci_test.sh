#!/bin/bash
# ci subset of the blind suite (README.md, "ci test"): the truths are generated inside the test
# (//studies/sim2real:blind --generate, into TEST_TMPDIR, with the engine as built), then slab_b
# (an effect case: side-wall friction) and slab_d (a null case) are diagnosed from a clean run
# cache (TEST_TMPDIR/cache) and must both be answered correctly; the scorer exits 1 otherwise.
# Nothing outside the test's own directories is read or written, so the result cannot depend on
# an older engine's cached runs.
set -euo pipefail
dir="${TEST_TMPDIR}/blind"
cases=slab_b,slab_d
studies/sim2real/blind_suite --generate --blind_dir="${dir}" --cases="${cases}" --threads=1
exec studies/sim2real/blind_suite --blind_dir="${dir}" --cases="${cases}" --require_pass --threads=1 --verbose
