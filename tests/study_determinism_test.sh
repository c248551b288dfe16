#!/usr/bin/env bash
# Same config and seed => byte-identical run files, for repeated runs and any thread count.
set -euo pipefail
binary="$1"; config="$2"
out="${TEST_TMPDIR:-$(mktemp -d)}"
"$binary" --config="$config" --output_dir="$out/a" --threads=1 --quiet >/dev/null
"$binary" --config="$config" --output_dir="$out/b" --threads=1 --quiet >/dev/null
"$binary" --config="$config" --output_dir="$out/c" --threads=2 --quiet >/dev/null
"$binary" --config="$config" --output_dir="$out/d" --threads=4 --quiet >/dev/null
for run in b c d; do
  cmp "$out/a/tiny_collapse.h5" "$out/$run/tiny_collapse.h5"
  cmp "$out/a/tiny_collapse.xdmf" "$out/$run/tiny_collapse.xdmf"
done
# The comparison must be able to fail: a different seed gives different bytes.
sed 's/^seed: 1$/seed: 2/' "$config" > "$out/seed2.pbtxt"
"$binary" --config="$out/seed2.pbtxt" --output_dir="$out/e" --quiet >/dev/null
if cmp -s "$out/a/tiny_collapse.h5" "$out/e/tiny_collapse.h5"; then
  echo "a different seed produced identical bytes: the comparison is not sensitive" >&2
  exit 1
fi
echo "4 runs (1, 1, 2, 4 threads) byte-identical; seed change detected"
