#!/usr/bin/env bash
# Regenerates the seed corpus of the fuzz targets (fuzz/corpus/NAME/) from the
# example scenes and the test data: every small .ara file, as it is, for each
# target (the API target reads the same bytes as operations).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
for name in reader pipeline api; do
  dir="$root/fuzz/corpus/$name"
  rm -rf "$dir" && mkdir -p "$dir"
  for f in "$root"/examples/*.ara "$root"/examples/cookbook/*.ara "$root"/tests/data/*.ara; do
    [ "$(stat -c %s "$f")" -le 4096 ] || continue
    rel="${f#"$root"/}"
    cp "$f" "$dir/${rel//\//_}"
  done
done
