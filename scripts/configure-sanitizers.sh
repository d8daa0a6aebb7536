#!/usr/bin/env bash
# Configures (once) the one sanitizer build both CI stages share: clang-14 with ASan + UBSan
# (halting on the first finding) and libFuzzer's coverage instrumentation on every library
# (-fsanitize=fuzzer-no-link), -O1 with line tables. 10-asan-ubsan builds and runs the tests in it,
# 40-fuzz links the fuzz targets against the same objects, so the libraries compile once.
# clang rather than gcc: it builds this tree's Eigen-heavy code about twice as fast at -O1.
#   scripts/configure-sanitizers.sh DIR
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="$1"
if [ ! -f "$dir/build.ninja" ]; then
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DFACEGRAPH_SANITIZE="address;undefined" -DFACEGRAPH_BUILD_FUZZ=ON \
    -DFACEGRAPH_BUILD_UI=OFF -DFACEGRAPH_BUILD_PYTHON=OFF -DFACEGRAPH_BUILD_BENCH=OFF >/dev/null
fi
