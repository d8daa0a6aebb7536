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

# The Khronos glTF validator (npm) for the export tests; CI requires it rather than skipping.
if ! command -v npm >/dev/null; then
  echo "test: npm not found; installing Debian's nodejs and npm"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi
if [ ! -d "$root/tests/gltf_validator/node_modules/gltf-validator" ]; then
  npm ci --prefix "$root/tests/gltf_validator" --no-audit --no-fund --loglevel=error
fi
export FACEGRAPH_REQUIRE_GLTF_VALIDATOR=1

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
