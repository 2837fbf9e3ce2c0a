#!/usr/bin/env bash
# Runs the fuzz targets of fuzz/ for a while each and fails on any finding.
#
#   scripts/fuzz.sh [SECONDS [BUILD_DIR [NAME...]]]
#
# SECONDS per target (default 60); BUILD_DIR holds the built targets (default
# build-sanitize, configured with CXX=clang++ -DARAPLUS_FUZZ=ON; this script
# builds nothing); NAME: reader, pipeline, api (default all, one after the other).
# Each target starts from its seed corpus and regressions, copied to a scratch
# directory so that the repository's corpus is left as it is. An input that
# breaks an invariant, crashes, leaks, times out (30 s) or takes more than 2 GB
# is saved to BUILD_DIR/fuzz-findings/NAME/ and the script exits 1 (an input
# slower than 10 s is only counted). FUZZ_FLAGS
# adds libFuzzer options (for example -jobs, -dict); FUZZ_KNOWN names reported
# findings not fixed yet that the targets skip (docs/fuzzing.md).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
build="${2:-$root/build-sanitize}"
shift $(($# < 2 ? $# : 2))
targets=("$@")
((${#targets[@]})) || targets=(reader pipeline api)

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
status=0
for name in "${targets[@]}"; do
  bin="$build/fuzz/fuzz-$name"
  if [ ! -x "$bin" ]; then
    echo "fuzz: no $bin (configure with CXX=clang++ -DARAPLUS_FUZZ=ON and build it)" >&2
    exit 2
  fi
  work="$scratch/$name"
  mkdir -p "$work/corpus" "$work/artifacts"
  find "$root/fuzz/corpus/$name" "$root/fuzz/regressions/$name" -maxdepth 1 -type f \
    ! -name '.*' -exec cp -t "$work/corpus" {} + 2>/dev/null
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}" \
    "$bin" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" ${FUZZ_FLAGS:-} "$work/corpus" >"$work/log" 2>&1
  rc=$?
  # libFuzzer's last status line: executions, coverage (cov), features (ft).
  last="$(grep -E '^#[0-9]+' "$work/log" | tail -n 1)"
  runs="$(grep -E '^stat::number_of_executed_units' "$work/log" | awk '{print $2}')"
  # Slow units (over 10 s) are reported, not findings: on a loaded machine they
  # are mostly a starved process; a real hang is a timeout.
  slow="$(find "$work/artifacts" -name 'slow-unit-*' | wc -l)"
  found="$(find "$work/artifacts" -type f ! -name 'slow-unit-*' | wc -l)"
  echo "fuzz-$name: ${seconds} s, ${runs:-?} runs, $slow slow units; $last"
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    findings="$build/fuzz-findings/$name"
    mkdir -p "$findings"
    cp "$work/artifacts/"* "$findings/" 2>/dev/null
    cp "$work/log" "$findings/log"
    echo "fuzz-$name: FINDING (exit $rc), inputs and log in $findings:" >&2
    grep -E 'ERROR|invariant broken|SUMMARY|runtime error' "$work/log" | head -n 20 >&2
    status=1
  fi
done
exit "$status"
