#!/usr/bin/env bash
# Set-up, build, and the paper's table-setting scenario end to end.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ara="$root/build/ara"
scene="$root/examples/table-setting.ara"

echo
echo "== 1. Matching: does the observed table adhere to the robot's knowledge?"
echo "\$ ara check examples/table-setting.ara"
"$ara" check "$scene" || true
