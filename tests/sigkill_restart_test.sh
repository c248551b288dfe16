#!/usr/bin/env bash
# A study killed with SIGKILL mid-run and restarted from its last checkpoint writes a run file
# byte-identical to an uninterrupted run's.
set -euo pipefail
binary="$1"; config="$2"
out="${TEST_TMPDIR:-$(mktemp -d)}"
# Lengthen the fixture so the kill lands between checkpoints, well before the end.
sed -e 's/duration_s: 0.04/duration_s: 0.3/' "$config" > "$out/long.pbtxt"

"$binary" --config="$out/long.pbtxt" --output_dir="$out/whole" --threads=1 --quiet

checkpoint="$out/run.ckpt"
"$binary" --config="$out/long.pbtxt" --output_dir="$out/killed" --threads=1 --quiet \
  --checkpoint="$checkpoint" &
pid=$!
# Wait for the third checkpoint generation so the kill is mid-run, then kill without warning.
for generation in 1 2 3; do
  for _ in $(seq 1 3000); do
    [[ -f "$checkpoint" ]] && break
    sleep 0.01
  done
  if (( generation < 3 )); then
    # A new generation replaces the file atomically; its bytes (the step inside) differ. The
    # modification time is no test: at one-second resolution a fast machine ends the run
    # (~60 checkpoints in about a second) before it ticks.
    before=$(cksum < "$checkpoint" 2>/dev/null || true)
    for _ in $(seq 1 6000); do
      now=$(cksum < "$checkpoint" 2>/dev/null || true)
      [[ "$now" != "$before" ]] && break
      sleep 0.005
    done
  fi
done
kill -9 "$pid" 2>/dev/null || { echo "run finished before it could be killed" >&2; exit 1; }
wait "$pid" 2>/dev/null || true
if [[ -f "$out/killed/tiny_collapse.h5" ]]; then
  echo "a killed run left a final output file" >&2
  exit 1
fi

"$binary" --config="$out/long.pbtxt" --output_dir="$out/killed" --threads=1 --quiet \
  --checkpoint="$checkpoint" --restart
cmp "$out/whole/tiny_collapse.h5" "$out/killed/tiny_collapse.h5"
echo "SIGKILL + restart reproduced the uninterrupted run file byte for byte"
