#!/usr/bin/env bash
# Formats C++ sources with the repository's .clang-format: the files given, or every C++ file git
# tracks. Anything else (CMakeLists.txt, *.cmake, Python, JSON) is skipped: clang-format would
# reflow it as if it were C++. Tables in C++ keep `// clang-format off` / `// clang-format on`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
fi
cpp=()
for f in "${files[@]}"; do
  case "$f" in
    *.cpp | *.hpp | *.h) cpp+=("$f") ;;
    *) echo "format.sh: skipping $f (not C++)" >&2 ;;
  esac
done
if [ ${#cpp[@]} -gt 0 ]; then clang-format -i "${cpp[@]}"; fi
