#!/usr/bin/env bash
# Lists the functions of core/ (core/io/ included), graph/ and nodes/ longer than LINES lines
# (default 100), with clang-tidy's readability-function-size over the build's
# compile_commands.json. Slow (it parses every file); prints nothing when every function fits, and
# names on stderr any file clang-tidy could not parse.
#   scripts/function_sizes.sh [LINES] [FILES...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
lines="${1:-100}"
shift || true
cd "$root"
if [ $# -eq 0 ]; then set -- core/*.cpp core/io/*.cpp graph/*.cpp nodes/*.cpp; fi
# The build's precompiled headers are GCC's, which clang cannot read: without the -include of
# them clang-tidy parses the headers each file includes itself.
db="$(mktemp -d)"
trap 'rm -rf "$db"' EXIT
sed -E 's# -include [^ ]*/cmake_pch\.hxx##g' "$build/compile_commands.json" >"$db/compile_commands.json"
config="{CheckOptions: [{key: readability-function-size.LineThreshold, value: $lines}]}"
for f in "$@"; do
  out="$(clang-tidy -p "$db" --quiet --checks='-*,readability-function-size' --config="$config" \
    "$f" 2>&1 || true)"
  grep 'exceeds recommended size' <<<"$out" || true
  if grep -q 'clang-diagnostic-error' <<<"$out"; then echo "function_sizes.sh: clang-tidy could not parse $f" >&2; fi
done
