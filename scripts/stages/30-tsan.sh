#!/usr/bin/env bash
# A ThreadSanitizer build of the graph engine and its threading tests (label `threads`).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tsan="${FACEGRAPH_BUILD_DIR:-$root/build}-tsan"
jobs="$(nproc)"
if [ ! -f "$tsan/build.ninja" ]; then
  cmake -S "$root" -B "$tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFACEGRAPH_SANITIZE=thread -DFACEGRAPH_BUILD_UI=OFF -DFACEGRAPH_BUILD_BENCH=OFF \
    -DFACEGRAPH_BUILD_PYTHON=OFF >/dev/null
fi
cmake --build "$tsan" --target tests_graph --parallel "$jobs"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}" \
  ctest --test-dir "$tsan" --output-on-failure --parallel "$jobs" -L threads
