#!/usr/bin/env bash
# Regenerates the cookbook's pictures, docs/cookbook/NAME.png, from
# examples/cookbook/NAME.ara with `ara render --solve` (rsvg-convert, from
# librsvg2-bin, makes the PNG). Usage: scripts/cookbook.sh [ARA] (default build/ara).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
ara="${1:-$root/build/ara}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$root/docs/cookbook"
for scene in "$root"/examples/cookbook/*.ara; do
  name="$(basename "$scene" .ara)"
  # The title names the file as the docs do, relative to the repository.
  (cd "$root" && "$ara" render "examples/cookbook/$name.ara" --solve -o "$tmp/$name.svg" >/dev/null)
  rsvg-convert -o "$root/docs/cookbook/$name.png" "$tmp/$name.svg"
  echo "wrote docs/cookbook/$name.png"
done
