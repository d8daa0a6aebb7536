#!/usr/bin/env bash
# Install what is missing, build, and run every test through CTest:
#   1. the Release build: every test (labels fast, slow, data, threads, ui, farm, blender, ...);
#   2. every stage in scripts/stages/*.sh in name order (sanitizer builds, fuzzing), each given
#      the Release build folder as FACEGRAPH_BUILD_DIR.
# Extra arguments go to the Release ctest run (e.g. -L fast, -R tps).
# FACEGRAPH_STAGES="tsan fuzz" runs only the stages whose file names contain one of the words.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
jobs="$(nproc)"
"$root/scripts/install-deps.sh"

start=$SECONDS
echo "== Release build and tests ($build)"
"$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure --parallel "$jobs" "$@"
echo "== Release stage took $((SECONDS - start)) s"

for stage in "$root"/scripts/stages/*.sh; do
  [ -e "$stage" ] || continue
  name="$(basename "$stage" .sh)"
  if [ -n "${FACEGRAPH_STAGES:-}" ]; then
    selected=0
    for word in $FACEGRAPH_STAGES; do [[ "$name" == *"$word"* ]] && selected=1; done
    [ "$selected" -eq 1 ] || continue
  fi
  start=$SECONDS
  echo "== stage $name"
  FACEGRAPH_BUILD_DIR="$build" bash "$stage"
  echo "== stage $name took $((SECONDS - start)) s"
done
