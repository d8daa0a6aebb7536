#!/usr/bin/env bash
# Install what is missing, build, and run every test through CTest:
#   1. the Release build: every test (labels fast, slow, data, threads, ...);
#   2. a ThreadSanitizer build of the graph engine: the tests labelled `threads`.
# Extra arguments go to the first ctest run (e.g. -L fast, -R tps).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
jobs="$(nproc)"
"$root/scripts/install-deps.sh"

echo "== Release build and tests ($build)"
"$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure --parallel "$jobs" "$@"

tsan="${build}-tsan"
echo "== ThreadSanitizer build of the graph engine and its threading tests ($tsan)"
if [ ! -f "$tsan/build.ninja" ]; then
  cmake -S "$root" -B "$tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFACEGRAPH_SANITIZE=thread -DFACEGRAPH_BUILD_UI=OFF -DFACEGRAPH_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$tsan" --target tests_graph --parallel "$jobs"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}" \
  ctest --test-dir "$tsan" --output-on-failure --parallel "$jobs" -L threads
