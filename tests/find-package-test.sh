#!/usr/bin/env bash
# Installs the built araplus into a temporary prefix and builds a consumer of it
# with find_package(araplus): the installed package must work on its own.
set -euo pipefail
build="$1"
src="$(cd "$(dirname "$0")" && pwd)/find-package"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
