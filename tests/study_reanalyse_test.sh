#!/usr/bin/env bash
# --reanalyse through a study binary: the study's analysis re-run on a finished run file gives
# the results the run wrote (every /results value to the printed six digits), leaves the run
# file byte-identical, and refuses the flags that would make a run instead, naming them.
set -euo pipefail
binary="$1"; config="$2"
out="${TEST_TMPDIR:-$(mktemp -d)}"

"$binary" --config="$config" --output_dir="$out/run" --threads=1 --quiet >/dev/null
run="$out/run/tiny_collapse.h5"
before=$(sha256sum "$run" | cut -d' ' -f1)
"$binary" --reanalyse="$run" > "$out/reanalysed.txt"
after=$(sha256sum "$run" | cut -d' ' -f1)
if [ "$before" != "$after" ]; then echo "--reanalyse modified the run file" >&2; exit 1; fi

/usr/bin/python3 - "$run" "$out/reanalysed.txt" <<'PY'
import sys
import h5py

run, printed = sys.argv[1], sys.argv[2]
with h5py.File(run, "r") as f:
    results = {name: float(f["results"][name][()].reshape(-1)[0]) for name in f["results"]}
lines = open(printed).read().splitlines()
assert lines[0].startswith("study tiny_collapse re-analysed from "), lines[0]
values = {}
for line in lines[1:]:
    name, value = line.split()
    values[name] = value
if set(values) != set(results):
    sys.exit(f"printed {sorted(values)} but the run file has {sorted(results)}")
for name, value in results.items():
    if values[name] != "%.6g" % value:
        sys.exit(f"{name}: re-analysed {values[name]}, the run wrote {value:.6g}")
if not results:
    sys.exit("the run wrote no results: nothing was compared")
print(f"{len(results)} results re-analysed equal to the run's")
PY

for bad in "--set=seed=2" "--restart" "--checkpoint=$out/x.ckpt"; do
  if "$binary" --reanalyse="$run" "$bad" > /dev/null 2> "$out/err.txt"; then
    echo "--reanalyse with $bad did not fail" >&2; exit 1
  fi
  grep -q -- "--reanalyse takes no ${bad%%=*}" "$out/err.txt" || { cat "$out/err.txt" >&2; exit 1; }
done
for own in "$out/run" "$out/run/" "$out/run/../run"; do
  if "$binary" --reanalyse="$run" --output_dir="$own" > /dev/null 2> "$out/err.txt"; then
    echo "--reanalyse into the run's own directory ($own) did not fail" >&2; exit 1
  fi
  grep -q "the run file's own directory" "$out/err.txt" || { cat "$out/err.txt" >&2; exit 1; }
done
if "$binary" --reanalyse="$out/none.h5" > /dev/null 2> "$out/err.txt"; then
  echo "--reanalyse of a missing file did not fail" >&2; exit 1
fi
grep -q "none.h5" "$out/err.txt" || { cat "$out/err.txt" >&2; exit 1; }
echo "PASS"
