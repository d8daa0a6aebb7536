#!/usr/bin/env bash
# Install what is missing, build, and run every test through CTest.
# Extra arguments go to ctest (e.g. -L fast, -LE slow, -R tps).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" "$@"
