#!/usr/bin/env bash
# --set through a study binary: an overridden run equals the run of a config file edited the
# same way (frames, time series and results, value for value), the same list split over several
# --set flags gives the same run file, its run file keeps the overridden config, and a bad
# override stops the run before anything is written, also when a later --set follows it; the
# run file's metadata numbers are kept to 17 digits.
set -euo pipefail
binary="$1"; config="$2"
out="${TEST_TMPDIR:-$(mktemp -d)}"
set_args="seed=2,contact.default_pair.sliding_friction=0.3,stages[collapse].duration_s=0.01"

"$binary" --config="$config" --set="$set_args" --output_dir="$out/set" --threads=1 \
  --quiet >/dev/null
sed -e 's/^seed: 1$/seed: 2/' \
    -e 's/default_pair { sliding_friction: 0.4 /default_pair { sliding_friction: 0.3 /' \
    -e 's/  duration_s: 0.02$/  duration_s: 0.01/' "$config" > "$out/edited.pbtxt"
if [ "$(diff "$config" "$out/edited.pbtxt" | grep -c '^>')" != 3 ]; then
  echo "the fixture changed: the sed edits no longer match three lines" >&2; exit 1
fi
"$binary" --config="$out/edited.pbtxt" --output_dir="$out/edited" --threads=1 --quiet >/dev/null
# absl alone would keep only the last --set of several (seed 1 and friction 0.4 would run).
"$binary" --config="$config" --set=seed=2 --set "contact.default_pair.sliding_friction=0.3" \
  -set="stages[collapse].duration_s=0.01" --output_dir="$out/split" --threads=1 --quiet >/dev/null
cmp "$out/set/tiny_collapse.h5" "$out/split/tiny_collapse.h5" || {
  echo "the overrides split over three --set flags did not give the one-list run" >&2; exit 1; }
"$binary" --config="$config" --output_dir="$out/plain" --threads=1 --quiet >/dev/null

/usr/bin/python3 - "$out" <<'PY'
import sys
import h5py
import numpy as np

out = sys.argv[1]

def datasets(path):
    values = {}
    with h5py.File(path, "r") as run:
        def keep(name, item):
            if isinstance(item, h5py.Dataset) and not name.startswith("metadata"):
                values[name] = item[()]
        run.visititems(keep)
        config = run["metadata/config_text"][()]
    return values, config.decode() if isinstance(config, bytes) else str(config)

overridden, text = datasets(out + "/set/tiny_collapse.h5")
edited, _ = datasets(out + "/edited/tiny_collapse.h5")
plain, _ = datasets(out + "/plain/tiny_collapse.h5")
if sorted(overridden) != sorted(edited):
    sys.exit("the overridden and the edited runs hold different datasets")
for name in overridden:
    if not np.array_equal(overridden[name], edited[name]):
        sys.exit("dataset %s differs between the overridden and the edited run" % name)
# The comparison can fail: without the overrides the same datasets differ.
if all(np.array_equal(overridden[n], plain[n]) for n in overridden if n in plain
       and np.shape(overridden[n]) == np.shape(plain[n])):
    sys.exit("the run without overrides matches: the comparison is not sensitive")
first = text.splitlines()[0]
if not (first.startswith("# ") and "with --set=" + "seed=2" in first):
    sys.exit("the run file's config does not name its overrides: %r" % first)
for expected in ("seed: 2", "sliding_friction: 0.3", "duration_s: 0.01"):
    if expected not in text:
        sys.exit("the run file's config lacks %r" % expected)
with open(out + "/stored.pbtxt", "w") as stored:
    stored.write(text)
# The run's time step, k_n and mean diameter are kept to 17 digits, so a re-analysis reads back
# the doubles the run used (at six digits k_n of a drum run lost 1.6e-6 of itself).
with h5py.File(out + "/plain/tiny_collapse.h5", "r") as run:
    for key in ("time_step_s", "normal_stiffness_n_per_m", "mean_diameter_m"):
        kept = run["metadata/extra"][key][()]
        kept = kept.decode() if isinstance(kept, bytes) else str(kept)
        if kept != "%.17g" % float(kept):
            sys.exit("metadata %s = %r is not kept to 17 digits" % (key, kept))
print("overridden run = edited config's run over %d datasets; config kept with its overrides"
      % len(overridden))
PY
# The stored config alone reproduces the run (re-analysis and seed copies start from it).
"$binary" --config="$out/stored.pbtxt" --output_dir="$out/stored" --threads=1 --quiet >/dev/null
/usr/bin/python3 - "$out" <<'PY'
import sys
import h5py
import numpy as np

out = sys.argv[1]
with h5py.File(out + "/set/tiny_collapse.h5", "r") as a, \
        h5py.File(out + "/stored/tiny_collapse.h5", "r") as b:
    names = []
    a.visititems(lambda n, i: names.append(n) if isinstance(i, h5py.Dataset)
                 and not n.startswith("metadata") else None)
    for name in names:
        if not np.array_equal(a[name][()], b[name][()]):
            sys.exit("the stored config's run differs in %s" % name)
print("the stored config reproduces the overridden run")
PY

# A bad override is refused with its field named, and nothing is written.
if "$binary" --config="$config" --set="contact.default_pair.slidng_friction=0.3" \
     --output_dir="$out/bad" --quiet 2> "$out/bad.err"; then
  echo "a misspelt override ran" >&2; exit 1
fi
grep -q "slidng_friction" "$out/bad.err" || { cat "$out/bad.err" >&2; exit 1; }
if [ -e "$out/bad" ]; then echo "a refused run left $out/bad behind" >&2; exit 1; fi
# A value outside the validated range is caught by the same checks as a config file's.
if "$binary" --config="$config" --set="contact.default_pair.restitution=1.5" \
     --validate_only 2> "$out/range.err"; then
  echo "restitution 1.5 passed validation" >&2; exit 1
fi
grep -q "restitution" "$out/range.err" || { cat "$out/range.err" >&2; exit 1; }
if "$binary" --config="$config" --set="contact.default_pair.restitution=1.5" --set="seed=3" \
     --validate_only 2> "$out/range2.err"; then
  echo "restitution 1.5 followed by another --set passed validation" >&2; exit 1
fi
grep -q "restitution" "$out/range2.err" || { cat "$out/range2.err" >&2; exit 1; }
if "$binary" --config="$config" --set="seed=3,,seed=4" --validate_only 2> "$out/empty.err"; then
  echo "an empty assignment passed" >&2; exit 1
fi
grep -q "empty assignment before position 7" "$out/empty.err" || { cat "$out/empty.err" >&2; exit 1; }
if "$binary" --config="$config" --set="seed=3" --write_golden="$out/g.pbtxt" --quiet \
     --output_dir="$out/golden" 2> "$out/golden.err"; then
  echo "--write_golden with --set ran" >&2; exit 1
fi
grep -q "write_golden takes no --set" "$out/golden.err" || { cat "$out/golden.err" >&2; exit 1; }
echo "bad overrides refused"
