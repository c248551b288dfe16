#!/usr/bin/env bash
# A finished run's last stage lengthened with --set and --restart from its last checkpoint: the
# longer run file equals a fresh run of the longer config byte for byte, it can go to a new file
# beside the short run's (which stays as it was), and a restart that changes anything else is
# refused without writing output.
set -euo pipefail
binary="$1"; config="$2"
out="${TEST_TMPDIR:-$(mktemp -d)}"
longer="stages[collapse].duration_s=0.03,output.path=longer.h5"

"$binary" --config="$config" --output_dir="$out/fresh" --threads=1 --quiet --set="$longer"

"$binary" --config="$config" --output_dir="$out/run" --threads=1 --quiet \
  --checkpoint="$out/run.ckpt"
short_sum=$(cksum < "$out/run/tiny_collapse.h5")
"$binary" --config="$config" --output_dir="$out/run" --threads=1 \
  --checkpoint="$out/run.ckpt" --restart --set="$longer" 2> "$out/restart.log"
grep -q "stage 'collapse': duration_s 0.02 -> 0.03 s" "$out/restart.log" || {
  echo "the restart did not report the lengthened stage:" >&2; cat "$out/restart.log" >&2; exit 1; }
cmp "$out/fresh/longer.h5" "$out/run/longer.h5"
[[ "$(cksum < "$out/run/tiny_collapse.h5")" == "$short_sum" ]] || {
  echo "the short run's file changed" >&2; exit 1; }

# The checkpoint now lies in the lengthened run; a changed seed may not continue from it.
if "$binary" --config="$config" --output_dir="$out/refused" --threads=1 --quiet \
    --checkpoint="$out/run.ckpt" --restart --set="$longer,seed=7" 2> "$out/refused.log"; then
  echo "a restart with another seed ran" >&2; exit 1
fi
grep -q "different config" "$out/refused.log" || { cat "$out/refused.log" >&2; exit 1; }
grep -q "seed" "$out/refused.log" || { cat "$out/refused.log" >&2; exit 1; }
[[ ! -e "$out/refused/longer.h5" ]] || { echo "a refused restart wrote output" >&2; exit 1; }
echo "lengthened restart reproduced the fresh longer run byte for byte"
