#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `ara check FILE` as a whole process for several binaries, run in turn round
# after round (so that a noisy machine's minutes fall on each alike), with
# the minimum, median and maximum wall time, the CPU time of the median row,
# and the peak resident set of each:
#
#     bench/compare-check.sh ROUNDS FILE BASELINE/ara build/ara
#
# ARA_COMMAND=solve (say) times that command instead of `check`.
set -euo pipefail
command=${ARA_COMMAND:-check}
rounds=$1
file=$2
shift 2
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for ((i = 0; i < rounds; i++)); do
  k=0
  for ara in "$@"; do
    /usr/bin/time -f "%e %M %U %S" -o "$work/one" "$ara" "$command" "$file" >/dev/null 2>&1 || true
    cat "$work/one" >>"$work/$k"
    k=$((k + 1))
  done
done
k=0
for ara in "$@"; do
  sort -n "$work/$k" | awk -v b="$ara" '{ t[NR] = $1; m[NR] = $2; c[NR] = $3 + $4 }
    END { printf "%s: wall min %.2f median %.2f max %.2f s; CPU of the median %.2f s; peak %d-%d KB (%d rounds)\n",
          b, t[1], t[int((NR + 1) / 2)], t[NR], c[int((NR + 1) / 2)], m[1], m[NR], NR }'
  k=$((k + 1))
done
