#!/usr/bin/env bash
# Set-up, build, and every test: once in Release with g++, once with clang++
# under AddressSanitizer and UndefinedBehaviorSanitizer, where the fuzz targets
# of fuzz/ are built too and then run for 60 s each (scripts/fuzz.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
jobs="$(nproc)"

bash "$root/scripts/build.sh" "$root/build"
(cd "$root/build" && ctest --output-on-failure -j "$jobs")

# The sanitizer build is clang's (libFuzzer is clang's); a build directory left
# by another compiler is made afresh. No Python bindings there: their test runs
# in Release only (tests/CMakeLists.txt).
sanitize="$root/build-sanitize"
if [ -f "$sanitize/CMakeCache.txt" ] &&
  ! grep -Eq '^CMAKE_CXX_COMPILER:[A-Z]+=.*clang\+\+' "$sanitize/CMakeCache.txt"; then
  rm -rf "$sanitize"
fi
CXX=clang++ bash "$root/scripts/build.sh" "$sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DARAPLUS_SANITIZE=ON -DARAPLUS_BENCH=OFF -DARAPLUS_PYTHON=OFF -DARAPLUS_FUZZ=ON
(cd "$sanitize" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$jobs")
bash "$root/scripts/fuzz.sh" 60 "$sanitize"
