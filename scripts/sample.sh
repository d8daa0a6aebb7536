#!/usr/bin/env bash
# The main job: install what is missing, build, write the procedural sample case to out/sample/
# and run the whole paper on it as a graph (samples/supplemental_retarget.json, whose default
# inputs point at out/sample/), writing to out/supplemental/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
echo "== facegraph sample --out out/sample"
"$build/cli/facegraph" sample --out "$root/out/sample"
echo "== facegraph run samples/supplemental_retarget.json --out out/supplemental --allow-path out/sample"
"$build/cli/facegraph" run "$root/samples/supplemental_retarget.json" --out "$root/out/supplemental" \
  --allow-path "$root/out/sample"
