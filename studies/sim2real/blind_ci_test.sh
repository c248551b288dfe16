#!/bin/bash
# ci subset of the blind suite (README.md): slab_b (an effect case: side-wall friction) and slab_d (a null case)
# must both be answered correctly; the scorer exits 1 otherwise.
set -euo pipefail
exec studies/sim2real/blind_suite --cases=slab_b,slab_d --require_pass --threads=1
