#!/usr/bin/env bash
# Set-up, build, and the paper's table-setting scenario (Mansouri and Pecora 2013,
# Section VII) end to end: match, recover, instantiate, draw.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ara="$root/build/ara"
cd "$root"

step() { printf '\n== %s\n' "$1"; }
run() { printf '$ ara %s\n' "$*"; "$ara" "$@" || true; }

step "1. Matching: the robot observes fork, knife and table2. Does the table adhere to its knowledge?"
run check examples/table-setting.ara

step "2. Recovery: which observed object to move (the paper's rigidity heuristic), and where"
run recover examples/table-setting.ara

step "   The same search with the authors' own rigidity on an integer grid (the paper's 0.2720 / 0.2716)"
"$ara" recover --rigidity reference --grid 1 examples/table-setting.ara | sed -n '/remove fork/,/chosen/p'

step "3. Instantiation: with the knife picked up, where exactly to put the cup (region and centred placement)"
run solve examples/place-cup.ara

step "4. The picture after recovery"
run render examples/table-setting.ara --recover -o build/table-setting.svg --png
echo "(open build/table-setting.png; docs/table-setting.png is the same picture)"
