#!/usr/bin/env bash
# The main job: install what is missing, build, and run facegraph on the procedural sample.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACEGRAPH_BUILD_DIR:-$root/build}"
out="${1:-$root/out/sample}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
"$build/cli/facegraph" sample --out "$out"
