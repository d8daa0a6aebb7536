#!/usr/bin/env bash
# The fuzz targets (fuzz/, clang + libFuzzer + ASan/UBSan), each run for 20 s through CTest
# (label `fuzz`) on its seed corpus and the kept crash inputs. A crash fails the stage and prints
# the reproducer's path and base64.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
# The sanitizer build 10-asan-ubsan.sh made (scripts/configure-sanitizers.sh): only the targets
# themselves are compiled here.
export FACEGRAPH_FUZZ_BUILD_DIR="${FACEGRAPH_BUILD_DIR:-$root/build}-sanitize"
"$root/scripts/fuzz.sh" build
cmake -S "$root" -B "$FACEGRAPH_FUZZ_BUILD_DIR" -DFACEGRAPH_FUZZ_SECONDS=20 >/dev/null
find "$FACEGRAPH_FUZZ_BUILD_DIR/fuzz/artifacts" -type f -delete
# A fuzz target uses one core: run as many at once as there are cores (8 × 20 s in all).
if ! ctest --test-dir "$FACEGRAPH_FUZZ_BUILD_DIR" -L fuzz --output-on-failure --parallel "$(nproc)"; then
  "$root/scripts/fuzz.sh" print-crashes marker_csv trc weights_csv case_json obj gltf preset preset_structure
  exit 1
fi
