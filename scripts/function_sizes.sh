#!/usr/bin/env bash
# Lists the functions of core/, graph/ and nodes/ longer than LINES lines (default 100), with
# clang-tidy's readability-function-size over the build's compile_commands.json. Slow (it parses
# every file); prints nothing when every function fits.
#   scripts/function_sizes.sh [LINES] [FILES...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
lines="${1:-100}"
shift || true
cd "$root"
if [ $# -eq 0 ]; then set -- core/*.cpp core/io/*.cpp graph/*.cpp nodes/*.cpp; fi
config="{CheckOptions: [{key: readability-function-size.LineThreshold, value: $lines}]}"
for f in "$@"; do
  clang-tidy -p "$build" --quiet --checks='-*,readability-function-size' --config="$config" "$f" \
    2>/dev/null | grep 'exceeds recommended size' || true
done
