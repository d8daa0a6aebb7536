#!/usr/bin/env bash
# Configures (once) and builds facegraph with Ninja into ${FACEGRAPH_BUILD_DIR:-build}.
# Extra arguments go to the CMake configure step.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
if [ ! -f "$build/build.ninja" ] || [ $# -gt 0 ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${FACEGRAPH_BUILD_TYPE:-Release}" "$@"
fi
cmake --build "$build" --parallel "$(nproc)"
