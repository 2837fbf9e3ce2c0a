#!/usr/bin/env bash
# Installs the Debian packages araplus needs to build, test, benchmark and draw.
# The one list of dependencies: the demo and the test entry points both call it.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config   # toolchain
  libgtest-dev libgmock-dev          # unit tests (GoogleTest, gmock matchers, CTest)
  libcli11-dev                       # the command line's options
  nlohmann-json3-dev                 # JSON results
  libfmt-dev                         # formatting of numbers and text
  pybind11-dev python3-pybind11 python3-dev   # the Python bindings
  python3-pytest python3-jsonschema  # Python tests; the JSON Schema of the results
  clang                              # the second compiler that CI builds with
  libclang-rt-14-dev                 # clang's sanitizer runtimes and libFuzzer (fuzz/)
  libbenchmark-dev                   # bench/ (Google Benchmark)
  libz3-dev                          # the independent oracle of the property tests
  clang-format                       # layout check
  python3                            # end-to-end tests of the ara command
  librsvg2-bin                       # rsvg-convert: PNG pictures from SVG
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
